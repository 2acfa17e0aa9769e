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
Is a model's movement plausible? Checked from the model itself, not only from its record.

A model file can come without its training record (written by hand, by an older version or
another tool) or with a record that lies. So `check_rollout` rolls the DMP out and checks,
per dimension, in this order (the first failure is the one sentence of the ValueError):

1. **finite**: the rollout has no NaN or infinity;
2. **the goal against the start**: neither the goal nor any point of the movement lies
   farther from the start than `MotionLimits.displacement`;
3. **absolute bounds**: the peak speed and acceleration (as played, after time scaling)
   stay within `MotionLimits.speed` and `MotionLimits.acceleration`; the defaults
   (`DEFAULT_LIMITS`, per joint and per Cartesian axis) are conservative and a caller
   raises them by passing its own `MotionLimits`;
4. **its own geometry**: the peak speed times tau, and the peak acceleration times tau^2,
   over the farthest the movement goes from its start, stay within `SELF_SPEED_MULTIPLE`
   and `SELF_ACCELERATION_MULTIPLE` (unitless and independent of tau: what a stiff spring or
   an oscillating forcing term gives away, with or without a record);
5. with the training record's `demonstration_peaks`: the rollout's peaks stay within
   `SPEED_MULTIPLE` and `ACCELERATION_MULTIPLE` of the demonstrated ones, and the record
   agrees with the rollout: its largest peak is at most `RECORD_AGREEMENT` times the
   rollout's (a record with faked peaks is refused, not believed).

The multiples come from the 972 models of ``python bench/bench_plausibility.py`` (IJS, KUL and
SCT on every dataset file and sample bag); docs/model_files.md, "The movement, judged from the
model itself", gives the measured ranges.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Dict, Mapping, Optional, Sequence

from dmp_glde_ros.core.model.dmp import Dmp
import numpy as np

__all__ = ['ACCELERATION_MULTIPLE', 'check_model', 'check_rollout', 'DEFAULT_LIMITS',
           'default_limits', 'demonstration_peaks', 'MotionLimits', 'NO_LIMITS',
           'PEAK_FLOOR_FRACTION', 'PEAKS_KEY', 'RECORD_AGREEMENT', 'ROLLOUT_EXTENSION',
           'ROLLOUT_SAMPLES', 'SELF_ACCELERATION_MULTIPLE', 'SELF_SPEED_MULTIPLE',
           'SPEED_MULTIPLE']

SPEED_MULTIPLE = 3.0
"""A rollout's peak speed may reach this multiple of the demonstration's, per dimension."""
ACCELERATION_MULTIPLE = 15.0
"""A rollout's peak acceleration may reach this multiple of the demonstration's."""
PEAK_FLOOR_FRACTION = 0.1
"""A dimension's demonstrated peak counts as at least this fraction of the largest one."""
RECORD_AGREEMENT = 100.0
"""The record's largest peak may be at most this multiple of the rollout's (else it lies)."""
SELF_SPEED_MULTIPLE = 20.0
"""Peak speed x tau / the farthest the movement goes from its start, at most (unitless)."""
SELF_ACCELERATION_MULTIPLE = 1000.0
"""Peak acceleration x tau^2 / the farthest the movement goes from its start, at most."""
ROLLOUT_SAMPLES = 2001
"""Samples of the check's rollout (fixed: the cost does not grow with tau)."""
ROLLOUT_EXTENSION = 1.5
"""The check's rollout covers [0, ROLLOUT_EXTENSION * tau]."""
PEAKS_KEY = 'demonstration_peaks'
"""Key of `demonstration_peaks`'s record in a model's training record."""


