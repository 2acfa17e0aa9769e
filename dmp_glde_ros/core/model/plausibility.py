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
Plausibility of a model: parsing limits, bounds on every number, and a movement check.

A model file comes from anyone who can write a file or publish on the model topic. Before a
model is played it must pass three gates (docs/model_files.md shows the table):

1. parsing limits (`MAX_MODEL_CHARS`, `MAX_JSON_DEPTH`, `MAX_JSON_CONTAINERS`,
   `MAX_JSON_VALUES`, `MAX_NAME_CHARS`; ``model.loads`` enforces them);
2. `BOUNDS`: a plausible range for every number of the DMP (`check_bounds`, called by
   ``model.model_from_dict``), generous enough for every model the package trains;
3. `check_rollout` / `check_model` (``core.model.movement_check``, re-exported here): the
   rolled-out movement checked against absolute `MotionLimits`, against its own start-goal
   geometry and tau, and against the training record's demonstrated peaks when there is one
   (a record that disagrees with the rollout is refused); and `check_execution`: the
   movement spans at least `MIN_TICKS_PER_MOVEMENT` control periods.

The bounds and multiples were chosen from the models the package trains (IJS, KUL, SCT,
optimized or not, every dataset file and sample bag, parametric models); docs/model_files.md
gives the measured ranges and the command.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Dict

from dmp_glde_ros.core.model.dmp import Dmp
from dmp_glde_ros.core.model.movement_check import (ACCELERATION_MULTIPLE, check_model,
                                                    check_rollout, DEFAULT_LIMITS,
                                                    default_limits, demonstration_peaks,
                                                    MotionLimits, NO_LIMITS,
                                                    PEAK_FLOOR_FRACTION, PEAKS_KEY,
                                                    RECORD_AGREEMENT, ROLLOUT_EXTENSION,
                                                    ROLLOUT_SAMPLES, SELF_ACCELERATION_MULTIPLE,
                                                    SELF_SPEED_MULTIPLE, SPEED_MULTIPLE)
import numpy as np

__all__ = ['ACCELERATION_MULTIPLE', 'Bound', 'BOUNDS', 'bounds_table', 'check_bounds',
           'check_execution', 'check_model', 'check_rollout', 'DEFAULT_LIMITS',
           'default_limits', 'demonstration_peaks', 'MAX_JSON_CONTAINERS', 'MAX_JSON_DEPTH',
           'MAX_JSON_VALUES', 'MAX_MODEL_CHARS', 'MAX_NAME_CHARS', 'MIN_TICKS_PER_MOVEMENT',
           'MotionLimits', 'NO_LIMITS', 'PEAK_FLOOR_FRACTION', 'PEAKS_KEY', 'RECORD_AGREEMENT',
           'ROLLOUT_EXTENSION', 'ROLLOUT_SAMPLES', 'SELF_ACCELERATION_MULTIPLE',
           'SELF_SPEED_MULTIPLE', 'SPEED_MULTIPLE']

# Parsing limits.
MAX_MODEL_CHARS = 16 * 1024 * 1024
"""Largest model text accepted, characters (a 7-joint, 1000-basis model is ~0.3 MB)."""
MAX_JSON_DEPTH = 32
"""Deepest nesting of JSON arrays/objects accepted (a model written by the package has 5)."""
MAX_JSON_CONTAINERS = 100_000
"""Most JSON arrays/objects accepted (a 64-joint, 1000-basis model has ~70)."""
MAX_JSON_VALUES = 2_000_000
"""Most JSON values and keys accepted (that model has ~64 000): parsing them stays < 200 MB."""
MAX_NAME_CHARS = 256
"""Longest joint/axis name or frame_id accepted, characters (each goes into every setpoint)."""

# The movement (the rest of its checks are `movement_check`'s).
MIN_TICKS_PER_MOVEMENT = 10
"""tau (after time scaling) must span at least this many control periods."""


