# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
fk_node when measurements are lost, and QoS overrides through parameters.

``fk_node`` subscribes ``joint_states`` with sensor-data QoS (best effort, keep last 5): a
late or bursty sender loses measurements. What is delivered must still be tracked exactly
(the delta-neighbourhood follows the leg motion since the last accepted pose), a jump that
the actuators cannot have made in the time between the stamps is reported as
``no_solution_in_delta`` with the pose held,
and the standard ``qos_overrides./<topic>.<publisher|subscription>.<policy>`` parameters
change what the node actually creates.
"""

import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
import rclpy
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from stewart_ros.benchmarks.load import index_of, motion_stream, sensor_qos_preserved
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.core.tracking import pose_distance
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides, RosHarness

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
GENG_FILE = CONFIG_DIR / 'geng1992_example.yaml'
SAMPLES = 700
RELIABLE = 'qos_overrides./joint_states.subscription.reliability'
DEPTH = 'qos_overrides./joint_states.subscription.depth'
BEST_EFFORT = QoSProfile(depth=1000, reliability=ReliabilityPolicy.BEST_EFFORT)


@pytest.fixture(autouse=True)
def _restore_sensor_qos():
    """Undo rclpy's in-place override of the shared sensor-data profile after each test."""
    with sensor_qos_preserved():
        yield


class FKRig:
    """An fk_node at the stream's first pose, a probe publisher and what comes back."""

    def __init__(self, ros, config, qos=BEST_EFFORT, compatible=True, **extra):
        self.ros = ros
        self.stream = motion_stream(config, SAMPLES)
        self.node = ros.add(FKNode, config, fk_initial_pose=self.stream.initial_pose(0),
                            diagnostics_period=0.02, **extra)
        self.pub = ros.probe.create_publisher(JointState, 'joint_states', qos)
        self.poses = {}
        self.diagnostics = ros.collect(DiagnosticArray, '/diagnostics', 100)
        ros.probe.create_subscription(PoseStamped, 'estimated_pose', self._on_pose, 1000)
        if compatible:
            assert ros.wait_for_subscribers(self.pub)
        else:                           # discovered, but the QoS do not match
            assert ros.wait_for(lambda: ros.probe.count_subscribers('joint_states') >= 1)
            ros.spin_for(0.2)
        assert ros.wait_for(lambda: self.node.count_subscribers('estimated_pose') >= 1)

    def _on_pose(self, msg):
        p, o = msg.pose.position, msg.pose.orientation
        self.poses[index_of(msg.header.stamp)] = np.array([p.x, p.y, p.z, o.x, o.y, o.z, o.w])

    def fk_values(self):
        """Key-value pairs of every forward-kinematics status received, oldest first."""
        return [{kv.key: kv.value for kv in s.values} for a in self.diagnostics
                for s in a.status if 'forward kinematics' in s.name]

    def received(self) -> int:
        values = [int(v['measurements_received']) for v in self.fk_values()]
        return values[-1] if values else 0

    def send(self, k, stamp_index=None):
        """Publish sample ``k`` (stamped as input ``stamp_index``) and wait until handled."""
        msg = self.stream.joint_state(k)
        if stamp_index is not None:
            msg.header.stamp = self.stream.joint_state(stamp_index).header.stamp
        before = self.received()
        self.pub.publish(msg)
        assert self.ros.wait_for(lambda: self.received() > before), f'sample {k} not handled'

    def assert_pose_is_sample(self, index, k):
        """Check that the pose published for input ``index`` is sample ``k``'s pose."""
        got = self.poses[index]
        assert_allclose(got[:3], self.stream.positions[k], atol=1e-9)
        assert abs(abs(np.dot(got[3:], self.stream.quaternions[k])) - 1.0) < 1e-12

    def last_delta(self) -> float:
        return float(self.fk_values()[-1]['delta'])


@pytest.mark.parametrize('config', [HEXAPOD_FILE, GENG_FILE], ids=['newton', 'closed_form'])
def test_every_third_measurement_is_tracked_exactly_with_a_wider_delta(config):
    with RosHarness() as ros:
        rig = FKRig(ros, config)
        for k in range(1, 61):
            rig.send(k)
        delta_every = rig.last_delta()
        for k in range(61, 301, 3):     # two of every three measurements lost
            rig.send(k)
        delta_third = rig.last_delta()
        assert set(rig.poses) == set(range(1, 61)) | set(range(61, 301, 3))
        for k in rig.poses:
            rig.assert_pose_is_sample(k, k)
        assert {v['status'] for v in rig.fk_values() if 'status' in v} == {'ok'}
        # delta covers the motion over the time since the last accepted pose: 3 ms now.
        assert delta_third > delta_every


def test_a_burst_into_the_best_effort_queue_loses_the_oldest_and_tracks_the_rest():
    with RosHarness() as ros:
        rig = FKRig(ros, HEXAPOD_FILE)
        for k in range(1, 11):          # tracking, with stamps to measure the gap from
            rig.send(k)
        start = time.monotonic()
        for k in range(11, 311):        # no spinning: the node's 5-deep queue overflows
            # At the stream's own rate (1 kHz): stamps never run ahead of the arrivals.
            time.sleep(max(0.0, start + 1e-3 * (k - 10) - time.monotonic()))
            rig.pub.publish(rig.stream.joint_state(k))
        ros.spin_for(0.5)
        burst = [k for k in rig.poses if k > 10]
        assert 0 < len(burst) < 300, 'sensor-data QoS (keep last 5) drops a burst'
        assert 310 in rig.poses, 'the newest measurement is kept'
        # The gap (about 295 ms of motion) is within the actuators' speed over the time
        # between the stamps, and delta follows the leg motion: what arrives after it is
        # tracked exactly.
        for k in rig.poses:
            rig.assert_pose_is_sample(k, k)
        rig.send(311)
        rig.assert_pose_is_sample(311, 311)
        assert rig.fk_values()[-1]['status'] == 'ok'


