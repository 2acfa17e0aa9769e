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
Cleaning, segmenting and aligning recorded demonstrations (no ROS imports).

Pipeline for one recorded stream (arrays in arrival order, as read from a bag):

1. `clean_pieces`: drop or reject non-finite samples, split at backward time jumps, sort,
   drop duplicate stamps, split at gaps, resample every piece at the native rate (or a
   given step), low-pass filter (Butterworth, zero-phase) at a cutoff given or chosen
   from each piece's spectrum (`auto_cutoff`; none for a noise-free piece), differentiate.
   Returns the pieces and a `CleaningReport` (what was dropped, gaps, time jumps); `clean`
   is the same for a stream that must be one piece.
2. ``core.segmentation``: split at rest periods (speed below a threshold for a minimum
   time) or by explicit time windows, trimming the rest at both ends.
3. `align` (optional): dynamic time warping of several demonstrations onto one time base.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple, Union

from dmp_glde_ros.core import rotations
from dmp_glde_ros.core.trajectory import Trajectory
from dmp_glde_ros.core.validation import check_positive
import numpy as np
from scipy.ndimage import median_filter
from scipy.signal import butter, sosfiltfilt


AUTO = 'auto'
"""`CleaningOptions.cutoff_hz` value: choose the cutoff from each piece (`auto_cutoff`)."""

#: `auto_cutoff`: the estimated noise (position std) of a column below this fraction of
#: the column's range is negligible (float rounding, interpolation of clean samples).
NEGLIGIBLE_NOISE = 1e-4
#: `auto_cutoff`: the spectrum is "near the noise floor" below this multiple of it.
FLOOR_MARGIN = 4.0
#: `auto_cutoff`: cutoff = this times the highest frequency above the floor margin.
SAFETY_FACTOR = 2.0
#: `auto_cutoff`: the cutoff is clamped to [MIN_CUTOFF_HZ, MAX_NYQUIST_FRACTION Nyquist].
MIN_CUTOFF_HZ = 1.0
MAX_NYQUIST_FRACTION = 0.4
#: `CleaningOptions.interpolation` values.
INTERPOLATIONS = ('linear', 'nearest')
#: `sensor_clock`: the stamps' phases against the fitted period must cluster at least this
#: much (their resultant length: 1 all on the clock's ticks, 0.45 for a jitter of 0.2
#: periods, about 0 for stamps on no clock).
MIN_CLOCK_COHERENCE = 0.3
#: `sensor_clock` reads at most this many stamps (every k-th of a longer piece).
MAX_CLOCK_STAMPS = 20000


@dataclass(frozen=True)
class CleaningOptions:
    """
    How `clean_pieces` treats a raw stream (see the README, "Demonstrations from rosbag2 bags").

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


def _interp_rows(times: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Linear interpolation of every column of values (N, K) at grid (M,) inside times."""
    idx = np.clip(np.searchsorted(times, grid, side='right') - 1, 0, times.size - 2)
    w = ((grid - times[idx]) / (times[idx + 1] - times[idx]))[:, None]
    return values[idx] * (1.0 - w) + values[idx + 1] * w


