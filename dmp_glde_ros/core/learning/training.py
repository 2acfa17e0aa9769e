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
LDS optimization: the PI^BB search over the formulation's free LDS parameters.

Phase 1 of the training pipeline (`dmp_glde_ros.core.learning.pipeline.train_model`, which
then fits the forcing term); the paper reproductions (Fig. 3, Table II) call `optimize_lds`
directly.

Search space per formulation (``FormulationSpec.free_parameters``; docs/method.md, LDS
optimization; dmpbbo-glde-evaluation):

====  ==========================  =====================================================
IJS   k                           d = 2 sqrt(k) (critical damping)
KUL   k, alpha_g                  d = 2 sqrt(k)
SCT   k, d, alpha_g, t*/tau, nu   k and d independent
====  ==========================  =====================================================

Coupled: one value per parameter shared by all dimensions, weighted by the total cost;
decoupled: one per dimension (parameter-major layout: k_1..k_D, d_1..d_D, ...), and each
dimension's parameters are weighted by that dimension's own cost (``DemoCost.per_dimension``,
summed over the demonstrations), which makes a decoupled optimization D independent PI^BB
runs on one batched rollout per update, as the paper advises (Section IV-B). Initial mean
k = 100, d = 20, KUL alpha_g = 15, SCT alpha_g = 10, t*/tau = 0.3, nu = 1; initial std a
quarter of each value (t*/tau: 0.25); bounds 0.1x to 2x the initial value, nu in [1, 8],
t*/tau in [0, 0.9].

Both costs roll the DMP out without forcing term on the demonstration's grid continued at
the same dt up to 1.25 tau (``fitting.extended_grid``):

- ``Cost.ACCELERATION`` (paper eqs. 12-13): mean |ydd_demo - ydd_repro| over the
  demonstration + u mean |g - y_repro| over the extension (u = 1e4 by default);
