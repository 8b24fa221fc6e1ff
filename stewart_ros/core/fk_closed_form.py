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
constraints, and the platform pose follows from R, S, T. Every candidate is verified against
the three sides and all six leg lengths; spurious roots (complex modes whose real parts come
close to the axis, and branches that do not close) are discarded and double roots merged.

A root of the eliminant at infinity is a half-angle of pi: a vanishing leading coefficient
is detected and ``theta_r = pi`` added as a candidate; large finite roots map to angles
near pi through ``theta = 2 atan(u)``, which is well conditioned there.
"""

from dataclasses import dataclass
import enum
import math

import numpy as np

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

    :ivar status: see :class:`FKStatus`.
    :ivar positions: platform origins in the base frame, shape (n, 3), m.
    :ivar quaternions: orientations, x, y, z, w with w >= 0, shape (n, 4).
    :ivar rotations: rotation matrices R_BP, shape (n, 3, 3).
    :ivar residuals: largest leg length error of each mode, shape (n,), m.
    :ivar polynomial: the 17 coefficients of the eliminant in ``u_r``, constant first
        (empty when no polynomial was formed).
    :ivar reason: human-readable explanation when there is no mode.
    """

    status: FKStatus
    positions: FloatArray
    quaternions: FloatArray
    rotations: FloatArray
    residuals: FloatArray
    polynomial: FloatArray
    reason: str = ''

    @property
    def num_modes(self) -> int:
        """Count the real assembly modes found."""
        return int(self.positions.shape[0])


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
    for i, value in enumerate(L):
        if not math.isfinite(value):
            raise FKInputError(f'leg {i + 1}: length {value} is not finite')
        if value <= 0.0:
            raise FKInputError(f'leg {i + 1}: length {value:g} m is not positive')
    return L


def _empty(status: FKStatus, reason: str, polynomial=()) -> ClosedFormResult:
    return ClosedFormResult(status, np.empty((0, 3)), np.empty((0, 4)), np.empty((0, 3, 3)),
                            np.empty(0), np.asarray(polynomial, dtype=float), reason)


