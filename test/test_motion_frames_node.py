# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Frames and soft limits in servo mode, fk_node's tool pose, the setpoints for dynamics_node.

Over DDS in one process; the expected poses are transforms built here with scipy.
"""

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.core.hexapod import ik
from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.motion_cases import homogeneous
from support.ros_harness import overrides, RosHarness
from test_ik_move_node import (HEXAPOD, HEXAPOD_FILE, pose_msg, positions, quat, quaternions,
                               Rig, status_values)
from trajectory_msgs.msg import MultiDOFJointTrajectory

WORK = (0.02, -0.01, 0.3, *Rotation.from_euler('z', 0.4).as_quat())
TOOL = (0.01, 0.02, 0.05, *Rotation.from_euler('x', 0.1).as_quat())
X_BW, X_PT = homogeneous(WORK[:3], WORK[3:]), homogeneous(TOOL[:3], TOOL[3:])


def lengths_of(X_BP):
    return ik.leg_lengths(HEXAPOD, X_BP[:3, 3], X_BP[:3, :3])


def test_servo_targets_in_the_work_and_tool_frames():
    with RosHarness() as ros:
        ros.add(IKNode, HEXAPOD_FILE, work_frame_pose=list(WORK), tool_frame_pose=list(TOOL))
        target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        lengths = ros.collect(JointState, 'leg_lengths')
        assert ros.wait_for_subscribers(target)
        p_WT, q_WT = (0.01, 0.02, 0.28), quat([0.02, 0.0, -0.05])
        target.publish(pose_msg(p_WT, q_WT, 'work'))
        assert ros.wait_for(lambda: len(lengths) == 1)
        X_BP = X_BW @ homogeneous(p_WT, q_WT) @ np.linalg.inv(X_PT)
        assert_allclose(lengths[0].position, lengths_of(X_BP), rtol=0.0, atol=1e-12)
        # a rotation in the tool frame turns the platform about the tool point
        rotation = quat([0.0, 0.04, 0.03])
        target.publish(pose_msg((0.0, 0.0, 0.0), rotation, 'tool'))
        assert ros.wait_for(lambda: len(lengths) == 2)
        X_BP2 = X_BP @ X_PT @ homogeneous((0.0, 0.0, 0.0), rotation) @ np.linalg.inv(X_PT)
        assert_allclose((X_BP2 @ X_PT)[:3, 3], (X_BP @ X_PT)[:3, 3], rtol=0.0, atol=1e-12)
        assert_allclose(lengths[1].position, lengths_of(X_BP2), rtol=0.0, atol=1e-12)
        # the platform frame is still the base frame's: unchanged servo behaviour
        target.publish(pose_msg(HEXAPOD.home_position, (0.0, 0.0, 0.0, 1.0), 'base'))
        assert ros.wait_for(lambda: len(lengths) == 3)
        home = ik.leg_lengths(HEXAPOD, HEXAPOD.home_position, np.eye(3))
        assert_allclose(lengths[2].position, home, atol=1e-12)


def test_servo_refuses_a_target_outside_a_cartesian_soft_limit():
    with RosHarness() as ros:
        node = ros.add(IKNode, HEXAPOD_FILE, cartesian_max_tilt=0.05,
                       cartesian_max_radius=0.02, diagnostics_period=0.1)
        target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        lengths = ros.collect(JointState, 'leg_lengths')
        ros.diagnostics = ros.collect(DiagnosticArray, '/diagnostics', 100)
        assert ros.wait_for_subscribers(target)
        for k, (p, rotvec, limit) in enumerate((((0.0, 0.0, 0.58), [0.08, 0.0, 0.0], 'tilt'),
                                                ((0.03, 0.0, 0.58), [0.0, 0.0, 0.0],
                                                 'radius'))):
            target.publish(pose_msg(p, quat(rotvec)))
            assert ros.wait_for(lambda: node.report.rejected == k + 1)
            assert ros.wait_for(lambda: f'violation.cartesian.{limit}' in status_values(ros))
        ros.spin_for(0.1)
        assert not lengths
        target.publish(pose_msg((0.01, 0.0, 0.58), quat([0.04, 0.0, 0.0])))
        assert ros.wait_for(lambda: lengths)


def test_reachability_queries_name_the_cartesian_soft_limits():
    with RosHarness() as ros:
        ros.add(IKNode, HEXAPOD_FILE, cartesian_max_tilt=0.05)
        check = ros.probe.create_publisher(PoseStamped, 'check_pose', 10)
        answers = ros.collect(DiagnosticArray, 'reachability')
        assert ros.wait_for_subscribers(check)
        # A tilt of 0.08 rad (by hand: the angle between the tool z axis and W's z axis)
        # is beyond the limit; 0.04 rad is within; both are within the strokes.
        for rotvec in ([0.08, 0.0, 0.0], [0.04, 0.0, 0.0]):
            tilt = np.arccos(Rotation.from_rotvec(rotvec).apply([0.0, 0.0, 1.0])[2])
            assert np.isclose(tilt, rotvec[0])
            check.publish(pose_msg((0.0, 0.0, 0.58), quat(rotvec)))
        assert ros.wait_for(lambda: len(answers) == 2)
        beyond, within = ({kv.key: kv.value for kv in a.status[0].values} for a in answers)
        assert 'violation.cartesian.tilt' in beyond, beyond
        assert not any(k.startswith('violation.') for k in within), within


def test_fk_node_publishes_the_tool_pose_in_the_work_frame():
    with RosHarness() as ros:
        ros.add(FKNode, HEXAPOD_FILE, work_frame_pose=list(WORK), tool_frame_pose=list(TOOL),
                work_frame='table')
        joints = ros.probe.create_publisher(JointState, 'joint_states', 10)
        tool = ros.collect(PoseStamped, 'estimated_tool_pose')
        assert ros.wait_for_subscribers(joints)
        p, q = np.array([0.01, -0.02, 0.58]), quat([0.03, -0.02, 0.05])
        X_BP = homogeneous(p, q)
        for k in range(1, 6):           # from home to the pose, tracked step by step
            s = k / 5
            X = homogeneous(HEXAPOD.home_position + s * (p - HEXAPOD.home_position),
                            quat(s * np.array(Rotation.from_quat(q).as_rotvec())))
            msg = JointState(name=list(HEXAPOD.leg_names), position=list(lengths_of(X)))
            msg.header.stamp.sec, msg.header.stamp.nanosec = 7, k * 10_000_000
            ros.spin_for(0.01)
            joints.publish(msg)
            assert ros.wait_for(lambda: len(tool) == k)
        msg = tool[-1]
        assert msg.header.frame_id == 'table'
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (7, 50_000_000)
        X_WT = np.linalg.inv(X_BW) @ X_BP @ X_PT
        assert_allclose(homogeneous(positions([msg])[0], quaternions([msg])[0]), X_WT,
                        rtol=0.0, atol=1e-9)


def test_dynamics_node_takes_the_generated_setpoints():
    """commanded_trajectory, remapped onto desired_trajectory: forces for every setpoint."""
    with RosHarness() as ros:
        rig = Rig(ros)
        dynamics = DynamicsNode(context=ros.context, parameter_overrides=overrides(
            HEXAPOD_FILE), cli_args=['--ros-args', '-r', 'desired_trajectory:='
                                     'commanded_trajectory'])
        ros.executor.add_node(dynamics)
        ros.nodes.append(dynamics)
        setpoints = ros.collect(MultiDOFJointTrajectory, 'commanded_trajectory', 10000)
        forces = ros.collect(JointState, 'leg_forces', 10000)
        assert ros.wait_for(lambda: rig.node.count_subscribers('commanded_trajectory') >= 2)
        rig.move((0.03, 0.02, 0.6), quat([0.0, 0.05, 0.0]))
        n = rig.node._cycles
        assert ros.wait_for(lambda: len(setpoints) == n and len(forces) == n)
        stamps = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in rig.poses]
        assert [(m.header.stamp.sec, m.header.stamp.nanosec) for m in forces] == stamps
        assert [(m.header.stamp.sec, m.header.stamp.nanosec) for m in setpoints] == stamps
        # the setpoints' twists and accelerations are the derivatives of the commanded poses
        dt = 1.0 / 250.0
        P = positions(rig.poses)
        V = np.array([[p.velocities[0].linear.x, p.velocities[0].linear.y,
                       p.velocities[0].linear.z] for m in setpoints for p in m.points])
        A = np.array([[p.accelerations[0].linear.x, p.accelerations[0].linear.y,
                       p.accelerations[0].linear.z] for m in setpoints for p in m.points])
        assert_allclose((P[2:] - P[:-2]) / (2 * dt), V[1:-1], rtol=0.0, atol=10.0 * dt ** 2)
        assert_allclose((P[2:] - 2 * P[1:-1] + P[:-2]) / dt ** 2, A[1:-1], rtol=0.0,
                        atol=10.0 * dt)
        T = np.array([[m.points[0].transforms[0].translation.x,
                       m.points[0].transforms[0].translation.y,
                       m.points[0].transforms[0].translation.z] for m in setpoints])
        assert_allclose(T, P, rtol=0.0, atol=0.0)
        # the legs' positions in leg_forces are the commanded ones
        assert_allclose([m.position for m in forces], [m.position for m in rig.lengths],
                        rtol=0.0, atol=1e-12)
        assert all(np.all(np.isfinite(m.effort)) and len(m.effort) == 6 for m in forces)
