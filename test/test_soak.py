# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Short soaks: each node at 1 kHz for 2 s in the events executor, then the three together.

The stream is the one of ``stewart_bench soak`` (:mod:`stewart_ros.benchmarks.load`):
inputs paced by the wall clock, answers matched by stamp. On a shared 2-core machine the
process can stall for tens of milliseconds, and dynamics_node does not keep up with 1 kHz
here at all, so the tests give every reliable queue room for the whole stream (depth
:data:`DEPTH` >= the inputs sent) and assert what does not depend on the machine's speed:
every valid input is answered (no loss, nothing left in a queue after the drain), every
answer is the right one, and the memory does not grow with the messages. Rates and
latencies are printed, not asserted.
"""

import math

from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from sensor_msgs.msg import JointState

from stewart_ros.benchmarks.load import motion_stream, Session
from stewart_ros.benchmarks.soak import (dynamics_factory, fk_factory, ik_factory,
                                         soak_nodes_process, together_case)
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.core.trajectory import make_trajectory
from support.mechanisms import CONFIG_DIR

from trajectory_msgs.msg import MultiDOFJointTrajectory

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
RATE = 1000.0
COUNT = 2000                    # 2 s at 1 kHz
WARMUP = 500
#: Depth of every reliable subscription under test: the whole stream fits in it.
DEPTH = COUNT
#: Largest RSS growth from the end of the warm-up to the end of the drain, kB. A node that
#: kept each message (a JointState or a trajectory is 1-3 kB as Python objects) or a few
#: floats in a list per message grows by more than 1.5 MB over the 1500 measured messages;
#: allocator and DDS pools grow once by a few hundred kB at most.
RSS_LIMIT_KB = 1536.0
#: Every answer is in by then, once the stream is over (dynamics_node drains its queue).
DRAIN_S = 20.0

FK_DEPTH = {'qos_overrides./joint_states.subscription.reliability': 'reliable',
            'qos_overrides./joint_states.subscription.depth': DEPTH}


class Capture:
    """The values of each answer on one topic, by input index, into a preallocated array."""

    def __init__(self, count, width, extract):
        self.values = np.full((count, width), np.nan)
        self._extract = extract

    def __call__(self, k, msg):
        if k < len(self.values):
            self.values[k] = self._extract(msg)


def _pose(msg):
    p, o = msg.pose.position, msg.pose.orientation
    return (p.x, p.y, p.z, o.x, o.y, o.z, o.w)


def _quaternions_match(got, expected):
    """Largest 1 - |<q_got, q_expected>| (0: the same rotation)."""
    return float(np.max(1.0 - np.abs(np.sum(got * expected, axis=1))))


def _expected_forces(stream, count):
    params = load_params_file(HEXAPOD_FILE)
    geometry = geometry_from_file(HEXAPOD_FILE)
    model = make_dynamics_model('lagrange', geometry,
                                mass_properties_from_parameters(params, geometry))
    n = slice(0, count)
    return model.trajectory_forces(make_trajectory(
        stream.positions[n], stream.quaternions[n], stream.twists[n],
        stream.accelerations[n])).forces


def _soak(factories, inputs, outputs, captures, *, rate=RATE, count=COUNT, warmup=WARMUP):
    """Offer the stream; return the StreamResult and the captured answer values."""
    with Session(factories) as session:
        load = session.load(inputs, outputs)
        got = {topic: Capture(*spec) for topic, spec in captures.items()}
        for topic, capture in got.items():
            load.watch(topic, capture)
        assert load.wait_connected(), 'nodes under test not discovered'
        load.spin_for(0.2)
        result = load.offer(rate, count, warmup=warmup, drain=DRAIN_S)
    for topic, out in result.outputs.items():
        print(f'{topic}: sent {out.sent}, received {out.received}, backlog at end '
              f'{out.backlog}, rate {out.rate:.1f} Hz, median latency '
              f'{np.median(out.latencies) * 1e6:.0f} us; RSS {result.rss_warm:.0f} -> '
              f'{result.rss_drained:.0f} kB')
    return result, {topic: c.values for topic, c in got.items()}


def _assert_all_answered(result):
    for topic, out in result.outputs.items():
        assert out.lost == 0, (f'{topic}: {out.lost} of {out.sent} inputs never answered '
                               f'(backlog {out.backlog} when the stream ended)')
        assert out.foreign == 0, f'{topic}: {out.foreign} answers to no input of the stream'
    growth = result.rss_drained - result.rss_warm
    assert growth <= RSS_LIMIT_KB, f'RSS grew by {growth:.0f} kB over {COUNT} inputs'


@pytest.fixture(scope='module')
def stream():
    """Return the 1 kHz demo motion on the hexapod (shared by every test here)."""
    return motion_stream(HEXAPOD_FILE, COUNT)


def test_ik_node_answers_every_target_at_1khz(stream):
    result, got = _soak(
        [ik_factory(HEXAPOD_FILE, params={'qos_depth': DEPTH})],
        [(PoseStamped, 'target_pose', stream.target_pose)], [(JointState, 'leg_lengths')],
        {'leg_lengths': (COUNT, 6, lambda m: m.position)})
    _assert_all_answered(result)
    assert_allclose(got['leg_lengths'], stream.lengths[:COUNT], atol=1e-12)


def test_fk_node_answers_every_measurement_at_1khz(stream):
    result, got = _soak(
        [fk_factory(HEXAPOD_FILE, stream, params=FK_DEPTH)],
        [(JointState, 'joint_states', stream.joint_state)],
        [(PoseStamped, 'estimated_pose')],
        {'estimated_pose': (COUNT, 7, _pose)})
    _assert_all_answered(result)
    poses = got['estimated_pose']
    assert_allclose(poses[:, :3], stream.positions[:COUNT], atol=1e-9)
    assert _quaternions_match(poses[:, 3:], stream.quaternions[:COUNT]) < 1e-12


def test_dynamics_node_answers_every_setpoint_and_drains_its_queue(stream):
    result, got = _soak(
        [dynamics_factory(HEXAPOD_FILE, params={'qos_depth': DEPTH})],
        [(MultiDOFJointTrajectory, 'desired_trajectory', stream.trajectory)],
        [(JointState, 'leg_forces')],
        {'leg_forces': (COUNT, 6, lambda m: m.effort)})
    _assert_all_answered(result)
    assert_allclose(got['leg_forces'], _expected_forces(stream, COUNT), rtol=1e-9)


def test_ik_fk_and_dynamics_together_in_one_executor(stream):
    """ik_node -> fk_node (leg_lengths remapped onto joint_states) and dynamics_node."""
    rate, count = 200.0, 400        # a rate the three sustain together on a loaded machine
    factories, inputs, outputs = together_case(HEXAPOD_FILE, count, depth=DEPTH)
    result, got = _soak(
        factories, inputs, outputs,
        {'joint_states': (count, 6, lambda m: m.position),
         'estimated_pose': (count, 7, _pose),
         'leg_forces': (count, 6, lambda m: m.effort)},
        rate=rate, count=count, warmup=100)
    _assert_all_answered(result)
    assert set(result.outputs) == {'joint_states', 'estimated_pose', 'leg_forces'}
    assert_allclose(got['joint_states'], stream.lengths[:count], atol=1e-12)
    poses = got['estimated_pose']
    assert_allclose(poses[:, :3], stream.positions[:count], atol=1e-9)
    assert _quaternions_match(poses[:, 3:], stream.quaternions[:count]) < 1e-12
    assert_allclose(got['leg_forces'], _expected_forces(stream, count), rtol=1e-9)


def test_three_nodes_in_a_process_of_their_own(stream):
    """The three nodes in one spawned process, fed and read from this one over DDS."""
    rate, warmup, duration = 200.0, 0.5, 1.5
    count = int(rate * (warmup + duration)) + 1
    captures = {'joint_states': Capture(count, 6, lambda m: m.position),
                'estimated_pose': Capture(count, 7, _pose),
                'leg_forces': Capture(count, 6, lambda m: m.effort)}
    result, growth = soak_nodes_process(HEXAPOD_FILE, duration=duration, warmup=warmup,
                                        rate=rate, depth=count, watch=captures)
    print(f'nodes process: RSS growth {growth:.0f} kB')
    for topic, out in result.outputs.items():
        assert out.lost == 0, f'{topic}: {out.lost} of {out.sent} inputs never answered'
    assert math.isfinite(growth)
    answered = np.isfinite(captures['leg_forces'].values[:, 0])
    assert answered.sum() == count - 1      # every input of both offers (the last: spare)
    n = count - 1
    assert_allclose(captures['joint_states'].values[:n], stream.lengths[:n], atol=1e-12)
    poses = captures['estimated_pose'].values[:n]
    assert_allclose(poses[:, :3], stream.positions[:n], atol=1e-9)
    assert _quaternions_match(poses[:, 3:], stream.quaternions[:n]) < 1e-12
    assert_allclose(captures['leg_forces'].values[:n], _expected_forces(stream, n), rtol=1e-9)
