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
Phase stopping and the tracking watchdog, played on mock_robot with real rclpy.

One dimension of the robot is held still for 0.5 s in the middle of the movement (the mock's
``held_joints``, set through its parameter service). Without phase stopping the setpoints run
on: the tracking error grows and the robot jumps towards them on release. With it the DMP's
time slows with the error: the error stays small, nothing jumps, the movement completes at the
goal, and its path (time aside: both paths are compared by arc length) is the unobstructed
one. The same for a Cartesian model on the Cartesian mock (held ``x``). The watchdog test holds
a joint until the error passes ``max_tracking_error``.

Every wait is on a condition (a DMP time reached, a robot state stamped after an instant), and
every figure is computed from the robot's own stamps, so a loaded machine changes timing but
not what is judged. Run with ``-s`` to see the figures docs/executor.md quotes.
"""
from __future__ import annotations

from dataclasses import dataclass

from dmp_glde_ros.io import model_files
from harness.data import cartesian_demos, cartesian_model, joint_demos, joint_model
from harness.data import JOINTS, write_model
from harness.robot_graph import RobotGraph
from harness.ros import wait_for
import numpy as np
import pytest

LAG = 0.02           # the mock's first-order lag, s; the executor's tracking_delay
RATE = 100.0         # executor, Hz
# The robot here is a Python node on two shared cores: its state stream stalls by 100+ ms
# under load. These tests are about phase stopping and the tracking watchdog; the feedback
# watchdog (its default bound, the hold) is tested in test/nodes/test_executor_fail_closed.py.
FEEDBACK_AGE = 1.0
GAIN = 5e4           # phase_stop_gain of the joint model, 1/rad^2
CARTESIAN_GAIN = 2e5  # of the Cartesian model, 1/m^2
HOLD = 0.5           # s
HOLD_AT = 0.4        # fraction of tau (DMP time) at which the hold starts
# Feedback this old at most: a state period plus a tick period (a state waits for the next
# tick, and the tick for the next state). Older feedback widens the bounds: see judge.
NOMINAL_AGE = 1.0 / 200.0 + 1.0 / RATE
ROBOT = {'rate_hz': 200.0, 'lag_time_constant': LAG, 'acceleration_max': [40.0]}


@dataclass
class Run:
    """What one movement on the mock robot gave (times: ROS s since the graph started)."""

    stamps: np.ndarray        # robot state stamps (K,)
    robot: np.ndarray         # robot positions (K, D)
    sent_at: np.ndarray       # command arrival times (N,)
    sent: np.ndarray          # commanded positions (N, D)
    held: tuple               # (hold applied, released) or ()
    executor: dict            # the executor's status at the end
    tracking: np.ndarray      # |robot - command due at its stamp|, (M,)
    jump: float               # |latest command - robot| when released (0 without hold)
    dmp_time_held: float = 0.0  # how far the DMP's time advanced while the hold lasted, s


def tracking_errors(stamps, robot, sent_at, sent, delay=LAG, period=1.0 / RATE):
    """|robot(t) - command due at t - delay|; a command is due one period after arrival."""
    due = sent_at + period
    t = stamps - delay
    inside = (t >= due[0]) & (t <= due[-1])
    expected = np.stack([np.interp(t[inside], due, sent[:, j]) for j in range(sent.shape[1])],
                        axis=1)
    return np.linalg.norm(robot[inside] - expected, axis=1)


def by_arc_length(path: np.ndarray, n: int = 400) -> np.ndarray:
    """Resample ``path`` (K, D) at ``n`` points evenly spaced in arc length (time aside)."""
    steps = np.linalg.norm(np.diff(path, axis=0), axis=1)
    keep = np.concatenate([[True], steps > 1e-12])  # a pause adds no length
    path = path[keep]
    s = np.concatenate([[0.0], np.cumsum(steps[steps > 1e-12])])
    grid = np.linspace(0.0, s[-1], n)
    return np.stack([np.interp(grid, s, path[:, j]) for j in range(path.shape[1])], axis=1)


def path_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Largest distance between two paths after arc-length reparametrization, same units."""
    return float(np.linalg.norm(by_arc_length(a) - by_arc_length(b), axis=1).max())


