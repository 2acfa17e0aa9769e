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
What training hands the user: reproduction and moved-goal convergence, side by side.

For every dataset in ../shared/datasets (all trajectories), the twisting demonstrations'
reaches and 30 generated strokes that turn sharply at their start and end while still moving
(``experiments.stroke_demos``), for IJS / KUL / SCT at 10 and 30 basis functions:

- ``default``: the formulation's default LDS, gated forcing-term fit;
- ``paper``: the paper's two-phase training as the trainer ran it before (PI^BB on the
  ``forcing_targets`` cost, u = 1e4, decoupled, 25 x 10), then the same forcing fit;
- ``new``: the default training now (PI^BB on the ``reproduction`` cost, decoupled, then
  ``lds_selection`` best between it and the default LDS);
- ``mp``: movement_primitives' DMP with as many weights per dimension.

Per method: position RMSE median and p90 over the trajectories, the error left at 1.25 tau
for goals moved by +-30 % of the movement (the larger of the two; median and max over the
trajectories), the median smallest damping ratio d / (2 sqrt(k)), the fit time per
demonstration (median, ms), and for ``new`` how often it kept the optimized LDS.

    python bench/bench_fit_quality.py [--datasets ../shared/datasets] [--quick]
    python bench/bench_fit_quality.py --markdown     # the table of docs/training.md from the JSON

``--quick`` takes 3 trajectories per set and 10 basis functions (under a minute).
Results: bench/results/fit_quality.json (full) or fit_quality_quick.json.
"""
from __future__ import annotations

import argparse
import glob
import json
import os
import time

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.learning.costs import Cost
from dmp_glde_ros.core.learning.fitting import fit_dmp
from dmp_glde_ros.core.learning.lds_choice import train_selected
from dmp_glde_ros.core.learning.selection import LdsSelection, score_model
from dmp_glde_ros.core.learning.training import OptimizationSettings
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.experiments.stroke_demos import end_speed_ratio, stroke_demos
from dmp_glde_ros.experiments.twisting_demos import twisting_demos
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATASETS = ('stulp09compact', 'stulp13learning_meka', 'coathanger23')
GOAL_SHIFT = 0.3
PAPER = OptimizationSettings(cost=Cost.FORCING_TARGETS, goal_weight=1e4, decoupled=True)
NEW = OptimizationSettings(cost=Cost.REPRODUCTION, decoupled=True)


def load_sets(datasets: str, quick: bool) -> dict:
    sets = {}
    for name in DATASETS:
        paths = sorted(glob.glob(os.path.join(datasets, name, 'traj*.txt')))
        if not paths:
            raise SystemExit(f'no trajectories in {os.path.join(datasets, name)}')
        sets[name] = [Trajectory.load_text(p) for p in paths[:3 if quick else None]]
    sets['twisting_reaches'] = [Trajectory.from_positions(t, p)
                                for t, p, _ in twisting_demos().values()]
    sets['strokes'] = stroke_demos(6 if quick else 30)
    return sets


def _mp():
    try:
        from movement_primitives.dmp import DMP
    except ImportError:
        return None
    return DMP


def mp_figures(dmp_class, demo: Trajectory, n_basis: int):
    """(RMSE, moved-goal error at 1.25 tau, fit seconds) of movement_primitives' DMP."""
    dt = float(demo.times[1] - demo.times[0])
    t0 = time.perf_counter()
    dmp = dmp_class(n_dims=demo.n_dims, execution_time=demo.duration, dt=dt,
                    n_weights_per_dim=n_basis)
    dmp.imitate(demo.times, demo.positions)
    seconds = time.perf_counter() - t0
    dmp.configure(start_y=demo.start, goal_y=demo.goal)
    _, y = dmp.open_loop()
    n = min(len(y), demo.n_samples)
    rmse = float(np.sqrt(np.mean(np.sum((y[:n] - demo.positions[:n]) ** 2, axis=1))))
    worst = 0.0
    for sign in (1.0, -1.0):
        goal = demo.goal + sign * GOAL_SHIFT * (demo.goal - demo.start)
        dmp.configure(start_y=demo.start, goal_y=goal)
        _, y = dmp.open_loop(run_t=1.25 * demo.duration)
        worst = max(worst, float(np.linalg.norm(y[-1] - goal)))
    return rmse, worst, seconds


