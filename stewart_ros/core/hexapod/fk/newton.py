# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Iterative forward kinematics of a general (6-6) Gough-Stewart platform: damped Newton.

The unknown is the pose ``(p, R)``; the residual is ``f_i = |p + R a_i - b_i| - L_i``. Its
derivative along a twist increment ``(dp, dtheta)`` of the platform origin, with the
rotation updated on SO(3) as ``R <- exp([dtheta]x) R``, is the inverse-kinematics Jacobian
(:func:`stewart_ros.core.hexapod.ik.jacobian`, rows ``[n_i, (R a_i) x n_i]``). Each iteration
solves ``J (dp, dtheta) = -f`` and takes the step, halving it while the residual does not
decrease (damping), so a seed from the previous control cycle converges in one or two
iterations and a poor seed does not run away.

The leg vectors and Jacobian rows are formed in pure Python (six legs: numpy's per-call
overhead would cost more than the arithmetic) and the 6x6 system goes to LAPACK in one call.
The rows are formed only when another step is needed, so the evaluation that proves
convergence costs one inverse kinematics and nothing more. The rows are those of
:func:`stewart_ros.core.hexapod.ik.jacobian`, which the tests check.

In tracking, where each cycle's seed is within a few nanometres of its answer, a chord step
with the inverse of a Jacobian factorised a few cycles earlier replaces the Newton step
(``reuse_jacobian``): one matrix-vector product instead of a Jacobian and a factorisation.
"""

from dataclasses import dataclass
import enum
import math

import numpy as np
from scipy.linalg import lapack

from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.pose import quaternion_to_matrix_tuple, rotate_by_vector
from stewart_ros.core.shapes import LegLengths


#: A chord step is tried when the seed's leg error is within this many tolerances: there
#: one step with an inverse Jacobian a few cycles old (contraction about 1e-3) converges.
CHORD_FACTOR = 1000.0


class NewtonStatus(enum.Enum):
    """Outcome of a Newton solve."""

    CONVERGED = 'converged'                   #: every leg error below the tolerance
    MAX_ITERATIONS = 'max_iterations'         #: iteration limit reached first
    SINGULAR_JACOBIAN = 'singular_jacobian'   #: the Jacobian lost rank (singular pose)
    DIVERGED = 'diverged'                     #: residual not finite, or no descent found


@dataclass(frozen=True)
class NewtonResult:
    """
    Result of a Newton forward-kinematics solve.

    :ivar status: see :class:`NewtonStatus`.
    :ivar position: platform origin in the base frame, m (the last iterate).
    :ivar quaternion: orientation x, y, z, w (unit, w >= 0).
    :ivar residual: largest leg length error at that pose, m.
    :ivar iterations: number of steps taken (Newton and chord steps).
    :ivar factorizations: number of Jacobians formed and factorised (a chord step reuses
        the inverse of an earlier one).
    """

    status: NewtonStatus
    position: tuple
    quaternion: tuple
    residual: float
    iterations: int
    factorizations: int = 0

    @property
    def converged(self) -> bool:
        """Tell whether the status is CONVERGED."""
        return self.status is NewtonStatus.CONVERGED


_IDENTITY6 = np.eye(6)


def _inverse6(flat: list) -> tuple:
    """Rows of the inverse of the 6x6 matrix with entries ``flat`` (row by row)."""
    return tuple(map(tuple, lapack.dgesv(np.array(flat).reshape(6, 6), _IDENTITY6)[2]
                     .tolist()))


def _solve6(flat: list, b: list, tiny: float):
    """
    Solve the 6x6 system ``A x = b`` (LAPACK dgesv: LU with partial pivoting).

    :param flat: the 36 entries of ``A``, row by row.
    :param b: the right-hand side, 6 entries.
    :param tiny: smallest accepted absolute pivot.
    :returns: the solution list, or None when a pivot of the factorisation is below ``tiny``.
    """
    lu, _, x, _ = lapack.dgesv(np.array(flat).reshape(6, 6), b)
    # The pivots are the diagonal of U (entries 0, 7, ..., 35 of the 6x6 factor).
    pivot = lu.item
    if min(abs(pivot(0)), abs(pivot(7)), abs(pivot(14)), abs(pivot(21)), abs(pivot(28)),
           abs(pivot(35))) <= tiny:
        return None
    return x.tolist()


class NewtonFK:
    """
    Damped Newton forward kinematics for one geometry (precomputed joint tuples).

    :param geometry: any hexapod geometry (6-6 or 6-3).
    """

    def __init__(self, geometry: StewartGeometry):
        self.geometry = geometry
        self._legs = tuple((tuple(geometry.platform_joints[i].tolist()),
                            tuple(geometry.base_joints[i].tolist())) for i in range(6))
        self._length_scale = geometry.characteristic_length
        # The last factorised Jacobian (36 entries) and its inverse, formed on first use.
        self._last_jacobian = self._inverse = None
        self._chord_worked = False

    def residuals(self, lengths, x, y, z, qx, qy, qz, qw):
        """
        Leg errors ``l_i(pose) - L_i`` (m) and Jacobian rows, as lists.

        The rows are ``[n_i, (R a_i) x n_i]`` with the rotation columns scaled by the
        characteristic length, which keeps the elimination well scaled.
        """
        f, legs = self._evaluate(lengths, x, y, z,
                                 quaternion_to_matrix_tuple(qx, qy, qz, qw))
        flat = self._jacobian(legs)
        return f, [flat[k:k + 6] for k in range(0, 36, 6)]

    def _evaluate(self, lengths, x, y, z, r):
        """
        Leg errors (m) at the pose ``(x, y, z)``, ``r`` (row-major rotation entries).

        :returns: the six errors and, per leg, ``(s, |s|, R a)`` flattened to 7 floats, from
            which :meth:`_jacobian` forms the rows without a second inverse kinematics.
        """
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = r
        f = []
        legs = []
        for ((ax, ay, az), (bx, by, bz)), target in zip(self._legs, lengths):
            rax = r0 * ax + r1 * ay + r2 * az
            ray = r3 * ax + r4 * ay + r5 * az
            raz = r6 * ax + r7 * ay + r8 * az
            sx, sy, sz = x + rax - bx, y + ray - by, z + raz - bz
            length = math.sqrt(sx * sx + sy * sy + sz * sz)
            f.append(length - target)
            legs.append((sx, sy, sz, length, rax, ray, raz))
        return f, legs

    def _errors(self, lengths, x, y, z, r) -> list:
        """Leg errors (m) alone, as :meth:`_evaluate` (a chord step needs no Jacobian rows)."""
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = r
        f = []
        for ((ax, ay, az), (bx, by, bz)), target in zip(self._legs, lengths):
            sx = x + r0 * ax + r1 * ay + r2 * az - bx
            sy = y + r3 * ax + r4 * ay + r5 * az - by
            sz = z + r6 * ax + r7 * ay + r8 * az - bz
            f.append(math.sqrt(sx * sx + sy * sy + sz * sz) - target)
        return f

    def _jacobian(self, legs) -> list:
        """Return the 36 entries of the scaled Jacobian, row by row (see :meth:`residuals`)."""
        c = self._length_scale
        flat = []
        for sx, sy, sz, length, rax, ray, raz in legs:
            nx, ny, nz = sx / length, sy / length, sz / length
            flat += (nx, ny, nz, (ray * nz - raz * ny) / c, (raz * nx - rax * nz) / c,
                     (rax * ny - ray * nx) / c)
        return flat

    def solve(self, lengths: LegLengths, position, quaternion, *, tolerance: float = 1e-12,
              max_iterations: int = 20, max_halvings: int = 8,
              singular_tolerance: float = 1e-10, reuse_jacobian: bool = False) -> NewtonResult:
        """
        Pose whose leg lengths are ``lengths``, iterating from the seed pose.

        With ``reuse_jacobian`` (tracking: one solve per control cycle, each seeded close to
        its answer) a seed whose largest leg error is within ``CHORD_FACTOR * tolerance``
        first takes a chord step: the inverse of the Jacobian of this solver's last
        factorisation (formed once, on first use), not a new Jacobian. The step is kept only
        if it lowers the error; the Newton iteration then goes on as usual (a factorisation
        replaces the kept Jacobian), so a stale inverse costs one evaluation, never the
        answer.

        :param lengths: six leg lengths, m (finite, positive; validate before the hot path).
        :param position: seed platform origin in the base frame, m.
        :param quaternion: seed orientation x, y, z, w (normalised here).
        :param tolerance: convergence when every leg error is at most this, m.
        :param max_iterations: largest number of Jacobian solves.
        :param max_halvings: largest number of step halvings per iteration (damping).
        :param singular_tolerance: smallest accepted pivot of the scaled Jacobian (its
            entries are of order 1).
        :param reuse_jacobian: allow the chord step (see above).
        """
        lengths = list(map(float, lengths))
        x, y, z = map(float, position)
        qx, qy, qz, qw = map(float, quaternion)
        n = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
        qx, qy, qz, qw = qx / n, qy / n, qz / n, qw / n
        # When the last tracking solve got by with a chord step this one likely will too:
        # its evaluations then skip the data of the Jacobian rows (formed later if needed).
        lean = reuse_jacobian and self._chord_worked
        r = quaternion_to_matrix_tuple(qx, qy, qz, qw)
        if lean:
            f, legs = self._errors(lengths, x, y, z, r), None
        else:
            f, legs = self._evaluate(lengths, x, y, z, r)
        err = _max_abs(f)
        c = self._length_scale
        status = NewtonStatus.MAX_ITERATIONS
        iterations = factorizations = 0
        self._chord_worked = False
        if (reuse_jacobian and self._last_jacobian is not None and tolerance < err
                <= CHORD_FACTOR * tolerance):
            inverse = self._inverse
            if inverse is None:
                inverse = self._inverse = _inverse6(self._last_jacobian)
            f0, f1, f2, f3, f4, f5 = f
            step = [r0 * f0 + r1 * f1 + r2 * f2 + r3 * f3 + r4 * f4 + r5 * f5
                    for r0, r1, r2, r3, r4, r5 in inverse]
            cand = (x - step[0], y - step[1], z - step[2]) + rotate_by_vector(
                -step[3] / c, -step[4] / c, -step[5] / c, qx, qy, qz, qw)
            f_new = self._errors(lengths, cand[0], cand[1], cand[2],
                                 quaternion_to_matrix_tuple(*cand[3:]))
            err_new = _max_abs(f_new)
            iterations = 1
            if err_new < err:
                (x, y, z, qx, qy, qz, qw), f, legs, err = cand, f_new, None, err_new
                self._chord_worked = err <= tolerance
        while True:
            if not math.isfinite(err):
                status = NewtonStatus.DIVERGED
                break
            if err <= tolerance:
                status = NewtonStatus.CONVERGED
                break
            if iterations >= max_iterations:
                break
            if legs is None:
                f, legs = self._evaluate(lengths, x, y, z,
                                         quaternion_to_matrix_tuple(qx, qy, qz, qw))
            jacobian = self._jacobian(legs)
            step = _solve6(jacobian, f, singular_tolerance)    # J step = f
            iterations += 1
            factorizations += 1
            if step is None:
                status = NewtonStatus.SINGULAR_JACOBIAN
                break
            if reuse_jacobian:
                self._last_jacobian, self._inverse = jacobian, None
            dx, dy, dz = -step[0], -step[1], -step[2]
            wx, wy, wz = -step[3] / c, -step[4] / c, -step[5] / c
            for _ in range(max_halvings + 1):
                cand = (x + dx, y + dy, z + dz) + rotate_by_vector(wx, wy, wz, qx, qy, qz, qw)
                f_new, legs_new = self._evaluate(lengths, cand[0], cand[1], cand[2],
                                                 quaternion_to_matrix_tuple(*cand[3:]))
                err_new = _max_abs(f_new)
                if err_new < err:           # NaN compares False: keep halving
                    break
                dx, dy, dz, wx, wy, wz = 0.5 * dx, 0.5 * dy, 0.5 * dz, 0.5 * wx, 0.5 * wy, 0.5 * wz
            else:
                status = NewtonStatus.DIVERGED
                break
            (x, y, z, qx, qy, qz, qw), f, legs, err = cand, f_new, legs_new, err_new
        if qw < 0.0:
            qx, qy, qz, qw = -qx, -qy, -qz, -qw
        return NewtonResult(status, (x, y, z), (qx, qy, qz, qw), err, iterations,
                            factorizations)


def _max_abs(values) -> float:
    """Return the largest absolute value, inf when any value is not finite."""
    big = max(map(abs, values))
    return big if math.isfinite(sum(values)) else math.inf


def solve_newton(geometry: StewartGeometry, lengths, position, quaternion,
                 **options) -> NewtonResult:
    """
    Newton forward kinematics from a seed (see :meth:`NewtonFK.solve`).

    Builds the per-geometry data on every call; keep a :class:`NewtonFK` for tracking.
    """
    return NewtonFK(geometry).solve(np.asarray(lengths, dtype=float), position, quaternion,
                                    **options)
