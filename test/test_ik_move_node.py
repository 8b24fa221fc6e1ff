# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
ik_node in move mode over DDS: the received command stream, checked by finite differences.

Each test starts ``ik_node`` in its own context and reads what a drive would read: the
setpoints of ``commanded_pose`` and ``leg_lengths`` in the order they arrive, one per command
period. The bounds are checked on finite differences of those samples (a k-th difference
over the period is a weighted mean of the k-th derivative, so it never exceeds the bound of
that derivative), the end poses against transforms built here with scipy.
"""

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.parameter import Parameter
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from stewart_ros.core import prs3
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.nodes.ik_moves import MOVE_IN_PROGRESS
from stewart_ros.nodes.ik_node import IKNode
from support.mechanisms import CONFIG_DIR
from support.motion_cases import homogeneous
from support.ros_harness import RosHarness

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)
RATE = 250.0
DT = 1.0 / RATE
#: Relative slack on a bound checked by finite differences (rounding of the samples).
SLACK = 1e-6
DEEP = 10000


def pose_msg(p, q, frame='base'):
    msg = PoseStamped()
    msg.header.frame_id = frame
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = map(float, p)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = map(float, q)
    return msg


def quat(rotvec):
    return tuple(Rotation.from_rotvec(rotvec).as_quat())


def positions(poses):
    return np.array([[m.pose.position.x, m.pose.position.y, m.pose.position.z] for m in poses])


def quaternions(poses):
    return np.array([[m.pose.orientation.x, m.pose.orientation.y, m.pose.orientation.z,
                      m.pose.orientation.w] for m in poses])


def differences(x, order, dt=DT):
    return np.diff(np.asarray(x, dtype=float), order, axis=0) / dt ** order


def status_values(ros):
    """Key-value pairs of the last ik_node status."""
    for array in reversed(ros.diagnostics):
        for s in array.status:
            if s.name.startswith('ik_node'):
                return {kv.key: kv.value for kv in s.values}
    return {}


class Rig:
    """ik_node and a probe reading its command stream."""

    def __init__(self, ros, config=HEXAPOD_FILE, **params):
        params = {'motion_mode': 'move', 'command_rate': RATE, 'diagnostics_period': 0.1,
                  **params}
        self.ros = ros
        self.node = ros.add(IKNode, config, **params)
        self.target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        self.poses = ros.collect(PoseStamped, 'commanded_pose', DEEP)
        self.lengths = ros.collect(JointState, 'leg_lengths', DEEP)
        self.commands = ros.collect(Float64MultiArray, 'leg_length_commands', DEEP)
        ros.diagnostics = ros.collect(DiagnosticArray, '/diagnostics', 100)
        assert ros.wait_for_subscribers(self.target)
        assert ros.wait_for(lambda: self.node.count_subscribers('commanded_pose') >= 1
                            and self.node.count_subscribers('leg_lengths') >= 1)

    def at_rest(self) -> bool:
        return not self.node.motion.busy and self.node.prepare_to_deactivate() is None

    def move(self, p, q, frame='base', timeout=20.0):
        """Send a target and wait until the stream it starts has ended and arrived."""
        self.target.publish(pose_msg(p, q, frame))
        assert self.ros.wait_for(lambda: self.node.motion.busy or self.node.report.rejected,
                                 timeout=5.0)
        self.wait_at_rest(timeout)

    def wait_at_rest(self, timeout=20.0):
        ros = self.ros
        assert ros.wait_for(lambda: self.at_rest() and len(self.poses) == self.node._cycles
                            and len(self.lengths) == self.node._cycles
                            and len(self.commands) == self.node._cycles, timeout=timeout)

    def call_stop(self) -> Trigger.Response:
        client = self.ros.probe.create_client(Trigger, 'stop')
        assert self.ros.wait_for(client.service_is_ready)
        future = client.call_async(Trigger.Request())
        assert self.ros.wait_for(future.done)
        return future.result()


@pytest.fixture
def ros():
    with RosHarness() as harness:
        yield harness


def assert_linear_bounds(P, bounds, start=None):
    """Speed, acceleration and jerk of the tool origin by finite differences."""
    if start is not None:
        P = np.vstack([start, P])
    for order, bound in zip((1, 2, 3), bounds):
        worst = np.max(np.linalg.norm(differences(P, order), axis=1))
        assert worst <= bound * (1 + SLACK) + 1e-9, (order, worst, bound)


def test_a_move_ends_exactly_at_the_target_at_rest_within_every_bound(ros):
    rig = Rig(ros)
    p, q = (0.04, -0.03, 0.60), quat([0.03, -0.05, 0.1])
    rig.move(p, q)
    assert rig.node.report.accepted == 1 and rig.node._cycles > 50
    last = rig.poses[-1]
    assert_allclose(positions([last])[0], p, rtol=0.0, atol=1e-15)
    assert_allclose(quaternions([last])[0], q, rtol=0.0, atol=1e-15)
    expected = ik.leg_lengths(HEXAPOD, np.array(p), Rotation.from_quat(q).as_matrix())
    assert_allclose(rig.lengths[-1].position, expected, rtol=0.0, atol=1e-12)
    assert_allclose(rig.commands[-1].data, expected, rtol=0.0, atol=1e-12)
    assert list(rig.lengths[-1].velocity) == [0.0] * 6
    assert rig.lengths[-1].header.stamp == last.header.stamp
    # the bounds, on the stream as received (from the home pose at rest)
    assert_linear_bounds(positions(rig.poses), (0.1, 1.0, 10.0), start=HEXAPOD.home_position)
    q0 = Rotation.from_quat(HEXAPOD.home_quaternion)
    angles = [0.0] + [(Rotation.from_quat(x) * q0.inv()).magnitude()
                      for x in quaternions(rig.poses)]
    for order, bound in zip((1, 2, 3), (0.5, 5.0, 50.0)):
        assert np.max(np.abs(differences(angles, order))) <= bound * (1 + SLACK) + 1e-6
    # the reported leg rates are the derivatives of the reported lengths (central differences)
    L = np.array([m.position for m in rig.lengths])
    rates = np.array([m.velocity for m in rig.lengths])
    assert_allclose((L[2:] - L[:-2]) / (2 * DT), rates[1:-1], rtol=0.0, atol=1e-3)
    assert np.max(np.abs(rates)) <= 1.0
    assert ros.wait_for(lambda: status_values(ros).get('motion_state') == 'idle')
    values = status_values(ros)
    assert values['last_plan'] == 'move accepted'
    assert int(values['command_cycles']) == len(rig.poses)


def test_leg_limits_slow_the_move_and_the_scale_is_reported(ros):
    rig = Rig(ros, leg_max_speed=[0.02], leg_max_acceleration=[0.2])
    rig.move((0.0, 0.0, 0.62), quat([0.0, 0.0, 0.0]))
    values = status_values(ros)
    scale = float(values['last_plan_scale'])
    assert 0.0 < scale < 1.0 and values['last_plan_limiting'].startswith('leg_')
    rates = np.array([m.velocity for m in rig.lengths])
    L = np.vstack([HEXAPOD.home_leg_lengths if hasattr(HEXAPOD, 'home_leg_lengths') else
                   ik.leg_lengths(HEXAPOD, HEXAPOD.home_position, np.eye(3)),
                   [m.position for m in rig.lengths]])
    assert np.max(np.abs(rates)) <= 0.02 * (1 + SLACK)
    assert np.max(np.abs(differences(L, 1))) <= 0.02 * (1 + SLACK)
    assert np.max(np.abs(differences(L, 2))) <= 0.2 * (1 + SLACK) + 1e-9
    # the limit is what bounds the move: it gets close to the bound it was slowed for
    peak_speed, peak_acc = np.max(np.abs(rates)), np.max(np.abs(differences(L, 2)))
    assert peak_speed > 0.9 * 0.02 or peak_acc > 0.9 * 0.2


def test_a_replan_mid_move_is_continuous_and_ends_at_the_new_target(ros):
    rig = Rig(ros, move_plan_lead=0.04)
    first, second = (0.06, 0.03, 0.60), (-0.03, 0.04, 0.57)
    rig.target.publish(pose_msg(first, quat([0.0, 0.0, 0.0])))
    assert ros.wait_for(lambda: len(rig.poses) >= 60)
    rig.target.publish(pose_msg(second, quat([0.0, 0.0, 0.1])))
    rig.wait_at_rest()
    assert rig.node.report.accepted == 2, status_values(ros)
    P = positions(rig.poses)
    assert_allclose(P[-1], second, rtol=0.0, atol=1e-15)
    # it did not reach the first target, and no velocity or acceleration jumped
    assert np.min(np.linalg.norm(P - first, axis=1)) > 1e-3
    assert_linear_bounds(P, (0.1, 1.0, 10.0), start=HEXAPOD.home_position)
    assert list(rig.lengths[-1].velocity) == [0.0] * 6


def test_a_path_through_an_unreachable_middle_is_refused_before_any_command(ros):
    rig = Rig(ros, CONFIG_DIR / 'geng1992_example.yaml')
    p1, p2 = (0.1042, 0.0598, 0.2521), (0.1586, 0.0686, 0.2587)
    g = rig.node.geometry
    assert ik.solve(g, np.array(p2), np.eye(3)).within_limits      # the end is reachable
    rig.move(p1, (0.0, 0.0, 0.0, 1.0))
    assert rig.node.report.accepted == 1
    sent = len(rig.poses)
    rig.target.publish(pose_msg(p2, (0.0, 0.0, 0.0, 1.0)))
    assert ros.wait_for(lambda: rig.node.report.rejected == 1)
    ros.spin_for(0.3)
    assert len(rig.poses) == sent and len(rig.lengths) == sent and not rig.node.motion.busy
    assert ros.wait_for(lambda: status_values(ros).get('last_rejection_field') == 'move')
    values = status_values(ros)
    assert 'violation.leg_1.min_length' in values
    assert 0.0 < float(values['first_failure_time']) < float('inf')
    assert 'leg_1: min_length' in values['last_rejection']


def test_stop_brings_the_stream_to_rest_within_the_bounds(ros):
    rig = Rig(ros, max_linear_velocity=0.03)
    target = (0.0, 0.06, 0.58)
    rig.target.publish(pose_msg(target, quat([0.0, 0.0, 0.0])))
    assert ros.wait_for(lambda: len(rig.poses) >= 100)
    assert rig.node.prepare_to_deactivate() == MOVE_IN_PROGRESS
    refused = rig.node.set_parameters([Parameter('max_linear_velocity', value=0.05)])[0]
    assert not refused.successful and 'a move is in progress' in refused.reason
    response = rig.call_stop()
    assert response.success and response.message.startswith('stopping: at rest in')
    rig.wait_at_rest()
    P = positions(rig.poses)
    assert np.linalg.norm(P[-1] - target) > 1e-3                   # stopped on the way
    assert_linear_bounds(P, (0.03, 1.0, 10.0), start=HEXAPOD.home_position)
    assert list(rig.lengths[-1].velocity) == [0.0] * 6
    assert rig.node.prepare_to_deactivate() is None
    assert rig.call_stop().message == 'at rest'
    # at rest the motion parameters change, and the next move starts where the stop ended
    assert rig.node.set_parameters([Parameter('max_linear_velocity', value=0.05)])[0].successful
    n = len(rig.poses)
    rig.move(target, quat([0.0, 0.0, 0.0]))
    assert_linear_bounds(positions(rig.poses[n - 1:]), (0.05, 1.0, 10.0))
    assert_allclose(positions(rig.poses)[-1], target, rtol=0.0, atol=1e-15)


@pytest.mark.parametrize('config', [HEXAPOD_FILE, CONFIG_DIR / 'prs3_li_xu2005.yaml'],
                         ids=['hexapod', 'prs3'])
def test_stop_before_the_first_cycle_of_a_target_already_reached_answers(ros, config):
    # The target is the commanded pose (sent again): a move of no cycles. The callbacks are
    # called directly, so stop comes before the next command cycle, deterministically.
    rig = Rig(ros, config)
    home = rig.node.motion.setpoint
    rig.node._on_target(pose_msg(home.position, home.quaternion))
    response = rig.node._on_stop(Trigger.Request(), Trigger.Response())
    assert response.success, response.message
    rig.wait_at_rest()
    assert rig.node.report.rejected == 0
    assert_allclose(positions(rig.poses), [home.position] * len(rig.poses), rtol=0, atol=0)
    assert all(list(m.velocity) == [0.0] * len(home.actuator_rates) for m in rig.lengths)
    assert rig.call_stop().message == 'at rest'


def test_frames_a_work_target_and_a_tool_rotation_about_the_pivot(ros):
    work = (0.02, -0.01, 0.3, *Rotation.from_euler('z', 0.4).as_quat())
    tool = (0.01, 0.02, 0.05, *Rotation.from_euler('x', 0.1).as_quat())
    rig = Rig(ros, work_frame_pose=list(work), tool_frame_pose=list(tool))
    X_BW, X_PT = homogeneous(work[:3], work[3:]), homogeneous(tool[:3], tool[3:])
    p_WT, q_WT = (0.01, 0.02, 0.28), quat([0.02, 0.0, -0.05])
    rig.move(p_WT, q_WT, frame='work')
    assert rig.node.report.accepted == 1
    X_BP = X_BW @ homogeneous(p_WT, q_WT) @ np.linalg.inv(X_PT)
    last = rig.poses[-1]
    assert_allclose(homogeneous(positions([last])[0], quaternions([last])[0]), X_BP,
                    rtol=0.0, atol=1e-12)
    pivot = (X_BP @ X_PT)[:3, 3]
    n = len(rig.poses)
    rig.move((0.0, 0.0, 0.0), quat([0.0, 0.04, 0.03]), frame='tool')
    assert rig.node.report.accepted == 2 and len(rig.poses) > n + 10
    for m in rig.poses[n:]:          # the tool point stays where it is through the move
        X = homogeneous(positions([m])[0], quaternions([m])[0]) @ X_PT
        assert_allclose(X[:3, 3], pivot, rtol=0.0, atol=1e-12)
    X_end = homogeneous(positions(rig.poses[-1:])[0], quaternions(rig.poses[-1:])[0]) @ X_PT
    expected = X_BP @ X_PT @ homogeneous((0.0, 0.0, 0.0), quat([0.0, 0.04, 0.03]))
    assert_allclose(X_end, expected, rtol=0.0, atol=1e-12)


def test_a_3prs_move_ends_at_the_constrained_pose(ros):
    rig = Rig(ros, CONFIG_DIR / 'prs3_li_xu2005.yaml')
    psi, theta, z = 0.05, -0.03, 0.48
    q = tuple((Rotation.from_euler('y', theta) * Rotation.from_euler('x', psi)).as_quat())
    rig.move((0.0, 0.0, z), q)
    g = rig.node.geometry
    x = prs3.coordinates_from_pose((0.0, 0.0, z), q)
    p_expected, q_expected = prs3.constrained_pose(g, *x)
    last = rig.poses[-1]
    assert_allclose(positions([last])[0], p_expected, rtol=0.0, atol=1e-12)
    assert Rotation.from_quat(quaternions([last])[0]).inv() * Rotation.from_quat(q_expected) \
        is not None
    angle = (Rotation.from_quat(quaternions([last])[0]).inv()
             * Rotation.from_quat(q_expected)).magnitude()
    assert angle < 1e-12
    assert_allclose(rig.lengths[-1].position, rig.node.mechanism.ik(
        0.0, 0.0, z, *q).commands, rtol=0.0, atol=1e-12)
    assert list(rig.lengths[-1].velocity) == [0.0] * 3 and len(rig.lengths[-1].name) == 3
    sliders = np.array([m.position for m in rig.lengths])
    assert np.max(np.abs(differences(sliders, 1))) <= 1.0 * (1 + SLACK)
    assert np.max(np.abs(differences(sliders, 2))) <= 10.0 * (1 + SLACK)


def test_soak_at_1khz_loses_no_command(ros):
    """CI-sized soak: 3 s of a 1 kHz stream, every command received, in order, continuous."""
    rig = Rig(ros, command_rate=1000.0, max_linear_velocity=0.002, diagnostics_period=1.0)
    rig.target.publish(pose_msg((0.0, 0.0, 0.58), quat([0.0, 0.0, 0.0])))
    assert ros.wait_for(lambda: rig.node._cycles >= 3000, timeout=30.0)
    rig.call_stop()
    rig.wait_at_rest()
    assert len(rig.commands) == len(rig.lengths) == len(rig.poses) == rig.node._cycles
    stamps = [m.header.stamp.sec * 10 ** 9 + m.header.stamp.nanosec for m in rig.lengths]
    assert all(b > a for a, b in zip(stamps, stamps[1:]))
    P = positions(rig.poses)
    assert_linear_bounds(P, (0.002, 1.0, 10.0), start=HEXAPOD.home_position)
    assert P[-1, 2] - HEXAPOD.home_position[2] > 0.005           # it moved all along


def test_a_target_in_an_unknown_frame_is_refused_and_a_parameter_out_of_range_too(ros):
    rig = Rig(ros)
    rig.target.publish(pose_msg((0.0, 0.0, 0.58), (0.0, 0.0, 0.0, 1.0), frame='world'))
    assert ros.wait_for(lambda: rig.node.report.rejected == 1)
    ros.spin_for(0.1)
    assert not rig.poses and not rig.node.motion.busy
    assert rig.node.report.last_rejection[0] == 'target_pose.header.frame_id'
    for name, value in (('cartesian_z_range', [0.7, 0.8]),        # home would be outside
                        ('work_frame_pose', [0.0] * 7), ('motion_mode', 'fast'),
                        ('command_rate', 500.0), ('leg_max_speed', [2.0])):
        result = rig.node.set_parameters([Parameter(name, value=value)])[0]
        assert not result.successful, name
    assert rig.node.params.motion_mode == 'move'
    # the mode changes at rest; servo mode then commands targets at once
    assert rig.node.set_parameters([Parameter('motion_mode', value='servo')])[0].successful
    assert rig.node.motion is None
    rig.target.publish(pose_msg((0.0, 0.0, 0.58), (0.0, 0.0, 0.0, 1.0)))
    assert ros.wait_for(lambda: rig.lengths)
    assert not rig.poses and len(rig.lengths) == 1
    assert rig.call_stop().message == 'servo mode: nothing moves on its own'
