# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Inverse kinematics: golden values, identities, finite differences, three code paths."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple, validate_pose
from support.mechanisms import CONFIG_DIR, random_geometry

GENG = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')
HEXAPOD = geometry_from_file(CONFIG_DIR / 'hexapod.yaml')


def random_pose(rng, spread=0.05, angle=0.15):
    p = np.array([0.0, 0.0, 0.6]) + rng.normal(0.0, spread, 3)
    q = Rotation.from_rotvec(rng.normal(0.0, angle, 3)).as_quat()
    return p, q


def test_geng_example_lengths_match_paper():
    # Geng et al. 1992, section 3.4: L1..L6 in cm for the platform at (10, 10, 30) cm.
    paper = np.array([31.3048, 36.2831, 33.9809, 45.5407, 47.4476, 31.5523]) / 100.0
    lengths = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    assert_allclose(lengths, paper, atol=5e-7)


def test_symmetric_hexapod_home_legs_equal():
    lengths = ik.leg_lengths(HEXAPOD, HEXAPOD.home_position, np.eye(3))
    assert_allclose(lengths, 0.609747, atol=2e-5)
    # Independent check of one leg by hand: b_1 = (0.391259, -0.083165, 0),
    # a_1 = (0.153915, -0.197003, 0), p = (0, 0, 0.55).
    hand = math.sqrt((0.153915 - 0.391259) ** 2 + (-0.197003 + 0.083165) ** 2 + 0.55 ** 2)
    assert lengths[0] == pytest.approx(hand, abs=1e-12)


def test_quaternion_tuple_matches_scipy(rng):
    for q in Rotation.random(200, random_state=1).as_quat():
        assert_allclose(np.reshape(quaternion_to_matrix_tuple(*q), (3, 3)),
                        Rotation.from_quat(q).as_matrix(), atol=1e-15)
        R = quaternion_to_matrix(q)
        assert_allclose(R @ R.T, np.eye(3), atol=1e-14)


@pytest.mark.parametrize('seed', range(5))
def test_rates_match_finite_differences(seed):
    rng = np.random.default_rng(seed)
    geometry = random_geometry(rng)
    p, q = random_pose(rng)
    R = quaternion_to_matrix(q)
    twist = rng.normal(0.0, 0.3, 6)
    h = 1e-6
    # Move the pose along the twist: origin with v, orientation exp(w h) R (w in base frame).
    R_plus = Rotation.from_rotvec(twist[3:] * h).as_matrix() @ R
    R_minus = Rotation.from_rotvec(-twist[3:] * h).as_matrix() @ R
    fd = (ik.leg_lengths(geometry, p + twist[:3] * h, R_plus)
          - ik.leg_lengths(geometry, p - twist[:3] * h, R_minus)) / (2 * h)
    assert_allclose(ik.jacobian(geometry, p, R) @ twist, fd, atol=1e-8)
    assert_allclose(ik.solve(geometry, p, R, twist).rates, fd, atol=1e-8)
    lengths, rates, _ = ik.FastIK(geometry).solve(*p, *q, twist=tuple(twist))
    assert_allclose(rates, fd, atol=1e-8)


def test_three_code_paths_agree(rng):
    geometry = random_geometry(rng, six_three=True)
    fast = ik.FastIK(geometry)
    poses = [random_pose(rng) for _ in range(300)]
    P = np.array([p for p, _ in poses])
    Q = np.array([q for _, q in poses])
    reference = np.array([np.linalg.norm(p + geometry.platform_joints
                                         @ Rotation.from_quat(q).as_matrix().T
                                         - geometry.base_joints, axis=1) for p, q in poses])
    assert_allclose(ik.batch_leg_lengths(geometry, P, Q), reference, atol=1e-14)
    assert_allclose([fast.lengths(*p, *q) for p, q in poses], reference, atol=1e-14)
    batch = ik.BatchIK(geometry, chunk=7)       # chunk boundaries inside the batch
    assert_allclose(batch.lengths(P, Q), reference, atol=1e-14)
    lengths, within = ik.batch_solve(geometry, P, Q)
    expected = [ik.solve(geometry, p, Rotation.from_quat(q).as_matrix()).within_limits
                for p, q in poses]
    assert_allclose(lengths, reference, atol=1e-14)
    assert within.tolist() == expected
    assert fast.solve(*P[0], *Q[0])[2] == ik.solve(geometry, P[0], quaternion_to_matrix(
        Q[0])).violations


