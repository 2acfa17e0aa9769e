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
The trainer node with real rclpy: ~/train, the latched model, bad input, refusal, recording.

Each test owns a Context; the trainer and a client node each spin on a background thread
(the trainer on the SingleThreadedExecutor its executable uses), as in a running system.
"""
from __future__ import annotations

import json
from pathlib import Path
import shutil
import time

from dmp_glde_ros.core.model import model as model_io
from dmp_glde_ros.io import model_files
from dmp_glde_ros.io.bag_writer import BagRecorder
from dmp_glde_ros.io.demos import DemoOptions
from dmp_glde_ros.nodes import params
from dmp_glde_ros.nodes.qos import LATCHED, RELIABLE
from dmp_glde_ros.nodes.trainer import TrainerNode
from dmp_glde_ros.nodes.trainer.params import SCHEMA
from harness.data import CART_BAG, JOINT_BAG, JOINTS, REPO
from harness.ros import Graph, typed, wait_for, wait_future
import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import String

JOINT_BAG = str(JOINT_BAG)
CART_BAG = str(CART_BAG)
# Few optimizer updates: the tests check the node, not the optimizer.
FAST = {'n_updates': 3, 'n_samples': 4, 'report': False}


class TrainerGraph(Graph):
    """A trainer and a client node, each spinning on a background thread."""

    def __init__(self, tmp_path: Path, **overrides) -> None:
        super().__init__('trainer_test_client')
        values = dict(FAST, bag_paths=[JOINT_BAG], topic='/joint_states',
                      model_path=str(tmp_path / 'model.json'))
        values.update(overrides)
        self.trainer = self.add(TrainerNode(context=self.ctx,
                                            parameter_overrides=typed(SCHEMA, values)))
        self.progress = []
        self.client.create_subscription(String, '/trainer/progress',
                                        lambda m: self.progress.append(json.loads(m.data)),
                                        RELIABLE)
        self.start()

    def report_event(self, timeout: float = 60.0) -> dict:
        """Wait for the background report's ~/progress event (written or failed)."""
        return wait_for(lambda: next((e for e in self.progress if e.get('stage') in
                                      ('report_written', 'report_failed')), None), timeout,
                        'the training report event')

    def call_async(self, name: str):
        return self.trigger_async(f'/trainer/{name}')

    def call(self, name: str, timeout: float = 60.0):
        return self.trigger(f'/trainer/{name}', timeout)

    def configure(self, **values) -> None:
        results = self.trainer.set_parameters(typed(SCHEMA, values))
        assert all(r.successful for r in results), [r.reason for r in results]

    def latched_model(self, timeout: float = 10.0) -> str:
        """Return the model text a subscriber created now receives on /trainer/model."""
        got = []
        sub = self.client.create_subscription(String, '/trainer/model',
                                              lambda m: got.append(m.data), LATCHED)
        deadline = time.monotonic() + timeout
        while not got and time.monotonic() < deadline:
            time.sleep(0.02)
        self.client.destroy_subscription(sub)
        assert got, 'no model received on the latched topic'
        return got[-1]


@pytest.fixture
def graph(tmp_path):
    g = TrainerGraph(tmp_path)
    yield g
    g.close()


def test_train_on_sample_bag_writes_and_latches_the_same_model(graph, tmp_path):
    # The full default optimization (25 x 10): a few updates leave the LDS far from converged.
    graph.configure(report=True, n_updates=25, n_samples=10)
    reply = graph.call('train')
    assert reply.success, reply.message
    assert 'trained on 3 demonstration(s)' in reply.message
    assert str(tmp_path / 'model.json') in reply.message
    assert '\n' not in reply.message
    text = (tmp_path / 'model.json').read_text()
    assert graph.latched_model() == text  # a subscriber created after training gets it
    model = model_io.loads(text)
    assert model.space is model_io.Space.JOINT
    assert list(model.names) == JOINTS
    record = model.training
    assert len(record['demonstrations']) == 3
    assert all(d['bag'] == JOINT_BAG for d in record['demonstrations'])
    assert record['segments'] == [0, 1, 2]
    assert len(record['position_rmse']) == 3
    # Three different reaches (up to 1.3 rad) share one forcing term: a compromise (measured
    # 0.04-0.07 rad), but a broken pipeline (wrong tau, start or goal) is off by much more.
    assert max(record['position_rmse']) < 0.15
    assert record['optimization']['optimized'] is True
    assert ' -> ' in reply.message
    assert graph.report_event()['stage'] == 'report_written'
    assert (tmp_path / 'model.report.png').stat().st_size > 10_000


