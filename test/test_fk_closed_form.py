# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Closed-form 6-3 forward kinematics: the paper's example, IK round trips, edge cases."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.candidates import FKInputError
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK, FKStatus, solve_closed_form
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import matrix_to_quaternion_tuple
from stewart_ros.core.three_circles.polynomial import pair_circle, side_coefficients
from support.mechanisms import CONFIG_DIR, random_geometry

GENG = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')
HEXAPOD = geometry_from_file(CONFIG_DIR / 'hexapod.yaml')
pytestmark = pytest.mark.numerics
PAPER_LENGTHS = np.array([31.3048, 36.2831, 33.9809, 45.5407, 47.4476, 31.5523]) / 100.0


def random_pose(rng, home, spread=0.05, angle=0.2):
    p = home + rng.normal(0.0, spread, 3)
    R = Rotation.from_rotvec(rng.normal(0.0, angle, 3)).as_matrix()
    return p, R


def platform_points(geometry, p, R):
    """Platform joints in the base frame, (6, 3): one comparison for position and rotation."""
    return p + geometry.platform_joints @ R.T


def joint_error(geometry, result, p, R):
    """Distance (m) from the pose (p, R) to the nearest mode of the result."""
    target = platform_points(geometry, p, R)
    return min(np.abs(platform_points(geometry, q, S) - target).max()
               for q, S in zip(result.positions, result.rotations))


def assert_modes_reproduce_lengths(geometry, result, lengths, atol):
    for p, R, q in zip(result.positions, result.rotations, result.quaternions):
        assert_allclose(ik.leg_lengths(geometry, p, R), lengths, atol=atol)
        assert_allclose(Rotation.from_quat(q).as_matrix(), R, atol=1e-12)
        assert_allclose(R @ R.T, np.eye(3), atol=1e-12)


def test_paper_example_all_modes():
    """
    Geng et al. 1992, section 3.4, in metres.

    What we find: the six printed leg lengths admit eight real assembly modes, each of which
    reproduces all six lengths to 1e-12 m by inverse kinematics. The home pose
    (0.1, 0.1, 0.3) m with identity orientation is one of them (to the 1e-6 m rounding of
    the printed lengths), and the highest (index 0). The paper prints only four real roots
    (u_r = 2.0227, 1.9526, 1.7207, 0.0482 in its own angle reference): five of our modes sit
    in two tight clusters of u_r (three share u_r within 2e-5, two more within 2e-6), which
    a four-digit computation turns into complex pairs. The constraints decide, and they accept
    all eight. Two modes have the platform origin below the base plane of legs 3-6.
    """
    result = ClosedFormFK(GENG).solve(PAPER_LENGTHS)
    assert result.status is FKStatus.OK
    assert result.num_modes == 8
    assert_modes_reproduce_lengths(GENG, result, PAPER_LENGTHS, atol=1e-12)
    # The home pose: the printed lengths are rounded to 1e-6 m.
    assert_allclose(result.positions[0], [0.1, 0.1, 0.3], atol=5e-6)
    assert_allclose(result.rotations[0], np.eye(3), atol=5e-5)
    assert np.sum(result.positions[:, 2] < 0.0) == 2
    # Modes are distinct (no double counting in the clusters).
    for i in range(8):
        for j in range(i):
            assert np.abs(platform_points(GENG, result.positions[i], result.rotations[i])
                          - platform_points(GENG, result.positions[j],
                                            result.rotations[j])).max() > 1e-3


def test_paper_home_pose_exact_round_trip():
    lengths = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    result = solve_closed_form(GENG, lengths)
    assert result.num_modes == 8
    assert joint_error(GENG, result, GENG.home_position, np.eye(3)) < 1e-12
    assert_allclose(result.quaternions[0], [0.0, 0.0, 0.0, 1.0], atol=1e-12)
    # The eliminant vanishes at u_r of the home pose, in the solver's angle reference.
    circle = pair_circle(GENG.base_joints[0], GENG.base_joints[1], lengths[0], lengths[1])
    w = GENG.home_position + GENG.platform_joints[0] - circle.center
    u_r = math.tan(0.5 * math.atan2(w @ circle.v, w @ circle.u))
    poly = result.polynomial
    assert abs(np.polynomial.polynomial.polyval(u_r, poly)) < 1e-12 * np.abs(poly).max()


@pytest.mark.parametrize('seed', range(12))
def test_round_trip_random_6_3(seed):
    rng = np.random.default_rng(seed)
    geometry = random_geometry(rng, six_three=True)
    fk = ClosedFormFK(geometry)
    worst = 0.0
    for _ in range(170):
        p, R = random_pose(rng, geometry.home_position)
        lengths = ik.leg_lengths(geometry, p, R)
        result = fk.solve(lengths)
        assert result.status is FKStatus.OK
        worst = max(worst, joint_error(geometry, result, p, R))
        assert result.residuals.max() < 1e-9
    assert worst < 1e-9


