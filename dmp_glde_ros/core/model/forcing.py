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
The forcing term: a radial basis function network over the phase, fitted by least squares.

f_i(s) = sum_b w[i, b] psi_b(s), psi_b(s) = exp(-0.5 (s - c_b)^2 / sigma_b^2) (unnormalized
Gaussians). Centres are spread evenly in time over the demonstration, at the phase values of
evenly spaced instants (for the constant-velocity phases of KUL and SCT that is evenly in phase;
for IJS's exponential phase it puts more centres early, where the phase runs fast); widths are
chosen from the local spacing so that neighbouring basis functions intersect at a given height
(0.7 by default: measured in ``bench/bench_fit_quality.py`` against evenly in phase and 0.5).

The transformation system receives v(t) f(s(t)). We fit the weights on the *gated* design
matrix, v Psi w = F, rather than on F / v: the gating v goes to zero at the end of the
movement and dividing by it makes the targets explode (docs/method.md, Formulations). The
plain fit on F / v that the authors' evaluation uses is ``fit_weights_on_quotient``.
"""
from __future__ import annotations

from dataclasses import dataclass

from dmp_glde_ros.core.validation import check_finite_array
import numpy as np

DEFAULT_N_BASIS = 10
DEFAULT_INTERSECTION = 0.7


def _frozen(array) -> np.ndarray:
    out = np.array(array, dtype=float)
    out.setflags(write=False)
    return out


@dataclass(frozen=True)
class RbfBasis:
    """
    Gaussian basis functions over the phase.

    Attributes
    ----------
    centers : (B,) array, phase units
    widths : (B,) array, standard deviations of the Gaussians, phase units

    """

    centers: np.ndarray
    widths: np.ndarray

    def __post_init__(self) -> None:
        centers = _frozen(self.centers)
        widths = _frozen(self.widths)
        check_finite_array('centers', centers, (None,))
        if centers.size < 1:
            raise ValueError(f'centers must be a non-empty 1-D array, got shape {centers.shape}')
        check_finite_array('widths', widths, centers.shape)
        if np.any(widths <= 0.0):
            raise ValueError(f'widths must be positive, got min {widths.min()!r}')
        object.__setattr__(self, 'centers', centers)
        object.__setattr__(self, 'widths', widths)

    @classmethod
    def evenly_spaced(cls, phase_min: float, phase_max: float, n_basis: int = DEFAULT_N_BASIS,
                      intersection_height: float = DEFAULT_INTERSECTION) -> 'RbfBasis':
        """
        ``n_basis`` centres evenly over [phase_min, phase_max]; neighbours intersect at height.

        sigma = spacing / sqrt(-8 ln(height)) makes two Gaussians one spacing apart cross at
        ``intersection_height``.

        Raises
        ------
        ValueError
            If n_basis < 1, the range is empty or the height is outside (0, 1).

        """
        if int(n_basis) != n_basis or n_basis < 1:
            raise ValueError(f'n_basis must be a positive integer, got {n_basis!r}')
        if not 0.0 < intersection_height < 1.0:
            raise ValueError(f'intersection_height must be in (0, 1), got {intersection_height!r}')
        if not phase_max > phase_min:
            raise ValueError(f'phase range [{phase_min!r}, {phase_max!r}] is empty')
        centers = np.linspace(phase_min, phase_max, int(n_basis))
        spacing = (phase_max - phase_min) / max(int(n_basis) - 1, 1)
        width = spacing / np.sqrt(-8.0 * np.log(intersection_height))
        return cls(centers, np.full(int(n_basis), width))

    @classmethod
    def with_overlap(cls, centers, intersection_height: float = DEFAULT_INTERSECTION
                     ) -> 'RbfBasis':
        """
        Basis at ``centers`` (B,), each width from the spacing to its neighbours.

        sigma_b = spacing_b / sqrt(-8 ln(height)), spacing_b the mean distance to the
        neighbouring centres (the one neighbour at the ends), so neighbours intersect at about
        ``intersection_height``; evenly spaced centres give ``evenly_spaced``'s widths.

        Raises
        ------
        ValueError
            If there are fewer than 2 centres, two coincide, or the height is outside (0, 1).

        """
        centers = np.asarray(centers, dtype=float)
        if centers.ndim != 1 or centers.size < 2:
            raise ValueError(f'with_overlap needs at least 2 centres, got shape {centers.shape}')
        if not 0.0 < intersection_height < 1.0:
            raise ValueError(f'intersection_height must be in (0, 1), got {intersection_height!r}')
        spacing = np.abs(np.gradient(centers))
        if np.any(spacing <= 0.0):
            raise ValueError('basis centres must be distinct')
        return cls(centers, spacing / np.sqrt(-8.0 * np.log(intersection_height)))

    @property
    def n_basis(self) -> int:
        return int(self.centers.size)

    def activations(self, phase: np.ndarray) -> np.ndarray:
        """psi_b(s) for phases (N,) -> (N, B)."""
        diff = np.asarray(phase, dtype=float)[..., None] - self.centers
        return np.exp(-0.5 * (diff / self.widths) ** 2)


@dataclass(frozen=True)
class ForcingTerm:
    """An RBFN per dimension: weights (D, B) over a shared basis."""

    basis: RbfBasis
    weights: np.ndarray

    def __post_init__(self) -> None:
        weights = _frozen(self.weights)
        check_finite_array('weights', weights, (None, self.basis.n_basis))
        object.__setattr__(self, 'weights', weights)

    @property
    def n_dims(self) -> int:
        return int(self.weights.shape[0])

    def evaluate(self, phase: np.ndarray) -> np.ndarray:
        """f(s) for phases (N,) -> (N, D) (ungated)."""
        return self.basis.activations(phase) @ self.weights.T


def fit_weights(basis: RbfBasis, phase: np.ndarray, gating: np.ndarray,
                targets: np.ndarray, regularization: float = 0.0) -> np.ndarray:
    """
    Weights (D, B) minimizing |v Psi w - F|^2 (+ regularization |w|^2) per dimension.

    Parameters
    ----------
    basis
        the RBF basis (B functions)
    phase, gating
        (N,) arrays
    targets
        (N, D) array, F = tau^2 ydd - (k (g_hat - y) - d tau yd)
    regularization
        ridge factor (0: plain least squares)

    """
    design = np.asarray(gating, dtype=float)[:, None] * basis.activations(phase)
    return _least_squares(design, np.asarray(targets, dtype=float), regularization)


def fit_weights_on_quotient(basis: RbfBasis, phase: np.ndarray, quotient_targets: np.ndarray
                            ) -> np.ndarray:
    """Weights (D, B) of plain least squares on Psi w = F / v (the authors' evaluation fit)."""
    return _least_squares(basis.activations(phase), np.asarray(quotient_targets, dtype=float),
                          0.0)


def _least_squares(design: np.ndarray, targets: np.ndarray, regularization: float
                   ) -> np.ndarray:
    check_finite_array('forcing-term targets', targets)
    if regularization > 0.0:
        gram = design.T @ design + regularization * np.eye(design.shape[1])
        return np.linalg.solve(gram, design.T @ targets).T
    weights, *_ = np.linalg.lstsq(design, targets, rcond=None)
    return weights.T
