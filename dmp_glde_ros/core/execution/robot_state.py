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
What the executor knows about the robot's measured state, and whether it may start from it.

`StateMonitor` takes every robot state message the executor's subscription delivers (already
reduced to the model's dimensions) and keeps the newest usable one. It refuses to let a
movement start blind: `StateMonitor.usable` answers with the state or one sentence saying
why not. The rules (each a parameter of the executor, see docs/executor.md):

- complete and finite: every model dimension present (the caller checks names), no NaN/inf;
- fresh: stamped no older than ``max_age`` (s) against the node's clock, and not in the
  future by more than ``future_tolerance``; an unstamped message (stamp 0) is judged by its
  receive time;
- in order: a message stamped older than the newest one accepted does not replace it (a late
  delivery, a second bag replay), it is counted;
- consistent: two publishers on the state topic that disagree (their messages alternate and
  differ by more than ``conflict_tolerance``) are detected; starting is refused while the last
  conflict is more recent than ``max_age``.

Times are integers in ns. Pure Python and numpy: the executor calls it from its callbacks.
"""
from __future__ import annotations

from typing import Optional, Tuple

import numpy as np


class StateMonitor:
    """
    The newest usable robot state and the bookkeeping behind `usable`.

    Parameters
    ----------
    conflict_tolerance
        two states differing by more than this (max over dimensions, rad or m) from
        interleaved publishers are a conflict

    """

    def __init__(self, conflict_tolerance: float = 0.02) -> None:
        if not conflict_tolerance > 0.0:
            raise ValueError(f'conflict_tolerance must be > 0, got {conflict_tolerance!r}')
        self.conflict_tolerance = float(conflict_tolerance)
        self.clear()

    def clear(self) -> None:
        """Forget every state (a model for another robot was installed)."""
        self.values: Optional[np.ndarray] = None
        self.orientation: Optional[np.ndarray] = None
        self.stamp_ns = 0          # header stamp of the newest state (0: unstamped)
        self.receive_ns = 0        # node-clock receive time of the newest state
        self.sequence = -1         # publication sequence number of the newest state
        self.out_of_order = 0      # states dropped for being older than the newest
        self.conflicts = 0
        self.conflict_ns = 0       # receive time of the last conflict
        self.conflict_detail = ''
        self.last_refusal = ''     # why the caller refused the last state ('' if none)

    def update(self, values: np.ndarray, stamp_ns: int, receive_ns: int,
               sequence: int = -1, orientation: Optional[np.ndarray] = None) -> bool:
        """
        Offer a state (D,) stamped ``stamp_ns`` and received at ``receive_ns``.

        ``sequence`` is the message's publication sequence number (-1 if unknown): a number
        that does not increase comes from another publisher. Returns whether it was taken.

        Raises
        ------
        ValueError
            If ``values`` (or ``orientation``) holds NaN or inf.

        """
        values = np.asarray(values, dtype=float)
        if not np.all(np.isfinite(values)):
            raise ValueError(f'state contains NaN or inf: {values.tolist()}')
        if orientation is not None and not np.all(np.isfinite(orientation)):
            raise ValueError(f'state orientation contains NaN or inf: {list(orientation)}')
        previous = self.values
        if previous is not None and previous.shape == values.shape:
            other_source = 0 <= sequence <= self.sequence
            gap = float(np.max(np.abs(values - previous))) if values.size else 0.0
            if other_source and gap > self.conflict_tolerance:
                self.conflicts += 1
                self.conflict_ns = int(receive_ns)
                self.conflict_detail = (f'two publishers disagree by {gap:.3g} (more than '
                                        f'{self.conflict_tolerance:g})')
            if stamp_ns and self.stamp_ns and stamp_ns < self.stamp_ns:
                self.out_of_order += 1
                return False
        self.values = values.copy()
        self.orientation = None if orientation is None else np.array(orientation, dtype=float)
        self.stamp_ns = int(stamp_ns)
        self.receive_ns = int(receive_ns)
        self.sequence = int(sequence)
        return True

    def age(self, now_ns: int) -> float:
        """Return how old (s) the newest state is: by its stamp, else by its receive time."""
        reference = self.stamp_ns or self.receive_ns
        return (int(now_ns) - reference) * 1e-9

    def usable(self, now_ns: int, max_age: float,
               future_tolerance: float = 0.1) -> Tuple[Optional[np.ndarray], str]:
        """
        Return (the state to start from, '') or (None, why it cannot be used).

        Parameters
        ----------
        now_ns
            the node clock now, ns (ROS time: it is what the stamps refer to)
        max_age
            oldest acceptable state, s
        future_tolerance
            a stamp this far ahead of ``now_ns`` (s) is still accepted

        """
        if self.values is None:
            return None, 'no robot state has arrived' + (
                f' (the last one was refused: {self.last_refusal})' if self.last_refusal
                else '')
        age = self.age(now_ns)
        if age < -future_tolerance:
            return None, (f'the latest robot state is stamped {-age:.3g} s in the future '
                          '(clocks out of sync?)')
        if age > max_age:
            return None, f'the latest robot state is {age:.3g} s old (limit {max_age:g} s)'
        if self.conflicts and (int(now_ns) - self.conflict_ns) * 1e-9 <= max_age:
            return None, f'the robot state is inconsistent: {self.conflict_detail}'
        return self.values, ''
