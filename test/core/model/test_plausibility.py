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


"""Model plausibility: hostile models refused with one sentence, our own models accepted."""
from dataclasses import replace
import json
import pathlib
import re

from dmp_glde_ros.core.demonstrations.trajectory import Trajectory
from dmp_glde_ros.core.learning.fitting import fit_dmp
from dmp_glde_ros.core.model import model as model_io, plausibility
from dmp_glde_ros.core.model.forcing import ForcingTerm
from dmp_glde_ros.core.model.formulations import Formulation
from dmp_glde_ros.core.model.lds import LdsParameters
from dmp_glde_ros.core.model.model import Model, Space
import numpy as np
import pytest

MODEL_FILES_DOC = pathlib.Path(__file__).resolve().parents[3] / 'docs' / 'model_files.md'


def _demo(n_dims=3):
    t = np.linspace(0.0, 1.2, 121)
    s = t / t[-1]
    profile = 10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5
    start = np.linspace(-0.5, 0.4, n_dims)
    goal = start + np.linspace(0.8, -0.6, n_dims)
    return Trajectory.from_positions(t, start + profile[:, None] * (goal - start))


@pytest.fixture(scope='module')
def demo():
    return _demo()


@pytest.fixture(scope='module')
def model(demo):
    dmp = fit_dmp(Formulation.SCT, demo)
    return Model(dmp, Space.JOINT, ('a', 'b', 'c'),
                 training={plausibility.PEAKS_KEY: plausibility.demonstration_peaks([demo])})


def _text(model, mutate):
    data = model_io.model_to_dict(model)
    mutate(data)
    return json.dumps(data)


def _one_sentence(message):
    assert '\n' not in message and message.count('. ') == 0, message


@pytest.mark.parametrize('mutate,field', [
    (lambda d: d.update(tau=1e6), "'tau'"),
    (lambda d: d.update(tau=1e4), "'tau'"),
    (lambda d: d.update(tau=1e-6), "'tau'"),
    (lambda d: d['lds'].update(spring_constant=[1e12] * 3), "'lds.spring_constant'"),
    (lambda d: d['forcing']['weights'][0].__setitem__(0, 1e300), "'forcing.weights'"),
    (lambda d: d.update(goal=[1e9, 0.0, 0.0]), "'goal'"),
    (lambda d: d['lds'].update(goal_rate=[1e6] * 3), "'lds.goal_rate'"),
    (lambda d: d['forcing'].update(widths=[1e-9] * len(d['forcing']['widths'])),
     "'forcing.widths'"),
])
def test_hostile_numbers_are_refused_naming_the_field(model, mutate, field):
    with pytest.raises(ValueError, match=re.escape(field)) as info:
        model_io.loads(_text(model, mutate))
    _one_sentence(str(info.value))
    assert 'implausible' in str(info.value)


@pytest.mark.parametrize('text,what', [
    ('[' * 10_000 + ']' * 10_000, 'nests'),
    ('{"a":' * 10_000 + '1' + '}' * 10_000, 'nests'),
    ('{"format": "dmp_glde_ros/model", "tau": NaN}', 'non-finite'),
    ('{"format": "dmp_glde_ros/model", "tau": 1e400}', 'float range'),
    ('{"tau": ' + '9' * 5000 + '}', 'float range'),
])
def test_parsing_limits(text, what):
    with pytest.raises(ValueError, match=what) as info:
        model_io.loads(text)
    _one_sentence(str(info.value))


def test_a_100_mb_string_is_refused_by_size():
    with pytest.raises(ValueError, match='too large') as info:
        model_io.loads('"' + 'x' * 100_000_000 + '"')
    _one_sentence(str(info.value))


def test_depth_ignores_brackets_inside_strings(model):
    data = model_io.model_to_dict(model)
    data['frame_id'] = '[' * 200
    data['training'] = {'note': '[' * 1000}
    loaded = model_io.loads(json.dumps(data))
    assert loaded.frame_id == '[' * 200 and loaded.training['note'] == '[' * 1000
    assert model_io.json_depth('{"a": [[1], "]]]]"]}') == 3


def test_our_model_passes_every_check(model, demo):
    loaded = model_io.loads(model_io.dumps(model))
    ratios = plausibility.check_rollout(loaded.dmp, loaded.training[plausibility.PEAKS_KEY])
    assert 0.5 < ratios['speed_ratio'] < plausibility.SPEED_MULTIPLE
    assert ratios['acceleration_ratio'] < plausibility.ACCELERATION_MULTIPLE
    assert plausibility.check_execution(loaded.dmp, 0.002) == 600


def test_weights_within_bounds_but_far_beyond_the_demonstration_are_refused(model):
    dmp = model.dmp
    forcing = ForcingTerm(dmp.forcing.basis, dmp.forcing.weights * 100.0)
    loud = dmp.with_forcing(forcing)
    plausibility.check_bounds(loud)  # the bounds on its numbers alone let it through
    with pytest.raises(ValueError, match='peak speed in dimension .* absolute bound'):
        plausibility.check_rollout(loud)  # no record: its movement is refused all the same
    peaks = model.training[plausibility.PEAKS_KEY]
    with pytest.raises(ValueError, match='peak (speed|acceleration) in dimension') as info:
        plausibility.check_rollout(loud, peaks)
    _one_sentence(str(info.value))
    with pytest.raises(ValueError, match='times the demonstrated'):
        plausibility.check_rollout(loud, peaks, limits=plausibility.NO_LIMITS)


def test_a_stiff_spring_is_refused_by_the_rollout(model):
    dmp = model.dmp
    lds = LdsParameters(**dict(dmp.lds.arrays(), spring_constant=dmp.lds.spring_constant * 900,
                               damping=dmp.lds.damping))
    stiff = replace(dmp, lds=lds, forcing=None)
    with pytest.raises(ValueError, match='acceleration'):
        plausibility.check_rollout(stiff, model.training[plausibility.PEAKS_KEY])


@pytest.mark.parametrize('peaks', [{'speed': [1.0]}, {'speed': [1, 2, 3], 'acceleration': 'x'},
                                   [1, 2], {'speed': [1, 2, -3], 'acceleration': [1, 2, 3]}])
def test_a_malformed_peaks_record_is_refused(model, peaks):
    with pytest.raises(ValueError, match=plausibility.PEAKS_KEY):
        plausibility.check_rollout(model.dmp, peaks)


def test_too_few_ticks_is_refused(model):
    with pytest.raises(ValueError, match='control periods') as info:
        plausibility.check_execution(model.dmp.with_tau(0.05), 0.01)
    _one_sentence(str(info.value))
    with pytest.raises(ValueError, match='period'):
        plausibility.check_execution(model.dmp, 0.0)


def test_the_docs_show_the_bounds_table():
    text = MODEL_FILES_DOC.read_text(encoding='utf-8')
    assert plausibility.bounds_table() in text
    for name in ('SPEED_MULTIPLE', 'ACCELERATION_MULTIPLE', 'MIN_TICKS_PER_MOVEMENT',
                 'MAX_MODEL_CHARS', 'MAX_JSON_DEPTH'):
        value = getattr(plausibility, name)
        assert f'`{name}` = {value:g}' in text, name
