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

"""Integrating the spring-damper of a DMP, vectorized over samples, dimensions and time.

The transformation system is linear and time-invariant in its state x = (y, z):

    dx/dt = A x + b u(t),   A = [[0, 1/tau], [-k/tau, -d/tau]],   b = [0, 1/tau],

driven by u(t) = k g_hat(t) + v(t) f(s(t)), which does not depend on x. Its solution over an
even time grid is therefore a discrete convolution of the input with powers of the one-step
transition matrix. All powers of a 2x2 matrix P are alpha_m I + beta_m (P - tr(P)/2 I)
(``transition_sequence``, built by doubling), so a whole rollout is two scalar sequences and
an FFT convolution: no Python loop over time or samples. ``simulate`` does this for any batch
shape; ``spring_damper_grid.SpringDamperGrid`` is the optimizer's variant for one fixed grid
called many times (time-last layout, closed-form discretization). Two integrators:

- ``Integrator.EXACT``: the exact transition for an input that is linear between samples
  (first-order hold): x[n+1] = Phi x[n] + G0 u[n] + G1 u[n+1].
- ``Integrator.EULER``: explicit Euler, x[n+1] = x[n] + h (A x[n] + b u[n]), which is what the
  authors' evaluation code does; offered to reproduce their figures.
"""
from __future__ import annotations

from dataclasses import dataclass
import enum

import numpy as np
from scipy import fft as sp_fft


class Integrator(enum.Enum):
    """How the spring-damper is advanced between grid points."""

    EXACT = 'exact'
    EULER = 'euler'


@dataclass(frozen=True)
class Discretization:
    """One-step map x[n+1] = phi @ x[n] + g0 * u[n] + g1 * u[n+1] for a step h.

    Arrays broadcast over the parameters' leading shape (...): ``phi`` (..., 2, 2),
    ``g0`` and ``g1`` (..., 2).
    """

    phi: np.ndarray
    g0: np.ndarray
    g1: np.ndarray


def _modal_terms(sigma, q2, t):
    """alpha(t), beta(t) with exp(A t) = alpha I + beta (A - sigma I).

    sigma = tr(A)/2 and q2 = sigma^2 - det(A) broadcast against t. Handles over-, under- and
    critically damped systems without cancellation or overflow (all exponents are <= 0 for
    a stable A).
    """
    sigma, q2, t = np.broadcast_arrays(sigma, q2, t)
    tiny = np.abs(q2) * t * t < 1e-8
    over = (q2 > 0) & ~tiny
    under = (q2 < 0) & ~tiny
    q = np.sqrt(np.where(over, q2, 1.0))
    omega = np.sqrt(np.where(under, -q2, 1.0))
    e_sigma = np.exp(sigma * t)
    e_plus = np.exp((sigma + q) * t)
    e_minus = np.exp((sigma - q) * t)
    alpha = np.where(over, 0.5 * (e_plus + e_minus),
                     np.where(under, e_sigma * np.cos(omega * t),
                              e_sigma * (1.0 + 0.5 * q2 * t * t)))
    beta = np.where(over, 0.5 * (e_plus - e_minus) / q,
                    np.where(under, e_sigma * np.sin(omega * t) / omega,
                             e_sigma * t * (1.0 + q2 * t * t / 6.0)))
    return alpha, beta


def _system_matrices(tau, spring_constant, damping):
    k = np.asarray(spring_constant, dtype=float)
    d = np.asarray(damping, dtype=float)
    zeros = np.zeros_like(k + d)
    a = np.stack([np.stack([zeros, zeros + 1.0 / tau], -1),
                  np.stack([-k / tau + zeros, -d / tau + zeros], -1)], -2)
    sigma = -d / (2.0 * tau) + zeros
    q2 = (d * d / 4.0 - k) / (tau * tau) + zeros
    return a, sigma, q2


