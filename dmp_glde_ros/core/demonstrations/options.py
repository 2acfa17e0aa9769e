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
How a recorded stream is cleaned, and the report of what cleaning did (no ROS imports).

`CleaningOptions` configures `cleaning.clean_pieces`; `CleaningReport` (with its `Gap` and
`TimeJump` entries) says what it dropped, reordered and split.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional, Tuple, Union

from dmp_glde_ros.core.validation import check_positive

__all__ = ['AUTO', 'INTERPOLATIONS', 'CleaningOptions', 'CleaningReport', 'Gap', 'TimeJump',
           'default_max_gap']

AUTO = 'auto'
"""`CleaningOptions.cutoff_hz` value: choose the cutoff from each piece (`auto_cutoff`)."""
#: `CleaningOptions.interpolation` values.
INTERPOLATIONS = ('linear', 'nearest')


@dataclass(frozen=True)
class CleaningOptions:
    """
    How `clean_pieces` treats a raw stream (see docs/demonstrations.md, "Cleaning").

    Attributes
    ----------
    dt : output time step, s; None: the stream's own sample period (native rate): that of
        the clock its stamps follow (`sensor_clock`), else their median step.
    cutoff_hz : low-pass cutoff, Hz (below 1/(2 dt)); None leaves the samples unfiltered;
        ``'auto'`` (the default) chooses one per piece from its spectrum (`auto_cutoff`):
        none for a noise-free piece, so a clean recording keeps its samples as recorded.
    filter_order : Butterworth order (applied forward and backward, so the effective order
        doubles and the phase lag cancels).
    non_finite : ``'drop'`` NaN/inf samples (counted in the report) or ``'reject'`` them
        with a ValueError.
    max_backward_s : a time step backwards larger than this is a time jump (a clock reset,
        a bag replayed in a loop): the stream is split there. Smaller ones (out-of-order
        delivery) are sorted, s.
    max_gap : a step between consecutive stamps longer than this ends a piece; nothing is
        interpolated across it, s. None: max(5 median periods, 50 ms).
    min_samples : fewest samples acceptable in a piece after dropping; shorter pieces are
        dropped (and counted in the report).
    interpolation : how uneven stamps are resampled onto the even grid: ``'linear'`` (the
        default: the training samples) or ``'nearest'``, every grid point takes the
        recorded sample nearest in time (what rest detection reads, see `clean_pieces`).
        Only a grid no finer than the recording (the native rate, or ``dt`` at least the
        median step) is read this way; a finer one, where the nearest sample would repeat,
        is linear.

    """

    dt: Optional[float] = None
    cutoff_hz: Union[float, str, None] = AUTO
    filter_order: int = 3
    non_finite: str = 'drop'
    max_backward_s: float = 0.1
    max_gap: Optional[float] = None
    min_samples: int = 20
    interpolation: str = INTERPOLATIONS[0]

    def __post_init__(self) -> None:
        if self.dt is not None:
            check_positive('dt', self.dt)
        if isinstance(self.cutoff_hz, str):
            if self.cutoff_hz != AUTO:
                raise ValueError(f"cutoff_hz must be a number, None or 'auto', "
                                 f'got {self.cutoff_hz!r}')
        elif self.cutoff_hz is not None:
            check_positive('cutoff_hz', self.cutoff_hz)
            if self.dt is not None and self.cutoff_hz >= 0.5 / self.dt:
                raise ValueError(f'cutoff_hz={self.cutoff_hz!r} must be below the Nyquist '
                                 f'frequency 1/(2 dt) = {0.5 / self.dt:g} Hz')
        if self.max_gap is not None:
            check_positive('max_gap', self.max_gap)
        if int(self.filter_order) != self.filter_order or not 1 <= self.filter_order <= 8:
            raise ValueError(f'filter_order must be an integer 1..8, got {self.filter_order!r}')
        if self.non_finite not in ('drop', 'reject'):
            raise ValueError(f"non_finite must be 'drop' or 'reject', got {self.non_finite!r}")
        if not (self.max_backward_s >= 0.0):
            raise ValueError(f'max_backward_s must be >= 0, got {self.max_backward_s!r}')
        if int(self.min_samples) != self.min_samples or self.min_samples < 3:
            raise ValueError(f'min_samples must be an integer >= 3, got {self.min_samples!r}')
        if self.interpolation not in INTERPOLATIONS:
            raise ValueError(f'interpolation must be one of {list(INTERPOLATIONS)}, '
                             f'got {self.interpolation!r}')


def default_max_gap(period: float) -> float:
    """Return the default gap threshold for a median sample period ``period``, s."""
    return max(5.0 * period, 0.05)


@dataclass(frozen=True)
class Gap:
    """A stretch without samples longer than ``max_gap``: last stamp before, first after, s."""

    start_time: float
    end_time: float

    @property
    def duration(self) -> float:
        return self.end_time - self.start_time

    def as_dict(self) -> dict:
        """Return start_time, end_time, duration (s, rounded to 1 µs)."""
        return {'start_time': round(self.start_time, 6), 'end_time': round(self.end_time, 6),
                'duration': round(self.duration, 6)}


@dataclass(frozen=True)
class TimeJump:
    """Stamps going back by more than ``max_backward_s``; ``sample_index`` in input order."""

    sample_index: int
    before: float
    after: float

    def as_dict(self) -> dict:
        """Return sample_index, before, after (s) and jump = after - before (s)."""
        return {'sample_index': self.sample_index, 'before': round(self.before, 6),
                'after': round(self.after, 6), 'jump': round(self.after - self.before, 6)}

    def describe(self) -> str:
        """One phrase naming the jump."""
        return (f'time goes back by {self.before - self.after:.6g} s at sample '
                f'{self.sample_index} (t={self.after:.6g} s after t={self.before:.6g} s)')


@dataclass(frozen=True)
class CleaningReport:
    """What `clean_pieces` did to a stream (counts are of input samples)."""

    n_input: int
    n_non_finite: int
    n_out_of_order: int
    n_duplicates: int
    n_output: int
    max_gap_s: float
    dt: float
    cutoff_hz: Union[float, str, None]
    native_dt: bool = False
    max_gap: float = float('inf')
    gaps: Tuple[Gap, ...] = ()
    time_jumps: Tuple[TimeJump, ...] = ()
    n_pieces: int = 1
    n_dropped_pieces: int = 0
    piece_cutoffs_hz: Tuple[Optional[float], ...] = ()
    clock: bool = False

    def summary(self) -> str:
        """One line for logs and service replies."""
        if self.cutoff_hz == AUTO:
            chosen = ', '.join('off' if c is None else f'{c:.3g} Hz'
                               for c in self.piece_cutoffs_hz)
            cutoff = f'auto ({chosen or "no piece"})'
        else:
            cutoff = 'off' if self.cutoff_hz is None else f'{self.cutoff_hz:g} Hz'
        rate = ''
        if self.native_dt:
            rate = ' (sensor clock)' if self.clock else ' (median sample period)'
        text = (f'{self.n_input} samples in, {self.n_non_finite} non-finite and '
                f'{self.n_duplicates} duplicate stamps dropped, {self.n_out_of_order} '
                f'reordered, largest step {self.max_gap_s:.3g} s; {len(self.gaps)} gap(s) '
                f'> {self.max_gap:.3g} s, {len(self.time_jumps)} time jump(s), '
                f'{self.n_pieces} piece(s)')
        if self.n_dropped_pieces:
            text += f' ({self.n_dropped_pieces} too short, dropped)'
        return text + (f'; {self.n_output} out at dt={self.dt:.6g} s{rate}, low-pass {cutoff}')
