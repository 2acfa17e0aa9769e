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
A simulated robot that follows setpoints: a trajectory controller in front of a lagging drive.

What `mock_robot` computes, free of ROS. Three stages per tick, each a model of one part of a
real arm:

1. **Reference** (`WaypointTrajectory`): what joint_trajectory_controller would command. A new
   command replaces the old one; it starts from the reference's state at the time it arrives
   and reaches each point at its (absolute) due time: cubic Hermite between points that carry
   velocities, linear between points that do not; after the last point the reference holds it.
2. **Lag**: a first-order lag of time constant T on the reference,
   ``T dx/dt = r - x``, discretized exactly (``x += (1 - exp(-dt/T)) (r - x)``); T = 0: none.
3. **Limits**: the measured state follows the lagged reference with bounded velocity and
   acceleration (each joint on its own, or on the Euclidean norm for a Cartesian position),
   braking in time to stop at a resting target, and stops at position limits. Held dimensions
   (a simulated contact) keep their position at zero velocity; the reference and the lag run
   on, so a released joint catches up within its limits.

Orientations follow the same pattern (`OrientationTracker`): the reference slerps from its
state at arrival to the target, the lag slerps by the lag's gain, and the measured
orientation turns at most at the angular speed limit. Quaternions are (x, y, z, w).
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Optional, Sequence, Tuple

from dmp_glde_ros.core.rotations import slerp
import numpy as np

__all__ = ['FollowerLimits', 'WaypointTrajectory', 'Follower', 'OrientationTracker',
           'braking_speed', 'lag_gain', 'quaternion_angle']

#: A tick longer than this (a stalled process) is simulated as this long.
MAX_STEP_S = 0.1


def _per_dimension(values: Sequence[float], n_dims: int, name: str, empty: float,
                   positive: bool) -> np.ndarray:
    """
    ``values`` as (n_dims,): empty -> ``empty``, one value -> repeated, else n_dims values.

    Raises
    ------
    ValueError
        Naming ``name`` for a wrong count, NaN, or a value that is not positive.

    """
    arr = np.asarray(values, dtype=float).ravel()
    if arr.size == 0:
        return np.full(n_dims, empty)
    if arr.size == 1:
        arr = np.full(n_dims, arr[0])
    if arr.size != n_dims:
        raise ValueError(f'{name} must have 0, 1 or {n_dims} values, got {arr.size}')
    if np.any(np.isnan(arr)):
        raise ValueError(f'{name} contains NaN: {arr.tolist()}')
    if positive and np.any(arr <= 0.0):
        raise ValueError(f'{name} must be positive, got {arr.tolist()}')
    return arr


@dataclass(frozen=True)
class FollowerLimits:
    """
    Limits and lag of a `Follower`; build with `FollowerLimits.create`.

    Attributes
    ----------
    velocity_max, acceleration_max : (D,) per s and per s^2; inf: none
    position_min, position_max : (D,) rad or m; -inf / inf: none
    time_constant : first-order lag, s; 0: none
    norm : velocity and acceleration limits bound the Euclidean norm of the (D,) vector
        (a Cartesian position) instead of each element (joints)

    """

    velocity_max: np.ndarray
    acceleration_max: np.ndarray
    position_min: np.ndarray
    position_max: np.ndarray
    time_constant: float = 0.0
    norm: bool = False

    @classmethod
    def create(cls, n_dims: int, velocity_max: Sequence[float] = (),
               acceleration_max: Sequence[float] = (), position_min: Sequence[float] = (),
               position_max: Sequence[float] = (), time_constant: float = 0.0,
               norm: bool = False) -> 'FollowerLimits':
        """
        Limits for ``n_dims`` dimensions: each sequence empty (none), one value or D values.

        With ``norm``, the velocity and acceleration limits must be single values.

        Raises
        ------
        ValueError
            Naming the field: wrong count, a limit that is not positive, min above max, a
            negative or non-finite time constant.

        """
        if n_dims < 1:
            raise ValueError(f'n_dims must be at least 1, got {n_dims}')
        if norm:
            for name, values in (('velocity_max', velocity_max),
                                 ('acceleration_max', acceleration_max)):
                if np.asarray(values, dtype=float).size > 1:
                    raise ValueError(f'{name} bounds a vector norm here: give one value, got '
                                     f'{list(values)}')
        v = _per_dimension(velocity_max, n_dims, 'velocity_max', math.inf, True)
        a = _per_dimension(acceleration_max, n_dims, 'acceleration_max', math.inf, True)
        lo = _per_dimension(position_min, n_dims, 'position_min', -math.inf, False)
        hi = _per_dimension(position_max, n_dims, 'position_max', math.inf, False)
        if np.any(lo > hi):
            raise ValueError(f'position_min {lo.tolist()} is above position_max {hi.tolist()}')
        time_constant = float(time_constant)
        if not (math.isfinite(time_constant) and time_constant >= 0.0):
            raise ValueError(f'time_constant must be finite and >= 0, got {time_constant!r}')
        return cls(v, a, lo, hi, time_constant, bool(norm))

    @property
    def n_dims(self) -> int:
        return int(self.velocity_max.size)


