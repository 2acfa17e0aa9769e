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
The trained model (`Model`: a DMP with its metadata) and its versioned JSON text.

The file is one JSON object::

    {"format": "dmp_glde_ros/model", "version": 2,
     "formulation": "sct", "tau": 1.2, "start": [...], "goal": [...],
     "lds": {"spring_constant": [...], "damping": [...], "goal_rate": [...],
             "inflection_ratio": [...], "goal_shape": [...]},
     "forcing": {"centers": [...], "widths": [...], "weights": [[...], ...]} | null,
     "space": "joint" | "cartesian" | "generic", "names": [...], "frame_id": "...",
     "start_orientation": [x, y, z, w] | null, "goal_orientation": [x, y, z, w] | null,
     "orientation_dmp": {...} | null,
     "parametric": {...} | null, "training": {...}}

Version 2 added ``orientation_dmp``, the learned orientation of a Cartesian model
(``dmp_glde_ros.core.orientation.model``); version-1 files still load, without it.

Floats are written with ``repr`` precision, so a dumps/loads round trip is exact. Loading
validates every field and names the first one that is wrong: text size and nesting depth
are limited before parsing (in memory and time linear in the text: `json_depth`), names are
at most ``MAX_NAME_CHARS`` long, every number must be finite, and every DMP number must lie
within the plausibility bounds of ``core.model.plausibility`` (docs/model_files.md). Reading
and writing files (atomically) is ``dmp_glde_ros.io.model_files``; this module only
converts.
"""
from __future__ import annotations

from dataclasses import dataclass, field
import enum
import json
import math
from typing import Any, Dict, Optional

from dmp_glde_ros.core.model.dmp import Dmp
from dmp_glde_ros.core.model.forcing import ForcingTerm, RbfBasis
from dmp_glde_ros.core.model.formulations import Formulation, LDS_FIELDS
from dmp_glde_ros.core.model.lds import LdsParameters
from dmp_glde_ros.core.model.plausibility import check_bounds, MAX_JSON_DEPTH, MAX_MODEL_CHARS
from dmp_glde_ros.core.model.plausibility import MAX_JSON_CONTAINERS, MAX_JSON_VALUES
from dmp_glde_ros.core.model.plausibility import MAX_NAME_CHARS
from dmp_glde_ros.core.orientation.model import orientation_from_dict, orientation_to_dict
from dmp_glde_ros.core.orientation.rotations import check_unit
from dmp_glde_ros.core.validation import check_finite_array
import numpy as np

FORMAT = 'dmp_glde_ros/model'
VERSION = 2
READABLE_VERSIONS = (1, 2)


class Space(enum.Enum):
    """What the model's dimensions are: joint positions, a Cartesian position, or unspecified."""

    JOINT = 'joint'
    CARTESIAN = 'cartesian'
    GENERIC = 'generic'


@dataclass(frozen=True)
class Model:
    """
    A DMP plus what a robot needs to play it.

    Attributes
    ----------
    dmp : the DMP (formulation, LDS parameters, forcing term, tau, start, goal)
    space : Space of the dimensions
    names : joint names (JOINT) or axis names, one per dimension, may be empty
    frame_id : frame of Cartesian positions
    start_orientation, goal_orientation : unit quaternions (x, y, z, w) or None
    parametric : JSON-able description of a parametric model (task parameter -> weights),
        or None; see ``dmp_glde_ros.core.parametric.parametric_dmp``
    training : JSON-able record of how the model was trained (optimizer, costs, demos)
    orientation : the learned orientation (an ``OrientationDmp`` from start_orientation to
        goal_orientation), or None: the orientation is slerped by the progress (version 1)

    """

    dmp: Dmp
    space: Space = Space.GENERIC
    names: tuple = ()
    frame_id: str = ''
    start_orientation: Optional[np.ndarray] = None
    goal_orientation: Optional[np.ndarray] = None
    parametric: Optional[Dict[str, Any]] = None
    training: Dict[str, Any] = field(default_factory=dict)
    orientation: Optional[Any] = None

    def __post_init__(self) -> None:
        object.__setattr__(self, 'space', Space(self.space))
        names = tuple(str(n) for n in self.names)
        if names and len(names) != self.dmp.n_dims:
            raise ValueError(f'names has {len(names)} entries for {self.dmp.n_dims} dimensions')
        if len(set(names)) != len(names):
            raise ValueError(f'names must be unique, got {list(names)}')
        object.__setattr__(self, 'names', names)
        for attr in ('start_orientation', 'goal_orientation'):
            q = getattr(self, attr)
            if q is not None:
                q = check_unit(attr, q)
                q.setflags(write=False)
                object.__setattr__(self, attr, q)


