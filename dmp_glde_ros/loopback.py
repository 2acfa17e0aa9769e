"""Keep a process's ROS traffic on this machine (DESIGN.md section 2).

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
    """Localhost-only discovery and a domain id of our own; as root, re-exec in a netns.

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
