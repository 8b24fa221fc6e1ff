# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Newton forward kinematics: IK round trips on 6-6 geometries, agreement with the closed form."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK
from stewart_ros.core.hexapod.fk.newton import (_solve6, CHORD_FACTOR, NewtonFK, NewtonStatus,
                                                solve_newton)
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import quaternion_to_matrix, rotate_by_vector, rotation_vector_between
from stewart_ros.core.tracking import pose_distance
from support.mechanisms import CONFIG_DIR, random_geometry

pytestmark = pytest.mark.numerics
HEXAPOD = geometry_from_file(CONFIG_DIR / 'hexapod.yaml')


def random_pose(rng, home, spread=0.05, angle=0.2):
    p = home + rng.normal(0.0, spread, 3)
    q = Rotation.from_rotvec(rng.normal(0.0, angle, 3)).as_quat()
    return p, q


def nearby(rng, p, q, distance=0.005, angle=0.02):
    """Seed pose a few millimetres and about a degree away."""
    dq = Rotation.from_rotvec(rng.normal(0.0, angle / math.sqrt(3), 3))
    return p + rng.normal(0.0, distance / math.sqrt(3), 3), (dq * Rotation.from_quat(q)).as_quat()


def joint_error(geometry, p_a, q_a, p_b, q_b):
    return np.abs(p_a + geometry.platform_joints @ quaternion_to_matrix(q_a).T
                  - p_b - geometry.platform_joints @ quaternion_to_matrix(q_b).T).max()


@pytest.mark.parametrize('seed', range(10))
def test_round_trip_random_6_6_from_nearby_seed(seed):
    rng = np.random.default_rng(seed)
    geometry = random_geometry(rng)
    fk = NewtonFK(geometry)
    worst = 0.0
    tested = 0
    for _ in range(220):
        p, q = random_pose(rng, geometry.home_position)
        R = quaternion_to_matrix(q)
        # Near a singular pose another assembly mode can lie within the seed distance, and
        # Newton rightly lands on whichever basin holds the seed: keep to conditioned poses.
        if ik.condition_number(ik.jacobian(geometry, p, R),
                               geometry.characteristic_length) > 200.0:
            continue
        tested += 1
        lengths = ik.leg_lengths(geometry, p, R)
        result = fk.solve(lengths, *nearby(rng, p, q))
        assert result.status is NewtonStatus.CONVERGED
        assert result.iterations <= 10
        worst = max(worst, joint_error(geometry, np.array(result.position),
                                       np.array(result.quaternion), p, q))
    assert tested >= 150
    assert worst < 1e-9


def test_tracked_update_takes_one_or_two_iterations(rng):
    p, q = random_pose(rng, HEXAPOD.home_position)
    lengths = ik.leg_lengths(HEXAPOD, p, quaternion_to_matrix(q))
    # One control cycle earlier at 0.1 m/s and 1 kHz: 0.1 mm away.
    result = solve_newton(HEXAPOD, lengths, p + [1e-4, 0.0, 0.0], q)
    assert result.converged and result.iterations <= 2
    assert result.residual <= 1e-10


@pytest.mark.parametrize('seed', range(4))
def test_newton_on_6_3_lands_on_nearest_closed_form_mode(seed):
    rng = np.random.default_rng(40 + seed)
    geometry = random_geometry(rng, six_three=True)
    p, q = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, quaternion_to_matrix(q))
    modes = ClosedFormFK(geometry).solve(lengths)
    assert modes.num_modes >= 2
    fk = NewtonFK(geometry)
    for k in range(modes.num_modes):
        seed_p, seed_q = nearby(rng, modes.positions[k], modes.quaternions[k], 0.002, 0.005)
        seed_R = quaternion_to_matrix(seed_q)
        distances = [pose_distance(seed_p, seed_R, x, R, geometry.characteristic_length)
                     for x, R in zip(modes.positions, modes.rotations)]
        nearest = int(np.argmin(distances))
        result = fk.solve(lengths, seed_p, seed_q)
        assert result.converged
        assert joint_error(geometry, np.array(result.position), np.array(result.quaternion),
                           modes.positions[nearest], modes.quaternions[nearest]) < 1e-9


