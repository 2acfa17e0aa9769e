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
How every node process starts and stops (``dmp_glde_ros.nodes.runner.run_node``).

What the README promises for ``trainer``, ``executor`` and ``mock_robot``: SIGINT and SIGTERM
end the process with code 0 and no traceback at any moment, start-up included, and the
shutdown runs in order: the node is destroyed while its context is still valid, then the
context is shut down. These tests run a small node under `run_node` in a child process and
signal it at chosen points: the node says (on stdout) what it saw at each step.
"""
from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import threading
from typing import List

from harness.ros import wait_for
import pytest

# The child: a node whose construction and destruction report on stdout what they see.
CHILD = textwrap.dedent("""
    import os, signal, sys, time
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from std_msgs.msg import String
    from dmp_glde_ros.nodes.runner import run_node, spin_until_shutdown

    MODE = sys.argv[1]

    def say(*words):
        print(*words, flush=True)

    class Probe(Node):
        def __init__(self):
            super().__init__('runner_probe')
            self.create_publisher(String, 'a', 10)
            if MODE == 'signal_in_construction':
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(0.5)  # rclpy's own handler shut the context down in here
                self.create_publisher(String, 'b', 10)
            self.create_timer(0.05, lambda: None)
            say('built', 'ok' if self.context.ok() else 'down')

        def destroy_node(self):
            say('destroying', 'ok' if self.context.ok() else 'down')
            if MODE == 'slow_destroy':
                time.sleep(60.0)
            super().destroy_node()

    def spin(node):
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        say('spinning')
        spin_until_shutdown(executor)

    code = run_node('runner_probe', Probe, spin, ['runner_probe'])
    restored = (signal.getsignal(signal.SIGINT) is signal.default_int_handler and
                signal.getsignal(signal.SIGTERM) is signal.SIG_DFL)
    say('returned', code, 'handlers restored' if restored else 'handlers NOT restored')
    sys.exit(code)
""")


class Child:
    """The probe node in a process of its own, its stdout read line by line."""

    def __init__(self, mode: str) -> None:
        self.proc = subprocess.Popen([sys.executable, '-c', CHILD, mode],
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True)
        self.lines: List[str] = []
        self._reader = threading.Thread(target=lambda: self.lines.extend(self.proc.stdout),
                                        daemon=True)
        self._reader.start()

    def wait_line(self, start: str, timeout: float = 30.0) -> str:
        wait_for(lambda: self.line(start), timeout, f'a line starting {start!r}: '
                 f'{self.lines}')
        return self.line(start)

    def line(self, start: str) -> str:
        return next((ln.strip() for ln in self.lines if ln.startswith(start)), '')

    def finish(self, timeout: float = 15.0) -> int:
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            pytest.fail(f'the process did not stop in {timeout} s: {self.lines}')
        self._reader.join(5.0)
        return code


def assert_clean_exit(child: Child, code: int) -> None:
    output = ''.join(child.lines)
    assert code == 0, output
    assert 'Traceback' not in output, output
    assert child.line('returned') == 'returned 0 handlers restored', output


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_signal_while_spinning_destroys_the_node_before_the_context_goes_down(sig):
    child = Child('plain')
    try:
        child.wait_line('spinning')
        assert child.line('built') == 'built ok'
    finally:
        child.proc.send_signal(sig)
        code = child.finish()
    assert child.line('destroying') == 'destroying ok', child.lines
    assert_clean_exit(child, code)


def test_a_signal_during_start_up_lets_the_node_finish_building_then_stops_it():
    child = Child('signal_in_construction')  # SIGINTs itself half way through __init__
    code = child.finish()
    assert child.line('built') == 'built ok', child.lines
    assert not child.line('spinning'), 'the node spun after a stop signal'
    assert child.line('destroying') == 'destroying ok', child.lines
    assert_clean_exit(child, code)


def test_a_second_signal_leaves_a_shutdown_that_hangs():
    child = Child('slow_destroy')  # destroy_node sleeps for a minute
    try:
        child.wait_line('spinning')
    finally:
        child.proc.send_signal(signal.SIGINT)
    child.wait_line('destroying')
    child.proc.send_signal(signal.SIGINT)
    code = child.finish(timeout=15.0)  # far less than the minute destroy_node would take
    assert_clean_exit(child, code)
