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
The movement checks the executor applies to every model it is offered, with its bounds.

One function for the node's process and the model listener's (`check_movement`, picklable):
`core.model.movement_check`'s checks, with the absolute bounds of the model's space replaced
where the executor's parameters ``model_speed_max``, ``model_acceleration_max`` and
``model_displacement_max`` have values.
"""
from __future__ import annotations

from typing import Dict, Mapping, Optional, Sequence, Tuple

from dmp_glde_ros.core.model import movement_check, plausibility
from dmp_glde_ros.core.model.model import Model

__all__ = ['BOUND_PARAMETERS', 'check_movement', 'motion_bounds', 'motion_limits']

#: The executor parameters that set the absolute motion bounds, by `MotionLimits` field.
BOUND_PARAMETERS = {'speed': 'model_speed_max', 'acceleration': 'model_acceleration_max',
                    'displacement': 'model_displacement_max'}


def motion_bounds(cfg) -> Dict[str, Tuple[float, ...]]:
    """Return an `ExecutorConfig`'s motion bounds by `MotionLimits` field (empty: default)."""
    return {field: tuple(getattr(cfg, name)) for field, name in BOUND_PARAMETERS.items()}


def motion_limits(space, bounds: Mapping[str, Sequence[float]]) -> movement_check.MotionLimits:
    """
    Return the absolute bounds for a model of ``space``.

    Its space's defaults (`movement_check.DEFAULT_LIMITS`), each replaced where ``bounds``
    has values (one for every dimension, or one per dimension).
    """
    default = movement_check.default_limits(space)
    values = {}
    for field in BOUND_PARAMETERS:
        given = tuple(bounds.get(field) or ())
        values[field] = (getattr(default, field) if not given
                         else given[0] if len(given) == 1 else given)
    return movement_check.MotionLimits(**values, unit=default.unit)


def check_movement(model: Model, bounds: Optional[Mapping[str, Sequence[float]]] = None) -> None:
    """
    Raise ValueError if the movement ``model`` makes is implausible (picklable: workers).

    The absolute bounds are those of the model's space (joint: rad, Cartesian: m), raised or
    lowered where ``bounds`` (`motion_bounds`) has values. Bounds of the model's numbers are
    checked when it is parsed; the movement it makes here.
    """
    plausibility.check_model(model, limits=motion_limits(model.space, bounds or {}))
