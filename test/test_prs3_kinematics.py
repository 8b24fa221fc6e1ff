# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Kinematics of the 3-PRS mechanism: configuration, constraints, IK, Jacobian, FK."""

from dataclasses import replace
import math
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from stewart_ros.core.params import ConfigError, load_params_file
from stewart_ros.core.prs3 import (constraint_residuals, coordinates_from_motion,
                                   coordinates_from_pose, forward_kinematics_all,
                                   forward_kinematics_newton, jacobian, platform_motion,
                                   prs3_geometry_from_file, prs3_geometry_from_parameters,
                                   Prs3FKTracker, ROOT_LOWER, ROOT_UPPER, select_mode, solve_ik)
from stewart_ros.core.prs3.fk_result import AMBIGUOUS, CONVERGED, OUT_OF_NEIGHBOURHOOD
from stewart_ros.core.prs3.kinematics import LIMIT, OK, SLIDER_MAX, UNREACHABLE
from stewart_ros.core.prs3.motion import slider_jacobian
from stewart_ros.core.prs3.orientation import euler_to_matrix, matrix_to_euler, parasitic_yaw
from stewart_ros.core.validation import GeometryError

CONFIG = Path(__file__).resolve().parents[1] / 'config' / 'prs3_li_xu2005.yaml'
PARAMS = load_params_file(CONFIG)


def geometry_with(**changes):
    """Build the Table I geometry with some parameters changed."""
    return prs3_geometry_from_parameters({**PARAMS, **changes})


GEOMETRIES = {
    'table1_alpha30': geometry_with(),
    'alpha60': geometry_with(rail_angle=math.radians(60.0)),
    'alpha90': geometry_with(rail_angle=math.pi / 2.0),
    'wide_alpha45': geometry_with(base_radius=0.5, platform_radius=0.15, leg_length=0.6,
                                  rail_angle=math.radians(45.0), slider_min=[-0.4] * 3,
                                  slider_max=[0.4] * 3, home_pose=[0.0, 0.0, 0.5, 0.0, 0.0,
                                                                   0.0, 1.0]),
}


def random_coordinates(geometry, rng, n, *, tilt=0.3):
    """Coordinates (z, psi, theta) near the home height that are inside every limit."""
    out = []
    z0 = geometry.home[0]
    while len(out) < n:
        x = np.array([z0 + rng.uniform(-0.05, 0.05), rng.uniform(-tilt, tilt),
                      rng.uniform(-tilt, tilt)])
        if solve_ik(geometry, *x).status == OK:
            out.append(x)
    return np.array(out)


def test_shipped_config_loads_with_table1_values():
    g = prs3_geometry_from_file(CONFIG)
    assert (g.base_radius, g.platform_radius, g.leg_length) == (0.4, 0.2, 0.55)
    assert (g.platform_mass, g.slider_mass, g.leg_mass) == (1.0, 0.2, 0.2)
    assert_allclose(g.gravity, [0.0, 0.0, -9.8])
    assert_allclose(g.home, [0.46, 0.0, 0.0], atol=1e-15)
    assert g.leg_names == ('leg_1', 'leg_2', 'leg_3')


@pytest.mark.parametrize('change, parameter', [
    ({'leg_length': -0.5}, 'leg_length'),
    ({'slider_max': [0.15, -0.3, 0.15]}, 'slider_max'),
    ({'rail_angle': 3.5}, 'rail_angle'),
    ({'platform_inertia': [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0]}, 'platform_inertia'),
    ({'home_pose': [0.01, 0.0, 0.46, 0.0, 0.0, 0.0, 1.0]}, 'home_pose'),
    ({'home_pose': [0.0, 0.0, 0.46, 0.0, 0.0, 0.2, 0.98]}, 'home_pose'),
    ({'home_pose': [0.0, 0.0, 0.70, 0.0, 0.0, 0.0, 1.0]}, 'home_pose'),
    ({'leg_names': ['a', 'a', 'b']}, 'leg_names'),
    ({'mechanism': 'stewart'}, 'mechanism'),
])
def test_invalid_parameters_name_the_parameter(change, parameter):
    with pytest.raises(GeometryError) as err:
        geometry_with(**change)
    assert err.value.parameter == parameter


