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
Fitting DMPs to demonstrations: forcing-term targets, least-squares fit, fit measures.

The paper trains in two phases: (1) LDS parameters (see ``optimize`` and ``training``), then
(2) the forcing term, here. Targets come from inverting the transformation system on the
demonstration (docs/method.md, Formulations; paper eq. 1):

    v f = F = tau^2 ydd - k (g_hat - y) + d tau yd.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, Optional, Sequence

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.dynamics.integration import Integrator, is_even_grid
from dmp_glde_ros.core.model.dmp import Dmp
from dmp_glde_ros.core.model.forcing import DEFAULT_INTERSECTION, DEFAULT_N_BASIS, fit_weights
from dmp_glde_ros.core.model.forcing import ForcingTerm, RbfBasis
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.core.model.lds import LdsParameters
from dmp_glde_ros.core.model.rollout import rollout_batch
from dmp_glde_ros.core.validation import steps_for_duration
import numpy as np

# Rollouts for the goal cost run this far past tau (eq. 13).
EXTENSION = 1.25


def check_demonstration(demo: Trajectory, n_dims: Optional[int] = None) -> None:
    """Raise ValueError unless ``demo`` can be fitted: evenly sampled, >= 3 samples, tau > 0."""
    if demo.n_samples < 3:
        raise ValueError(f'demonstration has {demo.n_samples} samples; at least 3 are needed')
    if not is_even_grid(demo.times, rtol=1e-3):
        raise ValueError('demonstration is not evenly sampled; resample it first')
    if n_dims is not None and demo.n_dims != n_dims:
        raise ValueError(f'demonstration has {demo.n_dims} dimensions, the model {n_dims}')


def demo_grid(demo: Trajectory) -> np.ndarray:
    """Return the demonstration's time steps from 0: an even grid of N points over [0, tau]."""
    return np.linspace(0.0, demo.duration, demo.n_samples)


def extended_grid(demo: Trajectory, extension: float = EXTENSION) -> np.ndarray:
    """
    Return the demonstration's grid continued at the same dt while t < extension * tau.

    (N + M,) with M = number of extra steps; the first N points are ``demo_grid(demo)``.
    """
    n = demo.n_samples
    extra = max(steps_for_duration((extension - 1.0) * (n - 1), 1.0) - 1, 0)
    dt = demo.duration / (n - 1)
    return np.arange(n + extra) * dt


def forcing_targets(formulation: Formulation, lds: LdsParameters, demo: Trajectory):
    """
    Forcing-term targets of ``demo`` for LDS parameters of shape (..., D).

    Returns
    -------
    targets : (..., N, D) array, F = tau^2 ydd - k (g_hat - y) + d tau yd
    phase : (N,) array
    gating : (N,) array

    """
    spec = Formulation.parse(formulation).spec
    tau = demo.duration
    times = demo_grid(demo)
    p = spec.goal_progress(lds, tau, times)
    goal_hat = demo.start + p * (demo.goal - demo.start)
    k = lds.spring_constant[..., None, :]
    d = lds.damping[..., None, :]
    targets = (tau * tau * demo.accelerations - k * (goal_hat - demo.positions)
               + d * tau * demo.velocities)
    return targets, spec.phase(tau, times), spec.gating(tau, times)


def default_basis(formulation: Formulation, n_basis: int = DEFAULT_N_BASIS,
                  intersection_height: float = DEFAULT_INTERSECTION,
                  even_in_time: bool = True) -> RbfBasis:
    """
    Basis functions over the movement: centres at the phase of instants evenly over [0, tau].

    Widths from the local spacing (``RbfBasis.with_overlap``). For KUL and SCT, whose phase
    runs at constant velocity, this is evenly over the phase range; for IJS it crowds the
    centres where its exponential phase runs fast, at the start. ``even_in_time=False``
    spreads them evenly over the phase range instead (the authors' placement, which the
    paper reproductions use).
    """
    spec = Formulation.parse(formulation).spec
    lo, hi = spec.phase_range()
    if not even_in_time or n_basis < 2:
        return RbfBasis.evenly_spaced(lo, hi, n_basis, intersection_height)
    centers = spec.phase(1.0, np.linspace(0.0, 1.0, int(n_basis)))
    return RbfBasis.with_overlap(centers, intersection_height)


