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

"""The sim_robot node with real rclpy: its topics, refusals, and the executor playing on it."""
import json

from dmp_glde_ros.nodes.params import schema_table
from dmp_glde_ros.nodes.sim_robot.node import SimRobotNode
from dmp_glde_ros.nodes.sim_robot.params import SCHEMA
from harness.data import REPO
from harness.ros import Graph, typed, wait_for
from msg_adapters.joint_trajectory import build_joint_trajectory
import numpy as np
import pytest
from rcl_interfaces.msg import Log
from rclpy.qos import QoSProfile
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from trajectory_msgs.msg import JointTrajectory

START = [0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8]
JOINTS = [f'joint{i}' for i in range(1, 8)]
COMMANDS = '/joint_trajectory_controller/joint_trajectory'


class SimGraph(Graph):
    """A sim_robot and a client with a default-QoS (reliable, depth 10) state subscriber."""

    def __init__(self, **params) -> None:
        super().__init__('sim_robot_test_client')
        params.setdefault('initial_positions', START)
        self.robot = self.add(SimRobotNode(context=self.ctx,
                                           parameter_overrides=typed(SCHEMA, params)))
        self.states = []
        self.logs = []
        self.statuses = []
        self.client.create_subscription(JointState, '/joint_states', self.states.append,
                                        QoSProfile(depth=10))
        self.client.create_subscription(Log, '/rosout', self._on_log, QoSProfile(depth=100))
        self.client.create_subscription(String, '/sim_robot/status',
                                        lambda m: self.statuses.append(json.loads(m.data)), 10)
        self.commands = self.client.create_publisher(JointTrajectory, COMMANDS, 10)
        self.start()

    def _on_log(self, msg: Log) -> None:
        if msg.name == 'sim_robot':
            self.logs.append(msg.msg)

    def wait_states(self, count: int, timeout: float = 20.0):
        start = len(self.states)
        wait_for(lambda: len(self.states) >= start + count, timeout, f'{count} joint states')
        return self.states[-1]

    def send(self, names, positions, time_from_start=0.5):
        wait_for(lambda: self.commands.get_subscription_count() > 0, 10.0, 'the robot')
        self.commands.publish(build_joint_trajectory(
            names, np.array([time_from_start]), np.array([positions], dtype=float)))


@pytest.fixture
def sim():
    graphs = []

    def make(**params):
        graphs.append(SimGraph(**params))
        return graphs[-1]

    yield make
    for g in graphs:
        g.close()


def test_default_qos_subscriber_receives_position_velocity_effort(sim):
    g = sim()
    msg = g.wait_states(5)
    assert list(msg.name) == JOINTS
    assert len(msg.position) == len(msg.velocity) == len(msg.effort) == 7
    np.testing.assert_allclose(msg.position, START, atol=1e-6)  # held still under gravity
    assert abs(msg.effort[1]) > 1.0  # gravity is carried by the actuators
    status = wait_for(lambda: g.statuses, 10.0, 'a status')[-1]
    assert status['physics_steps'] > 0 and status['real_time_factor'] <= 1.01


def test_malformed_setpoints_are_refused_and_publishing_goes_on(sim):
    g = sim()
    g.wait_states(2)
    g.send(['joint1', 'jointX'] + JOINTS[2:], START)
    g.send(JOINTS, [float('nan')] + START[1:])
    wait_for(lambda: g.robot.rejected_commands >= 2, 10.0, 'two refusals')
    wait_for(lambda: any('ignoring command' in m and 'jointX' in m for m in g.logs), 10.0,
             'the refusal in the log')
    beyond = list(START)
    beyond[3] = 0.5
    g.send(JOINTS, beyond, 0.3)
    wait_for(lambda: any('beyond the joint limits' in m and 'joint4' in m for m in g.logs),
             10.0, 'the clamp in the log')
    msg = g.wait_states(20)
    assert g.robot.clamped_commands == 1 and g.robot.accepted_commands == 1
    assert msg.position[3] <= -0.0698 + 1e-3


def test_contact_is_reported_on_its_topic_and_in_the_log(sim):
    from geometry_msgs.msg import WrenchStamped

    forces = []
    g = sim(obstacles=['box 0.35 0.17 0.55 0.03 0.03 0.03'])
    g.client.create_subscription(WrenchStamped, '/sim_robot/contact_force',
                                 lambda m: forces.append(m.wrench.force.y), 10)
    g.wait_states(2)
    goal = list(START)
    goal[0] = 0.9  # swings the tool point sideways into the box
    g.send(JOINTS, goal, 1.0)
    wait_for(lambda: any('contact with an obstacle' in m for m in g.logs), 20.0,
             'the first-contact log')
    assert g.robot.contact_force_max > 1.0
    wait_for(lambda: forces and min(forces) < -1.0, 10.0, 'a force pushing the arm back')


