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
Generate the recording corpus of issue 13 (deterministic: fixed seed, same data each run).

    python bags/make_recording_corpus.py [OUT]     # default OUT: bags/corpus/

Each recording is a bag directory ``OUT/<name>/``; ``OUT/manifest.json`` holds the ground
truth of every one (see bags/CORPUS.md), ``OUT/<name>.samples.npz`` the true samples (header
time, noise-free values at the recorded stamps) and ``OUT/<name>.seg<k>.txt`` each complete
demonstration as an evenly sampled array in the datasets' text format (t, positions,
velocities, accelerations; derivatives by second-order finite differences), the input of
the "same samples given directly" path.

Only numpy and rosbags are needed (no import of the package under test). The fast reach is a
real human reach from ``../shared/datasets/stulp09compact/traj003.txt`` (0.241 s, 100 rows
at 410.8 Hz); without the datasets it falls back to a minimum-jerk reach of the same
duration and rate, and the manifest says so.
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import shutil
import sys
from typing import Any, Dict, List, Optional, Sequence

import numpy as np
from rosbags.rosbag2 import CompressionFormat, CompressionMode, StoragePlugin, Writer
from rosbags.typesys import get_typestore, Stores

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
DEFAULT_OUT = HERE / 'corpus'
DATASETS = Path(os.environ.get('DMP_GLDE_DATASETS', REPO.parent / 'shared' / 'datasets'))
FAST_REACH_FILE = 'stulp09compact/traj003.txt'
SEED = 20261313
T0_NS = 1_765_600_000 * 1_000_000_000  # a plausible epoch time for wall-clock stamps
JOINT_NAMES = tuple(f'joint{i}' for i in range(1, 8))
STORAGES = {'sqlite3': StoragePlugin.SQLITE3, 'mcap': StoragePlugin.MCAP}
DOWN = np.array([1.0, 0.0, 0.0, 0.0])  # tool z axis pointing down (x y z w)
TYPES = get_typestore(Stores.ROS2_JAZZY)


# ------------------------------------------------------------------ motion models
def min_jerk(t: np.ndarray, t0: float, duration: float, a: Sequence[float],
             b: Sequence[float]) -> np.ndarray:
    """Minimum-jerk move from ``a`` to ``b`` over [t0, t0 + duration], at rest outside."""
    s = np.clip((np.asarray(t, dtype=float) - t0) / duration, 0.0, 1.0)
    shape = 10 * s**3 - 15 * s**4 + 6 * s**5
    a = np.asarray(a, dtype=float)
    return a + shape[:, None] * (np.asarray(b, dtype=float) - a)


def piecewise(t: np.ndarray, moves: Sequence[Dict[str, Any]], first: Sequence[float]
              ) -> np.ndarray:
    """Positions at ``t`` for consecutive moves (each t0, duration, a, b); rest between."""
    out = np.repeat(np.asarray(first, dtype=float)[None, :], t.size, axis=0)
    for m in moves:
        active = t >= m['t0']
        out[active] = min_jerk(t[active], m['t0'], m['duration'], m['a'], m['b'])
    return out


def yaw_quaternion(yaw: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) of rotations by ``yaw`` about z."""
    yaw = np.asarray(yaw, dtype=float)
    zeros = np.zeros_like(yaw)
    return np.stack([zeros, zeros, np.sin(yaw / 2), np.cos(yaw / 2)], axis=1)


def quat_multiply(q1: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """Hamilton product of quaternions x y z w, broadcast over leading axes."""
    x1, y1, z1, w1 = np.moveaxis(np.asarray(q1, dtype=float), -1, 0)
    x2, y2, z2, w2 = np.moveaxis(np.asarray(q2, dtype=float), -1, 0)
    return np.stack([w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                     w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                     w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
                     w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2], axis=-1)


def quat_rotate(q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Vectors ``v`` (N, 3) rotated by quaternions ``q`` (N, 4)."""
    q = np.asarray(q, dtype=float)
    u, w = q[..., :3], q[..., 3:]
    t = 2.0 * np.cross(u, v)
    return v + w * t + np.cross(u, t)


def derivatives(times: np.ndarray, positions: np.ndarray) -> tuple:
    """Velocities and accelerations by second-order finite differences (as the package)."""
    vel = np.gradient(positions, times, axis=0, edge_order=2)
    return vel, np.gradient(vel, times, axis=0, edge_order=2)