@dataclass(frozen=True)
class MotionLimits:
    """
    Absolute bounds on a movement, each a number for every dimension or one per dimension.

    Attributes
    ----------
    speed : peak |velocity|, rad/s or m/s
    acceleration : peak |acceleration|, rad/s^2 or m/s^2
    displacement : farthest the goal or any point of the movement may lie from the start,
        rad or m
    unit : 'rad', 'm' or 'units', for messages

    Raises
    ------
    ValueError
        If a bound is not positive (infinity is allowed: no bound).

    """

    speed: Any
    acceleration: Any
    displacement: Any
    unit: str = 'units'

    def __post_init__(self) -> None:
        for name in ('speed', 'acceleration', 'displacement'):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.ndim > 1 or value.size == 0 or not np.all(value > 0.0):
                raise ValueError(f'motion limit {name} must be a positive number or a list of '
                                 f'them, got {np.ravel(value).tolist()[:8]}')
            object.__setattr__(self, name, float(value) if value.ndim == 0
                               else tuple(value.tolist()))

    def per_dimension(self, name: str, n_dims: int) -> np.ndarray:
        """Return bound ``name`` as (n_dims,) floats."""
        value = np.asarray(getattr(self, name), dtype=float)
        if value.ndim and value.size != n_dims:
            raise ValueError(f'motion limit {name} has {value.size} values for a model of '
                             f'{n_dims} dimensions')
        return np.broadcast_to(value, (n_dims,))


# Conservative for the arms ROS drives (joint speeds of 1.5 - 3.1 rad/s and accelerations of
# 7.5 - 20 rad/s^2 on the Franka, UR and KUKA iiwa data sheets; 1 - 2 m/s for the tool):
# a movement beyond them is refused until the user raises them.
DEFAULT_LIMITS: Dict[str, MotionLimits] = {
    'joint': MotionLimits(speed=math.pi, acceleration=25.0, displacement=2.0 * math.pi,
                          unit='rad'),
    'cartesian': MotionLimits(speed=2.0, acceleration=25.0, displacement=2.0, unit='m'),
    # Unknown units: the larger of the two.
    'generic': MotionLimits(speed=math.pi, acceleration=25.0, displacement=2.0 * math.pi),
}
"""The absolute bounds `check_rollout` uses by default, by model space."""
NO_LIMITS = MotionLimits(math.inf, math.inf, math.inf)
"""No absolute bound (the other checks still apply): for studies of models, never a robot."""


def default_limits(space: Any) -> MotionLimits:
    """Return `DEFAULT_LIMITS` of ``space`` ('joint', 'cartesian', 'generic' or a Space)."""
    key = getattr(space, 'value', space)
    if key not in DEFAULT_LIMITS:
        raise ValueError(f'space must be one of {sorted(DEFAULT_LIMITS)}, got {space!r}')
    return DEFAULT_LIMITS[key]


def demonstration_peaks(demos: Sequence[Any]) -> Dict[str, list]:
    """
    Return the demonstrations' peak |speed| and |acceleration| per dimension, for the record.

    Parameters
    ----------
    demos : sequence of Trajectory
        Demonstrations (``velocities``, ``accelerations`` (N, D)) of equal D.

    Returns
    -------
    ``{'speed': [D floats], 'acceleration': [D floats]}`` (rad/s or m/s, rad/s^2 or m/s^2),
    the maxima over all samples of all demonstrations; stored under `PEAKS_KEY`.

    """
    speed = np.max([np.max(np.abs(d.velocities), axis=0) for d in demos], axis=0)
    acc = np.max([np.max(np.abs(d.accelerations), axis=0) for d in demos], axis=0)
    return {'speed': speed.tolist(), 'acceleration': acc.tolist()}


def _peaks_from_record(peaks: Mapping[str, Any], n_dims: int):
    if not isinstance(peaks, Mapping):
        raise ValueError(f'training record {PEAKS_KEY!r} must be an object, got '
                         f'{type(peaks).__name__}')
    out = []
    for key in ('speed', 'acceleration'):
        try:
            arr = np.asarray(peaks[key], dtype=float)
        except (KeyError, TypeError, ValueError):
            raise ValueError(f'training record {PEAKS_KEY}.{key} must be a list of '
                             f'{n_dims} numbers') from None
        if arr.shape != (n_dims,) or not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
            raise ValueError(f'training record {PEAKS_KEY}.{key} must be {n_dims} finite '
                             f'numbers >= 0, got {np.ravel(arr).tolist()[:8]}')
        out.append(arr)
    return out


