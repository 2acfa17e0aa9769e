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
Integrating the spring-damper of a DMP, vectorized over samples, dimensions and time.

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
    """
    One-step map x[n+1] = phi @ x[n] + g0 * u[n] + g1 * u[n+1] for a step h.

    Arrays broadcast over the parameters' leading shape (...): ``phi`` (..., 2, 2),
    ``g0`` and ``g1`` (..., 2).
    """

    phi: np.ndarray
    g0: np.ndarray
    g1: np.ndarray

    def step(self, y, z, u0, u1):
        """
        Return (y, z) one step on from (y, z) with inputs u0 now and u1 at the step's end.

        All arguments broadcast against the parameters' shape (..., ); z = tau dy/dt.
        """
        phi, g0, g1 = self.phi, self.g0, self.g1
        y_next = phi[..., 0, 0] * y + phi[..., 0, 1] * z + g0[..., 0] * u0 + g1[..., 0] * u1
        z_next = phi[..., 1, 0] * y + phi[..., 1, 1] * z + g0[..., 1] * u0 + g1[..., 1] * u1
        return y_next, z_next


def first_order_hold(tau, spring_constant, damping, h):
    """
    Entries of the exact one-step map of the spring-damper, elementwise over parameters.

    Phi = exp(A h) and the first-order-hold input vectors g0, g1 of
    x[n+1] = Phi x[n] + g0 u[n] + g1 u[n+1], for A = [[0, 1/tau], [-k/tau, -d/tau]] and
    input vector b = [0, 1/tau]. Written out for 2x2 matrices (exp(A h) = a I + b N with
    N = A - sigma I and entire functions of q h^2, q = sigma^2 - det A), which handles over-,
    under- and critically damped systems alike and needs far fewer array operations than
    matrix exponentials and inverses: the optimizer calls it for every batch.

    Parameters
    ----------
    tau
        s
    spring_constant, damping
        k, d, arrays broadcasting together (> 0)
    h
        step, s

    Returns
    -------
    phi00, phi01, phi10, phi11 : entries of Phi
    g0, g1 : (y entry, z entry) pairs

    """
    k = spring_constant
    d = damping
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


def discretize(tau, spring_constant, damping, h, integrator: Integrator) -> Discretization:
    """
    Return the one-step map of the spring-damper for a step ``h`` (s).

    The one discretization of the package: offline rollouts (``simulate``), the optimizer's
    grid (``spring_damper_grid``, which uses ``first_order_hold`` directly), ``Dmp.step``
    and the online stepper all take their transition from here.

    Raises
    ------
    ValueError
        If ``h`` is not positive, or a spring constant is not positive (A must be invertible
        for the exact first-order-hold input terms).

    """
    if not h > 0.0:
        raise ValueError(f'step h must be positive, got {h!r}')
    k = np.asarray(spring_constant, dtype=float)
    d = np.asarray(damping, dtype=float)
    k, d = np.broadcast_arrays(k, d)
    if integrator is Integrator.EULER:
        # phi = I + h A, g0 = h b, g1 = 0.
        phi = np.empty(k.shape + (2, 2))
        phi[..., 0, 0] = 1.0
        phi[..., 0, 1] = h * (1.0 / tau)
        phi[..., 1, 0] = h * (-k / tau)
        phi[..., 1, 1] = 1.0 + h * (-d / tau)
        g0 = np.zeros(k.shape + (2,))
        g0[..., 1] = h * (1.0 / tau)
        return Discretization(phi, g0, np.zeros_like(g0))
    if np.any(k <= 0.0):
        raise ValueError('spring_constant must be positive')
    phi00, phi01, phi10, phi11, g0, g1 = first_order_hold(tau, k, d, h)
    phi = np.stack([np.stack([phi00, phi01], -1), np.stack([phi10, phi11], -1)], -2)
    return Discretization(phi, np.stack(g0, -1), np.stack(g1, -1))


def is_even_grid(times: np.ndarray, rtol: float = 1e-6) -> bool:
    """Return True when ``times`` is evenly spaced (relative tolerance on the steps)."""
    steps = np.diff(times)
    return bool(np.all(np.abs(steps - steps.mean()) <= rtol * steps.mean()))


def transition_sequence(sigma, q, count: int):
    """
    alpha_m, beta_m (m = 0..count-1) with P^m = alpha_m I + beta_m (P - sigma I).

    For a 2x2 matrix P with sigma = tr(P)/2, N = P - sigma I satisfies N^2 = q I with
    q = ((p00 - p11)/2)^2 + p01 p10, so its powers stay in the span of I and N and compose as
    (a I + b N)(a' I + b' N) = (a a' + q b b') I + (a b' + b a') N. Built by doubling (about
    log2(count) vectorized steps). This basis (cosh/sinh-like, or cos/sin-like for a complex
    pair) keeps every product well conditioned in every damping regime, including critical
    damping (beta_m is the U_m of Cayley-Hamilton, P^m = U_m P - det U_{m-1} I, whose own
    doubling formula loses digits).

    Shapes: sigma, q (...) -> two arrays (..., count), time last.
    """
    seq = transition_pairs(sigma, q, count)
    return seq[..., 0], seq[..., 1]


def transition_pairs(sigma, q, count: int) -> np.ndarray:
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
    """Sigma = tr/2 and q with (phi - sigma I)^2 = q I, for phi (..., 2, 2)."""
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
    """
    Positions and scaled velocities of the spring-damper on an even grid.

    Parameters
    ----------
    tau
        float, s
    spring_constant, damping
        (..., D) arrays (k and d of tau dz/dt = k (g - y) - d z + f)
    y0, z0
        (..., D) initial state at the first grid point
    inputs
        (..., N, D) array, u = k g_hat + v f at each grid point
    h
        float, grid step (s)
    integrator
        Integrator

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