def nominal_grid(start: float, end: float, period: float) -> np.ndarray:
    """Even grid from ``start`` with step ``period`` up to ``end`` (integer steps)."""
    n = int(np.floor((end - start) / period + 1e-9)) + 1
    return start + period * np.arange(n)


# ------------------------------------------------------------------ messages
def _time(ns: int):
    return TYPES.types['builtin_interfaces/msg/Time'](sec=int(ns // 10**9),
                                                      nanosec=int(ns % 10**9))


def _header(ns: int, frame: str):
    return TYPES.types['std_msgs/msg/Header'](stamp=_time(ns), frame_id=frame)


def pose_stamped(ns: int, frame: str, p: np.ndarray, q: np.ndarray):
    """Build a geometry_msgs/msg/PoseStamped."""
    T = TYPES.types
    return T['geometry_msgs/msg/PoseStamped'](
        header=_header(ns, frame), pose=T['geometry_msgs/msg/Pose'](
            position=T['geometry_msgs/msg/Point'](x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=T['geometry_msgs/msg/Quaternion'](
                x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))))


def joint_state(ns: int, names: Sequence[str], q: np.ndarray):
    """Build a sensor_msgs/msg/JointState with positions only."""
    return TYPES.types['sensor_msgs/msg/JointState'](
        header=_header(ns, ''), name=list(names), position=np.asarray(q, dtype=float),
        velocity=np.empty(0), effort=np.empty(0))


def tf_message(items: Sequence[tuple]):
    """Build a tf2_msgs/msg/TFMessage of (stamp ns, parent, child, position, quaternion)."""
    T = TYPES.types
    transforms = []
    for ns, parent, child, p, q in items:
        transforms.append(T['geometry_msgs/msg/TransformStamped'](
            header=_header(ns, parent), child_frame_id=child,
            transform=T['geometry_msgs/msg/Transform'](
                translation=T['geometry_msgs/msg/Vector3'](x=float(p[0]), y=float(p[1]),
                                                           z=float(p[2])),
                rotation=T['geometry_msgs/msg/Quaternion'](x=float(q[0]), y=float(q[1]),
                                                           z=float(q[2]), w=float(q[3])))))
    return T['tf2_msgs/msg/TFMessage'](transforms=transforms)


def clock(ns: int):
    """Build a rosgraph_msgs/msg/Clock."""
    return TYPES.types['rosgraph_msgs/msg/Clock'](clock=_time(ns))


def write_bag(path: Path, storage: str, topics: Dict[str, str], messages: List[tuple],
              chunk_compression: bool = False) -> int:
    """
    Write ``messages`` (receive ns, topic, message) sorted by receive time; return bytes.

    ``chunk_compression``: mcap's own zstd chunk compression (``ros2 bag record
    --storage-preset-profile zstd_fast``), which rosbags calls storage compression.
    """
    writer = Writer(path, version=9, storage_plugin=STORAGES[storage])
    if chunk_compression:
        writer.set_compression(CompressionMode.STORAGE, CompressionFormat.ZSTD)
    writer.open()
    try:
        conns = {t: writer.add_connection(t, m, typestore=TYPES) for t, m in topics.items()}
        for ns, topic, msg in sorted(messages, key=lambda m: m[0]):
            writer.write(conns[topic], int(ns), TYPES.serialize_cdr(msg, topics[topic]))
    finally:
        writer.close()
    return sum(f.stat().st_size for f in path.iterdir())


# ------------------------------------------------------------------ ground truth helpers
def _r(x: float) -> float:
    return round(float(x), 9)


def segment_truth(start: float, end: float, positions_at, **extra) -> Dict[str, Any]:
    """Describe a true demonstration in header time (s from the topic's first stamp)."""
    ends = positions_at(np.array([start, end]))
    out = {'start_time': _r(start), 'end_time': _r(end), 'duration': _r(end - start),
           'start': [_r(x) for x in ends[0]], 'goal': [_r(x) for x in ends[1]]}
    out.update(extra)
    return out


class Corpus:
    """Collects bags and their ground truth under one output folder."""

    def __init__(self, out: Path, seed: int = SEED) -> None:
        self.out = out
        self.rng = np.random.default_rng(seed)
        self.entries: List[Dict[str, Any]] = []

    def reference(self, name: str, k: int, times: np.ndarray, positions: np.ndarray) -> str:
        """Write one demonstration as an even array in the 10-column text format."""
        vel, acc = derivatives(times, positions)
        fname = f'{name}.seg{k}.txt'
        np.savetxt(self.out / fname, np.column_stack([times - times[0], positions, vel, acc]),
                   fmt='%.12g')
        return fname

    def add(self, entry: Dict[str, Any], samples: Dict[str, np.ndarray]) -> None:
        """Record ``entry`` and write its true samples next to the bag."""
        name = entry['name']
        np.savez_compressed(self.out / f'{name}.samples.npz', **samples)
        entry['samples'] = f'{name}.samples.npz'
        entry['size_bytes'] = sum(f.stat().st_size for f in (self.out / name).iterdir())
        self.entries.append(entry)


def _entry(name: str, storage: str, topic: str, msgtype: str, rate_hz: float,
           description: str, clean: bool, cli_args: Sequence[str] = (), **extra
           ) -> Dict[str, Any]:
    out = {'name': name, 'bag': name, 'storage': storage, 'topic': topic, 'msgtype': msgtype,
           'rate_hz': _r(rate_hz), 'period_s': _r(1.0 / rate_hz), 'description': description,
           'clean': clean, 'cli_args': ['--topic', topic, *cli_args],
           'time_base': 'header', 'segments': [], 'cut_segments': [], 'gaps': [],
           'time_jumps': [], 'references': []}
    out.update(extra)
    return out


# ------------------------------------------------------------------ the recordings
def _fast_reach(c: Corpus) -> None:
    name, rest = 'fast_reach_pose', 0.4
    source = DATASETS / FAST_REACH_FILE
    if source.is_file():
        data = np.loadtxt(source)
        t_move, p_move = data[:, 0] - data[0, 0], data[:, 1:4]
        origin = f'{FAST_REACH_FILE} (real human reach)'
    else:
        t_move = np.linspace(0.0, 0.241, 100)
        p_move = min_jerk(t_move, 0.0, 0.241, [0.0, -0.42, 0.0], [-0.047, -0.112, -0.091])
        origin = f'synthetic minimum-jerk ({FAST_REACH_FILE} not found)'
    period = float(np.median(np.diff(t_move)))
    offset = np.array([0.45, 0.55, 0.30])  # the tracker's origin is not the robot base
    n_rest = int(round(rest / period))
    before = -period * np.arange(n_rest, 0, -1)
    after = t_move[-1] + period * np.arange(1, n_rest + 1)
    t_rel = np.concatenate([before, t_move, after])
    t = t_rel - t_rel[0]
    p = np.vstack([np.repeat(p_move[:1], n_rest, 0), p_move,
                   np.repeat(p_move[-1:], n_rest, 0)]) + offset
    q = np.repeat(DOWN[None, :], t.size, 0)
    start, end = t[n_rest], t[n_rest + t_move.size - 1]
    stamps = T0_NS + np.round(t * 1e9).astype(np.int64)
    msgs = [(s + 1_000_000, '/demo_pose', pose_stamped(s, 'base_link', p[i], q[i]))
            for i, s in enumerate(stamps)]
    write_bag(c.out / name, 'mcap', {'/demo_pose': 'geometry_msgs/msg/PoseStamped'}, msgs)
    e = _entry(name, 'mcap', '/demo_pose', 'geometry_msgs/msg/PoseStamped', 1.0 / period,
               f'fast reach {t_move[-1]:.3f} s from {origin}, PoseStamped at '
               f'{1.0 / period:.1f} Hz, {rest} s rest before and after', True,
               frame_id='base_link', source=origin)
    pos_at = (lambda tt: np.array([p[int(np.argmin(np.abs(t - x)))] for x in tt]))
    e['segments'].append(segment_truth(start, end, pos_at))
    e['references'].append(c.reference(name, 0, t[n_rest:n_rest + t_move.size],
                                       p[n_rest:n_rest + t_move.size]))
    c.add(e, {'times': t, 'positions': p, 'orientations': q})


def _slow_reach(c: Corpus) -> None:
    name, rate, rest, duration = 'slow_reach_joints', 1000.0, 0.3, 3.2
    a = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8])
    b = np.array([0.9, -0.1, 0.3, -1.4, 0.2, 1.8, 1.3])
    t = nominal_grid(0.0, 2 * rest + duration, 1.0 / rate)
    pos_at = (lambda tt: min_jerk(np.asarray(tt), rest, duration, a, b))
    p = pos_at(t)
    stamps = T0_NS + np.round(t * 1e9).astype(np.int64)
    msgs = [(s + 400_000, '/joint_states', joint_state(s, JOINT_NAMES, p[i]))
            for i, s in enumerate(stamps)]
    write_bag(c.out / name, 'mcap', {'/joint_states': 'sensor_msgs/msg/JointState'}, msgs,
              chunk_compression=True)
    e = _entry(name, 'mcap', '/joint_states', 'sensor_msgs/msg/JointState', rate,
               f'slow 7-joint minimum-jerk reach of {duration} s at 1 kHz, {rest} s rest '
               'before and after; mcap with zstd chunk compression', True,
               joint_names=list(JOINT_NAMES))
    e['segments'].append(segment_truth(rest, rest + duration, pos_at))
    grid = nominal_grid(rest, rest + duration, 1.0 / rate)
    e['references'].append(c.reference(name, 0, grid, pos_at(grid)))
    c.add(e, {'times': t, 'positions': p})


