# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Candidate solvers behind the assembly-mode tracker, one per mechanism.

A backend turns measured actuator positions into candidate platform poses: every real
assembly mode where a closed form or an elimination exists, or Newton's answer from the
previous pose. :class:`~stewart_ros.core.fk_tracker.FKTracker` then applies the same
delta-neighbourhood rule whatever the mechanism. A candidate may carry a ``branch``
(mechanism-specific data that identifies its assembly mode, e.g. the leg roots of a 3-PRS),
which the tracker hands back to the next Newton solve.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core import ik
from stewart_ros.core.fk_closed_form import (check_lengths_list, ClosedFormFK, FKInputError,
                                             FKStatus)
from stewart_ros.core.fk_newton import NewtonFK, NewtonStatus
from stewart_ros.core.pose import quaternion_to_matrix_tuple

CLOSED_FORM = 'closed_form'
NEWTON = 'newton'
AUTO = 'auto'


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
    """

    positions: list
    quaternions: list
    rotations: list
    residuals: list
    branches: tuple
    iterations: int = 0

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


class StewartFKBackend:
    """
    Hexapod: all modes in closed form (6-3 class) or Newton on SO(3) (any geometry).

    :param method: ``'auto'`` (closed form for 6-3, Newton otherwise), ``'closed_form'``
        or ``'newton'``.
    """

    #: What :meth:`admissible` requires, for messages.
    admissibility = 'within the limits with the platform above the base'

    @property
    def all_modes(self) -> bool:
        """Tell whether a cycle returns every mode (closed form) rather than Newton's answer."""
        return self._closed is not None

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
        self._closed = ClosedFormFK(geometry) if self.method == CLOSED_FORM else None
        self._newton = NewtonFK(geometry)
        self._options = {'tolerance': newton_tolerance, 'max_iterations': newton_max_iterations}

    def check(self, lengths) -> list:
        """Validate six leg lengths (finite, positive); raise FKInputError naming the leg."""
        return check_lengths_list(lengths)

    def _all_modes(self, L) -> Candidates:
        cf = self._closed.solve_checked(L)
        if cf.status is not FKStatus.OK:
            raise NoCandidates(cf.reason, real=False)
        rows = cf.rows
        return Candidates([m[0:3] for m in rows], [m[3:7] for m in rows],
                          [m[7:16] for m in rows], [m[16] for m in rows],
                          (None,) * len(rows))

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
        """Candidates of a tracking cycle from the previous (or predicted) pose."""
        if self._closed is not None:
            return self._all_modes(L)
        return self._newton_from(L, position, quaternion, 'the previous pose',
                                 reuse_jacobian=True)

    def acquisition(self, L):
        """Return ``(candidates, description)`` for the start-up rule."""
        if self._closed is not None:
            c = self._all_modes(L)
            return c, f'{len(c.residuals)} modes'
        g = self.geometry
        return self._newton_from(L, g.home_position, g.home_quaternion, 'home'), \
            'Newton from home'

    def admissible(self, position, R, branch) -> bool:
        """Within the stroke and cone limits, every platform joint above every base joint."""
        g = self.geometry
        if not ik.solve(g, position, R).within_limits:
            return False
        joints_z = position[2] + g.platform_joints @ R[2]
        return bool(joints_z.min() > g.base_joints[:, 2].max())


class Prs3FKBackend:
    """
    3-PRS: Newton in ``(z, psi, theta)`` from the previous pose, all modes at start-up.

    Each candidate's branch is its tuple of leg roots; Newton keeps the roots of the pose it
    starts from. At start-up only modes on the physical yaw branch, with the leg roots the
    mechanism is assembled in (the IK default), are admissible.
    """

    method = NEWTON
    #: Cycles run Newton from the previous pose (every mode only at start-up).
    all_modes = False
    #: What :meth:`admissible` requires, for messages.
    admissibility = 'on the physical branch with the assembled leg roots above the base'

    def __init__(self, geometry, *, newton_tolerance: float = 1e-10,
                 newton_max_iterations: int = 20, roots=None):
        from stewart_ros.core.prs3.motion import DEFAULT_ROOTS
        self.geometry = geometry
        self.platform_points = geometry.platform_points
        self.roots = tuple(DEFAULT_ROOTS if roots is None else roots)
        self._options = {'tolerance': newton_tolerance, 'max_iterations': newton_max_iterations}

    def check(self, sliders) -> np.ndarray:
        """Validate three finite slider positions; raise FKInputError naming the leg."""
        try:
            d = np.asarray(sliders, dtype=float).reshape(-1)
        except (TypeError, ValueError) as err:
            raise FKInputError(f'slider positions must be numbers, got {sliders!r}') from err
        if d.shape != (3,):
            raise FKInputError(f'expected 3 slider positions, got {d.size}')
        g = self.geometry
        # No pose puts a slider farther than this from its rail point (and beyond it the
        # solver's arithmetic would overflow).
        bound = 10.0 * (g.base_radius + g.platform_radius + g.leg_length)
        for i, value in enumerate(d):
            if not math.isfinite(value):
                raise FKInputError(f'leg {i + 1}: slider position {value} is not finite')
            if abs(value) > bound:
                raise FKInputError(f'leg {i + 1}: slider position {value:g} m is beyond any '
                                   f'pose (|d| > {bound:g} m)')
        return d

    @staticmethod
    def _candidates(modes, iterations, residuals) -> Candidates:
        q = [tuple(map(float, m.quaternion)) for m in modes]
        return Candidates([tuple(map(float, m.position)) for m in modes], q,
                          [quaternion_to_matrix_tuple(*x) for x in q],
                          [float(r) for r in residuals], tuple(m.roots for m in modes),
                          iterations)

    def cycle(self, d, position, quaternion, branch) -> Candidates:
        """Newton from the previous pose, on the previous pose's leg roots."""
        from stewart_ros.core import prs3
        seed = prs3.coordinates_from_pose(position, quaternion)
        r = prs3.forward_kinematics_newton(self.geometry, d, seed, roots=branch or self.roots,
                                           **self._options)
        if not r.ok:
            raise NoCandidates(f'Newton from the previous pose: {r.status} ({r.reason})')
        return self._candidates(r.modes, r.iterations, [r.residual])

    def acquisition(self, d):
        """Return every real assembly mode of the sliders, and a description."""
        from stewart_ros.core import prs3
        r = prs3.forward_kinematics_all(self.geometry, d)
        if not r.modes:
            raise NoCandidates(f'no assembly mode: {r.reason}', real=False)
        return self._candidates(r.modes, 0, [m.residual for m in r.modes]), \
            f'{len(r.modes)} modes'

    def admissible(self, position, R, branch) -> bool:
        """On the physical yaw branch, the assembled leg roots, platform above the base."""
        from stewart_ros.core.pose import matrix_to_quaternion
        q = matrix_to_quaternion(R)
        return bool(abs(q[2]) <= 1e-6 and tuple(branch) == self.roots and position[2] > 0.0)


def make_backend(geometry, **options):
    """Return the backend for a hexapod or a 3-PRS geometry."""
    if hasattr(geometry, 'platform_joints'):
        return StewartFKBackend(geometry, **options)
    if options.pop('method', AUTO) not in (AUTO, NEWTON):
        raise ValueError('fk_method: a 3-PRS is tracked with newton (every mode at start-up); '
                         'use auto or newton')
    return Prs3FKBackend(geometry, **options)