def ours(method: str, formulation, demo: Trajectory, n_basis: int):
    """(score, fit seconds, kept the optimized LDS) of one of our trainings."""
    t0 = time.perf_counter()
    kept_optimized = None
    if method == 'default':
        dmp = fit_dmp(formulation, demo, None, n_basis)
    elif method == 'paper':
        dmp = train_selected(formulation, [demo], PAPER, n_basis,
                             policy=LdsSelection.OPTIMIZED).dmp
    else:
        chosen = train_selected(formulation, [demo], NEW, n_basis, policy=LdsSelection.BEST)
        dmp, kept_optimized = chosen.dmp, chosen.selection.kept == 'optimized'
    seconds = time.perf_counter() - t0
    return score_model(dmp, [demo], GOAL_SHIFT), seconds, kept_optimized


def summarize(rmse, goal, seconds, ratio=None, kept=None) -> dict:
    rmse, goal = np.asarray(rmse), np.asarray(goal)
    row = {'rmse_median_mm': 1e3 * float(np.median(rmse)),
           'rmse_p90_mm': 1e3 * float(np.percentile(rmse, 90)),
           'goal_error_median_mm': 1e3 * float(np.median(goal)),
           'goal_error_max_mm': 1e3 * float(np.max(goal)),
           'fit_ms_median': 1e3 * float(np.median(seconds))}
    if ratio is not None:
        row['damping_ratio_median'] = float(np.median(ratio))
        row['damping_ratio_min'] = float(np.min(ratio))
    if kept is not None:
        row['kept_optimized'] = f'{int(np.sum(kept))}/{len(kept)}'
    return row


def criteria(rows) -> list:
    """
    Return which criteria fail, an empty list when all hold: the new training against the rest.

    Per set, formulation and basis size: new median <= 1.05x and p90 <= 1.10x the default
    LDS's, new median moved-goal error <= the default LDS's; SCT at 10 basis functions: new
    median and p90 <= movement_primitives'.
    """
    cells = {(r['set'], r['formulation'], r['n_basis'], r['method']): r for r in rows}
    failed = []
    for (name, form, n_basis, method), new in cells.items():
        if method != 'new':
            continue
        base = cells[(name, form, n_basis, 'default')]
        checks = [('median', new['rmse_median_mm'] <= 1.05 * base['rmse_median_mm']),
                  ('p90', new['rmse_p90_mm'] <= 1.10 * base['rmse_p90_mm']),
                  ('moved goal', new['goal_error_median_mm']
                   <= base['goal_error_median_mm'] * (1 + 1e-9))]
        mp = cells.get((name, 'mp', n_basis, 'mp'))
        if form == 'sct' and n_basis == 10 and mp is not None:
            checks += [('median vs mp', new['rmse_median_mm'] <= mp['rmse_median_mm']),
                       ('p90 vs mp', new['rmse_p90_mm'] <= mp['rmse_p90_mm'])]
        failed += [f'{name} {form} {n_basis}: {label}' for label, ok in checks if not ok]
    return failed


