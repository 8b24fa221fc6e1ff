# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The search for every mode of three points on three circles, from the eliminant's roots.

:func:`solve_modes` turns the root groups of :mod:`.roots` into modes of
the problem of :mod:`stewart_ros.core.three_circles.modes`, with the certificates deciding.

The Newton-Kantorovich radii of each refined point decide:

* a start within half the uniqueness radius of a mode already found is not refined (it
  can only lead there: every other root is farther than ``r_unique / 2`` from it);
* a refined point is the same mode as another when its root lies in the other's uniqueness
  ball, and a distinct mode when the two existence balls are disjoint; so two distinct
  modes are never merged, however close, as long as both are certified;
* a group of ``m`` close eigenvalues (:func:`~stewart_ros.core.three_circles.roots.root_groups`)
  holds at most ``m`` modes: the search in it stops when they are found;
* when fewer are found, a mode of the group with a small uniqueness radius (near a fold,
  where two real modes meet and become complex) is searched for a partner: along the
  near-null vector ``v`` of ``J`` (left null vector ``l``) the partner sits at
  ``t = -2 (l . J v) / (l . f''(v, v))``, from where Newton converges to it. Two modes that
  one eigenvalue pair of the eliminant stands for (a near-double root split into a complex
  pair) are both found this way.

