"""Integrating the spring-damper of a DMP, vectorized over samples, dimensions and time.

The transformation system is linear and time-invariant in its state x = (y, z):

    dx/dt = A x + b u(t),   A = [[0, 1/tau], [-k/tau, -d/tau]],   b = [0, 1/tau],

driven by u(t) = k g_hat(t) + v(t) f(s(t)), which does not depend on x. Its solution over an
even time grid is therefore a discrete convolution of the input with powers of the one-step
transition matrix, and those powers have a closed form for a 2x2 matrix. This module
computes whole rollouts that way (FFT convolution, no Python loop over time or samples) and
single steps for online use, for two integrators:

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
    disc = discretize(tau, k, d, h, integrator)
    lead = np.broadcast_shapes(disc.phi.shape[:-2], inputs.shape[:-2] + inputs.shape[-1:])
    u = np.swapaxes(np.broadcast_to(inputs, lead[:-1] + (n, lead[-1])), -1, -2)  # (..., D, n)
    p00, p01, p10, p11 = matrix_powers(np.broadcast_to(disc.phi, lead + (2, 2)), n)
    g0 = np.broadcast_to(disc.g0, lead + (2,))[..., None, :]
    g1 = np.broadcast_to(disc.g1, lead + (2,))[..., None, :]
    y0 = np.broadcast_to(np.asarray(y0, dtype=float), lead)[..., None]
    z0 = np.broadcast_to(np.asarray(z0, dtype=float), lead)[..., None]
    # x[n] = P[n] x0 + sum_{j<n} P[n-1-j] (g0 u[j] + g1 u[j+1]) = P[n] x0 + (K * u)[n] - c1[n] u[0]
    # with c0[m] = P[m] g0, c1[m] = P[m] g1 and K[m] = c0[m-1] + c1[m]: one causal convolution.
    c1y = p00 * g1[..., 0] + p01 * g1[..., 1]
    c1z = p10 * g1[..., 0] + p11 * g1[..., 1]
    ky = c1y.copy()
    kz = c1z.copy()
    ky[..., 1:] += p00[..., :-1] * g0[..., 0] + p01[..., :-1] * g0[..., 1]
    kz[..., 1:] += p10[..., :-1] * g0[..., 0] + p11[..., :-1] * g0[..., 1]
    size = sp_fft.next_fast_len(2 * n - 1, real=True)
    u_hat = sp_fft.rfft(u, size, axis=-1)
    conv_y = sp_fft.irfft(sp_fft.rfft(ky, size, axis=-1) * u_hat, size, axis=-1)[..., :n]
    conv_z = sp_fft.irfft(sp_fft.rfft(kz, size, axis=-1) * u_hat, size, axis=-1)[..., :n]
    u_first = u[..., :1]
    y = p00 * y0 + p01 * z0 + conv_y - c1y * u_first
    z = p10 * y0 + p11 * z0 + conv_z - c1z * u_first
    # x[0] = x0 exactly (the formula above holds it only up to FFT rounding).
    y[..., 0] = y0[..., 0]
    z[..., 0] = z0[..., 0]
    return np.swapaxes(y, -1, -2), np.swapaxes(z, -1, -2)