@pytest.mark.parametrize('seed', range(3))
def test_every_mode_reproduces_lengths(seed):
    rng = np.random.default_rng(100 + seed)
    geometry = random_geometry(rng, six_three=True)
    p, R = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, R)
    result = solve_closed_form(geometry, lengths)
    assert result.num_modes >= 2
    assert_modes_reproduce_lengths(geometry, result, lengths, atol=1e-9)
    z = result.positions[:, 2]
    assert np.all(np.diff(z) <= 0.0)            # sorted, highest first
    again = solve_closed_form(geometry, lengths)
    assert_allclose(again.positions, result.positions, atol=0.0)


def permuted(geometry, order):
    """Renumber the legs of a mechanism: leg k of the result is leg order[k]."""
    order = list(order)
    return make_stewart_geometry(
        base_joints=geometry.base_joints[order].ravel(),
        platform_joints=geometry.platform_joints[order].ravel(),
        leg_min_length=geometry.leg_min_length[order],
        leg_max_length=geometry.leg_max_length[order],
        home_pose=np.r_[geometry.home_position, geometry.home_quaternion])


@pytest.mark.parametrize('order', [(0, 2, 1, 3, 4, 5), (5, 0, 3, 1, 4, 2), (1, 0, 3, 2, 5, 4)])
def test_any_pairing(rng, order):
    base = random_geometry(rng, six_three=True)
    geometry = permuted(base, order)
    assert geometry.pairs != ((0, 1), (2, 3), (4, 5)) or order[0] == 1
    fk = ClosedFormFK(geometry)
    for _ in range(20):
        p, R = random_pose(rng, geometry.home_position)
        result = fk.solve(ik.leg_lengths(geometry, p, R))
        assert joint_error(geometry, result, p, R) < 1e-9


def rotate_about_line(p, R, point, axis, angle):
    """Pose after rotating the whole platform by ``angle`` about a line in the base frame."""
    Q = Rotation.from_rotvec(axis * angle).as_matrix()
    return point + Q @ (p - point), Q @ R


@pytest.mark.parametrize('target', [math.pi, -math.pi + 1e-9, math.pi - 1e-7, 0.0])
def test_half_angle_at_pi(rng, target):
    """R placed exactly at half-angle pi (u_r infinite) and near it, and at u_r = 0."""
    geometry = random_geometry(rng, six_three=True)
    p, R = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, R)
    b1, b2 = geometry.base_joints[0], geometry.base_joints[1]
    circle = pair_circle(b1, b2, lengths[0], lengths[1])
    w = p + R @ geometry.platform_joints[0] - circle.center
    theta = math.atan2(w @ circle.v, w @ circle.u)
    axis = (b2 - b1) / np.linalg.norm(b2 - b1)
    # Rotating about the base axis of legs 1-2 moves R along its circle, lengths 1, 2 fixed.
    p, R = rotate_about_line(p, R, b1, axis, target - theta)
    w = p + R @ geometry.platform_joints[0] - circle.center
    wrapped = math.remainder(math.atan2(w @ circle.v, w @ circle.u) - target, 2 * math.pi)
    assert abs(wrapped) < 1e-9
    lengths = ik.leg_lengths(geometry, p, R)
    result = solve_closed_form(geometry, lengths)
    assert result.status is FKStatus.OK
    assert joint_error(geometry, result, p, R) < 1e-9


def test_sweep_around_the_first_circle(rng):
    """Every angle of R on its circle, through 0 and pi: the pose is always found."""
    geometry = random_geometry(rng, six_three=True)
    fk = ClosedFormFK(geometry)
    p0, R0 = geometry.home_position, np.eye(3)
    b1, b2 = geometry.base_joints[0], geometry.base_joints[1]
    axis = (b2 - b1) / np.linalg.norm(b2 - b1)
    for angle in np.linspace(-0.4, 0.4, 81):
        p, R = rotate_about_line(p0, R0, b1, axis, angle)
        result = fk.solve(ik.leg_lengths(geometry, p, R))
        assert joint_error(geometry, result, p, R) < 1e-9


def test_pair_that_cannot_close_reports_no_solution():
    lengths = PAPER_LENGTHS.copy()
    d12 = np.linalg.norm(GENG.base_joints[0] - GENG.base_joints[1])
    lengths[0], lengths[1] = 0.3, 0.3 + d12 + 0.01        # triangle inequality broken
    result = solve_closed_form(GENG, lengths)
    assert result.status is FKStatus.NO_REAL_SOLUTION
    assert result.num_modes == 0
    assert 'legs 1 and 2' in result.reason


