# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Conversions between full 6-DOF platform motion and the 3-PRS coordinates ``(z, psi, theta)``.

A full pose is the position of the platform origin P in B (m) and a unit quaternion
x, y, z, w. Of it only the height ``z`` and the tilts ``psi``, ``theta`` (Euler angles of
:mod:`stewart_ros.core.prs3.orientation`) are free; ``x``, ``y`` and the yaw follow from
the constraints (:func:`constrained_pose`). A twist is ``(v, w)`` of the platform origin
in B (m/s, rad/s) and an acceleration ``(a, w_dot)`` (m/s^2, rad/s^2), as in a
MultiDOFJointTrajectory point; their parasitic components are likewise ignored.
"""

import numpy as np

from stewart_ros.core.pose import matrix_to_quaternion, quaternion_to_matrix
from stewart_ros.core.prs3.orientation import (angular_acceleration, constrained_position_xy,
                                               euler_rates_matrix, euler_to_matrix,
                                               matrix_to_euler, parasitic_yaw)
from stewart_ros.core.shapes import FloatArray, Quaternion, Vector3


def constrained_poses(geometry, x) -> tuple:
    """
    Full poses of N coordinate triples.

    :param x: ``(z, psi, theta)``, shape (3,) or (N, 3), m and rad.
    :returns: ``(positions (N, 3), quaternions (N, 4) with w >= 0)``.
    """
    x = np.asarray(x, dtype=float).reshape(-1, 3)
    R = euler_to_matrix(parasitic_yaw(x[:, 1], x[:, 2]), x[:, 1], x[:, 2])
    px, py = constrained_position_xy(R, geometry.platform_radius)
    return np.stack((px, py, x[:, 0]), axis=-1), matrix_to_quaternion(R)


def constrained_pose(geometry, z: float, psi: float, theta: float) -> tuple:
    """Full pose ``(position (3,), quaternion (4,))`` with the parasitic motion included."""
    p, q = constrained_poses(geometry, (z, psi, theta))
    return p[0], q[0]


def coordinates_from_pose(position: Vector3, quaternion: Quaternion) -> tuple:
    """``(z, psi, theta)`` of a full pose (its x, y and yaw are ignored), m and rad."""
    R = quaternion_to_matrix(np.asarray(quaternion, dtype=float))
    _, psi, theta = matrix_to_euler(R)
    return float(position[2]), float(psi), float(theta)


def coordinates_from_motion(position: Vector3, quaternion: Quaternion, twist=None,
                            acceleration=None) -> tuple:
    """
    Coordinates and their derivatives from a full pose, twist and acceleration.

    :param twist: ``(vx, vy, vz, wx, wy, wz)`` of the platform origin in B, or None.
    :param acceleration: ``(ax, ay, az, w_dot_x, w_dot_y, w_dot_z)``, or None (needs
        ``twist``).
    :returns: ``(x (3,), x_dot (3,) or None, x_ddot (3,) or None)``; the angle rates are
        the components of the angular velocity along the Euler axes, so the parasitic yaw
        rate is dropped.
    """
    R = quaternion_to_matrix(np.asarray(quaternion, dtype=float))
    phi, psi, theta = matrix_to_euler(R)
    x = np.array([float(position[2]), float(psi), float(theta)])
    if twist is None:
        return x, None, None
    twist = np.asarray(twist, dtype=float).reshape(6)
    E = euler_rates_matrix(psi, theta)
    pd, td, fd = np.linalg.solve(E, twist[3:])
    x_dot = np.array([twist[2], pd, td])
    if acceleration is None:
        return x, x_dot, None
    acceleration = np.asarray(acceleration, dtype=float).reshape(6)
    bias = angular_acceleration(psi, theta, phi, (pd, td, fd), (0.0, 0.0, 0.0))
    pdd, tdd, _ = np.linalg.solve(E, acceleration[3:] - bias)
    return x, x_dot, np.array([acceleration[2], pdd, tdd])


def pose_distance(position_a, quaternion_a, position_b, quaternion_b,
                  length: float) -> float:
    """Measure two poses: translation distance plus rotation angle times ``length``, m."""
    qa = np.asarray(quaternion_a, dtype=float)
    qb = np.asarray(quaternion_b, dtype=float)
    c = abs(float(np.dot(qa, qb))) / (np.linalg.norm(qa) * np.linalg.norm(qb))
    angle = 2.0 * np.arccos(min(1.0, c))
    return float(np.linalg.norm(np.asarray(position_a, float) - np.asarray(position_b, float))
                 + length * angle)


def constraint_residuals(geometry, position: Vector3, quaternion: Quaternion) -> FloatArray:
    """Distances (m) of the spherical joints ``B_i`` from their limb planes, shape (3,)."""
    R = quaternion_to_matrix(np.asarray(quaternion, dtype=float))
    joints = np.asarray(position, dtype=float) + geometry.platform_points @ R.T
    return np.einsum('ij,ij->i', joints, geometry.normals)
