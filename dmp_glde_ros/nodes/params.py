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
One declarative parameter schema per node, in the spirit of generate_parameter_library.

A node lists its parameters once as ``ParamSpec``s; ``declare(node, schema)`` declares them
with descriptions and ranges, ``read(node, schema)`` returns validated values as a dict, and
``install_validation(node, schema)`` rejects invalid runtime changes (``ros2 param set``) with a
reason instead of letting a bad value reach the node's logic. An integer given for a double
parameter (``rate_hz: 100`` in a YAML file, ``-p rate_hz:=100``, ``ros2 param set ... 100``)
is taken as that double, and integers in a double array likewise: YAML and the command line
type ``100`` as an integer, and refusing it would be a trap.
"""
from __future__ import annotations

import copy
from dataclasses import dataclass
import enum
import math
from typing import Any, Dict, Iterable, Optional, Sequence, Tuple

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                SetParametersResult)
from rclpy.exceptions import ParameterUninitializedException
from rclpy.node import Node
from rclpy.parameter import Parameter


class Kind(enum.Enum):
    """Parameter types we use, mapped to rclpy's."""

    BOOL = Parameter.Type.BOOL
    INTEGER = Parameter.Type.INTEGER
    DOUBLE = Parameter.Type.DOUBLE
    STRING = Parameter.Type.STRING
    STRING_ARRAY = Parameter.Type.STRING_ARRAY
    INTEGER_ARRAY = Parameter.Type.INTEGER_ARRAY
    DOUBLE_ARRAY = Parameter.Type.DOUBLE_ARRAY


