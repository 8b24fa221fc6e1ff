# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Closed-form forward kinematics of the 6-3 Gough-Stewart platform: every assembly mode.

Geng, Haynes, Lee and Carroll (1992), section 3. The three platform points R, S, T (pairs
0, 1, 2 of ``geometry.pairs``) lie on circles about their base-joint axes; the three side
lengths of the platform triangle give three bilinear forms in the circle angles, whose
eliminant is a polynomial of degree 16 in ``u_r``
(:mod:`stewart_ros.core.three_circles.polynomial`).
Its roots are grouped (:mod:`stewart_ros.core.three_circles.roots`), back-substituted on every
branch,
refined by Newton in the three angles and certified (:mod:`stewart_ros.core.three_circles.modes`,
:mod:`stewart_ros.core.three_circles.search`, where the robustness at multiple roots, folds and
half-angles of pi is explained); the platform pose follows from R, S, T
(the frames of the triangle in B and in P), and all six leg lengths are checked on it.

**What is resolved.** Each mode is a certified root of the side equations (or a simple
root closing to rounding); two modes are reported as two when their existence balls are
disjoint, which holds down to a few times ``sqrt(eps)`` (about 1e-8 rad of the circle
angles), because the roots of a near-double pair at distance ``s`` move by ``eps / s`` under
rounding. On the paper's example shortened along leg 1 towards the fold where 8 modes become
6, the two meeting modes are 2.9e-5 rad apart (rotation) at 5e-11 of the lengths from it,
and still two at 1.3e-7 rad (platform joints 5e-8 m apart), one rounding step of the lengths
before it. Closer than 1e-7 rad without a certificate (a double root within rounding), two
points are one mode.
"""

from dataclasses import dataclass
import enum
from functools import cached_property
import math

import numpy as np

from stewart_ros.core.candidates import FKInputError
from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.pose import matrix_to_quaternion_tuple
from stewart_ros.core.shapes import FloatArray, LegLengths
from stewart_ros.core.three_circles.modes import ThreeCircles, triangle_frame
from stewart_ros.core.three_circles.polynomial import circle_frame, eliminant, side_form
from stewart_ros.core.three_circles.roots import root_groups
from stewart_ros.core.three_circles.search import solve_modes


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
        b_i = b[self._pairs[:, 0]]
        d_vec = b[self._pairs[:, 1]] - b_i
        d = np.linalg.norm(d_vec, axis=1)
        e = d_vec / d[:, None]
        frames = [circle_frame(x) for x in e]
        u = np.array([f[0] for f in frames])
        v = np.array([f[1] for f in frames])
        pts = geometry.platform_joints[self._pairs[:, 0]]         # R, S, T in P
        # Sides RS, ST, RT join circles c and d (the order of the eliminant's sides 01, 12,
        # 02).
        c, d2 = np.array([0, 1, 0]), np.array([1, 2, 2])
        side_frames = np.stack((u[c], v[c], u[d2], v[d2]), axis=1)
        frame_dots = np.einsum('sij,skj->sik', side_frames[:, 0:2], side_frames[:, 2:4])
        self._sides = tuple(np.linalg.norm(pts[c] - pts[d2], axis=1).tolist())
        self._scale = max(float(np.abs(b).max()), geometry.characteristic_length)
        # The same data as Python floats for the per-solve arithmetic.
        self._pair_data = tuple(
            (tuple(int(x) for x in pair), tuple(b_i[k].tolist()), float(d[k]),
             tuple(e[k].tolist()), tuple(u[k].tolist()), tuple(v[k].tolist()))
            for k, pair in enumerate(self._pairs))
        self._side_data = tuple(
            (int(c[k]), int(d2[k]), tuple(tuple(f) for f in side_frames[k].tolist()),
             frame_dots[k].tolist(), self._sides[k]) for k in range(3))
        self._a_R = tuple(pts[0].tolist())
        self._frame_P_flat = sum(triangle_frame(*(tuple(p) for p in pts.tolist())), ())
        joints = {}
        for k, (a, bb) in enumerate(zip(geometry.platform_joints.tolist(), b.tolist())):
            joints.setdefault(tuple(a), []).append((k, *bb))
        self._joint_legs = tuple((a, tuple(legs)) for a, legs in joints.items())

    def solve(self, lengths, **tolerances) -> ClosedFormResult:
        """
        Every real assembly mode for six leg lengths.

        :param lengths: six leg lengths, m, in leg order.
        :param tolerances: keyword arguments of :meth:`solve_checked`.
        :raises FKInputError: for lengths that are not six finite positive numbers.
        """
        return self.solve_checked(check_lengths_list(lengths), **tolerances)

    def circles(self, lengths_list: list) -> ThreeCircles | ClosedFormResult:
        """
        Return the circles of R, S, T for validated lengths, or a result saying why not.

        :param lengths_list: six positive leg lengths as Python floats, m.
        :returns: a :class:`~stewart_ros.core.three_circles.modes.ThreeCircles` (circle angles
            measured
            from the per-geometry in-plane frames, which do not change with the lengths), or
            a :class:`ClosedFormResult` with status ``NO_REAL_SOLUTION`` or ``DEGENERATE``.
        """
        centers, radii, mu, mv = [], [], [], []
        for (i, j), (bx, by, bz), d, (ex, ey, ez), (ux, uy, uz), (vx, vy, vz) in \
                self._pair_data:
            li, lj = lengths_list[i], lengths_list[j]
            r = (li * li - lj * lj + d * d) / (2.0 * d)
            m2 = li * li - r * r
            if not m2 < math.inf:                   # inf or NaN: lengths near 1e154 m
                return _empty(FKStatus.NO_REAL_SOLUTION,
                              f'legs {i + 1} and {j + 1}: lengths {li:.6g} m and {lj:.6g} m '
                              'are too large to compute with')
            if m2 < 0.0:
                return _empty(FKStatus.NO_REAL_SOLUTION,
                              f'legs {i + 1} and {j + 1} cannot meet: lengths {li:.6g} m and '
                              f'{lj:.6g} m do not close a triangle over their base '
                              f'joints {d:.6g} m apart')
            m = math.sqrt(m2)
            if m <= 1e-9 * self._scale:
                return _empty(FKStatus.DEGENERATE, f'legs {i + 1} and {j + 1} are collinear '
                              '(singular configuration): their common point has no circle')
            centers.append((bx + r * ex, by + r * ey, bz + r * ez))
            radii.append(m)
            mu.append((m * ux, m * uy, m * uz))
            mv.append((m * vx, m * vy, m * vz))
        forms = []
        for c, d, frames, dots, side in self._side_data:
            (cx, cy, cz), (dx, dy, dz) = centers[c], centers[d]
            delta = (cx - dx, cy - dy, cz - dz)
            projections = [delta[0] * fx + delta[1] * fy + delta[2] * fz
                           for fx, fy, fz in frames]
            forms.append(side_form(delta, radii[c], radii[d], projections, dots, side))
        return ThreeCircles(centers, mu, mv, self._sides, forms, radii)

    def solve_checked(self, lengths_list: list, *, imag_tolerance: float = 0.02,
                      cluster_radius: float = 0.02, polish_steps: int = 12,
                      side_tolerance: float = 1e-13, length_tolerance: float = 1e-7,
                      duplicate_tolerance: float = 1e-7,
                      branch_tolerance: float = 2e-2) -> ClosedFormResult:
        """
        Return :meth:`solve` for lengths already validated (six positive Python floats).

        :param imag_tolerance: largest ``|Im theta|`` (rad) of a root of the eliminant, read
            as a complex angle, that is tried (nearly multiple real roots split into complex
            groups; the certificate decides).
        :param cluster_radius: eigenvalues closer than this (rad) form a group whose mean is
            tried too (a root shared by several modes).
        :param polish_steps: largest number of Newton steps in the three circle angles.
        :param side_tolerance: largest relative side error ``| |XY|^2 / G^2 - 1 |`` of a point
            that cannot be certified (a double root within rounding) and is still accepted.
        :param length_tolerance: largest leg length error of a reported mode, m (a last
            check of the pose, far above the error of a certified mode and of platform
            joints that coincide only to within the 6-3 detection tolerance).
        :param duplicate_tolerance: two uncertified points closer than this (rad, circle
            angles) are one mode; certified modes are told apart by their certificates.
        :param branch_tolerance: largest relative error ``| |ST|^2 / G^2 - 1 |`` of a branch
            pair refined (loose: roots in a group are only accurate to about the cube root
            of the rounding error).
        """
        problem = self.circles(lengths_list)
        if isinstance(problem, ClosedFormResult):
            return problem
        poly = eliminant(*problem.forms)
        groups = root_groups(poly, imag_tolerance=imag_tolerance,
                             cluster_radius=cluster_radius)
        if not groups:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'the eliminant has no real root: no '
                          'real assembly mode for these lengths', poly)
        found = solve_modes(problem, groups, branch_tolerance=branch_tolerance,
                            resolution=duplicate_tolerance, max_steps=polish_steps,
                            uncertified_residual=side_tolerance)
        modes = []
        for mode in found:
            row = self._pose(*problem.points(mode.cs), lengths_list)
            if row[16] <= length_tolerance:
                modes.append(row)
        if not modes:
            return _empty(FKStatus.NO_REAL_SOLUTION, 'no real root of the eliminant closes '
                          'the platform triangle with all six lengths: no real assembly mode',
                          poly)
        modes.sort(key=lambda m: (-m[2], m[0], m[1]))
        return ClosedFormResult(FKStatus.OK, tuple(modes), poly)

    def _pose(self, R, S, T, lengths):
        """
        Pose whose platform points are R, S, T, and its largest leg length error.

        :returns: ``position (3), quaternion (4), rotation rows (9), residual`` as one tuple.
        """
        # Frame of the triangle in B (columns e1 = RS, e2, e3 = RS x RT), inlined.
        rx, ry, rz = R
        x1, y1, z1 = S[0] - rx, S[1] - ry, S[2] - rz
        n = 1.0 / math.sqrt(x1 * x1 + y1 * y1 + z1 * z1)
        x1, y1, z1 = x1 * n, y1 * n, z1 * n
        tx, ty, tz = T[0] - rx, T[1] - ry, T[2] - rz
        x3, y3, z3 = y1 * tz - z1 * ty, z1 * tx - x1 * tz, x1 * ty - y1 * tx
        n = 1.0 / math.sqrt(x3 * x3 + y3 * y3 + z3 * z3)
        x3, y3, z3 = x3 * n, y3 * n, z3 * n
        x2, y2, z2 = y3 * z1 - z3 * y1, z3 * x1 - x3 * z1, x3 * y1 - y3 * x1
        p00, p01, p02, p10, p11, p12, p20, p21, p22 = self._frame_P_flat
        # rot = F_B F_P^T
        m00 = x1 * p00 + x2 * p01 + x3 * p02
        m01 = x1 * p10 + x2 * p11 + x3 * p12
        m02 = x1 * p20 + x2 * p21 + x3 * p22
        m10 = y1 * p00 + y2 * p01 + y3 * p02
        m11 = y1 * p10 + y2 * p11 + y3 * p12
        m12 = y1 * p20 + y2 * p21 + y3 * p22
        m20 = z1 * p00 + z2 * p01 + z3 * p02
        m21 = z1 * p10 + z2 * p11 + z3 * p12
        m22 = z1 * p20 + z2 * p21 + z3 * p22
        ax, ay, az = self._a_R
        px = rx - (m00 * ax + m01 * ay + m02 * az)
        py = ry - (m10 * ax + m11 * ay + m12 * az)
        pz = rz - (m20 * ax + m21 * ay + m22 * az)
        residual = 0.0
        # Legs sharing a platform joint (the 6-3 pairs) share its point in B.
        for (ax, ay, az), legs in self._joint_legs:
            jx = px + m00 * ax + m01 * ay + m02 * az
            jy = py + m10 * ax + m11 * ay + m12 * az
            jz = pz + m20 * ax + m21 * ay + m22 * az
            for k, bx, by, bz in legs:
                sx, sy, sz = jx - bx, jy - by, jz - bz
                error = abs(math.sqrt(sx * sx + sy * sy + sz * sz) - lengths[k])
                if error > residual:
                    residual = error
        t = 1.0 + m00 + m11 + m22
        if t >= 0.25:                        # w is the largest component: directly
            w = 0.5 * math.sqrt(t)
            k = 0.25 / w
            q = ((m21 - m12) * k, (m02 - m20) * k, (m10 - m01) * k, w)
        else:
            q = matrix_to_quaternion_tuple(((m00, m01, m02), (m10, m11, m12),
                                            (m20, m21, m22)))
        return ((px, py, pz) + q
                + (m00, m01, m02, m10, m11, m12, m20, m21, m22, residual))


def solve_closed_form(geometry: StewartGeometry, lengths, **tolerances) -> ClosedFormResult:
    """
    All real assembly modes of a 6-3 platform (see :meth:`ClosedFormFK.solve`).

    Builds the per-geometry data on every call; keep a :class:`ClosedFormFK` for repeated
    solves.
    """
    return ClosedFormFK(geometry).solve(lengths, **tolerances)
