# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Result types of the 3-PRS forward kinematics and the selection of an assembly mode.

An assembly mode is given by the three leg angles ``phi_i``; from them follow the spherical
joints ``B_i`` and the full platform pose (position of P, quaternion x, y, z, w). Each mode
also reports, per leg, which root of eq. 30 it corresponds to, and whether its orientation is
on the physical yaw branch (``qz = 0``); only then are ``(z, psi, theta)`` meaningful.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.pose import matrix_to_quaternion_tuple
from stewart_ros.core.prs3.motion import ROOT_LOWER, ROOT_UPPER
from stewart_ros.core.prs3.poses import pose_distance
from stewart_ros.core.shapes import FloatArray, Quaternion, Vector3

CONVERGED = 'converged'
NO_SOLUTION = 'no_solution'
MAX_ITERATIONS = 'max_iterations'
SINGULAR = 'singular'
UNREACHABLE = 'unreachable'
AMBIGUOUS = 'ambiguous'
OUT_OF_NEIGHBOURHOOD = 'out_of_neighbourhood'

#: Largest |qz| (with qw >= 0) for an orientation to count as on the physical yaw branch.
PHYSICAL_BRANCH_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Prs3FKMode:
    """
    One assembly mode.

    :ivar position: platform origin in B, m.
    :ivar quaternion: orientation x, y, z, w, ``w >= 0``.
    :ivar leg_angles: ``phi_i``, rad.
    :ivar roots: root of eq. 30 that each leg is on (:data:`ROOT_LOWER` / :data:`ROOT_UPPER`).
    :ivar residual: largest error of the joint distances ``|B_i B_j| - sqrt(3) b``, m.
    :ivar physical_branch: True when ``qz = 0`` (the yaw branch of the Euler convention).
    :ivar x: ``(z, psi, theta)`` (m, rad, rad), or None off the physical branch.
    """

    position: Vector3
    quaternion: Quaternion
    leg_angles: FloatArray
    roots: tuple
    residual: float
    physical_branch: bool
    x: FloatArray | None


@dataclass(frozen=True)
class Prs3FKResult:
    """
    Forward kinematics of one set of slider positions.

    :ivar status: :data:`CONVERGED` (``index`` names the chosen mode), :data:`NO_SOLUTION`,
        :data:`MAX_ITERATIONS`, :data:`SINGULAR`, :data:`UNREACHABLE`, :data:`AMBIGUOUS` or
        :data:`OUT_OF_NEIGHBOURHOOD`.
    :ivar modes: the assembly modes found (all of them, or the one Newton reached).
    :ivar index: index into ``modes`` of the chosen mode, or None.
    :ivar iterations: Newton iterations (0 for the closed form).
    :ivar residual: largest slider error ``|d(x) - d|`` of the chosen mode, m (NaN: none).
    :ivar reason: human-readable explanation of the status.
    """

    status: str
    modes: tuple
    index: int | None
    iterations: int
    residual: float
    reason: str = ''

    @property
    def ok(self) -> bool:
        """Tell whether a mode was chosen."""
        return self.index is not None

    @property
    def mode(self) -> Prs3FKMode | None:
        """Return the chosen mode, or None."""
        return None if self.index is None else self.modes[self.index]


def joints_from_leg_angles(geometry, sliders, leg_angles) -> FloatArray:
    """Spherical joints ``B_i = A_i + d_i d0_i + l u_i``, shape (3, 3), m."""
    phi = np.asarray(leg_angles, dtype=float)
    u = (-np.cos(phi)[:, None] * geometry.radial
         + np.sin(phi)[:, None] * np.array([0.0, 0.0, 1.0]))
    return (geometry.rail_points + np.asarray(sliders, float)[:, None]
            * geometry.rail_directions + geometry.leg_length * u)


