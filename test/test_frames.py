# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Work and tool frames: the pivot, round trips, twists against finite differences."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.motion.frames import (BASE, Frames, frames_from_values, pose_from_values,
                                            TOOL, WORK)
from stewart_ros.core.pose import PoseError, quaternion_to_matrix, rotation_angle
from stewart_ros.core.rotation_vectors import (angular_motion, angular_motions,
                                               quaternions_from_rotation_vectors)
from support.motion_cases import homogeneous


def random_frames(seed) -> Frames:
    rng = np.random.default_rng(seed)
    return Frames(tuple(rng.normal(0.0, 0.2, 3)), tuple(Rotation.random(random_state=seed)
                                                        .as_quat()),
                  tuple(rng.normal(0.0, 0.1, 3)), tuple(Rotation.random(random_state=seed + 1)
                                                        .as_quat()))


def same_rotation(q1, q2) -> float:
    """Angle between two orientations, rad."""
    return (Rotation.from_quat(q1).inv() * Rotation.from_quat(q2)).magnitude()


@pytest.mark.parametrize('seed', range(5))
def test_platform_pose_is_the_composition_of_transforms(seed):
    f = random_frames(seed)
    rng = np.random.default_rng(100 + seed)
    p_WT = tuple(rng.normal(0.0, 0.1, 3))
    q_WT = tuple(Rotation.random(random_state=200 + seed).as_quat())
    p_BP, q_BP = f.platform_pose(p_WT, q_WT)
    expected = (homogeneous(f.work_position, f.work_quaternion) @ homogeneous(p_WT, q_WT)
                @ np.linalg.inv(homogeneous(f.tool_position, f.tool_quaternion)))
    np.testing.assert_allclose(homogeneous(p_BP, q_BP), expected, atol=1e-14)


@pytest.mark.parametrize('seed', range(5))
def test_round_trips_base_work_tool(seed):
    f = random_frames(seed)
    rng = np.random.default_rng(300 + seed)
    p_BP = tuple(rng.normal(0.0, 0.1, 3) + (0.0, 0.0, 0.5))
    q_BP = tuple(Rotation.random(random_state=400 + seed).as_quat())
    p_WT, q_WT = f.tool_pose(p_BP, q_BP)
    p2, q2 = f.platform_pose(p_WT, q_WT)
    np.testing.assert_allclose(p2, p_BP, atol=1e-14)
    assert same_rotation(q2, q_BP) < 1e-14
    # base -> work through resolve_target, and a relative tool move back to where it was
    p3, q3 = f.resolve_target(BASE, p_BP, q_BP, None)
    np.testing.assert_allclose(p3, p_WT, atol=1e-15)
    rel_p, rel_q = (0.01, -0.02, 0.03), tuple(Rotation.from_rotvec([0.1, 0.2, -0.1]).as_quat())
    p4, q4 = f.resolve_target(TOOL, rel_p, rel_q, (p_WT, q_WT))
    expected = homogeneous(p_WT, q_WT) @ homogeneous(rel_p, rel_q)
    np.testing.assert_allclose(homogeneous(p4, q4), expected, atol=1e-14)
    # vectorised forms agree with the single-sample ones
    P, Q = f.tool_poses(np.array([p_BP]), np.array([q_BP]))
    np.testing.assert_allclose(P[0], p_WT, atol=1e-15)
    np.testing.assert_allclose(Q[0], q_WT, atol=1e-15)
    P, Q = f.platform_poses(P, Q)
    np.testing.assert_allclose(P[0], p_BP, atol=1e-14)
    assert f.resolve_target(WORK, p_WT, q_WT, None) == (tuple(p_WT), tuple(q_WT))
    with pytest.raises(ValueError, match='unknown target frame'):
        f.resolve_target('platform', p_WT, q_WT, None)


