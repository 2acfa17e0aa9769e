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
The ``trainer`` node: train DMPs from rosbag2 recordings through a service.

Services (``std_srvs/Trigger``):
    ``~/train``         train on the configured bags (plus the ones recorded live); the reply
                        is one line: demonstrations used, cost before -> after, RMSE, model path.
    ``~/record_start``  record the demonstration topic into a new bag;
    ``~/record_stop``   close that bag and add it to the training set.
Topics: ``~/model`` (``std_msgs/String``, model JSON, latched), ``~/progress``
(``std_msgs/String``, one JSON object per event, e.g. each optimizer update's cost).

A thin shell over plain parts: the training run is ROS-free (`dmp_glde_ros.io.training_job`
around the core pipeline); this node converts parameters (`.params.SCHEMA`) into a
`TrainingConfig`, runs it on a thread of its own (the node's callbacks, recording among them,
go on) and publishes the model as soon as it is saved, before the optional report. Live
recording is the `Recorder` of `.recording`. The node spins on a ``SingleThreadedExecutor``
(`runner.spin_node`): rclpy 7.1's ``MultiThreadedExecutor`` starves subscriptions (a
recording kept 31 of ~2500 messages). Recordings go through a `RecordingJournal` (a kill -9
loses at most the last second; the next start recovers them, see `TrainerNode.destroy_node`
for a clean shutdown). docs/training.md documents all of it.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import json
import os
import sys
import threading
import time
import traceback
from typing import Any, Dict, List, Optional

from dmp_glde_ros.core import parametric
from dmp_glde_ros.core.model.model import dumps, Model
from dmp_glde_ros.io import training_job
from dmp_glde_ros.io.demos import load_bags
from dmp_glde_ros.io.recording_journal import recover_interrupted
from dmp_glde_ros.nodes import params
from dmp_glde_ros.nodes.diagnostics import Health, NodeDiagnostics, WARN
from dmp_glde_ros.nodes.qos import LATCHED, RELIABLE
from dmp_glde_ros.nodes.runner import run_node, spin_node
from dmp_glde_ros.nodes.trainer.params import (as_parameter_names, default_model_path,
                                               resolve_bag_path, SCHEMA)
from dmp_glde_ros.nodes.trainer.recording import Recorder
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.task import Future
from std_msgs.msg import String
from std_srvs.srv import Trigger

NODE_NAME = 'trainer'
# At shutdown, how long a running training gets to notice the cancellation (it does at its
# next progress event: an optimizer update, a stage) before the node is destroyed anyway.
SHUTDOWN_WAIT_S = 5.0


@dataclass(frozen=True)
class TrainedParametric:
    """What the node publishes and replies after a parametric training."""

    model: Model
    message: str

    def summary(self) -> str:
        """Return the reply's one line."""
        return self.message


class TrainingCancelled(Exception):
    """Raised from the progress callback when the node shuts down during a training."""


