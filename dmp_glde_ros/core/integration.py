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


def transition_sequence(trace, det, count: int, axis_last: bool = True) -> np.ndarray:
    """U_m, m = 0..count-1, of 2x2 matrices with given trace and determinant.

    By Cayley-Hamilton every power of such a matrix P is P^m = U_m P - det U_{m-1} I with
    U_m = (l1^m - l2^m) / (l1 - l2) over its eigenvalues l1, l2 (U_0 = 0, U_1 = 1): one
    sequence per matrix gives all four entries of all powers. Closed forms per case:
    complex pair rho^m sin(m theta) / omega, distinct real roots the difference quotient,
    (near-)repeated roots m sigma^(m-1) (1 + (m-1)(m-2) eps^2 / 6) with eps^2 = q / sigma^2.

    Shapes: trace, det (..., D) -> (..., count, D) (``axis_last``) or (..., D, count).
    """
    trace = np.asarray(trace, dtype=float)
    det = np.asarray(det, dtype=float)
    sigma = 0.5 * trace
    q = sigma * sigma - det
    if axis_last:
        m = np.arange(count, dtype=float)[:, None]
        sigma, q, det = sigma[..., None, :], q[..., None, :], det[..., None, :]
    else:
        m = np.arange(count, dtype=float)
        sigma, q, det = sigma[..., None], q[..., None], det[..., None]
    eps2 = q / np.where(sigma == 0.0, 1.0, sigma * sigma)
    near = np.abs(eps2) < 1e-8
    if np.all(near):
        return m * np.power(sigma, m - 1.0) * (1.0 + (m - 1.0) * (m - 2.0) * eps2 / 6.0)
    under = (q < 0.0) & ~near
    if np.all(under):
        omega = np.sqrt(-q)
        theta = np.arctan2(omega, sigma)
        return np.exp(0.5 * m * np.log(det)) * np.sin(m * theta) / omega
    # Mixed cases: every formula on safe arguments, then pick per matrix.
    root = np.sqrt(np.abs(q))
    safe_root = np.where(near, 1.0, root)
    with np.errstate(divide='ignore', invalid='ignore', over='ignore'):
        near_value = m * np.power(sigma, m - 1.0) * (1.0 + (m - 1.0) * (m - 2.0) * eps2 / 6.0)
        theta = np.arctan2(root, sigma)
        under_value = (np.exp(0.5 * m * np.log(np.where(det > 0.0, det, 1.0)))
                       * np.sin(m * theta) / safe_root)
        over_value = (np.power(sigma + root, m) - np.power(sigma - root, m)) / (2.0 * safe_root)
    return np.where(near, near_value, np.where(under, under_value, over_value))


def _powers_from_sequence(phi, u_m, u_prev, axis: int):
    """Entries p00, p01, p10, p11 of phi^m from U_m and U_{m-1} (phi entries broadcast)."""
    det = phi[..., 0, 0] * phi[..., 1, 1] - phi[..., 0, 1] * phi[..., 1, 0]
    e = [np.expand_dims(phi[..., i, j], axis) for i, j in ((0, 0), (0, 1), (1, 0), (1, 1))]
    det = np.expand_dims(det, axis)
    return (u_m * e[0] - det * u_prev, u_m * e[1], u_m * e[2], u_m * e[3] - det * u_prev)


def _causal_convolution(kernels, signal, n: int, axis: int):
    """First n samples of the causal convolutions of each kernel with ``signal`` along axis."""
    size = sp_fft.next_fast_len(2 * n - 1, real=True)
    u_hat = np.fft.rfft(signal, size, axis=axis)
    out = []
    for kernel in kernels:
        full = np.fft.irfft(np.fft.rfft(kernel, size, axis=axis) * u_hat, size, axis=axis)
        out.append(np.take(full, np.arange(n), axis=axis) if axis != -1 else full[..., :n])
    return out


