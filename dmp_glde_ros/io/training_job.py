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

"""The trainer's pipeline without ROS: bags -> demonstrations -> LDS fit -> forcing term -> Model.

`TrainingConfig` holds everything one training run needs (the trainer node builds it from its
parameters with `TrainingConfig.from_mapping`); `load_demonstrations` reads, cleans and
segments the bags (`dmp_glde_ros.io.demos`, `dmp_glde_ros.core.preprocessing`); `train`
optimizes the LDS parameters on the sum of the per-demonstration costs and fits one forcing
term to all demonstrations stacked in phase (`dmp_glde_ros.core.learning.fitting`); `run` does both and
writes the model atomically. Every problem raises ValueError with one sentence naming it.

Several demonstrations, one model: the LDS parameters are the ones that best explain all of
them without a forcing term; with ``forcing_scaling`` each demonstration is first scaled per
dimension onto the mean start and mean goal, so the forcing term learns the average *shape*
of the movements (not an average of differently sized ones); tau is the mean duration.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass, field, replace
import os
from typing import Any, Callable, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from dmp_glde_ros.core.dmp import Dmp

from dmp_glde_ros.core.formulations import Formulation

from dmp_glde_ros.core.lds import LdsParameters
from dmp_glde_ros.core.learning.fitting import evaluate, fit_forcing_term
from dmp_glde_ros.core.model_io import Model, Space
from dmp_glde_ros.io.model_files import save
from dmp_glde_ros.core.trajectory import Trajectory
from dmp_glde_ros.core.learning.training import Cost, OptimizationSettings, optimize_lds

COSTS = tuple(c.value for c in Cost)
TIME_BASES = ('header', 'receive')
NON_FINITE = ('drop', 'reject')
# Below this fraction of a dimension's range, start and goal count as equal (a movement
# there and back); beyond this factor a dimension hardly moved in one of the two (noise).
# Scaling by the ratio of amplitudes would then amplify noise: only translate.
SCALING_MIN_AMPLITUDE = 0.05
SCALING_MAX_FACTOR = 10.0

Progress = Callable[[Dict[str, Any]], None]


@dataclass(frozen=True)
class TrainingConfig:
    """One training run. Field meanings are those of the trainer node's parameters.

    ``rest_speed`` 0 and ``goal_cost_weight`` < 0 mean "automatic" (5 % of the peak speed;
    the chosen cost's own default weight). The defaults ``forcing_targets`` with u = 1e4
    were measured with ``bench/bench_trainer_cost_default.py`` (same held-out RMSE as
    ``acceleration``, forcing weights 2-3x smaller); ``windows`` is flat [t0, t1, t0, t1, ...] in s;
    ``segments`` empty means all demonstrations, otherwise 0-based indices into the list
    of all demonstrations of all bags, in ``bag_paths`` order.
    """

    bag_paths: Tuple[str, ...]
    model_path: str
    topic: str = ''
    joint_names: Tuple[str, ...] = ()
    parent_frame: str = ''
    child_frame: str = ''
    time_base: str = 'header'
    dt: float = 0.01
    cutoff_hz: float = 10.0
    non_finite: str = 'drop'
    rest_speed: float = 0.0
    min_rest: float = 0.3
    min_duration: float = 0.2
    windows: Tuple[float, ...] = ()
    trim: bool = True
    segments: Tuple[int, ...] = ()
    formulation: Formulation = Formulation.SCT
    optimize_lds: bool = True
    decoupled: bool = True
    n_basis: int = 10
    n_updates: int = 25
    n_samples: int = 10
    cost: str = 'forcing_targets'
    goal_cost_weight: float = 1e4
    seed: int = 0
    forcing_scaling: bool = True
    report: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, 'formulation', Formulation.parse(self.formulation))
        object.__setattr__(self, 'bag_paths', tuple(os.path.expanduser(p)
                                                    for p in self.bag_paths))
        object.__setattr__(self, 'model_path', os.path.expanduser(self.model_path))
        for name in ('joint_names', 'windows', 'segments'):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        if not self.model_path:
            raise ValueError('model_path is empty; set it to the file the model is written to')
        if self.cost not in COSTS:
            raise ValueError(f'cost must be one of {list(COSTS)}, got {self.cost!r}')
        if self.time_base not in TIME_BASES:
            raise ValueError(f'time_base must be one of {list(TIME_BASES)}, '
                             f'got {self.time_base!r}')
        if self.non_finite not in NON_FINITE:
            raise ValueError(f'non_finite must be one of {list(NON_FINITE)}, '
                             f'got {self.non_finite!r}')
        if len(self.windows) % 2:
            raise ValueError(f'windows must hold pairs [t0, t1, ...], got {len(self.windows)} '
                             'numbers')
        if any(i < 0 for i in self.segments):
            raise ValueError(f'segments must be indices >= 0, got {list(self.segments)}')
        if (self.parent_frame == '') != (self.child_frame == ''):
            raise ValueError('parent_frame and child_frame must be given together')
        if self.n_basis < 1 or self.n_updates < 1 or self.n_samples < 2:
            raise ValueError('n_basis and n_updates must be >= 1 and n_samples >= 2')

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> 'TrainingConfig':
        """Build from a dict such as the node's parameters (unknown keys are ignored)."""
        names = set(cls.__dataclass_fields__)
        kwargs = {k: v for k, v in values.items() if k in names}
        if 'bag_paths' not in kwargs or 'model_path' not in kwargs:
            raise ValueError('bag_paths and model_path are required')
        return cls(**kwargs)

    def with_bags(self, extra: Sequence[str]) -> 'TrainingConfig':
        """This configuration with ``extra`` bags appended."""
        return replace(self, bag_paths=tuple(self.bag_paths) + tuple(extra))

    def for_bags(self, bags: Sequence[str]) -> 'TrainingConfig':
        """This configuration on ``bags`` only, all of their demonstrations."""
        return replace(self, bag_paths=tuple(bags), segments=())

    def settings(self) -> OptimizationSettings:
        """The LDS optimizer's settings."""
        weight = None if self.goal_cost_weight < 0 else float(self.goal_cost_weight)
        return OptimizationSettings(cost=Cost(self.cost), goal_weight=weight,
                                    n_updates=self.n_updates, n_samples=self.n_samples,
                                    seed=self.seed, decoupled=self.decoupled)

    def bag_arguments(self) -> argparse.Namespace:
        """The options `dmp_glde_ros.io.demos.read_bag_demonstrations` reads."""
        windows = tuple(zip(self.windows[0::2], self.windows[1::2]))
        return argparse.Namespace(
            topic=self.topic or None, joint_names=list(self.joint_names) or None,
            parent_frame=self.parent_frame or None, child_frame=self.child_frame or None,
            time_base=self.time_base, dt=self.dt, cutoff_hz=self.cutoff_hz,
            non_finite=self.non_finite, rest_speed=self.rest_speed or None,
            min_rest=self.min_rest, min_duration=self.min_duration, windows=windows,
            no_trim=not self.trim)


@dataclass(frozen=True)
class Demonstrations:
    """The demonstrations selected for training and where each came from."""

    trajectories: Tuple[Trajectory, ...]
    sources: Tuple[Dict[str, Any], ...]
    space: Space
    n_found: int


def _space(msgtype: str) -> Space:
    from dmp_glde_ros.io.bags import JOINT_STATE, JOINT_TRAJECTORY

    return Space.JOINT if msgtype in (JOINT_STATE, JOINT_TRAJECTORY) else Space.CARTESIAN


def load_demonstrations(config: TrainingConfig) -> Demonstrations:
    """Read, clean and segment every bag of ``config``; keep the selected segments.

    Raises
    ------
    ValueError
        If there is no bag, a bag is unusable (the message names bag and problem), bags
        disagree on dimensions or space, or a segment index is out of range.
    """
    from dmp_glde_ros.io.demos import read_bag_demonstrations

    if not config.bag_paths:
        raise ValueError('bag_paths is empty; give at least one bag to train from')
    empty = [i for i, path in enumerate(config.bag_paths) if not path.strip()]
    if empty:
        raise ValueError(f'bag_paths entry {empty[0]} is an empty string')
    args = config.bag_arguments()
    found: List[Trajectory] = []
    sources: List[Dict[str, Any]] = []
    spaces = set()
    for path in config.bag_paths:
        bag = read_bag_demonstrations(path, args)
        spaces.add(_space(bag.msgtype))
        for i, (traj, seg) in enumerate(zip(bag.trajectories(), bag.segments)):
            sources.append({'bag': path, 'topic': bag.topic, 'msgtype': bag.msgtype,
                            'segment': i, 'start_time': seg.start_time,
                            'end_time': seg.end_time, 'duration': traj.duration,
                            'n_samples': traj.n_samples})
            found.append(traj)
    if len(spaces) > 1:
        raise ValueError('bags mix joint-space and Cartesian demonstrations; one model needs '
                         'one kind')
    first = found[0]
    for traj, src in zip(found, sources):
        if traj.n_dims != first.n_dims or traj.names != first.names:
            raise ValueError(f'demonstration {src["segment"]} of bag {src["bag"]!r} has '
                             f'dimensions {list(traj.names) or traj.n_dims}, the first one '
                             f'{list(first.names) or first.n_dims}; set joint_names')
    chosen = list(config.segments) or list(range(len(found)))
    bad = [i for i in chosen if i >= len(found)]
    if bad:
        raise ValueError(f'segments {bad} out of range: the bags hold {len(found)} '
                         f'demonstrations (indices 0..{len(found) - 1})')
    for k, i in enumerate(chosen):
        sources[i] = dict(sources[i], index=i)
    return Demonstrations(tuple(found[i] for i in chosen), tuple(sources[i] for i in chosen),
                          spaces.pop(), len(found))


# ------------------------------------------------------------------ forcing-term scaling


def common_endpoints(demos: Sequence[Trajectory]) -> Tuple[np.ndarray, np.ndarray]:
    """Mean start and mean goal of ``demos``, (D,) each."""
    return (np.mean([d.start for d in demos], axis=0), np.mean([d.goal for d in demos], axis=0))


def scale_to(demo: Trajectory, start: np.ndarray, goal: np.ndarray) -> Trajectory:
    """``demo`` mapped per dimension affinely so that it runs from ``start`` to ``goal``.

    y' = start + a (y - y0) with a = (goal - start) / (g - y0); velocities and accelerations
    scale by a. Where either amplitude is below `SCALING_MIN_AMPLITUDE` of the dimension's
    range, or |a| is beyond `SCALING_MAX_FACTOR` (or its inverse), a = 1 (translation only):
    the ratio of a near-zero amplitude is meaningless.
    """
    amplitude = demo.goal - demo.start
    target = goal - start
    span = np.ptp(demo.positions, axis=0)
    span = np.where(span > 0.0, span, 1.0)
    ok = ((np.abs(amplitude) >= SCALING_MIN_AMPLITUDE * span)
          & (np.abs(target) >= SCALING_MIN_AMPLITUDE * span))
    a = np.where(ok, target / np.where(ok, amplitude, 1.0), 1.0)
    a = np.where((np.abs(a) > SCALING_MAX_FACTOR) | (np.abs(a) < 1.0 / SCALING_MAX_FACTOR),
                 1.0, a)
    return Trajectory(demo.times, start + a * (demo.positions - demo.start),
                      a * demo.velocities, a * demo.accelerations, demo.orientations,
                      demo.names, demo.frame_id)


def _mean_quaternion(quats: Sequence[np.ndarray]) -> Optional[np.ndarray]:
    if not quats:
        return None
    ref = quats[0]
    aligned = [q if np.dot(q, ref) >= 0.0 else -q for q in quats]
    mean = np.mean(aligned, axis=0)
    return mean / np.linalg.norm(mean)


# ------------------------------------------------------------------ training


@dataclass(frozen=True)
class TrainingResult:
    """A trained model with what the report and the service reply need.

    ``baseline`` is the model with the default LDS parameters and its own fitted forcing
    term (what "before LDS optimization" means in the report).
    """

    model: Model
    baseline: Model
    demos: Tuple[Trajectory, ...]
    rmse: Tuple[float, ...]
    cost_before: Optional[float]
    cost_after: Optional[float]
    cost: str = ''
    model_path: str = ''
    report_path: str = ''
    notes: Tuple[str, ...] = field(default=())

    def summary(self) -> str:
        """One line: demonstrations used, cost before -> after, position RMSE, model path."""
        if self.cost_before is None:
            cost = 'LDS not optimized (default parameters)'
        else:
            cost = f'{self.cost} cost {self.cost_before:.4g} -> {self.cost_after:.4g}'
        rmse = np.asarray(self.rmse)
        text = (f'trained on {len(self.demos)} demonstration(s), {cost}, position RMSE '
                f'mean {rmse.mean():.4g} max {rmse.max():.4g}, model {self.model_path}')
        if self.report_path:
            text += f', report {self.report_path}'
        return text + ''.join(f'; {n}' for n in self.notes)


def _fit(formulation: Formulation, lds: LdsParameters, demos: Sequence[Trajectory],
         fit_demos: Sequence[Trajectory], n_basis: int) -> Dmp:
    forcing = fit_forcing_term(formulation, lds, fit_demos, n_basis)
    start, goal = common_endpoints(demos)
    tau = float(np.mean([d.duration for d in demos]))
    return Dmp(formulation, tau, start, goal, lds, forcing)


def train(config: TrainingConfig, demos: Sequence[Trajectory], space: Space = Space.GENERIC,
          sources: Sequence[Dict[str, Any]] = (), progress: Optional[Progress] = None
          ) -> TrainingResult:
    """Two-phase training on ``demos`` (evenly sampled, all of the same dimensions).

    Phase 1 optimizes the LDS parameters on the sum of the per-demonstration costs (skipped
    when ``config.optimize_lds`` is false); phase 2 fits one forcing term to all demos
    stacked in phase, after scaling each to the mean start and goal if
    ``config.forcing_scaling``. ``progress`` receives dicts: ``{'stage': ...}`` and, per
    optimizer update, ``{'stage': 'optimizing', 'update': i, 'cost': c}``.
    """
    if not demos:
        raise ValueError('no demonstrations to train on')
    emit = progress or (lambda event: None)
    formulation = config.formulation
    n_dims = demos[0].n_dims
    defaults = LdsParameters.defaults(formulation, n_dims)
    cost_before = cost_after = None
    record: Dict[str, Any] = {'optimized': False}
    lds = defaults
    if config.optimize_lds:
        emit({'stage': 'optimizing', 'n_updates': config.n_updates})
        fit = optimize_lds(formulation, list(demos), config.settings(),
                           progress=lambda i, c: emit({'stage': 'optimizing', 'update': int(i),
                                                       'n_updates': config.n_updates,
                                                       'cost': float(c)}))
        lds, cost_before, cost_after = fit.lds, float(fit.cost_before), float(fit.cost_after)
        record = dict(fit.as_record(), optimized=True)
    emit({'stage': 'fitting'})
    start, goal = common_endpoints(demos)
    fit_demos = ([scale_to(d, start, goal) for d in demos] if config.forcing_scaling
                 else list(demos))
    dmp = _fit(formulation, lds, demos, fit_demos, config.n_basis)
    base_dmp = _fit(formulation, defaults, demos, fit_demos, config.n_basis)
    rmse = tuple(evaluate(dmp, d).position_rmse for d in demos)
    base_rmse = tuple(evaluate(base_dmp, d).position_rmse for d in demos)
    first = demos[0]
    start_q = _mean_quaternion([d.orientations[0] for d in demos if d.orientations is not None])
    goal_q = _mean_quaternion([d.orientations[-1] for d in demos if d.orientations is not None])
    used = [dict(src, position_rmse=r) for src, r in zip(sources, rmse)] or \
        [{'index': i, 'position_rmse': r} for i, r in enumerate(rmse)]
    training = {
        'demonstrations': used,
        'segments': [src.get('index', i) for i, src in enumerate(used)],
        'formulation': formulation.value, 'n_basis': config.n_basis,
        'forcing_scaling': {'enabled': config.forcing_scaling, 'start': start.tolist(),
                            'goal': goal.tolist()},
        'cleaning': {'dt': config.dt, 'cutoff_hz': config.cutoff_hz,
                     'time_base': config.time_base},
        'optimization': record,
        'position_rmse': list(rmse),
        'position_rmse_default_lds': list(base_rmse),
    }
    model = Model(dmp, space, first.names, first.frame_id, start_q, goal_q, None, training)
    baseline = Model(base_dmp, space, first.names, first.frame_id, start_q, goal_q, None,
                     dict(training, position_rmse=list(base_rmse), optimization={
                         'optimized': False}))
    return TrainingResult(model, baseline, tuple(demos), rmse, cost_before, cost_after,
                          config.cost)


def run(config: TrainingConfig, progress: Optional[Progress] = None) -> TrainingResult:
    """Load the bags, train, write the model atomically and (optionally) the report PNG.

    Raises
    ------
    ValueError
        For any problem with the configuration, the bags or the output path.
    """
    emit = progress or (lambda event: None)
    folder = os.path.dirname(os.path.abspath(config.model_path))
    if not os.path.isdir(folder):
        raise ValueError(f'model_path {config.model_path!r}: folder {folder!r} does not exist')
    emit({'stage': 'loading', 'bags': list(config.bag_paths)})
    loaded = load_demonstrations(config)
    result = train(config, loaded.trajectories, loaded.space, loaded.sources, progress)
    save(result.model, config.model_path)
    result = replace(result, model_path=config.model_path)
    if config.report:
        result = _write_report(result, config.model_path)
    emit({'stage': 'done', 'summary': result.summary()})
    return result


def report_path_for(model_path: str) -> str:
    """The report PNG next to the model: ``model.json`` -> ``model.report.png``."""
    root, _ = os.path.splitext(model_path)
    return root + '.report.png'


def _write_report(result: TrainingResult, model_path: str) -> TrainingResult:
    from dmp_glde_ros.report import training_report

    path = report_path_for(model_path)
    try:
        training_report(result.demos, result.baseline, result.model, path)
    except ImportError:
        return replace(result, notes=result.notes + ('no report: matplotlib is not installed',))
    return replace(result, report_path=path)