def test_cartesian_bag_and_segment_selection(graph, tmp_path):
    graph.configure(bag_paths=[CART_BAG], topic='/demo_pose', segments=[1], optimize_lds=False)
    reply = graph.call('train')
    assert reply.success, reply.message
    assert 'trained on 1 demonstration(s)' in reply.message
    model = model_files.load(tmp_path / 'model.json')
    assert model.space is model_io.Space.CARTESIAN
    assert model.frame_id == 'base_link'
    assert model.start_orientation is not None and model.goal_orientation is not None
    assert model.training['segments'] == [1]
    assert model.training['optimization'] == {'optimized': False}


def _short_bag(path: Path, n: int) -> str:
    with BagRecorder(path) as bag:
        bag.add_topic('/joint_states', 'sensor_msgs/msg/JointState')
        for i in range(n):
            msg = JointState(name=['a'], position=[0.1 * i])
            msg.header.stamp.sec = 1000
            msg.header.stamp.nanosec = i * 10_000_000
            bag.write('/joint_states', 1000 * 10**9 + i * 10_000_000, msg)
    return str(path)


def test_bad_configurations_and_bags_fail_clearly_then_training_works(graph, tmp_path):
    not_a_bag = tmp_path / 'notes.txt'
    not_a_bag.write_text('hello\n')
    empty_dir = tmp_path / 'empty'
    empty_dir.mkdir()
    corrupted = tmp_path / 'corrupted'
    shutil.copytree(JOINT_BAG, corrupted)
    db = corrupted / 'joint_demos.db3'
    db.write_bytes(db.read_bytes()[:3000])
    short = _short_bag(tmp_path / 'short', 5)
    cases = [
        ({'bag_paths': []}, 'bag_paths is empty'),
        ({'bag_paths': [str(tmp_path / 'missing')]}, 'does not exist'),
        ({'bag_paths': [str(not_a_bag)]}, 'is not a bag'),
        ({'bag_paths': [str(empty_dir)]}, 'not a bag'),
        ({'bag_paths': [str(corrupted)]}, 'corrupted'),
        ({'topic': '/absent'}, "topic '/absent' is not in bag"),
        ({'topic': '/chatter'}, 'cannot be a demonstration'),
        ({'bag_paths': [short], 'joint_names': []}, 'samples'),
        ({'joint_names': ['joint1', 'wrist_9']}, 'wrist_9'),
        ({'bag_paths': [CART_BAG], 'topic': '/tf', 'parent_frame': 'base_link',
          'child_frame': 'gripper_x', 'joint_names': []}, 'gripper_x'),
        ({'segments': [7]}, 'out of range'),
        ({'parent_frame': 'base_link'}, 'parent_frame and child_frame'),
        # The node's errors name its parameters, not dmp-glde's options.
        ({'bag_paths': [CART_BAG], 'topic': '', 'joint_names': []}, "needs parameter 'topic'"),
        ({'bag_paths': [CART_BAG], 'topic': '/tf', 'joint_names': []},
         "(parameter 'parent_frame', parameter 'child_frame')"),
        ({'bag_paths': [CART_BAG], 'topic': '/demo_pose'}, 'has no joints'),
    ]
    defaults = {'bag_paths': [JOINT_BAG], 'topic': '/joint_states', 'joint_names': JOINTS,
                'parent_frame': '', 'child_frame': '', 'segments': [0]}
    for values, expected in cases:
        graph.configure(**dict(defaults, **values))
        reply = graph.call('train')
        assert not reply.success, values
        assert expected in reply.message, (values, reply.message)
        assert 'Traceback' not in reply.message
        assert '--topic' not in reply.message and '--parent-frame' not in reply.message
    assert not (tmp_path / 'model.json').exists()
    # Invalid values never reach the node: the parameter change itself is refused.
    for name, value in (('formulation', 'dmp2000'), ('n_basis', 0), ('cost', 'jerk')):
        result = graph.trainer.set_parameters([Parameter(name, value=value)])[0]
        assert not result.successful and name in result.reason
    graph.configure(**defaults)
    reply = graph.call('train')
    assert reply.success, reply.message
    assert 'trained on 1 demonstration(s)' in reply.message


