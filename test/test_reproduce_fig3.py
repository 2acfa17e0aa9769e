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
``dmp-glde reproduce fig3``: the paper's Experiment 1 meets its reference checks.

The run (3 datasets x 12 trajectories x 3 formulations x coupled/decoupled, ~6 s) prints one
check per line against the paper's numbers (`fig3.check_targets`); none may be a MISS.
"""
from __future__ import annotations

from dmp_glde_ros.cli import main


def test_reproduce_fig3_meets_every_reference_check(datasets_dir, capsys):
    assert main(['reproduce', 'fig3', '--datasets', str(datasets_dir)]) == 0
    out = capsys.readouterr().out.splitlines()
    checks = [line for line in out if line.startswith(('ok  ', 'MISS'))]
    assert len(checks) >= 10, '\n'.join(out)
    missed = [line for line in checks if line.startswith('MISS')]
    assert not missed, '\n'.join(missed)
    assert any('lowest cost after on' in line for line in checks)
