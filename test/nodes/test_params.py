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
The parameter schemas: on a real node, against their option dataclasses and the docs.

Empty-list defaults are readable, typos are reported, nodes start without optional parameters
(e.g. a trainer with no bags yet); the trainer's defaults are those of the io options; the
parameter table on each node's page in docs/ is its schema.
"""
from __future__ import annotations

from pathlib import Path
import re

from dmp_glde_ros.io.demos import DemoOptions
from dmp_glde_ros.io.training_job import ParametricOptions, TrainingConfig
from dmp_glde_ros.nodes import params
from dmp_glde_ros.nodes.executor import params as executor_params
from dmp_glde_ros.nodes.mock_robot import params as mock_robot_params
from dmp_glde_ros.nodes.params import Kind, ParamSpec
from dmp_glde_ros.nodes.sim_robot import params as sim_robot_params
from dmp_glde_ros.nodes.trainer import params as trainer_params
import pytest
import rclpy
from rclpy.context import Context
from rclpy.parameter import Parameter

REPO = Path(__file__).resolve().parents[2]
# Where each node's parameter table lives (between its marker and `<!-- end of parameters -->`).
PARAMETER_TABLES = {
    'trainer': ('docs/training.md', trainer_params.SCHEMA),
    'executor': ('docs/executor.md', executor_params.SCHEMA),
    'mock_robot': ('docs/robots.md', mock_robot_params.SCHEMA),
    'sim_robot': ('docs/robots.md', sim_robot_params.SCHEMA),
}

SCHEMA = [ParamSpec('names', Kind.STRING_ARRAY, [], 'names'),
          ParamSpec('limits', Kind.DOUBLE_ARRAY, [], 'limits', minimum=0.0),
          ParamSpec('rate_hz', Kind.DOUBLE, 100.0, 'rate', 1.0, 2000.0)]


@pytest.fixture
def context():
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


def test_empty_list_defaults_are_readable_by_the_parameter_services(context):
    node = rclpy.create_node('params_test', context=context)
    try:
        params.declare(node, SCHEMA)
        params.install_validation(node, SCHEMA)
        # What `ros2 param get/dump` read: every declared parameter has a typed value.
        values = {p.name: (p.type_, p.value) for p in node.get_parameters(['names', 'limits'])}
        assert values == {'names': (Parameter.Type.STRING_ARRAY, []),
                          'limits': (Parameter.Type.DOUBLE_ARRAY, [])}
        assert params.read(node, SCHEMA) == {'names': [], 'limits': [], 'rate_hz': 100.0}
        ok = node.set_parameters([Parameter('limits', Parameter.Type.DOUBLE_ARRAY, [1.5])])
        assert ok[0].successful
        bad = node.set_parameters([Parameter('limits', Parameter.Type.DOUBLE_ARRAY, [-1.0])])
        assert not bad[0].successful and 'limits' in bad[0].reason
    finally:
        node.destroy_node()


def test_overrides_win_and_unknown_ones_are_reported(context, capfd):
    node = rclpy.create_node('params_test', context=context, parameter_overrides=[
        Parameter('names', Parameter.Type.STRING_ARRAY, ['a', 'b']),
        Parameter('rate_hzz', Parameter.Type.DOUBLE, 5.0)])
    try:
        params.declare(node, SCHEMA)
        assert params.read(node, SCHEMA)['names'] == ['a', 'b']
    finally:
        node.destroy_node()
    err = capfd.readouterr().err
    assert 'unknown parameter' in err and 'rate_hzz' in err


def test_trainer_starts_without_bags(context):
    from dmp_glde_ros.nodes.trainer import TrainerNode

    node = TrainerNode(context=context)
    try:
        assert node.get_parameter('bag_paths').value == []
    finally:
        node.destroy_node()


@pytest.mark.parametrize('node_name', sorted(PARAMETER_TABLES))
def test_docs_parameter_tables_are_the_schemas(node_name):
    page, schema = PARAMETER_TABLES[node_name]
    found = re.search(rf'<!-- parameters: {node_name} .*?-->\n(.*?)\n<!-- end of parameters -->',
                      (REPO / page).read_text(encoding='utf-8'), re.S)
    assert found, f'{page} has no parameter table for the {node_name}'
    assert found.group(1) == params.schema_table(schema), (
        f'{page}: the {node_name} table differs from its schema; replace it with:\n'
        f'{params.schema_table(schema)}')


def test_every_parameter_table_in_the_docs_is_checked():
    pages = [REPO / 'README.md', *sorted((REPO / 'docs').glob('*.md'))]
    found = {(page.relative_to(REPO).as_posix(), name) for page in pages
             for name in re.findall(r'<!-- parameters: (\w+) ', page.read_text(encoding='utf-8'))}
    assert found == {(page, name) for name, (page, _) in PARAMETER_TABLES.items()}


def test_schema_table_says_what_can_change_at_runtime():
    table = params.schema_table(executor_params.SCHEMA).splitlines()
    row = {line.split('|')[1].strip(' `'): line.split('|')[4].strip() for line in table[2:]}
    assert row['rate_hz'] == 'no' and row['time_scale'] == 'yes'


def test_trainer_defaults_are_the_options_defaults():
    defaults = {spec.name: spec.default for spec in trainer_params.SCHEMA}
    assert defaults['model_path'] == ''  # the node reads it as default_model_path()
    defaults['model_path'] = trainer_params.default_model_path()
    config = TrainingConfig.from_mapping(defaults)
    assert config == TrainingConfig(bag_paths=(), model_path=defaults['model_path'])
    assert config.demo == DemoOptions() and config.parametric is None
    parametric = TrainingConfig.from_mapping(dict(defaults, parametric=True))
    assert parametric.parametric == ParametricOptions()


def test_a_refused_choice_says_why_and_what_to_use():
    spec = ParamSpec('executor_type', Kind.STRING, 'a', 'executor', choices=('a', 'b'),
                     refused=(('c', 'it starves the timer'),))
    assert spec.check('b') == 'b'
    with pytest.raises(ValueError, match=r"'c' is refused: it starves the timer; use one of "
                                         r"\['a', 'b'\]"):
        spec.check('c')
    with pytest.raises(ValueError, match=r"must be one of \['a', 'b'\], got 'd'"):
        spec.check('d')


def test_integers_in_a_yaml_file_are_taken_for_doubles(context, tmp_path):
    config = tmp_path / 'params.yaml'
    config.write_text('params_test:\n  ros__parameters:\n    rate_hz: 100\n'
                      '    limits: [1, 2]\n')
    node = rclpy.create_node('params_test', context=context,
                             cli_args=['--ros-args', '--params-file', str(config)])
    try:
        params.declare(node, SCHEMA)
        values = params.read(node, SCHEMA)
        assert values['rate_hz'] == 100.0 and isinstance(values['rate_hz'], float)
        assert values['limits'] == [1.0, 2.0]
        assert node.get_parameter('rate_hz').type_ is Parameter.Type.DOUBLE
        # At runtime too (ros2 param set /node rate_hz 200 sends an integer).
        result = node.set_parameters([Parameter('rate_hz', Parameter.Type.INTEGER, 200)])
        assert result[0].successful, result[0].reason
        assert node.get_parameter('rate_hz').value == 200.0
    finally:
        node.destroy_node()
