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

"""The demo's graph (what ``bash .ci/demo`` runs): trained, played on mock_robot, summarized."""
from __future__ import annotations

import json

from dmp_glde_ros.nodes.demo import DemoSettings, run_demo
import numpy as np


def test_demo_plays_the_movement_on_the_mock_robot_from_its_own_state(tmp_path):
    offset = 0.05
    summary = run_demo(DemoSettings(out=str(tmp_path), start_offset=offset, plot=False))
    assert summary == json.loads((tmp_path / 'summary.json').read_text())
    assert summary['state'] == 'finished'
    robot_start = np.array(summary['robot_start'])
    model_start = np.array(summary['model_start'])
    # The robot stood away from the model's start, and the movement began where it stood.
    np.testing.assert_allclose(np.abs(robot_start - model_start), offset, atol=1e-9)
    assert summary['first_setpoint_to_robot_start'] < 0.02
    # Both the setpoints and the robot end at the goal moved half way.
    assert summary['final_error'] < 2e-3
    assert summary['robot_final_error'] < 5e-3
    assert summary['robot_states'] > 100
    # The robot trails the setpoints by its lag (< 0.1 rad); a stall of the process (the
    # executor reports its largest gap between ticks) adds at most the motion over it, at
    # the setpoints' peak speed (their largest step over one period).
    period = 1.0 / summary['rate_hz']
    stall_s = max(summary['largest_gap_ms'] * 1e-3 - period, 0.0)
    allowed = 0.1 + summary['max_step'] / period * stall_s
    assert 0.0 < summary['tracking_error_median'] <= summary['tracking_error_max'] < allowed
