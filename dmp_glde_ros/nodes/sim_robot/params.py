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

"""The sim_robot node's parameter schema (the table in docs/robots.md is generated from it)."""
from __future__ import annotations

from dmp_glde_ros.nodes.params import Kind, ParamSpec
from dmp_glde_ros.nodes.topics import (JOINT_OUTPUT_TOPIC, JOINT_STATE_TOPIC, POSE_COMMAND_TOPIC,
                                       POSE_STATE_TOPIC)

SPACES = ('joint', 'cartesian')
CONTROLS = ('computed_torque', 'pd_gravity')

SCHEMA = (
    ParamSpec('space', Kind.STRING, 'joint', 'joint: follow JointTrajectory; cartesian: follow '
              'PoseStamped by differential IK and publish the tool pose too; JointState is '
              'published in both', choices=SPACES, read_only=True),
    ParamSpec('model_path', Kind.STRING, '', 'MJCF file of the arm; empty: the bundled 7-DOF '
              'arm (Franka Panda parameters)', read_only=True),
    ParamSpec('joint_names', Kind.STRING_ARRAY, [], "the model's controlled joints, each "
              'driven by one motor; commands must name exactly these; empty: every hinge '
              'and slide joint of the model', read_only=True),
    ParamSpec('ee_site', Kind.STRING, '', "the tool point's site; empty: the model's last "
              'site', read_only=True),
    ParamSpec('initial_positions', Kind.DOUBLE_ARRAY, [], 'where the arm starts, one value '
              'per joint, rad or m; empty: zeros clamped into the joint limits',
              read_only=True),
    ParamSpec('command_topic', Kind.STRING, '', f'setpoints to follow; empty: '
              f'{JOINT_OUTPUT_TOPIC} (joint), {POSE_COMMAND_TOPIC} (cartesian)',
              read_only=True),
    ParamSpec('state_topic', Kind.STRING, '', f'JointState (reliable); empty: '
              f'{JOINT_STATE_TOPIC}', read_only=True),
    ParamSpec('pose_topic', Kind.STRING, '', f'cartesian: the tool pose (PoseStamped, '
              f'reliable); empty: {POSE_STATE_TOPIC}', read_only=True),
    ParamSpec('rate_hz', Kind.DOUBLE, 100.0, 'state publishing rate, Hz (a divisor of the '
              'physics rate is exact)', 1.0, 1000.0, read_only=True),
    ParamSpec('physics_rate_hz', Kind.DOUBLE, 1000.0, 'physics steps per simulated second',
              100.0, 10000.0, read_only=True),
    ParamSpec('real_time_factor', Kind.DOUBLE, 1.0, 'simulated seconds per wall second; the '
              'simulation never runs ahead of this; 0: as fast as it can', 0.0, 100.0,
              read_only=True),
    ParamSpec('control', Kind.STRING, 'computed_torque', 'joint controller: computed torque '
              '(M(q) (a + Kp e + Kd de) + bias) or PD torques with gravity/Coriolis '
              'compensation', choices=CONTROLS, read_only=True),
    ParamSpec('bandwidth', Kind.DOUBLE, 40.0, 'computed_torque: closed-loop natural '
              'frequency, rad/s (critically damped)', 1.0, 500.0, read_only=True),
    ParamSpec('stiffness', Kind.DOUBLE_ARRAY, [], 'pd_gravity: Kp per joint (one value or '
              "one per joint), N m/rad; empty: Franka's joint-impedance example gains",
              0.0, 1e5, read_only=True),
    ParamSpec('damping', Kind.DOUBLE_ARRAY, [], 'pd_gravity: Kd per joint, N m s/rad; empty: '
              "Franka's", 0.0, 1e4, read_only=True),
    ParamSpec('held_joints', Kind.STRING_ARRAY, [], 'joints whose reference stays where the '
              'joint is while listed (brakes); [] releases them'),
    ParamSpec('obstacles', Kind.STRING_ARRAY, [], 'obstacles in the world frame: "sphere X Y '
              'Z R" or "box X Y Z HX HY HZ" (m); setting it replaces them'),
    ParamSpec('obstacle_slots', Kind.INTEGER, 8, 'obstacles the simulation can hold '
              '(parameter and marker ones together)', 1, 64, read_only=True),
    ParamSpec('obstacle_topic', Kind.STRING, '~/obstacles', 'visualization_msgs/MarkerArray '
              'of SPHERE and CUBE markers, added, moved and deleted by (ns, id)',
              read_only=True),
    ParamSpec('contact_topic', Kind.STRING, '~/contact_force', 'geometry_msgs/WrenchStamped: '
              'total force of the obstacles on the arm, N, world frame, at rate_hz',
              read_only=True),
    ParamSpec('frame_id', Kind.STRING, 'base_link', "the model's world frame: of pose "
              'setpoints (others are refused; empty means this one), markers and the '
              'published pose', read_only=True),
    ParamSpec('setpoint_period', Kind.DOUBLE, 0.01, 'cartesian: a pose setpoint is reached '
              'this long after it arrives (one period of the executor), s', 0.0, 1.0,
              read_only=True),
    ParamSpec('ik_gain', Kind.DOUBLE, 50.0, 'cartesian: task-space error gain of the '
              'differential IK, 1/s', 0.1, 1000.0, read_only=True),
)
