# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
One interface over the supported mechanisms, so that each node is written once.

:func:`mechanism_from_parameters` reads ``mechanism`` (``stewart``, the default, or
``3prs``) and returns an adapter with the actuator names and strokes, the frames and home
pose, and the inverse kinematics of a full 6-DOF target pose. For the hexapod the target is
reached exactly; the 3-PRS takes the target's height and tilts and reaches the pose its
constraints impose (parasitic x, y and yaw), which the adapter reports.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core import ik
from stewart_ros.core.config import (check_values, ConfigError, GEOMETRY_PARAMETERS,
                                     load_params_file, stewart_geometry_from_parameters)
from stewart_ros.core.limits import LimitViolation, REACH
from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple
from stewart_ros.core.rotation_vectors import columns

STEWART = 'stewart'
PRS3 = '3prs'
MECHANISMS = (STEWART, PRS3)


@dataclass(frozen=True)
class IKAnswer:
    """
    Inverse kinematics of one target, as the nodes need it.

    :ivar commands: actuator positions (leg lengths or slider positions), list, m.
    :ivar rates: actuator rates for the given twist, list, m/s, or None.
    :ivar violations: limit violations (objects with ``leg_name``, ``limit``, ``value``,
        ``bound`` and a readable ``str``); empty when the target is reachable.
    :ivar reached: ``(position, quaternion)`` the mechanism reaches when it differs from
        the target (parasitic motion), else None.
    """

    commands: list
    rates: list | None
    violations: tuple
    reached: tuple | None = None


@dataclass(frozen=True)
class ActuatorMotion:
    """
    Actuator positions, rates and accelerations of N platform motions.

    :ivar positions: shape (N, n), m.
    :ivar rates: shape (N, n), m/s.
    :ivar accelerations: shape (N, n), m/s^2.
    :ivar within: shape (N,) bool: every stroke and joint-cone limit holds (tightened by
        the margin asked for).
    """

    positions: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray
    within: np.ndarray


