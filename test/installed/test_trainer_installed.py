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

from dmp_glde_ros.core.model import model as model_io
from dmp_glde_ros.io import model_files
from harness.process import assert_clean_exit, NodeProcess
from harness.ros import Graph
import pytest

REPO = Path(__file__).resolve().parents[2]
JOINT_BAG = REPO / 'bags' / 'joint_demos'


@pytest.fixture
def install_prefix(colcon_install, monkeypatch) -> Path:
    prefix = Path(colcon_install) / 'dmp_glde_ros'
    monkeypatch.setenv('AMENT_PREFIX_PATH', str(prefix))
    return prefix


def test_installed_trainer_resolves_through_ament_index_and_trains(install_prefix, tmp_path):
    from ament_index_python.packages import get_package_prefix, get_package_share_directory

    # What `ros2 run dmp_glde_ros trainer` runs: <package prefix>/lib/<package>/<executable>,
    # itself (a launcher: its interpreter line holds stop signals while Python starts).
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
    trainer = NodeProcess(
        [exe, '--ros-args', '--params-file', config,
         '-p', f'bag_paths:=[{JOINT_BAG}]', '-p', f'model_path:={model}',
         '-p', 'n_updates:=3', '-p', 'n_samples:=4', '-p', 'report:=false'],
        cwd=tmp_path, env=env)
    graph = Graph('installed_trainer_client')
    graph.start()
    try:
        reply = graph.trigger('/trainer/train', timeout=60.0)
        assert reply.success, reply.message
        assert 'trained on 1 demonstration(s)' in reply.message  # the config's segments: [0]
        assert model_files.load(model).space is model_io.Space.JOINT
    finally:
        graph.close()
        code = trainer.stop(signal.SIGINT)
    assert_clean_exit(trainer, code)
    assert 'ready: call ~/train' in trainer.output


def test_installed_trainer_with_the_shipped_config_alone_trains_from_anywhere(install_prefix,
                                                                              tmp_path):
    """Started elsewhere, as the launch file does: the sample bag and ROS_HOME are found."""
    from ament_index_python.packages import get_package_share_directory

    share = Path(get_package_share_directory('dmp_glde_ros'))
    for bag in ('joint_demos', 'cartesian_demos', 'twisting_demo'):
        assert (share / 'bags' / bag / 'metadata.yaml').is_file(), f'{bag} is not installed'
    exe = install_prefix / 'lib' / 'dmp_glde_ros' / 'trainer'
    site = next((install_prefix / 'lib').glob('python3*/site-packages'))
    ros_home = tmp_path / 'ros_home'
    cwd = tmp_path / 'elsewhere'
    cwd.mkdir()
    env = dict(os.environ, PYTHONPATH=str(site), ROS_HOME=str(ros_home))
    trainer = NodeProcess(
        [exe, '--ros-args', '--params-file', share / 'config' / 'trainer.yaml',
         '-p', 'n_updates:=3', '-p', 'n_samples:=4', '-p', 'report:=false'],
        cwd=cwd, env=env)
    graph = Graph('installed_trainer_client')
    graph.start()
    try:
        reply = graph.trigger('/trainer/train', timeout=60.0)
        assert reply.success, reply.message
        assert 'trained on 1 demonstration(s)' in reply.message  # segments: [0]
        model = ros_home / 'dmp_glde_ros' / 'model.json'
        assert str(model) in reply.message
        assert model_files.load(model).space is model_io.Space.JOINT
        assert not list(cwd.iterdir()), 'nothing is written to the working directory'
    finally:
        graph.close()
        code = trainer.stop(signal.SIGINT)
    assert_clean_exit(trainer, code)
