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


"""A bag of a robot that does not move holds no demonstration (the trainer's record path)."""
from dmp_glde_ros.io.demos import DemoOptions, load_bags
from harness.bags import reach, write_joint_bag
import pytest


@pytest.mark.parametrize('amplitude', [0.0, 1e-9, 1e-5])
def test_a_static_recording_is_no_demonstration(tmp_path, amplitude):
    t, positions = reach(amplitude=(amplitude, -amplitude))
    bag = write_joint_bag(tmp_path / 'still', t, 0.3 + positions)
    with pytest.raises(ValueError, match='no demonstration found'):
        load_bags([str(bag)], DemoOptions())


def test_a_recorded_reach_is_one_demonstration(tmp_path):
    t, positions = reach()
    bag = write_joint_bag(tmp_path / 'reach', t, positions)
    assert load_bags([str(bag)], DemoOptions()).n_found == 1


def test_the_motion_floor_is_an_option_of_the_trainer_and_the_command_line(tmp_path):
    """A 1 mrad creep (peak 5 mrad/s): no demonstration at the default floor, one without it."""
    import argparse

    from dmp_glde_ros.cli.demo_arguments import add_demo_arguments, demo_options
    from dmp_glde_ros.nodes.trainer.params import SCHEMA

    t, positions = reach(amplitude=(0.001, -0.001))
    bag = str(write_joint_bag(tmp_path / 'creep', t, 0.3 + positions))
    with pytest.raises(ValueError, match='no demonstration found'):
        load_bags([bag], DemoOptions())
    assert load_bags([bag], DemoOptions(rest_speed_floor=0.0)).n_found == 1
    parser = argparse.ArgumentParser()
    add_demo_arguments(parser)
    assert demo_options(parser.parse_args(['--rest-speed-floor', '0'])).rest_speed_floor == 0.0
    spec = next(s for s in SCHEMA if s.name == 'rest_speed_floor')
    assert spec.default == 0.01 and DemoOptions.from_mapping(
        {'rest_speed_floor': 0.5}).segmentation().rest_speed_floor == 0.5
    with pytest.raises(ValueError, match='rest_speed_floor'):
        DemoOptions(rest_speed_floor=-1.0)
