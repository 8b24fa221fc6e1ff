# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
One target pose given in the base, work or tool frame, as the platform pose it commands.

What a node does with a target in servo mode and what ``stewart ik --frame`` computes:

* ``base``: the pose is the platform pose ``X_BP``, commanded as it is;
* ``work``: the pose is the tool pose ``X_WT``, and ``X_BP = X_BW X_WT X_PT^-1``;
* ``tool``: the pose is the new tool frame in a reference tool frame ``T0`` (the tool at a
  reference platform pose: the commanded one in a node, the home pose by default), a move
  relative to the tool about the pivot: ``X_WT = X_WT0 X_T0T``.

A 3-PRS has three DOF: a tool target gives the direction of the tool z axis and the
height of the tool origin along the work z axis, the rest is its parasitic motion
(:meth:`stewart_ros.core.prs3.move_space.Prs3Space.target`); the platform pose returned is
the one it reaches. A twist given with the target is that of the frame the pose is given
in: of the platform origin in B (``base``), of the tool origin with the tool's angular
velocity in W (``work``) or in ``T0`` coordinates (``tool``).
"""

from dataclasses import dataclass

from stewart_ros.core.motion.frames import BASE, TOOL
from stewart_ros.core.rotation_vectors import rotate


class TargetError(ValueError):
    """A target the mechanism cannot take at all (a 3-PRS tool z axis it cannot point)."""


@dataclass(frozen=True)
class PlatformTarget:
    """
    A target converted to the platform.

    :ivar kind: the frame it was given in (``base``, ``work``, ``tool``).
    :ivar position: ``p_BP`` to command, m.
    :ivar quaternion: ``q_BP`` to command (unit, x, y, z, w).
    :ivar requested: ``(p_WT, q_WT)``: the tool pose asked for, in W.
    :ivar twist: the platform twist ``(v, w)`` of its origin in B, 6-tuple, or None.
    """

    kind: str
    position: tuple
    quaternion: tuple
    requested: tuple
    twist: tuple | None = None


def platform_target(mechanism, config, kind: str, position, quaternion, *, reference=None,
                    twist=None) -> PlatformTarget:
    """
    Convert a target given in one of the frames to the platform pose it commands.

    :param mechanism: an adapter of :mod:`stewart_ros.core.mechanism`.
    :param config: a :class:`~stewart_ros.core.motion.params.MotionConfig` (its frames).
    :param kind: ``base``, ``work`` or ``tool``
        (:data:`~stewart_ros.core.motion.frames.FRAME_KINDS`).
    :param position: 3 values, m; ``quaternion``: 4 values, unit.
    :param reference: platform pose ``(p_BP, q_BP)`` whose tool frame a ``tool`` target is
        relative to (default: the home pose); a 3-PRS takes the pose it reaches there.
    :param twist: None, or 6 values (m/s, rad/s) in the target's frame (module docstring).
    :raises TargetError: for a target the mechanism cannot take (a 3-PRS: a tool z axis
        it cannot point), with the reason.
    :raises ValueError: for an unknown kind, or frames the mechanism cannot follow targets
        in (a 3-PRS: a horizontal work z axis), naming the parameter.
    """
    frames = config.frames
    p, q = tuple(float(v) for v in position), tuple(float(v) for v in quaternion)
    if kind == BASE:
        return PlatformTarget(kind, p, q, frames.tool_pose(p, q),
                              None if twist is None else tuple(float(v) for v in twist))
    g = mechanism.geometry
    ref_p, ref_q = reference or (g.home_position, g.home_quaternion)
    P, Q = mechanism.reached_poses([ref_p], [ref_q])
    ref_p, ref_q = tuple(P[0].tolist()), tuple(Q[0].tolist())
    space = mechanism.move_space(config)
    _, anchor = space.rest(ref_p, ref_q)
    current = frames.tool_pose(ref_p, ref_q)
    try:
        target = space.target(kind, p, q, current, anchor)
    except ValueError as err:
        raise TargetError(str(err)) from err
    p_BP, q_BP = frames.platform_pose(*target.reached)
    platform_twist = None
    if twist is not None:
        v, w = tuple(float(x) for x in twist[:3]), tuple(float(x) for x in twist[3:])
        if kind == TOOL:
            v, w = rotate(current[1], v), rotate(current[1], w)
        platform_twist = frames.platform_motion(*target.reached, v, w, (0.0,) * 3,
                                                (0.0,) * 3)[2]
    return PlatformTarget(kind, tuple(p_BP), tuple(q_BP), target.requested, platform_twist)
