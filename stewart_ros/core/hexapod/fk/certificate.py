# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Certified uniqueness of a hexapod's forward kinematics near a pose (Newton-Kantorovich).

Around an anchor pose ``X_a`` the pose is written ``p = p_a + y_p``,
``R = exp([y_w / c]) R_a`` with ``c`` the characteristic length, so that the pose metric of
the suite (translation + rotation angle x ``c``) is the norm ``||y|| = |y_p| + |y_w|`` of
the chart coordinates ``y`` (in R^6). The leg lengths ``F(y)`` have the scaled Jacobian
``J`` of :mod:`stewart_ros.core.hexapod.fk.newton` at ``y = 0``; lengths are measured in the max
norm. Kantorovich's theorem (Ortega and Rheinboldt, 12.6.2) then says, for measured lengths
``L``: with ``beta = ||J^-1||`` (max norm to the pose metric), ``eta = ||J^-1 (F(0) - L)||``
and ``K`` a Lipschitz constant of ``F'`` on a ball ``D`` of radius ``r`` about the anchor,
if ``h = beta K eta <= 1/2`` the lengths have exactly one pose within
``t** = (1 + sqrt(1 - 2 h)) / (beta K)`` of the anchor (inside ``D``), and it lies within
``t* = (1 - sqrt(1 - 2 h)) / (beta K)`` of it.

The constants, per leg ``i`` with platform joint ``a_i`` (``|a_i| <= c``), along any line
``y(t)`` with ``||y'|| = 1``: the leg vector moves at ``|s'| <= 1`` (the left Jacobian of
SO(3) has norm 1), its second derivative is only rotational, ``|s''| <= |a_i| / c^2`` for
rotations up to 0.5 rad from the anchor (``r <= c / 2``; the tests check the bound), and
``l'' = (|s'|^2 - (n . s')^2) / l + n . s''``. The bilinear second derivative is bounded
term by term (Cauchy-Schwarz for the first, a symmetric form on R^3 for the second), so
``K = max_i 1 / (l_i - r) + 2 |a_i| / c^2`` with a factor 2 of safety on the rotational
term, ``l_i - r`` the shortest leg i can have inside ``D``. ``beta`` is the exact operator
norm, the largest ``||J^-1 v||`` over the 64 vertices of the max-norm unit ball (a convex
function of ``v`` takes its maximum at a vertex).

