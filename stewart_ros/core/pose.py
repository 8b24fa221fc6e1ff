# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Platform poses: validation of position/quaternion input and rotation conversions.

A pose is the pose ``X_BP`` of the platform frame P in the base frame B, given as a position
``p_BP`` (m) and a unit quaternion in x, y, z, w order. Rotations go through
:class:`scipy.spatial.transform.Rotation`; the single-pose hot path of the inverse
kinematics has its own inlined conversion (:func:`quaternion_to_matrix_tuple`), which the
tests check against scipy.
"""

import math

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.shapes import FloatArray, Quaternion, Rotation3, Vector3

#: Default tolerance on | |q| - 1 | for an incoming quaternion to be accepted (and normalised).
QUATERNION_NORM_TOLERANCE = 1e-3


class PoseError(ValueError):
    """
    A pose that cannot be used: non-finite values or a quaternion far from unit norm.

    :ivar field: which part of the pose is wrong: ``'position'`` or ``'orientation'`` (or
        the parameter that holds the pose).
    :ivar reason: why, as a sentence of its own (the message, unless a caller put the
        parameter's name in front of it).
    """

    def __init__(self, message: str, field: str, reason: str | None = None):
        super().__init__(message)
        self.field = field
        self.reason = message if reason is None else reason


def validate_pose(position, quaternion, *,
                  norm_tolerance: float = QUATERNION_NORM_TOLERANCE):
    """
    Check a pose and return it as float arrays with the quaternion normalised.

    The checks are those of :func:`checked_pose`, after the sizes.

    :param position: platform origin in the base frame, 3 values, m.
    :param quaternion: orientation, 4 values x, y, z, w.
    :param norm_tolerance: largest accepted deviation of the quaternion norm from 1.
    :returns: ``(position (3,), quaternion (4,))``.
    :raises PoseError: on wrong sizes, NaN/Inf, or a quaternion whose norm is off by more
        than ``norm_tolerance``.
    """
    p = np.asarray(position, dtype=float).reshape(-1)
    q = np.asarray(quaternion, dtype=float).reshape(-1)
    if p.shape != (3,):
        raise PoseError(f'position needs 3 values, got {p.size}', 'position')
    if q.shape != (4,):
        raise PoseError(f'quaternion needs 4 values (x, y, z, w), got {q.size}', 'orientation')
    pose = checked_pose(*p.tolist(), *q.tolist(), norm_tolerance=norm_tolerance)
    return np.array(pose[:3]), np.array(pose[3:])


def checked_pose(x: float, y: float, z: float, qx: float, qy: float, qz: float, qw: float,
                 *, norm_tolerance: float = QUATERNION_NORM_TOLERANCE) -> tuple:
    """
    Check one pose given as seven floats and return it with the quaternion normalised.

    Pure Python: the single-pose check of every input path (the nodes' hot paths too).

    :param norm_tolerance: largest accepted deviation of the quaternion norm from 1.
    :returns: ``(x, y, z, qx, qy, qz, qw)``, the quaternion of unit norm.
    :raises PoseError: ``field`` ``'position'`` for a non-finite coordinate,
        ``'orientation'`` for a non-finite component or a norm off by more than
        ``norm_tolerance``.
    """
    isfinite = math.isfinite
    if not (isfinite(x) and isfinite(y) and isfinite(z)):
        raise PoseError(f'position has non-finite values: {[x, y, z]}', 'position')
    if not (isfinite(qx) and isfinite(qy) and isfinite(qz) and isfinite(qw)):
        raise PoseError(f'quaternion has non-finite values: {[qx, qy, qz, qw]}',
                        'orientation')
    norm = math.hypot(qx, qy, qz, qw)       # no overflow for 1e308
    if abs(norm - 1.0) > norm_tolerance:
        raise PoseError(f'quaternion norm {norm:.6g} is not within {norm_tolerance:g} of 1',
                        'orientation')
    return x, y, z, qx / norm, qy / norm, qz / norm, qw / norm


def quaternion_to_matrix(quaternion: Quaternion) -> Rotation3:
    """Return the rotation matrix R_BP of a quaternion (x, y, z, w), or of shape (N, 4)."""
    return Rotation.from_quat(quaternion).as_matrix()


def matrix_to_quaternion(matrix: Rotation3) -> Quaternion:
    """Return the unit quaternion (x, y, z, w), w >= 0, of a rotation matrix (or stack)."""
    q = Rotation.from_matrix(matrix).as_quat()
    return np.where(q[..., 3:4] < 0.0, -q, q)


def quaternion_to_matrix_tuple(qx: float, qy: float, qz: float, qw: float):
    """
    Row-major entries of the rotation matrix of a unit quaternion, in pure Python.

    This is the hot path of single-pose inverse kinematics, where one scipy call (about
    8 µs) would cost more than the whole solve; the quaternion must already be unit.
    """
    xx, yy, zz = qx * qx, qy * qy, qz * qz
    xy, xz, yz = qx * qy, qx * qz, qy * qz
    wx, wy, wz = qw * qx, qw * qy, qw * qz
    return (1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),
            2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx),
            2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy))


def matrix_to_quaternion_tuple(r) -> tuple:
    """
    Convert a 3x3 rotation (three row tuples) to a unit quaternion (x, y, z, w), w >= 0.

    Pure Python (Shepperd's method: from the largest of the four squared components, so
    half turns are handled); the hot paths' counterpart of :func:`matrix_to_quaternion`.
    """
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = r
    t = 1.0 + m00 + m11 + m22
    if t >= 0.25:                                    # w is the largest component: direct
        w = 0.5 * math.sqrt(t)
        k = 0.25 / w
        return (m21 - m12) * k, (m02 - m20) * k, (m10 - m01) * k, w
    d = (1.0 + m00 - m11 - m22, 1.0 - m00 + m11 - m22, 1.0 - m00 - m11 + m22,
         1.0 + m00 + m11 + m22)
    a, b, c = m21 - m12, m02 - m20, m10 - m01
    e, f, g = m01 + m10, m02 + m20, m12 + m21
    k = max(range(4), key=d.__getitem__)
    q = ((d[0], e, f, a), (e, d[1], g, b), (f, g, d[2], c), (a, b, c, d[3]))[k]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    if q[3] < 0.0:
        n = -n
    return q[0] / n, q[1] / n, q[2] / n, q[3] / n


def rotate_by_vector(wx: float, wy: float, wz: float, qx: float, qy: float, qz: float,
                     qw: float) -> tuple:
    """
    Quaternion of ``exp([w]x) R(q)``: ``q`` turned by the rotation vector ``w`` (rad, in B).

    Pure Python (the Newton update and the tracker's prediction); the result is normalised.
    """
    angle = math.sqrt(wx * wx + wy * wy + wz * wz)
    if angle < 1e-8:
        s, cw = 0.5, 1.0 - angle * angle / 8.0       # sin(a/2)/a and cos(a/2), series
    else:
        s, cw = math.sin(0.5 * angle) / angle, math.cos(0.5 * angle)
    px, py, pz = s * wx, s * wy, s * wz
    rx = cw * qx + px * qw + py * qz - pz * qy
    ry = cw * qy - px * qz + py * qw + pz * qx
    rz = cw * qz + px * qy - py * qx + pz * qw
    rw = cw * qw - px * qx - py * qy - pz * qz
    n = math.sqrt(rx * rx + ry * ry + rz * rz + rw * rw)
    return rx / n, ry / n, rz / n, rw / n


def rotation_vector_between(q_from, q_to) -> tuple:
    """
    Rotation vector ``w`` (rad, in B) with ``R(q_to) = exp([w]x) R(q_from)``, in pure Python.

    The inverse of :func:`rotate_by_vector`; the shorter of the two rotations (angle <= pi).
    """
    ax, ay, az, aw = q_from
    bx, by, bz, bw = q_to
    # q_to * conj(q_from)
    x = bx * aw - bw * ax - by * az + bz * ay
    y = by * aw - bw * ay - bz * ax + bx * az
    z = bz * aw - bw * az - bx * ay + by * ax
    w = bw * aw + bx * ax + by * ay + bz * az
    if w < 0.0:
        x, y, z, w = -x, -y, -z, -w
    s = math.sqrt(x * x + y * y + z * z)
    if s < 1e-12:
        k = 2.0 / w if w > 0.0 else 0.0                 # angle / s -> 2 / w
    else:
        k = 2.0 * math.atan2(s, w) / s
    return k * x, k * y, k * z


def pose_distance_rows(p_a, R_a, p_b, R_b, length_scale: float) -> float:
    """
    Pose metric (m) of two poses given as 3 floats and 9 row-major rotation entries.

    Translation distance + rotation angle (rad) x ``length_scale`` (m), in pure Python (the
    tracker measures a handful of candidates per cycle): ``trace(R_a^T R_b)`` is the sum of
    the entrywise products.
    """
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = R_a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = R_b
    c = 0.5 * (a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3 + a4 * b4 + a5 * b5 + a6 * b6 + a7 * b7
               + a8 * b8 - 1.0)
    angle = math.acos(min(1.0, max(-1.0, c)))
    dx, dy, dz = p_a[0] - p_b[0], p_a[1] - p_b[1], p_a[2] - p_b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz) + angle * length_scale


def rotation_angle(R_a: Rotation3, R_b: Rotation3) -> float:
    """
    Angle (rad, in [0, pi]) of the relative rotation ``M = R_a^T R_b``.

    From both its cosine, ``(tr M - 1) / 2``, and its sine, half the length of the skew
    part of ``M``: the cosine alone resolves no angle below about 2e-8 rad (``sqrt(eps)``).
    """
    M = np.asarray(R_a).T @ np.asarray(R_b)
    s = 0.5 * math.hypot(M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1])
    return math.atan2(s, 0.5 * (M[0, 0] + M[1, 1] + M[2, 2] - 1.0))


def transform_points(position: Vector3, R: Rotation3, points: FloatArray) -> FloatArray:
    """Base-frame coordinates ``p + R x`` of points ``x`` (shape (n, 3)) given in P."""
    return position + points @ R.T
