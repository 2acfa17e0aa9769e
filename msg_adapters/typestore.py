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
The rosbags type store pinned to ROS 2 Jazzy, and rclpy messages -> rosbags messages / CDR.

Message knowledge shared by the bag reader and writer (`dmp_glde_ros.io`) and the setpoint
serializers (`msg_adapters.setpoints`). Needs no rclpy: rclpy messages are converted field by
field through their ``get_fields_and_field_types``.
"""
from __future__ import annotations

from typing import Any, Dict, Optional

import numpy as np
from rosbags.typesys import get_typestore, Stores

_TYPESTORE = None


def jazzy_typestore():
    """Return the rosbags type store pinned to ROS 2 Jazzy ("latest" is a newer distribution)."""
    global _TYPESTORE
    if _TYPESTORE is None:
        _TYPESTORE = get_typestore(Stores.ROS2_JAZZY)
    return _TYPESTORE


def normalize_msgtype(msgtype: str) -> str:
    """``'pkg/Type'`` or ``'pkg/msg/Type'`` -> ``'pkg/msg/Type'``."""
    parts = str(msgtype).split('/')
    if len(parts) == 2:
        return f'{parts[0]}/msg/{parts[1]}'
    return str(msgtype)


def rclpy_msgtype(msg: Any) -> Optional[str]:
    """``'pkg/msg/Type'`` of an rclpy message object, or None if it is not one."""
    cls = type(msg)
    if not hasattr(cls, 'get_fields_and_field_types'):
        return None
    package = cls.__module__.split('.')[0]
    return f'{package}/msg/{cls.__name__}'


def to_rosbags(msg: Any, typestore=None) -> Any:
    """
    Convert an rclpy message to the rosbags message class of the same type.

    Numeric sequences (``array.array`` in rclpy) become numpy arrays of the same dtype.
    """
    typestore = typestore or jazzy_typestore()
    msgtype = rclpy_msgtype(msg)
    if msgtype is None:
        raise ValueError(f'{type(msg).__name__} is not an rclpy message')
    cls = typestore.types[msgtype]
    values: Dict[str, Any] = {}
    for name in type(msg).get_fields_and_field_types():
        value = getattr(msg, name)
        if rclpy_msgtype(value) is not None:
            value = to_rosbags(value, typestore)
        elif isinstance(value, (list, tuple)) and value and rclpy_msgtype(value[0]):
            value = [to_rosbags(v, typestore) for v in value]
        elif isinstance(value, (bytes, bytearray)):
            value = np.frombuffer(value, dtype=np.uint8).copy()
        elif not isinstance(value, (str, list, tuple, bool, int, float)):
            value = np.array(value)
        values[name] = value
    return cls(**values)


def serialize_rclpy(msg: Any) -> bytes:
    """
    Little-endian CDR bytes of an rclpy message, serialized by rosbags.

    rosbags' serializer, not rclpy's: rmw_serialize leaves uninitialized padding and 4 extra
    bytes at the end, which strict readers (rosbags) reject in a recorded bag.
    """
    msgtype = rclpy_msgtype(msg)
    if msgtype is None:
        raise ValueError(f'{type(msg).__name__} is not an rclpy message')
    return bytes(jazzy_typestore().serialize_cdr(to_rosbags(msg), msgtype))
