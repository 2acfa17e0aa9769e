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

"""Parametric mode of the trainer and task-parameter input of the executor, with real rclpy.

Each test owns a Context; nodes spin on a MultiThreadedExecutor in a background thread.
"""
from __future__ import annotations

from pathlib import Path
import threading
import time

import numpy as np
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from std_srvs.srv import Trigger

from dmp_glde_ros.io import model_files
from dmp_glde_ros.core import parametric as par
from dmp_glde_ros.nodes.trainer import SCHEMA as TRAINER_SCHEMA, TrainerNode

REPO = Path(__file__).resolve().parents[2]
JOINT_BAG = str(REPO / 'bags' / 'joint_demos')  # 3 reaches to 3 different goals
FAST = {'n_updates': 3, 'n_samples': 4, 'report': False}


def wait(future, timeout: float = 60.0):
    deadline = time.monotonic() + timeout
    while not future.done():
        if time.monotonic() > deadline:
            raise TimeoutError('no reply')
        time.sleep(0.01)
    return future.result()


class Graph:
    """Nodes plus a client node on a background executor, in a private Context."""

    def __init__(self) -> None:
        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.client = rclpy.create_node('parametric_test_client', context=self.ctx)
        self.executor = MultiThreadedExecutor(num_threads=4, context=self.ctx)
        self.executor.add_node(self.client)
        self.nodes = []
        self.thread = None

    def add(self, node):
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def start(self) -> None:
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def trigger(self, service: str, timeout: float = 60.0) -> Trigger.Response:
        client = self.client.create_client(Trigger, service)
        assert client.wait_for_service(timeout_sec=10.0), f'{service} not available'
        return wait(client.call_async(Trigger.Request()), timeout)

    def close(self) -> None:
        self.executor.shutdown()
        for node in self.nodes:
            node.destroy_node()
        self.client.destroy_node()
        rclpy.shutdown(context=self.ctx)
        if self.thread is not None:
            self.thread.join(timeout=5.0)


@pytest.fixture()
def graph():
    g = Graph()
    yield g
    g.close()


def trainer(graph: Graph, tmp_path: Path, **overrides) -> TrainerNode:
    kinds = {spec.name: spec.kind.value for spec in TRAINER_SCHEMA}
    values = dict(FAST, bag_paths=[JOINT_BAG], topic='/joint_states', parametric=True,
                  model_path=str(tmp_path / 'parametric.json'))
    values.update(overrides)
    return graph.add(TrainerNode(context=graph.ctx, parameter_overrides=[
        Parameter(k, kinds[k], v) for k, v in values.items()]))


def test_trainer_parametric_mode_writes_a_parametric_model(graph, tmp_path):
    trainer(graph, tmp_path, task_parameters=[0.0, 1.0, 2.0])
    graph.start()
    reply = graph.trigger('/trainer/train')
    assert reply.success, reply.message
    assert 'parametric model on 3 demonstrations' in reply.message
    pdmp = par.from_model(model_files.load(tmp_path / 'parametric.json'))
    assert pdmp.task_parameters.ravel().tolist() == [0.0, 1.0, 2.0]
    assert pdmp.n_dims == 7


def test_trainer_parametric_mode_refuses_bad_task_parameters(graph, tmp_path):
    node = trainer(graph, tmp_path, task_parameters=[0.0, 1.0])
    graph.start()
    reply = graph.trigger('/trainer/train')
    assert not reply.success and 'has 2 values' in reply.message
    node.set_parameters([Parameter('task_parameters', Parameter.Type.DOUBLE_ARRAY, []),
                         Parameter('task_parameter_rule', Parameter.Type.STRING, 'q_at_max_z')])
    reply = graph.trigger('/trainer/train')
    assert not reply.success and 'unknown task-parameter rule' in reply.message
    node.set_parameters([Parameter('task_parameter_rule', Parameter.Type.STRING, 'goal_0')])
    reply = graph.trigger('/trainer/train')
    assert reply.success, reply.message


# ------------------------------------------------------------------ executor

def joint_parametric_model(tmp_path: Path) -> str:
    """A parametric SCT model on the 3 joint_demos reaches, task parameter = joint1's goal."""
    import argparse

    from dmp_glde_ros.core.model_io import Space
    from dmp_glde_ros.io.demos import load_demonstrations

    demos = load_demonstrations(JOINT_BAG, argparse.Namespace(topic='/joint_states'))
    q = par.resolve_task_parameters(demos, rule='goal_0')
    model = par.train_parametric_model('sct', demos, q, space=Space.JOINT,
                                       names=demos[0].names)
    path = tmp_path / 'parametric.json'
    model_files.save(model, path)
    return str(path)


def test_executor_generates_and_executes_for_a_task_parameter_from_its_topic(tmp_path):
    import sys

    from std_msgs.msg import Float64MultiArray

    sys.path.insert(0, str(REPO / 'test' / 'replay'))
    from executor_harness import ExecutorGraph, wait_for

    path = joint_parametric_model(tmp_path)
    pdmp = par.from_model(model_files.load(path))
    low, high = pdmp.parameter_range
    q = [float(0.5 * (low[0] + high[0]))]
    expected = pdmp.dmp_for(q)
    g = ExecutorGraph(model_path=path, rate_hz=100.0)
    try:
        g.wait_state('idle')
        pub = g.client.create_publisher(Float64MultiArray, '/executor/task_parameter', 10)
        g.wait_subscribers(pub)
        for bad in ([float('nan')], [q[0], 1.0], [float(high[0]) + 1.0]):
            pub.publish(Float64MultiArray(data=bad))
        pub.publish(Float64MultiArray(data=q))
        wait_for(lambda: g.node.task_parameter == q, 5.0, 'the task parameter')
        assert g.node.rejected_task_parameters == 3
        reply = g.call('execute')
        assert reply.success, reply.message
        assert f'task parameter {q}' in reply.message
        status = g.wait_state('finished', timeout=20.0)
        assert status['task_parameter'] == q
        y = g.positions()
        reference = expected.rollout(expected.time_grid(0.01, 2.0)).positions
        nearest = np.min(np.linalg.norm(y[:, None, :] - reference[None, :, :], axis=2), axis=1)
        assert nearest.max() < 1e-6
        np.testing.assert_allclose(y[-1], expected.goal, atol=0.01)
        assert np.linalg.norm(expected.goal - pdmp.dmp_for(low).goal) > 0.1
        # Out-of-range parameters set as a parameter are refused at ~/execute, with the reason.
        g.node.set_parameters([Parameter('task_parameter', Parameter.Type.DOUBLE_ARRAY,
                                         [float(low[0]) - 1.0])])
        g.node.task_parameter = None
        reply = g.call('execute')
        assert not reply.success and 'outside the demonstrated range' in reply.message
        g.node.set_parameters([Parameter('allow_extrapolation', Parameter.Type.BOOL, True)])
        reply = g.call('execute')
        assert reply.success, reply.message
    finally:
        g.close()
