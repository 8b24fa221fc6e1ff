# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Per-sample leg forces in pure Python, for the control-rate hot path.

One sample through numpy costs a few hundred microseconds of call overhead (each small
array operation costs about a microsecond, a batched 6x6 solve about 13 us), more than
the arithmetic. This module evaluates the same closed forms as the vectorised paths of
:mod:`.lagrange` and :mod:`.energy_balance` on Python
floats and hands the 6x6 system ``J^T f = tau`` to LAPACK's ``dgesv`` directly (about 7 us
against 13 us for ``numpy.linalg.solve``); the tests compare the two paths.
"""

import math

import numpy as np
from scipy.linalg import lapack

from stewart_ros.core.hexapod.dynamics.legs import LegForces
from stewart_ros.core.rigid_body import euler_torque
from stewart_ros.core.trajectory import DynamicsError


def _floats(value, n: int):
    return None if value is None else np.asarray(value, dtype=float).reshape(n).tolist()


class FastForces:
    """
    Pure-Python leg forces of one sample for a fixed mechanism.

    :param geometry: the hexapod.
    :param mass: its mass properties.
    :param legs: include the leg masses (the massive-leg model); False evaluates the
        rigid-platform, massless-rod balance.
    """

    def __init__(self, geometry, mass, *, legs: bool = True):
        half = [0.5 * x for x in mass.leg_cylinder_length.tolist()]
        mbar = mass.leg_cylinder_mass.tolist() if legs else [0.0] * 6
        m = mass.leg_rod_mass.tolist() if legs else [0.0] * 6
        eta = mass.leg_rod_length.tolist()
        self._legs = tuple(
            (tuple(geometry.platform_joints[i].tolist()), tuple(geometry.base_joints[i].tolist()),
             m[i], eta[i], m[i] * eta[i] ** 2 / 3.0 + 4.0 / 3.0 * mbar[i] * half[i] ** 2,
             mbar[i] * half[i] - 0.5 * m[i] * eta[i])
            for i in range(6))
        self._heavy = legs and any(x > 0.0 for x in m + mbar)
        self._mass = float(mass.platform_mass)
        self._com = tuple(mass.platform_com.tolist())
        self._inertia = tuple(mass.platform_inertia.reshape(-1).tolist())
        self._tool = tuple(mass.tool_point.tolist())
        self._g = tuple(mass.gravity.tolist())
        # Stroke and joint-angle limits of each leg, for :meth:`sample`.
        self._limits = tuple(
            (tuple(geometry.base_joint_axes[i].tolist()),
             tuple(geometry.platform_joint_axes[i].tolist()),
             float(geometry.leg_min_length[i]), float(geometry.leg_max_length[i]))
            for i in range(6))
        self._cos_base = math.cos(geometry.base_joint_max_angle)
        self._cos_platform = math.cos(geometry.platform_joint_max_angle)

    def __call__(self, position, R, twist, acceleration, wrench):
        """
        Leg forces (array), lengths, rates and accelerations (lists) of one sample.

        :param position: (x, y, z) of the origin in B, m.
        :param R: the nine entries of R_BP, row-major.
        :param twist: (vx, vy, vz, wx, wy, wz), or None for rest.
        :param acceleration: (ax, ay, az, dwx, dwy, dwz), or None for zero.
        :param wrench: external (Fx, Fy, Fz, Mx, My, Mz) at the tool point in B, or None.
        """
        return self._evaluate(position, R, twist, acceleration, wrench, False)

    def sample(self, position, R, twist, acceleration, wrench):
        """
        Like calling the instance, but inside the limits only.

        The stroke and joint-angle limits are checked in the same pass as the legs'
        kinematics, as :func:`stewart_ros.core.hexapod.ik.batch_solve` does (cosines of the joint
        angles against the cosines of the cone half-angles; a zero-length leg is outside).

        :returns: ``(forces, lengths, rates, accelerations)``, forces an array; when a leg
            is outside a limit ``(None, lengths, None, None)`` (nothing else computed).
        """
        return self._evaluate(position, R, twist, acceleration, wrench, True)

    def _evaluate(self, position, R, twist, acceleration, wrench, limits):
        px, py, pz = position
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
        vx, vy, vz, wx, wy, wz = twist if twist is not None else (0.0,) * 6
        ax_, ay_, az_, bx_, by_, bz_ = acceleration if acceleration is not None else (0.0,) * 6
        gx, gy, gz = self._g
        # K = [wdot] + [w]^2 gives wdot x r + w x (w x r) = K r.
        k0, k1, k2 = -wy * wy - wz * wz, wx * wy - bz_, wx * wz + by_
        k3, k4, k5 = wx * wy + bz_, -wx * wx - wz * wz, wy * wz - bx_
        k6, k7, k8 = wx * wz - by_, wy * wz + bx_, -wx * wx - wy * wy
        fx = fy = fz = mx = my = mz = 0.0
        cols, lengths, rates, accs = [], [], [], []
        heavy = self._heavy
        within = True
        cos_base, cos_platform = self._cos_base, self._cos_platform
        for ((ax, ay, az), (bx, by, bz), m, eta, inertia_0, kappa), limit in zip(
                self._legs, self._limits):
            rx = r0 * ax + r1 * ay + r2 * az
            ry = r3 * ax + r4 * ay + r5 * az
            rz = r6 * ax + r7 * ay + r8 * az
            sx, sy, sz = px + rx - bx, py + ry - by, pz + rz - bz
            length = math.sqrt(sx * sx + sy * sy + sz * sz)
            if limits:
                (ux, uy, uz), (cx, cy, cz), lo, hi = limit
                if not (lo <= length <= hi and length > 0.0
                        and (sx * ux + sy * uy + sz * uz) / length >= cos_base
                        and -(sx * (r0 * cx + r1 * cy + r2 * cz)
                              + sy * (r3 * cx + r4 * cy + r5 * cz)
                              + sz * (r6 * cx + r7 * cy + r8 * cz)) / length >= cos_platform):
                    within = False
                if not within:
                    lengths.append(length)
                    continue
            inv = 1.0 / length
            nx, ny, nz = sx * inv, sy * inv, sz * inv
            qx = vx + wy * rz - wz * ry
            qy = vy + wz * rx - wx * rz
            qz = vz + wx * ry - wy * rx
            ux = ax_ + k0 * rx + k1 * ry + k2 * rz
            uy = ay_ + k3 * rx + k4 * ry + k5 * rz
            uz = az_ + k6 * rx + k7 * ry + k8 * rz
            ldot = nx * qx + ny * qy + nz * qz
            perp2 = qx * qx + qy * qy + qz * qz - ldot * ldot
            nu = nx * ux + ny * uy + nz * uz
            lengths.append(length)
            rates.append(ldot)
            accs.append(nu + perp2 * inv)
            cols.append((nx, ny, nz, ry * nz - rz * ny, rz * nx - rx * nz, rx * ny - ry * nx))
            if heavy:
                mu = (m * length * (length - eta) + inertia_0) * inv * inv
                dmu = (m * (2.0 * length - eta) - 2.0 * mu * length) * inv * inv
                s = ((m - mu) * nu + ((m - mu) * inv - 0.5 * dmu) * perp2
                     + kappa * (nx * gx + ny * gy + nz * gz) * inv - dmu * ldot * ldot)
                c1, c2 = dmu * ldot, -kappa * inv - m
                hx = mu * ux + c1 * qx + c2 * gx + s * nx
                hy = mu * uy + c1 * qy + c2 * gy + s * ny
                hz = mu * uz + c1 * qz + c2 * gz + s * nz
                fx += hx
                fy += hy
                fz += hz
                mx += ry * hz - rz * hy
                my += rz * hx - rx * hz
                mz += rx * hy - ry * hx
        if not within:
            return None, lengths, None, None
        # Platform, Newton-Euler about the origin.
        big_m = self._mass
        cx, cy, cz = self._com
        rcx = r0 * cx + r1 * cy + r2 * cz
        rcy = r3 * cx + r4 * cy + r5 * cz
        rcz = r6 * cx + r7 * cy + r8 * cz
        Fx = big_m * (ax_ + k0 * rcx + k1 * rcy + k2 * rcz - gx)
        Fy = big_m * (ay_ + k3 * rcx + k4 * rcy + k5 * rcz - gy)
        Fz = big_m * (az_ + k6 * rcx + k7 * rcy + k8 * rcz - gz)
        tx, ty, tz = euler_torque(R, self._inertia, (wx, wy, wz), (bx_, by_, bz_))
        mx += tx + rcy * Fz - rcz * Fy
        my += ty + rcz * Fx - rcx * Fz
        mz += tz + rcx * Fy - rcy * Fx
        fx += Fx
        fy += Fy
        fz += Fz
        if wrench is not None:
            ex_, ey_, ez_, emx, emy, emz = wrench
            tx_, ty_, tz_ = self._tool
            rnx = r0 * tx_ + r1 * ty_ + r2 * tz_
            rny = r3 * tx_ + r4 * ty_ + r5 * tz_
            rnz = r6 * tx_ + r7 * ty_ + r8 * tz_
            fx -= ex_
            fy -= ey_
            fz -= ez_
            mx -= rny * ez_ - rnz * ey_ + emx
            my -= rnz * ex_ - rnx * ez_ + emy
            mz -= rnx * ey_ - rny * ex_ + emz
        # np.array(cols) is J in C order, so its transpose is J^T in Fortran order: no copy.
        _, _, f, info = lapack.dgesv(np.array(cols).T, np.array((fx, fy, fz, mx, my, mz)))
        if info != 0:
            raise DynamicsError('the Jacobian is singular: leg forces are not determined')
        return f, lengths, rates, accs

    def leg_forces(self, position, R, twist=None, acceleration=None, wrench=None) -> LegForces:
        """
        Leg forces of one sample from array-likes, as a :class:`LegForces` of shape (6,).

        :param position: origin in B, 3 values, m.
        :param R: R_BP, 3x3 (or 9 values row-major).
        :param twist: 6 values or None; :param acceleration: 6 values or None.
        :param wrench: 6 values or None.
        """
        f, lengths, rates, accs = self(_floats(position, 3), _floats(R, 9), _floats(twist, 6),
                                       _floats(acceleration, 6), _floats(wrench, 6))
        return LegForces(f, np.array(lengths), np.array(rates), np.array(accs))