For a tracker this answers, without computing every assembly mode, whether the solution it
found is the only one within ``delta`` of the previous pose, and gives a certified lower
bound on the distance to any other mode. The anchor is kept while it certifies (its
Jacobian and inverse are formed once); a measurement it cannot certify gets a new anchor at
the previous pose, and only if that fails too does the tracker fall back to every mode.
"""

import itertools
import math

import numpy as np

from stewart_ros.core.pose import quaternion_to_matrix_tuple

#: Vertices of the max-norm unit ball in R^6, for the exact operator norm of J^-1.
_VERTICES = np.array(list(itertools.product((-1.0, 1.0), repeat=6)))


class UniquenessCertificate:
    """
    Newton-Kantorovich certificate for one hexapod geometry, with its anchor pose.

    :param geometry: any hexapod geometry.
    :param ball_fraction: radius of the ball ``D`` as a fraction of the shortest leg at the
        anchor (capped at half the characteristic length, see the module docstring).
    """

    def __init__(self, geometry, *, ball_fraction: float = 0.25):
        self._legs = tuple((tuple(geometry.platform_joints[i].tolist()),
                            tuple(geometry.base_joints[i].tolist())) for i in range(6))
        self._c = float(geometry.characteristic_length)
        c2 = self._c * self._c
        self._rot_term = tuple(2.0 * math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]) / c2
                               for a, _ in self._legs)
        self._ball_fraction = float(ball_fraction)
        self.anchor = None          # (position, quaternion, rotation rows) of the anchor
        self._inverse = None        # rows of J^-1 (scaled: rotation rows times 1/c)
        self._a_lengths = None      # J^-1 F(0): the anchor's lengths mapped by the inverse
        self._beta_k = math.nan
        self._radius = 0.0
        #: Incremented with every new anchor (for caches of :meth:`apply` results).
        self.version = 0

    @property
    def anchored(self) -> bool:
        """Tell whether an anchor is set."""
        return self.anchor is not None

    def set_anchor(self, position, quaternion) -> bool:
        """
        Form the Jacobian, its inverse and the constants at a pose.

        :returns: False (and no anchor) at a singular pose.
        """
        x, y, z = (float(v) for v in position)
        q = tuple(float(v) for v in quaternion)
        r = quaternion_to_matrix_tuple(*q)
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = r
        c = self._c
        rows, lengths = [], []
        for (ax, ay, az), (bx, by, bz) in self._legs:
            rax = r0 * ax + r1 * ay + r2 * az
            ray = r3 * ax + r4 * ay + r5 * az
            raz = r6 * ax + r7 * ay + r8 * az
            sx, sy, sz = x + rax - bx, y + ray - by, z + raz - bz
            length = math.sqrt(sx * sx + sy * sy + sz * sz)
            nx, ny, nz = sx / length, sy / length, sz / length
            rows.append((nx, ny, nz, (ray * nz - raz * ny) / c, (raz * nx - rax * nz) / c,
                         (rax * ny - ray * nx) / c))
            lengths.append(length)
        J = np.array(rows)
        try:
            inverse = np.linalg.inv(J)
        except np.linalg.LinAlgError:
            self.anchor = None
            return False
        if not np.all(np.isfinite(inverse)):
            self.anchor = None
            return False
        images = _VERTICES @ inverse.T
        beta = float((np.sqrt((images[:, :3] ** 2).sum(axis=1))
                      + np.sqrt((images[:, 3:] ** 2).sum(axis=1))).max())
        radius = min(self._ball_fraction * min(lengths), 0.5 * c)
        K = max(1.0 / (length - radius) + rot for length, rot in zip(lengths, self._rot_term))
        self._inverse = tuple(map(tuple, inverse.tolist()))
        self._a_lengths = self.apply(lengths)
        self._beta_k = beta * K
        self._radius = radius
        self.anchor = ((x, y, z), q, r)
        self.version += 1
        return True

    def apply(self, lengths) -> tuple:
        """Return ``J^-1 lengths`` at the anchor (6 chart coordinates, m)."""
        l0, l1, l2, l3, l4, l5 = lengths
        r0, r1, r2, r3, r4, r5 = self._inverse
        return (r0[0] * l0 + r0[1] * l1 + r0[2] * l2 + r0[3] * l3 + r0[4] * l4 + r0[5] * l5,
                r1[0] * l0 + r1[1] * l1 + r1[2] * l2 + r1[3] * l3 + r1[4] * l4 + r1[5] * l5,
                r2[0] * l0 + r2[1] * l1 + r2[2] * l2 + r2[3] * l3 + r2[4] * l4 + r2[5] * l5,
                r3[0] * l0 + r3[1] * l1 + r3[2] * l2 + r3[3] * l3 + r3[4] * l4 + r3[5] * l5,
                r4[0] * l0 + r4[1] * l1 + r4[2] * l2 + r4[3] * l3 + r4[4] * l4 + r4[5] * l5,
                r5[0] * l0 + r5[1] * l1 + r5[2] * l2 + r5[3] * l3 + r5[4] * l4 + r5[5] * l5)

    @staticmethod
    def distance(a, b) -> float:
        """Pose metric of the difference of two images: ``||a - b||``, m."""
        y0, y1, y2 = a[0] - b[0], a[1] - b[1], a[2] - b[2]
        y3, y4, y5 = a[3] - b[3], a[4] - b[4], a[5] - b[5]
        return math.sqrt(y0 * y0 + y1 * y1 + y2 * y2) + math.sqrt(y3 * y3 + y4 * y4 + y5 * y5)

    @staticmethod
    def norm(y) -> float:
        """Pose metric of chart coordinates: ``|y_p| + |y_w|``, m."""
        y0, y1, y2, y3, y4, y5 = y
        return math.sqrt(y0 * y0 + y1 * y1 + y2 * y2) + math.sqrt(y3 * y3 + y4 * y4 + y5 * y5)

    def radii(self, image) -> tuple | None:
        """
        Existence and uniqueness radii ``(t*, rho)`` for lengths whose image is given.

        :param image: ``J^-1 L`` of the measured lengths (:meth:`apply`).
        :returns: ``t*`` (the solution lies within it of the anchor) and ``rho`` (no other
            solution lies within it of the anchor), m; None when the theorem does not apply.
        """
        eta = self.distance(self._a_lengths, image)
        h = self._beta_k * eta
        if not h <= 0.5:
            return None
        root = math.sqrt(1.0 - 2.0 * h)
        t_star = 2.0 * eta / (1.0 + root)             # (1 - root) / (beta K), no cancellation
        if t_star > self._radius:
            return None
        return t_star, min((1.0 + root) / self._beta_k, self._radius)
