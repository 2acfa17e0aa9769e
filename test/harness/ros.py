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
A private rclpy graph for tests: a Context, a client node, nodes on a background executor.

Each test owns its Context (rclpy's habit), so tests never share middleware state.
"""
from __future__ import annotations

import threading
import time
from typing import Any, Callable, Dict, List, Mapping, Sequence

from dmp_glde_ros.nodes.params import ParamSpec
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from std_srvs.srv import Trigger


def wait_for(predicate: Callable[[], Any], timeout: float = 10.0, what: str = 'condition'):
    """
    Poll ``predicate`` until it returns something true; return that value.

    Raises
    ------
    AssertionError
        After ``timeout`` s, naming ``what``.

    """
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        value = predicate()
        if value:
            return value
        time.sleep(0.005)
    raise AssertionError(f'timed out after {timeout} s waiting for {what}')


def wait_future(future, timeout: float = 60.0, what: str = 'a service reply'):
    """Return the result of an rclpy future, waited for without spinning (an executor spins)."""
    wait_for(future.done, timeout, what)
    return future.result()


def typed(schema: Sequence[ParamSpec], values: Mapping[str, Any]) -> List[Parameter]:
    """Parameters of the schema's types (rclpy cannot infer the type of an empty list)."""
    kinds = {spec.name: spec.kind.value for spec in schema}
    return [Parameter(name, kinds[name], value) for name, value in values.items()]


class Graph:
    """
    A client node plus the nodes added, each spinning on its own background thread.

    One SingleThreadedExecutor per node, as if each were its own process. Not rclpy 7.1's
    MultiThreadedExecutor: it re-queues callbacks that have not started yet and starves
    subscriptions (about 20 of 500 messages/s here; docs/executor.md, "MultiThreadedExecutor").
    """

    def __init__(self, client_name: str = 'test_client') -> None:
        self.ctx = Context()
        rclpy.init(context=self.ctx)
        self.client = rclpy.create_node(client_name, context=self.ctx)
        self.nodes: List[Any] = []
        self.executors: List[SingleThreadedExecutor] = []
        self.threads: List[threading.Thread] = []
        self._triggers: Dict[str, Any] = {}
        self._spin(self.client)

    def _spin(self, node) -> None:
        executor = SingleThreadedExecutor(context=self.ctx)
        executor.add_node(node)
        self.executors.append(executor)
        if self.threads:  # already started: spin the new node at once
            self._start(executor)

    def _start(self, executor) -> None:
        thread = threading.Thread(target=executor.spin, daemon=True)
        thread.start()
        self.threads.append(thread)

    def add(self, node):
        """Spin ``node`` on a thread of its own (from `start`, or at once if started)."""
        self.nodes.append(node)
        self._spin(node)
        return node

    def start(self) -> None:
        """Start spinning on background threads."""
        for executor in self.executors[len(self.threads):]:
            self._start(executor)

    def trigger_async(self, service: str):
        """Call the ``std_srvs/Trigger`` service ``service``; returns the future."""
        if service not in self._triggers:
            self._triggers[service] = self.client.create_client(Trigger, service)
        client = self._triggers[service]
        assert client.wait_for_service(timeout_sec=30.0), f'{service} not available in 30 s'
        return client.call_async(Trigger.Request())

    def trigger(self, service: str, timeout: float = 60.0) -> Trigger.Response:
        """Call ``service`` and wait for its reply."""
        return wait_future(self.trigger_async(service), timeout, f'{service} reply')

    def close(self) -> None:
        """Stop spinning, destroy every node, shut the Context down."""
        for executor in self.executors:
            executor.shutdown(timeout_sec=2.0)
        for thread in self.threads:
            thread.join(timeout=5.0)
        for node in self.nodes:
            node.destroy_node()
        self.client.destroy_node()
        rclpy.shutdown(context=self.ctx)
