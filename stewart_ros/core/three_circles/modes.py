# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Three points on three circles: back-substitution, Newton and its certificate (pure Python).

The problem is that of :mod:`stewart_ros.core.three_circles.polynomial`: points ``X_c(theta_c)`` on
circles c = 0, 1, 2 with ``|X_0 X_1| = G_01``, ``|X_1 X_2| = G_12``, ``|X_0 X_2| = G_02``.
The unknowns are the three angles; the equations ``f = (|X_c - X_d|^2 - G^2) / G^2``.

**Through the side forms.** Every side is evaluated as the bilinear form of
:func:`~stewart_ros.core.three_circles.polynomial.side_form`,
``f = w_c^T K w_d / G^2`` with ``w = (1, cos, sin)``, the same forms the eliminant is built
from: a side costs a dozen products and no point of a circle is formed (the front ends form
the three points once, for the pose of each mode).

**Back-substitution on every branch.** From a candidate ``theta_0``, ``theta_1`` and
``theta_2`` follow from sides 01 and 02, each ``A cos + B sin = C`` in its angle (the form
with ``w_0`` fixed): two branches each, solved without trigonometry through the unit vector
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

CircleMode = namedtuple('CircleMode', 'angles cs residual existence uniqueness')
CircleMode.__doc__ = """
One verified solution.

:ivar angles: ``(theta_0, theta_1, theta_2)`` in (-pi, pi], rad.
:ivar cs: their cosines and sines ``(c0, s0, c1, s1, c2, s2)``.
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
    :param forms: the side forms ``K_01, K_12, K_02`` of these circles
        (:func:`~stewart_ros.core.three_circles.polynomial.side_form`, 3x3 nested): the
        eliminant is built from them, and the back-substitution and Newton evaluate the
        sides through them.
    :param radii: ``m_c``, m, when the caller has them (else the lengths of ``mu``).
    """

    __slots__ = ('centers', 'mu', 'mv', 'g2', 'radii', 'forms', '_scaled', '_bounds')

    def __init__(self, centers, mu, mv, sides, forms, radii=None):
        self.centers, self.mu, self.mv = tuple(centers), tuple(mu), tuple(mv)
        g01, g12, g02 = self.g2 = (sides[0] * sides[0], sides[1] * sides[1],
                                   sides[2] * sides[2])
        if radii is None:
            radii = [math.sqrt(x * x + y * y + z * z) for x, y, z in self.mu]
        m0, m1, m2 = self.radii = tuple(radii)
        self.forms = tuple(forms)
        # Each form divided by its G^2, flat: w_c^T (K / G^2) w_d is the side equation f.
        scaled = []
        for K, g2 in zip(self.forms, self.g2):
            (k00, k01, k02), (k10, k11, k12), (k20, k21, k22) = K
            i = 1.0 / g2
            scaled += (k00 * i, k01 * i, k02 * i, k10 * i, k11 * i, k12 * i, k20 * i, k21 * i,
                       k22 * i)
        self._scaled = tuple(scaled)
        # The terms of :meth:`lipschitz` per side: its constant, and its factor of the side
        # length in units of G.
        r01, r12, r02 = m0 + m1, m1 + m2, m0 + m2
        grow = 2.0 * (1.0 + REACH)
        self._bounds = (grow * r01 * r01 / g01, 2.0 * r01 / sides[0], grow * r12 * r12 / g12,
                        2.0 * r12 / sides[1], grow * r02 * r02 / g02, 2.0 * r02 / sides[2])

    def lipschitz(self, side_lengths) -> float:
        """
        Lipschitz constant of the Jacobian (max-norm) on the ball of :data:`REACH` rad.

        ``|d2 f / d theta_c^2| <= 2 m_c (m_c + |X_c - X_d|) / G^2``, the mixed derivative
        ``2 m_c m_d / G^2``; a row's constant is their sum, and ``|X_c - X_d|`` grows by at
        most ``(m_c + m_d) REACH`` from its value at the centre of the ball.

        :param side_lengths: ``|X_0 X_1|, |X_1 X_2|, |X_0 X_2|`` at the centre, m.
        """
        k0, k1, k2, k3, k4, k5 = self._bounds
        g01, g12, g02 = self.g2
        return max(k0 + k1 * side_lengths[0] / math.sqrt(g01),
                   k2 + k3 * side_lengths[1] / math.sqrt(g12),
                   k4 + k5 * side_lengths[2] / math.sqrt(g02))

    def angle_of(self, c: int, point) -> float:
        """Angle (rad) of the projection of a point onto the plane of circle c."""
        o, u, v = self.centers[c], self.mu[c], self.mv[c]
        w = (point[0] - o[0], point[1] - o[1], point[2] - o[2])
        return math.atan2(w[0] * v[0] + w[1] * v[1] + w[2] * v[2],
                          w[0] * u[0] + w[1] * u[1] + w[2] * u[2])

    def branches(self, c0: float, s0: float, tolerance: float, errors: bool = False) -> list:
        """
        Angle cosines and sines of every branch pair from ``theta_0`` that nearly closes.

        Through the side forms: with ``w_0 = (1, c0, s0)`` fixed, side 01 is
        ``(K_01^T w_0) . w_1 = 0``, ``A cos + B sin = C`` in ``theta_1``, and side 02 the same
        in ``theta_2``; side 12 then measures each pair's closure.

        :param c0: cosine of ``theta_0``.
        :param s0: sine of ``theta_0``.
        :param tolerance: largest relative error ``| |X_1 X_2|^2 / G_12^2 - 1 |`` kept, and
            how far past a tangency (``|C / rho| - 1``) a branch is still clamped.
        :param errors: return ``(closure error, tuple)`` pairs.
        :returns: tuples ``(c0, s0, c1, s1, c2, s2)``, best closure first.
        """
        (p00, p01, p02, p10, p11, p12, p20, p21, p22, q00, q01, q02, q10, q11, q12, q20, q21,
         q22, t00, t01, t02, t10, t11, t12, t20, t21, t22) = self._scaled
        first = _branch_pair(p00 + c0 * p10 + s0 * p20, p01 + c0 * p11 + s0 * p21,
                             p02 + c0 * p12 + s0 * p22, tolerance)
        if first is None:
            return []
        second = _branch_pair(t00 + c0 * t10 + s0 * t20, t01 + c0 * t11 + s0 * t21,
                              t02 + c0 * t12 + s0 * t22, tolerance)
        if second is None:
            return []
        out = []
        for c1, s1 in first:
            # Side 12 as a function of theta_2: (K_12^T w_1) . w_2.
            k0, k1, k2 = (q00 + c1 * q10 + s1 * q20, q01 + c1 * q11 + s1 * q21,
                          q02 + c1 * q12 + s1 * q22)
            for c2, s2 in second:
                err = abs(k0 + k1 * c2 + k2 * s2)
                if err <= tolerance:
                    out.append((err, (c0, s0, c1, s1, c2, s2)))
        if len(out) > 1:
            out.sort()
        return out if errors else [cs for _, cs in out]

    def refine(self, cs, *, max_steps: int = 12, max_step: float = MAX_STEP,
               final_error: float = 1e-15, uncertified_residual: float = 1e-13,
               finish: bool = True):
        """
        Damped Newton from ``(c0, s0, c1, s1, c2, s2)`` to a certified mode, or None.

        The sides are evaluated through the forms: side cd is ``f = w_c^T K w_d / G^2`` with
        ``w = (1, cos, sin)``, its derivative in ``theta_c`` is ``w_c'^T K w_d / G^2`` with
        ``w' = (0, -sin, cos)``, so no point of a circle is formed.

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
        (p00, p01, p02, p10, p11, p12, p20, p21, p22, q00, q01, q02, q10, q11, q12, q20, q21,
         q22, t00, t01, t02, t10, t11, t12, t20, t21, t22) = self._scaled
        c0, s0, c1, s1, c2, s2 = cs[0:6]
        previous = math.inf
        step = 0
        while True:
            # Side 01: v = K w_1, f0 = w_0 . v; u = K^T w_0 (its entries 1, 2).
            v0, v1, v2 = (p00 + p01 * c1 + p02 * s1, p10 + p11 * c1 + p12 * s1,
                          p20 + p21 * c1 + p22 * s1)
            f0 = v0 + c0 * v1 + s0 * v2
            A = c0 * v2 - s0 * v1
            B = c1 * (p02 + c0 * p12 + s0 * p22) - s1 * (p01 + c0 * p11 + s0 * p21)
            v0, v1, v2 = (q00 + q01 * c2 + q02 * s2, q10 + q11 * c2 + q12 * s2,
                          q20 + q21 * c2 + q22 * s2)
            f1 = v0 + c1 * v1 + s1 * v2
            C = c1 * v2 - s1 * v1
            D = c2 * (q02 + c1 * q12 + s1 * q22) - s2 * (q01 + c1 * q11 + s1 * q21)
            v0, v1, v2 = (t00 + t01 * c2 + t02 * s2, t10 + t11 * c2 + t12 * s2,
                          t20 + t21 * c2 + t22 * s2)
            f2 = v0 + c0 * v1 + s0 * v2
            E = c0 * v2 - s0 * v1
            G = c2 * (t02 + c0 * t12 + s0 * t22) - s2 * (t01 + c0 * t11 + s0 * t21)
            # Jacobian [[A, B, 0], [0, C, D], [E, 0, G]];
            # adj(J) = [[CG, -BG, BD], [DE, AG, -AD], [-CE, BE, AC]].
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
                # :meth:`lipschitz` at the side lengths |X_c X_d| = G sqrt(1 + f), bounded
                # by G (1 + f / 2).
                k0, k1, k2, k3, k4, k5 = self._bounds
                lipschitz = max(k0 + k1 * (1.0 + 0.5 * f0), k2 + k3 * (1.0 + 0.5 * f1),
                                k4 + k5 * (1.0 + 0.5 * f2))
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
                    if finish:
                        # The last step lands within h eta / 2 of the root; its ball lies
                        # in this one.
                        existence = max(existence - eta, 0.0) + ROUNDING
                        uniqueness -= eta
                        c0, s0, c1, s1, c2, s2 = _stepped(c0, s0, c1, s1, c2, s2, x0, x1, x2,
                                                          eta)
                    break
            previous = eta
            step += 1
            if step > 8 and eta > 1e-4:       # not converging: not near a root
                return None
            if eta > max_step:
                x0, x1, x2 = (x * max_step / eta for x in (x0, x1, x2))
                eta = max_step
            c0, s0, c1, s1, c2, s2 = _stepped(c0, s0, c1, s1, c2, s2, x0, x1, x2, eta)
        return CircleMode((math.atan2(s0, c0), math.atan2(s1, c1), math.atan2(s2, c2)),
                          (c0, s0, c1, s1, c2, s2), residual, existence, uniqueness)

    def point(self, k: int, c: float, s: float) -> tuple:
        """Return the point of circle k at cosine c and sine s, m."""
        o, u, v = self.centers[k], self.mu[k], self.mv[k]
        return (o[0] + c * u[0] + s * v[0], o[1] + c * u[1] + s * v[1],
                o[2] + c * u[2] + s * v[2])

    def points(self, cs) -> tuple:
        """Return ``(X_0, X_1, X_2)`` at cosines and sines ``(c0, s0, c1, s1, c2, s2)``, m."""
        point = self.point
        return point(0, cs[0], cs[1]), point(1, cs[2], cs[3]), point(2, cs[4], cs[5])


def _branch_pair(k0: float, k1: float, k2: float, tolerance: float):
    """
    Cosines and sines of the two angles with ``k0 + k1 cos t + k2 sin t = 0``.

    ``A cos t + B sin t = C`` with ``(A, B, C) = (-k1, -k2, k0)``: the unit vector
    ``(A, B) / rho`` turned by ``+-acos(C / rho)``, trigonometry-free; ``C / rho`` is
    clamped within ``tolerance`` past a tangency.

    :returns: two ``(cos, sin)`` pairs, or None when there is no real angle.
    """
    rho = math.sqrt(k1 * k1 + k2 * k2)
    if rho == 0.0:
        return None
    kappa = k0 / rho
    if not -1.0 <= kappa <= 1.0:
        if not -1.0 - tolerance <= kappa <= 1.0 + tolerance:
            return None
        kappa = 1.0 if kappa > 0.0 else -1.0
    root = math.sqrt(1.0 - kappa * kappa) / rho
    kappa /= rho
    ca, sa, ra, rb = -k1 * kappa, -k2 * kappa, -k1 * root, -k2 * root
    return (ca - rb, sa + ra), (ca + rb, sa - ra)


def _stepped(c0, s0, c1, s1, c2, s2, x0, x1, x2, largest) -> tuple:
    """
    Turn the three angles (cosines and sines) by ``-x0, -x1, -x2`` (rad).

    :param largest: ``max |x|``: below 1e-5 every turn is the series to rounding
        (``x^3 / 6 < 2e-16``), as in :func:`turn`, without trigonometry.
    """
    if largest < 1e-5:
        a0, a1, a2 = 1.0 - 0.5 * x0 * x0, 1.0 - 0.5 * x1 * x1, 1.0 - 0.5 * x2 * x2
        return (c0 * a0 + s0 * x0, s0 * a0 - c0 * x0, c1 * a1 + s1 * x1, s1 * a1 - c1 * x1,
                c2 * a2 + s2 * x2, s2 * a2 - c2 * x2)
    return turn(c0, s0, -x0) + turn(c1, s1, -x1) + turn(c2, s2, -x2)


def turn(c: float, s: float, angle: float) -> tuple:
    """Cosine and sine of an angle turned by ``angle`` (rad)."""
    if abs(angle) < 1e-5:         # the series to rounding: angle^3 / 6 < 2e-16
        ca, sa = 1.0 - 0.5 * angle * angle, angle
    else:
        ca, sa = math.cos(angle), math.sin(angle)
    return c * ca - s * sa, s * ca + c * sa
