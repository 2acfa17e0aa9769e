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
Figures of trained models.

Matplotlib is optional: it is imported inside the functions, so the package (and the nodes) work
without it; a missing matplotlib raises ImportError there.
"""
from __future__ import annotations

import os
import threading
from typing import Optional, Sequence, Tuple

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.learning.fitting import demo_grid
from dmp_glde_ros.core.model.model import Model
import numpy as np


def _reproduce(model: Model, demo: Trajectory) -> Trajectory:
    """Return the model played from the demonstration's start to its goal over its duration."""
    dmp = model.dmp.with_tau(demo.duration)
    return dmp.rollout(demo_grid(demo), start=demo.start, goal=demo.goal)


def training_report(demos: Sequence[Trajectory], before: Model, after: Model,
                    path: str | os.PathLike, title: str = '', kept: str = '') -> str:
    """
    Write a PNG comparing demonstrations with their reproductions before and after.

    Before and after LDS optimization.

    Rows: position, velocity, acceleration, forcing-term weights; one column per dimension.
    Each demonstration is drawn in black, its reproduction by ``before`` (default LDS
    parameters, own forcing term) dashed and by ``after`` (optimized LDS) solid. The weights
    row shows each dimension's weights over the basis index for both models.

    Parameters
    ----------
    demos
        demonstrations of D dimensions (SI units)
    title
        figure title; empty: one naming the mean RMSE before and after (computed here from
        the drawn reproductions) and, with ``kept``, which of the two training kept
    kept
        'default' or 'optimized': the LDS the training kept (named in the title)
    before, after
        models of D dimensions
    path
        PNG file to write (written to a temporary name, then renamed)

    Returns
    -------
    The path written.

    Raises
    ------
    ImportError
        If matplotlib is not installed.
    ValueError
        If there is no demonstration or the dimensions disagree.

    """
    from matplotlib.figure import Figure  # no pyplot: safe off the main thread, no GUI

    if not demos:
        raise ValueError('no demonstrations to plot')
    n_dims = demos[0].n_dims
    if before.dmp.n_dims != n_dims or after.dmp.n_dims != n_dims:
        raise ValueError(f'models and demonstrations disagree on dimensions ({n_dims})')
    names = list(after.names) or [f'dim {i}' for i in range(n_dims)]
    rmse_before, rmse_after = [], []
    fig = Figure(figsize=(2.6 * n_dims + 1.0, 9.0))
    fig.subplots_adjust(left=0.06, right=0.99, bottom=0.06, top=0.88, wspace=0.35, hspace=0.3)
    # Shared time axes and three ticks per axis: drawing ticks is most of a report's time
    # (28 axes for 7 joints: 2.2-3.1 s before, 1.0-1.7 s with this; docs/training.md).
    axes = fig.subplots(4, n_dims, squeeze=False)
    for d in range(n_dims):
        for r in (0, 1):
            axes[r, d].sharex(axes[2, d])
            axes[r, d].tick_params(labelbottom=False)
    for ax in axes.flat:
        ax.locator_params(nbins=3)
        ax.tick_params(labelsize='small')
    rows = ('position', 'velocity', 'acceleration')
    for demo in demos:
        repro = {'before': _reproduce(before, demo), 'after': _reproduce(after, demo)}
        for values, key in ((rmse_before, 'before'), (rmse_after, 'after')):
            error = repro[key].positions - demo.positions
            values.append(float(np.sqrt(np.mean(np.sum(error * error, axis=1)))))
        for r, attr in enumerate(('positions', 'velocities', 'accelerations')):
            for d in range(n_dims):
                ax = axes[r, d]
                ax.plot(demo.times - demo.times[0], getattr(demo, attr)[:, d], color='black',
                        lw=1.0)
                ax.plot(repro['before'].times, getattr(repro['before'], attr)[:, d],
                        color='tab:blue', ls='--', lw=1.0)
                ax.plot(repro['after'].times, getattr(repro['after'], attr)[:, d],
                        color='tab:red', lw=1.0)
    for d in range(n_dims):
        axes[0, d].set_title(names[d])
        axes[2, d].set_xlabel('t [s]')
        for model, style, label in ((before, {'color': 'tab:blue', 'ls': '--'}, 'default LDS'),
                                    (after, {'color': 'tab:red'}, 'optimized LDS')):
            if model.dmp.forcing is not None:
                w = model.dmp.forcing.weights[d]
                axes[3, d].plot(np.arange(w.size), w, marker='o', ms=3, label=label, **style)
        axes[3, d].set_xlabel('basis function')
    for r, name in enumerate(rows + ('weights',)):
        axes[r, 0].set_ylabel(name)
    axes[3, 0].legend(fontsize='small')

    def mean(values):
        return f'{np.mean(values):.3g}' if len(values) else 'n/a'

    fig.suptitle(title or (f'{len(demos)} demonstration(s) (black); reproduction with\n'
                           f'default LDS (blue dashed, position RMSE {mean(rmse_before)}) and '
                           f'optimized LDS (red, {mean(rmse_after)})'
                           + (f'; kept: {kept} LDS' if kept else '')))
    path = os.fspath(path)
    root, ext = os.path.splitext(path)
    # Per process and thread: a report drawn in the background may overlap the next one.
    tmp = f'{root}.tmp{os.getpid()}_{threading.get_ident()}{ext or ".png"}'
    try:
        fig.savefig(tmp, dpi=80, format='png')
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return path


