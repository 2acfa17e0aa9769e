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
`DemoOptions`: how demonstrations are selected, cleaned and segmented; the defaults live here.

The command line (`dmp_glde_ros.cli.demo_arguments`) and the trainer node's parameters
(`dmp_glde_ros.nodes.trainer.params`) both read these defaults; `cleaning` and `segmentation`
turn them into the core's options.
"""
from __future__ import annotations

from dataclasses import dataclass, fields
import math
from typing import Any, Mapping, Optional, Tuple

from dmp_glde_ros.core.demonstrations.options import AUTO, CleaningOptions
from dmp_glde_ros.core.demonstrations.segmentation import SegmentationOptions
from dmp_glde_ros.io.bags import TIME_BASES

__all__ = ['AUTO_CUTOFF_HZ', 'DemoOptions', 'NON_FINITE', 'PLANNED_DT', 'TIME_BASES',
           'cutoff_choice']

_CLEANING = CleaningOptions()
_SEGMENTATION = SegmentationOptions()
NON_FINITE = ('drop', 'reject')
# Resampling step of planned trajectories (JointTrajectory) when dt is not given, s.
PLANNED_DT = 0.01


AUTO_CUTOFF_HZ = -1.0
"""`DemoOptions.cutoff_hz` (and the trainer's ``cutoff_hz``) value: choose it per piece."""


def cutoff_choice(value: Optional[float]) -> Any:
    """Return a chosen cutoff as recorded in a source: its value, Hz, or 0 (no filter)."""
    return 0.0 if value is None else round(float(value), 3)


@dataclass(frozen=True)
class DemoOptions:
    """
    How demonstrations are selected, cleaned and segmented; the defaults live here.

    Empty strings and tuples mean "not given"; the cleaning and segmentation defaults are
    those of `CleaningOptions` and `SegmentationOptions`.

    Attributes
    ----------
    topic : demonstration topic; empty: the only demonstration topic of the bag.
    joint_names : joints to keep, in this order; empty: all, in the order of the first message.
    parent_frame, child_frame : TF: the frame pair of the demonstrated pose (both or none).
    time_base : ``'header'`` stamps (receive time where they are zero) or ``'receive'``.
    dt : resampling step, s; 0: the topic's native rate, the period of its sensor's clock
        fitted to the stamps (`core.demonstrations.signal.sensor_clock`; their median step
        when they follow no clock).
    cutoff_hz : low-pass cutoff, Hz; `AUTO_CUTOFF_HZ` (-1, the default): chosen per piece
        from its spectrum, none for a noise-free recording
        (`core.demonstrations.signal.auto_cutoff`); 0: no filtering, the samples as recorded.
    max_gap : a step between stamps longer than this splits the recording, nothing is
        interpolated across it, s; 0: max(5 median periods, 50 ms).
    non_finite : ``'drop'`` NaN/inf samples or ``'reject'`` the bag.
    rest_speed : speed below which the demonstrator is at rest, rad/s or m/s; 0: a fraction of
        the peak speed.
    rest_speed_floor : the automatic rest threshold (``rest_speed`` 0) is never below this
        absolute speed, rad/s or m/s: a recording that never moves faster holds no
        demonstration, however small its own peak (a robot standing still). 0 turns it off.
    min_rest : shortest rest that separates two demonstrations, s.
    min_duration : movements shorter than this are ignored, s.
    windows : explicit (start, end) windows, s from the first sample, instead of rest detection.
    trim : cut the rest at both ends of each demonstration.
    segments : 0-based indices of the demonstrations to keep, counted over all demonstrations
        read (of one path in `load_demonstrations`, of all bags in order in `load_bags`);
        empty: all.

    Raises
    ------
    ValueError
        Naming the field, for an unknown time base or non-finite policy, a negative segment
        index, a window that is not a (start, end) pair, or only one of the two TF frames.

    """

    topic: str = ''
    joint_names: Tuple[str, ...] = ()
    parent_frame: str = ''
    child_frame: str = ''
    time_base: str = TIME_BASES[0]
    dt: float = 0.0
    cutoff_hz: float = AUTO_CUTOFF_HZ
    max_gap: float = 0.0
    non_finite: str = _CLEANING.non_finite
    rest_speed: float = 0.0
    rest_speed_floor: float = _SEGMENTATION.rest_speed_floor
    min_rest: float = _SEGMENTATION.min_rest
    min_duration: float = _SEGMENTATION.min_duration
    windows: Tuple[Tuple[float, float], ...] = _SEGMENTATION.windows
    trim: bool = _SEGMENTATION.trim
    segments: Tuple[int, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, 'joint_names', tuple(str(n) for n in self.joint_names))
        object.__setattr__(self, 'segments', tuple(int(i) for i in self.segments))
        windows = tuple(tuple(float(t) for t in w) for w in self.windows)
        if any(len(w) != 2 for w in windows):
            raise ValueError(f'windows must be (start, end) pairs, got {list(self.windows)}')
        object.__setattr__(self, 'windows', windows)
        if self.time_base not in TIME_BASES:
            raise ValueError(f'time_base must be one of {list(TIME_BASES)}, '
                             f'got {self.time_base!r}')
        if self.non_finite not in NON_FINITE:
            raise ValueError(f'non_finite must be one of {list(NON_FINITE)}, '
                             f'got {self.non_finite!r}')
        if float(self.cutoff_hz) == AUTO_CUTOFF_HZ:
            object.__setattr__(self, 'cutoff_hz', AUTO_CUTOFF_HZ)
        elif not (float(self.cutoff_hz) >= 0.0):
            raise ValueError(f'cutoff_hz must be >= 0 (0: no filter) or {AUTO_CUTOFF_HZ:g} '
                             f'(auto), got {self.cutoff_hz!r}')
        for name in ('dt', 'max_gap'):
            value = getattr(self, name)
            if not (float(value) >= 0.0):
                raise ValueError(f'{name} must be >= 0 (0: the default), got {value!r}')
        if not (float(self.rest_speed_floor) >= 0.0 and math.isfinite(self.rest_speed_floor)):
            raise ValueError(f'rest_speed_floor must be a finite number >= 0 (0: no floor), '
                             f'got {self.rest_speed_floor!r}')
        if any(i < 0 for i in self.segments):
            raise ValueError(f'segments must be indices >= 0, got {list(self.segments)}')
        if (self.parent_frame == '') != (self.child_frame == ''):
            raise ValueError('parent_frame and child_frame must be given together')

    @classmethod
    def from_mapping(cls, values: Mapping[str, Any]) -> 'DemoOptions':
        """
        Build from flat values such as the trainer's parameters (unknown keys ignored).

        ``windows`` is flat there, ``[t0, t1, t0, t1, ...]``.

        Raises
        ------
        ValueError
            If ``windows`` has an odd number of values, or as the constructor.

        """
        names = {f.name for f in fields(cls)}
        kwargs = {k: v for k, v in values.items() if k in names}
        flat = tuple(kwargs.pop('windows', ()))
        if len(flat) % 2:
            raise ValueError(f'windows must hold pairs [t0, t1, ...], got {len(flat)} numbers')
        return cls(windows=tuple(zip(flat[0::2], flat[1::2])), **kwargs)

    def cleaning(self) -> CleaningOptions:
        """Return the core's cleaning options."""
        cutoff = AUTO if self.cutoff_hz == AUTO_CUTOFF_HZ else (self.cutoff_hz or None)
        return CleaningOptions(dt=self.dt or None, cutoff_hz=cutoff,
                               max_gap=self.max_gap or None, non_finite=self.non_finite)

    def segmentation(self) -> SegmentationOptions:
        """Return the core's segmentation options."""
        return SegmentationOptions(rest_speed=self.rest_speed or None, min_rest=self.min_rest,
                                   min_duration=self.min_duration, windows=self.windows,
                                   trim=self.trim, rest_speed_floor=self.rest_speed_floor)
