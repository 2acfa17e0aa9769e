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
Where the executor's models come from: `ModelSource`, a part of `ExecutorNode`.

From ``model_path`` (re-read when the file changes) or the trainer's topic, checked (kind,
bounds, the movement it makes) before the node installs one. A model that arrives while a
movement runs waits as ``pending`` until it ends. The part holds no ROS handle: the node gives
it the config, its logger and the callable that wires a model in (topics of its kind).
"""
from __future__ import annotations

import os
import sys
from typing import Callable, Optional, Tuple

from dmp_glde_ros.core import parametric
from dmp_glde_ros.core.model import plausibility
from dmp_glde_ros.core.model.model import Model, Space
from dmp_glde_ros.io import model_files
from dmp_glde_ros.nodes.executor.model_checks import check_movement, motion_bounds, motion_limits
from dmp_glde_ros.nodes.executor.model_worker import enclave_of, ModelListener
from dmp_glde_ros.nodes.executor.params import ExecutorConfig
from dmp_glde_ros.nodes.executor.texts import brief

__all__ = ['ModelSource', 'NOT_A_MODEL']

#: What a model_path refusal says of a file that is not a model file of this package.
NOT_A_MODEL = 'cannot read model (not a readable model file of this package)'


def _file_signature(path: str) -> Tuple[int, int, int]:
    """(inode, size, mtime ns) of ``path``: a model rewritten in place changes it."""
    st = os.stat(path)
    return st.st_ino, st.st_size, st.st_mtime_ns


def orientation_note(model: Model, kind: str) -> str:
    """Say in the install log how a pose model's orientation is played."""
    if kind != 'pose':
        return ''
    if model.orientation is not None:
        return ', learned orientation'
    return (', no learned orientation (a version-1 model file): the orientation is slerped '
            'from start to goal by the delayed-goal progress')