def test_integer_in_yaml_is_the_float_it_means(tmp_path):
    # One behaviour for nodes and CLI: an integer where a float is required is that float.
    text = CONFIG.read_text().replace('platform_mass: 1.0', 'platform_mass: 1')
    path = tmp_path / 'int.yaml'
    path.write_text(text)
    geometry = prs3_geometry_from_file(path)
    assert geometry.platform_mass == 1.0 and isinstance(geometry.platform_mass, float)
    path.write_text(text.replace('platform_mass: 1', "platform_mass: 'one'"))
    with pytest.raises(ConfigError, match='platform_mass: expected a float'):
        prs3_geometry_from_file(path)


def test_euler_convention_matches_scipy_extrinsic_zxy():
    rng = np.random.default_rng(1)
    angles = rng.uniform(-1.2, 1.2, size=(50, 3))
    R = euler_to_matrix(angles[:, 0], angles[:, 1], angles[:, 2])
    assert_allclose(R, Rotation.from_euler('zxy', angles).as_matrix(), atol=1e-14)
    assert_allclose(np.stack(matrix_to_euler(R), axis=-1), angles, atol=1e-12)


@pytest.mark.parametrize('name', GEOMETRIES)
def test_parasitic_motion_keeps_every_joint_in_its_limb_plane(name):
    g = GEOMETRIES[name]
    rng = np.random.default_rng(2)
    for x in rng.uniform([0.3, -0.5, -0.5], [0.6, 0.5, 0.5], size=(40, 3)):
        s = solve_ik(g, *x)
        assert_allclose(constraint_residuals(g, s.position, s.quaternion), 0.0, atol=1e-15)
        assert abs(s.quaternion[2]) < 1e-15          # the yaw branch: a pure tilt
        assert abs(s.yaw) < math.pi / 2.0


def test_yaw_agrees_with_a_numerical_solution_of_the_plane_constraints():
    g = GEOMETRIES['table1_alpha30']
    rng = np.random.default_rng(3)
    for psi, theta in rng.uniform(-0.6, 0.6, size=(20, 2)):
        def planes(u, psi=psi, theta=theta):
            R = euler_to_matrix(u[2], psi, theta)
            joints = np.array([u[0], u[1], 0.4]) + g.platform_points @ R.T
            return np.einsum('ij,ij->i', joints, g.normals)
        u = fsolve(planes, [0.0, 0.0, 0.0], xtol=1e-13)
        s = solve_ik(g, 0.4, psi, theta)
        assert_allclose(u, [s.position[0], s.position[1], s.yaw], atol=1e-12)
        assert_allclose(parasitic_yaw(psi, theta), s.yaw, atol=1e-12)


def test_other_yaw_branch_also_meets_the_planes_but_is_a_half_turn():
    g = GEOMETRIES['table1_alpha30']
    psi, theta = 0.2, -0.15
    R = euler_to_matrix(parasitic_yaw(psi, theta) + math.pi, psi, theta)
    p = np.array([0.5 * g.platform_radius * (R[0, 0] - R[1, 1]),
                  -g.platform_radius * R[1, 0], 0.4])
    q = Rotation.from_matrix(R).as_quat()
    assert_allclose(constraint_residuals(g, p, q), 0.0, atol=1e-15)
    assert abs(q[3]) < 1e-12


@pytest.mark.parametrize('name', GEOMETRIES)
def test_both_ik_roots_put_the_leg_at_its_length(name):
    g = GEOMETRIES[name]
    x = (g.home[0] + 0.01, 0.1, -0.12)
    for root, sign in ((ROOT_LOWER, 1.0), (ROOT_UPPER, -1.0)):
        s = solve_ik(g, *x, roots=(root,) * 3)
        joints = s.position + g.platform_points @ s.R.T
        legs = joints - g.rail_points - s.sliders[:, None] * g.rail_directions
        assert_allclose(np.linalg.norm(legs, axis=1), g.leg_length, rtol=1e-13)
        assert np.all(sign * np.einsum('ij,ij->i', legs, g.rail_directions) > 0.0)


