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
The layering of docs/layout.md holds for the whole import graph, checked statically with `ast`.

Layers, each importing only itself and the ones below (imports inside functions count):
core <- msg_adapters <- io <- nodes <- experiments <- cli. ``cli`` and ``experiments`` are the
top; ``cli`` sits above ``experiments`` because ``dmp-glde reproduce`` runs them. Besides:
no cycle between modules, only nodes import rclpy, only cli/experiments import argparse, the
core imports no ROS, rosbags or plotting, and plotting is imported lazily everywhere. Inside
the core, each room (sub-package) imports only the rooms its row of ``ROOMS`` names.
"""
from __future__ import annotations

import ast
import pathlib
from typing import Dict, Iterator, List, Set, Tuple

import pytest

REPO = pathlib.Path(__file__).resolve().parents[1]
PACKAGES = ('dmp_glde_ros', 'msg_adapters')
# (layer, module prefix): the longest matching prefix names a module's layer.
LAYERS = {
    'dmp_glde_ros.core': (0, 'core'),
    'msg_adapters': (1, 'msg_adapters'),
    'dmp_glde_ros.io': (2, 'io'),
    'dmp_glde_ros.report': (2, 'io'),  # figures of core types; io.training_report writes them
    'dmp_glde_ros.physics': (2, 'physics'),  # MuJoCo arm of sim_robot: core below, no ROS
    'dmp_glde_ros.nodes': (3, 'nodes'),
    'dmp_glde_ros.experiments': (4, 'experiments'),
    'dmp_glde_ros.cli': (5, 'cli'),
    'dmp_glde_ros.loopback': (5, 'cli'),  # process set-up for entry points, never the nodes
}
ROS_MESSAGE_PACKAGES = {'std_msgs', 'sensor_msgs', 'geometry_msgs', 'trajectory_msgs',
                        'nav_msgs', 'std_srvs', 'tf2_msgs', 'builtin_interfaces',
                        'diagnostic_msgs', 'visualization_msgs', 'rcl_interfaces'}
PLOTTING = {'matplotlib'}


def _module_name(path: pathlib.Path) -> str:
    parts = list(path.relative_to(REPO).with_suffix('').parts)
    if parts[-1] == '__init__':
        parts.pop()
    return '.'.join(parts)


def _modules() -> Dict[str, pathlib.Path]:
    return {_module_name(p): p
            for package in PACKAGES for p in sorted((REPO / package).rglob('*.py'))}


MODULES = _modules()


def _is_package(name: str) -> bool:
    return MODULES[name].name == '__init__.py'


def _imports(name: str) -> Iterator[Tuple[str, int, bool]]:
    """Return (imported module, line, at module level) for every import of module ``name``."""
    path = MODULES[name]
    tree = ast.parse(path.read_text(encoding='utf-8'), filename=str(path))
    top = {id(node) for node in tree.body}
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno, id(node) in top
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:  # relative: resolve against this module's package
                package = name if _is_package(name) else name.rpartition('.')[0]
                for _ in range(node.level - 1):
                    package = package.rpartition('.')[0]
                base = f'{package}.{base}' if base else package
            for alias in node.names:
                full = f'{base}.{alias.name}'
                yield (full if full in MODULES else base), node.lineno, id(node) in top


def _internal(target: str) -> str:
    """Return the module of ours that ``target`` names ('' if it is not ours)."""
    while target and target not in MODULES:
        target = target.rpartition('.')[0]
    return target


def _layer(name: str) -> Tuple[int, str]:
    prefixes = [p for p in LAYERS if name == p or name.startswith(p + '.')]
    if not prefixes:
        return (-1, 'package root') if name in PACKAGES else (99, 'unassigned')
    return LAYERS[max(prefixes, key=len)]


def _graph() -> Dict[str, Set[str]]:
    graph: Dict[str, Set[str]] = {name: set() for name in MODULES}
    for name in MODULES:
        for target, _, _ in _imports(name):
            inner = _internal(target)
            if inner and inner != name:
                graph[name].add(inner)
    return graph


def test_every_module_has_a_layer():
    unassigned = [n for n in MODULES if _layer(n)[0] == 99]
    assert not unassigned, f'modules outside every layer of docs/layout.md: {unassigned}'


def test_imports_point_down_the_layers():
    wrong: List[str] = []
    for name in MODULES:
        layer, room = _layer(name)
        for target, line, _ in _imports(name):
            inner = _internal(target)
            if not inner or inner == name:
                continue
            t_layer, t_room = _layer(inner)
            if t_layer > layer:
                wrong.append(f'{MODULES[name].relative_to(REPO)}:{line}: {name} ({room}) '
                             f'imports {inner} ({t_room}), a layer above it')
    assert not wrong, 'imports against the layering:\n' + '\n'.join(wrong)


def test_package_roots_import_nothing_of_ours():
    for package in PACKAGES:
        ours = [t for t, _, _ in _imports(package) if _internal(t)]
        assert not ours, f'{package}/__init__.py imports {ours}'


def _cycles(graph: Dict[str, Set[str]]) -> List[List[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index: Dict[str, int] = {}
    low: Dict[str, int] = {}
    stack: List[str] = []
    on_stack: Set[str] = set()
    found: List[List[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_import_cycle_between_modules():
    cycles = _cycles(_graph())
    assert not cycles, f'modules that import each other (directly or around a loop): {cycles}'


def test_cycle_detection_finds_a_loop():
    assert _cycles({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': {'a'}}) == [['a', 'b', 'c']]


# ------------------------------------------------------------------------- rooms of the core
# The core is made of rooms (sub-packages, one concept each). What each may import, decided
# from the import graph: a room imports only itself, the shared root modules and the rooms in
# its row. ``rotations`` (every quaternion operation) is a room of its own inside
# ``orientation/``: the demonstrations and the simulated robot turn quaternions without
# depending on the orientation DMP, which is fitted with ``learning``. Nothing but the
# mock_robot node uses ``sim``, so no room imports it.
CORE = 'dmp_glde_ros.core'
# The core's top level: the package, the lazy-export helper, the input checks every room uses.
CORE_ROOT = {CORE, f'{CORE}._lazy', f'{CORE}.validation'}
ROOMS: Dict[str, Tuple[str, Set[str]]] = {
    # room: (its package or module, the rooms it may import)
    'dynamics': (f'{CORE}.dynamics', set()),
    'rotations': (f'{CORE}.orientation.rotations', set()),
    'demonstrations': (f'{CORE}.demonstrations', {'rotations'}),
    'model': (f'{CORE}.model', {'dynamics', 'demonstrations'}),
    'learning': (f'{CORE}.learning', {'model', 'dynamics', 'demonstrations'}),
    'orientation': (f'{CORE}.orientation',
                    {'rotations', 'model', 'dynamics', 'demonstrations', 'learning'}),
    'execution': (f'{CORE}.execution', {'model', 'dynamics', 'orientation', 'rotations'}),
    'parametric': (f'{CORE}.parametric',
                   {'model', 'learning', 'orientation', 'rotations', 'demonstrations'}),
    'sim': (f'{CORE}.sim', {'rotations'}),
}
# Rooms that are one module rather than a package.
MODULE_ROOMS = {'rotations'}
# Single modules allowed more than their room, and why.
ROOM_EXCEPTIONS: Dict[str, Tuple[Set[str], str]] = {
    f'{CORE}.model.model': ({'rotations', 'orientation'},
                            'a Model carries the orientation (start, goal, learned DMP) of a '
                            'Cartesian model and converts that part of its file'),
    # The one training pipeline composes every fit of the core: it is the top of the room.
    f'{CORE}.learning.pipeline': ({'orientation', 'rotations'},
                                  'the training pipeline adds the learned orientation of '
                                  'pose demonstrations (the orientation DMP is fitted there)'),
    f'{CORE}.learning.parametric_training': ({'parametric'},
                                             'training a parametric model ends in the GP fit '
                                             'of the parametric room'),
}


def _room_exists(room: str) -> bool:
    where = ROOMS[room][0]
    return where in MODULES and (room in MODULE_ROOMS or _is_package(where))


def _room(name: str, present: Set[str]) -> str:
    """Return the room of core module ``name`` among ``present`` ('' for the root, or none)."""
    homes = [(where, room) for room, (where, _) in ROOMS.items()
             if (name == where or name.startswith(where + '.')) and room in present]
    return max(homes)[1] if homes else ''


def _missing_rooms() -> List[str]:
    return [room for room in ROOMS if not _room_exists(room)]


def _room_violations(imports: Iterator[Tuple[str, str, str]], present: Set[str]) -> List[str]:
    """
    Check (module, imported module, where) triples of the core against ``ROOMS``.

    ``present`` are the rooms that exist. Returns one line per import that leaves its room for
    a room not in its row (nor in its module's exception). Imports from or of modules in no
    room are not judged here: `test_every_core_module_is_in_a_room` finds those.
    """
    wrong = []
    for name, target, where in imports:
        room, t_room = _room(name, present), _room(target, present)
        if not room or not t_room or t_room == room or target in CORE_ROOT:
            continue
        allowed = ROOMS[room][1] | ROOM_EXCEPTIONS.get(name, (set(), ''))[0]
        if t_room not in allowed:
            wrong.append(f'{where}: {name} ({room}) imports {target} ({t_room}); '
                         f'{room} may import {sorted(allowed) or "no other room"}')
    return wrong


def _core_imports(names) -> Iterator[Tuple[str, str, str]]:
    for name in names:
        for target, line, _ in _imports(name):
            inner = _internal(target)
            if inner and inner != name and (inner == CORE or inner.startswith(CORE + '.')):
                yield name, inner, f'{MODULES[name].relative_to(REPO)}:{line}'


def test_every_core_module_is_in_a_room():
    present = set(ROOMS) - set(_missing_rooms())
    stray = sorted(n for n in MODULES if n.startswith(CORE + '.') and n not in CORE_ROOT
                   and not _room(n, present))
    missing = _missing_rooms()
    if stray and missing:
        pytest.skip(f"rooms not built yet: {missing}; modules still at the core's top level "
                    f'(their imports are not judged until then): {stray}')
    assert not stray, f'core modules in no room of ROOMS: {stray}'


def test_the_root_of_the_core_imports_no_room():
    wrong = [f'{where}: {name} imports {target}'
             for name, target, where in _core_imports(sorted(CORE_ROOT & set(MODULES)))
             if target not in CORE_ROOT]
    assert not wrong, "the core's root modules import a room:\n" + '\n'.join(wrong)


@pytest.mark.parametrize('room', sorted(ROOMS))
def test_each_room_imports_only_the_rooms_of_its_row(room):
    where = ROOMS[room][0]
    if not _room_exists(room):
        pytest.skip(f'room {room!r} does not exist yet ({where.replace(".", "/")} is missing)')
    present = set(ROOMS) - set(_missing_rooms())
    names = [n for n in sorted(MODULES) if _room(n, present) == room]
    wrong = _room_violations(_core_imports(names), present)
    assert not wrong, f'imports out of the room {room}:\n' + '\n'.join(wrong)


def test_the_room_rule_finds_imports_against_the_table():
    planted = [
        (f'{CORE}.model.dmp', f'{CORE}.learning.fitting', 'a'),          # model -> learning
        (f'{CORE}.demonstrations.cleaning', f'{CORE}.model.dmp', 'b'),  # nothing above
        (f'{CORE}.sim.follower', f'{CORE}.execution.stepper', 'c'),     # sim -> execution
        (f'{CORE}.model.lds', f'{CORE}.orientation.rotations', 'd'),    # only Model may
        (f'{CORE}.learning.fitting', f'{CORE}.model.dmp', 'ok'),
        (f'{CORE}.model.model', f'{CORE}.orientation.rotations', 'ok'),
        (f'{CORE}.demonstrations.cleaning', f'{CORE}.orientation.rotations', 'ok'),
        (f'{CORE}.sim.follower', f'{CORE}.validation', 'ok'),
    ]
    found = [line.split(':')[0] for line in _room_violations(iter(planted), set(ROOMS))]
    assert found == ['a', 'b', 'c', 'd']


def _external(name: str) -> Iterator[Tuple[str, int, bool]]:
    for target, line, top in _imports(name):
        if not _internal(target):
            yield target.split('.')[0], line, top


@pytest.mark.parametrize('name', sorted(MODULES))
def test_rclpy_only_in_nodes_argparse_only_in_cli_and_experiments(name):
    _, room = _layer(name)
    for package, line, top in _external(name):
        where = f'{MODULES[name].relative_to(REPO)}:{line}'
        if package == 'rclpy':
            assert room == 'nodes', f'{where}: {name} ({room}) imports rclpy; only nodes may'
        if package == 'mujoco':
            assert room == 'physics', f'{where}: {name} ({room}) imports mujoco; only physics may'
        if room == 'physics':
            assert package not in {'rosbags', 'msg_adapters'} | ROS_MESSAGE_PACKAGES, \
                f'{where}: the simulation imports {package}'
        if package == 'argparse':
            assert room in ('cli', 'experiments'), \
                f'{where}: {name} ({room}) imports argparse; only cli and experiments may'
        if room == 'core':
            assert package not in {'rosbags', 'msg_adapters'} | ROS_MESSAGE_PACKAGES | PLOTTING, \
                f'{where}: the core imports {package}'
        if top:
            assert package not in PLOTTING, f'{where}: matplotlib imported at module level'
        if top and room in ('io', 'cli', 'experiments'):
            assert package not in ROS_MESSAGE_PACKAGES, \
                f'{where}: {name} imports the message package {package} at module level'


#: Most attributes of its own (beyond its parts) a class in ``dmp_glde_ros/nodes`` may hold.
MAX_OWN_NODE_ATTRIBUTES = 16


def _own_attributes(cls: ast.ClassDef) -> Set[str]:
    """
    Return the ``self.X`` a class assigns that are neither parts nor ROS handles.

    An attribute is a part when every value assigned to it (``None`` aside) is a constructor
    call (``Name(...)``, ``module.Name(...)``: a capitalized callable), a ``create_*`` call
    (``self.create_publisher(...)``: a ROS handle the shell holds by nature) or a parameter of
    ``__init__`` kept as it was given (the parts and callables a part is built with).
    Everything else (a counter, a flag, a message text, a tuple unpacked into it) is the
    class's own state.
    """
    kinds: Dict[str, Set[str]] = {}
    given = {arg.arg for f in cls.body if isinstance(f, ast.FunctionDef) and f.name == '__init__'
             for arg in f.args.args + f.args.kwonlyargs}
    for node in ast.walk(cls):
        pairs = []
        if isinstance(node, ast.Assign):
            for target in node.targets:
                elements = target.elts if isinstance(target, ast.Tuple) else [target]
                value = node.value if len(elements) == 1 else None
                pairs += [(element, value) for element in elements]
        elif isinstance(node, (ast.AnnAssign, ast.AugAssign)):
            pairs = [(node.target, node.value if isinstance(node, ast.AnnAssign) else None)]
        for target, value in pairs:
            if not (isinstance(target, ast.Attribute) and isinstance(target.value, ast.Name)
                    and target.value.id == 'self'):
                continue
            kind = 'own'
            if isinstance(value, ast.Constant) and value.value is None:
                kind = 'none'
            elif isinstance(value, ast.Name) and value.id in given and value.id != 'self':
                kind = 'part'
            elif isinstance(value, ast.Call):
                func = value.func
                callee = func.attr if isinstance(func, ast.Attribute) else getattr(func, 'id', '')
                if callee[:1].isupper() or callee.startswith('create_'):
                    kind = 'part'
            kinds.setdefault(target.attr, set()).add(kind)
    return {name for name, seen in kinds.items() if 'part' not in seen or 'own' in seen}


def test_node_classes_hold_their_parts_and_few_attributes_of_their_own():
    """
    A node is a thin ROS shell over parts: it holds few attributes of its own.

    Each class in ``dmp_glde_ros/nodes`` may hold at most ``MAX_OWN_NODE_ATTRIBUTES`` (16)
    attributes besides its parts and ROS handles. The bound is what a shell needs and no
    more: its config and period, the state it reports (a state, a message, a fault reason, a
    few counters), a dirty flag for its status and a handful of handles kept for later. The
    executor node, made of parts, holds 9; the largest node today (the simulated robot,
    whose contact figures and command counters are its status) holds 16. A node that grows
    past it is gathering logic that belongs in a part (``nodes/<node>/<part>.py``) or in the
    core; the five-mixin executor of before held 42.
    """
    too_many = []
    for path in sorted((REPO / 'dmp_glde_ros' / 'nodes').rglob('*.py')):
        tree = ast.parse(path.read_text(encoding='utf-8'))
        for cls in (n for n in ast.walk(tree) if isinstance(n, ast.ClassDef)):
            own = _own_attributes(cls)
            if len(own) > MAX_OWN_NODE_ATTRIBUTES:
                too_many.append(f'{path.relative_to(REPO)}: {cls.name} holds {len(own)} '
                                f'attributes of its own (at most {MAX_OWN_NODE_ATTRIBUTES}): '
                                f'{sorted(own)}')
    assert not too_many, '\n'.join(too_many)


def test_the_attribute_count_sees_through_parts_and_handles():
    """The counting helper counts state, not parts or ROS handles (a planted class)."""
    planted = ast.parse(
        'class Shell:\n'
        '    def __init__(self, given, factor):\n'
        '        self.given = given\n'
        '        self.scaled = 2 * factor\n'
        '        self.part = Part(1)\n'
        '        self.other = module.Part()\n'
        '        self.pub = self.create_publisher(1)\n'
        '        self.later = None\n'
        '        self.later = Thing()\n'
        '        self.count = 0\n'
        '        self.count += 1\n'
        '        self.a, self.b = 1, 2\n'
        '        self.unset = None\n'
        '        self.mixed = Part()\n'
        '        self.mixed = 3\n').body[0]
    assert _own_attributes(planted) == {'count', 'a', 'b', 'unset', 'mixed', 'scaled'}
