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

"""The package builds with colcon and resolves through the ament index, as ``ros2 run`` does."""
from __future__ import annotations

import os
from pathlib import Path
import re
import shutil
import subprocess
import sys

from ament_index_python.packages import get_package_prefix, get_package_share_directory

REPO = Path(__file__).resolve().parents[2]


def _with_prefix(install):
    prefix = str(install / 'dmp_glde_ros')
    old = os.environ.get('AMENT_PREFIX_PATH')
    os.environ['AMENT_PREFIX_PATH'] = prefix
    return prefix, old


def test_package_and_executables_resolve_like_ros2_run(colcon_install):
    prefix, old = _with_prefix(colcon_install)
    try:
        assert get_package_prefix('dmp_glde_ros') == prefix
        share = get_package_share_directory('dmp_glde_ros')
        assert os.path.isfile(os.path.join(share, 'package.xml'))
        marker = os.path.join(prefix, 'share', 'ament_index', 'resource_index', 'packages',
                              'dmp_glde_ros')
        assert os.path.isfile(marker)
        # ros2 run looks for executables in <prefix>/lib/<package>/.
        lib = os.path.join(get_package_prefix('dmp_glde_ros'), 'lib', 'dmp_glde_ros')
        for exe in ('trainer', 'executor', 'mock_robot', 'sim_robot', 'dmp-glde',
                    'dmp-glde-call', 'dmp-glde-node'):
            path = os.path.join(lib, exe)
            assert os.path.isfile(path) and os.access(path, os.X_OK), path
        # The nodes are launchers that hold stop signals while Python starts, beside the
        # console script they run (found next to them, wherever the install puts both).
        for node in ('trainer', 'executor', 'mock_robot', 'sim_robot'):
            with open(os.path.join(lib, node), encoding='utf-8') as launcher:
                assert launcher.readline().startswith(
                    '#!/usr/bin/env -S --block-signal=INT,TERM '), node
        assert os.listdir(os.path.join(share, 'config')), 'config files are installed'
        for bag in ('joint_demos', 'cartesian_demos'):
            assert os.path.isfile(os.path.join(share, 'bags', bag, 'metadata.yaml')), bag
    finally:
        if old is None:
            os.environ.pop('AMENT_PREFIX_PATH', None)
        else:
            os.environ['AMENT_PREFIX_PATH'] = old


def test_installed_cli_runs_from_the_install_space(colcon_install, datasets_dir, tmp_path):
    lib = colcon_install / 'dmp_glde_ros' / 'lib'
    site = next(lib.glob('python3*/site-packages'))
    env = dict(os.environ, PYTHONPATH=str(site), AMENT_PREFIX_PATH=str(colcon_install /
                                                                       'dmp_glde_ros'))
    exe = lib / 'dmp_glde_ros' / 'dmp-glde'
    demo = datasets_dir / 'stulp09compact' / 'traj000.txt'
    model = tmp_path / 'model.json'
    # Run from an unrelated folder with the install space only, so the checkout is not used.
    result = subprocess.run([sys.executable, str(exe), 'fit', str(demo), '--out', str(model)],
                            cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    assert result.returncode == 0, result.stderr
    import_check = subprocess.run(
        [sys.executable, '-c', 'import dmp_glde_ros, sys; print(dmp_glde_ros.__file__)'],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=60)
    assert import_check.stdout.strip().startswith(str(site)), import_check.stdout
    assert model.is_file()


def test_simulated_arm_and_its_model_are_installed(colcon_install):
    prefix, old = _with_prefix(colcon_install)
    try:
        exe = os.path.join(get_package_prefix('dmp_glde_ros'), 'lib', 'dmp_glde_ros', 'sim_robot')
        assert os.path.isfile(exe) and os.access(exe, os.X_OK), exe
        share = get_package_share_directory('dmp_glde_ros')
        assert os.path.isfile(os.path.join(share, 'models', 'panda7.xml'))
        # The sim package loads the MJCF beside its modules: it must be installed there too.
        found = [os.path.join(root, 'panda7.xml') for root, _, files in os.walk(prefix)
                 if 'panda7.xml' in files and root.endswith(os.path.join('physics', 'models'))]
        assert found, f'dmp_glde_ros/physics/models/panda7.xml not installed under {prefix}'
    finally:
        if old is None:
            os.environ.pop('AMENT_PREFIX_PATH', None)
        else:
            os.environ['AMENT_PREFIX_PATH'] = old


def _docs_colcon_commands():
    text = (REPO / 'docs' / 'install.md').read_text(encoding='utf-8')
    found = re.search(r'<!-- colcon commands .*?-->\s*```\n(.*?)```', text, re.S)
    assert found, 'docs/install.md has no marked colcon commands block'
    return [line.strip() for line in found.group(1).splitlines() if line.strip()]


def test_the_docs_colcon_commands_work_as_written(tmp_path):
    """A workspace with a copy of the checkout in src/, docs/install.md's lines in one shell."""
    commands = _docs_colcon_commands()
    assert commands[0].startswith('colcon build')
    shutil.copytree(REPO, tmp_path / 'src' / 'dmp_glde_ros', symlinks=True,
                    ignore=shutil.ignore_patterns('.git', '.venv', 'build', 'install', 'log',
                                                  '__pycache__', '*.egg-info'))
    env = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep
               + os.environ.get('PATH', ''))
    env.pop('AMENT_PREFIX_PATH', None)
    script = 'set -e\n' + '\n'.join(commands) + '\necho "AMENT_PREFIX_PATH=$AMENT_PREFIX_PATH"\n'
    result = subprocess.run(['sh', '-c', script], cwd=tmp_path, env=env, capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, f'{result.stdout[-3000:]}\n{result.stderr[-3000:]}'
    assert 'usage: dmp-glde' in result.stdout
    assert f'AMENT_PREFIX_PATH={tmp_path / "install" / "dmp_glde_ros"}' in result.stdout
