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
The trainer node's parameters: one schema, declared, validated and documented from here.

The defaults of the demonstration, training and parametric parameters are those of
`DemoOptions` (`dmp_glde_ros.io.demos`), `TrainingOptions` (the training pipeline's, which
``dmp-glde fit`` reads too) and `ParametricOptions`, so that the node, the command line and
the library agree. Every parameter is read at each ``~/train``, so all
of them can change at runtime.
"""
from __future__ import annotations

from dataclasses import fields
import os
import re
from typing import Any, Mapping, Optional

from dmp_glde_ros.core.learning.pipeline import (ALIGNMENTS, COSTS, LDS_SELECTIONS,
                                                 TrainingOptions)
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.io.demo_options import DemoOptions, NON_FINITE, TIME_BASES
from dmp_glde_ros.io.training_job import ParametricOptions, TrainingConfig
from dmp_glde_ros.nodes.params import Kind, ParamSpec

_DEMO = DemoOptions()
_PARAMETRIC = ParametricOptions()


def _default(name: str) -> Any:
    value = getattr(TrainingOptions(), name, None)
    if value is None:
        value = {f.name: f.default for f in fields(TrainingConfig)}[name]
    return getattr(value, 'value', value)  # Enums as their parameter strings


SCHEMA = (
    ParamSpec('bag_paths', Kind.STRING_ARRAY, [], 'rosbag2 bags (directories, .db3 or .mcap) '
              'to train from; ~/record_stop appends the bag it recorded; a relative path '
              "not found from the working directory is looked up in the package's share "
              'folder (bags/joint_demos: the installed sample)'),
    ParamSpec('topic', Kind.STRING, _DEMO.topic, 'demonstration topic (empty: the only '
              'demonstration topic of each bag); also the topic ~/record_start records'),
    ParamSpec('joint_names', Kind.STRING_ARRAY, list(_DEMO.joint_names),
              'JointState/JointTrajectory: joints to '
              'use, in this order (empty: all, in the order of the first message)'),
    ParamSpec('parent_frame', Kind.STRING, _DEMO.parent_frame,
              '/tf: frame the demonstrated pose is '
              'expressed in'),
    ParamSpec('child_frame', Kind.STRING, _DEMO.child_frame,
              '/tf: frame whose pose is demonstrated'),
    ParamSpec('time_base', Kind.STRING, _DEMO.time_base, 'header stamps (receive time where zero) '
              'or bag receive time', choices=TIME_BASES),
    ParamSpec('dt', Kind.DOUBLE, _DEMO.dt, "resampling step, s (0: the topic's native rate, the "
              "period of its sensor's clock fitted to the stamps)", minimum=0.0, maximum=1.0),
    ParamSpec('cutoff_hz', Kind.DOUBLE, _DEMO.cutoff_hz, 'low-pass cutoff (Butterworth 3rd order, '
              'zero-phase), Hz (-1: auto, chosen per piece from its spectrum, none for a '
              'noise-free recording; 0: no filtering, the samples as recorded)',
              minimum=-1.0),
    ParamSpec('max_gap', Kind.DOUBLE, _DEMO.max_gap, 'a step between stamps longer than this '
              'splits the recording (nothing is interpolated across it), s (0: max(5 median '
              'periods, 50 ms))', minimum=0.0),
    ParamSpec('non_finite', Kind.STRING, _DEMO.non_finite,
              'drop NaN/inf samples or refuse the bag',
              choices=NON_FINITE),
    ParamSpec('rest_speed', Kind.DOUBLE, _DEMO.rest_speed,
              'speed below which the demonstrator is at '
              'rest, rad/s or m/s (0: 5 % of the peak speed, at least 3 times the noise at rest)',
              minimum=0.0),
    ParamSpec('rest_speed_floor', Kind.DOUBLE, _DEMO.rest_speed_floor,
              'the automatic rest threshold (rest_speed 0) is never below this, rad/s or m/s: '
              'a recording that never moves faster holds no demonstration (a robot standing '
              'still); 0: no floor', minimum=0.0),
    ParamSpec('min_rest', Kind.DOUBLE, _DEMO.min_rest, 'shortest rest that separates two '
              'demonstrations, s', minimum=1e-3),
    ParamSpec('min_duration', Kind.DOUBLE, _DEMO.min_duration,
              'ignore movements shorter than this, s',
              minimum=0.0),
    ParamSpec('windows', Kind.DOUBLE_ARRAY, [t for w in _DEMO.windows for t in w],
              'explicit demonstration windows '
              '[t0, t1, t0, t1, ...], s from the first sample, instead of rest detection'),
    ParamSpec('trim', Kind.BOOL, _DEMO.trim, 'cut the rest at both ends of each demonstration'),
    ParamSpec('segments', Kind.INTEGER_ARRAY, list(_DEMO.segments),
              'indices of the demonstrations to use, '
              'counted over all bags in order (empty: all)', minimum=0),
    ParamSpec('formulation', Kind.STRING, _default('formulation'), 'DMP formulation',
              choices=tuple(f.value for f in Formulation)),
    ParamSpec('optimize_lds', Kind.BOOL, _default('optimize_lds'),
              'optimize the LDS parameters (PI^BB) before '
              'fitting the forcing term'),
    ParamSpec('decoupled', Kind.BOOL, _default('decoupled'),
              'one LDS parameter set per dimension (false: '
              'one shared set)'),
    ParamSpec('n_basis', Kind.INTEGER, _default('n_basis'), 'basis functions of the forcing term',
              minimum=1, maximum=200),
    ParamSpec('n_updates', Kind.INTEGER, _default('n_updates'), 'PI^BB updates', minimum=1,
              maximum=1000),
    ParamSpec('n_samples', Kind.INTEGER, _default('n_samples'), 'PI^BB samples per update',
              minimum=2,
              maximum=1000),
    ParamSpec('cost', Kind.STRING, _default('cost'), 'LDS optimization cost',
              choices=COSTS),
    ParamSpec('goal_cost_weight', Kind.DOUBLE, _default('goal_cost_weight'),
              'weight u of the goal term (negative: '
              "the cost's own default, 1 for reproduction, 1e4 for acceleration, 1000 for "
              'forcing_targets)', minimum=-1.0),
    ParamSpec('lds_selection', Kind.STRING, _default('lds_selection'),
              'which LDS the model keeps: best (the optimized one only if its model '
              'reproduces the demonstrations and converges to moved goals at least as well as '
              "the default LDS's), optimized, or default; the reply states both candidates' "
              'figures', choices=LDS_SELECTIONS),
    ParamSpec('seed', Kind.INTEGER, _default('seed'), 'optimizer seed (same seed, same model)',
              minimum=0,
              maximum=2 ** 31 - 1),
    ParamSpec('align', Kind.STRING, _default('align'), 'time alignment of several '
              "demonstrations before the forcing-term fit: 'none' (stacked in phase) or 'dtw' "
              '(dynamic time warping onto the one of median duration; the LDS cost keeps the '
              'unwarped demonstrations)', choices=ALIGNMENTS),
    ParamSpec('forcing_scaling', Kind.BOOL, _default('forcing_scaling'),
              'scale each demonstration to the mean '
              'start and goal before fitting one forcing term to all of them'),
    ParamSpec('model_path', Kind.STRING, '', 'model file written (atomically) by '
              '~/train; the report PNG goes next to it; empty: '
              '$ROS_HOME/dmp_glde_ros/model.json (ROS_HOME: ~/.ros), the folder made if '
              'needed; a relative path is relative to the working directory; set at start-up '
              'only, and an existing file is replaced only if it is a model file',
              read_only=True),
    ParamSpec('report', Kind.BOOL, _default('report'),
              'write the training report PNG (needs matplotlib)'),
    ParamSpec('record_dir', Kind.STRING, '', 'folder for bags recorded by ~/record_start '
              "(empty: the model's folder); set at start-up only", read_only=True),
    ParamSpec('record_storage', Kind.STRING, 'sqlite3', 'storage of recorded bags',
              choices=('sqlite3', 'mcap')),
    ParamSpec('parametric', Kind.BOOL, False, 'train a parametric model: shared LDS, one '
              'forcing term per demonstration, GP from task parameter to DMP'),
    ParamSpec('task_parameters', Kind.DOUBLE_ARRAY, list(_PARAMETRIC.task_parameters),
              'parametric: task_parameter_size '
              'values per demonstration, in training order (or use task_parameter_rule)'),
    ParamSpec('task_parameter_size', Kind.INTEGER, _PARAMETRIC.task_parameter_size,
              'parametric: values per task parameter',
              minimum=1, maximum=64),
    ParamSpec('task_parameter_rule', Kind.STRING, _PARAMETRIC.task_parameter_rule,
              'parametric: compute each task parameter '
              "from its demonstration, e.g. 'x_at_max_z', 'goal_y' (instead of the list)"),
    ParamSpec('gp_length_scale', Kind.DOUBLE, _PARAMETRIC.gp_length_scale,
              'parametric: GP length scale, task '
              'parameter units', minimum=1e-9),
    ParamSpec('gp_max_covariance', Kind.DOUBLE, _PARAMETRIC.gp_max_covariance,
              'parametric: GP maximum covariance',
              minimum=1e-9),
    ParamSpec('gp_noise', Kind.DOUBLE, _PARAMETRIC.gp_noise,
              'parametric: GP noise variance (0: interpolate)',
              minimum=0.0),
)


#: The file ``model_path: ''`` stands for, below ``$ROS_HOME`` (``~/.ros`` when unset).
DEFAULT_MODEL_FILE = os.path.join('dmp_glde_ros', 'model.json')
# Options of the command line the shared io code names in its errors, by parameter.
_FLAG = re.compile(r'--([a-z][a-z-]*)')
_FLAG_PARAMETERS = {'segment': 'segments'}


def default_model_path(environ: Optional[Mapping[str, str]] = None) -> str:
    """Return ``$ROS_HOME/dmp_glde_ros/model.json`` (``~/.ros/...`` when ROS_HOME is unset)."""
    environ = os.environ if environ is None else environ
    home = environ.get('ROS_HOME') or os.path.join(os.path.expanduser('~'), '.ros')
    return os.path.join(os.path.expanduser(home), DEFAULT_MODEL_FILE)


def as_parameter_names(text: str) -> str:
    """
    Return ``text`` with command-line options named as the trainer's parameters.

    The demonstration readers are shared with ``dmp-glde``, whose errors name its options
    (``needs --topic``); the node's user sets parameters (``topic``). Options that are no
    parameter stay as they are.
    """
    names = {spec.name for spec in SCHEMA}

    def parameter(match: 're.Match[str]') -> str:
        flag = match.group(1)
        name = _FLAG_PARAMETERS.get(flag, flag.replace('-', '_'))
        return f"parameter '{name}'" if name in names else match.group(0)

    return _FLAG.sub(parameter, text)


def resolve_bag_path(path: str, share: Optional[str] = None) -> str:
    """
    Return ``path``, or the package's installed copy when relative and absent from the cwd.

    The shipped configs name the sample bags relatively (``bags/joint_demos``): that works
    from the repository root and, through this, from anywhere once the package is installed
    (``share/dmp_glde_ros/bags/joint_demos``). ``share`` is the share folder to try (default:
    the ament index's, if the package is installed); a path found nowhere is returned as is,
    for the reader's "does not exist" error.
    """
    expanded = os.path.expanduser(path)
    if os.path.isabs(expanded) or os.path.exists(expanded):
        return expanded
    if share is None:
        try:
            from ament_index_python.packages import get_package_share_directory
            share = get_package_share_directory('dmp_glde_ros')
        except Exception:  # not installed through ament (a development install): no copy
            return expanded
    candidate = os.path.join(share, expanded)
    return candidate if os.path.exists(candidate) else expanded
