# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The hexapod's adapter: what the rest of the suite asks of a Gough-Stewart platform.

See :class:`stewart_ros.core.mechanism.Mechanism` for the interface; registered as
``mechanism: stewart`` in :mod:`stewart_ros.core.registry`.
"""

import math

import numpy as np

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.dynamics.models import DYNAMICS_MODELS, HexapodDynamicsModel
from stewart_ros.core.hexapod.fk.backend import StewartFKBackend
from stewart_ros.core.hexapod.mass_properties import MASS_PARAMETERS
from stewart_ros.core.hexapod.move_space import HexapodSpace
from stewart_ros.core.hexapod.params import GEOMETRY_PARAMETERS, stewart_geometry_from_parameters
from stewart_ros.core.hexapod.workspace import orientation_range, position_slice
from stewart_ros.core.mechanism import ActuatorMotion, IKAnswer, SceneParts
from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple
from stewart_ros.core.rotation_vectors import columns
from stewart_ros.core.workspace import OrientationRange, Slice

#: The value of the ``mechanism`` parameter that selects this mechanism.
NAME = 'stewart'


class StewartMechanism:
    """Adapter of a Gough-Stewart hexapod (a :class:`~.geometry.StewartGeometry`)."""

    name = NAME
    title = 'Hexapod'
    parameters = GEOMETRY_PARAMETERS
    has_parasitic_motion = False
    dynamics_models = DYNAMICS_MODELS
    dynamics_parameters = MASS_PARAMETERS

    @classmethod
    def from_parameters(cls, values: dict) -> 'StewartMechanism':
        """
        Build the adapter from checked parameter values.

        :raises GeometryError: naming a missing or invalid parameter.
        """
        return cls(stewart_geometry_from_parameters(values))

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

    def reached_poses(self, positions, quaternions) -> tuple:
        """Return the poses reached for N target poses: the targets (six DOF)."""
        return (np.asarray(positions, dtype=float).reshape(-1, 3),
                np.asarray(quaternions, dtype=float).reshape(-1, 4))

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

    def joint_angles(self, position, quaternion) -> dict:
        """Angles of the legs from their base and platform joint axes at a pose, rad."""
        solution = ik.solve(self.geometry, np.asarray(position, dtype=float),
                            quaternion_to_matrix(np.asarray(quaternion, dtype=float)))
        return {'base_joint_angles': solution.base_joint_angles.tolist(),
                'platform_joint_angles': solution.platform_joint_angles.tolist()}

    def fk_backend(self, **options) -> StewartFKBackend:
        """Return the tracker's candidate solver (options of its :class:`StewartFKBackend`)."""
        return StewartFKBackend(self.geometry, **options)

    def dynamics_model(self, model: str, values: dict) -> HexapodDynamicsModel:
        """Return the inverse-dynamics model ``model`` with the mass properties of ``values``."""
        return HexapodDynamicsModel(model, self.geometry, values)

    def move_space(self, config) -> HexapodSpace:
        """Return the coordinates a move is planned in: the tool pose in the work frame."""
        return HexapodSpace(self, config)

    def scene_parts(self, position, quaternion) -> SceneParts:
        """Return the base joints, the legs from base to platform joint, no rails."""
        g = self.geometry
        R = quaternion_to_matrix(np.asarray(quaternion, dtype=float))
        upper = np.asarray(position, dtype=float) + g.platform_joints @ R.T
        lower = np.array(g.base_joints)
        return SceneParts(np.array(g.base_joints), lower, upper, np.zeros((0, 2, 3)),
                          np.linalg.norm(upper - lower, axis=1))

    def workspace_extent(self) -> float:
        """Half-width of the default workspace grid: 1.2 times the base radius, m."""
        return 1.2 * float(np.linalg.norm(self.geometry.base_joints[:, :2], axis=1).max())

    def workspace_slice(self, z: float, quaternion, u, v, admissible=None) -> Slice:
        """Reachable positions (x, y) on a grid at height ``z`` with a fixed orientation."""
        return position_slice(self.geometry, z, quaternion, u, v, admissible)

    def orientation_range(self, position, admissible=None) -> OrientationRange:
        """Return the tilt and yaw range at a position."""
        return orientation_range(self.geometry, position, admissible)

    def describe(self) -> str:
        """Summarise the geometry: general 6-6, or the 6-3 class and its leg pairs."""
        g = self.geometry
        if not g.is_6_3:
            return 'general 6-6 geometry'
        return '6-3 class, legs meeting at ' + ', '.join(
            f'{g.leg_names[i]}/{g.leg_names[j]}' for i, j in g.pairs)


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
