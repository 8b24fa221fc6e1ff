# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The hexapod's workspace: constant-orientation slices and the orientation range.

* :func:`position_slice`: which platform positions on a horizontal grid at height ``z`` are
  reachable with a fixed orientation (stroke and joint-cone limits), and the Jacobian
  condition number at each (rotations scaled by the characteristic length);
* :func:`orientation_range`: at a position, the largest reachable tilt about each
  horizontal axis direction and the yaw range, found by sampling then bisection.

Both take ``admissible``, a further test of N platform poses (e.g. the Cartesian soft
limits, :meth:`~stewart_ros.core.motion.params.MotionConfig.within_cartesian`): a pose it
refuses counts as unreachable.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.workspace import batched_condition, OrientationRange, Slice


def position_slice(geometry, z: float, quaternion, u, v, admissible=None) -> Slice:
    """
    Reachable positions ``(x, y)`` on a grid at height ``z`` with a fixed orientation.

    :param geometry: a :class:`~stewart_ros.core.hexapod.geometry.StewartGeometry`.
    :param quaternion: the orientation, x, y, z, w (unit).
    :param u: x grid values, m.
    :param v: y grid values, m.
    :param admissible: None, or a function of platform poses ``(P (N, 3), Q (N, 4))``
        returning which of them are allowed, shape (N,) bool.
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    X, Y = np.meshgrid(u, v)
    P = np.c_[X.ravel(), Y.ravel(), np.full(X.size, float(z))]
    Q = np.tile(np.asarray(quaternion, float), (len(P), 1))
    lengths, within = _within(geometry, P, Q, admissible)
    R = Rotation.from_quat(quaternion).as_matrix()
    ra = geometry.platform_joints @ R.T
    s = ik.BatchIK(geometry).leg_vectors(P, Q)
    n = s / lengths[:, :, None]
    J = np.concatenate((n, np.cross(ra[None], n)), axis=2)
    scale = np.r_[1.0, 1.0, 1.0, [1.0 / geometry.characteristic_length] * 3]
    cond = np.where(within, batched_condition(J, scale), np.nan)
    return Slice(('x', 'y'), u, v, float(z), within.reshape(X.shape), cond.reshape(X.shape))


def _within(geometry, P, Q, admissible) -> tuple:
    lengths, within = ik.batch_solve(geometry, P, Q)
    if admissible is not None:
        within = within & np.asarray(admissible(P, Q), dtype=bool)
    return lengths, within


def _largest_angle(geometry, position, axes, limit, samples, iterations, admissible):
    # For each unit axis, the largest angle in [0, limit] such that every rotation
    # exp(a axis), 0 <= a <= angle, is reachable (sampled, then the boundary bisected).
    k = len(axes)
    angles = np.linspace(0.0, limit, samples)
    rotvecs = (axes[:, None, :] * angles[None, :, None]).reshape(-1, 3)
    P = np.tile(position, (len(rotvecs), 1))
    _, within = _within(geometry, P, Rotation.from_rotvec(rotvecs).as_quat(), admissible)
    within = within.reshape(k, samples)
    first_bad = np.where(within.all(axis=1), samples, np.argmin(within, axis=1))
    lo = np.where(first_bad > 0, angles[np.maximum(first_bad - 1, 0)], 0.0)
    hi = np.where(first_bad < samples, angles[np.minimum(first_bad, samples - 1)], limit)
    open_ = (first_bad > 0) & (first_bad < samples)
    for _ in range(iterations):
        mid = 0.5 * (lo + hi)
        _, ok = _within(geometry, np.tile(position, (k, 1)),
                        Rotation.from_rotvec(axes * mid[:, None]).as_quat(), admissible)
        lo = np.where(open_ & ok, mid, lo)
        hi = np.where(open_ & ~ok, mid, hi)
    return np.where(first_bad == 0, 0.0, lo)


def orientation_range(geometry, position, admissible=None, *, directions: int = 36,
                      limit: float = 1.0, samples: int = 101,
                      iterations: int = 20) -> OrientationRange:
    """
    Tilt and yaw range of a hexapod at a position.

    :param admissible: None, or a further test of platform poses, as for
        :func:`position_slice`.
    :param directions: number of tilt axis azimuths over the full circle.
    :param limit: largest angle searched, rad.
    :param samples: angles sampled along each axis before bisection.
    :param iterations: bisection steps (resolution ``limit / samples / 2**iterations``).
    """
    position = np.asarray(position, float)
    phi = np.linspace(0.0, 2.0 * np.pi, directions, endpoint=False)
    axes = np.c_[np.cos(phi), np.sin(phi), np.zeros(directions)]
    tilt = _largest_angle(geometry, position, axes, limit, samples, iterations, admissible)
    yaw = _largest_angle(geometry, position, np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]]),
                         limit, samples, iterations, admissible)
    return OrientationRange(position, phi, tilt, (-float(yaw[1]), float(yaw[0])))
