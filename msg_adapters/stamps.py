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
ROS time stamps (``builtin_interfaces/Time`` and ``Duration``) <-> seconds and nanoseconds.

Duck-typed: anything with integer ``sec`` and ``nanosec`` attributes works, which covers both
rosbags-deserialized messages and rclpy messages.
"""
from __future__ import annotations

from typing import Any, Tuple

_NS_PER_S = 1_000_000_000


def stamp_to_ns(stamp: Any) -> int:
    """Nanoseconds of a ``Time``/``Duration``-like object (``sec``, ``nanosec``)."""
    return int(stamp.sec) * _NS_PER_S + int(stamp.nanosec)


def ns_to_sec_nanosec(ns: int) -> Tuple[int, int]:
    """
    Split nanoseconds into ``(sec, nanosec)`` with ``0 <= nanosec < 1e9``.

    Raises
    ------
    ValueError
        If ``ns`` is negative (ROS ``Time`` cannot represent it).

    """
    ns = int(ns)
    if ns < 0:
        raise ValueError(f'time stamp must be non-negative, got {ns} ns')
    return ns // _NS_PER_S, ns % _NS_PER_S


def sec_to_ns(seconds: float) -> int:
    """Nanoseconds nearest to ``seconds`` (rounding, so 0.1 s gives exactly 100000000)."""
    return int(round(float(seconds) * _NS_PER_S))


def build_time(ns: int) -> Any:
    """
    Return a ``builtin_interfaces.msg.Time`` (rclpy) for ``ns`` nanoseconds.

    Imports the rclpy message class lazily so this module loads without ROS.
    """
    from builtin_interfaces.msg import Time

    sec, nanosec = ns_to_sec_nanosec(ns)
    return Time(sec=sec, nanosec=nanosec)


def build_duration(ns: int) -> Any:
    """Return a ``builtin_interfaces.msg.Duration`` (rclpy) for ``ns`` >= 0 nanoseconds."""
    from builtin_interfaces.msg import Duration

    sec, nanosec = ns_to_sec_nanosec(ns)
    return Duration(sec=sec, nanosec=nanosec)