def test_circles_too_far_apart_report_no_solution():
    """Every pair closes, but R stays near b_1 and S near b_3, farther apart than |RS|."""
    b = GENG.base_joints
    d12, d34 = np.linalg.norm(b[1] - b[0]), np.linalg.norm(b[3] - b[2])
    assert np.linalg.norm(b[2] - b[0]) > 0.346410 + 0.1
    lengths = np.array([0.02, math.hypot(d12, 0.02), 0.02, math.hypot(d34, 0.02), 0.3, 0.3])
    result = solve_closed_form(GENG, lengths)
    assert result.status is FKStatus.NO_REAL_SOLUTION
    assert result.num_modes == 0


def coplanar_6_3(rng):
    return random_geometry(rng, six_three=True, coplanar=True)


@pytest.mark.parametrize('seed', range(4))
def test_coplanar_base_gives_mirror_pairs(seed):
    rng = np.random.default_rng(200 + seed)
    geometry = coplanar_6_3(rng)
    p, R = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, R)
    result = solve_closed_form(geometry, lengths)
    assert result.num_modes % 2 == 0
    mirror = np.diag([1.0, 1.0, -1.0])
    pts = [np.sort(platform_points(geometry, q, S)[[0, 2, 4]], axis=0)
           for q, S in zip(result.positions, result.rotations)]
    for x in pts:
        reflected = np.sort(x @ mirror, axis=0)
        assert min(np.abs(reflected - y).max() for y in pts) < 1e-8
    assert joint_error(geometry, result, p, R) < 1e-9


def test_nearly_merged_mirror_modes():
    """
    Coplanar base, planar platform 1 cm above the base plane, close to where modes merge.

    Eight modes lie within 1 cm of the plane (four mirror pairs, the nearest two 1e-7 m
    apart in height when the platform descends further); each is found once. At the merge
    itself (platform in the base plane, a singular pose) the eliminant has a root cluster
    that the solver does not resolve: it reports no real mode there.
    """
    b = np.array([[0.5, 0.05, 0], [0.1, 0.5, 0], [-0.35, 0.4, 0], [-0.5, -0.1, 0],
                  [-0.1, -0.55, 0], [0.4, -0.35, 0]], dtype=float)
    a = np.repeat(np.array([[0.2, 0.0, 0.0], [-0.1, 0.2, 0.0], [-0.12, -0.17, 0.0]]), 2,
                  axis=0)
    geometry = make_stewart_geometry(base_joints=b.ravel(), platform_joints=a.ravel(),
                                     leg_min_length=[0.05] * 6, leg_max_length=[2.0] * 6,
                                     home_pose=[0.01, 0.02, 0.5, 0, 0, 0, 1.0])
    p = np.array([0.01, 0.02, 0.01])
    R = Rotation.from_rotvec([0.0, 0.0, 0.1]).as_matrix()
    lengths = ik.leg_lengths(geometry, p, R)
    result = solve_closed_form(geometry, lengths)
    assert result.status is FKStatus.OK
    assert result.num_modes == 8
    assert joint_error(geometry, result, p, R) < 1e-9
    assert_allclose(result.positions[:, 2], -result.positions[::-1, 2], atol=1e-9)
    assert_modes_reproduce_lengths(geometry, result, lengths, atol=1e-9)


@pytest.mark.parametrize('bad', [
    [0.3] * 5,
    [0.3, 0.3, float('nan'), 0.3, 0.3, 0.3],
    [0.3, 0.3, 0.3, float('inf'), 0.3, 0.3],
    [0.3, -0.3, 0.3, 0.3, 0.3, 0.3],
    [0.3, 0.3, 0.3, 0.3, 0.3, 0.0],
    'abc',
])
def test_invalid_lengths_raise(bad):
    with pytest.raises(FKInputError):
        solve_closed_form(GENG, bad)


def test_general_geometry_is_refused():
    with pytest.raises(ValueError, match='6-3'):
        ClosedFormFK(HEXAPOD)


def test_vectorised_quaternions_match_scipy():
    R = Rotation.random(500, random_state=3).as_matrix()
    R[0] = np.diag([1.0, -1.0, -1.0])        # w = 0 cases: each diagonal branch
    R[1] = np.diag([-1.0, 1.0, -1.0])
    R[2] = np.diag([-1.0, -1.0, 1.0])
    q = np.array([matrix_to_quaternion_tuple(tuple(map(tuple, r))) for r in R])
    assert_allclose(Rotation.from_quat(q).as_matrix(), R, atol=1e-14)
    assert np.all(q[:, 3] >= 0.0)


