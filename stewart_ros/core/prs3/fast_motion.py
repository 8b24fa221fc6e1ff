# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
One sample of 3-PRS motion to second order, in pure Python, for the command cycle.

From ``(z, psi, theta)`` and their first and second derivatives: the full platform pose
(parasitic motion included), the twist and acceleration of the platform origin in B, and
the slider positions, rates and accelerations. The formulas are those of
:func:`stewart_ros.core.prs3.motion.platform_motion` (which the tests compare), on floats:
``R_ddot = ([w_dot]x + [w]x^2) R`` gives the parasitic acceleration, and each limb's
``d_dot = u . v_B / (u . d0)``, ``d_ddot = (u . a_B + l phi_dot^2) / (u . d0)``.
"""

import functools
import math

from stewart_ros.core.prs3.fast import fast_kinematics
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS
from stewart_ros.core.prs3.orientation import yaw_partials


class Prs3FastMotion:
    """
    Second-order kinematics of one 3-PRS sample.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    """

    def __init__(self, geometry):
        self.geometry = geometry
        self._pose = fast_kinematics(geometry).pose
        self._b = geometry.platform_radius
        self._l = geometry.leg_length
        s_a, c_a = math.sin(geometry.rail_angle), math.cos(geometry.rail_angle)
        self._legs = tuple(
            (tuple(geometry.rail_points[i].tolist()), tuple(geometry.rail_directions[i].tolist()),
             (s_a * float(geometry.radial[i][0]), s_a * float(geometry.radial[i][1]), c_a))
            for i in range(3))

    def evaluate(self, x, x_dot, x_ddot, roots=DEFAULT_ROOTS):
        """
        Pose, twist, acceleration and slider motion of one sample.

        :param x: ``(z, psi, theta)``, m and rad.
        :param x_dot: their rates.
        :param x_ddot: their second derivatives.
        :returns: ``(position, quaternion, twist, acceleration, sliders, rates,
            accelerations)`` as tuples (m; x, y, z, w; (v, w) of the origin in B; its
            derivative; m; m/s; m/s^2), or None when a leg cannot reach or the tilts are a
            half turn (``cos psi + cos theta = sin psi sin theta = 0``: the platform turned
            over, where the parasitic yaw has no derivative).
        """
        z, psi, theta = x
        zd, pd, td = x_dot
        zdd, pdd, tdd = x_ddot
        position, quaternion, R, phi, sliders, _, joints = self._pose(z, psi, theta, roots)
        if not all(math.isfinite(d) for d in sliders):
            return None
        sp, cp, st, ct = math.sin(psi), math.cos(psi), math.sin(theta), math.cos(theta)
        if sp * st == 0.0 and cp + ct == 0.0:
            return None
        (f_p, f_t), (f_pp, f_pt, f_tt) = yaw_partials(sp, cp, st, ct)
        fd = f_p * pd + f_t * td
        fdd = f_pp * pd * pd + 2.0 * f_pt * pd * td + f_tt * td * td + f_p * pdd + f_t * tdd
        w = (pd * ct + fd * st * cp, td - fd * sp, -pd * st + fd * ct * cp)
        dw = (pdd * ct - pd * td * st + fdd * st * cp + fd * (td * ct * cp - pd * st * sp),
              tdd - fdd * sp - fd * pd * cp,
              -pdd * st - pd * td * ct + fdd * ct * cp - fd * (td * st * cp + pd * ct * sp))
        (r00, r01, _), (r10, r11, _), (r20, r21, _) = R
        wx, wy, wz = w
        b = self._b
        v = (0.5 * b * ((-wz * r10 + wy * r20) - (wz * r01 - wx * r21)),
             -b * (wz * r00 - wx * r20), zd)
        # M = [w_dot]x + w w^T - |w|^2 I; R_ddot = M R (entries 00, 11, 10 needed).
        ax, ay, az = dw
        ww = wx * wx + wy * wy + wz * wz
        m0 = (wx * wx - ww, -az + wx * wy, ay + wx * wz)
        m1 = (az + wy * wx, wy * wy - ww, -ax + wy * wz)
        rdd00 = m0[0] * r00 + m0[1] * r10 + m0[2] * r20
        rdd11 = m1[0] * r01 + m1[1] * r11 + m1[2] * r21
        rdd10 = m1[0] * r00 + m1[1] * r10 + m1[2] * r20
        a = (0.5 * b * (rdd00 - rdd11), -b * rdd10, zdd)
        leg = self._l
        rates, accelerations = [], []
        for ((px, py, pz), ((cx, cy, _), (dx, dy, dz), (nx, ny, nz)), d) in zip(
                joints, self._legs, sliders):
            rx, ry, rz = px - position[0], py - position[1], pz - position[2]
            ux, uy, uz = (px - cx - d * dx) / leg, (py - cy - d * dy) / leg, (pz - d * dz) / leg
            ud0 = ux * dx + uy * dy + uz * dz
            qx, qy, qz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx   # w x r
            vjx, vjy, vjz = v[0] + qx, v[1] + qy, v[2] + qz
            ajx = a[0] + ay * rz - az * ry + wy * qz - wz * qy
            ajy = a[1] + az * rx - ax * rz + wz * qx - wx * qz
            ajz = a[2] + ax * ry - ay * rx + wx * qy - wy * qx
            phi_dot = (nx * vjx + ny * vjy + nz * vjz) / (leg * ud0)
            rates.append((ux * vjx + uy * vjy + uz * vjz) / ud0)
            accelerations.append((ux * ajx + uy * ajy + uz * ajz + leg * phi_dot * phi_dot)
                                 / ud0)
        return (position, quaternion, v + w, a + dw, sliders, tuple(rates),
                tuple(accelerations))


@functools.lru_cache(maxsize=16)
def fast_motion(geometry) -> Prs3FastMotion:
    """Return the (cached) :class:`Prs3FastMotion` of a geometry."""
    return Prs3FastMotion(geometry)
