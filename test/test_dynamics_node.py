# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The dynamics node in-process: forces arrive and match the core, bad input publishes nothing."""

from builtin_interfaces.msg import Duration
from conftest import CONFIG_DIR
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import Transform, Twist, WrenchStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.parameter import Parameter
from ros_harness import RosHarness
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.config import geometry_from_file, load_params_file
from stewart_ros.core.dynamics import make_dynamics_model
from stewart_ros.core.dynamics_base import make_trajectory
from stewart_ros.core.mass_properties import mass_properties_from_parameters
from stewart_ros.nodes.common import StartupError
from stewart_ros.nodes.dynamics_node import DynamicsNode
from trajectory_msgs.msg import JointTrajectory, MultiDOFJointTrajectory, \
    MultiDOFJointTrajectoryPoint

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)
MASS = mass_properties_from_parameters(load_params_file(HEXAPOD_FILE), HEXAPOD)


def _twist(values):
    t = Twist()
    t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = map(
        float, values)
    return t


def trajectory_msg(P, Q, XI=None, XID=None, dt=0.01, frame='base'):
    """Build a MultiDOFJointTrajectory of the given samples (velocities optional)."""
    msg = MultiDOFJointTrajectory()
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = 7, 500
    msg.joint_names = ['platform']
    for k in range(len(P)):
        pt = MultiDOFJointTrajectoryPoint()
        tr = Transform()
        tr.translation.x, tr.translation.y, tr.translation.z = map(float, P[k])
        tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = map(float, Q[k])
        pt.transforms = [tr]
        if XI is not None:
            pt.velocities = [_twist(XI[k])]
        if XID is not None:
            pt.accelerations = [_twist(XID[k])]
        ns = int(round(k * dt * 1e9))
        pt.time_from_start = Duration(sec=ns // 10**9, nanosec=ns % 10**9)
        msg.points.append(pt)
    return msg


def samples(n, seed=4):
    """Reachable poses near home with random twists and accelerations."""
    rng = np.random.default_rng(seed)
    P = HEXAPOD.home_position + rng.normal(0.0, 0.01, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (n, 3))).as_quat()
    return P, Q, rng.normal(0.0, 0.2, (n, 6)), rng.normal(0.0, 3.0, (n, 6))


@pytest.fixture
def ros(request):
    """Harness with a dynamics node (extra parameters by indirect parametrisation)."""
    extra = dict(diagnostics_period=0.2, **getattr(request, 'param', {}))
    with RosHarness() as harness:
        harness.node = harness.add(DynamicsNode, HEXAPOD_FILE, **extra)
        harness.trajectory = harness.probe.create_publisher(MultiDOFJointTrajectory,
                                                            'desired_trajectory', 10)
        harness.wrench = harness.probe.create_publisher(WrenchStamped, 'external_wrench', 10)
        harness.forces = harness.collect(JointState, 'leg_forces')
        harness.commands = harness.collect(Float64MultiArray, 'leg_force_commands')
        harness.legs = harness.collect(JointTrajectory, 'leg_trajectory')
        harness.diagnostics = harness.collect(DiagnosticArray, '/diagnostics')
        assert harness.wait_for_subscribers(harness.trajectory)
        assert harness.wait_for_subscribers(harness.wrench)
        assert harness.wait_for(lambda: harness.node.count_subscribers('leg_forces') >= 1)
        yield harness


def _warnings(ros, key):
    return [s for a in ros.diagnostics for s in a.status if s.level == DiagnosticStatus.WARN
            and any(kv.key.startswith(key) for kv in s.values)]


def test_single_point_forces_match_the_core(ros):
    P, Q, XI, XID = samples(1)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: ros.forces and ros.commands)
    expected = make_dynamics_model('lagrange', HEXAPOD, MASS).trajectory_forces(
        make_trajectory(P, Q, XI, XID))
    msg = ros.forces[0]
    assert list(msg.name) == list(HEXAPOD.leg_names)
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (7, 500)
    assert_allclose(msg.position, expected.lengths[0], atol=1e-12)
    assert_allclose(msg.velocity, expected.rates[0], atol=1e-12)
    assert_allclose(msg.effort, expected.forces[0], rtol=1e-10)
    assert_allclose(ros.commands[0].data, expected.forces[0], rtol=1e-10)
    ros.spin_for(0.05)
    assert not ros.legs        # one point: no leg trajectory


def test_trajectory_gives_leg_trajectory_missing_rates_are_zero(ros):
    P, Q, _, _ = samples(5)
    ros.trajectory.publish(trajectory_msg(P, Q, dt=0.25))
    assert ros.wait_for(lambda: ros.legs and ros.forces)
    expected = make_dynamics_model('lagrange', HEXAPOD, MASS).trajectory_forces(
        make_trajectory(P, Q))
    out = ros.legs[0]
    assert list(out.joint_names) == list(HEXAPOD.leg_names)
    assert len(out.points) == 5
    for k, pt in enumerate(out.points):
        assert_allclose(pt.positions, expected.lengths[k], atol=1e-12)
        assert_allclose(pt.velocities, 0.0, atol=1e-15)
        assert_allclose(pt.accelerations, 0.0, atol=1e-15)
        assert_allclose(pt.effort, expected.forces[k], rtol=1e-10)
        assert pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec == \
            pytest.approx(0.25 * k)
    assert_allclose(ros.forces[0].effort, expected.forces[0], rtol=1e-10)