def play(model_path: str, start, robot_params: dict, held: str = '', gain: float = 0.0,
         max_error: float = 0.0, expect: str = 'finished', mode: str = 'stream') -> Run:
    """Execute the model on a fresh mock robot; hold ``held`` for HOLD s at HOLD_AT tau."""
    executor = {'model_path': model_path, 'rate_hz': RATE, 'phase_stop_gain': gain,
                'tracking_delay': LAG, 'max_tracking_error': max_error, 'output_mode': mode,
                'max_feedback_age': FEEDBACK_AGE}
    g = RobotGraph(executor_params=executor, initial_positions=list(start),
                   **dict(ROBOT, **robot_params))
    try:
        ex = g.executor_node
        wait_for(lambda: ex.measured is not None, 10.0, "the executor's robot state")
        reply = g.client_trigger('/executor/execute')
        assert reply.success and 'measured state' in reply.message, reply.message
        window, dmp_time_held = (), 0.0
        if held:
            tau = ex.stepper.dmp.tau
            wait_for(lambda: ex.state != 'executing' or ex.stepper.time >= HOLD_AT * tau, 20.0,
                     'the middle of the movement')
            assert g.set_held([held]).successful
            dmp_time_at_hold = ex.stepper.time
            applied = (g.robot.held_changed_ns - g.base_ns) * 1e-9
            g.wait_stamp(applied + HOLD)
            assert g.set_held([]).successful
            dmp_time_held = ex.stepper.time - dmp_time_at_hold
            window = (applied, (g.robot.held_changed_ns - g.base_ns) * 1e-9)
        wait_for(lambda: ex.state not in ('executing', 'idle'), 30.0, 'the end of the movement')
        assert ex.state == expect, ex.message
        end = g.now()
        g.wait_stamp(end + 0.5)  # the robot settles behind its last setpoint
        status = ex.status()
        if status.get('tracking_fault'):
            fault = status['tracking_fault']
            fault['held_ros_time'] = (fault['held_ros_time_ns'] - g.base_ns) * 1e-9
        stamps, robot, _ = g.recorded()
        sent_at, sent = g.sent()
    finally:
        g.close()
    jump = 0.0
    if window:
        before = stamps <= window[1]
        last = np.searchsorted(sent_at, window[1], side='right') - 1
        jump = float(np.linalg.norm(sent[last] - robot[before][-1]))
    return Run(stamps, robot, sent_at, sent, window, status,
               tracking_errors(stamps, robot, sent_at, sent), jump, dmp_time_held)


def moving(run: Run) -> np.ndarray:
    """Return the robot's path from the first command's arrival on, (K', D)."""
    return run.robot[run.stamps >= run.sent_at[0]]


def peak_speed(model_path: str) -> float:
    """Return the model's fastest speed, the norm of its rollout's velocity (unit/s)."""
    dmp = model_files.load(model_path).dmp
    velocities = dmp.rollout(dmp.time_grid(1.0 / RATE)).velocities
    return float(np.linalg.norm(velocities, axis=1).max())


def latency_allowance(status: dict, speed: float) -> float:
    """
    Return how much further the error may get with the feedback age a run had.

    Until a tick's kappa comes from a state that shows the hold, the DMP (and in trajectory
    mode the controller playing the last plan) runs on at up to ``speed``: the error grows by
    ``speed`` times the age of that state beyond `NOMINAL_AGE`. A loaded machine delays
    states and ticks (stalls of 0.4 s were seen under two CPU hogs; the in-process mock robot
    stalls with them and lags its reference afterwards); the executor reports the age.
    """
    age = status['feedback_age_max_ms'] * 1e-3
    return speed * max(0.0, age - NOMINAL_AGE)


