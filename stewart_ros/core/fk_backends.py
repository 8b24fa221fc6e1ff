# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Candidate solvers behind the assembly-mode tracker, one per mechanism.

A backend turns measured actuator positions into candidate platform poses: Newton's answer
from the predicted or previous pose every cycle, and every real assembly mode where a closed
form or an elimination exists (at start-up, on demand, or when the Newton answer cannot be
certified unique). :class:`~stewart_ros.core.fk_tracker.FKTracker` then applies the same
delta-neighbourhood rule whatever the mechanism. It asks a backend for:

* ``check``: the measurement as floats, refused when not finite or beyond any pose;
* ``actuators_at``: the actuator positions of a pose (for a tracker started from a pose);
* ``first_order``: how far the pose moves, to first order, when the actuators move from one
  measurement to the next (``|J^-1 dL|`` in the pose metric): the size of the motion;
* ``certify``: whether the solution found is provably the only one near the previous pose
  (hexapod: :mod:`stewart_ros.core.fk_certificate`; None where no certificate exists);
* ``admissible``: the start-up rule's filter (limits, and the side of the base where the
  home pose is).

A candidate may carry a ``branch`` (mechanism-specific data that identifies its assembly
mode, e.g. the leg roots of a 3-PRS), which the tracker hands back to the next Newton solve.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core import ik
from stewart_ros.core.fk_certificate import UniquenessCertificate
from stewart_ros.core.fk_closed_form import (check_lengths_list, ClosedFormFK, FKInputError,
                                             FKStatus)
from stewart_ros.core.fk_newton import NewtonFK, NewtonStatus
from stewart_ros.core.pose import (matrix_to_quaternion_tuple, pose_distance_rows,
                                   quaternion_to_matrix_tuple)
from stewart_ros.core.prs3.fast import fast_kinematics, solve3
from stewart_ros.core.prs3.fk_all import forward_kinematics_all
from stewart_ros.core.prs3.fk_newton import forward_kinematics_newton
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS
from stewart_ros.core.prs3.poses import coordinates_from_pose

CLOSED_FORM = 'closed_form'
NEWTON = 'newton'
AUTO = 'auto'

#: Measured actuator positions beyond this many times the mechanism's size are refused as
#: beyond any pose (finite but absurd values such as 1e308, which overflow the solvers).
MEASUREMENT_BOUND_FACTOR = 10.0


@dataclass(frozen=True)
class Candidates:
    """
    Candidate poses of one measurement, one entry per candidate, in plain Python floats.

    Plain sequences rather than arrays: a tracking cycle has one to a few dozen candidates,
    where numpy's per-call overhead would cost more than the arithmetic done on them.

    :ivar positions: ``(x, y, z)`` of each, m.
    :ivar quaternions: ``(x, y, z, w)`` of each.
    :ivar rotations: the nine row-major entries of each rotation matrix.
    :ivar residuals: largest actuator error of each, m.
    :ivar branches: per-candidate assembly-mode data (or None entries).
    :ivar iterations: Newton iterations spent (0 for a closed form).
    :ivar every_mode: True when these are every real assembly mode of the measurement.
    """

    positions: list
    quaternions: list
    rotations: list
    residuals: list
    branches: tuple
    iterations: int = 0
    every_mode: bool = False

    def arrays(self):
        """Return positions (n, 3), quaternions (n, 4) and rotations (n, 3, 3) as arrays."""
        return (np.array(self.positions, dtype=float).reshape(-1, 3),
                np.array(self.quaternions, dtype=float).reshape(-1, 4),
                np.array(self.rotations, dtype=float).reshape(-1, 3, 3))


class NoCandidates(Exception):
    """No candidate: ``real`` False means the measurement admits no real pose at all."""

    def __init__(self, reason: str, *, real: bool = True):
        super().__init__(reason)
        self.reason = reason
        self.real = real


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


