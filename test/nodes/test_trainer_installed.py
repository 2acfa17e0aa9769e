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
The colcon-installed ``trainer`` starts with the installed config and answers ``~/train``.

It is found through the ament index, as ``ros2 run`` finds it.
"""
from __future__ import annotations

import os
from pathlib import Path
import signal
import subprocess
import sys

from dmp_glde_ros.core import model_io
from dmp_glde_ros.io import model_files
import pytest
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from std_srvs.srv import Trigger

REPO = Path(__file__).resolve().parents[2]
JOINT_BAG = REPO / 'bags' / 'joint_demos'


@pytest.fixture
def install_prefix(colcon_install, monkeypatch) -> Path:
    prefix = Path(colcon_install) / 'dmp_glde_ros'
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    return prefix


def test_installed_trainer_resolves_through_ament_index_and_trains(install_prefix, tmp_path):
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    # What `ros2 run dmp_glde_ros trainer` does: <package prefix>/lib/<package>/<executable>.
    prefix = Path(get_package_prefix('dmp_glde_ros'))
    assert prefix == install_prefix
    exe = prefix / 'lib' / 'dmp_glde_ros' / 'trainer'
    assert exe.is_file() and os.access(exe, os.X_OK)
    config = Path(get_package_share_directory('dmp_glde_ros')) / 'config' / 'trainer.yaml'
    assert config.is_file()
    site = next((prefix / 'lib').glob('python3*/site-packages'))
    env = dict(os.environ, PYTHONPATH=str(site))
    model = tmp_path / 'model.json'
    # Run from an unrelated folder so nothing of the checkout but the bag is used.
    proc = subprocess.Popen(
        [sys.executable, str(exe), '--ros-args', '--params-file', str(config),
         '-p', f'bag_paths:=[{JOINT_BAG}]', '-p', f'model_path:={model}',
         '-p', 'n_updates:=3', '-p', 'n_samples:=4', '-p', 'report:=false'],
        cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    ctx = Context()
    rclpy.init(context=ctx)
    node = rclpy.create_node('installed_trainer_client', context=ctx)
    try:
        client = node.create_client(Trigger, '/trainer/train')
        assert client.wait_for_service(timeout_sec=20.0), 'installed trainer did not start'
        future = client.call_async(Trigger.Request())
        executor = SingleThreadedExecutor(context=ctx)
        executor.add_node(node)
        executor.spin_until_future_complete(future, timeout_sec=60.0)
        reply = future.result()
        assert reply is not None, 'no reply from the installed trainer'
        assert reply.success, reply.message
        assert 'trained on 3 demonstration(s)' in reply.message
        assert model_files.load(model).space is model_io.Space.JOINT
    finally:
        node.destroy_node()
        rclpy.shutdown(context=ctx)
        proc.send_signal(signal.SIGINT)
        try:
            out, _ = proc.communicate(timeout=10.0)
        except subprocess.TimeoutExpired:
            proc.kill()
            out, _ = proc.communicate()
    assert proc.returncode == 0, out
    assert 'ready: call ~/train' in out
