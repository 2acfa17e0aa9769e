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

"""A fast online stepper for fixed-rate execution: the math of ``Dmp.step`` in one matrix product.

``Dmp.step`` is exact but general (any dt, pure, a new state each call). At a fixed control
period ``dt`` almost everything it computes per step is either constant or a function of time
alone, so `OnlineStepper` precomputes it once per movement:

- the exact first-order-hold transition of the spring-damper for ``dt`` (``discretize``);
- the phase s, gating v, forcing term v f(s) and delayed-goal progress p on the time grid
  t_n = n dt, by the same closed forms ``rollout_batch`` uses (they depend on time only, never
  on the goal or the state).

What remains per step is linear in the state and the goal. With the stacked vector
x = [y, z, u, ydd, yd, g_hat, g_in] (D entries each; u = k g_hat + v f is the spring-damper
input at the current sample, g_in the goal input), one step is

    x[:6D] <- M @ x + c[n+1],     g_in = p[n+1] * g (SCT) or g (IJS, KUL)

with M fixed for the movement and c[n] the time-only part (forcing term, and the start's share
(1 - p) y0 of the SCT delayed goal). KUL's delayed goal g_hat <- decay g_hat + (1 - decay) g is
linear too and lives in M. That is three numpy calls per step, no allocation.

Goal changes: SCT's g_hat = y0 + p (g - y0) and IJS's g_hat = g jump with g, and the
acceleration jumps with g_hat. For those formulations the goal can be passed through a
critically damped filter (two identical first-order stages, time constant ``T`` each, exact
discretization), which keeps g_hat and the acceleration continuous. KUL's delayed goal already
follows the goal exponentially, so it is never filtered.

Steps always advance by exactly ``dt``: a late caller takes several steps (see the executor
node), so the online sequence stays on the grid of ``Dmp.rollout(dmp.time_grid(dt))``.
"""
from __future__ import annotations

import math
from typing import Tuple

import numpy as np

from dmp_glde_ros.core.dmp import Dmp, Formulation, check_vector, gating, goal_progress, phase
from dmp_glde_ros.core.dynamics.integration import Integrator, discretize

# Filter transients shorter than this fraction of the goal step are snapped to the goal.
_FILTER_SNAP = 1e-13