@pytest.mark.parametrize('leg', range(6))
@pytest.mark.parametrize('value', [float('nan'), float('inf'), -0.3, 0.0])
def test_invalid_length_names_its_leg(leg, value):
    lengths = [0.3] * 6
    lengths[leg] = value
    with pytest.raises(FKInputError, match=f'leg {leg + 1}:'):
        solve_closed_form(GENG, lengths)


def test_side_coefficients_are_the_distance_of_the_circle_points(rng):
    """The biquadratic of each side, at u = tan(theta / 2), is |X_c - X_d|^2 - G^2."""
    geometry = random_geometry(rng, six_three=True)
    p, R = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, R)
    pairs = geometry.pairs
    circles = [pair_circle(geometry.base_joints[i], geometry.base_joints[j], lengths[i],
                           lengths[j]) for i, j in pairs]
    points = geometry.platform_joints[[i for i, _ in pairs]]
    for c, d in ((0, 1), (1, 2), (0, 2)):
        X, Y = circles[c], circles[d]
        delta = X.center - Y.center
        projections = [delta @ X.u, delta @ X.v, delta @ Y.u, delta @ Y.v]
        dots = [[X.u @ Y.u, X.u @ Y.v], [X.v @ Y.u, X.v @ Y.v]]
        side = float(np.linalg.norm(points[c] - points[d]))
        C = np.array(side_coefficients(delta, X.radius, Y.radius, projections, dots, side))
        for theta_c, theta_d in rng.uniform(-3.0, 3.0, (20, 2)):
            u_c, u_d = math.tan(0.5 * theta_c), math.tan(0.5 * theta_d)
            value = (np.array([1.0, u_c, u_c ** 2]) @ C @ np.array([1.0, u_d, u_d ** 2])
                     / ((1.0 + u_c ** 2) * (1.0 + u_d ** 2)))
            gap = X.point(theta_c) - Y.point(theta_d)
            assert value == pytest.approx(gap @ gap - side ** 2, abs=1e-13)


@pytest.mark.parametrize('seed', range(6))
def test_eliminant_vanishes_at_every_mode(seed):
    """Each real mode's u_r, measured from its R point, is a root of the eliminant."""
    rng = np.random.default_rng(100 + seed)
    geometry = random_geometry(rng, six_three=True)
    p, R = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, R)
    result = ClosedFormFK(geometry).solve(lengths)
    i, j = geometry.pairs[0]
    circle = pair_circle(geometry.base_joints[i], geometry.base_joints[j], lengths[i],
                         lengths[j])
    poly = result.polynomial
    dpoly = np.polynomial.polynomial.polyder(poly)
    for q, S in zip(result.positions, result.rotations):
        w = q + S @ geometry.platform_joints[i] - circle.center
        u_r = math.tan(0.5 * math.atan2(w @ circle.v, w @ circle.u))
        # Relative to the size of the terms: |p(u)| against sum |c_k| |u|^k.
        scale = np.polynomial.polynomial.polyval(abs(u_r), np.abs(poly))
        value = np.polynomial.polynomial.polyval(u_r, poly)
        slope = np.polynomial.polynomial.polyval(u_r, dpoly)
        assert abs(value) <= 1e-10 * scale or abs(value / slope) <= 1e-8 * (1 + abs(u_r))


def test_platform_joints_coinciding_only_to_the_tolerance_keep_every_mode():
    """A pair's joints 4e-10 m apart (inside the 6-3 detection): all 8 modes, honest residuals."""
    a = GENG.platform_joints.copy()
    a[1] += [4e-10, 0.0, 0.0]
    geometry = make_stewart_geometry(
        base_joints=GENG.base_joints.ravel(), platform_joints=a.ravel(),
        leg_min_length=GENG.leg_min_length, leg_max_length=GENG.leg_max_length,
        home_pose=np.r_[GENG.home_position, GENG.home_quaternion])
    assert geometry.pairs == GENG.pairs
    lengths = ik.leg_lengths(geometry, geometry.home_position, np.eye(3))
    result = ClosedFormFK(geometry).solve(lengths)
    assert result.num_modes == 8
    assert joint_error(geometry, result, geometry.home_position, np.eye(3)) < 1e-9
    # The residual is the legs' true error on the reported pose, the offset's size.
    for p, R, residual in zip(result.positions, result.rotations, result.residuals):
        assert np.abs(ik.leg_lengths(geometry, p, R) - lengths).max() == pytest.approx(
            residual, abs=1e-15)
        assert residual < 1e-9
