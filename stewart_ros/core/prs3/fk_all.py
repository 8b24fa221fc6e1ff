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


def _sylvester(p, q) -> complex:
    """Resultant of two polynomials given by coefficients in increasing powers."""
    m, n = len(p) - 1, len(q) - 1
    S = np.zeros((m + n, m + n), dtype=complex)
    for r in range(n):
        S[r, r:r + m + 1] = p[::-1]
    for r in range(m):
        S[n + r, r:r + n + 1] = q[::-1]
    return np.linalg.det(S)


def univariate_polynomial(C12, C23, C31) -> np.ndarray:
    """Coefficients (increasing powers of ``t_2``, 17 of them) of the eliminant."""
    count = 17
    samples = np.exp(2j * np.pi * np.arange(count) / count)
    values = np.empty(count, dtype=complex)
    # (3, 1) equation as a quadratic in t1 with coefficients polynomial in t3: B[q](t3).
    B = [C31[:, q] for q in range(3)]
    mul = np.polynomial.polynomial.polymul
    sub = np.polynomial.polynomial.polysub
    for k, t2 in enumerate(samples):
        powers = np.array([1.0, t2, t2 * t2])
        A = C12 @ powers                       # (1, 2) equation: sum A[p] t1^p
        D = powers @ C23                       # (2, 3) equation: sum D[q] t3^q
        r1 = sub(A[2] * B[0], A[0] * B[2])
        r2 = sub(A[2] * B[1], A[1] * B[2])
        r3 = sub(A[1] * B[0], A[0] * B[1])
        res = sub(mul(r1, r1), mul(r2, r3))    # resultant in t1, a quartic in t3
        res = np.concatenate((res, np.zeros(5 - len(res))))
        values[k] = _sylvester(res, D)
    return (np.fft.fft(values) / count).real


def _residuals(E, phi):
    c, s = np.cos(phi), np.sin(phi)
    f = np.empty(3)
    J = np.zeros((3, 3))
    for r, ((i, j), e) in enumerate(zip(_PAIRS, E)):
        e1, e2, e3, e4, e5, e6, e7 = e
        f[r] = (e1 * c[i] * c[j] + e2 * s[i] * s[j] + e3 * c[i] + e4 * s[i] + e5 * c[j]
                + e6 * s[j] + e7)
        J[r, i] += -e1 * s[i] * c[j] + e2 * c[i] * s[j] - e3 * s[i] + e4 * c[i]
        J[r, j] += -e1 * c[i] * s[j] + e2 * s[i] * c[j] - e5 * s[j] + e6 * c[j]
    return f, J


def _polish(E, phi, iterations: int):
    for _ in range(iterations):
        f, J = _residuals(E, phi)
        try:
            step = np.linalg.solve(J, f)
        except np.linalg.LinAlgError:
            break
        phi = phi - step
        if np.max(np.abs(step)) < 1e-15:
            break
    return phi, float(np.max(np.abs(_residuals(E, phi)[0])))


def _real_roots(coefficients, imag_tolerance: float) -> list:
    c = np.trim_zeros(coefficients, 'b')
    scale = np.max(np.abs(c)) if c.size else 0.0
    if scale == 0.0 or c.size < 2:
        return []
    roots = np.roots(c[::-1] / scale)
    return [float(r.real) for r in roots if abs(r.imag) <= imag_tolerance * (1.0 + abs(r))]


def _quadratic_roots(coefficients) -> list:
    c = np.trim_zeros(np.asarray(coefficients, dtype=float), 'b')
    if c.size < 2:
        return []
    roots = np.roots(c[::-1])
    return [float(r.real) for r in roots if abs(r.imag) <= 1e-6 * (1.0 + abs(r))]


def forward_kinematics_all(geometry, sliders, *, imag_tolerance: float = 1e-5,
                           residual_tolerance: float = 1e-9, polish_iterations: int = 8,
                           merge_tolerance: float = 1e-7) -> Prs3FKResult:
    """
    Every real assembly mode for slider positions ``d`` (shape (3,), m).

    :param imag_tolerance: relative imaginary part below which a root of the degree-16
        polynomial is treated as real (it is then polished and verified).
    :param residual_tolerance: largest accepted residual of the joint-distance equations,
        relative to ``l^2`` (they are squared distances).
    :param polish_iterations: Newton steps on the trigonometric equations per candidate.
    :param merge_tolerance: leg angle difference (rad) under which two candidates are one.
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
                phi = 2.0 * np.arctan(np.array([t1, t2, t3]))
                phi, res = _polish(E, phi, polish_iterations)
                if not res <= residual_tolerance * scale:
                    continue
                phi = np.angle(np.exp(1j * phi))
                if all(np.max(np.abs(np.angle(np.exp(1j * (phi - f))))) > merge_tolerance
                       for f in found):
                    found.append(phi)
    modes = tuple(sorted((mode_from_leg_angles(geometry, d, phi) for phi in found),
                         key=lambda m: (not m.physical_branch, -m.position[2])))
    if not modes:
        return Prs3FKResult(NO_SOLUTION, (), None, 0, math.nan,
                            'the sliders admit no assembly of the platform')
    return Prs3FKResult(CONVERGED, modes, None, 0, max(m.residual for m in modes),
                        f'{len(modes)} real assembly modes')
