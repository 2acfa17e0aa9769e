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
Issue 13's "Must show" on the recording corpus (bags/make_recording_corpus.py).

The corpus is generated into a temporary folder once per module (< 1 s) and every check
goes through the ``dmp-glde`` command (``segments --json``, ``fit``, ``evaluate --json``),
whose options and JSON keys are stable while the package is restructured.
Tolerances are the issue's: boundaries within 2 sample periods, a model fitted from a bag
within 5 % (or 0.2 mm / 0.2 mrad) of the model fitted to the same samples as an array.
"""
from __future__ import annotations

import importlib.util
import json
from pathlib import Path
import re
import shutil
import subprocess
import sys
from typing import Any, Dict, List, Optional

from harness.data import write_pose_bag
import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
GENERATOR = REPO / 'bags' / 'make_recording_corpus.py'
MAX_BAG_BYTES = 300 * 1024
RMSE_REL, RMSE_ABS = 0.05, 2e-4
CLEAN = ('fast_reach_pose', 'slow_reach_joints', 'jittered_pose', 'sim_time_pose', 'tf_chain',
         'tf_chain_db3')
SEGMENTED = CLEAN + ('gaps_joints',)
JUMPS = ('loop_replay_joints', 'sim_clock_reset_pose')


def _load_generator():
    spec = importlib.util.spec_from_file_location('make_recording_corpus', GENERATOR)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope='module')
def corpus(tmp_path_factory) -> Dict[str, Any]:
    """Generate the corpus once: ``{'dir': Path, 'entries': {name: manifest entry}}``."""
    out = tmp_path_factory.mktemp('corpus') / 'corpus'
    manifest = _load_generator().generate(out)
    return {'dir': out, 'entries': {e['name']: e for e in manifest['recordings']}}


def _command() -> List[str]:
    script = Path(sys.executable).parent / 'dmp-glde'
    if script.exists():
        return [str(script)]
    return [sys.executable, '-m', 'dmp_glde_ros.cli']


def dmp_glde(*args: str) -> subprocess.CompletedProcess:
    """Run ``dmp-glde ARGS`` and return the finished process (text output)."""
    return subprocess.run(_command() + [str(a) for a in args], capture_output=True, text=True,
                          timeout=300)


def segments(corpus, name: str, *extra: str) -> subprocess.CompletedProcess:
    """``dmp-glde segments BAG --json`` with the recording's own topic options."""
    e = corpus['entries'][name]
    return dmp_glde('segments', corpus['dir'] / e['bag'], '--json', *e['cli_args'], *extra)


def rows_of(proc: subprocess.CompletedProcess) -> List[Dict[str, Any]]:
    """Return the demonstrations of ``segments --json`` (a list, or a dict's 'segments')."""
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    return out['segments'] if isinstance(out, dict) else out


def gaps_of(proc: subprocess.CompletedProcess) -> Optional[List[Dict[str, Any]]]:
    """Return the gaps ``segments --json`` reports, or None when it reports none at all."""
    out = json.loads(proc.stdout)
    return out.get('gaps') if isinstance(out, dict) else None


def assert_boundaries(found, truth, period: float, what: str = '') -> None:
    """Check the count, and every start and end within 2 sample periods of the truth."""
    got = [(r['start_time'], r['end_time']) for r in found]
    want = [(s['start_time'], s['end_time']) for s in truth]
    assert len(got) == len(want), f'{what}: found {got}, truth {want}'
    for (a, b), (ta, tb) in zip(got, want):
        assert abs(a - ta) <= 2 * period and abs(b - tb) <= 2 * period, (
            f'{what}: found {got}, truth {want}, tolerance {2 * period:.4g} s')


