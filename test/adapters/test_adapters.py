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

"""msg_adapters on rosbags messages and on real rclpy messages (same field names)."""
from __future__ import annotations

from msg_adapters.joint_state import build_joint_state, joint_positions, JointStateSelector
from msg_adapters.joint_trajectory import build_joint_trajectory, joint_trajectory_to_arrays
from msg_adapters.pose import (build_pose_stamped, compose, invert, pose_stamped_to_arrays,
                               quaternion_continuous, quaternion_multiply, quaternion_rotate)
from msg_adapters.stamps import ns_to_sec_nanosec, stamp_to_ns
from msg_adapters.tf import TfChainSampler, TransformTree
from msg_adapters.typestore import jazzy_typestore, to_rosbags
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

RNG = np.random.default_rng(7)


def test_joint_state_rclpy_and_rosbags_agree():
    msg = build_joint_state(['a', 'b', 'c'], [1.0, 2.0, 3.0], [0.1, 0.2, 0.3],
                            stamp_ns=1_500_000_001)
    assert stamp_to_ns(msg.header.stamp) == 1_500_000_001
    for m in (msg, to_rosbags(msg)):
        np.testing.assert_array_equal(joint_positions(m, ['c', 'a']), [3.0, 1.0])
        np.testing.assert_array_equal(JointStateSelector().select(m, 'velocity'),
                                      [0.1, 0.2, 0.3])


def test_joint_state_selector_follows_name_order_changes():
    sel = JointStateSelector(['a', 'b'])
    first = build_joint_state(['a', 'b'], [1.0, 2.0])
    swapped = build_joint_state(['b', 'x', 'a'], [2.0, 7.0, 1.0])
    for m in (first, swapped, first):
        np.testing.assert_array_equal(sel.select(m), [1.0, 2.0])
    assert sel.select(build_joint_state(['gripper'], [0.04])) is None
    with pytest.raises(ValueError, match=r"missing joint\(s\) \['b'\]"):
        sel.select(build_joint_state(['a'], [1.0]))
    with pytest.raises(ValueError, match='duplicates'):
        JointStateSelector(['a', 'a'])
    with pytest.raises(ValueError, match='2 values for 3 names'):
        build_joint_state(['a', 'b', 'c'], [1.0, 2.0])


def test_quaternion_helpers_match_scipy():
    r1, r2 = Rotation.random(2, random_state=3)
    q1, q2 = r1.as_quat(), r2.as_quat()  # scipy uses x y z w too
    np.testing.assert_allclose(quaternion_multiply(q1, q2), (r1 * r2).as_quat()
                               * np.sign((r1 * r2).as_quat() @ quaternion_multiply(q1, q2)),
                               atol=1e-12)
    v = RNG.normal(size=(5, 3))
    np.testing.assert_allclose(quaternion_rotate(q1, v), r1.apply(v), atol=1e-12)
    p, q = compose(*invert(np.array([1.0, 2.0, 3.0]), q1), np.array([1.0, 2.0, 3.0]), q1)
    np.testing.assert_allclose(p, 0.0, atol=1e-12)
    assert abs(abs(q[3]) - 1.0) < 1e-12


def test_quaternion_continuity():
    q = Rotation.from_euler('z', np.linspace(0, 1, 20)[:, None]).as_quat()
    flipped = q.copy()
    flipped[5:12] *= -1
    flipped[15:] *= -1
    np.testing.assert_allclose(quaternion_continuous(flipped), q)


def test_pose_stamped_roundtrip():
    msg = build_pose_stamped([0.1, 0.2, 0.3], [0.0, 0.0, 0.0, 2.0], 'base_link', 42)
    for m in (msg, to_rosbags(msg)):
        p, q, frame = pose_stamped_to_arrays(m)
        np.testing.assert_allclose(p, [0.1, 0.2, 0.3])
        np.testing.assert_allclose(q, [0, 0, 0, 1])
        assert frame == 'base_link'
    with pytest.raises(ValueError, match='zero norm'):
        build_pose_stamped([0, 0, 0], [0, 0, 0, 0], 'x')