class ModelSource:
    """
    The current model, the one waiting for the movement to end, and why others were refused.

    Parameters
    ----------
    config
        Returns the node's current `ExecutorConfig`.
    logger
        The node's logger.
    wire
        ``wire(model, source, kind, same_robot)``: the node makes ``model`` the one it plays.

    """

    def __init__(self, config: Callable[[], ExecutorConfig], logger,
                 wire: Callable[[Model, str, str, bool], None]) -> None:
        self._config = config
        self._log = logger
        self._wire = wire
        self.model: Optional[Model] = None
        self.pending: Optional[Model] = None  # arrived while executing
        self.source = ''  # 'file <path>' or 'topic <name>'
        self.topic = ''  # model_topic resolved in the node's namespace (the node sets it)
        self.kind = ''  # the output kind the current model is played with
        self.path_error = ''  # why model_path cannot be used ('' if it can)
        self.error = ''  # why the last model offered was refused ('' if it was not)
        self._file: Tuple[str, Optional[tuple]] = ('', None)  # path, signature loaded
        self.listener: Optional[ModelListener] = None  # the model topic's, if there is one
        self._listener_error = ''

    def listen(self, topic: str, node_name: str, namespace: str) -> None:
        """
        Take models from ``topic`` (resolved) through a `ModelListener` process from now on.

        Never in the node's process: rclpy takes a message with the interpreter held (a 15 MB
        model stalled the tick 37-49 ms even on a thread of its own); see ``model_worker``.
        """
        self.topic = topic
        self.listener = ModelListener(topic, node_name, namespace, motion_bounds(self._config()),
                                      enclave_of(sys.argv))
        self.listener.ensure_running()

    def take_listened(self, executing: bool) -> bool:
        """`offer_all` what the listener parsed since; False if one was refused."""
        if self.listener is None:
            return True
        results = self.listener.results()
        if self.listener.error != self._listener_error:  # it died: said once, then restarted
            self._listener_error = self.listener.error
            self._log.error(f'{self._listener_error}; starting a new one')
        return self.offer_all(results, executing)

    def close(self) -> None:
        """Stop the listener process (at node shutdown)."""
        if self.listener is not None:
            self.listener.close()

    def output_kind(self, model: Model) -> str:
        """Return the output kind ``model`` is played with ('pose' or 'joint_trajectory')."""
        kind = self._config().output_kind
        if kind == 'auto':
            # A generic 3-D model without joint names (fit on dataset files) is a position
            # x, y, z: it is played as poses.
            generic_xyz = (model.space is Space.GENERIC and not model.names
                           and model.dmp.n_dims == 3)
            kind = ('pose' if model.space is Space.CARTESIAN or generic_xyz
                    else 'joint_trajectory')
        return kind

    def check(self, model: Model) -> None:
        """Raise ValueError if ``model`` cannot be played here (kind) or is implausible."""
        check_movement(model, motion_bounds(self._config()))
        self.check_kind(model)

    def check_kind(self, model: Model) -> None:
        """Raise ValueError if ``model`` cannot be played with the configured output kind."""
        kind = self.output_kind(model)
        if kind == 'pose' and model.dmp.n_dims != 3:
            raise ValueError(f'pose output needs a 3-D Cartesian model, this one has '
                             f'{model.dmp.n_dims} dimensions')
        if kind == 'joint_trajectory' and not model.names:
            raise ValueError(f'joint_trajectory output needs joint names; the model '
                             f'({model.space.value}, {model.dmp.n_dims} dimensions) has none'
                             + ('' if model.dmp.n_dims != 3 else
                                ' (output_kind pose plays it as x, y, z)'))

    def dmp_for(self, model: Model, task_parameter, cfg: ExecutorConfig):
        """
        Return the DMP to play (a parametric model's for ``task_parameter``), checked.

        A generated DMP gets every movement check; and whenever ``time_scale`` speeds the
        movement up (< 1), the absolute bounds are checked again as it will be played (the
        model in hand passed them at its own tau).
        """
        source = parametric.dmp_for_model(model, task_parameter, cfg.allow_extrapolation)
        generated = source is not model.dmp
        if generated:
            plausibility.check_bounds(source)
        if generated or cfg.time_scale < 1.0:
            plausibility.check_rollout(source, model.training.get(plausibility.PEAKS_KEY),
                                       space=model.space,
                                       limits=motion_limits(model.space, motion_bounds(cfg)),
                                       time_scale=cfg.time_scale)
        return source

    def load_path(self, path: str) -> str:
        """
        Install ``path`` if it is new or its file changed; return why not ('' if fine).

        The refusal of a file that is not a model file of this package (missing, unreadable,
        a directory, not JSON, no model format marker) is only "cannot read model": it
        echoes nothing of the file and does not tell one case from another. Validation
        errors of a file that declares the model format are said, capped.
        """
        try:
            signature = _file_signature(path)
        except OSError:
            signature, error = None, NOT_A_MODEL
        else:
            if (path, signature) == self._file and not self.path_error:
                return ''
            try:
                model = model_files.load(path)
                self.check(model)
                error = ''
            except ValueError as exc:
                error = brief(str(exc)) if model_files.declares_format(path) else NOT_A_MODEL
        self._file = (path, signature)
        if error:
            self.path_error = f'cannot use model_path {brief(path, 200)}: {error}'
            self._log.error(f'{self.path_error}; keeping {self.source or "no model"}')
            return self.path_error
        self.path_error = ''
        self.install(model, f'file {path}')
        return ''

    def offer(self, parsed: Tuple[Optional[Model], str], topic: str, executing: bool) -> bool:
        """
        Take a parsed model message: installed, or pending while ``executing``.

        ``parsed``: (model, '') or (None, why it was refused) from `parse_model_message`
        (movement checked). Returns False if refused (``error`` says why, capped).
        """
        model, error = parsed
        if model is not None:
            try:
                self.check_kind(model)
            except ValueError as exc:
                error = str(exc)
        if error:
            error = brief(error)
            self._log.warning(f'ignoring model from {topic}: {error}; keeping '
                              f'{self.source or "no model"}')
            self.error = f'ignored the model from {topic}: {error}'
            return False
        if executing:
            self.pending = model
            self._log.info('new model received; it replaces the current one when this '
                           'movement ends')
        else:
            self.install(model, f'topic {topic}')
        return True

    def first(self, cfg: ExecutorConfig) -> str:
        """Load ``model_path`` at start-up if set; log what is missing; return its refusal."""
        error = self.load_path(cfg.model_path) if cfg.model_path else ''
        if self.model is None:
            topic = self.topic or cfg.model_topic or 'a model topic'
            self._log.info(f'no model yet: set model_path or publish one on {topic}'
                           + (f' (model_path: {error})' if error else ''))
        return error

    def offer_all(self, results, executing: bool) -> bool:
        """`offer` each parsed message (None: still parsing); False if one was refused."""
        topic = self.topic or self._config().model_topic
        refused = [parsed for parsed in results
                   if parsed is not None and not self.offer(parsed, topic, executing)]
        return not refused

    def install(self, model: Model, source: str) -> None:
        """Make ``model`` current (its kind checked again: the config may have changed)."""
        self.check_kind(model)
        kind = self.output_kind(model)
        same_robot = (self.model is not None and model.names == self.model.names
                      and kind == self.kind)
        self.model, self.source, self.kind, self.error = model, source, kind, ''
        self._log.info(f'model from {source}: {model.dmp.formulation.value}, '
                       f'{model.dmp.n_dims} dimensions, tau {model.dmp.tau:.3g} s, '
                       f'output {kind}' + orientation_note(model, kind))
        self._wire(model, source, kind, same_robot)

    def install_pending(self) -> None:
        """Install the model that waited for the movement to end, if one did."""
        if self.pending is not None:
            model, self.pending = self.pending, None
            self.install(model, f'topic {self.topic or self._config().model_topic}')

    def current(self, cfg: ExecutorConfig) -> Model:
        """Return the model to play now (re-reading model_path if its file changed)."""
        if cfg.model_path and self.load_path(cfg.model_path):
            raise ValueError(f'{self.path_error}; not playing {self.source or "any model"} '
                             'instead')
        self.install_pending()
        if self.model is None:
            raise ValueError(self.error or 'no model: set model_path or publish one on '
                             f'{self.topic or cfg.model_topic or "a model topic"}')
        return self.model