class SpringDamperGrid:
    """Fast repeated integration of the spring-damper from rest at 0 on one fixed grid.

    For the optimizer: the grid (tau, step, length) and the integrator are fixed, the
    parameters and inputs change per call. Batches (M, D) of parameters with inputs
    (M, N, D); the time axis stays in the middle, so no transposes are needed.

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
        self._size = sp_fft.next_fast_len(2 * self.n + 1, real=True)

    def simulate(self, spring_constant, damping, inputs, velocities: bool = True):
        """y and z (z = tau dy/dt) from y = z = 0, each (M, N, D); z is None if not asked.

        inputs : (M, N, D), u = k g_hat + v f in tau dz/dt = u - k y - d z.
        """
        k = np.asarray(spring_constant, dtype=float)
        d = np.asarray(damping, dtype=float)
        n, size, r = self.n, self._size, self.h / self.tau
        if self.integrator is Integrator.EULER:
            # Phi = I + h A; y[j+1] = sum_{i<=j} (Phi^(j-i))_01 h/tau u[i], (Phi^m)_01 = U_m h/tau.
            seq = transition_sequence(2.0 - r * d, 1.0 - r * d + r * r * k, n)
            full = np.fft.irfft(np.fft.rfft(seq, size, axis=1) * np.fft.rfft(inputs, size, axis=1),
                                size, axis=1)
            y = np.empty(inputs.shape[:1] + (n + 1,) + inputs.shape[2:])
            y[:, 1:] = (r * r) * full[:, :n]
            y[:, :2] = 0.0        # exact values at rest (the FFT leaves rounding noise)
            if not velocities:
                return y[:, :n], None
            return y[:, :n], (y[:, 1:] - y[:, :n]) / r
        disc = discretize(self.tau, k, d, self.h, Integrator.EXACT)
        phi = disc.phi
        trace = phi[..., 0, 0] + phi[..., 1, 1]
        det = phi[..., 0, 0] * phi[..., 1, 1] - phi[..., 0, 1] * phi[..., 1, 0]
        seq = transition_sequence(trace, det, n + 1)
        u_m = seq[:, 1:]
        u_prev = seq[:, :-1]
        u_prev = np.concatenate([(-1.0 / det)[:, None, :], u_prev[:, 1:]], axis=1)
        p00, p01, p10, p11 = _powers_from_sequence(phi, u_m[:, :n], u_prev[:, :n], 1)
        y, z = _fir_response(p00, p01, p10, p11, disc.g0, disc.g1, inputs, n, size, 1,
                             velocities)
        return y, z


def _fir_response(p00, p01, p10, p11, g0, g1, inputs, n, size, axis, velocities=True):
    """x[n] = (K * u)[n] - c1[n] u[0], K[m] = c1[m] + c0[m-1], c_i[m] = P^m g_i (FOH)."""
    g0 = [np.expand_dims(g0[..., i], axis) for i in (0, 1)]
    g1 = [np.expand_dims(g1[..., i], axis) for i in (0, 1)]
    rows = ((p00, p01),) + (((p10, p11),) if velocities else ())
    u_hat = np.fft.rfft(inputs, size, axis=axis)
    u_first = np.take(inputs, [0], axis=axis)
    out = []
    for pa, pb in rows:
        c1 = pa * g1[0] + pb * g1[1]
        kernel = np.array(c1)
        c0 = pa * g0[0] + pb * g0[1]
        _shifted_add(kernel, c0, axis)
        full = np.fft.irfft(np.fft.rfft(kernel, size, axis=axis) * u_hat, size, axis=axis)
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
    trace = phi[..., 0, 0] + phi[..., 1, 1]
    det = phi[..., 0, 0] * phi[..., 1, 1] - phi[..., 0, 1] * phi[..., 1, 0]
    seq = transition_sequence(trace, det, n + 1)            # (..., n + 1, D)
    u_m = seq[..., :n, :]
    u_prev = np.concatenate([(-1.0 / det)[..., None, :], seq[..., :n - 1, :]], axis=-2)
    p00, p01, p10, p11 = _powers_from_sequence(phi, u_m, u_prev, -2)
    size = sp_fft.next_fast_len(2 * n - 1, real=True)
    y, z = _fir_response(p00, p01, p10, p11, disc.g0, disc.g1, u, n, size, -2)
    y0 = np.broadcast_to(np.asarray(y0, dtype=float), lead)[..., None, :]
    z0 = np.broadcast_to(np.asarray(z0, dtype=float), lead)[..., None, :]
    return p00 * y0 + p01 * z0 + y, p10 * y0 + p11 * z0 + z
