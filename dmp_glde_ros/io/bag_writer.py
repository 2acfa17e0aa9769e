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
Writing rosbag2 recordings with rosbags: `BagRecorder`.

Used to make the sample bags and test bags, and by the trainer to record live
demonstrations. It accepts already-serialized CDR bytes, rosbags message objects, or rclpy
message objects (converted field by field, so no rclpy import is needed here). A bag is
written under a temporary name and renamed when closed, so a crash never leaves a
half-written bag at the requested path.
"""
from __future__ import annotations

import os
from pathlib import Path
import shutil
from typing import Any, Dict

from msg_adapters.typestore import jazzy_typestore, normalize_msgtype, rclpy_msgtype, to_rosbags
from rosbags.rosbag2 import StoragePlugin, Writer

STORAGES = {'sqlite3': StoragePlugin.SQLITE3, 'mcap': StoragePlugin.MCAP}
COMPRESSIONS = ('none', 'file', 'message')


class BagRecorder:
    """
    Write messages of declared topics into a new rosbag2 bag.

    Parameters
    ----------
    path
        bag directory to create; must not exist.
    storage
        ``'sqlite3'`` or ``'mcap'``.
    compression
        ``'none'``, ``'file'`` or ``'message'`` (zstd).
    version
        metadata version, 8 or 9 (Jazzy writes 9).

    Examples
    --------
    >>> with BagRecorder('demo_bag', 'mcap') as bag:          # doctest: +SKIP
    ...     bag.add_topic('/joint_states', 'sensor_msgs/msg/JointState')
    ...     bag.write('/joint_states', stamp_ns, msg)

    """

    def __init__(self, path: str | os.PathLike, storage: str = 'sqlite3',
                 compression: str = 'none', version: int = 9) -> None:
        self.path = Path(path)
        if self.path.exists():
            raise ValueError(f'bag path {str(self.path)!r} already exists; not overwriting')
        if storage not in STORAGES:
            raise ValueError(f'storage must be one of {sorted(STORAGES)}, got {storage!r}')
        if compression not in COMPRESSIONS:
            raise ValueError(f'compression must be one of {COMPRESSIONS}, got {compression!r}')
        if version not in (8, 9):
            raise ValueError(f'version must be 8 or 9, got {version!r}')
        self.typestore = jazzy_typestore()
        self._staging = self.path.parent / f'.{self.path.name}.partial-{os.getpid()}'
        self._staging.mkdir(parents=True)
        self._writer = Writer(self._staging / self.path.name, version=version,
                              storage_plugin=STORAGES[storage])
        if compression != 'none':
            from rosbags.rosbag2 import CompressionFormat, CompressionMode

            mode = CompressionMode.FILE if compression == 'file' else CompressionMode.MESSAGE
            self._writer.set_compression(mode, CompressionFormat.ZSTD)
        self._writer.open()
        self._connections: Dict[str, Any] = {}
        self._types: Dict[str, str] = {}
        self.closed = False

    def add_topic(self, topic: str, msgtype: str) -> None:
        """Declare ``topic`` carrying ``msgtype`` (``pkg/msg/Type``), known to Jazzy."""
        msgtype = normalize_msgtype(msgtype)
        if msgtype not in self.typestore.types:
            raise ValueError(f'message type {msgtype!r} is not in the ROS 2 Jazzy typestore')
        if topic in self._connections:
            raise ValueError(f'topic {topic!r} already added')
        self._connections[topic] = self._writer.add_connection(
            topic, msgtype, typestore=self.typestore)
        self._types[topic] = msgtype

    def serialize(self, topic: str, message: Any) -> bytes | memoryview:
        """CDR bytes of ``message`` for ``topic`` (bytes pass through unchanged)."""
        if isinstance(message, (bytes, bytearray, memoryview)):
            return message
        if rclpy_msgtype(message) is not None:
            message = to_rosbags(message, self.typestore)
        return self.typestore.serialize_cdr(message, self._types[topic])

    def write(self, topic: str, timestamp_ns: int, message: Any) -> None:
        """
        Append ``message`` to ``topic`` with receive time ``timestamp_ns``.

        ``message`` is CDR bytes, a rosbags message object or an rclpy message.
        """
        if topic not in self._connections:
            raise ValueError(f'topic {topic!r} was not added; added: {sorted(self._types)}')
        self._writer.write(self._connections[topic], int(timestamp_ns),
                           self.serialize(topic, message))

    def close(self) -> Path:
        """Finish the bag (metadata, index) and move it to ``path``; returns ``path``."""
        if not self.closed:
            self._writer.close()
            os.replace(self._staging / self.path.name, self.path)
            self._staging.rmdir()
            self.closed = True
        return self.path

    def abort(self) -> None:
        """Discard everything written."""
        if not self.closed:
            try:
                self._writer.abort()
            finally:
                shutil.rmtree(self._staging, ignore_errors=True)
                self.closed = True

    def __enter__(self) -> 'BagRecorder':
        return self

    def __exit__(self, exc_type, exc, tb) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()
