# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The IK node in-process: lengths arrive and are correct, bad targets publish nothing."""

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.parameter import Parameter
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.ik_node import IKNode
from support.mechanisms import CONFIG_DIR, DATA_DIR
from support.ros_harness import RosHarness

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)


def pose_msg(p, q, frame='base', sec=12, nanosec=345):
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = map(float, p)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = map(float, q)
    return msg


@pytest.fixture
def ros():
    with RosHarness() as harness:
        harness.node = harness.add(IKNode, HEXAPOD_FILE, diagnostics_period=0.2)
        harness.target = harness.probe.create_publisher(PoseStamped, 'target_pose', 10)
        harness.twist = harness.probe.create_publisher(TwistStamped, 'target_twist', 10)
        harness.lengths = harness.collect(JointState, 'leg_lengths')
        harness.commands = harness.collect(Float64MultiArray, 'leg_length_commands')
        harness.diagnostics = harness.collect(DiagnosticArray, '/diagnostics')
        assert harness.wait_for_subscribers(harness.target)
        assert harness.wait_for(lambda: harness.node.count_subscribers('leg_lengths') >= 1)
        yield harness


def test_lengths_arrive_correct_with_stamp(ros):
    p = np.array([0.01, -0.02, 0.57])
    q = Rotation.from_euler('xyz', [0.05, -0.04, 0.1]).as_quat()
    ros.target.publish(pose_msg(p, q))
    assert ros.wait_for(lambda: ros.lengths and ros.commands)
    expected = ik.leg_lengths(HEXAPOD, p, Rotation.from_quat(q).as_matrix())
    msg = ros.lengths[0]
    assert list(msg.name) == list(HEXAPOD.leg_names)
    assert_allclose(msg.position, expected, atol=1e-12)
    assert len(msg.velocity) == 0
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 345)
    assert_allclose(ros.commands[0].data, expected, atol=1e-12)


def test_empty_frame_is_base_and_twist_gives_rates(ros):
    twist = TwistStamped()
    twist.header.frame_id = 'base'
    twist.twist.linear.z = 0.1
    twist.twist.angular.x = 0.2
    ros.twist.publish(twist)
    ros.spin_for(0.05)
    p, q = HEXAPOD.home_position, [0.0, 0.0, 0.0, 1.0]
    ros.target.publish(pose_msg(p, q, frame=''))
    assert ros.wait_for(lambda: ros.lengths)
    expected = ik.jacobian(HEXAPOD, p, np.eye(3)) @ [0, 0, 0.1, 0.2, 0, 0]
    assert_allclose(ros.lengths[0].velocity, expected, atol=1e-12)


BAD_TARGETS = {
    'nan_position': (lambda: pose_msg([math.nan, 0, 0.55], [0, 0, 0, 1]),
                     'target_pose.pose.position'),
    'inf_orientation': (lambda: pose_msg([0, 0, 0.55], [math.inf, 0, 0, 1]),
                        'target_pose.pose.orientation'),
    'zero_quaternion': (lambda: pose_msg([0, 0, 0.55], [0, 0, 0, 0]),
                        'target_pose.pose.orientation'),
    'far_from_unit': (lambda: pose_msg([0, 0, 0.55], [0, 0, 0, 1.2]),
                      'target_pose.pose.orientation'),
    'wrong_frame': (lambda: pose_msg([0, 0, 0.55], [0, 0, 0, 1], frame='world'),
                    'target_pose.header.frame_id'),
    'beyond_stroke': (lambda: pose_msg([0, 0, 0.80], [0, 0, 0, 1]), 'limits'),
    'beyond_cone': (lambda: pose_msg([0, 0, 0.55], Rotation.from_euler(
        'x', 30, degrees=True).as_quat()), 'limits'),
}


@pytest.mark.parametrize('case', sorted(BAD_TARGETS))
def test_bad_target_publishes_nothing_and_diagnoses(ros, case):
    make, field = BAD_TARGETS[case]
    ros.target.publish(make())

    def rejected():
        return [s for a in ros.diagnostics for s in a.status
                if s.level == DiagnosticStatus.WARN
                and {kv.key: kv.value for kv in s.values}.get('last_rejection_field') == field]
    assert ros.wait_for(rejected)
    ros.spin_for(0.1)
    assert not ros.lengths and not ros.commands
    status = rejected()[0]
    values = {kv.key: kv.value for kv in status.values}
    if field == 'limits':
        assert any(k.startswith('violation.leg_') for k in values)
    # Still alive and correct on the next good target.
    ros.target.publish(pose_msg(HEXAPOD.home_position, [0, 0, 0, 1]))
    assert ros.wait_for(lambda: ros.lengths)
    assert_allclose(ros.lengths[0].position, 0.609747, atol=2e-5)


def test_stroke_violation_names_leg(ros):
    ros.target.publish(pose_msg([0.0, 0.0, 0.69], [0, 0, 0, 1]))
    assert ros.wait_for(lambda: any(s.level == DiagnosticStatus.WARN
                                    for a in ros.diagnostics for s in a.status))
    status = next(s for a in ros.diagnostics for s in a.status
                  if s.level == DiagnosticStatus.WARN)
    values = {kv.key: kv.value for kv in status.values}
    assert 'violation.leg_1.max_length' in values
    assert 'max_length above bound 0.7 m' in values['last_rejection']