def judge(name: str, free: Run, blind: Run, stopping: Run, goal: np.ndarray, unit: str,
          speed: float):
    """
    Print the figures, then check what the issue asks of phase stopping.

    With feedback no older than `NOMINAL_AGE` the error, the jump and the path distance are
    at most 1/5 of those without phase stopping; older feedback (a loaded machine) adds what
    the DMP moves at ``speed`` (its fastest) over the extra age.
    """
    paths = {'without': path_distance(moving(blind), moving(free)),
             'with': path_distance(moving(stopping), moving(free))}
    commanded = path_distance(stopping.sent, free.sent)
    print(f'\n[{name}] unobstructed (phase stopping on): tracking error max '
          f'{free.tracking.max():.4f} {unit}, median {np.median(free.tracking):.4f}, '
          f'{free.sent_at[-1] - free.sent_at[0]:.2f} s of commands')
    for label, run in (('without', blind), ('with', stopping)):
        print(f'[{name}] held {HOLD} s, {label} phase stopping: tracking error max '
              f'{run.tracking.max():.4f} {unit}, jump on release {run.jump:.4f} {unit}, '
              f'path distance to the unobstructed (arc length) {paths[label]:.4f} {unit}, '
              f'final error {run.executor["final_error"]:.2e}, robot to goal '
              f'{np.linalg.norm(run.robot[-1] - goal):.2e}, '
              f'{run.sent_at[-1] - run.sent_at[0]:.2f} s of commands, lowest time_scaling '
              f'{run.executor.get("time_scaling_min", 1.0):.3f}')
    print(f'[{name}] commanded path with phase stopping vs unobstructed: {commanded:.2e} {unit}')
    allowance = latency_allowance(stopping.executor, speed)
    print(f'[{name}] feedback age max {stopping.executor["feedback_age_max_ms"]:.1f} ms with '
          f'phase stopping: allowance {allowance:.4f} {unit} at {speed:.3f} {unit}/s')
    # The error as the executor measured it (robot stamps against the setpoints it sent, at
    # their publish times): the figures above use the arrival times seen here, which a loaded
    # test process delays.
    errors = {label: run.executor['tracking_error_max'] for label, run in
              (('without', blind), ('with', stopping))}
    print(f'[{name}] tracking error max as the executor measured it: without '
          f'{errors["without"]:.4f} {unit}, with {errors["with"]:.4f} {unit}')
    # Without phase stopping the hold is a real disturbance, or the comparison says nothing.
    assert errors['without'] > 0.05 and blind.jump > 0.05
    assert errors['with'] <= errors['without'] / 5 + allowance
    assert stopping.jump <= blind.jump / 5 + allowance
    assert stopping.executor['state'] == 'finished'
    assert stopping.executor['final_error'] < 2e-3
    assert np.linalg.norm(stopping.robot[-1] - goal) < 5e-3
    assert paths['with'] <= paths['without'] / 5 + allowance
    # The commanded movement is the unobstructed one, stretched: the same path.
    assert commanded < 2e-3
    # It waited: the DMP's time stood (nearly) still while the robot was held, where without
    # phase stopping it ran on. Judged in DMP time: the wall-clock length of a movement also
    # stretches with the load (late ticks slow it down), which differs from run to run. Stale
    # feedback lets it run on at most that much longer before kappa reacts.
    print(f'[{name}] DMP time during the {HOLD} s hold: without {blind.dmp_time_held:.3f} s, '
          f'with {stopping.dmp_time_held:.3f} s')
    stale = max(0.0, stopping.executor['feedback_age_max_ms'] * 1e-3 - NOMINAL_AGE)
    assert stopping.dmp_time_held <= 0.5 * HOLD + stale


@pytest.fixture(scope='module')
def joint_case(tmp_path_factory):
    demo = joint_demos()[0]
    path = write_model(joint_model(demo), tmp_path_factory.mktemp('ps') / 'joint.json')
    return path, demo


@pytest.fixture(scope='module')
def cartesian_case(tmp_path_factory):
    demo = cartesian_demos()[0]
    path = write_model(cartesian_model(demo), tmp_path_factory.mktemp('ps') / 'cart.json')
    return path, demo


def test_held_joint_phase_stopping_waits_and_keeps_the_path(joint_case):
    path, demo = joint_case
    start = demo.start + 0.03
    robot = {'joint_names': JOINTS, 'velocity_max': [3.0]}
    free = play(path, start, robot, gain=GAIN)
    blind = play(path, start, robot, held='joint3')
    stopping = play(path, start, robot, held='joint3', gain=GAIN)
    judge('joint, joint3 held', free, blind, stopping, demo.goal, 'rad', peak_speed(path))


