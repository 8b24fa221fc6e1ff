# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The 3-PRS candidate solver of the tracker: Newton in (z, psi, theta), modes by elimination."""

import math

import numpy as np

from stewart_ros.core.candidates import (ALL_MODES, Candidates, FKInputError, FKSolve,
                                         MEASUREMENT_BOUND_FACTOR, NEWTON, NoCandidates)
from stewart_ros.core.pose import (matrix_to_quaternion_tuple, pose_distance_rows,
                                   quaternion_to_matrix_tuple)
from stewart_ros.core.prs3.fast import fast_kinematics, solve3
from stewart_ros.core.prs3.fk_all import forward_kinematics_all
from stewart_ros.core.prs3.fk_newton import forward_kinematics_newton
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS
from stewart_ros.core.prs3.poses import coordinates_from_pose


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

    def solve(self, d, position, quaternion) -> FKSolve:
        """Every real assembly mode (the seed is not needed)."""
        try:
            c = self.every_mode(d)
        except NoCandidates as err:
            return FKSolve(ALL_MODES, 'no_real_solution', Candidates([], [], [], [], ()),
                           err.reason)
        return FKSolve(ALL_MODES, 'ok', c)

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