class StewartMechanism:
    """Adapter of a Gough-Stewart hexapod (:class:`~stewart_ros.core.geometry.StewartGeometry`)."""

    name = STEWART
    has_parasitic_motion = False

    def __init__(self, geometry):
        self.geometry = geometry
        self.actuator_names = geometry.leg_names
        self.actuator_min = geometry.leg_min_length
        self.actuator_max = geometry.leg_max_length
        self._fast = ik.FastIK(geometry)
        # per leg: (a_i, b_i), base axis, platform axis, stroke, for actuator_state
        self._legs = tuple(
            ((tuple(geometry.platform_joints[i].tolist()),
              tuple(geometry.base_joints[i].tolist())),
             tuple(geometry.base_joint_axes[i].tolist()),
             tuple(geometry.platform_joint_axes[i].tolist()),
             float(geometry.leg_min_length[i]), float(geometry.leg_max_length[i]))
            for i in range(6))

    def ik(self, x, y, z, qx, qy, qz, qw, twist=None) -> IKAnswer:
        """Leg lengths, rates and violations of a pose (unit quaternion)."""
        lengths, rates, violations = self._fast.solve(x, y, z, qx, qy, qz, qw, twist)
        return IKAnswer(lengths, rates, violations)

    def home_actuators(self) -> np.ndarray:
        """Return the actuator positions at the home pose, m."""
        g = self.geometry
        return ik.leg_lengths(g, g.home_position, quaternion_to_matrix(g.home_quaternion))

    def within_limits(self, positions, quaternions) -> np.ndarray:
        """Reachability of N poses (unit quaternions) in one vectorised pass, shape (N,)."""
        return ik.batch_solve(self.geometry, positions, quaternions)[1]

    def condition_number(self, position, quaternion) -> float:
        """Condition number of the Jacobian at a pose (rotations scaled, unit-free)."""
        g = self.geometry
        J = ik.jacobian(g, np.asarray(position), quaternion_to_matrix(np.asarray(quaternion)))
        return ik.condition_number(J, g.characteristic_length)

    def twist_from_rates(self, position, quaternion, rates) -> np.ndarray:
        """
        Twist (v, w) of the platform origin from leg rates: ``J^-1 ldot``.

        :raises numpy.linalg.LinAlgError: at a singular pose.
        """
        g = self.geometry
        J = ik.jacobian(g, np.asarray(position), quaternion_to_matrix(np.asarray(quaternion)))
        return np.linalg.solve(J, np.asarray(rates, dtype=float))

    def actuator_motion(self, positions, quaternions, twists, accelerations, *,
                        margin: float = 0.0) -> ActuatorMotion:
        """
        Leg lengths, rates and accelerations of N platform motions, and their limits.

        With ``s_i = p + R a_i - b_i``, ``s_dot_i = v + w x R a_i`` and
        ``s_ddot_i = a + w_dot x R a_i + w x (w x R a_i)``: ``l_dot = n . s_dot`` and
        ``l_ddot = n . s_ddot + (|s_dot|^2 - l_dot^2) / l``.

        :param positions: platform origins in B, shape (N, 3), m.
        :param quaternions: unit quaternions ``q_BP``, shape (N, 4).
        :param twists: ``(v, w)`` of the platform origin in B, shape (N, 6).
        :param accelerations: their derivatives, shape (N, 6).
        :param margin: the strokes (m) and cone angles (rad) are tightened by this much
            for ``within``, so that a pose passing it passes the single-pose check too.

        Each argument may also be a tuple of its components (arrays of shape (N,)).
        """
        g = self.geometry
        p, t, acc = columns(positions), columns(twists), columns(accelerations)
        R = quaternion_to_matrix_tuple(*columns(quaternions))
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
        n = len(p[0])
        lengths, rates, accs = np.empty((6, n)), np.empty((6, n)), np.empty((6, n))
        within = np.ones(n, dtype=bool)
        # One leg at a time on contiguous arrays of the N samples, its constants as floats:
        # numpy runs these without broadcasting, several times faster than (6, N) arrays.
        cb = math.cos(g.base_joint_max_angle - margin)
        cp = math.cos(g.platform_joint_max_angle - margin)
        for i, ((a, b), (ux, uy, uz), (cx, cy, cz), lo, hi) in enumerate(self._legs):
            with np.errstate(divide='ignore', invalid='ignore'):    # a zero-length leg
                sx, sy, sz, length, rate, leg_acc = _leg_motion(p, R, t, acc, a, b)
            lengths[i], rates[i], accs[i] = length, rate, leg_acc
            within &= (length >= lo + margin) & (length <= hi - margin)
            if g.base_joint_max_angle < math.pi:
                within &= sx * ux + sy * uy + sz * uz >= cb * length
            if g.platform_joint_max_angle < math.pi:
                within &= -(sx * (r0 * cx + r1 * cy + r2 * cz) + sy * (r3 * cx + r4 * cy + r5 * cz)
                            + sz * (r6 * cx + r7 * cy + r8 * cz)) >= cp * length
        return ActuatorMotion(lengths.T, rates.T, accs.T, within)

    def actuator_state(self, x, y, z, qx, qy, qz, qw, twist, acceleration) -> tuple:
        """
        Leg lengths, rates, accelerations and violated limits of one motion, pure Python.

        The formulas of :meth:`actuator_motion` for one pose (unit quaternion), twist and
        acceleration (6 values each, platform origin, base frame); lengths and the stroke
        and cone test are those of :meth:`ik`.

        :returns: ``(lengths, rates, accelerations, violations)``, lists and a tuple.
        """
        lengths, _, violations = self._fast.solve(x, y, z, qx, qy, qz, qw)
        R = quaternion_to_matrix_tuple(qx, qy, qz, qw)
        rates, accelerations = [], []
        for (a, b), _, _, _, _ in self._legs:
            try:
                motion = _leg_motion((x, y, z), R, twist, acceleration, a, b, math.sqrt)
            except ZeroDivisionError:       # a zero-length leg (violates its stroke anyway)
                motion = (math.nan,) * 6
            rates.append(motion[4])
            accelerations.append(motion[5])
        return lengths, rates, accelerations, violations


def _leg_motion(p, R, twist, acceleration, a, b, sqrt=np.sqrt) -> tuple:
    """
    Leg vector, length, rate and acceleration of one leg, arithmetic only.

    :param p: platform origin components; ``R``: the 9 row-major entries of ``R_BP``;
        ``twist``, ``acceleration``: 6 components each; ``a``, ``b``: the leg's platform and
        base joints. Floats for one sample (``sqrt``: ``math.sqrt``), arrays (broadcast)
        for many.
    :returns: ``(sx, sy, sz, length, rate, acceleration)``.
    """
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
    vx, vy, vz, wx, wy, wz = twist
    ax, ay, az, dx, dy, dz = acceleration
    rx = r0 * a[0] + r1 * a[1] + r2 * a[2]
    ry = r3 * a[0] + r4 * a[1] + r5 * a[2]
    rz = r6 * a[0] + r7 * a[1] + r8 * a[2]
    sx, sy, sz = p[0] + rx - b[0], p[1] + ry - b[1], p[2] + rz - b[2]
    length = sqrt(sx * sx + sy * sy + sz * sz)
    cx, cy, cz = wy * rz - wz * ry, wz * rx - wx * rz, wx * ry - wy * rx    # w x Ra
    ux, uy, uz = vx + cx, vy + cy, vz + cz                                  # s_dot
    ex = ax + dy * rz - dz * ry + wy * cz - wz * cy                          # s_ddot
    ey = ay + dz * rx - dx * rz + wz * cx - wx * cz
    ez = az + dx * ry - dy * rx + wx * cy - wy * cx
    rate = (sx * ux + sy * uy + sz * uz) / length
    return (sx, sy, sz, length, rate,
            (sx * ex + sy * ey + sz * ez + ux * ux + uy * uy + uz * uz - rate * rate) / length)


