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

"""The ``trainer`` node: train DMPs from rosbag2 recordings through a service.

Services (``std_srvs/Trigger``):
    ``~/train``         train on the configured bags (plus the ones recorded live); the reply
                        is one line: demonstrations used, cost before -> after, RMSE, model path.
    ``~/record_start``  record the demonstration topic into a new bag;
    ``~/record_stop``   close that bag and add it to the training set.
Topics: ``~/model`` (``std_msgs/String``, model JSON, latched), ``~/progress``
(``std_msgs/String``, one JSON object per event, e.g. each optimizer update's cost).

The pipeline itself is ROS-free (`dmp_glde_ros.io.training_job`); this node converts
parameters into a `TrainingConfig`, runs it off the executor's other callbacks and
publishes the result.
"""
from __future__ import annotations

import datetime
import importlib
import json
import os
import queue
import sys
import threading
import time
import traceback
from typing import Any, Dict, List, Optional

import rclpy
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup, ReentrantCallbackGroup
from rclpy.executors import MultiThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String
from std_srvs.srv import Trigger

from dmp_glde_ros.core.model_io import dumps
from dmp_glde_ros.io import training_job
from dmp_glde_ros.nodes import params
from dmp_glde_ros.nodes.params import Kind, ParamSpec
from dmp_glde_ros.nodes.qos import LATCHED, RELIABLE
from dmp_glde_ros.nodes.runner import run_node, spin_until_shutdown

NODE_NAME = 'trainer'
RECORDABLE_TYPES = ('sensor_msgs/msg/JointState', 'geometry_msgs/msg/PoseStamped',
                    'tf2_msgs/msg/TFMessage', 'trajectory_msgs/msg/JointTrajectory')

