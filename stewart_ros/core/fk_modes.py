# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
From the real roots of the 6-3 eliminant to verified assembly modes (pure Python).

For each angle ``theta_r`` of R on its circle, S and T follow from the sphere-circle
intersections ``|R S| = G_RS`` and ``|R T| = G_RT``, each written ``A cos + B sin = C`` and
solved with atan2 and acos (two branches each, no special case at a half-angle of pi). The
branch pairs with ``|S T|`` close to ``G_ST`` are polished by damped Newton steps on the three
side constraints in the three angles, verified (sides, then all six leg lengths through the
pose), converted to poses and merged when they coincide (double roots).

This is the measured hot path of the all-modes solve: there are at most a few dozen
candidates of three angles each, where numpy's per-call overhead would cost several times
the arithmetic; rotations are therefore built and converted here without scipy (the tests
compare the quaternions with scipy's).
"""

import math

from stewart_ros.core.pose import matrix_to_quaternion_tuple

#: Candidates whose largest relative side error exceeds this are polished.
POLISH_THRESHOLD = 1e-13


def _circle_cs(center, mu, mv, c, s):
    """Return the circle point of the angle with cosine c and sine s."""
    return (center[0] + c * mu[0] + s * mv[0], center[1] + c * mu[1] + s * mv[1],
            center[2] + c * mu[2] + s * mv[2])


def _sub(a, b):
    return a[0] - b[0], a[1] - b[1], a[2] - b[2]


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _unit(a):
    n = math.sqrt(_dot(a, a))
    return a[0] / n, a[1] / n, a[2] / n


def triangle_frame(R, S, T):
    """Rows of the frame with columns ``e1 = RS``, ``e2``, ``e3 = RS x RT`` (3 tuples)."""
    e1 = _unit(_sub(S, R))
    e3 = _unit(_cross(e1, _sub(T, R)))
    e2 = _cross(e3, e1)
    return ((e1[0], e2[0], e3[0]), (e1[1], e2[1], e3[1]), (e1[2], e2[2], e3[2]))


def _near_any(flat, seen, tolerance) -> bool:
    """Tell whether the 9 coordinates ``flat`` are all within ``tolerance`` of one in ``seen``."""
    for other in seen:
        # The first coordinate rejects almost every distinct mode at once.
        if (abs(flat[0] - other[0]) <= tolerance
                and max(map(abs, map(float.__sub__, flat, other))) <= tolerance):
            return True
    return False


class ModeRecovery:
    """
    Per-geometry data for turning roots into poses.

    :param u: in-plane unit vectors ``u_c`` of the three circles (angle reference).
    :param v: in-plane unit vectors ``v_c = e_c x u_c``.
    :param points_P: R, S, T in the platform frame (3 points).
    :param sides: ``(G_RS, G_ST, G_RT)``, m.
    :param platform_joints: a_1..a_6 in P.
    :param base_joints: b_1..b_6 in B.
    """

    def __init__(self, u, v, points_P, sides, platform_joints, base_joints):
        self._u = tuple(tuple(float(x) for x in row) for row in u)
        self._v = tuple(tuple(float(x) for x in row) for row in v)
        self._g2 = tuple(float(g) ** 2 for g in sides)
        self._a_R = tuple(float(x) for x in points_P[0])
        self._frame_P = triangle_frame(*(tuple(float(x) for x in p) for p in points_P))
        self._legs = tuple((tuple(float(x) for x in a), tuple(float(x) for x in b))
                           for a, b in zip(platform_joints, base_joints))

    def modes(self, thetas, centers, radii, lengths, *, branch_tolerance: float,
              polish_steps: int, side_tolerance: float, length_tolerance: float,
              duplicate_tolerance: float) -> list:
        """
        Verify, merge and sort the modes of the root angles ``thetas`` (rad).

        A candidate whose three points all lie within ``duplicate_tolerance`` of an accepted
        mode's is merged with it: before polishing (the roots of a cluster, which a double
        root splits into, lead to the same modes) and again after, before its pose is formed.

        :returns: list of 17-tuples ``position (3), quaternion (4), rotation rows (9),
            residual``, highest platform origin first, then by x and y.
        """
        ctr = tuple(tuple(float(x) for x in c) for c in centers)
        mu = tuple(tuple(float(m) * x for x in u) for m, u in zip(radii, self._u))
        mv = tuple(tuple(float(m) * x for x in v) for m, v in zip(radii, self._v))
        found = []
        seen = []
        for theta in dict.fromkeys(map(float, thetas)):    # equal roots: once
            for angles, trig, points in self._branches(theta, ctr, mu, mv,
                                                       branch_tolerance):
                if _near_any(points[0] + points[1] + points[2], seen, duplicate_tolerance):
                    continue
                (R, S, T), err = self._polish(angles, ctr, mu, mv, polish_steps,
                                              (trig, points))
                if err > side_tolerance:
                    continue
                flat = R + S + T
                if not _near_any(flat, seen, duplicate_tolerance):
                    mode = self._pose(R, S, T, lengths)
                    if mode[16] <= length_tolerance:
                        found.append(mode)
                        seen.append(flat)
        found.sort(key=lambda m: (-m[2], m[0], m[1]))
        return found

    def _branches(self, theta, ctr, mu, mv, tolerance):
        """Angle triples of R, S, T with RS and RT closed and ST within the tolerance."""
        c0, s0 = math.cos(theta), math.sin(theta)
        R = _circle_cs(ctr[0], mu[0], mv[0], c0, s0)
        rx, ry, rz = R
        options = []
        for k, g2 in ((1, self._g2[0]), (2, self._g2[2])):
            # |R - X_k(t)|^2 = G^2  <=>  A cos(t) + B sin(t) = C
            (ox, oy, oz), (ux, uy, uz), (vx, vy, vz) = ctr[k], mu[k], mv[k]
            wx, wy, wz = rx - ox, ry - oy, rz - oz
            A = 2.0 * (wx * ux + wy * uy + wz * uz)
            B = 2.0 * (wx * vx + wy * vy + wz * vz)
            rho = math.hypot(A, B)
            if rho == 0.0:
                return []
            kappa = (wx * wx + wy * wy + wz * wz + (ux * ux + uy * uy + uz * uz) - g2) / rho
            if abs(kappa) > 1.0 + tolerance:
                return []
            half = math.acos(max(-1.0, min(1.0, kappa)))
            phi = math.atan2(B, A)
            options.append((phi + half, phi - half))
        g2 = self._g2[1]
        points_T = [(tt, math.cos(tt), math.sin(tt)) for tt in options[1]]
        points_T = [(tt, c, s, _circle_cs(ctr[2], mu[2], mv[2], c, s))
                    for tt, c, s in points_T]
        out = []
        for ts in options[0]:
            c1, s1 = math.cos(ts), math.sin(ts)
            S = _circle_cs(ctr[1], mu[1], mv[1], c1, s1)
            for tt, c2, s2, T in points_T:
                dx, dy, dz = S[0] - T[0], S[1] - T[1], S[2] - T[2]
                if abs((dx * dx + dy * dy + dz * dz) / g2 - 1.0) <= tolerance:
                    # With the sines, cosines and points, for the first polishing step.
                    out.append(((theta, ts, tt), (c0, s0, c1, s1, c2, s2), (R, S, T)))
        return out

    def _polish(self, angles, ctr, mu, mv, steps, first=None):
        """
        Damped Newton on the three sides; returns the points and the relative error.

        :param first: optional sines, cosines and points at ``angles`` (from the branch
            search), which the first evaluation then reuses.
        """
        g_rs, g_st, g_rt = self._g2
        (o0x, o0y, o0z), (o1x, o1y, o1z), (o2x, o2y, o2z) = ctr
        (u0x, u0y, u0z), (u1x, u1y, u1z), (u2x, u2y, u2z) = mu
        (v0x, v0y, v0z), (v1x, v1y, v1z), (v2x, v2y, v2z) = mv
        cos, sin = math.cos, math.sin
        t0, t1, t2 = angles
        for step in range(steps + 1):
            if step == 0 and first is not None:
                (c0, s0, c1, s1, c2, s2), (X0, X1, X2) = first
            else:
                c0, s0, c1, s1, c2, s2 = cos(t0), sin(t0), cos(t1), sin(t1), cos(t2), sin(t2)
                X0 = (o0x + c0 * u0x + s0 * v0x, o0y + c0 * u0y + s0 * v0y,
                      o0z + c0 * u0z + s0 * v0z)
                X1 = (o1x + c1 * u1x + s1 * v1x, o1y + c1 * u1y + s1 * v1y,
                      o1z + c1 * u1z + s1 * v1z)
                X2 = (o2x + c2 * u2x + s2 * v2x, o2y + c2 * u2y + s2 * v2y,
                      o2z + c2 * u2z + s2 * v2z)
            ax, ay, az = X0[0] - X1[0], X0[1] - X1[1], X0[2] - X1[2]      # RS
            bx, by, bz = X1[0] - X2[0], X1[1] - X2[1], X1[2] - X2[2]      # ST
            cx, cy, cz = X0[0] - X2[0], X0[1] - X2[1], X0[2] - X2[2]      # RT
            f0 = ax * ax + ay * ay + az * az - g_rs
            f1 = bx * bx + by * by + bz * bz - g_st
            f2 = cx * cx + cy * cy + cz * cz - g_rt
            err = max(abs(f0) / g_rs, abs(f1) / g_st, abs(f2) / g_rt)
            if err <= POLISH_THRESHOLD or step == steps:
                break
            # Tangents dX/dt of the three circle points.
            d0x, d0y, d0z = c0 * v0x - s0 * u0x, c0 * v0y - s0 * u0y, c0 * v0z - s0 * u0z
            d1x, d1y, d1z = c1 * v1x - s1 * u1x, c1 * v1y - s1 * u1y, c1 * v1z - s1 * u1z
            d2x, d2y, d2z = c2 * v2x - s2 * u2x, c2 * v2y - s2 * u2y, c2 * v2z - s2 * u2z
            # J = [[a, b, 0], [0, c, d], [e, 0, g]]: sides RS, ST, RT against the angles
            a = 2.0 * (ax * d0x + ay * d0y + az * d0z)
            b = -2.0 * (ax * d1x + ay * d1y + az * d1z)
            c = 2.0 * (bx * d1x + by * d1y + bz * d1z)
            d = -2.0 * (bx * d2x + by * d2y + bz * d2z)
            e = 2.0 * (cx * d0x + cy * d0y + cz * d0z)
            g = -2.0 * (cx * d2x + cy * d2y + cz * d2z)
            det = a * c * g + b * d * e
            if det == 0.0:
                break
            x0 = (f0 * c * g - b * f1 * g + b * d * f2) / det
            x1 = (a * f1 * g - a * d * f2 + f0 * d * e) / det
            x2 = (a * c * f2 + b * e * f1 - c * e * f0) / det
            # Damping: at most 0.2 rad per angle and step near a fold (modes merging).
            scale = min(1.0, 0.2 / max(abs(x0), abs(x1), abs(x2), 1e-300))
            t0, t1, t2 = t0 - scale * x0, t1 - scale * x1, t2 - scale * x2
        return (X0, X1, X2), err

    def _pose(self, R, S, T, lengths):
        """
        Pose whose platform points are R, S, T, and its largest leg length error.

        :returns: ``position (3), quaternion (4), rotation rows (9), residual`` as one tuple.
        """
        # Frame of the triangle in B (columns e1 = RS, e2, e3 = RS x RT), inlined.
        x1, y1, z1 = S[0] - R[0], S[1] - R[1], S[2] - R[2]
        n = math.sqrt(x1 * x1 + y1 * y1 + z1 * z1)
        x1, y1, z1 = x1 / n, y1 / n, z1 / n
        tx, ty, tz = T[0] - R[0], T[1] - R[1], T[2] - R[2]
        x3, y3, z3 = y1 * tz - z1 * ty, z1 * tx - x1 * tz, x1 * ty - y1 * tx
        n = math.sqrt(x3 * x3 + y3 * y3 + z3 * z3)
        x3, y3, z3 = x3 / n, y3 / n, z3 / n
        x2, y2, z2 = y3 * z1 - z3 * y1, z3 * x1 - x3 * z1, x3 * y1 - y3 * x1
        (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = self._frame_P
        # rot = F_B F_P^T
        m00 = x1 * p00 + x2 * p01 + x3 * p02
        m01 = x1 * p10 + x2 * p11 + x3 * p12
        m02 = x1 * p20 + x2 * p21 + x3 * p22
        m10 = y1 * p00 + y2 * p01 + y3 * p02
        m11 = y1 * p10 + y2 * p11 + y3 * p12
        m12 = y1 * p20 + y2 * p21 + y3 * p22
        m20 = z1 * p00 + z2 * p01 + z3 * p02
        m21 = z1 * p10 + z2 * p11 + z3 * p12
        m22 = z1 * p20 + z2 * p21 + z3 * p22
        ax, ay, az = self._a_R
        px = R[0] - (m00 * ax + m01 * ay + m02 * az)
        py = R[1] - (m10 * ax + m11 * ay + m12 * az)
        pz = R[2] - (m20 * ax + m21 * ay + m22 * az)
        residual = 0.0
        for ((ax, ay, az), (bx, by, bz)), target in zip(self._legs, lengths):
            sx = px + m00 * ax + m01 * ay + m02 * az - bx
            sy = py + m10 * ax + m11 * ay + m12 * az - by
            sz = pz + m20 * ax + m21 * ay + m22 * az - bz
            error = abs(math.sqrt(sx * sx + sy * sy + sz * sz) - target)
            if error > residual:
                residual = error
        rot = ((m00, m01, m02), (m10, m11, m12), (m20, m21, m22))
        return ((px, py, pz) + matrix_to_quaternion_tuple(rot)
                + (m00, m01, m02, m10, m11, m12, m20, m21, m22, residual))
