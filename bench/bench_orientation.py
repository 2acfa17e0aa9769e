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
Learned orientation (issue 12): our orientation DMP against movement_primitives' CartesianDMP.

Side by side on the same demonstrations with the same number of basis functions (10):
orientation error (max and RMSE over the demonstration's time steps, deg) of our IJS, KUL and
SCT (default LDS parameters) and of ``CartesianDMP`` (Ude et al. 2014, its defaults), the
per-step time of a 7-D pose step (our ``PoseStepper``: position ``VectorStepper`` +
``QuaternionStepper``; theirs: ``CartesianDMP.step``), and the angular-acceleration jump
when the orientation goal moves by 30 deg mid-movement (100 Hz, goal filter T = 0.05 s).

Demonstrations: the two generated twisting ones (``experiments/twisting_demos.py``) and the
reaches of the sample bag ``bags/cartesian_demos`` (pure yaw, sign flips). The datasets in
../shared/datasets hold positions only.

    python bench/bench_orientation.py [--json bench/results/bench_orientation.json] [--quick]

``--quick`` skips the LDS comparison (it runs the optimizer) and writes no JSON unless
``--json`` is given.
"""
from __future__ import annotations

import argparse
from dataclasses import replace
import json
import math
import os
import time

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.execution.pose_stepper import PoseStepper
from dmp_glde_ros.core.execution.quaternion_stepper import QuaternionStepper
from dmp_glde_ros.core.execution.vector_stepper import VectorStepper
from dmp_glde_ros.core.learning.fitting import fit_dmp
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.core.orientation.dmp import angle_between, fit_orientation_dmp
from dmp_glde_ros.core.orientation.rotations import multiply as _multiply
from dmp_glde_ros.experiments.twisting_demos import axis_angle, off_geodesic_deg
from dmp_glde_ros.experiments.twisting_demos import twisting_demos
import numpy as np


N_BASIS = 10
HERE = os.path.dirname(os.path.abspath(__file__))


def _bag_demos():
    """Return the sample bags' pose demonstrations, read and cleaned as the trainer does."""
    from dmp_glde_ros.io.demos import DemoOptions, load_demonstrations

    out = {}
    for bag, label in (('twisting_demo', 'twisting_demo_bag'),
                       ('cartesian_demos', 'sample_bag_reach')):
        path = os.path.join(HERE, '..', 'bags', bag)
        demos = load_demonstrations(path, DemoOptions(topic='/demo_pose'))
        for i, demo in enumerate(demos):
            name = label if len(demos) == 1 else f'{label}{i}'
            out[name] = (demo.times - demo.times[0], demo.positions, demo.orientations)
    return out


def lds_choice_rows(demos):
    """
    Orientation error with the default shared LDS set vs one optimized as the trainer would.

    The optimized set: PI^BB, coupled, on the tangent trajectory, the trainer's default cost
    (forcing_targets, u = 1e4); docs/training.md, "Learned orientation", explains the choice.
    """
    from dmp_glde_ros.core.learning.training import Cost, OptimizationSettings
    from dmp_glde_ros.core.orientation.model import orientation_errors_deg, train_orientation

    settings = OptimizationSettings(cost=Cost.FORCING_TARGETS, goal_weight=1e4)
    rows = []
    for name, (times, positions, quats) in demos.items():
        demo = replace(Trajectory.from_positions(times, positions), orientations=quats)
        for formulation in Formulation:
            row = {'name': name, 'formulation': formulation.value}
            for label, chosen in (('default', None), ('optimized', settings)):
                model, _ = train_orientation(formulation, [demo], chosen, N_BASIS)
                errors = orientation_errors_deg(model, demo)
                row[label] = {'max_deg': float(errors.max()),
                              'rmse_deg': float(np.sqrt(np.mean(errors ** 2))),
                              'weights_std': float(np.std(model.dmp.forcing.weights))}
            rows.append(row)
    return rows


def _errors(reproduced, demonstrated):
    deg = np.degrees(angle_between(reproduced, demonstrated))
    return float(deg.max()), float(np.sqrt(np.mean(deg ** 2)))


def _theirs(times, positions, quats):
    from movement_primitives.dmp import CartesianDMP

    dt = float(times[1] - times[0])
    dmp = CartesianDMP(execution_time=float(times[-1]), dt=dt, n_weights_per_dim=N_BASIS)
    y = np.hstack([positions, quats[:, [3, 0, 1, 2]]])      # (w, x, y, z)
    dmp.imitate(times, y)
    dmp.configure(start_y=y[0], goal_y=y[-1])
    _, out = dmp.open_loop()
    n = min(len(out), len(times))
    repro = out[:n, [4, 5, 6, 3]]
    err = _errors(repro, quats[:n])
    dmp.configure(start_y=y[0], goal_y=y[-1])
    dmp.t, dmp.last_t = 0.0, 0.0
    state, velocity = y[0].copy(), np.zeros(6)
    steps = len(times) - 1
    t0 = time.perf_counter()
    for _ in range(steps):
        state, velocity = dmp.step(state, velocity)
    return err, (time.perf_counter() - t0) / steps


def _our_step_time(times, positions, quats, model):
    dt = float(times[1] - times[0])
    position = fit_dmp(Formulation.SCT, Trajectory.from_positions(times, positions),
                       n_basis=N_BASIS)
    pose = PoseStepper(VectorStepper(position, dt), QuaternionStepper(model, dt, 0.05))
    best = math.inf
    for _ in range(5):
        pose.reset(positions[0], quats[0], positions[-1], quats[-1])
        t0 = time.perf_counter()
        for _ in range(len(times) - 1):
            pose.step()
        best = min(best, (time.perf_counter() - t0) / (len(times) - 1))
    return best


def _switch_run(model, dt, time_constant, new_goal, switch_time=0.6, duration=3.0):
    stepper = QuaternionStepper(model, dt, time_constant)
    stepper.reset(model.start, model.goal)
    switch = int(round(switch_time / dt))
    accs = []
    for i in range(int(round(duration / dt))):
        if i == switch and new_goal is not None:
            stepper.set_goal(new_goal)
        stepper.step()
        accs.append(stepper.angular_acceleration)
    jumps = np.abs(np.diff(np.array(accs), axis=0)).max(axis=1)
    return jumps, switch, stepper


def goal_switch_rows(models, dt=0.01):
    rows = []
    for formulation in Formulation:
        model = models[formulation]
        new_goal = _multiply(axis_angle([0, 1, 0], math.radians(30.0)), model.goal)
        for time_constant in (0.05, 0.0):
            base, _, _ = _switch_run(model, dt, time_constant, None)
            jumps, k, stepper = _switch_run(model, dt, time_constant, new_goal)
            window = jumps[k - 1:k + int(0.5 / dt)]
            rows.append({'formulation': formulation.value, 'filter_time_constant': time_constant,
                         'dt': dt, 'jump_at_switch': float(jumps[k - 1]),
                         'largest_change_after_switch': float(window.max()),
                         'largest_ordinary_change': float(base.max()),
                         'ratio': float(window.max() / base.max()),
                         'final_error_deg': float(np.degrees(angle_between(
                             stepper.quaternion, new_goal)))})
    return rows


def position_switch_rows(times, positions, dt=0.01, switch_time=0.6, duration=3.0):
    """Measure the same switch for the position of the yaw_roll reach: goal moved by 0.1 m in x."""
    rows = []
    demo = Trajectory.from_positions(times, positions)
    for formulation in Formulation:
        dmp = fit_dmp(formulation, demo, n_basis=N_BASIS)
        for time_constant in (0.05, 0.0):
            changes = []
            for new_goal in (None, dmp.goal + np.array([0.1, 0.0, 0.0])):
                stepper = VectorStepper(dmp, dt, time_constant)
                stepper.reset(dmp.start, dmp.goal)
                switch, accs = int(round(switch_time / dt)), []
                for i in range(int(round(duration / dt))):
                    if i == switch and new_goal is not None:
                        stepper.set_goal(new_goal)
                    stepper.step()
                    accs.append(stepper.acceleration.copy())
                changes.append(np.abs(np.diff(np.array(accs), axis=0)).max(axis=1))
            base, jumps = changes
            window = jumps[switch - 1:switch + int(0.5 / dt)]
            rows.append({'formulation': formulation.value, 'filter_time_constant': time_constant,
                         'dt': dt, 'jump_at_switch': float(jumps[switch - 1]),
                         'largest_change_after_switch': float(window.max()),
                         'largest_ordinary_change': float(base.max()),
                         'ratio': float(window.max() / base.max())})
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('--json', default=None, help='where the results go (default: '
                        'bench/results/bench_orientation.json; --quick: nowhere)')
    parser.add_argument('--quick', action='store_true',
                        help='skip the LDS comparison (the optimizer), write no JSON by default')
    args = parser.parse_args()
    if args.json is None and not args.quick:
        args.json = os.path.join(HERE, 'results', 'bench_orientation.json')
    demos = dict(twisting_demos())
    try:
        demos.update(_bag_demos())
    except (OSError, ValueError) as err:
        print(f'sample bag skipped: {err}')
    try:
        import movement_primitives  # noqa: F401
        have_theirs = True
    except ImportError:
        have_theirs = False
        print('movement_primitives not installed: its columns are skipped '
              '(pip install -r bench/requirements.txt -c constraints.txt)')
    result = {'n_basis': N_BASIS, 'demonstrations': [], 'goal_switch': []}
    print(f'orientation error, deg (max / RMSE), {N_BASIS} basis functions; '
          '7-D pose step, us')
    head = ''.join(f'{f.value:>16}' for f in Formulation)
    print(f'{"demonstration":<22}{"off-geod.":>10}{head}{"CartesianDMP":>16}'
          f'{"ours us":>9}{"theirs us":>10}')
    yaw_roll_models = {}
    for name, (times, positions, quats) in demos.items():
        row = {'name': name, 'n_samples': int(len(times)), 'duration': float(times[-1]),
               'off_geodesic_deg': off_geodesic_deg(quats)}
        cells = ''
        for formulation in Formulation:
            model = fit_orientation_dmp(formulation, times, quats, n_basis=N_BASIS)
            if name == 'yaw_roll':
                yaw_roll_models[formulation] = model
            worst, rmse = _errors(model.rollout(times).quaternions, quats)
            row[formulation.value] = {'max_deg': worst, 'rmse_deg': rmse}
            cells += f'{worst:>9.3f}/{rmse:<6.3f}'
        row['ours_step_us'] = 1e6 * _our_step_time(times, positions, quats, model)
        line = f'{name:<22}{row["off_geodesic_deg"]:>10.1f}{cells}'
        if have_theirs:
            (worst, rmse), step = _theirs(times, positions, quats)
            row['cartesian_dmp'] = {'max_deg': worst, 'rmse_deg': rmse}
            row['theirs_step_us'] = 1e6 * step
            line += f'{worst:>9.3f}/{rmse:<6.3f}{row["ours_step_us"]:>9.1f}'
            line += f'{row["theirs_step_us"]:>10.1f}'
        print(line)
        result['demonstrations'].append(row)
    print('\ngoal moved 30 deg about y at t = 0.6 s (yaw_roll), 100 Hz; '
          'angular acceleration change per tick, rad/s^2')
    print(f'{"formulation":<12}{"filter T":>9}{"at switch":>11}{"max after":>11}'
          f'{"ordinary":>10}{"ratio":>7}{"final deg":>11}')
    for r in goal_switch_rows(yaw_roll_models):
        result['goal_switch'].append(r)
        print(f'{r["formulation"]:<12}{r["filter_time_constant"]:>9.2f}'
              f'{r["jump_at_switch"]:>11.2f}{r["largest_change_after_switch"]:>11.2f}'
              f'{r["largest_ordinary_change"]:>10.2f}{r["ratio"]:>7.2f}'
              f'{r["final_error_deg"]:>11.1e}')
    print('\nthe same for the position (goal moved 0.1 m in x; KUL positions are never '
          'filtered), m/s^2')
    result['position_goal_switch'] = position_switch_rows(*demos['yaw_roll'][:2])
    for r in result['position_goal_switch']:
        print(f'{r["formulation"]:<12}{r["filter_time_constant"]:>9.2f}'
              f'{r["jump_at_switch"]:>11.2f}{r["largest_change_after_switch"]:>11.2f}'
              f'{r["largest_ordinary_change"]:>10.2f}{r["ratio"]:>7.2f}')
    if not args.quick:
        print('\norientation LDS: default shared set vs optimized (coupled, forcing_targets, '
              'u = 1e4): max deg / weight std')
        result['lds_choice'] = lds_choice_rows(demos)
        for r in result['lds_choice']:
            d, o = r['default'], r['optimized']
            print(f'{r["name"]:<22}{r["formulation"]:<6}{d["max_deg"]:>8.3f} /'
                  f'{d["weights_std"]:>7.1f}{o["max_deg"]:>10.3f} /{o["weights_std"]:>7.1f}')
    if args.json is None:
        return
    os.makedirs(os.path.dirname(args.json), exist_ok=True)
    with open(args.json, 'w', encoding='utf-8') as f:
        json.dump(result, f, indent=1)


if __name__ == '__main__':
    main()
