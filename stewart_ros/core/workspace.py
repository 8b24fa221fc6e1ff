# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reachable workspace: constant-orientation slices, orientation ranges, conditioning.

* :func:`position_slice` (hexapod): which platform positions on a horizontal grid at height
  ``z`` are reachable with a fixed orientation (stroke and joint-cone limits), and the
  Jacobian condition number at each (rotations scaled by the characteristic length).
* :func:`tilt_slice` (3-PRS): which tilts ``(psi, theta)`` are reachable at height ``z``,
  and the condition number of the constrained Jacobian.
* :func:`orientation_range` (hexapod): at a position, the largest reachable tilt about each
  horizontal axis direction and the yaw range, found by sampling then bisection.

Everything is vectorised over the grid; a slice of 10^4 points takes milliseconds.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core import ik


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


def _batched_condition(J, scale):
    s = np.linalg.svd(J * scale, compute_uv=False)
    with np.errstate(divide='ignore', invalid='ignore'):
        return np.where(s[:, -1] > 0.0, s[:, 0] / s[:, -1], np.inf)


def position_slice(geometry, z: float, quaternion, u, v) -> Slice:
    """
    Reachable positions ``(x, y)`` on a grid at height ``z`` with a fixed orientation.

    :param geometry: a :class:`~stewart_ros.core.geometry.StewartGeometry`.
    :param quaternion: the orientation, x, y, z, w (unit).
    :param u: x grid values, m.
    :param v: y grid values, m.
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    X, Y = np.meshgrid(u, v)
    P = np.c_[X.ravel(), Y.ravel(), np.full(X.size, float(z))]
    Q = np.tile(np.asarray(quaternion, float), (len(P), 1))
    lengths, within = ik.batch_solve(geometry, P, Q)
    R = Rotation.from_quat(quaternion).as_matrix()
    ra = geometry.platform_joints @ R.T
    s = ik.BatchIK(geometry).leg_vectors(P, Q)
    n = s / lengths[:, :, None]
    J = np.concatenate((n, np.cross(ra[None], n)), axis=2)
    scale = np.r_[1.0, 1.0, 1.0, [1.0 / geometry.characteristic_length] * 3]
    cond = np.where(within, _batched_condition(J, scale), np.nan)
    return Slice(('x', 'y'), u, v, float(z), within.reshape(X.shape), cond.reshape(X.shape))


def tilt_slice(geometry, z: float, u, v) -> Slice:
    """
    Reachable tilts ``(psi, theta)`` (rad) of a 3-PRS at height ``z``.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    """
    from stewart_ros.core import prs3
    u, v = np.asarray(u, float), np.asarray(v, float)
    A, B = np.meshgrid(u, v)
    x = np.c_[np.full(A.size, float(z)), A.ravel(), B.ravel()]
    _, within = prs3.batch_solve(geometry, x)
    cond = np.full(A.size, np.nan)
    for k in np.flatnonzero(within):
        cond[k] = prs3.condition_number(geometry, prs3.jacobian(geometry, *x[k]))
    return Slice(('psi', 'theta'), u, v, float(z), within.reshape(A.shape),
                 cond.reshape(A.shape))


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


def _largest_angle(geometry, position, axes, limit, samples, iterations):
    # For each unit axis, the largest angle in [0, limit] such that every rotation
    # exp(a axis), 0 <= a <= angle, is reachable (sampled, then the boundary bisected).
    k = len(axes)
    angles = np.linspace(0.0, limit, samples)
    rotvecs = (axes[:, None, :] * angles[None, :, None]).reshape(-1, 3)
    P = np.tile(position, (len(rotvecs), 1))
    _, within = ik.batch_solve(geometry, P, Rotation.from_rotvec(rotvecs).as_quat())
    within = within.reshape(k, samples)
    first_bad = np.where(within.all(axis=1), samples, np.argmin(within, axis=1))
    lo = np.where(first_bad > 0, angles[np.maximum(first_bad - 1, 0)], 0.0)
    hi = np.where(first_bad < samples, angles[np.minimum(first_bad, samples - 1)], limit)
    open_ = (first_bad > 0) & (first_bad < samples)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        _, ok = ik.batch_solve(geometry, np.tile(position, (k, 1)),
                               Rotation.from_rotvec(axes * mid[:, None]).as_quat())
        lo = np.where(open_ & ok, mid, lo)
        hi = np.where(open_ & ~ok, mid, hi)
    return np.where(first_bad == 0, 0.0, lo)


def orientation_range(geometry, position, *, directions: int = 36, limit: float = 1.0,
                      samples: int = 101, iterations: int = 20) -> OrientationRange:
    """
    Tilt and yaw range of a hexapod at a position.

    :param directions: number of tilt axis azimuths over the full circle.
    :param limit: largest angle searched, rad.
    :param samples: angles sampled along each axis before bisection.
    :param iterations: bisection steps (resolution ``limit / samples / 2**iterations``).
    """
    position = np.asarray(position, float)
    phi = np.linspace(0.0, 2.0 * np.pi, directions, endpoint=False)
    axes = np.c_[np.cos(phi), np.sin(phi), np.zeros(directions)]
    tilt = _largest_angle(geometry, position, axes, limit, samples, iterations)
    yaw = _largest_angle(geometry, position, np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]),
                         limit, samples, iterations)
    return OrientationRange(position, phi, tilt, (-float(yaw[1]), float(yaw[0])))
