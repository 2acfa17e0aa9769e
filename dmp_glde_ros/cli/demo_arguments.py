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
The command-line flags that fill a `DemoOptions`: ``add_demo_arguments``, ``demo_options``.

The flags' defaults are `DemoOptions`' own, so the command line, the trainer node and the
library agree on them.
"""
from __future__ import annotations

import argparse
from typing import Tuple

from dmp_glde_ros.io.demos import AUTO_CUTOFF_HZ, DemoOptions, NON_FINITE, TIME_BASES

_DEFAULTS = DemoOptions()


def _windows(text: str) -> Tuple[Tuple[float, float], ...]:
    out = []
    for part in text.split(','):
        try:
            start, end = (float(x) for x in part.split(':'))
        except ValueError:
            raise argparse.ArgumentTypeError(
                f'window {part!r} is not START:END in seconds') from None
        out.append((start, end))
    return tuple(out)


def cutoff_argument(text: str) -> float:
    """Parse ``--cutoff-hz``: ``auto`` (`AUTO_CUTOFF_HZ`), 0 (no filter) or a cutoff, Hz."""
    if text.strip().lower() == 'auto':
        return AUTO_CUTOFF_HZ
    try:
        value = float(text)
    except ValueError:
        value = float('nan')
    if not value >= 0.0:
        raise argparse.ArgumentTypeError(f"--cutoff-hz must be 'auto', 0 (no filter) or a "
                                         f'cutoff in Hz, got {text!r}')
    return value


def _names(text: str) -> Tuple[str, ...]:
    return tuple(x.strip() for x in text.split(',') if x.strip())


def add_demo_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options that select and clean demonstrations read from a bag."""
    g = parser.add_argument_group('bag input', 'used when a demonstration path is a rosbag2 '
                                  'bag (directory, .db3 or .mcap)')
    g.add_argument('--topic', default=_DEFAULTS.topic, help='demonstration topic: '
                   'sensor_msgs/JointState, geometry_msgs/PoseStamped, tf2_msgs/TFMessage '
                   '(/tf) or trajectory_msgs/JointTrajectory (default: the only such topic)')
    g.add_argument('--joint-names', type=_names, default=_DEFAULTS.joint_names,
                   metavar='A,B,C', help='joints to use, in this order (default: every joint, '
                   'in the '
                   'order of the first message)')
    g.add_argument('--parent-frame', metavar='P', default=_DEFAULTS.parent_frame,
                   help='TF: frame the pose is expressed in')
    g.add_argument('--child-frame', metavar='C', default=_DEFAULTS.child_frame,
                   help='TF: frame whose pose is demonstrated')
    g.add_argument('--segment', type=int, metavar='N', help='use demonstration N (0-based, '
                   'in the order `dmp-glde segments` lists them); required when the bag holds '
                   'several')
    g.add_argument('--time-base', choices=TIME_BASES, default=_DEFAULTS.time_base,
                   help='header stamps (receive time where they are zero) or bag receive '
                   'time (default: %(default)s)')
    g.add_argument('--dt', type=float, default=_DEFAULTS.dt,
                   help="resampling step, s (default: 0, the topic's native rate: the period "
                   "of its sensor's clock fitted to the stamps)")
    g.add_argument('--cutoff-hz', type=cutoff_argument, default=_DEFAULTS.cutoff_hz,
                   metavar='HZ|auto',
                   help='low-pass cutoff (Butterworth 3rd order, zero-phase), Hz; 0: no '
                   'filtering, the samples as recorded (default: auto, chosen per piece from '
                   'its spectrum, none for a noise-free recording)')
    g.add_argument('--max-gap', type=float, default=_DEFAULTS.max_gap,
                   help='a step between stamps longer than this splits the recording, s '
                   '(default: 0, max(5 median periods, 50 ms))')
    g.add_argument('--non-finite', choices=NON_FINITE, default=_DEFAULTS.non_finite,
                   help='drop NaN/inf samples (and report them) or refuse the bag')
    g.add_argument('--rest-speed', type=float, default=_DEFAULTS.rest_speed,
                   help='speed below which the demonstrator is at rest, rad/s or m/s '
                   '(default: 5%% of the peak speed, at least 3 times the noise at rest)')
    g.add_argument('--rest-speed-floor', type=float, default=_DEFAULTS.rest_speed_floor,
                   help='the automatic rest threshold is never below this, rad/s or m/s: a '
                   'recording that never moves faster holds no demonstration (default: '
                   '%(default)s; 0: no floor)')
    g.add_argument('--min-rest', type=float, default=_DEFAULTS.min_rest,
                   help='shortest rest that separates two demonstrations, s (default: '
                   '%(default)s)')
    g.add_argument('--min-duration', type=float, default=_DEFAULTS.min_duration,
                   help='ignore movements shorter than this, s (default: %(default)s)')
    g.add_argument('--windows', type=_windows, default=_DEFAULTS.windows, metavar='T0:T1,...',
                   help='explicit demonstration windows, s from the first sample, instead of '
                   'rest detection')
    g.add_argument('--no-trim', dest='trim', action='store_false',
                   help='keep the rest at both ends')


def demo_options(args: argparse.Namespace) -> DemoOptions:
    """
    Return the `DemoOptions` that the flags of `add_demo_arguments` in ``args`` describe.

    Raises
    ------
    ValueError
        As `DemoOptions` does, naming the field.

    """
    segments = () if args.segment is None else (args.segment,)
    return DemoOptions(topic=args.topic, joint_names=args.joint_names,
                       parent_frame=args.parent_frame, child_frame=args.child_frame,
                       time_base=args.time_base, dt=args.dt, cutoff_hz=args.cutoff_hz,
                       max_gap=args.max_gap, non_finite=args.non_finite,
                       rest_speed=args.rest_speed, rest_speed_floor=args.rest_speed_floor,
                       min_rest=args.min_rest, min_duration=args.min_duration,
                       windows=args.windows, trim=args.trim, segments=segments)
