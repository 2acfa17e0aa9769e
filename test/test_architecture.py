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

"""The layering of DESIGN.md section 3 holds: core imports no ROS, io no rclpy, nodes are the
only rclpy users. Checked statically on the source (imports inside functions included)."""
from __future__ import annotations

import ast
import pathlib

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
ROS_MESSAGE_PACKAGES = {'std_msgs', 'sensor_msgs', 'geometry_msgs', 'trajectory_msgs',
                        'nav_msgs', 'std_srvs', 'tf2_msgs', 'builtin_interfaces',
                        'diagnostic_msgs', 'visualization_msgs', 'rcl_interfaces'}
PLOTTING = {'matplotlib'}


def _imports(path: pathlib.Path):
    tree = ast.parse(path.read_text(encoding='utf-8'), filename=str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.split('.')[0], node
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module.split('.')[0], node


def _top_level_imports(path: pathlib.Path):
    tree = ast.parse(path.read_text(encoding='utf-8'), filename=str(path))
    for node in tree.body:
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name.split('.')[0]
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            yield node.module.split('.')[0]


def _files(folder: str):
    return sorted((REPO / folder).rglob('*.py'))


@pytest.mark.parametrize('path', _files('dmp_glde_ros/core'), ids=lambda p: p.name)
def test_core_imports_no_ros_and_no_plotting(path):
    bad = {name for name, _ in _imports(path)} & ({'rclpy', 'rosbags', 'msg_adapters'}
                                                  | ROS_MESSAGE_PACKAGES | PLOTTING)
    assert not bad, f'{path.relative_to(REPO)} imports {sorted(bad)}'


@pytest.mark.parametrize('path', _files('dmp_glde_ros/io') + _files('msg_adapters')
                         + _files('dmp_glde_ros/cli') + _files('dmp_glde_ros/experiments'),
                         ids=lambda p: str(p.relative_to(REPO)))
def test_only_nodes_import_rclpy_and_plotting_is_lazy(path):
    names = {name for name, _ in _imports(path)}
    assert 'rclpy' not in names, f'{path.relative_to(REPO)} imports rclpy'
    top = set(_top_level_imports(path))
    assert not (top & PLOTTING), f'{path.relative_to(REPO)} imports matplotlib at module level'
    if 'msg_adapters' not in str(path):
        assert not (top & ROS_MESSAGE_PACKAGES), \
            f'{path.relative_to(REPO)} imports message packages at module level'


def test_package_init_is_light():
    assert set(_top_level_imports(REPO / 'dmp_glde_ros' / '__init__.py')) == set()
