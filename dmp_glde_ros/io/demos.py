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

"""Where the command line gets its demonstrations: dataset text files or rosbag2 recordings.

A bag (directory, ``.db3`` or ``.mcap``) is read with `dmp_glde_ros.io.bags`, cleaned and
segmented with `dmp_glde_ros.core.preprocessing`; a text file is one demonstration in the
datasets' format. `add_demo_arguments` adds the options that steer the bag path.
"""
from __future__ import annotations

import argparse
from dataclasses import dataclass, replace
import os
from typing import List, Optional, Tuple

from dmp_glde_ros.core.preprocessing import CleaningOptions, CleaningReport, clean
from dmp_glde_ros.core.segmentation import Segment, SegmentationOptions, find_segments, split
from dmp_glde_ros.core.trajectory import Trajectory

_DEFAULT_CLEANING = CleaningOptions()
_DEFAULT_SEGMENTATION = SegmentationOptions()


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


def add_demo_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options that select and clean demonstrations read from a bag."""
    g = parser.add_argument_group('bag input', 'used when a demonstration path is a rosbag2 '
                                  'bag (directory, .db3 or .mcap)')
    g.add_argument('--topic', help='demonstration topic: sensor_msgs/JointState, '
                   'geometry_msgs/PoseStamped, tf2_msgs/TFMessage (/tf) or '
                   'trajectory_msgs/JointTrajectory (default: the only such topic)')
    g.add_argument('--joint-names', type=lambda s: [x.strip() for x in s.split(',') if x.strip()],
                   metavar='A,B,C', help='joints to use, in this order (default: all, in the '
                   'order of the first message)')
    g.add_argument('--parent-frame', metavar='P', help='TF: frame the pose is expressed in')
    g.add_argument('--child-frame', metavar='C', help='TF: frame whose pose is demonstrated')
    g.add_argument('--segment', type=int, metavar='N', help='use only demonstration N '
                   '(0-based, in the order `dmp-glde segments` lists them; default: all)')
    g.add_argument('--time-base', choices=('header', 'receive'), default='header',
                   help='header stamps (receive time where they are zero) or bag receive '
                   'time (default: header)')
    g.add_argument('--dt', type=float, default=_DEFAULT_CLEANING.dt,
                   help='resampling step, s (default: %(default)s)')
    g.add_argument('--cutoff-hz', type=float, default=_DEFAULT_CLEANING.cutoff_hz,
                   help='low-pass cutoff (Butterworth 3rd order, zero-phase), Hz; 0 turns '
                   'filtering off (default: %(default)s)')
    g.add_argument('--non-finite', choices=('drop', 'reject'), default='drop',
                   help='drop NaN/inf samples (and report them) or refuse the bag')
    g.add_argument('--rest-speed', type=float, help='speed below which the demonstrator is '
                   'at rest, rad/s or m/s (default: 5%% of the peak speed)')
    g.add_argument('--min-rest', type=float, default=_DEFAULT_SEGMENTATION.min_rest,
                   help='shortest rest that separates two demonstrations, s (default: '
                   '%(default)s)')
    g.add_argument('--min-duration', type=float, default=_DEFAULT_SEGMENTATION.min_duration,
                   help='ignore movements shorter than this, s (default: %(default)s)')
    g.add_argument('--windows', type=_windows, metavar='T0:T1,...', help='explicit '
                   'demonstration windows, s from the first sample, instead of rest detection')
    g.add_argument('--no-trim', action='store_true', help='keep the rest at both ends')


@dataclass(frozen=True)
class BagDemonstrations:
    """What a bag yields: the cleaned recording(s), the segments found and the reports.

    ``recordings[k]`` is on the time axis of the topic's first sample (t = 0); each segment
    indexes into the recording of the same position in ``owners``.
    """

    topic: str
    msgtype: str
    recordings: Tuple[Trajectory, ...]
    reports: Tuple[CleaningReport, ...]
    segments: Tuple[Segment, ...]
    owners: Tuple[int, ...]
    time_base: str

    def trajectories(self) -> List[Trajectory]:
        """The segmented demonstrations, each with times starting at 0."""
        out = []
        for seg, k in zip(self.segments, self.owners):
            out.extend(t.with_times_from_zero() for t in split(self.recordings[k], [seg]))
        return out


def _get(args: argparse.Namespace, name: str, default=None):
    value = getattr(args, name, default)
    return default if value is None else value


def options_from_args(args: argparse.Namespace) -> Tuple[CleaningOptions, SegmentationOptions]:
    """Cleaning and segmentation options from parsed arguments (missing ones: defaults)."""
    cutoff = _get(args, 'cutoff_hz', _DEFAULT_CLEANING.cutoff_hz)
    cleaning = CleaningOptions(dt=_get(args, 'dt', _DEFAULT_CLEANING.dt),
                               cutoff_hz=None if cutoff == 0 else cutoff,
                               non_finite=_get(args, 'non_finite', 'drop'))
    segmentation = SegmentationOptions(
        rest_speed=getattr(args, 'rest_speed', None),
        min_rest=_get(args, 'min_rest', _DEFAULT_SEGMENTATION.min_rest),
        min_duration=_get(args, 'min_duration', _DEFAULT_SEGMENTATION.min_duration),
        windows=_get(args, 'windows', ()), trim=not getattr(args, 'no_trim', False))
    return cleaning, segmentation


def _pick_topic(path: str, topic: Optional[str]) -> str:
    from dmp_glde_ros.io.bags import SUPPORTED_TYPES, list_topics

    if topic:
        return topic
    topics = list_topics(path)
    candidates = sorted(t for t, m in topics.items()
                        if m in SUPPORTED_TYPES and t != '/tf_static')
    if len(candidates) == 1:
        return candidates[0]
    listing = ', '.join(f'{t} ({m})' for t, m in sorted(topics.items())) or 'none'
    raise ValueError(f'bag {path!r} needs --topic: {len(candidates)} demonstration topics '
                     f'found; topics present: {listing}')


def read_bag_demonstrations(path: str, args: argparse.Namespace) -> BagDemonstrations:
    """Read, clean and segment the demonstrations of a bag as ``args`` says.

    Raises
    ------
    ValueError
        For every problem with the bag or the options, with one sentence naming it.
    """
    from dmp_glde_ros.io.bags import JOINT_TRAJECTORY, read_streams

    cleaning, segmentation = options_from_args(args)
    topic = _pick_topic(path, getattr(args, 'topic', None))
    streams = read_streams(path, topic, joint_names=getattr(args, 'joint_names', None),
                           parent_frame=getattr(args, 'parent_frame', None),
                           child_frame=getattr(args, 'child_frame', None),
                           time_base=_get(args, 'time_base', 'header'))
    if streams[0].msgtype == JOINT_TRAJECTORY:
        # A planned trajectory has few points; resampling gives the filter enough samples.
        cleaning = replace(cleaning, min_samples=3)
    origin = streams[0].origin_ns
    recordings, reports, segments, owners = [], [], [], []
    for k, s in enumerate(streams):
        shift = (s.origin_ns - origin) * 1e-9
        try:
            traj, report = clean(s.times + shift, s.positions, s.orientations, s.names,
                                 s.frame_id, cleaning)
        except ValueError as exc:
            raise ValueError(f'{topic} in bag {path!r}: {exc}') from None
        found = find_segments(traj, segmentation)
        recordings.append(traj)
        reports.append(report)
        segments.extend(found)
        owners.extend([k] * len(found))
    if not segments:
        raise ValueError(f'no demonstration found on {topic} in bag {path!r}: no movement '
                         f'longer than {segmentation.min_duration:g} s above the rest speed '
                         '(see --rest-speed, --min-duration, --windows)')
    return BagDemonstrations(topic, streams[0].msgtype, tuple(recordings), tuple(reports),
                             tuple(segments), tuple(owners), streams[0].time_base)


def load_demonstrations(path: str, args: argparse.Namespace) -> List[Trajectory]:
    """Demonstrations from ``path``: a rosbag2 bag (directory, .db3 or .mcap; all segmented
    demonstrations, or only ``args.segment``) or a text file in the datasets' format (one
    demonstration).

    Raises
    ------
    ValueError
        With one sentence naming the problem.
    """
    from dmp_glde_ros.io.bags import is_bag_path

    if not os.path.exists(path):
        raise ValueError(f'{path!r} does not exist')
    if not is_bag_path(path):
        if os.path.isdir(path):
            raise ValueError(f'{path!r} is a directory but not a bag: it has no '
                             'metadata.yaml and no .db3/.mcap file')
        return [Trajectory.load_text(path)]
    demos = read_bag_demonstrations(path, args).trajectories()
    index = getattr(args, 'segment', None)
    if index is None:
        return demos
    if not 0 <= index < len(demos):
        raise ValueError(f'--segment {index} is out of range: bag {path!r} has '
                         f'{len(demos)} demonstrations (0..{len(demos) - 1})')
    return [demos[index]]