def mode_from_leg_angles(geometry, sliders, leg_angles, *,
                         branch_tolerance: float = PHYSICAL_BRANCH_TOLERANCE) -> Prs3FKMode:
    """
    Build the full pose of the platform whose spherical joints the leg angles place.

    The rotation has columns ``u`` along ``B_1 - p``, ``v`` along ``B_2 - B_3`` made
    orthogonal to ``u`` (Gram-Schmidt), and ``u x v`` (eqs. 35-38), so that small residuals
    of the joint distances do not make it non-orthogonal. Pure Python: a handful of modes,
    where numpy calls would cost more than the arithmetic.
    """
    b = geometry.platform_radius
    phi = [float(x) for x in leg_angles]
    d = [float(x) for x in sliders]
    leg = geometry.leg_length
    joints, along = [], []
    for (ax, ay, az), (rx, ry, rz), (ex, ey, _), di, angle in zip(
            geometry.rail_points.tolist(), geometry.rail_directions.tolist(),
            geometry.radial.tolist(), d, phi):
        c, s = math.cos(angle), math.sin(angle)
        # Leg direction -cos(phi) e_i + sin(phi) e_z; its component along the rail tells
        # which root of eq. 30 the leg is on.
        ux, uy, uz = -c * ex, -c * ey, s
        joints.append((ax + di * rx + leg * ux, ay + di * ry + leg * uy,
                       az + di * rz + leg * uz))
        along.append(ux * rx + uy * ry + uz * rz)
    (b0x, b0y, b0z), (b1x, b1y, b1z), (b2x, b2y, b2z) = joints
    px, py, pz = (b0x + b1x + b2x) / 3.0, (b0y + b1y + b2y) / 3.0, (b0z + b1z + b2z) / 3.0
    ux, uy, uz = b0x - px, b0y - py, b0z - pz
    n = math.sqrt(ux * ux + uy * uy + uz * uz)
    ux, uy, uz = ux / n, uy / n, uz / n
    vx, vy, vz = b1x - b2x, b1y - b2y, b1z - b2z
    k = vx * ux + vy * uy + vz * uz
    vx, vy, vz = vx - k * ux, vy - k * uy, vz - k * uz
    n = math.sqrt(vx * vx + vy * vy + vz * vz)
    vx, vy, vz = vx / n, vy / n, vz / n
    wx, wy, wz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    rows = ((ux, vx, wx), (uy, vy, wy), (uz, vz, wz))
    q = matrix_to_quaternion_tuple(rows)
    side = math.sqrt(3.0) * b
    residual = max(abs(math.dist(joints[i], joints[(i + 1) % 3]) - side) for i in range(3))
    roots = tuple(ROOT_LOWER if a >= 0.0 else ROOT_UPPER for a in along)
    physical = abs(q[2]) <= branch_tolerance
    x = None
    if physical:
        # R = Ry(theta) Rx(psi) Rz(phi): psi = asin(-R_yz), theta = atan2(R_xz, R_zz).
        x = np.array([pz, math.asin(max(-1.0, min(1.0, -wy))), math.atan2(wx, wz)])
    return Prs3FKMode(position=np.array((px, py, pz)), quaternion=np.array(q),
                      leg_angles=np.array(phi), roots=roots, residual=residual,
                      physical_branch=physical, x=x)


def select_mode(result: Prs3FKResult, position, quaternion, *, delta: float,
                length: float) -> Prs3FKResult:
    """
    Choose the unique mode within ``delta`` of a previous pose (Geng et al.'s rule).

    :param position: previous platform position, m.
    :param quaternion: previous orientation x, y, z, w.
    :param delta: radius of the neighbourhood, m (translation + angle x ``length``).
    :param length: characteristic length, m (the platform radius).
    :returns: a copy of ``result`` with ``index`` and ``status`` set: :data:`CONVERGED`,
        :data:`AMBIGUOUS` (several modes inside) or :data:`OUT_OF_NEIGHBOURHOOD` (none).
    """
    dist = [pose_distance(m.position, m.quaternion, position, quaternion, length)
            for m in result.modes]
    inside = [k for k, dd in enumerate(dist) if dd <= delta]
    if len(inside) == 1:
        return Prs3FKResult(CONVERGED, result.modes, inside[0], result.iterations,
                            result.residual, f'unique mode within {delta:g} m')
    nearest = int(np.argmin(dist)) if dist else None
    if inside:
        return Prs3FKResult(AMBIGUOUS, result.modes, None, result.iterations, math.nan,
                            f'{len(inside)} modes within {delta:g} m; nearest is mode '
                            f'{nearest} at {dist[nearest]:.3g} m')
    reason = 'no assembly mode' if nearest is None else (
        f'nearest mode {nearest} is {dist[nearest]:.3g} m away (delta {delta:g} m)')
    return Prs3FKResult(OUT_OF_NEIGHBOURHOOD, result.modes, None, result.iterations,
                        math.nan, reason)
