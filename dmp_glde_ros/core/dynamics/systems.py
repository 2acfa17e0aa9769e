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
The linear and logistic dynamical systems a DMP is made of, with closed-form solutions.

Every system is autonomous and scaled by the movement duration ``tau``. Each comes as

- a closed form ``*_solution(t, ...)`` from the initial state at t = 0, and
- an exact flow map ``*_advance(x, dt, ...)`` that moves any state forward by ``dt``
  (what the online step uses: it stays exact when the state was perturbed).

All functions are pure and broadcast over numpy arrays: parameters of shape (..., D) and
times of shape (N,) give results of shape (..., N, D) where documented.

Systems (paper eqs. 1-11; the tests integrate these right-hand sides with ``solve_ivp``):

- exponential decay         dx/dt = -alpha (x - x_attr) / tau
- logistic (sigmoid)        dx/dt = -r x (1 - x / K) / tau, decays from x0 < K towards 0
- generalized logistic      dd/dt = alpha/tau (d - a)(1 - ((d - a)/(1 - a))^nu), the robust
  (Richards), eqs. 9-10     goal-independent form: d rises from 0 to 1 with its inflection at t*
- constant-velocity phase   ds/dt = 1/tau while s < 1
- spring-damper             tau dz/dt = k (g - y) - d z + f,  tau dy/dt = z
"""
from __future__ import annotations

import numpy as np

# ------------------------------------------------------------------ exponential


def exponential_solution(t, tau, alpha, x0=1.0, attractor=0.0):
    """x(t) = x_attr + (x0 - x_attr) exp(-alpha t / tau)."""
    return attractor + (x0 - attractor) * np.exp(-alpha * np.asarray(t) / tau)


def exponential_advance(x, dt, tau, alpha, attractor=0.0):
    """Exact state after ``dt`` from state ``x``."""
    return attractor + (x - attractor) * np.exp(-alpha * dt / tau)


# ------------------------------------------------------------------ logistic (sigmoid)


def logistic_solution(t, tau, rate, capacity, x0=1.0):
    """
    x(t) = K / (1 + (K/x0 - 1) exp(r t / tau)) for 0 < x0 < K: decays from x0 to 0.

    Written as K x0 / (x0 + (K - x0) exp(r t / tau)): K/x0 - 1 is about 1e-6 for the KUL
    gating, and forming it loses six digits, which repeated online steps would accumulate.
    """
    x0 = np.asarray(x0, dtype=float)
    growth = np.exp(rate * np.asarray(t) / tau)
    return capacity * x0 / (x0 + (capacity - x0) * growth)


def logistic_advance(x, dt, tau, rate, capacity):
    """Exact state after ``dt`` from state ``x`` (0 < x < K)."""
    return logistic_solution(dt, tau, rate, capacity, x0=x)


def logistic_rate_for_end_value(capacity: float, x0: float, end_value: float) -> float:
    """Rate r such that the decaying logistic starting at x0 has value ``end_value`` at t = tau."""
    return float(np.log((capacity / end_value - 1.0) / (capacity / x0 - 1.0)))


# ------------------------------------------------------------------ generalized logistic


def richards_asymptote(alpha, nu, inflection_ratio):
    """
    Virtual left asymptote a of the goal-independent generalized logistic (eq. 10).

    a = -1 / (b - 1), b = (1 + nu exp(alpha nu t*/tau))^(1/nu), with t*/tau = inflection_ratio.
    Computed through logs so that large alpha nu t*/tau does not overflow.
    """
    alpha = np.asarray(alpha, dtype=float)
    nu = np.asarray(nu, dtype=float)
    exponent = alpha * nu * np.asarray(inflection_ratio, dtype=float)
    log_b = np.logaddexp(0.0, np.log(nu) + exponent) / nu
    return -1.0 / np.expm1(log_b)


def richards_solution(t, tau, alpha, nu, inflection_ratio):
    """
    Return the closed form d(t) of eq. 9 with d(0) = 0: d = a + (1 - a) u(t).

    u(t) = (1 + Q exp(-alpha nu t / tau))^(-1/nu), Q = nu exp(alpha nu t*/tau). The
    inflection of d is at t = t* = inflection_ratio * tau.

    Shapes: parameters (..., D), t (N,) -> (..., N, D).
    """
    alpha = np.asarray(alpha, dtype=float)[..., None, :]
    nu = np.asarray(nu, dtype=float)[..., None, :]
    ratio = np.asarray(inflection_ratio, dtype=float)[..., None, :]
    t = np.asarray(t, dtype=float)[:, None]
    a = richards_asymptote(alpha, nu, ratio)
    # log(Q exp(-alpha nu t/tau)) = log nu + alpha nu (t* - t)/tau
    log_q = np.log(nu) + alpha * nu * (ratio - t / tau)
    u = np.exp(-np.logaddexp(0.0, log_q) / nu)
    return a + (1.0 - a) * u


def richards_advance(d, dt, tau, alpha, nu, asymptote):
    """Exact state after ``dt`` from progress ``d`` (a < d <= 1) of eq. 9."""
    u = (d - asymptote) / (1.0 - asymptote)
    u = np.clip(u, 1e-300, 1.0)
    # u(t+dt)^-nu - 1 = (u^-nu - 1) exp(-alpha nu dt / tau)
    w = np.expm1(-nu * np.log(u)) * np.exp(-alpha * nu * dt / tau)
    u_next = np.exp(-np.log1p(w) / nu)
    return asymptote + (1.0 - asymptote) * u_next


def richards_goal_eq8(t, tau, alpha, nu, inflection_ratio, start, goal):
    """
    Delayed goal of eq. 7 with the asymptote of eq. 8, in closed form (the goal-dependent form).

    a = (b g0 - g)/(b - 1) with b from eq. 8; g_hat(t) = a + (g - a) u(t). Used to check that
    eqs. 8 and 10 describe the same movement.
    """
    alpha = np.asarray(alpha, dtype=float)
    nu = np.asarray(nu, dtype=float)
    b = (1.0 + nu * np.exp(alpha * nu * inflection_ratio)) ** (1.0 / nu)
    a = (b * start - goal) / (b - 1.0)
    t = np.asarray(t, dtype=float)[:, None]
    u = (1.0 + nu * np.exp(alpha * nu * (inflection_ratio - t / tau))) ** (-1.0 / nu)
    return a + (goal - a) * u


# ------------------------------------------------------------------ phase


def constant_velocity_phase(t, tau):
    """s(t) = min(t / tau, 1): the phase of KUL and SCT, 0 at the start and 1 from tau on."""
    return np.clip(np.asarray(t, dtype=float) / tau, 0.0, 1.0)