def test_default_root_at_home_has_the_legs_inclined_inward_and_symmetric():
    g = GEOMETRIES['table1_alpha30']
    s = solve_ik(g, *g.home)
    assert s.status == OK
    assert_allclose(s.sliders, s.sliders[0], atol=1e-15)
    # phi is the elevation of the leg pointing inward; the slider lies outside the joint.
    joints = s.position + g.platform_points @ s.R.T
    sliders = g.rail_points + s.sliders[:, None] * g.rail_directions
    radius_slider = np.linalg.norm(sliders[:, :2], axis=1)
    assert np.all(radius_slider > np.linalg.norm(joints[:, :2], axis=1))
    assert np.all((0.0 < s.leg_angles) & (s.leg_angles < math.pi / 2.0))


def test_limits_and_reach_are_reported_by_leg_and_limit():
    g = GEOMETRIES['table1_alpha30']
    s = solve_ik(g, 0.70, 0.0, 0.0)
    assert s.status == LIMIT
    assert [(v.leg_name, v.limit) for v in s.violations] == [
        ('leg_1', SLIDER_MAX), ('leg_2', SLIDER_MAX), ('leg_3', SLIDER_MAX)]
    assert 'leg_1' in str(s.violations[0]) and 'slider_max' in str(s.violations[0])
    far = solve_ik(g, 1.5, 0.0, 0.0)
    assert far.status == UNREACHABLE and far.unreachable == (0, 1, 2)
    assert np.all(np.isnan(far.sliders))


@pytest.mark.parametrize('name', GEOMETRIES)
def test_jacobian_matches_finite_differences(name):
    g = GEOMETRIES[name]
    rng = np.random.default_rng(4)
    h = 1e-6
    for x in random_coordinates(g, rng, 10):
        J = jacobian(g, *x)
        fd = np.column_stack([(solve_ik(g, *(x + h * e)).sliders
                               - solve_ik(g, *(x - h * e)).sliders) / (2.0 * h)
                              for e in np.eye(3)])
        assert_allclose(J, fd, atol=1e-8)


def test_motion_derivatives_match_finite_differences():
    g = GEOMETRIES['wide_alpha45']
    t = np.linspace(0.0, 1.0, 201)
    x = np.column_stack((0.5 + 0.03 * np.sin(3 * t), 0.3 * np.sin(2 * t + 0.3),
                         0.25 * np.cos(2.5 * t)))
    xd = np.column_stack((0.09 * np.cos(3 * t), 0.6 * np.cos(2 * t + 0.3),
                          -0.625 * np.sin(2.5 * t)))
    xdd = np.column_stack((-0.27 * np.sin(3 * t), -1.2 * np.sin(2 * t + 0.3),
                           -1.5625 * np.cos(2.5 * t)))
    m = platform_motion(g, x, xd, xdd)
    dt = t[1] - t[0]

    def fd(a):
        return (a[2:] - a[:-2]) / (2.0 * dt)
    tol = {'atol': 2e-4}
    assert_allclose(fd(m.position), m.velocity[1:-1], **tol)
    assert_allclose(fd(m.velocity), m.acceleration[1:-1], **tol)
    assert_allclose(fd(m.joints), (m.velocity[:, None] + np.cross(
        m.omega[:, None], m.joints - m.position[:, None]))[1:-1], **tol)
    assert_allclose(fd(m.sliders), m.slider_rates[1:-1], **tol)
    assert_allclose(fd(m.slider_rates), m.slider_accelerations[1:-1], **tol)
    assert_allclose(fd(m.leg_angles), m.leg_rates[1:-1], **tol)
    assert_allclose(fd(m.leg_rates), m.leg_accelerations[1:-1], **tol)
    assert_allclose(fd(m.omega), m.omega_dot[1:-1], **tol)
    W = fd(m.R) @ np.transpose(m.R[1:-1], (0, 2, 1))
    assert_allclose(np.stack((W[:, 2, 1], W[:, 0, 2], W[:, 1, 0]), axis=-1),
                    m.omega[1:-1], **tol)


