# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
3-PRS motion to second order from ``(z, psi, theta)`` and its derivatives, for moves.

The full platform pose (parasitic motion included), the twist and acceleration of the
platform origin in B, and the slider positions, rates and accelerations. The formulas are
those of :func:`stewart_ros.core.prs3.motion.platform_motion` (which the tests compare):
``R_ddot = ([w_dot]x + [w]x^2) R`` gives the parasitic acceleration, and each limb
``d = L.d0 - sqrt((L.d0)^2 - |L|^2 + l^2)`` (the default root, legs inclined inward),
``d_dot = u . v_B / (u . d0)``, ``d_ddot = (u . a_B + l phi_dot^2) / (u . d0)``.

They use arithmetic and the functions passed in only, so one formula serves one sample in
pure Python (:meth:`Prs3FastMotion.evaluate`, the command cycle) and N samples with numpy
(:meth:`Prs3FastMotion.evaluate_arrays`, the pre-check of a move), where the general
:func:`~stewart_ros.core.prs3.motion.platform_motion` with its (N, 3, 3) arrays costs
several times more.
"""

import functools
import math

import numpy as np

from stewart_ros.core.pose import matrix_to_quaternion, matrix_to_quaternion_tuple
from stewart_ros.core.prs3.orientation import yaw_partials


def _sqrt_or_nan(v: float) -> float:
    return math.sqrt(v) if v >= 0.0 else math.nan


_MATH = (math.sin, math.cos, math.atan2, _sqrt_or_nan)
_NUMPY = (np.sin, np.cos, np.arctan2, np.sqrt)


class Prs3FastMotion:
    """
    Second-order kinematics of 3-PRS samples.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    """

    def __init__(self, geometry):
        self.geometry = geometry
        self._b = geometry.platform_radius
        self._l = geometry.leg_length
        s_a, c_a = math.sin(geometry.rail_angle), math.cos(geometry.rail_angle)
        self._legs = tuple(
            (tuple(geometry.radial[i].tolist()), tuple(geometry.rail_points[i].tolist()),
             tuple(geometry.rail_directions[i].tolist()),
             (s_a * float(geometry.radial[i][0]), s_a * float(geometry.radial[i][1]), c_a))
            for i in range(3))

    def evaluate(self, x, x_dot, x_ddot):
        """
        Pose, twist, acceleration and slider motion of one sample (floats).

        :param x: ``(z, psi, theta)``, m and rad.
        :param x_dot: their rates.
        :param x_ddot: their second derivatives.
        :returns: ``(position, quaternion, twist, acceleration, sliders, rates,
            accelerations)`` as tuples (m; x, y, z, w with w >= 0; (v, w) of the origin in
            B; its derivative; m; m/s; m/s^2), or None when a leg cannot reach or the tilts
            are a half turn (``cos psi + cos theta = sin psi sin theta = 0``: the platform
            turned over, where the parasitic yaw has no derivative).
        """
        sp, st = math.sin(x[1]), math.sin(x[2])
        if sp * st == 0.0 and math.cos(x[1]) + math.cos(x[2]) == 0.0:
            return None
        try:
            position, R, twist, acc, sliders, rates, accelerations = self._motion(
                x, x_dot, x_ddot, _MATH)
        except ZeroDivisionError:           # a leg square to its rail: singular
            return None
        if not all(math.isfinite(d) for d in sliders):
            return None
        t = 1.0 + R[0] + R[4] + R[8]
        if t >= 0.25:
            w4 = 2.0 * math.sqrt(t)                         # 4 q_w
            q = ((R[7] - R[5]) / w4, (R[2] - R[6]) / w4, (R[3] - R[1]) / w4, 0.25 * w4)
        else:                       # far from a plain tilt: Shepperd's method
            q = matrix_to_quaternion_tuple((R[0:3], R[3:6], R[6:9]))
        return position, q, twist, acc, sliders, rates, accelerations

    def evaluate_arrays(self, x, x_dot, x_ddot) -> tuple:
        """
        :meth:`evaluate` of N samples: components are arrays of shape (N,).

        :returns: the tuple of :meth:`evaluate`, each entry a tuple of arrays, and a bool
            array of the samples computed without a special case: not a leg that cannot
            reach (NaN sliders) or a singular sample (non-finite values). The pre-check
            asks :meth:`evaluate` about the others.
        """
        with np.errstate(invalid='ignore', divide='ignore', over='ignore'):
            position, R, twist, acc, sliders, rates, accelerations = self._motion(
                x, x_dot, x_ddot, _NUMPY)
            t = 1.0 + R[0] + R[4] + R[8]
            w4 = 2.0 * np.sqrt(t)
            q = ((R[7] - R[5]) / w4, (R[2] - R[6]) / w4, (R[3] - R[1]) / w4, 0.25 * w4)
        far = np.flatnonzero(~(t >= 0.25))          # far from a plain tilt: Shepperd's
        if far.size:
            matrices = np.stack([np.asarray(r, dtype=float)[far] for r in R], axis=-1)
            exact = matrix_to_quaternion(matrices.reshape(-1, 3, 3))
            q = tuple(np.array(c, dtype=float) for c in q)
            for i in range(4):
                q[i][far] = exact[:, i]
        regular = np.ones(len(np.atleast_1d(t)), dtype=bool)
        for values in (twist, acc, sliders, rates, accelerations):
            for v in values:
                regular &= np.isfinite(v)
        return (position, q, twist, acc, sliders, rates, accelerations), regular

    def _motion(self, x, x_dot, x_ddot, ops) -> tuple:
        sin, cos, atan2, sqrt = ops
        z, psi, theta = x
        zd, pd, td = x_dot
        zdd, pdd, tdd = x_ddot
        sp, cp, st, ct = sin(psi), cos(psi), sin(theta), cos(theta)
        phi = atan2(sp * st, cp + ct)
        sf, cf = sin(phi), cos(phi)
        r00, r01, r02 = ct * cf + sp * st * sf, -ct * sf + sp * st * cf, cp * st
        r10, r11, r12 = cp * sf, cp * cf, -sp
        r20, r21, r22 = -st * cf + ct * sp * sf, st * sf + ct * sp * cf, cp * ct
        b = self._b
        position = (0.5 * b * (r00 - r11), -b * r10, z)
        (f_p, f_t), (f_pp, f_pt, f_tt) = yaw_partials(sp, cp, st, ct)
        fd = f_p * pd + f_t * td
        fdd = f_pp * pd * pd + 2.0 * f_pt * pd * td + f_tt * td * td + f_p * pdd + f_t * tdd
        wx, wy, wz = pd * ct + fd * st * cp, td - fd * sp, -pd * st + fd * ct * cp
        ax = pdd * ct - pd * td * st + fdd * st * cp + fd * (td * ct * cp - pd * st * sp)
        ay = tdd - fdd * sp - fd * pd * cp
        az = -pdd * st - pd * td * ct + fdd * ct * cp - fd * (td * st * cp + pd * ct * sp)
        v = (0.5 * b * ((-wz * r10 + wy * r20) - (wz * r01 - wx * r21)),
             -b * (wz * r00 - wx * r20), zd)
        # M = [w_dot]x + w w^T - |w|^2 I; R_ddot = M R (entries 00, 11, 10 needed).
        ww = wx * wx + wy * wy + wz * wz
        m00, m01, m02 = wx * wx - ww, -az + wx * wy, ay + wx * wz
        m10, m11, m12 = az + wy * wx, wy * wy - ww, -ax + wy * wz
        a = (0.5 * b * ((m00 * r00 + m01 * r10 + m02 * r20) - (m10 * r01 + m11 * r11 + m12 * r21)),
             -b * (m10 * r00 + m11 * r10 + m12 * r20), zdd)
        leg = self._l
        sliders, rates, accelerations = [], [], []
        for (ex, ey, _), (cx, cy, _), (dx, dy, dz), (nx, ny, nz) in self._legs:
            rx = b * (r00 * ex + r01 * ey)                 # R b e_i
            ry = b * (r10 * ex + r11 * ey)
            rz = b * (r20 * ex + r21 * ey)
            lx, ly, lz = position[0] + rx - cx, position[1] + ry - cy, z + rz
            ld = lx * dx + ly * dy + lz * dz
            d = ld - sqrt(ld * ld - (lx * lx + ly * ly + lz * lz) + leg * leg)
            ux, uy, uz = (lx - d * dx) / leg, (ly - d * dy) / leg, (lz - d * dz) / leg
            ud0 = ux * dx + uy * dy + uz * dz
            qx, qy, qz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx   # w x r
            vjx, vjy, vjz = v[0] + qx, v[1] + qy, v[2] + qz
            ajx = a[0] + ay * rz - az * ry + wy * qz - wz * qy
            ajy = a[1] + az * rx - ax * rz + wz * qx - wx * qz
            ajz = a[2] + ax * ry - ay * rx + wx * qy - wy * qx
            phi_dot = (nx * vjx + ny * vjy + nz * vjz) / (leg * ud0)
            sliders.append(d)
            rates.append((ux * vjx + uy * vjy + uz * vjz) / ud0)
            accelerations.append((ux * ajx + uy * ajy + uz * ajz + leg * phi_dot * phi_dot)
                                 / ud0)
        return (position, (r00, r01, r02, r10, r11, r12, r20, r21, r22), v + (wx, wy, wz),
                a + (ax, ay, az), tuple(sliders), tuple(rates), tuple(accelerations))


@functools.lru_cache(maxsize=16)
def fast_motion(geometry) -> Prs3FastMotion:
    """Return the (cached) :class:`Prs3FastMotion` of a geometry."""
    return Prs3FastMotion(geometry)
