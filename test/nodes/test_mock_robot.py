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
The mock_robot node with real rclpy.

Following, limits, held joints, bad commands, and the executor playing a model on it. Every
check waits on a condition (messages received, a state stamp reached) and judges the robot by
the stamps of its own states, so a loaded machine delays the tests but does not
change what they measure.
"""
from __future__ import annotations

import math
from pathlib import Path
import re
import signal
import subprocess
import time
from typing import Any, Callable, List, Optional, Sequence

from builtin_interfaces.msg import Duration
from dmp_glde_ros.nodes.mock_robot import SCHEMA
from dmp_glde_ros.nodes.params import schema_table
from geometry_msgs.msg import PoseStamped
from harness.process import assert_clean_exit, installed, NodeProcess
from harness.robot_graph import RobotGraph
from harness.ros import Graph, wait_for
import numpy as np
import pytest
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

REPO = Path(__file__).resolve().parents[2]
JOINTS = [f'joint{i}' for i in range(1, 8)]


def point(positions, velocities=None, tfs: float = 0.01) -> JointTrajectoryPoint:
    p = JointTrajectoryPoint(positions=[float(v) for v in positions])
    if velocities is not None:
        p.velocities = [float(v) for v in velocities]
    p.time_from_start = Duration(sec=int(tfs), nanosec=int(round((tfs % 1.0) * 1e9)))
    return p


def trajectory(names, points, stamp_ns: int = 0) -> JointTrajectory:
    msg = JointTrajectory(joint_names=list(names), points=list(points))
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(int(stamp_ns), 1_000_000_000)
    return msg


@pytest.fixture
def graph_factory():
    graphs = []

    def make(**kwargs) -> RobotGraph:
        g = RobotGraph(**kwargs)
        graphs.append(g)
        return g

    yield make
    for g in graphs:
        g.close()


def stream(g: RobotGraph, duration: float, make_msg: Callable[[float], Any],
           period: float = 0.01, sent: Optional[List[float]] = None) -> float:
    """
    Publish ``make_msg(t)`` (t: ROS time, s) every ``period`` for ``duration``; return t0.

    The ROS times of the publications are appended to ``sent``, if given.
    """
    t0 = g.now()
    tick = 0
    start = time.monotonic()
    while True:
        tick += 1
        delay = start + tick * period - time.monotonic()
        if delay > 0:
            time.sleep(delay)
        t = g.now()
        if t - t0 > duration:
            return t0
        g.command_pub.publish(make_msg(t))
        if sent is not None:
            sent.append(t)


def steady(stamps: np.ndarray, events: Sequence[np.ndarray], longest: Sequence[float],
           settle: float) -> np.ndarray:
    """
    Return which ``stamps`` (K,) come after no stall: a boolean mask.

    A stall is a gap between consecutive times of ``events[i]`` longer than ``longest[i]``
    (a publisher or the robot's own loop held up by a loaded machine); the states from its
    start to ``settle`` s after its end are not judged (the lag's transient after it).
    """
    mask = np.ones(len(stamps), dtype=bool)
    for times, limit in zip(events, longest):
        times = np.sort(np.asarray(times, dtype=float))
        gaps = np.flatnonzero(np.diff(times) > limit)
        for i in gaps:
            mask &= ~((stamps >= times[i]) & (stamps <= times[i + 1] + settle))
    return mask


def stale_reference(stamps: np.ndarray, all_stamps: np.ndarray, received: np.ndarray,
                    sent: np.ndarray, limit: float, settle: float) -> np.ndarray:
    """
    Return which ``stamps`` (K,) followed a stale reference: a boolean mask.

    ``all_stamps`` are every state of the run (a stale one before the judged window counts
    too), ``received`` (N,) the times the robot took each command, ``sent`` (N,) the times
    each was made for. The reference at a state is the last command taken before it; it is
    stale when made more than ``limit`` s before the state (a publisher, the middleware or
    the robot's callback held up by a loaded machine), and the states up to ``settle`` s
    after a stale one are not judged either (the lag's transient).
    """
    order = np.argsort(received)
    received, sent = received[order], sent[order]
    last = np.searchsorted(received, all_stamps, side='right') - 1
    age = np.where(last >= 0, all_stamps - sent[np.maximum(last, 0)], np.inf)
    stale_times = np.sort(all_stamps[age > limit])
    if not len(stale_times):
        return np.zeros(len(stamps), dtype=bool)
    # A state is out if a stale state lies in [stamp - settle, stamp].
    first = np.searchsorted(stale_times, stamps - settle, side='left')
    nearest = stale_times[np.minimum(first, len(stale_times) - 1)]
    return (first < len(stale_times)) & (nearest <= stamps)


def accelerations(stamps: np.ndarray, velocities: np.ndarray) -> np.ndarray:
    """|dv/dt| between consecutive states closer than the robot's longest step (0.1 s)."""
    dt = np.diff(stamps)
    ok = (dt > 0) & (dt < 0.099)
    return np.abs(np.diff(velocities, axis=0)[ok]) / dt[ok, None]


def test_streamed_sine_is_followed_within_lag_and_limits(graph_factory):
    """
    Stream one point per 10 ms (time_from_start one period), as the executor does.

    Joint a follows with its first-order lag, joint b saturates at its speed limit.
    """
    amplitude, omega, lag = 0.3, 2 * math.pi * 0.5, 0.02
    v_max, a_max = [5.0, 0.6], [50.0, 50.0]
    g = graph_factory(joint_names=['a', 'b'], rate_hz=200.0, velocity_max=v_max,
                      acceleration_max=a_max, lag_time_constant=lag)
    t0 = g.now()

    def sine_point(t: float):
        s = t + 0.01 - t0
        y = amplitude * math.sin(omega * s)
        v = amplitude * omega * math.cos(omega * s)
        return trajectory(['b', 'a'], [point([y, y], [v, v])])

    # When the robot took each command, and the time the point was made for (from its sine
    # phase: y = A sin(w s), v = A w cos(w s), s = t + 0.01 - t0).
    taken: List[tuple] = []
    command = g.robot.follower.command

    def timed_command(now, times, positions, velocities=None):
        s = math.atan2(positions[-1][0], velocities[-1][0] / omega) / omega
        taken.append((g.now(), s - 0.01 + t0))
        return command(now, times, positions, velocities)

    g.robot.follower.command = timed_command
    stream(g, 3.0, sine_point)
    all_stamps = g.recorded()[0]
    stamps, y, v = g.recorded(t0 + 1.0, t0 + 2.95)
    assert len(stamps) > 200
    received = np.array([r for r, _ in taken])
    period = 2 * math.pi / omega  # the phase gives the making time up to whole periods
    made = received - np.mod(received - np.array([m for _, m in taken]), period)
    # Joint a: the steady-state response of a first-order lag to the sine, judged where the
    # robot had a fresh reference (made at most a command period + 8 ms before) and its own
    # loop ran on time; a loaded machine holds up either. 5 lags after, the transient is
    # under 1 % of the jump. (The 8 ms of staleness allowed add at most A w 8 ms = 0.0075 rad.)
    keep = (steady(stamps, [all_stamps], [2.5 * 0.005], 5 * lag)
            & ~stale_reference(stamps, all_stamps, received, made, 0.01 + 0.008, 5 * lag))
    gain, phase = 1.0 / math.hypot(1.0, omega * lag), math.atan(omega * lag)
    expected = amplitude * gain * np.sin(omega * (stamps - t0) - phase)
    error = np.abs(y[:, 0] - expected)
    print(f'sine tracking error (lag {lag} s): median {np.median(error):.2e}, p95 '
          f'{np.percentile(error, 95):.2e}, max {error.max():.2e} rad over {len(stamps)} states; '
          f'with a fresh reference: max {error[keep].max():.2e} rad over {keep.sum()} states')
    assert keep.sum() > 50  # 0.25 s of states at least (two hogs: 91-355 of ~390 seen)
    assert np.median(error) < 0.005
    assert error[keep].max() < 0.01
    # Joint b: the sine needs 0.94 rad/s; the robot never exceeds 0.6 and does reach it.
    stamps, y, v = g.recorded()
    assert np.abs(v[:, 1]).max() <= v_max[1] + 1e-9
    assert np.abs(v[:, 1]).max() >= 0.99 * v_max[1]
    assert np.abs(v[:, 0]).max() <= v_max[0] + 1e-9
    assert accelerations(stamps, v).max(axis=0).tolist() <= [a * (1 + 1e-6) for a in a_max]
    assert g.robot.rejected_commands == 0


def test_trajectory_mode_plan_is_played_on_its_stamps(graph_factory):
    """
    Play a whole plan stamped with the ROS time of its t = 0.

    Without lag and limits the robot is exactly on the (Hermite-interpolated) plan at every
    state's stamp.
    """
    g = graph_factory(joint_names=['a', 'b'], rate_hz=250.0)
    times = 0.01 * np.arange(1, 101)
    s = times / times[-1]
    y = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5   # minimum jerk 0 -> 1 over 1 s
    yd = (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4) / times[-1]
    t0 = g.now() + 0.2
    g.command_pub.publish(trajectory(['a', 'b'], [
        point([y[i], -y[i]], [yd[i], -yd[i]], times[i]) for i in range(times.size)],
        stamp_ns=g.stamp_ns(t0)))
    g.wait_stamp(t0 + 1.2)
    stamps, pos, vel = g.recorded(t0 + 0.01, t0 + 1.0)
    s = (stamps - t0) / times[-1]
    expected = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    error = np.abs(pos[:, 0] - expected).max()
    print(f'trajectory mode: max |measured - plan| {error:.1e} rad over {len(stamps)} states')
    assert error < 1e-6
    np.testing.assert_allclose(pos[:, 1], -pos[:, 0], atol=1e-12)
    # The velocity published is the one over the step just taken (as position-commanded mock
    # hardware reports it): compare on consecutive states.
    dt = np.diff(stamps)
    step = dt < 1.5 / 250.0
    s_before = (stamps[1:] - dt - t0) / times[-1]
    before = 10 * s_before ** 3 - 15 * s_before ** 4 + 6 * s_before ** 5
    np.testing.assert_allclose(vel[1:, 0][step], ((expected[1:] - before) / dt)[step],
                               atol=1e-4)
    # Before its t = 0 the robot stood (it interpolates only towards the first point).
    early, pos_early, _ = g.recorded(end=t0)
    assert np.abs(pos_early).max() < 1e-4
    # After its end the robot stands on the last point. A state's velocity is that of the
    # step before it, so judge the states whose previous state is past the end too (under
    # load a stall can make the first step after the end start before it).
    stamps, pos, _ = g.recorded(t0 + 1.0 + 0.01)
    _, _, vel = g.recorded(t0 + 1.0)
    assert len(stamps) > 10 and np.all(pos[:, 0] == 1.0) and np.all(vel[1:] == 0.0)


def test_held_joints_hold_exactly_at_runtime_and_release_within_limits(graph_factory):
    v_max, a_max = 1.0, 5.0
    g = graph_factory(joint_names=['a', 'b'], rate_hz=200.0, velocity_max=[v_max],
                      acceleration_max=[a_max])
    rejected = g.set_held(['c'])
    assert not rejected.successful and 'unknown' in rejected.reason
    t0 = g.now() + 0.1
    times = np.linspace(0.1, 3.0, 30)
    g.command_pub.publish(trajectory(['a', 'b'], [point([0.2 * t, 0.2 * t], None, t)
                                                  for t in times], g.stamp_ns(t0)))
    wait_for(lambda: g.latest()[2][0] > 0.1, 10.0, 'joint a moving')
    assert g.set_held(['a']).successful
    applied = (g.robot.held_changed_ns - g.base_ns) * 1e-9  # later states: 'a' held
    g.wait_stamp(applied + 0.5)
    stamps, pos, vel = g.recorded(applied + 1e-6)
    assert np.all(pos[:, 0] == pos[0, 0]) and np.all(vel[:, 0] == 0.0)
    assert pos[-1, 1] - pos[0, 1] > 0.05  # b went on
    held_at = pos[0, 0]
    assert g.set_held([]).successful
    released = (g.robot.held_changed_ns - g.base_ns) * 1e-9
    g.wait_stamp(t0 + 3.0 + 0.5)
    stamps, pos, vel = g.recorded(released + 1e-6)
    assert pos[-1, 0] - held_at > 0.1
    assert np.abs(vel).max() <= v_max + 1e-9
    assert accelerations(stamps, vel).max() <= a_max * (1 + 1e-6)
    np.testing.assert_allclose(pos[-1], [0.6, 0.6], atol=1e-9)


def test_malformed_commands_are_refused_and_the_state_keeps_coming(graph_factory):
    g = graph_factory(joint_names=['a', 'b'], rate_hz=100.0)
    g.command_pub.publish(trajectory(['a', 'b'], [point([0.2, -0.2], None, 0.05)]))
    wait_for(lambda: g.latest()[2] == [0.2, -0.2], 5.0, 'the good command reached')
    nan = float('nan')
    past = g.stamp_ns(g.now() - 5.0)
    bad = [
        trajectory(['a', 'c'], [point([1.0, 1.0])]),                  # unknown joint
        trajectory(['a'], [point([1.0])]),                             # missing joint
        trajectory(['a', 'b', 'c'], [point([1.0, 1.0, 1.0])]),        # extra joint
        trajectory(['a', 'a'], [point([1.0, 1.0])]),                  # repeated joint
        trajectory(['a', 'b'], [point([nan, 1.0])]),                   # NaN
        trajectory(['a', 'b'], [point([1.0, 1.0], [math.inf, 0.0])]),  # inf velocity
        trajectory(['a', 'b'], [point([1.0, 1.0, 1.0])]),             # 3 values, 2 names
        trajectory(['a', 'b'], []),                                    # no points
        trajectory(['a', 'b'], [point([1.0, 1.0], None, 0.2),          # time going back
                                point([2.0, 2.0], None, 0.1)]),
        trajectory(['a', 'b'], [point([1.0, 1.0], None, 0.5)], past),  # ended 4.5 s ago
    ]
    count = len(g.states)
    for msg in bad:
        g.command_pub.publish(msg)
    wait_for(lambda: g.robot.rejected_commands == len(bad), 5.0, 'every bad command refused')
    wait_for(lambda: len(g.states) > count + 30, 10.0, 'states after the bad commands')
    _, pos, _ = g.recorded()
    assert np.all(pos[count:] == [0.2, -0.2])
    warnings = wait_for(lambda: [m for m in g.logs if m.startswith('ignoring command')], 5.0,
                        'a warning on /rosout')
    # Throttled: ten refusals within a second give one or two warnings, not ten.
    assert 1 <= len(warnings) <= 2, warnings
    assert g.robot.accepted_commands == 1
    g.command_pub.publish(trajectory(['b', 'a'], [point([0.0, 0.5], None, 0.05)]))
    wait_for(lambda: g.latest()[2] == [0.5, 0.0], 5.0, 'a good command followed again')


def test_cartesian_mock_follows_poses_and_refuses_bad_ones(graph_factory):
    start = [0.45, 0.0, 0.35]
    g = graph_factory(space='cartesian', initial_positions=start, rate_hz=200.0,
                      velocity_max=[0.5], acceleration_max=[5.0], angular_velocity_max=1.0,
                      lag_time_constant=0.02)
    stamp, frame, pos, quat = g.latest()
    assert frame == 'base_link' and pos == start and quat == [0.0, 0.0, 0.0, 1.0]
    end = np.array([0.55, 0.25, 0.2])

    def pose(position, angle, frame_id='base_link') -> PoseStamped:
        msg = PoseStamped()
        msg.header.frame_id = frame_id
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = map(float, position)
        msg.pose.orientation.z, msg.pose.orientation.w = math.sin(angle / 2), math.cos(angle / 2)
        return msg

    t0 = g.now()
    stream(g, 1.0, lambda t: pose(start + (end - start) * min((t - t0) / 0.8, 1.0),
                                  0.5 * min((t - t0) / 0.8, 1.0)))
    for bad in (pose(end, 0.5, 'world'), pose([math.nan, 0, 0], 0.5)):
        g.command_pub.publish(bad)
    zero = pose(end, 0.5)
    zero.pose.orientation.z = zero.pose.orientation.w = 0.0
    g.command_pub.publish(zero)
    wait_for(lambda: g.robot.rejected_commands == 3, 5.0, 'three bad poses refused')
    wait_for(lambda: np.linalg.norm(np.array(g.latest()[2]) - end) < 1e-6, 10.0,
             'the robot at the last good pose')
    stamps, positions, quats = g.recorded()
    np.testing.assert_allclose(quats[-1], [0, 0, math.sin(0.25), math.cos(0.25)], atol=1e-6)
    dt = np.diff(stamps)
    speed = np.linalg.norm(np.diff(positions, axis=0), axis=1)[dt > 0] / dt[dt > 0]
    assert speed.max() <= 0.5 + 1e-9
    assert 'world' in g.robot.last_rejection or 'quaternion' in g.robot.last_rejection


@pytest.mark.parametrize('output_mode', ['stream', 'trajectory'])
def test_executor_plays_a_model_on_the_mock_robot(graph_factory, tmp_path, output_mode):
    """
    Play a model end to end: from the robot's measured state to the goal.

    The executor and the robot each spin on their own thread, as separate processes would.
    """
    from dmp_glde_ros.io import model_files
    from dmp_glde_ros.core.learning.fitting import fit_dmp
    from dmp_glde_ros.core.model.model import Model, Space
    from harness.data import joint_demos

    demo = joint_demos()[0]
    path = tmp_path / 'model.json'
    model_files.save(Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names)), path)
    start = demo.start + 0.05
    g = graph_factory(executor_params={'model_path': str(path), 'rate_hz': 100.0,
                                       'output_mode': output_mode},
                      joint_names=JOINTS, initial_positions=start.tolist(), rate_hz=200.0,
                      velocity_max=[3.0], acceleration_max=[40.0], lag_time_constant=0.02)
    ex = g.executor_node
    wait_for(lambda: ex.measured is not None, 10.0, "the executor's robot state")
    np.testing.assert_allclose(ex.measured, start, atol=1e-12)
    client = g.client.create_client(Trigger, '/executor/execute')
    assert client.wait_for_service(timeout_sec=10.0)
    future = client.call_async(Trigger.Request())
    wait_for(future.done, 10.0, '~/execute reply')
    reply = future.result()
    assert reply.success and 'measured state' in reply.message, reply.message
    wait_for(lambda: ex.state == 'finished', 20.0, 'the movement finished')
    final_error = ex.status()['final_error']
    assert final_error < 2e-3
    goal = demo.goal
    final = wait_for(lambda: (np.linalg.norm(np.array(g.latest()[2]) - goal) < 5e-3
                              and g.latest()), 10.0, 'the robot at the goal')
    stamps, positions, _ = g.recorded()
    gaps = np.diff(stamps)
    figures = (f'{output_mode}: robot {np.linalg.norm(np.array(final[2]) - goal):.2e} rad from '
               f'the goal, executor final_error {final_error:.2e}, {len(g.commands)} '
               f'command(s), longest gap between states {1e3 * gaps.max():.1f} ms')
    if output_mode == 'stream':
        # Tracking error: the robot's state against the latest setpoint received before it.
        received = np.array([c[0] for c in g.commands])
        sent = np.array([c[1] for c in g.commands])
        moving = (stamps >= received[0]) & (stamps <= received[-1])
        latest = np.searchsorted(received, stamps[moving], side='right') - 1
        error = np.linalg.norm(positions[moving] - sent[latest], axis=1)
        figures += f', tracking error max {error.max():.3f} rad, median {np.median(error):.3f}'
    print(figures)
    assert g.robot.rejected_commands == 0
    assert g.robot.accepted_commands >= 1


def test_docs_table_matches_the_schema():
    page = (REPO / 'docs' / 'robots.md').read_text(encoding='utf-8')
    section = page.split('## Simulated robot (`mock_robot`)', 1)[1].split('\n## ', 1)[0]
    assert schema_table(SCHEMA) in section


def test_installed_mock_robot_config_errors_are_one_fatal_line(tmp_path):
    exe = installed('mock_robot')
    broken = tmp_path / 'broken.yaml'
    broken.write_text('mock_robot:\n  ros__parameters:\n    rate_hz: fast\n')
    for extra, word in ((['-p', 'joint_names:=[a]', '-p', 'rate_hz:=50.0'], 'rate_hz'),
                        ([], 'joint_names'),
                        (['-p', 'joint_names:=[a]', '-p', 'space:=moon'], 'space'),
                        (['-p', 'joint_names:=[a, b]', '-p', 'velocity_max:=[1.0, 2.0, 3.0]'],
                         'velocity_max'),
                        (['--params-file', str(broken)], 'rate_hz')):
        result = subprocess.run([str(exe), '--ros-args', *extra], capture_output=True,
                                text=True, timeout=30)
        assert result.returncode == 1, (extra, result.stderr)
        assert 'Traceback' not in result.stderr, result.stderr
        fatal = [line for line in result.stderr.splitlines() if '[FATAL]' in line]
        assert len(fatal) == 1 and word in fatal[0], result.stderr


def test_installed_mock_robot_publishes_at_rate_and_stops_on_sigterm(tmp_path):
    robot = NodeProcess([installed('mock_robot'), '--ros-args', '-p', 'joint_names:=[j1, j2]',
                         '-p', 'initial_positions:=[0.5, -0.5]', '-p', 'rate_hz:=500.0',
                         '-p', 'executor_type:=events'], cwd=tmp_path)
    graph = Graph('mock_robot_installed_client')
    states = []
    graph.client.create_subscription(
        JointState, '/joint_states',
        lambda m: states.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9,
                                 list(m.name), list(m.position))),
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT))
    graph.start()
    try:
        wait_for(lambda: len(states) > 1000 or not robot.alive(), 30.0, '1000 states')
        assert robot.alive(), robot.output
        assert states[-1][1] == ['j1', 'j2'] and states[-1][2] == [0.5, -0.5]
        span = states[-1][0] - states[0][0]
        rate = (len(states) - 1) / span
        print(f'installed mock_robot: {rate:.0f} states/s received at rate_hz 500')
        assert rate > 100.0
    finally:
        graph.close()
        code = robot.stop(signal.SIGTERM)
    assert_clean_exit(robot, code)


