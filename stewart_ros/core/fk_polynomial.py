# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Elimination for the 6-3 forward kinematics: circles, biquadratics, the 16th-order polynomial.

After Geng, Haynes, Lee and Carroll (1992), section 3. The legs of pair c join the base
joints ``b_i``, ``b_j`` to one platform point. With the lengths fixed, that point lies on a
circle about the axis ``e_c = (b_j - b_i) / d_c``::

    X_c(theta) = O_c + m_c (cos(theta) u_c + sin(theta) v_c)

with centre ``O_c = b_i + r_c e_c``, ``r_c = (l_i^2 - l_j^2 + d_c^2) / (2 d_c)`` and radius
``m_c = sqrt(l_i^2 - r_c^2)`` (eqs. 3.1-3.2). The in-plane unit vectors ``u_c``, ``v_c`` are
built from ``e_c`` by vector algebra (:func:`circle_frame`), not from the paper's
acos-based angles (eqs. 3.3-3.4), which drop signs for some axis directions.

Each side of the platform triangle gives ``|X_c - X_d|^2 = G^2``, a bilinear form in
``(1, cos, sin)`` of the two angles; with ``u = tan(theta / 2)`` and a factor
``(1 + u_c^2)(1 + u_d^2)`` it becomes a biquadratic ``sum C[a, b] u_c^a u_d^b`` (eqs.
3.11-3.19). The circles are r, s, t (pairs 0, 1, 2); the equations are E1(u_r, u_s) for side
RS, E2(u_s, u_t) for ST and E3(u_r, u_t) for RT.

