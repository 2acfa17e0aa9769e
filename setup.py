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
    ] + [
        # The sample bags, so the installed configs and the demo have something to train on.
        (os.path.join('share', package_name, bag), glob(os.path.join(bag, '*')))
        for bag in sorted(glob('bags/*_demos'))
    ],
    install_requires=['setuptools', 'numpy', 'scipy', 'rosbags'],
    zip_safe=True,
    maintainer='dmp_glde_ros developers',
    maintainer_email='dev@dmp-glde.invalid',
    description='SCT Dynamical Movement Primitives with LDS optimization, for ROS 2 Jazzy',
    license='MIT',
    entry_points={
        'console_scripts': [
            'dmp-glde = dmp_glde_ros.cli:main',
            'trainer = dmp_glde_ros.nodes.trainer:main',
            'executor = dmp_glde_ros.nodes.executor:main',
        ],
    },
)
