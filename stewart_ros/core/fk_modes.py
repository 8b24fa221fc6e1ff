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

#: Candidates whose largest relative side error exceeds this are polished.
POLISH_THRESHOLD = 1e-13


def _circle(center, mu, mv, theta):
    c, s = math.cos(theta), math.sin(theta)
    return (center[0] + c * mu[0] + s * mv[0], center[1] + c * mu[1] + s * mv[1],
            center[2] + c * mu[2] + s * mv[2])


def _circle_cs(center, mu, mv, c, s):
    return (center[0] + c * mu[0] + s * mv[0], center[1] + c * mu[1] + s * mv[1],
            center[2] + c * mu[2] + s * mv[2])


def _tangent(mu, mv, c, s):
    """Return the derivative of a circle point with respect to its angle."""
    return c * mv[0] - s * mu[0], c * mv[1] - s * mu[1], c * mv[2] - s * mu[2]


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


def matrix_to_quaternion(r) -> tuple:
    """Convert a row-major 3x3 rotation to a unit quaternion (x, y, z, w), w >= 0 (Shepperd)."""
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = r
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

        :returns: list of ``(position, rotation rows, quaternion, residual, points)``,
            highest platform origin first, then by x and y.
        """
        ctr = tuple(tuple(float(x) for x in c) for c in centers)
        mu = tuple(tuple(float(m) * x for x in u) for m, u in zip(radii, self._u))
        mv = tuple(tuple(float(m) * x for x in v) for m, v in zip(radii, self._v))
        found = []
        for theta in thetas:
            for angles in self._branches(float(theta), ctr, mu, mv, branch_tolerance):
                points, err = self._polish(angles, ctr, mu, mv, polish_steps)
                if err <= side_tolerance:
                    mode = self._pose(points, lengths)
                    if mode[3] <= length_tolerance:
                        found.append(mode)
        found.sort(key=lambda m: (-m[0][2], m[0][0], m[0][1]))
        kept = []
        for mode in found:
            flat = mode[4]
            for other in kept:
                if max(abs(x - y) for x, y in zip(flat, other[4])) <= duplicate_tolerance:
                    break
            else:
                kept.append(mode)
        return kept

    def _branches(self, theta, ctr, mu, mv, tolerance):
        """Angle triples of R, S, T with RS and RT closed and ST within the tolerance."""
        R = _circle(ctr[0], mu[0], mv[0], theta)
        options = []
        for k, g2 in ((1, self._g2[0]), (2, self._g2[2])):
            # |R - X_k(t)|^2 = G^2  <=>  A cos(t) + B sin(t) = C
            w = _sub(R, ctr[k])
            A, B = 2.0 * _dot(w, mu[k]), 2.0 * _dot(w, mv[k])
            rho = math.hypot(A, B)
            if rho == 0.0:
                return []
            kappa = (_dot(w, w) + _dot(mu[k], mu[k]) - g2) / rho
            if abs(kappa) > 1.0 + tolerance:
                return []
            half = math.acos(max(-1.0, min(1.0, kappa)))
            phi = math.atan2(B, A)
            options.append((phi + half, phi - half))
        out = []
        g2 = self._g2[1]
        for ts in options[0]:
            S = _circle(ctr[1], mu[1], mv[1], ts)
            for tt in options[1]:
                d = _sub(S, _circle(ctr[2], mu[2], mv[2], tt))
                if abs(_dot(d, d) / g2 - 1.0) <= tolerance:
                    out.append((theta, ts, tt))
        return out

    def _polish(self, angles, ctr, mu, mv, steps):
        """Damped Newton on the three sides; returns the points and the relative error."""
        g_rs, g_st, g_rt = self._g2
        (o0, o1, o2), (mu0, mu1, mu2), (mv0, mv1, mv2) = ctr, mu, mv
        t0, t1, t2 = angles
        for step in range(steps + 1):
            c0, s0, c1, s1, c2, s2 = (math.cos(t0), math.sin(t0), math.cos(t1), math.sin(t1),
                                      math.cos(t2), math.sin(t2))
            X = (_circle_cs(o0, mu0, mv0, c0, s0), _circle_cs(o1, mu1, mv1, c1, s1),
                 _circle_cs(o2, mu2, mv2, c2, s2))
            rs, st, rt = _sub(X[0], X[1]), _sub(X[1], X[2]), _sub(X[0], X[2])
            f0, f1, f2 = _dot(rs, rs) - g_rs, _dot(st, st) - g_st, _dot(rt, rt) - g_rt
            err = max(abs(f0) / g_rs, abs(f1) / g_st, abs(f2) / g_rt)
            if err <= POLISH_THRESHOLD or step == steps:
                break
            d0 = _tangent(mu0, mv0, c0, s0)
            d1 = _tangent(mu1, mv1, c1, s1)
            d2 = _tangent(mu2, mv2, c2, s2)
            # J = [[a, b, 0], [0, c, d], [e, 0, g]]: sides RS, ST, RT against the angles
            a, b = 2.0 * _dot(rs, d0), -2.0 * _dot(rs, d1)
            c, d = 2.0 * _dot(st, d1), -2.0 * _dot(st, d2)
            e, g = 2.0 * _dot(rt, d0), -2.0 * _dot(rt, d2)
            det = a * c * g + b * d * e
            if det == 0.0:
                break
            x0 = (f0 * c * g - b * f1 * g + b * d * f2) / det
            x1 = (a * f1 * g - a * d * f2 + f0 * d * e) / det
            x2 = (a * c * f2 + b * e * f1 - c * e * f0) / det
            # Damping: at most 0.2 rad per angle and step near a fold (modes merging).
            scale = min(1.0, 0.2 / max(abs(x0), abs(x1), abs(x2), 1e-300))
            t0, t1, t2 = t0 - scale * x0, t1 - scale * x1, t2 - scale * x2
        return X, err

    def _pose(self, points, lengths):
        """Pose whose platform points are R, S, T, and its largest leg length error."""
        R, S, T = points
        (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = triangle_frame(R, S, T)
        (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = self._frame_P
        # rot = F_B F_P^T
        rot = ((f00 * p00 + f01 * p01 + f02 * p02, f00 * p10 + f01 * p11 + f02 * p12,
                f00 * p20 + f01 * p21 + f02 * p22),
               (f10 * p00 + f11 * p01 + f12 * p02, f10 * p10 + f11 * p11 + f12 * p12,
                f10 * p20 + f11 * p21 + f12 * p22),
               (f20 * p00 + f21 * p01 + f22 * p02, f20 * p10 + f21 * p11 + f22 * p12,
                f20 * p20 + f21 * p21 + f22 * p22))
        ax, ay, az = self._a_R
        pos = (R[0] - (rot[0][0] * ax + rot[0][1] * ay + rot[0][2] * az),
               R[1] - (rot[1][0] * ax + rot[1][1] * ay + rot[1][2] * az),
               R[2] - (rot[2][0] * ax + rot[2][1] * ay + rot[2][2] * az))
        residual = 0.0
        for ((ax, ay, az), (bx, by, bz)), target in zip(self._legs, lengths):
            sx = pos[0] + rot[0][0] * ax + rot[0][1] * ay + rot[0][2] * az - bx
            sy = pos[1] + rot[1][0] * ax + rot[1][1] * ay + rot[1][2] * az - by
            sz = pos[2] + rot[2][0] * ax + rot[2][1] * ay + rot[2][2] * az - bz
            residual = max(residual, abs(math.sqrt(sx * sx + sy * sy + sz * sz) - target))
        return pos, rot, matrix_to_quaternion(rot), residual, R + S + T
