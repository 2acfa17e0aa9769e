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
``trajectory_msgs/JointTrajectory`` <-> numpy.

A planned trajectory can serve as a demonstration (one message = one demonstration), and the
executor sends its setpoints as JointTrajectory messages.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence, Tuple

from msg_adapters.stamps import stamp_to_ns
import numpy as np


def joint_trajectory_to_arrays(msg: Any, joint_names: Optional[Sequence[str]] = None
                               ) -> Tuple[np.ndarray, np.ndarray, tuple]:
    """
    Points of a JointTrajectory-like message as arrays.

    Parameters
    ----------
    msg
        message with ``joint_names`` and ``points[i].positions`` / ``time_from_start``.
    joint_names
        joints to extract, in output order; ``None`` takes all, message order.

    Returns
    -------
    times_from_start : (N,) s, ``points[i].time_from_start``.
    positions : (N, D) rad or m.
    names : the D joint names.

    Raises
    ------
    ValueError
        If the message has no points, a named joint is missing, or a point's positions do
        not match ``joint_names`` in length.

    """
    msg_names = [str(n) for n in msg.joint_names]
    names = tuple(msg_names) if joint_names is None else tuple(str(n) for n in joint_names)
    where = {n: i for i, n in enumerate(msg_names)}
    missing = [n for n in names if n not in where]
    if missing:
        raise ValueError(f'JointTrajectory is missing joint(s) {missing}; '
                         f'it has {msg_names}')
    if not names:
        raise ValueError('JointTrajectory has no joint_names')
    points = msg.points
    if len(points) == 0:
        raise ValueError('JointTrajectory has no points')
    index = np.array([where[n] for n in names], dtype=np.intp)
    times = np.empty(len(points))
    positions = np.empty((len(points), len(names)))
    for i, point in enumerate(points):
        values = np.asarray(point.positions, dtype=float)
        if values.shape[0] != len(msg_names):
            raise ValueError(f'JointTrajectory point {i} has {values.shape[0]} positions '
                             f'for {len(msg_names)} joint_names')
        positions[i] = values[index]
        times[i] = stamp_to_ns(point.time_from_start) * 1e-9
    return times, positions, names


def build_joint_trajectory(names: Sequence[str], times_from_start: np.ndarray,
                           positions: np.ndarray, velocities: Optional[np.ndarray] = None,
                           accelerations: Optional[np.ndarray] = None, stamp_ns: int = 0,
                           frame_id: str = '') -> Any:
    """
    Return an rclpy ``trajectory_msgs.msg.JointTrajectory``.

    Parameters
    ----------
    names
        D joint names.
    times_from_start
        (N,) s, non-negative and increasing.
    positions
        (N, D) rad or m.
    velocities, accelerations
        (N, D) per s and per s^2, or None to leave them empty.
    stamp_ns
        header stamp, ns (0 means "start now" for ros2_control).
    frame_id
        header frame.

    Raises
    ------
    ValueError
        If shapes disagree or ``times_from_start`` is negative or not increasing.

    """
    from array import array

    from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

    from msg_adapters.stamps import build_duration, build_time, sec_to_ns

    names = [str(n) for n in names]
    times = np.asarray(times_from_start, dtype=float).ravel()
    positions = np.asarray(positions, dtype=float)
    if positions.ndim == 1:
        positions = positions[None, :]
    if positions.shape != (times.size, len(names)):
        raise ValueError(f'positions must have shape ({times.size}, {len(names)}), '
                         f'got {positions.shape}')
    if np.any(times < 0.0) or np.any(np.diff(times) <= 0.0):
        raise ValueError('times_from_start must be non-negative and increasing')
    extra = {}
    for label, values in (('velocities', velocities), ('accelerations', accelerations)):
        if values is not None:
            values = np.asarray(values, dtype=float).reshape(positions.shape[0], -1)
            if values.shape != positions.shape:
                raise ValueError(f'{label} must have shape {positions.shape}, '
                                 f'got {values.shape}')
            extra[label] = values
    msg = JointTrajectory()
    msg.header.stamp = build_time(stamp_ns)
    msg.header.frame_id = frame_id
    msg.joint_names = names
    points = []
    for i in range(times.size):
        point = JointTrajectoryPoint()
        # array.array, not numpy: numpy fails the field checks of ROS_PYTHON_CHECK_FIELDS=1.
        point.positions = array('d', positions[i].tolist())
        for label, values in extra.items():
            setattr(point, label, array('d', values[i].tolist()))
        point.time_from_start = build_duration(sec_to_ns(times[i]))
        points.append(point)
    msg.points = points
    return msg