def test_periodic_diagnostics_ok(ros):
    ros.target.publish(pose_msg(HEXAPOD.home_position, [0, 0, 0, 1]))
    assert ros.wait_for(lambda: any(
        s.level == DiagnosticStatus.OK and s.message == 'tracking targets'
        for a in ros.diagnostics for s in a.status))
    status = [s for a in ros.diagnostics for s in a.status][-1]
    values = {kv.key: kv.value for kv in status.values}
    assert float(values['jacobian_condition_number']) > 1.0
    assert float(values['min_stroke_margin']) == pytest.approx(0.0903, abs=1e-3)


def test_geometry_read_only_and_tuning_validated(ros):
    node = ros.node
    result = node.set_parameters([Parameter('leg_max_length', value=[0.9] * 6)])[0]
    assert not result.successful
    result = node.set_parameters([Parameter('quaternion_tolerance', value=5.0)])[0]
    assert not result.successful
    result = node.set_parameters([Parameter('quaternion_tolerance', value=0.3)])[0]
    assert result.successful
    ros.target.publish(pose_msg(HEXAPOD.home_position, [0, 0, 0, 1.2]))
    assert ros.wait_for(lambda: ros.lengths)


def test_bad_params_file_stops_start_up():
    with RosHarness() as harness:
        with pytest.raises(StartupError, match='leg_max_length: leg leg_3'):
            harness.add(IKNode, DATA_DIR / 'broken.yaml')
        with pytest.raises(StartupError, match='base_joints: required parameter is missing'):
            harness.add(IKNode)


def test_prs3_mechanism_commands_sliders_and_reached_pose():
    from stewart_ros.core import prs3
    from stewart_ros.core.registry import mechanism_from_file
    config = CONFIG_DIR / 'prs3_li_xu2005.yaml'
    geometry = mechanism_from_file(config).geometry
    with RosHarness() as ros:
        ros.add(IKNode, config)
        target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        lengths = ros.collect(JointState, 'leg_lengths')
        reached = ros.collect(PoseStamped, 'reachable_pose')
        assert ros.wait_for_subscribers(target)
        q = Rotation.from_euler('xy', [0.05, -0.03]).as_quat()
        # x, y and the yaw of the target are not free for a 3-PRS: only z and the tilts count.
        target.publish(pose_msg([0.3, -0.2, 0.47], q))
        assert ros.wait_for(lambda: lengths and reached)
        assert list(lengths[0].name) == list(geometry.leg_names)
        reached_pose = reached[0].pose
        p = [reached_pose.position.x, reached_pose.position.y, reached_pose.position.z]
        o = reached_pose.orientation
        # Independent check: the reached pose satisfies the limb-plane constraints and the
        # sliders place each leg at its length from its spherical joint.
        assert_allclose(prs3.constraint_residuals(geometry, p, [o.x, o.y, o.z, o.w]), 0.0,
                        atol=1e-12)
        R = Rotation.from_quat([o.x, o.y, o.z, o.w]).as_matrix()
        joints = np.array(p) + geometry.platform_points @ R.T
        sliders = geometry.rail_points + np.array(lengths[0].position)[:, None] \
            * geometry.rail_directions
        assert_allclose(np.linalg.norm(joints - sliders, axis=1), geometry.leg_length,
                        atol=1e-12)
        assert p[2] == pytest.approx(0.47)
        assert abs(p[0]) < 0.01 and abs(p[1]) < 0.01


def _reach_values(status):
    return {kv.key: kv.value for kv in status.values}


def test_reachability_queries_name_first_failure(ros):
    from builtin_interfaces.msg import Duration
    from geometry_msgs.msg import Transform, Twist
    from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
    answers = ros.collect(DiagnosticArray, 'reachability')
    pose_pub = ros.probe.create_publisher(PoseStamped, 'check_pose', 10)
    traj_pub = ros.probe.create_publisher(MultiDOFJointTrajectory, 'check_trajectory', 10)
    assert ros.wait_for_subscribers(pose_pub) and ros.wait_for_subscribers(traj_pub)
    pose_pub.publish(pose_msg(HEXAPOD.home_position, [0, 0, 0, 1]))
    assert ros.wait_for(lambda: answers)
    assert answers[0].status[0].level == DiagnosticStatus.OK
    traj = MultiDOFJointTrajectory()
    for k, z in enumerate(np.linspace(0.55, 0.69, 8)):
        point = MultiDOFJointTrajectoryPoint(time_from_start=Duration(sec=k))
        tf = Transform()
        tf.translation.z = float(z)
        tf.rotation.w = 1.0
        point.transforms = [tf]
        point.velocities = [Twist()]
        traj.points.append(point)
    traj_pub.publish(traj)
    assert ros.wait_for(lambda: len(answers) >= 2)
    status = answers[1].status[0]
    values = _reach_values(status)
    assert status.level == DiagnosticStatus.ERROR
    expected = next(k for k, z in enumerate(np.linspace(0.55, 0.69, 8))
                    if ik.solve(HEXAPOD, np.array([0, 0, z]), np.eye(3)).violations)
    assert values['first_failure_index'] == str(expected)
    assert values['first_failure_time'] == str(float(expected))
    assert 'violation.leg_1.max_length' in values
    # A query in another frame is an invalid query, and commands nothing.
    pose_pub.publish(pose_msg(HEXAPOD.home_position, [0, 0, 0, 1], frame='world'))
    assert ros.wait_for(lambda: len(answers) >= 3)
    assert 'invalid query' in answers[2].status[0].message
    assert not ros.lengths