def test_external_wrench_in_the_platform_frame(ros):
    P, Q, XI, XID = samples(2)
    wrench = WrenchStamped()
    wrench.header.frame_id = 'platform'
    wrench.wrench.force.x, wrench.wrench.force.z = 20.0, -50.0
    wrench.wrench.torque.y = 3.0
    ros.wrench.publish(wrench)
    ros.spin_for(0.05)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: ros.legs)
    R = Rotation.from_quat(Q).as_matrix()
    w_base = np.c_[R @ [20.0, 0.0, -50.0], R @ [0.0, 3.0, 0.0]]
    expected = make_dynamics_model('lagrange', HEXAPOD, MASS).trajectory_forces(
        make_trajectory(P, Q, XI, XID, w_base))
    for k in range(2):
        assert_allclose(ros.legs[0].points[k].effort, expected.forces[k], rtol=1e-10)


def test_unreachable_point_publishes_nothing_and_names_it(ros):
    P, Q, XI, XID = samples(3)
    P[2] = [0.0, 0.0, 0.80]              # beyond the stroke
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID, dt=0.5))
    assert ros.wait_for(lambda: _warnings(ros, 'last_rejection_field'))
    ros.spin_for(0.1)
    assert not ros.forces and not ros.commands and not ros.legs
    values = {kv.key: kv.value for kv in _warnings(ros, 'last_rejection_field')[0].values}
    assert values['last_rejection_field'] == 'limits'
    assert 'point 2 (t = 1 s)' in values['last_rejection']
    assert 'max_length' in values['last_rejection']


@pytest.mark.parametrize('ros', [{'leg_force_limit': [60.0] * 6}], indirect=True)
def test_force_over_the_limit_is_published_and_diagnosed(ros):
    P, Q, XI, XID = samples(4)
    XID[3] *= 20.0                       # a violent last point
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID, dt=0.1))
    assert ros.wait_for(lambda: ros.legs and _warnings(ros, 'force_limit.'))
    values = {kv.key: kv.value for kv in _warnings(ros, 'force_limit.')[0].values}
    over = {k: v for k, v in values.items() if k.startswith('force_limit.')}
    assert over and all('limit 60 N' in v for v in over.values())
    assert any('t = 0.3 s (point 3)' in v for v in over.values())


@pytest.mark.parametrize('ros', [{'dynamics_model': 'energy_balance'}], indirect=True)
def test_energy_balance_model_and_parameter_validation(ros):
    P, Q, XI, XID = samples(1)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: ros.forces)
    expected = make_dynamics_model('energy_balance', HEXAPOD, MASS).trajectory_forces(
        make_trajectory(P, Q, XI, XID))
    assert_allclose(ros.forces[0].effort, expected.forces[0], rtol=1e-10)
    node = ros.node
    result = node.set_parameters([Parameter('platform_mass', value=-3.0)])[0]
    assert not result.successful
    result = node.set_parameters([Parameter('leg_rod_length', value=[0.9] * 6)])[0]
    assert not result.successful and 'leg_rod_length' in result.reason
    result = node.set_parameters([Parameter('dynamics_model', value='newton')])[0]
    assert not result.successful and 'lagrange' in result.reason
    result = node.set_parameters([Parameter('dynamics_model', value='lagrange')])[0]
    assert result.successful
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: len(ros.forces) >= 2)
    lagrange = make_dynamics_model('lagrange', HEXAPOD, MASS).trajectory_forces(
        make_trajectory(P, Q, XI, XID))
    assert_allclose(ros.forces[1].effort, lagrange.forces[0], rtol=1e-10)


def test_bad_start_up_parameters_stop_the_node():
    with RosHarness() as harness:
        with pytest.raises(StartupError, match='dynamics_model'):
            harness.add(DynamicsNode, HEXAPOD_FILE, dynamics_model='newton')
        with pytest.raises(StartupError, match='platform_inertia'):
            harness.add(DynamicsNode, HEXAPOD_FILE, platform_inertia=[1.0] * 9)


def test_point_without_pose_or_in_wrong_frame_is_rejected(ros):
    P, Q, XI, XID = samples(2)
    msg = trajectory_msg(P, Q, XI, XID)
    msg.points[1].transforms = []
    ros.trajectory.publish(msg)
    assert ros.wait_for(lambda: _warnings(ros, 'last_rejection_field'))
    values = {kv.key: kv.value for kv in _warnings(ros, 'last_rejection_field')[0].values}
    assert values['last_rejection_field'] == 'desired_trajectory.points[1].transforms'
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID, frame='world'))
    ros.spin_for(0.2)
    assert not ros.forces and not ros.legs