def _jittered(c: Corpus) -> None:
    name, rate = 'jittered_pose', 200.0
    moves = [{'t0': 0.6, 'duration': 0.9, 'a': [0.45, 0.0, 0.35, 0.0],
              'b': [0.60, 0.22, 0.22, 0.5]},
             {'t0': 2.3, 'duration': 1.3, 'a': [0.60, 0.22, 0.22, 0.5],
              'b': [0.38, -0.08, 0.30, -0.2]}]
    end = 4.2

    def full_at(tt):
        return piecewise(np.asarray(tt, dtype=float), moves, moves[0]['a'])

    nominal = nominal_grid(0.0, end, 1.0 / rate)
    jitter = np.clip(c.rng.normal(0.0, 1e-3, nominal.size), -2.4e-3, 2.4e-3)
    jitter[0] = 0.0
    t = nominal + jitter
    x = full_at(t)
    p, q = x[:, :3], quat_multiply(yaw_quaternion(x[:, 3]), DOWN)
    stamps = T0_NS + np.round(t * 1e9).astype(np.int64)
    # Delivery latency varies more than the sample spacing now and then: out-of-order arrival.
    latency = c.rng.uniform(0.5e-3, 7e-3, t.size)
    msgs = [(s + int(latency[i] * 1e9), '/demo_pose', pose_stamped(s, 'base_link', p[i], q[i]))
            for i, s in enumerate(stamps)]
    write_bag(c.out / name, 'sqlite3', {'/demo_pose': 'geometry_msgs/msg/PoseStamped'}, msgs)
    n_reordered = int(np.sum(np.diff(stamps[np.argsort(stamps + latency * 1e9,
                                                       kind='stable')]) < 0))
    e = _entry(name, 'sqlite3', '/demo_pose', 'geometry_msgs/msg/PoseStamped', rate,
               'two Cartesian minimum-jerk reaches (0.9 s, 1.3 s, with yaw) at 200 Hz; header '
               'stamps jittered (sigma 1 ms, clipped at 2.4 ms), receive latency 0.5-7 ms so '
               'some messages arrive out of stamp order', True, frame_id='base_link',
               stamp_jitter_s=1e-3, n_out_of_order_in_bag=n_reordered)
    for k, m in enumerate(moves):
        e['segments'].append(segment_truth(m['t0'], m['t0'] + m['duration'],
                                           lambda tt: full_at(tt)[:, :3]))
        grid = nominal_grid(m['t0'], m['t0'] + m['duration'], 1.0 / rate)
        e['references'].append(c.reference(name, k, grid, full_at(grid)[:, :3]))
    c.add(e, {'times': t, 'positions': p, 'orientations': q})


