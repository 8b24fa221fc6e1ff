# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse kinematics of a Gough-Stewart platform: lengths, rates, Jacobian, limits.

For the pose ``X_BP = (p_BP, R_BP)`` of the platform in the base frame, leg i runs from the
base joint ``Bi`` (``b_i = p_BBi``) to the platform joint ``Pi`` (``a_i = p_PPi``): its vector
``s_i = p_BiPi_B = p_BP + R_BP p_PPi - p_BBi`` has length ``l_i = |s_i|`` and unit direction
``n_i = s_i / l_i``. For the twist ``(v, w)`` of the platform origin (both in B) the leg
rates are ``ldot_i = n_i . (v + w x R a_i)``, so row i of the Jacobian is
``[n_i, (R a_i) x n_i]``. In the code, names carry their frames where it matters (``p_BiPi_B``
a leg vector from Bi to Pi expressed in B, ``p_PoPi_B = R a_i`` the arm of joint Pi from the
platform origin in B); the papers' symbols are kept in the docstrings.

Three paths share these definitions: :func:`solve` (numpy, one pose, full detail),
:class:`FastIK` (pure Python, one pose, for the control-rate hot path; no numpy call
overhead) and :func:`batch_leg_lengths` / :func:`batch_solve` (many poses, one BLAS call).
"""

from __future__ import annotations

from dataclasses import dataclass
import functools
import math
from typing import TYPE_CHECKING

import numpy as np

from stewart_ros.core.limits import (BASE_JOINT_ANGLE, LimitViolation, MAX_LENGTH, MIN_LENGTH,
                                     PLATFORM_JOINT_ANGLE)
from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple
from stewart_ros.core.shapes import FloatArray, Jacobian, LegLengths, Rotation3, Vector3

if TYPE_CHECKING:       # annotations only: the geometry module validates with this one
    from stewart_ros.core.hexapod.geometry import StewartGeometry


@dataclass(frozen=True)
class IKSolution:
    """
    Inverse kinematics of one pose.

    :ivar lengths: leg lengths, shape (6,), m.
    :ivar directions: unit leg vectors n_i (base to platform, base frame), shape (6, 3).
    :ivar base_joint_angles: angle of each leg from its base joint axis, rad.
    :ivar platform_joint_angles: angle of each leg from its platform joint axis, rad.
    :ivar violations: every violated limit (empty when the pose is reachable).
    :ivar rates: leg rates for the given twist, m/s, or None without a twist.
    """

    lengths: LegLengths
    directions: FloatArray
    base_joint_angles: FloatArray
    platform_joint_angles: FloatArray
    violations: tuple
    rates: FloatArray | None = None

    @property
    def within_limits(self) -> bool:
        """Tell whether no stroke or joint-angle limit is violated."""
        return not self.violations


def leg_vectors(geometry: StewartGeometry, position: Vector3, R: Rotation3) -> FloatArray:
    """Leg vectors ``s_i = p + R a_i - b_i`` in the base frame, shape (6, 3), m."""
    return position + geometry.platform_joints @ R.T - geometry.base_joints


def leg_lengths(geometry: StewartGeometry, position: Vector3, R: Rotation3) -> LegLengths:
    """Leg lengths ``l_i = |p + R a_i - b_i|``, shape (6,), m."""
    return np.linalg.norm(leg_vectors(geometry, position, R), axis=1)


def jacobian(geometry: StewartGeometry, position: Vector3, R: Rotation3) -> Jacobian:
    """Return the 6x6 Jacobian J with ``ldot = J @ (v, w)``; rows ``[n_i, (R a_i) x n_i]``."""
    p_BiPi_B = leg_vectors(geometry, position, R)
    n_B = p_BiPi_B / np.linalg.norm(p_BiPi_B, axis=1)[:, None]
    p_PoPi_B = geometry.platform_joints @ R.T
    return np.hstack((n_B, np.cross(p_PoPi_B, n_B)))


def condition_number(J: Jacobian, length_scale: float) -> float:
    """
    2-norm condition number of J with the rotation columns scaled by ``length_scale`` (m).

    Scaling makes the translational and rotational columns commensurate, so the number
    does not depend on the choice of length unit. ``inf`` at a singularity.
    """
    s = np.linalg.svd(J * np.r_[1.0, 1.0, 1.0, [1.0 / length_scale] * 3], compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0.0 else math.inf


def check_limits(geometry: StewartGeometry, lengths, base_angles, platform_angles) -> tuple:
    """Every violated stroke and joint-angle limit, as :class:`LimitViolation` objects."""
    out = []
    names = geometry.leg_names
    for i in range(6):
        lo, hi = geometry.leg_min_length[i], geometry.leg_max_length[i]
        if lengths[i] < lo:
            out.append(LimitViolation(i, names[i], MIN_LENGTH, float(lengths[i]), float(lo)))
        elif lengths[i] > hi:
            out.append(LimitViolation(i, names[i], MAX_LENGTH, float(lengths[i]), float(hi)))
        if base_angles[i] > geometry.base_joint_max_angle:
            out.append(LimitViolation(i, names[i], BASE_JOINT_ANGLE, float(base_angles[i]),
                                      geometry.base_joint_max_angle))
        if platform_angles[i] > geometry.platform_joint_max_angle:
            out.append(LimitViolation(i, names[i], PLATFORM_JOINT_ANGLE,
                                      float(platform_angles[i]),
                                      geometry.platform_joint_max_angle))
    return tuple(out)


def solve(geometry: StewartGeometry, position: Vector3, R: Rotation3,
          twist=None) -> IKSolution:
    """
    Inverse kinematics of one pose, with joint angles, limit checks and optional rates.

    :param position: platform origin in the base frame, m.
    :param R: rotation matrix R_BP.
    :param twist: optional (v, w) of the platform origin in the base frame, m/s and rad/s.
    """
    position = np.asarray(position, dtype=float)
    p_BiPi_B = leg_vectors(geometry, position, R)
    lengths = np.linalg.norm(p_BiPi_B, axis=1)
    n_B = p_BiPi_B / lengths[:, None]
    base_angles = np.arccos(np.clip(np.einsum('ij,ij->i', n_B, geometry.base_joint_axes),
                                    -1.0, 1.0))
    platform_axes_B = geometry.platform_joint_axes @ R.T
    platform_angles = np.arccos(np.clip(-np.einsum('ij,ij->i', n_B, platform_axes_B),
                                        -1.0, 1.0))
    rates = None
    if twist is not None:
        twist = np.asarray(twist, dtype=float)
        rates = jacobian(geometry, position, R) @ twist
    return IKSolution(lengths, n_B, base_angles, platform_angles,
                      check_limits(geometry, lengths, base_angles, platform_angles), rates)


class FastIK:
    """
    Single-pose inverse kinematics in pure Python for the control-rate hot path.

    Takes a unit quaternion, so that no numpy or scipy call is made; produces the same
    numbers as :func:`solve` (the tests compare them).
    """

    def __init__(self, geometry: StewartGeometry):
        self.geometry = geometry
        self._legs = tuple(
            (tuple(geometry.platform_joints[i].tolist()), tuple(geometry.base_joints[i].tolist()),
             tuple(geometry.base_joint_axes[i].tolist()),
             tuple(geometry.platform_joint_axes[i].tolist()),
             float(geometry.leg_min_length[i]), float(geometry.leg_max_length[i]))
            for i in range(6))
        self._cos_base = math.cos(geometry.base_joint_max_angle)
        self._cos_platform = math.cos(geometry.platform_joint_max_angle)

    def lengths(self, x, y, z, qx, qy, qz, qw) -> list:
        """Compute the length of each leg, m, for a pose given with a unit quaternion."""
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = quaternion_to_matrix_tuple(qx, qy, qz, qw)
        out = []
        for (ax, ay, az), (bx, by, bz), _, _, _, _ in self._legs:
            sx = x + r0 * ax + r1 * ay + r2 * az - bx
            sy = y + r3 * ax + r4 * ay + r5 * az - by
            sz = z + r6 * ax + r7 * ay + r8 * az - bz
            out.append(math.sqrt(sx * sx + sy * sy + sz * sz))
        return out

    def solve(self, x, y, z, qx, qy, qz, qw, twist=None):
        """
        Lengths, rates and limit violations of one pose.

        :param twist: optional (vx, vy, vz, wx, wy, wz) of the platform origin, base frame.
        :returns: ``(lengths, rates or None, violations)``; lengths and rates are lists.
        """
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = quaternion_to_matrix_tuple(qx, qy, qz, qw)
        lengths = []
        rates = None if twist is None else []
        ok = True
        cb, cp = self._cos_base, self._cos_platform
        for (ax, ay, az), (bx, by, bz), (ux, uy, uz), (cx, cy, cz), lo, hi in self._legs:
            rax = r0 * ax + r1 * ay + r2 * az
            ray = r3 * ax + r4 * ay + r5 * az
            raz = r6 * ax + r7 * ay + r8 * az
            sx, sy, sz = x + rax - bx, y + ray - by, z + raz - bz
            length = math.sqrt(sx * sx + sy * sy + sz * sz)
            lengths.append(length)
            if not (lo <= length <= hi):
                ok = False
            elif (sx * ux + sy * uy + sz * uz < cb * length
                  or -(sx * (r0 * cx + r1 * cy + r2 * cz) + sy * (r3 * cx + r4 * cy + r5 * cz)
                       + sz * (r6 * cx + r7 * cy + r8 * cz)) < cp * length):
                ok = False
            if rates is not None:
                vx, vy, vz, wx, wy, wz = twist
                # n . (v + w x Ra)
                px = vx + wy * raz - wz * ray
                py = vy + wz * rax - wx * raz
                pz = vz + wx * ray - wy * rax
                # A zero-length leg has no direction (and violates its stroke anyway).
                rates.append((sx * px + sy * py + sz * pz) / length if length > 0.0
                             else math.nan)
        violations = () if ok else self._violations(x, y, z, qx, qy, qz, qw)
        return lengths, rates, violations

    def _violations(self, x, y, z, qx, qy, qz, qw) -> tuple:
        R = quaternion_to_matrix(np.array([qx, qy, qz, qw]))
        with np.errstate(over='ignore', invalid='ignore'):     # a pose 1e308 m away
            return solve(self.geometry, np.array([x, y, z]), R).violations


class BatchIK:
    """
    Inverse kinematics of many poses at once (quaternions must be unit).

    The leg vector components are linear in the ten quadratic monomials of the quaternion,
    the position and 1, so a chunk of poses becomes one (n, 14) x (14, 18) matrix product;
    squared components are summed per leg by a second product. Chunks keep the temporaries
    in cache.
    """

    def __init__(self, geometry: StewartGeometry, *, chunk: int = 8192):
        self.geometry = geometry
        self.chunk = chunk
        # R_BP in terms of m = (xx, yy, zz, ww, xy, xz, xw, yz, yw, zw), row-major.
        C = np.zeros((9, 10))
        C[0, :4] = C[4, :4] = C[8, :4] = 1.0, 1.0, 1.0, 1.0
        C[0, 1:3] = C[4, [0, 2]] = C[8, :2] = -1.0
        C[1, [4, 9]] = 2.0, -2.0
        C[2, [5, 8]] = 2.0, 2.0
        C[3, [4, 9]] = 2.0, 2.0
        C[5, [7, 6]] = 2.0, -2.0
        C[6, [5, 8]] = 2.0, -2.0
        C[7, [7, 6]] = 2.0, 2.0
        K = np.zeros((14, 18))       # s_flat = [m, p, 1] @ K
        for i in range(6):
            a, b = geometry.platform_joints[i], geometry.base_joints[i]
            for j in range(3):
                K[:10, 3 * i + j] = C[3 * j:3 * j + 3].T @ a
                K[10 + j, 3 * i + j] = 1.0
                K[13, 3 * i + j] = -b[j]
        self._K = K
        self._C = C.T.copy()                                 # (10, 9)
        self._sum = np.kron(np.eye(6), np.ones((3, 1)))     # (18, 6)

    def _features(self, positions, quaternions, out):
        q = quaternions
        np.multiply(q, q, out=out[:, 0:4])
        np.multiply(q[:, 0:1], q[:, 1:4], out=out[:, 4:7])
        np.multiply(q[:, 1:2], q[:, 2:4], out=out[:, 7:9])
        np.multiply(q[:, 2], q[:, 3], out=out[:, 9])
        out[:, 10:13] = positions
        out[:, 13] = 1.0
        return out

    def leg_vectors(self, positions, quaternions) -> FloatArray:
        """Leg vectors of N poses, shape (N, 6, 3), m."""
        positions, quaternions = _as_batch(positions, quaternions)
        n = positions.shape[0]
        F = self._features(positions, quaternions, np.empty((n, 14)))
        return (F @ self._K).reshape(n, 6, 3)

    def rotations(self, quaternions) -> FloatArray:
        """Rotation matrices of N unit quaternions, shape (N, 3, 3) (no scipy call)."""
        q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
        F = self._features(np.zeros((len(q), 3)), q, np.empty((len(q), 14)))
        return (F[:, :10] @ self._C).reshape(-1, 3, 3)

    def lengths(self, positions, quaternions) -> FloatArray:
        """Leg lengths of N poses, shape (N, 6), m."""
        positions, quaternions = _as_batch(positions, quaternions)
        n = positions.shape[0]
        out = np.empty((n, 6))
        F = np.empty((min(n, self.chunk), 14))
        for start in range(0, n, self.chunk):
            stop = min(n, start + self.chunk)
            f = self._features(positions[start:stop], quaternions[start:stop],
                               F[:stop - start])
            s = f @ self._K
            s *= s
            np.sqrt(s @ self._sum, out=out[start:stop])
        return out


def _as_batch(positions, quaternions):
    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    quaternions = np.asarray(quaternions, dtype=float).reshape(-1, 4)
    if positions.shape[0] != quaternions.shape[0]:
        raise ValueError(f'{positions.shape[0]} positions but {quaternions.shape[0]} '
                         'quaternions')
    return positions, quaternions


@functools.lru_cache(maxsize=32)
def batch_ik(geometry: StewartGeometry) -> BatchIK:
    """Return the (cached) :class:`BatchIK` of a geometry; geometries are immutable."""
    return BatchIK(geometry)


def batch_leg_lengths(geometry: StewartGeometry, positions, quaternions) -> FloatArray:
    """Leg lengths for N poses, shape (N, 6), m; quaternions (N, 4) x, y, z, w, unit."""
    return batch_ik(geometry).lengths(positions, quaternions)


def batch_solve(geometry: StewartGeometry, positions, quaternions):
    """
    Lengths and reachability of N poses (unit quaternions).

    :returns: ``(lengths (N, 6), within (N,) bool)``; ``within`` is False where any stroke
        or joint-angle limit is violated (use :func:`solve` on a pose to learn which).
    """
    positions, quaternions = _as_batch(positions, quaternions)
    batch = batch_ik(geometry)
    s = batch.leg_vectors(positions, quaternions)
    lengths = np.sqrt(np.einsum('nij,nij->ni', s, s))
    within = np.all((lengths >= geometry.leg_min_length)
                    & (lengths <= geometry.leg_max_length), axis=1)
    cos_b = np.einsum('nij,ij->ni', s, geometry.base_joint_axes) / lengths
    axes_p = np.einsum('njk,ik->nij', batch.rotations(quaternions),
                       geometry.platform_joint_axes)
    cos_p = -np.einsum('nij,nij->ni', s, axes_p) / lengths
    within &= np.all(cos_b >= math.cos(geometry.base_joint_max_angle), axis=1)
    within &= np.all(cos_p >= math.cos(geometry.platform_joint_max_angle), axis=1)
    return lengths, within
