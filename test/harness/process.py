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
Our executables as child processes, the way a user or a launch file runs them.

`NodeProcess` starts one, reads its merged stdout/stderr on a thread (a pipe nobody reads
fills up and blocks a chatty node), waits for lines, and stops it with a signal, failing the
test if the process ignores it. `assert_clean_exit` is what every stop must give: code 0 and
no traceback.
"""
from __future__ import annotations

from pathlib import Path
import signal
import subprocess
import sys
import threading
from typing import List, Optional, Sequence

from harness.ros import wait_for
import pytest


def installed(name: str) -> Path:
    """Return the console script ``name`` of this environment (skip the test if missing)."""
    exe = Path(sys.executable).with_name(name)
    if not exe.exists():
        pytest.skip(f'console script {name} not installed in this environment')
    return exe


class NodeProcess:
    """One child process; ``lines`` collects its output as it arrives."""

    def __init__(self, cmd: Sequence[str], cwd=None, env=None, umask: int = -1) -> None:
        self.name = Path(str(cmd[0])).name
        self.lines: List[str] = []
        self.proc = subprocess.Popen([str(c) for c in cmd], cwd=cwd, env=env, umask=umask,
                                     stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:
            self.lines.append(line)

    @property
    def output(self) -> str:
        """Return everything the process wrote so far."""
        return ''.join(self.lines)

    def line(self, start: str) -> str:
        """Return the first output line that starts with ``start``, stripped ('' if none)."""
        return next((ln.strip() for ln in list(self.lines) if ln.startswith(start)), '')

    def wait_output(self, text: str, timeout: float = 30.0) -> None:
        """Wait until ``text`` appears in the output, failing if the process exits first."""
        wait_for(lambda: text in self.output or self.proc.poll() is not None, timeout,
                 f'{text!r} from {self.name}')
        assert text in self.output, f'{self.name} exited ({self.proc.poll()}):\n{self.output}'

    def alive(self) -> bool:
        """Return whether the process still runs."""
        return self.proc.poll() is None

    def send(self, sig: int) -> None:
        """Send ``sig`` to the process."""
        self.proc.send_signal(sig)

    def wait_exit(self, timeout: float) -> Optional[int]:
        """Return the exit code, or None if the process still runs after ``timeout`` s."""
        try:
            code = self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            return None
        self._reader.join(timeout=5.0)
        return code

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 15.0) -> int:
        """Send ``sig`` and return the exit code; fail the test if the process ignores it."""
        if self.alive():
            self.send(sig)
        code = self.wait_exit(timeout)
        if code is None:
            self.kill()
            pytest.fail(f'{self.name} ignored {signal.Signals(sig).name} for {timeout} s:\n'
                        f'{self.output}')
        return code

    def kill(self) -> None:
        """SIGKILL the process if it still runs, and reap it."""
        if self.alive():
            self.proc.kill()
        self.proc.wait()
        self._reader.join(timeout=5.0)


def assert_clean_exit(process: NodeProcess, code: int) -> None:
    """Assert exit code 0 and no traceback in the output."""
    assert code == 0, f'{process.name} exited with {code}:\n{process.output}'
    assert 'Traceback' not in process.output, process.output
