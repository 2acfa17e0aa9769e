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

"""`ExecutorNode`: parameters, model handling, services, the tick. See ``executor.py``."""
from __future__ import annotations

# Every message type a callback may touch is imported here, with the node, never in a callback:
# a first import inside the tick, a goal or a state callback stalls the control loop.
import time
from typing import Any, Dict, Optional

from builtin_interfaces.msg import Duration, Time  # noqa: F401  (msg_adapters.stamps)
from dmp_glde_ros.core import model_io, parametric
from dmp_glde_ros.core.execution import Limits, SetpointLimits, TickSchedule
from dmp_glde_ros.core.model_io import Model, Space
from dmp_glde_ros.core.rotations import OrientationFollower
from dmp_glde_ros.core.stepper import OnlineStepper
from dmp_glde_ros.core.validation import steps_for_duration
from dmp_glde_ros.io import model_files
from dmp_glde_ros.nodes import params, qos
from dmp_glde_ros.nodes.executor_output import ExecutorOutputs
from dmp_glde_ros.nodes.executor_params import (JOINT_OUTPUT_TOPIC, JOINT_STATE_TOPIC,
                                                POSE_OUTPUT_TOPIC, POSE_STATE_TOPIC, SCHEMA)
from geometry_msgs.msg import PoseStamped
from msg_adapters.joint_state import JointStateSelector
from msg_adapters.setpoints import (joint_goal, JointSetpointBuilder, pose_goal,
                                    PoseSetpointBuilder, TrajectorySerializer)
from nav_msgs.msg import Path
import numpy as np
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, String
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory


