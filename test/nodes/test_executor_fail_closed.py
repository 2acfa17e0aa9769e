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
The executor fails closed when its inputs stop, lie or grow (docs/executor.md, Safety).

A closed-loop movement without fresh feedback holds; parameters that ~/execute would refuse,
or limits changed mid-movement, are refused by set_parameters; a 15 MB model is parsed off
the control path; nothing a peer sends grows ~/status; a model_path pointed at a file that is
not a model says no more than "cannot read model".
"""
import dataclasses
import json
import os
import signal
import sys
import warnings

from dmp_glde_ros.core.model import model as model_io
from dmp_glde_ros.nodes.executor.params import ExecutorConfig
from dmp_glde_ros.nodes.executor.texts import MAX_TEXT
from dmp_glde_ros.nodes.executor.tracking import Tracking
from harness.data import joint_demos, joint_model, JOINTS, write_model
from harness.process import installed, NodeProcess
from harness.ros import wait_for
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState


_PUBLISH = """
import os, signal, sys, time, rclpy
from dmp_glde_ros.nodes.qos import LATCHED
from rclpy.signals import SignalHandlerOptions
from std_msgs.msg import String
signal.pthread_sigmask(signal.SIG_BLOCK, [signal.SIGUSR1, signal.SIGTERM])
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = rclpy.create_node('big_model_publisher')
pub = node.create_publisher(String, '/big/model', LATCHED)
msg = String(data=open(sys.argv[1]).read())
while pub.get_subscription_count() < 1:
    time.sleep(0.01)
print('ready', flush=True)
if signal.sigwait([signal.SIGUSR1, signal.SIGTERM]) == signal.SIGTERM:
    os._exit(0)
pub.publish(msg)
print('published', flush=True)
# The middleware's own threads keep serving the latched message; nothing here needs a spin.
# SIGTERM ends the helper at once, with no rclpy shutdown: a helper that spun and shut down
# rclpy on SIGTERM once outlived the harness's 15 s wait on a CI machine, failing this test
# for a reason outside the executor.
signal.sigwait([signal.SIGTERM])
os._exit(0)
"""


@pytest.fixture(scope='module')
def demo():
    return joint_demos()[0]


def _set(node, **values):
    return list(node.set_parameters([Parameter(k, value=v) for k, v in values.items()]))


def test_a_silent_robot_holds_a_closed_loop_movement(graph_factory, tmp_path, demo):
    """
    mock_robot SIGSTOPped mid-movement: the executor holds within the feedback bound.

    The old watchdog judged only the errors of states that arrived: with none arriving the
    movement ran open-loop to "finished".
    """
    model = joint_model(demo)
    robot = NodeProcess([installed('mock_robot'), '--ros-args',
                         '-p', f'joint_names:={json.dumps(JOINTS)}',
                         '-p', f'initial_positions:={json.dumps(demo.start.tolist())}',
                         '-p', 'rate_hz:=100.0'], cwd=tmp_path)
    g = graph_factory(model_path=write_model(model, tmp_path / 'm.json'),
                      start_without_state=False, max_tracking_error=1.0, time_scale=3.0,
                      max_feedback_age=0.25)
    try:
        wait_for(lambda: g.node.measured is not None, 20.0, "the robot's state")
        reply = g.call('execute')
        assert reply.success, reply.message
        wait_for(lambda: g.node.state != 'executing' or g.node.stepper.time > 1.0, 20.0,
                 'one second of movement')
        assert g.node.state == 'executing', g.node.message
        robot.proc.send_signal(signal.SIGSTOP)
        status = g.wait_state('fault', timeout=10.0)
    finally:
        robot.proc.send_signal(signal.SIGCONT)
        robot.stop(signal.SIGTERM)
    fault = status['tracking_fault']
    assert fault['reason'] == 'feedback' and 'robot feedback lost' in status['fault']
    assert fault['max_feedback_age_ms'] == pytest.approx(250.0)
    # Judged at every on-time tick: held within the bound plus the longest tick gap.
    assert fault['max_feedback_age_ms'] < fault['feedback_age_ms'] \
        <= fault['max_feedback_age_ms'] + status['largest_gap_ms'] + 10.0
    assert status['time'] < 0.9 * status['tau']
    # The hold is the last setpoint: the last sent position at rest, nothing after it.
    g.wait_setpoints(1)
    last = g.setpoints[-1].points[-1]
    np.testing.assert_allclose(last.positions, fault['held_position'])
    assert not any(last.velocities)
    assert g.status()['last_movement']['state'] == 'fault'


def test_the_default_feedback_bound_is_three_state_periods_at_least_50_ms():
    config = ExecutorConfig()  # max_feedback_age 0: automatic
    closed = dataclasses.replace(config, max_tracking_error=0.1)
    for period_ms, bound_ms in ((2.0, 50.0), (10.0, 50.0), (40.0, 120.0)):
        tracking = Tracking(0.01, lambda: 0)
        for k in range(100):
            tracking.on_state(np.zeros(1), 0, 0, int(k * period_ms * 1e6))
        tracking.start(1, closed, ('j',), 0)
        assert tracking.feedback_bound_ns * 1e-6 == pytest.approx(bound_ms), period_ms
        assert tracking.closed_loop
        tracking.start(1, config, ('j',), 0)
        assert not tracking.closed_loop  # open loop: no feedback watchdog


def test_use_sim_time_is_set_at_start_up_only(graph_factory, tmp_path, demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    result = _set(g.node, use_sim_time=True)[0]
    assert not result.successful and 'start-up' in result.reason
    assert g.node.get_parameter('use_sim_time').value is False
    assert _set(g.node, use_sim_time=False)[0].successful  # unchanged: accepted


def test_every_value_execute_refuses_is_refused_by_set_parameters(graph_factory, tmp_path,
                                                                  demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    for values, word in (({'velocity_max': [-1.0]}, 'velocity_max must be > 0'),
                         ({'velocity_max': [0.0]}, 'velocity_max must be > 0'),
                         ({'position_min': [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0],
                           'position_max': [0.0]}, 'exceeds'),
                         ({'position_max': [1.0, 2.0]}, '2 values for a model with 7'),
                         ({'velocity_max': [float('nan')]}, 'velocity_max')):
        result = g.node.set_parameters_atomically([Parameter(k, value=v)
                                                   for k, v in values.items()])
        assert not result.successful and word in result.reason, (values, result.reason)
    assert list(g.node.get_parameter('velocity_max').value) == []
    assert list(g.node.get_parameter('position_min').value) == []
    assert g.call('execute').success  # nothing refused was kept


def test_limits_are_refused_while_a_movement_runs(graph_factory, tmp_path, demo):
    """velocity_max 0.01 and position_max set mid-movement used to be accepted, then unused."""
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'),
                      time_scale=3.0)
    assert g.call('execute').success
    for values in ({'velocity_max': [0.01]}, {'position_max': [0.05]},
                   {'limit_action': 'stop'}):
        result = _set(g.node, **values)[0]
        assert not result.successful and 'while a movement runs' in result.reason, values
    assert _set(g.node, time_scale=2.0)[0].successful  # not a limit: for the next ~/execute
    status = g.wait_state('finished', timeout=30.0)
    assert status['clamped_ticks'] == 0
    assert _set(g.node, velocity_max=[0.01])[0].successful  # idle: for the next movement
    assert g.call('execute').success
    wait_for(lambda: g.status().get('clamped_ticks', 0) > 0, 10.0, 'the new limit applied')
    assert g.call('stop').success
    assert g.wait_state('stopped')['faults'] == 0  # a stop after a finish: no fault


def test_a_movement_after_a_finished_one_may_end_any_way(graph_factory, tmp_path, demo):
    """After a finished movement, a stopped one faulted: rclpy refused the log's severity."""
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    assert g.call('execute').success
    g.wait_state('finished', timeout=30.0)
    assert g.call('execute').success
    assert g.call('stop').success
    status = g.wait_state('stopped')
    assert status['faults'] == 0 and status['fault'] == ''


