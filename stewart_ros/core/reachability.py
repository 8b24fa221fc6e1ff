# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reachability of poses and trajectories, with the reason for each failure.

A pose is reachable when every actuator is inside its stroke and every passive joint inside
its cone (hexapod), or every leg reaches and every slider is inside its stroke (3-PRS), and,
when the Cartesian soft limits of the motion layer are set, the tool pose in the work frame
is inside every one of them (the pose reached is checked: for a 3-PRS, with its parasitic
motion). For a trajectory the answer names the first sample that fails, its time, and each
violated limit (leg, limit, value, bound; leg ``cartesian`` for a soft limit, e.g. limit
``tilt``).
"""

from dataclasses import dataclass

import numpy as np

#: The vectorised Cartesian check is tightened by this much (m or rad), so that a pose it
#: passes passes the exact single-pose check too; the poses it flags get the exact check.
CARTESIAN_MARGIN = 1e-9


@dataclass(frozen=True)
class Reachability:
    """
    Answer for N poses.

    :ivar reachable: True when every pose is reachable.
    :ivar within: per-pose flags, shape (N,).
    :ivar first_failure: index of the first unreachable pose, or None.
    :ivar first_failure_time: its time (s) when times were given, else None.
    :ivar violations: the limits the first unreachable pose violates.
    :ivar failures: number of unreachable poses.
    """

    reachable: bool
    within: np.ndarray
    first_failure: int | None
    first_failure_time: float | None
    violations: tuple
    failures: int

    def as_dict(self) -> dict:
        """Plain-data form for JSON output and diagnostics."""
        return {'reachable': self.reachable, 'poses': int(len(self.within)),
                'unreachable_poses': self.failures, 'first_failure_index': self.first_failure,
                'first_failure_time': self.first_failure_time,
                'violations': [v.as_dict() for v in self.violations]}


def pose_violations(mechanism, position, quaternion, motion=None) -> tuple:
    """
    Every limit one pose violates: the mechanism's (as the IK node checks), then the soft ones.

    :param motion: None, or a :class:`~stewart_ros.core.motion.params.MotionConfig` whose
        Cartesian soft limits apply to the tool pose the mechanism reaches.
    """
    answer = mechanism.ik(*np.asarray(position, dtype=float).tolist(),
                          *np.asarray(quaternion, dtype=float).tolist())
    if motion is None or not motion.cartesian.active:
        return answer.violations
    reached = (position, quaternion) if answer.reached is None else answer.reached
    return answer.violations + motion.cartesian_violations(*reached)


def check_poses(mechanism, positions, quaternions, times=None, *, motion=None) -> Reachability:
    """
    Check N poses (unit quaternions) against the mechanism's limits.

    :param mechanism: an adapter of :mod:`stewart_ros.core.mechanism`.
    :param positions: shape (N, 3), m.
    :param quaternions: shape (N, 4), x, y, z, w.
    :param times: optional times (s), shape (N,), reported for the first failure.
    :param motion: None, or a :class:`~stewart_ros.core.motion.params.MotionConfig`: its
        Cartesian soft limits (when any is set) apply too, to the poses reached.
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    quaternions = np.asarray(quaternions, dtype=float).reshape(-1, 4)
    # One vectorised pass, then the exact single-pose check (the nodes' own) on the poses
    # it flags, so that a pose on a bound to the last bit is judged as the IK node judges.
    within = np.asarray(mechanism.within_limits(positions, quaternions), dtype=bool).copy()
    if motion is not None and motion.cartesian.active:
        within &= motion.within_cartesian(*mechanism.reached_poses(positions, quaternions),
                                          margin=CARTESIAN_MARGIN)
    first, violations = None, ()
    for k in np.flatnonzero(~within):
        found = pose_violations(mechanism, positions[k], quaternions[k], motion)
        if found:
            first, violations = int(k), found
            break
        within[k] = True
    if first is None:
        return Reachability(True, within, None, None, (), 0)
    failed = int(np.count_nonzero(~within))
    return Reachability(False, within, first, None if times is None else float(times[first]),
                        violations, failed)
