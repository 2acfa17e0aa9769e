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
Every source file carries the copyright notice and the license that package.xml declares.

In a ROS 2 workspace this is ament_copyright (``ament_copyright . test``). Its wheel is not on
PyPI, so where it is not installed the test checks what ament_copyright checks for an MIT
file header: after an optional shebang, the first comment block holds a
``Copyright <year> <holder>`` line followed by the MIT permission notice (whitespace aside).
"""
import importlib.util
import pathlib
import re
import xml.etree.ElementTree as ElementTree

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
NOTICE = (
    'All rights reserved. Permission is hereby granted, free of charge, to any person '
    'obtaining a copy of this software and associated documentation files (the "Software"), '
    'to deal in the Software without restriction, including without limitation the rights to '
    'use, copy, modify, merge, publish, distribute, sublicense, and/or sell copies of the '
    'Software, and to permit persons to whom the Software is furnished to do so, subject to '
    'the following conditions: The above copyright notice and this permission notice shall '
    'be included in all copies or substantial portions of the Software. THE SOFTWARE IS '
    'PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR IMPLIED, INCLUDING BUT NOT '
    'LIMITED TO THE WARRANTIES OF MERCHANTABILITY, FITNESS FOR A PARTICULAR PURPOSE AND '
    'NONINFRINGEMENT. IN NO EVENT SHALL THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY '
    'CLAIM, DAMAGES OR OTHER LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, '
    'ARISING FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER DEALINGS IN '
    'THE SOFTWARE.')
COPYRIGHT = re.compile(r'^copyright(?:\s+\(c\))?\s+\d{4}(?:-\d{4})?\s+\S', re.IGNORECASE)
SKIPPED_DIRS = {'.git', '.venv', 'build', 'install', 'log', '__pycache__'}


def source_files():
    """Python files of the package, its tests, benchmarks and scripts (not the venv)."""
    for path in sorted(REPO.rglob('*.py')):
        if not SKIPPED_DIRS.intersection(path.relative_to(REPO).parts):
            yield path


def header_problem(text: str):
    """Why ``text`` lacks the header, or None."""
    lines = text.splitlines()
    if lines and lines[0].startswith('#!'):
        lines = lines[1:]
    block = []
    for line in lines:
        if not line.startswith('#'):
            break
        block.append(line[1:].strip())
    if not block or not COPYRIGHT.match(block[0]):
        return 'no copyright notice in the first comment block'
    if ' '.join(' '.join(block[1:]).split()) != NOTICE:
        return 'the MIT permission notice does not follow the copyright line'
    return None


def test_package_declares_mit():
    root = ElementTree.parse(REPO / 'package.xml').getroot()
    assert root.findtext('license') == 'MIT'


def test_header_check_rejects_a_file_without_it():
    assert header_problem('"""Doc."""\n') is not None
    assert header_problem('# Copyright 2026 someone\n# All rights reserved.\n') is not None


@pytest.mark.copyright
@pytest.mark.linter
def test_copyright():
    if importlib.util.find_spec('ament_copyright') is not None:
        from ament_copyright.main import main

        assert main(argv=['.', 'test']) == 0, 'Found errors'
        return
    problems = [f'{path.relative_to(REPO)}: {problem}' for path in source_files()
                for problem in [header_problem(path.read_text(encoding='utf-8'))] if problem]
    assert not problems, '\n'.join(problems)
