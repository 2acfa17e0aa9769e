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
The simulated arm (sim_robot) with the executor: real time, tracking, contact, Cartesian.

Each scenario starts the installed ``sim_robot`` and ``executor`` as processes (as a user
would), records the arm's ``/joint_states`` (or ``/current_pose``), the setpoints and both
nodes' statuses in this process, and reports:

- ``physics``: physics steps/s and real-time factor of sim_robot alone (real time, and with
  ``real_time_factor`` 0: as fast as it can) and with an executor streaming at 1 kHz beside it;
- ``joint``: the sample joint model (bags/joint_demos, first reach) played at 500 Hz from the
  model's start: tracking error (the state against the setpoint due at the state's stamp),
  median and max, final error, physics rate and real-time factor;
- ``contact``: a box on the demonstrated path; without phase stopping the largest contact
  force and tracking error; with it the hold, the box removed, completion, the largest
  setpoint step;
- ``cartesian``: the sample Cartesian model and the twisting demonstration (learned
  orientation) through the Cartesian interface.

    python bench/bench_sim_robot.py [--quick] [--hogs N] [--only physics,joint,...]

``--hogs N`` runs N busy processes beside it (the machine is shared: say so with the figures).
Results: bench/results/bench_sim_robot[_hogsN][_quick].json (or --out). The processes and the
recording client are in sim_bench_graph.py beside it. ROS traffic stays on loopback.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path
import subprocess
import sys
import tempfile
import time
from typing import Any, Dict, List

import numpy as np
from sim_bench_graph import Bench, fit, tracking

REPO = Path(__file__).resolve().parents[1]
START = [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8]


def _window_rate(statuses: List[dict]) -> Dict[str, float]:
    """Return physics steps/s and real-time factor from the first to the last status."""
    a, b = statuses[0], statuses[-1]
    wall = b['wall_time_s'] - a['wall_time_s']
    steps = b['physics_steps'] - a['physics_steps']
    return {'physics_steps_per_s': round(steps / wall, 1) if wall > 0 else 0.0,
            'real_time_factor': round((b['sim_time_s'] - a['sim_time_s']) / wall, 4)
            if wall > 0 else 0.0,
            'late_steps': b['late_steps'] - a['late_steps'], 'window_s': round(wall, 2)}


def scenario_physics(work: Path, model: str, seconds: float) -> dict:
    out = {}
    for label, rtf in (('alone_real_time', 1.0), ('alone_as_fast_as_it_can', 0.0)):
        bench = Bench(work, {'initial_positions': START, 'real_time_factor': rtf}, None)
        try:
            bench.wait(lambda: len(bench.sim_status) >= 1, 30.0, 'a status')
            first = len(bench.sim_status) - 1
            bench.wait(lambda: len(bench.sim_status) >= first + 1 + seconds, seconds + 30,
                       'statuses')
            out[label] = _window_rate(bench.sim_status[first:])
        finally:
            bench.close()
    bench = Bench(work, {'initial_positions': START},
                  {'model_path': model, 'rate_hz': 1000.0})
    try:
        movements = []
        deadline = time.monotonic() + seconds
        bench.wait(lambda: bench.sim_status, 30.0, 'a status')
        mark = len(bench.sim_status)
        while time.monotonic() < deadline or not movements:
            movements.append(bench.run_movement()['state'])
        window = bench.sim_status[mark - 1:]
        out['beside_executor_1kHz'] = dict(_window_rate(window), movements=movements,
                                           executor_late_ticks=bench.exec_status[-1].get(
                                               'late_ticks'))
    finally:
        bench.close()
    return out


def scenario_joint(work: Path, model: str) -> dict:
    bench = Bench(work, {'initial_positions': START},
                  {'model_path': model, 'rate_hz': 500.0})
    try:
        t0 = bench.now()
        done = bench.run_movement()
        result = tracking(bench.states, bench.setpoints, t_from=t0)
        result.update(controller_error_max=bench.controller_error(t0),
                      final_error_executor=done.get('final_error'),
                      final_error_robot=float(np.linalg.norm(
                          bench.states[-1][1] - np.array(done['goal']))),
                      state=done['state'], sim=bench.sim_stats())
        return result
    finally:
        bench.close()


def _path_box(model_path: str) -> str:
    """Return a box around the tool point's position 55 % along the model's rollout."""
    from dmp_glde_ros.io import model_files
    from dmp_glde_ros.physics import Arm

    model = model_files.load(model_path)
    positions = model.dmp.rollout(np.linspace(0.0, model.dmp.tau, 101)).positions
    arm = Arm()
    arm.reset(positions[55])
    p, _ = arm.ee_pose()
    return 'box %.4f %.4f %.4f 0.04 0.04 0.04' % tuple(p)