def _implausible(text: str) -> ValueError:
    return ValueError(f'model is implausible: {text}')


def _check_reach(distance, excursion, limits: MotionLimits) -> None:
    bound = limits.per_dimension('displacement', distance.size)
    for what, values in (('its goal lies', distance), ('its movement goes', excursion)):
        i = int(np.argmax(values / bound))
        if not values[i] <= bound[i]:
            raise _implausible(f'{what} {values[i]:.4g} {limits.unit} from its start in '
                               f'dimension {i} (at most {bound[i]:.4g} is accepted)')


def _check_absolute(speed, acc, limits: MotionLimits) -> None:
    for what, values, name, unit in (('speed', speed, 'speed', '/s'),
                                     ('acceleration', acc, 'acceleration', '/s^2')):
        bound = limits.per_dimension(name, values.size)
        i = int(np.argmax(values / bound))
        if not values[i] <= bound[i]:
            raise _implausible(f'its peak {what} in dimension {i} is {values[i]:.4g} '
                               f'{limits.unit}{unit}, beyond the absolute bound of '
                               f'{bound[i]:.4g} {limits.unit}{unit} (raise the motion limits '
                               'if the robot can do this)')


def _ratio(value: float, reference: float) -> float:
    return 0.0 if value == 0.0 else (math.inf if reference == 0.0 else value / reference)


def _check_record(speed, acc, peaks, n_dims: int, base: str) -> Dict[str, float]:
    demo_speed, demo_acc = _peaks_from_record(peaks, n_dims)
    ratios = {}
    for what, peak, demo, multiple, per in (
            ('speed', speed, demo_speed, SPEED_MULTIPLE, '/s'),
            ('acceleration', acc, demo_acc, ACCELERATION_MULTIPLE, '/s^2')):
        unit = f' {base}{per}'
        agreement = _ratio(float(demo.max(initial=0.0)), float(peak.max(initial=0.0)))
        if not agreement <= RECORD_AGREEMENT:
            raise _implausible(f'its training record disagrees with its own rollout: the '
                               f'recorded peak {what} {demo.max():.4g}{unit} is '
                               f"{agreement:.3g} times the rollout's {peak.max():.4g}{unit} "
                               f'(at most {RECORD_AGREEMENT:g} times is accepted)')
        floor = np.maximum(demo, PEAK_FLOOR_FRACTION * float(demo.max(initial=0.0)))
        ratio = np.array([_ratio(p, d) for p, d in zip(peak, floor)])
        i = int(np.argmax(ratio))
        if not ratio[i] <= multiple:
            raise _implausible(f'its peak {what} in dimension {i} is {peak[i]:.4g}{unit}, '
                               f'{ratio[i]:.3g} times the demonstrated {floor[i]:.4g}{unit} '
                               f'(at most {multiple:g} times is accepted)')
        ratios[f'{what}_ratio'] = float(ratio.max())
    return ratios


