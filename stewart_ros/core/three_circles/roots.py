# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Roots of the eliminant of :mod:`.polynomial`, as complex angles, grouped.

The real roots are among the eigenvalues of the companion matrix (one LAPACK
``dgeev`` call, which balances it). Each eigenvalue ``z`` is read as a complex angle
``theta = 2 atan(z)``: ``tanh |Im theta| = 2 |Im z| / (1 + |z|^2)`` measures how far it is
from a real mode, uniformly on the whole circle (a root at infinity is ``theta = pi``, with
no special case, except a leading coefficient that is exactly negligible, where
``theta = pi`` is added). Roots shared by several modes are common: at a symmetric input of
the 3-PRS three modes share each root, and two modes of the paper's 6-3 example share one.
A root of multiplicity ``m`` comes out of any eigenvalue solver as ``m`` eigenvalues on a
circle of radius about ``(kappa eps)^(1/m)`` (1e-5 for a triple root here), often complex,
while their mean is as accurate as a simple root. :func:`root_groups` therefore keeps
every eigenvalue within ``imag_tolerance`` of the real circle, groups eigenvalues closer
than ``cluster_radius`` and adds each group's mean. A group of ``m`` eigenvalues holds at
most ``m`` real modes (each mode is a root, shared roots are multiple), so the search in
it ends once ``m`` are found. Which starts lead to modes is decided by
:mod:`.search` (back-substitution on every branch, Newton in all three
angles, a Newton-Kantorovich certificate for each mode).
"""

from collections import namedtuple
import math

import numpy as np
from scipy.linalg import lapack

from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.three_circles.polynomial import DEGREE

#: A leading coefficient at most this (relative to the largest) is a root at infinity.
LEADING_TOLERANCE = 1e-14

_COMPANIONS = {}


def _companion(n: int) -> FloatArray:
    """Return a fresh n x n companion matrix with the ones below the diagonal, first row 0."""
    template = _COMPANIONS.get(n)
    if template is None:
        template = np.zeros((n, n))
        template.reshape(-1)[n::n + 1] = 1.0
        _COMPANIONS[n] = template
    return template.copy()


def eigen_angles(poly: FloatArray, near: float = math.inf) -> tuple:
    """
    Complex angles ``theta = 2 atan(z)`` of the roots ``z`` of the eliminant.

    :param poly: 17 coefficients, constant first.
    :param near: only eigenvalues with ``|Im theta| <= near`` (rad) are returned.
    :returns: ``(angles, infinite)``: a list of ``(Re theta, Im theta)`` over the
        eigenvalues of the companion matrix (conjugates included), and the number of roots
        put at ``theta = pi`` by negligible leading coefficients.
    """
    coeffs = poly.tolist()
    if not all(map(math.isfinite, coeffs)):
        return [], 0
    big = max(map(abs, coeffs))
    if big == 0.0:
        return [], 0
    n = DEGREE
    while n > 0 and abs(coeffs[n]) <= LEADING_TOLERANCE * big:
        n -= 1
    if n == 0:
        return [], DEGREE
    companion = _companion(n)
    companion[0] = poly[n - 1::-1] / -coeffs[n]
    # LAPACK dgeev directly (numpy.roots adds overhead around it). The transpose has the
    # same eigenvalues and is in Fortran order already.
    wr, wi = lapack.dgeev(companion.T, compute_vl=0, compute_vr=0, overwrite_a=1)[:2]
    out = []
    bound = math.tanh(near) if near < 20.0 else 1.0
    atan2, atanh = math.atan2, math.atanh
    for x, y in zip(wr.tolist(), wi.tolist()):
        if y == 0.0:
            out.append((atan2(2.0 * x, 1.0 - x * x), 0.0))
            continue
        r2 = x * x + y * y
        # tanh(Im theta) = 2 Im z / (1 + |z|^2), of magnitude 1 only at z = +-i.
        t = 2.0 * y / (1.0 + r2)
        if -bound <= t <= bound:
            out.append((atan2(2.0 * x, 1.0 - r2),
                        atanh(t) if -1.0 < t < 1.0 else math.copysign(40.0, t)))
    return out, DEGREE - n


RootGroup = namedtuple('RootGroup', 'starts size low high')
RootGroup.__doc__ = """
Eigenvalues of the eliminant closer than the cluster radius to each other.