def _gaps(c: Corpus) -> None:
    name, rate = 'gaps_joints', 250.0
    w = np.array([[0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8],
                  [0.9, -0.1, 0.3, -1.4, 0.2, 1.8, 1.3],
                  [0.7, 0.0, 0.2, -1.2, 0.1, 1.9, 1.1],   # where the arm is after gap 0
                  [-0.4, 0.3, -0.2, -0.9, -0.3, 2.2, 0.4],
                  [-0.3, 0.2, -0.1, -1.0, -0.2, 2.0, 0.5],  # where the arm is after gap 1
                  [0.5, -0.6, 0.4, -2.1, 0.5, 1.3, 1.1]])
    # Reach 0, rest, gap 0 (0.5 s; the arm is moved while the stream is down), rest, reach 1,
    # rest, gap 1 (0.3 s, moved again), rest, reach 2 with a 0.12 s gap at 40 % of it, rest.
    moves = [{'t0': 0.5, 'duration': 1.2, 'a': w[0], 'b': w[1]},
             {'t0': 2.1, 'duration': 0.5, 'a': w[1], 'b': w[2]},    # during gap 0 (hidden)
             {'t0': 3.0, 'duration': 1.4, 'a': w[2], 'b': w[3]},
             {'t0': 4.8, 'duration': 0.3, 'a': w[3], 'b': w[4]},    # during gap 1 (hidden)
             {'t0': 5.5, 'duration': 1.5, 'a': w[4], 'b': w[5]}]
    gaps = [(2.1, 2.6), (4.8, 5.1), (5.5 + 0.4 * 1.5, 5.5 + 0.4 * 1.5 + 0.12)]
    end = 7.5

    def pos_at(tt):
        return piecewise(np.asarray(tt, dtype=float), moves, w[0])

    t = nominal_grid(0.0, end, 1.0 / rate)
    # A gap (a, b): no sample strictly inside; the samples at its edges are the last before
    # and the first after it.
    keep = np.ones(t.size, dtype=bool)
    edges = []
    for a, b in gaps:
        inside = (t > a + 1e-9) & (t < b - 1e-9)
        keep &= ~inside
        idx = np.flatnonzero(inside)
        edges.append((t[idx[0] - 1], t[idx[-1] + 1]))
    t = t[keep]
    p = pos_at(t)
    stamps = T0_NS + np.round(t * 1e9).astype(np.int64)
    msgs = [(s + 600_000, '/joint_states', joint_state(s, JOINT_NAMES, p[i]))
            for i, s in enumerate(stamps)]
    write_bag(c.out / name, 'mcap', {'/joint_states': 'sensor_msgs/msg/JointState'}, msgs,
              chunk_compression=True)
    e = _entry(name, 'mcap', '/joint_states', 'sensor_msgs/msg/JointState', rate,
               '7-joint JointState at 250 Hz, three reaches; the stream stops for 0.5 s and '
               '0.3 s between them while the arm is moved elsewhere, and for 0.12 s inside '
               'the third reach', False, joint_names=list(JOINT_NAMES))
    for k, (a, b) in enumerate(edges):
        e['gaps'].append({'start_time': _r(a), 'end_time': _r(b), 'duration': _r(b - a),
                          'inside_demonstration': k == 2,
                          'cut_segment': 0 if k == 2 else None,
                          'position_jump': _r(np.linalg.norm(pos_at([b])[0] - pos_at([a])[0]))})
    for k, m in enumerate((moves[0], moves[2])):
        e['segments'].append(segment_truth(m['t0'], m['t0'] + m['duration'], pos_at))
        grid = nominal_grid(m['t0'], m['t0'] + m['duration'], 1.0 / rate)
        e['references'].append(c.reference(name, k, grid, pos_at(grid)))
    m = moves[4]
    e['cut_segments'].append(segment_truth(m['t0'], m['t0'] + m['duration'], pos_at,
                                           cut_by_gap=2))
    c.add(e, {'times': t, 'positions': p})


