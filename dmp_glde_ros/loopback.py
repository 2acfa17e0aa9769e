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
Keep a process's ROS traffic on this machine, as the README's first two commands do.

Used by the demo and the benchmarks, never by the nodes: a real deployment keeps ROS's
normal discovery.
"""
from __future__ import annotations

import os
import random
import shutil
import subprocess
import sys
from typing import Sequence

#: Set in the environment once the process runs in its own network namespace.
LOOPBACK_FLAG = 'DMP_GLDE_LOOPBACK_NETNS'


def confine_to_loopback(command: Sequence[str]) -> None:
    """
    Localhost-only discovery and a domain id of our own; as root, re-exec in a netns.

    Sets ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST and (unless set) a random ROS_DOMAIN_ID in
    150..230. When running as root where ``unshare -n`` works, replaces this process by
    ``command`` (the full argv to run again, e.g. ``[sys.executable, '-m', 'pkg.mod', ...]``)
    inside a private network namespace with only loopback up; returns otherwise.
    """
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.setdefault('ROS_DOMAIN_ID', str(random.randint(150, 230)))
    if os.environ.get(LOOPBACK_FLAG) or os.geteuid() != 0 or shutil.which('unshare') is None:
        return
    if subprocess.run(['unshare', '-n', 'true'], capture_output=True).returncode != 0:
        return
    os.environ[LOOPBACK_FLAG] = '1'
    sys.stdout.flush()
    os.execvp('unshare', ['unshare', '-n', 'sh', '-c',
                          'ip link set lo up 2>/dev/null || true; exec "$@"', 'sh', *command])
