# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Rigid-body helpers shared by every mechanism: cross products, Euler's equation, wrenches."""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple
from stewart_ros.core.shapes import FloatArray


def skew(v: FloatArray) -> FloatArray:
    """Cross-product matrices ``[v]`` with ``[v] @ u = v x u``; shape (..., 3) -> (..., 3, 3)."""
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product over the last axis with broadcasting; cheaper than np.cross when small."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def euler_torque(R, inertia, omega, omega_dot) -> tuple:
    """
    Torque ``I w_dot + w x I w`` of a rigid body, in B, for an inertia given in body axes.

    Pure Python on floats (the single-sample hot paths): ``R`` and ``inertia`` as nine
    row-major entries (R_BP; I about the point of interest, in P axes), ``omega`` and
    ``omega_dot`` in B. The rates go to P axes, Euler's equation is formed there and the
    torque comes back to B.
    """
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
    wx, wy, wz = omega
    bx, by, bz = omega_dot
    i0, i1, i2, i3, i4, i5, i6, i7, i8 = inertia
    ox, oy, oz = r0 * wx + r3 * wy + r6 * wz, r1 * wx + r4 * wy + r7 * wz, \
        r2 * wx + r5 * wy + r8 * wz
    ex, ey, ez = r0 * bx + r3 * by + r6 * bz, r1 * bx + r4 * by + r7 * bz, \
        r2 * bx + r5 * by + r8 * bz
    hx, hy, hz = i0 * ox + i1 * oy + i2 * oz, i3 * ox + i4 * oy + i5 * oz, \
        i6 * ox + i7 * oy + i8 * oz
    tx = i0 * ex + i1 * ey + i2 * ez + oy * hz - oz * hy
    ty = i3 * ex + i4 * ey + i5 * ez + oz * hx - ox * hz
    tz = i6 * ex + i7 * ey + i8 * ez + ox * hy - oy * hx
    return (r0 * tx + r1 * ty + r2 * tz, r3 * tx + r4 * ty + r5 * tz,
            r6 * tx + r7 * ty + r8 * tz)


@dataclass(frozen=True)
class Wrench:
    """
    An external wrench on the platform at the tool point, expressed in B or in P.

    :ivar values: force and moment ``(fx, fy, fz, mx, my, mz)``, N and N m.
    :ivar in_platform: True when expressed in the platform frame P (it turns with the
        platform), False in the base frame B.
    """

    values: tuple
    in_platform: bool = False

    def in_base(self, quaternion) -> tuple:
        """
        Return the wrench in B, 6 floats, for the platform at a unit quaternion (x, y, z, w).

        Pure Python (the one-sample path): ``(R_BP F, R_BP M)`` in P, as given in B.
        """
        if not self.in_platform:
            return self.values
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = quaternion_to_matrix_tuple(*quaternion)
        fx, fy, fz, mx, my, mz = self.values
        return (r0 * fx + r1 * fy + r2 * fz, r3 * fx + r4 * fy + r5 * fz,
                r6 * fx + r7 * fy + r8 * fz, r0 * mx + r1 * my + r2 * mz,
                r3 * mx + r4 * my + r5 * mz, r6 * mx + r7 * my + r8 * mz)

    def in_base_batch(self, quaternions) -> FloatArray:
        """Return the wrench in B for N unit quaternions (N, 4): shape (N, 6)."""
        values = np.asarray(self.values, dtype=float)
        if not self.in_platform:
            return np.tile(values, (len(quaternions), 1))
        R = quaternion_to_matrix(quaternions)
        return np.concatenate((R @ values[:3], R @ values[3:]), axis=1)
