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
A stop signal at any moment of a node's start-up ends it cleanly: exit 0, no traceback.

Each installed node (``executor``, ``trainer``, ``mock_robot``) is started and sent SIGINT or
SIGTERM (alternating) at a random moment in the first 3 s after the spawn: while Python starts
(its ``site`` import and the ROS wheels' re-executed interpreter), imports rclpy and numpy,
initializes ROS, builds the node or spins. Three processes run at a time. The launchers hold
both signals from env's first instructions on (``dmp_glde_ros.nodes.start``); a moment drawn
before those (under a millisecond after the exec, where no program can catch anything) is taken
when the process holds them, which the test awaits (and checks: Python must start with them
blocked). ``bench/signal_cycles.py --random 3`` runs the same 100 times per node, with no such
wait.
"""
from concurrent.futures import ThreadPoolExecutor
import random
import signal
import time
from typing import Tuple

from dmp_glde_ros.nodes.start import stop_signal_state
from harness.process import installed, NodeProcess
import pytest

NODES = {'executor': [], 'trainer': [],
         'mock_robot': ['--ros-args', '-p', 'joint_names:=[joint1, joint2]']}
CYCLES = 8  # per node
WINDOW_S = 3.0


def held(proc: NodeProcess, timeout: float = 20.0) -> Tuple[float, str]:
    """
    Await the first moment process ``proc`` does anything with SIGTERM but die of it.

    Returns that moment (monotonic s) and the state then: ``'blocked'`` when a launcher holds
    the signals while Python starts; ``'caught'`` when the first thing seen is a handler.
    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        state = stop_signal_state(proc.proc.pid)
        if state in ('blocked', 'caught'):
            return time.monotonic(), state
        if state == 'gone' or not proc.alive():
            raise AssertionError(f'{proc.name} ended before it held SIGTERM:\n{proc.output}')
        time.sleep(0)  # a busy wait that yields: the launcher's env needs well under 1 ms
    raise AssertionError(f'{proc.name}: SIGTERM neither blocked nor caught after {timeout} s')


def one_cycle(name: str, delay: float, sig: int) -> str:
    """Start ``name``, signal it ``delay`` s after the spawn; '' or what failed."""
    spawned = time.monotonic()
    proc = NodeProcess([installed(name), *NODES[name]])
    try:
        first, state = held(proc)
        if state != 'blocked':
            return f'{name}: Python started with SIGTERM unblocked (first seen {state!r})'
        stopped = proc.wait_exit(max(0.0, spawned + delay - time.monotonic()))
        if stopped is not None:
            return f'{name} exited by itself ({stopped}) before the signal:\n{proc.output}'
        proc.send(sig)
        code = proc.wait_exit(30.0)
    finally:
        proc.kill()
    what = f'{name}: {signal.Signals(sig).name} {delay:.3f} s after the spawn'
    if code != 0 or 'Traceback' in proc.output:
        return f'{what}: exit {code}\n{proc.output[-1500:]}'
    return ''


@pytest.mark.skipif(not hasattr(signal, 'SIGTERM'), reason='POSIX signals')
def test_a_stop_signal_at_a_random_moment_of_start_up_exits_cleanly():
    rng = random.Random(20261222)
    cycles = [(name, rng.uniform(0.0, WINDOW_S), (signal.SIGINT, signal.SIGTERM)[i % 2])
              for name in NODES for i in range(CYCLES)]
    # The first moments too: in the launcher, during the interpreter's own start-up.
    cycles += [(name, delay, sig) for name in NODES
               for delay, sig in ((0.0, signal.SIGTERM), (0.05, signal.SIGINT))]
    rng.shuffle(cycles)
    with ThreadPoolExecutor(max_workers=3) as pool:
        problems = [p for p in pool.map(lambda c: one_cycle(*c), cycles) if p]
    assert not problems, f'{len(problems)} of {len(cycles)} stops were not clean:\n' + \
        '\n'.join(problems[:3])


def test_a_started_node_catches_stop_signals_and_holds_none():
    """The launcher's block ends where the node's handlers begin: nothing stays blocked."""
    proc = NodeProcess([installed('mock_robot'), *NODES['mock_robot']])
    try:
        proc.wait_output('publishing', 60.0)
        with open(f'/proc/{proc.proc.pid}/status') as status:
            blocked = next(int(ln.split()[1], 16) for ln in status if ln.startswith('SigBlk'))
        assert stop_signal_state(proc.proc.pid) == 'caught', proc.output
        assert not blocked & (1 << (signal.SIGINT - 1) | 1 << (signal.SIGTERM - 1)), \
            'the node left stop signals blocked'
        proc.send(signal.SIGTERM)
        assert proc.wait_exit(30.0) == 0, proc.output
    finally:
        proc.kill()
