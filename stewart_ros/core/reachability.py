# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reachability of poses and trajectories, with the reason for each failure.

A pose is reachable when every actuator is inside its stroke and every passive joint inside
its cone (hexapod), or every leg reaches and every slider is inside its stroke (3-PRS). For a
trajectory the answer names the first sample that fails, its time, and each violated limit
(leg, limit, value, bound).
"""

from dataclasses import dataclass

import numpy as np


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


def check_poses(mechanism, positions, quaternions, times=None) -> Reachability:
    """
    Check N poses (unit quaternions) against the mechanism's limits.

    :param mechanism: an adapter of :mod:`stewart_ros.core.mechanism`.
    :param positions: shape (N, 3), m.
    :param quaternions: shape (N, 4), x, y, z, w.
    :param times: optional times (s), shape (N,), reported for the first failure.
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    quaternions = np.asarray(quaternions, dtype=float).reshape(-1, 4)
    # One vectorised pass, then the exact single-pose check (the nodes' own) on the poses
    # it flags, so that a pose on a bound to the last bit is judged as the IK node judges.
    within = np.asarray(mechanism.within_limits(positions, quaternions), dtype=bool).copy()
    first, violations = None, ()
    for k in np.flatnonzero(~within):
        found = mechanism.ik(*positions[k].tolist(), *quaternions[k].tolist()).violations
        if found:
            first, violations = int(k), found
            break
        within[k] = True
    if first is None:
        return Reachability(True, within, None, None, (), 0)
    failed = int(np.count_nonzero(~within))
    return Reachability(False, within, first, None if times is None else float(times[first]),
                        violations, failed)
