# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The assembly-mode tracker on the 3-PRS: start-up, tracking, jumps, wrong input."""

import numpy as np
from numpy.testing import assert_allclose

from stewart_ros.core import prs3
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.core.tracking import FKTracker, TrackStatus
from support.mechanisms import CONFIG_DIR, mechanism_of

GEOMETRY = mechanism_from_file(CONFIG_DIR / 'prs3_li_xu2005.yaml').geometry


def path(t):
    """Return a tilting, heaving motion (z, psi, theta) within the strokes at time t."""
    return (0.46 + 0.02 * np.sin(2.0 * t), 0.15 * np.sin(1.3 * t), 0.12 * np.cos(0.9 * t))


def test_startup_acquires_home_mode_among_all_modes():
    tracker = FKTracker(mechanism_of(GEOMETRY))
    d = prs3.solve_ik(GEOMETRY, *GEOMETRY.home).sliders
    result = tracker.update(d, 0.01)
    assert result.status is TrackStatus.OK and result.acquired
    assert result.num_modes >= 2          # every real mode was considered
    assert_allclose(result.position, GEOMETRY.home_position, atol=1e-9)
    assert_allclose(abs(np.dot(result.quaternion, GEOMETRY.home_quaternion)), 1.0, atol=1e-12)


def test_tracks_a_trajectory_and_reproduces_every_pose():
    tracker = FKTracker(mechanism_of(GEOMETRY),
                        initial_pose=prs3.constrained_pose(GEOMETRY, *path(0.0)))
    dt = 0.002
    worst = 0.0
    for k in range(1, 1500):
        x = path(k * dt)
        truth = prs3.solve_ik(GEOMETRY, *x)
        assert truth.within_limits
        result = tracker.update(truth.sliders, dt)
        assert result.status is TrackStatus.OK, result.reason
        worst = max(worst, float(np.abs(result.position - truth.position).max()))
        # The estimate satisfies the constraints: B_i stays in its limb plane.
        assert_allclose(prs3.constraint_residuals(GEOMETRY, result.position,
                                                  result.quaternion), 0.0, atol=1e-9)
    assert worst < 1e-9


def test_jump_larger_than_delta_is_flagged_and_pose_kept():
    tracker = FKTracker(mechanism_of(GEOMETRY),
                        initial_pose=(GEOMETRY.home_position, GEOMETRY.home_quaternion),
                        max_actuator_speed=0.1)
    d_far = prs3.solve_ik(GEOMETRY, 0.50, 0.3, -0.2).sliders
    result = tracker.update(d_far, 0.001)
    assert result.status is TrackStatus.NO_SOLUTION_IN_DELTA
    assert result.position is None
    assert_allclose(tracker.pose[0], GEOMETRY.home_position)


def test_invalid_sliders_rejected():
    tracker = FKTracker(mechanism_of(GEOMETRY))
    for bad in ([0.0, np.nan, 0.0], [0.0, 0.0]):
        assert tracker.update(bad, 0.01).status is TrackStatus.INVALID_INPUT