def fit_forcing_term(formulation: Formulation, lds: LdsParameters,
                     demos: Sequence[Trajectory], n_basis: int = DEFAULT_N_BASIS,
                     intersection_height: float = DEFAULT_INTERSECTION,
                     regularization: float = 0.0) -> ForcingTerm:
    """
    Least-squares forcing term for one or several demonstrations (stacked in phase).

    Each demonstration contributes its targets with its own tau, start and goal.
    """
    if not demos:
        raise ValueError('no demonstrations to fit')
    basis = default_basis(formulation, n_basis, intersection_height)
    rows_phase, rows_gating, rows_targets = [], [], []
    for demo in demos:
        check_demonstration(demo, lds.n_dims)
        targets, s, v = forcing_targets(formulation, lds, demo)
        rows_phase.append(s)
        rows_gating.append(v)
        rows_targets.append(targets)
    weights = fit_weights(basis, np.concatenate(rows_phase), np.concatenate(rows_gating),
                          np.concatenate(rows_targets), regularization)
    return ForcingTerm(basis, weights)


def dmp_for_demo(formulation: Formulation, demo: Trajectory,
                 lds: Optional[LdsParameters] = None) -> Dmp:
    """Return a DMP without forcing term whose tau, start and goal are the demonstration's."""
    formulation = Formulation.parse(formulation)
    check_demonstration(demo)
    lds = LdsParameters.defaults(formulation, demo.n_dims) if lds is None else lds
    return Dmp(formulation, demo.duration, demo.start, demo.goal, lds)


def fit_dmp(formulation: Formulation, demo: Trajectory, lds: Optional[LdsParameters] = None,
            n_basis: int = DEFAULT_N_BASIS,
            intersection_height: float = DEFAULT_INTERSECTION) -> Dmp:
    """Return a DMP with LDS parameters ``lds`` (default: the formulation's) fitted to ``demo``."""
    dmp = dmp_for_demo(formulation, demo, lds)
    if n_basis == 0:
        return dmp
    return dmp.with_forcing(fit_forcing_term(dmp.formulation, dmp.lds, [demo], n_basis,
                                             intersection_height))


@dataclass(frozen=True)
class FitReport:
    """
    How well a DMP reproduces a demonstration.

    Attributes
    ----------
    position_rmse : m, sqrt of the mean over time of the squared Euclidean position error
    cost_acceleration : eq. 12, mean |ydd_demo - ydd_repro| over steps and dimensions
    cost_goal : eq. 13, mean |g - y_repro| over the 25 % extension past tau
    final_error : m, Euclidean distance between the goal and the rollout at tau
    weights_mean, weights_std : statistics of all forcing-term weights (0 without one)

    """

    position_rmse: float
    cost_acceleration: float
    cost_goal: float
    final_error: float
    weights_mean: float
    weights_std: float

    def as_dict(self) -> Dict[str, float]:
        return dict(self.__dict__)


def evaluate(dmp: Dmp, demo: Trajectory, integrator: Integrator = Integrator.EXACT
             ) -> FitReport:
    """
    Roll ``dmp`` out on the demonstration's time steps (plus 25 %) and compare.

    The rollout starts at the demonstration's start and goes to its goal, so a model can be
    evaluated on a demonstration other than the one it was trained on.
    """
    check_demonstration(demo, dmp.n_dims)
    times = extended_grid(demo)
    n = demo.n_samples
    model = dmp.with_tau(demo.duration)
    out = rollout_batch(model.formulation, model.lds, model.tau, demo.start, demo.goal, times,
                        integrator, model.forcing)
    y = out.positions[:n]
    err = np.linalg.norm(y - demo.positions, axis=1)
    extension = out.positions[n:]
    cost_goal = float(np.mean(np.abs(extension - demo.goal))) if len(extension) else 0.0
    weights = (np.zeros(1) if dmp.forcing is None else dmp.forcing.weights.ravel())
    return FitReport(
        position_rmse=float(np.sqrt(np.mean(err ** 2))),
        cost_acceleration=float(np.mean(np.abs(demo.accelerations - out.accelerations[:n]))),
        cost_goal=cost_goal,
        final_error=float(err[-1]),
        weights_mean=float(np.mean(weights)),
        weights_std=float(np.std(weights)),
    )