def check_rollout(dmp: Dmp, peaks: Optional[Mapping[str, Any]] = None, start=None,
                  goal=None, *, space: Any = 'generic', limits: Optional[MotionLimits] = None,
                  time_scale: float = 1.0) -> Dict[str, float]:
    """
    Roll ``dmp`` out and refuse a movement that is not plausible (the module's five checks).

    The rollout has `ROLLOUT_SAMPLES` samples over [0, `ROLLOUT_EXTENSION` tau] whatever tau
    is (bounded cost, vectorized). Check the DMP of the file (before time scaling): the
    demonstration's peaks belong to its tau; ``time_scale`` (tau is multiplied by it when
    played) applies to the absolute bounds only.

    Parameters
    ----------
    dmp : Dmp
        The DMP to check.
    peaks : mapping or None
        The model's ``training['demonstration_peaks']`` (from `demonstration_peaks`), or
        None when the model has no record.
    start, goal : array (D,) or None
        Start and goal of the rollout (default: the DMP's own).
    space : 'joint', 'cartesian' or 'generic' (or a Space)
        Chooses `DEFAULT_LIMITS` when ``limits`` is None.
    limits : MotionLimits or None
        The absolute bounds (`NO_LIMITS`: none).
    time_scale : float
        > 0; the played movement's speeds are the rollout's divided by it.

    Returns
    -------
    ``speed_ratio``, ``acceleration_ratio`` (the largest rollout/demonstrated peak ratio over
    the dimensions, nan without ``peaks``), ``peak_speed``, ``peak_acceleration`` (as played,
    the largest over the dimensions), ``self_speed_ratio``, ``self_acceleration_ratio``.

    Raises
    ------
    ValueError
        With one sentence naming what is implausible (or what is wrong with ``peaks``).

    """
    if not (math.isfinite(time_scale) and time_scale > 0.0):
        raise ValueError(f'time_scale must be a positive number, got {time_scale!r}')
    limits = default_limits(space) if limits is None else limits
    times = np.linspace(0.0, ROLLOUT_EXTENSION * dmp.tau, ROLLOUT_SAMPLES)
    with np.errstate(all='ignore'):
        traj = dmp.rollout(times, start, goal)
        speed = np.max(np.abs(traj.velocities), axis=0)
        acc = np.max(np.abs(traj.accelerations), axis=0)
        excursion = np.max(np.abs(traj.positions - traj.positions[0]), axis=0)
    if not (np.all(np.isfinite(traj.positions)) and np.all(np.isfinite(speed))
            and np.all(np.isfinite(acc))):
        raise _implausible('its rollout is not finite')
    distance = np.abs((dmp.goal if goal is None else np.asarray(goal, dtype=float))
                      - traj.positions[0])
    _check_reach(distance, excursion, limits)
    _check_absolute(speed / time_scale, acc / time_scale ** 2, limits)
    reach = float(max(excursion.max(), distance.max()))
    self_speed = _ratio(float(speed.max()) * dmp.tau, reach)
    self_acc = _ratio(float(acc.max()) * dmp.tau ** 2, reach)
    for what, ratio, multiple, power in (('speed', self_speed, SELF_SPEED_MULTIPLE, ''),
                                         ('acceleration', self_acc,
                                          SELF_ACCELERATION_MULTIPLE, '^2')):
        if not ratio <= multiple:
            raise _implausible(f'its peak {what} is {ratio:.3g} times what its own movement '
                               f'({reach:.4g} {limits.unit} from its start in tau = '
                               f'{dmp.tau:.4g} s) gives as reach / tau{power} (at most '
                               f'{multiple:g} times is accepted)')
    out = {'speed_ratio': math.nan, 'acceleration_ratio': math.nan,
           'peak_speed': float(speed.max()) / time_scale,
           'peak_acceleration': float(acc.max()) / time_scale ** 2,
           'self_speed_ratio': self_speed, 'self_acceleration_ratio': self_acc}
    if peaks is not None:
        out.update(_check_record(speed, acc, peaks, dmp.n_dims, limits.unit))
    return out


def check_model(model: Any, limits: Optional[MotionLimits] = None, start=None, goal=None,
                time_scale: float = 1.0) -> Dict[str, float]:
    """
    Check a model's movement as `check_rollout` does, with what the model says of itself.

    ``model`` is a ``core.model.model.Model``: its DMP, its space (for `DEFAULT_LIMITS` when
    ``limits`` is None) and its training record's `PEAKS_KEY`, if any. Returns and raises as
    `check_rollout`.
    """
    peaks = model.training.get(PEAKS_KEY) if isinstance(model.training, Mapping) else None
    return check_rollout(model.dmp, peaks, start, goal, space=model.space, limits=limits,
                         time_scale=time_scale)
