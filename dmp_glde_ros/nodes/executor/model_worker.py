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
The model topic, taken and parsed in a process of its own: `ModelListener`.

`ModelListener` is a part of `ExecutorNode`.

A model message can be as large as ``MAX_MODEL_CHARS`` (16 MiB), and no part of taking one
may hold the control loop. rclpy takes a message with the interpreter held: a bare rclpy node
taking a 15 MB ``std_msgs/String`` (raw, its callback empty) missed its 500 Hz timer by 37-49
ms, the same with the subscription on an executor of its own in a second thread. Parsing and
checking one holds it longer (``json.loads`` is one call). So the executor's process does not
subscribe to the model topic at all: a listener process (this module's `main`: a hidden rclpy
node of its own, ``_<executor>_model_listener`` in the executor's namespace, niced) takes each
message, parses and checks it (`parse_model_message`: the same checks as a model file), and
answers with the checked model, pickled, on a pipe. A thread of the node's process reads the
pipe (pipe I/O releases the interpreter); the node's executor thread takes the answers from
`ModelListener.results`, polled every `PARSER_POLL_PERIOD`. The listener keeps one message
(the topic's history depth), so a flood costs neither memory nor time. Its stdin is its
lifeline: when the node's process ends, so does the listener. If it dies, the node starts a
new one (at most once per `RESTART_PERIOD`) and logs it.

The model handed back keeps of its training record only entries up to
`TRAINING_ENTRY_CHARS` each (its checks read the demonstration peaks): a record padded to
megabytes would otherwise be rebuilt in the node's process, holding the interpreter again.
"""
from __future__ import annotations

import dataclasses
import functools
import json
import os
import pickle
import signal
import struct
import subprocess
import sys
import threading
import time
from typing import BinaryIO, Callable, List, Mapping, Optional, Sequence, Tuple

from dmp_glde_ros.core.model import model as model_io
from dmp_glde_ros.core.model.model import Model

__all__ = ['enclave_of', 'ModelListener', 'PARSER_POLL_PERIOD', 'RESTART_PERIOD',
           'TRAINING_ENTRY_CHARS', 'parse_model_message']

PARSER_POLL_PERIOD = 0.05
RESTART_PERIOD = 5.0  # s: the least time between two starts of the listener
TRAINING_ENTRY_CHARS = 64 * 1024
WORKER_NICENESS = 10  # the listener's nice increment: the control loop preempts a parse

# glibc's malloc raises its mmap threshold after a large block is freed (up to 32 MiB), so the
# next message's 16 MiB buffers would come from a heap that does not shrink: keeping them
# mmapped gives each one back as it is freed, and the listener's peak memory stays one
# message deep.
LISTENER_MALLOC = {'MALLOC_MMAP_THRESHOLD_': '131072'}
Result = Tuple[Optional[Model], str]  # the checked model, or None and why it was refused
_LENGTH = struct.Struct('<Q')


def _longer_than(value, limit: int) -> bool:
    """Return whether ``value`` (parsed JSON) takes more than ``limit`` characters as JSON."""
    budget = [limit]

    def spend(item) -> bool:  # False once the budget is spent (stops the walk early)
        if isinstance(item, dict):
            budget[0] -= 2
            for key, inner in item.items():
                budget[0] -= len(str(key)) + 4
                if budget[0] < 0 or not spend(inner):
                    return False
        elif isinstance(item, (list, tuple)):
            budget[0] -= 2
            for inner in item:
                if budget[0] < 0 or not spend(inner):
                    return False
        else:
            budget[0] -= len(json.dumps(item)) + 2
        return budget[0] >= 0

    return not spend(value)


def _lean(model: Model) -> Model:
    """Return ``model`` without training-record entries longer than TRAINING_ENTRY_CHARS."""
    # Measured by a walk that stops at the limit: a padded entry is never serialized again.
    kept = {key: value for key, value in model.training.items()
            if not _longer_than(value, TRAINING_ENTRY_CHARS)}
    if len(kept) == len(model.training):
        return model
    return dataclasses.replace(model, training=kept)


def parse_model_message(raw: bytes, check: Callable[[Model], None]) -> Result:
    """Return (model, '') for a serialized std_msgs/String model message, or (None, why)."""
    from rclpy.serialization import deserialize_message
    from std_msgs.msg import String

    try:
        text = deserialize_message(raw, String).data
    except Exception as exc:  # noqa: B902 - whatever the bytes, a reason, never a crash
        return None, f'cannot deserialize the message: {type(exc).__name__}'
    try:
        model = model_io.loads(text)
        del text  # the model is built: its 16 MiB of text need not wait for the checks
        check(model)
    except ValueError as exc:
        return None, str(exc)
    return _lean(model), ''


def _send(pipe: BinaryIO, data: bytes) -> None:
    pipe.write(_LENGTH.pack(len(data)))
    pipe.write(data)
    pipe.flush()


def _receive(pipe: BinaryIO) -> bytes:
    head = pipe.read(_LENGTH.size)
    if len(head) != _LENGTH.size:
        raise EOFError('the model listener closed its pipe')
    data = pipe.read(_LENGTH.unpack(head)[0])
    if len(data) != _LENGTH.unpack(head)[0]:
        raise EOFError('the model listener closed its pipe')
    return data


def enclave_of(argv: Sequence[str]) -> str:
    """Return the SROS2 enclave that ``argv``'s ``--ros-args`` name (``--enclave``/``-e``)."""
    args = list(argv)
    if '--ros-args' not in args:
        return ''
    ros = args[args.index('--ros-args') + 1:]
    for i, arg in enumerate(ros[:-1]):
        if arg == '--':
            break
        if arg in ('--enclave', '-e'):
            return ros[i + 1]
    return ''


class ModelListener:
    """
    The model topic's messages, parsed and checked in the listener process, in order.

    Parameters
    ----------
    topic
        The model topic, fully resolved (the node's namespace and remappings applied).
    node_name, namespace
        The executor's; the listener is ``_<node_name>_model_listener`` in ``namespace``.
    bounds
        The executor's absolute motion bounds (``model_checks.check_movement``'s ``bounds``).
    enclave
        The executor's SROS2 enclave (``--ros-args --enclave``), if it was given one: the
        listener runs in it ('' : none given; the environment's security settings apply).

    """

    def __init__(self, topic: str, node_name: str, namespace: str,
                 bounds: Mapping[str, Sequence[float]], enclave: str = '') -> None:
        self._cmd = [sys.executable, '-c', f'from {__name__} import main; main()',
                     json.dumps({'topic': topic, 'node_name': f'_{node_name}_model_listener',
                                 'namespace': namespace or '/', 'enclave': enclave,
                                 'bounds': {k: list(v) for k, v in bounds.items()}})]
        self._lock = threading.Lock()
        self._results: List[Result] = []
        self._closed = False
        self._worker: Optional[subprocess.Popen] = None
        self._started_at = -RESTART_PERIOD
        self.starts = 0  # listener processes started
        self.parsed = 0  # messages answered
        self.error = ''  # how the last listener ended, if it died

    def ensure_running(self) -> None:
        """Start the listener if none runs (at most once per RESTART_PERIOD)."""
        with self._lock:
            if self._closed or (self._worker is not None and self._worker.poll() is None):
                return
            if self._worker is not None and not self.error:
                self.error = f'the model listener ended (exit {self._worker.returncode})'
            if time.monotonic() - self._started_at < RESTART_PERIOD:
                return
            self._started_at = time.monotonic()
            try:
                worker = subprocess.Popen(self._cmd, stdin=subprocess.PIPE,
                                          stdout=subprocess.PIPE,
                                          env=dict(os.environ, **LISTENER_MALLOC))
            except OSError as exc:
                self.error = f'cannot start the model listener: {exc}'
                return
            self._worker = worker
            self.starts += 1
        threading.Thread(target=self._read, args=(worker,), name='model_listener',
                         daemon=True).start()

    def _read(self, worker: subprocess.Popen) -> None:
        while True:
            try:
                result = pickle.loads(_receive(worker.stdout))
            except (OSError, EOFError, pickle.UnpicklingError, AttributeError,
                    ImportError, IndexError, TypeError, ValueError):
                return  # ended or broken: ensure_running sees it and starts a new one
            with self._lock:
                self._results.append(result)
                self.parsed += 1

    def results(self) -> List[Result]:
        """Return (and forget) the answers so far; start the listener if it is not running."""
        self.ensure_running()
        with self._lock:
            out, self._results = self._results, []
        return out

    def close(self) -> None:
        """Stop the listener (at node shutdown); a parse under way is abandoned."""
        with self._lock:
            self._closed = True
            worker, self._worker = self._worker, None
        if worker is not None and worker.poll() is None:
            worker.terminate()
            try:
                worker.wait(timeout=2.0)
            except subprocess.TimeoutExpired:
                worker.kill()
                worker.wait()


def _lifeline() -> None:
    """End this process when the node's ends (its end of our stdin closes)."""
    try:
        while sys.stdin.buffer.read(65536):
            pass
    finally:
        os._exit(0)


def main(argv: Optional[Sequence[str]] = None) -> None:
    """
    Entry point of the listener process (stdout: answers; stdin: the lifeline).

    ``argv[1]`` (default: ``sys.argv``) is one JSON object: ``topic``, ``node_name``,
    ``namespace``, ``enclave`` and ``bounds``, as `ModelListener` writes it.
    """
    args = json.loads(list(sys.argv if argv is None else argv)[1])
    # A Ctrl-C in the terminal reaches the whole process group: the node ends us.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # The answers get the pipe; anything else printed goes to stderr, never into the pipe.
    answers = os.fdopen(os.dup(1), 'wb')
    os.dup2(2, 1)
    threading.Thread(target=_lifeline, daemon=True).start()

    from dmp_glde_ros.nodes import qos
    from dmp_glde_ros.nodes.executor.model_checks import check_movement
    import rclpy
    from rclpy.executors import ExternalShutdownException
    from rclpy.signals import SignalHandlerOptions
    from std_msgs.msg import String

    check = functools.partial(check_movement, bounds=args['bounds'])
    lock = threading.Lock()

    def on_message(raw: bytes) -> None:
        result = parse_model_message(raw, check)
        with lock:
            _send(answers, pickle.dumps(result))

    ros_args = ['--ros-args', '--enclave', args['enclave']] if args['enclave'] else []
    rclpy.init(args=[sys.argv[0], *ros_args], signal_handler_options=SignalHandlerOptions.NO)
    node = rclpy.create_node(args['node_name'], namespace=args['namespace'],
                             start_parameter_services=False)
    node.create_subscription(String, args['topic'], on_message, qos.LATCHED, raw=True)
    try:  # background work from here: the node's control loop, on the same cores, goes first
        os.nice(WORKER_NICENESS)
    except OSError:
        pass
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException, BrokenPipeError):
        pass
    finally:
        os._exit(0)