Elimination: the resultant of E2 and E3 with respect to u_t is a quartic R(u_s) whose
coefficients are quartics in u_r; the resultant of E1 and R with respect to u_s is a
polynomial of degree 16 in u_r, which vanishes at every assembly mode. Instead of the
paper's two squarings of square-root terms (eqs. 3.20-3.31), the second resultant is
written with the power sums of the two roots of E1, which keeps it free of spurious factors.
Products of polynomials are formed by the convolution theorem: every polynomial in u_r is
held by its values at the 17 roots of unity, where a product of polynomials is the
pointwise product of values (exact up to degree 16), and the coefficients are recovered by
one discrete Fourier transform. This is the paper's convolution (eq. 3.32) done for all
products at once, which is what makes the solve fast in numpy.
"""

from dataclasses import dataclass

import math

import numpy as np
from scipy.linalg import lapack

from stewart_ros.core.shapes import FloatArray, Vector3

#: Number of sample points: one more than the degree of the eliminant.
DEGREE = 16
_K = DEGREE + 1
_Z = np.exp(2j * np.pi * np.arange(_K) / _K)
_ZPOW = np.vstack((np.ones(_K), _Z, _Z * _Z))           # (3, K): 1, z, z^2
_INVERSE_DFT = np.exp(-2j * np.pi * np.outer(np.arange(_K), np.arange(_K)) / _K) / _K
# Products of two quadratics: coefficient m of the product sums the outer product's
# anti-diagonal i + j = m.
_ANTIDIAGONAL = np.zeros((5, 9))
for _i in range(3):
    for _j in range(3):
        _ANTIDIAGONAL[_i + _j, 3 * _i + _j] = 1.0
# Index tables of the weights W_jk (see :func:`eliminant`): rows of a0^min(j, k),
# a2^(4 - max(j, k)) and of the halved power sum S_|j - k| / 2 (row 5, a2^0 = 1, serves
# the diagonal).
_JJ, _KJ = np.meshgrid(np.arange(5), np.arange(5), indexing='ij')
_MIN = np.minimum(_JJ, _KJ)
_MAX = 9 - np.maximum(_JJ, _KJ)
_DIFF = np.abs(_JJ - _KJ)
_DIFF_ROW = np.where(_DIFF == 0, 5, 9 + _DIFF)


@dataclass(frozen=True)
class Circle:
    """
    Locus of the platform point of one leg pair (base frame, m).

    :ivar center: ``O_c``, m.
    :ivar radius: ``m_c``, m.
    :ivar u: first in-plane unit vector (angle reference, theta = 0).
    :ivar v: second in-plane unit vector, ``v = e x u`` (theta = pi / 2).
    """

    center: Vector3
    radius: float
    u: Vector3
    v: Vector3

    def point(self, theta: float) -> Vector3:
        """Return the point ``X(theta)`` on the circle, m."""
        return self.center + self.radius * (np.cos(theta) * self.u + np.sin(theta) * self.v)


def circle_frame(axis: Vector3):
    """
    Two unit vectors ``(u, v)`` completing the unit ``axis`` to a right-handed frame.

    ``u`` is the coordinate axis least aligned with ``axis``, made orthogonal to it
    (Gram-Schmidt), and ``v = axis x u``; valid for every direction, unlike angles from acos.
    """
    e = np.asarray(axis, dtype=float)
    helper = np.zeros(3)
    helper[int(np.argmin(np.abs(e)))] = 1.0
    u = helper - (helper @ e) * e
    u /= np.linalg.norm(u)
    return u, np.cross(e, u)


def pair_circle(b_i: Vector3, b_j: Vector3, l_i: float, l_j: float) -> Circle | None:
    """
    Circle of the common platform point of legs i and j, or None if they cannot close.

    :param b_i: base joint of leg i, m.
    :param b_j: base joint of leg j, m.
    :param l_i: length of leg i, m.
    :param l_j: length of leg j, m.
    """
    b_i = np.asarray(b_i, dtype=float)
    d_vec = np.asarray(b_j, dtype=float) - b_i
    d = float(np.linalg.norm(d_vec))
    e = d_vec / d
    r = (l_i * l_i - l_j * l_j + d * d) / (2.0 * d)
    m2 = l_i * l_i - r * r
    if m2 < 0.0:
        return None
    u, v = circle_frame(e)
    return Circle(b_i + r * e, float(np.sqrt(m2)), u, v)


def side_coefficients(delta, m_c: float, m_d: float, projections, frame_dots,
                      side: float) -> list:
    """
    Biquadratic coefficients ``C[a][b]`` of ``|X_c - X_d|^2 - G^2`` for one side.

    Pure Python: the 3x3 bilinear form in ``(1, cos, sin)`` and its transformation
    ``C = H^T K H`` to powers of the half-angle tangents are a few dozen products.

    :param delta: ``O_c - O_d``, m.
    :param m_c: radius of the first circle, m.
    :param m_d: radius of the second circle, m.
    :param projections: ``delta . (u_c, v_c, u_d, v_d)``, m.
    :param frame_dots: ``[[u_c . u_d, u_c . v_d], [v_c . u_d, v_c . v_d]]``.
    :param side: side length G, m.
    :returns: 3x3 nested lists; entry ``[a][b]`` multiplies ``u_c^a u_d^b``.
    """
    dx, dy, dz = delta
    pu_c, pv_c, pu_d, pv_d = projections
    (uu, uv), (vu, vv) = frame_dots
    k00 = dx * dx + dy * dy + dz * dz + m_c * m_c + m_d * m_d - side * side
    mc2, md2, mcd = 2.0 * m_c, -2.0 * m_d, -2.0 * m_c * m_d
    K = ((k00, md2 * pu_d, md2 * pv_d),
         (mc2 * pu_c, mcd * uu, mcd * uv),
         (mc2 * pv_c, mcd * vu, mcd * vv))
    # H^T K: rows K0 + K1, 2 K2, K0 - K1; then (.) H: columns c0 + c1, 2 c2, c0 - c1.
    rows = ([x + y for x, y in zip(K[0], K[1])], [2.0 * x for x in K[2]],
            [x - y for x, y in zip(K[0], K[1])])
    return [[r[0] + r[1], 2.0 * r[2], r[0] - r[1]] for r in rows]


# Products for the resultant in u_t: row indices (into the 12 sampled rows a0..a2, x0..x2,
# y0..y2, w0..w2) of the factors of x_a x_b and y_a w_b, and the signed sums over the
# anti-diagonals a + b = j that give r_j.
_XY_LEFT = np.array([3 + i for i in range(3) for _ in range(3)]
                    + [6 + i for i in range(3) for _ in range(3)])
_XY_RIGHT = np.array([3 + j for _ in range(3) for j in range(3)]
                     + [9 + j for _ in range(3) for j in range(3)])
_R_SUMS = np.hstack((_ANTIDIAGONAL, -_ANTIDIAGONAL))


def eliminant(c_rs, c_st, c_rt) -> FloatArray:
    """
    Coefficients of the degree-16 eliminant in ``u_r``, constant term first.

    :param c_rs: biquadratic E1 in ``(u_r, u_s)``, 3x3 (nested lists or an array).
    :param c_st: biquadratic E2 in ``(u_s, u_t)``, 3x3.
    :param c_rt: biquadratic E3 in ``(u_r, u_t)``, 3x3.
    :returns: 17 real coefficients; the polynomial is zero at ``u_r = tan(theta_r / 2)`` of
        every real and complex assembly mode.
    """
    # Resultant in u_t of E2 = f2 u_t^2 + f1 u_t + f0 (f_k quadratic in u_s, constant in
    # u_r) and E3 = q2 u_t^2 + q1 u_t + q0 (q_k quadratic in u_r):
    # (f2 q0 - f0 q2)^2 - (f2 q1 - f1 q2)(f1 q0 - f0 q1). The three brackets x, y, w are
    # quadratics in u_s whose coefficients are quadratics in u_r. One product forms the
    # coefficients a_j of u_s^j in E1 and q_t at the samples, a second the brackets (rows
    # x_s = f2[s] q0 - f0[s] q2, y_s = f2[s] q1 - f1[s] q2, w_s = f1[s] q0 - f0[s] q1).
    (f00, f01, f02), (f10, f11, f12), (f20, f21, f22) = c_st     # [s][t]
    # Row j of c^T holds the u_r coefficients of u_s^j (or u_t^j).
    samples = np.array((c_rs, c_rt)).transpose(0, 2, 1).reshape(6, 3) @ _ZPOW
    brackets = np.array(((1.0, 0.0, 0.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0, 0.0, 0.0),
                         (0.0, 0.0, 1.0, 0.0, 0.0, 0.0),
                         (0.0, 0.0, 0.0, f02, 0.0, -f00), (0.0, 0.0, 0.0, f12, 0.0, -f10),
                         (0.0, 0.0, 0.0, f22, 0.0, -f20),
                         (0.0, 0.0, 0.0, 0.0, f02, -f01), (0.0, 0.0, 0.0, 0.0, f12, -f11),
                         (0.0, 0.0, 0.0, 0.0, f22, -f21),
                         (0.0, 0.0, 0.0, f01, -f00, 0.0), (0.0, 0.0, 0.0, f11, -f10, 0.0),
                         (0.0, 0.0, 0.0, f21, -f20, 0.0)))
    values = brackets @ samples                      # (12, K): a0..a2, x0..x2, y0..y2, w0..w2
    # r[j]: coefficient of u_s^j in R = x^2 - y w.
    r = _R_SUMS @ (values[_XY_LEFT] * values[_XY_RIGHT])
    # Resultant in u_s of E1 = a2 u_s^2 + a1 u_s + a0 and R = sum r_j u_s^j, without
    # division: a2^4 R(s1) R(s2) = sum_(j, k) r_j r_k W_jk with
    # W_jk = a0^min(j, k) a2^(4 - max(j, k)) S_|j - k| (halved off the diagonal, S_0 = 2),
    # where S_m = a2^m (s1^m + s2^m) are the scaled power sums of the roots s1, s2 of E1.
    a0, a1, a2 = values[0], values[1], values[2]
    # Rows of the table: a0^0..4, a2^0..4 (running products), halved power sums h_1..h_4
    # by the recurrence h_m = -a1 h_(m-1) - a0 a2 h_(m-2), h_0 = 1, h_1 = -a1 / 2.
    table = np.empty((14, _K), dtype=complex)
    powers = table[0:10].reshape(2, 5, _K)
    powers[:, 0] = 1.0
    powers[:, 1:] = values[0:3:2, None, :]
    np.cumprod(powers, axis=1, out=powers)
    a0a2 = a0 * a2
    h1 = np.multiply(a1, -0.5, out=table[10])
    h2 = np.multiply(a1, 0.5 * a1, out=table[11])
    h2 -= a0a2
    h3 = np.multiply(a1, h2, out=table[12])
    h3 += a0a2 * h1
    np.negative(h3, out=h3)
    h4 = np.multiply(a1, h3, out=table[13])
    h4 += a0a2 * h2
    np.negative(h4, out=h4)
    weights = table[_MIN] * table[_MAX] * table[_DIFF_ROW]
    sampled = ((weights * r[:, None, :]).sum(axis=0) * r).sum(axis=0)
    return (_INVERSE_DFT @ sampled).real


def _newton_on_polynomial(u: list, poly: list, steps: int = 2) -> list:
    """
    Refine real roots ``u`` (|u| <= 1e3) of the eliminant by small Newton steps.

    Eigenvalues of the companion matrix lose accuracy for roots in a cluster (two modes
    close to merging, near a singular pose), while the polynomial itself is accurate; a
    step is taken only when it is a small correction, so that each estimate stays with its
    own root. The polynomial and its derivative are evaluated by Horner's rule.

    :param u: root estimates.
    :param poly: coefficients, constant first.
    """
    high_first = poly[::-1]
    out = []
    for x in u:
        if abs(x) <= 1e3:
            for _ in range(steps):
                p, dp = 0.0, 0.0
                for c in high_first:
                    dp = dp * x + p
                    p = p * x + c
                if dp != 0.0 and abs(p / dp) <= 1e-3 * (1.0 + abs(x)):
                    x -= p / dp
        out.append(x)
    return out


def root_angles(poly: FloatArray, *, imag_tolerance: float = 1e-2) -> FloatArray:
    """
    Angles ``theta_r = 2 atan(u_r)`` (rad) of the real and nearly real roots of the eliminant.

    Roots are companion-matrix eigenvalues (LAPACK dgeev, which balances the matrix); a
    root is kept when ``|Im u| <= imag_tolerance (1 + |u|)``, since nearly double real roots
    split into complex pairs (the caller verifies every candidate). A vanishing leading
    coefficient is a root at infinity: ``theta_r = pi``.

    The bookkeeping around the one LAPACK call is done on Python floats: there are 16
    eigenvalues, where each numpy call would cost more than its arithmetic.

    :param poly: 17 coefficients, constant first.
    :param imag_tolerance: relative size of the imaginary part still taken as real.
    """
    coeffs = poly.tolist()[::-1]                     # highest power first
    big = max(map(abs, coeffs))
    if big == 0.0:
        return np.empty(0)
    lead = 0
    while abs(coeffs[lead]) <= 1e-13 * big:          # roots at infinity: theta = pi
        lead += 1
    thetas = [math.pi] if lead else []
    n = len(coeffs) - 1 - lead
    if n > 0:
        companion = _companion(n)
        c0 = coeffs[lead]
        companion[0] = [-c / c0 for c in coeffs[lead + 1:]]
        # LAPACK dgeev directly: numpy.roots adds about 40 % overhead around it. The
        # transpose has the same eigenvalues and is already in Fortran order (no copy).
        wr, wi = lapack.dgeev(companion.T, compute_vl=0, compute_vr=0, overwrite_a=1)[:2]
        wr, wi = wr.tolist(), wi.tolist()
        # One root of each conjugate pair: both have the same real part.
        kept = [(x, y) for x, y in zip(wr, wi)
                if 0.0 <= y <= imag_tolerance * (1.0 + math.hypot(x, y))]
        u = [x for x, _ in kept]
        # Refine only roots in a cluster (another eigenvalue within 1e-2 relative): there
        # the eigenvalues are inaccurate, elsewhere the angle-space polishing suffices.
        clustered = [k for k, (x, y) in enumerate(kept)
                     if _has_neighbour(x, y, wr, wi, 1e-2 * (1.0 + abs(x)))]
        if clustered:
            refined = _newton_on_polynomial([u[k] for k in clustered], poly.tolist())
            for k, value in zip(clustered, refined):
                u[k] = value
        thetas.extend((2.0 * np.arctan(u)).tolist())
    return np.array(thetas)


def _has_neighbour(x: float, y: float, wr: list, wi: list, radius: float) -> bool:
    """Tell whether another eigenvalue lies within ``radius`` of ``x + i y`` (none equal)."""
    for xj, yj in zip(wr, wi):
        dx = x - xj
        if -radius <= dx <= radius and 0.0 < math.hypot(dx, y - yj) <= radius:
            return True
    return False


_COMPANIONS = {}


def _companion(n: int) -> FloatArray:
    """Return a fresh n x n companion matrix with the ones below the diagonal, first row 0."""
    template = _COMPANIONS.get(n)
    if template is None:
        template = np.zeros((n, n))
        template.reshape(-1)[n::n + 1] = 1.0
        _COMPANIONS[n] = template
    return template.copy()