def _peak_rss_mb(pid: int) -> float:
    """Return process ``pid``'s peak resident memory (VmHWM), MB."""
    with open(f'/proc/{pid}/status') as status:
        line = next(ln for ln in status if ln.startswith('VmHWM:'))
    return int(line.split()[1]) / 1024.0


def _children(pid: int):
    with open(f'/proc/{pid}/task/{pid}/children') as f:
        return [int(c) for c in f.read().split()]


def test_a_15_mb_model_is_parsed_off_the_control_path(tmp_path, demo):
    """
    A valid 15 MB model on the model topic mid-movement costs the control loop nothing.

    It used to be parsed in the callback (a 2169 ms stall, 1.9 GB); parsed in a worker
    process, rclpy's own take of the 15 MB in the executor's process still held the tick 70-150
    ms. Now that process never takes it: its listener process does, and hands back the checked
    model, which waits for the end of the movement and is then installed without its padded
    training record. The installed executor, as it runs on a robot: the tick's largest gap (as
    the tick schedule reports it in ~/status) stays under 20 ms (no tick missed at 100 Hz)
    where the same movement without the model allows judging it, and neither process's peak
    memory reaches 200 MB.
    """
    from dmp_glde_ros.nodes.qos import LATCHED
    from harness.ros import Graph
    from std_msgs.msg import String

    big = model_io.model_to_dict(joint_model(demo, 'kul'))
    big['training'] = {'padding': [0.123456789] * 1_150_000}
    (tmp_path / 'big.json').write_text(json.dumps(big))
    assert 14e6 < os.path.getsize(tmp_path / 'big.json') < 16e6
    small = write_model(joint_model(demo), tmp_path / 'm.json')
    executor = NodeProcess([installed('executor'), '--ros-args', '-p', 'start_without_state:=true',
                            '-p', f'model_path:={small}', '-p', 'model_topic:=/big/model',
                            '-p', 'time_scale:=12.0'], cwd=tmp_path)
    graph = Graph('big_model_client')
    statuses = []
    graph.client.create_subscription(String, '/executor/status',
                                     lambda m: statuses.append(json.loads(m.data)), LATCHED)
    graph.start()
    # Published by another process, as a trainer would; it starts and reads the file before the
    # movement (on two cores its start-up would compete with the executor: that is this test's
    # machine, not the executor) and publishes on cue.
    publisher = NodeProcess([sys.executable, '-c', _PUBLISH, str(tmp_path / 'big.json')])
    try:
        wait_for(lambda: statuses and statuses[-1]['model'].startswith('file'), 60.0, 'the model')
        publisher.wait_output('ready', 60.0)  # the listener has subscribed
        assert graph.trigger('/executor/execute').success
        wait_for(lambda: statuses[-1]['state'] in ('finished', 'fault'), 60.0, 'a plain movement')
        ambient = statuses[-1]['largest_gap_ms']
        assert graph.trigger('/executor/execute').success
        wait_for(lambda: statuses[-1]['state'] == 'executing' and statuses[-1]['time'] > 0.2,
                 20.0, 'the movement under way')
        publisher.send(signal.SIGUSR1)
        publisher.wait_output('published', 30.0)
        wait_for(lambda: statuses[-1]['state'] != 'executing', 60.0, 'the end of the movement')
        status = statuses[-1]
        wait_for(lambda: statuses[-1]['model'].startswith('topic'), 30.0, 'the large model')
        listener = _children(executor.proc.pid)
        assert len(listener) == 1, listener
        peaks = {'executor': _peak_rss_mb(executor.proc.pid),
                 'listener': _peak_rss_mb(listener[0])}
    finally:
        try:
            publisher.stop(signal.SIGTERM)
        finally:
            graph.close()
            code = executor.stop(signal.SIGTERM)
    assert code == 0, executor.output
    assert status['state'] == 'finished', status
    gap = status['largest_gap_ms']
    print(f'15 MB model mid-movement: largest tick gap {gap:.2f} ms (the same movement '
          f'without it: {ambient:.2f} ms); peak memory executor {peaks["executor"]:.0f} MB, '
          f'listener {peaks["listener"]:.0f} MB')
    assert max(peaks.values()) < 200.0, peaks
    # At 100 Hz a gap is 10 ms: under 20 ms, no tick was missed. Where the machine itself
    # stalls the movement without the model past 15 ms, the model may add no more than
    # a period to what the machine gives.
    if ambient < 15.0:
        assert gap < 20.0, (gap, ambient)
    else:
        assert gap < ambient + 10.0, (gap, ambient)
        warnings.warn(f'the machine itself stalls the tick {ambient:.1f} ms: the 20 ms gap '
                      'bound could only be judged against it')
    assert 'refused' not in executor.output and 'ignoring model' not in executor.output