@pytest.mark.parametrize('seed', range(4))
def test_rotation_about_the_pivot_keeps_the_tool_point_fixed(seed):
    f = random_frames(seed)
    p_WT = (0.02, -0.01, 0.3)
    q0 = Rotation.random(random_state=500 + seed)
    tool_points = []
    for rotvec in np.random.default_rng(seed).normal(0.0, 0.4, (20, 3)):
        q = (Rotation.from_rotvec(rotvec) * q0).as_quat()
        p_BP, q_BP = f.platform_pose(p_WT, tuple(q))
        # tool point from the platform pose, by scipy: p_BP + R_BP p_PT
        tool_points.append(np.asarray(p_BP) + Rotation.from_quat(q_BP).apply(f.tool_position))
    tool_points = np.array(tool_points)
    np.testing.assert_allclose(tool_points, np.broadcast_to(tool_points[0], tool_points.shape),
                               atol=1e-12)
    expected = homogeneous(f.work_position, f.work_quaternion) @ np.r_[p_WT, 1.0]
    np.testing.assert_allclose(tool_points[0], expected[:3], atol=1e-12)


def _tool_path(t):
    """Return a smooth tool motion in W with exact derivatives (polynomials)."""
    c = np.array([[0.01, -0.02, 0.3], [0.05, 0.02, -0.03], [0.2, -0.1, 0.05]])
    p = c[0] + c[1] * t + c[2] * t * t
    rc = np.array([[0.1, -0.2, 0.05], [0.3, 0.2, -0.4], [-0.5, 0.3, 0.2]])
    r = rc[0] + rc[1] * t + rc[2] * t * t
    return p, c[1] + 2 * c[2] * t, 2 * c[2], r, rc[1] + 2 * rc[2] * t, 2 * rc[2]


def _tool_state(t, q0):
    p, v, a, r, rd, rdd = _tool_path(t)
    w, dw = angular_motion(tuple(r), tuple(rd), tuple(rdd))
    q = (Rotation.from_rotvec(r) * q0).as_quat()
    return tuple(p), tuple(q), tuple(v), w, tuple(a), dw


def _angular_velocity_fd(q_minus, q_plus, h):
    return (Rotation.from_quat(q_plus) * Rotation.from_quat(q_minus).inv()).as_rotvec() / (2 * h)


@pytest.mark.parametrize('seed', range(3))
def test_platform_twist_and_acceleration_against_finite_differences(seed):
    f = random_frames(seed)
    q0 = Rotation.random(random_state=600 + seed)
    h = 1e-5
    for t in (0.0, 0.4):
        p_BP, q_BP, twist, acc = f.platform_motion(*_tool_state(t, q0))
        prev = f.platform_motion(*_tool_state(t - h, q0))
        nxt = f.platform_motion(*_tool_state(t + h, q0))
        v_fd = (np.asarray(nxt[0]) - np.asarray(prev[0])) / (2 * h)
        w_fd = _angular_velocity_fd(prev[1], nxt[1], h)
        np.testing.assert_allclose(twist, np.r_[v_fd, w_fd], atol=1e-8)
        acc_fd = (np.asarray(nxt[2]) - np.asarray(prev[2])) / (2 * h)
        np.testing.assert_allclose(acc, acc_fd, atol=1e-7)
        # and back to the tool motion in W
        p_WT, q_WT, tw_W, acc_W = f.tool_motion(p_BP, q_BP, twist, acc)
        expected = _tool_state(t, q0)
        np.testing.assert_allclose(p_WT, expected[0], atol=1e-14)
        np.testing.assert_allclose(tw_W, np.r_[expected[2], expected[3]], atol=1e-14)
        np.testing.assert_allclose(acc_W, np.r_[expected[4], expected[5]], atol=1e-13)
        # vectorised forms
        P, Q, T, A = f.platform_motions(np.array([expected[0]]), np.array([expected[1]]),
                                        np.array([np.r_[expected[2], expected[3]]]),
                                        np.array([np.r_[expected[4], expected[5]]]))
        np.testing.assert_allclose(T[0], twist, atol=1e-15)
        np.testing.assert_allclose(A[0], acc, atol=1e-14)
        P, Q, T, A = f.tool_motions(P, Q, T, A)
        np.testing.assert_allclose(A[0], acc_W, atol=1e-14)