def test_batch_rejects_mismatched_sizes():
    with pytest.raises(ValueError, match='3 positions but 2 quaternions'):
        ik.batch_leg_lengths(HEXAPOD, np.zeros((3, 3)), np.tile([0, 0, 0, 1.0], (2, 1)))


def test_violations_name_leg_and_limit():
    p = HEXAPOD.home_position + np.array([0.0, 0.0, 0.2])     # every leg too long
    solution = ik.solve(HEXAPOD, p, np.eye(3))
    assert not solution.within_limits
    kinds = {(v.leg_name, v.limit) for v in solution.violations}
    assert {(n, ik.MAX_LENGTH) for n in HEXAPOD.leg_names} <= kinds
    v = solution.violations[0]
    assert v.excess == pytest.approx(solution.lengths[0] - 0.70)
    assert 'leg_1: max_length above bound 0.7 m' in str(v)
    low = ik.solve(HEXAPOD, HEXAPOD.home_position - [0.0, 0.0, 0.2], np.eye(3))
    assert {v.limit for v in low.violations} >= {ik.MIN_LENGTH}


def test_joint_angles_against_explicit_vectors(rng):
    p, q = random_pose(rng)
    R = quaternion_to_matrix(q)
    solution = ik.solve(HEXAPOD, p, R)
    for i in range(6):
        leg = p + R @ HEXAPOD.platform_joints[i] - HEXAPOD.base_joints[i]
        base = math.acos(leg[2] / np.linalg.norm(leg))               # base axis +z
        platform_axis = R @ np.array([0.0, 0.0, -1.0])
        plat = math.acos(np.dot(-leg, platform_axis) / np.linalg.norm(leg))
        assert solution.base_joint_angles[i] == pytest.approx(base, abs=1e-12)
        assert solution.platform_joint_angles[i] == pytest.approx(plat, abs=1e-12)


def test_cone_limit_violation_detected():
    # Tilt the platform 30 degrees about x: platform joint angles grow past 40 degrees.
    R = Rotation.from_euler('x', 30, degrees=True).as_matrix()
    solution = ik.solve(HEXAPOD, HEXAPOD.home_position, R)
    limits = {v.limit for v in solution.violations}
    assert ik.PLATFORM_JOINT_ANGLE in limits
    q = Rotation.from_matrix(R).as_quat()
    _, _, fast = ik.FastIK(HEXAPOD).solve(*HEXAPOD.home_position, *q)
    assert fast == solution.violations


def test_condition_number_independent_of_units():
    p, R = HEXAPOD.home_position, np.eye(3)
    scale = 1000.0      # the same hexapod in mm
    mm = make_stewart_geometry(
        base_joints=HEXAPOD.base_joints * scale, platform_joints=HEXAPOD.platform_joints * scale,
        leg_min_length=HEXAPOD.leg_min_length * scale,
        leg_max_length=HEXAPOD.leg_max_length * scale, home_pose=np.r_[p * scale, 0, 0, 0, 1])
    c_m = ik.condition_number(ik.jacobian(HEXAPOD, p, R), HEXAPOD.characteristic_length)
    c_mm = ik.condition_number(ik.jacobian(mm, p * scale, R), mm.characteristic_length)
    assert c_m == pytest.approx(c_mm, rel=1e-9)
    assert 1.0 < c_m < 10.0


def test_validate_pose_normalises_and_rejects():
    p, q = validate_pose([0, 0, 1], [0, 0, 0, 1.0005])
    assert np.linalg.norm(q) == pytest.approx(1.0)
    for bad in ([0, 0, 0, 0], [0, 0, 0, 1.1], [math.nan, 0, 0, 1]):
        with pytest.raises(ValueError, match='quaternion'):
            validate_pose([0, 0, 1], bad)
    with pytest.raises(ValueError, match='position'):
        validate_pose([0, math.inf, 1], [0, 0, 0, 1])