def test_second_train_while_one_runs_is_refused(graph):
    # Long enough (about a second) that the second call surely lands while the first runs.
    graph.configure(n_updates=200, n_samples=60)
    events = []
    graph.client.create_subscription(String, '/trainer/progress',
                                     lambda m: events.append(json.loads(m.data)), RELIABLE)
    wait_for(lambda: graph.trainer._progress_pub.get_subscription_count() > 0, 10.0,
             'the progress subscription to match')
    first = graph.call_async('train')
    deadline = time.monotonic() + 10.0
    while not events and time.monotonic() < deadline:
        time.sleep(0.005)
    assert events and not first.done()
    second = graph.call('train', timeout=10.0)  # answered while the first one runs
    assert not second.success
    assert 'still running' in second.message
    assert not first.done()
    reply = wait_future(first)
    assert reply.success, reply.message
    wait_for(lambda: events[-1].get('stage') == 'done', 10.0, "the 'done' event")
    stages = [e.get('stage') for e in events]
    assert stages[0] == 'loading' and stages[-1] == 'done'
    updates = [e for e in events if 'update' in e]
    assert [e['update'] for e in updates] == list(range(201))  # 200 updates + final mean
    assert all(np.isfinite(e['cost']) for e in updates)


def _reach(t: np.ndarray) -> np.ndarray:
    s = np.clip((t - 0.5) / 1.2, 0.0, 1.0)
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    return np.outer(shape, [0.8, -0.4]) + [0.1, 0.2]


def test_record_start_stop_adds_a_bag_to_the_training_set(graph, tmp_path):
    graph.configure(bag_paths=[], topic='/demo_joints', joint_names=[])
    assert not graph.call('record_stop').success  # not recording yet
    publisher = graph.client.create_publisher(JointState, '/demo_joints', RELIABLE)
    reply = graph.call('record_start')
    assert reply.success, reply.message
    refused = graph.call('record_start')
    assert not refused.success and 'already recording' in refused.message
    deadline = time.monotonic() + 10.0
    while publisher.get_subscription_count() == 0:  # the recorder's subscription matched
        assert time.monotonic() < deadline, 'the recorder never subscribed'
        time.sleep(0.02)
    times = np.arange(230) * 0.01
    t0 = 2000 * 10**9
    for t, p in zip(times, _reach(times)):
        msg = JointState(name=['shoulder', 'elbow'], position=p.tolist())
        stamp = t0 + int(round(t * 1e9))
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 10**9)
        publisher.publish(msg)
        time.sleep(0.002)
    # Every message in, or (best effort may drop one) none for a second.
    seen = [-1, time.monotonic()]

    def settled() -> bool:
        count = graph.trainer.recorder.recording.count
        if count != seen[0]:
            seen[:] = [count, time.monotonic()]
        return count == len(times) or time.monotonic() - seen[1] > 1.0

    wait_for(settled, 20.0, 'the recorder to receive the messages')
    reply = graph.call('record_stop')
    assert reply.success, reply.message
    assert '1 demonstration(s)' in reply.message
    bags = [p for p in tmp_path.iterdir() if p.name.startswith('demo_')]
    assert len(bags) == 1 and (bags[0] / 'metadata.yaml').exists()
    assert graph.trainer.get_parameter('bag_paths').value == [str(bags[0])]
    reply = graph.call('train')
    assert reply.success, reply.message
    assert 'trained on 1 demonstration(s)' in reply.message
    model = model_files.load(tmp_path / 'model.json')
    assert list(model.names) == ['shoulder', 'elbow']
    assert model.training['demonstrations'][0]['bag'] == str(bags[0])
    np.testing.assert_allclose(model.dmp.goal, [0.9, -0.2], atol=0.02)