class Prs3Mechanism:
    """Adapter of a 3-PRS mechanism (:class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`)."""

    name = PRS3
    has_parasitic_motion = True

    def __init__(self, geometry):
        self.geometry = geometry
        self.actuator_names = geometry.leg_names
        self.actuator_min = geometry.slider_min
        self.actuator_max = geometry.slider_max

    def ik(self, x, y, z, qx, qy, qz, qw, twist=None) -> IKAnswer:
        """Slider positions for the target's height and tilts, and the pose reached."""
        from stewart_ros.core import prs3
        coords, coords_dot, _ = prs3.coordinates_from_motion(
            (x, y, z), (qx, qy, qz, qw), None if twist is None else twist)
        solution = prs3.solve_ik(self.geometry, *coords, x_dot=coords_dot)
        violations = solution.violations + tuple(
            LimitViolation(i, self.actuator_names[i], REACH, math.nan, self.geometry.leg_length)
            for i in solution.unreachable)
        rates = None if solution.rates is None else solution.rates.tolist()
        return IKAnswer(solution.sliders.tolist(), rates, violations,
                        (solution.position, solution.quaternion))

    def within_limits(self, positions, quaternions) -> np.ndarray:
        """Reachability of N poses from their heights and tilts, shape (N,)."""
        from stewart_ros.core import prs3
        x = np.array([prs3.coordinates_from_pose(p, q)
                      for p, q in zip(positions, quaternions)]).reshape(-1, 3)
        return prs3.batch_solve(self.geometry, x)[1]

    def home_actuators(self) -> np.ndarray:
        """Return the slider positions at the home pose, m."""
        from stewart_ros.core import prs3
        return prs3.solve_ik(self.geometry, *self.geometry.home).sliders

    def condition_number(self, position, quaternion) -> float:
        """Condition number of the constrained 3x3 Jacobian at a pose's height and tilts."""
        from stewart_ros.core import prs3
        coords = prs3.coordinates_from_pose(position, quaternion)
        return prs3.condition_number(self.geometry, prs3.jacobian(self.geometry, *coords))

    def twist_from_rates(self, position, quaternion, rates) -> np.ndarray:
        """
        Full twist (v, w), parasitic motion included, from slider rates.

        ``(z_dot, psi_dot, theta_dot) = J^-1 d_dot`` with the constrained Jacobian, then the
        platform motion of those rates.

        :raises numpy.linalg.LinAlgError: at a singular pose.
        """
        from stewart_ros.core import prs3
        coords = prs3.coordinates_from_pose(position, quaternion)
        J = prs3.jacobian(self.geometry, *coords)
        if not np.all(np.isfinite(J)):
            raise np.linalg.LinAlgError('a leg cannot reach at this pose')
        x_dot = np.linalg.solve(J, np.asarray(rates, dtype=float))
        m = prs3.platform_motion(self.geometry, coords, x_dot)
        return np.r_[m.velocity[0], m.omega[0]]


def parameter_specs(mechanism: str) -> tuple:
    """Return the parameter specs that describe a mechanism of the given type."""
    if mechanism == STEWART:
        return GEOMETRY_PARAMETERS
    if mechanism == PRS3:
        from stewart_ros.core.prs3 import PRS3_PARAMETERS
        return PRS3_PARAMETERS
    raise ConfigError(f'mechanism: unknown mechanism {mechanism!r} (expected one of '
                      f'{", ".join(MECHANISMS)})')


def mechanism_from_parameters(params: dict):
    """
    Build the adapter of the mechanism a flat parameter dict describes.

    :raises ConfigError: for an unknown ``mechanism``.
    :raises GeometryError: naming a missing or invalid parameter.
    """
    name = params.get('mechanism', STEWART)
    parameter_specs(name)
    if name == PRS3:
        from stewart_ros.core.prs3 import prs3_geometry_from_parameters
        return Prs3Mechanism(prs3_geometry_from_parameters(params))
    return StewartMechanism(stewart_geometry_from_parameters(params))


def mechanism_from_file(path):
    """
    Load, type-check and validate the mechanism of a params file.

    :raises ConfigError: with the file name and every problem found.
    """
    params = load_params_file(path)
    specs = parameter_specs(params.get('mechanism', STEWART))
    values, problems = check_values(params, specs)
    if problems:
        raise ConfigError(f'{path}: ' + '; '.join(problems))
    try:
        return mechanism_from_parameters(values)
    except ValueError as err:
        raise ConfigError(f'{path}: {err}') from err
