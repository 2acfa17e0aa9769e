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
How long the executor's control loop stalls when a participant joins the ROS graph.

    python bench/participant_join.py [--starts 12] [--quick]

Each start runs the installed ``executor`` (its console script, a separate process, 100 Hz,
a model fitted on the sample joint bag) and plays three movements back to back from the
moment its model is loaded, while two participants join the graph: the executor's own model
listener process (it starts with the node and comes up during the first movement) and, during
the second movement, a bare peer node of another process (as ``ros2 topic echo`` or rviz
would). The largest gap between two control ticks of each movement is read from
``~/status`` (``largest_gap_ms``); a movement whose gap passes 100 ms (ten periods) counts
as a stall. The starts alternate, in one run, between rmw_fastrtps's two publication modes
(``RMW_FASTRTPS_PUBLICATION_MODE``): ``SYNCHRONOUS``, where a publish sends from the calling
thread (and rclpy's publish holds the interpreter while it does), and ``ASYNCHRONOUS``,
where it queues the message for the middleware's own thread. Prints one JSON object: per
mode, the stalls, the movements and the largest gaps, and the ratio of the stall counts.

A stall seen in a publish of ``~/status`` that took 247-328 ms (timed inside rclpy's publish)
while the listener joined is what this measures; see docs/executor.md (Performance).

ROS traffic stays on loopback (own domain id; a private network namespace as root).
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import subprocess
import sys
import tempfile
import threading
import time

import bench_calls

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent
MODES = ('SYNCHRONOUS', 'ASYNCHRONOUS')
STALL_MS = 100.0
PEER = ('import rclpy, time; rclpy.init(); node = rclpy.create_node("join_peer"); '
        'time.sleep(2.0)')


def one_start(mode: str, model: Path, log: Path) -> list:
    """Start the executor in ``mode``, play three movements; return their largest gaps, ms."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    env = dict(os.environ, RMW_FASTRTPS_PUBLICATION_MODE=mode)
    proc = subprocess.Popen([str(BIN / 'executor'), '--ros-args', '-p', f'model_path:={model}',
                             '-p', 'start_without_state:=true'], env=env,
                            stdout=subprocess.DEVNULL, stderr=open(log, 'a'))
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('join_bench_client', context=ctx)
    statuses = []
    node.create_subscription(String, '/executor/status',
                             lambda msg: statuses.append(json.loads(msg.data)),
                             QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                                        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    execute = node.create_client(Trigger, '/executor/execute')
    spinner = SingleThreadedExecutor(context=ctx)
    spinner.add_node(node)
    thread = threading.Thread(target=spinner.spin, daemon=True)
    thread.start()

    def wait(predicate, what: str, timeout: float = 60.0) -> None:
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline or proc.poll() is not None:
                raise RuntimeError(f'{mode}: no {what} (executor log: {log})')
            time.sleep(0.005)

    gaps = []
    try:
        wait(lambda: statuses and statuses[-1]['model'].startswith('file'), 'model')
        wait(execute.service_is_ready, 'execute service')
        for movement in range(3):
            reply = bench_calls.call(execute, Trigger.Request(), '/executor/execute',
                                     alive=lambda: proc.poll() is None)
            if not reply.success:
                raise RuntimeError(f'{mode}: execute refused: {reply.message}')
            wait(lambda: statuses[-1]['state'] == 'executing', 'movement')
            peer = (subprocess.Popen([sys.executable, '-c', PEER], stderr=subprocess.DEVNULL)
                    if movement == 1 else None)
            wait(lambda: statuses[-1]['state'] != 'executing', 'end of the movement')
            gaps.append(float(statuses[-1]['largest_gap_ms']))
            if peer is not None:
                peer.wait()
    finally:
        spinner.shutdown(timeout_sec=2.0)
        thread.join(timeout=5.0)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        proc.terminate()
        proc.wait(timeout=20.0)
    return gaps


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--starts', type=int, default=12, help='executor starts per mode')
    parser.add_argument('--quick', action='store_true',
                        help='one start per mode (the bench test runs it)')
    parser.add_argument('--out', default=str(REPO / 'bench' / 'results' /
                                             'participant_join.json'))
    args = parser.parse_args(argv)
    if args.quick:
        args.starts = 1
    from dmp_glde_ros.loopback import confine_to_loopback

    confine_to_loopback([sys.executable, str(Path(__file__).resolve()),
                         *(sys.argv[1:] if argv is None else argv)])
    runs = {mode: [] for mode in MODES}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        model = work / 'model.json'
        subprocess.run([str(BIN / 'dmp-glde'), 'fit', str(REPO / 'bags' / 'joint_demos'),
                        '--segment', '0', '--no-optimize', '--out', str(model)],
                       check=True, capture_output=True)
        for _ in range(args.starts):
            for mode in MODES:  # alternating: whatever the machine does, both modes see it
                runs[mode].append(one_start(mode, model, work / 'executor.log'))
    result = {'starts_per_mode': args.starts, 'stall_ms': STALL_MS, 'modes': {}}
    for mode, starts in runs.items():
        gaps = [gap for start in starts for gap in start]
        result['modes'][mode] = {
            'movements': len(gaps),
            'stalls': sum(gap > STALL_MS for gap in gaps),
            'largest_gap_ms_max': max(gaps),
            'largest_gap_ms_median': sorted(gaps)[len(gaps) // 2],
            'gaps_ms_by_start': [[round(gap, 1) for gap in start] for start in starts]}
    sync, asynchronous = (result['modes'][mode]['stalls'] for mode in MODES)
    result['stall_ratio_async_to_sync'] = asynchronous / sync if sync else None
    print(json.dumps(result, indent=1))
    if not args.quick:
        Path(args.out).write_text(json.dumps(result, indent=1) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