def _tf_msg(edges, ns):
    T = jazzy_typestore().types
    out = []
    for parent, child, p, q in edges:
        out.append(T['geometry_msgs/msg/TransformStamped'](
            header=T['std_msgs/msg/Header'](stamp=T['builtin_interfaces/msg/Time'](
                sec=ns // 10**9, nanosec=ns % 10**9), frame_id=parent), child_frame_id=child,
            transform=T['geometry_msgs/msg/Transform'](
                translation=T['geometry_msgs/msg/Vector3'](x=p[0], y=p[1], z=p[2]),
                rotation=T['geometry_msgs/msg/Quaternion'](x=q[0], y=q[1], z=q[2], w=q[3]))))
    return T['tf2_msgs/msg/TFMessage'](transforms=out)


def test_tf_chain_through_common_ancestor():
    rots = Rotation.random(3, random_state=5)
    trans = RNG.normal(size=(3, 3))
    tree = TransformTree()
    # world -> base -> tool and world -> camera: tool in camera goes up and down the tree.
    tree.update(_tf_msg([('world', 'base', trans[0], rots[0].as_quat()),
                         ('/base', 'tool', trans[1], rots[1].as_quat()),
                         ('world', 'camera', trans[2], rots[2].as_quat())], 1))
    p, q = tree.lookup('camera', 'tool')
    world_tool_r = rots[0] * rots[1]
    world_tool_p = trans[0] + rots[0].apply(trans[1])
    want_r = rots[2].inv() * world_tool_r
    want_p = rots[2].inv().apply(world_tool_p - trans[2])
    np.testing.assert_allclose(p, want_p, atol=1e-12)
    assert abs(np.dot(q, want_r.as_quat())) == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(ValueError, match="frame 'nowhere' is not in the TF data"):
        tree.lookup('world', 'nowhere')


def test_tf_sampler_emits_on_dynamic_chain_updates():
    sampler = TfChainSampler('base', 'tool')
    ident = [0.0, 0.0, 0.0, 1.0]
    assert sampler.feed(_tf_msg([('flange', 'tool', [0, 0, 0.1], ident)], 0), static=True) \
        is None
    assert sampler.feed(_tf_msg([('other', 'thing', [0, 0, 0], ident)], 5)) is None
    stamp, p, _ = sampler.feed(_tf_msg([('base', 'flange', [1, 0, 0], ident)], 7))
    assert stamp == 7
    np.testing.assert_allclose(p, [1, 0, 0.1])


def test_joint_trajectory_roundtrip_rclpy_and_rosbags():
    times = np.array([0.0, 0.1, 0.25])
    positions = RNG.normal(size=(3, 2))
    msg = build_joint_trajectory(['a', 'b'], times, positions, velocities=np.zeros((3, 2)))
    for m in (msg, to_rosbags(msg)):
        t, p, names = joint_trajectory_to_arrays(m, ['b', 'a'])
        np.testing.assert_allclose(t, times)
        np.testing.assert_allclose(p, positions[:, ::-1])
        assert names == ('b', 'a')
    with pytest.raises(ValueError, match=r"missing joint\(s\) \['c'\]"):
        joint_trajectory_to_arrays(msg, ['c'])
    with pytest.raises(ValueError, match='increasing'):
        build_joint_trajectory(['a'], [0.2, 0.1], [[0.0], [1.0]])


def test_stamps():
    assert ns_to_sec_nanosec(3_000_000_007) == (3, 7)
    with pytest.raises(ValueError, match='non-negative'):
        ns_to_sec_nanosec(-1)


def test_cdr_decoder_agrees_with_full_deserialization():
    from msg_adapters.joint_state import JointStateCdrDecoder

    store = jazzy_typestore()
    decoder = JointStateCdrDecoder(['b', 'a'])
    reference = JointStateSelector(['b', 'a'])
    cases = [(['a', 'b'], 'base'), (['a', 'b'], ''), (['b', 'a', 'joint_long_name'], 'xy'),
             (['b', 'a', 'joint_long_name'], 'xy'), (['a', 'b'], 'frame_1234567')]
    for k, (names, frame) in enumerate(cases):
        msg = to_rosbags(build_joint_state(names, RNG.normal(size=len(names)),
                                           RNG.normal(size=len(names)),
                                           stamp_ns=10**9 * k + 123, frame_id=frame))
        raw = store.serialize_cdr(msg, 'sensor_msgs/msg/JointState')
        stamp, values = decoder.decode(raw)
        assert stamp == 10**9 * k + 123
        np.testing.assert_array_equal(values, reference.select(msg))
    gripper = to_rosbags(build_joint_state(['g'], [0.1]))
    assert decoder.decode(store.serialize_cdr(gripper, 'sensor_msgs/msg/JointState'))[1] is None
    big = store.serialize_cdr(msg, 'sensor_msgs/msg/JointState', little_endian=False)
    assert decoder.decode(big) is None  # the caller falls back to deserialize_cdr
    short = to_rosbags(build_joint_state(['a', 'b'], [1.0, 2.0]))
    short.position = np.array([1.0])
    with pytest.raises(ValueError, match='1 values for 2 names'):
        decoder.decode(store.serialize_cdr(short, 'sensor_msgs/msg/JointState'))