SCHEMA = (
    ParamSpec('bag_paths', Kind.STRING_ARRAY, [], 'rosbag2 bags (directories, .db3 or .mcap) '
              'to train from; ~/record_stop appends the bag it recorded'),
    ParamSpec('topic', Kind.STRING, '', 'demonstration topic (empty: the only '
              'demonstration topic of each bag); also the topic ~/record_start records'),
    ParamSpec('joint_names', Kind.STRING_ARRAY, [], 'JointState/JointTrajectory: joints to '
              'use, in this order (empty: all, in the order of the first message)'),
    ParamSpec('parent_frame', Kind.STRING, '', '/tf: frame the demonstrated pose is '
              'expressed in'),
    ParamSpec('child_frame', Kind.STRING, '', '/tf: frame whose pose is demonstrated'),
    ParamSpec('time_base', Kind.STRING, 'header', 'header stamps (receive time where zero) '
              'or bag receive time', choices=training_job.TIME_BASES),
    ParamSpec('dt', Kind.DOUBLE, 0.01, 'resampling step, s', minimum=1e-4, maximum=1.0),
    ParamSpec('cutoff_hz', Kind.DOUBLE, 10.0, 'low-pass cutoff (Butterworth 3rd order, '
              'zero-phase), Hz; 0 turns filtering off', minimum=0.0),
    ParamSpec('non_finite', Kind.STRING, 'drop', 'drop NaN/inf samples or refuse the bag',
              choices=training_job.NON_FINITE),
    ParamSpec('rest_speed', Kind.DOUBLE, 0.0, 'speed below which the demonstrator is at '
              'rest, rad/s or m/s (0: 5 % of the peak speed)', minimum=0.0),
    ParamSpec('min_rest', Kind.DOUBLE, 0.3, 'shortest rest that separates two '
              'demonstrations, s', minimum=1e-3),
    ParamSpec('min_duration', Kind.DOUBLE, 0.2, 'ignore movements shorter than this, s',
              minimum=0.0),
    ParamSpec('windows', Kind.DOUBLE_ARRAY, [], 'explicit demonstration windows '
              '[t0, t1, t0, t1, ...], s from the first sample, instead of rest detection'),
    ParamSpec('trim', Kind.BOOL, True, 'cut the rest at both ends of each demonstration'),
    ParamSpec('segments', Kind.INTEGER_ARRAY, [], 'indices of the demonstrations to use, '
              'counted over all bags in order (empty: all)', minimum=0),
    ParamSpec('formulation', Kind.STRING, 'sct', 'DMP formulation',
              choices=('sct', 'kul', 'ijs')),
    ParamSpec('optimize_lds', Kind.BOOL, True, 'optimize the LDS parameters (PI^BB) before '
              'fitting the forcing term'),
    ParamSpec('decoupled', Kind.BOOL, True, 'one LDS parameter set per dimension (false: '
              'one shared set)'),
    ParamSpec('n_basis', Kind.INTEGER, 10, 'basis functions of the forcing term',
              minimum=1, maximum=200),
    ParamSpec('n_updates', Kind.INTEGER, 25, 'PI^BB updates', minimum=1, maximum=1000),
    ParamSpec('n_samples', Kind.INTEGER, 10, 'PI^BB samples per update', minimum=2,
              maximum=1000),
    ParamSpec('cost', Kind.STRING, 'forcing_targets', 'LDS optimization cost',
              choices=training_job.COSTS),
    ParamSpec('goal_cost_weight', Kind.DOUBLE, 1e4, 'weight u of the goal term (negative: '
              "the cost's own default, 1e4 for acceleration, 1000 for forcing_targets)",
              minimum=-1.0),
    ParamSpec('seed', Kind.INTEGER, 0, 'optimizer seed (same seed, same model)', minimum=0,
              maximum=2 ** 31 - 1),
    ParamSpec('forcing_scaling', Kind.BOOL, True, 'scale each demonstration to the mean '
              'start and goal before fitting one forcing term to all of them'),
    ParamSpec('model_path', Kind.STRING, 'model.json', 'model file written (atomically) by '
              '~/train; the report PNG goes next to it'),
    ParamSpec('report', Kind.BOOL, True, 'write the training report PNG (needs matplotlib)'),
    ParamSpec('record_dir', Kind.STRING, '', 'folder for bags recorded by ~/record_start '
              "(empty: the model's folder)"),
    ParamSpec('record_storage', Kind.STRING, 'sqlite3', 'storage of recorded bags',
              choices=('sqlite3', 'mcap')),
    ParamSpec('parametric', Kind.BOOL, False, 'train a parametric model: shared LDS, one '
              'forcing term per demonstration, GP from task parameter to DMP'),
    ParamSpec('task_parameters', Kind.DOUBLE_ARRAY, [], 'parametric: task_parameter_size '
              'values per demonstration, in training order (or use task_parameter_rule)'),
    ParamSpec('task_parameter_size', Kind.INTEGER, 1, 'parametric: values per task parameter',
              minimum=1, maximum=64),
    ParamSpec('task_parameter_rule', Kind.STRING, '', "parametric: compute each task parameter "
              "from its demonstration, e.g. 'x_at_max_z', 'goal_y' (instead of the list)"),
    ParamSpec('gp_length_scale', Kind.DOUBLE, 0.07, 'parametric: GP length scale, task '
              'parameter units', minimum=1e-9),
    ParamSpec('gp_max_covariance', Kind.DOUBLE, 1.0, 'parametric: GP maximum covariance',
              minimum=1e-9),
    ParamSpec('gp_noise', Kind.DOUBLE, 0.0, 'parametric: GP noise variance (0: interpolate)',
              minimum=0.0),
)


def _message_class(msgtype: str):
    package, _, name = msgtype.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), name)


class _Recording:
    """One live recording: raw-CDR subscriptions feeding a `BagRecorder` on its own thread.

    sqlite3 connections may only be used by the thread that opened them, and the executor
    runs callbacks on any of its threads, so one writer thread owns the bag.
    """

    def __init__(self, node: 'TrainerNode', path: str, storage: str, topic: str,
                 msgtype: str, group) -> None:
        self.path, self.topic, self.count = path, topic, 0
        topics = [(topic, msgtype)]
        if msgtype == 'tf2_msgs/msg/TFMessage':
            topics.append(('/tf_static', msgtype))
        self._queue: queue.Queue = queue.Queue()
        self._opened: queue.Queue = queue.Queue()
        self._error: Optional[str] = None
        self._thread = threading.Thread(target=self._write, args=(storage, topics),
                                        name='trainer-recorder', daemon=True)
        self._thread.start()
        error = self._opened.get()
        if error:
            raise ValueError(error)
        # Best effort matches reliable and best-effort publishers; a deep queue keeps a
        # fast stream while the writer is busy.
        qos = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT,
                         history=HistoryPolicy.KEEP_LAST)
        self.subscriptions = [node.create_subscription(
            _message_class(kind), name, self._enqueue(node, name),
            LATCHED if name == '/tf_static' else qos, raw=True, callback_group=group)
            for name, kind in topics]

    def _enqueue(self, node: Node, topic: str):
        def on_message(raw: bytes) -> None:
            self._queue.put((topic, node.get_clock().now().nanoseconds, raw))
            if topic == self.topic:
                self.count += 1
        return on_message

    def _write(self, storage: str, topics) -> None:
        from dmp_glde_ros.io.bag_writer import BagRecorder

        try:
            bag = BagRecorder(self.path, storage)
            for name, kind in topics:
                bag.add_topic(name, kind)
        except (ValueError, OSError) as exc:
            self._opened.put(f'cannot create bag {self.path!r}: {exc}')
            return
        self._opened.put('')
        keep = False
        try:
            while True:
                item = self._queue.get()
                if not isinstance(item, tuple):
                    keep = bool(item)
                    break
                bag.write(*item)
        except Exception as exc:  # a write error ends the recording; record_stop reports it
            self._error = f'writing {self.path!r} failed: {type(exc).__name__}: {exc}'
        if keep and self._error is None:
            bag.close()
        else:
            bag.abort()

    def finish(self, keep: bool) -> Optional[str]:
        """Close (``keep``) or discard the bag; returns the writer's error, if any."""
        self._queue.put(keep)
        self._thread.join()
        return self._error


