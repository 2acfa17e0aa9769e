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
Model files: ``core.model_io``'s JSON written atomically and read back with validation.

Files are written atomically (a temporary file in the same folder, then a rename), so a
reader never sees half a model.
"""
from __future__ import annotations

import os
import tempfile

from dmp_glde_ros.core.model_io import dumps, loads, Model
from dmp_glde_ros.core.plausibility import MAX_MODEL_CHARS

__all__ = ['load', 'save']


def save(model: Model, path: str | os.PathLike) -> None:
    """
    Write ``model`` to ``path`` atomically (temporary file in the same folder + rename).

    Raises
    ------
    ValueError
        If the folder does not exist or is not writable.

    """
    path = os.fspath(path)
    folder = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(folder):
        raise ValueError(f'cannot write model {path!r}: folder {folder!r} does not exist')
    text = dumps(model)
    try:
        fd, tmp = tempfile.mkstemp(prefix='.model-', suffix='.tmp', dir=folder)
    except OSError as exc:
        raise ValueError(f'cannot write model {path!r}: {exc.strerror}') from None
    try:
        with os.fdopen(fd, 'w', encoding='utf-8') as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except OSError as exc:
        raise ValueError(f'cannot write model {path!r}: {exc.strerror}') from None
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def load(path: str | os.PathLike) -> Model:
    """
    Read and validate a model file.

    Raises
    ------
    ValueError
        If the file is missing, unreadable, not JSON, or any field is invalid.

    """
    path = os.fspath(path)
    if not os.path.isfile(path):
        raise ValueError(f'model file {path!r} does not exist')
    try:
        with open(path, encoding='utf-8') as f:
            text = f.read(MAX_MODEL_CHARS + 1)  # a larger file is refused by loads
    except (OSError, UnicodeDecodeError) as exc:
        raise ValueError(f'cannot read model file {path!r}: {exc}') from None
    try:
        return loads(text)
    except ValueError as exc:
        raise ValueError(f'model file {path!r}: {exc}') from None
