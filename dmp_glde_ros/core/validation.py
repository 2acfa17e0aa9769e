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
Checks at the boundary of the core, each idiom named once.

- ``check_finite_array``: a float array of a given shape with finite entries, else a
  ValueError that names the field and shows the bad value;
- ``check_positive``: a positive finite number;
- ``steps_for_duration``: how many whole steps of ``dt`` cover a duration.
"""
from __future__ import annotations

import math
from typing import Optional, Sequence

import numpy as np

__all__ = ['check_finite_array', 'check_positive', 'steps_for_duration']

# Durations that are a whole number of steps up to rounding (1.2 / 0.01 = 119.99999999999999)
# count as exactly that many steps.
_STEP_ROUNDING = 1e-9


def check_finite_array(name: str, value, shape: Optional[Sequence[Optional[int]]] = None
                       ) -> np.ndarray:
    """
    ``value`` as a float array, checked to have ``shape`` and finite entries.

    Parameters
    ----------
    name
        the field's name, used in the error message
    value
        anything ``numpy.asarray`` turns into floats
    shape
        the expected shape; an entry None accepts any length on that axis, and None
        (the default) accepts any shape

    Returns
    -------
    numpy.ndarray
        The float array (not a copy when ``value`` already is one).

    Raises
    ------
    ValueError
        If ``value`` is not numeric, has another shape, or holds NaN or inf.

    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be numbers, got {value!r:.80}') from None
    if shape is not None:
        shape = tuple(shape)
        if arr.ndim != len(shape) or any(want is not None and got != want
                                         for got, want in zip(arr.shape, shape)):
            wanted = '(' + ', '.join('N' if s is None else str(s) for s in shape) \
                + (',)' if len(shape) == 1 else ')')
            raise ValueError(f'{name} must have shape {wanted}, got {arr.shape}')
    if not np.all(np.isfinite(arr)):
        raise ValueError(f'{name} contains NaN or inf: {arr.tolist()}')
    return arr


def check_positive(name: str, value: float) -> float:
    """
    Return ``value`` as a float, checked to be a positive finite number.

    Raises
    ------
    ValueError
        Naming ``name``, if ``value`` is not a positive finite number.

    """
    try:
        number = float(value)
    except (TypeError, ValueError):
        number = float('nan')
    if not (math.isfinite(number) and number > 0.0):
        raise ValueError(f'{name} must be a positive number, got {value!r}')
    return number


def steps_for_duration(duration: float, dt: float) -> int:
    """
    Return the fewest whole steps of ``dt`` that cover ``duration``: ceil(duration / dt).

    A duration that is a whole number of steps up to rounding gives exactly that number.

    Parameters
    ----------
    duration
        s (or any unit shared with ``dt``)
    dt
        step, > 0

    Returns
    -------
    int
        The number of steps (<= 0 for a duration <= 0).

    Raises
    ------
    ValueError
        If ``dt`` is not a positive finite number.

    """
    if not (math.isfinite(dt) and dt > 0.0):
        raise ValueError(f'dt must be a positive number, got {dt!r}')
    return int(math.ceil(duration / dt - _STEP_ROUNDING))
