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
Interim quaternion helpers of the orientation DMP: replace by core.rotations at merge.

house-core's ``dmp_glde_ros/core/rotations.py`` holds every quaternion operation; until it is
merged the orientation DMP uses these, one to one (quaternions (..., 4), x y z w):

=================  =====================================
here               core.rotations
=================  =====================================
``multiply``       ``multiply``
``conjugate``      ``conjugate``
``continuous``     ``continuous``
``slerp``          ``slerp``
``log(q)``         ``2.0 * log(q)``  (there: half angle)
``exp(v)``         ``exp(0.5 * v)``
``hemisphere``     none yet: move it there with the swap
=================  =====================================

Here ``log`` returns the rotation vector (angle in [0, 2 pi], not wrapped) and ``exp`` takes one.
"""
from __future__ import annotations

import numpy as np

# Below this cos(half angle) two orientations count as exactly 180 deg apart (tie-break).
TIE = 1e-12


def multiply(a, b) -> np.ndarray:
    """Return the Hamilton product a * b of quaternions (..., 4)."""
    ax, ay, az, aw = np.moveaxis(np.asarray(a, dtype=float), -1, 0)
    bx, by, bz, bw = np.moveaxis(np.asarray(b, dtype=float), -1, 0)
    return np.stack([aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw,
                     aw * bw - ax * bx - ay * by - az * bz], axis=-1)


def conjugate(q) -> np.ndarray:
    """Return the conjugates (inverses of unit quaternions), (..., 4)."""
    q = np.array(q, dtype=float)
    q[..., :3] *= -1.0
    return q


def continuous(q) -> np.ndarray:
    """Return a copy of q (N, 4) with signs flipped so consecutive samples share a hemisphere."""
    q = np.array(q, dtype=float)
    dots = np.einsum('ij,ij->i', q[1:], q[:-1])
    flips = np.concatenate([[False], np.cumsum(dots < 0.0) % 2 == 1])
    q[flips] *= -1.0
    return q


def log(q) -> np.ndarray:
    """Return the rotation vectors (..., 3) of unit quaternions (..., 4), angle in [0, 2 pi]."""
    q = np.asarray(q, dtype=float)
    vector = q[..., :3]
    sin_half = np.linalg.norm(vector, axis=-1)
    half = np.arctan2(sin_half, q[..., 3])
    # Near the identity theta / sin(theta) -> 1 / w; near -1 (a full turn) the axis is lost.
    small = (sin_half < 1e-8) & (q[..., 3] > 0.0)
    safe = np.where(small | (sin_half == 0.0), 1.0, sin_half)
    scale = np.where(small, 2.0 / np.where(small, q[..., 3], 1.0), 2.0 * half / safe)
    return vector * scale[..., None]


def exp(v) -> np.ndarray:
    """Return the unit quaternions (..., 4) of rotation vectors v (..., 3)."""
    v = np.asarray(v, dtype=float)
    half = 0.5 * np.linalg.norm(v, axis=-1)
    small = half < 1e-8
    sinc = np.where(small, 1.0 - half * half / 6.0, np.sin(half) / np.where(small, 1.0, half))
    return np.concatenate([0.5 * v * sinc[..., None], np.cos(half)[..., None]], axis=-1)


def slerp(q0, q1, fraction) -> np.ndarray:
    """Return the spherical interpolation from q0 to q1 (..., 4), the short way round."""
    q0 = np.asarray(q0, dtype=float)
    q1 = np.asarray(q1, dtype=float)
    fraction = np.asarray(fraction, dtype=float)[..., None]
    dot = np.sum(q0 * q1, axis=-1, keepdims=True)
    q1 = np.where(dot < 0.0, -q1, q1)
    dot = np.abs(dot)
    near = dot > 0.9995
    theta = np.arccos(np.where(near, 0.0, np.minimum(dot, 1.0)))
    sin_theta = np.where(near, 1.0, np.sin(theta))
    a = np.where(near, 1.0 - fraction, np.sin((1.0 - fraction) * theta) / sin_theta)
    b = np.where(near, fraction, np.sin(fraction * theta) / sin_theta)
    out = a * q0 + b * q1
    return out / np.linalg.norm(out, axis=-1, keepdims=True)


def hemisphere(reference: np.ndarray, q: np.ndarray) -> np.ndarray:
    """
    Return q or -q (4,), whichever makes reference * q^-1 the short way (w >= 0).

    Exactly 180 deg apart (|w| <= 1e-12) the sign is the one whose rotation axis has its first
    non-zero component positive: a fixed, deterministic choice.
    """
    w = float(np.dot(reference, q))
    if abs(w) <= TIE:
        vector = multiply(reference, conjugate(q))[:3]
        nonzero = vector[np.abs(vector) > TIE]
        return -q if nonzero.size and nonzero[0] < 0.0 else q
    return -q if w < 0.0 else q