def test_record_without_publisher_fails_clearly(graph):
    graph.configure(topic='/nobody_publishes_here')
    reply = graph.call('record_start')
    assert not reply.success and '/nobody_publishes_here' in reply.message


def test_params_file_is_loaded(tmp_path):
    ctx = Context()
    rclpy.init(context=ctx, args=['--ros-args', '--params-file',
                                  str(REPO / 'config' / 'trainer.yaml')])
    try:
        node = TrainerNode(context=ctx)
        try:
            assert node.get_parameter('bag_paths').value == ['bags/joint_demos']
            assert node.get_parameter('formulation').value == 'sct'
            assert node.get_parameter('n_basis').value == 10
            values = params.read(node, SCHEMA)
            # The README's example goal is for the first reach: the config trains on it.
            assert values['joint_names'] == [] and values['segments'] == [0]
            # Package defaults for the resampling and filter; the model under ROS_HOME.
            defaults = DemoOptions()
            assert (values['dt'], values['cutoff_hz']) == (defaults.dt, defaults.cutoff_hz)
            assert values['model_path'] == ''
            descriptor = node.describe_parameter('n_updates')
            assert descriptor.description and descriptor.integer_range[0].from_value == 1
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown(context=ctx)


@pytest.mark.parametrize('yaml_text, expected', [
    ('trainer:\n  ros__parameters:\n    n_basis: [1, 2\n', 'params'),
    ('trainer:\n  ros__parameters:\n    n_basis: 0\n', 'n_basis'),
    ('trainer:\n  ros__parameters:\n    n_basis: ten\n', 'n_basis'),
    ('trainer:\n  ros__parameters:\n    cost: jerk\n', 'cost'),
])
def test_broken_params_file_exits_with_a_clear_error(tmp_path, capfd, yaml_text, expected):
    from dmp_glde_ros.nodes.trainer import main

    path = tmp_path / 'broken.yaml'
    path.write_text(yaml_text)
    code = main(['trainer', '--ros-args', '--params-file', str(path)])
    assert code != 0
    err = capfd.readouterr().err
    assert 'FATAL' in err and expected in err, err
    assert 'Traceback' not in err
    assert not rclpy.ok()


def test_training_works_without_matplotlib(tmp_path, monkeypatch):
    import sys

    from dmp_glde_ros.core.learning.pipeline import TrainingOptions
    from dmp_glde_ros.io import training_job

    for name in [m for m in sys.modules if m.split('.')[0] == 'matplotlib']:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, 'matplotlib', None)  # import matplotlib -> ImportError
    config = training_job.TrainingConfig(
        bag_paths=(JOINT_BAG,), model_path=str(tmp_path / 'm.json'),
        demo=DemoOptions(topic='/joint_states', segments=(0,)),
        training=TrainingOptions(optimize_lds=False), report=True)
    result = training_job.run(config)
    assert 'no report: matplotlib is not installed' in result.summary()
    assert (tmp_path / 'm.json').exists() and not (tmp_path / 'm.report.png').exists()


def test_report_write_failure_is_a_warning_after_the_model_is_saved_and_published(
        graph, tmp_path):
    # A previous model file of ours (one that is not would be refused, never replaced).
    (tmp_path / 'model.json').write_text(json.dumps({'format': model_io.FORMAT,
                                                     'the': 'previous model'}))
    # A non-empty folder where the report PNG should go: the rename onto it must fail.
    blocker = tmp_path / 'model.report.png'
    blocker.mkdir()
    (blocker / 'keep').write_text('x')
    graph.configure(report=True, optimize_lds=False, segments=[0])
    reply = graph.call('train')
    assert reply.success, reply.message
    # The reply does not wait for the picture: it names the report that follows ...
    assert f'report {blocker} follows' in reply.message
    # ... whose failure comes on ~/progress (and as a warning in the log).
    event = graph.report_event()
    assert event['stage'] == 'report_failed', event
    assert 'warning: report' in event['message'] and str(blocker) in event['message']
    assert 'IsADirectoryError' in event['message']
    text = (tmp_path / 'model.json').read_text()
    model = model_io.loads(text)  # the new model, not the previous file
    assert model.training['segments'] == [0]
    assert graph.latched_model() == text
    assert sorted(p.name for p in tmp_path.iterdir()) == ['model.json', 'model.report.png']


