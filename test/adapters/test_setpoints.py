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

"""Setpoint builders and goal readers (msg_adapters/setpoints.py), with rclpy and rosbags."""
from geometry_msgs.msg import PoseStamped
from msg_adapters.setpoints import (build_path, joint_goal, JointSetpointBuilder, pose_goal,
                                    PoseSetpointBuilder)
from msg_adapters.typestore import jazzy_typestore
import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory

NAMES = [f'joint{i}' for i in range(1, 8)]


def test_serialized_template_equals_the_message():
    builder = JointSetpointBuilder(NAMES, 0.002)
    rng = np.random.default_rng(1)
    for _ in range(3):
        y, yd, ydd = rng.normal(size=(3, 7))
        raw = builder.update_serialized(y, yd, ydd)
        msg = deserialize_message(raw, JointTrajectory)
        expected = deserialize_message(serialize_message(builder.update(y, yd, ydd)),
                                       JointTrajectory)
        assert msg == expected
        np.testing.assert_array_equal(msg.points[0].accelerations, ydd)
        assert msg.points[0].time_from_start.nanosec == 2_000_000
        # Strict CDR readers (rosbags, for recorded bags) accept it too.
        again = jazzy_typestore().deserialize_cdr(raw, 'trajectory_msgs/msg/JointTrajectory')
        np.testing.assert_array_equal(again.points[0].positions, y)


def test_serialized_setpoint_states_the_interval_it_covers():
    builder = JointSetpointBuilder(NAMES, 0.002)
    y = np.arange(7.0)
    late = deserialize_message(builder.update_serialized(y, y, y, 6_000_000), JointTrajectory)
    assert (late.points[0].time_from_start.sec, late.points[0].time_from_start.nanosec) == \
        (0, 6_000_000)
    long = deserialize_message(builder.update_serialized(y, y, y, 2_500_000_000), JointTrajectory)
    assert (long.points[0].time_from_start.sec, long.points[0].time_from_start.nanosec) == \
        (2, 500_000_000)
    again = deserialize_message(builder.update_serialized(y, y, y), JointTrajectory)
    assert again.points[0].time_from_start.nanosec == 2_000_000
    np.testing.assert_array_equal(again.points[0].positions, y)


def test_builder_reuses_its_message():
    builder = JointSetpointBuilder(NAMES, 0.01)
    first = builder.update(np.zeros(7), np.zeros(7), np.zeros(7))
    second = builder.update(np.ones(7), np.ones(7), np.ones(7))
    assert first is second and list(second.points[0].positions) == [1.0] * 7
    with pytest.raises(ValueError, match='joint name'):
        JointSetpointBuilder([], 0.01)


def test_pose_builder_and_path():
    msg = PoseSetpointBuilder('base_link').update(np.array([1.0, 2.0, 3.0]),
                                                  (0.0, 0.0, 0.0, 1.0), 1_500_000_000)
    assert msg.header.frame_id == 'base_link' and msg.header.stamp.sec == 1
    assert (msg.pose.position.x, msg.pose.orientation.w) == (1.0, 1.0)
    path = build_path(np.zeros((4, 3)), None, 'base_link', times=np.arange(4) * 0.1)
    assert len(path.poses) == 4 and path.poses[3].header.stamp.nanosec == 300_000_000
    with pytest.raises(ValueError, match='shape'):
        build_path(np.zeros((4, 2)), None, 'base_link')


def test_joint_goal_by_name():
    msg = JointState(name=list(reversed(NAMES)), position=[float(i) for i in range(7)])
    goal, extras = joint_goal(msg, NAMES)
    np.testing.assert_array_equal(goal, np.arange(7.0)[::-1])
    assert extras == []
    # A full-robot goal: the model's joints are used, the gripper is ignored (and named).
    full = JointState(name=NAMES + ['gripper'], position=[float(i) for i in range(8)])
    goal, extras = joint_goal(full, NAMES)
    np.testing.assert_array_equal(goal, np.arange(7.0))
    assert extras == ['gripper']
    cases = [
        (JointState(name=NAMES[:3], position=[0.0] * 3), 'missing'),
        (JointState(name=NAMES[:6] + ['typo'], position=[0.0] * 7), 'missing'),
        (JointState(name=NAMES, position=[0.0] * 6), 'positions'),
        (JointState(name=NAMES, position=[float('nan')] + [0.0] * 6), 'NaN'),
    ]
    for bad, word in cases:
        with pytest.raises(ValueError, match=word):
            joint_goal(bad, NAMES)


def test_pose_goal_checks_frame_and_values():
    msg = PoseStamped()
    msg.header.frame_id = 'base_link'
    msg.pose.orientation.z = 2.0
    msg.pose.orientation.w = 0.0
    position, q = pose_goal(msg, 'base_link')
    np.testing.assert_array_equal(q, [0.0, 0.0, 1.0, 0.0])
    msg.header.frame_id = ''
    pose_goal(msg, 'base_link')  # empty frame: the model's frame
    msg.header.frame_id = 'world'
    with pytest.raises(ValueError, match="frame 'world'"):
        pose_goal(msg, 'base_link')
    msg.header.frame_id = 'base_link'
    msg.pose.orientation.z = 0.0
    with pytest.raises(ValueError, match='zero quaternion'):
        pose_goal(msg, 'base_link')
