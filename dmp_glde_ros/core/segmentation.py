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


"""Splitting a cleaned recording into demonstrations: at rest periods or by time windows."""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from dmp_glde_ros.core.rotations import conjugate, multiply, rotation_vector
from dmp_glde_ros.core.trajectory import Trajectory
from dmp_glde_ros.core.validation import check_positive
import numpy as np

__all__ = ['Segment', 'SegmentationOptions', 'find_segments', 'rest_threshold', 'split']


@dataclass(frozen=True)
class SegmentationOptions:
    """
    How `find_segments` splits a recording into demonstrations.

    Attributes
    ----------
    rest_speed : speed (norm of the velocity over all dimensions) below which the recording
        is at rest, units/s; None uses ``rest_fraction`` times the peak speed.
    rest_fraction : see ``rest_speed``.
    min_rest : shortest rest period that separates two demonstrations, s.
    min_duration : movements shorter than this are ignored (bumps, noise), s.
    windows : explicit (start, end) time windows, s, in the trajectory's time base; when
        given, rest detection only trims their ends.
    trim : cut the rest at both ends of each demonstration; otherwise boundaries lie in
        the middle of the rest periods and the first and last samples are kept.

    """

    rest_speed: Optional[float] = None
    rest_fraction: float = 0.05
    min_rest: float = 0.3
    min_duration: float = 0.2
    windows: Tuple[Tuple[float, float], ...] = ()
    trim: bool = True

    def __post_init__(self) -> None:
        if self.rest_speed is not None:
            check_positive('rest_speed', self.rest_speed)
        if not 0.0 < self.rest_fraction < 1.0:
            raise ValueError(f'rest_fraction must be in (0, 1), got {self.rest_fraction!r}')
        check_positive('min_rest', self.min_rest)
        if not (self.min_duration >= 0.0):
            raise ValueError(f'min_duration must be >= 0, got {self.min_duration!r}')
        windows = tuple((float(a), float(b)) for a, b in self.windows)
        for i, (a, b) in enumerate(windows):
            if not (np.isfinite(a) and np.isfinite(b) and b > a):
                raise ValueError(f'window {i} ({a!r}, {b!r}) must have end > start')
        object.__setattr__(self, 'windows', windows)


@dataclass(frozen=True)
class Segment:
    """One demonstration inside a trajectory: samples ``start_index..end_index`` inclusive."""

    start_index: int
    end_index: int
    start_time: float
    end_time: float

    @property
    def duration(self) -> float:
        return self.end_time - self.start_time


def _runs(mask: np.ndarray) -> List[Tuple[int, int]]:
    """(first, last) index of every run of True in a 1-D boolean array."""
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1))


def rest_threshold(trajectory: Trajectory, options: SegmentationOptions) -> float:
    """Return the speed below which `find_segments` considers ``trajectory`` at rest, units/s."""
    if options.rest_speed is not None:
        return float(options.rest_speed)
    speed = np.linalg.norm(trajectory.velocities, axis=1)
    return float(options.rest_fraction * speed.max())


def _angular_speed(trajectory: Trajectory) -> np.ndarray:
    """Return |omega| (N,) rad/s of the orientations (zeros without any)."""
    q = trajectory.orientations
    if q is None or q.shape[0] < 2:
        return np.zeros(trajectory.n_samples)
    rates = np.linalg.norm(rotation_vector(multiply(q[1:], conjugate(q[:-1]))), axis=1)
    rates = rates / np.diff(trajectory.times)
    return np.concatenate([rates[:1], 0.5 * (rates[1:] + rates[:-1]), rates[-1:]])


def _relative_speed(trajectory: Trajectory, options: SegmentationOptions) -> np.ndarray:
    """
    Return the speed over the rest threshold (N,): moving above 1.

    A pose moves when its position or its orientation does: the angular speed counts
    relative to ``rest_fraction`` of its own peak (a rotation may start before the reach).
    """
    speed = np.linalg.norm(trajectory.velocities, axis=1) / rest_threshold(trajectory, options)
    angular = _angular_speed(trajectory)
    if angular.max() > 0.0:
        speed = np.maximum(speed, angular / (options.rest_fraction * angular.max()))
    return speed


def find_segments(trajectory: Trajectory, options: SegmentationOptions = SegmentationOptions()
                  ) -> List[Segment]:
    """
    Demonstrations found in ``trajectory`` (see `SegmentationOptions`).

    Raises
    ------
    ValueError
        If a window lies outside the trajectory or holds fewer than 2 samples.

    """
    t = trajectory.times
    n = t.size
    speed = _relative_speed(trajectory, options)
    threshold = 1.0
    moving = speed > threshold
    # Hysteresis: once a movement is detected, its ends extend out to where the speed falls
    # to a quarter of the threshold, so trimming keeps the slow start and end of a reach.
    slow = speed < 0.25 * threshold
    grow_left = np.flatnonzero(moving[1:] & ~moving[:-1]) + 1
    grow_right = np.flatnonzero(moving[:-1] & ~moving[1:])
    for i in grow_left:
        while i > 0 and not slow[i - 1]:
            i -= 1
            moving[i] = True
    for i in grow_right:
        while i < n - 1 and not slow[i + 1]:
            i += 1
            moving[i] = True
    spans: List[Tuple[int, int]] = []
    if options.windows:
        for i, (a, b) in enumerate(options.windows):
            inside = np.flatnonzero((t >= a) & (t <= b))
            if inside.size < 2:
                raise ValueError(f'window {i} ({a:g}, {b:g}) s holds {inside.size} samples; '
                                 f'the recording spans {t[0]:g} to {t[-1]:g} s')
            lo, hi = int(inside[0]), int(inside[-1])
            active = np.flatnonzero(moving[lo:hi + 1])
            if options.trim and active.size:
                lo, hi = max(lo, lo + int(active[0]) - 1), min(hi, lo + int(active[-1]) + 1)
            spans.append((lo, hi))
    else:
        # A short pause inside a movement does not split it.
        rests = [(a, b) for a, b in _runs(~moving)
                 if t[b] - t[a] >= options.min_rest or a == 0 or b == n - 1]
        bounds = [(-1, -1)] + rests + [(n, n)]
        for (_, prev_end), (next_start, _) in zip(bounds[:-1], bounds[1:]):
            if next_start - prev_end < 2:
                continue
            lo, hi = max(prev_end, 0), min(next_start, n - 1)
            spans.append((lo, hi))
        spans = [(a, b) for a, b in spans if t[b] - t[a] >= options.min_duration]
        if not options.trim and spans:
            # Cut in the middle of each rest instead, keeping the recording's ends.
            cuts = [0] + [(b + a) // 2 for (_, b), (a, _) in zip(spans[:-1], spans[1:])]
            ends = cuts[1:] + [n - 1]
            spans = list(zip(cuts, ends))
    return [Segment(int(a), int(b), float(t[a]), float(t[b])) for a, b in spans]


def split(trajectory: Trajectory, segments: Sequence[Segment]) -> List[Trajectory]:
    """Return the sub-trajectories of ``segments`` (derivatives computed on the whole)."""
    out = []
    for s in segments:
        part = slice(s.start_index, s.end_index + 1)
        quats = None if trajectory.orientations is None else trajectory.orientations[part]
        out.append(Trajectory(trajectory.times[part], trajectory.positions[part],
                              trajectory.velocities[part], trajectory.accelerations[part],
                              quats, trajectory.names, trajectory.frame_id))
    return out


# ------------------------------------------------------------------------------ alignment
