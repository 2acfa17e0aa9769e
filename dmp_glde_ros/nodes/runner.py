# Copyright 2026 dmp_glde_ros developers
# All rights reserved.
#
# Permission is hereby granted, free of charge, to any person obtaining a copy
# of this software and associated documentation files (the "Software"), to deal
# in the Software without restriction, including without limitation the rights
# to use, copy, modify, merge, publish, distribute, sublicense, and/or sell
# copies of the Software, and to permit persons to whom the Software is
# furnished to do so, subject to the following conditions:
#
# The above copyright notice and this permission notice shall be included in
# all copies or substantial portions of the Software.
#
# THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
# IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
# FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL
# THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
# LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING FROM,
# OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN
# THE SOFTWARE.

"""
The one way our nodes start and stop (the ros2/demos pattern, shared by every executable).

``rclpy.init`` (a params file that is not valid YAML fails here), build the node, spin,
leave quietly on Ctrl-C or an external shutdown, and always destroy the node and shut rclpy
down. A configuration error (bad parameter value or type, unreadable file) is one FATAL log
line and exit code 1, never a traceback.
"""
from __future__ import annotations

from typing import Callable, List, Optional

import rclpy
from rclpy.exceptions import InvalidParameterValueException, ParameterException
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node

CONFIG_ERRORS = (ValueError, ParameterException, InvalidParameterValueException)
SPIN_SLICE_S = 0.5


def spin_until_shutdown(executor, context=None, slice_s: float = SPIN_SLICE_S) -> None:
    """
    Spin ``executor`` until its context shuts down, in waits of at most ``slice_s``.

    ``Executor.spin()`` waits without a timeout, and a SIGTERM that shuts the context down
    while a ``MultiThreadedExecutor`` is inside that wait was missed now and then (the
    process kept running for > 10 s in a few of ~25 stops): a bounded wait sees the shutdown
    within one slice. rclpy 7.1.6's EventsExecutor never runs a callback from ``spin()`` or
    from ``spin_until_future_complete`` without a timeout once a node has a service, while
    bounded calls work, so it is spun in bounded slices too.
    """
    from rclpy.task import Future

    # rclpy.experimental.EventsExecutor is a factory of a C++ class, not a Python subclass.
    if not isinstance(executor, Executor):
        never = Future()
        while rclpy.ok(context=context):
            executor.spin_until_future_complete(never, timeout_sec=slice_s)
        return
    while rclpy.ok(context=context):
        executor.spin_once(timeout_sec=slice_s)


def run_node(name: str, make_node: Callable[[], Node],
             spin: Callable[[Node], None], args: Optional[List[str]] = None) -> int:
    """
    Run one node until shutdown; return the process exit code (0, or 1 on a config error).

    Parameters
    ----------
    name
        logger name for errors raised before the node exists
    make_node
        builds the node (after rclpy.init); raises a CONFIG_ERRORS on bad parameters
    args
        command-line arguments for ``rclpy.init`` (default: ``sys.argv``).
    spin
        spins the node until shutdown (chooses the executor)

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
