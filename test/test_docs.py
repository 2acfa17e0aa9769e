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
The README and the pages in docs/: what they name exists, their links resolve, they start small.

The README's first lines are the two commands for a fresh machine; after them it stays short
and links to docs/, where each page starts with its own title and introduction. Every file
path a page mentions (``core/model/plausibility.py``, ``bench/bench_executor.py``,
``test/nodes/``) exists, relative to the repository root, to ``dmp_glde_ros/`` or to the
page; every dotted module path (``dmp_glde_ros.io.training_job.run``) names a module of
ours and a name it defines; every relative link and image resolves, anchors included.
"""
from __future__ import annotations

import pathlib
import re
from typing import Iterator, List, Set, Tuple

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
DOCS = REPO / 'docs'
PAGES = [REPO / 'README.md', *sorted(DOCS.glob('*.md'))]
README_MAX_LINES = 150
IMAGE_MAX_BYTES = 200_000
# First path components that are not files of the repository: build and run outputs,
# install trees, the venv.
NOT_OURS = {'.git', '.venv', 'build', 'install', 'log', 'out', 'share', 'src'}
TOP = ({p.name for p in REPO.iterdir() if p.is_dir()}
       | {p.name for p in (REPO / 'dmp_glde_ros').iterdir() if p.is_dir()}) - NOT_OURS
EXTENSIONS = ('py', 'md', 'yaml', 'xml', 'json', 'png', 'txt', 'cfg', 'db3', 'mcap', 'sh')
PATH = re.compile(r'(?<![\w./~$"<>*-])((?:\.\.?/)*[\w.-]+(?:/[\w.*<>-]+)+/?|[\w-]+\.py)'
                  r'(?![\w/(])')
MODULE = re.compile(r'(?<![\w.])((?:dmp_glde_ros|msg_adapters)(?:\.\w+)+)')
LINK = re.compile(r'!?\[[^\]]*\]\(([^)\s]+)\)')


def _rel(page: pathlib.Path) -> str:
    return page.relative_to(REPO).as_posix()


def _outside_fences(text: str) -> Iterator[str]:
    fenced = False
    for line in text.splitlines():
        if line.startswith('```'):
            fenced = not fenced
        elif not fenced:
            yield line


def _mentioned_paths(text: str) -> Iterator[Tuple[str, int]]:
    text = re.sub(r'https?://\S+', '', text)
    for match in PATH.finditer(text):
        token = match.group(1).rstrip('.,;:')
        parts = token.split('/')
        first = next(p for p in parts if p not in ('.', '..'))
        if '<' in token or '*' in token or first in NOT_OURS:
            continue
        if '/' in token and first not in TOP and not token.endswith(
                tuple('.' + e for e in EXTENSIONS)):
            continue  # message types (sensor_msgs/JointState), units (rad/s), ...
        yield token, text.count('\n', 0, match.start()) + 1


def _path_exists(token: str, page: pathlib.Path) -> bool:
    if '/' not in token:  # a bare module file name (`joint_barrier.py`): somewhere in ours
        return any(not NOT_OURS.intersection(p.relative_to(REPO).parts)
                   for p in REPO.rglob(token))
    for base in (REPO, REPO / 'dmp_glde_ros', page.parent):
        candidate = (base / token).resolve()
        if candidate.exists():
            return True
        if REPO not in candidate.parents and candidate != REPO:
            return True  # outside the repository (../shared/datasets): not ours to check
    return False


def _defines(source: str, name: str) -> bool:
    return re.search(rf'^\s*(?:def|class) {name}\b|^{name}\s*[:=]|[\'"]{name}[\'"]', source,
                     re.M) is not None


def _module_exists(dotted: str) -> bool:
    parts = dotted.split('.')
    for cut in range(len(parts), 0, -1):
        base = REPO.joinpath(*parts[:cut])
        for path in (base.with_suffix('.py'), base / '__init__.py'):
            if path.is_file():
                rest = parts[cut:]
                return not rest or (len(rest) == 1 and _defines(
                    path.read_text(encoding='utf-8'), rest[0]))
    return False


def _slug(heading: str) -> str:
    """Return the anchor GitHub gives a heading: lower case, punctuation dropped, hyphens."""
    return re.sub(r'[^\w\- ]', '', heading.strip().lower()).replace(' ', '-')


def _anchors(page: pathlib.Path) -> Set[str]:
    seen: dict = {}
    anchors = set()
    for line in _outside_fences(page.read_text(encoding='utf-8')):
        heading = re.match(r'#{1,6} (.*)', line)
        if heading:
            slug = _slug(heading.group(1))
            anchors.add(slug if slug not in seen else f'{slug}-{seen[slug]}')
            seen[slug] = seen.get(slug, 0) + 1
    return anchors


@pytest.mark.parametrize('page', PAGES, ids=_rel)
def test_every_file_path_a_page_mentions_exists(page):
    missing = [f'{_rel(page)}:{line}: {token}'
               for token, line in _mentioned_paths(page.read_text(encoding='utf-8'))
               if not _path_exists(token, page)]
    assert not missing, 'paths that do not exist:\n' + '\n'.join(missing)


@pytest.mark.parametrize('page', PAGES, ids=_rel)
def test_every_module_a_page_names_exists(page):
    text = page.read_text(encoding='utf-8')
    missing = sorted({m for m in MODULE.findall(text) if not _module_exists(m)})
    assert not missing, f'{_rel(page)}: modules or names that do not exist: {missing}'


@pytest.mark.parametrize('page', PAGES, ids=_rel)
def test_every_relative_link_and_image_resolves(page):
    broken: List[str] = []
    for target in LINK.findall(page.read_text(encoding='utf-8')):
        if re.match(r'[a-z]+:', target):
            continue  # https:, mailto:
        file_part, _, anchor = target.partition('#')
        linked = (page.parent / file_part).resolve() if file_part else page
        if not linked.exists():
            broken.append(f'{target}: no such file')
        elif anchor and linked.suffix == '.md' and anchor not in _anchors(linked):
            broken.append(f'{target}: no heading #{anchor} in {_rel(linked)}')
        elif linked.suffix == '.png' and linked.stat().st_size > IMAGE_MAX_BYTES:
            broken.append(f'{target}: {linked.stat().st_size} bytes, over {IMAGE_MAX_BYTES}')
    assert not broken, f'{_rel(page)}:\n' + '\n'.join(broken)


def test_the_readme_starts_with_the_two_commands_and_stays_small():
    text = (REPO / 'README.md').read_text(encoding='utf-8')
    block = re.match(r'```\n(.*?)\n```\n', text, re.S)
    assert block, 'README.md must start with the fenced block of the two commands'
    commands = block.group(1).splitlines()
    assert [c.split('#')[0].strip() for c in commands] == ['bash .ci/demo', 'bash .ci/test']
    assert len(text.splitlines()) <= README_MAX_LINES


@pytest.mark.parametrize('page', PAGES[1:], ids=_rel)
def test_every_docs_page_stands_on_its_own_and_is_linked_from_the_readme(page):
    lines = page.read_text(encoding='utf-8').splitlines()
    assert lines[0].startswith('# '), f'{_rel(page)} starts with its title'
    intro = [line for line in lines[1:next((i for i, line in enumerate(lines)
                                            if line.startswith('## ')), len(lines))]
             if line.strip() and not line.startswith(('#', '<!--'))]
    assert intro, f'{_rel(page)} has an introduction before its first section'
    readme = (REPO / 'README.md').read_text(encoding='utf-8')
    assert f'](docs/{page.name})' in readme, f'README.md links to {_rel(page)}'