def lag_gain(dt: float, time_constant: float) -> float:
    """Exact per-step gain of a first-order lag: ``1 - exp(-dt / T)`` (1 when T = 0)."""
    return 1.0 if time_constant <= 0.0 else -math.expm1(-dt / time_constant)


def braking_speed(error, acceleration, dt):
    """
    Return the fastest speed from which a robot still stops within ``error``.

    It brakes by ``acceleration * dt`` per step of ``dt``, this step's motion included. With m
    further steps after this one, speeds v, v - a dt, ..., v - m a dt cover
    dt ((m + 1) v - a dt m (m + 1) / 2); the largest v that covers at most ``error`` has
    m = floor(-1/2 + sqrt(1/4 + 2 error / (a dt^2))), so v = error / ((m + 1) dt) + a dt m / 2.
    It stops exactly on the target (m = 0: v = error / dt), where the continuous
    sqrt(2 a error) overshoots. Works on floats and arrays (error >= 0, acceleration > 0).
    """
    steps = np.floor(np.sqrt(0.25 + 2.0 * error / (acceleration * dt * dt)) - 0.5)
    return error / ((steps + 1.0) * dt) + 0.5 * acceleration * dt * steps


def _check_points(times: np.ndarray, positions: np.ndarray, velocities: Optional[np.ndarray],
                  n_dims: int) -> None:
    if times.ndim != 1 or times.size == 0:
        raise ValueError(f'times must be a non-empty 1-D array, got shape {times.shape}')
    if positions.shape != (times.size, n_dims):
        raise ValueError(f'positions must have shape ({times.size}, {n_dims}), '
                         f'got {positions.shape}')
    if velocities is not None and velocities.shape != positions.shape:
        raise ValueError(f'velocities must have shape {positions.shape}, '
                         f'got {velocities.shape}')
    if not np.all(np.isfinite(times)) or np.any(np.diff(times) <= 0.0):
        raise ValueError('times must be finite and strictly increasing')
    if not np.all(np.isfinite(positions)) or (velocities is not None
                                              and not np.all(np.isfinite(velocities))):
        raise ValueError('positions and velocities must be finite')


