# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Independent references for the all-modes forward kinematics: multi-start Newton.

Nothing here uses circles, half-angle tangents, an eliminant or the solvers' code. The
unknowns are the three platform points in the base frame (R, S, T of a 6-3 platform; the
spherical joints B_i of a 3-PRS), nine coordinates; the equations are the distances and
planes that define an assembly, quadratic in the coordinates:

* 6-3: ``|R - b_i|^2 = l_i^2`` for both legs of each pair, and the three sides of the
  platform triangle;
* 3-PRS: ``|B_i - C_i|^2 = l^2`` (the leg on its slider), ``n_i . B_i = 0`` (the limb
  plane) and ``|B_i - B_j|^2 = 3 b^2``.

Newton's method runs from thousands of random starts at once (batched in numpy) and the
converged points are grouped into distinct solutions.
"""

import numpy as np


class DistanceSystem:
    """
    Equations on three unknown points ``X_0, X_1, X_2`` (nine coordinates).

    Each equation is one of ``('point', k, P, d)``: ``|X_k - P|^2 = d^2``;
    ``('plane', k, n, c)``: ``n . X_k = c``; ``('pair', k, m, d)``: ``|X_k - X_m|^2 = d^2``.
    """

    def __init__(self, equations):
        assert len(equations) == 9
        self.equations = equations

    def evaluate(self, x):
        """Residuals (N, 9) and Jacobians (N, 9, 9) at points x (N, 9)."""
        n = x.shape[0]
        X = x.reshape(n, 3, 3)
        F = np.empty((n, 9))
        J = np.zeros((n, 9, 9))
        for row, (kind, k, a, b) in enumerate(self.equations):
            if kind == 'point':
                w = X[:, k] - np.asarray(a)
                F[:, row] = np.einsum('ij,ij->i', w, w) - b * b
                J[:, row, 3 * k:3 * k + 3] = 2.0 * w
            elif kind == 'plane':
                F[:, row] = X[:, k] @ np.asarray(a) - b
                J[:, row, 3 * k:3 * k + 3] = np.asarray(a)
            else:
                w = X[:, k] - X[:, a]
                F[:, row] = np.einsum('ij,ij->i', w, w) - b * b
                J[:, row, 3 * k:3 * k + 3] = 2.0 * w
                J[:, row, 3 * a:3 * a + 3] = -2.0 * w
        return F, J

    def solve(self, starts, *, iterations: int = 60, max_step: float = 0.2,
              tolerance: float = 1e-24, distinct: float = 1e-9):
        """
        Newton from every start; the distinct converged solutions, shape (m, 9).

        :param starts: (N, 9) start points, m.
        :param max_step: largest step (m, max-norm) of one iteration.
        :param tolerance: largest squared residual norm of a converged point (m^4).
        :param distinct: two solutions closer than this (m, max-norm) are one.
        """
        x = np.array(starts, dtype=float)
        for _ in range(iterations):
            F, J = self.evaluate(x)
            ok = np.isfinite(F).all(axis=1) & (np.abs(np.linalg.det(J)) > 1e-300)
            x, F, J = x[ok], F[ok], J[ok]
            step = np.linalg.solve(J, F[:, :, None])[:, :, 0]
            size = np.abs(step).max(axis=1, keepdims=True)
            x = x - step * np.minimum(1.0, max_step / np.maximum(size, 1e-300))
        F, _ = self.evaluate(x)
        x = x[np.einsum('ij,ij->i', F, F) <= tolerance]
        out = []
        for point in x[np.lexsort(x.T[::-1])]:
            if not out or np.abs(np.array(out) - point).max(axis=1).min() > distinct:
                out.append(point)
        return np.array(out).reshape(-1, 9)


def six_three_system(geometry, lengths) -> DistanceSystem:
    """Return the nine equations of a 6-3 platform on R, S, T (pairs of ``geometry.pairs``)."""
    b, a = geometry.base_joints, geometry.platform_joints
    eqs = []
    for k, (i, j) in enumerate(geometry.pairs):
        eqs += [('point', k, b[i], lengths[i]), ('point', k, b[j], lengths[j])]
    points = [a[i] for i, _ in geometry.pairs]
    for k, m in ((0, 1), (1, 2), (0, 2)):
        eqs.append(('pair', k, m, float(np.linalg.norm(points[k] - points[m]))))
    return DistanceSystem(eqs)


def prs3_system(geometry, sliders) -> DistanceSystem:
    """Return the nine equations of a 3-PRS on its spherical joints B_1, B_2, B_3."""
    eqs = []
    centers = geometry.rail_points + np.asarray(sliders)[:, None] * geometry.rail_directions
    for k in range(3):
        eqs += [('point', k, centers[k], geometry.leg_length),
                ('plane', k, geometry.normals[k], 0.0)]
    side = np.sqrt(3.0) * geometry.platform_radius
    eqs += [('pair', 0, 1, side), ('pair', 1, 2, side), ('pair', 0, 2, side)]
    return DistanceSystem(eqs)


def random_starts(rng, center, size: float, count: int):
    """Draw starts for three points: uniform in a cube of half-width ``size`` about ``center``."""
    return (np.tile(np.asarray(center, float), 3)
            + rng.uniform(-size, size, (count, 9)))


def match(found, reference, tolerance: float):
    """
    Compare two sets of solutions (rows of nine coordinates, m).

    :returns: ``(missing, extra)``: reference rows with no found row within ``tolerance``
        (max-norm), and found rows with no reference row within it.
    """
    found, reference = np.asarray(found).reshape(-1, 9), np.asarray(reference).reshape(-1, 9)

    def unmatched(a, b):
        if not len(b):
            return list(a)
        return [x for x in a if np.abs(b - x).max(axis=1).min() > tolerance]
    return unmatched(reference, found), unmatched(found, reference)