class TrainerNode(Node):
    """
    Trains a model on ``~/train``; see the module docstring.

    Raises
    ------
    ValueError
        From the constructor, if the parameters (e.g. from --params-file) are invalid.

    """

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(NODE_NAME, **kwargs)
        try:
            params.declare(self, SCHEMA)
        except Exception as exc:  # rclpy raises its own types for bad overrides
            raise ValueError(f'invalid parameter: {exc}') from None
        params.install_validation(self, SCHEMA)
        self._config_from_parameters()  # fail at start-up, not at the first request
        self._train_lock = threading.Lock()
        self._report_thread: Optional[threading.Thread] = None
        self._training_since = 0.0
        self._stopping = threading.Event()
        # SIGINT/SIGTERM shut the context down at once, before destroy_node runs: stop
        # publishing from a running training then, not when the node is destroyed.
        self.context.on_shutdown(self._stopping.set)
        self._startup_notes = self._recover_recordings()
        train_group = ReentrantCallbackGroup()  # a second request must run, to be refused
        # Triggered by the training thread when it is done: wakes the executor, which then
        # resumes the awaiting ~/train callback and sends the reply.
        self._training_done = self.create_guard_condition(lambda: None,
                                                          callback_group=train_group)
        self._record_group = MutuallyExclusiveCallbackGroup()
        self.recorder = Recorder(self, self._record_group, self.publish_progress)
        self._progress_pub = self.create_publisher(String, '~/progress', RELIABLE)
        self._model_pub = self.create_publisher(String, '~/model', LATCHED)
        self.create_service(Trigger, '~/train', self._on_train, callback_group=train_group)
        self.create_service(Trigger, '~/record_start', self._on_record_start,
                            callback_group=self._record_group)
        self.create_service(Trigger, '~/record_stop', self._on_record_stop,
                            callback_group=self._record_group)
        self._last_training = ('', True)  # the last reply, and whether it succeeded
        self.diagnostics = NodeDiagnostics(self, 'training', self._health,
                                           hardware_id='trainer',
                                           callback_group=self._record_group)
        self.get_logger().info('ready: call ~/train to train on '
                               f'{self.get_parameter("bag_paths").value or "(no bags yet)"}')

    # -------------------------------------------------------------- training
    def _config_from_parameters(self, make_folder: bool = False
                                ) -> training_job.TrainingConfig:
        """Return the parameters as a run; ``make_folder``: create the default model folder."""
        values = params.read(self, SCHEMA)
        values['bag_paths'] = [resolve_bag_path(p) for p in values['bag_paths']]
        if not values['model_path']:
            values['model_path'] = default_model_path()
            if make_folder:
                os.makedirs(os.path.dirname(values['model_path']), exist_ok=True)
        return training_job.TrainingConfig.from_mapping(values)

    def _recover_recordings(self) -> List[str]:
        """Turn what a killed recorder left in the record folder into bags; log each."""
        try:
            folder = self._record_folder()
        except ValueError:
            return []
        notes = []
        for recovery in recover_interrupted(folder):
            text = recovery.describe()
            if recovery.bag is None:
                self.get_logger().warning(text)
            else:
                text += ' (not added to bag_paths: add it to train on it)'
                self.get_logger().info(text)
            notes.append(text)
        return notes

    def _health(self) -> Health:
        """Return the /diagnostics health: what the node does, the last training."""
        training = self._train_lock.locked()
        recording = self.recorder.recording
        state = ('training' if training else
                 f'recording {recording.topic}' if recording is not None else 'idle')
        message, ok = self._last_training
        health = Health(message=state, values={
            'state': state, 'last_training': message or 'none yet',
            'model': self.get_parameter('model_path').value or default_model_path()})
        if not ok:
            health.worse(WARN, f'last training failed: {message}')
        return health

    def _shutting_down(self) -> bool:
        return self._stopping.is_set() or not self.context.ok()

    def publish_progress(self, event: Dict[str, Any]) -> None:
        """Publish one ``~/progress`` event (nothing once the node is shutting down)."""
        if self._shutting_down():
            return
        try:
            self._progress_pub.publish(String(data=json.dumps(event)))
        except Exception:  # the context went down between the check and the call
            if not self._shutting_down():
                raise

    def _publish_model(self, model: Model) -> None:
        if self._shutting_down():
            raise TrainingCancelled('the node is shutting down')
        self._model_pub.publish(String(data=dumps(model)))

    def _publish_progress(self, event: Dict[str, Any]) -> None:
        if self._shutting_down():
            raise TrainingCancelled('the node is shutting down')
        if 'update' in event:
            # update i: cost of the search mean before update i (i = n_updates: final mean)
            self.get_logger().info(f'LDS update {event["update"]}/{event["n_updates"]}: '
                                   f'cost {event["cost"]:.6g}')
        elif event.get('stage') != 'done':
            self.get_logger().info(f'training: {event["stage"]}')
        self.publish_progress(event)

    async def _on_train(self, request: Trigger.Request, response: Trigger.Response
                        ) -> Trigger.Response:
        if not self._train_lock.acquire(blocking=False):
            response.success = False
            response.message = (f'refused: a training started '
                                f'{time.monotonic() - self._training_since:.1f} s ago is '
                                'still running; call ~/train again when it has replied')
            self.get_logger().warning(response.message)
            return response
        self._training_since = time.monotonic()
        notes, self._startup_notes = self._startup_notes, []
        done = Future()

        def work() -> None:
            try:
                self._train(response)
            finally:
                done.set_result(None)
                try:
                    self._training_done.trigger()
                except Exception:  # the node is being destroyed: nobody waits for a reply
                    pass
                self._train_lock.release()

        # Off the executor's thread: recording and the other services keep being served.
        threading.Thread(target=work, name='trainer_training', daemon=True).start()
        await done
        self._last_training = (response.message, response.success)
        if notes:
            response.message += ''.join(f'; at start-up: {n}' for n in notes)
        return response

    def _train(self, response: Trigger.Response) -> None:
        response.success = False
        try:
            config = self._config_from_parameters(make_folder=True)
            if config.parametric is not None:
                result = self._train_parametric(config)
                self._publish_model(result.model)
            else:
                # Saved, then published, then the reply; the optional report follows on a
                # thread of its own (logged when written, a warning if it fails).
                result = training_job.run(config, self._publish_progress,
                                          on_saved=lambda r: self._publish_model(r.model),
                                          on_report=self._on_report)
                self._report_thread = result.report_thread
        except TrainingCancelled as exc:
            response.message = f'training cancelled: {exc}'
            return
        except ValueError as exc:
            response.message = f'training failed: {as_parameter_names(str(exc))}'
            self.get_logger().error(response.message)
        except Exception as exc:  # a bug must not take the node down; say what happened
            if self._shutting_down():  # e.g. a publish just after SIGINT: not a bug
                response.message = 'training cancelled: the node is shutting down'
                return
            response.message = f'training failed unexpectedly: {type(exc).__name__}: {exc}'
            self.get_logger().error(f'{response.message}\n{traceback.format_exc()}')
        else:
            response.success = True
            response.message = result.summary()
            if any(n.startswith('warning:') for n in getattr(result, 'notes', ())):
                self.get_logger().warning(response.message)
            else:
                self.get_logger().info(response.message)
            return
        self.publish_progress({'stage': 'failed', 'message': response.message})

    def _on_report(self, path: str, note: str) -> None:
        """Log the background report's outcome and say it on ~/progress."""
        if self._shutting_down():
            return
        if note.startswith('warning:'):
            self.get_logger().warning(note)
        elif note:
            self.get_logger().info(note)
        else:
            self.get_logger().info(f'training report written to {path}')
        self.publish_progress({'stage': 'report_written' if path else 'report_failed',
                               'path': path, 'message': note})

    def _train_parametric(self, config: training_job.TrainingConfig) -> TrainedParametric:
        """Parametric mode of ~/train: the same bags, one task parameter per demonstration."""
        model = training_job.run_parametric(config, self._publish_progress)
        low, high = parametric.from_model(model).parameter_range
        n = len(model.training['demonstrations'])
        return TrainedParametric(model, (
            f'trained a parametric model on {n} demonstrations, task parameters '
            f'{low.tolist()} .. {high.tolist()}, model {config.model_path}'))

    # -------------------------------------------------------------- recording
    def _record_folder(self) -> str:
        folder = self.get_parameter('record_dir').value
        if not folder:
            model_path = self.get_parameter('model_path').value
            if not model_path:
                model_path = default_model_path()
                os.makedirs(os.path.dirname(model_path), exist_ok=True)
            folder = os.path.dirname(os.path.abspath(os.path.expanduser(model_path)))
        folder = os.path.expanduser(folder)
        if not os.path.isdir(folder):
            raise ValueError(f'record_dir {folder!r} does not exist')
        return folder

    def _on_record_start(self, request, response):
        response.success = False
        if self.recorder.recording is not None:
            running = self.recorder.recording
            response.message = (f'refused: already recording {running.topic} into '
                                f'{running.path}; call ~/record_stop first')
            return response
        try:
            recording = self.recorder.start(self.get_parameter('topic').value,
                                            self._record_folder(),
                                            self.get_parameter('record_storage').value)
        except ValueError as exc:
            response.message = f'cannot record: {exc}'
            self.get_logger().error(response.message)
            return response
        response.success = True
        response.message = (f'recording {recording.topic} ({recording.msgtype}) into '
                            f'{recording.path}')
        self.get_logger().info(response.message)
        return response

    def _on_record_stop(self, request, response):
        response.success = False
        recording, error = self.recorder.stop()
        if recording is None:
            response.message = 'not recording: call ~/record_start first'
            return response
        if error or recording.count == 0:
            response.message = error or (f'no message arrived on {recording.topic}; '
                                         'nothing recorded')
            self.get_logger().error(response.message)
            return response
        try:
            config = self._config_from_parameters()
            found = load_bags([recording.path], replace(config.demo, segments=()))
        except ValueError as exc:
            response.message = (f'recorded {recording.count} messages into {recording.path} '
                                'but it is not usable for training, so it was not added: '
                                f'{as_parameter_names(str(exc))}')
            self.get_logger().error(response.message)
            return response
        # The training set is the parameter, so `ros2 param get` shows what ~/train will use.
        bags = list(self.get_parameter('bag_paths').value or []) + [recording.path]
        self.set_parameters([Parameter('bag_paths', Parameter.Type.STRING_ARRAY, bags)])
        response.success = True
        response.message = (f'recorded {recording.count} messages of {recording.topic} into '
                            f'{recording.path} ({found.n_found} demonstration(s)); appended '
                            f'to bag_paths ({len(bags)} bag(s))')
        self.get_logger().info(response.message)
        return response

    def destroy_node(self) -> None:
        """
        Shut down cleanly: cancel a running training, close a recording into its bag.

        A training stops at its next progress event (`TrainingCancelled`); the node waits
        for it up to `SHUTDOWN_WAIT_S`. A recording in progress becomes its bag (not added
        to ``bag_paths``); if that fails, its journal stays and the next start recovers it.
        """
        self._stopping.set()
        if self._train_lock.acquire(timeout=SHUTDOWN_WAIT_S):
            self._train_lock.release()
        else:
            self.get_logger().warning(f'a training still runs after {SHUTDOWN_WAIT_S} s of '
                                      'shutdown; destroying the node anyway')
        if self._report_thread is not None:  # let a report being drawn finish its file
            self._report_thread.join(timeout=SHUTDOWN_WAIT_S)
        self.recorder.close_at_shutdown()
        super().destroy_node()


def main(args: Optional[List[str]] = None) -> int:
    """Entry point of the ``trainer`` executable; returns the exit code."""
    return run_node(NODE_NAME, TrainerNode, spin_node, args, SCHEMA)


if __name__ == '__main__':
    sys.exit(main())
