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
THE training pipeline: demonstrations + `TrainingOptions` -> a `Model` and its training record.

`train_model` is what ``dmp-glde fit`` and the trainer node both run (the io layer only loads
the demonstrations, saves the model and draws the report):

1. LDS parameters: optimized by PI^BB (`training.optimize_lds`; the default cost
   ``reproduction`` judges them by the model after the forcing-term fit), or the
   formulation's defaults when ``optimize_lds`` is false;
2. forcing term: one fitted to all demonstrations stacked in phase, after scaling each onto
   the mean start and goal (``forcing_scaling``, `endpoints.scale_to`) and, with
   ``align='dtw'``, warping each onto the time base of the one of median duration; fitted
   for the default LDS and for the optimized one, and the two models are scored and one kept
   by ``lds_selection`` (`selection`, `lds_choice.choose_lds`);
3. the learned orientation for demonstrations with orientations (pose bags), always with the
   formulation's default LDS set (docs/training.md, "Learned orientation": optimizing it with the
   trainer's cost made the orientation worse on the sample bag).

The model's tau is the mean duration, start and goal the mean endpoints. The result also
holds the *baseline*: the same pipeline with the default LDS parameters (what "before LDS
optimization" means in the training report). Every problem raises ValueError.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Tuple

from dmp_glde_ros.core.demonstrations.alignment import align
from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.dynamics.integration import Integrator
from dmp_glde_ros.core.learning.costs import Cost
from dmp_glde_ros.core.learning.endpoints import common_endpoints, mean_quaternion
from dmp_glde_ros.core.learning.endpoints import median_duration_index, scale_to
from dmp_glde_ros.core.learning.fitting import evaluate, fit_forcing_term
from dmp_glde_ros.core.learning.lds_choice import choose_lds
from dmp_glde_ros.core.learning.selection import LdsSelection, Selection
from dmp_glde_ros.core.learning.training import LdsFit, OptimizationSettings, optimize_lds
from dmp_glde_ros.core.model.dmp import Dmp
from dmp_glde_ros.core.model.forcing import DEFAULT_N_BASIS
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.core.model.lds import LdsParameters
from dmp_glde_ros.core.model.model import Model, Space
from dmp_glde_ros.core.model.plausibility import demonstration_peaks, PEAKS_KEY
from dmp_glde_ros.core.orientation.model import has_orientations, orientation_errors_deg
from dmp_glde_ros.core.orientation.model import train_orientation
import numpy as np

__all__ = ['ALIGNMENTS', 'COSTS', 'Progress', 'TrainingOptions', 'TrainingResult',
           'train_model']

COSTS = tuple(c.value for c in Cost)
LDS_SELECTIONS = tuple(s.value for s in LdsSelection)
ALIGNMENTS = ('none', 'dtw')

Progress = Callable[[Dict[str, Any]], None]


@dataclass(frozen=True)
class TrainingOptions:
    """
    How to train one DMP: the one set of defaults of the trainer node and ``dmp-glde fit``.

    Field names are the trainer's parameter names (`from_mapping` reads them).

    Attributes
    ----------
    formulation : the DMP formulation
    optimize_lds : optimize the LDS parameters (PI^BB) before fitting the forcing term
    decoupled : one LDS parameter set per dimension (else one shared set)
    n_basis : basis functions of the forcing term (0: no forcing term)
    n_updates, n_samples : PI^BB updates and samples per update
    cost : the LDS optimization cost
    goal_cost_weight : u of the goal term; negative (the default): the cost's own default.
        The default cost ``reproduction`` (u = 1) judges LDS parameters by the model they
        yield; the paper's ``forcing_targets`` (the former default, with u = 1e4) made the
        models worse than the default LDS's (``bench/bench_fit_quality.py``)
    lds_selection : which LDS the model keeps: ``best`` (the optimized one only if its model
        is not worse than the default LDS's), ``optimized`` or ``default``
    seed : optimizer seed (same seed, same model)
    integrator : spring-damper integration of the optimization rollouts
    forcing_scaling : scale each demonstration to the mean start and goal before the
        forcing-term fit
    align : ``'none'`` (stacked in phase) or ``'dtw'`` (warped onto the demonstration of
        median duration) before the forcing-term fit

    Raises
    ------
    ValueError
        Naming the field, for an unknown formulation, cost, integrator or alignment, or a
        count out of range.

    """

    formulation: Formulation = Formulation.SCT
    optimize_lds: bool = True
    decoupled: bool = True
    n_basis: int = DEFAULT_N_BASIS
    n_updates: int = 25
    n_samples: int = 10
    cost: Cost = Cost.REPRODUCTION
    goal_cost_weight: float = -1.0
    lds_selection: str = LdsSelection.BEST.value
    seed: int = 0
    integrator: Integrator = Integrator.EXACT
    forcing_scaling: bool = True
    align: str = ALIGNMENTS[0]

    def __post_init__(self) -> None:
        object.__setattr__(self, 'formulation', Formulation.parse(self.formulation))
        if self.cost not in COSTS and not isinstance(self.cost, Cost):
            raise ValueError(f'cost must be one of {list(COSTS)}, got {self.cost!r}')
        object.__setattr__(self, 'cost', Cost(self.cost))
        object.__setattr__(self, 'integrator', Integrator(self.integrator))
        if self.lds_selection not in LDS_SELECTIONS:
            raise ValueError(f'lds_selection must be one of {list(LDS_SELECTIONS)}, '
                             f'got {self.lds_selection!r}')
        if self.align not in ALIGNMENTS:
            raise ValueError(f'align must be one of {list(ALIGNMENTS)}, got {self.align!r}')
        for name, low in (('n_basis', 0), ('n_updates', 0), ('n_samples', 2)):
            value = getattr(self, name)
            if int(value) != value or value < low:
                raise ValueError(f'{name} must be an integer >= {low}, got {value!r}')
        if not np.isfinite(self.goal_cost_weight):
            raise ValueError(f'goal_cost_weight must be finite, got {self.goal_cost_weight!r}')

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> 'TrainingOptions':
        """Build from flat values such as the trainer's parameters (other keys are ignored)."""
        names = {f.name for f in fields(cls)}
        return cls(**{k: v for k, v in values.items() if k in names})

    def settings(self) -> OptimizationSettings:
        """Return the LDS optimizer's settings."""
        weight = None if self.goal_cost_weight < 0 else float(self.goal_cost_weight)
        return OptimizationSettings(cost=self.cost, goal_weight=weight,
                                    n_updates=int(self.n_updates),
                                    n_samples=int(self.n_samples), seed=int(self.seed),
                                    decoupled=bool(self.decoupled), integrator=self.integrator,
                                    n_basis=max(int(self.n_basis), 1))


@dataclass(frozen=True)
class TrainingResult:
    """
    A trained model with what the report and the reply need.

    Attributes
    ----------
    model : the trained model; ``model.training`` is the training record
    baseline : the same pipeline with the default LDS parameters
    demos : the demonstrations trained on
    rmse : position RMSE of ``model`` against each demonstration
    fit : the LDS optimization (None when not optimized)
    notes : remarks for the reply (e.g. the orientation error)
    optimized : the model with the optimized LDS (None when not optimized), kept or not
    selection : which LDS was kept and why, with both candidates' scores

    """

    model: Model
    baseline: Model
    demos: Tuple[Trajectory, ...]
    rmse: Tuple[float, ...]
    fit: Optional[LdsFit] = None
    notes: Tuple[str, ...] = field(default=())
    optimized: Optional[Model] = None
    selection: Optional[Selection] = None

    @property
    def record(self) -> Dict[str, Any]:
        """Return the training record, ``model.training``."""
        return self.model.training

    @property
    def cost_before(self) -> Optional[float]:
        return None if self.fit is None else float(self.fit.cost_before)

    @property
    def cost_after(self) -> Optional[float]:
        return None if self.fit is None else float(self.fit.cost_after)

    def describe(self) -> str:
        """
        One line: demonstrations used, cost before -> after, position RMSE, LDS kept.

        With an optimized LDS it ends with which LDS was kept, why, and both candidates'
        figures (``Selection.summary``).
        """
        if self.fit is None:
            cost = 'LDS not optimized (default parameters)'
        else:
            cost = (f'{self.fit.settings.cost.value} cost {self.cost_before:.4g} -> '
                    f'{self.cost_after:.4g}')
        rmse = np.asarray(self.rmse)
        text = (f'trained on {len(self.demos)} demonstration(s), {cost}, position RMSE '
                f'mean {rmse.mean():.4g} max {rmse.max():.4g}')
        if self.selection is not None and self.fit is not None:
            text += f'; {self.selection.summary()}'
        return text


def _check(demos: Sequence[Trajectory]) -> None:
    if not demos:
        raise ValueError('no demonstrations to train on')
    n_dims = demos[0].n_dims
    for i, demo in enumerate(demos):
        if demo.n_dims != n_dims:
            raise ValueError(f'demonstration {i} has {demo.n_dims} dimensions, the first has '
                             f'{n_dims}')


def _optimized_lds(demos: Sequence[Trajectory], options: TrainingOptions, emit: Progress
                   ) -> Tuple[LdsParameters, Optional[LdsFit]]:
    """Phase 1: the LDS parameters (the formulation's defaults when not optimizing)."""
    if not options.optimize_lds:
        return LdsParameters.defaults(options.formulation, demos[0].n_dims), None
    n = int(options.n_updates)
    emit({'stage': 'optimizing', 'n_updates': n})
    fit = optimize_lds(options.formulation, list(demos), options.settings(),
                       progress=lambda i, c: emit({'stage': 'optimizing', 'update': int(i),
                                                   'n_updates': n, 'cost': float(c)}))
    return fit.lds, fit


def forcing_demonstrations(demos: Sequence[Trajectory], options: TrainingOptions
                           ) -> list:
    """Return the demonstrations the forcing term is fitted to (scaled, aligned)."""
    start, goal = common_endpoints(demos)
    fit_demos = ([scale_to(d, start, goal) for d in demos] if options.forcing_scaling
                 else list(demos))
    if options.align == 'dtw' and len(fit_demos) > 1:
        fit_demos = align(fit_demos, reference=median_duration_index(fit_demos))
    return fit_demos


def _dmp(options: TrainingOptions, lds: LdsParameters, demos: Sequence[Trajectory],
         fit_demos: Sequence[Trajectory]) -> Dmp:
    """Phase 2: the DMP with ``lds`` and a forcing term fitted to ``fit_demos``."""
    start, goal = common_endpoints(demos)
    tau = float(np.mean([d.duration for d in demos]))
    dmp = Dmp(options.formulation, tau, start, goal, lds)
    if not options.n_basis:
        return dmp
    return dmp.with_forcing(fit_forcing_term(options.formulation, lds, fit_demos,
                                             int(options.n_basis)))


def train_model(demos: Sequence[Trajectory], options: TrainingOptions = TrainingOptions(),
                space: Space = Space.GENERIC, sources: Sequence[Mapping[str, Any]] = (),
                provenance: Optional[Mapping[str, Any]] = None,
                progress: Optional[Progress] = None) -> TrainingResult:
    """
    Train one model on ``demos`` (evenly sampled, all of the same dimensions).

    Parameters
    ----------
    demos
        the demonstrations; names and frame of the first one go into the model
    options
        how to train
    space
        the Space of the model's dimensions (where the demonstrations came from)
    sources
        one JSON-able dict per demonstration (where it came from), kept in the record's
        ``demonstrations`` with its ``position_rmse`` added
    provenance
        further entries of the training record (e.g. the loader's ``cleaning``)
    progress
        receives ``{'stage': ...}`` events and, per optimizer evaluation of the mean,
        ``{'stage': 'optimizing', 'update': i, 'n_updates': n, 'cost': c}``

    Raises
    ------
    ValueError
        If there is no demonstration, their dimensions differ or one cannot be fitted.

    """
    _check(demos)
    emit = progress or (lambda event: None)
    defaults = LdsParameters.defaults(options.formulation, demos[0].n_dims)
    lds, fit = _optimized_lds(demos, options, emit)
    emit({'stage': 'fitting'})
    fit_demos = forcing_demonstrations(demos, options)
    # Each candidate LDS is judged by its fitted model; the policy decides which is kept.
    dmp, selection, candidates = choose_lds(
        lambda candidate: _dmp(options, candidate, demos, fit_demos), defaults,
        None if fit is None else lds, demos, LdsSelection(options.lds_selection))
    if fit is not None:
        emit({'stage': 'selected', **selection.as_record()})
    base_dmp = candidates['default']
    rmse = tuple(float(evaluate(dmp, d).position_rmse) for d in demos)
    base_rmse = (rmse if fit is None
                 else tuple(float(evaluate(base_dmp, d).position_rmse) for d in demos))
    used = ([dict(src, position_rmse=r) for src, r in zip(sources, rmse)]
            or [{'index': i, 'position_rmse': r} for i, r in enumerate(rmse)])
    start, goal = common_endpoints(demos)
    training = dict(provenance or {})
    training.update({
        'demonstrations': used,
        'segments': [src.get('index', i) for i, src in enumerate(used)],
        'formulation': options.formulation.value, 'n_basis': int(options.n_basis),
        'forcing_scaling': {'enabled': bool(options.forcing_scaling), 'start': start.tolist(),
                            'goal': goal.tolist()},
        'align': options.align,
        'optimization': ({'optimized': False} if fit is None
                         else dict(fit.as_record(), optimized=True)),
        'lds_selection': selection.as_record(),
        'position_rmse': list(rmse),
        'position_rmse_default_lds': list(base_rmse),
        PEAKS_KEY: demonstration_peaks(demos),
    })
    first = demos[0]
    with_q = [d.orientations for d in demos if d.orientations is not None]
    start_q = mean_quaternion([q[0] for q in with_q])
    goal_q = mean_quaternion([q[-1] for q in with_q])
    model = Model(dmp, space, first.names, first.frame_id, start_q, goal_q, None, training)
    baseline = Model(base_dmp, space, first.names, first.frame_id, start_q, goal_q, None,
                     dict(training, position_rmse=list(base_rmse),
                          optimization={'optimized': False}))
    optimized = None
    if 'optimized' in candidates:
        optimized = Model(candidates['optimized'], space, first.names, first.frame_id,
                          start_q, goal_q, None, training)
    model, baseline = _with_orientation(options, demos, model, baseline)
    if optimized is not None:
        optimized = replace(optimized, orientation=model.orientation,
                            start_orientation=model.start_orientation,
                            goal_orientation=model.goal_orientation)
    return TrainingResult(model, baseline, tuple(demos), rmse, fit, _orientation_notes(model),
                          optimized, selection)


def _orientation_notes(model: Model) -> Tuple[str, ...]:
    """Return the reply's orientation note: 'orientation error RMSE ... max ... deg' (or none)."""
    record = model.training.get('orientation')
    if not record:
        return ()
    return (f'orientation error RMSE mean {np.mean(record["orientation_rmse_deg"]):.3g} max '
            f'{np.max(record["orientation_max_deg"]):.3g} deg',)


def _with_orientation(options: TrainingOptions, demos: Sequence[Trajectory], model: Model,
                      baseline: Model) -> Tuple[Model, Model]:
    """Add the learned orientation (default LDS set) to pose models; unchanged otherwise."""
    if not has_orientations(demos):
        return model, baseline
    orientation, record = train_orientation(options.formulation, demos, None,
                                            int(options.n_basis))
    errors = [orientation_errors_deg(orientation, d) for d in demos]
    record = dict(record, orientation_rmse_deg=[float(np.sqrt(np.mean(e ** 2))) for e in errors],
                  orientation_max_deg=[float(e.max()) for e in errors])
    fields_ = {'orientation': orientation, 'start_orientation': orientation.start,
               'goal_orientation': orientation.goal}
    return (replace(model, training=dict(model.training, orientation=record), **fields_),
            replace(baseline, **fields_))