@pytest.mark.parametrize('scale', [1e-9, 1e-4, 0.19, 0.21, 1.0, 2.5])
def test_angular_motion_of_a_rotation_vector_against_finite_differences(scale):
    """Check w and w_dot of exp([r(t)]x) R0 near and far from r = 0."""
    q0 = Rotation.from_rotvec([0.3, -0.2, 0.5])
    c = np.array([[0.3, -0.2, 0.5], [0.4, 0.1, -0.3], [0.2, 0.5, 0.1]])
    c[0] *= scale / np.linalg.norm(c[0])

    def r_of(t):
        return c[0] + c[1] * t + c[2] * t * t

    def rd_of(t):
        return c[1] + 2 * c[2] * t

    h = 1e-5
    for t in (0.0, 0.01):
        w, dw = angular_motion(tuple(r_of(t)), tuple(rd_of(t)), tuple(2 * c[2]))
        rot = [Rotation.from_rotvec(r_of(t + s)) * q0 for s in (-h, h)]
        w_fd = (rot[1] * rot[0].inv()).as_rotvec() / (2 * h)
        np.testing.assert_allclose(w, w_fd, atol=1e-9)
        w_pm = [np.array(angular_motion(tuple(r_of(t + s)), tuple(rd_of(t + s)),
                                        (0.0, 0.0, 0.0))[0]) for s in (-1e-4, 1e-4)]
        np.testing.assert_allclose(dw, (w_pm[1] - w_pm[0]) / 2e-4, atol=1e-7)
        # |w| <= |r_dot| for every r (the left Jacobian has norm 1)
        assert np.linalg.norm(w) <= np.linalg.norm(rd_of(t)) * (1 + 1e-15)
        W, DW = angular_motions(*(tuple(np.array([v]) for v in x)
                                  for x in (r_of(t), rd_of(t), 2 * c[2])))
        np.testing.assert_allclose(np.ravel(W), w, atol=1e-15)
        np.testing.assert_allclose(np.ravel(DW), dw, atol=1e-14)
    q = np.ravel(quaternions_from_rotation_vectors(tuple(np.array([v]) for v in c[0])))
    assert same_rotation(q, Rotation.from_rotvec(c[0]).as_quat()) < 1e-15


def test_frame_parameters_are_checked():
    f = frames_from_values([0.0, 0.0, 0.1, 0.0, 0.0, math.sin(0.1), math.cos(0.1)],
                           [0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0])
    assert f.work_position == (0.0, 0.0, 0.1) and f.tool_position == (0.0, 0.0, 0.05)
    for bad, match in (([0.0] * 6, '7 values'), ([0.0] * 6 + [float('nan')], 'non-finite'),
                       ([0.0] * 6 + [2.0], 'norm'), (['a'] * 7, 'expected 7 numbers'),
                       ([0.0] * 7, 'norm'), ([1e308, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                                             'beyond 1000 m')):
        with pytest.raises(PoseError, match=match) as err:
            pose_from_values('work_frame_pose', bad, norm_tolerance=1e-6)
        assert err.value.field == 'work_frame_pose'
        assert str(err.value).startswith('work_frame_pose: ')


def test_rotation_angle_resolves_small_and_near_half_turn_angles():
    """Against scipy's magnitude: relative 1e-9 from 1e-12 rad up to pi - 1e-6."""
    rng = np.random.default_rng(5)
    for angle in (1e-12, 3e-9, 1e-6, 0.3, 2.0, math.pi - 1e-6):
        axis = rng.normal(size=3)
        turn = Rotation.from_rotvec(angle * axis / np.linalg.norm(axis))
        a = Rotation.random(random_state=rng)
        b = a * turn
        got = rotation_angle(a.as_matrix(), b.as_matrix())
        assert got == pytest.approx(angle, rel=1e-9, abs=1e-15)
        assert rotation_angle(quaternion_to_matrix(a.as_quat()),
                              quaternion_to_matrix(a.as_quat())) < 1e-15
