# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Actuator rates and accelerations of platform motions: batch, single pose, references."""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.mechanism import StewartMechanism
from stewart_ros.core.registry import mechanism_from_file
from support.mechanisms import CONFIG_DIR, random_geometry


def motions(rng, geometry, n):
    P = geometry.home_position + rng.normal(0.0, 0.04, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.15, (n, 3))).as_quat()
    return P, Q, rng.normal(0.0, 0.2, (n, 6)), rng.normal(0.0, 2.0, (n, 6))


def lengths_along(geometry, p, q, twist, acc, t):
    """Leg lengths at time t of p + v t + a t^2 / 2 and exp(w t + w_dot t^2 / 2) R."""
    R = Rotation.from_rotvec(twist[3:] * t + 0.5 * acc[3:] * t * t) * Rotation.from_quat(q)
    return ik.leg_lengths(geometry, p + twist[:3] * t + 0.5 * acc[:3] * t * t, R.as_matrix())


@pytest.mark.parametrize('config', ['hexapod.yaml', 'geng1992_example.yaml'])
def test_batch_and_single_pose_actuator_motion_against_references(config):
    mechanism = mechanism_from_file(CONFIG_DIR / config)
    g = mechanism.geometry
    rng = np.random.default_rng(1)
    P, Q, T, A = motions(rng, g, 300)
    batch = mechanism.actuator_motion(P, Q, T, A)
    assert 0 < batch.within.sum() < len(P)            # some poses out of the limits
    h = 1e-4
    for k in range(len(P)):
        lengths, rates, accelerations, violations = mechanism.actuator_state(
            *P[k], *Q[k], T[k], A[k])
        answer = mechanism.ik(*P[k], *Q[k], tuple(T[k]))
        # the single-pose limit test is the IK's own (servo mode's)
        assert violations == answer.violations
        assert (not violations) == batch.within[k]
        np.testing.assert_allclose(lengths, answer.commands, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(rates, answer.rates, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(batch.positions[k], lengths, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(batch.rates[k], rates, rtol=0.0, atol=1e-15)
        np.testing.assert_allclose(batch.accelerations[k], accelerations, rtol=0.0, atol=1e-13)
        if k < 20:      # second derivative of the lengths along the motion
            fd = (lengths_along(g, P[k], Q[k], T[k], A[k], h) - 2 * np.array(lengths)
                  + lengths_along(g, P[k], Q[k], T[k], A[k], -h)) / h ** 2
            np.testing.assert_allclose(accelerations, fd, atol=1e-5)


def test_margin_only_tightens_the_batch_test():
    rng = np.random.default_rng(2)
    mechanism = StewartMechanism(random_geometry(rng))
    P, Q, T, A = motions(rng, mechanism.geometry, 2000)
    exact = mechanism.actuator_motion(P, Q, T, A).within
    tight = mechanism.actuator_motion(P, Q, T, A, margin=1e-9).within
    assert not np.any(tight & ~exact)
    np.testing.assert_array_equal(exact, ik.batch_solve(mechanism.geometry, P, Q)[1])


def test_a_zero_length_leg_has_no_rate_and_violates_its_stroke():
    mechanism = mechanism_from_file(CONFIG_DIR / 'hexapod.yaml')
    g = mechanism.geometry
    p = (g.base_joints[0] - g.platform_joints[0]).tolist()    # joint 1 on base joint 1
    with np.errstate(invalid='ignore'):     # the IK's own naming of the violation divides
        lengths, rates, accelerations, violations = mechanism.actuator_state(
            *p, 0.0, 0.0, 0.0, 1.0, (0.1,) * 6, (1.0,) * 6)
    assert lengths[0] == 0.0 and np.isnan(rates[0]) and np.isnan(accelerations[0])
    assert ('leg_1', 'min_length') in {(v.leg_name, v.limit) for v in violations}
