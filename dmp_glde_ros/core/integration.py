"""Integrating the spring-damper of a DMP, vectorized over samples, dimensions and time.

The transformation system is linear and time-invariant in its state x = (y, z):

    dx/dt = A x + b u(t),   A = [[0, 1/tau], [-k/tau, -d/tau]],   b = [0, 1/tau],

driven by u(t) = k g_hat(t) + v(t) f(s(t)), which does not depend on x. Its solution over an
even time grid is therefore a discrete convolution of the input with powers of the one-step
transition matrix. All powers of a 2x2 matrix P are alpha_m I + beta_m (P - tr(P)/2 I)
(``transition_sequence``, built by doubling), so a whole rollout is two scalar sequences and
an FFT convolution: no Python loop over time or samples. ``simulate`` does this for any batch
shape; ``SpringDamperGrid`` is the optimizer's variant for one fixed grid called many times
(time-last layout, closed-form discretization, one FFT call per batch). Two integrators:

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
        beta = power * m * (1.0 + ((m - 1.0) * (m - 2.0) / 6.0) * e2)
        alpha = power * sigma[..., None] * (1.0 + (m * (m - 1.0) / 2.0) * e2)
        return alpha, beta
    # Row vectors (alpha_m, beta_m) of P^(c+m) = (alpha_m, beta_m) C_c, C_c = [[a_c, b_c],
    # [q b_c, a_c]]: one small batched matmul per doubling step, written straight into the
    # sequence. Time before the (alpha, beta) pair keeps every block read and written
    # contiguous, which matmul needs to be quick on these tiny matrices.
    seq = np.empty(lead + (count, 2))
    seq[..., 0, 0] = 1.0
    seq[..., 0, 1] = 0.0
    step = np.empty(lead + (2, 2))
    step[..., 0, 0] = sigma
    step[..., 0, 1] = 1.0
    step[..., 1, 0] = q
    step[..., 1, 1] = sigma
    filled = 1
    while filled < count:
        new = min(filled, count - filled)
        np.matmul(seq[..., :new, :], step, out=seq[..., filled:filled + new, :])
        filled += new
        if filled < count:
            step = step @ step
    return seq[..., 0], seq[..., 1]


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


class SpringDamperGrid:
    """Fast repeated integration of the spring-damper from rest at 0 on one fixed grid.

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
        """y and z (z = tau dy/dt) from y = z = 0, each (..., D, N); z is None if not asked.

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
        phi00, phi01, phi10, phi11, g0, g1 = _exact_foh(self.tau, k, d, self.h)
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
        """y[start:] from y = z = 0 (EXACT integrator), (..., D, N - start), without an FFT.

        For costs that need the positions only after ``start`` (the goal term over the
        extension): the state at ``start`` is one dot product of the kernel with the
        reversed input, x[s] = sum_l K[l] u[s - l] - c1[s] u[0], and from there
        y[s + m] = (Phi^m x[s])_y + (K * v)[m] - c1[m] v[0] with v = u[s:], a short
        convolution done as a product with Toeplitz windows of v. Same notation as
        ``simulate``.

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
        phi00, phi01, phi10, phi11, g0, g1 = _exact_foh(self.tau, k, d, self.h)
        sigma = 0.5 * (phi00 + phi11)
        half = 0.5 * (phi00 - phi11)
        count = max(start, tail)
        alpha, beta = transition_sequence(sigma, half * half + phi01 * phi10, count + 1)
        lead = alpha.shape[:-1]
        # Rows y and z stacked (axis 0): K[0] = g1, K[m] = alpha_(m-1) a_w + beta_(m-1) b_w,
        # c1[m] = alpha_m g1 + beta_m b_1.
        coef = np.empty((3, 2) + lead + (1,))
        w_y = phi00 * g1[0] + phi01 * g1[1] + g0[0]
        w_z = phi10 * g1[0] + phi11 * g1[1] + g0[1]
        coef[0, 0, ..., 0] = w_y
        coef[0, 1, ..., 0] = w_z
        coef[1, 0, ..., 0] = w_y * half + w_z * phi01
        coef[1, 1, ..., 0] = w_y * phi10 - w_z * half
        b_1y = g1[0] * half + g1[1] * phi01
        coef[2, 0, ..., 0] = b_1y
        coef[2, 1, ..., 0] = g1[0] * phi10 - g1[1] * half
        kernel = np.empty((2,) + lead + (count + 1,))
        kernel[0, ..., 0] = g1[0]
        kernel[1, ..., 0] = g1[1]
        np.multiply(alpha[..., :count], coef[0], out=kernel[..., 1:])
        kernel[..., 1:] += beta[..., :count] * coef[1]
        # State at start: dot products with the reversed input, minus c1[start] u[0].
        x = np.matmul(kernel[..., None, :start + 1], inputs[..., start::-1, None])[..., 0, 0]
        x -= (alpha[..., start] * np.stack(g1) + beta[..., start] * coef[2, ..., 0]) * (
            inputs[..., 0])
        # (K * v)[m] = sum_j K[m - j] v[j]: v gathered into Toeplitz windows (cached index).
        windows = self._windows(inputs[..., start:], tail)
        y = np.matmul(windows, kernel[0, ..., :tail, None])[..., 0]
        v_first = inputs[..., start]
        y += alpha[..., :tail] * (x[0] - g1[0] * v_first)[..., None]
        y += beta[..., :tail] * (half * x[0] + phi01 * x[1] - b_1y * v_first)[..., None]
        return y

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
        """The zero-padded FFT buffer (count, *lead, size) for this batch shape (reused)."""
        shape = (count,) + tuple(lead) + (self._size,)
        buffer = self._buffers.get(shape)
        if buffer is None:
            buffer = self._buffers[shape] = np.zeros(shape)
        return buffer

    def _transform(self, buffer: np.ndarray):
        """Circular convolutions of buffer[:-1] (kernels) with buffer[-1] (signal), full length.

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


def _exact_foh(tau, k, d, h):
    """Entries of Phi = exp(A h) and the first-order-hold input vectors g0, g1, elementwise.

    A = [[0, 1/tau], [-k/tau, -d/tau]], input vector b = [0, 1/tau]. Written out for 2x2
    matrices (exp(A h) = a I + b (A - sigma I) with entire functions of q h^2) because the
    optimizer calls it for every batch: far fewer array operations than ``discretize``.
    Common factors are computed once; the order of operations is kept, so the values are
    the same to the last bit as the plain transcription.
    """
    half = 0.5 * d / tau                                     # N = [[half, 1/tau], [-k/tau, -half]]
    x = (0.25 * d * d - k) * (h * h / (tau * tau))          # q h^2
    root = np.sqrt(np.abs(x))
    over = x > 0.0
    even = np.where(over, np.cosh(root), np.cos(root))      # x = 0 gives cos(0) = 1
    odd = np.where(over, np.sinh(root), np.sin(root))
    odd = np.where(root > 0.0, odd / np.where(root > 0.0, root, 1.0), 1.0)
    decay = np.exp(-half * h)
    a = decay * even
    b = decay * odd * h                                      # so that Phi = a I + b N
    b_half = b * half
    phi00 = a + b_half
    phi01 = b / tau
    phi10 = -b * k / tau
    phi11 = a - b_half
    # A^-1 = [[-d tau / k, -tau / k], [tau, 0]]; only second columns are needed (b = e2 / tau).
    m00 = -d * tau / k
    m01 = tau / k
    i1_0 = m00 * phi01 - m01 * (phi11 - 1.0)                 # A^-1 (Phi - I) e2
    i1_1 = tau * phi01
    r0 = phi01 - i1_0 / h                                    # (Phi - phi1 / h) e2
    t0 = m00 * r0 - m01 * (phi11 - i1_1 / h)                 # phi_t e2
    t1 = tau * r0
    g0 = (t0 / tau, t1 / tau)
    g1 = ((i1_0 - t0) / tau, (i1_1 - t1) / tau)
    return phi00, phi01, phi10, phi11, g0, g1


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
