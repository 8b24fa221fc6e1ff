# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse kinematics of the 3-PRS mechanism: slider positions, constrained Jacobian, limits.

The inputs are the independent coordinates ``x = (z, psi, theta)`` (m, rad, rad; see
:mod:`stewart_ros.core.prs3.orientation`). The solution carries the full pose reached,
parasitic translation and yaw included. The constrained Jacobian ``J = dd/dx`` maps
``(z_dot, psi_dot, theta_dot)`` to slider rates (eq. 25); its condition number is taken with
the angle columns divided by the platform radius, so it does not depend on the length unit.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.limits import LimitViolation, SLIDER_MAX, SLIDER_MIN
from stewart_ros.core.prs3.fast import fast_kinematics
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS, platform_motion, slider_jacobian
from stewart_ros.core.shapes import FloatArray, Quaternion, Rotation3, Vector3

OK = 'ok'
LIMIT = 'limit'
UNREACHABLE = 'unreachable'


@dataclass(frozen=True)
class Prs3IKSolution:
    """
    Inverse kinematics of one ``(z, psi, theta)``.

    :ivar status: :data:`OK`, :data:`LIMIT` (a slider outside its stroke) or
        :data:`UNREACHABLE` (a leg too short to reach its spherical joint).
    :ivar x: the coordinates ``(z, psi, theta)``.
    :ivar sliders: ``d_i``, shape (3,), m (NaN for an unreachable leg).
    :ivar leg_angles: ``phi_i``, elevation of each leg above the base plane, rad.
    :ivar position: platform origin in B, parasitic x, y included, m.
    :ivar quaternion: orientation x, y, z, w (parasitic yaw included, ``z`` = 0).
    :ivar R: rotation matrix R_BP.
    :ivar yaw: parasitic yaw ``phi`` of the paper's Euler angles, rad.
    :ivar roots: root of eq. 30 used for each leg.
    :ivar violations: every violated stroke limit.
    :ivar unreachable: indices of the legs that cannot reach.
    :ivar rates: slider rates for the given ``x_dot``, m/s, or None.
    """

    status: str
    x: FloatArray
    sliders: FloatArray
    leg_angles: FloatArray
    position: Vector3
    quaternion: Quaternion
    R: Rotation3
    yaw: float
    roots: tuple
    violations: tuple
    unreachable: tuple
    rates: FloatArray | None = None

    @property
    def reachable(self) -> bool:
        """Tell whether every leg reaches its spherical joint."""
        return not self.unreachable

    @property
    def within_limits(self) -> bool:
        """Tell whether every leg reaches and every slider is inside its stroke."""
        return self.status == OK


def check_limits(geometry, sliders) -> tuple:
    """Every stroke limit that the slider positions ``d`` (m, shape (3,)) violate."""
    out = []
    for i, d in enumerate(np.asarray(sliders, dtype=float)):
        lo, hi = float(geometry.slider_min[i]), float(geometry.slider_max[i])
        if d < lo:
            out.append(LimitViolation(i, geometry.leg_names[i], SLIDER_MIN, float(d), lo))
        elif d > hi:
            out.append(LimitViolation(i, geometry.leg_names[i], SLIDER_MAX, float(d), hi))
    return tuple(out)


def solve_ik(geometry, z: float, psi: float, theta: float, *, roots=DEFAULT_ROOTS,
             x_dot=None) -> Prs3IKSolution:
    """
    Slider positions, full pose and limit checks for ``(z, psi, theta)`` (eq. 30).

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param z: platform height, m.
    :param psi: tilt about the base x axis, rad.
    :param theta: tilt about the base y axis, rad.
    :param roots: root of eq. 30 per leg (default: the paper's, legs inclined inward).
    :param x_dot: optional ``(z_dot, psi_dot, theta_dot)`` for slider rates.
    """
    fast = fast_kinematics(geometry)
    roots = tuple(int(r) for r in roots)
    position, quaternion, R, yaw, sliders, angles, _ = fast.pose(z, psi, theta, roots)
    d = np.array(sliders)
    unreachable = tuple(i for i in range(3) if not math.isfinite(sliders[i]))
    violations = check_limits(geometry, d) if not unreachable else ()
    status = UNREACHABLE if unreachable else (LIMIT if violations else OK)
    rates = None
    if x_dot is not None and not unreachable:
        zd, pd, td = (float(v) for v in x_dot)
        rows = fast.evaluate(z, psi, theta, roots)[1]
        with np.errstate(over='ignore', invalid='ignore'):      # rates of 1e308: inf
            rates = np.array([r[0] * zd + r[1] * pd + r[2] * td for r in rows])
    return Prs3IKSolution(
        status=status, x=np.array([z, psi, theta], dtype=float), sliders=d,
        leg_angles=np.array(angles), position=np.array(position),
        quaternion=np.array(quaternion), R=np.array(R), yaw=yaw, roots=roots,
        violations=violations, unreachable=unreachable, rates=rates)


def slider_positions(geometry, x, *, roots=DEFAULT_ROOTS) -> FloatArray:
    """Slider positions of N coordinate triples, shape (N, 3), m (NaN: unreachable)."""
    return platform_motion(geometry, x, roots=roots).sliders


def batch_solve(geometry, x, *, roots=DEFAULT_ROOTS) -> tuple:
    """
    Slider positions and feasibility of N coordinate triples.

    :returns: ``(sliders (N, 3), within (N,) bool)``; ``within`` is False where a leg cannot
        reach or a slider is outside its stroke (use :func:`solve_ik` to learn which).
    """
    d = slider_positions(geometry, x, roots=roots)
    with np.errstate(invalid='ignore'):
        within = np.all((d >= geometry.slider_min) & (d <= geometry.slider_max), axis=1)
    return d, within


def jacobian(geometry, z: float, psi: float, theta: float, *, roots=DEFAULT_ROOTS):
    """
    Constrained 3x3 Jacobian ``J`` with ``d_dot = J @ (z_dot, psi_dot, theta_dot)``.

    Rows are legs; the columns have units 1 (z) and m/rad (psi, theta). NaN when a leg
    cannot reach.
    """
    m = platform_motion(geometry, (z, psi, theta), roots=roots)
    return slider_jacobian(m, geometry)[0]


def condition_number(geometry, J) -> float:
    """
    2-norm condition number of J with the angle columns divided by the platform radius.

    ``inf`` at a singularity or when J has non-finite entries.
    """
    J = np.asarray(J, dtype=float)
    if not np.all(np.isfinite(J)):
        return math.inf
    s = np.linalg.svd(J * np.array([1.0, 1.0 / geometry.platform_radius,
                                    1.0 / geometry.platform_radius]), compute_uv=False)
    return float(s[0] / s[-1]) if s[-1] > 0.0 else math.inf