def test_a_reliable_override_delivers_the_whole_burst():
    with RosHarness() as ros:
        rig = FKRig(ros, HEXAPOD_FILE, qos=QoSProfile(
            depth=1000, reliability=ReliabilityPolicy.RELIABLE),
            **{RELIABLE: 'reliable', DEPTH: 400})
        for k in range(1, 301):
            rig.pub.publish(rig.stream.joint_state(k))
        assert ros.wait_for(lambda: len(rig.poses) == 300, timeout=20.0), len(rig.poses)
        for k in rig.poses:
            rig.assert_pose_is_sample(k, k)


def test_a_jump_beyond_delta_is_reported_and_tracking_resumes_on_the_same_mode():
    with RosHarness() as ros:
        rig = FKRig(ros, HEXAPOD_FILE)
        for k in range(1, 50):
            rig.send(k)
        s = rig.stream
        jump = pose_distance(s.positions[49], quaternion_to_matrix(s.quaternions[49]),
                             s.positions[350], quaternion_to_matrix(s.quaternions[350]),
                             rig.node.geometry.characteristic_length)
        assert jump > 0.01, 'the test needs a jump of centimetres'
        # 300 ms of motion between two measurements stamped 1 ms apart.
        rig.send(350, stamp_index=50)
        assert 50 not in rig.poses
        last = rig.fk_values()[-1]
        assert last['status'] == 'no_solution_in_delta'
        # The legs moved more in the 1 ms between the stamps than their speed limit allows.
        assert 'speed limit' in last['last_rejection']
        p, q = rig.node.tracker.pose
        assert_allclose(p, s.positions[49], atol=1e-9)     # the pose is held
        # The measurements go on from there, 1 ms apart: the time since the last accepted
        # pose grows until the speed limit allows the leg motion; then the pose is exact.
        for j in range(1, 200):
            rig.send(350 + j, stamp_index=50 + j)
            if 50 + j in rig.poses:
                break
        assert 50 + j in rig.poses, 'tracking did not resume'
        rig.assert_pose_is_sample(50 + j, 350 + j)
        assert all(i not in rig.poses for i in range(50, 50 + j))
        statuses = [v.get('status') for v in rig.fk_values()]
        assert 'no_solution_in_delta' in statuses and statuses[-1] == 'ok'


def _reliability(infos):
    return {i.node_name: i.qos_profile.reliability for i in infos}


def test_qos_override_parameters_change_the_subscriptions_and_publishers():
    with RosHarness() as ros:
        fk = ros.add(FKNode, HEXAPOD_FILE)
        assert fk.get_parameter(RELIABLE).value == 'best_effort'
        assert _reliability(ros.probe.get_subscriptions_info_by_topic('/joint_states')) == {
            'fk_node': ReliabilityPolicy.BEST_EFFORT}
    with RosHarness() as ros:
        fk = ros.add(FKNode, HEXAPOD_FILE, **{RELIABLE: 'reliable', DEPTH: 50})
        assert fk.get_parameter(DEPTH).value == 50
        assert fk.describe_parameter(RELIABLE).read_only
        assert _reliability(ros.probe.get_subscriptions_info_by_topic('/joint_states')) == {
            'fk_node': ReliabilityPolicy.RELIABLE}
        ros.add(IKNode, HEXAPOD_FILE, **{
            'qos_overrides./target_pose.subscription.reliability': 'best_effort',
            'qos_overrides./leg_lengths.publisher.reliability': 'best_effort'})
        assert _reliability(ros.probe.get_subscriptions_info_by_topic('/target_pose')) == {
            'ik_node': ReliabilityPolicy.BEST_EFFORT}
        assert _reliability(ros.probe.get_publishers_info_by_topic('/leg_lengths')) == {
            'ik_node': ReliabilityPolicy.BEST_EFFORT}
        assert _reliability(ros.probe.get_publishers_info_by_topic(
            '/leg_length_commands')) == {'ik_node': ReliabilityPolicy.RELIABLE}


def test_a_reliable_subscription_gets_nothing_from_a_best_effort_publisher():
    """An override that makes the QoS incompatible shows: nothing arrives."""
    with RosHarness() as ros:
        rig = FKRig(ros, HEXAPOD_FILE, compatible=False, **{RELIABLE: 'reliable'})
        assert rig.pub.get_subscription_count() == 0
        rig.pub.publish(rig.stream.joint_state(1))
        ros.spin_for(0.3)
        assert not rig.poses and rig.received() == 0


def test_an_override_on_one_fk_node_leaves_the_next_one_best_effort():
    with RosHarness() as ros:
        ros.add(FKNode, HEXAPOD_FILE, **{RELIABLE: 'reliable'})
        other = FKNode(context=ros.context, namespace='second',
                       parameter_overrides=overrides(HEXAPOD_FILE))
        try:
            assert rclpy.qos.qos_profile_sensor_data.reliability == \
                ReliabilityPolicy.BEST_EFFORT
            assert _reliability(ros.probe.get_subscriptions_info_by_topic(
                '/second/joint_states')) == {'fk_node': ReliabilityPolicy.BEST_EFFORT}
        finally:
            other.destroy_node()