def matrix_powers(phi: np.ndarray, n: int):
    """Entries of P[m] = phi^m, m = 0..n-1, of 2x2 matrices phi (..., 2, 2).

    Returns four arrays (p00, p01, p10, p11), each (..., n). Built by doubling
    (P[2^j : 2^(j+1)] = P[0 : 2^j] phi^(2^j)): log2(n) vectorized steps, with the 2x2 products
    written out on contiguous arrays, which is far cheaper than matmul on many tiny matrices.
    """
    phi = np.asarray(phi, dtype=float)
    shape = phi.shape[:-2] + (n,)
    p = [np.empty(shape) for _ in range(4)]
    p[0][..., 0] = 1.0
    p[1][..., 0] = 0.0
    p[2][..., 0] = 0.0
    p[3][..., 0] = 1.0
    q00, q01, q10, q11 = (phi[..., i, j, None] for i, j in ((0, 0), (0, 1), (1, 0), (1, 1)))
    filled = 1
    while filled < n:
        count = min(filled, n - filled)
        l00, l01, l10, l11 = (a[..., :count] for a in p)
        dst = slice(filled, filled + count)
        p[0][..., dst] = l00 * q00 + l01 * q10
        p[1][..., dst] = l00 * q01 + l01 * q11
        p[2][..., dst] = l10 * q00 + l11 * q10
        p[3][..., dst] = l10 * q01 + l11 * q11
        filled += count
        q00, q01, q10, q11 = (q00 * q00 + q01 * q10, q00 * q01 + q01 * q11,
                              q10 * q00 + q11 * q10, q10 * q01 + q11 * q11)
    return tuple(p)


def discretize(tau, spring_constant, damping, h, integrator: Integrator) -> Discretization:
    """The one-step map of the spring-damper for a step ``h`` (s).

    Raises
    ------
    ValueError
        If ``h`` is not positive, or a spring constant is not positive (A must be invertible
        for the exact first-order-hold input terms).
    """
    if not h > 0.0:
        raise ValueError(f'step h must be positive, got {h!r}')
    a, sigma, q2 = _system_matrices(tau, spring_constant, damping)
    k = np.broadcast_to(np.asarray(spring_constant, dtype=float), sigma.shape)
    b = np.zeros(sigma.shape + (2,))
    b[..., 1] = 1.0 / tau
    if integrator is Integrator.EULER:
        phi = np.eye(2) + h * a
        return Discretization(phi, h * b, np.zeros_like(b))
    if np.any(k <= 0.0):
        raise ValueError('spring_constant must be positive')
    alpha, beta = _modal_terms(sigma, q2, h)
    eye = np.eye(2)
    phi = alpha[..., None, None] * eye + beta[..., None, None] * (a - sigma[..., None, None] * eye)
    a_inv = np.linalg.inv(a)
    phi1 = a_inv @ (phi - eye)                      # int_0^h exp(A s) ds
    phi_t = a_inv @ (phi - phi1 / h)                # int_0^h exp(A s) s/h ds
    g0 = (phi_t @ b[..., None])[..., 0]
    g1 = ((phi1 - phi_t) @ b[..., None])[..., 0]
    return Discretization(phi, g0, g1)


def is_even_grid(times: np.ndarray, rtol: float = 1e-6) -> bool:
    """True when ``times`` is evenly spaced (relative tolerance on the steps)."""
    steps = np.diff(times)
    return bool(np.all(np.abs(steps - steps.mean()) <= rtol * steps.mean()))


