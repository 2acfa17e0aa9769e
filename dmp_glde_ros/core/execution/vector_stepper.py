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
The vector stepper: one DMP movement at a fixed control period, in place.

Phase stopping may slow its clock (``step(time_scaling)``).

At a fixed control period ``dt`` almost everything ``Dmp.step`` computes per step is constant
or a function of time alone, so `VectorStepper` precomputes it once per movement: the exact
first-order-hold transition of the spring-damper for ``dt`` (``discretize``), and the phase s,
gating v, forcing term v f(s) and delayed-goal progress p on the grid t_n = n dt, by the
closed forms ``rollout_batch`` uses. With the stacked vector x = [y, yd, u, g_hat, g_in] (D
entries each; u = k g_hat + v f the spring-damper input, g_in the goal input; the matrix writes
the acceleration where the next step's g_in goes) one step is

    x <- M @ x + c[n+1],     g_in = p[n+1] * g (IJS, SCT; IJS's p is 1) or g (KUL)

with M fixed for the movement (``vector_plan.transition``; KUL's delayed goal lives in it)
and c[n] the time-only part (forcing term, and the start's share (1 - p) y0 of the delayed
goal): three numpy calls per step, no allocation. The goal passes through ``goal_filter``
(IJS and SCT, if its time constant is > 0).

Time scaling (phase stopping): ``step(time_scaling=kappa)`` advances the DMP's clock by
kappa dt for one control period. At kappa = 1 a step advances by exactly ``dt`` (a late caller
takes several steps), so the sequence stays on the grid of ``Dmp.rollout(dmp.time_grid(dt))``
and uses the tables. The first step with kappa < 1 leaves the grid for the rest of the
movement: from then on each step builds the exact transition for its own kappa dt (the one
discretization) and evaluates the time-only rows at its own time by the same closed forms, so
phase, gating, delayed goal, forcing term and goal filter all run on the one stretched clock.
``velocity`` and ``acceleration`` are then in wall time (kappa dy/dt and
kappa^2 d2y/dt2 + (dkappa/dt) dy/dt); ``time`` is the DMP's time.

Bounded per-movement work: the time-only rows are computed in chunks of `TABLE_CHUNK` steps,
on demand, into buffers allocated once per stepper and refilled in place, so ``reset`` costs
the same at any tau and memory does not grow with the movement. A refill (the closed forms for
2048 steps) takes ~0.2 ms for 7 dimensions here (docs/model_files.md); the step that
crosses a chunk boundary pays it, every 2048 steps (2 s at 1 kHz). ``plan`` (its scan and
the transition are in ``vector_plan``) computes its own rows for its horizon, in O(points
kept); plans longer than `MAX_PLAN_POINTS` points are refused.
"""
from __future__ import annotations

import math
from typing import Tuple

from dmp_glde_ros.core.execution import goal_filter
from dmp_glde_ros.core.execution.protocol import check_filter_time_constant
from dmp_glde_ros.core.execution.protocol import check_time_scaling
from dmp_glde_ros.core.execution.vector_plan import exact_step, plan_from, transition
from dmp_glde_ros.core.execution.vector_view import VectorView
from dmp_glde_ros.core.model.dmp import Dmp
from dmp_glde_ros.core.validation import check_finite_array, check_positive
import numpy as np

__all__ = ['MAX_PLAN_POINTS', 'MAX_PLAN_STEPS', 'TABLE_CHUNK', 'VectorStepper']

TABLE_CHUNK = 2048
"""Steps of time-only rows computed per refill (buffers of this many rows, reused)."""
MAX_PLAN_POINTS = 200_000
"""Most points one ``plan`` returns (~50 MB for 7 dimensions); decimate with ``every``."""
MAX_PLAN_STEPS = 100_000_000
"""Longest horizon ``plan`` accepts, steps (28 h at 1 kHz)."""


class VectorStepper(VectorView):
    """
    Integrate one DMP movement at a fixed control period, in place.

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
    ``time`` is the DMP's time, ``step_index`` counts control periods.

    """

    def __init__(self, dmp: Dmp, dt: float, goal_filter_time_constant: float = 0.0) -> None:
        check_positive('dt', dt)
        self._time_constant = check_filter_time_constant(goal_filter_time_constant)
        self.dmp = dmp
        self.dt = float(dt)
        self.formulation = dmp.formulation
        spec = self._spec = dmp.formulation.spec
        # g_hat = y0 + p (g - y0): the goal input is p g, the start's share (1 - p) y0.
        self._from_progress = spec.goal_hat_from_progress
        n = dmp.n_dims
        self.n_dims = n
        self._filtered = goal_filter_time_constant > 0.0 and self._from_progress
        self._alpha = (goal_filter.stage_rate(self.dt, goal_filter_time_constant)
                       if self._filtered else 1.0)
        if self._alpha >= 1.0:
            self._filtered, self._alpha = False, 1.0
        self._matrix, self._e_rows, self._f_rows = self._transition(self.dt)
        self._transitions = {1: (self._matrix, self._e_rows, self._f_rows)}
        self._buffers = (np.zeros(5 * n), np.zeros(5 * n))
        self._views = tuple(self._make_views(b) for b in self._buffers)
        self._cur = 0
        self._goal = np.zeros(n)
        self._goal_stage = (np.zeros(n), np.zeros(n))
        self._filter_steps = -1
        self._tmp = np.zeros(n)
        self._n = 0
        self._start = np.zeros(n)
        self._ready = False
        # The time-only rows of steps chunk_first .. chunk_first + TABLE_CHUNK - 1, refilled in
        # place; the row views are made once (indexing a 2-D array per step costs more than
        # the add itself) and stay valid across refills.
        self._chunk_first = 0
        self._const = np.zeros((TABLE_CHUNK, 5 * n))
        self._phase = np.zeros(TABLE_CHUNK)
        self._gating = np.zeros(TABLE_CHUNK)
        self._progress = np.zeros((TABLE_CHUNK, n))
        self._forcing = np.zeros((TABLE_CHUNK, n))
        self._const_rows = list(self._const)
        self._progress_rows = list(self._progress)
        self._chunk_steps = np.arange(TABLE_CHUNK)
        # Off the grid (after a step with time scaling < 1): DMP time, the time-only values
        # of the current step, the last step's kappa and the wall-time outputs.
        self._on_grid = True
        self._t = 0.0
        self._off = (0.0, 0.0, np.zeros(n), np.zeros(n))  # phase, gating, progress, forcing
        self._kappa = 1.0
        self._wall_velocity = np.zeros(n)
        self._wall_acceleration = np.zeros(n)
        self._scaled_discretization = (math.nan, None)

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

    def _transition(self, dt: float):
        """Return (matrix, e_rows, f_rows) of one step of ``dt`` s (``vector_plan``)."""
        return transition(self.dmp, self._spec, dt)

    def _time_terms(self, times: np.ndarray):
        """Return s, v (N,), p, f (N, D) at ``times`` (closed forms of ``rollout_batch``)."""
        dmp = self.dmp
        with np.errstate(over='ignore'):  # KUL's logistic gating saturates to 0 far past tau
            s = self._spec.phase(dmp.tau, times)
            v = self._spec.gating(dmp.tau, times)
        p = self._spec.goal_progress(dmp.lds, dmp.tau, times)
        f = (v[:, None] * dmp.forcing.evaluate(s) if dmp.forcing is not None
             else np.zeros((times.size, self.n_dims)))
        return s, v, p, f

    def _rows(self, times: np.ndarray, e_rows: np.ndarray, f_rows: np.ndarray):
        """Time-only rows at ``times``: s, v, p, f and the constant part c of each step."""
        s, v, p, f = self._time_terms(times)
        e = (1.0 - p) * self._start if self._from_progress else 0.0 * p
        const = e[:, None, :] * e_rows + f[:, None, :] * f_rows
        const = const.reshape(times.size, 5 * self.n_dims)
        return s, v, p, f, const

    def _fill(self, first: int) -> None:
        """Refill the chunk buffers in place with the rows of steps first .. first+CHUNK-1."""
        s, v, p, f, const = self._rows((self._chunk_steps + first) * self.dt, self._e_rows,
                                       self._f_rows)
        np.copyto(self._phase, s)
        np.copyto(self._gating, v)
        np.copyto(self._progress, p)
        np.copyto(self._forcing, f)
        np.copyto(self._const, const)
        self._chunk_first = first

    def reset(self, start, goal, velocity=None) -> None:
        """
        Start a movement at ``start`` (D,) towards ``goal`` (D,), at rest or at ``velocity``.

        Raises
        ------
        ValueError
            If a vector has the wrong size or is not finite.

        """
        n = self.n_dims
        start = check_finite_array('start', start, (n,))
        goal = check_finite_array('goal', goal, (n,))
        velocity = (np.zeros(n) if velocity is None
                    else check_finite_array('velocity', velocity, (n,)))
        self._start[:] = start
        self._fill(0)
        self._n = 0
        self._cur = 0
        self._goal[:] = goal
        for stage in self._goal_stage:
            stage[:] = goal
        self._filter_steps = -1
        if not self._on_grid:
            del self.step  # the grid's step again (see _scaled_step)
        self._on_grid = True
        self._t = 0.0
        self._kappa = 1.0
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
        """
        Move the goal (D,); it takes effect in the next step (through the filter, if on).

        Raises
        ------
        ValueError
            If ``goal`` has the wrong size or is not finite.

        """
        goal = check_finite_array('goal', goal, (self.n_dims,))
        self._goal[:] = goal
        self._filter_steps = 0 if self._filtered else -1
        if not self._filtered:
            for stage in self._goal_stage:
                stage[:] = goal

    # ---------------------------------------------------------------- the step
    def step(self, time_scaling: float = 1.0) -> None:
        """
        Advance one control period: the DMP's clock by ``time_scaling`` dt, in place.

        Raises
        ------
        ValueError
            Before ``reset``, or if ``time_scaling`` is not in (0, 1].

        """
        if time_scaling != 1.0:  # off the grid from here on (see _leave_grid)
            self._off_grid_step(time_scaling)
            return
        if not self._ready:
            raise ValueError('reset() must be called before step()')
        n1 = self._n + 1
        j = n1 - self._chunk_first
        if j >= TABLE_CHUNK:
            self._fill(n1)
            j = 0
        if self._filter_steps >= 0:
            self._filter_step(self._alpha)
        cur = self._views[self._cur]
        if self._from_progress:
            np.multiply(self._progress_rows[j], self._goal_stage[1], out=cur['goal_input'])
        else:
            np.copyto(cur['goal_input'], self._goal_stage[1])
        self._cur = nxt = 1 - self._cur
        out = self._buffers[nxt]
        np.dot(self._matrix, cur['state'], out=out)
        np.add(out, self._const_rows[j], out=out)
        self._n = n1

    def _off_grid_step(self, time_scaling: float = 1.0) -> None:
        """Off the grid every step is a scaled one (``step`` is this once off the grid)."""
        self._scaled_step(check_time_scaling(time_scaling))

    def _scaled_step(self, kappa: float) -> None:
        """One control period off the grid: the exact step of kappa dt at the DMP's time."""
        if not self._ready:
            raise ValueError('reset() must be called before step()')
        if self._on_grid:
            j = self._n - self._chunk_first
            self._t = self._n * self.dt
            self._off = (float(self._phase[j]), float(self._gating[j]),
                         self._progress[j].copy(), self._forcing[j].copy())
            self._on_grid = False
            # The grid's step checks only the time scaling: from now on every call goes here.
            self.step = self._off_grid_step
        h = kappa * self.dt
        if self._filter_steps >= 0:
            self._filter_step(goal_filter.scaled_rate(self._alpha, kappa))
        t1 = self._t + h
        s, v, p, f = self._time_terms(np.array([t1]))
        self._cur = nxt = 1 - self._cur
        exact_step(self, h, self._views[1 - nxt], self._views[nxt], p[0], f[0])
        self._off = (float(s[0]), float(v[0]), p[0], f[0])
        self._t = t1
        self._n += 1
        previous, self._kappa = self._kappa, kappa
        view = self._views[nxt]
        ydot = view['velocity']
        np.multiply(ydot, kappa, out=self._wall_velocity)
        np.multiply(view['acceleration'], kappa * kappa, out=self._wall_acceleration)
        self._wall_acceleration += (kappa - previous) / self.dt * ydot

    def _filter_step(self, a: float) -> None:
        # goal_filter.advanced, in place (this runs every tick while a goal settles).
        first, second = self._goal_stage
        tmp = self._tmp
        np.subtract(self._goal, first, out=tmp)
        tmp *= a
        first += tmp
        np.subtract(first, second, out=tmp)
        tmp *= a
        second += tmp
        # Once what is left of the goal step is negligible (and the stages agree), snap to the
        # goal exactly.
        m = self._filter_steps + 1
        self._filter_steps = m
        if goal_filter.settled(a, m):
            scale = 1.0 + float(np.max(np.abs(self._goal)))
            if float(np.max(np.abs(self._goal - second))) < 1e-12 * scale:
                first[:] = self._goal
                second[:] = self._goal
                self._filter_steps = -1

    # ---------------------------------------------------------------- planning
    def plan(self, n_steps: int, every: int = 1, time_scaling: float = 1.0
             ) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """
        Return the next ``n_steps`` periods' states if time ran at ``time_scaling`` from now.

        This stepper does not change (see ``vector_plan.plan_from`` for the method and its
        accuracy). ``every=k`` keeps every k-th period and the last one.

        Returns
        -------
        times (m,) s: the DMP's time now plus wall time ahead; positions, velocities,
        accelerations (m, D) in wall time; the orientation-driving progress (m,);
        m = ceil(n_steps / every)

        Raises
        ------
        ValueError
            If ``n_steps`` < 0 or beyond `MAX_PLAN_STEPS`, ``every`` < 1, more than
            `MAX_PLAN_POINTS` points would be kept, ``time_scaling`` is not in (0, 1], or
            before ``reset``.

        """
        kappa = check_time_scaling(time_scaling)
        if not self._ready:
            raise ValueError('reset() must be called before plan()')
        return plan_from(self, int(n_steps), int(every), kappa, MAX_PLAN_STEPS,
                         MAX_PLAN_POINTS)

    def _plan_transition(self, stride: int, h: float):
        """Return the transition of ``stride`` steps of ``h`` s (cached for h = dt)."""
        if h != self.dt:
            return self._transition(stride * h)
        if stride not in self._transitions:
            if len(self._transitions) > 8:
                self._transitions = {1: self._transitions[1]}
            self._transitions[stride] = self._transition(stride * self.dt)
        return self._transitions[stride]