def test_model_and_report_files_get_the_umask_permissions(graph, tmp_path):
    import os

    graph.configure(report=True, optimize_lds=False, segments=[0])
    old = os.umask(0o027)
    try:
        reply = graph.call('train')
        assert graph.report_event()['stage'] == 'report_written'
    finally:
        os.umask(old)
    assert reply.success, reply.message
    for name in ('model.json', 'model.report.png'):
        mode = (tmp_path / name).stat().st_mode & 0o777
        assert mode == 0o640, (name, oct(mode))


def test_the_default_model_goes_under_ros_home_not_the_working_directory(tmp_path,
                                                                         monkeypatch):
    from dmp_glde_ros.nodes.trainer.params import default_model_path

    assert default_model_path({'ROS_HOME': '/data/ros'}) == '/data/ros/dmp_glde_ros/model.json'
    assert default_model_path({}).endswith('/.ros/dmp_glde_ros/model.json')
    monkeypatch.setenv('ROS_HOME', str(tmp_path / 'ros_home'))
    cwd = tmp_path / 'cwd'
    cwd.mkdir()
    monkeypatch.chdir(cwd)
    g = Graph('trainer_default_model_client')
    node = g.add(TrainerNode(context=g.ctx, parameter_overrides=typed(SCHEMA, dict(
        FAST, bag_paths=[str(JOINT_BAG)], segments=[0], report=False))))
    g.start()
    try:
        reply = g.trigger('/trainer/train')
        assert reply.success, reply.message
        model = tmp_path / 'ros_home' / 'dmp_glde_ros' / 'model.json'
        assert model.is_file() and str(model) in reply.message
        assert not list(cwd.iterdir())
        assert node.get_parameter('model_path').value == ''
    finally:
        g.close()


def test_a_relative_bag_path_is_found_in_the_share_folder(tmp_path, monkeypatch):
    from dmp_glde_ros.nodes.trainer.params import resolve_bag_path

    share = tmp_path / 'share'
    (share / 'bags' / 'joint_demos').mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    assert resolve_bag_path('bags/joint_demos', str(share)) == str(share / 'bags/joint_demos')
    (tmp_path / 'bags' / 'joint_demos').mkdir(parents=True)  # the cwd's copy wins
    assert resolve_bag_path('bags/joint_demos', str(share)) == 'bags/joint_demos'
    assert resolve_bag_path('bags/absent', str(share)) == 'bags/absent'


def test_the_reply_comes_before_the_report_picture(graph, tmp_path, monkeypatch):
    """Saved and published, then the reply; the PNG is drawn after it, on its own thread."""
    import threading

    from dmp_glde_ros.io import training_job

    release = threading.Event()
    draw = training_job.write_report

    def held_back(*args):  # the picture cannot finish before the test has the reply
        assert release.wait(60.0)
        return draw(*args)

    monkeypatch.setattr(training_job, 'write_report', held_back)
    graph.configure(report=True, optimize_lds=False, segments=[0])
    reply = graph.call('train')
    release.set()
    assert reply.success, reply.message
    picture = tmp_path / 'model.report.png'
    assert f'report {picture} follows' in reply.message
    assert graph.latched_model() == (tmp_path / 'model.json').read_text()
    event = graph.report_event()
    assert event == {'stage': 'report_written', 'path': str(picture), 'message': ''}
    assert picture.stat().st_size > 0


def test_the_motion_floor_parameter_reaches_the_training(graph):
    """rest_speed_floor above every reach's speed: the sample bag holds no demonstration."""
    graph.configure(rest_speed_floor=100.0, optimize_lds=False)
    reply = graph.call('train')
    assert not reply.success and 'no demonstration found' in reply.message, reply.message
    graph.configure(rest_speed_floor=0.01)
    assert graph.call('train').success