def transition_sequence(sigma, q, count: int):
    """alpha_m, beta_m (m = 0..count-1) with P^m = alpha_m I + beta_m (P - sigma I).

    For a 2x2 matrix P with sigma = tr(P)/2, N = P - sigma I satisfies N^2 = q I with
    q = ((p00 - p11)/2)^2 + p01 p10, so its powers stay in the span of I and N and compose as
    (a I + b N)(a' I + b' N) = (a a' + q b b') I + (a b' + b a') N. Built by doubling (about
    log2(count) vectorized steps). This basis (cosh/sinh-like, or cos/sin-like for a complex
    pair) keeps every product well conditioned in every damping regime, including critical
    damping (beta_m is the U_m of Cayley-Hamilton, P^m = U_m P - det U_{m-1} I, whose own
    doubling formula loses digits).

    Shapes: sigma, q (...) -> two arrays (..., count), time last.
    """
    seq = _pair_sequence(sigma, q, count)
    return seq[..., 0], seq[..., 1]


def _pair_sequence(sigma, q, count: int) -> np.ndarray:
    """(alpha_m, beta_m) of ``transition_sequence`` as one (..., count, 2) array."""
    sigma = np.asarray(sigma, dtype=float)
    q = np.asarray(q, dtype=float)
    lead = np.broadcast(sigma, q).shape
    eps2 = q / (sigma * sigma)
    # (ndarray methods, not np.all: this runs for every rollout batch of the optimizer)
    if count > 2 and (np.abs(eps2) < 1e-7 / (count * count)).all() and (sigma > 0.0).all():
        # (Near-)critical damping, e.g. d = 2 sqrt(k): repeated eigenvalue sigma, and
        # alpha_m = sigma^m (1 + m (m-1) eps^2 / 2),
        # beta_m = m sigma^(m-1) (1 + (m-1) (m-2) eps^2 / 6),
        # exact to O((m eps)^4) < 1e-15 relative: a few array operations, no doubling.
        m = np.arange(count, dtype=float)
        e2 = eps2[..., None]
        power = np.exp(np.log(sigma)[..., None] * (m - 1.0))
        seq = np.empty(lead + (count, 2))
        seq[..., 1] = power * m * (1.0 + ((m - 1.0) * (m - 2.0) / 6.0) * e2)
        seq[..., 0] = power * sigma[..., None] * (1.0 + (m * (m - 1.0) / 2.0) * e2)
        return seq
    # Row vectors (alpha_m, beta_m) of P^(c+m) = (alpha_m, beta_m) C_c, C_c = [[a_c, b_c],
    # [q b_c, a_c]]: one small batched matmul per doubling step, written straight into the
    # sequence. Time before the (alpha, beta) pair keeps every block read and written
    # contiguous, which matmul needs to be quick on these tiny matrices.
    seq = np.empty(lead + (count, 2))
    seq[..., 0, 0] = 1.0
    seq[..., 0, 1] = 0.0
    if count == 1:
        return seq
    # P^1 = (sigma, 1) and P^2 = (sigma^2 + q, 2 sigma) written out; the doubling starts at
    # P^(2+m) = P^m P^2 (two matmuls and a squaring fewer than from P^1).
    seq[..., 1, 0] = sigma
    seq[..., 1, 1] = 1.0
    a2 = sigma * sigma + q
    b2 = 2.0 * sigma
    step = np.empty(lead + (2, 2))
    step[..., 0, 0] = a2
    step[..., 0, 1] = b2
    step[..., 1, 0] = q * b2
    step[..., 1, 1] = a2
    filled = 2
    while filled < count:
        new = min(filled, count - filled)
        np.matmul(seq[..., :new, :], step, out=seq[..., filled:filled + new, :])
        filled += new
        if filled < count:
            step = step @ step
    return seq


def _sigma_q(phi):
    """sigma = tr/2 and q with (phi - sigma I)^2 = q I, for phi (..., 2, 2)."""
    half_diff = 0.5 * (phi[..., 0, 0] - phi[..., 1, 1])
    sigma = 0.5 * (phi[..., 0, 0] + phi[..., 1, 1])
    return sigma, half_diff * half_diff + phi[..., 0, 1] * phi[..., 1, 0]


