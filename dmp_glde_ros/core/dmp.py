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

"""Dynamical Movement Primitives of the IJS, KUL and SCT formulations (paper eqs. 1-11).

All three share the transformation system (per dimension)

    tau dz/dt = k (g_hat - y) - d z + v f(s),   tau dy/dt = z,

and differ in the delayed goal g_hat, the gating v and the phase s (Table I):

=====  ==========================================  =========================  ===============
       delayed goal progress p (g_hat = y0 + p(g-y0))  gating v                   phase s
=====  ==========================================  =========================  ===============
IJS    p = 1 (g_hat = g)                           v = s                      exp(-4 t / tau)
KUL    p = 1 - exp(-alpha_g t / tau)               logistic 1 -> 0, v(tau)=.1  min(t/tau, 1)
SCT    generalized logistic, eqs. 9-10 (t*, nu)    gen. logistic 1 -> 0        min(t/tau, 1)
=====  ==========================================  =========================  ===============

The SCT gating is the generalized logistic with its inflection at tau (alpha = 10, nu = 10),
falling from 1: v = 1 - p(t; alpha=10, nu=10, t*=tau); v(tau) ~ 0.213.

LDS parameters are arrays with one entry per dimension (``coupled`` models simply hold equal
entries); batched code accepts any leading shape (..., D), e.g. (K samples, D).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace
import enum
from typing import Dict, Optional

import numpy as np

from dmp_glde_ros.core.dynamics import systems
from dmp_glde_ros.core.forcing import ForcingTerm
from dmp_glde_ros.core.dynamics.integration import Discretization, Integrator, discretize, simulate
from dmp_glde_ros.core.dynamics.integration import is_even_grid
from dmp_glde_ros.core.trajectory import Trajectory


class Formulation(enum.Enum):
    """Which DMP formulation: Ijspeert 2002, Kulvicius 2012, or the paper's SCT."""

    IJS = 'ijs'
    KUL = 'kul'
    SCT = 'sct'

    @classmethod
    def parse(cls, value) -> 'Formulation':
        """Formulation from an enum member or its name (case-insensitive)."""
        if isinstance(value, cls):
            return value
        try:
            return cls(str(value).strip().lower())
        except ValueError:
            names = ', '.join(m.value for m in cls)
            raise ValueError(f'formulation must be one of {names}, got {value!r}') from None


# Fixed phase and gating systems (not optimized), the defaults of the authors' dmpbbo v2.1.
IJS_PHASE_ALPHA = 4.0
KUL_GATING_CAPACITY = 1.0 + 1e-6
KUL_GATING_END_VALUE = 0.1
KUL_GATING_RATE = systems.logistic_rate_for_end_value(KUL_GATING_CAPACITY, 1.0,
                                                      KUL_GATING_END_VALUE)
SCT_GATING_ALPHA = 10.0
SCT_GATING_NU = 10.0
SCT_GATING_INFLECTION_RATIO = 1.0

# Default LDS parameters: k = alpha_y beta_y = 100, d = alpha_y = 20.
DEFAULT_SPRING_CONSTANT = 100.0
DEFAULT_DAMPING = 20.0
DEFAULT_GOAL_RATE = {Formulation.IJS: 0.0, Formulation.KUL: 15.0, Formulation.SCT: 10.0}
DEFAULT_INFLECTION_RATIO = 0.3
DEFAULT_GOAL_SHAPE = 1.0


