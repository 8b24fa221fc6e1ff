# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form forward kinematics of the 6-3 Gough-Stewart platform: every assembly mode.

Geng, Haynes, Lee and Carroll (1992), section 3. The three platform points R, S, T (pairs
0, 1, 2 of ``geometry.pairs``) lie on circles about their base-joint axes; the three side
lengths of the platform triangle give three biquadratics in the tangent half-angles, whose
eliminant is a polynomial of degree 16 in ``u_r`` (:mod:`stewart_ros.core.fk_polynomial`).
Its real roots are found as companion-matrix eigenvalues. For each one, S and T follow from
the sphere-circle intersections ``|R S| = G_RS`` and ``|R T| = G_RT`` solved in angle form
(``A cos + B sin = C``, so a half-angle of pi needs no special case), the pair of branches
with ``|S T| = G_ST`` is kept, a few Newton steps polish the three angles on the original
constraints, and the platform pose follows from R, S, T (:mod:`stewart_ros.core.fk_modes`).
Every candidate is verified against the three sides and all six leg lengths; spurious roots
(complex modes whose real parts come close to the axis, and branches that do not close) are
discarded and double roots merged.

A root of the eliminant at infinity is a half-angle of pi: a vanishing leading coefficient
is detected and ``theta_r = pi`` added as a candidate; large finite roots map to angles
near pi through ``theta = 2 atan(u)``, which is well conditioned there.
"""

from dataclasses import dataclass
import enum
from functools import cached_property
import math

import numpy as np

from stewart_ros.core.fk_modes import ModeRecovery
from stewart_ros.core.fk_polynomial import (circle_frame, eliminant, root_angles,
                                            side_coefficients)
from stewart_ros.core.geometry import StewartGeometry
from stewart_ros.core.shapes import FloatArray, LegLengths


class FKInputError(ValueError):
    """Leg lengths that cannot be used (wrong size, non-finite or not positive)."""


class FKStatus(enum.Enum):
    """Outcome of a closed-form solve."""

    OK = 'ok'                               #: at least one real assembly mode
    NO_REAL_SOLUTION = 'no_real_solution'   #: the lengths admit no real pose
    DEGENERATE = 'degenerate'               #: a leg pair is collinear (a singular pose)


@dataclass(frozen=True)
class ClosedFormResult:
    """
    All real assembly modes for one set of leg lengths.

    Modes are sorted by height of the platform origin (highest first), then by x and y.
    The arrays are formed on first use from ``rows`` (the tracker reads the rows).

    :ivar status: see :class:`FKStatus`.
    :ivar rows: one tuple of 17 floats per mode: position (3), quaternion (4), rotation
        rows (9), residual.
    :ivar polynomial: the 17 coefficients of the eliminant in ``u_r``, constant first
        (empty when no polynomial was formed).
    :ivar reason: human-readable explanation when there is no mode.
    """

    status: FKStatus
    rows: tuple
    polynomial: FloatArray
    reason: str = ''

    @cached_property
    def _table(self) -> FloatArray:
        return np.array(self.rows, dtype=float).reshape(-1, 17)

    @property
    def positions(self) -> FloatArray:
        """Platform origins in the base frame, shape (n, 3), m."""
        return self._table[:, 0:3]

    @property
    def quaternions(self) -> FloatArray:
        """Orientations, x, y, z, w with w >= 0, shape (n, 4)."""
        return self._table[:, 3:7]

    @property
    def rotations(self) -> FloatArray:
        """Rotation matrices R_BP, shape (n, 3, 3)."""
        return self._table[:, 7:16].reshape(-1, 3, 3)

    @property
    def residuals(self) -> FloatArray:
        """Largest leg length error of each mode, shape (n,), m."""
        return self._table[:, 16]

    @property
    def num_modes(self) -> int:
        """Count the real assembly modes found."""
        return len(self.rows)


def check_lengths(lengths) -> LegLengths:
    """
    Six finite, positive leg lengths as a float array.

    :raises FKInputError: naming the offending leg.
    """
    try:
        L = np.asarray(lengths, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise FKInputError(f'leg lengths must be numbers, got {lengths!r}') from err
    if L.shape != (6,):
        raise FKInputError(f'expected 6 leg lengths, got {L.size}')
    values = L.tolist()
    if min(values) > 0.0 and math.isfinite(sum(values)):       # the common case, at once
        return L
    for i, value in enumerate(values):
        if not math.isfinite(value):
            raise FKInputError(f'leg {i + 1}: length {value} is not finite')
        if value <= 0.0:
            raise FKInputError(f'leg {i + 1}: length {value:g} m is not positive')
    return L


def check_lengths_list(lengths) -> list:
    """
    Six finite, positive leg lengths as a list of Python floats (the tracking hot path).

    :raises FKInputError: naming the offending leg (the message of :func:`check_lengths`).
    """
    try:
        values = [float(x) for x in lengths]
    except (TypeError, ValueError):
        return check_lengths(lengths).tolist()
    if len(values) == 6 and min(values) > 0.0 and math.isfinite(sum(values)):
        return values
    return check_lengths(values).tolist()


def _empty(status: FKStatus, reason: str, polynomial=()) -> ClosedFormResult:
    return ClosedFormResult(status, (), np.asarray(polynomial, dtype=float), reason)


class ClosedFormFK:
    """
    All-modes forward kinematics of one 6-3 geometry (per-geometry data precomputed).

    :param geometry: a 6-3 geometry (``geometry.pairs`` not None).
    :raises ValueError: when the geometry is not of the 6-3 class.
    """

    def __init__(self, geometry: StewartGeometry):
        if geometry.pairs is None:
            raise ValueError('closed-form FK needs a 6-3 geometry (platform joints meeting '
                             'pairwise); use the Newton solver for general geometry')
        self.geometry = geometry
        self._pairs = np.array(geometry.pairs)                    # (3, 2)
        b = geometry.base_joints
        self._b_i = b[self._pairs[:, 0]]
        d_vec = b[self._pairs[:, 1]] - self._b_i
        self._d = np.linalg.norm(d_vec, axis=1)
        self._e = d_vec / self._d[:, None]
        frames = [circle_frame(e) for e in self._e]
        self._u = np.array([f[0] for f in frames])
        self._v = np.array([f[1] for f in frames])
        pts = geometry.platform_joints[self._pairs[:, 0]]         # R, S, T in P
        # Sides RS, ST, RT join circles c and d.
        c, d = np.array([0, 1, 0]), np.array([1, 2, 2])
        self._side_frames = np.stack((self._u[c], self._v[c], self._u[d], self._v[d]), axis=1)
        self._frame_dots = np.einsum('sij,skj->sik', self._side_frames[:, 0:2],
                                     self._side_frames[:, 2:4])
        self._sides = np.linalg.norm(pts[c] - pts[d], axis=1)
        self._recovery = ModeRecovery(self._u, self._v, pts, self._sides,
                                      geometry.platform_joints, geometry.base_joints)
        self._scale = max(float(np.abs(b).max()), geometry.characteristic_length)
        # The same data as Python floats for the per-solve arithmetic.
        self._pair_data = tuple(
            (tuple(int(x) for x in pair), tuple(self._b_i[k].tolist()), float(self._d[k]),
             tuple(self._e[k].tolist())) for k, pair in enumerate(self._pairs))
        self._side_data = tuple(
            (int(c[k]), int(d[k]), tuple(tuple(f) for f in self._side_frames[k].tolist()),
             self._frame_dots[k].tolist(), float(self._sides[k])) for k in range(3))

    def solve(self, lengths, **tolerances) -> ClosedFormResult:
        """
        Every real assembly mode for six leg lengths.

        :param lengths: six leg lengths, m, in leg order.
        :param tolerances: keyword arguments of :meth:`solve_checked`, which defaults to:
        :param imag_tolerance: largest ``|Im u| / (1 + |u|)`` of a root taken as real (nearly
            double real roots split into complex pairs; the verification decides).
        :param polish_steps: largest number of Newton steps on the three side constraints
            for candidates whose relative side error exceeds 1e-13.
        :param side_tolerance: largest relative side error ``| |XY|^2 / G^2 - 1 |`` accepted.
        :param length_tolerance: largest leg length error of an accepted mode, m.
        :param duplicate_tolerance: modes whose platform joints are all closer than this (m)
            are merged.
        :param branch_tolerance: largest relative error ``| |ST|^2 / G^2 - 1 |`` of a branch
            pair kept for polishing (loose: roots in a cluster are only accurate to about
            the cube root of the rounding error).
        :raises FKInputError: for lengths that are not six finite positive numbers.
        """
        return self.solve_checked(check_lengths_list(lengths), **tolerances)

    def solve_checked(self, lengths_list: list, *, imag_tolerance: float = 1e-2,
                      polish_steps: int = 6, side_tolerance: float = 1e-9,
                      length_tolerance: float = 1e-7, duplicate_tolerance: float = 1e-7,
                      branch_tolerance: float = 1e-2) -> ClosedFormResult:
        """Return :meth:`solve` for lengths already validated (six positive Python floats)."""
        # Per-pair circles and per-side coefficients in pure Python: three circles and three
        # sides, where numpy's per-call overhead would cost more than the arithmetic.
        centers, radii = [], []
        for k, ((i, j), (bx, by, bz), d, (ex, ey, ez)) in enumerate(self._pair_data):
            li, lj = lengths_list[i], lengths_list[j]
            r = (li * li - lj * lj + d * d) / (2.0 * d)
            m2 = li * li - r * r
            if m2 < 0.0:
                return _empty(FKStatus.NO_REAL_SOLUTION,
                              f'legs {i + 1} and {j + 1} cannot meet: lengths {li:.6g} m and '
                              f'{lj:.6g} m do not close a triangle over their base '
                              f'joints {d:.6g} m apart')
            centers.append((bx + r * ex, by + r * ey, bz + r * ez))
            radii.append(math.sqrt(m2))
        m_min = min(radii)
        if m_min <= 1e-9 * self._scale:
            i, j = self._pairs[radii.index(m_min)]
            return _empty(FKStatus.DEGENERATE, f'legs {i + 1} and {j + 1} are collinear '
                          '(singular configuration): their common point has no circle')
        C = []
        for c, d, frames, dots, side in self._side_data:
            (cx, cy, cz), (dx, dy, dz) = centers[c], centers[d]
            delta = (cx - dx, cy - dy, cz - dz)
            projections = [delta[0] * fx + delta[1] * fy + delta[2] * fz
                           for fx, fy, fz in frames]
            C.append(side_coefficients(delta, radii[c], radii[d], projections, dots, side))
        poly = eliminant(C[0], C[1], C[2])
        thetas = root_angles(poly, imag_tolerance=imag_tolerance)
        if thetas.size == 0:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'the eliminant has no real root: no '
                          'real assembly mode for these lengths', poly)
        modes = self._recovery.modes(
            thetas, centers, radii, lengths_list, branch_tolerance=branch_tolerance,
            polish_steps=polish_steps, side_tolerance=side_tolerance,
            length_tolerance=length_tolerance, duplicate_tolerance=duplicate_tolerance)
        if not modes:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'no real root of the eliminant closes '
                          'the platform triangle with all six lengths: no real assembly mode',
                          poly)
        return ClosedFormResult(FKStatus.OK, tuple(modes), poly)


def solve_closed_form(geometry: StewartGeometry, lengths, **tolerances) -> ClosedFormResult:
    """
    All real assembly modes of a 6-3 platform (see :meth:`ClosedFormFK.solve`).

    Builds the per-geometry data on every call; keep a :class:`ClosedFormFK` for repeated
    solves.
    """
    return ClosedFormFK(geometry).solve(lengths, **tolerances)