class WaypointTrajectory:
    """
    Positions (and velocities) through timed knots, as a trajectory controller samples them.

    Between two knots that both carry velocities: cubic Hermite; otherwise linear. Before the
    first knot: its position at rest; after the last: its position at rest.

    Parameters
    ----------
    initial_position : (D,) the single knot the trajectory starts with (hold there).

    """

    def __init__(self, initial_position: np.ndarray) -> None:
        p = np.array(initial_position, dtype=float).ravel()
        self.n_dims = p.size
        self.times = np.zeros(1)
        self.positions = p[None, :].copy()
        self.velocities: Optional[np.ndarray] = None
        self._segment = 0

    def replace(self, times: np.ndarray, positions: np.ndarray,
                velocities: Optional[np.ndarray] = None) -> None:
        """
        Replace the knots: ``times`` (N,) s, increasing; (N, D) positions, velocities.

        Raises
        ------
        ValueError
            For wrong shapes, non-finite values or times that do not increase.

        """
        times = np.array(times, dtype=float).ravel()
        positions = np.array(positions, dtype=float).reshape(times.size, -1)
        velocities = None if velocities is None else \
            np.array(velocities, dtype=float).reshape(positions.shape)
        _check_points(times, positions, velocities, self.n_dims)
        self.times, self.positions, self.velocities = times, positions, velocities
        self._segment = 0

    @property
    def end_time(self) -> float:
        return float(self.times[-1])

    def sample(self, t: float, position_out: np.ndarray, velocity_out: np.ndarray) -> None:
        """Write the position and velocity at time ``t`` (s) into the (D,) outputs."""
        times = self.times
        last = times.size - 1
        if t <= times[0] or last == 0:
            k = 0 if t <= times[0] else last
            np.copyto(position_out, self.positions[k])
            velocity_out.fill(0.0)
            return
        if t >= times[last]:
            np.copyto(position_out, self.positions[last])
            velocity_out.fill(0.0)
            return
        k = self._segment
        if not times[k] <= t:
            k = 0
        # Ticks advance monotonically: walk forward from the cached segment.
        while times[k + 1] <= t:
            k += 1
        self._segment = k
        t0, t1 = times[k], times[k + 1]
        h = t1 - t0
        s = (t - t0) / h
        y0, y1 = self.positions[k], self.positions[k + 1]
        if self.velocities is None:
            np.subtract(y1, y0, out=velocity_out)
            np.multiply(velocity_out, s, out=position_out)
            position_out += y0
            velocity_out /= h
            return
        v0, v1 = self.velocities[k], self.velocities[k + 1]
        s2, s3 = s * s, s * s * s
        h00, h10, h01, h11 = 2 * s3 - 3 * s2 + 1, s3 - 2 * s2 + s, -2 * s3 + 3 * s2, s3 - s2
        d00, d10, d01, d11 = 6 * s2 - 6 * s, 3 * s2 - 4 * s + 1, -6 * s2 + 6 * s, 3 * s2 - 2 * s
        np.multiply(y0, h00, out=position_out)
        position_out += h01 * y1
        position_out += (h10 * h) * v0
        position_out += (h11 * h) * v1
        np.multiply(y0, d00 / h, out=velocity_out)
        velocity_out += (d01 / h) * y1
        velocity_out += d10 * v0
        velocity_out += d11 * v1


