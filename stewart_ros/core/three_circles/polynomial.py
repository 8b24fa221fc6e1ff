# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Elimination for three points on three circles: circles, side forms, the degree-16 eliminant.

Both closed-form solvers reduce to one problem. Three points ``X_c`` (c = 0, 1, 2) move on
circles ``X_c(theta) = O_c + cos(theta) mu_c + sin(theta) mv_c`` (``mu_c``, ``mv_c``
orthogonal, of length the radius ``m_c``) and keep the distances ``G_01``, ``G_12``,
``G_02``. For the 6-3 platform (after Geng, Haynes, Lee and Carroll 1992, section 3) the
points are R, S, T, each on the circle of its leg pair about the pair's base axis
(eqs. 3.1-3.2; the frame is built from the axis by vector algebra, :func:`circle_frame`,
not from the paper's acos-based angles, eqs. 3.3-3.4, which drop signs); for the 3-PRS
(Li and Xu 2005) they are the spherical joints, each on the circle its leg sweeps about the
slider in the limb plane.

Each side gives ``|X_c - X_d|^2 - G^2 = w_c^T K w_d`` with ``w = (1, cos, sin)``: a
bilinear form whose 3x3 matrix ``K`` (:func:`side_form`) is a few dot products. With
``u = tan(theta / 2)`` and a factor ``(1 + u_c^2)(1 + u_d^2)`` it is the biquadratic of
eqs. 3.11-3.19 (:func:`side_coefficients`).

**Eliminant.** The resultant in ``u_2`` of sides 12 and 02 is a quartic in ``u_1``, and its
resultant in ``u_1`` with side 01 (a 6x6 Sylvester determinant) vanishes at ``u_0`` of
every assembly mode: a polynomial ``P`` of degree 16 (the paper squares square roots
twice, eqs. 3.20-3.31; resultants are free of its spurious factors). It is not expanded
symbolically: ``P(u) / (1 + u^2)^8`` is a trigonometric polynomial of degree 8 in
``theta_0``, so its values at 17 equispaced angles determine it. Those values come from a
few matrix products over all 17 angles and one batched determinant; one fixed real 17x17
matrix maps them to the monomial coefficients of ``P`` (:data:`INTERPOLATION`: a discrete
Fourier transform composed with the expansion of ``(1 + i u)^(8 + n) (1 - i u)^(8 - n)``,
built once at import from exact integers and correctly rounded sums). The samples are real
angles, so nothing is complex until the eigenvalues.

The roots of the eliminant are found and grouped in :mod:`.roots`, the
modes recovered from them in :mod:`stewart_ros.core.three_circles.modes` and
:mod:`stewart_ros.core.three_circles.search`.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.shapes import FloatArray, Vector3

#: Degree of the eliminant in ``u_0``; one more sample angle than that.
DEGREE = 16
SAMPLES = DEGREE + 1

_ANGLES = [2.0 * math.pi * k / SAMPLES for k in range(SAMPLES)]
#: (1, cos, sin) of the sample angles, shape (3, 17).
_W = np.array([[1.0] * SAMPLES, [math.cos(t) for t in _ANGLES],
               [math.sin(t) for t in _ANGLES]])


def _times_one_plus_i(poly: list, f: int) -> list:
    """Multiply a polynomial with Gaussian-integer coefficients ``(re, im)`` by ``1 + i f u``."""
    out = poly + [(0, 0)]
    for k in range(1, len(out)):
        re, im = poly[k - 1]
        out[k] = (out[k][0] - f * im, out[k][1] + f * re)
    return out


def _interpolation_matrix() -> FloatArray:
    """
    Map the values ``P(u_k) / (1 + u_k^2)^8`` at ``u_k = tan(pi k / 17)`` to coefficients.

    With ``e^(i n theta) = (1 + i u)^(2n) / (1 + u^2)^n``, a trigonometric polynomial
    ``A_0 + sum (A_n cos n theta + B_n sin n theta)`` times ``(1 + u^2)^8`` is
    ``sum Re / Im of (1 + i u)^(8 + n) (1 - i u)^(8 - n)`` weighted by ``A_n``, ``B_n``.
    The Gaussian-integer coefficients are exact; each entry is one correctly rounded sum.
    """
    expansions = []
    for n in range(DEGREE // 2 + 1):
        poly = [(1, 0)]                               # (real, imaginary) integers
        for f in [1] * (8 + n) + [-1] * (8 - n):
            poly = _times_one_plus_i(poly, f)
        expansions.append(poly)
    out = np.empty((SAMPLES, SAMPLES))
    for j in range(SAMPLES):
        for k, t in enumerate(_ANGLES):
            terms = [expansions[0][j][0] / SAMPLES]
            for n in range(1, DEGREE // 2 + 1):
                terms.append(2.0 * expansions[n][j][0] * math.cos(n * t) / SAMPLES)
                terms.append(2.0 * expansions[n][j][1] * math.sin(n * t) / SAMPLES)
            out[j, k] = math.fsum(terms)
    return out


#: Samples to monomial coefficients (constant first) of the eliminant, shape (17, 17).
INTERPOLATION = _interpolation_matrix()

# The sampled rows are a0..a2, x0..x2, y0..y2, w0..w2 (see :func:`eliminant`) and a row of
# ones. Products of pairs of them give the quartic r(u_1) = x^2 - y w, summed over the
# anti-diagonals, and a0..a2 times one: the rows a0..a2, r0..r4 and a zero row, from which
# the Sylvester matrices are gathered. Sums and gathering are one fixed linear map, so one
# matrix product takes the products of pairs at every sample to its Sylvester matrix.
_PAIRS = np.array([[3 + i for i in range(3) for _ in range(3)]
                   + [6 + i for i in range(3) for _ in range(3)] + [0, 1, 2],
                   [3 + j for _ in range(3) for j in range(3)]
                   + [9 + j for _ in range(3) for j in range(3)] + [12, 12, 12]])
_SUMS = np.zeros((9, 21))
_SUMS[0:3, 18:21] = np.eye(3)
for _i in range(3):
    for _j in range(3):
        _SUMS[3 + _i + _j, 3 * _i + _j] = 1.0
        _SUMS[3 + _i + _j, 9 + 3 * _i + _j] = -1.0
# Sylvester matrix of a (degree 2, four shifted rows) and r (degree 4, two shifted rows),
# highest power first: the source row of each entry (8: zero).
_SYLVESTER = np.full((6, 6), 8)
for _i in range(4):
    _SYLVESTER[_i, _i:_i + 3] = [2, 1, 0]
for _i in range(2):
    _SYLVESTER[4 + _i, _i:_i + 5] = [7, 6, 5, 4, 3]
#: Products of pairs (21) to the 36 Sylvester entries, row-major.
_TO_SYLVESTER = np.ascontiguousarray(_SUMS[_SYLVESTER.ravel()].T)
#: (1, cos, sin) of the sample angles as rows, shape (17, 3).
_W_ROWS = np.ascontiguousarray(_W.T)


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


def side_form(delta, m_c: float, m_d: float, projections, frame_dots, side: float):
    """
    Matrix ``K`` with ``|X_c - X_d|^2 - G^2 = w_c^T K w_d``, ``w = (1, cos, sin)``.

    Pure Python: a few dozen products, where a numpy call would cost more.

    :param delta: ``O_c - O_d``, m.
    :param m_c: radius of the first circle, m.
    :param m_d: radius of the second circle, m.
    :param projections: ``delta . (u_c, v_c, u_d, v_d)`` with the unit in-plane vectors, m.
    :param frame_dots: ``[[u_c . u_d, u_c . v_d], [v_c . u_d, v_c . v_d]]``.
    :param side: side length G, m.
    :returns: three row tuples.
    """
    dx, dy, dz = delta
    pu_c, pv_c, pu_d, pv_d = projections
    (uu, uv), (vu, vv) = frame_dots
    mc2, md2, mcd = 2.0 * m_c, -2.0 * m_d, -2.0 * m_c * m_d
    return ((dx * dx + dy * dy + dz * dz + m_c * m_c + m_d * m_d - side * side,
             md2 * pu_d, md2 * pv_d),
            (mc2 * pu_c, mcd * uu, mcd * uv),
            (mc2 * pv_c, mcd * vu, mcd * vv))


def side_coefficients(delta, m_c: float, m_d: float, projections, frame_dots,
                      side: float) -> list:
    """
    Biquadratic coefficients ``C[a][b]`` of ``|X_c - X_d|^2 - G^2`` for one side.

    ``C = H^T K H`` of :func:`side_form` with ``H`` the change from ``(1, cos, sin)`` to
    powers of the half-angle tangent, ``(1 + u^2) (1, cos, sin) = (1 + u^2, 1 - u^2, 2 u)``.
    Parameters as :func:`side_form`.

    :returns: 3x3 nested lists; entry ``[a][b]`` multiplies ``u_c^a u_d^b``.
    """
    K = side_form(delta, m_c, m_d, projections, frame_dots, side)
    rows = ([x + y for x, y in zip(K[0], K[1])], [2.0 * x for x in K[2]],
            [x - y for x, y in zip(K[0], K[1])])
    return [[r[0] + r[1], 2.0 * r[2], r[0] - r[1]] for r in rows]


def _in_tangent(K, transpose: bool, scale: float = 1.0):
    """Rows (over ``w``) of the coefficients of ``u^0, u^1, u^2`` of ``w_0^T K w``, scaled."""
    if transpose:        # the form as a function of the second angle: K^T w_0 . w
        (k00, k01, k02), (k10, k11, k12), (k20, k21, k22) = K
    else:
        (k00, k10, k20), (k01, k11, k21), (k02, k12, k22) = K
    two = 2.0 * scale
    return ((scale * (k00 + k01), scale * (k10 + k11), scale * (k20 + k21)),
            (two * k02, two * k12, two * k22),
            (scale * (k00 - k01), scale * (k10 - k11), scale * (k20 - k21)))


def eliminant(k_01, k_12, k_02) -> FloatArray:
    """
    Coefficients of the degree-16 eliminant in ``u_0 = tan(theta_0 / 2)``, constant first.

    :param k_01: side form (:func:`side_form`) of side 01, first index circle 0.
    :param k_12: side form of side 12, first index circle 1.
    :param k_02: side form of side 02, first index circle 0.
    :returns: 17 real coefficients; the polynomial vanishes at ``u_0`` of every real and
        complex solution. Each form is scaled to a largest entry of 1 first (the resultant
        is homogeneous in each: the roots do not change, nothing overflows); all zero when
        a form is not finite.
    """
    scales = []
    for K in (k_01, k_12, k_02):
        big = max(map(abs, (*K[0], *K[1], *K[2])))
        if not 0.0 < big < math.inf:
            return np.zeros(SAMPLES)
        scales.append(1.0 / big)
    # At each sample angle theta_0, side 01 is a quadratic a(u_1) and side 02 a quadratic
    # q(u_2); their coefficients are rows over w_0 = (1, cos, sin).
    A = _in_tangent(k_01, True, scales[0])
    q0, q1, q2 = _in_tangent(k_02, True, scales[2])
    # Side 12 as a biquadratic C[s][t] in (u_1, u_2): C = P K P^T.
    (k00, k01, k02), (k10, k11, k12), (k20, k21, k22) = k_12
    f = scales[1]
    pk = ((f * (k00 + k10), f * (k01 + k11), f * (k02 + k12)),
          (2.0 * f * k20, 2.0 * f * k21, 2.0 * f * k22),
          (f * (k00 - k10), f * (k01 - k11), f * (k02 - k12)))
    C = [(r0 + r1, 2.0 * r2, r0 - r1) for r0, r1, r2 in pk]
    # Resultant in u_2 of side 12 (coefficients f_k(u_1) = sum_s C[s][k] u_1^s) and side
    # 02: (f2 q0 - f0 q2)^2 - (f2 q1 - f1 q2)(f1 q0 - f0 q1) = x^2 - y w, with brackets
    # x_s = C[s][2] q0 - C[s][0] q2, y_s = C[s][2] q1 - C[s][1] q2,
    # w_s = C[s][1] q0 - C[s][0] q1 linear in the sampled q.
    rows = [*A[0], *A[1], *A[2]]
    for ka, kb, qa, qb in ((2, 0, q0, q2), (2, 1, q1, q2), (1, 0, q0, q1)):
        for c in C:
            ca, cb = c[ka], c[kb]
            rows += (ca * qa[0] - cb * qb[0], ca * qa[1] - cb * qb[1], ca * qa[2] - cb * qb[2])
    rows += (1.0, 0.0, 0.0)
    values = _W_ROWS @ np.fromiter(rows, float, 39).reshape(13, 3).T      # (17, 13)
    factors = values[:, _PAIRS]                                          # (17, 2, 21)
    sylvester = (factors[:, 0] * factors[:, 1]) @ _TO_SYLVESTER         # (17, 36)
    return INTERPOLATION @ np.linalg.det(sylvester.reshape(SAMPLES, 6, 6))
