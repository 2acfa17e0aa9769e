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
Model messages parsed off the control path: `ModelParser`, a part of `ExecutorNode`.

A model message can be as large as ``MAX_MODEL_CHARS`` (16 MiB); parsing and checking one
holds the interpreter (``json.loads`` is one call that keeps the GIL throughout), so a thread
would still stall the tick. Messages above `INLINE_MODEL_BYTES` go, still serialized, to one
worker process (this module's `main`, started at the first one; not multiprocessing, whose
spawn re-imports the caller's main script); a thread of the node's process feeds it through
a pipe (pipe I/O releases the interpreter), and the node's executor thread takes the checked
model from `ModelParser.results`, polled every `PARSER_POLL_PERIOD`. At most one message is
parsed and one waits (a newer one replaces the waiting one), so a flood costs neither memory
nor time.

The model handed back keeps of its training record only entries up to
`TRAINING_ENTRY_CHARS` each (its checks read the demonstration peaks): a record padded to
megabytes would otherwise be rebuilt in the node's process, holding the GIL again.
"""
from __future__ import annotations

import dataclasses
import json
import os
import pickle
import struct
import subprocess
import sys
import threading
from typing import BinaryIO, Callable, List, Optional, Tuple

from dmp_glde_ros.core.model import model as model_io
from dmp_glde_ros.core.model.model import Model

__all__ = ['INLINE_MODEL_BYTES', 'ModelParser', 'PARSER_POLL_PERIOD', 'TRAINING_ENTRY_CHARS',
           'parse_model_message']

#: Model messages up to this size (serialized) are parsed in the callback (a few ms).
INLINE_MODEL_BYTES = 256 * 1024
#: How often the node takes the worker's results, s.
PARSER_POLL_PERIOD = 0.05
#: Training-record entries longer than this (as JSON) are not kept by the executor.
TRAINING_ENTRY_CHARS = 64 * 1024
WORKER_NICENESS = 10  # the worker's nice increment: the control loop preempts a parse

Result = Tuple[Optional[Model], str]  # the checked model, or None and why it was refused
_LENGTH = struct.Struct('<Q')


def _lean(model: Model) -> Model:
    """Return ``model`` without training-record entries longer than TRAINING_ENTRY_CHARS."""
    kept = {key: value for key, value in model.training.items()
            if len(json.dumps(value)) <= TRAINING_ENTRY_CHARS}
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
        raise EOFError('the model parser closed its pipe')
    data = pipe.read(_LENGTH.unpack(head)[0])
    if len(data) != _LENGTH.unpack(head)[0]:
        raise EOFError('the model parser closed its pipe')
    return data


def serve(source: BinaryIO, sink: BinaryIO) -> None:
    """Worker loop: parse each serialized message from ``source``, answer on ``sink``."""
    from dmp_glde_ros.nodes.executor.models import check_movement

    while True:
        try:
            raw = _receive(source)
        except EOFError:
            return
        _send(sink, pickle.dumps(parse_model_message(raw, check_movement)))


class ModelParser:
    """
    Parses model messages: small ones at once, large ones in a worker process, in order.

    Parameters
    ----------
    check
        Raises ValueError for a model that cannot be played (the checks that need its
        motion); the worker runs ``models.check_movement``, the same function.

    """

    def __init__(self, check: Callable[[Model], None]) -> None:
        self._check = check
        self._lock = threading.Condition()
        self._waiting: Optional[bytes] = None
        self._results: List[Result] = []
        self._closed = False
        self._thread: Optional[threading.Thread] = None
        self._worker: Optional[subprocess.Popen] = None
        self.parsed = 0  # messages parsed in the worker

    def take(self, raw: bytes) -> Optional[Result]:
        """Return the parse of a small message now; submit a large one (None: see results)."""
        if len(raw) <= INLINE_MODEL_BYTES:
            return parse_model_message(raw, self._check)
        with self._lock:
            self._waiting = raw  # a newer message replaces one not yet started
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name='model_parser',
                                                daemon=True)
                self._thread.start()
            self._lock.notify()
        return None

    def _run(self) -> None:
        while True:
            with self._lock:
                while self._waiting is None and not self._closed:
                    self._lock.wait()
                if self._closed:
                    return
                raw, self._waiting = self._waiting, None
            result = self._exchange(raw)
            with self._lock:
                self._results.append(result)
                self.parsed += 1

    def _exchange(self, raw: bytes) -> Result:
        try:
            if self._worker is None or self._worker.poll() is not None:
                self._worker = subprocess.Popen(
                    [sys.executable, '-c', f'from {__name__} import main; main()'],
                    stdin=subprocess.PIPE, stdout=subprocess.PIPE)
            _send(self._worker.stdin, raw)
            return pickle.loads(_receive(self._worker.stdout))
        except (OSError, EOFError, pickle.UnpicklingError) as exc:
            self._stop_worker()
            return None, f'the model parser failed: {type(exc).__name__}: {exc}'

    def results(self) -> List[Result]:
        """Return (and forget) the results of large messages parsed so far."""
        with self._lock:
            out, self._results = self._results, []
        return out

    def _stop_worker(self) -> None:
        worker, self._worker = self._worker, None
        if worker is not None and worker.poll() is None:
            worker.kill()
            worker.wait()

    def close(self) -> None:
        """Stop the worker (at node shutdown); a parse under way is abandoned."""
        with self._lock:
            self._closed = True
            self._waiting = None
            self._lock.notify()
        self._stop_worker()


def main() -> None:
    """Entry point of the worker process (stdin: messages, stdout: answers)."""
    # Parsing is background work: the node's control loop, on the same cores, goes first.
    try:
        os.nice(WORKER_NICENESS)
    except OSError:  # not permitted here: parse at the node's priority
        pass
    # The answers get the pipe; anything else printed goes to stderr, never into the pipe.
    answers = os.fdopen(os.dup(1), 'wb')
    os.dup2(2, 1)
    serve(sys.stdin.buffer, answers)