:ivar starts: angles ``theta_0`` to try (rad): the group's mean first, then each member
    near the real circle (one of each conjugate pair), then ``Re -+ Im`` of the complex ones.
:ivar size: number of eigenvalues in the group (conjugates included): no more real modes
    than this have ``theta_0`` in it.
:ivar low: smallest real part of a member, rad.
:ivar high: largest real part of a member, rad (``low <= high``, possibly past pi).
"""


def root_groups(poly: FloatArray, *, imag_tolerance: float = 0.02,
                cluster_radius: float = 0.02) -> list:
    """
    Group the eigenvalues of the eliminant near the real circle: where to look for modes.

    Every eigenvalue within ``imag_tolerance`` of the real circle is a start, and the mean
    of every group of eigenvalues closer than ``cluster_radius`` to each other is one too
    (accurate where the members of a multiple root are not); a vanishing leading
    coefficient adds ``pi``. Single roots come first, then the groups, so that the best
    estimates of a shared mode are tried first.

    :param poly: 17 coefficients, constant first.
    :param imag_tolerance: largest ``|Im theta|`` (rad) of a root taken as real.
    :param cluster_radius: distance (rad, complex angle) of eigenvalues of one group.
    :returns: list of :class:`RootGroup`.
    """
    angles, infinite = eigen_angles(poly, imag_tolerance + cluster_radius)
    groups = group_angles(angles, imag_tolerance, cluster_radius)
    if infinite:
        groups.insert(0, RootGroup((math.pi,), infinite, math.pi, math.pi))
    return groups


def group_angles(angles: list, imag_tolerance: float, cluster_radius: float) -> list:
    """
    Group complex angles ``(re, im)`` (rad) as :func:`root_groups` does.

    :returns: :class:`RootGroup` list, single roots first.
    """
    if not angles:
        return []
    order = sorted(angles)
    two_pi, r2 = 2.0 * math.pi, cluster_radius * cluster_radius
    # Runs of neighbours in angle order closer than the radius.
    runs = []
    run = [order[0]]
    t0, s0 = order[0]
    for b in order[1:]:
        t1, s1 = b
        d, e = t1 - t0, s1 - s0
        if d * d + e * e <= r2:
            run.append(b)
        else:
            runs.append(run)
            run = [b]
        t0, s0 = t1, s1
    runs.append(run)
    # The last run continues the first across pi.
    if len(runs) > 1:
        (t0, s0), (t1, s1) = runs[0][0], runs[-1][-1]
        d, e = t0 + two_pi - t1, s0 - s1
        if d * d + e * e <= r2:
            runs[0] = runs.pop() + [(t + two_pi, s) for t, s in runs[0]]
    single, multiple = [], []
    for run in runs:
        n = len(run)
        if n == 1:
            t, s = run[0]
            if -imag_tolerance <= s <= imag_tolerance:
                single.append(RootGroup((t,), 1, t, t))
            continue
        # The mean, the members near the real circle (one of each conjugate pair), and
        # re -+ im of the complex ones: a complex pair re +- i im may stand for two real
        # roots closer than rounding lets the eigenvalues show (at the midpoint the
        # Jacobian is singular, from re +- im Newton reaches each).
        members, pairs, sum_t, sum_s = [], [], 0.0, 0.0
        for t, s in run:
            sum_t += t
            sum_s += s
            if 0.0 <= s <= imag_tolerance:
                members.append(t)
                if s > 0.0:
                    pairs += (t - s, t + s)
        starts = members + pairs
        if -imag_tolerance <= sum_s / n <= imag_tolerance:
            starts.insert(0, sum_t / n)
        if starts:
            multiple.append(RootGroup(tuple(dict.fromkeys(starts)), n, run[0][0],
                                      run[-1][0]))
    return single + multiple


def root_candidates(poly: FloatArray, **tolerances) -> list:
    """Every start of :func:`root_groups` (rad), in its order; same keyword arguments."""
    return [t for group in root_groups(poly, **tolerances) for t in group.starts]