def test_a_goal_naming_100000_joints_does_not_grow_the_status(graph_factory, tmp_path, demo):
    """The refusal used to echo every name: ~/status at 990 942 characters, at 10 Hz."""
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    size = len(json.dumps(g.wait_state('idle')))
    names = [f'intruder_joint_{i}' for i in range(100_000)]
    for extra in ([], JOINTS):  # missing the model's joints; and all of them plus 100 000
        g.goal_pub.publish(JointState(name=names + extra,
                                      position=[0.0] * (len(names) + len(extra))))
    wait_for(lambda: g.node.gate.rejected_goals == 2, 10.0, 'both goals refused')
    reason = g.node.gate.last_rejected_goal
    assert len(reason) <= MAX_TEXT + 40 and 'at most 1024' in reason, reason
    wait_for(lambda: g.status().get('rejected_goals') == 2, 5.0, 'the refusals in ~/status')
    assert len(json.dumps(g.status())) < size + MAX_TEXT + 200
    assert g.node.gate.goal is None


def test_model_path_at_a_secret_file_says_only_cannot_read(graph_factory, tmp_path, demo):
    """Neither the content of a file that is not a model nor whether it exists is echoed."""
    secret = tmp_path / 'secret.json'
    secret.write_text(json.dumps({'format': 'SECRET-TOKEN-42', 'token': 'SECRET-TOKEN-42'}))
    texts = set()
    for path in (secret, tmp_path / 'missing.json', tmp_path):
        g = graph_factory(model_path=str(path))  # one executor on the graph at a time
        reply = g.call('execute')
        status = wait_for(lambda: g.status().get('model_path_error') and g.status(), 5.0,
                          'the refusal in ~/status')
        for text in (reply.message, json.dumps(status)):
            assert 'SECRET' not in text
        assert 'cannot read model' in status['model_path_error']
        texts.add(status['model_path_error'].replace(str(path), '<path>'))
        g.close()
    assert len(texts) == 1, texts  # the same words whether it exists, is a folder or a secret
    # A model file of ours that fails its checks still says why (capped).
    hostile = model_io.model_to_dict(joint_model(demo))
    hostile['tau'] = -1.0
    bad = tmp_path / 'bad.json'
    bad.write_text(json.dumps(hostile))
    g = graph_factory(model_path=str(bad))
    error = wait_for(lambda: g.status().get('model_path_error'), 5.0, 'the refusal')
    assert 'tau' in error and len(error) <= MAX_TEXT + 300
    assert os.path.exists(bad)