class OnlineStepper:
    """Integrate one DMP movement at a fixed step, in place.

    Parameters
    ----------
    dmp : the DMP to play (its ``tau`` is the duration of the movement, s)
    dt : the step (control period), s
    goal_filter_time_constant : T of each of the two first-order goal-filter stages, s; 0
        turns filtering off (IJS and SCT then see goal steps directly)

    Notes
    -----
    Read the state through the properties (``position``, ``velocity``, ``acceleration``, ...);
    they return views of internal buffers that change at the next step: copy them to keep them.
    """

    def __init__(self, dmp: Dmp, dt: float, goal_filter_time_constant: float = 0.0) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f'dt must be a positive number of seconds, got {dt!r}')
        if not (math.isfinite(goal_filter_time_constant) and goal_filter_time_constant >= 0.0):
            raise ValueError('goal_filter_time_constant must be >= 0 s, got '
                             f'{goal_filter_time_constant!r}')
        self.dmp = dmp
        self.dt = float(dt)
        self.formulation = dmp.formulation
        self._sct = dmp.formulation is Formulation.SCT
        n = dmp.n_dims
        self.n_dims = n
        tau = dmp.tau
        k = dmp.lds.spring_constant
        d = dmp.lds.damping
        self._filtered = (goal_filter_time_constant > 0.0
                          and self.formulation is not Formulation.KUL)
        self._alpha = (-math.expm1(-self.dt / goal_filter_time_constant)
                       if self._filtered else 1.0)
        if self._alpha >= 1.0:
            self._filtered, self._alpha = False, 1.0
        disc = discretize(tau, k, d, self.dt, Integrator.EXACT)
        g10, g11 = disc.g1[:, 0], disc.g1[:, 1]
        if self.formulation is Formulation.KUL:
            decay = np.exp(-dmp.lds.goal_rate * self.dt / tau)
            ch, cg = np.diag(decay), np.diag(1.0 - decay)
        else:
            ch, cg = np.zeros((n, n)), np.eye(n)
        # Outputs [y, yd, u, g_hat, ydd] from inputs [y, yd, u, g_hat, g_in] (yd = z / tau).
        zero = np.zeros((n, n))
        ghat = np.hstack([zero, zero, zero, ch, cg])
        u1 = k[:, None] * ghat
        y1 = (np.hstack([np.diag(disc.phi[:, 0, 0]), np.diag(disc.phi[:, 0, 1] * tau),
                         np.diag(disc.g0[:, 0]), zero, zero]) + g10[:, None] * u1)
        z1 = (np.hstack([np.diag(disc.phi[:, 1, 0]), np.diag(disc.phi[:, 1, 1] * tau),
                         np.diag(disc.g0[:, 1]), zero, zero]) + g11[:, None] * u1)
        acc1 = (u1 - k[:, None] * y1 - d[:, None] * z1) / (tau * tau)
        self._matrix = np.ascontiguousarray(np.vstack([y1, z1 / tau, u1, ghat, acc1]))
        # How a time-only input e (added to g_hat) and the forcing f (added to u) enter each
        # output row: c[n] = e[n] * e_rows + f[n] * f_rows.
        self._e_rows = np.vstack([g10 * k, g11 * k / tau, k, np.ones(n),
                                  (k - k * g10 * k - d * g11 * k) / tau ** 2])
        self._f_rows = np.vstack([g10, g11 / tau, np.ones(n), np.zeros(n),
                                  (1.0 - k * g10 - d * g11) / tau ** 2])
        self._buffers = (np.zeros(5 * n), np.zeros(5 * n))
        self._views = tuple(self._make_views(b) for b in self._buffers)
        self._cur = 0
        self._goal = np.zeros(n)
        self._goal_stage = (np.zeros(n), np.zeros(n))
        self._filter_steps = -1
        self._tmp = np.zeros(n)
        self._n = 0
        self._n_table = 0
        self._start = np.zeros(n)
        self._ready = False

    # ---------------------------------------------------------------- set-up
    def _make_views(self, buf: np.ndarray) -> dict:
        n = self.n_dims
        names = ('position', 'velocity', 'input', 'goal_hat', 'goal_input')
        views = {name: buf[i * n:(i + 1) * n] for i, name in enumerate(names)}
        # The matrix writes the acceleration where the next step's goal input goes: it is
        # read between steps, and the goal input is written at the start of a step.
        views['acceleration'] = views['goal_input']
        views['state'] = buf
        return views

    def _extend_tables(self, n_points: int) -> None:
        """Time-only tables for t_n = n dt, n < n_points (closed forms of ``rollout_batch``)."""
        dmp = self.dmp
        times = np.arange(n_points) * self.dt
        with np.errstate(over='ignore'):  # KUL's logistic gating saturates to 0 far past tau
            s = phase(self.formulation, dmp.tau, times)
            v = gating(self.formulation, dmp.tau, times)
        p = goal_progress(self.formulation, dmp.lds, dmp.tau, times)
        f = (v[:, None] * dmp.forcing.evaluate(s) if dmp.forcing is not None
             else np.zeros((n_points, self.n_dims)))
        e = (1.0 - p) * self._start if self.formulation is Formulation.SCT else 0.0 * p
        const = (e[:, None, :] * self._e_rows + f[:, None, :] * self._f_rows)
        self._const = const.reshape(n_points, -1)
        # Row views made once: indexing a 2-D array per step costs more than the add itself.
        self._const_rows = list(self._const)
        self._progress_rows = list(p)
        self._phase, self._gating, self._progress, self._forcing = s, v, p, f
        self._n_table = n_points

    def reset(self, start, goal, velocity=None) -> None:
        """Start a movement at ``start`` (D,) towards ``goal`` (D,), at rest or at ``velocity``.

        Raises
        ------
        ValueError
            If a vector has the wrong size or is not finite.
        """
        n = self.n_dims
        start = check_vector(start, n, 'start')
        goal = check_vector(goal, n, 'goal')
        velocity = np.zeros(n) if velocity is None else check_vector(velocity, n, 'velocity')
        self._start = start.copy()
        self._extend_tables(max(self._n_table, int(math.ceil(2.0 * self.dmp.tau / self.dt)) + 2))
        self._n = 0
        self._cur = 0
        self._goal[:] = goal
        for stage in self._goal_stage:
            stage[:] = goal
        self._filter_steps = -1
        view = self._views[0]
        dmp = self.dmp
        k = dmp.lds.spring_constant
        ghat = start + self._progress[0] * (goal - start)
        view['position'][:] = start
        view['velocity'][:] = velocity
        view['input'][:] = k * ghat + self._forcing[0]
        view['goal_hat'][:] = ghat
        view['acceleration'][:] = (view['input'] - k * start
                                   - dmp.lds.damping * dmp.tau * velocity) / dmp.tau ** 2
        self._ready = True

    def set_goal(self, goal) -> None:
        """Move the goal (D,); it takes effect in the next step (through the filter, if on).

        Raises
        ------
        ValueError
            If ``goal`` has the wrong size or is not finite.
        """
        goal = check_vector(goal, self.n_dims, 'goal')
        self._goal[:] = goal
        self._filter_steps = 0 if self._filtered else -1
        if not self._filtered:
            for stage in self._goal_stage:
                stage[:] = goal

    # ---------------------------------------------------------------- the step
    def step(self) -> None:
        """Advance the state by one ``dt``, in place."""
        if not self._ready:
            raise ValueError('reset() must be called before step()')
        n1 = self._n + 1
        if n1 >= self._n_table:
            self._extend_tables(2 * self._n_table)
        if self._filter_steps >= 0:
            self._filter_step()
        cur = self._views[self._cur]
        if self._sct:
            np.multiply(self._progress_rows[n1], self._goal_stage[1], out=cur['goal_input'])
        else:
            np.copyto(cur['goal_input'], self._goal_stage[1])
        self._cur = nxt = 1 - self._cur
        out = self._buffers[nxt]
        np.dot(self._matrix, cur['state'], out=out)
        np.add(out, self._const_rows[n1], out=out)
        self._n = n1

    def _filter_step(self) -> None:
        a = self._alpha
        first, second = self._goal_stage
        tmp = self._tmp
        np.subtract(self._goal, first, out=tmp)
        tmp *= a
        first += tmp
        np.subtract(first, second, out=tmp)
        tmp *= a
        second += tmp
        # The cascade's step response leaves (1 - a)^m (1 + m a / (1 - a)) of the step after m
        # steps; once that is negligible (and the stages agree), snap to the goal exactly.
        m = self._filter_steps + 1
        self._filter_steps = m
        if (1.0 - a) ** m * (1.0 + m * a / (1.0 - a)) < _FILTER_SNAP:
            scale = 1.0 + float(np.max(np.abs(self._goal)))
            if float(np.max(np.abs(self._goal - second))) < 1e-12 * scale:
                first[:] = self._goal
                second[:] = self._goal
                self._filter_steps = -1

    # ---------------------------------------------------------------- state (views)
    @property
    def step_index(self) -> int:
        return self._n

    @property
    def time(self) -> float:
        """s since the start of the movement (an exact multiple of ``dt``)."""
        return self._n * self.dt

    @property
    def phase(self) -> float:
        return float(self._phase[self._n])

    @property
    def gating(self) -> float:
        return float(self._gating[self._n])

    @property
    def progress(self) -> np.ndarray:
        """Delayed-goal progress p (D,) in [0, 1] (IJS: 1)."""
        return self._progress[self._n]

    @property
    def mean_progress(self) -> float:
        """What drives orientation: mean p, or 1 - s for IJS (whose p is 1 from the start)."""
        if self.formulation is Formulation.IJS:
            return 1.0 - float(self._phase[self._n])
        return float(self._progress[self._n].mean())

    @property
    def position(self) -> np.ndarray:
        return self._views[self._cur]['position']

    @property
    def velocity(self) -> np.ndarray:
        return self._views[self._cur]['velocity']

    @property
    def acceleration(self) -> np.ndarray:
        return self._views[self._cur]['acceleration']

    @property
    def goal_hat(self) -> np.ndarray:
        return self._views[self._cur]['goal_hat']

    @property
    def goal(self) -> np.ndarray:
        """The goal last set (unfiltered), (D,)."""
        return self._goal

    @property
    def filtered_goal(self) -> np.ndarray:
        """The goal the delayed goal currently heads for (after the filter), (D,)."""
        return self._goal_stage[1]

    @property
    def start(self) -> np.ndarray:
        return self._start

    @property
    def filter_active(self) -> bool:
        return self._filter_steps >= 0

    @property
    def filter_gain(self) -> float:
        """Per-step gain of each goal-filter stage (1: no filter)."""
        return self._alpha

    # ---------------------------------------------------------------- planning
    def copy(self) -> 'OnlineStepper':
        """An independent stepper in the same state (for planning ahead)."""
        other = object.__new__(OnlineStepper)
        other.__dict__.update(self.__dict__)
        other._buffers = tuple(b.copy() for b in self._buffers)
        other._views = tuple(other._make_views(b) for b in other._buffers)
        other._goal = self._goal.copy()
        other._goal_stage = tuple(s.copy() for s in self._goal_stage)
        other._tmp = self._tmp.copy()
        return other

    def plan(self, n_steps: int) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                          np.ndarray]:
        """The next ``n_steps`` states from the current one, without changing this stepper.

        Vectorized (no Python loop over the steps): the goal filter's remaining response has
        a closed form (two equal first-order stages: e2[m] = (1-a)^m (e2[0] + m a e1[0]) for
        the stages' distances to the goal), so the goal input of every step is known, and the
        recurrence s[k+1] = A s[k] + w[k] on s = [y, yd, u, g_hat] is an inclusive scan, done
        in log2(n) batched products with A^1, A^2, A^4, ... (Hillis-Steele). Agrees with
        stepping to ~1e-14 (the filter's snap to the goal, < 1e-13 of the step, is not
        reproduced).

        Returns
        -------
        times (n,) s since the start, positions, velocities, accelerations (n, D), and the
        orientation-driving progress (n,)
        """
        n_steps = int(n_steps)
        if n_steps < 0:
            raise ValueError(f'n_steps must be >= 0, got {n_steps}')
        if not self._ready:
            raise ValueError('reset() must be called before plan()')
        n, big = self.n_dims, 4 * self.n_dims
        if self._n + n_steps + 1 >= self._n_table:
            self._extend_tables(max(2 * self._n_table, self._n + n_steps + 2))
        idx = np.arange(self._n + 1, self._n + n_steps + 1)
        first, second = self._goal_stage
        if self._filter_steps >= 0:
            a = self._alpha
            m = np.arange(1, n_steps + 1, dtype=float)[:, None]
            decay = (1.0 - a) ** m
            goal_in = self._goal + decay * ((second - self._goal)
                                            + m * a * (first - self._goal))
        else:
            goal_in = np.broadcast_to(second, (n_steps, n))
        if self._sct:
            goal_in = self._progress[idx] * goal_in
        const = self._const[idx]
        matrix = self._matrix
        a_pow = matrix[:big, :big].copy()
        states = np.empty((n_steps + 1, big))
        states[0] = self._views[self._cur]['state'][:big]
        states[1:] = goal_in @ matrix[:big, big:].T + const[:, :big]
        d = 1
        while d <= n_steps:
            states[d:] += states[:-d] @ a_pow.T
            a_pow = a_pow @ a_pow
            d *= 2
        acc = states[:-1] @ matrix[big:, :big].T + goal_in @ matrix[big:, big:].T \
            + const[:, big:]
        times = idx * self.dt
        if self.formulation is Formulation.IJS:
            prog = 1.0 - self._phase[idx]
        else:
            prog = self._progress[idx].mean(axis=1)
        return (times, states[1:, :n].copy(), states[1:, n:2 * n].copy(), acc,
                np.asarray(prog, dtype=float))