def _sim_episode(t_sim: np.ndarray, reach_t0: float, duration: float, a, b) -> tuple:
    x = min_jerk(t_sim, reach_t0, duration, a, b)
    return x[:, :3], quat_multiply(yaw_quaternion(x[:, 3]), DOWN)


def _sim_time(c: Corpus) -> None:
    name, rate, rtf = 'sim_time_pose', 100.0, 0.5
    a, b = [0.40, -0.10, 0.40, 0.0], [0.55, 0.20, 0.25, 0.4]
    t0, duration, end = 0.5, 1.0, 2.0
    t = nominal_grid(0.0, end, 1.0 / rate)  # sim time starts at exactly 0, as in Gazebo
    p, q = _sim_episode(t, t0, duration, a, b)
    wall0 = T0_NS + 3_200_000_000  # the simulator was started 3.2 s after some epoch second
    msgs = []
    for tc in nominal_grid(0.0, end + 0.05, 0.01):
        msgs.append((wall0 + int(round(tc / rtf * 1e9)) + 100_000, '/clock',
                     clock(int(round(tc * 1e9)))))
    for i, ts in enumerate(t):
        ns = int(round(ts * 1e9))
        msgs.append((wall0 + int(round(ts / rtf * 1e9)) + 800_000, '/demo_pose',
                     pose_stamped(ns, 'world', p[i], q[i])))
    write_bag(c.out / name, 'mcap', {'/clock': 'rosgraph_msgs/msg/Clock',
                                     '/demo_pose': 'geometry_msgs/msg/PoseStamped'}, msgs)
    e = _entry(name, 'mcap', '/demo_pose', 'geometry_msgs/msg/PoseStamped', rate,
               'use_sim_time recording: header stamps from a simulated clock starting at '
               'exactly 0 s (first stamp 0), real-time factor 0.5 (receive times are wall '
               'time, twice as long), /clock at 100 Hz; one reach of 1.0 s sim time', True,
               frame_id='world', real_time_factor=rtf)

    def pos_at(tt):
        return _sim_episode(np.asarray(tt, dtype=float), t0, duration, a, b)[0]

    e['segments'].append(segment_truth(t0, t0 + duration, pos_at))
    grid = nominal_grid(t0, t0 + duration, 1.0 / rate)
    e['references'].append(c.reference(name, 0, grid, pos_at(grid)))
    c.add(e, {'times': t, 'positions': p, 'orientations': q})


