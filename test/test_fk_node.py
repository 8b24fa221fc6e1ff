# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The FK node in-process: poses from joint states, bad measurements, IK node -> FK node."""

import math

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseArray, PoseStamped, TwistStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.mechanisms import CONFIG_DIR
from support.messages import joint_state
from support.ros_harness import overrides, RosHarness

GENG_FILE = CONFIG_DIR / 'geng1992_example.yaml'
HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
GENG = geometry_from_file(GENG_FILE)
HEXAPOD = geometry_from_file(HEXAPOD_FILE)


def pose_of(msg):
    p, o = msg.pose.position, msg.pose.orientation
    return np.array([p.x, p.y, p.z]), np.array([o.x, o.y, o.z, o.w])


def assert_same_pose(geometry, p, q, p_ref, q_ref, atol):
    R, R_ref = Rotation.from_quat(q).as_matrix(), Rotation.from_quat(q_ref).as_matrix()
    assert_allclose(p + geometry.platform_joints @ R.T,
                    p_ref + geometry.platform_joints @ R_ref.T, atol=atol)


def start(ros, config, **params):
    ros.node = ros.add(FKNode, config, diagnostics_period=0.2, **params)
    ros.joints = ros.probe.create_publisher(JointState, 'joint_states', 10)
    ros.poses = ros.collect(PoseStamped, 'estimated_pose')
    ros.solutions = ros.collect(PoseArray, 'fk_solutions')
    ros.twists = ros.collect(TwistStamped, 'estimated_twist')
    ros.diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    assert ros.wait_for_subscribers(ros.joints)
    assert ros.wait_for(lambda: ros.node.count_subscribers('estimated_pose') >= 1)


@pytest.fixture
def ros():
    with RosHarness() as harness:
        yield harness


def fk_statuses(ros):
    return [s for d in ros.diagnostics for s in d.status if 'forward kinematics' in s.name]


def test_pose_from_shuffled_joint_states(ros):
    start(ros, GENG_FILE)
    p = GENG.home_position + [0.005, -0.004, 0.01]
    q = Rotation.from_rotvec([0.03, -0.02, 0.05]).as_quat()
    lengths = ik.leg_lengths(GENG, p, Rotation.from_quat(q).as_matrix())
    order = [4, 1, 5, 0, 3, 2]
    names = ['gripper'] + [GENG.leg_names[i] for i in order]
    ros.joints.publish(joint_state(names, [0.123] + [lengths[i] for i in order],
                                   sec=42, nanosec=17))
    assert ros.wait_for(lambda: ros.poses and ros.solutions)
    msg = ros.poses[0]
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (42, 17)
    assert msg.header.frame_id == GENG.base_frame
    assert_same_pose(GENG, *pose_of(msg), p, q, atol=1e-9)
    modes = ros.solutions[0]
    assert len(modes.poses) >= 2
    assert modes.header.frame_id == GENG.base_frame
    assert ros.wait_for(lambda: any(kv.key == 'num_modes' for s in fk_statuses(ros)
                                    for kv in s.values))
    keys = {kv.key for s in fk_statuses(ros) for kv in s.values}
    assert {'method', 'status', 'num_modes', 'chosen_index', 'next_mode_distance',
            'residual', 'jacobian_condition_number', 'solve_time_us'} <= keys


@pytest.mark.parametrize('names, positions, reason', [
    (['leg_1', 'leg_2', 'leg_4', 'leg_5', 'leg_6'], [0.31] * 5, 'missing leg(s) leg_3'),
    (['leg_1', 'leg_2', 'leg_3', 'leg_4', 'leg_5', 'leg_6'],
     [0.31, 0.36, math.nan, 0.45, 0.47, 0.31], 'non-finite length of leg_3'),
], ids=['missing', 'nan'])
def test_bad_measurement_rejected_with_diagnostic(ros, names, positions, reason):
    start(ros, GENG_FILE)
    ros.joints.publish(joint_state(names, positions))
    assert ros.wait_for(lambda: any(reason in kv.value for s in fk_statuses(ros)
                                    for kv in s.values))
    ros.spin_for(0.1)
    assert not ros.poses


