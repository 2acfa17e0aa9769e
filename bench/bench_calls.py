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
A bounded service call for the benches' clients.

A bench starts a node and calls it at once, from a client of its own that is just as new;
a reply can then be lost between the two fresh participants (seen once: the executor ran the
movement, the bench waited for its reply for ever). `call` waits a bounded time, asks once
more (and says so), and raises if neither request is answered.
"""
from __future__ import annotations

import time
from typing import Any, Callable


def call(client, request, what: str, timeout: float = 10.0, attempts: int = 2,
         alive: Callable[[], bool] = lambda: True) -> Any:
    """
    Return the reply of ``client`` (spun elsewhere) to ``request``.

    Raises
    ------
    RuntimeError
        If no reply came in ``attempts`` tries of ``timeout`` s each, or ``alive()`` turned
        False (the called process ended) while waiting.

    """
    for attempt in range(attempts):
        future = client.call_async(request)
        deadline = time.monotonic() + timeout
        while not future.done() and time.monotonic() < deadline and alive():
            time.sleep(0.002)
        if future.done():
            return future.result()
        if not alive():
            break
        print(f'  (no reply from {what} in {timeout:g} s, attempt {attempt + 1})', flush=True)
    raise RuntimeError(f'{what} did not reply')