def _as_param(value, name: str, n_dims: Optional[int] = None) -> np.ndarray:
    arr = np.array(value, dtype=float, ndmin=1)
    if n_dims is not None and arr.shape[-1] != n_dims:
        if arr.shape == (1,):
            arr = np.full(n_dims, arr[0])
        else:
            raise ValueError(f'{name} must have {n_dims} entries, got shape {arr.shape}')
    if not np.all(np.isfinite(arr)):
        raise ValueError(f'{name} contains NaN or inf: {arr.tolist()}')
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class LdsParameters:
    """Parameters of the linear dynamical systems, one entry per dimension (shape (..., D)).

    Attributes
    ----------
    spring_constant : k of the spring-damper (alpha_y beta_y), 1
    damping : d of the spring-damper (alpha_y), 1
    goal_rate : alpha_g of the delayed goal (KUL, SCT; unused by IJS)
    inflection_ratio : t* / tau of the SCT delayed goal, in [0, 1]
    goal_shape : nu of the SCT delayed goal, > 0
    """

    spring_constant: np.ndarray
    damping: np.ndarray
    goal_rate: np.ndarray
    inflection_ratio: np.ndarray
    goal_shape: np.ndarray

    def __post_init__(self) -> None:
        shape = None
        for name in ('spring_constant', 'damping', 'goal_rate', 'inflection_ratio',
                     'goal_shape'):
            arr = _as_param(getattr(self, name), name)
            shape = arr.shape if shape is None else np.broadcast_shapes(shape, arr.shape)
            object.__setattr__(self, name, arr)
        for name in ('spring_constant', 'damping', 'goal_rate', 'inflection_ratio',
                     'goal_shape'):
            arr = np.array(np.broadcast_to(getattr(self, name), shape))
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if np.any(self.spring_constant <= 0.0):
            raise ValueError(f'spring_constant must be > 0, got {self.spring_constant.tolist()}')
        if np.any(self.damping <= 0.0):
            raise ValueError(f'damping must be > 0, got {self.damping.tolist()}')
        if np.any(self.goal_rate < 0.0):
            raise ValueError(f'goal_rate must be >= 0, got {self.goal_rate.tolist()}')
        if np.any(self.goal_shape <= 0.0):
            raise ValueError(f'goal_shape (nu) must be > 0, got {self.goal_shape.tolist()}')
        if np.any((self.inflection_ratio < 0.0) | (self.inflection_ratio > 1.0)):
            raise ValueError('inflection_ratio (t*/tau) must be in [0, 1] (t* in [0, tau]), '
                             f'got {self.inflection_ratio.tolist()}')

    @classmethod
    def defaults(cls, formulation: Formulation, n_dims: int) -> 'LdsParameters':
        """The dmpbbo v2.1 defaults for ``formulation`` in ``n_dims`` dimensions."""
        formulation = Formulation.parse(formulation)
        ones = np.ones(int(n_dims))
        return cls(DEFAULT_SPRING_CONSTANT * ones, DEFAULT_DAMPING * ones,
                   DEFAULT_GOAL_RATE[formulation] * ones, DEFAULT_INFLECTION_RATIO * ones,
                   DEFAULT_GOAL_SHAPE * ones)

    @property
    def n_dims(self) -> int:
        return int(self.spring_constant.shape[-1])

    @property
    def is_coupled(self) -> bool:
        """True when every dimension has the same parameters."""
        return all(np.all(getattr(self, f) == getattr(self, f)[..., :1])
                   for f in ('spring_constant', 'damping', 'goal_rate', 'inflection_ratio',
                             'goal_shape'))

    def as_dict(self) -> Dict[str, list]:
        return {name: getattr(self, name).tolist() for name in
                ('spring_constant', 'damping', 'goal_rate', 'inflection_ratio', 'goal_shape')}


# ------------------------------------------------------------------ closed-form subsystems


def phase(formulation: Formulation, tau: float, times: np.ndarray) -> np.ndarray:
    """Phase s(t), (N,)."""
    if formulation is Formulation.IJS:
        return systems.exponential_solution(times, tau, IJS_PHASE_ALPHA)
    return systems.constant_velocity_phase(times, tau)


def phase_range(formulation: Formulation) -> tuple:
    """(min, max) of the phase over [0, tau]: where the basis functions' centres go."""
    if formulation is Formulation.IJS:
        return float(np.exp(-IJS_PHASE_ALPHA)), 1.0
    return 0.0, 1.0


def gating(formulation: Formulation, tau: float, times: np.ndarray) -> np.ndarray:
    """Gating v(t) of the forcing term, (N,)."""
    if formulation is Formulation.IJS:
        return systems.exponential_solution(times, tau, IJS_PHASE_ALPHA)
    if formulation is Formulation.KUL:
        return systems.logistic_solution(times, tau, KUL_GATING_RATE, KUL_GATING_CAPACITY)
    one = np.ones(1)
    rising = systems.richards_solution(times, tau, SCT_GATING_ALPHA * one, SCT_GATING_NU * one,
                                       SCT_GATING_INFLECTION_RATIO * one)
    return 1.0 - rising[:, 0]