class Follower:
    """
    The simulated joints (or Cartesian position): reference, lag, limits, held dimensions.

    Parameters
    ----------
    initial_position : (D,) rad or m, where the robot stands (at rest) at time ``start_time``.
    limits : `FollowerLimits` for D dimensions.
    start_time : s, the time of the initial state (any origin, used consistently).

    Attributes
    ----------
    position, velocity : (D,) the measured state after the last `step` (read, do not write).
    held : (D,) bool, dimensions that stay where they are (set with `set_held`).

    """

    def __init__(self, initial_position: Sequence[float], limits: FollowerLimits,
                 start_time: float = 0.0) -> None:
        p = np.array(initial_position, dtype=float).ravel()
        if p.size != limits.n_dims or not np.all(np.isfinite(p)):
            raise ValueError(f'initial_position must be {limits.n_dims} finite values, '
                             f'got {p.tolist()}')
        self.limits = limits
        self.position = np.clip(p, limits.position_min, limits.position_max)
        self.velocity = np.zeros_like(p)
        self.held = np.zeros(p.size, dtype=bool)
        self.reference = WaypointTrajectory(self.position)
        self.time = float(start_time)
        self._lagged = self.position.copy()
        self._ref_pos = self.position.copy()
        self._ref_vel = np.zeros_like(p)
        self._next_lagged = np.zeros_like(p)
        self._want = np.zeros_like(p)
        self._catch = np.zeros_like(p)
        self._scratch = np.zeros_like(p)
        # Where acceleration is limited, and a finite stand-in elsewhere (inf * 0 is NaN).
        self._braking = np.isfinite(limits.acceleration_max)
        self._accel = np.where(self._braking, limits.acceleration_max, 1.0)

    @property
    def n_dims(self) -> int:
        return self.position.size

    @property
    def lagged_reference(self) -> np.ndarray:
        """(D,) the reference after the lag: where the limits let the robot go (read only)."""
        return self._lagged

    def set_held(self, mask: Sequence[bool]) -> None:
        """Hold the dimensions where ``mask`` is true (a contact); false releases them."""
        mask = np.asarray(mask, dtype=bool).ravel()
        if mask.size != self.n_dims:
            raise ValueError(f'held mask must have {self.n_dims} values, got {mask.size}')
        self.held = mask.copy()

    def command(self, now: float, times: np.ndarray, positions: np.ndarray,
                velocities: Optional[np.ndarray] = None) -> None:
        """
        Replace the reference by points due at absolute ``times`` (s), as a controller does.

        The new reference starts from the current reference's state at ``now`` and reaches
        each point at its time. Points already due are skipped: the reference joins the
        segment in progress (at the last point if all are due, which then holds).

        Parameters
        ----------
        now : float
            When the command arrives, s.
        times : (N,) array
            When each point is due, s, strictly increasing.
        positions : (N, D) array
            rad or m.
        velocities : (N, D) array or None
            Per s; None: linear interpolation.

        Raises
        ------
        ValueError
            For wrong shapes, non-finite values or times that do not increase (the current
            reference is then kept).

        """
        times = np.array(times, dtype=float).ravel()
        positions = np.array(positions, dtype=float).reshape(times.size, -1) \
            if times.size else np.empty((0, self.n_dims))
        if velocities is not None:
            velocities = np.array(velocities, dtype=float).reshape(positions.shape)
        _check_points(times, positions, velocities, self.n_dims)
        ref = self.reference
        start_p, start_v = np.empty(self.n_dims), np.empty(self.n_dims)
        ref.sample(now, start_p, start_v)
        future = int(np.searchsorted(times, now, side='right'))
        if future == 0:
            knots_t = np.concatenate(([now], times))
            knots_p = np.vstack((start_p, positions))
            knots_v = None if velocities is None else np.vstack((start_v, velocities))
        elif future == times.size:
            knots_t, knots_p, knots_v = times[-1:], positions[-1:], None
        else:
            knots_t, knots_p = times[future - 1:], positions[future - 1:]
            knots_v = None if velocities is None else velocities[future - 1:]
        ref.replace(knots_t, knots_p, knots_v)

    def _bound(self, values: np.ndarray, limit: np.ndarray) -> None:
        """Clip ``values`` in place to ``limit`` per element, or scale its norm (norm mode)."""
        if self.limits.norm:
            bound = float(limit[0])
            size = float(np.linalg.norm(values))
            if size > bound:
                values *= bound / size
        else:
            np.clip(values, -limit, limit, out=values)

    def step(self, now: float) -> Tuple[np.ndarray, np.ndarray]:
        """
        Advance the robot to time ``now`` (s); return (position, velocity), each (D,).

        The step is ``now`` minus the previous step's time, at most `MAX_STEP_S`; a step of
        zero or less changes nothing. The returned arrays are the follower's own
        (`position`, `velocity`): copy them to keep them.
        """
        dt = now - self.time
        if not dt > 0.0:
            return self.position, self.velocity
        self.time = now
        dt = min(dt, MAX_STEP_S)
        lim = self.limits
        self.reference.sample(now, self._ref_pos, self._ref_vel)
        lagged, nxt, want, catch, tmp = (self._lagged, self._next_lagged, self._want,
                                         self._catch, self._scratch)
        # Lag: exact first-order response to the reference held over the step.
        np.subtract(self._ref_pos, lagged, out=nxt)
        nxt *= lag_gain(dt, lim.time_constant)
        nxt += lagged
        # Feed-forward: the lagged reference's velocity over this step.
        np.subtract(nxt, lagged, out=want)
        want /= dt
        # Catch-up on the error left after the previous step, no faster than a stop at the
        # acceleration limit allows.
        np.subtract(lagged, self.position, out=catch)
        if lim.norm:
            error = float(np.linalg.norm(catch))
            if error > 0.0:
                a = float(lim.acceleration_max[0])
                speed = braking_speed(error, a, dt) if math.isfinite(a) else error / dt
                catch *= speed / error
        else:
            np.abs(catch, out=tmp)
            if self._braking.any():
                np.copyto(tmp, braking_speed(tmp, self._accel, dt), where=self._braking)
                np.divide(tmp, dt, out=tmp, where=~self._braking)
            else:
                tmp /= dt
            np.copysign(tmp, catch, out=catch)
        want += catch
        # Acceleration, then velocity limits.
        want -= self.velocity
        np.multiply(lim.acceleration_max, dt, out=tmp)
        self._bound(want, tmp)
        want += self.velocity
        self._bound(want, lim.velocity_max)
        # Integrate, stop at the position limits, hold what is held. Where the step lands
        # within rounding of the lagged reference, take it exactly: a robot at rest then
        # reports the commanded position itself.
        np.multiply(want, dt, out=tmp)
        tmp += self.position
        np.copyto(tmp, nxt, where=np.abs(tmp - nxt) <= 1e-12 * (1.0 + np.abs(nxt)))
        np.clip(tmp, lim.position_min, lim.position_max, out=tmp)
        held = self.held
        if held.any():
            tmp[held] = self.position[held]
        np.subtract(tmp, self.position, out=self.velocity)
        self.velocity /= dt
        np.copyto(self.position, tmp)
        np.copyto(lagged, nxt)
        return self.position, self.velocity