- ``Cost.FORCING_TARGETS`` (what the authors' evaluation minimizes for Fig. 3): mean over the
  demonstration's steps and dimensions of |F / v|, F = tau^2 ydd + k (y - g_hat) + d tau yd
  from the demonstration, + u max(0, mean |g - y_repro| - 0.001) over the extension
  (u = 1000 by default).

The mean and all samples of an update are evaluated in one vectorized computation
(``core.costs.DemoCost``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Dict, Optional, Sequence, Tuple

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.dynamics.integration import Integrator
from dmp_glde_ros.core.learning import pibb
from dmp_glde_ros.core.learning.costs import Cost, default_goal_weight, DemoCost
from dmp_glde_ros.core.learning.fitting import check_demonstration, default_basis
from dmp_glde_ros.core.learning.fitting import forcing_targets
from dmp_glde_ros.core.learning.reproduction import DEFAULT_GOAL_SHIFT
from dmp_glde_ros.core.learning.reproduction import DEFAULT_MIN_DAMPING_RATIO, ReproductionCost
from dmp_glde_ros.core.model.forcing import DEFAULT_N_BASIS, fit_weights_on_quotient
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.core.model.lds import LdsParameters
import numpy as np

__all__ = ['Cost', 'OptimizationSettings', 'LdsFit', 'SearchSpace', 'optimize_lds',
           'lds_cost', 'quotient_weights']

# The authors' RBFN for the Fig. 4 weight statistics: 30 Gaussians meeting at height 0.85.
QUOTIENT_N_BASIS = 30
QUOTIENT_INTERSECTION = 0.85


@dataclass(frozen=True)
class OptimizationSettings:
    """
    How to optimize the LDS parameters.

    Attributes
    ----------
    cost : which cost to minimize
    goal_weight : u of the goal term; None: 1e4 for ACCELERATION, 1000 for FORCING_TARGETS
    n_updates, n_samples : PI^BB updates and samples per update
    covariance_decay : factor on the standard deviations per update (covariance x decay^2)
    eliteness : h of the PI^BB weights
    seed : seed of the numpy Generator (same seed, same result)
    decoupled : one parameter set per dimension, each weighted by its own cost (else one
        shared set weighted by the total cost)
    integrator : how the rollouts integrate the spring-damper
    n_basis, goal_shift, min_damping_ratio, shared_forcing : used only by
        ``Cost.REPRODUCTION``: the forcing term it fits inside every rollout, the fraction of
        the movement its goals are moved by, the damping ratio below which it penalizes, and
        whether one forcing term is fitted to all demonstrations (False: one per
        demonstration, as a parametric model has)

    """

    cost: Cost = Cost.FORCING_TARGETS
    goal_weight: Optional[float] = None
    n_updates: int = 25
    n_samples: int = 10
    covariance_decay: float = 0.9
    eliteness: float = 10.0
    seed: int = 0
    decoupled: bool = True
    integrator: Integrator = Integrator.EXACT
    n_basis: int = DEFAULT_N_BASIS
    goal_shift: float = DEFAULT_GOAL_SHIFT
    min_damping_ratio: float = DEFAULT_MIN_DAMPING_RATIO
    shared_forcing: bool = True

    def __post_init__(self) -> None:
        object.__setattr__(self, 'cost', Cost(self.cost))
        object.__setattr__(self, 'integrator', Integrator(self.integrator))
        if self.goal_weight is not None and not (np.isfinite(self.goal_weight)
                                                 and self.goal_weight >= 0.0):
            raise ValueError(f'goal_weight must be >= 0, got {self.goal_weight!r}')
        if int(self.n_updates) != self.n_updates or self.n_updates < 0:
            raise ValueError(f'n_updates must be a non-negative integer, got {self.n_updates!r}')
        if int(self.n_samples) != self.n_samples or self.n_samples < 2:
            raise ValueError(f'n_samples must be an integer >= 2, got {self.n_samples!r}')
        if not 0.0 < self.covariance_decay <= 1.0:
            raise ValueError(f'covariance_decay must be in (0, 1], got {self.covariance_decay!r}')
        if not (np.isfinite(self.eliteness) and self.eliteness > 0.0):
            raise ValueError(f'eliteness must be positive, got {self.eliteness!r}')
        if int(self.n_basis) != self.n_basis or self.n_basis < 1:
            raise ValueError(f'n_basis must be a positive integer, got {self.n_basis!r}')

    @property
    def effective_goal_weight(self) -> float:
        return default_goal_weight(self.cost) if self.goal_weight is None else float(
            self.goal_weight)

    def as_dict(self) -> Dict[str, object]:
        return {'cost': self.cost.value, 'goal_weight': self.effective_goal_weight,
                'n_updates': int(self.n_updates), 'n_samples': int(self.n_samples),
                'covariance_decay': float(self.covariance_decay),
                'eliteness': float(self.eliteness), 'seed': int(self.seed),
                'decoupled': bool(self.decoupled), 'integrator': self.integrator.value,
                **({'n_basis': int(self.n_basis), 'goal_shift': float(self.goal_shift),
                    'min_damping_ratio': float(self.min_damping_ratio),
                    'shared_forcing': bool(self.shared_forcing)}
                   if self.cost is Cost.REPRODUCTION else {})}


@dataclass(frozen=True)
class LdsFit:
    """
    Result of ``optimize_lds``.

    Attributes
    ----------
    lds : optimized parameters, shape (D,) (the final mean of the search distribution)
    cost_before : cost of the initial parameters (the defaults)
    cost_after : cost of ``lds``
    learning_curve : cost of the mean before every update, then of the final mean
        (n_updates + 1 values; the last one is ``cost_after``)
    settings : the settings used
    means : (n_updates + 1, P) the search-space mean at the points of the learning curve

    """

    lds: LdsParameters
    cost_before: float
    cost_after: float
    learning_curve: list
    settings: OptimizationSettings
    means: np.ndarray = field(default=None, repr=False, compare=False)

    def as_record(self) -> dict:
        """JSON-able record (Model.training['optimization'])."""
        return {'cost_before': float(self.cost_before), 'cost_after': float(self.cost_after),
                'learning_curve': [float(c) for c in self.learning_curve],
                'settings': self.settings.as_dict(), 'lds': self.lds.as_dict()}


@dataclass(frozen=True)
class SearchSpace:
    """
    The vector the optimizer moves, and how it maps to LDS parameters.

    Attributes
    ----------
    formulation : Formulation
    n_dims : D
    decoupled : one value per dimension for every parameter

    """

    formulation: Formulation
    n_dims: int
    decoupled: bool

    def __post_init__(self) -> None:
        object.__setattr__(self, 'formulation', Formulation.parse(self.formulation))

    @property
    def names(self) -> Tuple[str, ...]:
        """Return the names of the free LDS parameters, in vector order."""
        return self.formulation.spec.free_parameters

    @property
    def width(self) -> int:
        """Entries per parameter: D when decoupled, else 1."""
        return self.n_dims if self.decoupled else 1

    @property
    def n_params(self) -> int:
        return len(self.names) * self.width

    def _per_param(self, attribute: str) -> np.ndarray:
        values = [getattr(p, attribute) for p in self.formulation.spec.search_parameters()]
        return np.repeat(values, self.width)

    def initial_mean(self) -> np.ndarray:
        """Return the initial mean (P,): the formulation's default LDS parameters."""
        return self._per_param('initial')

    def initial_std(self) -> np.ndarray:
        """Return the initial standard deviations (P,)."""
        return self._per_param('std')

    def bounds(self) -> Tuple[np.ndarray, np.ndarray]:
        """Return the sampling bounds: lower (P,) and upper (P,)."""
        return self._per_param('lower'), self._per_param('upper')

    def arrays(self, vectors: np.ndarray) -> Dict[str, np.ndarray]:
        """Vectors (M, P) -> dict of the five LDS parameters, each (M, D)."""
        vectors = np.asarray(vectors, dtype=float)
        n_dims, n_names = self.n_dims, len(self.names)
        if vectors.ndim != 2 or vectors.shape[1] != self.n_params:
            raise ValueError(f'vectors must have shape (M, {self.n_params}), '
                             f'got {vectors.shape}')
        # (M, n_names, D) views of the vectors: parameter-major blocks when decoupled, one
        # value broadcast over the dimensions when coupled.
        if self.decoupled:
            blocks = vectors.reshape(len(vectors), n_names, n_dims)
        else:
            blocks = np.broadcast_to(vectors[:, :, None], (len(vectors), n_names, n_dims))
        return self.formulation.spec.complete_lds(
            {n: blocks[:, i] for i, n in enumerate(self.names)})

    def dimension_of_parameter(self) -> np.ndarray:
        """(P,) the dimension each vector entry acts on (all 0 when coupled)."""
        if not self.decoupled:
            return np.zeros(self.n_params, dtype=int)
        return np.tile(np.arange(self.n_dims), len(self.names))

    def lds(self, vector: np.ndarray) -> LdsParameters:
        """One vector (P,) -> LdsParameters of shape (D,)."""
        arrays = self.arrays(np.asarray(vector, dtype=float)[None, :])
        return LdsParameters(**{n: a[0] for n, a in arrays.items()})


def _demo_costs(formulation: Formulation, demos: Sequence[Trajectory],
                settings: OptimizationSettings) -> list:
    if not demos:
        raise ValueError('no demonstrations to optimize on')
    n_dims = demos[0].n_dims
    for demo in demos:
        check_demonstration(demo, n_dims)
    if settings.cost is Cost.REPRODUCTION:
        # One forcing term for all demonstrations: one evaluator over all of them (else one
        # evaluator, with its own forcing fit, per demonstration).
        groups = [list(demos)] if settings.shared_forcing else [[d] for d in demos]
        return [ReproductionCost(formulation, group, int(settings.n_basis),
                                 goal_weight=settings.effective_goal_weight,
                                 goal_shift=settings.goal_shift,
                                 min_damping_ratio=settings.min_damping_ratio,
                                 integrator=settings.integrator) for group in groups]
    return [DemoCost(formulation, demo, settings.cost, settings.effective_goal_weight,
                     settings.integrator) for demo in demos]


def lds_cost(formulation, demos: Sequence[Trajectory], lds: LdsParameters,
             settings: OptimizationSettings = OptimizationSettings()) -> float:
    """Return the ``settings.cost`` of LDS parameters (D,), summed over the demonstrations."""
    formulation = Formulation.parse(formulation)
    evaluators = _demo_costs(formulation, demos, settings)
    arrays = {n: a[None, :] for n, a in lds.arrays().items()}
    return float(sum(e.costs(**arrays)[0] for e in evaluators))


def optimize_lds(formulation, demos: Sequence[Trajectory], settings: OptimizationSettings,
                 progress: Optional[Callable[[int, float], None]] = None) -> LdsFit:
    """
    Optimize the LDS parameters on ``demos`` (the sum of the per-demonstration costs).

    All demonstrations must have the same number of dimensions; each keeps its own tau,
    start and goal. ``progress(update, cost_of_mean)`` is called after every evaluation of
    the mean: before each update and once more for the final mean (n_updates + 1 calls).

    Raises
    ------
    ValueError
        If there is no demonstration, one cannot be fitted, or their dimensions differ.

    """
    formulation = Formulation.parse(formulation)
    evaluators = _demo_costs(formulation, demos, settings)
    space = SearchSpace(formulation, demos[0].n_dims, bool(settings.decoupled))

    def costs_of(vectors: np.ndarray) -> np.ndarray:
        arrays = space.arrays(vectors)
        total = evaluators[0].costs(**arrays)
        for evaluator in evaluators[1:]:
            total = total + evaluator.costs(**arrays)
        return total

    def dimension_costs_of(vectors: np.ndarray):
        arrays = space.arrays(vectors)
        total, per_dim = evaluators[0].dimension_costs(**arrays)
        for evaluator in evaluators[1:]:
            more_total, more_per_dim = evaluator.dimension_costs(**arrays)
            total = total + more_total
            per_dim = per_dim + more_per_dim
        return total, per_dim

    lower, upper = space.bounds()
    state = pibb.initial_state(space.initial_mean(), space.initial_std(), lower, upper)
    rng = np.random.default_rng(settings.seed)
    if space.decoupled:
        # One independent PI^BB run per dimension (paper, Section IV-B), all sharing each
        # update's batched rollout: dimension d's parameters move by the weights of its own
        # cost, summed over the demonstrations.
        result = pibb.minimize(dimension_costs_of, state, rng, settings.n_updates,
                               settings.n_samples, settings.eliteness,
                               settings.covariance_decay, progress,
                               groups=space.dimension_of_parameter())
    else:
        result = pibb.minimize(costs_of, state, rng, settings.n_updates, settings.n_samples,
                               settings.eliteness, settings.covariance_decay, progress)
    curve = [float(c) for c in result.learning_curve]
    return LdsFit(space.lds(result.mean), curve[0], curve[-1], curve, settings, result.means)


def quotient_weights(formulation, lds: LdsParameters, demo: Trajectory,
                     n_basis: int = QUOTIENT_N_BASIS,
                     intersection_height: float = QUOTIENT_INTERSECTION) -> np.ndarray:
    """
    Forcing-term weights (D, B) fitted as the authors' evaluation does (for Fig. 4).

    Unnormalized Gaussians with centres evenly over the phase range, plain least squares on
    the targets divided by the gating, F / v (``forcing.fit_weights_on_quotient``); our own
    models use the gated fit of ``fitting.fit_forcing_term`` instead.
    """
    formulation = Formulation.parse(formulation)
    check_demonstration(demo, lds.n_dims)
    targets, s, v = forcing_targets(formulation, lds, demo)
    basis = default_basis(formulation, n_basis, intersection_height, even_in_time=False)
    return fit_weights_on_quotient(basis, s, targets / v[:, None])