class TrainerNode(Node):
    """Trains a model on ``~/train``; see the module docstring.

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
        self._training_since = 0.0
        self._recording: Optional[_Recording] = None
        train_group = ReentrantCallbackGroup()  # a second request must run, to be refused
        self._record_group = MutuallyExclusiveCallbackGroup()
        self._progress_pub = self.create_publisher(String, '~/progress', RELIABLE)
        self._model_pub = self.create_publisher(String, '~/model', LATCHED)
        self.create_service(Trigger, '~/train', self._on_train, callback_group=train_group)
        self.create_service(Trigger, '~/record_start', self._on_record_start,
                            callback_group=self._record_group)
        self.create_service(Trigger, '~/record_stop', self._on_record_stop,
                            callback_group=self._record_group)
        self.get_logger().info('ready: call ~/train to train on '
                               f'{self.get_parameter("bag_paths").value or "(no bags yet)"}')

    # -------------------------------------------------------------- training
    def _config_from_parameters(self) -> training_job.TrainingConfig:
        values = params.read(self, SCHEMA)
        return training_job.TrainingConfig.from_mapping(values)

    def _publish_progress(self, event: Dict[str, Any]) -> None:
        if 'update' in event:
            # update i: cost of the search mean before update i (i = n_updates: final mean)
            self.get_logger().info(f'LDS update {event["update"]}/{event["n_updates"]}: '
                                   f'cost {event["cost"]:.6g}')
        elif event.get('stage') != 'done':
            self.get_logger().info(f'training: {event["stage"]}')
        self._progress_pub.publish(String(data=json.dumps(event)))

    def _on_train(self, request: Trigger.Request, response: Trigger.Response
                  ) -> Trigger.Response:
        if not self._train_lock.acquire(blocking=False):
            response.success = False
            response.message = (f'refused: a training started '
                                f'{time.monotonic() - self._training_since:.1f} s ago is '
                                'still running; call ~/train again when it has replied')
            self.get_logger().warning(response.message)
            return response
        self._training_since = time.monotonic()
        try:
            config = self._config_from_parameters()
            if self.get_parameter('parametric').value:
                result = self._train_parametric(config)
            else:
                result = training_job.run(config, self._publish_progress)
            self._model_pub.publish(String(data=dumps(result.model)))
            response.success = True
            response.message = result.summary()
            self.get_logger().info(response.message)
        except ValueError as exc:
            response.success = False
            response.message = f'training failed: {exc}'
            self.get_logger().error(response.message)
        except Exception as exc:  # a bug must not take the node down; say what happened
            response.success = False
            response.message = f'training failed unexpectedly: {type(exc).__name__}: {exc}'
            self.get_logger().error(f'{response.message}\n{traceback.format_exc()}')
        finally:
            if not response.success:
                self._progress_pub.publish(String(data=json.dumps(
                    {'stage': 'failed', 'message': response.message})))
            self._train_lock.release()
        return response

    def _train_parametric(self, config: training_job.TrainingConfig):
        """Parametric mode of ~/train: the same bags, one task parameter per demonstration."""
        from dmp_glde_ros.core import parametric
        from dmp_glde_ros.io.model_files import save

        values = params.read(self, SCHEMA)
        loaded = training_job.load_demonstrations(config)
        demos = list(loaded.trajectories)
        q = parametric.resolve_task_parameters(demos, values['task_parameters'],
                                               values['task_parameter_rule'],
                                               values['task_parameter_size'])
        n = config.n_updates
        model = parametric.train_parametric_model(
            config.formulation, demos, q, config.settings() if config.optimize_lds else None,
            lambda i, c: self._publish_progress({'stage': 'optimizing', 'update': int(i),
                                                 'n_updates': n, 'cost': float(c)}),
            n_basis=config.n_basis, max_covariance=values['gp_max_covariance'],
            length_scale=values['gp_length_scale'], noise=values['gp_noise'],
            training={'demonstrations': list(loaded.sources),
                      'task_parameter_rule': values['task_parameter_rule']},
            space=loaded.space, names=demos[0].names, frame_id=demos[0].frame_id)
        save(model, config.model_path)
        low, high = parametric.from_model(model).parameter_range
        return parametric.TrainedParametric(model, (
            f'trained a parametric model on {len(demos)} demonstrations, task parameters '
            f'{low.tolist()} .. {high.tolist()}, model {config.model_path}'))

    # -------------------------------------------------------------- recording
    def _topic_type(self, topic: str, wait_s: float = 2.0) -> str:
        deadline = time.monotonic() + wait_s
        while True:
            types = dict(self.get_topic_names_and_types())
            if topic in types:
                kinds = [t for t in types[topic] if t in RECORDABLE_TYPES]
                if not kinds:
                    raise ValueError(f'topic {topic!r} has type {types[topic]}, which cannot '
                                     f'be a demonstration; recordable: {list(RECORDABLE_TYPES)}')
                return kinds[0]
            if time.monotonic() > deadline:
                raise ValueError(f'no publisher on topic {topic!r} (set the parameter '
                                 '"topic" to the demonstration topic)')
            time.sleep(0.05)

    def _new_bag_path(self) -> str:
        folder = self.get_parameter('record_dir').value or os.path.dirname(
            os.path.abspath(os.path.expanduser(self.get_parameter('model_path').value)))
        folder = os.path.expanduser(folder)
        if not os.path.isdir(folder):
            raise ValueError(f'record_dir {folder!r} does not exist')
        stamp = datetime.datetime.now().strftime('%Y%m%d_%H%M%S')
        path = os.path.join(folder, f'demo_{stamp}')
        k = 1
        while os.path.exists(path):
            path = os.path.join(folder, f'demo_{stamp}_{k}')
            k += 1
        return path

    def _on_record_start(self, request, response):
        response.success = False
        if self._recording is not None:
            response.message = (f'refused: already recording {self._recording.topic} into '
                                f'{self._recording.path}; call ~/record_stop first')
            return response
        try:
            topic = self.get_parameter('topic').value
            if not topic:
                raise ValueError('parameter "topic" is empty: set the demonstration topic '
                                 'to record')
            msgtype = self._topic_type(topic)
            self._recording = _Recording(self, self._new_bag_path(),
                                         self.get_parameter('record_storage').value, topic,
                                         msgtype, self._record_group)
        except ValueError as exc:
            response.message = f'cannot record: {exc}'
            self.get_logger().error(response.message)
            return response
        response.success = True
        response.message = f'recording {topic} ({msgtype}) into {self._recording.path}'
        self.get_logger().info(response.message)
        return response

    def _on_record_stop(self, request, response):
        response.success = False
        recording, self._recording = self._recording, None
        if recording is None:
            response.message = 'not recording: call ~/record_start first'
            return response
        for sub in recording.subscriptions:
            self.destroy_subscription(sub)
        error = recording.finish(keep=recording.count > 0)
        if error or recording.count == 0:
            response.message = error or (f'no message arrived on {recording.topic}; '
                                         'nothing recorded')
            self.get_logger().error(response.message)
            return response
        try:
            config = self._config_from_parameters()
            found = training_job.load_demonstrations(config.for_bags([recording.path]))
        except ValueError as exc:
            response.message = (f'recorded {recording.count} messages into {recording.path} '
                                f'but it is not usable for training, so it was not added: {exc}')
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
        if self._recording is not None:
            self._recording.finish(keep=False)
            self._recording = None
        super().destroy_node()


def _spin(node: Node) -> None:
    executor = MultiThreadedExecutor(num_threads=4)
    executor.add_node(node)
    spin_until_shutdown(executor)


def main(args: Optional[List[str]] = None) -> int:
    """Entry point of the ``trainer`` executable; returns the exit code."""
    return run_node(NODE_NAME, TrainerNode, _spin, args)


if __name__ == '__main__':
    sys.exit(main())
