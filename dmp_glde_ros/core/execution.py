"""Fixed-rate execution helpers without ROS: setpoint limits and the tick schedule.

`TickSchedule` turns wall-clock tick times into a whole number of DMP steps: a tick that
arrives late integrates the time that actually elapsed, in steps of exactly one period, so
the executed sequence stays on the grid of the offline rollout. It also keeps the timing
statistics the executor reports (achieved rate, tick timing error percentiles, late ticks).

`SetpointLimits` clamps setpoints to position and velocity limits, or reports the violation
so the caller can stop; either way it never passes a violating setpoint silently.
"""
from __future__ import annotations

from dataclasses import dataclass
import enum
from typing import Dict, Optional, Sequence, Tuple

import numpy as np


class LimitAction(enum.Enum):
    """What to do with a setpoint outside the limits."""

    CLAMP = 'clamp'
    STOP = 'stop'


def _per_dim(values: Sequence[float], n_dims: int, name: str) -> Optional[np.ndarray]:
    values = [float(v) for v in values]
    if not values:
        return None
    if len(values) == 1:
        values = values * n_dims
    if len(values) != n_dims:
        raise ValueError(f'{name} has {len(values)} values for a model with {n_dims} '
                         'dimensions (give one value, one per dimension, or none)')
    arr = np.array(values)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f'{name} must be finite, got {values}')
    return arr


@dataclass(frozen=True)
class Limits:
    """Position bounds and speed limits per dimension (None: unlimited).

    Attributes
    ----------
    position_min, position_max : (D,) rad or m
    velocity_max : (D,) rad/s or m/s, > 0
    action : LimitAction
    """

    position_min: Optional[np.ndarray]
    position_max: Optional[np.ndarray]
    velocity_max: Optional[np.ndarray]
    action: LimitAction = LimitAction.CLAMP

    @classmethod
    def from_lists(cls, position_min: Sequence[float], position_max: Sequence[float],
                   velocity_max: Sequence[float], n_dims: int, action: str) -> 'Limits':
        """Limits from parameter lists (empty: none; one value: every dimension).

        Raises
        ------
        ValueError
            If a list has the wrong length, min > max, or a speed limit is not positive.
        """
        lo = _per_dim(position_min, n_dims, 'position_min')
        hi = _per_dim(position_max, n_dims, 'position_max')
        vmax = _per_dim(velocity_max, n_dims, 'velocity_max')
        if lo is not None and hi is not None and np.any(lo > hi):
            raise ValueError(f'position_min {lo.tolist()} exceeds position_max {hi.tolist()}')
        if vmax is not None and np.any(vmax <= 0.0):
            raise ValueError(f'velocity_max must be > 0, got {vmax.tolist()}')
        try:
            act = LimitAction(action)
        except ValueError:
            raise ValueError(f'limit_action must be clamp or stop, got {action!r}') from None
        return cls(lo, hi, vmax, act)

    @property
    def active(self) -> bool:
        return not (self.position_min is None and self.position_max is None
                    and self.velocity_max is None)