def slerp(q0: np.ndarray, q1: np.ndarray, fraction: float) -> Tuple[float, float, float, float]:
    """Spherical interpolation between unit quaternions (x, y, z, w), the short way round.

    Returns the normalized quaternion as a tuple of floats (cheap to put into a message).
    """
    x0, y0, z0, w0 = (float(c) for c in q0)
    x1, y1, z1, w1 = (float(c) for c in q1)
    dot = x0 * x1 + y0 * y1 + z0 * z1 + w0 * w1
    if dot < 0.0:
        x1, y1, z1, w1, dot = -x1, -y1, -z1, -w1, -dot
    if dot > 0.9995:
        # Nearly parallel (under 1.8 deg apart): normalized linear interpolation, within 1e-6 rad
        # of slerp, avoids dividing by sin(theta) -> 0.
        a, b = 1.0 - fraction, fraction
    else:
        theta = math.acos(dot)
        sin_theta = math.sin(theta)
        a = math.sin((1.0 - fraction) * theta) / sin_theta
        b = math.sin(fraction * theta) / sin_theta
    x, y, z, w = a * x0 + b * x1, a * y0 + b * y1, a * z0 + b * z1, a * w0 + b * w1
    norm = math.sqrt(x * x + y * y + z * z + w * w)
    return x / norm, y / norm, z / norm, w / norm


