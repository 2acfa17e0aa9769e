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

1. `clean`: reject large backward time jumps, drop or reject non-finite samples, sort, drop
   duplicate stamps, resample to an even step, low-pass filter (Butterworth, zero-phase),
   differentiate. Returns the `Trajectory` and a `CleaningReport` saying what was dropped.
2. ``core.segmentation``: split at rest periods (speed below a threshold for a minimum
   time) or by explicit time windows, trimming the rest at both ends.
3. `align` (optional): dynamic time warping of several demonstrations onto one time base.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Sequence, Tuple

from dmp_glde_ros.core import rotations
from dmp_glde_ros.core.trajectory import Trajectory
from dmp_glde_ros.core.validation import check_positive
import numpy as np
from scipy.signal import butter, sosfiltfilt


@dataclass(frozen=True)
class CleaningOptions:
    """
    How `clean` treats a raw stream.

    Attributes
    ----------
    dt : output time step, s.
    cutoff_hz : low-pass cutoff, Hz; None disables filtering. Must be below 1/(2 dt).
    filter_order : Butterworth order (applied forward and backward, so the effective order
        doubles and the phase lag cancels).
    non_finite : ``'drop'`` NaN/inf samples (counted in the report) or ``'reject'`` them
        with a ValueError.
    max_backward_s : a time step backwards larger than this is an error (a clock jump or a
        concatenated recording); smaller ones (out-of-order delivery) are sorted, s.
    min_samples : fewest samples acceptable after dropping.

    """

    dt: float = 0.01
    cutoff_hz: Optional[float] = 10.0
    filter_order: int = 3
    non_finite: str = 'drop'
    max_backward_s: float = 0.1
    min_samples: int = 20

    def __post_init__(self) -> None:
        check_positive('dt', self.dt)
        if self.cutoff_hz is not None:
            check_positive('cutoff_hz', self.cutoff_hz)
            if self.cutoff_hz >= 0.5 / self.dt:
                raise ValueError(f'cutoff_hz={self.cutoff_hz!r} must be below the Nyquist '
                                 f'frequency 1/(2 dt) = {0.5 / self.dt:g} Hz')
        if int(self.filter_order) != self.filter_order or not 1 <= self.filter_order <= 8:
            raise ValueError(f'filter_order must be an integer 1..8, got {self.filter_order!r}')
        if self.non_finite not in ('drop', 'reject'):
            raise ValueError(f"non_finite must be 'drop' or 'reject', got {self.non_finite!r}")
        if not (self.max_backward_s >= 0.0):
            raise ValueError(f'max_backward_s must be >= 0, got {self.max_backward_s!r}')
        if int(self.min_samples) != self.min_samples or self.min_samples < 3:
            raise ValueError(f'min_samples must be an integer >= 3, got {self.min_samples!r}')


@dataclass(frozen=True)
class CleaningReport:
    """What `clean` did to a stream (counts are of input samples)."""

    n_input: int
    n_non_finite: int
    n_out_of_order: int
    n_duplicates: int
    n_output: int
    max_gap_s: float
    dt: float
    cutoff_hz: Optional[float]

    def summary(self) -> str:
        """One line for logs and service replies."""
        cutoff = 'off' if self.cutoff_hz is None else f'{self.cutoff_hz:g} Hz'
        return (f'{self.n_input} samples in, {self.n_non_finite} non-finite and '
                f'{self.n_duplicates} duplicate stamps dropped, {self.n_out_of_order} '
                f'reordered, largest gap {self.max_gap_s:.3g} s; {self.n_output} out at '
                f'dt={self.dt:g} s, low-pass {cutoff}')


def _interp_rows(times: np.ndarray, values: np.ndarray, grid: np.ndarray) -> np.ndarray:
    """Linear interpolation of every column of values (N, K) at grid (M,) inside times."""
    idx = np.clip(np.searchsorted(times, grid, side='right') - 1, 0, times.size - 2)
    w = ((grid - times[idx]) / (times[idx + 1] - times[idx]))[:, None]
    return values[idx] * (1.0 - w) + values[idx + 1] * w


def _even_grid(t0: float, t1: float, dt: float) -> np.ndarray:
    # Integer steps times dt, not float arange (which may overshoot t1 by rounding).
    n = int(np.floor((t1 - t0) / dt + 1e-9)) + 1
    return t0 + dt * np.arange(n)


