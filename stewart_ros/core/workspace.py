# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reachable workspace maps: what a slice and an orientation range are.

Each mechanism computes its own (``mechanism.workspace_slice``, ``orientation_range``):
constant-orientation slices of reachable positions with the Jacobian condition number and
the tilt and yaw range at a position for the hexapod
(``stewart_ros.core.hexapod.workspace``), tilt maps per height for the 3-PRS
(``stewart_ros.core.prs3.workspace``). Everything is vectorised over the grid; a slice of
10^4 points takes milliseconds. Both take ``admissible``, a further test of the platform
poses reached (the Cartesian soft limits of the tool in the work frame:
:meth:`~stewart_ros.core.motion.params.MotionConfig.within_cartesian`), so that a map shows
only what those limits allow.
"""

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Slice:
    """
    A reachability map on a 2-D grid.

    :ivar axes: names of the two grid coordinates, e.g. ``('x', 'y')``.
    :ivar u: grid values of the first coordinate, shape (nu,).
    :ivar v: grid values of the second coordinate, shape (nv,).
    :ivar level: the fixed coordinate (height z, m).
    :ivar reachable: shape (nv, nu) bool.
    :ivar condition: condition numbers, shape (nv, nu); NaN where unreachable.
    """

    axes: tuple
    u: np.ndarray
    v: np.ndarray
    level: float
    reachable: np.ndarray
    condition: np.ndarray

    @property
    def cell_area(self) -> float:
        """Area of one grid cell, in the grid's units squared."""
        return float((self.u[1] - self.u[0]) * (self.v[1] - self.v[0]))

    @property
    def area(self) -> float:
        """Return the reachable area: reachable cells times the cell area."""
        return float(self.reachable.sum()) * self.cell_area


def batched_condition(J, scale) -> np.ndarray:
    """Condition numbers of N Jacobians with their columns scaled, shape (N,) (inf: singular)."""
    s = np.linalg.svd(J * scale, compute_uv=False)
    with np.errstate(divide='ignore', invalid='ignore'):
        return np.where(s[:, -1] > 0.0, s[:, 0] / s[:, -1], np.inf)


@dataclass(frozen=True)
class OrientationRange:
    """
    Largest reachable rotations at one position.

    :ivar position: the position, m.
    :ivar directions: tilt axis azimuths in the base xy plane, rad, shape (k,).
    :ivar max_tilt: largest reachable tilt about each axis, rad (0 when the level pose
        itself is unreachable), shape (k,).
    :ivar yaw_range: ``(min, max)`` reachable yaw about the base z axis, rad.
    """

    position: np.ndarray
    directions: np.ndarray
    max_tilt: np.ndarray
    yaw_range: tuple
