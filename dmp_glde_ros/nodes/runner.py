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
leave quietly on Ctrl-C, SIGTERM or an external shutdown, and always destroy the node and shut
rclpy down. A configuration error (bad parameter value or type, unreadable file) is one FATAL
log line and exit code 1, never a traceback. ``-h``/``--help`` before ``--ros-args`` prints the
node's usage and parameters (from its schema) and exits 0 without starting ROS.

Signals are ours, not rclpy's. rclpy 7.1's handlers shut the context down from a thread of
their own (``rcl_shutdown`` while the main thread may be inside ``rcl``/``rmw`` building a
publisher, destroying the node or shutting down too), and a SIGINT sent just after start-up
then ended the process with SIGSEGV or with ``RCLError: rcl_shutdown already called`` (both
seen on a loaded machine; rclpy fixed the second race in 7.7). Here a SIGINT or SIGTERM only
sets a flag, in the main thread and between bytecodes; the spin loop sees it within one slice
and every step of the shutdown then runs in the main thread, one after the other. A second
signal while shutting down leaves at once. The executables install the handlers before they
import anything heavy (``nodes.start``, their entry point) and `run_node` takes that
`StopRequest` over, so a signal at any moment from the process's first line on ends it with
code 0 and no traceback.
"""
from __future__ import annotations

import os
import signal
import sys
import threading
from typing import Callable, List, Optional, Sequence, TextIO

from dmp_glde_ros.nodes import start
from dmp_glde_ros.nodes.start import STOP_SIGNALS, StopRequest
import rclpy
from rclpy.exceptions import InvalidParameterValueException, ParameterException
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

CONFIG_ERRORS = (ValueError, ParameterException, InvalidParameterValueException)
SPIN_SLICE_S = 0.2  # also the longest a SIGINT/SIGTERM waits to be seen by the spin loop
HELP_FLAGS = ('-h', '--help')
# Where each node's services, topics and examples are documented (pages of the repository).
NODE_PAGES = {'trainer': 'docs/training.md', 'executor': 'docs/executor.md',
              'mock_robot': 'docs/robots.md', 'sim_robot': 'docs/robots.md'}


def wants_help(args: Sequence[str]) -> bool:
    """Return whether ``args`` (``sys.argv`` style) ask for help before any ``--ros-args``."""
    for arg in list(args)[1:]:
        if arg == '--ros-args':
            return False
        if arg in HELP_FLAGS:
            return True
    return False


def usage(name: str, schema: Sequence = (), out: Optional[TextIO] = None) -> None:
    """
    Print how to start node ``name`` and its parameters (``ParamSpec``s) to ``out``.

    One line per parameter: name, type, default, whether ``ros2 param set`` can change it
    while the node runs, and the description; the node's page in docs/ has the same
    table and the services and topics.
    """
    out = out or sys.stdout
    print(f'usage: {name} [-h] [--ros-args [-p NAME:=VALUE]... [--params-file FILE]]\n'
          f'       ros2 run dmp_glde_ros {name} [--ros-args ...]\n', file=out)
    if schema:
        print('parameters (runtime: can change with `ros2 param set` while the node runs):',
              file=out)
        width = max(len(spec.name) for spec in schema)
        for spec in schema:
            default = spec.default if spec.default != '' else "''"
            runtime = 'start-up only' if spec.read_only else 'runtime'
            print(f'  {spec.name:<{width}}  {spec.kind.name.lower()}, default {default}, '
                  f'{runtime}: {spec.descriptor().description}', file=out)
        print(file=out)
    page = NODE_PAGES.get(name, 'README.md')
    print(f"Services, topics, QoS and examples: see dmp_glde_ros's {page}.", file=out)


_NEVER = StopRequest()  # spin_until_shutdown outside run_node: only the context stops it
_stop_request = _NEVER


def spin_until_shutdown(executor, context=None, slice_s: float = SPIN_SLICE_S) -> None:
    """
    Spin ``executor`` until its context shuts down or a stop signal arrives (see `run_node`).

    Waits last at most ``slice_s``: ``Executor.spin()`` waits without a timeout, and a
    SIGTERM that shut the context down while a ``MultiThreadedExecutor`` was inside that wait
    was missed now and then (the process kept running for > 10 s in a few of ~25 stops); and
    a signal handled by Python is seen only when the wait returns. rclpy 7.1.6's
    EventsExecutor never runs a callback from ``spin()`` or from
    ``spin_until_future_complete`` without a timeout once a node has a service, while bounded
    calls work, so it is spun in bounded slices too. On leaving, the executor is shut down
    (its guard conditions destroyed) here, in this thread, before the node is destroyed.
    """
    from rclpy.task import Future

    stop = _stop_request
    try:
        # rclpy.experimental.EventsExecutor is a factory of a C++ class, not a Python subclass.
        if not isinstance(executor, Executor):
            never = Future()
            while rclpy.ok(context=context) and not stop.is_set():
                executor.spin_until_future_complete(never, timeout_sec=slice_s)
            return
        while rclpy.ok(context=context) and not stop.is_set():
            executor.spin_once(timeout_sec=slice_s)
    finally:
        if isinstance(executor, Executor):
            executor.shutdown(timeout_sec=0)


def run_node(name: str, make_node: Callable[[], Node],
             spin: Callable[[Node], None], args: Optional[List[str]] = None,
             schema: Sequence = ()) -> int:
    """
    Run one node until shutdown; return the process exit code (0, or 1 on a config error).

    With ``-h``/``--help`` (before ``--ros-args``) print `usage` and return 0 without
    initializing rclpy.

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
    schema
        the node's ``ParamSpec``s, listed by ``--help``

    """
    if wants_help(sys.argv if args is None else args):
        try:
            usage(name, schema)
            sys.stdout.flush()
        except BrokenPipeError:  # `trainer --help | head`: the reader has had enough
            sys.stdout = open(os.devnull, 'w')
        return 0
    logger = rclpy.logging.get_logger(name)
    global _stop_request
    own_signals = threading.current_thread() is threading.main_thread()
    stop, previous = start.installed(), {}  # the entry point's, holding what came already
    if stop is None:
        stop = StopRequest()
        if own_signals:  # before rclpy.init: a signal during start-up is seen by the spin loop
            previous = {sig: signal.signal(sig, stop) for sig in STOP_SIGNALS}
    if own_signals:
        _stop_request = stop
    stop.escalate = True
    try:
        if stop.is_set():  # stopped before ROS started: nothing to build or tear down
            return 0
        try:
            rclpy.init(args=args, signal_handler_options=(
                SignalHandlerOptions.NO if own_signals else None))
        except Exception as exc:  # rclpy raises its own RCLError for a broken --params-file
            logger.fatal(f'cannot start: {exc}')
            return 1
        return _build_spin_destroy(logger, make_node, spin)
    except KeyboardInterrupt:  # a second signal: already leaving, no traceback
        return 0
    finally:
        stop.escalate = False  # from here on (interpreter exit) a signal only sets the flag
        _stop_request = _NEVER
        for sig, handler in previous.items():
            signal.signal(sig, handler)


def _build_spin_destroy(logger, make_node: Callable[[], Node],
                        spin: Callable[[Node], None]) -> int:
    node = None
    try:
        node = make_node()
        if not _stop_request.is_set():
            spin(node)
    except CONFIG_ERRORS as exc:
        logger.fatal(f'configuration error: {exc}')
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # The context was shut down (e.g. by another thread) while the executor was inside a
        # wait: rclpy then raises RCLError ('context is not valid'), not
        # ExternalShutdownException.
    finally:
        try:
            if node is not None:
                node.destroy_node()
        finally:
            rclpy.try_shutdown()
    return 0


# ------------------------------------------------------------------ the shared spin
EXECUTOR_TYPES = ('single_threaded', 'events')
"""Values of a node's ``executor_type`` parameter: the rclpy executors `make_executor` builds."""


def make_executor(kind: str = EXECUTOR_TYPES[0], context=None):
    """
    Return the rclpy executor named ``kind`` (one of `EXECUTOR_TYPES`).

    ``events`` is ``rclpy.experimental.EventsExecutor``, which holds a 1 kHz timer here where
    the single-threaded executor drops ticks.

    Raises
    ------
    ValueError
        For an unknown kind.

    """
    if kind == 'single_threaded':
        from rclpy.executors import SingleThreadedExecutor

        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor

        return EventsExecutor(context=context)
    raise ValueError(f'executor_type must be one of {list(EXECUTOR_TYPES)}, got {kind!r}')


def spin_node(node: Node, kind: str = EXECUTOR_TYPES[0]) -> None:
    """
    Spin ``node`` on a new executor of ``kind`` until shutdown (`spin_until_shutdown`).

    The ``spin`` argument of `run_node` for every node: pass
    ``lambda node: spin_node(node, node.executor_type)`` where the kind is a parameter.
    """
    executor = make_executor(kind, node.context)
    executor.add_node(node)
    spin_until_shutdown(executor, node.context)
