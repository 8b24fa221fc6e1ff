# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Tracked forward kinematics of the 3-PRS mechanism: Newton's method and mode tracking.

:func:`forward_kinematics_newton` solves ``d(x) = d_given`` for ``x = (z, psi, theta)`` by
Newton's method with the constrained Jacobian (eqs. 39-41), seeded by the previous
solution; it keeps the leg roots of the seed. :class:`Prs3FKTracker` keeps that seed
between calls, checks that each new solution lies inside the delta-neighbourhood of the
previous one, and falls back to :func:`~stewart_ros.core.prs3.fk_all.forward_kinematics_all`
with unique-mode selection at start-up or when Newton fails or jumps.
"""

import math

import numpy as np

from stewart_ros.core.pose import matrix_to_quaternion

from stewart_ros.core.prs3.fast import fast_kinematics, solve3
from stewart_ros.core.prs3.fk_all import forward_kinematics_all
from stewart_ros.core.prs3.fk_result import (CONVERGED, MAX_ITERATIONS, Prs3FKMode, Prs3FKResult,
                                             select_mode, SINGULAR, UNREACHABLE)
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS, platform_motion
from stewart_ros.core.prs3.poses import pose_distance


def forward_kinematics_newton(geometry, sliders, seed, *, roots=DEFAULT_ROOTS,
                              tolerance: float = 1e-11, max_iterations: int = 20,
                              max_step: float = 0.1) -> Prs3FKResult:
    """
    Find the pose near ``seed`` whose sliders are ``d`` (Newton's method).

    :param sliders: measured ``d``, shape (3,), m.
    :param seed: starting ``(z, psi, theta)``, m and rad (e.g. the previous solution).
    :param roots: root of eq. 30 per leg, kept throughout (the seed's assembly mode).
    :param tolerance: stop when ``max |d(x) - d|`` is below this, m.
    :param max_iterations: iteration limit.
    :param max_step: largest step per iteration (m, with angles scaled by the platform
        radius); longer steps are shortened, which keeps the iteration inside one mode.
    :returns: a result with one mode (or none) and the status :data:`CONVERGED`,
        :data:`MAX_ITERATIONS`, :data:`SINGULAR` or :data:`UNREACHABLE`; its ``residual``
        is the final largest slider error, m.
    """
    fast = fast_kinematics(geometry)
    t0, t1, t2 = (float(v) for v in np.asarray(sliders, dtype=float).reshape(3))
    z, psi, theta = (float(v) for v in np.asarray(seed, dtype=float).reshape(3))
    roots = tuple(roots)
    b = geometry.platform_radius
    error = math.inf
    for iteration in range(max_iterations + 1):
        out = fast.evaluate(z, psi, theta, roots, jacobian=iteration < max_iterations)
        if out is None:
            return Prs3FKResult(UNREACHABLE, (), None, iteration, math.nan,
                                f'a leg cannot reach at x = {[z, psi, theta]}')
        (d0, d1, d2), J = out
        f = (d0 - t0, d1 - t1, d2 - t2)
        error = max(abs(f[0]), abs(f[1]), abs(f[2]))
        if error <= tolerance:
            return Prs3FKResult(CONVERGED, (_mode(geometry, fast, z, psi, theta, roots),), 0,
                                iteration, error, f'converged in {iteration} iterations')
        if iteration == max_iterations:
            break
        step = solve3(J, f)
        if step is None:
            return Prs3FKResult(SINGULAR, (), None, iteration, error, 'singular Jacobian')
        length = math.sqrt(step[0] ** 2 + (b * step[1]) ** 2 + (b * step[2]) ** 2)
        if not math.isfinite(length):
            return Prs3FKResult(SINGULAR, (), None, iteration, error, 'singular Jacobian')
        k = max_step / length if length > max_step else 1.0
        z, psi, theta = z - k * step[0], psi - k * step[1], theta - k * step[2]
    return Prs3FKResult(MAX_ITERATIONS, (), None, max_iterations, error,
                        f'no convergence in {max_iterations} iterations '
                        f'(slider error {error:.3g} m)')


def _mode(geometry, fast, z, psi, theta, roots) -> Prs3FKMode:
    position, quaternion, _, _, _, angles, joints = fast.pose(z, psi, theta, roots)
    side = math.sqrt(3.0) * geometry.platform_radius
    residual = max(abs(math.dist(joints[i], joints[(i + 1) % 3]) - side) for i in range(3))
    return Prs3FKMode(position=np.array(position), quaternion=np.array(quaternion),
                      leg_angles=np.array(angles), roots=roots, residual=residual,
                      physical_branch=True, x=np.array([z, psi, theta]))


class Prs3FKTracker:
    """
    Forward kinematics that follows one assembly mode from call to call.

    Mutable state (the previous solution) lives here, not in the geometry.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param delta: radius of the neighbourhood that a new solution must lie in around the
        previous one, m (translation + angle x platform radius); choose it from the fastest
        motion per update.
    :param seed: initial ``(z, psi, theta)``; default: the geometry's home.
    """

    def __init__(self, geometry, *, delta: float, seed=None, roots=DEFAULT_ROOTS,
                 tolerance: float = 1e-11, max_iterations: int = 20):
        self.geometry = geometry
        self.delta = float(delta)
        self.tolerance = tolerance
        self.max_iterations = max_iterations
        self.reset(geometry.home if seed is None else seed, roots)

    def reset(self, seed, roots=DEFAULT_ROOTS) -> None:
        """Restart from ``seed`` = ``(z, psi, theta)`` with the given leg roots."""
        self.x = np.asarray(seed, dtype=float).reshape(3).copy()
        self.roots = tuple(roots)
        m = platform_motion(self.geometry, self.x, roots=self.roots, with_limbs=False)
        self._position = m.position[0]
        self._quaternion = matrix_to_quaternion(m.R[0])

    def update(self, sliders) -> Prs3FKResult:
        """Pose for new slider positions; on success it becomes the next seed."""
        g = self.geometry
        result = forward_kinematics_newton(g, sliders, self.x, roots=self.roots,
                                           tolerance=self.tolerance,
                                           max_iterations=self.max_iterations)
        if result.ok:
            m = result.mode
            jump = pose_distance(m.position, m.quaternion, self._position, self._quaternion,
                                 g.platform_radius)
            if jump > self.delta:
                result = None
        else:
            result = None
        if result is None:
            result = select_mode(forward_kinematics_all(g, sliders), self._position,
                                 self._quaternion, delta=self.delta,
                                 length=g.platform_radius)
            if result.status != CONVERGED or result.mode.x is None:
                return result
        m = result.mode
        self.x, self.roots = m.x.copy(), m.roots
        self._position, self._quaternion = m.position, m.quaternion
        return result
