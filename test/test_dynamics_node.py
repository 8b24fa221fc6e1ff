# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The dynamics node in-process (hexapod, 3-PRS): forces match the core, bad input is refused."""

import contextlib

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import WrenchStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.parameter import Parameter
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core import prs3
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.core.trajectory import make_trajectory
from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.dynamics_node import DynamicsNode
from support.mechanisms import CONFIG_DIR
from support.messages import trajectory_msg
from support.ros_harness import RosHarness

from trajectory_msgs.msg import JointTrajectory, MultiDOFJointTrajectory

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)
MASS = mass_properties_from_parameters(load_params_file(HEXAPOD_FILE), HEXAPOD)
PRS3_FILE = CONFIG_DIR / 'prs3_li_xu2005.yaml'
PRS3 = prs3.prs3_geometry_from_file(PRS3_FILE)


def samples(n, seed=4):
    """Reachable poses near home with random twists and accelerations."""
    rng = np.random.default_rng(seed)
    P = HEXAPOD.home_position + rng.normal(0.0, 0.01, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (n, 3))).as_quat()
    return P, Q, rng.normal(0.0, 0.2, (n, 6)), rng.normal(0.0, 3.0, (n, 6))


@contextlib.contextmanager
def dynamics_harness(config, request, *, wrench: bool):
    """Harness with a dynamics node (extra parameters by indirect parametrisation)."""
    extra = dict(diagnostics_period=0.2, **getattr(request, 'param', {}))
    with RosHarness() as harness:
        harness.node = harness.add(DynamicsNode, config, **extra)
        harness.trajectory = harness.probe.create_publisher(MultiDOFJointTrajectory,
                                                            'desired_trajectory', 10)
        harness.forces = harness.collect(JointState, 'leg_forces')
        harness.commands = harness.collect(Float64MultiArray, 'leg_force_commands')
        harness.legs = harness.collect(JointTrajectory, 'leg_trajectory')
        harness.diagnostics = harness.collect(DiagnosticArray, '/diagnostics')
        assert harness.wait_for_subscribers(harness.trajectory)
        if wrench:
            harness.wrench = harness.probe.create_publisher(WrenchStamped, 'external_wrench',
                                                            10)
            assert harness.wait_for_subscribers(harness.wrench)
        assert harness.wait_for(lambda: harness.node.count_subscribers('leg_forces') >= 1)
        yield harness


@pytest.fixture
def ros(request):
    """Harness with a hexapod dynamics node."""
    with dynamics_harness(HEXAPOD_FILE, request, wrench=True) as harness:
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


def assert_refused_under_limits(ros, trajectory, point: str, limit: str):
    """Publish a trajectory with an unreachable point: nothing out, the point and limit named."""
    ros.trajectory.publish(trajectory)
    assert ros.wait_for(lambda: _warnings(ros, 'last_rejection_field'))
    ros.spin_for(0.1)
    assert not ros.forces and not ros.commands and not ros.legs
    values = {kv.key: kv.value for kv in _warnings(ros, 'last_rejection_field')[0].values}
    assert values['last_rejection_field'] == 'limits'
    assert point in values['last_rejection']
    assert limit in values['last_rejection']


def test_unreachable_point_publishes_nothing_and_names_it(ros):
    P, Q, XI, XID = samples(3)
    P[2] = [0.0, 0.0, 0.80]              # beyond the stroke
    assert_refused_under_limits(ros, trajectory_msg(P, Q, XI, XID, dt=0.5),
                                'point 2 (t = 1 s)', 'max_length')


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


def prs3_samples(n, seed=6, geometry=PRS3):
    """Constrained 3-PRS poses near home with random twists and accelerations."""
    rng = np.random.default_rng(seed)
    x = np.array(geometry.home) + rng.normal(0.0, [0.01, 0.05, 0.05], (n, 3))
    P, Q = prs3.constrained_poses(geometry, x)
    return P, Q, rng.normal(0.0, 0.1, (n, 6)), rng.normal(0.0, 1.0, (n, 6))


@pytest.fixture
def prs3_ros(request):
    """Harness with a 3-PRS dynamics node (no external wrench topic)."""
    with dynamics_harness(PRS3_FILE, request, wrench=False) as harness:
        yield harness


