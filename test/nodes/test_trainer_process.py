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
The ``trainer`` console script as a process: kill -9 while recording, SIGINT/SIGTERM, --help.

What docs/training.md promises for the trainer: a recording killed with SIGKILL loses at most
what arrived in its last second and is recovered into a readable bag at the next start;
SIGINT and SIGTERM end the node with code 0 and no traceback at any moment (idle, during a
``~/train``, during a recording, which is then closed into its bag); ``--help`` prints the
parameters and exits 0 without starting ROS.
"""
from __future__ import annotations

import json
import os
from pathlib import Path
import random
import signal
import subprocess
import sys
import threading
import time
from typing import List

from dmp_glde_ros.nodes.qos import RELIABLE
from harness.data import JOINT_BAG
from harness.process import assert_clean_exit, installed, NodeProcess
from harness.ros import wait_for, wait_future
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rosbags.rosbag2 import Reader
from rosbags.typesys import get_typestore, Stores
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger

EXE = Path(sys.executable).with_name('trainer')
pytestmark = pytest.mark.skipif(not EXE.exists(), reason=f'console script {EXE} not installed')
TOPIC = '/joint_states'  # the sample bag's topic: the same parameters record and train
FAST = ['-p', 'n_updates:=3', '-p', 'n_samples:=4', '-p', 'report:=false']


class TrainerProcess(NodeProcess):
    """
    The installed trainer as a subprocess, with the sample bag and fast optimizer settings.

    Each process gets its own namespace: a killed process stays in the graph for a while, and
    a client must not send its request to that one.
    """

    count = 0

    def __init__(self, folder: Path, *extra: str, umask: int = 0o022) -> None:
        TrainerProcess.count += 1
        self.ns = f'/run{TrainerProcess.count}'
        super().__init__(
            [EXE, '--ros-args', '-r', f'__ns:={self.ns}',
             '-p', f'bag_paths:=[{JOINT_BAG}]', '-p', f'topic:={TOPIC}',
             '-p', f'model_path:={folder / "model.json"}', '-p', f'record_dir:={folder}',
             *FAST, *extra], cwd=folder, umask=umask)

    def wait_ready(self, timeout: float = 30.0) -> None:
        self.wait_output('ready: call ~/train', timeout)


class Client:
    """A client node on its own Context: Trigger calls, a publisher, ~/progress events."""

    def __init__(self) -> None:
        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node('trainer_process_client', context=self.ctx)
        self.events: List[dict] = []
        self.ns = ''
        self.publisher = self.node.create_publisher(JointState, TOPIC, RELIABLE)
        self.executor = SingleThreadedExecutor(context=self.ctx)
        self.executor.add_node(self.node)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def use(self, trainer: TrainerProcess) -> None:
        """Talk to ``trainer`` (its namespace) from now on; collect its ~/progress events."""
        self.ns = trainer.ns
        self.events = []
        events = self.events
        self.node.create_subscription(String, f'{self.ns}/trainer/progress',
                                      lambda m: events.append(json.loads(m.data)), RELIABLE)

    def call_async(self, service: str):
        name = f'{self.ns}/trainer/{service}'
        client = self.node.create_client(Trigger, name)
        assert client.wait_for_service(timeout_sec=20.0), f'{name} not available'
        return client.call_async(Trigger.Request())

    def call(self, service: str, timeout: float = 60.0) -> Trigger.Response:
        return wait_future(self.call_async(service), timeout, f'~/{service} reply')

    def close(self) -> None:
        self.executor.shutdown(timeout_sec=2.0)
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


class Streamer:
    """Publish JointStates 0, 1, 2, ... (position[0] = index) at about 200 Hz on a thread."""

    def __init__(self, publisher, period: float = 0.005) -> None:
        self.publisher = publisher
        self.period = period
        self.sent = 0
        self.started = time.monotonic()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            msg = JointState(name=['a', 'b'], position=[float(self.sent), 0.0])
            msg.header.stamp.sec, msg.header.stamp.nanosec = 3000 + self.sent // 200, \
                (self.sent % 200) * 5_000_000
            self.publisher.publish(msg)
            self.sent += 1
            self._stop.wait(self.period)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()


@pytest.fixture
def client():
    c = Client()
    yield c
    c.close()


def _bag_positions(path: Path) -> List[float]:
    store = get_typestore(Stores.ROS2_JAZZY)
    with Reader(path) as reader:
        return [float(store.deserialize_cdr(raw, conn.msgtype).position[0])
                for conn, _, raw in reader.messages()]


def _start_recording(client: Client, folder: Path, *extra: str, umask: int = 0o022,
                     period: float = 0.005):
    trainer = TrainerProcess(folder, *extra, umask=umask)
    trainer.wait_ready()
    client.use(trainer)
    reply = client.call('record_start')
    assert reply.success, reply.message
    wait_for(lambda: client.publisher.get_subscription_count() > 0, 20.0,
             'the recorder to subscribe')
    return trainer, Streamer(client.publisher, period)


def test_recording_keeps_every_message_of_a_fast_stream_while_a_training_runs(client, tmp_path):
    """
    A stream at up to 1 kHz for ~3 s, with a ~/train running in the middle: the bag has them all.

    rclpy 7.1's MultiThreadedExecutor, which the trainer used, kept 31 of ~2500 messages.
    """
    trainer, stream = _start_recording(client, tmp_path, period=0.001)
    try:
        wait_for(lambda: time.monotonic() - stream.started > 1.0, 20.0, '1 s of publishing')
        reply = client.call('train')  # the training runs beside the recording
        assert reply.success, reply.message
        wait_for(lambda: time.monotonic() - stream.started > 3.0, 20.0, '3 s of publishing')
    finally:
        stream.stop()
    sent = stream.sent
    elapsed = time.monotonic() - stream.started
    try:
        # The stream is over: wait for the recorder's word that it has taken them all.
        wait_for(lambda: any(e.get('stage') == 'recording' and e['messages'] >= sent
                             for e in client.events), 20.0,
                 f'{sent} messages reported on ~/progress (last: '
                 f'{[e for e in client.events if e.get("stage") == "recording"][-1:]})')
        reply = client.call('record_stop')
        assert reply.success, reply.message
    finally:
        code = trainer.stop(signal.SIGINT)
    assert_clean_exit(trainer, code)
    print(f'recorded {sent} messages sent at {sent / elapsed:.0f} Hz')
    assert sent / elapsed > 200.0  # a fast stream, even on a loaded machine
    bags = [p for p in tmp_path.iterdir() if p.name.startswith('demo_')]
    assert len(bags) == 1
    assert _bag_positions(bags[0]) == [float(k) for k in range(sent)]


@pytest.mark.parametrize('storage', ['sqlite3', 'mcap'])
def test_kill_9_while_recording_loses_at_most_the_last_second(client, tmp_path, storage):
    trainer, stream = _start_recording(client, tmp_path, '-p', f'record_storage:={storage}',
                                       umask=0o027)
    try:
        # Publish for more than 1.5 s, then wait for the recorder's own word that what it had
        # received a second ago is on the disk: every flush reports it on ~/progress.
        wait_for(lambda: time.monotonic() - stream.started > 1.6, 20.0, '1.6 s of publishing')
        sent_at_1_5 = stream.sent
        mark = len(client.events)
        saved = wait_for(lambda: next((e['saved'] for e in client.events[mark:]
                                       if e.get('stage') == 'recording'
                                       and e['saved'] >= sent_at_1_5 * 0.5), None),
                         20.0, 'a flush reported on ~/progress')
        assert trainer.stop(signal.SIGKILL) == -signal.SIGKILL
    finally:
        stream.stop()
        trainer.kill()
    staging = [p for p in tmp_path.iterdir() if p.name.startswith('.')]
    assert staging, 'the killed recorder left no journal'
    assert not [p for p in tmp_path.iterdir() if p.name.startswith('demo_')]
    restarted = TrainerProcess(tmp_path, umask=0o027)
    try:
        restarted.wait_ready()
        client.use(restarted)
        assert 'recovered an interrupted recording' in restarted.output, restarted.output
        bags = [p for p in tmp_path.iterdir() if p.name.startswith('demo_')]
        assert len(bags) == 1
        assert not [p for p in tmp_path.iterdir() if p.name.startswith('.')]
        positions = _bag_positions(bags[0])
        assert len(positions) >= saved, (len(positions), saved)
        assert positions == sorted(positions) and len(set(positions)) == len(positions)
        assert positions[-1] < stream.sent
        for f in bags[0].iterdir():  # the bag's files have the recorder's umask permissions
            assert f.stat().st_mode & 0o777 == 0o640, (f, oct(f.stat().st_mode))
        # The first ~/train reply names the recovery too.
        reply = client.call('train')
        assert reply.success, reply.message
        assert 'at start-up: recovered an interrupted recording' in reply.message
        assert str(bags[0]) in reply.message
        assert 'at start-up' not in client.call('train').message
    finally:
        code = restarted.stop(signal.SIGINT)
    assert_clean_exit(restarted, code)


def test_sigint_and_sigterm_stop_the_trainer_cleanly_at_any_moment(client, tmp_path):
    rng = random.Random(11)
    moments = ['idle', 'train', 'recording', 'idle', 'train', 'recording', 'train', 'recording']
    for i, moment in enumerate(moments):
        sig = (signal.SIGINT, signal.SIGTERM)[i % 2]
        folder = tmp_path / f'run{i}'
        folder.mkdir()
        stream = None
        if moment == 'recording':
            trainer, stream = _start_recording(client, folder)
            wait_for(lambda: stream.sent > 20, 10.0, 'messages published')
        else:
            # A long training: the signal surely lands while it runs.
            trainer = TrainerProcess(folder, '-p', 'n_updates:=1000', '-p', 'n_samples:=60')
            trainer.wait_ready()
            client.use(trainer)
            if moment == 'train':
                mark = len(client.events)
                pending = client.call_async('train')
                wait_for(lambda: any('update' in e for e in client.events[mark:]), 30.0,
                         'the training to run')
                assert not pending.done()
        time.sleep(rng.uniform(0.0, 0.3))  # a random moment within that phase
        try:
            code = trainer.stop(sig, timeout=10.0)
        finally:
            if stream is not None:
                stream.stop()
        what = f'run {i}: {signal.Signals(sig).name} while {moment}'
        assert code == 0, f'{what}: exit code {code}\n{trainer.output}'
        assert 'Traceback' not in trainer.output, f'{what}\n{trainer.output}'
        if moment == 'idle':  # nothing ran: nothing to warn about (it said a training ran)
            assert 'a training still runs' not in trainer.output, f'{what}\n{trainer.output}'
        if moment == 'recording':  # closed into its bag at shutdown, nothing left behind
            bags = [p for p in folder.iterdir() if p.name.startswith('demo_')]
            assert len(bags) == 1, (what, list(folder.iterdir()))
            assert len(_bag_positions(bags[0])) > 0
            assert not [p for p in folder.iterdir() if p.name.startswith('.')], what
            assert 'closed the recording' in trainer.output


@pytest.mark.parametrize('exe', ['trainer', 'executor', 'mock_robot'])
def test_help_prints_the_parameters_and_exits_without_ros(exe):
    from dmp_glde_ros.nodes import mock_robot
    from dmp_glde_ros.nodes.executor import params as executor_params
    from dmp_glde_ros.nodes.trainer import params as trainer_params

    schema = {'trainer': trainer_params.SCHEMA, 'executor': executor_params.SCHEMA,
              'mock_robot': mock_robot.SCHEMA}[exe]
    path = Path(sys.executable).with_name(exe)
    result = subprocess.run([str(path), '--help'], capture_output=True, text=True, timeout=60,
                            env=dict(os.environ, ROS_DOMAIN_ID='250'))
    assert result.returncode == 0, result.stderr
    assert result.stdout.startswith(f'usage: {exe}')
    # It says where the node's services and topics are documented: its page in docs/.
    page = {'trainer': 'docs/training.md', 'executor': 'docs/executor.md',
            'mock_robot': 'docs/robots.md'}[exe]
    assert page in result.stdout, result.stdout
    assert 'runtime' in result.stdout
    assert result.stderr == ''  # no node started: nothing logged
    for spec in schema:
        assert f'  {spec.name} ' in result.stdout, spec.name


def test_executor_says_at_start_up_that_it_has_no_model_yet(tmp_path):
    executor = NodeProcess([installed('executor')], cwd=tmp_path)
    try:
        executor.wait_output('no model yet')
    finally:
        code = executor.stop(signal.SIGINT)
    assert_clean_exit(executor, code)