def _nearest_rows(times: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Return the rows of values (N, K) at the sorted times (N,) nearest each of grid (M,)."""
    idx = np.clip(np.searchsorted(times, grid, side='right') - 1, 0, times.size - 2)
    later = (grid - times[idx]) > (times[idx + 1] - grid)
    return values[idx + later.astype(int)]


def sensor_clock(times: np.ndarray, period: float) -> Optional[float]:
    """
    Return the period of the clock that stamps ``times`` were taken on, s; None: no clock.

    A sensor samples on a clock, and jittered stamps scatter around its ticks. Its period is
    the one the stamps' phases cluster on best: the maximum of their resultant length
    ``|mean(exp(2 pi i t / P))|``, which needs no sample indices (dropped or reordered
    samples do not matter). It is searched within 5 % of ``period`` (the median step) over
    the first 64 periods of stamps, then within 1/8 of that range over 4 times as long a
    stretch, up to all of them (and twice more over all). The median of jittered steps is
    off by up to a few 0.1 % (0.19 % on ``bags/cartesian_demos``), so a grid at the median
    step slides through several periods against the samples over a recording; the fitted
    period is good to about 1e-6 of it. A stretch of more than `MAX_CLOCK_STAMPS` stamps is
    read every k-th stamp (by then the search range is far narrower than 1/k, where that
    would alias). None with fewer than 32 stamps or when the resultant length at the best
    period is below `MIN_CLOCK_COHERENCE`.

    Parameters
    ----------
    times
        (N,) stamps, s, sorted.
    period
        the median step of the stamps, s.

    """
    t = np.asarray(times, dtype=float)
    t = t - t[0]
    if t.size < 32 or not period > 0.0 or not t[-1] > 0.0:
        return None
    best, rel, window, at_full = float(period), 0.05, 64.0 * period, 0
    while at_full < 3:
        part = t[t <= window]
        part = part[::-(-part.size // MAX_CLOCK_STAMPS)]  # every k-th: on the same clock
        candidates = best * (1.0 + rel * np.linspace(-1.0, 1.0, 65))
        length = [abs(np.exp(2j * np.pi / c * part).sum()) for c in candidates]
        best = float(candidates[int(np.argmax(length))])
        at_full += window >= t[-1]
        rel, window = rel / 8.0, window * 4.0
    coherence = abs(np.exp(2j * np.pi / best * part).mean())
    return best if coherence >= MIN_CLOCK_COHERENCE else None


def _clock_grid(t: np.ndarray, period: float) -> np.ndarray:
    """Return the clock's ticks inside [t[0], t[-1]], its phase the stamps' circular mean."""
    phase = np.angle(np.exp(2j * np.pi / period * (t - t[0])).sum())
    first = t[0] + (phase / (2.0 * np.pi) * period) % period
    n = int(np.floor((t[-1] - first) / period)) + 1
    return first + period * np.arange(max(n, 0))


def _even_grid(t0: float, t1: float, dt: float) -> np.ndarray:
    # Integer steps times dt, not float arange (which may overshoot t1 by rounding); the
    # tolerance keeps the last stamp when dt is the median period with rounding noise.
    n = int(np.floor((t1 - t0) / dt + 1e-6)) + 1
    return t0 + dt * np.arange(n)


def _lowpass(values: np.ndarray, dt: float, cutoff_hz: float, order: int) -> np.ndarray:
    sos = butter(order, cutoff_hz, fs=1.0 / dt, output='sos')
    padlen = min(3 * (2 * len(sos) + 1), values.shape[0] - 1)
    return sosfiltfilt(sos, values, axis=0, padlen=padlen)


def _split_at_jumps(times: np.ndarray, index: np.ndarray, max_back: float
                    ) -> Tuple[List[slice], List[TimeJump]]:
    """Split the arrival order into runs between backward jumps larger than ``max_back``."""
    runs, jumps, start = [], [], 0
    while start < times.size:
        behind = np.maximum.accumulate(times[start:]) - times[start:]
        over = np.flatnonzero(behind > max_back)
        if over.size == 0:
            runs.append(slice(start, times.size))
            break
        k = start + int(over[0])
        jumps.append(TimeJump(int(index[k]), float(times[start:k].max()), float(times[k])))
        runs.append(slice(start, k))
        start = k
    return runs, jumps


def _sort_dedupe(times: np.ndarray, data: np.ndarray
                 ) -> Tuple[np.ndarray, np.ndarray, int, int]:
    n_out_of_order = int(np.sum(np.diff(times) < 0.0))
    order = np.argsort(times, kind='stable')
    times, data = times[order], data[order]
    keep = np.concatenate([[True], np.diff(times) > 0.0])
    return times[keep], data[keep], n_out_of_order, int(times.size - keep.sum())


def _finite_input(times, positions, orientations) -> Tuple[np.ndarray, np.ndarray, int]:
    times = np.asarray(times, dtype=float).ravel()
    positions = np.asarray(positions, dtype=float)
    if positions.ndim == 1:
        positions = positions[:, None]
    n_input = times.size
    if positions.shape[0] != n_input:
        raise ValueError(f'positions has {positions.shape[0]} rows for {n_input} times')
    cols = [positions]
    if orientations is not None:
        orientations = np.asarray(orientations, dtype=float)
        if orientations.shape != (n_input, 4):
            raise ValueError(f'orientations must have shape ({n_input}, 4), '
                             f'got {orientations.shape}')
        cols.append(orientations)
    return times, np.hstack(cols), positions.shape[1]


def clean_pieces(times: np.ndarray, positions: np.ndarray,
                 orientations: Optional[np.ndarray] = None, names: Sequence[str] = (),
                 frame_id: str = '', options: CleaningOptions = CleaningOptions()
                 ) -> Tuple[List[Trajectory], CleaningReport]:
    """
    Turn a raw recorded stream into evenly sampled pieces, split at time jumps and gaps.

    Order of work: drop (or reject) non-finite samples; split the arrival order where the
    stamps go back by more than ``max_backward_s`` (never sorted across such a jump); sort
    each run and drop duplicate stamps; split where consecutive stamps are more than
    ``max_gap`` apart; resample every piece on its own even grid (step ``dt``; at the native
    rate, the ticks of the sensor's clock fitted to the stamps, `sensor_clock`, or from the
    first stamp at their median step when they follow no clock; a piece whose stamps are
    already even within 1 % of a period keeps its samples as recorded, on the even grid
    through its first and last stamp) by linear interpolation inside the piece; low-pass
    filter at ``cutoff_hz`` (``'auto'``: `auto_cutoff` of each piece, which leaves a
    noise-free piece as it is); differentiate.

    With ``interpolation='nearest'`` every grid point takes the recorded sample nearest in
    time instead (same grid, same pieces). That is what rest detection reads: between the
    last recorded sample at rest and the first one moved, linear interpolation moves every
    grid point in between off the rest, as if the movement had started at the earlier
    stamp, so with jittered stamps a segment would start up to a period before the grid
    point at the onset; the nearest sample puts the onset halfway between the two stamps.

    Parameters
    ----------
    times
        (N,) s, in arrival order (may be unsorted, with duplicates).
    positions
        (N, D) m or rad.
    orientations
        (N, 4) quaternions x y z w, or None; made sign-continuous, resampled (and
        filtered) per component, then renormalized.
    names, frame_id
        passed to every `Trajectory`.
    options
        see `CleaningOptions`.

    Returns
    -------
    The pieces in recording order (each on the stream's time axis) and the report (gaps,
    time jumps, pieces dropped as too short).

    Raises
    ------
    ValueError
        On mismatched shapes, non-finite samples with ``non_finite='reject'``, a cutoff at
        or above the data's Nyquist frequency, or when no piece has ``min_samples``.

    """
    times, data, d = _finite_input(times, positions, orientations)
    n_input = times.size
    finite = np.isfinite(times) & np.all(np.isfinite(data), axis=1)
    if orientations is not None:  # a zero quaternion is no orientation: unusable like NaN
        finite &= np.linalg.norm(np.nan_to_num(orientations), axis=1) >= 1e-9
    n_non_finite = int(n_input - finite.sum())
    if n_non_finite and options.non_finite == 'reject':
        first = int(np.argmin(finite))
        raise ValueError(f'{n_non_finite} of {n_input} samples contain NaN or inf'
                         f'{" or a zero quaternion" if orientations is not None else ""} '
                         f'(first at sample {first})')
    index = np.flatnonzero(finite)
    times, data = times[finite], data[finite]
    if times.size < options.min_samples:
        raise ValueError(f'too few samples: {times.size} usable of {n_input} '
                         f'(need at least {options.min_samples})')
    runs, jumps = _split_at_jumps(times, index, options.max_backward_s)
    sorted_runs, n_out_of_order, n_duplicates = [], 0, 0
    for run in runs:
        t, v, n_ooo, n_dup = _sort_dedupe(times[run], data[run])
        sorted_runs.append((t, v))
        n_out_of_order += n_ooo
        n_duplicates += n_dup
    steps = np.concatenate([np.diff(t) for t, _ in sorted_runs])
    if steps.size == 0:
        raise ValueError(f'too few samples: {times.size} usable of {n_input} '
                         f'(need at least {options.min_samples})')
    period = float(np.median(steps))
    max_gap = default_max_gap(period) if options.max_gap is None else float(options.max_gap)
    fixed = None if options.cutoff_hz == AUTO else options.cutoff_hz
    if fixed is not None and fixed >= 0.5 / min(options.dt or period, period):
        raise ValueError(f'cutoff_hz={options.cutoff_hz:g} must be below the Nyquist '
                         f'frequency of the data, {0.5 / min(options.dt or period, period):g} '
                         'Hz')
    gaps, pieces = [], []
    for t, v in sorted_runs:
        cuts = np.flatnonzero(np.diff(t) > max_gap)
        gaps.extend(Gap(float(t[c]), float(t[c + 1])) for c in cuts)
        bounds = [0] + list(cuts + 1) + [t.size]
        pieces.extend((t[a:b], v[a:b]) for a, b in zip(bounds[:-1], bounds[1:]))
    clock = None
    if options.dt is None and not all(t.size < 3 or _evenly_spaced(t) for t, _ in pieces):
        clock = sensor_clock(max((t for t, _ in pieces), key=len), period)
    dt = (clock or period) if options.dt is None else float(options.dt)
    out, cutoffs, dropped = [], [], 0
    for t, v in pieces:
        result = _resample(t, v, d, orientations is not None, dt, period, options, names,
                           frame_id, clock is not None)
        if result is None:
            dropped += 1
        else:
            out.append(result[0])
            cutoffs.append(result[1])
    if not out:
        raise ValueError(f'too few samples: no piece between gaps and time jumps has '
                         f'{options.min_samples} samples at dt={dt:.6g} s ({len(pieces)} '
                         f'piece(s) of {times.size} usable samples)')
    report = CleaningReport(n_input, n_non_finite, n_out_of_order, n_duplicates,
                            sum(p.n_samples for p in out), float(steps.max()), dt,
                            options.cutoff_hz, options.dt is None, max_gap, tuple(gaps),
                            tuple(jumps), len(out), dropped, tuple(cutoffs), clock is not None)
    return out, report


def _evenly_spaced(t: np.ndarray) -> bool:
    """Whether stamps ``t`` lie on an even grid within 1 % of its step."""
    step = (t[-1] - t[0]) / (t.size - 1)
    grid = t[0] + step * np.arange(t.size)
    return bool(np.max(np.abs(t - grid)) <= 0.01 * step)


def auto_cutoff(values: np.ndarray, dt: float) -> Optional[float]:
    """
    Choose a low-pass cutoff for evenly sampled ``values`` (N, K), Hz; None: no filter.

    Per column: the power spectrum of the sample-to-sample velocity (rfft), divided by the
    gain of the difference, ``(2 sin(pi f dt))**2``, is that of the positions without the
    leakage of a reach's net displacement; white sensor noise is flat in it. The noise
    floor is its median over the top of the band (0.6 to 0.9 of Nyquist). A column whose
    noise (the floor as a position std) is below `NEGLIGIBLE_NOISE` of its range is clean.
    Otherwise the movement's band ends at the highest frequency where the spectrum's
    running median over ~9 bins (blind to a lone spike) is above `FLOOR_MARGIN` times the
    floor; the column's cutoff is `SAFETY_FACTOR` times that, clamped to
    [`MIN_CUTOFF_HZ`, `MAX_NYQUIST_FRACTION` Nyquist]. The result is the highest cutoff of
    the noisy columns (no column's movement is smeared), None when every column is clean or
    the piece is too short (< 32 samples) to tell. The running median mirrors the spectrum
    at its ends (as the spectrum itself is mirrored at 0 and Nyquist), so a lone spike in
    the last bin does not count either.

    The floor is only that of the band below if the noise is white. Samples interpolated
    onto a grid that slides against the sensor's own clock are not: where the grid falls
    midway between stamps, interpolation averages two samples, a low-pass that lowers the
    noise at the top of the band. Jittered stamps whose median step is 0.1-0.2 % off the
    sensor's period (``bags/cartesian_demos``: the grid slides 7-16 ms over 8.5 s) thus get
    a floor below the noise of the band, the edge lands on noise at 20-43 Hz and the cutoff
    on the `MAX_NYQUIST_FRACTION` clamp. On the grid of `sensor_clock` (the native rate)
    they get 6.4 and 8.3 Hz.

    Parameters
    ----------
    values
        (N, K) positions (m, rad or quaternion components), sampled every ``dt`` s.
    dt
        sample period, s.

    Returns
    -------
    The cutoff, Hz, or None.

    """
    values = np.asarray(values, dtype=float).reshape(len(values), -1)
    n = values.shape[0] - 1
    if n < 32:
        return None
    nyquist = 0.5 / dt
    freqs = np.fft.rfftfreq(n, dt)
    gain = (2.0 * np.sin(np.pi * freqs * dt)) ** 2
    top = (freqs >= 0.6 * nyquist) & (freqs <= 0.9 * nyquist)
    if top.sum() < 4:
        return None
    width = max(3, min(9, n // 32)) | 1
    best = None
    for column in values.T:
        span = float(column.max() - column.min())
        power = np.abs(np.fft.rfft(np.diff(column))) ** 2
        power[1:] /= gain[1:]
        floor = float(np.median(power[top]))
        sigma = np.sqrt(floor / np.log(2.0) / n)
        if span <= 0.0 or sigma < NEGLIGIBLE_NOISE * span:
            continue
        smooth = median_filter(power, size=width, mode='mirror')
        above = np.flatnonzero(smooth[1:] > FLOOR_MARGIN * floor)
        edge = float(freqs[1 + above[-1]]) if above.size else 0.0
        cutoff = float(np.clip(SAFETY_FACTOR * edge, MIN_CUTOFF_HZ,
                               MAX_NYQUIST_FRACTION * nyquist))
        best = cutoff if best is None else max(best, cutoff)
    return best


def _resample(t, v, d, has_quats, dt, period, options, names, frame_id, on_clock=False
              ) -> Optional[Tuple[Trajectory, Optional[float]]]:
    if t.size < 2 or t.size < min(options.min_samples, 3):
        return None
    v = v.copy()
    if has_quats:
        v[:, d:] = rotations.continuous(v[:, d:] / np.linalg.norm(v[:, d:], axis=1)[:, None])
    if options.dt is None and _evenly_spaced(t):
        # Native rate and stamps already even within 1 % of a period (clock rounding, small
        # jitter): the samples are kept as recorded, on the even grid through their stamps.
        dt = period = (t[-1] - t[0]) / (t.size - 1)
        grid, values = t[0] + dt * np.arange(t.size), v
    elif on_clock:
        # Native rate on the sensor's clock (sensor_clock): the grid is its ticks, so every
        # grid point lies within the stamps' jitter of a recorded sample.
        period = dt
        grid = _clock_grid(t, dt)
        if grid.size < 2:
            return None
        read = _nearest_rows if options.interpolation == 'nearest' else _interp_rows
        values = read(t, v, grid)
    elif options.interpolation == 'nearest' and dt >= period:
        # A grid no finer than the recording: every grid point reads one recorded sample
        # (the grid is that of the linear case below after its downsampling).
        grid = _even_grid(t[0], t[-1], dt)
        values = _nearest_rows(t, v, grid)
        period = dt
    else:
        # Filter on a grid at least as fine as the raw data so that downsampling to dt comes
        # after the low-pass and does not alias sensor noise into the band we keep.
        grid = _even_grid(t[0], t[-1], min(dt, period))
        if grid.size < 2:
            return None
        values = _interp_rows(t, v, grid)
    fine_dt = min(dt, period)
    cutoff = options.cutoff_hz
    if cutoff == AUTO:
        cutoff = auto_cutoff(values, fine_dt)
    if cutoff is not None and grid.size > 1:
        values = _lowpass(values, fine_dt, cutoff, options.filter_order)
    if not np.isclose(fine_dt, dt, rtol=1e-9, atol=0.0):
        out_grid = _even_grid(t[0], t[-1], dt)
        values = _interp_rows(grid, values, out_grid)
        grid = out_grid
    if grid.size < options.min_samples:
        return None
    quats = values[:, d:] if has_quats else None
    return Trajectory.from_positions(grid, values[:, :d], quats, names, frame_id), cutoff


def clean(times: np.ndarray, positions: np.ndarray, orientations: Optional[np.ndarray] = None,
          names: Sequence[str] = (), frame_id: str = '',
          options: CleaningOptions = CleaningOptions()) -> Tuple[Trajectory, CleaningReport]:
    """
    `clean_pieces` for a stream that must be one piece: an evenly sampled `Trajectory`.

    Raises
    ------
    ValueError
        As `clean_pieces`, and when the stream has a time jump or a gap (one sentence
        naming the first).

    """
    pieces, report = clean_pieces(times, positions, orientations, names, frame_id, options)
    if report.time_jumps:
        raise ValueError(f'{report.time_jumps[0].describe()}; more than '
                         f'max_backward_s={options.max_backward_s:g} s')
    if report.gaps or len(pieces) != 1:
        g = report.gaps[0]
        raise ValueError(f'the stream has a gap of {g.duration:.6g} s from t={g.start_time:.6g} '
                         f's to t={g.end_time:.6g} s (more than max_gap={report.max_gap:.3g} s)')
    return pieces[0], report


# ------------------------------------------------------------------------------ segmenting


def dtw_path(a: np.ndarray, b: np.ndarray) -> Tuple[np.ndarray, np.ndarray]:
    """
    Dynamic-time-warping path between sequences a (N, D) and b (M, D).

    Returns index arrays (i, j) of equal length, from (0, 0) to (N-1, M-1), monotone, with
    minimal summed Euclidean distance. O(N M) time and memory.
    """
    a = np.asarray(a, dtype=float).reshape(len(a), -1)
    b = np.asarray(b, dtype=float).reshape(len(b), -1)
    sq = (a * a).sum(1)[:, None] + (b * b).sum(1)[None, :] - 2.0 * a @ b.T
    cost = np.sqrt(np.maximum(sq, 0.0))
    n, m = cost.shape
    acc = np.empty((n, m))
    acc[0] = np.cumsum(cost[0])
    for i in range(1, n):
        # D[i,j] = c[i,j] + min(D[i-1,j-1], D[i-1,j], D[i,j-1]) unrolled along the row:
        # D[i,j] = S_j + min_{k<=j}(m_k - S_{k-1}) with S the row's cumulative cost.
        above = np.minimum(acc[i - 1], np.concatenate([[np.inf], acc[i - 1, :-1]]))
        s = np.cumsum(cost[i])
        acc[i] = s + np.minimum.accumulate(above - np.concatenate([[0.0], s[:-1]]))
    i, j = n - 1, m - 1
    path = [(i, j)]
    while i > 0 or j > 0:
        if i == 0:
            j -= 1
        elif j == 0:
            i -= 1
        else:
            step = int(np.argmin((acc[i - 1, j - 1], acc[i - 1, j], acc[i, j - 1])))
            i, j = (i - 1, j - 1) if step == 0 else (i - 1, j) if step == 1 else (i, j - 1)
        path.append((i, j))
    idx = np.array(path[::-1])
    return idx[:, 0], idx[:, 1]


def _normalize_range(x: np.ndarray) -> np.ndarray:
    # Min-max rather than mean/std: the mean of a demonstration depends on its timing (how
    # long it lingers near the start), which is exactly what DTW is to find out.
    lo, hi = x.min(axis=0), x.max(axis=0)
    return (x - lo) / np.where(hi - lo > 1e-12, hi - lo, 1.0)


def align(trajectories: Sequence[Trajectory], reference: int = 0) -> List[Trajectory]:
    """
    Warp every demonstration onto the time base of ``trajectories[reference]`` by DTW.

    Each dimension is scaled to [0, 1] per demonstration before matching, so demonstrations
    with different start and goal (parametric DMPs) still match by shape. Positions are
    then re-sampled at the matched instants and differentiated on the reference's times.

    Raises
    ------
    ValueError
        If the list is empty, ``reference`` is out of range or dimensions differ.

    """
    if not trajectories:
        raise ValueError('align needs at least one trajectory')
    if not 0 <= reference < len(trajectories):
        raise ValueError(f'reference={reference} out of range for {len(trajectories)} '
                         'trajectories')
    ref = trajectories[reference]
    out = []
    for k, traj in enumerate(trajectories):
        if traj.n_dims != ref.n_dims:
            raise ValueError(f'trajectory {k} has {traj.n_dims} dimensions, reference has '
                             f'{ref.n_dims}')
        if k == reference:
            out.append(traj)
            continue
        i, j = dtw_path(_normalize_range(ref.positions),
                        _normalize_range(traj.positions))
        # Mean matched sample of traj for every reference sample, as a fractional index.
        where = np.bincount(i, weights=j, minlength=ref.n_samples) / np.bincount(
            i, minlength=ref.n_samples)
        index = np.arange(traj.n_samples, dtype=float)
        positions = _interp_rows(index, traj.positions, where)
        quats = None
        if traj.orientations is not None:
            quats = _interp_rows(index, rotations.continuous(traj.orientations), where)
        out.append(Trajectory.from_positions(ref.times, positions, quats, traj.names,
                                             traj.frame_id))
    return out
