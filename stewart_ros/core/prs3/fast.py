# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Single-sample 3-PRS inverse kinematics and Jacobian in pure Python, for control-rate loops.

The same formulas as :mod:`stewart_ros.core.prs3.motion` (which the tests compare), written
with :mod:`math` on floats: a numpy call costs more than the whole evaluation here. Used by
the Newton forward kinematics.
"""

import functools
import math

from stewart_ros.core.pose import matrix_to_quaternion_tuple

from stewart_ros.core.prs3.motion import DEFAULT_ROOTS


def solve3(J, f):
    """Solve the 3x3 system ``J s = f`` by Cramer's rule; None when singular."""
    (a, b, c), (d, e, g), (h, i, k) = J
    c0, c1, c2 = e * k - g * i, g * h - d * k, d * i - e * h
    det = a * c0 + b * c1 + c * c2
    if det == 0.0 or not math.isfinite(det):
        return None
    f0, f1, f2 = f
    return ((f0 * c0 + f1 * (c * i - b * k) + f2 * (b * g - c * e)) / det,
            (f0 * c1 + f1 * (a * k - c * h) + f2 * (c * d - a * g)) / det,
            (f0 * c2 + f1 * (b * h - a * i) + f2 * (a * e - b * d)) / det)


@functools.lru_cache(maxsize=16)
def fast_kinematics(geometry) -> 'Prs3FastKinematics':
    """Return the (cached) :class:`Prs3FastKinematics` of a geometry."""
    return Prs3FastKinematics(geometry)


