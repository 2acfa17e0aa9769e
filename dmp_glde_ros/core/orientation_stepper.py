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
Online orientation stepper at a fixed period, and the 7-D pose stepper built on it.

`OrientationStepper` is the fixed-dt, in-place counterpart of ``OrientationDmp.step`` (which
it reproduces to ~1e-15): the spring-damper on the tangent coordinates y = log(q g^-1) moves
by the same exact first-order-hold transition (``discretize``), with phase, gating, forcing
term and delayed-goal progress tabulated on t_n = n dt once per movement, as in
`OnlineStepper`. Per tick that is one 15 x 15 product, two adds and exp(y) g in scalar math;
nothing is allocated while the goal rests.

Why not an `OnlineStepper` on y: a goal change re-expresses the state (y, yd, the delayed
goal and SCT's start share) at the new goal, and `OnlineStepper` bakes the start into its
tables and has no way to set its state mid-movement. Phase 2 can add that to
`OnlineStepper` and make this class a thin wrapper.

Goal changes pass through the same critically damped filter as the positions (two equal
first-order stages, time constant T), here two slerp stages per tick, for every formulation
(KUL too: re-expressing the velocity at a moved goal changes the damping term, which for a
30 deg step is a visible acceleration jump). While the filter is active each tick also
re-expresses the state at the filtered goal (numpy temporaries, freed at once).
"""
from __future__ import annotations

import copy
import math
from typing import Optional, Tuple

from dmp_glde_ros.core.dynamics.integration import discretize, Integrator
from dmp_glde_ros.core.orientation import angle_between as _angle_between
from dmp_glde_ros.core.orientation import check_quaternions, OrientationDmp
from dmp_glde_ros.core.rotations import angular_from_tangent, tangent_from_angular
from dmp_glde_ros.core.rotations import conjugate as _conjugate
from dmp_glde_ros.core.rotations import from_rotation_vector as _exp
from dmp_glde_ros.core.rotations import hemisphere as _hemisphere
from dmp_glde_ros.core.rotations import IDENTITY, OrientationFollower
from dmp_glde_ros.core.rotations import multiply as _multiply
from dmp_glde_ros.core.rotations import rotation_vector as _log
from dmp_glde_ros.core.rotations import slerp as _slerp
from dmp_glde_ros.core.stepper import OnlineStepper
import numpy as np

__all__ = ['LearnedOrientation', 'OrientationStepper', 'PoseStepper', 'executed_orientation']

# Filter transients below this fraction of the goal step are snapped to the goal.
_FILTER_SNAP = 1e-13


class OrientationStepper:
    """
    Integrate one orientation movement at a fixed step ``dt``, in place.

    Parameters
    ----------
    dmp
        the orientation DMP to play
    dt
        control period, s
    goal_filter_time_constant
        T of each of the two slerp filter stages, s; 0 turns the filter off

    Notes
    -----
    ``quaternion`` and ``tangent_position`` are views of buffers the next step overwrites.

    """

    def __init__(self, dmp: OrientationDmp, dt: float,
                 goal_filter_time_constant: float = 0.0) -> None:
        if not (math.isfinite(dt) and dt > 0.0):
            raise ValueError(f'dt must be a positive number of seconds, got {dt!r}')
        if not (math.isfinite(goal_filter_time_constant) and goal_filter_time_constant >= 0.0):
            raise ValueError('goal_filter_time_constant must be >= 0 s, got '
                             f'{goal_filter_time_constant!r}')
        self.dmp = dmp
        self.dt = float(dt)
        inner = dmp.dmp
        tau = inner.tau
        k, d = inner.lds.spring_constant, inner.lds.damping
        self._alpha = (-math.expm1(-self.dt / goal_filter_time_constant)
                       if goal_filter_time_constant > 0.0 else 1.0)
        disc = discretize(tau, k, d, self.dt, Integrator.EXACT)
        spec = inner.formulation.spec
        ch = np.broadcast_to(spec.goal_hat_decay(inner.lds, tau, self.dt), (3,)).astype(float)
        # A delayed goal with dynamics of its own (KUL) is a state; otherwise it is the start
        # share (1 - p) y0 of the progress table (SCT; IJS has p = 1).
        self._goal_is_state = bool(np.any(ch > 0.0))
        # x = [y, z, u, g_hat, e] -> [y, z, u, g_hat, ydd]; e = SCT's start share of g_hat.
        eye, zero = np.eye(3), np.zeros((3, 3))
        ghat = np.hstack([zero, zero, zero, np.diag(ch), eye])
        u1 = k[:, None] * ghat
        y1 = (np.hstack([np.diag(disc.phi[:, 0, 0]), np.diag(disc.phi[:, 0, 1]),
                         np.diag(disc.g0[:, 0]), zero, zero]) + disc.g1[:, 0, None] * u1)
        z1 = (np.hstack([np.diag(disc.phi[:, 1, 0]), np.diag(disc.phi[:, 1, 1]),
                         np.diag(disc.g0[:, 1]), zero, zero]) + disc.g1[:, 1, None] * u1)
        acc = (u1 - k[:, None] * y1 - d[:, None] * z1) / tau ** 2
        self._matrix = np.ascontiguousarray(np.vstack([y1, z1, u1, ghat, acc]))
        # How the forcing term f[n+1] enters each output row.
        self._f_rows = np.concatenate([disc.g1[:, 0], disc.g1[:, 1], np.ones(3), np.zeros(3),
                                       (1.0 - k * disc.g1[:, 0] - d * disc.g1[:, 1]) / tau ** 2])
        self._buffers = (np.zeros(15), np.zeros(15))
        self._cur = 0
        self._q = np.zeros(4)
        self._ref = np.array([0.0, 0.0, 0.0, 1.0])  # the goal y refers to
        self._goal = self._ref.copy()
        self._stages = [self._ref.copy(), self._ref.copy()]
        self._filter_steps = -1
        self._pending = False
        self._start = np.zeros(3)
        self._n = 0
        self._n_table = 0
        self._ready = False

    # ---------------------------------------------------------------- set-up
    def _extend_tables(self, n_points: int) -> None:
        inner = self.dmp.dmp
        f, tau = inner.formulation, inner.tau
        times = np.arange(n_points) * self.dt
        with np.errstate(over='ignore'):
            s = f.spec.phase(tau, times)
            v = f.spec.gating(tau, times)
        p = np.asarray(f.spec.goal_progress(inner.lds, tau, times))
        p = p[:, 0] if p.ndim == 2 else p
        force = (v[:, None] * inner.forcing.evaluate(s) if inner.forcing is not None
                 else np.zeros((n_points, 3)))
        self._force = force
        self._const_rows = list(np.tile(force, 5) * self._f_rows)
        share = np.zeros_like(p) if self._goal_is_state else 1.0 - p
        self._share_rows = list(share)
        self._phase, self._gating, self._progress = s, v, p
        self._n_table = n_points

    def reset(self, start, goal, angular_velocity=None) -> None:
        """
        Start a movement at orientation ``start`` (4,) towards ``goal`` (4,).

        Raises
        ------
        ValueError
            If a quaternion is not 4 finite numbers of non-zero norm, or the angular velocity
            (3,) rad/s is not finite.

        """
        q0 = check_quaternions('start orientation', start)
        g = _hemisphere(q0, check_quaternions('goal orientation', goal))
        omega = (np.zeros(3) if angular_velocity is None
                 else np.asarray(angular_velocity, dtype=float))
        if omega.shape != (3,) or not np.all(np.isfinite(omega)):
            raise ValueError(f'angular_velocity must be 3 finite numbers, got {omega.tolist()}')
        self._extend_tables(max(self._n_table, int(math.ceil(2.0 * self.dmp.tau / self.dt)) + 2))
        inner = self.dmp.dmp
        y0 = _log(_multiply(q0, _conjugate(g)))
        z = inner.tau * tangent_from_angular(y0, omega)
        ghat = y0 if self._goal_is_state else self._share_rows[0] * y0
        k, d = inner.lds.spring_constant, inner.lds.damping
        u = k * ghat + self._force[0]
        x = self._buffers[0]
        x[:] = np.concatenate([y0, z, u, ghat, (u - k * y0 - d * z) / inner.tau ** 2])
        self._cur, self._n = 0, 0
        self._start[:] = y0
        self._ref[:] = g
        self._goal[:] = g
        for stage in self._stages:
            stage[:] = g
        self._filter_steps = -1
        self._pending = False
        self._write_quaternion()
        self._ready = True

    def set_goal(self, goal) -> None:
        """
        Move the goal orientation (4,); it takes effect in the next step (filtered, if on).

        Raises
        ------
        ValueError
            If ``goal`` is not 4 finite numbers of non-zero norm; the movement goes on towards
            the previous goal.

        """
        g = _hemisphere(self._ref, check_quaternions('goal orientation', goal))
        self._goal[:] = g
        if self._alpha < 1.0:
            self._filter_steps = 0
        else:
            for stage in self._stages:
                stage[:] = g
            self._pending = True

    # ---------------------------------------------------------------- the step
    def step(self) -> None:
        """Advance by one ``dt``, in place."""
        if not self._ready:
            raise ValueError('reset() must be called before step()')
        n1 = self._n + 1
        if n1 >= self._n_table:
            self._extend_tables(2 * self._n_table)
        if self._filter_steps >= 0:
            self._filter_step()
        if self._pending:
            self._reexpress(self._stages[1])
        x = self._buffers[self._cur]
        np.multiply(self._share_rows[n1], self._start, out=x[12:])
        self._cur = 1 - self._cur
        out = self._buffers[self._cur]
        np.dot(self._matrix, x, out=out)
        np.add(out, self._const_rows[n1], out=out)
        self._n = n1
        self._write_quaternion()

    def _filter_step(self) -> None:
        a = self._alpha
        first, second = self._stages
        first[:] = _slerp(first, self._goal, a)
        second[:] = _slerp(second, first, a)
        m = self._filter_steps + 1
        self._filter_steps = m
        if (1.0 - a) ** m * (1.0 + m * a / (1.0 - a)) < _FILTER_SNAP:
            if float(np.max(np.abs(self._goal - second))) < 1e-12:
                first[:] = self._goal
                second[:] = self._goal
                self._filter_steps = -1
        self._pending = True

    def _reexpress(self, goal: np.ndarray) -> None:
        """Express y, yd, the delayed goal and SCT's start at ``goal`` (q, omega unchanged)."""
        self._pending = False
        if np.array_equal(goal, self._ref):
            return
        inner = self.dmp.dmp
        tau = inner.tau
        delta = _multiply(self._ref, _conjugate(goal))
        x = self._buffers[self._cur]
        y_old = x[0:3].copy()
        omega, _ = angular_from_tangent(y_old, x[3:6] / tau)
        y = _log(_multiply(_exp(y_old), delta))
        x[0:3] = y
        x[3:6] = tau * tangent_from_angular(y, omega)
        x[9:12] = _log(_multiply(_exp(x[9:12]), delta))
        x[6:9] = inner.lds.spring_constant * x[9:12] + self._force[self._n]
        self._start[:] = _log(_multiply(_exp(self._start), delta))
        self._ref[:] = goal

    def _write_quaternion(self) -> None:
        """Q = exp(y) g in scalar math (no allocation)."""
        y = self._buffers[self._cur]
        y0, y1, y2 = float(y[0]), float(y[1]), float(y[2])
        half = 0.5 * math.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
        s = 0.5 * (math.sin(half) / half if half > 1e-8 else 1.0 - half * half / 6.0)
        ax, ay, az, aw = s * y0, s * y1, s * y2, math.cos(half)
        g = self._ref
        bx, by, bz, bw = float(g[0]), float(g[1]), float(g[2]), float(g[3])
        q = self._q
        q[0] = aw * bx + ax * bw + ay * bz - az * by
        q[1] = aw * by - ax * bz + ay * bw + az * bx
        q[2] = aw * bz + ax * by - ay * bx + az * bw
        q[3] = aw * bw - ax * bx - ay * by - az * bz

    # ---------------------------------------------------------------- state
    @property
    def time(self) -> float:
        """Return s since the start of the movement (an exact multiple of ``dt``)."""
        return self._n * self.dt

    @property
    def quaternion(self) -> np.ndarray:
        """Return the orientation (4,) x y z w (a view, sign-continuous over the movement)."""
        return self._q

    @property
    def tangent_position(self) -> np.ndarray:
        """Return y = log(q g^-1) (3,) at the goal the filter has reached (a view)."""
        return self._buffers[self._cur][0:3]

    @property
    def angular_velocity(self) -> np.ndarray:
        """Return omega (3,) rad/s, world frame (a new array)."""
        x = self._buffers[self._cur]
        return angular_from_tangent(x[0:3], x[3:6] / self.dmp.tau)[0]

    @property
    def angular_acceleration(self) -> np.ndarray:
        """Return domega/dt (3,) rad/s^2, world frame (a new array)."""
        x = self._buffers[self._cur]
        return angular_from_tangent(x[0:3], x[3:6] / self.dmp.tau, x[12:15])[1]

    @property
    def goal(self) -> np.ndarray:
        """Return the goal last set (4,), unfiltered."""
        return self._goal

    @property
    def filtered_goal(self) -> np.ndarray:
        """Return the goal the tangent coordinates refer to (4,), after the filter."""
        return self._ref

    @property
    def filter_active(self) -> bool:
        """Return True while the goal filter has not reached the goal."""
        return self._filter_steps >= 0


class PoseStepper:
    """
    A 7-D pose movement: an `OnlineStepper` on the position and an `OrientationStepper`.

    ``pose`` is (7,) x y z qx qy qz qw, a buffer the next step overwrites.
    """

    def __init__(self, position: OnlineStepper, orientation: OrientationStepper) -> None:
        if position.n_dims != 3:
            raise ValueError(f'a pose needs a 3-D position DMP, got {position.n_dims} dims')
        if position.dt != orientation.dt:
            raise ValueError(f'position and orientation steppers have different dt '
                             f'({position.dt} s, {orientation.dt} s)')
        self.position = position
        self.orientation = orientation
        self.pose = np.zeros(7)

    def reset(self, start_position, start_orientation, goal_position, goal_orientation
              ) -> None:
        """Start a movement from a pose to a pose (positions (3,), quaternions (4,))."""
        self.orientation.reset(start_orientation, goal_orientation)
        self.position.reset(start_position, goal_position)
        self._write()

    def set_goal(self, position, orientation) -> None:
        """
        Move both goals; the orientation goal is checked first, so a bad pose changes nothing.

        Raises
        ------
        ValueError
            If the position or the quaternion is not finite, or the quaternion is zero.

        """
        check_quaternions('goal orientation', orientation)
        self.position.set_goal(position)
        self.orientation.set_goal(orientation)

    def step(self) -> None:
        """Advance both by one ``dt``."""
        self.position.step()
        self.orientation.step()
        self._write()

    def _write(self) -> None:
        self.pose[:3] = self.position.position
        self.pose[3:] = self.orientation.quaternion


class LearnedOrientation:
    """
    The executor's orientation for a model with a learned orientation (model version 2).

    It answers the calls of ``rotations.OrientationFollower`` (the version-1 slerp), so the
    executor plays both alike: ``set_goal``, ``step`` once per tick, ``at`` for the
    setpoint and ``plan`` for the preview. The learned orientation has its own phase, which
    advances with the ticks, so the position's progress given to ``at`` and ``plan`` only
    says how many ticks ahead to look.

    Parameters
    ----------
    dmp
        the orientation DMP (already at the executed tau)
    dt
        control period, s
    goal_filter_time_constant
        of each of the two slerp goal-filter stages, s (0: off)
    start, goal
        (4,) quaternions x y z w
    angular_velocity
        (3,) rad/s at the start (a restart keeps the current one); None: at rest

    Raises
    ------
    ValueError
        If a quaternion is not 4 finite numbers of non-zero norm, or as `OrientationStepper`.

    """

    def __init__(self, dmp: OrientationDmp, dt: float, goal_filter_time_constant: float,
                 start, goal, angular_velocity=None) -> None:
        self.stepper = OrientationStepper(dmp, dt, goal_filter_time_constant)
        self.stepper.reset(start, goal, angular_velocity)

    @property
    def goal(self) -> np.ndarray:
        """Return the goal orientation last set (4,), unfiltered."""
        return self.stepper.goal

    @property
    def angular_velocity(self) -> np.ndarray:
        """Return the current angular velocity (3,), rad/s, world frame."""
        return self.stepper.angular_velocity

    def set_goal(self, goal) -> None:
        """Move the goal orientation (4,); ValueError (nothing changed) if it is not one."""
        self.stepper.set_goal(goal)

    def remaining(self) -> float:
        """Return the larger of the angle to the goal (rad) and the angular speed (rad/s)."""
        s = self.stepper
        angle = float(_angle_between(s.quaternion, s.goal))
        return max(angle, float(np.linalg.norm(s.angular_velocity)))

    def step(self) -> None:
        """Advance by one period."""
        self.stepper.step()

    def at(self, progress: float = 0.0) -> Tuple[float, float, float, float]:
        """Return the current orientation as four floats (``progress`` is not needed)."""
        q = self.stepper.quaternion
        return float(q[0]), float(q[1]), float(q[2]), float(q[3])

    def plan(self, progress, times) -> np.ndarray:
        """
        Return the orientations (N, 4) at a preview's ``times`` (N,), s since the start.

        ``times`` are the position plan's (whole periods ahead of the current tick, possibly
        decimated); ``progress`` is not needed. The stepper itself does not move.
        """
        ahead = copy.deepcopy(self.stepper)
        out = np.empty((len(times), 4))
        for row, t in zip(out, times):
            while ahead.time < t - 0.5 * ahead.dt:
                ahead.step()
            row[:] = ahead.quaternion
        return out


def executed_orientation(learned: Optional[OrientationDmp], tau: float, dt: float,
                         goal_filter_time_constant: float, filter_gain: float, start, goal,
                         previous=None):
    """
    Return what the executor plays as orientation: the learned one, or the version-1 slerp.

    Parameters
    ----------
    learned
        the model's orientation DMP, or None (a version-1 model: ``OrientationFollower``)
    tau
        the executed duration (time scale applied), s
    dt
        control period, s
    goal_filter_time_constant, filter_gain
        the goal filter: time constant per stage (learned) and per-step gain (slerp), as the
        position's
    start, goal
        (4,) quaternions; None: the learned orientation's own (version 1: identity)
    previous
        the orientation played so far (a restart keeps its angular velocity), or None

    Returns
    -------
    LearnedOrientation or OrientationFollower
        Both answer ``set_goal``, ``step``, ``at``, ``plan`` and ``remaining``.

    Raises
    ------
    ValueError
        If a quaternion is not 4 finite numbers of non-zero norm.

    """
    if learned is None:
        q0 = IDENTITY if start is None else start
        return OrientationFollower(q0, q0 if goal is None else goal, filter_gain)
    omega = getattr(previous, 'angular_velocity', None)
    return LearnedOrientation(learned.with_tau(tau), dt, goal_filter_time_constant,
                              learned.start if start is None else start,
                              learned.goal if goal is None else goal, omega)