def _sim_reset(c: Corpus) -> None:
    name, rate, rtf = 'sim_clock_reset_pose', 100.0, 1.0
    episodes = [([0.40, -0.10, 0.40, 0.0], [0.55, 0.20, 0.25, 0.4], 0.5, 1.0),
                ([0.40, -0.10, 0.40, 0.0], [0.52, 0.15, 0.28, 0.3], 0.6, 1.1)]
    end, pause = 2.2, 0.4
    wall0 = T0_NS + 7_000_000_000
    msgs, times, positions, quats = [], [], [], []
    e = _entry(name, 'sqlite3', '/demo_pose', 'geometry_msgs/msg/PoseStamped', rate,
               'use_sim_time recording spanning a simulator reset: sim time runs 0-2.2 s with '
               'one reach, the simulator restarts (sim time back to 0, wall time goes on after '
               'a 0.4 s pause) and a second reach follows; /clock at 100 Hz', False,
               frame_id='world')
    wall = wall0
    for k, (a, b, t0, duration) in enumerate(episodes):
        t = nominal_grid(0.0, end, 1.0 / rate)
        p, q = _sim_episode(t, t0, duration, a, b)
        for tc in nominal_grid(0.0, end, 0.01):
            msgs.append((wall + int(round(tc / rtf * 1e9)) + 100_000, '/clock',
                         clock(int(round(tc * 1e9)))))
        for i, ts in enumerate(t):
            ns = int(round(ts * 1e9))
            msgs.append((wall + int(round(ts / rtf * 1e9)) + 800_000, '/demo_pose',
                         pose_stamped(ns, 'world', p[i], q[i])))
        if k:
            e['time_jumps'].append({'kind': 'clock reset', 'sample_index': len(times[0]),
                                    'before': _r(end), 'after': 0.0, 'jump': _r(-end),
                                    'receive_time': _r((wall - wall0) * 1e-9 + 0.0008)})
        e['segments'].append(segment_truth(t0, t0 + duration, lambda tt, a=a, b=b, t0=t0,
                                           d=duration: _sim_episode(np.asarray(tt), t0, d,
                                                                    a, b)[0], piece=k))
        times.append(t)
        positions.append(p)
        quats.append(q)
        wall += int(round((end / rtf + pause) * 1e9))
    write_bag(c.out / name, 'sqlite3', {'/clock': 'rosgraph_msgs/msg/Clock',
                                        '/demo_pose': 'geometry_msgs/msg/PoseStamped'}, msgs)
    c.add(e, {'times': np.concatenate(times), 'positions': np.vstack(positions),
              'orientations': np.vstack(quats), 'piece': np.concatenate(
                  [np.full(len(x), k) for k, x in enumerate(times)])})


