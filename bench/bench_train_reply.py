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
How long a ``~/train`` reply takes with and without the training report picture.

    python bench/bench_train_reply.py [--runs 3] [--quick]

The installed ``trainer`` (its console script, a separate process) trains on the sample joint
bag (all three reaches, the default LDS optimization) with ``report`` false and true in turn,
``--runs`` times each, all in one run. This process calls ``~/train`` and times the reply; with
the report, it also times the ``report_written`` event on ``~/progress``, which comes when the
picture is on disk. The reply does not wait for the picture (it is drawn on a thread of its
own after the model is saved and published); a reply that waited for it would take the reply
plus the picture's time after it, which is printed beside it. Prints one JSON object: per
mode the reply times, s, and with the report the picture's time after the reply; the ratios
of the medians (bench/results/train_reply.json).

ROS traffic stays on loopback (own domain id; a private network namespace as root).
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path
import statistics
import subprocess
import sys
import tempfile
import threading
import time

import bench_calls

REPO = Path(__file__).resolve().parent.parent
BIN = Path(sys.executable).parent


def measure(runs: int, work: Path, quick: bool) -> dict:
    """Train ``runs`` times per mode on the installed trainer; return the times, s."""
    import rclpy
    from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
    from rcl_interfaces.srv import SetParameters
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from std_msgs.msg import String
    from std_srvs.srv import Trigger

    cmd = [str(BIN / 'trainer'), '--ros-args',
           '-p', f"bag_paths:=['{REPO / 'bags' / 'joint_demos'}']", '-p', 'topic:=/joint_states',
           '-p', f"model_path:={work / 'model.json'}", '-p', 'report:=false']
    if quick:
        cmd += ['-p', 'n_updates:=2', '-p', 'n_samples:=4']
    log = open(work / 'trainer.log', 'w')
    proc = subprocess.Popen(cmd, stdout=log, stderr=log)
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('train_reply_bench', context=ctx)
    events = []
    node.create_subscription(String, '/trainer/progress',
                             lambda msg: events.append((time.monotonic(), json.loads(msg.data))),
                             100)
    train = node.create_client(Trigger, '/trainer/train')
    setter = node.create_client(SetParameters, '/trainer/set_parameters')
    spinner = SingleThreadedExecutor(context=ctx)
    spinner.add_node(node)
    thread = threading.Thread(target=spinner.spin, daemon=True)
    thread.start()

    times = {'without_report': [], 'with_report': [], 'picture_after_reply': []}
    try:
        for client in (train, setter):
            if not client.wait_for_service(timeout_sec=60.0):
                raise RuntimeError(f'{client.srv_name} not available')
        for _ in range(runs):
            for report in (False, True):
                value = ParameterValue(type=ParameterType.PARAMETER_BOOL, bool_value=report)
                bench_calls.call(setter, SetParameters.Request(
                    parameters=[Parameter(name='report', value=value)]),
                    '/trainer/set_parameters', alive=lambda: proc.poll() is None)
                del events[:]
                start = time.monotonic()
                reply = bench_calls.call(train, Trigger.Request(), '/trainer/train', 60.0,
                                         alive=lambda: proc.poll() is None)
                replied = time.monotonic()
                if not reply.success:
                    raise RuntimeError(f'~/train failed: {reply.message}')
                if not report:
                    times['without_report'].append(replied - start)
                    continue
                times['with_report'].append(replied - start)
                deadline = time.monotonic() + 120.0
                while not any(e.get('stage') in ('report_written', 'report_failed')
                              for _, e in events):
                    if time.monotonic() > deadline:
                        raise RuntimeError('no report event')
                    time.sleep(0.001)
                stamp, event = next((t, e) for t, e in events
                                    if e.get('stage') in ('report_written', 'report_failed'))
                if event['stage'] != 'report_written':
                    raise RuntimeError(f'report failed: {event}')
                times['picture_after_reply'].append(stamp - replied)
    finally:
        spinner.shutdown(timeout_sec=2.0)
        thread.join(timeout=5.0)
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        proc.terminate()
        proc.wait(timeout=20.0)
    return times


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=3, help='trainings per mode')
    parser.add_argument('--quick', action='store_true',
                        help='one short training per mode (the bench test runs it)')
    parser.add_argument('--out', default=str(REPO / 'bench' / 'results' / 'train_reply.json'))
    args = parser.parse_args(argv)
    if args.quick:
        args.runs = 1
    from dmp_glde_ros.loopback import confine_to_loopback

    confine_to_loopback([sys.executable, str(Path(__file__).resolve()),
                         *(sys.argv[1:] if argv is None else argv)])
    with tempfile.TemporaryDirectory() as tmp:
        times = measure(args.runs, Path(tmp), args.quick)
    waited = [r + p for r, p in zip(times['with_report'], times['picture_after_reply'])]
    times['if_it_waited_for_the_picture'] = waited
    median = {key: statistics.median(values) for key, values in times.items()}
    result = {
        'runs_per_mode': args.runs,
        'seconds': {key: [round(v, 3) for v in values] for key, values in times.items()},
        'median_s': {key: round(value, 3) for key, value in median.items()},
        'ratio_with_to_without_report': round(
            median['with_report'] / median['without_report'], 3),
        'ratio_waiting_to_without_report': round(
            median['if_it_waited_for_the_picture'] / median['without_report'], 3),
    }
    print(json.dumps(result, indent=1))
    if not args.quick:
        Path(args.out).write_text(json.dumps(result, indent=1) + '\n')
    return 0


if __name__ == '__main__':
    sys.exit(main())
