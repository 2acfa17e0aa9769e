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


"""The executor refuses a model whose own movement is implausible, record or not."""
import json

from dmp_glde_ros.core.learning.fitting import fit_dmp
from dmp_glde_ros.core.model import model as model_io, plausibility
from dmp_glde_ros.core.model.model import Model, Space
from harness.data import joint_demos
from harness.ros import wait_for
import pytest
import rclpy
from std_msgs.msg import String


def test_a_record_less_goal_999_model_and_a_faked_record_are_refused(graph_factory, tmp_path):
    demo = joint_demos()[0]
    model = Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names),
                  training={plausibility.PEAKS_KEY: plausibility.demonstration_peaks([demo])})
    hostile = model_io.model_to_dict(model)
    hostile['goal'][0] = 999.0
    del hostile['training']
    path = tmp_path / 'goal999.json'
    path.write_text(json.dumps(hostile))
    g = graph_factory(model_path=str(path))
    status = g.wait_state('idle')
    assert 'its goal lies 999 rad from its start in dimension 0' in status['model_path_error']
    reply = g.call('execute')
    assert not reply.success
    assert 'its goal lies 999 rad from its start in dimension 0' in reply.message
    assert g.status()['state'] == 'idle' and not g.setpoints
    # A model on the topic whose record claims peaks a million times its own: ignored.
    faked = model_io.model_to_dict(model)
    for key in ('speed', 'acceleration'):
        record = faked['training'][plausibility.PEAKS_KEY]
        record[key] = [1e6 * v for v in record[key]]
    g.node.set_parameters([rclpy.parameter.Parameter('model_path', value='')])
    g.wait_subscribers(g.model_pub)
    g.model_pub.publish(String(data=json.dumps(faked)))

    def refusal():
        reply = g.call('execute')
        assert not reply.success, reply.message
        return reply.message if 'ignored the model' in reply.message else None

    message = wait_for(refusal, 10.0, 'the faked record refused')
    assert 'its training record disagrees with its own rollout' in message
    assert not g.setpoints


def test_the_absolute_motion_bounds_are_the_executors_parameters(graph_factory, tmp_path):
    """
    The executor's model_speed_max (and the other bounds) replace the space's defaults.

    A model faster than its space's default bound is refused; a user with a faster robot
    raises the bound by parameter (files and topic alike), a careful one lowers it.
    """
    demo = joint_demos()[0]
    model = Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names))
    peak = plausibility.check_model(model)['peak_speed']
    # The same movement played 1.5 pi / peak times faster: 1.5 pi rad/s, beyond the default pi.
    fast = Model(model.dmp.with_tau(model.dmp.tau * peak / (1.5 * 3.141592653589793)),
                 Space.JOINT, tuple(demo.names))
    path = tmp_path / 'fast.json'
    path.write_text(model_io.dumps(fast))
    g = graph_factory(model_path=str(path))
    assert 'beyond the absolute bound of 3.142 rad/s' in g.wait_state('idle')['model_path_error']
    assert not g.call('execute').success
    result = g.node.set_parameters([rclpy.parameter.Parameter('model_speed_max', value=[7.0])])
    assert not result[0].successful  # set at start-up: the model in hand was checked with them
    g.close()

    g = graph_factory(model_path=str(path), model_speed_max=[7.0],
                      model_acceleration_max=[1000.0])
    assert g.wait_state('idle')['model_path_error'] == ''
    assert g.call('execute').success
    g.call('stop')
    # The listener process checks topic models with the same bounds: the fast one is taken.
    g.node.set_parameters([rclpy.parameter.Parameter('model_path', value='')])
    g.wait_subscribers(g.model_pub)
    g.model_pub.publish(String(data=model_io.dumps(Model(
        fast.dmp.with_tau(fast.dmp.tau * 1.01), Space.JOINT, tuple(demo.names)))))
    wait_for(lambda: g.status()['model'].startswith('topic'), 20.0, 'the fast topic model')
    g.close()

    # Lowered to half the sample model's own peak: even that one is refused.
    path = tmp_path / 'sample.json'
    path.write_text(model_io.dumps(model))
    g = graph_factory(model_path=str(path), model_speed_max=[0.5 * peak] * 7)
    assert 'beyond the absolute bound' in g.wait_state('idle')['model_path_error']
    g.close()
    for bad in ([-1.0], [0.0], [float('nan')]):
        with pytest.raises(ValueError, match="model_speed_max'? must"):
            graph_factory(model_speed_max=bad)


def test_a_time_scale_that_speeds_a_movement_past_the_bounds_is_refused(graph_factory,
                                                                        tmp_path):
    """The model passed at its own tau; time_scale 0.05 plays it 20 times faster."""
    demo = joint_demos()[0]
    model = Model(fit_dmp('sct', demo), Space.JOINT, tuple(demo.names))
    path = tmp_path / 'sample.json'
    path.write_text(model_io.dumps(model))
    g = graph_factory(model_path=str(path), time_scale=0.05)
    reply = g.call('execute')
    assert not reply.success and 'beyond the absolute bound' in reply.message, reply.message
    assert not g.setpoints
    g.node.set_parameters([rclpy.parameter.Parameter('time_scale', value=1.0)])
    assert g.call('execute').success
