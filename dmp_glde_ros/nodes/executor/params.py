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
The executor node's parameters: one schema, declared, validated and documented from here.

`ExecutorConfig` is the typed, frozen snapshot of them that the node reads (at start-up and
at every ~/execute); its fields are the schema's names, generated from ``SCHEMA`` so that a
parameter is written once.
"""
from __future__ import annotations

import dataclasses
import math
from typing import Any, Mapping

from dmp_glde_ros.core.execution.limits import Limits
from dmp_glde_ros.nodes.params import Kind, ParamSpec
from dmp_glde_ros.nodes.topics import (JOINT_OUTPUT_TOPIC, JOINT_STATE_TOPIC, MODEL_TOPIC,
                                       POSE_OUTPUT_TOPIC, POSE_STATE_TOPIC)
from rcl_interfaces.msg import SetParametersResult

__all__ = ['EXECUTOR_TYPES', 'ExecutorConfig', 'LIMIT_PARAMETERS', 'REFUSED_EXECUTOR_TYPES',
           'SCHEMA', 'config_problem']

EXECUTOR_TYPES = ('single_threaded', 'events')
# rclpy 7.1's MultiThreadedExecutor re-queues callbacks that have not started yet: with the
# robot's 500 Hz states coming in it ran 4.0 ticks/s and took 12.8 states/s
# (bench/results/rclpy_executors.json; ros2/rclpy#1452, fixed upstream after 7.1).
REFUSED_EXECUTOR_TYPES = (('multi_threaded', "rclpy 7.1's MultiThreadedExecutor starves the "
                           'control timer and the robot state subscription (4.0 ticks/s and '
                           '12.8 states/s of 500 measured; see docs/executor.md, '
                           '"MultiThreadedExecutor on rclpy 7.1")'),)

SCHEMA = (
    ParamSpec('model_path', Kind.STRING, '', 'model file to play (JSON, from the trainer); '
              're-read at ~/execute when it changed; empty: wait for model_topic'),
    ParamSpec('model_topic', Kind.STRING, MODEL_TOPIC, "the trainer's latched model "
              'topic (std_msgs/String JSON); a new model replaces the current one when idle; '
              'empty: none', read_only=True),
    ParamSpec('rate_hz', Kind.DOUBLE, 100.0, 'control rate, Hz', 1.0, 5000.0,
              read_only=True),
    ParamSpec('output_kind', Kind.STRING, 'auto', 'setpoint message: auto follows the model '
              '(joint: trajectory_msgs/JointTrajectory; cartesian: geometry_msgs/PoseStamped)',
              choices=('auto', 'joint_trajectory', 'pose'), read_only=True),
    ParamSpec('output_mode', Kind.STRING, 'stream', 'stream: one point per tick; trajectory: '
              'the whole remaining plan at execute and at every goal change',
              choices=('stream', 'trajectory')),
    ParamSpec('output_topic', Kind.STRING, '', f'setpoint topic; empty: {JOINT_OUTPUT_TOPIC} '
              f'for joint models, {POSE_OUTPUT_TOPIC} for Cartesian ones', read_only=True),
    ParamSpec('goal_topic', Kind.STRING, '~/goal', 'live goals: sensor_msgs/JointState '
              '(matched by name) for joint models, geometry_msgs/PoseStamped for Cartesian ones',
              read_only=True),
    ParamSpec('state_topic', Kind.STRING, '', 'robot state that ~/execute starts from; empty: '
              f'{JOINT_STATE_TOPIC} (JointState) or {POSE_STATE_TOPIC} (PoseStamped)',
              read_only=True),
    ParamSpec('state_timeout', Kind.DOUBLE, 0.0, 'a second ~/execute while executing '
              'restarts from the robot state only if it arrived within this time, else from '
              'the current setpoint, s; 0: two control periods', 0.0, 60.0),
    ParamSpec('state_warn_age', Kind.DOUBLE, 1.0, '~/execute while idle needs a robot state '
              'stamped (unstamped: received) no older than this, s; older, missing, partial, '
              'future-stamped or conflicting states are refused (see start_without_state)',
              0.0, 3600.0),
    ParamSpec('start_without_state', Kind.BOOL, False, 'allow ~/execute without a usable '
              "robot state: the movement starts from the model's start (for a demo without "
              'a robot; the reply says so)'),
    ParamSpec('state_conflict_tolerance', Kind.DOUBLE, 0.02, 'states from two publishers '
              'that alternate and differ by more than this (rad or m) are a conflict; '
              '~/execute refuses while one is recent', 1e-9, 1e6),
    ParamSpec('frame_id', Kind.STRING, '', 'frame of Cartesian setpoints and goals; empty: '
              "the model's", read_only=True),
    ParamSpec('time_scale', Kind.DOUBLE, 1.0, 'multiplies the model duration tau (2: twice '
              'as slow)', 0.05, 20.0),
    ParamSpec('position_min', Kind.DOUBLE_ARRAY, [], 'lower position limits, one value or '
              'one per dimension (rad or m); empty: none; the limits are refused while a '
              'movement runs (they apply from the next ~/execute)'),
    ParamSpec('position_max', Kind.DOUBLE_ARRAY, [], 'upper position limits; empty: none'),
    ParamSpec('velocity_max', Kind.DOUBLE_ARRAY, [], 'speed limits (rad/s or m/s, > 0); '
              'empty: none'),
    # The absolute bounds a model's movement is checked against (its rollout, as played).
    ParamSpec('model_speed_max', Kind.DOUBLE_ARRAY, [], 'a model whose movement is faster '
              'than this is refused, rad/s or m/s (> 0, one value or one per dimension); '
              'empty: pi rad/s per joint, 2 m/s per Cartesian axis', read_only=True),
    ParamSpec('model_acceleration_max', Kind.DOUBLE_ARRAY, [], 'a model whose movement '
              'accelerates harder than this is refused, rad/s^2 or m/s^2; empty: 25',
              read_only=True),
    ParamSpec('model_displacement_max', Kind.DOUBLE_ARRAY, [], 'a model whose goal or path '
              'lies farther than this from its start is refused, rad or m; empty: 2 pi rad, '
              '2 m', read_only=True),
    ParamSpec('limit_action', Kind.STRING, 'clamp', 'a setpoint outside the limits is clamped '
              '(with a warning) or stops the execution with an error',
              choices=('clamp', 'stop')),
    ParamSpec('goal_range_factor', Kind.DOUBLE, 2.0, 'without position limits, a goal more '
              "than this many start-goal spans (+ 0.1 rad or m) outside the model's start-goal "
              'box is refused', 0.0, 1e6),
    ParamSpec('late_tick_policy', Kind.STRING, 'slow_down', 'a late tick advances the DMP by '
              'at most max_steps_per_tick steps and the movement slows down (slow_down), or '
              'by every due step (catch_up: output_mode trajectory only, refused with stream, '
              'whose follower would be asked for the whole stall in one period); takes effect '
              'at the next ~/execute', choices=('slow_down', 'catch_up')),
    ParamSpec('max_steps_per_tick', Kind.INTEGER, 2, 'slow_down: most DMP steps one published '
              'point covers', 1, 1000),
    ParamSpec('goal_filter_time_constant', Kind.DOUBLE, 0.05, 'time constant of each stage of '
              'the critically damped goal filter (SCT, IJS), s; 0: off', 0.0, 10.0),
    ParamSpec('max_duration_ratio', Kind.DOUBLE, 2.0, 'a movement ends at the latest after '
              'this many (scaled) tau', 1.0, 100.0),
    ParamSpec('phase_stop_gain', Kind.DOUBLE, 0.0, 'phase stopping: per tick the DMP time '
              'advances by kappa periods, kappa = 1 / (1 + gain e^2) with e the tracking '
              'error norm (1/rad^2 or 1/m^2); read at ~/execute; 0: off', 0.0, 1e12),
    ParamSpec('max_tracking_error', Kind.DOUBLE, 0.0, 'tracking watchdog: beyond this '
              'tracking error (rad or m, Euclidean over the dimensions) the last setpoint is '
              'held at zero velocity and the movement ends in state tracking_error; 0: off',
              0.0, 1e6),
    ParamSpec('max_feedback_age', Kind.DOUBLE, 0.0, 'feedback watchdog of closed-loop '
              'movements (phase_stop_gain or max_tracking_error on): when the newest robot '
              'state accepted is older than this, the last setpoint is held and the movement '
              'ends in state fault, s; 0: max(3 periods of the state stream, 0.05 s); read at '
              '~/execute', 0.0, 60.0),
    ParamSpec('tracking_delay', Kind.DOUBLE, 0.0, "the robot's known lag behind the "
              'setpoints (e.g. its drive time constant), s: a state stamped t is compared with '
              'the setpoint due at t - tracking_delay', 0.0, 10.0),
    ParamSpec('goal_tolerance', Kind.DOUBLE, 1e-3, 'after tau, the movement is finished once '
              'within this distance of the goal and slower than this per second', 0.0, 1.0),
    ParamSpec('status_rate_hz', Kind.DOUBLE, 10.0, 'how often ~/status is published while '
              'executing, Hz', 0.1, 1000.0, read_only=True),
    ParamSpec('executor_type', Kind.STRING, 'single_threaded', 'rclpy executor that spins the '
              'node (multi_threaded is refused: it starves the timer on rclpy 7.1)',
              choices=EXECUTOR_TYPES, read_only=True, refused=REFUSED_EXECUTOR_TYPES),
    ParamSpec('task_parameter', Kind.DOUBLE_ARRAY, [], 'parametric models: task parameter '
              'the DMP is generated for at ~/execute (a message on task_parameter_topic '
              "overrides it); empty: the model's stored DMP"),
    ParamSpec('task_parameter_topic', Kind.STRING, '~/task_parameter', 'task parameters '
              '(std_msgs/Float64MultiArray), checked on arrival; empty: none', read_only=True),
    ParamSpec('allow_extrapolation', Kind.BOOL, False, 'accept task parameters outside the '
              'demonstrated range'),
    # Couplings: obstacles for Cartesian models, the joint-limit barrier for joint models.
    ParamSpec('obstacles', Kind.DOUBLE_ARRAY, [], 'static spheres x y z r, ... (m, the '
              "model's frame) kept obstacle_margin away (Cartesian models); empty: none"),
    ParamSpec('obstacle_margin', Kind.DOUBLE, 0.02, 'least distance kept from every '
              "obstacle's surface, m", 0.0, 10.0),
    ParamSpec('obstacle_topic', Kind.STRING, '~/obstacles', 'live obstacles '
              '(visualization_msgs/MarkerArray: SPHERE, CUBE as its circumscribed sphere; '
              'ADD, DELETE, DELETEALL); empty: none', read_only=True),
    ParamSpec('obstacle_expiry', Kind.DOUBLE, 0.0, 'a live obstacle not received again for '
              'this long is dropped, s; 0: kept until deleted', 0.0, 1e6),
    ParamSpec('obstacle_rate', Kind.DOUBLE, 20.0, "the barrier's rate, 1/s (obstacles and "
              'joint limits): larger brakes later and harder', 0.1, 1000.0),
    ParamSpec('limit_barrier', Kind.BOOL, True, 'joint models approach position_min/max '
              'through a barrier on the acceleration (the clamp stays behind it)'),
)

_TYPES = {Kind.STRING: str, Kind.DOUBLE: float, Kind.INTEGER: int, Kind.BOOL: bool,
          Kind.DOUBLE_ARRAY: tuple, Kind.STRING_ARRAY: tuple}


def _config_class():
    fields = []
    for spec in SCHEMA:
        default = tuple(spec.default) if isinstance(spec.default, list) else spec.default
        fields.append((spec.name, _TYPES[spec.kind], dataclasses.field(default=default)))
    cls = dataclasses.make_dataclass('ExecutorConfig', fields, frozen=True,
                                     namespace={'from_values': classmethod(_from_values)})
    cls.__module__ = __name__
    cls.__doc__ = ("The executor's parameters, typed and frozen: one field per entry of "
                   '``SCHEMA`` (arrays as tuples).')
    return cls


def _from_values(cls, values: Mapping[str, Any]):
    """Return the config of checked parameter values (``params.read``), arrays as tuples."""
    return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})


ExecutorConfig = _config_class()


#: The parameters that make a movement's limits: refused while a movement runs.
LIMIT_PARAMETERS = ('position_min', 'position_max', 'velocity_max', 'limit_action')


def config_problem(values: Mapping[str, Any], n_dims: int = 0) -> str:
    """
    Return why ``~/execute`` would refuse these parameter values, or '' if it would not.

    ``n_dims``: the current model's dimensions (0: no model; list lengths are then only
    checked against each other's broadcast). What depends on the model's motion (a plan too
    long for trajectory mode, the planned path against the limits) is checked at ~/execute.
    """
    if values['late_tick_policy'] == 'catch_up' and values['output_mode'] == 'stream':
        return ('late_tick_policy catch_up is refused with output_mode stream: after a stall '
                'the first point would cover the whole stall and the next one, a period '
                'later, replace it (the robot would be asked for the stalled motion in one '
                'period); use slow_down, or output_mode trajectory (the controller plays the '
                'plan on its own clock)')
    for name in ('model_speed_max', 'model_acceleration_max', 'model_displacement_max'):
        if not all(math.isfinite(v) and v > 0.0 or v == math.inf for v in values[name]):
            return f'{name} must hold numbers > 0 (inf: no bound), got {list(values[name])[:8]}'
    lists = [values[name] for name in ('position_min', 'position_max', 'velocity_max')]
    n = n_dims or max(1, *(len(v) for v in lists))
    try:
        Limits.from_lists(*lists, n, values['limit_action'])
    except ValueError as exc:
        return str(exc)
    return ''


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (list, tuple)) or isinstance(b, (list, tuple)) or hasattr(a, 'tolist'):
        return list(a) == list(b)
    return a == b


class ParameterGuard:
    """
    The executor's ``set_parameters`` check beyond each value's own spec.

    A change is refused (with the reason) when ``~/execute`` would refuse the values it
    leads to (`config_problem`), when it changes a limit (`LIMIT_PARAMETERS`) while a movement
    runs (the movement was checked against the limits it started with; changed limits apply
    from the next ~/execute), or when it changes ``use_sim_time`` (the node's clock; it is
    set at start-up only: a clock switched mid-run makes every robot state look stale or
    future-stamped).

    Parameters
    ----------
    executing
        Returns True while a movement runs.
    n_dims
        Returns the current model's dimensions (0 without a model).

    """

    def __init__(self, executing, n_dims) -> None:
        self._current = None  # name -> the parameter's value now (the node's, at install)
        self._executing = executing
        self._n_dims = n_dims

    def install(self, node) -> None:
        """Check every ``set_parameters`` of ``node`` (an rclpy node) from now on."""
        def on_set(changes) -> SetParametersResult:
            problem = self.problem({p.name: p.value for p in changes})
            return SetParametersResult(successful=not problem, reason=problem)

        self._current = lambda name: node.get_parameter(name).value
        node.add_on_set_parameters_callback(on_set)

    def problem(self, changes: Mapping[str, Any]) -> str:
        """Return why the parameter ``changes`` (name -> value) are refused, or ''."""
        sim_time = changes.get('use_sim_time')
        if 'use_sim_time' in changes and not _same(sim_time, self._current('use_sim_time')):
            return ('use_sim_time is set at start-up only: switching the clock mid-run would '
                    'make every robot state look stale or future-stamped')
        values = {spec.name: self._current(spec.name) for spec in SCHEMA}
        changed = [name for name, value in changes.items()
                   if name in values and not _same(value, values[name])]
        moving = [name for name in changed if name in LIMIT_PARAMETERS]
        if moving and self._executing():
            return (f'{", ".join(moving)} cannot change while a movement runs (it was checked '
                    'against the limits it started with): ~/stop first, or set them for the '
                    'next ~/execute when idle')
        values.update({name: changes[name] for name in changed})
        return config_problem(values, self._n_dims())
