#!/usr/bin/env python3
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
Generate the sample bags in this directory (deterministic: same seed, same bytes of data).

    python bags/make_sample_bags.py            # rewrites bags/joint_demos, bags/cartesian_demos,
                                               # bags/twisting_demo

Movement model: human-like point-to-point reaches, each a minimum-jerk profile (bell-shaped
speed), separated by rest; sensor noise on every sample; header stamps with clock jitter and
bag receive times a little later. The schedules below are the ground truth the tests check
the segmented demonstrations against.
"""
from __future__ import annotations

from pathlib import Path
import shutil
import sys
from typing import Dict, List

from dmp_glde_ros.io.bag_writer import BagRecorder
from msg_adapters.pose import quaternion_conjugate, quaternion_multiply, quaternion_rotate
from msg_adapters.typestore import jazzy_typestore
import numpy as np

HERE = Path(__file__).resolve().parent

SEED = 20261212
T0_NS = 1_765_500_000 * 1_000_000_000  # bag start, a plausible epoch time
JOINT_NAMES = tuple(f'joint{i}' for i in range(1, 8))
JOINT_RATE_HZ = 100.0
GRIPPER_RATE_HZ = 10.0
POSE_RATE_HZ = 200.0
TF_RATE_HZ = 100.0

# Joint-space waypoints (rad) of a 7-DoF arm; consecutive reaches move the main joints by
# 0.5-1.5 rad. Durations (s) of the reaches and of the rests before/between/after them.
JOINT_WAYPOINTS = np.array([
    [0.00, -0.50, 0.00, -2.00, 0.00, 1.50, 0.80],
    [0.90, -0.10, 0.30, -1.40, 0.20, 1.80, 1.30],
    [-0.40, 0.30, -0.20, -0.90, -0.30, 2.20, 0.40],
    [0.50, -0.60, 0.40, -2.10, 0.50, 1.30, 1.10],
])
JOINT_DURATIONS = (1.3, 1.8, 1.5)
JOINT_RESTS = (1.0, 1.1, 0.9, 1.0)

# Cartesian waypoints of tool0 in base_link (m) and tool yaw (rad); reaches of 0.2-0.4 m.
CART_WAYPOINTS = np.array([
    [0.45, 0.00, 0.35],
    [0.55, 0.25, 0.20],
    [0.35, -0.05, 0.30],
    [0.60, -0.20, 0.15],
])
CART_YAWS = (0.0, 0.5, -0.2, 0.3)
CART_DURATIONS = (1.4, 1.2, 1.7)
CART_RESTS = (1.0, 1.0, 1.2, 1.0)
# flange -> tool0, published once on /tf_static: 10 cm along z, 45 deg about z.
TOOL_OFFSET = np.array([0.0, 0.0, 0.10])
TOOL_ROTATION = np.array([0.0, 0.0, np.sin(np.pi / 8), np.cos(np.pi / 8)])

# One reach whose orientation leaves the start-goal geodesic by ~34 deg: tool yaw 0 -> 0.5 rad
# (minimum jerk) with a 0.6 rad roll bump 16 s^2 (1 - s)^2 in between (issue 12's case).
TWIST_WAYPOINTS = np.array([[0.40, 0.00, 0.30], [0.70, 0.10, 0.25]])
TWIST_DURATIONS = (1.5,)
TWIST_RESTS = (1.0, 1.0)
TWIST_YAW = 0.5
TWIST_ROLL = 0.6
TWIST_ORIENTATION_NOISE = 1e-4  # rad, per axis


def schedule(durations, rests) -> List[Dict[str, float]]:
    """Start and end time (s from bag start) of every reach."""
    out, t = [], rests[0]
    for k, duration in enumerate(durations):
        out.append({'start_time': t, 'end_time': t + duration, 'duration': duration})
        t += duration + rests[k + 1]
    return out


def total_time(durations, rests) -> float:
    return float(sum(durations) + sum(rests))


def min_jerk(t: np.ndarray, waypoints: np.ndarray, durations, rests) -> np.ndarray:
    """Positions (N, D) at times t (s) of rest-reach-rest... through ``waypoints``."""
    out = np.repeat(waypoints[:1], t.size, axis=0).astype(float)
    for k, seg in enumerate(schedule(durations, rests)):
        s = np.clip((t - seg['start_time']) / seg['duration'], 0.0, 1.0)
        shape = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk: bell-shaped speed
        active = t >= seg['start_time']
        out[active] = waypoints[k] + shape[active, None] * (waypoints[k + 1] - waypoints[k])
    return out


def sample_times(rng, rate_hz: float, duration: float, jitter_s: float = 2e-4):
    """Header stamps (ns) at ``rate_hz`` with clock jitter, and receive times (ns) later."""
    n = int(duration * rate_hz)
    nominal = np.arange(n) / rate_hz
    stamps = nominal + rng.normal(0.0, jitter_s, n)
    stamps = np.maximum.accumulate(np.maximum(stamps, 0.0))
    receive = stamps + rng.uniform(0.5e-3, 2.5e-3, n)
    return stamps, (T0_NS + stamps * 1e9).astype(np.int64), (T0_NS + receive * 1e9).astype(
        np.int64)


def _header(T, ns: int, frame: str):
    return T['std_msgs/msg/Header'](
        stamp=T['builtin_interfaces/msg/Time'](sec=int(ns // 10**9), nanosec=int(ns % 10**9)),
        frame_id=frame)


def _chatter(bag, T, rng, duration):
    """Unrelated traffic: /chatter strings at 10 Hz and /diagnostics at 1 Hz."""
    bag.add_topic('/chatter', 'std_msgs/msg/String')
    bag.add_topic('/diagnostics', 'diagnostic_msgs/msg/DiagnosticArray')
    for i in range(int(duration * 10)):
        ns = T0_NS + int(i * 1e8) + int(rng.integers(0, 10**6))
        bag.write('/chatter', ns, T['std_msgs/msg/String'](data=f'hello world {i}'))
    for i in range(int(duration)):
        ns = T0_NS + i * 10**9 + 3 * 10**5
        status = T['diagnostic_msgs/msg/DiagnosticStatus'](
            level=0, name='arm_driver: connection', message='OK', hardware_id='arm',
            values=[T['diagnostic_msgs/msg/KeyValue'](key='cycle_time_ms', value='1.0')])
        bag.write('/diagnostics', ns, T['diagnostic_msgs/msg/DiagnosticArray'](
            header=_header(T, ns, ''), status=[status]))


def write_joint_bag(path, storage: str = 'sqlite3', seed: int = SEED) -> Path:
    """7-joint JointState demonstrations on /joint_states (plus a gripper and chatter)."""
    rng = np.random.default_rng(seed)
    T = jazzy_typestore().types
    duration = total_time(JOINT_DURATIONS, JOINT_RESTS)
    t, stamps, receive = sample_times(rng, JOINT_RATE_HZ, duration)
    q = min_jerk(t, JOINT_WAYPOINTS, JOINT_DURATIONS, JOINT_RESTS)
    qd = np.gradient(q, t, axis=0)
    q_meas = q + rng.normal(0.0, 2e-4, q.shape)  # encoder-level noise, rad
    qd_meas = qd + rng.normal(0.0, 5e-3, qd.shape)
    with BagRecorder(path, storage) as bag:
        bag.add_topic('/joint_states', 'sensor_msgs/msg/JointState')
        for i in range(t.size):
            bag.write('/joint_states', receive[i], T['sensor_msgs/msg/JointState'](
                header=_header(T, stamps[i], ''), name=list(JOINT_NAMES),
                position=q_meas[i], velocity=qd_meas[i], effort=np.empty(0)))
        # A gripper publishing on the same topic, as robot drivers do.
        for i in range(1, int(duration * GRIPPER_RATE_HZ)):
            ns = T0_NS + int(i / GRIPPER_RATE_HZ * 1e9) + 500_000
            bag.write('/joint_states', ns + 1_000_000, T['sensor_msgs/msg/JointState'](
                header=_header(T, ns, ''), name=['finger_joint'],
                position=np.array([0.04]), velocity=np.zeros(1), effort=np.empty(0)))
        _chatter(bag, T, rng, duration)
    return Path(path)


def cartesian_path(t: np.ndarray):
    """Positions (N, 3) m and orientations (N, 4) of tool0 in base_link at times t."""
    p = min_jerk(t, CART_WAYPOINTS, CART_DURATIONS, CART_RESTS)
    yaw = min_jerk(t, np.array(CART_YAWS)[:, None], CART_DURATIONS, CART_RESTS)[:, 0]
    down = np.array([1.0, 0.0, 0.0, 0.0])  # tool z axis pointing down
    yaw_q = np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2),
                      np.cos(yaw / 2)], axis=1)
    return p, quaternion_multiply(yaw_q, down)


def write_cartesian_bag(path, storage: str = 'mcap', seed: int = SEED) -> Path:
    """Write PoseStamped on /demo_pose and the same motion as /tf base_link->flange->tool0."""
    rng = np.random.default_rng(seed + 1)
    T = jazzy_typestore().types
    duration = total_time(CART_DURATIONS, CART_RESTS)

    def pose_msg(ns, p, q):
        return T['geometry_msgs/msg/Pose'](
            position=T['geometry_msgs/msg/Point'](x=p[0], y=p[1], z=p[2]),
            orientation=T['geometry_msgs/msg/Quaternion'](x=q[0], y=q[1], z=q[2], w=q[3]))

    def transform(ns, parent, child, p, q):
        return T['geometry_msgs/msg/TransformStamped'](
            header=_header(T, ns, parent), child_frame_id=child,
            transform=T['geometry_msgs/msg/Transform'](
                translation=T['geometry_msgs/msg/Vector3'](x=p[0], y=p[1], z=p[2]),
                rotation=T['geometry_msgs/msg/Quaternion'](x=q[0], y=q[1], z=q[2], w=q[3])))

    with BagRecorder(path, storage) as bag:
        bag.add_topic('/demo_pose', 'geometry_msgs/msg/PoseStamped')
        bag.add_topic('/tf', 'tf2_msgs/msg/TFMessage')
        bag.add_topic('/tf_static', 'tf2_msgs/msg/TFMessage')
        bag.write('/tf_static', T0_NS, T['tf2_msgs/msg/TFMessage'](transforms=[
            transform(T0_NS, 'flange', 'tool0', TOOL_OFFSET, TOOL_ROTATION)]))
        t, stamps, receive = sample_times(rng, POSE_RATE_HZ, duration)
        p, q = cartesian_path(t)
        p = p + rng.normal(0.0, 2e-4, p.shape)  # motion-capture noise, m
        # Some trackers switch between q and -q; the reader must make them continuous.
        q = np.where((t > CART_RESTS[0] + CART_DURATIONS[0] + 0.5)[:, None], -q, q)
        for i in range(t.size):
            bag.write('/demo_pose', receive[i], T['geometry_msgs/msg/PoseStamped'](
                header=_header(T, stamps[i], 'base_link'),
                pose=pose_msg(stamps[i], p[i], q[i])))
        t, stamps, receive = sample_times(rng, TF_RATE_HZ, duration)
        p, q = cartesian_path(t)
        # base_link -> flange = (base_link -> tool0) * inverse(flange -> tool0)
        q_inv = quaternion_conjugate(TOOL_ROTATION)
        q_flange = quaternion_multiply(q, q_inv)
        p_flange = p - quaternion_rotate(q_flange, np.broadcast_to(TOOL_OFFSET, p.shape))
        p_flange = p_flange + rng.normal(0.0, 1e-4, p.shape)
        for i in range(t.size):
            bag.write('/tf', receive[i], T['tf2_msgs/msg/TFMessage'](transforms=[
                transform(stamps[i], 'base_link', 'flange', p_flange[i], q_flange[i])]))
        _chatter(bag, T, rng, duration)
    return Path(path)


def twisting_path(t: np.ndarray):
    """Positions (N, 3) m and orientations (N, 4) of the twisting reach at times t (s)."""
    p = min_jerk(t, TWIST_WAYPOINTS, TWIST_DURATIONS, TWIST_RESTS)
    s = np.clip((t - TWIST_RESTS[0]) / TWIST_DURATIONS[0], 0.0, 1.0)
    yaw = TWIST_YAW * (10 * s**3 - 15 * s**4 + 6 * s**5)
    roll = TWIST_ROLL * 16.0 * s**2 * (1.0 - s)**2
    yaw_q = np.stack([np.zeros_like(yaw), np.zeros_like(yaw), np.sin(yaw / 2),
                      np.cos(yaw / 2)], axis=1)
    roll_q = np.stack([np.sin(roll / 2), np.zeros_like(roll), np.zeros_like(roll),
                       np.cos(roll / 2)], axis=1)
    down = np.array([1.0, 0.0, 0.0, 0.0])  # tool z axis pointing down
    return p, quaternion_multiply(quaternion_multiply(yaw_q, roll_q), down)


def write_twisting_bag(path, storage: str = 'sqlite3', seed: int = SEED) -> Path:
    """Write the twisting reach as PoseStamped on /demo_pose (200 Hz), tool0 in base_link."""
    rng = np.random.default_rng(seed + 2)
    T = jazzy_typestore().types
    duration = total_time(TWIST_DURATIONS, TWIST_RESTS)
    with BagRecorder(path, storage) as bag:
        bag.add_topic('/demo_pose', 'geometry_msgs/msg/PoseStamped')
        t, stamps, receive = sample_times(rng, POSE_RATE_HZ, duration)
        p, q = twisting_path(t)
        p = p + rng.normal(0.0, 2e-4, p.shape)  # motion-capture noise, m
        noise = rng.normal(0.0, TWIST_ORIENTATION_NOISE / 2.0, (t.size, 3))
        noise_q = np.concatenate([noise, np.ones((t.size, 1))], axis=1)
        q = quaternion_multiply(noise_q / np.linalg.norm(noise_q, axis=1, keepdims=True), q)
        for i in range(t.size):
            bag.write('/demo_pose', receive[i], T['geometry_msgs/msg/PoseStamped'](
                header=_header(T, stamps[i], 'base_link'),
                pose=T['geometry_msgs/msg/Pose'](
                    position=T['geometry_msgs/msg/Point'](x=p[i, 0], y=p[i, 1], z=p[i, 2]),
                    orientation=T['geometry_msgs/msg/Quaternion'](
                        x=q[i, 0], y=q[i, 1], z=q[i, 2], w=q[i, 3]))))
    return Path(path)


def main() -> int:
    for name, writer, storage in (('joint_demos', write_joint_bag, 'sqlite3'),
                                  ('cartesian_demos', write_cartesian_bag, 'mcap'),
                                  ('twisting_demo', write_twisting_bag, 'sqlite3')):
        target = HERE / name
        if target.exists():
            shutil.rmtree(target)
        writer(target, storage)
        size = sum(f.stat().st_size for f in target.iterdir())
        print(f'{target}: {size / 1024:.0f} KiB')
    return 0


if __name__ == '__main__':
    sys.exit(main())