@dataclass(frozen=True)
class ParamSpec:
    """
    One parameter: name, type, default, description and constraints.

    ``minimum``/``maximum`` bound numbers (and every element of numeric arrays);
    ``choices`` restricts strings; ``refused`` maps values that are not choices any more to
    the reason they are refused (said instead of the list of choices); ``read_only``
    parameters can only be set at start-up.
    """

    name: str
    kind: Kind
    default: Any
    description: str
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    choices: Tuple[str, ...] = ()
    read_only: bool = False
    refused: Tuple[Tuple[str, str], ...] = ()

    def descriptor(self) -> ParameterDescriptor:
        text = self.description
        if self.choices:
            text += f" (one of: {', '.join(self.choices)})"
        desc = ParameterDescriptor(description=text, read_only=self.read_only)
        if self.kind is Kind.DOUBLE and (self.minimum is not None or self.maximum is not None):
            desc.floating_point_range = [FloatingPointRange(
                from_value=float(-1e308 if self.minimum is None else self.minimum),
                to_value=float(1e308 if self.maximum is None else self.maximum), step=0.0)]
        if self.kind is Kind.INTEGER and (self.minimum is not None or self.maximum is not None):
            desc.integer_range = [IntegerRange(
                from_value=int(-2 ** 62 if self.minimum is None else self.minimum),
                to_value=int(2 ** 62 if self.maximum is None else self.maximum), step=1)]
        return desc

    def check(self, value: Any) -> Any:
        """
        Return ``value`` converted to this parameter's Python type.

        Raises
        ------
        ValueError
            Naming the parameter and the bad value.

        """
        name = self.name
        kind = self.kind
        if kind is Kind.BOOL:
            if not isinstance(value, bool):
                raise ValueError(f'parameter {name!r} must be a bool, got {value!r}')
            return value
        if kind in (Kind.INTEGER, Kind.DOUBLE):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise ValueError(f'parameter {name!r} must be a number, got {value!r}')
            value = int(value) if kind is Kind.INTEGER else float(value)
            self._check_number(value)
            return value
        if kind is Kind.STRING:
            if not isinstance(value, str):
                raise ValueError(f'parameter {name!r} must be a string, got {value!r}')
            reason = dict(self.refused).get(value)
            if reason is not None:
                raise ValueError(f'parameter {name!r}: {value!r} is refused: {reason}; use one '
                                 f'of {list(self.choices)}')
            if self.choices and value not in self.choices:
                raise ValueError(f'parameter {name!r} must be one of {list(self.choices)}, '
                                 f'got {value!r}')
            return value
        items = list(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') \
            else None
        if items is None:
            raise ValueError(f'parameter {name!r} must be a list, got {value!r}')
        if kind is Kind.STRING_ARRAY:
            if not all(isinstance(x, str) for x in items):
                raise ValueError(f'parameter {name!r} must be a list of strings, got {items!r}')
            return items
        out = []
        for x in items:
            if isinstance(x, bool) or not isinstance(x, (int, float)):
                raise ValueError(f'parameter {name!r} must be a list of numbers, got {items!r}')
            x = int(x) if kind is Kind.INTEGER_ARRAY else float(x)
            self._check_number(x)
            out.append(x)
        return out

    def _check_number(self, value: float) -> None:
        if isinstance(value, float) and not math.isfinite(value):
            raise ValueError(f'parameter {self.name!r} must be finite, got {value!r}')
        if self.minimum is not None and value < self.minimum:
            raise ValueError(f'parameter {self.name!r} must be >= {self.minimum}, got {value!r}')
        if self.maximum is not None and value > self.maximum:
            raise ValueError(f'parameter {self.name!r} must be <= {self.maximum}, got {value!r}')


_WIDENED = {Kind.DOUBLE: (Parameter.Type.INTEGER, float),
            Kind.DOUBLE_ARRAY: (Parameter.Type.INTEGER_ARRAY, lambda v: [float(x) for x in v])}


def _widened(spec: ParamSpec, param: Parameter) -> Parameter:
    """Return ``param`` as ``spec``'s double (array) if it is an integer (array), else as is."""
    widen = _WIDENED.get(spec.kind)
    if widen is None or param.type_ != widen[0]:
        return param
    return Parameter(param.name, spec.kind.value, widen[1](param.value))


def _widen_integers(node: Node, schema: Sequence[ParamSpec]) -> None:
    """Take integers for doubles, in the overrides now and in runtime changes from now on."""
    by_name = {spec.name: spec for spec in schema}
    overrides = getattr(node, '_parameter_overrides', {})
    for name, param in list(overrides.items()):
        if name in by_name:
            overrides[name] = _widened(by_name[name], param)

    def pre_set(parameters):
        return [_widened(by_name[p.name], p) if p.name in by_name else p for p in parameters]

    node.add_pre_set_parameters_callback(pre_set)


def declare(node: Node, schema: Sequence[ParamSpec]) -> None:
    """
    Declare every parameter of ``schema`` on ``node`` (overrides from --params-file apply).

    Overrides that name no parameter of the schema (a typo in a params file) are logged as a
    warning rather than silently ignored. Integers given for doubles are taken as doubles
    (see the module docstring).
    """
    _widen_integers(node, schema)
    for spec in schema:
        empty_array = isinstance(spec.default, (list, tuple)) and len(spec.default) == 0
        if not empty_array:
            node.declare_parameter(spec.name, spec.default, spec.descriptor())
            continue
        # An empty list has no type of its own in rclpy: declare the type, then give it a typed
        # empty value unless an override did, so that get/list/dump services can read it. A
        # read-only one is declared writable for that, then made read-only.
        descriptor = spec.descriptor()
        writable = copy.deepcopy(descriptor)
        writable.read_only = False
        node.declare_parameter(spec.name, spec.kind.value,
                               writable if spec.read_only else descriptor)
        try:
            node.get_parameter(spec.name)
        except ParameterUninitializedException:
            node.set_parameters([Parameter(spec.name, spec.kind.value, [])])
        if spec.read_only:
            declared = copy.deepcopy(node.describe_parameter(spec.name))  # with its type
            declared.read_only = True
            node.set_descriptor(spec.name, declared)
    names = {spec.name for spec in schema}
    unknown = sorted(n for n in getattr(node, '_parameter_overrides', {})
                     if n not in names and n != 'use_sim_time')
    if unknown:
        node.get_logger().warning(f'ignoring unknown parameter(s) {unknown}; known: '
                                  f'{sorted(names)}')


def read(node: Node, schema: Iterable[ParamSpec]) -> Dict[str, Any]:
    """
    Return current values of ``schema``'s parameters, validated.

    Raises
    ------
    ValueError
        Naming the first invalid parameter.

    """
    values = {}
    for spec in schema:
        try:
            value = node.get_parameter(spec.name).value
        except ParameterUninitializedException:
            value = list(spec.default)
        values[spec.name] = spec.check(value)
    return values


def install_validation(node: Node, schema: Sequence[ParamSpec]) -> None:
    """Reject runtime parameter changes that do not pass their spec, with the reason."""
    by_name = {spec.name: spec for spec in schema}

    def on_set(params) -> SetParametersResult:
        for param in params:
            spec = by_name.get(param.name)
            if spec is None:
                continue
            try:
                spec.check(param.value)
            except ValueError as exc:
                return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    node.add_on_set_parameters_callback(on_set)


def schema_table(schema: Sequence[ParamSpec]) -> str:
    """
    Return the schema as the markdown table of the node's page in docs/, one row each.

    The ``runtime`` column says whether ``ros2 param set`` can change the parameter while
    the node runs (``no`` for ``read_only`` ones, which are set at start-up only).
    """
    lines = ['| parameter | type | default | runtime | description |', '|---|---|---|---|---|']
    for spec in schema:
        default = spec.default if spec.default != '' else "''"
        runtime = 'no' if spec.read_only else 'yes'
        lines.append(f'| `{spec.name}` | {spec.kind.name.lower()} | `{default}` | {runtime} | '
                     f'{spec.descriptor().description} |')
    return '\n'.join(lines)