def test_held_cartesian_axis_phase_stopping_waits_and_keeps_the_path(cartesian_case):
    """Hold y, the axis this reach moves most along (0.25 m; x moves 0.1 m)."""
    path, demo = cartesian_case
    start = demo.start + np.array([0.02, -0.02, 0.01])
    robot = {'space': 'cartesian', 'velocity_max': [1.0], 'angular_velocity_max': 3.0,
             'initial_orientation': [float(v) for v in demo.orientations[0]]}
    free = play(path, start, robot, gain=CARTESIAN_GAIN)
    blind = play(path, start, robot, held='y')
    stopping = play(path, start, robot, held='y', gain=CARTESIAN_GAIN)
    judge('cartesian, y held', free, blind, stopping, demo.goal, 'm', peak_speed(path))


def test_watchdog_holds_the_last_setpoint_within_one_tick(joint_case):
    path, demo = joint_case
    limit = 0.05
    robot = {'joint_names': JOINTS, 'velocity_max': [3.0]}
    run = play(path, demo.start, robot, held='joint3', max_error=limit, expect='tracking_error')
    status = run.executor
    assert status['state'] == 'tracking_error'
    assert 'max_tracking_error' in status['message'] and 'joint3' in status['message']
    fault = status['tracking_fault']
    assert fault['error'] > limit and fault['limit'] == limit
    # Detected in a state callback, acted on by the next tick: at most one tick later.
    assert fault['held_tick'] - fault['detected_tick'] <= 1
    # Every setpoint from the hold on is the hold: the last one sent before it (reliable
    # delivery keeps the order, so a late one arriving after the instant is that one too).
    after = run.sent[run.sent_at >= fault['held_ros_time']]
    assert after.shape[0] >= 1
    np.testing.assert_array_equal(after, np.broadcast_to(after[0], after.shape))
    np.testing.assert_allclose(after[0], fault['held_position'], atol=1e-12)
    print(f'\n[watchdog] tracking error {fault["error"]:.4f} rad > {limit} (on '
          f'{fault["dimension"]}): held within {fault["held_tick"] - fault["detected_tick"]} '
          f'tick(s); {after.shape[0]} hold message(s), all equal')


def test_trajectory_mode_re_sends_the_plan_while_time_stretches(joint_case):
    """A controller playing whole plans gets a new one whenever the DMP falls behind it."""
    path, demo = joint_case
    robot = {'joint_names': JOINTS, 'velocity_max': [3.0]}
    plain = play(path, demo.start, robot, held='joint3', mode='trajectory')
    run = play(path, demo.start, robot, held='joint3', gain=GAIN, mode='trajectory')
    status = run.executor
    print(f'\n[trajectory mode, joint3 held] without phase stopping: {len(plain.sent)} plan, '
          f'executor tracking error max {plain.executor["tracking_error_max"]:.4f} rad; with: '
          f'{len(run.sent)} plans, tracking error max {status["tracking_error_max"]:.4f} rad, '
          f'final error {status["final_error"]:.2e}, feedback age max '
          f'{status["feedback_age_max_ms"]:.1f} ms, largest tick gap '
          f'{status["largest_gap_ms"]:.1f} ms')
    assert len(plain.sent) == 1 and len(run.sent) > 5
    assert status['state'] == 'finished' and status['final_error'] < 2e-3
    assert np.linalg.norm(run.robot[-1] - demo.goal) < 5e-3
    # The re-send cadence follows the ticks, which a loaded machine delays: the promise here is
    # that the robot is held back far less, not the stream mode's 1/5 (measured: 0.13 of it
    # on a quiet machine, 0.37 under two CPU hogs and a parallel test run), plus what stale
    # feedback allows (a 0.4 s stall under load once gave 0.149 rad with 0.48 s old feedback).
    allowance = latency_allowance(status, peak_speed(path))
    assert status['tracking_error_max'] <= plain.executor['tracking_error_max'] / 2 + allowance