def model_to_dict(model: Model) -> Dict[str, Any]:
    """Return the JSON-able dict of ``model`` (exact float round trip)."""
    dmp = model.dmp
    forcing = None
    if dmp.forcing is not None:
        forcing = {'centers': dmp.forcing.basis.centers.tolist(),
                   'widths': dmp.forcing.basis.widths.tolist(),
                   'weights': dmp.forcing.weights.tolist()}

    def quat(q):
        return None if q is None else np.asarray(q).tolist()

    return {
        'format': FORMAT, 'version': VERSION,
        'formulation': dmp.formulation.value, 'tau': dmp.tau,
        'start': dmp.start.tolist(), 'goal': dmp.goal.tolist(),
        'lds': dmp.lds.as_dict(), 'forcing': forcing,
        'space': model.space.value, 'names': list(model.names), 'frame_id': model.frame_id,
        'start_orientation': quat(model.start_orientation),
        'goal_orientation': quat(model.goal_orientation),
        'orientation_dmp': orientation_to_dict(model.orientation),
        'parametric': model.parametric, 'training': model.training,
    }


def _field(data: Dict[str, Any], key: str, where: str = ''):
    if key not in data:
        raise ValueError(f'model field {where}{key!r} is missing')
    return data[key]


def _floats(value, key: str, ndim: int, length: Optional[int] = None) -> np.ndarray:
    shape = (length,) + (None,) * (ndim - 1) if length is not None else (None,) * ndim
    arr = check_finite_array(f'model field {key!r}', value, shape)
    if arr.size == 0:
        raise ValueError(f'model field {key!r} must be a non-empty {ndim}-D list of numbers')
    return arr