class OrientationFollower:
    """Orientation that goes from a start to a (moving) goal orientation with the DMP's progress.

    q(t) = slerp(q_start, q_goal_filtered, progress(t)); a goal change passes through the same
    two-stage filter as the positions (slerp by the stage gain each step), so the orientation
    stays continuous. Quaternions are (x, y, z, w) and stay normalized.
    """

    def __init__(self, start, goal, alpha: float = 1.0) -> None:
        self.start = _unit(start, 'start orientation')
        self.goal = _unit(goal, 'goal orientation')
        self._stages = [self.goal.copy(), self.goal.copy()]
        self.alpha = float(alpha)

    def set_goal(self, goal) -> None:
        self.goal = _unit(goal, 'goal orientation')
        if self.alpha >= 1.0:
            self._stages = [self.goal.copy(), self.goal.copy()]

    def step(self) -> None:
        """Advance the goal filter by one step."""
        if self.alpha < 1.0:
            self._stages[0] = np.array(slerp(self._stages[0], self.goal, self.alpha))
            self._stages[1] = np.array(slerp(self._stages[1], self._stages[0], self.alpha))

    def at(self, progress: float) -> Tuple[float, float, float, float]:
        """Orientation at delayed-goal progress ``progress`` in [0, 1]."""
        return slerp(self.start, self._stages[1], min(max(progress, 0.0), 1.0))


def _unit(q, name: str) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (4,) or not np.all(np.isfinite(q)):
        raise ValueError(f'{name} must be 4 finite numbers (x, y, z, w), got {q.tolist()}')
    norm = float(np.linalg.norm(q))
    if norm < 1e-9:
        raise ValueError(f'{name} has zero norm')
    return q / norm


def filter_gain(dt: float, time_constant: float) -> float:
    """Per-step gain of one first-order goal-filter stage (1 when filtering is off)."""
    return 1.0 if time_constant <= 0.0 else -math.expm1(-dt / time_constant)