def _cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise cross products of (n, 3) arrays (numpy.cross costs ~40 us per call here)."""
    out = np.empty_like(a)
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _unit_rows(a: FloatArray) -> FloatArray:
    return a / np.sqrt((a * a).sum(axis=1))[:, None]


def _triangle_frames(R: FloatArray, S: FloatArray, T: FloatArray) -> FloatArray:
    """Orthonormal frames (n, 3, 3), columns ``e1 = RS``, ``e2``, ``e3 = RS x RT``."""
    e1 = _unit_rows(S - R)
    e3 = _unit_rows(_cross(e1, T - R))
    F = np.empty((R.shape[0], 3, 3))
    F[:, :, 0] = e1
    F[:, :, 1] = _cross(e3, e1)
    F[:, :, 2] = e3
    return F


def matrices_to_quaternions(R: FloatArray) -> FloatArray:
    """
    Convert rotation matrices (n, 3, 3) to unit quaternions (n, 4), x, y, z, w with w >= 0.

    Shepperd's method, vectorised: a measured hot path, where
    ``scipy.spatial.transform.Rotation.from_matrix`` costs ~150 us for a handful of
    matrices (the tests compare both).
    """
    m00, m11, m22 = R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]
    d = np.empty((R.shape[0], 4))
    d[:, 0] = 1.0 + m00 - m11 - m22
    d[:, 1] = 1.0 - m00 + m11 - m22
    d[:, 2] = 1.0 - m00 - m11 + m22
    d[:, 3] = 1.0 + m00 + m11 + m22
    k = d.argmax(axis=1)
    a = R[:, 2, 1] - R[:, 1, 2]
    b = R[:, 0, 2] - R[:, 2, 0]
    c = R[:, 1, 0] - R[:, 0, 1]
    e = R[:, 0, 1] + R[:, 1, 0]
    f = R[:, 0, 2] + R[:, 2, 0]
    g = R[:, 1, 2] + R[:, 2, 1]
    # Case k is 4 q_k (x, y, z, w); the largest q_k avoids cancellation.
    cases = np.stack((d[:, 0], e, f, a, e, d[:, 1], g, b, f, g, d[:, 2], c, a, b, c, d[:, 3]),
                     axis=1).reshape(-1, 4, 4)
    q = cases[np.arange(R.shape[0]), k]
    q /= np.sqrt((q * q).sum(axis=1))[:, None]
    return np.where(q[:, 3:4] < 0.0, -q, q)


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
        self._points_P = pts
        # Sides RS, ST, RT join circles c and d: O_c - O_d = self._side_of @ centers.
        c, d = np.array([0, 1, 0]), np.array([1, 2, 2])
        self._side_of = np.zeros((3, 3))
        self._side_of[np.arange(3), c] = 1.0
        self._side_of[np.arange(3), d] = -1.0
        self._c, self._dd = c, d
        self._side_frames = np.stack((self._u[c], self._v[c], self._u[d], self._v[d]), axis=1)
        self._frame_dots = np.einsum('sij,skj->sik', self._side_frames[:, 0:2],
                                     self._side_frames[:, 2:4])
        self._sides = np.linalg.norm(pts[c] - pts[d], axis=1)
        self._frame_P = _triangle_frames(pts[None, 0], pts[None, 1], pts[None, 2])[0]
        self._scale = max(float(np.abs(b).max()), geometry.characteristic_length)

    def solve(self, lengths, *, imag_tolerance: float = 1e-2, polish_steps: int = 6,
              side_tolerance: float = 1e-9, length_tolerance: float = 1e-7,
              duplicate_tolerance: float = 1e-7,
              branch_tolerance: float = 1e-2) -> ClosedFormResult:
        """
        Every real assembly mode for six leg lengths.

        :param lengths: six leg lengths, m, in leg order.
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
        L = check_lengths(lengths)
        li, lj = L[self._pairs[:, 0]], L[self._pairs[:, 1]]
        r = (li * li - lj * lj + self._d * self._d) / (2.0 * self._d)
        m2 = li * li - r * r
        for k in range(3):
            if m2[k] < 0.0:
                i, j = self._pairs[k]
                return _empty(FKStatus.NO_REAL_SOLUTION,
                              f'legs {i + 1} and {j + 1} cannot meet: lengths {li[k]:.6g} m and '
                              f'{lj[k]:.6g} m do not close a triangle over their base '
                              f'joints {self._d[k]:.6g} m apart')
        m = np.sqrt(m2)
        if m.min() <= 1e-9 * self._scale:
            k = int(np.argmin(m))
            i, j = self._pairs[k]
            return _empty(FKStatus.DEGENERATE, f'legs {i + 1} and {j + 1} are collinear '
                          '(singular configuration): their common point has no circle')
        centers = self._b_i + r[:, None] * self._e
        delta = self._side_of @ centers
        projections = (self._side_frames @ delta[:, :, None])[:, :, 0]
        C = side_coefficients(delta, m[self._c], m[self._dd], projections, self._frame_dots,
                              self._sides)
        poly = eliminant(C[0], C[1], C[2])
        thetas = root_angles(poly, imag_tolerance=imag_tolerance)
        if thetas.size == 0:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'the eliminant has no real root: no '
                          'real assembly mode for these lengths', poly)
        mu, mv = m[:, None] * self._u, m[:, None] * self._v
        angles = self._back_substitute(thetas, centers, mu, mv, branch_tolerance)
        points, err = self._points(angles, centers, mu, mv)
        for _ in range(polish_steps):
            rough = err > 1e-13
            if not rough.any():
                break
            angles[rough] = self._newton_step(angles[rough], centers, mu, mv)
            points[rough], err[rough] = self._points(angles[rough], centers, mu, mv)
        points = points[err <= side_tolerance]
        if points.shape[0] == 0:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'no real root of the eliminant closes '
                          'the platform triangle: no real assembly mode', poly)
        return self._poses(points, L, poly, length_tolerance, duplicate_tolerance)

    def _back_substitute(self, theta_r, centers, mu, mv, branch_tolerance) -> FloatArray:
        """Candidate angles (n, 3) of R, S, T: RS and RT close exactly, ST nearly."""
        n = theta_r.shape[0]
        R = centers[0] + np.cos(theta_r)[:, None] * mu[0] + np.sin(theta_r)[:, None] * mv[0]
        out = np.empty((n, 2, 2, 3))
        out[..., 0] = theta_r[:, None, None]
        ok = np.ones(n, dtype=bool)
        points = []
        for k, side in ((1, self._sides[0]), (2, self._sides[2])):
            # |R - X_k(theta)|^2 = G^2  <=>  A cos(theta) + B sin(theta) = C
            w = R - centers[k]
            A, B = 2.0 * (w @ mu[k]), 2.0 * (w @ mv[k])
            rho = np.hypot(A, B)
            kappa = ((w * w).sum(axis=1) + mu[k] @ mu[k] - side * side) / np.maximum(rho, 1e-300)
            ok &= np.abs(kappa) <= 1.0 + branch_tolerance
            phi = np.arctan2(B, A)
            half = np.arccos(np.clip(kappa, -1.0, 1.0))
            th = np.empty((n, 2))
            th[:, 0], th[:, 1] = phi + half, phi - half
            points.append(centers[k] + np.cos(th)[..., None] * mu[k]
                          + np.sin(th)[..., None] * mv[k])
            if k == 1:
                out[..., 1] = th[:, :, None]
            else:
                out[..., 2] = th[:, None, :]
        S, T = points
        diff = S[:, :, None, :] - T[:, None, :, :]                 # (n, 2, 2, 3)
        err = np.abs((diff * diff).sum(axis=3) / self._sides[1] ** 2 - 1.0)
        keep = (err <= branch_tolerance) & ok[:, None, None]
        return out[keep]

    def _points(self, angles, centers, mu, mv):
        """R, S, T (n, 3, 3) for angles (n, 3), and the largest relative side error (n,)."""
        X = centers + np.cos(angles)[..., None] * mu + np.sin(angles)[..., None] * mv
        diff = X[:, self._c] - X[:, self._dd]
        err = np.abs((diff * diff).sum(axis=2) / (self._sides * self._sides) - 1.0)
        return X, err.max(axis=1)

    def _newton_step(self, angles, centers, mu, mv) -> FloatArray:
        """One Newton step on ``|XY|^2 = G^2`` for the three sides, in the three angles."""
        cos, sin = np.cos(angles)[..., None], np.sin(angles)[..., None]
        X = centers + cos * mu + sin * mv                                   # (n, 3, 3)
        dX = cos * mv - sin * mu                                      # d X / d theta
        diff = X[:, self._c] - X[:, self._dd]                         # RS, ST, RT
        f = (diff * diff).sum(axis=2) - self._sides * self._sides
        # J = [[a, b, 0], [0, c, d], [e, 0, g]] (side RS, ST, RT against theta_r, _s, _t)
        dots = (diff[:, :, None, :] * dX[:, None, :, :]).sum(axis=3)   # (n, side, angle)
        a, b = 2.0 * dots[:, 0, 0], -2.0 * dots[:, 0, 1]
        c, d = 2.0 * dots[:, 1, 1], -2.0 * dots[:, 1, 2]
        e, g = 2.0 * dots[:, 2, 0], -2.0 * dots[:, 2, 2]
        f0, f1, f2 = f[:, 0], f[:, 1], f[:, 2]
        det = a * c * g + b * d * e
        bad = np.abs(det) <= 1e-300
        det = np.where(bad, 1.0, det)
        step = np.empty_like(angles)
        step[:, 0] = (f0 * c * g - b * f1 * g + b * d * f2) / det
        step[:, 1] = (a * f1 * g - a * d * f2 + f0 * d * e) / det
        step[:, 2] = (a * c * f2 + b * e * f1 - c * e * f0) / det
        step[bad] = 0.0
        return angles - step

    def _poses(self, points, L, poly, length_tolerance, duplicate_tolerance):
        F_B = _triangle_frames(points[:, 0], points[:, 1], points[:, 2])
        rot = F_B @ self._frame_P.T
        pos = points[:, 0] - rot @ self._points_P[0]
        g = self.geometry
        legs = pos[:, None, :] + g.platform_joints @ rot.transpose(0, 2, 1) - g.base_joints
        res = np.abs(np.sqrt((legs * legs).sum(axis=2)) - L).max(axis=1)
        ok = res <= length_tolerance
        if not ok.all():
            pos, rot, res = pos[ok], rot[ok], res[ok]
        if pos.shape[0] == 0:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'no candidate reproduces the six leg '
                          'lengths: no real assembly mode', poly)
        order = np.lexsort((pos[:, 1], pos[:, 0], -pos[:, 2]))
        pos, rot, res = pos[order], rot[order], res[order]
        # Merge duplicates (double roots, or two branches polished onto one mode): compare
        # the platform points, which measures position and orientation together.
        X = points[ok][order].reshape(-1, 9)
        close = np.abs(X[:, None, :] - X[None, :, :]).max(axis=2) <= duplicate_tolerance
        keep = ~np.triu(close, 1).any(axis=0)
        if not keep.all():
            pos, rot, res = pos[keep], rot[keep], res[keep]
        return ClosedFormResult(FKStatus.OK, pos, matrices_to_quaternions(rot), rot, res, poly)


def solve_closed_form(geometry: StewartGeometry, lengths, **tolerances) -> ClosedFormResult:
    """
    All real assembly modes of a 6-3 platform (see :meth:`ClosedFormFK.solve`).

    Builds the per-geometry data on every call; keep a :class:`ClosedFormFK` for repeated
    solves.
    """
    return ClosedFormFK(geometry).solve(lengths, **tolerances)
