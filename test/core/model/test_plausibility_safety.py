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


"""A model's movement is judged from the model itself: a missing or faked record plays nothing."""
from dataclasses import replace
import json
import math
import pathlib
import re

from dmp_glde_ros.core.learning.fitting import fit_dmp
from dmp_glde_ros.core.model import model as model_io, plausibility
from dmp_glde_ros.core.model.lds import LdsParameters
from dmp_glde_ros.core.model.model import Model, Space
from harness.data import cartesian_demos, joint_demos
import pytest

MODEL_FILES_DOC = pathlib.Path(__file__).resolve().parents[3] / 'docs' / 'model_files.md'


@pytest.fixture(scope='module')
def demo():
    return joint_demos()[0]


@pytest.fixture(scope='module')
def trained(demo):
    """Return a joint model of the sample bag with the record the trainer writes."""
    return Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names),
                 training={plausibility.PEAKS_KEY: plausibility.demonstration_peaks([demo])})


def _loaded(model, mutate):
    data = model_io.model_to_dict(model)
    mutate(data)
    return model_io.loads(json.dumps(data))


def _goal_999(data):
    data['goal'][0] = 999.0
    data.pop('training')


def test_a_model_without_record_and_goal_999_is_refused(trained):
    hostile = _loaded(trained, _goal_999)  # every number within its bounds: it loads
    assert hostile.training == {} and hostile.dmp.goal[0] == 999.0
    for check in (lambda: plausibility.check_model(hostile),
                  # what the executor calls when a model arrives (no record, no space)
                  lambda: plausibility.check_rollout(hostile.dmp,
                                                     hostile.training.get('demonstration_peaks'))):
        with pytest.raises(ValueError, match=r'its goal lies 99\d\.?\d* \w+ from its start in '
                                             r'dimension 0 \(at most 6\.283'):
            check()
    # Its speed alone (the 1612 rad/s) is beyond the absolute bound as well.
    with pytest.raises(ValueError, match=r'peak speed in dimension 0 is 1[5-7]\d\d rad/s, '
                                         r'beyond the absolute bound of 3\.142'):
        speed_only = plausibility.MotionLimits(math.pi, 25.0, math.inf, 'rad')
        plausibility.check_model(hostile, speed_only)


def test_a_record_with_faked_peaks_is_refused(trained):
    def fake(data):
        peaks = data['training'][plausibility.PEAKS_KEY]
        for key in ('speed', 'acceleration'):
            peaks[key] = [1e6 * v for v in peaks[key]]

    faked = _loaded(trained, fake)
    with pytest.raises(ValueError, match=r'its training record disagrees with its own rollout: '
                                         r'the recorded peak speed .* is [0-9.]+e\+0[56] times '
                                         r"the rollout's") as info:
        plausibility.check_model(faked)
    assert '\n' not in str(info.value)
    # A loud model (forcing weights x 100) behind the same faked record: refused all the same.
    loud = replace(faked, dmp=faked.dmp.with_forcing(replace(
        faked.dmp.forcing, weights=faked.dmp.forcing.weights * 100.0)))
    with pytest.raises(ValueError, match='implausible'):
        plausibility.check_model(loud)
    with pytest.raises(ValueError, match='implausible'):
        plausibility.check_model(loud, plausibility.NO_LIMITS)


def test_models_the_package_trains_pass_with_and_without_their_record():
    joint, cart = joint_demos(), cartesian_demos()
    cases = [(joint[0], 'sct', Space.JOINT), (joint[1], 'ijs', Space.JOINT),
             (cart[0], 'sct', Space.CARTESIAN), (cart[0], 'kul', Space.GENERIC)]
    for demo, formulation, space in cases:
        record = {plausibility.PEAKS_KEY: plausibility.demonstration_peaks([demo])}
        for training in (record, {}):
            model = Model(fit_dmp(formulation, demo), space, training=training)
            result = plausibility.check_model(model)
            assert result['self_speed_ratio'] < plausibility.SELF_SPEED_MULTIPLE / 2
            assert result['self_acceleration_ratio'] < plausibility.SELF_ACCELERATION_MULTIPLE
            assert math.isnan(result['speed_ratio']) == (not training)


def test_a_stiff_spring_without_record_is_refused(demo):
    # IJS pulls at the goal from the first instant: a spring 900 times stiffer starts with an
    # acceleration that nothing in the movement's own reach and tau explains.
    dmp = fit_dmp('ijs', demo)
    lds = LdsParameters(**dict(dmp.lds.arrays(), spring_constant=dmp.lds.spring_constant * 900))
    stiff = replace(dmp, lds=lds, forcing=None)
    with pytest.raises(ValueError, match='peak (speed|acceleration) is .* times what its own'):
        plausibility.check_rollout(stiff, limits=plausibility.NO_LIMITS)
    # SCT's delayed goal keeps the same spring smooth; the absolute bound refuses it.
    sct = fit_dmp('sct', demo)
    lds = LdsParameters(**dict(sct.lds.arrays(), spring_constant=sct.lds.spring_constant * 900))
    with pytest.raises(ValueError, match='peak acceleration in dimension .* absolute bound'):
        plausibility.check_rollout(replace(sct, lds=lds, forcing=None), space='joint')


def test_the_absolute_bounds_follow_the_space_per_dimension_and_time_scale(trained):
    cart = Model(fit_dmp('sct', cartesian_demos()[0]), Space.CARTESIAN, ('x', 'y', 'z'))
    fast = replace(cart, dmp=cart.dmp.with_tau(cart.dmp.tau / 6.0))  # ~2.7 m/s
    with pytest.raises(ValueError, match=r'peak speed in dimension \d is .* m/s, beyond the '
                                         r'absolute bound of 2 m/s'):
        plausibility.check_model(fast)
    # The same movement played 4 times slower (tau x 4) is within the bounds.
    assert plausibility.check_model(fast, time_scale=4.0)['peak_speed'] < 1.0
    # A user who knows the robot raises the bounds, per axis.
    raised = plausibility.MotionLimits(speed=(5.0, 5.0, 5.0), acceleration=200.0,
                                       displacement=2.0, unit='m')
    assert plausibility.check_model(fast, raised)['peak_speed'] > 2.0
    with pytest.raises(ValueError, match='3 values for a model of 7 dimensions'):
        plausibility.check_model(trained, raised)
    assert plausibility.default_limits(Space.JOINT).unit == 'rad'


@pytest.mark.parametrize('speed,acceleration', [(0.0, 1.0), ([1.0, -1.0], 1.0),
                                                (1.0, math.nan)])
def test_motion_limits_must_be_positive(speed, acceleration):
    with pytest.raises(ValueError, match='motion limit'):
        plausibility.MotionLimits(speed, acceleration, 1.0)


def test_the_docs_document_the_movement_checks():
    text = MODEL_FILES_DOC.read_text(encoding='utf-8')
    for name in ('SELF_SPEED_MULTIPLE', 'SELF_ACCELERATION_MULTIPLE', 'RECORD_AGREEMENT',
                 'MAX_JSON_CONTAINERS', 'MAX_JSON_VALUES', 'MAX_NAME_CHARS'):
        assert f'`{name}` = {getattr(plausibility, name):g}' in text, name
    for space, limits in plausibility.DEFAULT_LIMITS.items():
        row = (f'| {space} | {limits.speed:.4g} {limits.unit}/s | {limits.acceleration:.4g} '
               f'{limits.unit}/s^2 | {limits.displacement:.4g} {limits.unit} |')
        assert row in text, row
    assert re.search(r'check_model\(model', text)
