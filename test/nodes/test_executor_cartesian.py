"""The executor with a Cartesian model: PoseStamped setpoints, slerped orientation, Path preview."""
from __future__ import annotations

from pathlib import Path
import sys

import numpy as np
import pytest
from geometry_msgs.msg import PoseStamped

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / 'replay'))
from executor_harness import (ExecutorGraph, cartesian_demos, cartesian_model,  # noqa: E402
                              wait_for, write_model)

POSE_TOPIC = '/executor/pose_setpoint'


@pytest.fixture(scope='module')
def demo():
    return cartesian_demos()[0]


def _pose(position, quaternion, frame):
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = map(float, position)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = map(float, quaternion)
    return msg


def _arrays(setpoints):
    p = np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in setpoints])
    q = np.array([[m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                   m.pose.orientation.w] for m in setpoints])
    return p, q


def test_pose_setpoints_follow_position_and_orientation_goals(demo, tmp_path):
    path = write_model(cartesian_model(demo), tmp_path / 'cart.json')
    g = ExecutorGraph(output_type=PoseStamped, output_topic=POSE_TOPIC, model_path=path)
    try:
        g.wait_subscribers(g.goal_pub)
        q_goal = np.array([0.0, 0.0, np.sin(0.4), np.cos(0.4)])
        goal = demo.goal + np.array([0.05, -0.05, 0.02])
        g.goal_pub.publish(_pose(goal, q_goal, 'base_link'))
        wait_for(lambda: g.node.goal is not None, 5.0, 'goal')
        g.goal_pub.publish(_pose(goal + 1.0, q_goal, 'world'))       # wrong frame
        g.goal_pub.publish(_pose([np.nan, 0, 0], q_goal, 'base_link'))  # NaN
        g.goal_pub.publish(_pose(goal, [0, 0, 0, 0], 'base_link'))      # zero quaternion
        assert g.call('execute').success
        status = g.wait_state('finished', timeout=15.0)
        assert status['rejected_goals'] == 3
        p, q = _arrays(g.setpoints)
        assert all(m.header.frame_id == 'base_link' for m in g.setpoints)
        np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)
        np.testing.assert_allclose(p[-1], goal, atol=2e-3)
        assert min(np.linalg.norm(q[-1] - q_goal), np.linalg.norm(q[-1] + q_goal)) < 1e-3
        start_q = demo.orientations[0]
        assert min(np.linalg.norm(q[0] - start_q), np.linalg.norm(q[0] + start_q)) < 0.05
        # Orientation and position share the progress: small steps per tick. A late tick
        # integrates several periods at once; the header stamps say how many.
        stamps = np.array([m.header.stamp.sec + 1e-9 * m.header.stamp.nanosec
                           for m in g.setpoints])
        periods = np.maximum(1.0, np.round(np.diff(stamps) / 0.01))
        dq = np.linalg.norm(np.diff(q, axis=0), axis=1)
        assert np.all(dq < 0.06 * periods), (dq / periods).max()
        preview = g.previews[-1]
        assert preview.header.frame_id == 'base_link' and len(preview.poses) > 100
    finally:
        g.close()