class SetpointLimits:
    """Apply `Limits` to (D,) setpoints with preallocated buffers."""

    def __init__(self, limits: Limits, n_dims: int, names: Sequence[str] = ()) -> None:
        self.limits = limits
        self.names = tuple(names) or tuple(f'dim{i}' for i in range(n_dims))
        inf = np.full(n_dims, np.inf)
        self._lo = inf * -1.0 if limits.position_min is None else limits.position_min
        self._hi = inf if limits.position_max is None else limits.position_max
        self._vmax = inf if limits.velocity_max is None else limits.velocity_max
        self._neg_vmax = -self._vmax
        self._position = np.zeros(n_dims)
        self._velocity = np.zeros(n_dims)
        self._bad = np.zeros(n_dims, dtype=bool)
        self._bad2 = np.zeros(n_dims, dtype=bool)

    def check(self, position: np.ndarray, velocity: np.ndarray
              ) -> Tuple[np.ndarray, np.ndarray, Optional[str]]:
        """Setpoint inside the limits and a description of any violation (None if none).

        With CLAMP the returned arrays are the clamped setpoint; with STOP they are the input
        unchanged and the caller must not send it when a violation is reported. The returned
        arrays are internal buffers, valid until the next call.
        """
        if not self.limits.active:
            return position, velocity, None
        np.less(position, self._lo, out=self._bad)
        np.greater(position, self._hi, out=self._bad2)
        self._bad |= self._bad2
        np.greater(np.abs(velocity, out=self._velocity), self._vmax, out=self._bad2)
        if not (self._bad.any() or self._bad2.any()):
            return position, velocity, None
        problem = self.describe(position, velocity)
        if self.limits.action is LimitAction.STOP:
            return position, velocity, problem
        np.clip(position, self._lo, self._hi, out=self._position)
        np.clip(velocity, self._neg_vmax, self._vmax, out=self._velocity)
        return self._position, self._velocity, problem

    def describe(self, position: np.ndarray, velocity: np.ndarray) -> str:
        parts = []
        for i, name in enumerate(self.names):
            if position[i] < self._lo[i] or position[i] > self._hi[i]:
                parts.append(f'{name} position {position[i]:.4g} outside '
                             f'[{self._lo[i]:.4g}, {self._hi[i]:.4g}]')
            if abs(velocity[i]) > self._vmax[i]:
                parts.append(f'{name} velocity {velocity[i]:.4g} beyond +-{self._vmax[i]:.4g}')
        return '; '.join(parts)

    def check_plan(self, positions: np.ndarray, velocities: np.ndarray
                   ) -> Tuple[np.ndarray, np.ndarray, Optional[str]]:
        """`check` for a planned (N, D) trajectory: (clamped or unchanged) arrays and the
        first violation, or None."""
        bad = ((positions < self._lo) | (positions > self._hi)
               | (np.abs(velocities) > self._vmax)).any(axis=1)
        if not bad.any():
            return positions, velocities, None
        i = int(np.argmax(bad))
        problem = f'planned point {i}: {self.describe(positions[i], velocities[i])}'
        if self.limits.action is LimitAction.STOP:
            return positions, velocities, problem
        return (np.clip(positions, self._lo, self._hi),
                np.clip(velocities, self._neg_vmax, self._vmax), problem)


class TickSchedule:
    """Map tick times to whole DMP steps and collect timing statistics.

    Parameters
    ----------
    period_ns : nominal control period, ns
    capacity : ticks whose timing error is kept for the percentiles (older ones are dropped)
    """

    def __init__(self, period_ns: int, capacity: int = 200_000) -> None:
        if period_ns <= 0:
            raise ValueError(f'period must be positive, got {period_ns} ns')
        self.period_ns = int(period_ns)
        self._errors = np.zeros(int(capacity), dtype=np.int64)
        self.start(0)

    def start(self, t0_ns: int) -> None:
        """Begin a movement at monotonic time ``t0_ns`` (step 0)."""
        self.t0_ns = int(t0_ns)
        self.steps_done = 0
        self.ticks = 0
        self.late_ticks = 0
        self.early_ticks = 0
        self.last_tick_ns = int(t0_ns)

    def due(self, now_ns: int) -> int:
        """Steps to take at a tick at ``now_ns`` (0 for an early tick, > 1 for a late one)."""
        elapsed = now_ns - self.t0_ns
        target = (elapsed + self.period_ns // 2) // self.period_ns
        steps = target - self.steps_done
        if self.ticks < self._errors.size:
            self._errors[self.ticks] = elapsed - target * self.period_ns
        self.ticks += 1
        self.last_tick_ns = now_ns
        if steps <= 0:
            self.early_ticks += 1
            return 0
        if steps > 1:
            self.late_ticks += 1
        self.steps_done = target
        return int(steps)

    def stats(self) -> Dict[str, float]:
        """Ticks, late ticks, achieved rate (Hz), delivered share, timing error p50/p99 (us)."""
        elapsed = (self.last_tick_ns - self.t0_ns) * 1e-9
        n = min(self.ticks, self._errors.size)
        errors = np.abs(self._errors[:n]) * 1e-3
        expected = self.steps_done
        return {
            'ticks': self.ticks, 'steps': self.steps_done, 'late_ticks': self.late_ticks,
            'early_ticks': self.early_ticks,
            'achieved_rate_hz': self.ticks / elapsed if elapsed > 0 else 0.0,
            # Share of due steps that got a tick of their own (a late tick serves several).
            'delivered': (self.ticks - self.early_ticks) / expected if expected else 1.0,
            'tick_error_p50_us': float(np.percentile(errors, 50)) if n else 0.0,
            'tick_error_p99_us': float(np.percentile(errors, 99)) if n else 0.0,
        }