def test_full_motion_converts_back_to_coordinates_and_rates():
    g = GEOMETRIES['table1_alpha30']
    x, xd, xdd = np.array([0.45, 0.2, -0.1]), np.array([0.1, -0.5, 0.7]), np.array(
        [1.0, 2.0, -3.0])
    m = platform_motion(g, x, xd, xdd)
    q = Rotation.from_matrix(m.R[0]).as_quat()
    x2, xd2, xdd2 = coordinates_from_motion(
        m.position[0], q, np.r_[m.velocity[0], m.omega[0]],
        np.r_[m.acceleration[0], m.omega_dot[0]])
    assert_allclose(x2, x, atol=1e-14)
    assert_allclose(xd2, xd, atol=1e-13)
    assert_allclose(xdd2, xdd, atol=1e-12)
    assert_allclose(coordinates_from_pose(m.position[0], q), x, atol=1e-14)


@pytest.mark.numerics
@pytest.mark.parametrize('name', GEOMETRIES)
def test_ik_then_newton_fk_round_trip(name):
    g = GEOMETRIES[name]
    rng = np.random.default_rng(5)
    worst = 0.0
    for x in random_coordinates(g, rng, 100):
        d = solve_ik(g, *x).sliders
        seed = x + rng.uniform(-1.0, 1.0, 3) * np.array([0.01, 0.05, 0.05])
        r = forward_kinematics_newton(g, d, seed)
        assert r.status == CONVERGED and r.iterations <= 8
        worst = max(worst, float(np.max(np.abs(r.mode.x - x))))
        s = solve_ik(g, *r.mode.x)
        assert_allclose(r.mode.position, s.position, atol=1e-12)
    assert worst < 1e-10


def sliders_from_mode(g, mode, sliders):
    """Recompute the sliders of a mode from its full pose and per-leg roots (eq. 30)."""
    R = Rotation.from_quat(mode.quaternion).as_matrix()
    L = mode.position + g.platform_points @ R.T - g.rail_points
    ld = np.einsum('ij,ij->i', L, g.rail_directions)
    root = np.array(mode.roots, dtype=float)
    return ld + root * np.sqrt(ld * ld - np.einsum('ij,ij->i', L, L) + g.leg_length ** 2)


@pytest.mark.numerics
@pytest.mark.parametrize('name', GEOMETRIES)
def test_every_fk_mode_reproduces_the_sliders_and_one_is_the_pose(name):
    g = GEOMETRIES[name]
    rng = np.random.default_rng(6)
    for x in random_coordinates(g, rng, 15):
        d = solve_ik(g, *x).sliders
        r = forward_kinematics_all(g, d)
        assert r.status == CONVERGED and 1 <= len(r.modes) <= 16
        for mode in r.modes:
            assert_allclose(sliders_from_mode(g, mode, d), d, atol=1e-10)
            assert_allclose(constraint_residuals(g, mode.position, mode.quaternion), 0.0,
                            atol=1e-10)
        errors = [np.max(np.abs(m.x - x)) for m in r.modes if m.x is not None]
        assert min(errors) < 1e-10


@pytest.mark.numerics
def test_table1_design_has_eight_real_assembly_modes_at_home():
    g = GEOMETRIES['table1_alpha30']
    r = forward_kinematics_all(g, solve_ik(g, *g.home).sliders)
    assert len(r.modes) == 8
    assert sum(m.position[2] > 0.0 for m in r.modes) == 4     # four above the base


@pytest.mark.numerics
def test_paper_newton_example_converges_in_a_few_iterations():
    # Section 2.6: Newton from X0 = (468 mm, 0.35, 0.25) with tolerance 1e-6 took four
    # iterations. The printed target pose is lost in the scan; take a nearby one.
    g = GEOMETRIES['table1_alpha30']
    d = solve_ik(g, 0.46, 0.3, 0.2).sliders
    r = forward_kinematics_newton(g, d, (0.468, 0.35, 0.25), tolerance=1e-6)
    assert r.status == CONVERGED and r.iterations <= 4
    assert_allclose(r.mode.x, [0.46, 0.3, 0.2], atol=1e-5)