# ------------------------------------------------------------------ the corpus itself
def test_corpus_is_deterministic_small_and_complete(corpus, tmp_path):
    again = _load_generator().generate(tmp_path / 'again')
    entries = corpus['entries']
    assert [e['name'] for e in again['recordings']] == list(entries)
    for e in again['recordings']:
        first = entries[e['name']]
        assert {k: v for k, v in e.items() if k != 'size_bytes'} == {
            k: v for k, v in first.items() if k != 'size_bytes'}
        a = np.load(corpus['dir'] / e['samples'])
        b = np.load(tmp_path / 'again' / e['samples'])
        for key in a.files:
            np.testing.assert_array_equal(a[key], b[key])
        assert e['size_bytes'] < MAX_BAG_BYTES, e['name']
    fast, slow = entries['fast_reach_pose'], entries['slow_reach_joints']
    assert fast['segments'][0]['duration'] <= 0.3 and fast['rate_hz'] >= 400
    assert slow['segments'][0]['duration'] >= 3.0 and slow['rate_hz'] == 1000
    assert len(slow['joint_names']) == 7
    assert entries['jittered_pose']['n_out_of_order_in_bag'] > 0
    gaps = entries['gaps_joints']['gaps']
    assert any(g['inside_demonstration'] for g in gaps)
    assert any(not g['inside_demonstration'] for g in gaps)
    assert entries['loop_replay_joints']['time_jumps'][0]['jump'] < 0
    assert entries['sim_clock_reset_pose']['time_jumps'][0]['kind'] == 'clock reset'
    storages = {e['storage'] for e in entries.values()}
    assert storages == {'sqlite3', 'mcap'}
    for name in CLEAN:
        e = entries[name]
        assert len(e['references']) == len(e['segments'])
        samples = np.load(corpus['dir'] / e['samples'])
        assert samples['times'].size == samples['positions'].shape[0]


# ------------------------------------------------------------------ segmentation
@pytest.mark.parametrize('name', [
    'fast_reach_pose',
    'slow_reach_joints',
    'jittered_pose',
    'sim_time_pose',
    'tf_chain',
    'tf_chain_db3',
])
def test_segment_boundaries(corpus, name):
    e = corpus['entries'][name]
    assert_boundaries(rows_of(segments(corpus, name)), e['segments'], e['period_s'], name)


@pytest.mark.parametrize('name', [
    'fast_reach_pose',
    'slow_reach_joints',
])
def test_native_rate_by_default(corpus, name):
    e = corpus['entries'][name]
    for row, truth in zip(rows_of(segments(corpus, name)), e['segments']):
        expected = truth['duration'] / e['period_s'] + 1
        assert abs(row['n_samples'] - expected) <= 2 + 0.03 * expected, (row, expected)


def test_gaps_split_not_bridged(corpus):
    e = corpus['entries']['gaps_joints']
    found = rows_of(segments(corpus, 'gaps_joints'))
    for r in found:
        for g in e['gaps']:
            assert not (r['start_time'] < g['start_time'] and r['end_time'] > g['end_time']), (
                f'segment {r["start_time"]}-{r["end_time"]} s spans the gap {g}')
    # The two complete reaches are found; pieces of the reach cut by a gap may be listed
    # after them but never as one stitched demonstration.
    cut = e['cut_segments'][0]
    complete = [r for r in found if r['end_time'] <= cut['start_time'] - 2 * e['period_s']]
    assert_boundaries(complete, e['segments'], e['period_s'], 'gaps_joints')
    assert len(found) <= len(e['segments']) + 2


def test_gaps_reported(corpus):
    e = corpus['entries']['gaps_joints']
    gaps = gaps_of(segments(corpus, 'gaps_joints'))
    assert gaps is not None and len(gaps) == len(e['gaps'])
    for got, want in zip(gaps, e['gaps']):
        assert abs(got['start_time'] - want['start_time']) <= 2 * e['period_s']
        assert abs(got['end_time'] - want['end_time']) <= 2 * e['period_s']


def _numbers(text: str) -> List[float]:
    return [float(x) for x in re.findall(r'-?\d+(?:\.\d+)?(?:e-?\d+)?', text)]


@pytest.mark.parametrize('name', [
    'loop_replay_joints',
    'sim_clock_reset_pose',
])
def test_time_jump_split_or_refused(corpus, name):
    e = corpus['entries'][name]
    jump = e['time_jumps'][0]
    proc = segments(corpus, name)
    if proc.returncode != 0:
        message = proc.stderr.strip()
        assert '\n' not in message and proc.returncode == 2, message
        assert 'time' in message and 'back' in message, message
        near = [x for x in _numbers(message)
                if min(abs(x - jump['before']), abs(x - jump['receive_time'])) <= 0.05]
        assert near, f'the refusal does not name the time of the jump {jump}: {message}'
        return
    found = rows_of(proc)
    assert len(found) == len(e['segments']), found
    for r, s in zip(found, e['segments']):
        assert abs(r['duration'] - s['duration']) <= 2 * e['period_s'], (r, s)


# ------------------------------------------------------------------ TF
def _read_tf(corpus, name):
    from dmp_glde_ros.io.bags import read_streams

    e = corpus['entries'][name]
    return e, read_streams(corpus['dir'] / e['bag'], '/tf', parent_frame=e['parent_frame'],
                           child_frame=e['child_frame'])[0]


