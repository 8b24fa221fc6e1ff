# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Three points on three circles: back-substitution, Newton and its certificate (pure Python).

The problem is that of :mod:`stewart_ros.core.three_circles.polynomial`: points ``X_c(theta_c)`` on
circles c = 0, 1, 2 with ``|X_0 X_1| = G_01``, ``|X_1 X_2| = G_12``, ``|X_0 X_2| = G_02``.
The unknowns are the three angles; the equations ``f = (|X_c - X_d|^2 - G^2) / G^2``.

**Back-substitution on every branch.** From a candidate ``theta_0``, ``X_1`` and ``X_2``
follow from ``|X_0 X_1| = G_01`` and ``|X_0 X_2| = G_02``, each ``A cos + B sin = C`` on its
circle: two branches each, solved without trigonometry through the unit vector
``(A, B) / rho`` turned by ``+-acos(C / rho)``, with ``C / rho`` clamped where a candidate's
rounding pushes a tangency past 1. Every pair of branches that nearly closes ``G_12`` is
kept: modes that share ``theta_0`` (a multiple root of the eliminant) differ in the other
angles, so one pair per root would lose them.

**Newton in all three angles, certified.** Each start is refined by damped Newton steps on
the three equations (the Jacobian is sparse: each equation involves two angles), and each
accepted mode carries a Newton-Kantorovich certificate in the max-norm: with
``beta = |J^-1|``, ``eta = |J^-1 f|`` at the point and ``K`` a Lipschitz bound of ``J`` on a
ball of :data:`REACH` about it (:meth:`ThreeCircles.lipschitz`, from the radii and sides),
``h = beta K eta <= 1/2`` proves a real root within ``r_exist = 2 eta / (1 + sqrt(1 - 2 h))``
and no other within ``r_unique = (1 + sqrt(1 - 2 h)) / (beta K)``
(:meth:`ThreeCircles.refine`; ``refine(cs, max_steps=0, finish=False)`` certifies a point
as it is). The search over the roots of the eliminant that relies on these radii is
:mod:`stewart_ros.core.three_circles.search`.

**Resolution.** Near a fold at distance ``s`` apart, ``J`` has a singular value of order
``K s``; rounding ``eps`` of ``f`` moves each root by ``eps / (K s)`` and ``h`` is of order
``eps / s^2``. Pairs are certified, hence kept apart, down to ``s`` of a few times
``sqrt(eps) ~ 1e-8`` rad; closer than that (no certificate: ``h > 1/2``) two points whose
residuals are at rounding level are one double mode when within ``resolution`` (1e-7 rad).
Two modes 3e-5 rad apart (lengths 5e-11 relative from the fold) are far inside it; the
paper's 6-3 example keeps a pair 1.3e-7 rad apart one rounding step of its lengths before
a fold (:mod:`stewart_ros.core.hexapod.fk.closed_form`).
"""

from collections import namedtuple
import math

#: Largest angle step (rad) of one damped Newton iteration.
MAX_STEP = 0.2
#: Radius (rad, max-norm) of the ball on which certificates bound the Jacobian's variation;
#: uniqueness radii are at most this.
REACH = 0.5
#: Rounding error (rad) of an angle held as its cosine and sine, added to existence radii.
ROUNDING = 1e-15

CircleMode = namedtuple('CircleMode', 'angles cs points residual existence uniqueness')
CircleMode.__doc__ = """
One verified solution.

:ivar angles: ``(theta_0, theta_1, theta_2)`` in (-pi, pi], rad.
:ivar cs: their cosines and sines ``(c0, s0, c1, s1, c2, s2)``.
:ivar points: ``(X_0, X_1, X_2)``, three tuples, m.
:ivar residual: largest relative side error ``| |X_c X_d|^2 / G^2 - 1 |`` before the last
    Newton step (the step itself is below the existence radius).
:ivar existence: radius (rad, max-norm over the angles) within which the certified root
    lies; 0 when uncertified (a double root within rounding).
