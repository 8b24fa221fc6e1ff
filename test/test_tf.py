# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
TF: fk_node's transforms against the estimate and an independent IK, in-process.

The broadcast goes through tf2_ros, which the ROS 2 Jazzy wheels on PyPI lack: most tests
put a stand-in for the module in :mod:`stewart_ros.nodes.tf` (broadcasters with tf2_ros's
interface that keep a copy of each transform sent), so the node's own code path runs; the
test of the real broadcast, through a tf2_ros Buffer and TransformListener, runs where
tf2_ros can be imported and is skipped elsewhere, saying why.
"""

import copy
import dataclasses
import importlib.util

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.lifecycle import TransitionCallbackReturn
from rclpy.parameter import Parameter
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.tracking import TrackStatus
from stewart_ros.nodes import tf as node_tf
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.lifecycle import managed_class
from stewart_ros.nodes.marker_node import MarkerNode
from support.mechanisms import CONFIG_DIR
from support.messages import joint_state
from support.ros_harness import overrides, RosHarness
from visualization_msgs.msg import MarkerArray

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)
ManagedFKNode = managed_class(FKNode)
TF2_ROS = importlib.util.find_spec('tf2_ros') is not None
NO_TF2_REASON = ('tf2_ros is not importable here: the ROS 2 Jazzy wheels on PyPI do not '
                 'include tf2_ros/tf2_msgs (a ROS installation has them)')


class FakeTF2:
    """Stands in for tf2_ros: broadcasters that keep a copy of every transform sent."""

    def __init__(self):
        self.sent = []              # (topic, TransformStamped)
        self.created = []           # (topic, node)
        fake = self

        class Broadcaster:
            topic = None

            def __init__(self, node, qos=None):
                fake.created.append((self.topic, node))

            def sendTransform(self, transform):     # noqa: N802 (tf2_ros's name)
                fake.sent.append((self.topic, copy.deepcopy(transform)))

        class TransformBroadcaster(Broadcaster):
            topic = '/tf'

        class StaticTransformBroadcaster(Broadcaster):
            topic = '/tf_static'

        self.TransformBroadcaster = TransformBroadcaster
        self.StaticTransformBroadcaster = StaticTransformBroadcaster

    def on(self, topic):
        return [t for name, t in self.sent if name == topic]


@pytest.fixture
def fake_tf2(monkeypatch):
    fake = FakeTF2()
    monkeypatch.setattr(node_tf, 'tf2_ros', fake)
    return fake


@pytest.fixture
def ros():
    with RosHarness() as harness:
        yield harness


def leg_lengths(geometry, p, q):
    """Leg lengths of a pose, computed here: |p + R a_i - b_i|."""
    R = Rotation.from_quat(q).as_matrix()
    return np.linalg.norm(p + geometry.platform_joints @ R.T - geometry.base_joints, axis=1)


def transform_arrays(t):
    tr, r = t.transform.translation, t.transform.rotation
    return np.array([tr.x, tr.y, tr.z]), np.array([r.x, r.y, r.z, r.w])


def stamp_of(header):
    return header.stamp.sec, header.stamp.nanosec


def start(ros, **params):
    ros.node = ros.add(FKNode, HEXAPOD_FILE, diagnostics_period=0.1, **params)
    ros.joints = ros.probe.create_publisher(JointState, 'joint_states', 10)
    ros.poses = ros.collect(PoseStamped, 'estimated_pose')
    ros.diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    assert ros.wait_for_subscribers(ros.joints)
    assert ros.wait_for(lambda: ros.node.count_subscribers('estimated_pose') >= 1)


def measure(ros, p, q, sec, nanosec):
    """Publish the leg lengths of a pose; return once fk_node answered (pose or refusal)."""
    answered = ros.node.report.received
    ros.joints.publish(joint_state(HEXAPOD.leg_names, leg_lengths(HEXAPOD, p, q), sec=sec,
                                   nanosec=nanosec))
    assert ros.wait_for(lambda: ros.node.report.received > answered)


def path(count):
    """Poses near home, 1 mm and a few mrad apart (tracked cycle to cycle)."""
    for k in range(count):
        p = HEXAPOD.home_position + np.array([0.001, -0.0005, 0.001]) * k
        yield p, Rotation.from_rotvec(np.array([0.002, -0.001, 0.003]) * k).as_quat()


def tf_value(ros):
    values = [kv.value for d in ros.diagnostics for s in d.status
              if 'forward kinematics' in s.name for kv in s.values if kv.key == 'tf']
    return values[-1] if values else None


def test_transform_stamped_holds_the_pose_of_the_child_in_the_parent():
    q = Rotation.from_rotvec([0.1, -0.2, 0.3]).as_quat()
    t = node_tf.transform_stamped('base', 'platform', np.array([0.1, -0.2, 0.55]), q,
                                  Time(sec=3, nanosec=4))
    assert (t.header.frame_id, t.child_frame_id, stamp_of(t.header)) == ('base', 'platform',
                                                                         (3, 4))
    p_out, q_out = transform_arrays(t)
    assert p_out.tolist() == [0.1, -0.2, 0.55] and q_out.tolist() == q.tolist()


def test_each_ok_estimate_is_broadcast_as_base_to_platform(ros, fake_tf2):
    start(ros)
    # The pose on /tf; the tool frame (declared with a default: the platform's own pose)
    # once on /tf_static.
    assert [topic for topic, node in fake_tf2.created] == ['/tf', '/tf_static']
    assert {node for _, node in fake_tf2.created} == {ros.node}
    poses = list(path(6))
    for k, (p, q) in enumerate(poses):
        measure(ros, p, q, sec=20, nanosec=10_000_000 * k)
    assert ros.wait_for(lambda: len(ros.poses) == len(poses))
    sent = fake_tf2.on('/tf')
    assert len(sent) == len(poses) == ros.node.tf.sent
    for t, estimate, (p, q) in zip(sent, ros.poses, poses):
        assert (t.header.frame_id, t.child_frame_id) == ('base', 'platform')
        assert stamp_of(t.header) == stamp_of(estimate.header)
        position, quaternion = transform_arrays(t)
        e, o = estimate.pose.position, estimate.pose.orientation
        assert position.tolist() == [e.x, e.y, e.z]
        assert quaternion.tolist() == [o.x, o.y, o.z, o.w]
        # Against the pose measured: the transform maps the platform joints where the legs
        # of the measured lengths end (a unit quaternion of either sign).
        assert_allclose(position, p, atol=1e-9)
        assert_allclose(Rotation.from_quat(quaternion).as_matrix(),
                        Rotation.from_quat(q).as_matrix(), atol=1e-9)
        assert_allclose(leg_lengths(HEXAPOD, position, quaternion),
                        leg_lengths(HEXAPOD, p, q), atol=1e-9)
    assert [stamp_of(t.header) for t in sent] == [(20, 10_000_000 * k) for k in range(6)]
    (tool,) = fake_tf2.on('/tf_static')           # the default tool frame: the platform's
    assert (tool.header.frame_id, tool.child_frame_id) == ('platform', 'tool')
    assert [v.tolist() for v in transform_arrays(tool)] == [[0.0] * 3, [0.0, 0.0, 0.0, 1.0]]
    assert ros.wait_for(lambda: tf_value(ros) == 'broadcasting base -> platform')


def test_refused_held_and_ambiguous_estimates_are_not_broadcast(ros, fake_tf2):
    start(ros)
    (p0, q0), (p1, q1) = list(path(2))
    measure(ros, p0, q0, sec=30, nanosec=0)
    assert len(fake_tf2.on('/tf')) == 1
    lengths = leg_lengths(HEXAPOD, p1, q1)
    # A non-finite length, a stamp going backwards, a leg jumping 50 mm in 10 ms.
    bad = lengths.copy()
    bad[2] = float('nan')
    ros.joints.publish(joint_state(HEXAPOD.leg_names, bad, sec=30, nanosec=10_000_000))
    ros.joints.publish(joint_state(HEXAPOD.leg_names, lengths, sec=29, nanosec=0))
    jump = lengths.copy()
    jump[0] += 0.05
    ros.joints.publish(joint_state(HEXAPOD.leg_names, jump, sec=30, nanosec=20_000_000))
    assert ros.wait_for(lambda: ros.node.report.rejected >= 3)
    assert ros.node._last.status is TrackStatus.NO_SOLUTION_IN_DELTA
    # An ambiguous cycle (modes about to merge): its pose is published, not broadcast.
    update = ros.node.tracker.update

    def ambiguous(*args, **kwargs):
        result = update(*args, **kwargs)
        assert result.status is TrackStatus.OK
        return dataclasses.replace(result, status=TrackStatus.AMBIGUOUS)

    ros.node.tracker.update = ambiguous
    measure(ros, p1, q1, sec=30, nanosec=30_000_000)
    assert ros.wait_for(lambda: len(ros.poses) == 2)
    ros.spin_for(0.1)
    assert len(fake_tf2.on('/tf')) == 1 == ros.node.tf.sent
    ros.node.tracker.update = update
    measure(ros, p1, q1, sec=30, nanosec=40_000_000)
    assert ros.wait_for(lambda: len(fake_tf2.on('/tf')) == 2)
    assert stamp_of(fake_tf2.on('/tf')[1].header) == (30, 40_000_000)


def test_an_unstamped_measurement_is_broadcast_at_its_arrival(ros, fake_tf2):
    start(ros)
    p, q = next(path(1))
    before = ros.node.get_clock().now().nanoseconds
    measure(ros, p, q, sec=0, nanosec=0)
    after = ros.node.get_clock().now().nanoseconds
    assert ros.wait_for(lambda: ros.poses)
    assert stamp_of(ros.poses[0].header) == (0, 0)
    (t,) = fake_tf2.on('/tf')
    assert before <= t.header.stamp.sec * 10**9 + t.header.stamp.nanosec <= after


def test_publish_tf_false_creates_no_broadcaster(ros, fake_tf2):
    start(ros, publish_tf=False)
    measure(ros, *next(path(1)), sec=5, nanosec=0)
    assert ros.wait_for(lambda: ros.poses)
    assert fake_tf2.created == [] and fake_tf2.sent == []
    assert ros.wait_for(lambda: tf_value(ros) == 'publish_tf is false; no broadcast')


@pytest.mark.skipif(TF2_ROS, reason='tf2_ros is importable here: the broadcast is tested')
def test_without_tf2_ros_the_node_says_so_and_has_no_tf_topic(ros):
    start(ros)
    assert ros.node.params.publish_tf is True
    measure(ros, *next(path(1)), sec=5, nanosec=0)
    assert ros.wait_for(lambda: ros.poses)
    assert ros.wait_for(lambda: tf_value(ros) == 'tf2_ros not importable here (the Jazzy '
                        'wheels lack it); no broadcast')
    assert not {p.topic_name for p in ros.node.publishers} & {'/tf', '/tf_static'}
    assert ros.node.tf.sent == 0


def test_the_tool_frame_is_a_static_transform_on_the_platform(ros, fake_tf2):
    # The tool 0.1 m above the platform, turned 90 degrees about its z axis; the quaternion
    # given off unit norm by 1e-7 (the node sends it normalised).
    q_PT = Rotation.from_euler('z', 90, degrees=True).as_quat() * (1 + 1e-7)
    start(ros, tool_frame='gripper', tool_frame_pose=[0.0, 0.02, 0.1, *q_PT.tolist()])
    (static,) = fake_tf2.on('/tf_static')
    assert (static.header.frame_id, static.child_frame_id) == ('platform', 'gripper')
    p_PT, q = transform_arrays(static)
    assert_allclose(p_PT, [0.0, 0.02, 0.1], atol=0)
    assert_allclose(q, q_PT / np.linalg.norm(q_PT), atol=1e-15)
    # base -> tool by the TF tree: the tool point of a pose is p + R p_PT.
    p, q_BP = list(path(3))[2]
    measure(ros, p, q_BP, sec=40, nanosec=0)
    (pose,) = fake_tf2.on('/tf')
    position, quaternion = transform_arrays(pose)
    tool_point = position + Rotation.from_quat(quaternion).apply(p_PT)
    assert_allclose(tool_point, p + Rotation.from_quat(q_BP).apply([0.0, 0.02, 0.1]),
                    atol=1e-9)
    # Sent again when the tool frame changes, not when a parameter sets the same pose.
    node = ros.node
    same = node.set_parameters([Parameter('tool_frame_pose', value=list(
        node.params.tool_frame_pose))])
    assert same[0].successful and len(fake_tf2.on('/tf_static')) == 1
    moved = node.set_parameters([Parameter('tool_frame_pose', value=[
        0.0, 0.0, 0.15, 0.0, 0.0, 0.0, 1.0])])
    assert moved[0].successful
    statics = fake_tf2.on('/tf_static')
    assert len(statics) == 2
    assert transform_arrays(statics[1])[0].tolist() == [0.0, 0.0, 0.15]
    assert [topic for topic, _ in fake_tf2.created] == ['/tf', '/tf_static']


@pytest.mark.parametrize('frame', ['platform', 'base'])
def test_a_tool_frame_named_as_the_platform_or_base_is_not_broadcast(ros, fake_tf2,
                                                                     frame):
    start(ros, tool_frame=frame, tool_frame_pose=[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0])
    assert fake_tf2.on('/tf_static') == []
    measure(ros, *next(path(1)), sec=5, nanosec=0)
    assert len(fake_tf2.on('/tf')) == 1         # the pose itself still goes on TF


@pytest.mark.skipif(not TF2_ROS, reason=NO_TF2_REASON)
def test_the_broadcast_reaches_a_tf2_listener(ros):
    import rclpy.time
    import tf2_ros

    start(ros, tool_frame='tool', tool_frame_pose=[0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1.0])
    buffer = tf2_ros.Buffer()
    listener = tf2_ros.TransformListener(buffer, ros.probe, spin_thread=False)
    assert ros.wait_for(lambda: ros.node.count_subscribers('/tf') >= 1)
    poses = list(path(3))
    for k, (p, q) in enumerate(poses):
        measure(ros, p, q, sec=60, nanosec=10_000_000 * k)
    at = rclpy.time.Time(seconds=60, nanoseconds=20_000_000)
    assert ros.wait_for(lambda: buffer.can_transform('base', 'tool', at))
    t = buffer.lookup_transform('base', 'platform', at)
    assert stamp_of(t.header) == (60, 20_000_000)
    p, q = poses[2]
    position, quaternion = transform_arrays(t)
    assert_allclose(position, p, atol=1e-9)
    assert_allclose(Rotation.from_quat(quaternion).as_matrix(),
                    Rotation.from_quat(q).as_matrix(), atol=1e-9)
    tool = transform_arrays(buffer.lookup_transform('base', 'tool', at))[0]
    assert_allclose(tool, p + Rotation.from_quat(q).apply([0.0, 0.0, 0.1]), atol=1e-9)
    del listener


@pytest.mark.parametrize('frames', [{}, {'base_frame': 'world', 'platform_frame': 'top'}],
                         ids=['default frames', 'renamed frames'])
def test_markers_are_drawn_in_the_base_frame_of_the_tf_tree(ros, fake_tf2, frames):
    start(ros, **frames)
    markers = ros.collect(MarkerArray, 'markers')
    marker = ros.add(MarkerNode, HEXAPOD_FILE, **frames)
    assert ros.wait_for(lambda: ros.node.count_subscribers('estimated_pose') >= 2)
    # One parameter, one default: the frame of the markers is the parent of the transform.
    base = frames.get('base_frame', 'base')
    assert marker.get_parameter('base_frame').value == base == \
        ros.node.get_parameter('base_frame').value
    p, q = list(path(4))[3]
    measure(ros, p, q, sec=70, nanosec=0)
    assert ros.wait_for(lambda: markers)
    (t,) = fake_tf2.on('/tf')
    assert (t.header.frame_id, t.child_frame_id) == (base, frames.get('platform_frame',
                                                                      'platform'))
    by_ns = {m.ns: m for m in markers[0].markers}
    assert {m.header.frame_id for m in by_ns.values()} == {base}
    assert all(stamp_of(m.header) == stamp_of(t.header) for m in by_ns.values())
    # The platform outline drawn is where the transform puts the platform joints.
    position, quaternion = transform_arrays(t)
    joints = position + Rotation.from_quat(quaternion).apply(np.array(HEXAPOD.platform_joints))
    outline = np.array([[pt.x, pt.y, pt.z] for pt in by_ns['platform'].points])
    assert len(outline) == 7
    distances = np.linalg.norm(outline[:, None, :] - joints[None, :, :], axis=2)
    assert_allclose(distances.min(axis=1), 0.0, atol=1e-9)
    assert set(distances[:-1].argmin(axis=1)) == set(range(6))


def test_a_managed_fk_node_sends_the_static_tool_frame_again_when_activated(ros, fake_tf2):
    # Inactive, the lifecycle publisher of /tf_static drops the latched transform sent at
    # configure; activation sends it again.
    node = ManagedFKNode(context=ros.context, parameter_overrides=overrides(HEXAPOD_FILE))
    ros.executor.add_node(node)
    ros.nodes.append(node)
    assert fake_tf2.on('/tf_static') == []          # unconfigured: nothing exists
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS
    assert len(fake_tf2.on('/tf_static')) == 1
    assert node.trigger_activate() == TransitionCallbackReturn.SUCCESS
    first, again = fake_tf2.on('/tf_static')
    assert (again.header.frame_id, again.child_frame_id) == ('platform', 'tool')
    assert transform_arrays(again)[0].tolist() == transform_arrays(first)[0].tolist()
