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

What docs/executor.md ("Signals on rclpy 7.1") promises for ``trainer``, ``executor`` and
``mock_robot``: SIGINT and SIGTERM end the process with code 0 and no traceback at any moment,
start-up included, and the shutdown runs in order: the node is destroyed while its context is
still valid, then the context is shut down. These tests run a small node under `run_node` in a
child process and signal it at chosen points: the node says (on stdout) what it saw at each
step.
"""
from __future__ import annotations

import signal
import sys
import textwrap

from harness.process import assert_clean_exit, NodeProcess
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

    before = (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM))
    code = run_node('runner_probe', Probe, spin, ['runner_probe'])
    # As they were (a job started in the background of a script inherits SIGINT ignored).
    restored = (signal.getsignal(signal.SIGINT), signal.getsignal(signal.SIGTERM)) == before
    say('returned', code, 'handlers restored' if restored else 'handlers NOT restored')
    sys.exit(code)
""")


def child(mode: str) -> NodeProcess:
    """Start the probe node in a process of its own."""
    return NodeProcess([sys.executable, '-c', CHILD, mode])


def assert_stopped_in_order(probe: NodeProcess, code: int) -> None:
    assert probe.line('destroying') == 'destroying ok', probe.output
    assert_clean_exit(probe, code)
    assert probe.line('returned') == 'returned 0 handlers restored', probe.output


@pytest.mark.parametrize('sig', [signal.SIGINT, signal.SIGTERM], ids=['SIGINT', 'SIGTERM'])
def test_a_signal_while_spinning_destroys_the_node_before_the_context_goes_down(sig):
    probe = child('plain')
    try:
        probe.wait_output('spinning')
        assert probe.line('built') == 'built ok'
    finally:
        code = probe.stop(sig)
    assert_stopped_in_order(probe, code)


def test_a_signal_during_start_up_lets_the_node_finish_building_then_stops_it():
    probe = child('signal_in_construction')  # SIGINTs itself half way through __init__
    code = probe.wait_exit(15.0)
    if code is None:
        probe.kill()
        pytest.fail(f'the probe did not stop after its own SIGINT:\n{probe.output}')
    assert probe.line('built') == 'built ok', probe.output
    assert not probe.line('spinning'), 'the node spun after a stop signal'
    assert_stopped_in_order(probe, code)


def test_a_second_signal_leaves_a_shutdown_that_hangs():
    probe = child('slow_destroy')  # destroy_node sleeps for a minute
    try:
        probe.wait_output('spinning')
    finally:
        probe.send(signal.SIGINT)
    probe.wait_output('destroying')
    code = probe.stop(signal.SIGINT)  # far less than the minute destroy_node would take
    assert_clean_exit(probe, code)
    assert probe.line('returned') == 'returned 0 handlers restored', probe.output


# An entry point as the executables have: handlers first, then the heavy imports.
EARLY = textwrap.dedent("""
    import os, signal, sys
    from dmp_glde_ros.nodes import start
    stop = start.install()
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGTERM):  # during the imports below
        os.kill(os.getpid(), sig)
    from rclpy.node import Node
    from dmp_glde_ros.nodes.runner import run_node

    def build():
        print('built', flush=True)
        return Node('early_probe')

    print('imported', stop.is_set(), signal.Signals(stop.signum).name, flush=True)
    code = run_node('early_probe', build, lambda node: None, ['early_probe'])
    print('returned', code, flush=True)
    os.kill(os.getpid(), signal.SIGTERM)  # after run_node: it only sets the request
    sys.exit(code)
""")


def test_signals_during_the_imports_end_the_process_before_ros_starts():
    probe = NodeProcess([sys.executable, '-c', EARLY])
    code = probe.wait_exit(30.0)
    if code is None:
        probe.kill()
        pytest.fail(f'the probe did not stop:\n{probe.output}')
    assert_clean_exit(probe, code)
    assert probe.line('imported') == 'imported True SIGTERM', probe.output
    assert not probe.line('built'), 'the node was built after a stop signal'
    assert probe.line('returned') == 'returned 0', probe.output