:ivar uniqueness: radius within which it is the only root; 0 when uncertified.
"""


def triangle_frame(R, S, T):
    """Rows of the frame with columns ``e1 = RS``, ``e2``, ``e3 = RS x RT`` (3 tuples)."""
    e1 = _unit([s - r for s, r in zip(S, R)])
    t = [x - r for x, r in zip(T, R)]
    e3 = _unit((e1[1] * t[2] - e1[2] * t[1], e1[2] * t[0] - e1[0] * t[2],
                e1[0] * t[1] - e1[1] * t[0]))
    e2 = (e3[1] * e1[2] - e3[2] * e1[1], e3[2] * e1[0] - e3[0] * e1[2],
          e3[0] * e1[1] - e3[1] * e1[0])
    return ((e1[0], e2[0], e3[0]), (e1[1], e2[1], e3[1]), (e1[2], e2[2], e3[2]))


def _unit(a):
    n = math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
    return a[0] / n, a[1] / n, a[2] / n


class ThreeCircles:
    """
    One measurement's circles and sides: the data of the all-modes solve.

    Every argument is a sequence of three Python floats or of three such triples.

    :param centers: ``O_c``, m.
    :param mu: ``m_c u_c`` (radius times the first in-plane unit vector), m.
    :param mv: ``m_c v_c``, m (orthogonal to ``mu``, of the same length).
    :param sides: ``(G_01, G_12, G_02)``, m.
    """

    __slots__ = ('centers', 'mu', 'mv', 'g2', 'radii', '_reach', '_flat', '_bounds')

    def __init__(self, centers, mu, mv, sides):
        self.centers, self.mu, self.mv = tuple(centers), tuple(mu), tuple(mv)
        self.g2 = tuple(g * g for g in sides)
        self.radii = m = tuple(math.sqrt(x * x + y * y + z * z) for x, y, z in self.mu)
        self._reach = (m[0] + m[1], m[1] + m[2], m[0] + m[2])
        # Flat copies for the refinement, and the terms of :meth:`lipschitz` per side.
        self._flat = sum(self.centers + self.mu + self.mv, ())
        self._bounds = sum(((2.0 * r * r * (1.0 + REACH) / g2, 2.0 * r / g2)
                            for r, g2 in zip(self._reach, self.g2)), ())

    def lipschitz(self, side_lengths) -> float:
        """
        Lipschitz constant of the Jacobian (max-norm) on the ball of :data:`REACH` rad.

        ``|d2 f / d theta_c^2| <= 2 m_c (m_c + |X_c - X_d|) / G^2``, the mixed derivative
        ``2 m_c m_d / G^2``; a row's constant is their sum, and ``|X_c - X_d|`` grows by at
        most ``(m_c + m_d) REACH`` from its value at the centre of the ball.

        :param side_lengths: ``|X_0 X_1|, |X_1 X_2|, |X_0 X_2|`` at the centre, m.
        """
        return max(2.0 * r * (r * (1.0 + REACH) + length) / g2
                   for r, length, g2 in zip(self._reach, side_lengths, self.g2))

    def angle_of(self, c: int, point) -> float:
        """Angle (rad) of the projection of a point onto the plane of circle c."""
        o, u, v = self.centers[c], self.mu[c], self.mv[c]
        w = (point[0] - o[0], point[1] - o[1], point[2] - o[2])
        return math.atan2(w[0] * v[0] + w[1] * v[1] + w[2] * v[2],
                          w[0] * u[0] + w[1] * u[1] + w[2] * u[2])

    def branches(self, c0: float, s0: float, tolerance: float, errors: bool = False) -> list:
        """
        Angle cosines and sines of every branch pair from ``theta_0`` that nearly closes.

        :param c0: cosine of ``theta_0``.
        :param s0: sine of ``theta_0``.
        :param tolerance: largest relative error ``| |X_1 X_2|^2 / G_12^2 - 1 |`` kept, and
            how far past a tangency (``|C / rho| - 1``) a branch is still clamped.
        :param errors: return ``(closure error, tuple)`` pairs.
        :returns: tuples ``(c0, s0, c1, s1, c2, s2)`` followed by the nine coordinates of
            ``X_0, X_1, X_2`` (m), best closure first.
        """
        (o0x, o0y, o0z, o1x, o1y, o1z, o2x, o2y, o2z, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y,
         u2z, v0x, v0y, v0z, v1x, v1y, v1z, v2x, v2y, v2z) = self._flat
        m0, m1, m2 = self.radii
        g01, g12, g02 = self.g2
        rx = o0x + c0 * u0x + s0 * v0x
        ry = o0y + c0 * u0y + s0 * v0y
        rz = o0z + c0 * u0z + s0 * v0z
        first = _sphere_circle(rx - o1x, ry - o1y, rz - o1z, u1x, u1y, u1z, v1x, v1y, v1z,
                               m1 * m1 - g01, tolerance)
        if first is None:
            return []
        second = _sphere_circle(rx - o2x, ry - o2y, rz - o2z, u2x, u2y, u2z, v2x, v2y, v2z,
                                m2 * m2 - g02, tolerance)
        if second is None:
            return []
        second = [(c2, s2, o2x + c2 * u2x + s2 * v2x, o2y + c2 * u2y + s2 * v2y,
                   o2z + c2 * u2z + s2 * v2z) for c2, s2 in second]
        out = []
        for c1, s1 in first:
            x1, y1, z1 = o1x + c1 * u1x + s1 * v1x, o1y + c1 * u1y + s1 * v1y, \
                o1z + c1 * u1z + s1 * v1z
            for c2, s2, x2, y2, z2 in second:
                dx, dy, dz = x1 - x2, y1 - y2, z1 - z2
                err = abs((dx * dx + dy * dy + dz * dz) / g12 - 1.0)
                if err <= tolerance:
                    out.append((err, (c0, s0, c1, s1, c2, s2, rx, ry, rz, x1, y1, z1, x2, y2,
                                      z2)))
        if len(out) > 1:
            out.sort()
        return out if errors else [cs for _, cs in out]

    def refine(self, cs, *, max_steps: int = 12, max_step: float = MAX_STEP,
               final_error: float = 1e-15, uncertified_residual: float = 1e-13,
               finish: bool = True):
        """
        Damped Newton from ``(c0, s0, c1, s1, c2, s2)`` to a certified mode, or None.

        ``cs`` may go on with the nine coordinates of the three points at those angles (as
        :meth:`branches` returns them), which the first iteration then uses.

        :param max_steps: largest number of Newton steps.
        :param max_step: largest step of one angle (rad).
        :param final_error: the iteration ends once the next step is certified to land this
            close (rad) to the root (its error is at most ``h eta / 2``), or stalls.
        :param uncertified_residual: relative residual at which a point that cannot be
            certified (a double root within rounding) is still accepted.
        :param finish: take the last, certified step (else the mode is the point of the
            last evaluation, with its certificate: ``refine(cs, max_steps=0,
            finish=False)`` certifies ``cs`` itself).
        :returns: a :data:`CircleMode`, or None when no root is certified or reached.
        """
        (o0x, o0y, o0z, o1x, o1y, o1z, o2x, o2y, o2z, u0x, u0y, u0z, u1x, u1y, u1z, u2x, u2y,
         u2z, v0x, v0y, v0z, v1x, v1y, v1z, v2x, v2y, v2z) = self._flat
        g01, g12, g02 = self.g2
        i01, i12, i02 = 2.0 / g01, 2.0 / g12, 2.0 / g02
        c0, s0, c1, s1, c2, s2 = cs[0:6]
        given = len(cs) == 15
        previous = math.inf
        step = 0
        last = False            # the certified last step is taken: only the points remain
        while True:
            if given:
                p0x, p0y, p0z, p1x, p1y, p1z, p2x, p2y, p2z = cs[6:15]
                given = False
            else:
                p0x, p0y, p0z = o0x + c0 * u0x + s0 * v0x, o0y + c0 * u0y + s0 * v0y, \
                    o0z + c0 * u0z + s0 * v0z
                p1x, p1y, p1z = o1x + c1 * u1x + s1 * v1x, o1y + c1 * u1y + s1 * v1y, \
                    o1z + c1 * u1z + s1 * v1z
                p2x, p2y, p2z = o2x + c2 * u2x + s2 * v2x, o2y + c2 * u2y + s2 * v2y, \
                    o2z + c2 * u2z + s2 * v2z
            if last:
                break
            ax, ay, az = p0x - p1x, p0y - p1y, p0z - p1z
            bx, by, bz = p1x - p2x, p1y - p2y, p1z - p2z
            ex, ey, ez = p0x - p2x, p0y - p2y, p0z - p2z
            f0 = (ax * ax + ay * ay + az * az) / g01 - 1.0
            f1 = (bx * bx + by * by + bz * bz) / g12 - 1.0
            f2 = (ex * ex + ey * ey + ez * ez) / g02 - 1.0
            # Jacobian [[A, B, 0], [0, C, D], [E, 0, G]] with the tangents dX/dtheta.
            t0x, t0y, t0z = c0 * v0x - s0 * u0x, c0 * v0y - s0 * u0y, c0 * v0z - s0 * u0z
            t1x, t1y, t1z = c1 * v1x - s1 * u1x, c1 * v1y - s1 * u1y, c1 * v1z - s1 * u1z
            t2x, t2y, t2z = c2 * v2x - s2 * u2x, c2 * v2y - s2 * u2y, c2 * v2z - s2 * u2z
            A = i01 * (ax * t0x + ay * t0y + az * t0z)
            B = -i01 * (ax * t1x + ay * t1y + az * t1z)
            C = i12 * (bx * t1x + by * t1y + bz * t1z)
            D = -i12 * (bx * t2x + by * t2y + bz * t2z)
            E = i02 * (ex * t0x + ey * t0y + ez * t0z)
            G = -i02 * (ex * t2x + ey * t2y + ez * t2z)
            # adj(J) = [[CG, -BG, BD], [DE, AG, -AD], [-CE, BE, AC]]
            CG, BG, BD, DE, AG, AD, CE, BE, AC = (C * G, B * G, B * D, D * E, A * G, A * D,
                                                  C * E, B * E, A * C)
            det = A * CG + B * DE
            if not (det > 0.0 or det < 0.0) or det - det != 0.0:
                return None
            x0 = (CG * f0 - BG * f1 + BD * f2) / det
            x1 = (DE * f0 + AG * f1 - AD * f2) / det
            x2 = (-CE * f0 + BE * f1 + AC * f2) / det
            eta = max(abs(x0), abs(x1), abs(x2))
            if eta <= 1e-6 or eta >= 0.9 * previous or step == max_steps:
                beta = max(abs(CG) + abs(BG) + abs(BD), abs(DE) + abs(AG) + abs(AD),
                           abs(CE) + abs(BE) + abs(AC)) / abs(det)
                k0, k1, k2, k3, k4, k5 = self._bounds
                lipschitz = max(k0 + k1 * math.sqrt(g01 * (1.0 + f0)),
                                k2 + k3 * math.sqrt(g12 * (1.0 + f1)),
                                k4 + k5 * math.sqrt(g02 * (1.0 + f2)))
                h = beta * lipschitz * eta
                if h * eta <= 2.0 * final_error or eta >= 0.9 * previous or step == max_steps:
                    residual = max(abs(f0), abs(f1), abs(f2))
                    if h > 0.5:
                        if residual > uncertified_residual:
                            return None
                        existence = uniqueness = 0.0
                        break
                    root = math.sqrt(1.0 - 2.0 * h)
                    existence = 2.0 * eta / (1.0 + root)
                    uniqueness = min((1.0 + root) / (beta * lipschitz), REACH)
                    if not finish:
                        break
                    # The last step lands within h eta / 2 of the root; its ball lies in
                    # this one.
                    existence = max(existence - eta, 0.0) + ROUNDING
                    uniqueness -= eta
                    last = True
            if not last:
                previous = eta
                step += 1
                if step > 8 and eta > 1e-4:       # not converging: not near a root
                    return None
                if eta > max_step:
                    x0, x1, x2 = (x * max_step / eta for x in (x0, x1, x2))
            c0, s0 = turn(c0, s0, -x0)
            c1, s1 = turn(c1, s1, -x1)
            c2, s2 = turn(c2, s2, -x2)
        return CircleMode((math.atan2(s0, c0), math.atan2(s1, c1), math.atan2(s2, c2)),
                          (c0, s0, c1, s1, c2, s2),
                          ((p0x, p0y, p0z), (p1x, p1y, p1z), (p2x, p2y, p2z)),
                          residual, existence, uniqueness)

    def point(self, k: int, c: float, s: float) -> tuple:
        """Return the point of circle k at cosine c and sine s, m."""
        o, u, v = self.centers[k], self.mu[k], self.mv[k]
        return (o[0] + c * u[0] + s * v[0], o[1] + c * u[1] + s * v[1],
                o[2] + c * u[2] + s * v[2])


def _sphere_circle(wx, wy, wz, ux, uy, uz, vx, vy, vz, offset, tolerance):
    """
    Cosines and sines of the two points of a circle at a given distance from a point.

    With ``w`` the point minus the centre, ``mu``, ``mv`` the circle's scaled axes and
    ``offset = m^2 - G^2``, ``|w - X(t)|^2 = G^2`` is ``A cos t + B sin t = C``: the unit
    vector ``(A, B) / rho`` turned by ``+-acos(C / rho)``, trigonometry-free; ``C / rho``
    is clamped within ``tolerance`` past a tangency.

    :returns: two ``(cos, sin)`` pairs, or None when the sphere misses the circle.
    """
    A = 2.0 * (wx * ux + wy * uy + wz * uz)
    B = 2.0 * (wx * vx + wy * vy + wz * vz)
    rho = math.sqrt(A * A + B * B)
    if rho == 0.0:
        return None
    kappa = (wx * wx + wy * wy + wz * wz + offset) / rho
    if not -1.0 <= kappa <= 1.0:
        if not -1.0 - tolerance <= kappa <= 1.0 + tolerance:
            return None
        kappa = 1.0 if kappa > 0.0 else -1.0
    root = math.sqrt(1.0 - kappa * kappa) / rho
    kappa /= rho
    ca, sa, ra, rb = A * kappa, B * kappa, A * root, B * root
    return (ca - rb, sa + ra), (ca + rb, sa - ra)


def turn(c: float, s: float, angle: float) -> tuple:
    """Cosine and sine of an angle turned by ``angle`` (rad)."""
    if abs(angle) < 1e-5:         # the series to rounding: angle^3 / 6 < 2e-16
        ca, sa = 1.0 - 0.5 * angle * angle, angle
    else:
        ca, sa = math.cos(angle), math.sin(angle)
    return c * ca - s * sa, s * ca + c * sa