def _loop(c: Corpus) -> None:
    name, rate, end = 'loop_replay_joints', 100.0, 3.4
    w = np.array([[0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8],
                  [0.9, -0.1, 0.3, -1.4, 0.2, 1.8, 1.3]])
    moves = [{'t0': 0.5, 'duration': 1.0, 'a': w[0], 'b': w[1]},
             {'t0': 2.0, 'duration': 0.9, 'a': w[1], 'b': w[0]}]

    def pos_at(tt):
        return piecewise(np.asarray(tt, dtype=float), moves, w[0])

    t = nominal_grid(0.0, end, 1.0 / rate)
    p = pos_at(t)
    rec0 = T0_NS + 50_000_000_000  # when the original was recorded
    replay0 = rec0 + 3_600_000_000_000  # replayed (with `ros2 bag play --loop`) an hour later
    msgs = []
    e = _entry(name, 'sqlite3', '/joint_states', 'sensor_msgs/msg/JointState', rate,
               'a bag played twice with --loop and recorded again: header stamps are the '
               "original's (3.4 s, then the same 3.4 s again), receive times run on; two "
               'reaches per loop', False, joint_names=list(JOINT_NAMES))
    period_ns = int(round(1e9 / rate))
    for loop in range(2):
        base = replay0 + loop * (len(t) * period_ns + period_ns)
        for i, ts in enumerate(t):
            ns = rec0 + int(round(ts * 1e9))
            msgs.append((base + i * period_ns + 300_000, '/joint_states',
                         joint_state(ns, JOINT_NAMES, p[i])))
        for k, m in enumerate(moves):
            e['segments'].append(segment_truth(m['t0'], m['t0'] + m['duration'], pos_at,
                                               piece=loop))
    e['time_jumps'].append({'kind': 'loop', 'sample_index': len(t), 'before': _r(t[-1]),
                            'after': 0.0, 'jump': _r(-t[-1]),
                            'receive_time': _r(len(t) * period_ns * 1e-9 + period_ns * 1e-9)})
    write_bag(c.out / name, 'sqlite3', {'/joint_states': 'sensor_msgs/msg/JointState'}, msgs)
    c.add(e, {'times': np.concatenate([t, t]), 'positions': np.vstack([p, p]),
              'piece': np.repeat([0, 1], len(t))})


TOOL_OFFSET = np.array([0.0, 0.0, 0.10])
TOOL_ROTATION = yaw_quaternion(np.array([np.pi / 4]))[0]


def tf_truth(t_tool: np.ndarray, reach: Dict[str, Any], base_v: np.ndarray, base_w: float
             ) -> tuple:
    """Pose of ``tcp`` in ``world`` at the tool stamps (exact; the base moves linearly)."""
    x = min_jerk(t_tool, reach['t0'], reach['duration'], reach['a'], reach['b'])
    p_tool, q_tool = x[:, :3], quat_multiply(yaw_quaternion(x[:, 3]), DOWN)
    p_base = base_v[None, :] * t_tool[:, None]
    q_base = yaw_quaternion(base_w * t_tool)
    p_flange = p_base + quat_rotate(q_base, p_tool)
    q_flange = quat_multiply(q_base, q_tool)
    n = t_tool.size
    p = p_flange + quat_rotate(q_flange, np.broadcast_to(TOOL_OFFSET, (n, 3)))
    q = quat_multiply(q_flange, np.broadcast_to(TOOL_ROTATION, (n, 4)))
    return p, q, (p_tool, q_tool, p_base, q_base)