def model_from_dict(data: Any) -> Model:
    """
    Validate ``data`` (a parsed model file) and build the Model.

    Raises
    ------
    ValueError
        Naming the first field that is missing, of the wrong type or out of range, or the
        format/version when the file is not a model of a version this code reads.

    """
    if not isinstance(data, dict):
        raise ValueError('model file must hold a JSON object')
    if data.get('format') != FORMAT:
        raise ValueError(f'model field \'format\' must be {FORMAT!r}, got {data.get("format")!r}')
    version = data.get('version')
    if version not in READABLE_VERSIONS or isinstance(version, bool):
        raise ValueError(f'model version {version!r} is not supported (this code reads '
                         f'versions {list(READABLE_VERSIONS)})')
    formulation = Formulation.parse(_field(data, 'formulation'))
    tau = _field(data, 'tau')
    if isinstance(tau, bool) or not isinstance(tau, (int, float)) or not math.isfinite(tau) \
            or tau <= 0:
        raise ValueError(f"model field 'tau' must be a positive number, got {tau!r}")
    start = _floats(_field(data, 'start'), 'start', 1)
    n = start.size
    goal = _floats(_field(data, 'goal'), 'goal', 1, n)
    lds_data = _field(data, 'lds')
    if not isinstance(lds_data, dict):
        raise ValueError("model field 'lds' must be an object")
    lds_values = {name: _floats(_field(lds_data, name, 'lds.'), f'lds.{name}', 1, n)
                  for name in LDS_FIELDS}
    try:
        lds = LdsParameters(**lds_values)
    except ValueError as exc:
        raise ValueError(f"model field 'lds': {exc}") from None
    forcing = None
    forcing_data = _field(data, 'forcing')
    if forcing_data is not None:
        if not isinstance(forcing_data, dict):
            raise ValueError("model field 'forcing' must be an object or null")
        centers = _floats(_field(forcing_data, 'centers', 'forcing.'), 'forcing.centers', 1)
        widths = _floats(_field(forcing_data, 'widths', 'forcing.'), 'forcing.widths', 1,
                         centers.size)
        weights = _floats(_field(forcing_data, 'weights', 'forcing.'), 'forcing.weights', 2, n)
        try:
            forcing = ForcingTerm(RbfBasis(centers, widths), weights)
        except ValueError as exc:
            raise ValueError(f"model field 'forcing': {exc}") from None
    try:
        space = Space(data.get('space', 'generic'))
    except ValueError:
        raise ValueError(f"model field 'space' must be one of "
                         f'{[s.value for s in Space]}, got {data.get("space")!r}') from None
    names = data.get('names', [])
    if not isinstance(names, list) or not all(isinstance(x, str) for x in names):
        raise ValueError("model field 'names' must be a list of strings")
    frame_id = data.get('frame_id', '')
    if not isinstance(frame_id, str):
        raise ValueError("model field 'frame_id' must be a string")
    # Names go into every setpoint message and log line: a megabyte of them is no name.
    for key, text in [('frame_id', frame_id)] + [('names', n) for n in names]:
        if len(text) > MAX_NAME_CHARS:
            raise ValueError(f'model field {key!r} holds a name of {len(text)} characters (at '
                             f'most {MAX_NAME_CHARS} are accepted)')
    orientations = {}
    for key in ('start_orientation', 'goal_orientation'):
        value = data.get(key)
        orientations[key] = None if value is None else _floats(value, key, 1, 4)
    parametric = data.get('parametric')
    if parametric is not None and not isinstance(parametric, dict):
        raise ValueError("model field 'parametric' must be an object or null")
    training = data.get('training', {})
    if not isinstance(training, dict):
        raise ValueError("model field 'training' must be an object")
    try:
        dmp = Dmp(formulation, float(tau), start, goal, lds, forcing)
    except ValueError as exc:
        raise ValueError(f'model: {exc}') from None
    check_bounds(dmp)
    orientation = orientation_from_dict(data.get('orientation_dmp'), formulation, float(tau),
                                        orientations['start_orientation'],
                                        orientations['goal_orientation'])
    try:
        return Model(dmp, space, tuple(names), frame_id, orientations['start_orientation'],
                     orientations['goal_orientation'], parametric, training, orientation)
    except ValueError as exc:
        raise ValueError(f'model: {exc}') from None


# ------------------------------------------------------------------ files


def dumps(model: Model) -> str:
    """Return the model as a JSON string (what the trainer publishes on its model topic)."""
    return json.dumps(model_to_dict(model), indent=1, allow_nan=False)


_OPEN = np.zeros(256, dtype=np.int8)
_OPEN[[ord('['), ord('{')]] = 1
_OPEN[[ord(']'), ord('}')]] = -1
#: Every byte but brackets, quotes, commas and colons: deleted before counting.
_NOT_SKELETON = bytes(sorted(set(range(256)) - set(b'[]{}",:')))
_DEPTH_CHUNK = 1 << 20  # bytes of the skeleton per vectorized step


@dataclass(frozen=True)
class JsonShape:
    """What `json_shape` counts in a JSON text (outside its strings)."""

    depth: int  # deepest nesting of arrays/objects
    containers: int  # arrays and objects
    values: int  # an upper bound on the values and keys (what parsing allocates)


