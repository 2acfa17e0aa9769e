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
`ExecutorNode`: the executor's ROS shell (parameters, services, topics, timers, the tick).

It owns plain parts, each built here with what it needs: `ModelSource` (models), `StartGate`
(robot states, goals, start checks), `Tracking` (watchdog, kappa), `Movement` (stepper,
orientation, limits, tick schedule; one per ~/execute), `Outputs` (publishers). The node keeps
the state machine (`ExecutorState`) and the config (`ExecutorConfig`); ``main.py`` has main.
"""
from __future__ import annotations

# Every message type a callback may touch is imported with the node (here and in the parts),
# never in a callback: a first import inside the tick or a state callback stalls the loop.
import time
from typing import Any, Dict, Optional

from builtin_interfaces.msg import Duration, Time  # noqa: F401  (msg_adapters.stamps)
from dmp_glde_ros.nodes import params, qos
from dmp_glde_ros.nodes.executor.diagnostics import ExecutorDiagnostics
from dmp_glde_ros.nodes.executor.inputs import guarded, StartGate
from dmp_glde_ros.nodes.executor.model_worker import PARSER_POLL_PERIOD
from dmp_glde_ros.nodes.executor.models import ModelSource
from dmp_glde_ros.nodes.executor.movement import Movement
from dmp_glde_ros.nodes.executor.obstacles import ExecutorObstacles
from dmp_glde_ros.nodes.executor.outputs import Outputs
from dmp_glde_ros.nodes.executor.params import (config_problem, ExecutorConfig,
                                                ParameterGuard, SCHEMA)
from dmp_glde_ros.nodes.executor.state import ExecutorState
from dmp_glde_ros.nodes.executor.texts import brief
from dmp_glde_ros.nodes.executor.tracking import Tracking
from dmp_glde_ros.nodes.topics import JOINT_STATE_TOPIC, POSE_STATE_TOPIC
from geometry_msgs.msg import PoseStamped
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

__all__ = ['ExecutorNode']


class ExecutorNode(Node):
    """
    Plays DMP models; see the docstring of ``main.py`` for the interface.

    Raises ValueError at construction for invalid parameters (the caller logs it, exits 1).
    """

    def __init__(self, node_name: str = 'executor', **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        params.declare(self, SCHEMA)
        self.config = cfg = ExecutorConfig.from_values(params.read(self, SCHEMA))
        if config_problem(vars(cfg)):
            raise ValueError(config_problem(vars(cfg)))
        params.install_validation(self, SCHEMA)
        ParameterGuard(lambda: self.state == ExecutorState.EXECUTING,
                       lambda: 0 if self.model is None else self.model.dmp.n_dims).install(self)
        period = 1.0 / cfg.rate_hz
        log = self.get_logger()
        self.models = ModelSource(lambda: self.config, log, self._wire)
        self.gate = StartGate(cfg.state_conflict_tolerance, log, self._now_ns,
                              self._counters_changed)
        self.tracking = Tracking(period, self._now_ns)
        self.outputs = Outputs(period, self.create_publisher, self.destroy_publisher,
                               self._now_ns)
        self.movement: Optional[Movement] = None
        self.obstacles = ExecutorObstacles(self)  # couplings: obstacles, joint-limit barrier
        self.state = ExecutorState.IDLE
        self.message, self.fault_reason, self.faults = ('' if cfg.model_path else
                                                        'no model yet'), '', 0
        self.last_movement: Optional[Dict[str, Any]] = None  # how the last movement ended
        # While idle, a changed counter (a refused goal, state, model) is published from here.
        self._status_dirty = False
        self._model_topics = ()  # goal and robot state, for the current model's kind
        if cfg.task_parameter_topic:
            self.create_subscription(Float64MultiArray, cfg.task_parameter_topic,
                                     self._on_task_parameter, qos.RELIABLE)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(period, self._tick, clock=steady, autostart=False)
        self.create_timer(1.0 / cfg.status_rate_hz, self._idle_status, clock=steady)
        # Models come back from the listener process here (rclpy 7.1's EventsExecutor has
        # no guard conditions); a poll is a lock and an empty list.
        self.create_timer(PARSER_POLL_PERIOD, self._on_parsed, clock=steady)
        self.create_service(Trigger, '~/execute', self._on_execute)
        self.create_service(Trigger, '~/stop', self._on_stop)
        if cfg.model_topic:  # taken by a listener process, never by this one (models.py)
            self.models.listen(self.resolve_topic_name(cfg.model_topic), self.get_name(),
                               self.get_namespace())
        self.diagnostics = ExecutorDiagnostics(self, period, self.status,
                                               lambda: self.models.error)
        self.message = self.models.first(cfg) or self.message
        self._publish_status()

    @property
    def model(self):
        """Return the current model, or None."""
        return self.models.model  # what tests, the demo and tools read, from the parts

    @property
    def measured(self) -> Optional[np.ndarray]:
        """Return the newest accepted robot state (D,), or None."""
        return self.gate.states.values

    @property
    def stepper(self):
        """Return the current (or last) movement's stepper, or None."""
        return None if self.movement is None else self.movement.stepper

    def _now_ns(self) -> int:
        return self.get_clock().now().nanoseconds

    # ---------------------------------------------------------------- models
    @guarded('model listener result')
    def _on_parsed(self) -> None:
        if not self.models.take_listened(self.state == ExecutorState.EXECUTING):
            self._counters_changed()

    def destroy_node(self) -> None:
        """Stop the model listener process, then destroy the node."""
        self.models.close()
        super().destroy_node()

    def _wire(self, model, source: str, kind: str, same_robot: bool) -> None:
        """Play ``model`` with output ``kind``: (re)create the topics that kind needs."""
        cfg, pose = self.config, kind == 'pose'
        if kind != self.outputs.kind:
            for handle in self._model_topics:
                self.destroy_subscription(handle)
            StateType = PoseStamped if pose else JointState
            state_topic = cfg.state_topic or (POSE_STATE_TOPIC if pose else JOINT_STATE_TOPIC)
            self._model_topics = (
                self.create_subscription(StateType, cfg.goal_topic, self._on_goal, qos.RELIABLE),
                self.create_subscription(StateType, state_topic, self._on_state, qos.SENSOR))
            self.gate.topic = self._model_topics[1].topic_name
        self.outputs.wire(kind, cfg.output_topic)
        self.outputs.use_model(model.names, cfg.frame_id or model.frame_id)
        self.gate.use_model(model, kind, self.outputs.frame_id, same_robot)
        self.message = f'model from {source}'
        self._publish_status()

    # ---------------------------------------------------------------- inputs
    def _counters_changed(self) -> None:
        """Have ~/status republished while idle (at most status_rate_hz: floods stay cheap)."""
        self._status_dirty = True

    @guarded('robot state callback')
    def _on_state(self, msg, info) -> None:
        # Two parameters: rclpy then passes the message info (its publication sequence
        # number tells interleaved publishers apart).
        sequence = -1 if not info else int(info.get('publication_sequence_number') or -1)
        taken = self.gate.on_state(msg, sequence)
        if taken is not None:
            tick = self.movement.schedule.ticks if self.movement is not None else 0
            self.tracking.on_state(taken[0], taken[2], tick, time.monotonic_ns())

    @guarded('goal callback')
    def _on_goal(self, msg) -> None:
        goal = self.gate.on_goal(msg, self.get_parameter('position_min').value,
                                 self.get_parameter('position_max').value,
                                 self.config.goal_range_factor)
        if goal is not None and self.state == ExecutorState.EXECUTING:
            self.movement.set_goal(*goal)
            self.message = self.movement.named_goal(self.message)

    @guarded('task parameter callback')
    def _on_task_parameter(self, msg: Any) -> None:  # kept for the next ~/execute
        if self.gate.on_task_parameter(list(msg.data),
                                       self.get_parameter('allow_extrapolation').value) \
                and self.state != ExecutorState.EXECUTING:
            self._publish_status()

    # ---------------------------------------------------------------- services
    @guarded('~/execute')
    def _on_execute(self, request, response):
        try:
            response.message = self._start()
            response.success = True
        except ValueError as exc:
            response.success = False
            response.message = str(exc)
            self.get_logger().warning(f'~/execute refused: {exc}')
            self._counters_changed()
        return response

    def _start(self) -> str:
        cfg = ExecutorConfig.from_values(params.read(self, SCHEMA))
        self.config = cfg
        try:
            model = self.models.current(cfg)
        except ValueError:
            self.message = self.models.path_error or self.message
            raise
        gate = self.gate
        source, task_parameter = gate.source_for(self.models, model, cfg)
        restart = self.state == ExecutorState.EXECUTING
        previous = self.movement if restart else None
        start = gate.start_state(cfg, source, restart, self.tracking.period,
                                 None if previous is None else previous.limits)
        movement, plan = Movement.plan(cfg, model, source, self.tracking.period,
                                       self.models.kind, start, gate, previous, task_parameter,
                                       self.obstacles)
        # Everything checked: the movement becomes current only now.
        self.movement = movement
        self.tracking.start(model.dmp.n_dims, cfg, model.names, time.monotonic_ns())
        self.outputs.preview(plan, movement.orientation)
        self.state = ExecutorState.EXECUTING
        self.fault_reason = ''
        self.message = movement.describe(restart, start[2], cfg.rate_hz, task_parameter)
        nobody = self.outputs.no_subscriber_warning()
        if nobody:
            self.get_logger().warning(nobody)
            self.message += f'; warning: {nobody}'
        movement.schedule.start(time.monotonic_ns())
        if not movement.streaming:
            self._send_plan(plan, 0)
        self._timer.reset()
        self.get_logger().info(self.message)
        self._publish_status()
        return self.message

    @guarded('~/stop')
    def _on_stop(self, request, response):
        if self.state != ExecutorState.EXECUTING:
            response.success = False
            response.message = f'not executing (state {self.state})'
            return response
        self._finish(ExecutorState.STOPPED,
                     f'stopped by ~/stop at t = {self.movement.stepper.time:.3f} s')
        self._hold()
        response.success = True
        response.message = self.message
        return response

    # ---------------------------------------------------------------- the tick
    @guarded('the control tick')
    def _tick(self) -> None:
        if self.state != ExecutorState.EXECUTING:
            return
        self.diagnostics.tick()
        movement = self.movement
        schedule = movement.schedule
        now = time.monotonic_ns()
        steps = schedule.due(now)
        # A closed-loop movement without fresh feedback, or beyond max_tracking_error: hold
        # and end it at this tick, even an early one that takes no step.
        lost = self.tracking.feedback_lost(movement, now)
        if lost:
            self._fault(lost)
            return
        held = self.tracking.exceeded(movement)
        if held:
            self._hold()
            self._finish(ExecutorState.TRACKING_ERROR, held)  # logs the message (warning)
            return
        if steps == 0:
            return
        if schedule.last_gap_ns > schedule.stall_ns and movement.stall_warning_due():
            self.get_logger().warning(movement.stall_warning())
        # Phase stopping drives the time scaling of the whole movement (1 when it is off):
        # the position and the orientation run on the same clock.
        kappa = self.tracking.kappa() if movement.phase_stopping else 1.0
        if not movement.advance(steps, kappa):
            # Checked before the limits record it as sent: the hold repeats the last finite.
            self._fault('the DMP produced a non-finite setpoint at '
                        f't = {movement.stepper.time:.3f} s')
            return
        # Describe a clamp only when its (1 s throttled) warning is due: formatting costs
        # more than the rest of the tick.
        describe = schedule.last_tick_ns - movement.clamp_warned_ns >= 1_000_000_000
        position, velocity, acceleration, problem = movement.limit(steps, describe)
        if problem is not None:
            stop, warning = movement.on_limit(problem, describe)
            if stop:
                self._finish(ExecutorState.STOPPED, stop)
                self.get_logger().error(self.message)
                self._hold()
                return
            if warning:
                self.get_logger().warning(warning)
        if movement.streaming:
            self.outputs.setpoint(position, velocity, acceleration, steps, schedule.period_ns,
                                  movement.orientation_now())
            # Due at the robot after its time_from_start (steps periods).
            self.tracking.record(position, self._now_ns() + steps * schedule.period_ns)
        elif movement.replan or self.tracking.replan_due(movement.stepper):
            movement.replan = False  # a goal moved, or time stretched
            stepper = movement.stepper
            self._send_plan(stepper.plan(movement.remaining_steps(),
                                         time_scaling=stepper.time_scaling),
                            stepper.step_index)
        outcome = movement.outcome()
        if outcome is not None:
            self._finish(*outcome)
            if outcome[0] is not ExecutorState.FINISHED:
                self._hold()
            return
        if schedule.ticks % movement.status_every == 0:
            self._publish_status()

    def _send_plan(self, plan, step_index: int) -> None:
        """Publish ``plan`` stamped with the ROS time step ``step_index`` was due at."""
        mv = self.movement
        stamp_ns = mv.stamp_ns(step_index, self._now_ns(), time.monotonic_ns())
        self.outputs.plan(plan, mv.limits, mv.stepper.time, stamp_ns)
        self.tracking.planned(mv.stepper, plan, stamp_ns)

    def _hold(self) -> None:
        """Command the current setpoint at rest (after ~/stop, a limit stop or a fault)."""
        self.outputs.hold(self.movement.limits.sent_position.copy(),
                          self.movement.orientation_now())

    # ---------------------------------------------------------------- outcomes and status
    def _finish(self, state: ExecutorState, message: str) -> None:
        self._timer.cancel()
        self.tracking.stop()
        if state is ExecutorState.FINISHED:  # say so when the robot did not follow
            message = self.outputs.robot_outcome(message, self.gate.states.values,
                                                 self.movement.stepper.goal)
        # The outcome's figures first, the state last: whoever sees the new state (another
        # thread, a status reader) sees them with it.
        self.last_movement = self.movement.ended(state, message, self.models.source)
        self.message = message
        self.state = state
        # One call site per severity: rclpy refuses a site whose severity changes.
        if state is ExecutorState.FINISHED:
            self.get_logger().info(message)
        else:
            self.get_logger().warning(message)
        self._publish_status()
        self.models.install_pending()

    def _fault(self, reason: str, details: str = '') -> None:
        """Hold the robot, enter ``fault`` with ``reason``; never raises (the node keeps on)."""
        self.faults += 1
        self.fault_reason = reason = brief(reason)
        was_moving = self.state == ExecutorState.EXECUTING
        try:
            self.tracking.stop()
            self._timer.cancel()
        except Exception:  # noqa: B902 - faulting must not fault
            pass
        self.message = f'{reason}; holding the last safe setpoint' if was_moving else reason
        self.state = ExecutorState.FAULT  # after the message, as in _finish
        self.get_logger().error(self.message + (f'\n{details}' if details else ''))
        try:
            if was_moving:
                self._hold()
                self.last_movement = self.movement.ended(ExecutorState.FAULT, self.message,
                                                         self.models.source)
            self._publish_status()
        except Exception as exc:  # noqa: B902
            self.get_logger().error(f'could not hold/report after the fault: {exc}')

    @guarded('the idle status timer')
    def _idle_status(self) -> None:
        if self._status_dirty and self.state != ExecutorState.EXECUTING:
            self._publish_status()

    def status(self) -> Dict[str, Any]:
        """Return what ~/status publishes, as a dict."""
        movement = self.movement
        out: Dict[str, Any] = {
            'state': self.state.value, 'message': brief(self.message),
            'model': self.models.source, 'output_kind': self.outputs.kind,
            'rate_hz': 1.0 / self.tracking.period, 'fault': brief(self.fault_reason),
            'faults': self.faults, 'model_path_error': self.models.path_error,
            'clamped_ticks': 0 if movement is None else movement.clamped_ticks,
            'last_movement': self.last_movement}
        out.update(self.gate.status())
        out.update(self.obstacles.status())
        if movement is not None:
            out.update(movement.status())
            out.update(self.tracking.status(movement.stepper.time_scaling))
        return out

    def _publish_status(self) -> None:
        self._status_dirty = False
        self.outputs.status(self.status())
