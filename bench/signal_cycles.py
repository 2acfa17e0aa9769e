#!/usr/bin/env python3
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
Start and stop the installed node processes over and over, as a launch file or CI does.

    python bench/signal_cycles.py [--cycles 60] [--hogs 2] [--exe executor] [--delay 0]
    python bench/signal_cycles.py --exe trainer --cycles 100 --random 3 --parallel 2 --hogs 0

Each cycle starts the console script and sends SIGINT (or SIGTERM, every other cycle with
``--alternate``): by default ``--delay`` s after its start-up line (the executor's "no model
yet", the trainer's "ready", mock_robot's "publishing"); with ``--random R`` at a uniform
random moment in the first R s after the spawn, start-up line or not (imports, ROS
initialization, building the node). It records the exit code, whether a traceback was
printed, and what the process did with SIGTERM when it was sent (``/proc/<pid>/status``:
``default`` while the kernel still executes the launcher, ``blocked`` while Python starts
under the launcher's block, ``caught`` once a handler is in).
``--parallel`` cycles run at a time; ``--hogs`` busy-looping processes compete for the cores.
With rclpy 7.1's own signal handlers a SIGINT just after start-up ended the executor now and
then with SIGSEGV or ``RCLError: rcl_shutdown already called``, and one during the imports
with a ``KeyboardInterrupt`` traceback (SIGTERM: -15); the nodes now handle the signals
themselves, and their launchers hold both signals while Python starts (docs/executor.md,
"Signals from the first instruction").

ROS traffic stays on loopback (own domain id; a private network namespace as root). Prints
one JSON object: cycles, exit codes and their counts, tracebacks, the SIGTERM states at the
signals (all and bad ones), and the first bad output.
"""
from __future__ import annotations

import argparse
from concurrent.futures import ThreadPoolExecutor
import json
from pathlib import Path
import random
import signal
import subprocess
import sys
import threading
import time

from dmp_glde_ros.nodes.start import stop_signal_state

STARTED = {'executor': 'no model yet', 'trainer': 'ready: call ~/train',
           'mock_robot': 'publishing'}
ARGS = {'mock_robot': ['--ros-args', '-p', 'joint_names:=[joint1, joint2]']}


def one_cycle(exe: Path, started: str, sig: int, delay: float, at_random: bool,
              timeout: float = 30.0):
    """Return (exit code or None, output, what the process did with SIGTERM then) of one cycle."""
    spawned = time.monotonic()
    proc = subprocess.Popen([str(exe), *ARGS.get(exe.name, [])], stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    lines = []
    seen = threading.Event()

    def read() -> None:
        for line in proc.stdout:
            lines.append(line)
            if started in line:
                seen.set()

    reader = threading.Thread(target=read, daemon=True)
    reader.start()
    if at_random:
        time.sleep(max(0.0, spawned + delay - time.monotonic()))
    else:
        seen.wait(timeout)
        if delay:
            time.sleep(delay)
    state = stop_signal_state(proc.pid)
    proc.send_signal(sig)
    try:
        code = proc.wait(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
        code = None
    reader.join(5.0)
    return code, ''.join(lines), state


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--cycles', type=int, default=60)
    parser.add_argument('--hogs', type=int, default=2, help='busy-looping processes')
    parser.add_argument('--exe', default='executor', choices=sorted(STARTED))
    parser.add_argument('--delay', type=float, default=0.0,
                        help='s between the start-up line and the signal')
    parser.add_argument('--random', type=float, default=0.0, metavar='R',
                        help='signal at a uniform random moment in the first R s after spawn')
    parser.add_argument('--parallel', type=int, default=1, help='cycles at a time')
    parser.add_argument('--seed', type=int, default=0)
    parser.add_argument('--alternate', action='store_true',
                        help='SIGTERM every other cycle (else SIGINT always)')
    parser.add_argument('--quick', action='store_true',
                        help='4 cycles (SIGINT and SIGTERM), no hogs (the bench test runs it)')
    args = parser.parse_args(argv)
    if args.quick:
        args.cycles, args.hogs, args.alternate = 4, 0, True
    from dmp_glde_ros.loopback import confine_to_loopback

    confine_to_loopback([sys.executable, str(Path(__file__).resolve()),
                         *(sys.argv[1:] if argv is None else argv)])
    exe = Path(sys.executable).with_name(args.exe)
    rng = random.Random(args.seed)
    plan = [(signal.SIGTERM if args.alternate and i % 2 else signal.SIGINT,
             rng.uniform(0.0, args.random) if args.random else args.delay)
            for i in range(args.cycles)]
    hogs = [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
            for _ in range(args.hogs)]
    codes, tracebacks, states, bad_states, first_bad = {}, 0, {}, {}, None
    try:
        with ThreadPoolExecutor(max_workers=max(1, args.parallel)) as pool:
            results = list(pool.map(
                lambda p: one_cycle(exe, STARTED[args.exe], p[0], p[1], bool(args.random)),
                plan))
    finally:
        for hog in hogs:
            hog.kill()
            hog.wait()
    for i, ((sig, delay), (code, output, state)) in enumerate(zip(plan, results)):
        codes[str(code)] = codes.get(str(code), 0) + 1
        bad = code != 0 or 'Traceback' in output
        tracebacks += 'Traceback' in output
        states[state] = states.get(state, 0) + 1
        if bad:
            bad_states[state] = bad_states.get(state, 0) + 1
        if bad and first_bad is None:
            first_bad = {'cycle': i, 'signal': signal.Signals(sig).name, 'code': code,
                         'delay_s': delay, 'sigterm_was': state,
                         'output_tail': output[-1500:]}
    print(json.dumps({'exe': args.exe, 'cycles': args.cycles, 'hogs': args.hogs,
                      'delay_s': args.delay, 'random_s': args.random,
                      'parallel': args.parallel, 'exit_codes': codes, 'tracebacks': tracebacks,
                      'sigterm_was': states, 'bad_by_sigterm_state': bad_states,
                      'first_bad': first_bad}, indent=1))
    return 0 if codes.get('0', 0) == args.cycles and not tracebacks else 1


if __name__ == '__main__':
    sys.exit(main())
