"""Tick schedule (late ticks on the grid, statistics) and setpoint limits, without ROS."""
import numpy as np
import pytest

from dmp_glde_ros.core.execution import LimitAction, Limits, SetpointLimits, TickSchedule

MS = 1_000_000


def test_on_time_late_and_early_ticks():
    s = TickSchedule(10 * MS)
    s.start(0)
    assert s.due(10 * MS + 300_000) == 1          # jitter: one step
    assert s.due(20 * MS - 400_000) == 1          # a little early: still the next step
    assert s.due(47 * MS) == 3                    # late by 1.7 periods: catch up on the grid
    assert s.due(48 * MS) == 0                    # nothing due yet (an early tick)
    assert s.due(60 * MS) == 1
    stats = s.stats()
    assert (stats['steps'], stats['late_ticks'], stats['early_ticks']) == (6, 1, 1)
    assert stats['ticks'] == 5
    assert stats['tick_error_p99_us'] <= 5000.0


def test_schedule_statistics_of_a_regular_clock():
    s = TickSchedule(2 * MS)
    s.start(5 * MS)
    for n in range(1, 501):
        assert s.due(5 * MS + n * 2 * MS + (n % 3) * 10_000) == 1
    stats = s.stats()
    assert stats['delivered'] == 1.0 and stats['late_ticks'] == 0
    assert stats['achieved_rate_hz'] == pytest.approx(500.0, rel=1e-3)
    assert stats['tick_error_p50_us'] == pytest.approx(10.0)
    with pytest.raises(ValueError, match='period'):
        TickSchedule(0)


def test_limits_from_parameter_lists():
    lim = Limits.from_lists([-1.0], [1.0, 2.0], [], 2, 'stop')
    np.testing.assert_array_equal(lim.position_min, [-1.0, -1.0])
    assert lim.velocity_max is None and lim.action is LimitAction.STOP
    assert not Limits.from_lists([], [], [], 3, 'clamp').active
    for args, word in ((([0.0] * 3, [], [], 2, 'clamp'), 'position_min has 3'),
                       (([2.0], [1.0], [], 1, 'clamp'), 'exceeds'),
                       (([], [], [0.0], 1, 'clamp'), 'velocity_max'),
                       (([], [], [], 1, 'explode'), 'limit_action')):
        with pytest.raises(ValueError, match=word):
            Limits.from_lists(*args)


def test_clamp_and_stop():
    names = ('a', 'b')
    clamp = SetpointLimits(Limits.from_lists([-1.0], [1.0], [0.5], 2, 'clamp'), 2, names)
    y, yd, problem = clamp.check(np.array([1.5, 0.0]), np.array([0.1, -0.9]))
    np.testing.assert_array_equal(y, [1.0, 0.0])
    np.testing.assert_array_equal(yd, [0.1, -0.5])
    assert 'a position 1.5' in problem and 'b velocity -0.9' in problem
    inside = np.array([0.2, 0.3])
    y, yd, problem = clamp.check(inside, inside)
    assert problem is None and y is inside
    stop = SetpointLimits(Limits.from_lists([-1.0], [1.0], [], 2, 'stop'), 2, names)
    y, _, problem = stop.check(np.array([0.0, -2.0]), np.zeros(2))
    assert 'b position -2' in problem
    np.testing.assert_array_equal(y, [0.0, -2.0])
    plan = np.zeros((5, 2))
    plan[3, 1] = 3.0
    _, _, problem = stop.check_plan(plan, np.zeros((5, 2)))
    assert problem.startswith('planned point 3')