def goal_progress(formulation: Formulation, lds: LdsParameters, tau: float,
                  times: np.ndarray) -> np.ndarray:
    """Delayed-goal progress p(t) from 0 to 1, shape (..., N, D); g_hat = y0 + p (g - y0)."""
    times = np.asarray(times, dtype=float)
    shape = lds.spring_constant.shape[:-1] + (times.size, lds.n_dims)
    if formulation is Formulation.IJS:
        return np.ones(shape)
    if formulation is Formulation.KUL:
        rate = lds.goal_rate[..., None, :]
        return -np.expm1(-rate * times[:, None] / tau)
    return systems.richards_solution(times, tau, lds.goal_rate, lds.goal_shape,
                                     lds.inflection_ratio)


# ------------------------------------------------------------------ state and step


@dataclass(frozen=True)
class DmpState:
    """The state of a DMP during integration (one movement).

    Attributes
    ----------
    time : s since the start of the movement
    phase, gating : s and v (scalars, shared by all dimensions)
    position : y, (D,)
    scaled_velocity : z = tau dy/dt, (D,)
    acceleration : d2y/dt2 at this state, (D,)
    goal_hat : delayed goal, (D,)
    progress : delayed-goal progress p in [0, 1], (D,) (SCT: the goal-independent d of eq. 9)
    start : y0 of the movement, (D,)
    """

    time: float
    phase: float
    gating: float
    position: np.ndarray
    scaled_velocity: np.ndarray
    acceleration: np.ndarray
    goal_hat: np.ndarray
    progress: np.ndarray
    start: np.ndarray


@dataclass(frozen=True)
class LdsRollout:
    """A batched rollout: arrays of shape (..., N, D) except phase and gating (N,)."""

    times: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray
    accelerations: np.ndarray
    goal_hat: np.ndarray
    progress: np.ndarray
    phase: np.ndarray
    gating: np.ndarray


def check_vector(value, n_dims: int, name: str) -> np.ndarray:
    """``value`` as a float array of shape (n_dims,); ValueError naming ``name`` otherwise."""
    arr = np.asarray(value, dtype=float)
    if arr.shape != (n_dims,):
        raise ValueError(f'{name} must have shape ({n_dims},), got {arr.shape}')
    if not np.all(np.isfinite(arr)):
        raise ValueError(f'{name} contains NaN or inf: {arr.tolist()}')
    return arr


def rollout_batch(formulation: Formulation, lds: LdsParameters, tau: float, start, goal,
                  times: np.ndarray, integrator: Integrator = Integrator.EXACT,
                  forcing: Optional[ForcingTerm] = None) -> LdsRollout:
    """Roll out DMPs for a batch of LDS parameters over an even time grid, vectorized.

    Parameters
    ----------
    lds : parameters of shape (..., D), e.g. (K, D) for K optimizer samples
    tau : movement duration, s
    start, goal : (D,) positions
    times : (N,) even grid starting at 0 (it may extend past tau)
    forcing : optional forcing term (shared by the batch)

    Returns
    -------
    LdsRollout with positions etc. of shape (..., N, D)
    """
    times = np.asarray(times, dtype=float)
    if times.ndim != 1 or times.size < 2 or times[0] != 0.0 or not is_even_grid(times):
        raise ValueError('times must be an even grid of at least 2 points starting at 0')
    start = np.asarray(start, dtype=float)
    goal = np.asarray(goal, dtype=float)
    s = phase(formulation, tau, times)
    v = gating(formulation, tau, times)
    p = goal_progress(formulation, lds, tau, times)
    goal_hat = start + p * (goal - start)
    k = lds.spring_constant
    d = lds.damping
    inputs = k[..., None, :] * goal_hat
    if forcing is not None:
        inputs = inputs + (v[:, None] * forcing.evaluate(s))
    h = float(times[1] - times[0])
    y, z = simulate(tau, k, d, start, 0.0, inputs, h, integrator)
    ydd = (inputs - k[..., None, :] * y - d[..., None, :] * z) / (tau * tau)
    return LdsRollout(times, y, z / tau, ydd, goal_hat, p, s, v)


