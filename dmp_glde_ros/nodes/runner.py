"""The one way our nodes start and stop (the ros2/demos pattern, shared by every executable).

``rclpy.init`` (a params file that is not valid YAML fails here), build the node, spin,
leave quietly on Ctrl-C or an external shutdown, and always destroy the node and shut rclpy
down. A configuration error (bad parameter value or type, unreadable file) is one FATAL log
line and exit code 1, never a traceback.
"""
from __future__ import annotations

from typing import Callable, List, Optional

import rclpy
from rclpy.exceptions import InvalidParameterValueException, ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node

CONFIG_ERRORS = (ValueError, ParameterException, InvalidParameterValueException)


def run_node(name: str, make_node: Callable[[], Node],
             spin: Callable[[Node], None], args: Optional[List[str]] = None) -> int:
    """Run one node until shutdown; return the process exit code (0, or 1 on a config error).

    Parameters
    ----------
    name : logger name for errors raised before the node exists
    make_node : builds the node (after rclpy.init); raises a CONFIG_ERRORS on bad parameters
    spin : spins the node until shutdown (chooses the executor)
    """
    logger = rclpy.logging.get_logger(name)
    try:
        rclpy.init(args=args)
    except Exception as exc:  # rclpy raises its own RCLError for a broken --params-file
        logger.fatal(f'cannot start: {exc}')
        return 1
    node = None
    try:
        node = make_node()
        spin(node)
    except CONFIG_ERRORS as exc:
        logger.fatal(f'configuration error: {exc}')
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # A SIGTERM shut the context down while the executor was inside a wait: rclpy then
        # raises RCLError ('context is not valid') instead of ExternalShutdownException.
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0