def test_jacobian_rows_are_the_ik_jacobian(rng):
    geometry = random_geometry(rng)
    p, q = random_pose(rng, geometry.home_position)
    R = quaternion_to_matrix(q)
    lengths = ik.leg_lengths(geometry, p, R)
    f, rows = NewtonFK(geometry).residuals(lengths.tolist(), *p, *q)
    J = ik.jacobian(geometry, p, R)
    J[:, 3:] /= geometry.characteristic_length
    assert_allclose(np.array(rows), J, atol=1e-14)
    assert_allclose(f, 0.0, atol=1e-15)


def test_far_seed_is_damped_and_converges():
    p = HEXAPOD.home_position + [0.03, -0.02, 0.04]
    q = Rotation.from_rotvec([0.1, -0.05, 0.2]).as_quat()
    lengths = ik.leg_lengths(HEXAPOD, p, quaternion_to_matrix(q))
    result = solve_newton(HEXAPOD, lengths, HEXAPOD.home_position, HEXAPOD.home_quaternion)
    assert result.converged
    assert joint_error(HEXAPOD, np.array(result.position), np.array(result.quaternion),
                       p, q) < 1e-9


def test_iteration_limit_reported():
    p = HEXAPOD.home_position + [0.03, -0.02, 0.04]
    lengths = ik.leg_lengths(HEXAPOD, p, np.eye(3))
    result = solve_newton(HEXAPOD, lengths, HEXAPOD.home_position, HEXAPOD.home_quaternion,
                          max_iterations=1)
    assert result.status is NewtonStatus.MAX_ITERATIONS
    assert result.iterations == 1
    assert result.residual > 1e-6


def test_singular_jacobian_reported():
    """Coplanar base and platform, seeded with the platform in the base plane."""
    b = np.array([[0.5, 0.05, 0], [0.1, 0.5, 0], [-0.35, 0.4, 0], [-0.5, -0.1, 0],
                  [-0.1, -0.55, 0], [0.4, -0.35, 0]], dtype=float)
    a = np.array([[0.2, 0.0, 0], [0.1, 0.2, 0], [-0.1, 0.2, 0], [-0.2, 0.0, 0],
                  [-0.1, -0.2, 0], [0.1, -0.2, 0]], dtype=float)
    geometry = make_stewart_geometry(base_joints=b.ravel(), platform_joints=a.ravel(),
                                     leg_min_length=[0.05] * 6, leg_max_length=[2.0] * 6,
                                     home_pose=[0.0, 0.0, 0.5, 0, 0, 0, 1.0])
    lengths = ik.leg_lengths(geometry, np.array([0.0, 0.0, 0.4]), np.eye(3))
    result = solve_newton(geometry, lengths, [0.0, 0.0, 0.0], [0, 0, 0, 1.0])
    assert result.status is NewtonStatus.SINGULAR_JACOBIAN


def test_unreachable_lengths_do_not_converge():
    lengths = [0.2, 1.5, 0.2, 1.5, 0.2, 1.5]
    result = solve_newton(HEXAPOD, lengths, HEXAPOD.home_position, HEXAPOD.home_quaternion)
    assert not result.converged
    assert result.status in (NewtonStatus.DIVERGED, NewtonStatus.MAX_ITERATIONS,
                             NewtonStatus.SINGULAR_JACOBIAN)


def test_nan_lengths_diverge_immediately():
    lengths = [0.6, 0.6, math.nan, 0.6, 0.6, 0.6]
    result = solve_newton(HEXAPOD, lengths, HEXAPOD.home_position, HEXAPOD.home_quaternion)
    assert result.status is NewtonStatus.DIVERGED
    assert result.iterations == 0


def test_solve6_matches_numpy(rng):
    for _ in range(50):
        A = rng.normal(size=(6, 6))
        b = rng.normal(size=6)
        x = _solve6(A.ravel().tolist(), b.tolist(), 1e-10)
        assert_allclose(x, np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)


def test_solve6_refuses_small_pivots(rng):
    A = rng.normal(size=(6, 6))
    A[5] = A[0] + 2.0 * A[3]                       # rank 5
    assert _solve6(A.ravel().tolist(), [1.0] * 6, 1e-10) is None
    B = np.diag([1.0, 1.0, 1.0, 1.0, 1.0, 1e-11])  # last pivot below the tolerance
    assert _solve6(B.ravel().tolist(), [1.0] * 6, 1e-10) is None
    assert _solve6(B.ravel().tolist(), [1.0] * 6, 1e-12) == pytest.approx(
        [1.0] * 5 + [1e11])