@pytest.mark.parametrize('name', [
    'tf_chain',
    'tf_chain_db3',
])
def test_tf_static_honoured_anywhere(corpus, name):
    e, stream = _read_tf(corpus, name)
    truth = np.load(corpus['dir'] / e['samples'])
    assert stream.times.size >= truth['times'].size
    assert stream.times.min() <= 2 * e['period_s']


@pytest.mark.parametrize('name', [
    'tf_chain',
    'tf_chain_db3',
])
def test_tf_interpolated_at_moving_stamps(corpus, name):
    e, stream = _read_tf(corpus, name)
    truth = np.load(corpus['dir'] / e['samples'])
    order = np.argsort(stream.times, kind='stable')
    times = stream.times[order] - stream.times.min()
    np.testing.assert_allclose(times, truth['times'] - truth['times'][0], atol=1e-6)
    np.testing.assert_allclose(stream.positions[order], truth['positions'], atol=1e-6)
    dots = np.abs(np.sum(stream.orientations[order] * truth['orientations'], axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-9)


# ------------------------------------------------------------------ bag model vs array model
def _rmse(model: Path, reference: Path) -> float:
    proc = dmp_glde('evaluate', model, reference, '--json')
    assert proc.returncode == 0, proc.stderr
    return float(json.loads(proc.stdout)['position_rmse'])


FIT_CASES = [
    ('fast_reach_pose', 0),
    ('slow_reach_joints', 0),
    ('jittered_pose', 0),
    ('jittered_pose', 1),
    ('sim_time_pose', 0),
    ('tf_chain', 0),
    ('tf_chain_db3', 0),
]


@pytest.mark.parametrize('name,k', FIT_CASES)
def test_fit_from_bag_matches_fit_from_array(corpus, tmp_path, name, k):
    e = corpus['entries'][name]
    reference = corpus['dir'] / e['references'][k]
    array_model, bag_model = tmp_path / 'array.json', tmp_path / 'bag.json'
    proc = dmp_glde('fit', reference, '--out', array_model)
    assert proc.returncode == 0, proc.stderr
    select = ['--segment', str(k)] if len(e['segments']) > 1 else []
    proc = dmp_glde('fit', corpus['dir'] / e['bag'], *e['cli_args'], *select, '--out',
                    bag_model)
    assert proc.returncode == 0, proc.stderr
    from_array, from_bag = _rmse(array_model, reference), _rmse(bag_model, reference)
    allowed = max(RMSE_REL * from_array, RMSE_ABS)
    assert abs(from_bag - from_array) <= allowed, (
        f'{name}[{k}]: RMSE from the bag {from_bag:.6g}, from the array {from_array:.6g}')


# ------------------------------------------------------------------ filtering
FILTER_CASES = [
    'fast_reach_pose',
    'slow_reach_joints',
    'jittered_pose',
    'sim_time_pose',
    'tf_chain',
    'tf_chain_db3',
]


@pytest.mark.parametrize('name', FILTER_CASES)
def test_filter_keeps_timing(corpus, name):
    e = corpus['entries'][name]
    filtered = rows_of(segments(corpus, name))
    raw = rows_of(segments(corpus, name, '--cutoff-hz', '0'))
    assert len(filtered) == len(raw)
    for f, r in zip(filtered, raw):
        assert abs(f['start_time'] - r['start_time']) <= 2 * e['period_s'], (f, r)
        assert abs(f['end_time'] - r['end_time']) <= 2 * e['period_s'], (f, r)
        assert abs(f['duration'] - r['duration']) <= 0.03 * r['duration'], (f, r)


@pytest.mark.parametrize('name', CLEAN)
def test_auto_cutoff_leaves_clean_recordings_unfiltered(corpus, name):
    e = corpus['entries'][name]
    proc = dmp_glde('segments', corpus['dir'] / e['bag'], *e['cli_args'])
    assert proc.returncode == 0, proc.stderr
    lines = [line for line in proc.stdout.splitlines() if 'cleaning:' in line]
    assert lines and all('low-pass auto (off)' in line for line in lines), proc.stdout


def _fit_rmse(*args: str) -> float:
    proc = dmp_glde('fit', *args)
    assert proc.returncode == 0, proc.stderr
    return float(re.search(r'position RMSE ([0-9.eE+-]+)', proc.stdout).group(1))


def test_auto_cutoff_restores_the_fit_on_the_noisy_sample_bag(tmp_path):
    """The sample bag's 2e-4 rad noise: the old 10 Hz filter fitted 0.51 mrad, none 6.6."""
    bag = REPO / 'bags' / 'joint_demos'
    auto = _fit_rmse(bag, '--segment', '0', '--out', tmp_path / 'auto.json')
    off = _fit_rmse(bag, '--segment', '0', '--cutoff-hz', '0', '--out', tmp_path / 'off.json')
    assert auto <= 0.9e-3, auto
    assert off > 3e-3, off  # what the unfiltered default gave
    # The model records the cutoff chosen (Hz, 0: none) and the option asked for (-1: auto).
    for name, option in (('auto.json', -1.0), ('off.json', 0.0)):
        training = json.loads((tmp_path / name).read_text())['training']
        (demo,) = training['demonstrations']
        assert training['cleaning']['cutoff_hz'] == option
        assert training['cleaning']['cutoffs_hz'] == [demo['cutoff_hz']]
        assert (1.0 <= demo['cutoff_hz'] <= 20.0) if option else demo['cutoff_hz'] == 0.0
        assert (demo['segment'], demo['topic']) == (0, '/joint_states')


def test_auto_cutoff_does_not_smear_a_fast_noisy_reach(corpus, tmp_path):
    """The real 0.24 s reach at 411 Hz with 0.1 mm noise: filtered, boundaries kept."""
    e = corpus['entries']['fast_reach_pose']
    samples = np.load(corpus['dir'] / e['samples'])
    noise = np.random.default_rng(5).normal(0.0, 1e-4, samples['positions'].shape)
    noisy = samples['positions'] + noise
    bag = write_pose_bag(tmp_path / 'noisy', samples['times'], noisy, samples['orientations'],
                         rest=0.0)
    text = dmp_glde('segments', bag)
    assert text.returncode == 0, text.stderr
    cutoff = float(re.search(r'low-pass auto \(([0-9.]+) Hz\)', text.stdout).group(1))
    assert 10.0 <= cutoff <= 0.4 * 0.5 / e['period_s'], text.stdout
    (row,) = rows_of(dmp_glde('segments', bag, '--json'))
    (truth,) = e['segments']
    assert abs(row['duration'] - truth['duration']) <= 0.03 * truth['duration'], (row, truth)
    assert abs(row['start_time'] - truth['start_time']) <= 2 * e['period_s'], (row, truth)
    reference = corpus['dir'] / e['references'][0]
    proc = dmp_glde('fit', bag, '--out', tmp_path / 'noisy.json')
    assert proc.returncode == 0, proc.stderr
    proc = dmp_glde('fit', reference, '--out', tmp_path / 'clean.json')
    assert proc.returncode == 0, proc.stderr
    from_noisy = _rmse(tmp_path / 'noisy.json', reference)
    from_clean = _rmse(tmp_path / 'clean.json', reference)
    print(f'fast reach + 0.1 mm noise: cutoff {cutoff:g} Hz, duration {row["duration"]:.4f} s '
          f'(truth {truth["duration"]:.4f}), RMSE vs the clean samples {from_noisy * 1e3:.2f} '
          f'mm (model of the clean samples {from_clean * 1e3:.2f} mm)')
    assert from_noisy <= from_clean + 5e-3, (from_noisy, from_clean)


# ------------------------------------------------------------------ options and bad input
def test_segment_default_agrees_with_help(corpus, tmp_path):
    e = corpus['entries']['jittered_pose']
    helptext = dmp_glde('fit', '--help').stdout
    proc = dmp_glde('fit', corpus['dir'] / e['bag'], *e['cli_args'], '--out',
                    tmp_path / 'm.json')
    says_all = 'default: all' in ' '.join(helptext.split())
    assert says_all == (proc.returncode == 0), proc.stderr


def test_bad_input_on_corpus_bags(corpus, tmp_path):
    e = corpus['entries']['sim_time_pose']
    bag = corpus['dir'] / e['bag']
    proc = dmp_glde('segments', bag, '--topic', '/nope')
    assert proc.returncode == 2 and '/clock (rosgraph_msgs/msg/Clock)' in proc.stderr
    proc = dmp_glde('segments', bag, '--topic', '/clock')
    assert proc.returncode == 2 and 'cannot be a demonstration' in proc.stderr
    damaged = tmp_path / 'damaged'
    shutil.copytree(bag, damaged)
    storage = next(damaged.glob('*.mcap'))
    with open(storage, 'r+b') as f:
        f.truncate(storage.stat().st_size // 2)
    model = tmp_path / 'm.json'
    proc = dmp_glde('fit', damaged, *e['cli_args'], '--out', model)
    message = proc.stderr.strip()
    assert proc.returncode == 2 and '\n' not in message, message
    assert re.search('truncated|corrupted', message), message
    assert not model.exists() and not list(tmp_path.glob('m.json*'))
