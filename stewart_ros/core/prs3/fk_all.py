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
``-3a(d_i + 2 d_{i+1}) cos alpha`` where ``-3a(d_i + d_{i+1}) cos alpha`` is right).

Geometrically, ``B_i`` moves on the circle of radius ``l`` about the slider ``C_i`` in the
limb plane, ``B_i = C_i + cos(phi_i) (-l e_i) + sin(phi_i) (l e_z)``, and the three joints
keep the distance ``sqrt(3) b``: the problem of three points on three circles that the 6-3
closed form solves too. The same code solves it (:mod:`stewart_ros.core.three_circles.polynomial`,
:mod:`stewart_ros.core.three_circles.roots`, :mod:`stewart_ros.core.three_circles.modes`,
:mod:`stewart_ros.core.three_circles.search`): the degree-16 eliminant in
``t_1 = tan(phi_1 / 2)`` from
17 sampled angles, its eigenvalues read as complex angles, every eigenvalue near the real
circle and the mean of every group of close ones back-substituted on every branch, Newton
in the three leg angles with a Newton-Kantorovich certificate per mode, modes merged only
when one certified root lies in the other's uniqueness ball, and a partner searched across
each fold. At a symmetric input (equal sliders) three modes share each of two roots of the
eliminant, which any eigenvalue solver returns as a triple of eigenvalues spread by about
1e-5 and often complex, differently on every BLAS kernel: a back-substitution of one pair
per real root lost two to four of the eight modes there.

A mode with ``phi_i = pi`` (leg i horizontal, pointing outward) is found like any other: a
root at infinity of the eliminant is the angle pi of a complex-angle eigenvalue.
"""

import math

import numpy as np

from stewart_ros.core.prs3.fk_result import (CONVERGED, mode_from_leg_angles, NO_SOLUTION,
                                             Prs3FKResult)
from stewart_ros.core.three_circles.modes import ThreeCircles
from stewart_ros.core.three_circles.polynomial import eliminant, side_form
from stewart_ros.core.three_circles.roots import root_groups
from stewart_ros.core.three_circles.search import solve_modes

_PAIRS = ((0, 1), (1, 2), (2, 0))
#: Sides of the eliminant (01, 12, 02), as pairs of limbs.
_SIDES = ((0, 1), (1, 2), (0, 2))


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


def leg_circles(geometry, sliders) -> ThreeCircles:
    """
    Return the circles of the three spherical joints for slider positions ``d`` (m).

    Circle i has centre ``C_i = A_i + d_i d0_i``, ``mu_i = -l e_i`` and ``mv_i = l e_z``, so
    that its angle is the leg angle ``phi_i``; every side is ``sqrt(3) b``.
    """
    leg = geometry.leg_length
    centers = tuple(tuple((a + float(d) * r).tolist()) for a, r, d in
                    zip(geometry.rail_points, geometry.rail_directions, sliders))
    mu = tuple(tuple((-leg * e).tolist()) for e in geometry.radial)
    mv = ((0.0, 0.0, leg),) * 3
    side = math.sqrt(3.0) * geometry.platform_radius
    forms = []
    for c, k in _SIDES:
        delta = tuple(x - y for x, y in zip(centers[c], centers[k]))
        e_c, e_k = geometry.radial[c], geometry.radial[k]
        # Unit frames (u, v) = (-e, e_z): projections of delta and the mutual dot products.
        projections = (-float(e_c @ delta), delta[2], -float(e_k @ delta), delta[2])
        dots = ((float(e_c @ e_k), 0.0), (0.0, 1.0))
        forms.append(side_form(delta, leg, leg, projections, dots, side))
    return ThreeCircles(centers, mu, mv, (side, side, side), forms)


def forward_kinematics_all(geometry, sliders, *, imag_tolerance: float = 0.02,
                           cluster_radius: float = 0.02, residual_tolerance: float = 1e-9,
                           polish_iterations: int = 12,
                           merge_tolerance: float = 1e-7) -> Prs3FKResult:
    """
    Find every real assembly mode for slider positions ``d`` (shape (3,), m).

    :param imag_tolerance: largest ``|Im theta|`` (rad) of a root of the eliminant, read as
        a complex angle, that is tried (multiple real roots split into complex groups).
    :param cluster_radius: eigenvalues closer than this (rad) form a group whose mean is
        tried too.
    :param residual_tolerance: largest error of the joint distances ``|B_i B_j| - sqrt(3) b``
        of a reported mode, relative to ``l`` (a last check, far above the error of a
        certified mode).
    :param polish_iterations: largest number of Newton steps in the leg angles.
    :param merge_tolerance: two points that cannot be certified (a double root within
        rounding) and are closer than this (rad) are one mode.
    :returns: status :data:`CONVERGED` with all modes (``index`` None: choose one with
        :func:`~stewart_ros.core.prs3.fk_result.select_mode`), or :data:`NO_SOLUTION`.
    """
    d = np.asarray(sliders, dtype=float).reshape(3)
    if not np.all(np.isfinite(d)):
        return Prs3FKResult(NO_SOLUTION, (), None, 0, math.nan,
                            f'slider positions {d.tolist()} are not finite')
    problem = leg_circles(geometry, d)
    groups = root_groups(eliminant(*problem.forms), imag_tolerance=imag_tolerance,
                         cluster_radius=cluster_radius)
    found = solve_modes(problem, groups, resolution=merge_tolerance,
                        max_steps=polish_iterations)
    modes = [mode_from_leg_angles(geometry, d, np.array(m.angles)) for m in found]
    modes = tuple(sorted((m for m in modes
                          if m.residual <= residual_tolerance * geometry.leg_length),
                         key=lambda m: (not m.physical_branch, -m.position[2])))
    if not modes:
        return Prs3FKResult(NO_SOLUTION, (), None, 0, math.nan,
                            'the sliders admit no assembly of the platform')
    return Prs3FKResult(CONVERGED, modes, None, 0, max(m.residual for m in modes),
                        f'{len(modes)} real assembly modes')