def markdown(path: str) -> str:
    """Return the table of docs/training.md: one row per set, formulation and basis size."""
    with open(path, encoding='utf-8') as f:
        rows = json.load(f)['rows']
    cells = {(r['set'], r['formulation'], r['n_basis'], r['method']): r for r in rows}
    lines = ['| set | form. | B | RMSE median / p90, mm: default LDS | paper | **new** | '
             'movement_primitives | moved goal: default | paper | **new** | mp | '
             'damping ratio paper / new | new kept optimized | fit ms new |',
             '|' + '---|' * 14]
    for r in rows:
        if r['method'] != 'default':
            continue
        key = (r['set'], r['formulation'], r['n_basis'])
        paper, new = cells[key + ('paper',)], cells[key + ('new',)]
        mp = cells.get((r['set'], 'mp', r['n_basis'], 'mp')) if r['formulation'] == 'sct' \
            else None

        def pair(row):
            return f'{row["rmse_median_mm"]:.3g} / {row["rmse_p90_mm"]:.3g}' if row else ''

        def goal(row):
            return f'{row["goal_error_median_mm"]:.3g}' if row else ''

        lines.append(f'| {r["set"]} | {r["formulation"].upper()} | {r["n_basis"]} | {pair(r)} | '
                     f'{pair(paper)} | **{pair(new)}** | {pair(mp)} | {goal(r)} | '
                     f'{goal(paper)} | **{goal(new)}** | {goal(mp)} | '
                     f'{paper["damping_ratio_median"]:.2f} / {new["damping_ratio_median"]:.2f} | '
                     f'{new["kept_optimized"]} | {new["fit_ms_median"]:.0f} |')
    return '\n'.join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument('--datasets', default=os.path.join(HERE, '..', '..', 'shared',
                                                           'datasets'))
    parser.add_argument('--quick', action='store_true')
    parser.add_argument('--json', default=None)
    parser.add_argument('--markdown', action='store_true',
                        help='print the table of docs/training.md from the results JSON and exit')
    args = parser.parse_args()
    out_path = args.json or os.path.join(
        HERE, 'results', 'fit_quality_quick.json' if args.quick else 'fit_quality.json')
    if args.markdown:
        print(markdown(out_path))
        with open(out_path, encoding='utf-8') as f:
            failed = criteria(json.load(f)['rows'])
        print('\ncriteria: ' + ('all hold' if not failed else 'FAILED ' + '; '.join(failed)))
        return
    sets = load_sets(args.datasets, args.quick)
    dmp_class = _mp()
    rows = []
    header = (f'{"set":<21}{"form":<5}{"B":>3} {"method":<8}{"RMSE med":>9}{"p90":>8}'
              f'{"goal med":>9}{"max":>8}{"zeta":>6}{"ms":>7}  kept')
    print(header)
    print('(mm; goal: error at 1.25 tau for goals moved +-30 %; zeta: median damping ratio)')
    for name, demos in sets.items():
        for formulation in Formulation:
            for n_basis in ((10,) if args.quick else (10, 30)):
                for method in ('default', 'paper', 'new', 'mp'):
                    if method == 'mp':
                        if dmp_class is None or formulation is not Formulation.SCT:
                            continue
                        figures = [mp_figures(dmp_class, d, n_basis) for d in demos]
                        row = summarize(*zip(*figures))
                    else:
                        results = [ours(method, formulation, d, n_basis) for d in demos]
                        scores = [r[0] for r in results]
                        row = summarize([s.rmse_mean for s in scores],
                                        [s.goal_error_max for s in scores],
                                        [r[1] for r in results],
                                        [s.damping_ratio for s in scores],
                                        [r[2] for r in results] if method == 'new' else None)
                    row.update({'set': name, 'n_trajectories': len(demos),
                                'formulation': formulation.value if method != 'mp' else 'mp',
                                'n_basis': n_basis, 'method': method})
                    rows.append(row)
                    print(f'{name:<21}{formulation.value:<5}{n_basis:>3} {method:<8}'
                          f'{row["rmse_median_mm"]:>9.3f}{row["rmse_p90_mm"]:>8.3f}'
                          f'{row["goal_error_median_mm"]:>9.3f}{row["goal_error_max_mm"]:>8.3f}'
                          f'{row.get("damping_ratio_median", float("nan")):>6.2f}'
                          f'{row["fit_ms_median"]:>7.1f}  {row.get("kept_optimized", "")}',
                          flush=True)
    strokes = sets['strokes']
    meta = {'goal_shift': GOAL_SHIFT, 'quick': bool(args.quick),
            'stroke_end_speed_ratio_median': float(np.median([end_speed_ratio(d)
                                                              for d in strokes])),
            'movement_primitives': dmp_class is not None}
    failed = criteria(rows)
    meta['criteria_failed'] = failed
    print('criteria: ' + ('all hold' if not failed else 'FAILED ' + '; '.join(failed)))
    os.makedirs(os.path.dirname(out_path), exist_ok=True)
    with open(out_path, 'w', encoding='utf-8') as f:
        json.dump({'meta': meta, 'rows': rows}, f, indent=1)
    print(f'wrote {out_path}')


if __name__ == '__main__':
    main()
