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
The node executables' entry point: stop signals are ours from the first instruction that runs.

``executor``, ``trainer``, ``mock_robot`` and ``sim_robot`` are small bash launchers
(``dmp_glde_ros/nodes/launchers/``, installed beside the console scripts) whose interpreter line
is ``/usr/bin/env -S --block-signal=INT,TERM /bin/bash``: the kernel runs ``env`` first, which
blocks both signals and runs the launcher, which executes ``dmp-glde-node <node>``. A process's
signal mask survives ``exec`` and a blocked signal waits instead of acting, so Python's own
start-up (its ``site`` import and ``.pth`` hooks, and the second interpreter the ROS wheels'
bootstrap hook re-executes: 0.1-0.5 s, in which a SIGINT gave a ``KeyboardInterrupt`` traceback
and a SIGTERM killed the process) runs with both signals held. `main` (the console script
``dmp-glde-node``) imports nothing but the standard library, installs `StopRequest` for both
signals, and only then unblocks them: a stop that came meanwhile is delivered to it, and the
process exits 0 before ROS starts (``runner.run_node`` takes the same request over, so one
arriving later is seen by the spin loop). What remains outside our hands is the kernel's
``exec`` of ``env`` and env's first instructions (well under a millisecond; no program can
handle a signal before its first instruction runs). Once the node's ``main`` has returned, the
exit code is decided and stop signals are ignored while the interpreter finishes (its own
shutdown would otherwise restore the default action, and a late SIGTERM turned an exit 0 into
-15).
"""
from __future__ import annotations

import importlib
import signal
import sys
import threading
from typing import Optional, Sequence

STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)
NODES = ('executor', 'trainer', 'mock_robot', 'sim_robot')  # dmp_glde_ros.nodes.<name>.main


class StopRequest:
    """
    What SIGINT and SIGTERM do in a node process.

    The first sets the request (the spin loop leaves, or the node is never started); while
    ``escalate`` is set (inside ``runner.run_node``) a second raises ``KeyboardInterrupt``:
    leave now, e.g. while the shutdown awaits a training. Outside it (imports, interpreter
    exit) every signal only sets the request: no exception can cut into an import.

    Python runs the handler in the main thread between bytecodes, so a signal never cuts
    into an ``rcl`` call the main thread is making (rclpy's own handlers do).
    """

    def __init__(self) -> None:
        self.signum: Optional[int] = None
        self.escalate = False
        self._event = threading.Event()

    def __call__(self, signum: int, frame=None) -> None:
        if self._event.is_set():
            if self.escalate:
                raise KeyboardInterrupt
            return
        self.signum = signum
        self._event.set()

    def is_set(self) -> bool:
        """Return whether a stop signal has arrived."""
        return self._event.is_set()


_installed: Optional[StopRequest] = None


def stop_signal_state(pid: int) -> str:
    """
    Return what process ``pid`` does with SIGTERM now, read from ``/proc/<pid>/status``.

    ``'default'`` (it would die: the kernel is still executing the launcher, or the process is
    no node of ours), ``'blocked'`` (the launcher holds it: Python is starting), ``'caught'``
    (the node's handler is in) or ``'gone'``. From ``'blocked'``
    on, a stop signal ends a node with exit 0.
    """
    bit = 1 << (signal.SIGTERM - 1)
    masks = {}
    try:
        with open(f'/proc/{pid}/status') as status:
            for line in status:
                key, _, value = line.partition(':')
                if key in ('SigBlk', 'SigCgt'):
                    masks[key] = int(value.split()[0], 16)
    except (OSError, ValueError, IndexError):
        return 'gone'
    if len(masks) < 2:
        return 'gone'
    if masks['SigCgt'] & bit:
        return 'caught'
    return 'blocked' if masks['SigBlk'] & bit else 'default'


def installed() -> Optional[StopRequest]:
    """Return the request an entry point of this module installed, or None (tests, scripts)."""
    return _installed


def install() -> StopRequest:
    """
    Handle SIGINT and SIGTERM with one `StopRequest` from now on (main thread only).

    Then unblock both: the launchers start the interpreter with them blocked, and one that
    arrived during its start-up is delivered now, to the request.
    """
    global _installed
    if _installed is None:
        stop = StopRequest()
        for sig in STOP_SIGNALS:
            signal.signal(sig, stop)
        _installed = stop
    signal.pthread_sigmask(signal.SIG_UNBLOCK, STOP_SIGNALS)
    return _installed


def main(argv: Optional[Sequence[str]] = None) -> int:
    """
    Run the node named by ``argv[1]`` (console script ``dmp-glde-node``, the launchers' half).

    ``dmp-glde-node executor --ros-args ...`` runs the ``executor`` node with the rest of the
    arguments, ``sys.argv[0]`` naming the node's launcher (as ``ros2 run`` would start it).
    """
    stop = install()  # first: a stop from here on is remembered, never a traceback
    argv = list(sys.argv if argv is None else argv)
    if len(argv) < 2 or argv[1] not in NODES:
        print(f'usage: dmp-glde-node {{{",".join(NODES)}}} [--ros-args ...]\n'
              f'(the launchers executor, trainer, mock_robot and sim_robot run it)',
              file=sys.stderr)
        return 2
    name = argv[1]
    launcher = argv[0].rsplit('/', 1)[0] + '/' + name if '/' in argv[0] else name
    sys.argv = [launcher, *argv[2:]]
    try:
        node_main = importlib.import_module(f'dmp_glde_ros.nodes.{name}').main
        if stop.is_set():  # stopped while importing: nothing of ROS exists yet
            return 0
        return node_main()
    finally:
        # The exit code is decided. The interpreter's exit resets handlers it holds to the
        # default (a signal then kills the process, -2 or -15), but leaves ignored ones alone.
        for sig in STOP_SIGNALS:
            signal.signal(sig, signal.SIG_IGN)