@pytest.mark.numerics
def test_tracker_follows_a_path_and_rejects_jumps():
    g = GEOMETRIES['table1_alpha30']
    tracker = Prs3FKTracker(g, delta=0.02)
    for k in range(30):
        x = (0.46 - 0.001 * k, 0.01 * k, -0.008 * k)
        r = tracker.update(solve_ik(g, *x).sliders)
        assert r.status == CONVERGED
        assert_allclose(r.mode.x, x, atol=1e-10)
    # A far-away target: no mode within delta of the previous pose.
    far = tracker.update(solve_ik(g, 0.42, -0.2, 0.2).sliders)
    assert far.status == OUT_OF_NEIGHBOURHOOD and not far.ok
    assert_allclose(tracker.x, (0.46 - 0.029, 0.29, -0.232), atol=1e-10)


@pytest.mark.numerics
def test_select_mode_flags_ambiguity():
    g = GEOMETRIES['table1_alpha30']
    r = forward_kinematics_all(g, solve_ik(g, *g.home).sliders)
    wide = select_mode(r, g.home_position, g.home_quaternion, delta=10.0,
                       length=g.platform_radius)
    assert wide.status == AMBIGUOUS and wide.index is None
    tight = select_mode(r, g.home_position, g.home_quaternion, delta=1e-3,
                        length=g.platform_radius)
    assert tight.status == CONVERGED
    assert_allclose(tight.mode.x, g.home, atol=1e-12)


def test_geometry_is_frozen():
    g = GEOMETRIES['table1_alpha30']
    with pytest.raises(Exception):
        g.leg_length = 1.0
    with pytest.raises(ValueError):
        g.slider_min[0] = 0.0
    assert replace(g, leg_mass=0.0).leg_mass == 0.0


@pytest.mark.parametrize('roots', [(ROOT_LOWER,) * 3, (ROOT_UPPER, ROOT_LOWER, ROOT_UPPER)])
def test_pure_python_path_matches_the_vectorised_motion(roots):
    g = GEOMETRIES['wide_alpha45']
    rng = np.random.default_rng(7)
    x = rng.uniform([0.45, -0.4, -0.4], [0.55, 0.4, 0.4], size=(30, 3))
    m = platform_motion(g, x, roots=roots)
    jacobian_batch = slider_jacobian(m, g)
    for k in range(len(x)):
        s = solve_ik(g, *x[k], roots=roots)
        assert_allclose(s.sliders, m.sliders[k], atol=1e-14)
        assert_allclose(s.leg_angles, m.leg_angles[k], atol=1e-13)
        assert_allclose(s.position, m.position[k], atol=1e-15)
        assert_allclose(s.R, m.R[k], atol=1e-15)
        assert_allclose(s.quaternion, Rotation.from_matrix(m.R[k]).as_quat()
                        * np.sign(Rotation.from_matrix(m.R[k]).as_quat()[3]), atol=1e-14)
        J = jacobian(g, *x[k], roots=roots)
        assert_allclose(J, jacobian_batch[k], atol=1e-13)
        rates = solve_ik(g, *x[k], roots=roots, x_dot=(0.1, -0.2, 0.3)).rates
        assert_allclose(rates, J @ [0.1, -0.2, 0.3], atol=1e-14)


@pytest.mark.numerics
def test_newton_reports_failures_with_a_status():
    g = GEOMETRIES['table1_alpha30']
    d = solve_ik(g, *g.home).sliders
    r = forward_kinematics_newton(g, d, g.home, max_iterations=0)
    assert r.status == CONVERGED and r.iterations == 0
    r = forward_kinematics_newton(g, d + 0.05, (0.40, 0.3, 0.3), max_iterations=1)
    assert not r.ok and r.status == 'max_iterations' and 'no convergence' in r.reason
    r = forward_kinematics_newton(g, d, (1.5, 0.0, 0.0))
    assert r.status == 'unreachable'