class Prs3FastKinematics:
    """
    Slider positions and constrained Jacobian of one ``(z, psi, theta)``, in pure Python.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    """

    def __init__(self, geometry):
        self.geometry = geometry
        self._b = geometry.platform_radius
        self._l2 = geometry.leg_length ** 2
        self._legs = tuple(
            (tuple(geometry.radial[i].tolist()), tuple(geometry.rail_points[i].tolist()),
             tuple(geometry.rail_directions[i].tolist())) for i in range(3))

    def evaluate(self, z, psi, theta, roots=DEFAULT_ROOTS, jacobian: bool = True):
        """
        Compute the sliders (and the Jacobian rows) of one sample.

        :returns: ``(sliders, rows)`` with three slider positions (m) and three Jacobian
            rows (columns z, psi, theta; None unless ``jacobian``), or None when a leg
            cannot reach.
        """
        b = self._b
        sp, cp, st, ct = math.sin(psi), math.cos(psi), math.sin(theta), math.cos(theta)
        n, d = sp * st, cp + ct
        phi = math.atan2(n, d)
        sf, cf = math.sin(phi), math.cos(phi)
        r00, r01 = ct * cf + sp * st * sf, -ct * sf + sp * st * cf
        r10, r11 = cp * sf, cp * cf
        r20, r21 = -st * cf + ct * sp * sf, st * sf + ct * sp * cf
        px, py = 0.5 * b * (r00 - r11), -b * r10
        if jacobian:
            s = n * n + d * d
            if s > 0.0:
                f_p = (cp * st * d + n * sp) / s
                f_t = (sp * ct * d + n * st) / s
            else:       # turned over, (psi, theta) = (pi, 0) or (0, pi): the yaw is 0 / 0
                f_p = f_t = math.nan
            # Angular velocity per unit psi_dot and theta_dot (E columns with the yaw rate).
            e2 = (st * cp, -sp, ct * cp)
            w_cols = ((ct + e2[0] * f_p, e2[1] * f_p, -st + e2[2] * f_p),
                      (e2[0] * f_t, 1.0 + e2[1] * f_t, e2[2] * f_t))
            v_cols = []
            for wx, wy, wz in w_cols:
                rxx = -wz * r10 + wy * r20
                ryy = wz * r01 - wx * r21
                v_cols.append((0.5 * b * (rxx - ryy), -b * (wz * r00 - wx * r20)))
        sliders, rows = [], [] if jacobian else None
        for ((ex, ey, _), (ax, ay, _), (dx, dy, dz)), root in zip(self._legs, roots):
            rx = b * (r00 * ex + r01 * ey)
            ry = b * (r10 * ex + r11 * ey)
            rz = b * (r20 * ex + r21 * ey)
            lx, ly, lz = px + rx - ax, py + ry - ay, z + rz
            ld = lx * dx + ly * dy + lz * dz
            disc = ld * ld - (lx * lx + ly * ly + lz * lz) + self._l2
            if not disc >= 0.0:
                return None
            di = ld + root * math.sqrt(disc)
            sliders.append(di)
            if jacobian:
                ux, uy, uz = lx - di * dx, ly - di * dy, lz - di * dz
                ud0 = ux * dx + uy * dy + uz * dz
                row = [uz / ud0]
                for (wx, wy, wz), (vx, vy) in zip(w_cols, v_cols):
                    bx = vx + wy * rz - wz * ry
                    by = vy + wz * rx - wx * rz
                    bz = wx * ry - wy * rx
                    row.append((ux * bx + uy * by + uz * bz) / ud0)
                rows.append(row)
        return sliders, rows

    def pose(self, z, psi, theta, roots=DEFAULT_ROOTS):
        """
        Compute the full pose, sliders and leg angles of one sample.

        :returns: ``(position, quaternion, R, yaw, sliders, leg_angles, joints)`` as tuples
            (m; x, y, z, w with w >= 0; three rows; rad; m; rad; three joint points, m);
            the slider and angle of a leg that cannot reach are NaN.
        """
        b = self._b
        z = float(z)        # Python floats: a height of 1e308 overflows to inf, no warning
        sp, cp, st, ct = math.sin(psi), math.cos(psi), math.sin(theta), math.cos(theta)
        phi = math.atan2(sp * st, cp + ct)
        sf, cf = math.sin(phi), math.cos(phi)
        r00, r01, r02 = ct * cf + sp * st * sf, -ct * sf + sp * st * cf, cp * st
        r10, r11, r12 = cp * sf, cp * cf, -sp
        r20, r21, r22 = -st * cf + ct * sp * sf, st * sf + ct * sp * cf, cp * ct
        position = (0.5 * b * (r00 - r11), -b * r10, z)
        # Directly from w while the rotation is far from a half turn, else Shepperd's method
        # (a platform turned over, which the limits then refuse).
        t = 1.0 + r00 + r11 + r22
        if t >= 0.25:
            w = 0.5 * math.sqrt(t)
            quaternion = ((r21 - r12) / (4.0 * w), (r02 - r20) / (4.0 * w),
                          (r10 - r01) / (4.0 * w), w)
        else:
            quaternion = matrix_to_quaternion_tuple(((r00, r01, r02), (r10, r11, r12),
                                                     (r20, r21, r22)))
        sliders, angles, joints = [], [], []
        for ((ex, ey, _), (ax, ay, _), (dx, dy, dz)), root in zip(self._legs, roots):
            bx = position[0] + b * (r00 * ex + r01 * ey)
            by = position[1] + b * (r10 * ex + r11 * ey)
            bz = z + b * (r20 * ex + r21 * ey)
            joints.append((bx, by, bz))
            lx, ly, lz = bx - ax, by - ay, bz
            ld = lx * dx + ly * dy + lz * dz
            disc = ld * ld - (lx * lx + ly * ly + lz * lz) + self._l2
            if not disc >= 0.0:
                sliders.append(math.nan)
                angles.append(math.nan)
                continue
            di = ld + root * math.sqrt(disc)
            ux, uy, uz = lx - di * dx, ly - di * dy, lz - di * dz
            sliders.append(di)
            angles.append(math.atan2(uz, -(ux * ex + uy * ey)))
        R = ((r00, r01, r02), (r10, r11, r12), (r20, r21, r22))
        return (position, quaternion, R, phi, tuple(sliders), tuple(angles), tuple(joints))
