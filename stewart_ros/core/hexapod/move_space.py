# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The coordinates a hexapod move is planned in: the tool pose in the work frame (six DOF).

The tool origin ``p_WT`` (m, in W) and a rotation vector ``r`` (rad, in W) with
``R_WT = exp([r]x) R0``, the anchor ``R0`` being the tool orientation at the (re)plan (see
:mod:`stewart_ros.core.rotation_vectors`): at the start ``r = 0`` and ``r_dot`` is the
angular velocity, so a re-plan continues velocity and acceleration; a move from rest along
``r_target = log(R_target R0^T)`` turns about a fixed axis through the pivot. One sample in
pure Python (:meth:`HexapodSpace.setpoint`, the command cycle) and N samples with numpy
(:meth:`HexapodSpace.evaluate`, the pre-check), as :mod:`stewart_ros.core.motion.spaces`
describes.
"""

from stewart_ros.core.motion.spaces import Samples, Target
from stewart_ros.core.pose import rotate_by_vector, rotation_vector_between
from stewart_ros.core.rotation_vectors import (angular_motion, angular_motions, columns,
                                               quaternion_product,
                                               quaternions_from_rotation_vectors, rows)


class HexapodSpace:
    """
    Tool position and rotation vector about the anchor orientation, in W (six DOF).

    :param mechanism: a :class:`~stewart_ros.core.mechanism.StewartMechanism`.
    :param config: a :class:`~stewart_ros.core.motion.params.MotionConfig`.
    """

    dofs = 6

    def __init__(self, mechanism, config):
        self.mechanism = mechanism
        self.frames = config.frames
        k = config.kinematic
        self.groups = (((0, 1, 2), k.linear), ((3, 4, 5), k.angular))
        self._actuators = mechanism.actuator_state

    def rest(self, position, quaternion) -> tuple:
        """Coordinates and anchor of the platform pose ``X_BP`` at rest."""
        p, q = self.frames.tool_pose(tuple(position), tuple(quaternion))
        return (p + (0.0, 0.0, 0.0), (0.0,) * 6, (0.0,) * 6), q

    def settled(self, coords, anchor, setpoint) -> tuple:
        """Return the state at rest at a setpoint's exact tool pose (the end of a move)."""
        zero = (0.0,) * 6
        coords = (tuple(setpoint.tool_position) + (0.0, 0.0, 0.0), zero, zero)
        return coords, setpoint.tool_quaternion

    def reanchor(self, coords, anchor) -> tuple:
        """Re-express the state with ``r = 0``: the anchor becomes the current orientation."""
        c, cd, cdd = coords
        q = rotate_by_vector(*c[3:], *anchor)
        w, dw = angular_motion(c[3:], cd[3:], cdd[3:])
        return (tuple(c[:3]) + (0.0, 0.0, 0.0), tuple(cd[:3]) + w, tuple(cdd[:3]) + dw), q

    def target(self, kind, position, quaternion, current_tool_pose, anchor) -> Target:
        """Express a target given in the base, work or tool frame in plan coordinates."""
        p, q = self.frames.resolve_target(kind, position, quaternion, current_tool_pose)
        r = rotation_vector_between(anchor, q)
        return Target(tuple(p) + tuple(r), anchor, (p, q), (p, q))

    def setpoint(self, c, cd, cdd, anchor, tool_quaternion=None) -> tuple:
        """
        Everything one sample commands, in pure Python.

        :param tool_quaternion: the exact tool orientation to use instead of
            ``exp([r]x) R0`` (the last sample of a move, which ends exactly at the target).
        :returns: ``(p_BP, q_BP, twist, acceleration, positions, rates, accelerations,
            p_WT, q_WT, tool_twist, tool_acceleration, violations)``.
        """
        p = c[:3]
        q = tool_quaternion or rotate_by_vector(*c[3:], *anchor)
        w, dw = angular_motion(c[3:], cd[3:], cdd[3:])
        p_BP, q_BP, twist, acc = self.frames.platform_motion(p, q, cd[:3], w, cdd[:3], dw)
        lengths, rates, accelerations, violations = self._actuators(*p_BP, *q_BP, twist, acc)
        return (p_BP, q_BP, twist, acc, lengths, rates, accelerations, p, q,
                tuple(cd[:3]) + w, tuple(cdd[:3]) + dw, violations)

    def evaluate(self, C, CD, CDD, anchor, *, margin: float) -> Samples:
        """Evaluate N coordinate states (arrays (N, 6)) for the pre-check."""
        c, cd, cdd = columns(C), columns(CD), columns(CDD)
        q = quaternion_product(quaternions_from_rotation_vectors(c[3:]), anchor)
        w, dw = angular_motions(c[3:], cd[3:], cdd[3:])
        motion = self.frames.platform_motion(c[:3], q, cd[:3], w, cdd[:3], dw)
        m = self.mechanism.actuator_motion(*motion, margin=margin)
        return Samples(m.within, C[:, :3], rows(q), rows(cd[:3] + w), rows(cdd[:3] + dw),
                       m.rates, m.accelerations)