@pytest.mark.numerics
def test_pair_equations_are_the_joint_distances_and_the_printed_e7_is_not():
    from stewart_ros.core.prs3.fk_all import pair_coefficients
    from stewart_ros.core.prs3.fk_result import joints_from_leg_angles
    g = GEOMETRIES['wide_alpha45']
    rng = np.random.default_rng(8)
    a, b, c = g.base_radius, g.platform_radius, math.cos(g.rail_angle)
    for _ in range(20):
        d, phi = rng.uniform(-0.3, 0.3, 3), rng.uniform(0.2, 2.5, 3)
        B = joints_from_leg_angles(g, d, phi)
        E = pair_coefficients(g, d)
        for (i, j), e in zip(((0, 1), (1, 2), (2, 0)), E):
            ci, si, cj, sj = np.cos(phi[i]), np.sin(phi[i]), np.cos(phi[j]), np.sin(phi[j])
            value = (e[0] * ci * cj + e[1] * si * sj + e[2] * ci + e[3] * si + e[4] * cj
                     + e[5] * sj + e[6])
            truth = np.sum((B[i] - B[j]) ** 2) - 3.0 * b * b
            assert_allclose(value, truth, atol=1e-14)
            # e7 as printed has -3a(d_i + 2 d_{i+1}) cos(alpha) for -3a(d_i + d_{i+1}) cos(alpha).
            printed = value + 3.0 * a * c * (d[i] + d[j]) - 3.0 * a * c * (d[i] + 2.0 * d[j])
            assert abs(printed - truth) > 1e-3 * abs(d[j])


def test_papers_zyz_helix_solution_traces_a_different_phase():
    # Eqs. 65-67 with theta_1 = -eta t / 2 + pi / 2, theta_2 = acos(1 - 2 r / b),
    # theta_3 = -theta_1 (Z-Y-Z): the platform centre runs through (r cos, r sin) instead
    # of the printed path (r sin, r cos) of eq. 71.
    g = GEOMETRIES['table1_alpha30']
    r, eta = 0.005, math.pi / 5.0
    t = np.linspace(0.0, 10.0, 21)
    th1 = -0.5 * eta * t + 0.5 * math.pi
    R = Rotation.from_euler('ZYZ', np.column_stack(
        (th1, np.full_like(t, math.acos(1.0 - 2.0 * r / g.platform_radius)), -th1)))
    for k in range(t.size):
        q = R[k].as_quat()
        assert abs(q[2]) < 1e-15          # it is a constrained orientation
        s = solve_ik(g, 0.46, *coordinates_from_pose((0.0, 0.0, 0.46), q)[1:])
        assert_allclose(s.position[:2], [r * math.cos(eta * t[k]), r * math.sin(eta * t[k])],
                        atol=1e-15)


@pytest.mark.parametrize('psi, theta', [(math.pi, 0.0), (0.0, math.pi), (math.pi, math.pi),
                                        (math.pi - 1e-9, 0.3)])
def test_turned_over_platform_gets_its_quaternion_not_a_division_by_zero(psi, theta):
    """Half turns (w = 0): the IK still returns the pose, which matches its rotation."""
    result = solve_ik(geometry_with(), 0.2, psi, theta)
    assert abs(np.linalg.norm(result.quaternion) - 1.0) < 1e-12
    assert_allclose(Rotation.from_quat(result.quaternion).as_matrix(), result.R, atol=1e-12)
    # With rates: the same pose; where the yaw atan2(sin psi sin theta, cos psi + cos theta)
    # is 0 / 0 it has no derivative, and the slider rates are no numbers (not an exception).
    moving = solve_ik(geometry_with(), 0.2, psi, theta, x_dot=(0.1, 0.2, -0.1))
    assert_allclose(moving.sliders, result.sliders, rtol=0, atol=0)
    defined = math.hypot(math.sin(psi) * math.sin(theta), math.cos(psi) + math.cos(theta)) > 0
    assert np.all(np.isfinite(moving.rates)) == defined