@dataclass(frozen=True)
class Dmp:
    """A DMP of one formulation: LDS parameters, duration, start, goal, optional forcing term.

    Attributes
    ----------
    formulation : Formulation
    tau : duration of the demonstrated movement, s (> 0)
    start, goal : (D,) positions of the demonstration
    lds : LdsParameters of shape (D,)
    forcing : ForcingTerm with D dimensions, or None (LDS only)
    """

    formulation: Formulation
    tau: float
    start: np.ndarray
    goal: np.ndarray
    lds: LdsParameters
    forcing: Optional[ForcingTerm] = None
    _cache: dict = field(default_factory=dict, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, 'formulation', Formulation.parse(self.formulation))
        if not (np.isfinite(self.tau) and self.tau > 0.0):
            raise ValueError(f'tau must be a positive finite duration, got {self.tau!r}')
        object.__setattr__(self, 'tau', float(self.tau))
        n = self.lds.n_dims
        if self.lds.spring_constant.shape != (n,):
            raise ValueError(f'lds must have shape (D,), got {self.lds.spring_constant.shape}')
        for name in ('start', 'goal'):
            arr = check_vector(getattr(self, name), n, name).copy()
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        if self.forcing is not None and self.forcing.n_dims != n:
            raise ValueError(f'forcing term has {self.forcing.n_dims} dimensions, DMP has {n}')

    @property
    def n_dims(self) -> int:
        return self.lds.n_dims

    def with_forcing(self, forcing: Optional[ForcingTerm]) -> 'Dmp':
        return replace(self, forcing=forcing)

    def with_tau(self, tau: float) -> 'Dmp':
        """The same movement played over a different duration (time scaling)."""
        return replace(self, tau=tau)

    # -------------------------------------------------------------- offline
    def rollout(self, times: np.ndarray, start=None, goal=None,
                integrator: Integrator = Integrator.EXACT) -> Trajectory:
        """Positions, velocities and accelerations on an even grid ``times`` (from 0), (N, D)."""
        start = self.start if start is None else check_vector(start, self.n_dims, 'start')
        goal = self.goal if goal is None else check_vector(goal, self.n_dims, 'goal')
        out = rollout_batch(self.formulation, self.lds, self.tau, start, goal, times,
                            integrator, self.forcing)
        return Trajectory(out.times, out.positions, out.velocities, out.accelerations)

    def time_grid(self, dt: float, extension: float = 1.0) -> np.ndarray:
        """An even grid from 0 to ``extension * tau`` with steps of at most ``dt``."""
        if not dt > 0.0:
            raise ValueError(f'dt must be positive, got {dt!r}')
        n = int(np.ceil(extension * self.tau / dt - 1e-9)) + 1
        return np.linspace(0.0, (n - 1) * dt, n)

    # -------------------------------------------------------------- online
    def initial_state(self, start=None, goal=None) -> DmpState:
        """State at t = 0 from ``start`` (default: the demonstration's start), at rest."""
        start = self.start if start is None else check_vector(start, self.n_dims, 'start')
        goal = self.goal if goal is None else check_vector(goal, self.n_dims, 'goal')
        zeros = np.zeros(self.n_dims)
        p0 = zeros + 1.0 if self.formulation is Formulation.IJS else zeros
        goal_hat = start + p0 * (goal - start)
        s0 = float(phase(self.formulation, self.tau, np.zeros(1))[0])
        v0 = float(gating(self.formulation, self.tau, np.zeros(1))[0])
        acc = self._acceleration(start, zeros, goal_hat, s0, v0)
        return DmpState(0.0, s0, v0, start.copy(), zeros, acc, goal_hat, p0, start.copy())

    def _acceleration(self, y, z, goal_hat, s, v):
        force = self._forcing_at(s, v)
        return (self.lds.spring_constant * (goal_hat - y) - self.lds.damping * z
                + force) / (self.tau * self.tau)

    def _forcing_at(self, s: float, v: float) -> np.ndarray:
        if self.forcing is None:
            return 0.0
        return v * (self.forcing.weights @ self.forcing.basis.activations(s))

    def discretization(self, dt: float) -> Discretization:
        """Exact one-step map of the spring-damper for step ``dt`` (cached)."""
        key = float(dt)
        disc = self._cache.get(key)
        if disc is None:
            if len(self._cache) > 64:
                self._cache.clear()
            disc = discretize(self.tau, self.lds.spring_constant, self.lds.damping, key,
                              Integrator.EXACT)
            self._cache[key] = disc
        return disc

    def step(self, state: DmpState, dt: float, goal) -> DmpState:
        """Advance ``state`` by ``dt`` seconds towards ``goal`` (D,); pure, returns a new state.

        Phase, gating and delayed goal move by their exact flow maps; the spring-damper by its
        exact transition for an input linear over the step. A goal change takes effect in this
        step (the input at the step's end uses the new goal).
        """
        goal = np.asarray(goal, dtype=float)
        tau = self.tau
        lds = self.lds
        t_next = state.time + dt
        f = self.formulation
        if f is Formulation.IJS:
            s_next = float(systems.exponential_advance(state.phase, dt, tau, IJS_PHASE_ALPHA))
            v_next = s_next
            p_next = state.progress
            goal_hat_next = goal
        else:
            s_next = min(state.phase + dt / tau, 1.0)
            if f is Formulation.KUL:
                # The gating depends on time alone, and stepping the logistic from v near its
                # capacity loses digits (K - v ~ 1e-6): evaluate the closed form at t_next.
                v_next = float(systems.logistic_solution(t_next, tau, KUL_GATING_RATE,
                                                         KUL_GATING_CAPACITY))
                decay = np.exp(-lds.goal_rate * dt / tau)
                p_next = 1.0 - (1.0 - state.progress) * decay
                # KUL's delayed goal follows the goal exponentially: continuous under goal jumps.
                goal_hat_next = goal + (state.goal_hat - goal) * decay
            else:
                v_next = 1.0 - float(systems.richards_advance(
                    1.0 - state.gating, dt, tau, SCT_GATING_ALPHA, SCT_GATING_NU,
                    self._sct_gating_asymptote()))
                p_next = systems.richards_advance(state.progress, dt, tau, lds.goal_rate,
                                                  lds.goal_shape, self._sct_goal_asymptote())
                goal_hat_next = state.start + p_next * (goal - state.start)
        k = lds.spring_constant
        u0 = k * state.goal_hat + self._forcing_at(state.phase, state.gating)
        u1 = k * goal_hat_next + self._forcing_at(s_next, v_next)
        disc = self.discretization(dt)
        phi = disc.phi
        y, z = state.position, state.scaled_velocity
        y_next = phi[:, 0, 0] * y + phi[:, 0, 1] * z + disc.g0[:, 0] * u0 + disc.g1[:, 0] * u1
        z_next = phi[:, 1, 0] * y + phi[:, 1, 1] * z + disc.g0[:, 1] * u0 + disc.g1[:, 1] * u1
        acc = (u1 - k * y_next - lds.damping * z_next) / (tau * tau)
        return DmpState(t_next, s_next, v_next, y_next, z_next, acc, goal_hat_next, p_next,
                        state.start)

    def _sct_goal_asymptote(self) -> np.ndarray:
        a = self._cache.get('goal_asymptote')
        if a is None:
            a = systems.richards_asymptote(self.lds.goal_rate, self.lds.goal_shape,
                                           self.lds.inflection_ratio)
            self._cache['goal_asymptote'] = a
        return a

    def _sct_gating_asymptote(self) -> float:
        return float(systems.richards_asymptote(SCT_GATING_ALPHA, SCT_GATING_NU,
                                                SCT_GATING_INFLECTION_RATIO))

    def velocity(self, state: DmpState) -> np.ndarray:
        """dy/dt of ``state``, (D,)."""
        return state.scaled_velocity / self.tau
