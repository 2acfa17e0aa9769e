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

"""ament_python package definition of dmp_glde_ros."""
from glob import glob
import os

from setuptools import find_packages, setup

package_name = 'dmp_glde_ros'


def _version() -> str:
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, 'dmp_glde_ros', '__init__.py'), encoding='utf-8') as f:
        for line in f:
            if line.startswith('__version__'):
                return line.split('=')[1].strip().strip("'\"")
    raise RuntimeError('no __version__ in dmp_glde_ros/__init__.py')


setup(
    name=package_name,
    version=_version(),
    packages=find_packages(include=['dmp_glde_ros', 'dmp_glde_ros.*',
                                    'msg_adapters', 'msg_adapters.*']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.xml')),
        # The simulated arm's MJCF (also package data, where the sim package loads it from).
        ('share/' + package_name + '/models', glob('dmp_glde_ros/physics/models/*.xml')),
    ] + [
        # The sample bags, so the installed configs and the demo have something to train on.
        (os.path.join('share', package_name, bag), glob(os.path.join(bag, '*')))
        for bag in sorted(glob('bags/*_demos') + glob('bags/*_demo'))
    ],
    # The node executables: shell launchers that start `dmp-glde-node <node>` with SIGINT and
    # SIGTERM blocked until its handlers are in (dmp_glde_ros/nodes/start.py says why).
    scripts=[os.path.join('dmp_glde_ros', 'nodes', 'launchers', node)
             for node in ('executor', 'trainer', 'mock_robot', 'sim_robot')],
    package_data={'dmp_glde_ros.physics': ['models/*.xml']},
    install_requires=['setuptools', 'numpy', 'scipy', 'rosbags', 'mujoco'],
    zip_safe=True,
    maintainer='dmp_glde_ros developers',
    maintainer_email='dev@dmp-glde.invalid',
    description='SCT Dynamical Movement Primitives with LDS optimization, for ROS 2 Jazzy',
    license='MIT',
    entry_points={
        'console_scripts': [
            'dmp-glde = dmp_glde_ros.cli:main',
            # The nodes' Python half; the launchers below run it with stop signals held.
            'dmp-glde-node = dmp_glde_ros.nodes.start:main',
            'dmp-glde-call = dmp_glde_ros.nodes.call:main',
        ],
    },
)
