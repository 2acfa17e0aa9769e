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

"""Shared fixtures: repository paths, the paper's datasets, a colcon install space."""
from __future__ import annotations

import os
import pathlib
import shutil
import subprocess
import sys

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
DATASETS = REPO.parent / 'shared' / 'datasets'


@pytest.fixture(scope='session')
def datasets_dir() -> pathlib.Path:
    """../shared/datasets beside the checkout (read in place, never copied)."""
    if not DATASETS.is_dir():
        pytest.skip(f'datasets not found at {DATASETS}')
    return DATASETS


@pytest.fixture(scope='session')
def colcon_install(tmp_path_factory) -> pathlib.Path:
    """
    Build the package with colcon into a temporary workspace once; return the install prefix.

    The package is built from the checkout with ``--paths`` (no crawling of .venv), exactly as
    ``colcon build`` in a ROS 2 workspace would, into separate build/install/log folders.
    """
    colcon = shutil.which('colcon', path=os.path.dirname(sys.executable)) or shutil.which('colcon')
    if colcon is None:
        pytest.fail('colcon is not installed (pip install colcon-core colcon-ros '
                    'colcon-python-setup-py; they are in requirements.txt)')
    work = tmp_path_factory.mktemp('colcon')
    env = dict(os.environ)
    env.pop('AMENT_PREFIX_PATH', None)
    result = subprocess.run(
        [colcon, '--log-base', str(work / 'log'), 'build', '--paths', str(REPO),
         '--build-base', str(work / 'build'), '--install-base', str(work / 'install')],
        cwd=work, env=env, capture_output=True, text=True, timeout=300)
    if result.returncode != 0:
        pytest.fail(f'colcon build failed:\n{result.stdout[-3000:]}\n{result.stderr[-3000:]}')
    return work / 'install'
