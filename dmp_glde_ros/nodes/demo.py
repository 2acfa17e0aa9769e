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
The demo's ROS graph: trainer, executor and a client node in one process, on sample bags.

`run_demo` (the command is ``python -m dmp_glde_ros.cli.demo``, what ``bash .ci/demo`` runs):

1. starts the trainer and executor nodes (in this process, one rclpy executor per node),
2. trains through ``/trainer/train`` on ``bags/joint_demos`` (its first demonstration, or
   several: ``segments``; the executor receives the model on the latched ``/trainer/model``),
3. executes through ``/executor/execute`` and moves the goal half way through the movement
   (a ``JointState`` on ``/executor/goal``),
4. records every setpoint into a rosbag2 bag (rosbags, mcap) and returns a summary (fit error,
   final error, achieved rate, late ticks); writes a plot when matplotlib is installed.
"""
from __future__ import annotations

from dataclasses import dataclass
import json
from pathlib import Path
import shutil
import threading
import time
from typing import List, Tuple

from dmp_glde_ros.io.bag_writer import BagRecorder
from dmp_glde_ros.nodes import executor_params, qos, trainer_params
from dmp_glde_ros.nodes.executor import ExecutorNode
from dmp_glde_ros.nodes.executor_params import JOINT_OUTPUT_TOPIC
from dmp_glde_ros.nodes.trainer import TrainerNode
from dmp_glde_ros.report import demo_plot
import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.executors import MultiThreadedExecutor, SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import String
from std_srvs.srv import Trigger
from trajectory_msgs.msg import JointTrajectory

REPO = Path(__file__).resolve().parents[2]
DEFAULT_BAG = REPO / 'bags' / 'joint_demos'


@dataclass(frozen=True)
class DemoSettings:
    """
    What the demo runs on.

    Attributes
    ----------
    bag : demonstration bag (JointState on /joint_states).
    out : folder for the model, the recorded setpoint bag, summary.json and demo.png.
    segments : demonstrations of the bag to train on; empty: one model of all of them.
    rate_hz : executor rate, Hz.
    goal_shift : how far the goal moves half way, rad.
    plot : write demo.png (needs matplotlib).

    """

    bag: str = str(DEFAULT_BAG)
    out: str = 'demo_output'
    segments: Tuple[int, ...] = (0,)
    rate_hz: float = 100.0
    goal_shift: float = 0.15
    plot: bool = True


def run_demo(settings: DemoSettings = DemoSettings()) -> dict:
    """
    Run the pipeline; return the summary (also written to ``out/summary.json``).

    Raises
    ------
    ValueError
        For user errors (a missing bag).
    RuntimeError
        If a service fails or does not reply, or the movement does not end in time.

    """
    segments = list(settings.segments)
    bag = Path(settings.bag)
    if not bag.exists():
        raise ValueError(f'demonstration bag {str(bag)!r} does not exist (give --bag)')
    out = Path(settings.out)
    out.mkdir(parents=True, exist_ok=True)
    record = out / 'setpoints'
    if record.exists():
        shutil.rmtree(record)
    model_path = out / 'model.json'

    def typed(schema, values):
        kinds = {s.name: s.kind.value for s in schema}
        return [Parameter(k, kinds[k], v) for k, v in values.items()]

    ctx = Context()
    rclpy.init(context=ctx)
    trainer_values = {'bag_paths': [str(bag)], 'topic': '/joint_states',
                      'model_path': str(model_path), 'report': False}
    if segments:  # empty (all) is the default; rclpy cannot type an empty list override
        trainer_values['segments'] = segments
    trainer = TrainerNode(context=ctx, parameter_overrides=typed(
        trainer_params.SCHEMA, trainer_values))
    # The demo has no robot: the executor starts from the model's start (it refuses to start
    # blind otherwise).
    executor = ExecutorNode(context=ctx, parameter_overrides=typed(
        executor_params.SCHEMA, {'rate_hz': float(settings.rate_hz),
                                 'start_without_state': True}))
    client = rclpy.create_node('demo_client', context=ctx)
    recorder = BagRecorder(record, 'mcap')
    topic = JOINT_OUTPUT_TOPIC
    recorder.add_topic(topic, 'trajectory_msgs/msg/JointTrajectory')
    raw: List[tuple] = []
    lock = threading.Lock()

    def on_setpoint(data: bytes) -> None:
        now = time.monotonic_ns()
        with lock:
            raw.append((now, data))
            recorder.write(topic, now, data)

    # A recorder must not drop setpoints: a deep reliable queue, as rosbag2 uses.
    client.create_subscription(JointTrajectory, topic, on_setpoint,
                               QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE),
                               raw=True)
    statuses: List[dict] = []
    client.create_subscription(String, '/executor/status',
                               lambda m: statuses.append(json.loads(m.data)), qos.LATCHED)
    goal_pub = client.create_publisher(JointState, '/executor/goal', qos.RELIABLE)
    # Each node on its own executor thread, as if in its own process: the executor's ticks
    # never wait behind training or recording callbacks.
    spinners = [SingleThreadedExecutor(context=ctx), SingleThreadedExecutor(context=ctx),
                MultiThreadedExecutor(num_threads=2, context=ctx)]
    for spinner, node in zip(spinners, (executor, client, trainer)):
        spinner.add_node(node)
    threads = [threading.Thread(target=x.spin, daemon=True) for x in spinners]
    for thread in threads:
        thread.start()

    def call(service: str, timeout: float) -> Trigger.Response:
        cli = client.create_client(Trigger, service)
        if not cli.wait_for_service(timeout_sec=10.0):
            raise RuntimeError(f'{service} is not available')
        future = cli.call_async(Trigger.Request())
        deadline = time.monotonic() + timeout
        while not future.done():
            if time.monotonic() > deadline:
                raise RuntimeError(f'{service} did not reply within {timeout:g} s')
            time.sleep(0.01)
        return future.result()

    def wait(predicate, timeout: float, what: str):
        deadline = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > deadline:
                raise RuntimeError(f'timed out waiting for {what}')
            time.sleep(0.005)

    try:
        t_start = time.monotonic()
        print(f'[demo] training on {bag} through /trainer/train ...', flush=True)
        trained = call('/trainer/train', 45.0)
        if not trained.success:
            raise RuntimeError(f'training failed: {trained.message}')
        print(f'[demo] {trained.message}')
        wait(lambda: executor.model is not None, 10.0, 'the model on /trainer/model')
        model = executor.model
        wait(lambda: goal_pub.get_subscription_count() > 0, 5.0, 'the goal subscription')
        started = call('/executor/execute', 10.0)
        if not started.success:
            raise RuntimeError(f'execute failed: {started.message}')
        print(f'[demo] {started.message}')
        tau = model.dmp.tau
        time.sleep(0.5 * tau)
        shift = np.zeros(model.dmp.n_dims)
        moves = [settings.goal_shift, -settings.goal_shift, settings.goal_shift]
        shift[: min(3, shift.size)] = moves[: min(3, shift.size)]
        new_goal = model.dmp.goal + shift
        goal_pub.publish(JointState(name=list(model.names),
                                    position=[float(v) for v in new_goal]))
        switch_time = executor.stepper.time
        print(f'[demo] goal moved at t = {switch_time:.2f} s by {shift.round(3).tolist()}')
        wait(lambda: statuses and statuses[-1]['state'] in ('finished', 'stopped'),
             4.0 * tau + 5.0, 'the end of the movement')
        status = statuses[-1]
        # The status may overtake the last setpoints on their way.
        wait(lambda: len(raw) >= status['ticks'] - status['early_ticks'], 5.0,
             'the last setpoints')
    finally:
        for spinner, thread in zip(spinners, threads):
            spinner.shutdown(timeout_sec=2.0)
            thread.join(timeout=5.0)
        with lock:
            recorder.close()
        for node in (trainer, executor, client):
            node.destroy_node()
        rclpy.shutdown(context=ctx)
    messages = [deserialize_message(data, JointTrajectory) for _, data in raw]
    y = np.array([list(m.points[0].positions) for m in messages])
    stamps = np.array([t for t, _ in raw], dtype=float)
    summary = {
        'fit_position_rmse': model.training.get('position_rmse'),
        'final_error': float(np.linalg.norm(y[-1] - new_goal)),
        'setpoints': len(messages), 'rate_hz': float(settings.rate_hz),
        'achieved_rate_hz': status.get('achieved_rate_hz'),
        'late_ticks': status.get('late_ticks'), 'ticks': status.get('ticks'),
        'tick_error_p50_us': status.get('tick_error_p50_us'),
        'tick_error_p99_us': status.get('tick_error_p99_us'),
        'goal_switch_time': switch_time, 'state': status.get('state'),
        'max_step': float(np.linalg.norm(np.diff(y, axis=0), axis=1).max()),
        'bag': str(record), 'model': str(model_path),
        'wall_time_s': time.monotonic() - t_start,
    }
    if settings.plot:
        times = (stamps - stamps[0]) * 1e-9 + 1.0 / settings.rate_hz
        try:
            summary['plot'] = demo_plot(out / 'demo.png', times, y, model, new_goal,
                                        switch_time, bag.name)
        except ImportError:
            print('[demo] matplotlib is not installed: no plot')
            summary['plot'] = None
    with open(out / 'summary.json', 'w', encoding='utf-8') as f:
        json.dump(summary, f, indent=1)
    return summary