@dataclass(frozen=True)
class Bound:
    """
    The plausible range of one model field.

    Attributes
    ----------
    field : the model-file field ('tau', 'lds.spring_constant', ...)
    low, high : inclusive range of the value (of its magnitude when ``magnitude``)
    unit : unit of the value, for the table of docs/model_files.md
    magnitude : the bound applies to the absolute value
    trained : the range measured on the package's own models (docs/model_files.md), as text

    """

    field: str
    low: float
    high: float
    unit: str
    magnitude: bool = False
    trained: str = ''

    def check(self, value) -> None:
        """
        Raise unless every entry of ``value`` lies in the range.

        Raises
        ------
        ValueError
            Naming the field, the worst value and the range.

        """
        arr = np.asarray(value, dtype=float)
        if self.magnitude:
            arr = np.abs(arr)
        bad = ~((arr >= self.low) & (arr <= self.high))
        if np.any(bad):
            worst = float(np.ravel(arr[bad])[0]) if arr.ndim else float(arr)
            what = f'|{self.field}|' if self.magnitude else self.field
            raise ValueError(f'model field {self.field!r} is implausible: {what} = {worst!r} is '
                             f'outside [{self.low:g}, {self.high:g}] {self.unit}'.rstrip())


BOUNDS: Dict[str, Bound] = {b.field: b for b in (
    Bound('tau', 0.02, 300.0, 's', trained='0.199 - 2.96'),
    Bound('n_dims', 1, 64, 'dimensions', trained='3 - 7'),
    Bound('n_basis', 1, 1000, 'basis functions', trained='10'),
    Bound('start', 0.0, 1e3, 'rad or m', magnitude=True, trained='magnitude <= 1.83'),
    Bound('goal', 0.0, 1e3, 'rad or m', magnitude=True, trained='magnitude <= 1.83'),
    Bound('lds.spring_constant', 1e-3, 1e5, '', trained='10 - 200'),
    Bound('lds.damping', 1e-3, 1e4, '', trained='2.0 - 28.3'),
    Bound('lds.goal_rate', 0.0, 1e3, '', trained='0 - 26.7'),
    Bound('lds.inflection_ratio', 0.0, 1.0, '(t*/tau)', trained='0.00015 - 0.59'),
    Bound('lds.goal_shape', 1e-3, 100.0, '(nu)', trained='1 - 1.75'),
    Bound('forcing.centers', -1.0, 2.0, 'phase', trained='0 - 1'),
    Bound('forcing.widths', 1e-5, 10.0, 'phase', trained='0.046 - 0.047'),
    Bound('forcing.weights', 0.0, 1e7, '', magnitude=True, trained='magnitude <= 882'),
)}
"""Plausible range of every number of a model, by field."""


def bounds_table() -> str:
    """Return `BOUNDS` as the Markdown table docs/model_files.md shows."""
    rows = ['| field | plausible range | unit | range in our trained models |',
            '|---|---|---|---|']
    for b in BOUNDS.values():
        rng = f'magnitude <= {b.high:g}' if b.magnitude else f'[{b.low:g}, {b.high:g}]'
        rows.append(f'| `{b.field}` | {rng} | {b.unit or "-"} | {b.trained} |')
    return '\n'.join(rows)


def check_bounds(dmp: Dmp) -> None:
    """
    Check every number of ``dmp`` against `BOUNDS`.

    Raises
    ------
    ValueError
        Naming the first field out of its range, with the value and the range.

    """
    BOUNDS['n_dims'].check(dmp.n_dims)
    BOUNDS['tau'].check(dmp.tau)
    BOUNDS['start'].check(dmp.start)
    BOUNDS['goal'].check(dmp.goal)
    for name, value in dmp.lds.arrays().items():
        BOUNDS[f'lds.{name}'].check(value)
    if dmp.forcing is not None:
        basis = dmp.forcing.basis
        BOUNDS['n_basis'].check(basis.centers.size)
        BOUNDS['forcing.centers'].check(basis.centers)
        BOUNDS['forcing.widths'].check(basis.widths)
        BOUNDS['forcing.weights'].check(dmp.forcing.weights)


# ------------------------------------------------------------------ the movement


def check_execution(dmp: Dmp, period: float) -> int:
    """
    Refuse a movement too short for the control period.

    Parameters
    ----------
    dmp : Dmp
        The DMP as it will be played (tau after time scaling, s).
    period : float
        Control period, s.

    Returns
    -------
    the number of periods tau spans

    Raises
    ------
    ValueError
        If tau spans fewer than `MIN_TICKS_PER_MOVEMENT` periods.

    """
    if not (math.isfinite(period) and period > 0.0):
        raise ValueError(f'period must be a positive number of seconds, got {period!r}')
    ticks = dmp.tau / period
    if not ticks >= MIN_TICKS_PER_MOVEMENT:
        raise ValueError(f'tau {dmp.tau:.4g} s spans only {ticks:.3g} control periods of '
                         f'{period:.4g} s (at least {MIN_TICKS_PER_MOVEMENT} are needed): slow '
                         'the movement down with time_scale or raise the rate')
    return int(ticks)