def _powers_from_sequence(phi, alpha, beta, axis: int):
    """Entries p00, p01, p10, p11 of phi^m = alpha_m I + beta_m (phi - sigma I)."""
    half_diff = np.expand_dims(0.5 * (phi[..., 0, 0] - phi[..., 1, 1]), axis)
    b_half = beta * half_diff
    return (alpha + b_half, beta * np.expand_dims(phi[..., 0, 1], axis),
            beta * np.expand_dims(phi[..., 1, 0], axis), alpha - b_half)


def _fir_response(p00, p01, p10, p11, g0, g1, inputs, n, size, axis, velocities=True):
    """x[n] = (K * u)[n] - c1[n] u[0], K[m] = c1[m] + c0[m-1], c_i[m] = P^m g_i (FOH)."""
    g0 = [np.expand_dims(g0[..., i], axis) for i in (0, 1)]
    g1 = [np.expand_dims(g1[..., i], axis) for i in (0, 1)]
    rows = ((p00, p01),) + (((p10, p11),) if velocities else ())
    u_hat = sp_fft.rfft(inputs, size, axis=axis)
    u_first = np.take(inputs, [0], axis=axis)
    out = []
    for pa, pb in rows:
        c1 = pa * g1[0] + pb * g1[1]
        kernel = np.array(c1)
        c0 = pa * g0[0] + pb * g0[1]
        _shifted_add(kernel, c0, axis)
        full = sp_fft.irfft(sp_fft.rfft(kernel, size, axis=axis) * u_hat, size, axis=axis)
        response = np.moveaxis(full, axis, 0)[:n] - np.moveaxis(c1 * u_first, axis, 0)
        response[0] = 0.0     # x[0] = 0 exactly (the FFT leaves rounding noise)
        out.append(np.moveaxis(response, 0, axis))
    return out[0], (out[1] if velocities else None)


def _shifted_add(kernel, c0, axis):
    """kernel[m] += c0[m-1] along ``axis`` (in place)."""
    dst = np.moveaxis(kernel, axis, 0)
    dst[1:] += np.moveaxis(c0, axis, 0)[:-1]


def simulate(tau, spring_constant, damping, y0, z0, inputs, h, integrator: Integrator):
    """Positions and scaled velocities of the spring-damper on an even grid.

    Parameters
    ----------
    tau : float, s
    spring_constant, damping : (..., D) arrays (k and d of tau dz/dt = k (g - y) - d z + f)
    y0, z0 : (..., D) initial state at the first grid point
    inputs : (..., N, D) array, u = k g_hat + v f at each grid point
    h : float, grid step (s)
    integrator : Integrator

    Returns
    -------
    y, z : (..., N, D) arrays
    """
    inputs = np.asarray(inputs, dtype=float)
    n = inputs.shape[-2]
    k = np.asarray(spring_constant, dtype=float)
    d = np.asarray(damping, dtype=float)
    lead = np.broadcast_shapes(k.shape, d.shape, inputs.shape[:-2] + inputs.shape[-1:])
    disc = discretize(tau, np.broadcast_to(k, lead), np.broadcast_to(d, lead), h, integrator)
    phi = disc.phi
    u = np.broadcast_to(inputs, lead[:-1] + (n, lead[-1]))
    alpha, beta = transition_sequence(*_sigma_q(phi), n)
    p00, p01, p10, p11 = _powers_from_sequence(phi, np.swapaxes(alpha, -1, -2),
                                               np.swapaxes(beta, -1, -2), -2)
    size = 1 << int(np.ceil(np.log2(2 * n - 1)))
    y, z = _fir_response(p00, p01, p10, p11, disc.g0, disc.g1, u, n, size, -2)
    y0 = np.broadcast_to(np.asarray(y0, dtype=float), lead)[..., None, :]
    z0 = np.broadcast_to(np.asarray(z0, dtype=float), lead)[..., None, :]
    return p00 * y0 + p01 * z0 + y, p10 * y0 + p11 * z0 + z