class ExecutorNode(ExecutorOutputs, Node):
    """
    Plays DMP models; see the module docstring of ``executor.py`` for the interface.

    Raises
    ------
    ValueError
        At construction, for invalid parameters (the caller logs it and exits non-zero).

    """

    def __init__(self, node_name: str = 'executor', **kwargs) -> None:
        super().__init__(node_name, **kwargs)
        params.declare(self, SCHEMA)
        self.config = params.read(self, SCHEMA)
        params.install_validation(self, SCHEMA)
        cfg = self.config
        self.executor_type = cfg['executor_type']
        self.period = 1.0 / cfg['rate_hz']
        self.schedule = TickSchedule(int(round(self.period * 1e9)))
        self.model: Optional[Model] = None
        self.pending_model: Optional[Model] = None
        self.model_source = ''
        self.state = 'idle'
        self.message = 'no model yet' if not cfg['model_path'] else ''
        self.stepper: Optional[OnlineStepper] = None
        self.orientation: Optional[OrientationFollower] = None
        self.goal: Optional[np.ndarray] = None
        self.goal_orientation: Optional[np.ndarray] = None
        self.measured: Optional[np.ndarray] = None
        self.measured_orientation: Optional[np.ndarray] = None
        self._measured_ns = 0  # monotonic receive time of the latest robot state
        self.final_error: Optional[float] = None
        self.last_movement: Optional[Dict[str, Any]] = None  # how the last movement ended
        self.clamped_ticks = 0
        self._clamp_warned_ns = 0
        self.rejected_goals = 0
        self._replan = False
        self._kind = ''
        self._kind_of_model = ''
        self._output_pub = self._goal_sub = self._state_sub = None
        self._builder: Any = None
        self._plan_writer: Optional[TrajectorySerializer] = None
        self._limits: Optional[SetpointLimits] = None
        self._loaded_path = ''
        self._model_error = ''  # why the last model offered was refused ('' if it was not)
        self._run: Dict[str, Any] = {}
        self.task_parameter: Optional[list] = None
        self.rejected_task_parameters = 0
        if cfg['task_parameter_topic']:
            self.create_subscription(Float64MultiArray, cfg['task_parameter_topic'],
                                     self._on_task_parameter, qos.RELIABLE)
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self._timer = self.create_timer(self.period, self._tick, clock=steady, autostart=False)
        self._status_every = max(1, int(round(cfg['rate_hz'] / cfg['status_rate_hz'])))
        self._status_pub = self.create_publisher(String, '~/status', qos.LATCHED)
        self._preview_pubs: Dict[str, Any] = {}
        self.create_service(Trigger, '~/execute', self._on_execute)
        self.create_service(Trigger, '~/stop', self._on_stop)
        if cfg['model_topic']:
            self.create_subscription(String, cfg['model_topic'], self._on_model_msg,
                                     qos.LATCHED)
        if cfg['model_path']:
            self._load_path(cfg['model_path'])
        else:
            self.get_logger().info('no model yet: set model_path or publish one on '
                                   f'{cfg["model_topic"] or "model_topic (empty: none)"}')
        self._publish_status()

    # ---------------------------------------------------------------- models
    def _load_path(self, path: str) -> bool:
        self._loaded_path = path
        try:
            model = model_files.load(path)
            self._install(model, f'file {path}')
        except ValueError as exc:
            self.get_logger().error(f'cannot use model_path: {exc}; keeping '
                                    f'{self.model_source or "no model"}')
            self.message = str(exc)
            self._model_error = f'cannot use model_path {path}: {exc}'
            return False
        return True

    def _on_model_msg(self, msg: String) -> None:
        try:
            model = model_io.loads(msg.data)
            self._check_model(model)
        except ValueError as exc:
            self.get_logger().warning(f'ignoring model from {self.config["model_topic"]}: '
                                      f'{exc}; keeping {self.model_source or "no model"}')
            self._model_error = f'ignored the model from {self.config["model_topic"]}: {exc}'
            return
        if self.state == 'executing':
            self.pending_model = model
            self.get_logger().info('new model received; it replaces the current one when '
                                   'this movement ends')
            return
        self._install(model, f'topic {self.config["model_topic"]}')

    def _output_kind(self, model: Model) -> str:
        kind = self.config['output_kind']
        if kind == 'auto':
            # A generic 3-D model without joint names (fit on dataset files) is a position
            # x, y, z: it is played as poses.
            generic_xyz = (model.space is Space.GENERIC and not model.names
                           and model.dmp.n_dims == 3)
            kind = ('pose' if model.space is Space.CARTESIAN or generic_xyz
                    else 'joint_trajectory')
        return kind

    def _check_model(self, model: Model) -> None:
        kind = self._output_kind(model)
        if kind == 'pose' and model.dmp.n_dims != 3:
            raise ValueError(f'pose output needs a 3-D Cartesian model, this one has '
                             f'{model.dmp.n_dims} dimensions')
        if kind == 'joint_trajectory' and not model.names:
            raise ValueError(f'joint_trajectory output needs joint names; the model '
                             f'({model.space.value}, {model.dmp.n_dims} dimensions) has none'
                             + ('' if model.dmp.n_dims != 3 else
                                ' (output_kind pose plays it as x, y, z)'))

    def _install(self, model: Model, source: str) -> None:
        """Make ``model`` current and (re)create the topics its kind needs."""
        self._check_model(model)
        kind = self._output_kind(model)
        cfg = self.config
        if kind != self._kind:
            for handle in (self._output_pub, self._goal_sub, self._state_sub):
                if handle is not None:
                    (self.destroy_publisher if handle is self._output_pub
                     else self.destroy_subscription)(handle)
            OutType, StateType = ((PoseStamped, PoseStamped) if kind == 'pose'
                                  else (JointTrajectory, JointState))
            out_topic = cfg['output_topic'] or (POSE_OUTPUT_TOPIC if kind == 'pose'
                                                else JOINT_OUTPUT_TOPIC)
            state_topic = cfg['state_topic'] or (POSE_STATE_TOPIC if kind == 'pose'
                                                 else JOINT_STATE_TOPIC)
            self._output_pub = self.create_publisher(OutType, out_topic, qos.RELIABLE)
            self._goal_sub = self.create_subscription(StateType, cfg['goal_topic'],
                                                      self._on_goal, qos.RELIABLE)
            self._state_sub = self.create_subscription(StateType, state_topic, self._on_state,
                                                       qos.SENSOR)
            self._kind = kind
        # The preview publisher now: creating it loads its type support (a first import).
        self._preview_pub(Path if kind == 'pose' else JointTrajectory)
        same_robot = (self.model is not None and model.names == self.model.names
                      and kind == self._kind_of_model)
        self.model = model
        self.model_source = source
        self._model_error = ''
        self._kind_of_model = kind
        self.frame_id = cfg['frame_id'] or model.frame_id
        self._builder = (PoseSetpointBuilder(self.frame_id) if kind == 'pose'
                         else JointSetpointBuilder(model.names, self.period))
        self._selector = JointStateSelector(model.names) if kind == 'joint_trajectory' else None
        self._plan_writer = (TrajectorySerializer(model.names) if kind == 'joint_trajectory'
                             else None)
        # A new model brings its own goal; the robot's state stays valid for the same joints.
        self.goal = None
        self.goal_orientation = None
        if not same_robot:
            self.measured = None
            self.measured_orientation = None
        self.message = f'model from {source}'
        self.get_logger().info(f'model from {source}: {model.dmp.formulation.value}, '
                               f'{model.dmp.n_dims} dimensions, tau {model.dmp.tau:.3g} s, '
                               f'output {kind}')
        self._publish_status()

    # ---------------------------------------------------------------- inputs
    def _on_state(self, msg) -> None:
        try:
            if self._kind == 'pose':
                self.measured, self.measured_orientation = pose_goal(msg, self.frame_id)
                self._measured_ns = time.monotonic_ns()
            else:
                values = self._selector.select(msg)
                if values is None:
                    return  # another publisher's joints (e.g. a gripper) on the same topic
                if not np.all(np.isfinite(values)):
                    raise ValueError(f'state contains NaN or inf: {values.tolist()}')
                self.measured = values
                self._measured_ns = time.monotonic_ns()
        except ValueError as exc:
            self.get_logger().warning(f'ignoring robot state: {exc}', throttle_duration_sec=1.0)

    def _on_goal(self, msg) -> None:
        model = self.model
        try:
            if self._kind == 'pose':
                goal, orientation = pose_goal(msg, self.frame_id)
            else:
                goal, orientation = joint_goal(msg, model.names), None
        except ValueError as exc:
            self.rejected_goals += 1
            self.get_logger().warning(f'rejected goal: {exc}; continuing to the last good goal',
                                      throttle_duration_sec=0.5)
            return
        self.goal = goal
        if orientation is not None:
            self.goal_orientation = orientation
        if self.state == 'executing':
            self.stepper.set_goal(goal)
            if orientation is not None and self.orientation is not None:
                self.orientation.set_goal(orientation)
            self._replan = self.config['output_mode'] == 'trajectory'

    def _on_task_parameter(self, msg: Float64MultiArray) -> None:
        """Keep a task parameter for the next ~/execute if the current model accepts it."""
        try:
            if self.model is None:
                raise ValueError('no model yet')
            parametric.dmp_for_model(self.model, list(msg.data),
                                     self.get_parameter('allow_extrapolation').value)
        except ValueError as exc:
            self.rejected_task_parameters += 1
            self.get_logger().warning(f'rejected task parameter {list(msg.data)}: {exc}; '
                                      f'keeping {self.task_parameter}')
            if self.state != 'executing':  # while executing, the next tick's status says it
                self._publish_status()
            return
        self.task_parameter = list(msg.data)
        self.get_logger().info(f'task parameter {self.task_parameter} for the next ~/execute')
        if self.state != 'executing':
            self._publish_status()

    # ---------------------------------------------------------------- services
    def _on_execute(self, request, response):
        try:
            response.message = self._start()
            response.success = True
        except ValueError as exc:
            response.success = False
            response.message = str(exc)
            self.get_logger().warning(f'~/execute refused: {exc}')
        return response

    def _start(self) -> str:
        cfg = params.read(self, SCHEMA)
        self.config = cfg
        if cfg['model_path'] and cfg['model_path'] != self._loaded_path:
            if not self._load_path(cfg['model_path']):
                raise ValueError(self.message)
        if self.pending_model is not None:
            self._install(self.pending_model, f'topic {cfg["model_topic"]}')
            self.pending_model = None
        model = self.model
        if model is None:
            raise ValueError(self._model_error or 'no model: set model_path or publish one on '
                             f'{cfg["model_topic"] or "a model topic"}')
        task_parameter = self.task_parameter or cfg['task_parameter'] or None
        try:
            source = parametric.dmp_for_model(model, task_parameter,
                                              cfg['allow_extrapolation'])
        except ValueError:
            if task_parameter is not None:
                self.rejected_task_parameters += 1
                self._publish_status()
            raise
        n = model.dmp.n_dims
        limits = Limits.from_lists(cfg['position_min'], cfg['position_max'],
                                   cfg['velocity_max'], n, cfg['limit_action'])
        if cfg['output_mode'] == 'trajectory' and self._kind == 'pose':
            raise ValueError('output_mode trajectory needs joint_trajectory output')
        restart = self.state == 'executing'
        age = (time.monotonic_ns() - self._measured_ns) * 1e-9
        # While moving, a state older than state_timeout lags the robot: the setpoint being
        # commanded is a better start than where the robot was then.
        fresh = age <= (cfg['state_timeout'] or 2.0 * self.period)
        use_measured = self.measured is not None and (fresh or not restart)
        old = ''
        if use_measured:
            start, origin, velocity = self.measured.copy(), 'the measured state', None
            if age > cfg['state_warn_age']:
                old = (f' (warning: the latest state on {self._state_sub.topic_name} is '
                       f'{age:.2f} s old)')
                self.get_logger().warning(f'starting from a robot state {age:.2f} s old')
        elif restart:
            start, origin = self._limits.sent_position.copy(), 'the current setpoint'
            velocity = self._limits.sent_velocity.copy()
            if self.measured is not None:
                origin += f' (the latest robot state is {age:.2f} s old)'
        else:
            start, origin, velocity = source.start.copy(), "the model's start", None
            self.get_logger().warning(f'no robot state on {self._state_sub.topic_name} yet: '
                                      "starting from the model's start")
        goal = source.goal if self.goal is None else self.goal
        new_limits = SetpointLimits(limits, n, model.names)
        # Clamping would make the first setpoint jump to the bound (or aim at a goal it can
        # never reach): refuse instead, whatever limit_action says.
        for what, where, vector in (('start', origin, start), ('goal', '', goal)):
            problem = new_limits.outside(vector)
            if problem:
                raise ValueError(f'the {what}{" (" + where + ")" if where else ""} is outside '
                                 f'the position limits: {problem}; move it inside or widen '
                                 'position_min/position_max')
        dmp = source.with_tau(source.tau * cfg['time_scale'])
        stepper = OnlineStepper(dmp, self.period, cfg['goal_filter_time_constant'])
        stepper.reset(start, goal, velocity)
        self._limits = new_limits
        self._limits.reset(stepper.position, stepper.velocity)
        orientation = None
        if self._kind == 'pose':
            if use_measured and self.measured_orientation is not None:
                q0 = self.measured_orientation
            elif restart and self.orientation is not None:
                q0 = np.array(self.orientation.at(self.stepper.mean_progress))
            else:
                q0 = model.start_orientation
            q0 = np.array([0.0, 0.0, 0.0, 1.0]) if q0 is None else q0
            q1 = self.goal_orientation if self.goal_orientation is not None \
                else model.goal_orientation
            orientation = OrientationFollower(q0, q0 if q1 is None else q1,
                                              stepper.filter_gain)
        self._run = {'end': cfg['max_duration_ratio'] * dmp.tau, 'tau': dmp.tau,
                     'tol': cfg['goal_tolerance'], 'mode': cfg['output_mode']}
        n_plan = steps_for_duration(self._run['end'], self.period)
        plan = stepper.plan(n_plan)
        problem = self._limits.check_plan(plan[1], plan[2], plan[3], self.period)[3]
        if problem and limits.action.value == 'stop':
            raise ValueError(f'the planned movement violates the limits: {problem}')
        self.stepper, self.orientation = stepper, orientation
        self._publish_preview(plan)
        self.final_error = None
        self.clamped_ticks = 0
        self._replan = False
        self.state = 'executing'
        self.message = (f'{"restarted" if restart else "executing"} from {origin} to goal '
                        f'{np.round(goal, 4).tolist()} over tau {dmp.tau:.3g} s at '
                        f'{cfg["rate_hz"]:g} Hz'
                        + ('' if task_parameter is None else
                           f' for task parameter {list(task_parameter)}') + old)
        self.schedule.start(time.monotonic_ns())
        if cfg['output_mode'] == 'trajectory':
            self._publish_plan(plan, self._ros_time_of_step(0))
        self._timer.reset()
        self.get_logger().info(self.message)
        self._publish_status()
        return self.message

    def _on_stop(self, request, response):
        if self.state != 'executing':
            response.success = False
            response.message = f'not executing (state {self.state})'
            return response
        self._finish('stopped', f'stopped by ~/stop at t = {self.stepper.time:.3f} s')
        self._hold()
        response.success = True
        response.message = self.message
        return response

    # ---------------------------------------------------------------- the tick
    def _tick(self) -> None:
        if self.state != 'executing':
            return
        steps = self.schedule.due(time.monotonic_ns())
        if steps == 0:
            return
        stepper = self.stepper
        orientation = self.orientation
        for _ in range(steps):
            stepper.step()
            if orientation is not None:
                orientation.step()
        # Describe a clamp only when its (1 s throttled) warning is due: formatting costs
        # more than the rest of the tick.
        describe = self.schedule.last_tick_ns - self._clamp_warned_ns >= 1_000_000_000
        position, velocity, acceleration, problem = self._limits.check(
            stepper.position, stepper.velocity, stepper.acceleration, steps * self.period,
            describe)
        if problem is not None:
            if self._limits.limits.action.value == 'stop':
                self._finish('stopped', f'limit violated at t = {stepper.time:.3f} s: {problem}')
                self.get_logger().error(self.message)
                self._hold()
                return
            self.clamped_ticks += 1
            if describe:
                self._clamp_warned_ns = self.schedule.last_tick_ns
                self.get_logger().warning(f'setpoint clamped: {problem}')
        if self._run['mode'] == 'stream':
            self._publish_setpoint(position, velocity, acceleration)
        elif self._replan:
            self._replan = False
            remaining = steps_for_duration(self._run['end'] - stepper.time, self.period)
            self._publish_plan(stepper.plan(max(remaining, 1)),
                               self._ros_time_of_step(stepper.step_index))
        t = stepper.time
        if t >= self._run['tau']:
            # Judge what was sent (limits may hold it back from the DMP's state).
            error = float(np.linalg.norm(self._limits.sent_position - stepper.goal))
            speed = float(np.linalg.norm(self._limits.sent_velocity))
            if (error <= self._run['tol'] and speed <= self._run['tol']) \
                    or t >= self._run['end']:
                self._finish('finished', f'finished at t = {t:.3f} s, {error:.3g} from the goal')
                return
        if self.schedule.ticks % self._status_every == 0:
            self._publish_status()

    def _finish(self, state: str, message: str) -> None:
        self._timer.cancel()
        self.state = state
        self.message = message
        self.final_error = float(np.linalg.norm(self._limits.sent_position - self.stepper.goal))
        # Kept apart from `message`, which a queued model installed just below replaces.
        self.last_movement = {'state': state, 'message': message, 'time': self.stepper.time,
                              'final_error': self.final_error,
                              'position': self._limits.sent_position.tolist(),
                              'goal': self.stepper.goal.tolist(), 'model': self.model_source}
        self.get_logger().info(message)
        self._publish_status()
        if self.pending_model is not None:
            self._install(self.pending_model, f'topic {self.config["model_topic"]}')
            self.pending_model = None