def _lowpass(values: np.ndarray, dt: float, cutoff_hz: float, order: int) -> np.ndarray:
    sos = butter(order, cutoff_hz, fs=1.0 / dt, output='sos')
    padlen = min(3 * (2 * len(sos) + 1), values.shape[0] - 1)
    return sosfiltfilt(sos, values, axis=0, padlen=padlen)


def clean(times: np.ndarray, positions: np.ndarray, orientations: Optional[np.ndarray] = None,
          names: Sequence[str] = (), frame_id: str = '',
          options: CleaningOptions = CleaningOptions()) -> Tuple[Trajectory, CleaningReport]:
    """
    Turn a raw recorded stream into an evenly sampled, filtered `Trajectory`.

    Parameters
    ----------
    times
        (N,) s, in arrival order (may be unsorted, with duplicates).
    positions
        (N, D) m or rad.
    orientations
        (N, 4) quaternions x y z w, or None; resampled and filtered per
        component after making them sign-continuous, then renormalized.
    names, frame_id
        passed to the `Trajectory`.
    options
        see `CleaningOptions`.

    Raises
    ------
    ValueError
        On mismatched shapes, non-finite samples with ``non_finite='reject'``, a backward
        time jump beyond ``max_backward_s``, or fewer than ``min_samples`` usable samples.

    """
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
    data = np.hstack(cols)

    finite = np.isfinite(times) & np.all(np.isfinite(data), axis=1)
    if orientations is not None:  # a zero quaternion is no orientation: unusable like NaN
        finite &= np.linalg.norm(np.nan_to_num(orientations), axis=1) >= 1e-9
    n_non_finite = int(n_input - finite.sum())
    if n_non_finite and options.non_finite == 'reject':
        first = int(np.argmin(finite))
        raise ValueError(f'{n_non_finite} of {n_input} samples contain NaN or inf'
                         f'{" or a zero quaternion" if orientations is not None else ""} '
                         f'(first at sample {first})')
    times, data = times[finite], data[finite]

    if times.size >= 2:
        behind = np.maximum.accumulate(times) - times
        worst = int(np.argmax(behind))
        if behind[worst] > options.max_backward_s:
            raise ValueError(
                f'time goes backwards by {behind[worst]:.6g} s at sample {worst} '
                f'(t={times[worst]:.9g} s after t={times[worst] + behind[worst]:.9g} s); '
                f'more than max_backward_s={options.max_backward_s:g} s')
        n_out_of_order = int(np.sum(np.diff(times) < 0.0))
    else:
        n_out_of_order = 0
    order = np.argsort(times, kind='stable')
    times, data = times[order], data[order]
    keep = np.concatenate([[True], np.diff(times) > 0.0])
    n_duplicates = int(times.size - keep.sum())
    times, data = times[keep], data[keep]
    if times.size < options.min_samples:
        raise ValueError(f'too few samples: {times.size} usable of {n_input} '
                         f'(need at least {options.min_samples})')

    d = positions.shape[1]
    if orientations is not None:
        data[:, d:] = rotations.continuous(data[:, d:]
                                           / np.linalg.norm(data[:, d:], axis=1)[:, None])
    steps = np.diff(times)
    # Filter on a grid at least as fine as the raw data so that downsampling to dt comes
    # after the low-pass and does not alias sensor noise into the band we keep.
    fine_dt = min(options.dt, float(np.median(steps)))
    grid = _even_grid(times[0], times[-1], fine_dt)
    values = _interp_rows(times, data, grid)
    if options.cutoff_hz is not None:
        if options.cutoff_hz >= 0.5 / fine_dt:
            raise ValueError(f'cutoff_hz={options.cutoff_hz:g} must be below the Nyquist '
                             f'frequency of the data, {0.5 / fine_dt:g} Hz')
        values = _lowpass(values, fine_dt, options.cutoff_hz, options.filter_order)
    if not np.isclose(fine_dt, options.dt, rtol=1e-9, atol=0.0):
        out_grid = _even_grid(times[0], times[-1], options.dt)
        values = _interp_rows(grid, values, out_grid)
        grid = out_grid
    if grid.size < options.min_samples:
        raise ValueError(f'too few samples: the recording lasts {times[-1] - times[0]:.3g} s, '
                         f'{grid.size} samples at dt={options.dt:g} s '
                         f'(need at least {options.min_samples})')
    quats = values[:, d:] if orientations is not None else None
    trajectory = Trajectory.from_positions(grid, values[:, :d], quats, names, frame_id)
    report = CleaningReport(n_input, n_non_finite, n_out_of_order, n_duplicates,
                            trajectory.n_samples, float(steps.max()), options.dt,
                            options.cutoff_hz)
    return trajectory, report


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
