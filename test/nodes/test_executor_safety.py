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
The executor under hostile input, broken state streams and stalls (docs/executor.md, Safety).

Each test drives the real node (rclpy, in process) and judges what it promises: no setpoint
asks for more motion than its own time_from_start carries, a refused input leaves the node
serving, and a movement never starts from a state it cannot trust.
"""
import json
import signal
import time

from dmp_glde_ros.core.execution.tick_schedule import motion_over_periods, step_ratios
from dmp_glde_ros.core.model import model as model_io
from harness.data import cartesian_demos, cartesian_model, joint_demos, joint_model, JOINTS
from harness.data import write_model
from harness.process import assert_clean_exit, installed, NodeProcess
from harness.ros import Graph, wait_for
import numpy as np
import pytest
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState
from std_msgs.msg import String


@pytest.fixture(scope='module')
def demo():
    return joint_demos()[0]


def _state(g, values, names=JOINTS, age=0.0):
    msg = JointState(name=list(names), position=[float(v) for v in values])
    stamp = g.client.get_clock().now().nanoseconds - int(age * 1e9)
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp, 1_000_000_000)
    g.state_pub.publish(msg)


def test_a_stalled_tick_never_asks_for_more_than_its_interval(graph_factory, tmp_path, demo):
    """
    A 150 ms stall of the executor's thread every 0.4 s at 500 Hz.

    Each setpoint step stays within the motion the DMP makes over the point's stated
    time_from_start (the first version published ~75 periods of motion as one period).
    """
    model = joint_model(demo)
    g = graph_factory(model_path=write_model(model, tmp_path / 'm.json'), rate_hz=500.0)
    g.node.create_timer(0.4, lambda: time.sleep(0.15))  # the same thread as the tick
    assert g.call('execute').success
    status = g.wait_state('finished', timeout=30.0)
    g.wait_setpoints(status['steps'] // 2)
    assert status['stalls'] >= 2 and status['largest_gap_ms'] >= 140.0
    # True lateness, not capped at a period: the worst tick was late by about a stall. (The
    # p99 need not show it: 4 stalled ticks of ~700 are under 1 %.)
    assert status['tick_error_max_us'] >= 0.9 * status['largest_gap_ms'] * 1e3 - 2000.0
    assert status['tick_error_p99_us'] <= status['tick_error_max_us'] * 1.05 + 1e-6
    assert status['slowed_s'] > 0.2
    msgs = g.setpoints
    y = np.array([list(m.points[0].positions) for m in msgs])
    tfs = np.array([m.points[0].time_from_start.nanosec for m in msgs]) * 1e-9
    ref = model.dmp.rollout(model.dmp.time_grid(0.002, 2.0)).positions
    steps = np.round(tfs / 0.002).astype(int)
    assert steps.max() <= 2 and steps.min() >= 1
    ratio = step_ratios(y, steps, motion_over_periods([ref], 2))
    assert ratio.max() <= 1.05, ratio.max()


def test_catch_up_never_asks_a_streaming_follower_for_more_than_its_timing(
        graph_factory, tmp_path, demo):
    """
    After a 0.2 s stall no streamed point asks for more than its timing allows.

    catch_up with stream output used to publish a first point covering the whole stall and
    replace it a period later (21 times the baseline step on a streaming follower): it is
    refused, at start-up and by set_parameters, with the reason; the stall is then taken by
    slow_down within the timing ratio.
    """
    model = joint_model(demo)
    path = write_model(model, tmp_path / 'm.json')
    with pytest.raises(ValueError, match='catch_up is refused with output_mode stream'):
        graph_factory(model_path=path, rate_hz=500.0, late_tick_policy='catch_up')
    g = graph_factory(model_path=path, rate_hz=500.0)
    result = g.node.set_parameters([Parameter('late_tick_policy', value='catch_up')])[0]
    assert not result.successful and 'output_mode trajectory' in result.reason, result.reason
    assert g.node.get_parameter('late_tick_policy').value == 'slow_down'
    stalled = []

    def stall_once():  # on the executor's thread, as a stalled tick would be
        if not stalled and g.node.stepper is not None and g.node.stepper.time > 0.3:
            stalled.append(True)
            time.sleep(0.2)

    g.node.create_timer(0.05, stall_once)
    assert g.call('execute').success
    status = g.wait_state('finished', timeout=30.0)
    assert stalled and status['largest_gap_ms'] >= 190.0
    g.wait_setpoints(status['ticks'] - status['early_ticks'])
    msgs = g.setpoints
    y = np.array([list(m.points[0].positions) for m in msgs])
    steps = np.round(np.array([m.points[0].time_from_start.nanosec for m in msgs])
                     / 2_000_000).astype(int)
    ref = model.dmp.rollout(model.dmp.time_grid(0.002, 2.0)).positions
    ratio = step_ratios(y, steps, motion_over_periods([ref], int(steps.max())))
    assert steps.max() <= 2 and ratio.max() <= 1.05, (steps.max(), ratio.max())
    # With trajectory output catch_up stays (the controller plays the plan on its clock).
    result = g.node.set_parameters([Parameter('output_mode', value='trajectory'),
                                    Parameter('late_tick_policy', value='catch_up')])
    assert all(r.successful for r in result), [r.reason for r in result]


def test_hostile_model_messages_never_kill_the_executor(graph_factory, tmp_path, demo):
    good = joint_model(demo)
    g = graph_factory(model_path='')
    g.wait_subscribers(g.model_pub)
    for text in ('[' * 100_000 + ']' * 100_000, '{"a": ' * 50_000 + '1' + '}' * 50_000,
                 'x' * 1_000_000, '{"format": "dmp_glde_ros/model", "version": 1}'):
        g.model_pub.publish(String(data=text))
    wait_for(lambda: g.node.models.error, 10.0, 'the refusal')
    g.model_pub.publish(String(data=model_io.dumps(good)))
    wait_for(lambda: g.node.model is not None, 10.0, 'the good model')
    reply = g.call('execute')
    assert reply.success, reply.message
    g.wait_state('finished', timeout=15.0)


def test_joint_and_cartesian_models_swap_in_both_directions(tmp_path, demo):
    """
    Retraining from joint to Cartesian data and back, three times, on the installed executor.

    It used to die creating the preview publisher for the other message type.
    """
    from dmp_glde_ros.nodes.qos import LATCHED

    executor = NodeProcess([installed('executor'), '--ros-args',
                            '-p', 'start_without_state:=true'], cwd=tmp_path)
    graph = Graph('swap_client')
    statuses = []
    graph.client.create_subscription(String, '/executor/status',
                                     lambda m: statuses.append(json.loads(m.data)), LATCHED)
    pub = graph.client.create_publisher(String, '/trainer/model', LATCHED)
    graph.start()
    try:
        joint = joint_model(demo)
        pose = cartesian_model(cartesian_demos()[0])
        for model, kind in [(joint, 'joint_trajectory'), (pose, 'pose')] * 3:
            pub.publish(String(data=model_io.dumps(model)))
            wait_for(lambda: statuses and statuses[-1].get('output_kind') == kind, 10.0,
                     f'the {kind} model')
            reply = graph.trigger('/executor/execute', timeout=20.0)
            assert reply.success, reply.message
            graph.trigger('/executor/stop', timeout=10.0)
        assert executor.alive(), executor.output
        assert statuses[-1]['faults'] == 0
    finally:
        graph.close()
        code = executor.stop(signal.SIGTERM)
    assert_clean_exit(executor, code)


def test_an_absurd_goal_is_refused_and_reported_while_idle(graph_factory, tmp_path, demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    g.wait_subscribers(g.goal_pub)
    g.joint_goal([1e9] * 7)
    status = wait_for(lambda: g.status().get('rejected_goals') == 1 and g.status(), 5.0,
                      'the refusal in ~/status while idle')
    assert 'start-goal range' in status['last_rejected_goal']
    assert g.node.gate.goal is None
    g.joint_goal(demo.goal + 0.05)  # plausible: accepted
    wait_for(lambda: g.node.gate.goal is not None, 5.0, 'the plausible goal')


@pytest.mark.parametrize('case', ['none', 'foreign', 'partial', 'stale', 'future'])
def test_execute_refuses_to_start_blind(graph_factory, tmp_path, demo, case):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'),
                      start_without_state=False, state_warn_age=1.0)
    g.wait_subscribers(g.state_pub)
    if case == 'foreign':
        _state(g, [0.1, 0.2], ['gripper_left', 'gripper_right'])
    elif case == 'partial':  # a 6-joint robot for a 7-joint model
        _state(g, demo.start[:6], JOINTS[:6])
        wait_for(lambda: g.node.gate.rejected_states > 0, 5.0, 'the partial state refused')
    elif case == 'stale':
        _state(g, demo.start, age=10.0)
    elif case == 'future':
        _state(g, demo.start, age=-3600.0)
    if case == 'stale':
        wait_for(lambda: g.node.measured is not None, 5.0, 'the state')
    elif case == 'future':
        wait_for(lambda: g.node.gate.rejected_states > 0, 5.0, 'the future state refused')
    else:
        time.sleep(0.2)  # give a wrong state the chance to be (wrongly) taken
    reply = g.call('execute')
    assert not reply.success and 'blind' in reply.message, reply.message
    expected = {'none': 'no robot state', 'foreign': "none names the model's joints", 'partial':
                'is missing joint', 'stale': 's old', 'future': 'in the future'}[case]
    assert expected in reply.message
    assert not g.setpoints and g.node.state == 'idle'
    # A fresh, complete state: it starts from it.
    _state(g, demo.start + 0.01)
    wait_for(lambda: g.node.measured is not None and
             np.allclose(g.node.measured, demo.start + 0.01), 5.0, 'the fresh state')
    reply = g.call('execute')
    assert reply.success and 'measured state' in reply.message, reply.message


def test_older_states_arriving_late_and_conflicting_publishers(graph_factory, tmp_path, demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'),
                      start_without_state=False)
    g.wait_subscribers(g.state_pub)
    _state(g, demo.start)
    wait_for(lambda: g.node.measured is not None, 5.0, 'the state')
    _state(g, demo.start + 0.3, age=0.5)  # older than the newest: must not replace it
    wait_for(lambda: g.node.gate.states.out_of_order == 1, 5.0, 'the late state dropped')
    np.testing.assert_array_equal(g.node.measured, demo.start)
    # A second publisher 0.2 rad away, interleaved with the first.
    other = g.client.create_publisher(JointState, '/joint_states', g.state_pub.qos_profile)
    g.wait_subscribers(other)
    for _ in range(5):
        _state(g, demo.start)
        msg = JointState(name=JOINTS, position=[float(v) + 0.2 for v in demo.start])
        msg.header.stamp = g.client.get_clock().now().to_msg()
        other.publish(msg)
        time.sleep(0.01)
    wait_for(lambda: g.node.gate.states.conflicts > 0, 5.0, 'the conflict detected')
    reply = g.call('execute')
    assert not reply.success and 'inconsistent' in reply.message, reply.message
    wait_for(lambda: g.status().get('state_conflicts', 0) > 0, 5.0, 'the conflict in ~/status')


def test_start_without_state_is_explicit_and_said(graph_factory, tmp_path, demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'),
                      start_without_state=True)
    reply = g.call('execute')
    assert reply.success and "model's start" in reply.message
    assert 'start_without_state' in reply.message


def test_a_model_rewritten_at_the_same_path_is_read_again(graph_factory, tmp_path, demo):
    path = tmp_path / 'm.json'
    write_model(joint_model(demo, 'sct'), path)
    g = graph_factory(model_path=str(path))
    assert g.node.model.dmp.formulation.value == 'sct'
    write_model(joint_model(demo, 'kul'), path)
    reply = g.call('execute')
    assert reply.success, reply.message
    assert g.node.model.dmp.formulation.value == 'kul'
    g.call('stop')
    # A broken rewrite: refused at every ~/execute, never the previous model instead.
    path.write_text('{"format": "dmp_glde_ros/model", "version": 1, "tau": "x"}')
    for _ in range(2):
        reply = g.call('execute')
        assert not reply.success and 'cannot use model_path' in reply.message, reply.message
    wait_for(lambda: g.status().get('model_path_error'), 5.0, 'the error in ~/status')
    write_model(joint_model(demo, 'ijs'), path)
    assert g.call('execute').success
    assert g.node.model.dmp.formulation.value == 'ijs'


def test_an_unexpected_error_faults_holds_and_the_node_serves_on(graph_factory, tmp_path, demo):
    g = graph_factory(model_path=write_model(joint_model(demo), tmp_path / 'm.json'))
    assert g.call('execute').success
    g.wait_setpoints(5)
    stepper = g.node.stepper

    def broken(time_scaling=1.0):
        raise RuntimeError('injected')

    stepper.step = broken  # the next tick raises
    status = g.wait_state('fault', timeout=5.0)
    assert 'injected' in status['fault'] and 'holding' in status['message']
    hold = g.setpoints[-1].points[0]
    assert list(hold.velocities) == [0.0] * 7
    np.testing.assert_allclose(hold.positions, g.setpoints[-2].points[0].positions)
    reply = g.call('execute')  # a correct request afterwards works
    assert reply.success, reply.message
    g.wait_state('finished', timeout=15.0)
