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
A mock_robot (plus, optionally, an executor) and a client in one rclpy Context.

Each node spins on its own thread, as in separate processes. The client records the robot's
states (stamped by the robot's ROS clock), the executor's commands (joint or Cartesian) with
their arrival ROS time, and the robot's log; it sets ``held_joints`` through the robot's
parameter service, as any client would.
"""
from __future__ import annotations

import math
import threading
from typing import Any, List, Tuple

from dmp_glde_ros.nodes.mock_robot import MockRobotNode, POSE_COMMAND_TOPIC as POSE_COMMANDS
from dmp_glde_ros.nodes.mock_robot import SCHEMA
from dmp_glde_ros.nodes.qos import RELIABLE
from geometry_msgs.msg import PoseStamped
from harness.ros import wait_for
import numpy as np
from rcl_interfaces.msg import Log
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

KINDS = {spec.name: spec.kind.value for spec in SCHEMA}
COMMANDS = '/joint_trajectory_controller/joint_trajectory'


class RobotGraph:
    """A mock_robot (plus, optionally, an executor) and a client, each on its own thread."""

    def __init__(self, executor_params=None, **robot_params) -> None:
        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.robot = MockRobotNode(context=self.ctx, parameter_overrides=[
            Parameter(k, KINDS[k], v) for k, v in robot_params.items()])
        self.executor_node = None
        nodes = [self.robot]
        if executor_params is not None:
            from dmp_glde_ros.nodes.executor import ExecutorNode, SCHEMA as EXECUTOR_SCHEMA

            kinds = {spec.name: spec.kind.value for spec in EXECUTOR_SCHEMA}
            self.executor_node = ExecutorNode(context=self.ctx, parameter_overrides=[
                Parameter(k, kinds[k], v) for k, v in executor_params.items()])
            nodes.append(self.executor_node)
        self.client = rclpy.create_node('mock_robot_test_client', context=self.ctx)
        self.base_ns = self.client.get_clock().now().nanoseconds
        nodes.append(self.client)
        self.cartesian = robot_params.get('space') == 'cartesian'
        self.states: List[tuple] = []
        self.logs: List[str] = []
        self._lock = threading.Lock()
        # Best effort like the robot's SENSOR publisher, deep enough to keep every state.
        record = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)
        if self.cartesian:
            self.client.create_subscription(PoseStamped, '/current_pose', self._on_pose, record)
            self.command_pub = self.client.create_publisher(
                PoseStamped, '/executor/pose_setpoint', RELIABLE)
        else:
            self.client.create_subscription(JointState, '/joint_states', self._on_state, record)
            self.command_pub = self.client.create_publisher(JointTrajectory, COMMANDS, RELIABLE)
        self.commands: List[tuple] = []
        if executor_params is not None:
            deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE)
            if self.cartesian:
                self.client.create_subscription(PoseStamped, POSE_COMMANDS,
                                                self._on_pose_command, deep)
            else:
                self.client.create_subscription(JointTrajectory, COMMANDS, self._on_command,
                                                deep)
        self.client.create_subscription(Log, '/rosout', self._on_log,
                                        QoSProfile(depth=1000,
                                                   reliability=ReliabilityPolicy.RELIABLE))
        self.executors = []
        for node in nodes:
            ex = SingleThreadedExecutor(context=self.ctx)
            ex.add_node(node)
            self.executors.append(ex)
        self.threads = [threading.Thread(target=ex.spin, daemon=True) for ex in self.executors]
        for thread in self.threads:
            thread.start()
        wait_for(lambda: self.command_pub.get_subscription_count() > 0, 10.0,
                 'the robot subscribed to its commands')
        wait_for(lambda: len(self.states) > 2, 10.0, 'robot states')

    def _seconds(self, stamp) -> float:
        # Seconds since the graph started: float seconds since 1970 resolve only ~0.2 us.
        return (stamp.sec * 1_000_000_000 + stamp.nanosec - self.base_ns) * 1e-9

    def _on_state(self, msg: JointState) -> None:
        stamp = self._seconds(msg.header.stamp)
        with self._lock:
            self.states.append((stamp, list(msg.name), list(msg.position), list(msg.velocity)))

    def _on_pose(self, msg: PoseStamped) -> None:
        stamp = self._seconds(msg.header.stamp)
        p, o = msg.pose.position, msg.pose.orientation
        with self._lock:
            self.states.append((stamp, msg.header.frame_id, [p.x, p.y, p.z],
                                [o.x, o.y, o.z, o.w]))

    def _on_command(self, msg: JointTrajectory) -> None:
        with self._lock:
            self.commands.append((self.now(), list(msg.points[0].positions), len(msg.points)))

    def _on_pose_command(self, msg: PoseStamped) -> None:
        p = msg.pose.position
        with self._lock:
            self.commands.append((self.now(), [p.x, p.y, p.z], 1))

    def _on_log(self, msg: Log) -> None:
        if msg.name.endswith('mock_robot'):
            self.logs.append(msg.msg)

    def now(self) -> float:
        """ROS time (the clock the robot stamps its states with), s since the graph started."""
        return (self.client.get_clock().now().nanoseconds - self.base_ns) * 1e-9

    def stamp_ns(self, t: float) -> int:
        """ROS time in ns of ``t`` (s since the graph started), for header stamps."""
        return self.base_ns + int(round(t * 1e9))

    def recorded(self, start: float = -math.inf, end: float = math.inf):
        """(stamps (K,), positions (K, D), velocities or orientations (K, .)) in [start, end]."""
        with self._lock:
            rows = [s for s in self.states if start <= s[0] <= end]
        return (np.array([r[0] for r in rows]), np.array([r[2] for r in rows]),
                np.array([r[3] for r in rows]))

    def sent(self, start: float = -math.inf) -> Tuple[np.ndarray, np.ndarray]:
        """(arrival ROS times (N,) s, first-point positions (N, D)) of the commands recorded."""
        with self._lock:
            rows = [c for c in self.commands if c[0] >= start]
        return np.array([r[0] for r in rows]), np.array([r[1] for r in rows])

    def latest(self) -> tuple:
        with self._lock:
            return self.states[-1]

    def wait_stamp(self, stamp: float, timeout: float = 10.0) -> None:
        """Wait for a robot state stamped at or after ``stamp`` (ROS time, s)."""
        wait_for(lambda: self.latest()[0] >= stamp, timeout, f'a state stamped {stamp:.3f}')

    def client_trigger(self, service: str, timeout: float = 10.0) -> Any:
        """Call the ``std_srvs/Trigger`` service ``service``; return its reply."""
        client = self.client.create_client(Trigger, service)
        assert client.wait_for_service(timeout_sec=10.0), f'{service} not available'
        future = client.call_async(Trigger.Request())
        wait_for(future.done, timeout, f'the {service} reply')
        return future.result()

    def set_held(self, names) -> Any:
        client = AsyncParameterClient(self.client, 'mock_robot')
        assert client.wait_for_services(timeout_sec=10.0)
        future = client.set_parameters([Parameter('held_joints', Parameter.Type.STRING_ARRAY,
                                                  list(names))])
        wait_for(future.done, 10.0, 'the parameter set reply')
        return future.result().results[0]

    def close(self) -> None:
        for ex in self.executors:
            ex.shutdown(timeout_sec=2.0)
        for thread in self.threads:
            thread.join(timeout=5.0)
        for node in (self.robot, self.executor_node, self.client):
            if node is not None:
                node.destroy_node()
        rclpy.shutdown(context=self.ctx)
