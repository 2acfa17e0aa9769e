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
Fast repeated integration of the spring-damper on one fixed grid (the optimizer's rollouts).

``SpringDamperGrid`` holds what is fixed for an optimization (tau, step, length, integrator,
zero-padded FFT buffers, gather indices) and integrates batches of parameter sets from
rest: ``simulate`` on the whole grid (one FFT convolution per batch, as
``integration.simulate`` but time-last, with reused buffers), ``tail_positions`` only after
a given index (the forcing-target cost needs the positions only over the extension past
tau), which needs no FFT at all. The discretization is the package's one
(``integration.first_order_hold``, the entries ``integration.discretize`` stacks; the Euler
map I + h A written in its (sigma, q) form).

A special path kept because it pays: the optimization that ``bench/bench_optimize.py`` times
(25 updates of 11 rollouts) spends most of its time in these rollouts. For its case (11
parameter sets, 3 dimensions, 125 steps) one batch takes 530 us through
``integration.simulate``, 270 us through ``simulate`` here and 150 us through
``tail_positions`` (the forcing-target cost's path), measured when the discretizations
were unified (issue 10); the results agree to 2e-18.
"""
from __future__ import annotations

from dmp_glde_ros.core.dynamics.integration import (first_order_hold, Integrator, transition_pairs,
                                                    transition_sequence)
import numpy as np
from scipy import fft as sp_fft

__all__ = ['SpringDamperGrid']


class SpringDamperGrid:
    """
    Fast repeated integration of the spring-damper from rest at 0 on one fixed grid.

    For the optimizer: the grid (tau, step, length) and the integrator are fixed, the
    parameters and inputs change per call. Parameters (..., D) with inputs (..., D, N):
    time is the LAST axis here, which keeps the FFTs contiguous.

    Parameters
    ----------
    tau : s
    h : grid step, s
    n : number of grid points
    integrator : Integrator

    """

    def __init__(self, tau: float, h: float, n: int, integrator: Integrator) -> None:
        if not h > 0.0:
            raise ValueError(f'step h must be positive, got {h!r}')
        if int(n) != n or n < 2:
            raise ValueError(f'the grid needs at least 2 points, got {n!r}')
        self.tau = float(tau)
        self.h = float(h)
        self.n = int(n)
        self.integrator = Integrator(integrator)
        # A power of two: pocketfft is markedly faster there than at other 'fast' lengths.
        self._size = 1 << int(np.ceil(np.log2(2 * self.n + 1)))
        self._buffers = {}       # zero-padded FFT buffers per batch shape (tails stay 0)
        self._toeplitz = {}      # gather indices of tail_positions' short convolution

    def simulate(self, spring_constant, damping, inputs, velocities: bool = True):
        """
        Y and z (z = tau dy/dt) from y = z = 0, each (..., D, N); z is None if not asked.

        inputs : (..., D, N), u = k g_hat + v f in tau dz/dt = u - k y - d z.
        """
        k = np.asarray(spring_constant, dtype=float)
        d = np.asarray(damping, dtype=float)
        n, r = self.n, self.h / self.tau
        inputs = np.asarray(inputs, dtype=float)
        if self.integrator is Integrator.EULER:
            # Phi = I + h A; y[j+1] = sum_{i<=j} (Phi^(j-i))_01 h/tau u[i], (Phi^m)_01 = U_m h/tau.
            _, beta = transition_sequence(1.0 - 0.5 * r * d, (r * r) * (0.25 * d * d - k), n)
            (full,) = self._convolve([beta], inputs)
            y = np.empty(full.shape[:-1] + (n + 1,))
            y[..., 1:] = full[..., :n]
            y *= r * r
            y[..., :2] = 0.0      # exact values at rest (the FFT leaves rounding noise)
            if not velocities:
                return y[..., :n], None
            return y[..., :n], (y[..., 1:] - y[..., :n]) * (1.0 / r)
        # Exact (first-order hold): x[j+1] = Phi x[j] + g0 u[j] + g1 u[j+1], so
        # x[j] = (K * u)[j] - c1[j] u[0] with c1[m] = Phi^m g1 and K[0] = g1,
        # K[m] = Phi^m g1 + Phi^(m-1) g0 = Phi^(m-1) w (m >= 1), w = Phi g1 + g0.
        phi00, phi01, phi10, phi11, g0, g1 = first_order_hold(self.tau, k, d, self.h)
        sigma = 0.5 * (phi00 + phi11)
        half = 0.5 * (phi00 - phi11)
        alpha, beta = transition_sequence(sigma, half * half + phi01 * phi10, n)
        w = (phi00 * g1[0] + phi01 * g1[1] + g0[0], phi10 * g1[0] + phi11 * g1[1] + g0[1])
        # Row y of Phi^m v = alpha_m v_y + beta_m (half v_y + phi01 v_z); row z likewise:
        # (first value, alpha and beta coefficients of c1, of K[1:]) per row.
        rows = [(g1[0], g1[0] * half + g1[1] * phi01, w[0], w[0] * half + w[1] * phi01)]
        if velocities:
            rows.append((g1[1], g1[0] * phi10 - g1[1] * half,
                         w[1], w[0] * phi10 - w[1] * half))
        buffer = self._buffer(len(rows) + 1, inputs.shape[:-1])
        for i, (first, _, a_w, b_w) in enumerate(rows):
            kernel = buffer[i, ..., 1:n]
            np.multiply(alpha[..., :n - 1], a_w[..., None], out=kernel)
            kernel += beta[..., :n - 1] * b_w[..., None]
            buffer[i, ..., 0] = first
        buffer[-1, ..., :n] = inputs
        u_first = inputs[..., 0]
        out = []
        for (a_1, b_1, _, _), full in zip(rows, self._transform(buffer)):
            x = alpha * (a_1 * u_first)[..., None]
            x += beta * (b_1 * u_first)[..., None]
            np.subtract(full[..., :n], x, out=x)
            x[..., 0] = 0.0       # exact value at rest (the FFT leaves rounding noise)
            out.append(x)
        return out[0], (out[1] if velocities else None)

    def tail_positions(self, spring_constant, damping, inputs, start: int) -> np.ndarray:
        """
        y[start:] from y = z = 0 (EXACT integrator), (..., D, N - start), without an FFT.

        For costs that need the positions only after ``start`` (the goal term over the
        extension): the state at ``start`` is one dot product of the kernel with the
        reversed input, x[s] = sum_l K[l] u[s - l] - c1[s] u[0], and from there
        y[s + m] = (Phi^m x[s])_y + (K * v)[m] - c1[m] v[0] with v = u[s:], a short
        convolution done as a product with Toeplitz windows of v. Same notation as
        ``simulate``; spring_constant and damping (..., D) must have the batch shape of
        ``inputs`` (..., D, N).

        Raises
        ------
        ValueError
            If the integrator is not EXACT or ``start`` is not in [0, N).

        """
        if self.integrator is not Integrator.EXACT:
            raise ValueError('tail_positions needs the EXACT integrator')
        n = self.n
        start = int(start)
        if not 0 <= start < n:
            raise ValueError(f'start must be in [0, {n}), got {start}')
        tail = n - start
        k = np.asarray(spring_constant, dtype=float)
        d = np.asarray(damping, dtype=float)
        inputs = np.asarray(inputs, dtype=float)
        phi00, phi01, phi10, phi11, g0, g1 = first_order_hold(self.tau, k, d, self.h)
        sigma = 0.5 * (phi00 + phi11)
        half = 0.5 * (phi00 - phi11)
        # (alpha_m, beta_m) pairs, m = 0..max(start, tail): Phi^m = alpha_m I + beta_m N with
        # N = Phi - sigma I, N^2 = q I.
        q = half * half + phi01 * phi10
        seq = transition_pairs(sigma, q, max(start, tail) + 1)
        lead = seq.shape[:-2]
        # K[0] = g1 and K[m] = Phi^(m-1) w (m >= 1), w = Phi g1 + g0; Phi^m v = alpha_m v +
        # beta_m N v with (N v)_y = half v_y + phi01 v_z.
        w_y = phi00 * g1[0] + phi01 * g1[1] + g0[0]
        nw_y = w_y * half + (phi10 * g1[0] + phi11 * g1[1] + g0[1]) * phi01
        n1_y = g1[0] * half + g1[1] * phi01
        # State at start, x[s] = g1 u[s] + sum_m Phi^m w u[s-1-m] - Phi^s g1 u[0], through
        # x_y and (N x)_y only (N commutes with Phi); the sum as one product of the reversed
        # input with the (alpha, beta) pairs.
        reversed_input = inputs[..., :start][..., ::-1]
        sums = np.matmul(reversed_input[..., None, :], seq[..., :start, :])[..., 0, :]
        u_first = inputs[..., 0]
        u_start = inputs[..., start]
        a_s, b_s = seq[..., start, 0], seq[..., start, 1]
        x_y = (w_y * sums[..., 0] + nw_y * sums[..., 1] + g1[0] * u_start
               - (a_s * g1[0] + b_s * n1_y) * u_first)
        nx_y = (nw_y * sums[..., 0] + q * w_y * sums[..., 1] + n1_y * u_start
                - (a_s * n1_y + b_s * q * g1[0]) * u_first)
        # y[s + m] = (K * v)[m] + (Phi^m x[s])_y - (Phi^m g1)_y v[0], v = u[s:]; the
        # convolution over Toeplitz windows of v, the rest one product with the pairs.
        pair = np.empty(lead + (2, 1))
        kernel = np.empty(lead + (tail, 1))
        kernel[..., 0, 0] = g1[0]
        if tail > 1:
            pair[..., 0, 0] = w_y
            pair[..., 1, 0] = nw_y
            np.matmul(seq[..., :tail - 1, :], pair, out=kernel[..., 1:, :])
        y = np.matmul(self._windows(inputs[..., start:], tail), kernel)
        pair[..., 0, 0] = x_y - g1[0] * u_start
        pair[..., 1, 0] = nx_y - n1_y * u_start
        y += np.matmul(seq[..., :tail, :], pair)
        return y[..., 0]

    def _windows(self, v: np.ndarray, length: int) -> np.ndarray:
        """W[..., m, j] = v[..., m - j] for j <= m, else 0: (..., length, length)."""
        index = self._toeplitz.get(length)
        if index is None:
            m, j = np.meshgrid(np.arange(length), np.arange(length), indexing='ij')
            # Index length (one past the end) points at an appended zero.
            index = self._toeplitz[length] = np.where(j <= m, m - j, length)
        padded = np.zeros(v.shape[:-1] + (length + 1,))
        padded[..., :length] = v
        return padded[..., index]

    def _buffer(self, count: int, lead: tuple) -> np.ndarray:
        """Return the zero-padded FFT buffer (count, *lead, size) for this batch shape (reused)."""
        shape = (count,) + tuple(lead) + (self._size,)
        buffer = self._buffers.get(shape)
        if buffer is None:
            buffer = self._buffers[shape] = np.zeros(shape)
        return buffer

    def _transform(self, buffer: np.ndarray):
        """
        Circular convolutions of buffer[:-1] (kernels) with buffer[-1] (signal), full length.

        One FFT call for all rows: at these sizes the per-call overhead, not the arithmetic,
        is what costs. The tails past n stay zero, so the first n values are causal
        convolutions.
        """
        spectra = sp_fft.rfft(buffer)
        products = spectra[:-1]
        products *= spectra[-1]
        return list(sp_fft.irfft(products, self._size))

    def _convolve(self, kernels, signal):
        """Causal convolutions of each kernel with ``signal`` (..., N), full FFT length."""
        buffer = self._buffer(len(kernels) + 1, signal.shape[:-1])
        n = self.n
        for i, kernel in enumerate(kernels):
            buffer[i, ..., :n] = kernel
        buffer[-1, ..., :n] = signal
        return self._transform(buffer)
