# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
All assembly modes of the 3-PRS mechanism for given slider positions (section 2.5).

With ``k_i = a - d_i cos(alpha)`` and ``m_i = d_i sin(alpha)`` the spherical joint of limb
i is ``B_i = (k_i - l cos phi_i) e_i + (m_i + l sin phi_i) e_z``, and ``|B_i B_j|^2 = 3 b^2``
becomes (eq. 33, derived afresh)

    ``e1 c_i c_j + e2 s_i s_j + e3 c_i + e4 s_i + e5 c_j + e6 s_j + e7 = 0``

with ``e1 = l^2``, ``e2 = -2 l^2``, ``e3 = -(2 k_i + k_j) l``, ``e4 = 2 (m_i - m_j) l``,
``e5 = -(k_i + 2 k_j) l``, ``e6 = -e4`` and
``e7 = k_i^2 + k_j^2 + k_i k_j + (m_i - m_j)^2 + 2 l^2 - 3 b^2`` (the printed ``e7`` has
``-3a(d_i + 2 d_{i+1}) cos alpha`` where ``-3a(d_i + d_{i+1}) cos alpha`` is right). With
``t_i = tan(phi_i / 2)`` each equation is biquadratic in ``(t_i, t_j)``. Eliminating ``t_1``
between the (1, 2) and (3, 1) equations and then ``t_3`` with the (2, 3) equation leaves a
polynomial of degree 16 in ``t_2``; instead of expanding the nested resultants symbolically
it is sampled at 17 points on the unit circle and interpolated by a discrete Fourier
transform, which is well conditioned. Each real root is back-substituted, polished by
Newton's method on the original trigonometric equations and kept only if it satisfies them.
"""

import math

import numpy as np

from stewart_ros.core.prs3.fast import solve3
from stewart_ros.core.prs3.fk_result import (CONVERGED, mode_from_leg_angles, NO_SOLUTION,
                                             Prs3FKResult)

_CW = np.array([1.0, 0.0, -1.0])    # (1 + t^2) cos(phi), coefficients of t^0, t^1, t^2
_SW = np.array([0.0, 2.0, 0.0])     # (1 + t^2) sin(phi)
_W = np.array([1.0, 0.0, 1.0])      # 1 + t^2
_PAIRS = ((0, 1), (1, 2), (2, 0))


def pair_coefficients(geometry, sliders) -> list:
    """``(e1, ..., e7)`` of the three joint-distance equations (pairs 12, 23, 31)."""
    a, b, leg = geometry.base_radius, geometry.platform_radius, geometry.leg_length
    c, s = math.cos(geometry.rail_angle), math.sin(geometry.rail_angle)
    k = [a - float(d) * c for d in sliders]
    m = [float(d) * s for d in sliders]
    out = []
    for i, j in _PAIRS:
        dm = m[i] - m[j]
        out.append((leg * leg, -2.0 * leg * leg, -(2.0 * k[i] + k[j]) * leg, 2.0 * dm * leg,
                    -(k[i] + 2.0 * k[j]) * leg, -2.0 * dm * leg,
                    k[i] * k[i] + k[j] * k[j] + k[i] * k[j] + dm * dm + 2.0 * leg * leg
                    - 3.0 * b * b))
    return out


def _biquadratic(e) -> np.ndarray:
    """C with ``sum C[p, q] t_i^p t_j^q`` = the pair equation times (1 + t_i^2)(1 + t_j^2)."""
    e1, e2, e3, e4, e5, e6, e7 = e
    return (e1 * np.outer(_CW, _CW) + e2 * np.outer(_SW, _SW) + e3 * np.outer(_CW, _W)
            + e4 * np.outer(_SW, _W) + e5 * np.outer(_W, _CW) + e6 * np.outer(_W, _SW)
            + e7 * np.outer(_W, _W))


def _convolve(p, q) -> np.ndarray:
    """Products of polynomials row by row: ``(n, a)`` and ``(n, b)`` to ``(n, a + b - 1)``."""
    n, a = p.shape
    out = np.zeros((n, a + q.shape[1] - 1), dtype=np.result_type(p, q))
    for i in range(a):
        out[:, i:i + q.shape[1]] += p[:, i:i + 1] * q
    return out


def univariate_polynomial(C12, C23, C31) -> np.ndarray:
    """Coefficients (increasing powers of ``t_2``, 17 of them) of the eliminant."""
    count = 17
    t2 = np.exp(2j * np.pi * np.arange(count) / count)
    powers = np.stack((np.ones(count), t2, t2 * t2), axis=1)          # (17, 3)
    A = powers @ C12.T                     # (1, 2) equation: sum A[p] t1^p
    D = powers @ C23                       # (2, 3) equation: sum D[q] t3^q
    # (3, 1) equation as a quadratic in t1 whose coefficients B[q] are polynomials in t3.
    B = [np.broadcast_to(C31[:, q], (count, 3)) for q in range(3)]

    def lin(x, y):
        return x[:, None] * y
    r1 = lin(A[:, 2], B[0]) - lin(A[:, 0], B[2])
    r2 = lin(A[:, 2], B[1]) - lin(A[:, 1], B[2])
    r3 = lin(A[:, 1], B[0]) - lin(A[:, 0], B[1])
    res = _convolve(r1, r1) - _convolve(r2, r3)      # resultant in t1: quartic in t3
    # Sylvester matrix of the quartic res(t3) and the quadratic D(t3), highest power first.
    S = np.zeros((count, 6, 6), dtype=complex)
    for r in range(2):
        S[:, r, r:r + 5] = res[:, ::-1]
    for r in range(4):
        S[:, 2 + r, r:r + 3] = D[:, ::-1]
    return (np.fft.fft(np.linalg.det(S)) / count).real


def _residuals(E, phi):
    """Residuals of the three pair equations and their Jacobian in ``phi`` (pure Python)."""
    c = [math.cos(p) for p in phi]
    s = [math.sin(p) for p in phi]
    f = [0.0, 0.0, 0.0]
    J = [[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
    for r, ((i, j), (e1, e2, e3, e4, e5, e6, e7)) in enumerate(zip(_PAIRS, E)):
        f[r] = (e1 * c[i] * c[j] + e2 * s[i] * s[j] + e3 * c[i] + e4 * s[i] + e5 * c[j]
                + e6 * s[j] + e7)
        J[r][i] += -e1 * s[i] * c[j] + e2 * c[i] * s[j] - e3 * s[i] + e4 * c[i]
        J[r][j] += -e1 * c[i] * s[j] + e2 * s[i] * c[j] - e5 * s[j] + e6 * c[j]
    return f, J


def _polish(E, phi, iterations: int):
    """Newton steps on the pair equations; returns ``(phi, largest residual)``."""
    phi = [float(p) for p in phi]
    for _ in range(iterations):
        f, J = _residuals(E, phi)
        step = solve3(J, f)
        if step is None:
            break
        phi = [p - d for p, d in zip(phi, step)]
        if max(abs(d) for d in step) < 1e-15:
            break
    return phi, max(abs(v) for v in _residuals(E, phi)[0])


def _real_roots(coefficients, imag_tolerance: float) -> list:
    c = np.trim_zeros(coefficients, 'b')
    scale = np.max(np.abs(c)) if c.size else 0.0
    if scale == 0.0 or c.size < 2:
        return []
    roots = np.roots(c[::-1] / scale)
    return [float(r.real) for r in roots if abs(r.imag) <= imag_tolerance * (1.0 + abs(r))]


def _quadratic_roots(coefficients) -> list:
    """Real roots of ``c0 + c1 t + c2 t^2`` (pure Python; a tiny ``c2`` leaves the linear)."""
    c0, c1, c2 = (float(c) for c in coefficients)
    if abs(c2) <= 1e-14 * max(abs(c0), abs(c1), 1e-300):
        return [] if c1 == 0.0 else [-c0 / c1]
    disc = c1 * c1 - 4.0 * c2 * c0
    if disc < 0.0:
        # Keep a nearly double root, which rounding can push to a negative discriminant.
        if disc < -1e-10 * c1 * c1:
            return []
        disc = 0.0
    q = -0.5 * (c1 + math.copysign(math.sqrt(disc), c1))
    if q == 0.0:
        return [0.0]
    return [q / c2, c0 / q]


def forward_kinematics_all(geometry, sliders, *, imag_tolerance: float = 1e-5,
                           residual_tolerance: float = 1e-9, polish_iterations: int = 8,
                           merge_tolerance: float = 1e-7,
                           screen_tolerance: float = 1e-4) -> Prs3FKResult:
    """
    Find every real assembly mode for slider positions ``d`` (shape (3,), m).

    A mode with ``phi_2 = pi`` exactly (``t_2`` infinite: leg 2 horizontal, pointing
    outward) is not found; it is a set of measure zero far outside any workspace.

    :param imag_tolerance: relative imaginary part below which a root of the degree-16
        polynomial is treated as real (it is then polished and verified).
    :param residual_tolerance: largest accepted residual of the joint-distance equations,
        relative to ``l^2`` (they are squared distances).
    :param polish_iterations: Newton steps on the trigonometric equations per candidate.
    :param merge_tolerance: leg angle difference (rad) under which two candidates are one.
    :param screen_tolerance: back-substituted candidates whose (3, 1) residual exceeds this
        (relative to ``l^2``) are dropped before polishing.
    :returns: status :data:`CONVERGED` with all modes (``index`` None: choose one with
        :func:`~stewart_ros.core.prs3.fk_result.select_mode`), or :data:`NO_SOLUTION`.
    """
    d = np.asarray(sliders, dtype=float).reshape(3)
    E = pair_coefficients(geometry, d)
    C12, C23, C31 = (_biquadratic(e) for e in E)
    poly = univariate_polynomial(C12, C23, C31)
    scale = geometry.leg_length ** 2
    found = []
    for t2 in _real_roots(poly, imag_tolerance):
        powers = np.array([1.0, t2, t2 * t2])
        for t3 in _quadratic_roots(powers @ C23):
            for t1 in _quadratic_roots(C12 @ powers):
                phi = [2.0 * math.atan(t1), 2.0 * math.atan(t2), 2.0 * math.atan(t3)]
                # The (1, 2) and (2, 3) equations hold by construction; a combination that
                # misses the (3, 1) one by far is not a solution and is not polished.
                if abs(_residuals(E, phi)[0][2]) > screen_tolerance * scale:
                    continue
                phi, res = _polish(E, phi, polish_iterations)
                if not res <= residual_tolerance * scale:
                    continue
                phi = [math.remainder(p, 2.0 * math.pi) for p in phi]
                if all(max(abs(math.remainder(p - q, 2.0 * math.pi)) for p, q in zip(phi, f))
                       > merge_tolerance for f in found):
                    found.append(phi)
    modes = tuple(sorted((mode_from_leg_angles(geometry, d, np.array(phi)) for phi in found),
                         key=lambda m: (not m.physical_branch, -m.position[2])))
    if not modes:
        return Prs3FKResult(NO_SOLUTION, (), None, 0, math.nan,
                            'the sliders admit no assembly of the platform')
    return Prs3FKResult(CONVERGED, modes, None, 0, max(m.residual for m in modes),
                        f'{len(modes)} real assembly modes')
