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
PI^BB, black-box policy improvement, as an ask/tell optimizer with explicit state.

One update (Stulp and Sigaud 2012; docs/method.md, LDS optimization):

1. ``ask``: draw K samples from N(mean, C) and clip each one to the bounds;
2. evaluate their costs c_k (the caller does this, all K at once if it can);
3. ``tell``: weights w_k = exp(-h (c_k - c_min) / (c_max - c_min)), normalized; the new mean
   is the weighted average of the samples and the covariance shrinks, C <- decay^2 C
   (``decay`` scales the standard deviations, as dmpbbo's ``covar_decay_factor`` does).

The state is a frozen dataclass passed in and returned; randomness comes only from the
``numpy.random.Generator`` the caller passes, so the same seed gives the same result.
``minimize`` runs the loop and records the learning curve (the cost of the mean at the
start of every update, plus the final mean). Parameters can be split into groups with costs
of their own (``groups``): each group then moves by its own weights, which for a separable
cost is one independent PI^BB run per group on a shared, batched evaluation.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable, List, Optional

import numpy as np


@dataclass(frozen=True)
class PiBBState:
    """
    The search distribution of PI^BB.

    Attributes
    ----------
    mean : (P,) array
    covariance : (P, P) symmetric positive definite array
    lower, upper : (P,) bounds every sample is clipped to (-inf/inf for none)
    n_updates : number of ``tell`` calls so far

    """

    mean: np.ndarray
    covariance: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    n_updates: int = 0

    def __post_init__(self) -> None:
        mean = np.array(self.mean, dtype=float, ndmin=1)
        p = mean.size
        if mean.shape != (p,) or p == 0:
            raise ValueError(f'mean must be a non-empty 1-D array, got shape {mean.shape}')
        cov = np.array(self.covariance, dtype=float)
        if cov.shape != (p, p):
            raise ValueError(f'covariance must have shape ({p}, {p}), got {cov.shape}')
        lower = np.broadcast_to(np.array(self.lower, dtype=float), (p,)).copy()
        upper = np.broadcast_to(np.array(self.upper, dtype=float), (p,)).copy()
        if not (np.all(np.isfinite(mean)) and np.all(np.isfinite(cov))):
            raise ValueError('mean and covariance must be finite')
        if np.any(lower > upper):
            raise ValueError('every lower bound must be <= its upper bound')
        for name, arr in (('mean', mean), ('covariance', cov), ('lower', lower),
                          ('upper', upper)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def n_params(self) -> int:
        return int(self.mean.size)


def initial_state(mean, std, lower=-np.inf, upper=np.inf) -> PiBBState:
    """
    Return a state with a diagonal covariance diag(std^2).

    Raises
    ------
    ValueError
        If a standard deviation is not positive and finite.

    """
    std = np.broadcast_to(np.asarray(std, dtype=float), np.shape(mean))
    if not np.all(np.isfinite(std) & (std > 0.0)):
        raise ValueError(f'initial standard deviations must be positive, got {std.tolist()}')
    return PiBBState(np.asarray(mean, dtype=float), np.diag(std * std), lower, upper)


def _sample(mean, factor, diagonal: bool, lower, upper, rng, n_samples: int,
            out: Optional[np.ndarray] = None) -> np.ndarray:
    """Clipped samples (n_samples, P), written into ``out`` when given (C-contiguous)."""
    if out is None:
        out = np.empty((n_samples, mean.size))
    rng.standard_normal(out=out)
    if diagonal:
        out *= factor
    else:
        out[...] = out @ factor.T
    out += mean
    # clip(x, lower, upper) = min(max(x, lower), upper), as bare ufuncs (np.clip's wrapper
    # costs more than the arithmetic at these sizes).
    np.maximum(out, lower, out=out)
    return np.minimum(out, upper, out=out)


def _factor(covariance: np.ndarray):
    """(factor, diagonal): per-entry stds of a diagonal covariance, else its Cholesky factor."""
    if np.count_nonzero(covariance - np.diag(np.diagonal(covariance))) == 0:
        return np.sqrt(np.diagonal(covariance)), True
    return np.linalg.cholesky(covariance), False


def ask(state: PiBBState, rng: np.random.Generator, n_samples: int) -> np.ndarray:
    """``n_samples`` samples from N(mean, C), each clipped to the bounds, shape (K, P)."""
    if int(n_samples) != n_samples or n_samples < 1:
        raise ValueError(f'n_samples must be a positive integer, got {n_samples!r}')
    factor, diagonal = _factor(state.covariance)
    return _sample(state.mean, factor, diagonal, state.lower, state.upper, rng, int(n_samples))


def pibb_weights(costs: np.ndarray, eliteness: float = 10.0) -> np.ndarray:
    """
    Return the normalized PI^BB weights exp(-h (c - c_min) / (c_max - c_min)).

    Equal weights when all costs tie.

    ``costs`` (K,) gives weights (K,); costs (K, G) of G independent groups give weights
    (K, G), each column normalized on its own.

    Raises
    ------
    ValueError
        If a cost is NaN (infinite costs get weight 0 unless all are infinite).

    """
    costs = np.asarray(costs, dtype=float)
    if costs.ndim == 2:
        c_min = np.minimum.reduce(costs, axis=0)
        spread = np.maximum.reduce(costs, axis=0) - c_min
        # The usual case (all finite, no ties), vectorized; NaN fails both tests.
        if np.minimum.reduce(spread) > 0.0 and np.maximum.reduce(spread) < np.inf:
            weights = costs - c_min
            weights *= -eliteness / spread
            np.exp(weights, out=weights)
            weights /= np.add.reduce(weights, axis=0)
            return weights
        return np.stack([pibb_weights(column, eliteness) for column in costs.T], axis=1)
    c_min = costs.min()
    c_max = costs.max()
    if np.isfinite(c_max) and np.isfinite(c_min):       # the usual case, kept cheap
        if c_max == c_min:
            return np.full(costs.shape, 1.0 / costs.size)
        weights = np.exp((costs - c_min) * (-eliteness / (c_max - c_min)))
        return weights / weights.sum()
    if np.any(np.isnan(costs)):
        raise ValueError('a cost is NaN')
    finite = np.isfinite(costs)
    if not np.any(finite):
        return np.full(costs.shape, 1.0 / costs.size)
    weights = finite * pibb_weights(np.where(finite, costs, costs[finite].max()), eliteness)
    return weights / weights.sum()


def _check_groups(groups, n_params: int) -> np.ndarray:
    groups = np.asarray(groups)
    if (groups.shape != (n_params,) or not np.issubdtype(groups.dtype, np.integer)
            or groups.min() < 0):
        raise ValueError(f'groups must be {n_params} non-negative integers, got {groups!r}')
    return groups


def _weighted_mean(weights: np.ndarray, samples: np.ndarray, groups) -> np.ndarray:
    """sum_k w_k x_k, with parameter j weighted by its group's column when grouped."""
    if groups is None:
        return weights @ samples
    return np.add.reduce(weights[:, groups] * samples, axis=0)


def tell(state: PiBBState, samples: np.ndarray, costs: np.ndarray, eliteness: float = 10.0,
         covariance_decay: float = 0.9, groups=None) -> PiBBState:
    """
    Return the state after one update from ``samples`` (K, P) and their ``costs``.

    Without ``groups`` the costs are (K,). With ``groups`` (P,) (the group index of every
    parameter, 0..G-1) the costs are (K, G), one per group, and each group's parameters move
    by the PI^BB weights of that group's costs alone: G independent updates on one batch.
    """
    samples = np.asarray(samples, dtype=float)
    costs = np.asarray(costs, dtype=float)
    if samples.ndim != 2 or samples.shape[1] != state.n_params:
        raise ValueError(f'samples must have shape (K, {state.n_params}), got {samples.shape}')
    if groups is not None:
        groups = _check_groups(groups, state.n_params)
        want = (samples.shape[0], int(groups.max()) + 1)
    else:
        want = (samples.shape[0],)
    if costs.shape != want:
        raise ValueError(f'costs must have shape {want}, got {costs.shape}')
    if not 0.0 < covariance_decay <= 1.0:
        raise ValueError(f'covariance_decay must be in (0, 1], got {covariance_decay!r}')
    weights = pibb_weights(costs, eliteness)
    return replace(state, mean=_weighted_mean(weights, samples, groups),
                   covariance=state.covariance * (covariance_decay * covariance_decay),
                   n_updates=state.n_updates + 1)


@dataclass(frozen=True)
class OptimizationResult:
    """
    Outcome of ``minimize``.

    Attributes
    ----------
    state : the final search distribution (its mean is the result)
    learning_curve : (n_updates + 1,) cost of the mean before update 0..n-1 and after the last
    means : (n_updates + 1, P) the mean at those same points

    """

    state: PiBBState
    learning_curve: np.ndarray
    means: np.ndarray

    @property
    def mean(self) -> np.ndarray:
        return self.state.mean


def minimize(costs_of: Callable[[np.ndarray], np.ndarray], state: PiBBState,
             rng: np.random.Generator, n_updates: int = 25, n_samples: int = 10,
             eliteness: float = 10.0, covariance_decay: float = 0.9,
             progress: Optional[Callable[[int, float], None]] = None,
             groups=None) -> OptimizationResult:
    """
    Run ``n_updates`` PI^BB updates.

    ``costs_of`` maps parameter vectors (M, P) to costs (M,). Each update evaluates the mean
    and the K samples in one call (M = K + 1), so a vectorized cost does all of them at once.
    ``progress(update, cost_of_mean)`` is called after every evaluation of the mean.

    With ``groups`` (P,) (group index 0..G-1 of every parameter), ``costs_of`` returns a pair
    (total (M,), group costs (M, G)): every group is updated by the weights of its own costs
    (``tell`` with groups) and the learning curve records the total. For a cost that is a sum
    of per-group terms this is G independent PI^BB runs sharing one batched evaluation.
    """
    if int(n_updates) != n_updates or n_updates < 0:
        raise ValueError(f'n_updates must be a non-negative integer, got {n_updates!r}')
    if int(n_samples) != n_samples or n_samples < 1:
        raise ValueError(f'n_samples must be a positive integer, got {n_samples!r}')
    if not 0.0 < covariance_decay <= 1.0:
        raise ValueError(f'covariance_decay must be in (0, 1], got {covariance_decay!r}')
    # The loop works on plain arrays (the same arithmetic and random draws as ask/tell):
    # building a validated state per update would cost more than the update itself.
    if groups is not None:
        groups = _check_groups(groups, state.n_params)
    mean = state.mean
    factor, diagonal = _factor(state.covariance)
    shrink = float(covariance_decay)
    curve: List[float] = []
    means: List[np.ndarray] = []
    for update in range(int(n_updates)):
        # The mean and the samples in one (K + 1, P) batch: row 0 is the mean.
        batch = np.empty((int(n_samples) + 1, mean.size))
        batch[0] = mean
        samples = _sample(mean, factor, diagonal, state.lower, state.upper, rng, int(n_samples),
                          batch[1:])
        evaluated = costs_of(batch)
        if groups is None:
            total = costs = np.asarray(evaluated, dtype=float)
        else:
            total, costs = (np.asarray(c, dtype=float) for c in evaluated)
        curve.append(float(total[0]))
        means.append(mean)
        if progress is not None:
            progress(update, curve[-1])
        mean = _weighted_mean(pibb_weights(costs[1:], eliteness), samples, groups)
        factor = factor * shrink
    evaluated = costs_of(mean[None, :])
    final = float(np.asarray(evaluated if groups is None else evaluated[0], dtype=float)[0])
    curve.append(final)
    means.append(mean)
    if progress is not None:
        progress(int(n_updates), final)
    decay2 = shrink ** (2 * int(n_updates))
    final_state = replace(state, mean=mean, covariance=state.covariance * decay2,
                          n_updates=state.n_updates + int(n_updates))
    return OptimizationResult(final_state, np.array(curve), np.array(means))
