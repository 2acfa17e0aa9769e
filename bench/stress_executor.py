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
Stress the executor node as a robot integrator would: load, stalls, repeated movements.

    python bench/stress_executor.py [--duration 60] [--rates 500,1000] [--hogs 2]

For each rate, the real ``executor`` (its console script, a separate process) plays a model
fitted on the sample joint bag over and over for ``--duration`` seconds while ``--hogs``
busy-looping processes started by this script compete for the two cores. This process acts
as the robot: it publishes the last setpoint received as the robot state (100 Hz), and each
movement goes back to where the previous one started (goals alternate on ``~/goal``), so the
setpoint stream is one continuous path and every consecutive pair of setpoints is judged.

Reported per rate:

- ``delivered``: the smallest share, over the movements, of control periods that got a tick
  with a step (as the executor reports it in ``~/status``);
- ``largest_gap_ms``: the longest gap between two ticks of a movement (the executor's own);
- ``step_ratio_max``: the largest setpoint step relative to what the point's own timing
  allows, i.e. |y_k - y_{k-1}| / (the most the DMP itself moves in ``time_from_start`` of
  point k, from the offline rollout of both directions), per joint, the worst joint; the goal
  is <= 1.05 (a point never asks for more motion than its interval carries);
- ``non_finite``: setpoints with a NaN or infinity; ``alive``: the node still answers.

ROS traffic stays on loopback (own domain id; a private network namespace as root). Results:
bench/results/stress_executor.json.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path
import subprocess
import sys
import tempfile
import threading
import time

HERE = Path(__file__).resolve().parent
REPO = HERE.parent
BIN = Path(sys.executable).parent
EXECUTOR = [str(BIN / 'executor')]  # what is stressed (--executor)
OUTPUT = '/joint_trajectory_controller/joint_trajectory'


def _run(*cmd: str) -> None:
    subprocess.run(cmd, check=True, capture_output=True, text=True)


def _rollout_positions(model: Path, out: Path, dt: float, start=None, goal=None):
    import numpy as np

    cmd = [str(BIN / 'dmp-glde'), 'rollout', str(model), '--dt', f'{dt:.9g}',
           '--duration-factor', '2.0', '--out', str(out)]
    if start is not None:
        cmd += ['--start', ','.join(f'{v:.17g}' for v in start),
                '--goal', ','.join(f'{v:.17g}' for v in goal)]
    _run(*cmd)
    data = np.loadtxt(out)
    n = (data.shape[1] - 1) // 3
    return data[:, 1:1 + n]


def stress_one_rate(rate_hz: float, duration: float, n_hogs: int, model: Path,
                    work: Path) -> dict:
    from dmp_glde_ros.core.execution.tick_schedule import motion_over_periods, step_ratios
    import numpy as np
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, qos_profile_sensor_data, QoSProfile
    from rclpy.qos import ReliabilityPolicy
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState
    from std_msgs.msg import String
    from std_srvs.srv import Trigger
    from trajectory_msgs.msg import JointTrajectory

    spec = json.loads(model.read_text())
    names, start, goal = spec['names'], spec['start'], spec['goal']
    period = 1.0 / rate_hz
    paths = [_rollout_positions(model, work / 'fwd.txt', period),
             _rollout_positions(model, work / 'back.txt', period, goal, start)]
    max_steps = 200
    allowed = motion_over_periods(paths, max_steps)
    # Joints that barely move are judged against a floor (numerical noise is not motion).
    floor = 1e-9 + 1e-6 * np.abs(np.concatenate(paths)).max()

    proc = subprocess.Popen(
        [EXECUTOR[0], '--ros-args', '-p', f'model_path:={model}',
         '-p', f'rate_hz:={rate_hz}'],
        stdout=subprocess.DEVNULL, stderr=open(work / f'executor_{rate_hz:g}.log', 'w'))
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('stress_client', context=ctx)
    lock = threading.Lock()
    raw, receive_ns, statuses = [], [], []
    last = {'positions': list(map(float, start))}

    def on_setpoint(msg: bytes) -> None:
        now = time.monotonic_ns()
        with lock:
            raw.append(msg)
            receive_ns.append(now)

    node.create_subscription(JointTrajectory, OUTPUT, on_setpoint,
                             QoSProfile(depth=100000, reliability=ReliabilityPolicy.RELIABLE),
                             raw=True)
    node.create_subscription(
        String, '/executor/status', lambda m: statuses.append(json.loads(m.data)),
        QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL))
    state_pub = node.create_publisher(JointState, '/joint_states', qos_profile_sensor_data)
    goal_pub = node.create_publisher(JointState, '/executor/goal',
                                     QoSProfile(depth=10,
                                                reliability=ReliabilityPolicy.RELIABLE))
    execute = node.create_client(Trigger, '/executor/execute')

    def publish_state() -> None:
        with lock:
            if raw:
                last['positions'] = list(deserialize_message(raw[-1], JointTrajectory)
                                         .points[0].positions)
        msg = JointState(name=list(names), position=last['positions'])
        msg.header.stamp = node.get_clock().now().to_msg()
        state_pub.publish(msg)

    node.create_timer(0.01, publish_state)
    executor = SingleThreadedExecutor(context=ctx)
    executor.add_node(node)
    spinner = threading.Thread(target=executor.spin, daemon=True)
    spinner.start()
    hogs = []
    movements, refused = 0, []
    try:
        if not execute.wait_for_service(timeout_sec=30.0):
            raise RuntimeError('the executor did not offer ~/execute')
        hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
                for _ in range(n_hogs)]
        t_end = time.monotonic() + duration
        targets = [goal, start]
        while time.monotonic() < t_end:
            target = targets[movements % 2]
            goal_pub.publish(JointState(name=list(names), position=list(map(float, target))))
            time.sleep(0.05)  # the goal arrives before ~/execute (reliable, same graph)
            future = execute.call_async(Trigger.Request())
            deadline = time.monotonic() + 30.0
            while not future.done() and time.monotonic() < deadline:
                time.sleep(0.01)
            reply = future.result() if future.done() else None
            if reply is None or not reply.success:
                refused.append(reply.message if reply else 'no reply in 30 s')
                time.sleep(0.5)
                continue
            movements += 1
            # Wait until the movement ends (any state other than executing).
            time.sleep(0.2)
            while time.monotonic() < deadline + 60.0:
                if statuses and statuses[-1].get('state') != 'executing':
                    break
                time.sleep(0.02)
            time.sleep(0.1)  # the robot state settles at the last setpoint
        ended = [st for st in statuses if st.get('state') not in ('executing', 'idle')
                 and 'largest_gap_ms' in st]
        alive_future = execute.call_async(Trigger.Request())
        t0 = time.monotonic()
        while not alive_future.done() and time.monotonic() - t0 < 10.0:
            time.sleep(0.01)
        alive = proc.poll() is None and alive_future.done()
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
        executor.shutdown(timeout_sec=2.0)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
    msgs = [deserialize_message(r, JointTrajectory) for r in raw]
    y = np.array([list(m.points[0].positions) for m in msgs])
    tfs = np.array([m.points[0].time_from_start.sec + 1e-9 * m.points[0].time_from_start.nanosec
                    for m in msgs])
    non_finite = int((~np.isfinite(y)).any(axis=1).sum())
    steps = np.abs(np.diff(y, axis=0))
    ratio = step_ratios(y, np.ceil(tfs / period - 1e-6), allowed, floor)
    worst = int(np.argmax(ratio.max(axis=1))) if len(ratio) else 0
    delivered = min((st.get('delivered', 1.0) for st in ended), default=1.0)
    largest_gap = max((st.get('largest_gap_ms', 0.0) for st in ended), default=0.0)
    return {
        'rate_hz': rate_hz, 'duration_s': duration, 'hogs': n_hogs, 'movements': movements,
        'refused': refused[:5], 'setpoints': len(y),
        'delivered': float(delivered), 'largest_gap_ms': float(largest_gap),
        'step_ratio_max': float(ratio.max()) if len(ratio) else 0.0,
        'worst_step': {'index': worst + 1, 'step': float(steps[worst].max()) if len(ratio)
                       else 0.0, 'time_from_start_s': float(tfs[worst + 1]) if len(ratio)
                       else 0.0},
        'non_finite': non_finite, 'alive': bool(alive),
        # What the executor itself reported at the end of its movements (worst and sums).
        'executor': {
            'outcomes': sorted({st['state'] for st in ended}),
            'stalls': int(sum(st.get('stalls', 0) for st in ended)),
            'largest_gap_ms': max((st.get('largest_gap_ms', 0.0) for st in ended),
                                  default=0.0),
            'tick_error_p99_us_max': max((st.get('tick_error_p99_us', 0.0) for st in ended),
                                         default=0.0),
            'delivered_min': min((st.get('delivered', 1.0) for st in ended), default=1.0),
            'slowed_s_total': float(sum(st.get('slowed_s', 0.0) for st in ended)),
            'faults': max((st.get('faults', 0) for st in ended), default=0),
        },
    }


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--duration', type=float, default=60.0, help='seconds per rate')
    parser.add_argument('--rates', default='500,1000', help='comma-separated Hz')
    parser.add_argument('--hogs', type=int, default=2, help='busy-looping processes')
    parser.add_argument('--out', default=str(HERE / 'results' / 'stress_executor.json'))
    parser.add_argument('--quick', action='store_true',
                        help='2 s at 500 and 1000 Hz without hogs; prints the lines, writes '
                        'no JSON or log')
    parser.add_argument('--executor', default=EXECUTOR[0],
                        help='the executor executable to stress (default: the installed one; '
                        'e.g. one of another version, for a before/after run)')
    args = parser.parse_args(argv)
    EXECUTOR[0] = args.executor
    if args.quick:
        args.duration, args.rates, args.hogs = 2.0, '500,1000', 0
    from dmp_glde_ros.loopback import confine_to_loopback

    confine_to_loopback([sys.executable, str(Path(__file__).resolve()),
                         *(sys.argv[1:] if argv is None else argv)])
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        model = work / 'model.json'
        _run(str(BIN / 'dmp-glde'), 'fit', str(REPO / 'bags' / 'joint_demos'), '--segment',
             '0', '--out', str(model))
        for rate in (float(r) for r in args.rates.split(',')):
            result = stress_one_rate(rate, args.duration, args.hogs, model, work)
            results.append(result)
            print(f"{rate:6g} Hz: {result['movements']} movements, delivered "
                  f"{100 * result['delivered']:.2f} %, largest gap "
                  f"{result['largest_gap_ms']:.1f} ms, step ratio max "
                  f"{result['step_ratio_max']:.3f}, non-finite {result['non_finite']}, "
                  f"alive {result['alive']}; executor: {result['executor']}", flush=True)
            if not args.quick:
                (work / f'executor_{rate:g}.log').replace(
                    Path(args.out).with_name(f'stress_executor_{rate:g}Hz.log'))
    if args.quick:
        return 0
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    Path(args.out).write_text(json.dumps({'results': results,
                                          'ok': all(r['step_ratio_max'] <= 1.05 and
                                                    r['non_finite'] == 0 and r['alive']
                                                    for r in results)}, indent=2))
    print(f'wrote {args.out}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