def test_schema_documents_every_parameter():
    for spec in SCHEMA:
        assert spec.description and not re.search(r'\s$', spec.description), spec.name
    names = {spec.name for spec in SCHEMA}
    assert {'joint_names', 'initial_positions', 'command_topic', 'state_topic', 'rate_hz',
            'held_joints'} <= names
    runtime = {spec.name for spec in SCHEMA if not spec.read_only}
    assert runtime == {'held_joints'}


def test_config_yaml_matches_the_schema():
    """Every key of config/mock_robot.yaml is a parameter of the schema, of the right type."""
    import yaml

    data = yaml.safe_load((REPO / 'config' / 'mock_robot.yaml').read_text(encoding='utf-8'))
    values = data['mock_robot']['ros__parameters']
    by_name = {spec.name: spec for spec in SCHEMA}
    for name, value in values.items():
        assert name in by_name, name
        by_name[name].check(value)
    assert len(values['joint_names']) == len(values['initial_positions'])


@pytest.mark.parametrize('space', ['joint', 'cartesian'])
def test_a_default_qos_subscriber_receives_the_robot_state(graph_factory, space):
    """Reliable state, as joint_state_broadcaster publishes: ``create_subscription(.., 10)``."""
    extra = {} if space == 'joint' else {'space': 'cartesian'}
    g = graph_factory(joint_names=JOINTS[:2], **extra)
    received = []
    msg_type, topic = ((JointState, 'joint_states') if space == 'joint'
                       else (PoseStamped, 'current_pose'))
    g.client.create_subscription(msg_type, topic, received.append, 10)
    wait_for(lambda: len(received) >= 5, 10.0, f'5 states on a default-QoS {topic} subscriber')