def test_twist_from_leg_velocities(ros):
    start(ros, HEXAPOD_FILE)
    p = HEXAPOD.home_position + [0.01, 0.0, -0.01]
    R = Rotation.from_rotvec([0.0, 0.02, 0.0]).as_matrix()
    twist = np.array([0.05, -0.02, 0.01, 0.1, 0.0, -0.2])
    rates = ik.jacobian(HEXAPOD, p, R) @ twist
    lengths = ik.leg_lengths(HEXAPOD, p, R)
    ros.joints.publish(joint_state(HEXAPOD.leg_names, lengths, rates))
    assert ros.wait_for(lambda: ros.twists)
    t = ros.twists[0].twist
    assert_allclose([t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y,
                     t.angular.z], twist, atol=1e-9)
    assert ros.twists[0].header.frame_id == HEXAPOD.base_frame


def ik_to_fk(ros, config):
    """Start ik_node and fk_node (fed by ik_node's leg_lengths); return the target publisher."""
    ros.add(IKNode, config)
    fk = FKNode(context=ros.context, parameter_overrides=overrides(config),
                cli_args=['--ros-args', '-r', 'joint_states:=leg_lengths'])
    ros.executor.add_node(fk)
    ros.nodes.append(fk)
    target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
    assert ros.wait_for_subscribers(target)
    assert ros.wait_for(lambda: fk.count_publishers('leg_lengths') >= 1)
    return target


@pytest.mark.parametrize('config, geometry', [(GENG_FILE, GENG), (HEXAPOD_FILE, HEXAPOD)],
                         ids=['6-3 closed form', '6-6 newton'])
def test_ik_node_to_fk_node_reproduces_the_command(ros, config, geometry):
    poses = ros.collect(PoseStamped, 'estimated_pose')
    target = ik_to_fk(ros, config)
    p0 = geometry.home_position
    sent = []
    for k in range(5):
        p = p0 + [0.002 * k, -0.001 * k, 0.003 * k]
        q = Rotation.from_rotvec([0.004 * k, 0.0, -0.003 * k]).as_quat()
        msg = PoseStamped()
        msg.header.frame_id = geometry.base_frame
        msg.header.stamp.sec, msg.header.stamp.nanosec = 100, 10_000_000 * k
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = p.tolist()
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = q.tolist()
        target.publish(msg)
        sent.append((p, q))
        assert ros.wait_for(lambda n=k + 1: len(poses) >= n)
    for msg, (p, q) in zip(poses, sent):
        assert_same_pose(geometry, *pose_of(msg), p, q, atol=1e-9)
    assert (poses[-1].header.stamp.sec, poses[-1].header.stamp.nanosec) == (100, 40_000_000)


def test_reacquire_service_forgets_the_pose(ros):
    start(ros, GENG_FILE)
    lengths = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    ros.joints.publish(joint_state(GENG.leg_names, lengths))
    assert ros.wait_for(lambda: ros.poses)
    assert ros.node.tracker.acquired
    client = ros.probe.create_client(Trigger, 'reacquire')
    assert client.wait_for_service(timeout_sec=5.0)
    future = client.call_async(Trigger.Request())
    ros.executor.spin_until_future_complete(future, timeout_sec=5.0)
    assert future.done() and future.result().success
    assert not ros.node.tracker.acquired
    ros.joints.publish(joint_state(GENG.leg_names, lengths, nanosec=1_000_000))
    assert ros.wait_for(lambda: len(ros.poses) >= 2)
    assert_same_pose(GENG, *pose_of(ros.poses[1]), GENG.home_position, [0, 0, 0, 1.0],
                     atol=1e-9)


def test_closed_form_on_general_geometry_refused(ros):
    with pytest.raises(StartupError, match='closed_form'):
        ros.add(FKNode, HEXAPOD_FILE, fk_method='closed_form')


