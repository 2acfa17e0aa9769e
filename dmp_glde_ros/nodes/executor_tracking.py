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
The executor's closed loop: tracking error, phase stopping, the tracking watchdog.

A mixin of `ExecutorNode` (which owns the attributes used here; the math is
`dmp_glde_ros.core.phase_stopping`):

- every setpoint sent is recorded with the ROS time it is due at the robot (a streamed point
  after its ``time_from_start``; a plan's points at its stamp plus theirs, replacing what
  was recorded, as the controller replaces its trajectory);
- every robot state is compared with the setpoint due at its ``header.stamp`` minus
  ``tracking_delay`` (the robot's known lag): the tracking error e (Euclidean over the
  dimensions; Cartesian: the position, in m);
- with ``phase_stop_gain`` alpha_e > 0 the movement runs on a `PhaseStoppingStepper`, whose
  time advances by kappa = 1 / (1 + alpha_e |e|^2) periods per tick;
- with ``max_tracking_error`` > 0, an error beyond it holds the last setpoint sent (zero
  velocity) at the next tick and ends the movement in state ``tracking_error``.
"""
from __future__ import annotations

import math
from typing import Any, Dict, Optional

from dmp_glde_ros.core.phase_stopping import PhaseStoppingStepper, SetpointHistory
from dmp_glde_ros.core.phase_stopping import time_scaling
from dmp_glde_ros.core.stepper import OnlineStepper
import numpy as np

#: The state a movement ends in when the watchdog stops it.
TRACKING_ERROR_STATE = 'tracking_error'
# Re-send a trajectory-mode plan once the DMP lags it by this many periods, at most every
# _REPLAN_INTERVAL s (a plan of 2 s at 100 Hz costs ~2 ms: bench/bench_phase_stopping.py). The
# robot follows the old plan until the new one arrives: the DMP falls behind it meanwhile, and
# that lag reads as tracking error, so replans must come often.
_REPLAN_LAG = 0.5
_REPLAN_INTERVAL = 0.01


class ExecutorTracking:
    """Tracking error, phase stopping and watchdog helpers of `ExecutorNode`."""

    def _tracking_init(self) -> None:
        self._history: Optional[SetpointHistory] = None
        self._tracking = {'gain': 0.0, 'limit': 0.0, 'delay_ns': 0}
        self.tracking_error = math.nan      # latest |e|, rad or m
        self._tracking_vector: Optional[np.ndarray] = None
        self._tracking_max = 0.0
        self._kappa_min = 1.0
        self._error_stamp_ns = 0            # stamp of the state the latest error came from
        self._feedback_age_max_ns = 0
        self._exceeded: Optional[Dict[str, Any]] = None
        self.tracking_fault: Optional[Dict[str, Any]] = None
        self._plan_origin = (0, 0.0, 1.0, 0)  # step index, DMP time, kappa, ticks of the plan
        self._last_replan = 0

    def _make_stepper(self, dmp, cfg: Dict[str, Any]):
        """Return the stepper for this movement: phase stopping's or the fast one."""
        if cfg['phase_stop_gain'] > 0.0:
            return PhaseStoppingStepper(dmp, self.period, cfg['goal_filter_time_constant'])
        return OnlineStepper(dmp, self.period, cfg['goal_filter_time_constant'])

    def _tracking_start(self, n_dims: int, cfg: Dict[str, Any]) -> None:
        """Forget the last movement's setpoints and errors (at every ~/execute)."""
        capacity = max(16, int(math.ceil(2.0 / self.period)))  # 2 s of setpoints
        if self._history is None or self._history.n_dims != n_dims \
                or self._history.capacity != capacity:
            self._history = SetpointHistory(n_dims, capacity)
        self._history.clear()
        self._tracking = {'gain': cfg['phase_stop_gain'], 'limit': cfg['max_tracking_error'],
                          'delay_ns': int(round(cfg['tracking_delay'] * 1e9))}
        self.tracking_error = math.nan
        self._tracking_vector = None
        self._tracking_max = 0.0
        self._kappa_min = 1.0
        self._error_stamp_ns = 0
        self._feedback_age_max_ns = 0
        self._exceeded = None
        self.tracking_fault = None
        self._plan_origin = (0, 0.0, 1.0, 0)
        self._last_replan = 0

    # ---------------------------------------------------------------- inputs
    def _tracking_on_state(self, position: np.ndarray, stamp_ns: int) -> None:
        """Compare a robot state (D,) stamped ``stamp_ns`` with the setpoint due then."""
        if self.state != 'executing' or self._history is None or not len(self._history):
            return
        if stamp_ns <= 0:  # an unstamped state: take it as measured now
            stamp_ns = self.get_clock().now().nanoseconds
        due = self._history.at(stamp_ns - self._tracking['delay_ns'])
        if due is None:
            return  # measured before the first setpoint could have been reached
        vector = position - due
        error = float(np.linalg.norm(vector))
        self.tracking_error = error
        self._error_stamp_ns = int(stamp_ns)
        self._tracking_vector = vector
        self._tracking_max = max(self._tracking_max, error)
        limit = self._tracking['limit']
        if limit > 0.0 and error > limit and self._exceeded is None:
            worst = int(np.argmax(np.abs(vector)))
            names = self.model.names
            self._exceeded = {'error': error, 'limit': limit,
                              'dimension': names[worst] if names else f'dimension {worst}',
                              'dimension_error': float(vector[worst]),
                              'state_stamp_ns': int(stamp_ns),
                              'detected_tick': self.schedule.ticks}

    # ---------------------------------------------------------------- the tick
    def _tracking_kappa(self) -> float:
        """Return kappa for this tick (1 unless phase stopping is on and there is an error)."""
        kappa = time_scaling(self.tracking_error, self._tracking['gain'])
        self._kappa_min = min(self._kappa_min, kappa)
        if self._error_stamp_ns:
            # How old the feedback this kappa comes from is: the robot moves on (or is held)
            # for that long before the DMP's time reacts, so the error grows with it.
            age = self.get_clock().now().nanoseconds - self._error_stamp_ns
            if age > self._feedback_age_max_ns:
                self._feedback_age_max_ns = age
        return kappa

    def _tracking_watchdog(self) -> bool:
        """If the error went beyond max_tracking_error: hold, end the movement; True then."""
        exceeded = self._exceeded
        if exceeded is None:
            return False
        held = self._limits.sent_position.copy()
        fault = dict(exceeded, held_tick=self.schedule.ticks,
                     held_ros_time_ns=self.get_clock().now().nanoseconds,
                     held_position=held.tolist())
        message = (f'tracking error {exceeded["error"]:.4g} beyond max_tracking_error '
                   f'{exceeded["limit"]:g} at t = {self.stepper.time:.3f} s (largest on '
                   f'{exceeded["dimension"]}: {exceeded["dimension_error"]:+.4g}): holding the '
                   'last setpoint')
        self.tracking_fault = fault
        self._hold()
        self._finish(TRACKING_ERROR_STATE, message)  # logs the message (warning)
        return True

    def _tracking_record(self, position: np.ndarray, due_ns: int) -> None:
        """Record the setpoint ``position`` (D,) as due at the robot at ROS time ``due_ns``."""
        if self._history is not None:
            self._history.push(due_ns, position)

    def _tracking_replan_due(self) -> bool:
        """Return True when (trajectory mode, phase stopping) the plan sent lags the DMP."""
        stepper = self.stepper
        if not isinstance(stepper, PhaseStoppingStepper):
            return False
        index, t_plan, kappa, length = self._plan_origin
        ticks = stepper.step_index - index
        every = max(1, int(round(_REPLAN_INTERVAL / self.period)))
        if ticks < every:
            return False
        # The plan on the robot assumed the time scaling at its start; replan when the DMP has
        # drifted from it by half a period, or when the plan is about to end.
        expected = t_plan + ticks * kappa * self.period
        return (abs(expected - stepper.time) > _REPLAN_LAG * self.period
                or ticks >= length - every)

    def _tracking_plan(self, n_steps: int):
        """Return the plan of the next ``n_steps`` ticks at the current time scaling."""
        stepper = self.stepper
        if isinstance(stepper, PhaseStoppingStepper):
            return stepper.plan(n_steps, kappa=stepper.time_scaling)
        return stepper.plan(n_steps)

    def _tracking_planned(self, plan, stamp_ns: int) -> None:
        """
        Note that ``plan`` (from the stepper's current state) was sent stamped ``stamp_ns``.

        The robot now follows this plan: its points, by their ROS times, are the setpoints
        the robot's states are compared with.
        """
        times, positions = plan[0], plan[1]
        stepper = self.stepper
        kappa = stepper.time_scaling if isinstance(stepper, PhaseStoppingStepper) else 1.0
        self._plan_origin = (stepper.step_index, stepper.time, kappa, len(times))
        self._last_replan = stepper.step_index
        if self._history is not None and len(times):
            due = stamp_ns + np.rint((times - stepper.time) * 1e9).astype(np.int64)
            self._history.load(np.concatenate(([stamp_ns], due)),
                               np.vstack((stepper.position, positions)))

    # ---------------------------------------------------------------- status
    def _tracking_status(self) -> Dict[str, Any]:
        stepper = self.stepper
        kappa = stepper.time_scaling if isinstance(stepper, PhaseStoppingStepper) else 1.0
        error = self.tracking_error
        return {'time_scaling': kappa, 'time_scaling_min': self._kappa_min,
                'tracking_error': None if math.isnan(error) else error,
                'tracking_error_max': self._tracking_max,
                'feedback_age_max_ms': self._feedback_age_max_ns * 1e-6,
                'tracking_fault': self.tracking_fault}