@pytest.mark.parametrize('seed', range(4))
def test_reported_residual_is_the_ik_error_of_the_returned_pose(seed):
    rng = np.random.default_rng(50 + seed)
    geometry = random_geometry(rng)
    p, q = random_pose(rng, geometry.home_position)
    lengths = ik.leg_lengths(geometry, p, quaternion_to_matrix(q))
    for tolerance in (1e-6, 1e-12):
        result = NewtonFK(geometry).solve(lengths, *nearby(rng, p, q), tolerance=tolerance)
        assert result.converged
        reached = ik.leg_lengths(geometry, np.array(result.position),
                                 quaternion_to_matrix(result.quaternion))
        assert result.residual == pytest.approx(np.abs(reached - lengths).max(), abs=1e-15)
        assert result.residual <= tolerance


@pytest.mark.parametrize('angle', [0.0, 1e-10, 1e-4, 0.5, 3.0, math.pi - 1e-9])
def test_rotation_vector_helpers_match_scipy(rng, angle):
    axis = rng.normal(size=3)
    w = angle * axis / np.linalg.norm(axis)
    q = Rotation.from_rotvec(rng.normal(size=3)).as_quat()
    turned = rotate_by_vector(*w, *q)
    expected = (Rotation.from_rotvec(w) * Rotation.from_quat(q)).as_quat()
    assert abs(abs(np.dot(turned, expected)) - 1.0) < 1e-14
    assert_allclose(rotation_vector_between(q, turned), w, atol=1e-12)


def test_chord_step_reuses_the_last_factorisation_and_never_costs_the_answer(rng):
    """
    Tracking: a seed within CHORD_FACTOR tolerances converges without a new Jacobian.

    A stale inverse (the last factorisation far from the new pose) only costs the chord
    evaluation: Newton goes on from there and still converges to the exact pose.
    """
    fk = NewtonFK(HEXAPOD)
    p, q = random_pose(rng, HEXAPOD.home_position, spread=0.02, angle=0.05)
    lengths = ik.leg_lengths(HEXAPOD, p, quaternion_to_matrix(q))
    first = fk.solve(lengths, p + [1e-4, 0.0, 0.0], q, tolerance=1e-10, reuse_jacobian=True)
    assert first.converged and first.factorizations >= 1
    # The next cycle: the platform 1e-5 m further, the seed 1e-8 m off.
    p2 = p + [1e-5, 0.0, 0.0]
    lengths2 = ik.leg_lengths(HEXAPOD, p2, quaternion_to_matrix(q))
    chord = fk.solve(lengths2, p2 + [1e-8, 0.0, 0.0], q, tolerance=1e-10, reuse_jacobian=True)
    assert chord.converged and chord.factorizations == 0 and chord.iterations == 1
    assert joint_error(HEXAPOD, np.array(chord.position), np.array(chord.quaternion),
                       p2, q) < 1e-9
    # Far away: the kept inverse is of no use, the answer is still exact.
    p3, q3 = random_pose(rng, HEXAPOD.home_position, spread=0.03, angle=0.2)
    lengths3 = ik.leg_lengths(HEXAPOD, p3, quaternion_to_matrix(q3))
    exact = fk.solve(lengths3, p3, q3, tolerance=1e-10)
    assert exact.iterations == 0
    seed_error = np.abs(np.array(NewtonFK(HEXAPOD).residuals(
        lengths3.tolist(), *(p3 + [2e-8, 0.0, 0.0]), *q3)[0])).max()
    assert 1e-10 < seed_error <= CHORD_FACTOR * 1e-10
    stale = fk.solve(lengths3, p3 + [2e-8, 0.0, 0.0], q3, tolerance=1e-10,
                     reuse_jacobian=True)
    assert stale.converged and stale.residual <= 1e-10 and stale.factorizations >= 1
    assert joint_error(HEXAPOD, np.array(stale.position), np.array(stale.quaternion),
                       p3, q3) < 1e-9