def test_prs3_ik_node_to_fk_node_reproduces_the_reached_pose(ros):
    reached = ros.collect(PoseStamped, 'reachable_pose')
    poses = ros.collect(PoseStamped, 'estimated_pose')
    target = ik_to_fk(ros, CONFIG_DIR / 'prs3_li_xu2005.yaml')
    for k in range(5):
        q = Rotation.from_euler('xy', [0.01 * k, -0.008 * k]).as_quat()
        msg = PoseStamped()
        msg.header.stamp.sec, msg.header.stamp.nanosec = 50, 10_000_000 * k
        msg.pose.position.z = 0.46 + 0.002 * k
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = q.tolist()
        target.publish(msg)
        assert ros.wait_for(lambda n=k + 1: len(poses) >= n and len(reached) >= n)
    # The FK estimate is the full 6-DOF pose the IK says the mechanism reaches
    # (parasitic x, y and yaw included).
    for est, ref in zip(poses, reached):
        p, q = pose_of(est)
        p_ref, q_ref = pose_of(ref)
        np.testing.assert_allclose(p, p_ref, atol=1e-9)
        assert abs(abs(np.dot(q, q_ref)) - 1.0) < 1e-12


def test_diagnostics_go_stale_when_measurements_stop(ros):
    from diagnostic_msgs.msg import DiagnosticStatus
    start(ros, GENG_FILE, fk_stale_timeout=0.3)
    lengths = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    ros.joints.publish(joint_state(GENG.leg_names, lengths))
    assert ros.wait_for(lambda: ros.poses)

    def levels():
        return [s.level for a in ros.diagnostics for s in a.status
                if s.name.endswith('forward kinematics')]
    assert ros.wait_for(lambda: DiagnosticStatus.OK in levels())
    assert ros.wait_for(lambda: levels()[-1] == DiagnosticStatus.STALE, timeout=3.0)
    # A new measurement ends the staleness (after a gap longer than the track timeout the
    # pose is re-acquired by the start-up rule, which is reported as WARN).
    ros.joints.publish(joint_state(GENG.leg_names, lengths, nanosec=300_000_000))
    assert ros.wait_for(lambda: len(ros.poses) >= 2)
    assert ros.wait_for(lambda: levels()[-1] in (DiagnosticStatus.OK, DiagnosticStatus.WARN))


@pytest.mark.parametrize('config', ['hexapod.yaml', 'geng1992_example.yaml',
                                    'prs3_li_xu2005.yaml'])
def test_a_step_target_through_sim_node_is_tracked_with_the_shipped_defaults(ros, config):
    """
    A far target at once: the simulated actuators run at their rate limit from rest.

    ik_node -> sim_node (200 Hz, 20 ms lag, 0.25 m/s) -> fk_node, shipped defaults. Every
    measurement gives a pose (none refused: delta follows the measured leg motion), and
    the estimate ends on the pose the mechanism reaches.
    """
    from stewart_ros.nodes.sim_node import SimNode
    path = CONFIG_DIR / config
    ros.add(IKNode, path)
    ros.add(SimNode, path)
    fk = ros.add(FKNode, path, diagnostics_period=0.1)
    poses = ros.collect(PoseStamped, 'estimated_pose')
    reached = ros.collect(PoseStamped, 'reachable_pose')
    diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
    target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
    assert ros.wait_for_subscribers(target)
    assert ros.wait_for(lambda: len(poses) >= 5)         # tracking the home pose
    g = fk.geometry
    msg = PoseStamped()
    msg.header.frame_id = g.base_frame
    p = g.home_position + [0.0, 0.0, 0.03]
    q = Rotation.from_euler('xy', [0.06, -0.05]).as_quat()
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = p.tolist()
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = q.tolist()
    target.publish(msg)
    ros.spin_for(1.0)
    statuses = [s for d in diagnostics for s in d.status if 'forward kinematics' in s.name]
    last = {kv.key: kv.value for kv in statuses[-1].values}
    assert int(last['measurements_rejected']) == 0, last.get('last_rejection')
    assert {s.message for s in statuses} == {'ok'}, [
        (s.message, {kv.key: kv.value for kv in s.values}) for s in statuses
        if s.message != 'ok']
    assert int(last['poses_published']) == int(last['measurements_received']) >= 20
    final_p, final_q = pose_of(poses[-1])
    if reached:                                           # a 3-PRS reaches its own pose
        p, q = pose_of(reached[-1])
    assert_allclose(final_p, p, atol=1e-6)
    assert abs(abs(np.dot(final_q, q)) - 1.0) < 1e-10