def json_shape(text: str | bytes, max_depth: Optional[int] = None,
               max_containers: Optional[int] = None,
               max_values: Optional[int] = None) -> JsonShape:
    """
    Count the nesting, containers and values of ``text`` without parsing it.

    Memory and time are linear in the text and small: the text is reduced (in C) to its
    skeleton of brackets, quotes, commas and colons (escaped backslashes and quotes removed
    first: escapes pair up from the left, as in JSON), then counted in chunks of
    `_DEPTH_CHUNK` bytes, strings skipped. The count stops at the first chunk past any of
    the limits given (its counts are then only known to exceed that limit). Text that is not
    JSON gets counts too, not an error.
    """
    data = text.encode('utf-8', 'surrogatepass') if isinstance(text, str) else bytes(text)
    if b'\\' in data:
        data = data.replace(b'\\\\', b'').replace(b'\\"', b'')
    data = data.translate(None, _NOT_SKELETON)
    depth = deepest = inside = containers = separators = 0
    for start in range(0, len(data), _DEPTH_CHUNK):
        chunk = np.frombuffer(data, dtype=np.uint8, offset=start,
                              count=min(_DEPTH_CHUNK, len(data) - start))
        quote = chunk == ord('"')
        outside = ((np.cumsum(quote, dtype=np.int32) + inside) & 1) == 0
        steps = np.where(outside, _OPEN[chunk], 0).astype(np.int32)
        levels = np.cumsum(steps, dtype=np.int32)
        levels += depth
        deepest = max(deepest, int(levels.max()))
        depth, inside = int(levels[-1]), int(not outside[-1])
        containers += int(np.count_nonzero(steps == 1))
        separator = (chunk == ord(',')) | (chunk == ord(':'))
        separators += int(np.count_nonzero(outside & separator))
        if any(limit is not None and count > limit for count, limit in (
                (deepest, max_depth), (containers, max_containers),
                (containers + separators + 1, max_values))):
            break
    return JsonShape(deepest, containers, containers + separators + 1)


def json_depth(text: str | bytes, limit: Optional[int] = None) -> int:
    """Return the deepest nesting of arrays/objects in ``text`` (`json_shape`'s depth)."""
    return json_shape(text, max_depth=limit).depth


def _finite_float(literal: str) -> float:
    value = float(literal)
    if not math.isfinite(value):
        raise ValueError(f'model has a number out of the float range: {literal[:40]}')
    return value


def _int(literal: str):
    # Huge integers become floats (then bounded like any number); no 4300-digit conversions.
    return int(literal) if len(literal) <= 18 else _finite_float(literal)


def _no_constant(name: str):
    raise ValueError(f'model has a non-finite number ({name}); every number must be finite')


def loads(text: str) -> Model:
    """
    Parse and validate a model from a JSON string.

    The text must be at most ``MAX_MODEL_CHARS`` characters, nest arrays/objects at most
    ``MAX_JSON_DEPTH`` deep and hold at most ``MAX_JSON_CONTAINERS`` arrays/objects and
    ``MAX_JSON_VALUES`` values (`json_shape`, before parsing: what parsing allocates is then
    bounded); NaN, Infinity and numbers beyond the float range are refused; then
    ``model_from_dict`` validates every field.

    Raises
    ------
    ValueError
        With one sentence: too large, too deep, too many values, not JSON, a non-finite
        number, or the first
        invalid field. Nothing else escapes (no RecursionError, no MemoryError from nesting).

    """
    if not isinstance(text, str):
        raise ValueError(f'model must be a JSON string, got {type(text).__name__}')
    if len(text) > MAX_MODEL_CHARS:
        raise ValueError(f'model is too large: {len(text)} characters (at most '
                         f'{MAX_MODEL_CHARS} are accepted)')
    shape = json_shape(text, MAX_JSON_DEPTH, MAX_JSON_CONTAINERS, MAX_JSON_VALUES)
    if shape.depth > MAX_JSON_DEPTH:
        raise ValueError(f'model nests arrays/objects at least {shape.depth} deep (at most '
                         f'{MAX_JSON_DEPTH} is accepted)')
    for what, count, limit in (('arrays/objects', shape.containers, MAX_JSON_CONTAINERS),
                               ('values', shape.values, MAX_JSON_VALUES)):
        if count > limit:
            raise ValueError(f'model holds more than {limit} {what} (at least {count}): too '
                             'many to parse')
    try:
        data = json.loads(text, parse_float=_finite_float, parse_int=_int,
                          parse_constant=_no_constant)
    except json.JSONDecodeError as exc:
        raise ValueError(f'model is not valid JSON: {exc}') from None
    except (RecursionError, MemoryError):
        raise ValueError('model is not valid JSON: it nests too deep') from None
    return model_from_dict(data)