A simple root (a group of one eigenvalue: one real mode at most, and no other root near)
is back-substituted and refined from the pair of branches that closes best; its first
evaluation already certifies it when the back-substitution closes (the Kantorovich test
needs only that point's residual and Jacobian), and the one step then taken lands within
the certified ``h eta / 2``.
"""

import math

from stewart_ros.core.three_circles.modes import CircleMode, ThreeCircles, turn

#: Margin (rad) about the span of a group of eigenvalues within which a mode counts as one of
#: the group's (the default cluster radius).
CLUSTER_MARGIN = 0.02


def _adjugate(J):
    (a, b, c), (d, e, f), (g, h, i) = J
    return [[e * i - f * h, c * h - b * i, b * f - c * e],
            [f * g - d * i, a * i - c * g, c * d - a * f],
            [d * h - e * g, b * g - a * h, a * e - b * d]]


def _normalised(x):
    n = math.sqrt(sum(a * a for a in x))
    return None if n == 0.0 else [a / n for a in x]


def _distance(a, b) -> float:
    """Max-norm distance of two angle triples, rad (each difference wrapped)."""
    d0, d1, d2 = abs(a[0] - b[0]), abs(a[1] - b[1]), abs(a[2] - b[2])
    pi, two_pi = math.pi, 2.0 * math.pi
    if d0 > pi:
        d0 = two_pi - d0
    if d1 > pi:
        d1 = two_pi - d1
    if d2 > pi:
        d2 = two_pi - d2
    return max(d0, d1, d2)


def same_mode(a: CircleMode, b: CircleMode, resolution: float) -> bool:
    """
    Tell whether two refined points are one root.

    Both certified: one's root lies in the other's uniqueness ball, or their existence
    balls overlap (then nothing proves two roots). Otherwise (a double root within
    rounding): within ``resolution`` (rad).
    """
    d = _distance(a.angles, b.angles)
    if a.uniqueness > 0.0 and b.uniqueness > 0.0:
        return (d <= a.existence + b.existence or d + a.existence < b.uniqueness
                or d + b.existence < a.uniqueness)
    return d <= resolution


def solve_modes(problem: ThreeCircles, groups, *, branch_tolerance: float = 2e-2,
                resolution: float = 1e-7, partner_radius: float = 2e-3, **refine) -> list:
    """
    Every certified mode reached from the root groups of the eliminant.

    :param problem: the circles and sides.
    :param groups: :class:`~stewart_ros.core.three_circles.polynomial.RootGroup` list (angles of
        circle 0), best estimates first (:func:`~.roots.root_groups`).
    :param branch_tolerance: see :meth:`~.modes.ThreeCircles.branches`.
    :param resolution: distance (rad) within which two uncertified points are one mode.
    :param partner_radius: modes with a uniqueness radius below this (rad), in a group with
        fewer modes than eigenvalues, are searched for a partner across a fold.
    :param refine: keyword arguments of :meth:`~.modes.ThreeCircles.refine`.
    :returns: list of :data:`~stewart_ros.core.three_circles.modes.CircleMode`, in the order found.
    """
    modes = []
    two_pi = 2.0 * math.pi
    branches, refine_mode = problem.branches, problem.refine
    for group in groups:
        if group.size == 1:
            # A simple root: one mode, from the pair of branches that closes best.
            theta = group.starts[0]
            for cs in branches(math.cos(theta), math.sin(theta), branch_tolerance):
                mode = refine_mode(cs, **refine)
                if mode is not None:
                    _add(modes, mode, resolution)
                    break
            continue
        # A mode belongs to the group when its theta_0 is within half a radius of the span.
        low = group.low - 0.5 * CLUSTER_MARGIN
        span = group.high - group.low + CLUSTER_MARGIN
        inside = [m for m in modes if (m.angles[0] - low) % two_pi <= span]
        for theta in group.starts:
            if len(inside) >= group.size:
                break
            for cs in branches(math.cos(theta), math.sin(theta), branch_tolerance):
                # A start in half the uniqueness ball of a mode can only lead there.
                if inside:
                    start = (theta, math.atan2(cs[3], cs[2]), math.atan2(cs[5], cs[4]))
                    if any(_distance(start, m.angles) < 0.5 * m.uniqueness for m in inside):
                        continue
                mode = refine_mode(cs, **refine)
                if mode is not None and _add(modes, mode, resolution):
                    inside = [m for m in modes if (m.angles[0] - low) % two_pi <= span]
        # Fewer modes than roots in a group: two of them may sit across a fold, one
        # eigenvalue (a complex pair) standing for both.
        if group.size > len(inside):
            for mode in inside:
                if 0.0 < mode.uniqueness < partner_radius:
                    other = partner(problem, mode, resolution=resolution)
                    if other is not None:
                        _add(modes, other, resolution)
    return modes


def _add(modes: list, mode: CircleMode, resolution: float) -> bool:
    """
    Add a mode unless it is one already found (then keep the better certified point).

    :returns: whether it was new.
    """
    angles, _, _, existence, uniqueness = mode
    theta = angles[0]
    pi, two_pi = math.pi, 2.0 * math.pi
    for k, (other, _, _, other_existence, other_uniqueness) in enumerate(modes):
        d = abs(theta - other[0])
        if d > pi:
            d = two_pi - d
        # Quick rejection on the first angles alone (the max-norm distance is at least d):
        # beyond every radius that :func:`same_mode` merges within.
        if uniqueness > 0.0 and other_uniqueness > 0.0:
            if (d > existence + other_existence and d + existence >= other_uniqueness
                    and d + other_existence >= uniqueness):
                continue
        elif d > resolution:
            continue
        if not same_mode(mode, modes[k], resolution):
            continue
        if other_uniqueness == 0.0 < uniqueness or (
                uniqueness > 0.0 and existence < other_existence):
            modes[k] = mode
        return False
    modes.append(mode)
    return True


def partner(problem: ThreeCircles, mode: CircleMode, *, resolution: float,
            reach: float = 0.1):
    """
    Look for a second mode near a fold, along the near-null vector of the Jacobian.

    :param problem: the circles and sides.
    :param mode: a certified mode with a small uniqueness radius.
    :param resolution: smallest offset (rad) worth trying.
    :param reach: largest offset (rad) along the null vector.
    :returns: a :data:`CircleMode` or None.
    """
    J, second = _derivatives(problem, mode.cs)
    # Columns of adj(J) are along the right null vector, rows along the left one.
    adj = _adjugate(J)
    col = max(range(3), key=lambda j: sum(adj[i][j] ** 2 for i in range(3)))
    row = max(range(3), key=lambda i: sum(x * x for x in adj[i]))
    v = _normalised([adj[i][col] for i in range(3)])
    ell = _normalised(adj[row])
    if v is None or ell is None:
        return None
    jv = [sum(J[i][j] * v[j] for j in range(3)) for i in range(3)]
    curvature = sum(ell[i] * second(i, v) for i in range(3))
    if curvature == 0.0:
        return None
    t = -2.0 * sum(ell[i] * jv[i] for i in range(3)) / curvature
    if not resolution < abs(t) <= reach:
        return None
    c0, s0, c1, s1, c2, s2 = mode.cs
    start = turn(c0, s0, t * v[0]) + turn(c1, s1, t * v[1]) + turn(c2, s2, t * v[2])
    return problem.refine(start)


def _derivatives(problem: ThreeCircles, cs):
    """Jacobian rows at cs and a function giving ``v^T f_i'' v`` for equation i."""
    pts = [problem.point(k, cs[2 * k], cs[2 * k + 1]) for k in range(3)]
    tangents = [tuple(cs[2 * k] * b - cs[2 * k + 1] * a
                      for a, b in zip(problem.mu[k], problem.mv[k])) for k in range(3)]
    sides = ((0, 1), (1, 2), (0, 2))
    J = [[0.0, 0.0, 0.0] for _ in range(3)]
    for i, ((c, d), g2) in enumerate(zip(sides, problem.g2)):
        w = [p - q for p, q in zip(pts[c], pts[d])]
        J[i][c] = 2.0 * sum(a * b for a, b in zip(w, tangents[c])) / g2
        J[i][d] = -2.0 * sum(a * b for a, b in zip(w, tangents[d])) / g2

    def second(i, v):
        (c, d), g2 = sides[i], problem.g2[i]
        w = [p - q for p, q in zip(pts[c], pts[d])]
        dw = [a * v[c] - b * v[d] for a, b in zip(tangents[c], tangents[d])]
        # X'' = -(X - O): d2w = -(X_c - O_c) v_c^2 + (X_d - O_d) v_d^2
        d2w = [-(p - o) * v[c] ** 2 + (q - r) * v[d] ** 2 for p, o, q, r in
               zip(pts[c], problem.centers[c], pts[d], problem.centers[d])]
        return 2.0 * (sum(a * a for a in dw) + sum(a * b for a, b in zip(w, d2w))) / g2
    return J, second
