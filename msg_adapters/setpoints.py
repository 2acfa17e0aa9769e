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
Setpoint messages the executor publishes, and the goal/state messages it reads.

Per tick the executor publishes one ``JointTrajectory`` point or one ``PoseStamped``. The
builders here allocate their message once and then only copy numbers into it: the sequence
fields are ``array.array('d')`` (what rclpy serializes directly, and what passes
``ROS_PYTHON_CHECK_FIELDS=1``), and the builder keeps numpy views onto their memory, so an
update is one ``numpy.copyto`` per field. Whole trajectories (the preview, the ``trajectory``
output mode) use `msg_adapters.joint_trajectory.build_joint_trajectory` and `build_path`.
"""
from __future__ import annotations

from array import array
from typing import Any, List, Optional, Sequence, Tuple

from msg_adapters.stamps import build_duration, build_time, sec_to_ns
import numpy as np


def _buffer_view(values: array) -> np.ndarray:
    # A writable numpy view onto the array.array's memory (no copy).
    return np.frombuffer(values, dtype=np.float64)


class JointSetpointBuilder:
    """
    A one-point ``JointTrajectory`` reused every tick.

    Parameters
    ----------
    names
        the D joint names
    period
        ``time_from_start`` of the point, s (one control period: the controller reaches
        the setpoint when the next one arrives)
    frame_id
        header frame (controllers ignore it)

    Notes
    -----
    ``header.stamp`` stays 0, which joint_trajectory_controller reads as "start now".

    """

    def __init__(self, names: Sequence[str], period: float, frame_id: str = '') -> None:
        from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

        names = [str(n) for n in names]
        if not names:
            raise ValueError('a joint setpoint needs at least one joint name')
        if not period > 0.0:
            raise ValueError(f'period must be positive, got {period!r}')
        n = len(names)
        msg = JointTrajectory()
        msg.header.frame_id = frame_id
        msg.joint_names = names
        point = JointTrajectoryPoint()
        point.positions = array('d', [0.0] * n)
        point.velocities = array('d', [0.0] * n)
        point.accelerations = array('d', [0.0] * n)
        point.time_from_start = build_duration(sec_to_ns(period))
        msg.points = [point]
        self.msg = msg
        self.n_dims = n
        # Read the fields back: rclpy may have stored copies of what was assigned.
        self._positions = _buffer_view(point.positions)
        self._velocities = _buffer_view(point.velocities)
        self._accelerations = _buffer_view(point.accelerations)

        # Built now, not at the first tick: the rosbags type store takes ~0.2 s to load.
        self._make_template()

    def update(self, positions: np.ndarray, velocities: np.ndarray,
               accelerations: np.ndarray) -> Any:
        """Copy (D,) positions (rad or m), velocities (/s), accelerations (/s^2); return msg."""
        np.copyto(self._positions, positions)
        np.copyto(self._velocities, velocities)
        np.copyto(self._accelerations, accelerations)
        return self.msg

    def update_serialized(self, positions: np.ndarray, velocities: np.ndarray,
                          accelerations: np.ndarray, time_from_start_ns: int = 0) -> bytes:
        """
        Return the same setpoint as CDR bytes, for ``Publisher.publish(bytes)``.

        Converting the Python message to C on every publish (names, nested points) costs more
        than the DMP step; the serialized message has a fixed layout for a fixed number of
        joints, so the numbers are written straight into a serialized template.
        ``time_from_start_ns`` > 0 states the interval the point covers (a late tick that
        advanced several periods says so); 0 keeps the one period of the constructor.
        """
        np.copyto(self._cdr_fields[0], positions)
        np.copyto(self._cdr_fields[1], velocities)
        np.copyto(self._cdr_fields[2], accelerations)
        duration = self._cdr_duration
        if time_from_start_ns > 0:
            duration[0], duration[1] = divmod(int(time_from_start_ns), 1_000_000_000)
        else:
            duration[0], duration[1] = self._period_duration
        return bytes(self._cdr)

    def _make_template(self) -> None:
        from msg_adapters.typestore import serialize_rclpy

        n = self.n_dims
        # Distinct sentinels locate each field's doubles in the serialized bytes.
        sentinels = [np.array([1.0e300 * (1.0 + 0.001 * (f * n + i)) for i in range(n)])
                     for f in range(3)]
        for view, values in zip((self._positions, self._velocities, self._accelerations),
                                sentinels):
            np.copyto(view, values)
        point = self.msg.points[0]
        period = (point.time_from_start.sec, point.time_from_start.nanosec)
        point.time_from_start.sec, point.time_from_start.nanosec = 1_987_654_321, 987_654_321
        template = bytearray(serialize_rclpy(self.msg))
        point.time_from_start.sec, point.time_from_start.nanosec = period
        if template[:2] != b'\x00\x01':
            raise ValueError('expected little-endian CDR from rclpy')
        fields = []
        for values in sentinels:
            offset = bytes(template).find(values.astype('<f8').tobytes())
            if offset < 0:
                raise ValueError('could not locate a setpoint field in the serialized message')
            fields.append(np.frombuffer(template, dtype='<f8', count=n, offset=offset))
        offset = bytes(template).find(np.array([1_987_654_321, 987_654_321],
                                               dtype='<u4').tobytes())
        if offset < 0:
            raise ValueError('could not locate time_from_start in the serialized message')
        self._cdr = template
        self._cdr_fields = fields
        # int32 sec, uint32 nanosec (both below 2^31 here, so one unsigned view serves).
        self._cdr_duration = np.frombuffer(template, dtype='<u4', count=2, offset=offset)
        self._period_duration = period
        self._cdr_duration[:] = period


class PoseSetpointBuilder:
    """A ``PoseStamped`` reused every tick."""

    def __init__(self, frame_id: str) -> None:
        from geometry_msgs.msg import PoseStamped

        self.msg = PoseStamped()
        self.msg.header.frame_id = str(frame_id)
        self.msg.pose.orientation.w = 1.0

    def update(self, position: np.ndarray, quaternion: Tuple[float, float, float, float],
               stamp_ns: int = 0) -> Any:
        """Position (3,) m and unit quaternion (x, y, z, w); return the message."""
        msg = self.msg
        if stamp_ns:
            sec, nanosec = divmod(int(stamp_ns), 1_000_000_000)
            msg.header.stamp.sec = sec
            msg.header.stamp.nanosec = nanosec
        p = msg.pose.position
        p.x, p.y, p.z = float(position[0]), float(position[1]), float(position[2])
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = quaternion
        return msg


def build_path(positions: np.ndarray, orientations: Optional[np.ndarray], frame_id: str,
               stamp_ns: int = 0, times: Optional[np.ndarray] = None) -> Any:
    """
    Return a ``nav_msgs/Path`` of N poses (the Cartesian preview).

    Parameters
    ----------
    positions
        (N, 3) m
    orientations
        (N, 4) unit quaternions x y z w, or None (identity)
    frame_id
        header frame of the path and every pose.
    stamp_ns
        header stamp of the path, ns.
    times
        (N,) s after ``stamp_ns`` for each pose's header stamp (default: all ``stamp_ns``)

    Raises
    ------
    ValueError
        If the shapes disagree.

    """
    from geometry_msgs.msg import PoseStamped
    from nav_msgs.msg import Path

    positions = np.asarray(positions, dtype=float)
    if positions.ndim != 2 or positions.shape[1] != 3:
        raise ValueError(f'positions must have shape (N, 3), got {positions.shape}')
    n = positions.shape[0]
    if orientations is not None:
        orientations = np.asarray(orientations, dtype=float)
        if orientations.shape != (n, 4):
            raise ValueError(f'orientations must have shape ({n}, 4), got {orientations.shape}')
    path = Path()
    path.header.frame_id = str(frame_id)
    path.header.stamp = build_time(stamp_ns)
    poses = []
    for i in range(n):
        pose = PoseStamped()
        pose.header.frame_id = str(frame_id)
        offset = 0 if times is None else sec_to_ns(times[i])
        pose.header.stamp = build_time(stamp_ns + offset)
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = (
            float(v) for v in positions[i])
        o = pose.pose.orientation
        if orientations is None:
            o.w = 1.0
        else:
            o.x, o.y, o.z, o.w = (float(v) for v in orientations[i])
        poses.append(pose)
    path.poses = poses
    return path


def joint_goal(msg: Any, names: Sequence[str]) -> Tuple[np.ndarray, List[str]]:
    """
    Return goal positions (D,) for the model's joints ``names`` and the extra names ignored.

    The message must name every model joint (a goal for a different robot or a typo must
    not be half-applied); joints the model does not have (a full-robot goal that also names
    a gripper) are ignored and returned, so the caller can say so.

    Raises
    ------
    ValueError
        Naming missing joints, a joint named twice, a position list of the wrong length, or
        NaN/inf among the model's joints.

    """
    msg_names = [str(n) for n in msg.name]
    values = np.asarray(msg.position, dtype=float)
    if values.shape != (len(msg_names),):
        raise ValueError(f'goal has {values.size} positions for {len(msg_names)} names')
    where = {n: i for i, n in enumerate(msg_names)}
    if len(where) != len(msg_names):
        raise ValueError(f'goal names a joint twice: {msg_names}')
    missing = [n for n in names if n not in where]
    if missing:
        raise ValueError(f'goal is missing joint(s) {missing} (it names {msg_names})')
    goal = values[[where[n] for n in names]]
    if not np.all(np.isfinite(goal)):
        raise ValueError(f'goal contains NaN or inf: {goal.tolist()}')
    extras = [n for n in msg_names if n not in set(names)]
    return goal, extras


def pose_goal(msg: Any, frame_id: str) -> Tuple[np.ndarray, np.ndarray]:
    """
    Position (3,) and unit quaternion (4,) of a PoseStamped-like goal in ``frame_id``.

    An empty ``header.frame_id`` is taken to mean ``frame_id``.

    Raises
    ------
    ValueError
        If the frame differs, a value is NaN/inf, or the quaternion has zero norm.

    """
    # The fields are read here rather than through msg_adapters.pose, which imports
    # core.preprocessing and scipy.signal: this runs in goal and state callbacks of the
    # executor, where a first-time import would stall the control loop (~0.8 s measured).
    p, o = msg.pose.position, msg.pose.orientation
    position = np.array((p.x, p.y, p.z), dtype=float)
    quaternion = np.array((o.x, o.y, o.z, o.w), dtype=float)
    frame = str(msg.header.frame_id).lstrip('/')
    if frame and frame != frame_id.lstrip('/'):
        raise ValueError(f'goal is in frame {frame!r}, the model moves in {frame_id!r}')
    if not (np.all(np.isfinite(position)) and np.all(np.isfinite(quaternion))):
        raise ValueError(f'goal contains NaN or inf: position {position.tolist()}, '
                         f'orientation {quaternion.tolist()}')
    norm = float(np.linalg.norm(quaternion))
    if norm < 1e-9:
        raise ValueError('goal orientation is a zero quaternion')
    return position, quaternion / norm


class TrajectorySerializer:
    """
    Whole ``JointTrajectory`` messages (N points, fixed joints) as CDR bytes, from arrays.

    Building N ``JointTrajectoryPoint`` objects and converting them for publishing costs
    ~70 us per point (~90 ms for a 1200-point plan, measured here): too slow to replan inside
    a 500 Hz loop. In CDR every point after the first has the same layout for D joints
    (positions, velocities, accelerations, an empty effort, time_from_start), so the message
    is a fixed prefix and N records, written here with strided numpy views into one reused
    buffer. The layout is read from a 2-point template serialized by rosbags (exact, and
    accepted by strict readers).

    Parameters
    ----------
    names
        the D joint names
    frame_id
        header frame

    """

    def __init__(self, names: Sequence[str], frame_id: str = '') -> None:
        from msg_adapters.joint_trajectory import build_joint_trajectory
        from msg_adapters.typestore import serialize_rclpy

        names = [str(n) for n in names]
        n = len(names)
        if n == 0:
            raise ValueError('a joint trajectory needs at least one joint name')
        self.n_dims = n
        sentinels = [np.array([[1.0e300 * (1.0 + 0.001 * (p * 3 * n + f * n + i))
                                for i in range(n)] for p in range(2)]) for f in range(3)]
        msg = build_joint_trajectory(names, np.array([0.5, 1.5]), *sentinels, frame_id=frame_id)
        raw = serialize_rclpy(msg)
        if raw[:2] != b'\x00\x01':
            raise ValueError('expected little-endian CDR')

        def find(values: np.ndarray) -> int:
            offset = raw.find(values.astype('<f8').tobytes())
            if offset < 0:
                raise ValueError('could not locate a trajectory field in the template')
            return offset

        # [point][field] offsets of the doubles; a point starts at its positions' length.
        offs = [[find(sentinels[f][p]) for f in range(3)] for p in range(2)]
        starts = []
        for p in range(2):
            o = offs[p][0]
            length_at = o - 4 if int.from_bytes(raw[o - 4:o], 'little') == n else o - 8
            if int.from_bytes(raw[length_at:length_at + 4], 'little') != n:
                raise ValueError('unexpected JointTrajectory layout')
            starts.append(length_at)
        # Bytes of each point after the first (the first may carry 4 bytes of padding).
        self._record = len(raw) - starts[1]
        if self._record != 24 * n + 32:
            raise ValueError('unexpected JointTrajectory record layout')
        self._count_at = starts[0] - 4
        self._first = raw[:starts[1]]
        self._point = raw[starts[1]:]
        self._first_fields = [o - starts[0] for o in offs[0]]
        self._fields = [o - starts[1] for o in offs[1]]
        self._capacity = 0
        self._buffer = bytearray()

    def _reserve(self, n_points: int) -> None:
        if n_points <= self._capacity:
            return
        cap = max(n_points, 2 * self._capacity)
        rest = np.frombuffer(self._point, dtype=np.uint8)
        self._buffer = bytearray(self._first + np.tile(rest, cap - 1).tobytes())
        self._capacity = cap

    def serialize(self, stamp_ns: int, times: np.ndarray, positions: np.ndarray,
                  velocities: np.ndarray, accelerations: np.ndarray) -> bytes:
        """
        CDR bytes of the trajectory.

        ``times`` (N,) s after ``stamp_ns`` (ns, ROS time; 0: "start now"), (N, D) positions,
        velocities, accelerations.

        Raises
        ------
        ValueError
            If shapes disagree, N is 0, or times are negative or not increasing.

        """
        times = np.asarray(times, dtype=float)
        m, n = times.size, self.n_dims
        arrays = [np.asarray(a, dtype=float) for a in (positions, velocities, accelerations)]
        if m == 0 or any(a.shape != (m, n) for a in arrays):
            raise ValueError(f'a trajectory needs (N, {n}) arrays for N = {m} > 0 times')
        if times[0] < 0.0 or np.any(np.diff(times) <= 0.0):
            raise ValueError('times must be non-negative and increasing')
        self._reserve(m)
        buf = self._buffer
        # header.stamp is the first field, after the 4-byte encapsulation header.
        np.frombuffer(buf, dtype='<i4', count=2, offset=4)[:] = divmod(int(stamp_ns),
                                                                       1_000_000_000)
        np.frombuffer(buf, dtype='<u4', count=1, offset=self._count_at)[0] = m
        ns = np.rint(times * 1e9).astype(np.int64)
        base = self._count_at + 4
        first_ns = divmod(int(ns[0]), 1_000_000_000)
        for f in range(3):
            np.frombuffer(buf, dtype='<f8', count=n,
                          offset=base + self._first_fields[f])[:] = arrays[f][0]
        rec = self._record
        tail0 = len(self._first) - 8
        np.frombuffer(buf, dtype='<i4', count=2, offset=tail0)[:] = first_ns
        if m > 1:
            region = np.frombuffer(buf, dtype=np.uint8, count=(m - 1) * rec,
                                   offset=len(self._first)).reshape(m - 1, rec)
            for f in range(3):
                lo = self._fields[f]
                region[:, lo:lo + 8 * n] = arrays[f][1:].astype('<f8').view(np.uint8) \
                    .reshape(m - 1, 8 * n)
            stamps = np.empty((m - 1, 2), dtype='<i4')
            stamps[:, 0], stamps[:, 1] = np.divmod(ns[1:], 1_000_000_000)
            region[:, rec - 8:] = stamps.view(np.uint8)
        return bytes(memoryview(buf)[:len(self._first) + (m - 1) * rec])
