"""``sensor_msgs/JointState`` <-> numpy.

Works on any object with the JointState field names (``header.stamp``, ``name``,
``position``, ...): rosbags-deserialized messages carry numpy arrays, rclpy messages carry
``array.array``; both go through ``numpy.asarray`` without a copy.

Selecting joints by name is the per-message cost that matters when converting a bag of
100 000 messages, so `JointStateSelector` caches the name -> index mapping and recomputes it
only when a message's name list differs from the previous one.
"""
from __future__ import annotations

from typing import Any, Optional, Sequence

import numpy as np


class JointStateSelector:
    """Pick the positions of named joints, in a fixed order, out of JointState messages.

    Parameters
    ----------
    joint_names : names of the D joints to extract, in output order; ``None`` takes all
        joints of the first message, in its order.

    Notes
    -----
    Extra joints in a message are ignored. A message that has none of the selected joints
    (another publisher on the same topic, e.g. a gripper) is reported by `select` returning
    ``None``; one that has only some of them raises.
    """

    def __init__(self, joint_names: Optional[Sequence[str]] = None) -> None:
        if joint_names is not None:
            joint_names = tuple(str(n) for n in joint_names)
            if not joint_names:
                raise ValueError('joint_names must not be empty')
            if len(set(joint_names)) != len(joint_names):
                raise ValueError(f'joint_names has duplicates: {list(joint_names)}')
        self._names: Optional[tuple] = joint_names
        self._last_msg_names: Optional[list] = None
        self._index: Optional[np.ndarray] = None

    @property
    def joint_names(self) -> tuple:
        """The selected joint names (empty until the first message when chosen from it)."""
        return self._names or ()

    def _update_index(self, msg_names: Sequence[str]) -> Optional[np.ndarray]:
        if self._names is None:
            if len(msg_names) == 0:
                raise ValueError('JointState has an empty name list; cannot choose joints')
            self._names = tuple(msg_names)
        where = {n: i for i, n in enumerate(msg_names)}
        missing = [n for n in self._names if n not in where]
        if len(missing) == len(self._names):
            return None
        if missing:
            raise ValueError(
                f'JointState is missing joint(s) {missing}; it has {list(msg_names)}')
        return np.array([where[n] for n in self._names], dtype=np.intp)

    def select(self, msg: Any, field: str = 'position') -> Optional[np.ndarray]:
        """Values of ``field`` for the selected joints, shape (D,), or ``None``.

        Parameters
        ----------
        msg : JointState-like message.
        field : ``'position'`` (rad or m), ``'velocity'`` or ``'effort'``.

        Returns
        -------
        (D,) float array (a new array), or ``None`` when the message has none of the
        selected joints.

        Raises
        ------
        ValueError
            If the message has only some of the selected joints, or ``field`` is shorter
            than its name list.
        """
        names = msg.name
        # List equality on a handful of short strings is far cheaper than rebuilding the map.
        if names != self._last_msg_names:
            self._index = self._update_index(names)
            self._last_msg_names = list(names)
        if self._index is None:
            return None
        values = np.asarray(getattr(msg, field), dtype=float)
        if values.shape[0] != len(names):
            raise ValueError(
                f'JointState.{field} has {values.shape[0]} values for {len(names)} names')
        return values[self._index]


def joint_positions(msg: Any, joint_names: Optional[Sequence[str]] = None) -> np.ndarray:
    """Positions (D,) of ``joint_names`` (default: all, message order) in one JointState.

    Raises
    ------
    ValueError
        If a named joint is missing from the message.
    """
    values = JointStateSelector(joint_names).select(msg)
    if values is None:
        raise ValueError(f'JointState has none of the joints {list(joint_names or ())}; '
                         f'it has {list(msg.name)}')
    return values


def build_joint_state(names: Sequence[str], positions: Sequence[float],
                      velocities: Optional[Sequence[float]] = None, stamp_ns: int = 0,
                      frame_id: str = '') -> Any:
    """An rclpy ``sensor_msgs.msg.JointState``.

    Parameters
    ----------
    names : D joint names.
    positions : (D,) rad or m.
    velocities : (D,) per s, or None for an empty velocity field.
    stamp_ns : header stamp, ns.

    Raises
    ------
    ValueError
        If the lengths of ``names``, ``positions`` and ``velocities`` differ.
    """
    from array import array

    from sensor_msgs.msg import JointState

    from msg_adapters.stamps import build_time

    names = [str(n) for n in names]
    positions = np.asarray(positions, dtype=float).ravel()
    if positions.size != len(names):
        raise ValueError(f'positions has {positions.size} values for {len(names)} names')
    msg = JointState()
    msg.header.stamp = build_time(stamp_ns)
    msg.header.frame_id = frame_id
    msg.name = names
    # Sequence fields get array.array: numpy arrays fail with ROS_PYTHON_CHECK_FIELDS=1.
    msg.position = array('d', positions.tolist())
    if velocities is not None:
        velocities = np.asarray(velocities, dtype=float).ravel()
        if velocities.size != len(names):
            raise ValueError(
                f'velocities has {velocities.size} values for {len(names)} names')
        msg.velocity = array('d', velocities.tolist())
    return msg