def test_marker_obstacles_are_placed_and_deleted_at_runtime(sim):
    from msg_adapters.obstacles import build_marker
    from visualization_msgs.msg import Marker, MarkerArray

    g = sim()
    g.wait_states(2)
    pub = g.client.create_publisher(MarkerArray, '/sim_robot/obstacles', 10)
    wait_for(lambda: pub.get_subscription_count() > 0, 10.0, 'the obstacle subscription')
    # A box around the tool point (0.386, 0, 0.549 at START): in contact at once.
    pub.publish(MarkerArray(markers=[build_marker(('test', 3), 'box', (0.386, 0.0, 0.6),
                                                  (0.05, 0.05, 0.05), 'base_link')]))
    wait_for(lambda: any('contact with an obstacle' in m for m in g.logs), 10.0,
             'contact with the marker box')
    pub.publish(MarkerArray(markers=[Marker(action=Marker.DELETEALL)]))
    wait_for(lambda: any('contact released' in m for m in g.logs), 10.0, 'the release')
    assert g.robot.arm.obstacles == [None] * g.robot.arm.n_obstacles


def test_held_joints_stay_where_they_are_while_the_others_move(sim):
    from rclpy.parameter import Parameter

    g = sim()
    g.wait_states(2)
    result = g.robot.set_parameters([Parameter('held_joints', Parameter.Type.STRING_ARRAY,
                                               ['joint2'])])
    assert result[0].successful
    goal = list(START)
    goal[0], goal[1] = 0.3, -0.2
    g.send(JOINTS, goal, 0.3)
    wait_for(lambda: abs(g.states[-1].position[0] - 0.3) < 1e-3, 20.0, 'joint1 at its goal')
    assert abs(g.states[-1].position[1] - START[1]) < 1e-3
    refused = g.robot.set_parameters([Parameter('held_joints', Parameter.Type.STRING_ARRAY,
                                                ['elbow'])])
    assert not refused[0].successful and 'elbow' in refused[0].reason


def test_a_stamped_plan_is_followed_by_its_times_and_an_ended_one_refused(sim):
    g = sim()
    g.wait_states(2)
    wait_for(lambda: g.commands.get_subscription_count() > 0, 10.0, 'the robot')
    times = np.linspace(0.0, 1.0, 51)
    goal = np.array(START) + [0.4, 0.2, 0.0, 0.2, 0.0, 0.0, 0.0]
    s = (1.0 - np.cos(np.pi * times)) / 2.0
    plan = np.array(START) + s[:, None] * (goal - np.array(START))
    now = g.client.get_clock().now().nanoseconds
    g.commands.publish(build_joint_trajectory(JOINTS, times, plan, stamp_ns=now + 300_000_000))
    wait_for(lambda: g.robot.accepted_commands == 1, 10.0, 'the plan')
    wait_for(lambda: abs(g.states[-1].position[0] - goal[0]) < 1e-3, 20.0, 'the plan end')
    assert abs(g.states[-1].position[3] - goal[3]) < 1e-3
    g.commands.publish(build_joint_trajectory(JOINTS, times, plan, stamp_ns=now - 5_000_000_000))
    wait_for(lambda: any('trajectory ended' in m for m in g.logs), 10.0, 'the refusal')
    assert g.robot.rejected_commands == 1


def test_cartesian_interface_follows_pose_setpoints_and_publishes_the_pose(sim):
    from geometry_msgs.msg import PoseStamped

    g = sim(space='cartesian')
    poses = []
    g.client.create_subscription(PoseStamped, '/current_pose', poses.append, 10)
    pub = g.client.create_publisher(PoseStamped, '/executor/pose_setpoint', 10)
    wait_for(lambda: poses and pub.get_subscription_count() > 0, 10.0, 'the pose stream')
    start = poses[-1].pose
    target = PoseStamped()
    target.header.frame_id = 'base_link'
    target.pose.position.x = start.position.x + 0.05
    target.pose.position.y = start.position.y - 0.05
    target.pose.position.z = start.position.z
    target.pose.orientation = start.orientation
    pub.publish(target)

    def reached():
        p = poses[-1].pose.position
        return np.linalg.norm([p.x - target.pose.position.x, p.y - target.pose.position.y,
                               p.z - target.pose.position.z]) < 2e-3

    wait_for(reached, 20.0, 'the tool point at the setpoint')
    elsewhere = PoseStamped()
    elsewhere.header.frame_id = 'world'
    elsewhere.pose.orientation.w = 1.0
    pub.publish(elsewhere)
    wait_for(lambda: g.robot.rejected_commands == 1, 10.0, 'the wrong frame refused')
    assert len(g.wait_states(2).position) == 7


def test_docs_table_matches_the_schema():
    page = (REPO / 'docs' / 'robots.md').read_text(encoding='utf-8')
    section = page.split('## Simulated arm (`sim_robot`)', 1)[1].split('\n## ', 1)[0]
    assert schema_table(SCHEMA) in section
