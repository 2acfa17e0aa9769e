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

"""The README's table of `dmp-glde fit` against the trainer defaults is the code's."""
from __future__ import annotations

from pathlib import Path
import re

from dmp_glde_ros.cli.fit_evaluate import defaults_table
from dmp_glde_ros.io.training_job import TrainingConfig

README = Path(__file__).resolve().parents[2] / 'README.md'


def _rows(table: str):
    return [[c.strip() for c in line.strip('|').split(' | ')]
            for line in table.strip().splitlines()[2:]]


def test_readme_defaults_table_is_generated_from_the_code():
    found = re.search(r'<!-- fit vs trainer defaults -->\n(.*?)<!-- end of fit vs trainer '
                      r'defaults -->', README.read_text(encoding='utf-8'), re.S)
    assert found, 'README.md has no fit vs trainer defaults table'
    assert found.group(1) == defaults_table(), (
        f'README.md: the defaults table is stale; replace it with:\n{defaults_table()}')


def test_every_difference_has_a_reason_and_every_same_is_same():
    rows = _rows(defaults_table())
    assert len(rows) >= 10
    for setting, cli, trainer, why in rows:
        if cli == trainer:
            assert why.startswith('same'), (setting, cli, trainer, why)
        else:
            assert not why.startswith('same') and len(why) > 20, (setting, cli, trainer, why)
    by_setting = {r[0].split(' (')[0]: r for r in rows}
    config = TrainingConfig(bag_paths=(), model_path='m.json')
    assert by_setting['LDS optimization'][1:3] == [
        'off', 'on' if config.optimize_lds else 'off']
    assert by_setting['resampling step'][1] == by_setting['resampling step'][2]
    assert by_setting['low-pass cutoff'][1] == 'auto'
