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
Gaussian-process regression with an RBF kernel, for task parameter -> DMP (parametric DMPs).

k(q, q') = c exp(-0.5 |q - q'|^2 / l^2), c the maximum covariance, l the length scale in the
task parameter's units; posterior mean k(q, Q) K^-1 (Y - m) + m with the exact inverse of the
Gram matrix K (plus optional noise on its diagonal). Without noise the GP reproduces the
training outputs at the training inputs, as the authors' FunctionApproximatorGPR does.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Optional

from dmp_glde_ros.core.validation import check_finite_array, check_positive
import numpy as np

DEFAULT_MAX_COVARIANCE = 1.0
DEFAULT_LENGTH_SCALE = 0.07


def as_task_parameters(values, n_params: Optional[int] = None, name: str = 'task parameter'
                       ) -> np.ndarray:
    """
    Task parameters as a float array (M, P) (a scalar or (P,) becomes one row).

    Raises
    ------
    ValueError
        If a value is not a number, is NaN/inf, or the row size is not ``n_params``.

    """
    try:
        arr = np.array(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f'{name} must be numbers, got {values!r:.80}') from None
    if arr.ndim == 0:
        arr = arr.reshape(1, 1)
    elif arr.ndim == 1:
        arr = arr.reshape(1, -1) if n_params is None or arr.size == n_params else arr[:, None]
    if arr.ndim != 2 or arr.size == 0:
        raise ValueError(f'{name} must be a number, a vector or a list of vectors, got shape '
                         f'{arr.shape}')
    if n_params is not None and arr.shape[1] != n_params:
        raise ValueError(f'{name} must have {n_params} value(s), got {arr.shape[1]}')
    return check_finite_array(name, arr)


@dataclass(frozen=True)
class GaussianProcess:
    """
    GP regression q (P,) -> y (Q,) with an RBF kernel; exact inverse of the Gram matrix.

    Attributes
    ----------
    inputs : (M, P) training task parameters
    outputs : (M, Q) training outputs
    max_covariance : c of the kernel (> 0)
    length_scale : l of the kernel, task-parameter units (> 0)
    noise : variance added to the Gram matrix's diagonal (0: interpolate exactly)
    prior_mean : (Q,) prior mean (zeros in the authors' GPR)

    """

    inputs: np.ndarray
    outputs: np.ndarray
    max_covariance: float = DEFAULT_MAX_COVARIANCE
    length_scale: float = DEFAULT_LENGTH_SCALE
    noise: float = 0.0
    prior_mean: Optional[np.ndarray] = None

    def __post_init__(self) -> None:
        x = as_task_parameters(self.inputs, name='GP inputs')
        y = np.array(self.outputs, dtype=float)
        y = check_finite_array('GP outputs', y.reshape(len(y), -1) if y.ndim != 2 else y,
                               (x.shape[0], None))
        for name in ('max_covariance', 'length_scale'):
            check_positive(f'GP {name}', getattr(self, name))
        if not (np.isfinite(self.noise) and self.noise >= 0):
            raise ValueError(f'GP noise must be >= 0, got {self.noise!r}')
        mean = np.zeros(y.shape[1]) if self.prior_mean is None else np.array(
            self.prior_mean, dtype=float).reshape(-1)
        if mean.shape != (y.shape[1],):
            raise ValueError(f'GP prior_mean must have {y.shape[1]} entries')
        gram = self.kernel(x, x) + self.noise * np.eye(len(x))
        if self.noise == 0.0 and np.linalg.cond(gram) > 1e12:
            raise ValueError('the task parameters are (nearly) identical for two '
                             'demonstrations; give distinct parameters or a GP noise > 0')
        alpha = np.linalg.solve(gram, y - mean)
        for name, value in (('inputs', x), ('outputs', y), ('prior_mean', mean),
                            ('_alpha', alpha)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)

    def kernel(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """k(a_i, b_j) for (M, P) and (K, P) -> (M, K)."""
        sq = np.sum((a[:, None, :] - b[None, :, :]) ** 2, axis=-1)
        return self.max_covariance * np.exp(-0.5 * sq / self.length_scale ** 2)

    def predict(self, query) -> np.ndarray:
        """Posterior mean at task parameters (K, P) or (P,) -> (K, Q) or (Q,)."""
        q = np.asarray(query, dtype=float)
        rows = as_task_parameters(q, self.inputs.shape[1])
        out = self.prior_mean + self.kernel(rows, self.inputs) @ self._alpha
        return out[0] if q.ndim <= 1 and rows.shape[0] == 1 else out