def test_prs3_forces_equal_the_core_for_every_point(prs3_ros):
    ros = prs3_ros
    P, Q, XI, XID = prs3_samples(4)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID, dt=0.1))
    assert ros.wait_for(lambda: ros.forces and ros.commands and ros.legs)
    expected = [prs3.inverse_dynamics_from_motion(PRS3, 'full', P[k], Q[k], XI[k], XID[k])
                for k in range(4)]
    msg = ros.forces[0]
    assert list(msg.name) == list(PRS3.leg_names)
    coords, rates, _ = prs3.coordinates_from_motion(P[0], Q[0], XI[0])
    ik = prs3.solve_ik(PRS3, *coords, x_dot=rates)
    assert_allclose(msg.position, ik.sliders, atol=1e-12)
    assert_allclose(msg.velocity, ik.rates, atol=1e-12)
    assert_allclose(msg.effort, expected[0], rtol=1e-10)
    assert_allclose(ros.commands[0].data, expected[0], rtol=1e-10)
    out = ros.legs[0]
    assert list(out.joint_names) == list(PRS3.leg_names) and len(out.points) == 4
    for k, pt in enumerate(out.points):
        assert_allclose(pt.effort, expected[k], rtol=1e-10)
        assert len(pt.positions) == len(pt.velocities) == len(pt.accelerations) == 3
    assert ros.node.count_subscribers('external_wrench') == 0   # no wrench for a 3-PRS


@pytest.mark.parametrize('prs3_ros', [{'rail_angle': np.pi / 2}], indirect=True)
def test_prs3_vertical_rails_rising_at_constant_speed_carry_the_weights(prs3_ros):
    ros = prs3_ros
    g = ros.node.geometry
    z = np.linspace(0.43, 0.49, 5)
    P, Q = prs3.constrained_poses(g, np.c_[z, np.zeros((5, 2))])
    XI = np.tile([0.0, 0.0, 0.02, 0.0, 0.0, 0.0], (5, 1))
    ros.trajectory.publish(trajectory_msg(P, Q, XI, np.zeros((5, 6))))
    assert ros.wait_for(lambda: ros.legs)
    weight = (g.platform_mass / 3.0 + g.slider_mass + g.leg_mass) * 9.8
    for pt in ros.legs[0].points:
        assert_allclose(pt.effort, weight, rtol=1e-10)
        assert_allclose(pt.velocities, 0.02, rtol=1e-10)


def test_prs3_unreachable_point_publishes_nothing(prs3_ros):
    ros = prs3_ros
    P, Q, XI, XID = prs3_samples(3)
    P[1, 2] = 0.70                       # above the slider strokes
    assert_refused_under_limits(ros, trajectory_msg(P, Q, XI, XID, dt=0.5),
                                'point 1 (t = 0.5 s)', 'slider_max')


@pytest.mark.parametrize('prs3_ros', [{'actuator_force_limit': [3.0]}], indirect=True)
def test_prs3_force_limit_is_diagnosed(prs3_ros):
    ros = prs3_ros
    P, Q, XI, XID = prs3_samples(2)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID, dt=0.1))
    assert ros.wait_for(lambda: ros.legs and _warnings(ros, 'force_limit.'))
    values = {kv.key: kv.value for kv in _warnings(ros, 'force_limit.')[0].values}
    over = {k: v for k, v in values.items() if k.startswith('force_limit.')}
    assert set(over) == {f'force_limit.{n}' for n in PRS3.leg_names}
    assert all('limit 3 N' in v for v in over.values())


@pytest.mark.parametrize('prs3_ros', [{'dynamics_model': 'simplified'}], indirect=True)
def test_prs3_models_and_parameter_validation(prs3_ros):
    ros = prs3_ros
    P, Q, XI, XID = prs3_samples(1)
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: ros.forces)
    expected = prs3.inverse_dynamics_from_motion(PRS3, 'simplified', P[0], Q[0], XI[0], XID[0])
    assert_allclose(ros.forces[0].effort, expected, rtol=1e-10)
    node = ros.node
    result = node.set_parameters([Parameter('dynamics_model', value='lagrange')])[0]
    assert not result.successful and 'dynamics_model' in result.reason
    assert 'full_virtual_work' in result.reason
    result = node.set_parameters([Parameter('actuator_force_limit', value=[1.0, 2.0])])[0]
    assert not result.successful and 'actuator_force_limit' in result.reason
    assert not node.has_parameter('leg_rod_mass')      # hexapod mass properties
    assert node.get_parameter('platform_mass').value == PRS3.platform_mass
    result = node.set_parameters([Parameter('dynamics_model', value='auto')])[0]
    assert result.successful
    ros.trajectory.publish(trajectory_msg(P, Q, XI, XID))
    assert ros.wait_for(lambda: len(ros.forces) >= 2)
    full = prs3.inverse_dynamics_from_motion(PRS3, 'full', P[0], Q[0], XI[0], XID[0])
    assert_allclose(ros.forces[1].effort, full, rtol=1e-10)
    assert not np.allclose(full, expected, rtol=1e-6)


def test_prs3_bad_start_up_model_stops_the_node():
    with RosHarness() as harness:
        with pytest.raises(StartupError, match='dynamics_model.*full'):
            harness.add(DynamicsNode, PRS3_FILE, dynamics_model='energy_balance')