def scenario_controllers() -> dict:
    """Both joint controllers on a 2 s cosine reach (sample start -> goal), no ROS, no clock."""
    from dmp_glde_ros.physics import Arm, ControlMode, JointController

    goal = np.array([0.9, -0.1, 0.3, -1.4, 0.2, 1.8, 1.3])
    times = np.linspace(0.0, 2.0, 201)
    s = (1.0 - np.cos(np.pi * times / 2.0)) / 2.0
    ds = np.pi / 4.0 * np.sin(np.pi * times / 2.0)
    out = {}
    for mode in ControlMode:
        arm = Arm()
        arm.reset(START)
        controller = JointController(arm, mode)
        controller.hold(0.0)
        start = np.array(START)
        controller.command(0.0, times + 0.5, start + s[:, None] * (goal - start),
                           ds[:, None] * (goal - start))
        errors = []
        wall = time.perf_counter()
        for _ in range(3000):
            controller.reference(arm.time)
            arm.apply(controller.torques())
            arm.step()
            errors.append(float(np.linalg.norm(controller.ref_position - arm.positions())))
        wall = time.perf_counter() - wall
        out[mode.value] = {'tracking_error_max': max(errors),
                           'tracking_error_median_moving': float(np.median(errors[500:2500])),
                           'final_error': errors[-1], 'steps_per_s_python_loop': 3000 / wall,
                           'saturated_steps': controller.saturated_steps}
    return out


def _largest_step(setpoints, t_from=-np.inf) -> float:
    pos = np.array([s[1] for s in setpoints if s[0] >= t_from])
    return float(np.linalg.norm(np.diff(pos, axis=0), axis=1).max()) if len(pos) > 1 else 0.0


def scenario_contact(work: Path, model: str, gain: float, hold_s: float) -> dict:
    box = _path_box(model)
    out: Dict[str, Any] = {'box': box, 'phase_stop_gain': gain}
    bench = Bench(work, {'initial_positions': START, 'obstacles': [box]},
                  {'model_path': model, 'rate_hz': 500.0, 'max_duration_ratio': 3.0})
    try:
        t0 = bench.now()
        done = bench.run_movement()
        out['open_loop'] = dict(tracking(bench.states, bench.setpoints, t_from=t0),
                                contact_force_max=max(bench.forces), state=done['state'],
                                controller_error_max=bench.controller_error(t0),
                                final_error_robot=float(np.linalg.norm(
                                    bench.states[-1][1] - np.array(done['goal']))))
    finally:
        bench.close()
    bench = Bench(work, {'initial_positions': START, 'obstacles': [box]},
                  {'model_path': model, 'rate_hz': 500.0, 'phase_stop_gain': gain,
                   'max_duration_ratio': 100.0})
    marks = {}

    def remove_box_after_hold(b: Bench) -> None:
        b.wait(lambda: b.forces and b.forces[-1] > 1.0, 30.0, 'contact')
        marks['contact'] = b.now()
        time.sleep(hold_s)
        marks['release'] = b.now()
        marks['dmp_time_at_release'] = b.exec_status[-1].get('time')
        b.set_robot_parameter('obstacles', [])

    try:
        t0 = bench.now()
        done = bench.run_movement(timeout=120.0, during=remove_box_after_hold)
        held = tracking(bench.states, bench.setpoints, t_from=t0, t_to=marks['release'])
        out['phase_stopping'] = dict(
            held, contact_force_max=max(bench.forces), state=done['state'],
            controller_error_max_until_release=bench.controller_error(t0, marks['release']),
            hold_s=round(marks['release'] - marks['contact'], 3),
            dmp_time_at_release=marks['dmp_time_at_release'], tau=done.get('tau'),
            final_error_executor=done.get('final_error'),
            final_error_robot=float(np.linalg.norm(bench.states[-1][1]
                                                   - np.array(done['goal']))),
            largest_setpoint_step_after_release=_largest_step(bench.setpoints,
                                                              marks['release']),
            largest_setpoint_step_before_release=_largest_step(
                [s for s in bench.setpoints if s[0] < marks['release']]))
        out['tracking_error_ratio'] = (out['phase_stopping']['tracking_error_max']
                                       / out['open_loop']['tracking_error_max'])
    finally:
        bench.close()
    return out


