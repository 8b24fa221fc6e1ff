# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The hexapod's candidate solver of the assembly-mode tracker.

Newton on SO(3) every cycle, every mode in closed form for the 6-3 class, and the
Newton-Kantorovich certificate of uniqueness.
"""

import math

import numpy as np

from stewart_ros.core.candidates import (AUTO, Candidates, CLOSED_FORM, FKInputError, FKSolve,
                                         MEASUREMENT_BOUND_FACTOR, NEWTON, NoCandidates)
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.certificate import UniquenessCertificate
from stewart_ros.core.hexapod.fk.closed_form import check_lengths_list, ClosedFormFK, FKStatus
from stewart_ros.core.hexapod.fk.newton import NewtonFK, NewtonStatus
from stewart_ros.core.pose import pose_distance_rows, quaternion_to_matrix_tuple

_NONE = Candidates([], [], [], [], ())


def base_side(base_points, home_points) -> tuple:
    """
    Find the side of the base on which the platform is mounted, from the home pose.

    The base plane is the least-squares plane of the base joints; its normal ``n`` points
    to the platform joints at home (a platform hanging below a ceiling, standing on a floor
    or fixed to a wall alike). When every platform joint at home lies beyond every base
    joint along ``n`` the rule is that strict one, else the weaker one that the platform
    joints' centroid lies on that side.

    :param base_points: base joints in B, shape (n, 3).
    :param home_points: platform joints in B at the home pose, shape (n, 3).
    :returns: ``(normal, threshold, strict)``: a pose is on the home side when
        ``min(n . x) > threshold`` over its platform joints (``strict``) or ``mean(n . x) >
        threshold``.
    """
    base = np.asarray(base_points, dtype=float)
    home = np.asarray(home_points, dtype=float)
    centroid = base.mean(axis=0)
    normal = np.linalg.svd(base - centroid)[2][-1]
    if normal @ (home.mean(axis=0) - centroid) < 0.0:
        normal = -normal
    top = float((base @ normal).max())
    if float((home @ normal).min()) > top:
        return normal, top, True
    return normal, float(centroid @ normal), False


class StewartFKBackend:
    """
    Hexapod: Newton on SO(3) every cycle, with every mode in closed form for the 6-3 class.

    :param method: ``'auto'`` (closed form for 6-3, Newton otherwise), ``'closed_form'``
        or ``'newton'``.
    """

    #: What :meth:`admissible` requires, for messages.
    admissibility = 'within the limits on the side of the base where the home pose is'
    #: :meth:`certify` can prove a Newton answer unique near the previous pose.
    certifies = True

    def __init__(self, geometry, *, method: str = AUTO, newton_tolerance: float = 1e-10,
                 newton_max_iterations: int = 20):
        if method not in (AUTO, CLOSED_FORM, NEWTON):
            raise ValueError(f'fk_method: unknown method {method!r} (auto, closed_form, '
                             'newton)')
        if method == CLOSED_FORM and not geometry.is_6_3:
            raise ValueError('fk_method: closed_form needs a 6-3 geometry (platform joints '
                             'meeting pairwise); use newton or auto')
        self.geometry = geometry
        self.method = CLOSED_FORM if (method == AUTO and geometry.is_6_3) else (
            NEWTON if method == AUTO else method)
        self.platform_points = geometry.platform_joints
        self.length_scale = geometry.characteristic_length
        self._closed = ClosedFormFK(geometry) if self.method == CLOSED_FORM else None
        self._newton = NewtonFK(geometry)
        self._certificate = UniquenessCertificate(geometry)
        self._options = {'tolerance': newton_tolerance, 'max_iterations': newton_max_iterations}
        # (lengths, anchor version, J^-1 lengths) of the last two measurements mapped, and
        # (rotation, anchor version, distance from the anchor) of the last pose certified.
        self._images = ((None, -1, None), (None, -1, None))
        self._last_found = (None, -1, math.inf)
        home_R = np.array(quaternion_to_matrix_tuple(*geometry.home_quaternion)).reshape(3, 3)
        self._side = base_side(geometry.base_joints,
                               geometry.home_position + geometry.platform_joints @ home_R.T)
        size = max(float(np.abs(geometry.base_joints).max()), self.length_scale,
                   float(geometry.leg_max_length.max()))
        self._bound = MEASUREMENT_BOUND_FACTOR * size

    @property
    def all_modes(self) -> bool:
        """Tell whether every mode can be computed (closed form of the 6-3 class)."""
        return self._closed is not None

    def check(self, lengths) -> list:
        """
        Validate six leg lengths (finite, positive, within reach of any pose).

        :raises FKInputError: naming the leg.
        """
        bound = self._bound
        try:
            values = [float(x) for x in lengths]
        except (TypeError, ValueError):
            values = None
        if (values is not None and len(values) == 6 and min(values) > 0.0
                and max(values) <= bound and math.isfinite(sum(values))):
            return values                   # the common case, at once
        values = check_lengths_list(lengths)
        for i, value in enumerate(values):
            if value > bound:
                raise FKInputError(f'leg {i + 1}: length {value:g} m is beyond any pose '
                                   f'(more than {bound:g} m)')
        return values

    def actuators_at(self, position, rotation_rows) -> list:
        """Return the leg lengths of a pose (position, 9 rotation entries), m."""
        R = np.array(rotation_rows, dtype=float).reshape(3, 3)
        return ik.leg_lengths(self.geometry, np.asarray(position, dtype=float), R).tolist()

    def every_mode(self, L) -> Candidates:
        """
        Return every real assembly mode (closed form).

        :raises NoCandidates: when the lengths admit no real pose.
        """
        cf = self._closed.solve_checked(L)
        if cf.status is not FKStatus.OK:
            raise NoCandidates(cf.reason, real=False)
        rows = cf.rows
        return Candidates([m[0:3] for m in rows], [m[3:7] for m in rows],
                          [m[7:16] for m in rows], [m[16] for m in rows],
                          (None,) * len(rows), every_mode=True)

    def _newton_from(self, L, position, quaternion, where: str, *,
                     reuse_jacobian: bool = False) -> Candidates:
        nr = self._newton.solve(L, position, quaternion, reuse_jacobian=reuse_jacobian,
                                **self._options)
        if nr.status is not NewtonStatus.CONVERGED:
            raise NoCandidates(f'Newton from {where}: {nr.status.value} after '
                               f'{nr.iterations} iterations (residual {nr.residual:.3g} m)')
        # Pure-Python conversion: scipy's costs more than the Newton update itself.
        return Candidates([nr.position], [nr.quaternion],
                          [quaternion_to_matrix_tuple(*nr.quaternion)], [nr.residual], (None,),
                          nr.iterations)

    def cycle(self, L, position, quaternion, branch) -> Candidates:
        """Newton's answer from a seed pose (the predicted or the previous pose)."""
        return self._newton_from(L, position, quaternion, 'the previous pose',
                                 reuse_jacobian=True)

    def _mapped(self, L) -> tuple:
        """
        Return ``J^-1 L`` at the certificate's anchor.

        Kept for the last two measurements (a tracker maps each measurement once as the
        new one and once more as the previous), and for the current anchor only.
        """
        cert = self._certificate
        for entry in self._images:
            if entry[0] is L and entry[1] == cert.version:
                return entry[2]
        image = cert.apply(L)
        self._images = (self._images[-1], (L, cert.version, image))
        return image

    def first_order(self, L_from, L_to, position, quaternion) -> float:
        """
        First-order motion (m, pose metric) of the pose when the legs go from one to the other.

        ``|J^-1 (L_to - L_from)|`` with the Jacobian of the certificate's anchor (set at the
        given pose when there is none, or when it is singular).
        """
        cert = self._certificate
        if not cert.anchored and not cert.set_anchor(position, quaternion):
            return math.inf
        return cert.distance(self._mapped(L_from), self._mapped(L_to))

    def certify(self, L, previous, delta: float, found) -> float | None:
        """
        Prove that ``found`` is the only pose of ``L`` within ``delta`` of ``previous``.

        :param previous: ``(position, quaternion, rotation rows)`` of the previous pose.
        :param found: the same of the solution found (within ``delta`` of ``previous``).
        :returns: a certified lower bound (m) on the distance from ``found`` to any other
            solution of ``L``, or None when no anchor can prove uniqueness; tries the kept
            anchor first, then one at ``previous``.
        """
        cert = self._certificate
        c = self.length_scale
        for attempt in range(2):
            if cert.anchored:
                radii = cert.radii(self._mapped(L))
                if radii is not None:
                    t_star, rho = radii
                    a_p, _, a_R = cert.anchor
                    to_found = pose_distance_rows(a_p, a_R, found[0], found[2], c)
                    # The previous pose was the last one found (same rotation object).
                    last = self._last_found
                    if last[0] is previous[2] and last[1] == cert.version:
                        to_previous = last[2]
                    else:
                        to_previous = pose_distance_rows(a_p, a_R, previous[0], previous[2],
                                                         c)
                    self._last_found = (found[2], cert.version, to_found)
                    # The solution within t* is the one found (up to Newton's tolerance),
                    # and the delta ball about the previous pose lies inside rho.
                    if to_found <= t_star + 1e-9 and to_previous + delta < rho:
                        return rho - to_found
            if attempt == 0 and not cert.set_anchor(previous[0], previous[1]):
                return None
        return None

    def solve(self, L, position, quaternion) -> FKSolve:
        """Every mode in closed form (6-3), else Newton from the seed pose."""
        if self._closed is not None:
            cf = self._closed.solve_checked(L)
            rows = cf.rows
            return FKSolve(CLOSED_FORM, cf.status.value, Candidates(
                [m[0:3] for m in rows], [m[3:7] for m in rows], [m[7:16] for m in rows],
                [m[16] for m in rows], (None,) * len(rows), every_mode=True), cf.reason)
        nr = self._newton.solve(L, position, quaternion, **self._options)
        found = Candidates([nr.position], [nr.quaternion],
                           [quaternion_to_matrix_tuple(*nr.quaternion)], [nr.residual],
                           (None,), nr.iterations) if nr.converged else _NONE
        return FKSolve(NEWTON, nr.status.value, found, iterations=nr.iterations)

    def acquisition(self, L):
        """Return ``(candidates, description)`` for the start-up rule."""
        if self._closed is not None:
            c = self.every_mode(L)
            return c, f'{len(c.residuals)} modes'
        g = self.geometry
        return self._newton_from(L, g.home_position, g.home_quaternion, 'home'), \
            'Newton from home'

    def admissible(self, position, R, branch) -> bool:
        """Within the stroke and cone limits, on the home pose's side of the base."""
        g = self.geometry
        if not ik.solve(g, position, R).within_limits:
            return False
        normal, threshold, strict = self._side
        heights = (position + g.platform_joints @ np.asarray(R).T) @ normal
        return bool((heights.min() if strict else heights.mean()) > threshold)
