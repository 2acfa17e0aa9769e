"""Where the command line gets its demonstrations: dataset text files or rosbag2 recordings."""
from __future__ import annotations

import argparse
import os
from typing import List

from dmp_glde_ros.core.trajectory import Trajectory


def add_demo_arguments(parser: argparse.ArgumentParser) -> None:
    """Add the options that select and clean demonstrations read from a bag."""


def load_demonstrations(path: str, args: argparse.Namespace) -> List[Trajectory]:
    """Demonstrations from ``path``: a text file in the datasets' format (one demonstration).

    Raises
    ------
    ValueError
        With one sentence naming the problem.
    """
    if not os.path.exists(path):
        raise ValueError(f'{path!r} does not exist')
    return [Trajectory.load_text(path)]