def _ik_start(model_path: str) -> List[float]:
    """Joint positions whose tool pose is the Cartesian model's start (position, orientation)."""
    from dmp_glde_ros.io import model_files
    from dmp_glde_ros.physics import Arm, CartesianController, JointController

    model = model_files.load(model_path)
    arm = Arm()
    arm.reset(START)
    joint = JointController(arm)
    joint.hold(0.0)
    ik = CartesianController(arm, 0.5, gain=20.0)
    quat = model.start_orientation if model.start_orientation is not None else arm.ee_pose()[1]
    ik.command(0.0, model.dmp.start, quat)
    for _ in range(3000):
        q_ref, dq_ref = ik.step(arm.time, arm.timestep)
    return [float(v) for v in q_ref]


def scenario_cartesian(work: Path, model: str) -> dict:
    from dmp_glde_ros.core.orientation.rotations import angle_between as quaternion_angle

    start = _ik_start(model)
    bench = Bench(work, {'space': 'cartesian', 'initial_positions': start},
                  {'model_path': model, 'rate_hz': 100.0}, cartesian=True)
    try:
        t0 = bench.now()
        done = bench.run_movement()
        due = np.array([s[0] for s in bench.setpoints])
        pos_err, ang_err = [], []
        for stamp, p, q in bench.states:
            if stamp < max(t0, due[0]) or stamp > due[-1]:
                continue
            i = int(np.searchsorted(due, stamp, side='right')) - 1
            pos_err.append(float(np.linalg.norm(p - bench.setpoints[i][1])))
            ang_err.append(quaternion_angle(q, bench.setpoints[i][2]))
        last_p, last_q = bench.states[-1][1], bench.states[-1][2]
        return {'state': done['state'], 'start_joints': start,
                'position_error_median_m': float(np.median(pos_err)),
                'position_error_max_m': float(np.max(pos_err)),
                'orientation_error_median_rad': float(np.median(ang_err)),
                'orientation_error_max_rad': float(np.max(ang_err)),
                'final_position_error_m': float(np.linalg.norm(last_p - bench.setpoints[-1][1])),
                'final_orientation_error_rad': quaternion_angle(last_q, bench.setpoints[-1][2]),
                'final_error_executor': done.get('final_error'), 'sim': bench.sim_stats()}
    finally:
        bench.close()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--quick', action='store_true',
                        help='physics windows of 2 s, one Cartesian scenario')
    parser.add_argument('--hogs', type=int, default=0, help='busy processes beside it')
    parser.add_argument('--only', default='controllers,physics,joint,contact,cartesian')
    parser.add_argument('--phase-stop-gain', type=float, default=2e4)
    parser.add_argument('--out', default='', help='results file (default: bench/results/'
                        'bench_sim_robot[_hogsN][_quick].json)')
    args = parser.parse_args(argv)
    from dmp_glde_ros.loopback import confine_to_loopback

    confine_to_loopback([sys.executable, str(Path(__file__).resolve()),
                         *(sys.argv[1:] if argv is None else argv)])
    only = args.only.split(',')
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
            for _ in range(args.hogs)]
    results: Dict[str, Any] = {'hogs': args.hogs, 'quick': args.quick}
    try:
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            joint = fit(str(REPO / 'bags' / 'joint_demos'), work / 'joint.json',
                        '--topic', '/joint_states', '--segment', '0')
            if 'controllers' in only:
                results['controllers'] = scenario_controllers()
            if 'physics' in only:
                results['physics'] = scenario_physics(work, joint, 2.0 if args.quick else 5.0)
            if 'joint' in only:
                results['joint_500Hz'] = scenario_joint(work, joint)
            if 'contact' in only:
                results['contact'] = scenario_contact(work, joint, args.phase_stop_gain, 1.0)
            if 'cartesian' in only:
                cart = fit(str(REPO / 'bags' / 'cartesian_demos'), work / 'cart.json',
                           '--topic', '/demo_pose', '--segment', '0')
                results['cartesian_sample'] = scenario_cartesian(work, cart)
                if not args.quick:  # the bench test's run: one Cartesian scenario is enough
                    twist = fit(str(REPO / 'bags' / 'twisting_demo'), work / 'twist.json')
                    results['cartesian_twisting'] = scenario_cartesian(work, twist)
            for name in ('sim_robot.log', 'executor.log'):
                log = work / name
                if log.exists():
                    results[f'{name}_tail'] = log.read_text().splitlines()[-6:]
    finally:
        for hog in hogs:
            hog.kill()
    print(json.dumps(results, indent=1, default=float))
    suffix = f'_hogs{args.hogs}' if args.hogs else ''
    suffix += '_quick' if args.quick else ''
    out = Path(args.out) if args.out else \
        REPO / 'bench' / 'results' / f'bench_sim_robot{suffix}.json'
    out.write_text(json.dumps(results, indent=1, default=float) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