class Prs3FKBackend:
    """
    3-PRS: Newton in ``(z, psi, theta)`` every cycle, all modes by elimination.

    Each candidate's branch is its tuple of leg roots; Newton keeps the roots of the pose it
    starts from. At start-up only modes on the physical yaw branch, with the leg roots the
    mechanism is assembled in (the IK default), on the home pose's side of the base plane,
    are admissible. There is no uniqueness certificate: :meth:`certify` returns None.
    """

    method = NEWTON
    #: Cycles run Newton; every mode is computed at start-up and on demand.
    all_modes = True
    #: No uniqueness certificate (:meth:`certify` returns None).
    certifies = False
    #: What :meth:`admissible` requires, for messages.
    admissibility = ('on the physical branch with the assembled leg roots, on the side of '
                     'the base where the home pose is')

    def __init__(self, geometry, *, newton_tolerance: float = 1e-10,
                 newton_max_iterations: int = 20, roots=None):
        self.geometry = geometry
        self.platform_points = geometry.platform_points
        self.length_scale = geometry.characteristic_length
        self.roots = tuple(DEFAULT_ROOTS if roots is None else roots)
        self._fast = fast_kinematics(geometry)
        self._options = {'tolerance': newton_tolerance, 'max_iterations': newton_max_iterations}
        self._home_side = math.copysign(1.0, float(geometry.home_position[2]))
        # No pose puts a slider farther than this from its rail point (and beyond it the
        # solver's arithmetic would overflow).
        self._bound = MEASUREMENT_BOUND_FACTOR * (geometry.base_radius
                                                  + geometry.platform_radius
                                                  + geometry.leg_length)

    def check(self, sliders) -> list:
        """Validate three finite slider positions; raise FKInputError naming the leg."""
        try:
            d = np.asarray(sliders, dtype=float).reshape(-1)
        except (TypeError, ValueError) as err:
            raise FKInputError(f'slider positions must be numbers, got {sliders!r}') from err
        if d.shape != (3,):
            raise FKInputError(f'expected 3 slider positions, got {d.size}')
        bound = self._bound
        values = d.tolist()
        for i, value in enumerate(values):
            if not math.isfinite(value):
                raise FKInputError(f'leg {i + 1}: slider position {value} is not finite')
            if abs(value) > bound:
                raise FKInputError(f'leg {i + 1}: slider position {value:g} m is beyond any '
                                   f'pose (|d| > {bound:g} m)')
        return values

    def actuators_at(self, position, rotation_rows) -> list:
        """Return the slider positions of a pose's height and tilts (leg roots of the IK)."""
        q = _quaternion_of_rows(rotation_rows)
        z, psi, theta = coordinates_from_pose(position, q)
        return list(self._fast.pose(z, psi, theta, self.roots)[4])

    @staticmethod
    def _candidates(modes, iterations, residuals, every_mode=False) -> Candidates:
        q = [tuple(map(float, m.quaternion)) for m in modes]
        return Candidates([tuple(map(float, m.position)) for m in modes], q,
                          [quaternion_to_matrix_tuple(*x) for x in q],
                          [float(r) for r in residuals], tuple(m.roots for m in modes),
                          iterations, every_mode)

    def cycle(self, d, position, quaternion, branch) -> Candidates:
        """Newton from a seed pose, on the previous pose's leg roots."""
        seed = coordinates_from_pose(position, quaternion)
        r = forward_kinematics_newton(self.geometry, d, seed, roots=branch or self.roots,
                                      **self._options)
        if not r.ok:
            raise NoCandidates(f'Newton from the previous pose: {r.status} ({r.reason})')
        return self._candidates(r.modes, r.iterations, [r.residual])

    def every_mode(self, d) -> Candidates:
        """
        Return every real assembly mode of the sliders (elimination).

        :raises NoCandidates: when the sliders admit no assembly.
        """
        r = forward_kinematics_all(self.geometry, d)
        if not r.modes:
            raise NoCandidates(f'no assembly mode: {r.reason}', real=False)
        return self._candidates(r.modes, 0, [m.residual for m in r.modes], True)

    def first_order(self, d_from, d_to, position, quaternion) -> float:
        """
        First-order motion (m, pose metric) when the sliders go from one to the other.

        ``(dz, dpsi, dtheta) = J^-1 dd`` with the constrained Jacobian at the pose, and the
        full pose (parasitic motion included) at the coordinates so moved; inf where the
        Jacobian is singular or a leg cannot reach.
        """
        z, psi, theta = coordinates_from_pose(position, quaternion)
        out = self._fast.evaluate(z, psi, theta, self.roots)
        if out is None:
            return math.inf
        step = solve3(out[1], [b - a for a, b in zip(d_from, d_to)])
        if step is None:
            return math.inf
        moved = self._fast.pose(z + step[0], psi + step[1], theta + step[2], self.roots)
        here = self._fast.pose(z, psi, theta, self.roots)
        distance = pose_distance_rows(here[0], sum(here[2], ()), moved[0], sum(moved[2], ()),
                                      self.length_scale)
        return distance if math.isfinite(distance) else math.inf

    def certify(self, d, previous, delta: float, found):
        """Return None: no uniqueness certificate exists for the 3-PRS."""
        return None

    def acquisition(self, d):
        """Return every real assembly mode of the sliders, and a description."""
        c = self.every_mode(d)
        return c, f'{len(c.residuals)} modes'

    def admissible(self, position, R, branch) -> bool:
        """On the physical yaw branch, the assembled leg roots, the home side of the base."""
        q = _quaternion_of_rows(np.asarray(R).reshape(9).tolist())
        return bool(abs(q[2]) <= 1e-6 and tuple(branch) == self.roots
                    and position[2] * self._home_side > 0.0)


def _quaternion_of_rows(rows) -> tuple:
    r = tuple(rows)
    return matrix_to_quaternion_tuple((r[0:3], r[3:6], r[6:9]))


def make_backend(geometry, **options):
    """Return the backend for a hexapod or a 3-PRS geometry."""
    if hasattr(geometry, 'platform_joints'):
        return StewartFKBackend(geometry, **options)
    if options.pop('method', AUTO) not in (AUTO, NEWTON):
        raise ValueError('fk_method: a 3-PRS is tracked with newton (every mode at start-up); '
                         'use auto or newton')
    return Prs3FKBackend(geometry, **options)
