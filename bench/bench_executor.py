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
Executor costs and timing, in one run on this machine:.

    python bench/bench_executor.py [--quick]

1. Per-tick cost for 7 joints, median and p99 (us), calls interleaved so they share the load:
   our `VectorStepper.step`; the exact but general ``Dmp.step``; movement_primitives'
   ``DMP.step`` (default compiled ``rk4-cython`` path; skipped with a message when the package
   is absent: ``pip install movement-primitives``); step + JointTrajectory update + publish
   (a subscriber in another node of the process, so the message is really sent), both as the
   node does it (numbers written into a serialized template, published as bytes) and through
   the rclpy message object.
2. Achieved rate and tick timing error (p50/p99 of |tick time - grid time|) of the real
   ``executor`` node (its console script, a separate process) at 100, 500 and 1000 Hz with
   ``executor_type`` single_threaded and events, next to a timer with an empty callback on the
   same executor (the floor). No robot is attached: the node runs with
   ``start_without_state`` (it starts from the model's start), which the tick does not depend
   on.
3. Latency from a goal message sent by this process to the first setpoint (received here)
   computed with it. The executor plays an IJS model without forcing term and an unfiltered
   goal, so every setpoint reveals its goal exactly: g = y + (tau^2 ydd + d tau yd) / k.
4. The acceleration jump at a goal switch, unfiltered and with the goal filter, per
   formulation (core only).

ROS traffic stays on loopback (own domain id; a private network namespace when run as root).
Results: bench/results/bench_executor.json (full runs only; --quick writes nothing).
"""
from __future__ import annotations

import argparse
import json
import os
from pathlib import Path
import platform
import subprocess
import sys
import tempfile
import threading
import time

import bench_calls
from dmp_glde_ros.loopback import confine_to_loopback

HERE = Path(__file__).resolve().parent


def _stats(ns) -> dict:
    import numpy as np

    us = np.asarray(ns, dtype=float) * 1e-3
    return {'median_us': float(np.median(us)), 'p99_us': float(np.percentile(us, 99))}


def _demo():
    from dmp_glde_ros.io.demos import DemoOptions, load_demonstrations

    return load_demonstrations(str(HERE.parent / 'bags' / 'joint_demos'),
                               DemoOptions(topic='/joint_states'))[0]


# ------------------------------------------------------------------ 1. per-tick cost
def tick_cost(n_calls: int) -> dict:
    import numpy as np
    import rclpy
    from rclpy.context import Context
    from trajectory_msgs.msg import JointTrajectory

    from dmp_glde_ros.core.learning.fitting import fit_dmp
    from dmp_glde_ros.core.execution.vector_stepper import VectorStepper
    from msg_adapters.setpoints import JointSetpointBuilder

    demo = _demo()
    dmp = fit_dmp('sct', demo)
    dt = 0.002
    ours = VectorStepper(dmp, dt, 0.05)
    ours.reset(dmp.start, dmp.goal)
    state = dmp.initial_state()
    try:
        from movement_primitives.dmp import DMP
        mp = DMP(n_dims=7, execution_time=dmp.tau, dt=dt, n_weights_per_dim=10)
        mp.configure(start_y=dmp.start, goal_y=dmp.goal)
        mp_y, mp_yd = dmp.start.copy(), np.zeros(7)
    except ImportError:
        mp = None
        print('movement_primitives is not installed (pip install movement-primitives): '
              'its column is skipped')
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('bench_publisher', context=ctx)
    sink = rclpy.create_node('bench_sink', context=ctx)
    sink.create_subscription(JointTrajectory, '/bench/setpoints', lambda m: None, 10)
    pub = node.create_publisher(JointTrajectory, '/bench/setpoints', 10)
    deadline = time.monotonic() + 5.0
    while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
        time.sleep(0.01)
    builder = JointSetpointBuilder(demo.names, dt)
    pc = time.perf_counter_ns
    times = {'ours': [], 'dmp_step': [], 'mp': [], 'ours_publish': [], 'ours_publish_msg': []}
    n_steps = int(dmp.tau / dt) - 2
    for i in range(n_calls):
        if i % n_steps == 0:
            ours.reset(dmp.start, dmp.goal)
            state = dmp.initial_state()
            if mp is not None:
                mp.reset()
                mp_y, mp_yd = dmp.start.copy(), np.zeros(7)
        t0 = pc()
        ours.step()
        t1 = pc()
        times['ours'].append(t1 - t0)
        t0 = pc()
        state = dmp.step(state, dt, dmp.goal)
        t1 = pc()
        times['dmp_step'].append(t1 - t0)
        if mp is not None:
            t0 = pc()
            mp_y, mp_yd = mp.step(mp_y, mp_yd)
            t1 = pc()
            times['mp'].append(t1 - t0)
        t0 = pc()
        ours.step()
        pub.publish(builder.update_serialized(ours.position, ours.velocity, ours.acceleration))
        t1 = pc()
        times['ours_publish'].append(t1 - t0)
        t0 = pc()
        ours.step()
        pub.publish(builder.update(ours.position, ours.velocity, ours.acceleration))
        t1 = pc()
        times['ours_publish_msg'].append(t1 - t0)
    node.destroy_node()
    sink.destroy_node()
    rclpy.shutdown(context=ctx)
    return {k: _stats(v) for k, v in times.items() if v}


# ------------------------------------------------------------------ 2. rate and timing
_EMPTY_TIMER = r"""
import json, sys, time
import numpy as np, rclpy, rclpy.task
from rclpy.clock import Clock, ClockType
from dmp_glde_ros.nodes.executor import make_executor
rate, kind, duration = float(sys.argv[1]), sys.argv[2], float(sys.argv[3])
rclpy.init()
node = rclpy.create_node('empty_timer', start_parameter_services=False)
period = int(round(1e9 / rate))
ticks = []
done = rclpy.task.Future()
def cb():
    ticks.append(time.monotonic_ns())
    if ticks[-1] - t0 > duration * 1e9 and not done.done():
        done.set_result(True)
t0 = time.monotonic_ns()
node.create_timer(1.0 / rate, cb, clock=Clock(clock_type=ClockType.STEADY_TIME))
ex = make_executor(kind)
ex.add_node(node)
ex.spin_until_future_complete(done, timeout_sec=duration + 10.0)
t = np.array(ticks) - t0
k = np.round(t / period)
err = np.abs(t - k * period) * 1e-3
steps = k[-1]
print(json.dumps({'ticks': len(t), 'steps': int(steps),
                  'delivered': len(np.unique(k)) / steps,
                  'achieved_rate_hz': len(t) / (t[-1] * 1e-9),
                  'tick_error_p50_us': float(np.percentile(err, 50)),
                  'tick_error_p99_us': float(np.percentile(err, 99))}))
"""


def _start_executor(model_path: str, rate: float, kind: str, **extra):
    exe = Path(sys.executable).with_name('executor')
    cmd = [str(exe) if exe.exists() else sys.executable] + \
        ([] if exe.exists() else ['-m', 'dmp_glde_ros.nodes.executor'])
    # No robot publishes states here: start from the model's start (the tick's work and
    # timing do not depend on where the movement starts).
    args = {'model_path': model_path, 'rate_hz': float(rate), 'executor_type': kind,
            'model_topic': "''", 'status_rate_hz': 2.0, 'start_without_state': True}
    args.update(extra)
    cmd += ['--ros-args'] + sum((['-p', f'{k}:={v}'] for k, v in args.items()), [])
    return subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def _stop(proc) -> None:
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait(timeout=10)


class _Client:

    def __init__(self, proc=None):
        self.proc = proc
        import rclpy
        from rclpy.context import Context
        from rclpy.executors import SingleThreadedExecutor
        from std_msgs.msg import String

        from dmp_glde_ros.nodes.qos import LATCHED

        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.node = rclpy.create_node('bench_client', context=self.ctx)
        self.status = {}
        self.node.create_subscription(String, '/executor/status',
                                      lambda m: self.status.update(json.loads(m.data)), LATCHED)
        self.ex = SingleThreadedExecutor(context=self.ctx)
        self.ex.add_node(self.node)
        self.thread = threading.Thread(target=self.ex.spin, daemon=True)
        self.thread.start()

    def _exit_note(self) -> str:
        """Return ': <the end of its stderr>' if the executor has exited, else ''."""
        if self.proc is None or self.proc.poll() is None:
            return ''
        return f': {self.proc.stderr.read()[-500:]}'

    def call(self, name: str) -> str:
        from std_srvs.srv import Trigger

        cli = self.node.create_client(Trigger, f'/executor/{name}')
        if not cli.wait_for_service(timeout_sec=20.0):
            raise RuntimeError(f'/executor/{name} not available{self._exit_note()}')
        try:  # bounded: a lost reply is asked for once more, then an error, never a hang
            return bench_calls.call(cli, Trigger.Request(), f'/executor/{name}').message
        except RuntimeError as error:
            raise RuntimeError(f'{error}{self._exit_note()}') from None
        finally:
            self.node.destroy_client(cli)

    def wait_state(self, states, timeout: float) -> dict:
        deadline = time.monotonic() + timeout
        while self.status.get('state') not in states:
            if time.monotonic() > deadline:
                raise RuntimeError(f'executor did not reach {states}: {self.status}')
            time.sleep(0.01)
        return dict(self.status)

    def close(self):
        import rclpy

        self.ex.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        rclpy.shutdown(context=self.ctx)


def rate_timing(model_path: str, rates, kinds, duration: float, tau: float) -> list:
    rows = []
    for kind in kinds:
        for rate in rates:
            try:
                empty = subprocess.run([sys.executable, '-c', _EMPTY_TIMER, str(rate), kind,
                                        str(duration)], capture_output=True, text=True,
                                       timeout=duration + 20.0)
                floor = json.loads(empty.stdout) if empty.returncode == 0 else {
                    'error': empty.stderr[-300:]}
            except subprocess.TimeoutExpired:
                floor = {'error': f'the empty timer did not end in {duration + 20.0:g} s'}
            proc = _start_executor(model_path, rate, kind, time_scale=duration / tau,
                                   max_duration_ratio=1.0)
            client = _Client(proc)
            try:
                client.call('execute')
                # max_duration_ratio 1 ends the run at tau: finished if it has settled by
                # then, else timed_out (which the rate and timing figures do not depend on).
                status = client.wait_state(('finished', 'stopped', 'timed_out'),
                                           duration + 20.0)
            finally:
                client.close()
                _stop(proc)
            rows.append({'executor_type': kind, 'rate_hz': rate, 'node': {
                k: status[k] for k in ('ticks', 'steps', 'late_ticks', 'delivered',
                                       'achieved_rate_hz', 'tick_error_p50_us',
                                       'tick_error_p99_us')}, 'empty_timer': floor})
            print(f'  {kind:15s} {rate:6.0f} Hz: node delivered {status["delivered"]:.2%}, '
                  f'p99 {status["tick_error_p99_us"]:.0f} us; empty timer delivered '
                  f'{floor.get("delivered", float("nan")):.2%}', flush=True)
    return rows


# ------------------------------------------------------------------ 3. goal latency
def goal_latency(tmp: Path, rate: float, kind: str, n_goals: int) -> dict:
    import numpy as np
    from rclpy.serialization import deserialize_message
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import JointTrajectory

    from dmp_glde_ros.io import model_files
    from dmp_glde_ros.core.model.dmp import Dmp
    from dmp_glde_ros.core.model.formulations import Formulation
    from dmp_glde_ros.core.model.lds import LdsParameters
    from dmp_glde_ros.core.model.model import Model, Space
    from dmp_glde_ros.nodes.qos import RELIABLE

    names = [f'joint{i}' for i in range(1, 8)]
    lds = LdsParameters.defaults(Formulation.IJS, 7)
    tau = 60.0
    model = Model(Dmp(Formulation.IJS, tau, np.zeros(7), np.full(7, 0.1), lds), Space.JOINT,
                  tuple(names))
    path = tmp / 'latency_model.json'
    model_files.save(model, path)
    proc = _start_executor(str(path), rate, kind, goal_filter_time_constant=0.0)
    client = _Client(proc)
    received = []
    client.node.create_subscription(
        JointTrajectory, '/joint_trajectory_controller/joint_trajectory',
        lambda raw: received.append((time.monotonic_ns(), raw)), RELIABLE, raw=True)
    pub = client.node.create_publisher(JointState, '/executor/goal', RELIABLE)
    k, d = 100.0, 20.0
    sent = []
    try:
        deadline = time.monotonic() + 20.0
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.01)
        client.call('execute')
        time.sleep(0.3)
        rng = np.random.default_rng(0)
        for i in range(n_goals):
            value = 0.1 + 0.05 * (i + 1)
            sent.append((time.monotonic_ns(), value))
            pub.publish(JointState(name=names, position=[value] * 7))
            time.sleep(0.03 + 0.02 * rng.random())
        time.sleep(0.2)
        client.call('stop')
    finally:
        client.close()
        _stop(proc)
    goals = []
    for t, raw in received:
        p = deserialize_message(raw, JointTrajectory).points[0]
        y, yd, ydd = (np.asarray(x) for x in (p.positions, p.velocities, p.accelerations))
        goals.append((t, float(np.mean(y + (tau * tau * ydd + d * tau * yd) / k))))
    latencies = []
    for t_sent, value in sent:
        hit = next((t for t, g in goals if t > t_sent and abs(g - value) < 1e-6), None)
        if hit is not None:
            latencies.append(hit - t_sent)
    lat = np.array(latencies) * 1e-6
    period_ms = 1e3 / rate
    return {'executor_type': kind, 'rate_hz': rate, 'goals_sent': n_goals,
            'goals_seen': len(latencies), 'p50_ms': float(np.median(lat)),
            'p99_ms': float(np.percentile(lat, 99)), 'p50_ticks': float(np.median(lat)) /
            period_ms, 'p99_ticks': float(np.percentile(lat, 99)) / period_ms}


# ------------------------------------------------------------------ 4. goal-switch jumps
def goal_switch_jumps() -> list:
    import numpy as np

    from dmp_glde_ros.core.learning.fitting import fit_dmp
    from dmp_glde_ros.core.execution.vector_stepper import VectorStepper

    demo = _demo()
    rows = []
    for formulation in ('sct', 'ijs', 'kul'):
        dmp = fit_dmp(formulation, demo)
        for rate in (100.0, 500.0):
            dt = 1.0 / rate
            switch = int(round(0.5 * dmp.tau / dt))
            row = {'formulation': formulation, 'rate_hz': rate, 'goal_step_rad': 0.2}
            for label, tc in (('unfiltered', 0.0), ('filtered', 0.05)):
                st = VectorStepper(dmp, dt, tc)
                st.reset(dmp.start, dmp.goal)
                acc, pos = [st.acceleration.copy()], [st.position.copy()]
                for i in range(1, int(round(2 * dmp.tau / dt))):
                    if i == switch:
                        st.set_goal(dmp.goal + 0.2)
                    st.step()
                    acc.append(st.acceleration.copy())
                    pos.append(st.position.copy())
                jumps = np.abs(np.diff(np.array(acc), axis=0)).max(axis=1)
                row[label] = {'switch_jump': float(jumps[switch - 1]),
                              'typical_jump_before': float(
                                  np.median(jumps[switch - 20:switch - 1])),
                              'max_jump_after': float(jumps[switch - 1:].max()),
                              'final_error': float(np.abs(pos[-1] - dmp.goal - 0.2).max())}
            rows.append(row)
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--quick', action='store_true',
                        help='fewer calls, shorter runs, 100 and 1000 Hz only')
    parser.add_argument('--calls', type=int, default=20000)
    args = parser.parse_args()
    confine_to_loopback([sys.executable, *sys.argv])
    from dmp_glde_ros.core.learning.fitting import fit_dmp
    from dmp_glde_ros.core.model.model import Model, Space
    from dmp_glde_ros.io import model_files

    calls = 3000 if args.quick else args.calls
    duration = 1.5 if args.quick else 3.0
    out = {'machine': platform.platform(), 'python': platform.python_version(),
           'cpus': os.cpu_count(), 'load_average': os.getloadavg()}
    print('1. per-tick cost, 7 joints (us)', flush=True)
    cost = tick_cost(calls)
    out['tick_cost'] = cost
    mp = cost.get('mp')
    for key, label in (('ours', 'VectorStepper.step'), ('dmp_step', 'Dmp.step (exact, general)'),
                       ('mp', 'movement_primitives DMP.step (rk4-cython)'),
                       ('ours_publish', 'step + JointTrajectory (CDR template) + publish'),
                       ('ours_publish_msg', 'step + JointTrajectory (message object) + publish')):
        if key in cost:
            ratio = f'{cost[key]["median_us"] / mp["median_us"]:.2f}x mp' if mp else ''
            print(f'  {label:48s} median {cost[key]["median_us"]:7.1f}  p99 '
                  f'{cost[key]["p99_us"]:7.1f}  {ratio}')
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        demo = _demo()
        model = Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names))
        model_files.save(model, tmp / 'model.json')
        print('2. rate and tick timing of the executor node vs an empty timer', flush=True)
        rates = (100.0, 1000.0) if args.quick else (100.0, 500.0, 1000.0)
        out['rate_timing'] = rate_timing(str(tmp / 'model.json'), rates,
                                         ('single_threaded', 'events'), duration,
                                         model.dmp.tau)
        print('3. goal message -> first setpoint computed with it', flush=True)
        out['goal_latency'] = [goal_latency(tmp, r, k, 15 if args.quick else 40)
                               for r, k in ((100.0, 'single_threaded'), (500.0, 'events'))]
        for row in out['goal_latency']:
            print(f'  {row["executor_type"]:15s} {row["rate_hz"]:5.0f} Hz: p50 '
                  f'{row["p50_ms"]:.2f} ms ({row["p50_ticks"]:.2f} ticks), p99 '
                  f'{row["p99_ms"]:.2f} ms; {row["goals_seen"]}/{row["goals_sent"]} seen')
    print('4. acceleration jump at a 0.2 rad goal switch (rad/s^2)', flush=True)
    out['goal_switch'] = goal_switch_jumps()
    for row in out['goal_switch']:
        print(f'  {row["formulation"]} {row["rate_hz"]:4.0f} Hz: unfiltered '
              f'{row["unfiltered"]["switch_jump"]:8.3f}, filtered (T = 0.05 s) '
              f'{row["filtered"]["switch_jump"]:8.3f}; typical per-tick change '
              f'{row["unfiltered"]["typical_jump_before"]:.3f}')
    if args.quick:  # a quick run's figures are not the recorded full run's
        return 0
    results = HERE / 'results'
    results.mkdir(exist_ok=True)
    with open(results / 'bench_executor.json', 'w', encoding='utf-8') as f:
        json.dump(out, f, indent=1)
    print(f'wrote {results / "bench_executor.json"}')
    return 0


if __name__ == '__main__':
    sys.exit(main())