def quaternion_angle(q0: Sequence[float], q1: Sequence[float]) -> float:
    """Rotation angle (rad, in [0, pi]) between unit quaternions (x, y, z, w)."""
    dot = abs(sum(float(a) * float(b) for a, b in zip(q0, q1)))
    return 2.0 * math.acos(min(dot, 1.0))


def _unit_quaternion(q: Sequence[float], name: str) -> Tuple[float, float, float, float]:
    values = [float(c) for c in q]
    if len(values) != 4 or not all(math.isfinite(c) for c in values):
        raise ValueError(f'{name} must be 4 finite numbers (x, y, z, w), got {values}')
    norm = math.sqrt(sum(c * c for c in values))
    if norm < 1e-9:
        raise ValueError(f'{name} has zero norm')
    return tuple(c / norm for c in values)


class OrientationTracker:
    """
    An orientation following setpoints: slerp reference, lag, angular speed limit, hold.

    Parameters
    ----------
    initial : (4,) unit quaternion (x, y, z, w) at ``start_time``.
    time_constant : first-order lag, s (0: none).
    angular_velocity_max : rad/s (inf: none).
    start_time : s.

    """

    def __init__(self, initial: Sequence[float], time_constant: float = 0.0,
                 angular_velocity_max: float = math.inf, start_time: float = 0.0) -> None:
        q = _unit_quaternion(initial, 'initial orientation')
        if not (math.isfinite(time_constant) and time_constant >= 0.0):
            raise ValueError(f'time_constant must be finite and >= 0, got {time_constant!r}')
        if not angular_velocity_max > 0.0:
            raise ValueError(f'angular_velocity_max must be positive, got '
                             f'{angular_velocity_max!r}')
        self.time_constant = float(time_constant)
        self.angular_velocity_max = float(angular_velocity_max)
        self.orientation = q
        self.angular_speed = 0.0
        self.held = False
        self.time = float(start_time)
        self._lagged = q
        self._segment = (self.time, q, self.time, q)

    def reference_at(self, t: float) -> Tuple[float, float, float, float]:
        """Return the reference orientation at time ``t`` (s)."""
        t0, q0, t1, q1 = self._segment
        if t >= t1:
            return q1
        if t <= t0:
            return q0
        return slerp(q0, q1, (t - t0) / (t1 - t0))

    def command(self, now: float, due: float, target: Sequence[float]) -> None:
        """
        Turn the reference from its orientation at ``now`` to ``target`` by time ``due``.

        Raises
        ------
        ValueError
            If ``target`` is not 4 finite numbers of non-zero norm.

        """
        target = _unit_quaternion(target, 'target orientation')
        start = self.reference_at(now)
        self._segment = (float(now), start, max(float(due), float(now)), target)

    def step(self, now: float) -> Tuple[float, float, float, float]:
        """Advance to time ``now`` (s); return the measured orientation (x, y, z, w)."""
        dt = now - self.time
        if not dt > 0.0:
            return self.orientation
        self.time = now
        dt = min(dt, MAX_STEP_S)
        reference = self.reference_at(now)
        self._lagged = slerp(self._lagged, reference, lag_gain(dt, self.time_constant))
        if self.held:
            self.angular_speed = 0.0
            return self.orientation
        angle = quaternion_angle(self.orientation, self._lagged)
        turn = self.angular_velocity_max * dt
        previous = self.orientation
        if angle <= turn:
            self.orientation = self._lagged
        else:
            self.orientation = slerp(previous, self._lagged, turn / angle)
        self.angular_speed = quaternion_angle(previous, self.orientation) / dt
        return self.orientation