def _tf(c: Corpus, storage: str) -> None:
    name = 'tf_chain' if storage == 'mcap' else 'tf_chain_db3'
    slow_hz, fast_hz, end = 10.0, 250.0, 2.6
    reach = {'t0': 0.7, 'duration': 1.1, 'a': [0.40, -0.15, 0.30, 0.0],
             'b': [0.60, 0.20, 0.15, 0.6]}
    base_v, base_w = np.array([0.005, -0.003, 0.0]), 0.02  # the base creeps: 5 mm/s, 20 mrad/s
    t_tool = nominal_grid(0.0, end, 1.0 / fast_hz)
    t_base = nominal_grid(0.0, end + 1e-9, 1.0 / slow_hz)
    p, q, (p_tool, q_tool, _, _) = tf_truth(t_tool, reach, base_v, base_w)
    p_base = base_v[None, :] * t_base[:, None]
    q_base = yaw_quaternion(base_w * t_base)
    msgs = []
    for i, ts in enumerate(t_base):
        ns = T0_NS + int(round(ts * 1e9))
        msgs.append((ns + 2_000_000, '/tf',
                     tf_message([(ns, 'world', 'base', p_base[i], q_base[i])])))
    for i, ts in enumerate(t_tool):
        ns = T0_NS + int(round(ts * 1e9))
        msgs.append((ns + 700_000, '/tf',
                     tf_message([(ns, 'base', 'tool', p_tool[i], q_tool[i])])))
    static_at = 1.2  # written mid-bag (a late-joining static publisher), during the reach
    msgs.append((T0_NS + int(static_at * 1e9) + 300_000, '/tf_static',
                 tf_message([(T0_NS + int(static_at * 1e9), 'tool', 'tcp', TOOL_OFFSET,
                              TOOL_ROTATION)])))
    write_bag(c.out / name, storage, {'/tf': 'tf2_msgs/msg/TFMessage',
                                      '/tf_static': 'tf2_msgs/msg/TFMessage'}, msgs)
    e = _entry(name, storage, '/tf', 'tf2_msgs/msg/TFMessage', fast_hz,
               'TF chain world->base (10 Hz, the base creeps at 5.8 mm/s and 20 mrad/s, '
               'so interpolation is exact) -> tool (250 Hz, one 1.1 s reach with yaw) -> tcp '
               '(/tf_static, written once at 1.2 s, mid-reach); the pose of tcp in world is '
               'the demonstration, true at the tool stamps', True,
               cli_args=['--parent-frame', 'world', '--child-frame', 'tcp'],
               frame_id='world', parent_frame='world', child_frame='tcp',
               tf_static_receive_time=static_at + 0.0003, slow_rate_hz=slow_hz)

    def pos_at(tt):
        return tf_truth(np.asarray(tt, dtype=float), reach, base_v, base_w)[0]

    e['segments'].append(segment_truth(reach['t0'], reach['t0'] + reach['duration'], pos_at))
    grid = nominal_grid(reach['t0'], reach['t0'] + reach['duration'], 1.0 / fast_hz)
    e['references'].append(c.reference(name, 0, grid, pos_at(grid)))
    c.add(e, {'times': t_tool, 'positions': p, 'orientations': q})


def generate(out: Path = DEFAULT_OUT, seed: int = SEED) -> Dict[str, Any]:
    """Write the whole corpus into ``out`` (replacing it) and return the manifest."""
    out = Path(out)
    if out.exists():
        shutil.rmtree(out)
    out.mkdir(parents=True)
    c = Corpus(out, seed)
    for make in (_fast_reach, _slow_reach, _jittered, _gaps, _sim_time, _sim_reset, _loop):
        make(c)
    _tf(c, 'mcap')
    _tf(c, 'sqlite3')
    manifest = {'generator': 'bags/make_recording_corpus.py', 'seed': seed,
                'times': 'header time, s from the first stamp of the topic (per piece for '
                         'recordings with a time jump)',
                'recordings': c.entries}
    with open(out / 'manifest.json', 'w') as f:
        json.dump(manifest, f, indent=1)
    return manifest


def load_manifest(out: Path = DEFAULT_OUT) -> Dict[str, Any]:
    """Read the manifest of a corpus generated into ``out``."""
    with open(Path(out) / 'manifest.json') as f:
        return json.load(f)


def main(argv: Optional[Sequence[str]] = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.strip().splitlines()[0])
    parser.add_argument('out', nargs='?', default=str(DEFAULT_OUT), help='output folder')
    parser.add_argument('--seed', type=int, default=SEED)
    args = parser.parse_args(argv)
    manifest = generate(Path(args.out), args.seed)
    for e in manifest['recordings']:
        print(f"{e['name']:<22} {e['storage']:<8} {e['size_bytes'] / 1024:6.0f} KiB  "
              f"{len(e['segments'])} segments, {len(e['gaps'])} gaps, "
              f"{len(e['time_jumps'])} jumps")
    return 0


if __name__ == '__main__':
    sys.exit(main())