def demo_plot(path: str | os.PathLike, times: np.ndarray, setpoints: np.ndarray, model: Model,
              new_goal: np.ndarray, switch_time: float, bag_name: str,
              robot: Optional[Tuple[np.ndarray, np.ndarray]] = None) -> str:
    """
    Write the demo's PNG: setpoints, the robot's measured positions, the model's own path.

    Parameters
    ----------
    path
        PNG file to write.
    times
        (N,) s since ``~/execute``.
    setpoints
        (N, D) positions sent, rad.
    model
        the trained model.
    new_goal
        (D,) the goal after the switch.
    switch_time
        when the goal moved, s.
    bag_name
        named in the title.
    robot
        (stamps (K,) s on the axis of ``times``, measured positions (K, D) rad) of the robot
        the setpoints were played on; None: no robot.

    Returns
    -------
    The path written.

    Raises
    ------
    ImportError
        If matplotlib is not installed.

    """
    from matplotlib.figure import Figure

    ref = model.dmp.rollout(model.dmp.time_grid(0.01, 2.0))
    fig = Figure(figsize=(9, 5))
    ax = fig.subplots()
    for j in range(setpoints.shape[1]):
        line, = ax.plot(times, setpoints[:, j], lw=1.8,
                        label=model.names[j] if model.names else None)
        ax.plot(ref.times, ref.positions[:, j], ls=':', color=line.get_color(), lw=1)
        if robot is not None:
            ax.plot(robot[0], robot[1][:, j], ls='--', color=line.get_color(), lw=1.2)
        ax.axhline(new_goal[j], color=line.get_color(), lw=0.5, alpha=0.5)
    ax.axvline(switch_time, color='k', ls='--', lw=1)
    ax.text(switch_time, ax.get_ylim()[1], ' goal moves', va='top')
    ax.set_xlabel('time since ~/execute (s)')
    ax.set_ylabel('position (rad)')
    what = ('executor setpoints (solid), mock_robot measured (dashed), ' if robot is not None
            else 'executor setpoints (solid) vs ')
    ax.set_title(f'{what}model from its start to the trained goal (dotted); {bag_name}',
                 fontsize=9)
    if robot is not None and robot[0].size:
        ax.set_xlim(min(0.0, float(robot[0][0])), max(float(times[-1]), float(robot[0][-1])))
    ax.legend(fontsize=7, ncol=4)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    return os.fspath(path)
