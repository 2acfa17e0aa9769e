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


"""dmp-glde fit / evaluate / rollout on pose bags: the learned orientation (docs/training.md)."""
import json

from dmp_glde_ros.cli import main
from dmp_glde_ros.core.learning.fitting import evaluate
from dmp_glde_ros.core.learning.pipeline import train_model, TrainingOptions
from dmp_glde_ros.experiments.twisting_demos import twisting_demos
from dmp_glde_ros.io.demos import DemoOptions, load_demonstrations
from harness.data import CART_BAG, TWIST_BAG, write_pose_bag
import numpy as np
import pytest

# docs/training.md's table: SCT and KUL within 1 deg on both twisting demonstrations; IJS not.
BOUNDS_DEG = {'sct': 1.0, 'kul': 1.0, 'ijs': 8.0}


@pytest.fixture(scope='module')
def bags(tmp_path_factory):
    t, p, q = twisting_demos()['tilted_pitch_yaw']
    second = write_pose_bag(tmp_path_factory.mktemp('tilted') / 'tilted', t, p, q)
    return {'twisting_demo': str(TWIST_BAG), 'tilted_pitch_yaw': second}


def _evaluate(capsys, model, bag):
    capsys.readouterr()
    assert main(['evaluate', str(model), bag, '--json']) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize('formulation', ['sct', 'kul', 'ijs'])
@pytest.mark.parametrize('name', ['twisting_demo', 'tilted_pitch_yaw'])
def test_fit_evaluate_reports_the_orientation_error(tmp_path, capsys, bags, name, formulation):
    model = tmp_path / 'model.json'
    assert main(['fit', bags[name], '--formulation', formulation, '--out', str(model)]) == 0
    assert 'orientation RMSE' in capsys.readouterr().out
    report = _evaluate(capsys, model, bags[name])
    print(name, formulation, report['orientation_rmse_deg'], report['orientation_max_deg'])
    assert 0.0 <= report['orientation_rmse_deg'] <= report['orientation_max_deg']
    assert report['orientation_max_deg'] < BOUNDS_DEG[formulation]
    # The position part is the training pipeline's position DMP.
    demo = load_demonstrations(bags[name], DemoOptions())[0]
    dmp = train_model([demo], TrainingOptions(formulation=formulation)).model.dmp
    assert report['position_rmse'] == evaluate(dmp, demo).position_rmse


def test_version_1_model_reports_the_slerp_error(tmp_path, capsys):
    model = tmp_path / 'model.json'
    assert main(['fit', str(TWIST_BAG), '--out', str(model)]) == 0
    data = json.loads(model.read_text())
    data['version'] = 1
    del data['orientation_dmp']
    model.write_text(json.dumps(data))
    report = _evaluate(capsys, model, str(TWIST_BAG))
    assert report['orientation_max_deg'] > 30.0  # the bag leaves the geodesic by 34 deg
    capsys.readouterr()
    assert main(['evaluate', str(model), str(TWIST_BAG)]) == 0
    assert 'orientation_max_deg' in capsys.readouterr().out


def test_rollout_writes_unit_quaternions_in_the_last_four_columns(tmp_path, capsys):
    model, out = tmp_path / 'model.json', tmp_path / 'rollout.txt'
    assert main(['fit', str(TWIST_BAG), '--out', str(model)]) == 0
    assert main(['rollout', str(model), '--dt', '0.01', '--out', str(out)]) == 0
    assert 'quaternions x y z w in the last 4 columns (learned)' in capsys.readouterr().out
    data = np.loadtxt(out)
    assert data.shape[1] == 1 + 3 * 3 + 4
    np.testing.assert_allclose(np.linalg.norm(data[:, 10:], axis=1), 1.0, atol=1e-8)
    demo = load_demonstrations(str(TWIST_BAG), DemoOptions())[0]
    dots = np.abs(np.sum(data[[0, -1], 10:] * demo.orientations[[0, -1]], axis=1))
    assert np.degrees(2.0 * np.arccos(np.minimum(dots, 1.0))).max() < 1.0


def test_zero_quaternion_in_a_demonstration_is_one_sentence(tmp_path, capsys):
    t, p, q = twisting_demos()['yaw_roll']
    q = q.copy()
    q[150] = 0.0
    bag = write_pose_bag(tmp_path / 'zero', t, p, q)
    assert main(['fit', bag, '--non-finite', 'reject', '--out', str(tmp_path / 'm.json')]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1
    assert 'contain NaN or inf or a zero quaternion (first at sample' in err
    assert main(['fit', bag, '--out', str(tmp_path / 'm.json')]) == 0  # dropped by default


def test_tf_demonstration_learns_the_orientation_too(tmp_path, capsys):
    model = tmp_path / 'model.json'
    tf = ['--topic', '/tf', '--parent-frame', 'base_link', '--child-frame', 'tool0',
          '--segment', '1']
    assert main(['fit', str(CART_BAG), *tf, '--out', str(model)]) == 0
    assert json.loads(model.read_text())['orientation_dmp'] is not None
    capsys.readouterr()
    assert main(['evaluate', str(model), str(CART_BAG), *tf, '--json']) == 0
    report = json.loads(capsys.readouterr().out)
    assert report['orientation_max_deg'] < 0.1
