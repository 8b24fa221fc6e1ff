# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Work frame W and tool frame T: conversions of poses, twists and accelerations.

W is fixed in the base frame B (its pose ``X_BW``, parameter ``work_frame_pose``); T is fixed
in the platform frame P (its pose ``X_PT``, parameter ``tool_frame_pose``). A target in W is
the pose ``X_WT`` of the tool frame in the work frame, and the platform pose follows as

    ``X_BP = X_BW X_WT X_PT^-1``:  ``R_BP = R_BW R_WT R_PT^T``,
    ``p_BP = p_BW + R_BW p_WT - R_BP p_PT``.

The tool origin is the pivot: turning ``R_WT`` with ``p_WT`` fixed turns the platform about
the tool point, which stays where it is. Motion of T is given in W as the velocity of the
tool origin ``v_WT_W`` and the angular velocity ``w_WT_W`` (and their derivatives); the
platform twist is that of the platform origin in B, as everywhere in the suite:

    ``w_B = R_BW w_W``,  ``v_B = R_BW v_W - w_B x r``,
    ``a_B = R_BW a_W - w_dot_B x r - w_B x (w_B x r)``,  with ``r = R_BP p_PT``.

The methods take vectors and quaternions as sequences of components, floats for one sample
(the command cycle) or arrays of shape (N,) for N samples, and use arithmetic only (see
:mod:`stewart_ros.core.rotation_vectors`); the ``*s`` methods wrap them for arrays of rows,
shape (N, 3) and (N, 4).
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.params import LENGTH_BOUND
from stewart_ros.core.pose import PoseError, quaternion_to_matrix, rotation_angle, validate_pose
from stewart_ros.core.rotation_vectors import (columns, conjugate, cross, quaternion_product,
                                               rotate, rows)

#: Frames a target may be given in: the platform in B (``base``), the tool in W
#: (``work``), or the new tool frame in the current commanded tool frame (``tool``).
BASE = 'base'
WORK = 'work'
TOOL = 'tool'
FRAME_KINDS = (BASE, WORK, TOOL)

IDENTITY_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


def pose_from_values(name: str, values, *, norm_tolerance: float) -> tuple:
    """
    Read a 7-value pose parameter (x, y, z, qx, qy, qz, qw) into position and unit quaternion.

    :raises PoseError: naming ``name`` when the values are not 7 finite numbers, the position
        is farther than ``LENGTH_BOUND`` (1 km) from the origin on an axis (finite but
        absurd, it would overflow the kinematics) or the quaternion is further than
        ``norm_tolerance`` from unit norm.
    """
    def refused(reason):
        return PoseError(f'{name}: {reason}', name, reason)

    try:
        v = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise refused(f'expected 7 numbers, got {values!r}') from err
    if v.shape != (7,):
        raise refused(f'expected 7 values (x, y, z, qx, qy, qz, qw), got {v.size}')
    try:
        p, q = validate_pose(v[:3], v[3:], norm_tolerance=norm_tolerance)
    except PoseError as err:
        raise refused(err.reason) from err
    if np.any(np.abs(p) > LENGTH_BOUND):
        raise refused(f'position {p.tolist()} m is beyond {LENGTH_BOUND:g} m')
    return tuple(p.tolist()), tuple(q.tolist())


@dataclass(frozen=True)
class Frames:
    """
    Pose of the work frame in B and of the tool frame in P (unit quaternions x, y, z, w).

    :ivar work_position: ``p_BW``, m.
    :ivar work_quaternion: ``q_BW``.
    :ivar tool_position: ``p_PT``, m (the pivot in platform coordinates).
    :ivar tool_quaternion: ``q_PT``.
    """

    work_position: tuple = (0.0, 0.0, 0.0)
    work_quaternion: tuple = (0.0, 0.0, 0.0, 1.0)
    tool_position: tuple = (0.0, 0.0, 0.0)
    tool_quaternion: tuple = (0.0, 0.0, 0.0, 1.0)

    def platform_pose(self, p_WT, q_WT) -> tuple:
        """Return the platform pose ``(p_BP, q_BP)`` of a tool pose ``X_WT``."""
        q_BP = quaternion_product(quaternion_product(self.work_quaternion, q_WT),
                                  conjugate(self.tool_quaternion))
        a = rotate(self.work_quaternion, p_WT)
        r = rotate(q_BP, self.tool_position)
        w = self.work_position
        return (w[0] + a[0] - r[0], w[1] + a[1] - r[1], w[2] + a[2] - r[2]), q_BP

    def tool_pose(self, p_BP, q_BP) -> tuple:
        """Return the tool pose ``(p_WT, q_WT)`` of a platform pose ``X_BP``."""
        q_WB = conjugate(self.work_quaternion)
        q_WT = quaternion_product(quaternion_product(q_WB, q_BP), self.tool_quaternion)
        r = rotate(q_BP, self.tool_position)
        w = self.work_position
        p_WT = rotate(q_WB, (p_BP[0] + r[0] - w[0], p_BP[1] + r[1] - w[1],
                             p_BP[2] + r[2] - w[2]))
        return p_WT, q_WT

    def platform_motion(self, p_WT, q_WT, v_W, w_W, a_W, w_dot_W) -> tuple:
        """
        Platform pose, twist and acceleration of a tool motion given in W.

        :returns: ``(p_BP, q_BP, twist, acceleration)``: the twist ``(v, w)`` of the
            platform origin in B and its derivative, 6-tuples (m/s, rad/s; m/s^2, rad/s^2).
        """
        p_BP, q_BP = self.platform_pose(p_WT, q_WT)
        q = self.work_quaternion
        r = rotate(q_BP, self.tool_position)
        w = rotate(q, w_W)
        dw = rotate(q, w_dot_W)
        v = rotate(q, v_W)
        a = rotate(q, a_W)
        wr = cross(w, r)
        dwr, wwr = cross(dw, r), cross(w, wr)
        return (p_BP, q_BP, (v[0] - wr[0], v[1] - wr[1], v[2] - wr[2]) + w,
                (a[0] - dwr[0] - wwr[0], a[1] - dwr[1] - wwr[1], a[2] - dwr[2] - wwr[2]) + dw)

    def tool_motion(self, p_BP, q_BP, twist, acceleration) -> tuple:
        """
        Tool pose in W, twist and acceleration in W of a platform motion (inverse of above).

        :returns: ``(p_WT, q_WT, twist_W, acceleration_W)``: velocity of the tool origin and
            angular velocity, both in W, and their derivatives, as 6-tuples.
        """
        p_WT, q_WT = self.tool_pose(p_BP, q_BP)
        q_WB = conjugate(self.work_quaternion)
        r = rotate(q_BP, self.tool_position)
        w, dw = twist[3:], acceleration[3:]
        wr = cross(w, r)
        dwr, wwr = cross(dw, r), cross(w, wr)
        v = rotate(q_WB, (twist[0] + wr[0], twist[1] + wr[1], twist[2] + wr[2]))
        a = rotate(q_WB, (acceleration[0] + dwr[0] + wwr[0], acceleration[1] + dwr[1] + wwr[1],
                          acceleration[2] + dwr[2] + wwr[2]))
        return p_WT, q_WT, v + rotate(q_WB, w), a + rotate(q_WB, dw)

    def resolve_target(self, kind: str, position, quaternion, current_tool_pose) -> tuple:
        """
        Convert a target to the tool pose ``X_WT`` it asks for.

        :param kind: :data:`BASE` (``position, quaternion`` is the platform pose ``X_BP``),
            :data:`WORK` (the tool pose ``X_WT``) or :data:`TOOL` (the new tool frame in the
            current one: a move relative to the tool, turning about the pivot).
        :param current_tool_pose: ``(p_WT, q_WT)`` now commanded (for :data:`TOOL`).
        :raises ValueError: for an unknown kind.
        """
        p, q = tuple(position), tuple(quaternion)
        if kind == WORK:
            return p, q
        if kind == BASE:
            return self.tool_pose(p, q)
        if kind == TOOL:
            p0, q0 = current_tool_pose
            d = rotate(q0, p)
            return (p0[0] + d[0], p0[1] + d[1], p0[2] + d[2]), quaternion_product(q0, q)
        raise ValueError(f'unknown target frame {kind!r} (expected one of '
                         f'{", ".join(FRAME_KINDS)})')

    # --- arrays of rows ----------------------------------------------------------------

    def platform_poses(self, p_WT, q_WT) -> tuple:
        """Platform poses ``(P (N, 3), Q (N, 4))`` of N tool poses in W."""
        return tuple(rows(x) for x in self.platform_pose(columns(p_WT), columns(q_WT)))

    def tool_poses(self, p_BP, q_BP) -> tuple:
        """Tool poses ``(P (N, 3), Q (N, 4))`` in W of N platform poses."""
        return tuple(rows(x) for x in self.tool_pose(columns(p_BP), columns(q_BP)))

    def platform_motions(self, p_WT, q_WT, twists_W, accelerations_W) -> tuple:
        """
        :meth:`platform_motion` of N samples (twists and accelerations of shape (N, 6)).

        :returns: ``(P (N, 3), Q (N, 4), twists (N, 6), accelerations (N, 6))``.
        """
        t, a = columns(twists_W), columns(accelerations_W)
        out = self.platform_motion(columns(p_WT), columns(q_WT), t[:3], t[3:], a[:3], a[3:])
        return tuple(rows(x) for x in out)

    def tool_motions(self, p_BP, q_BP, twists, accelerations) -> tuple:
        """
        :meth:`tool_motion` of N samples.

        :returns: ``(P (N, 3), Q (N, 4), twists_W (N, 6), accelerations_W (N, 6))``.
        """
        out = self.tool_motion(columns(p_BP), columns(q_BP), columns(twists),
                               columns(accelerations))
        return tuple(rows(x) for x in out)


def frames_from_values(work_frame_pose=IDENTITY_POSE, tool_frame_pose=IDENTITY_POSE, *,
                       norm_tolerance: float = 1e-6) -> Frames:
    """
    Build :class:`Frames` from the two 7-value pose parameters.

    :raises PoseError: naming ``work_frame_pose`` or ``tool_frame_pose``.
    """
    pw, qw = pose_from_values('work_frame_pose', work_frame_pose, norm_tolerance=norm_tolerance)
    pt, qt = pose_from_values('tool_frame_pose', tool_frame_pose, norm_tolerance=norm_tolerance)
    return Frames(pw, qw, pt, qt)


def pose_error(position_a, quaternion_a, position_b, quaternion_b) -> tuple:
    """Distance (m) and rotation angle (rad) between two poses (inf beyond 1.8e308 m)."""
    d = math.dist(position_a, position_b)       # scaled: no overflow of the squares
    return d, rotation_angle(quaternion_to_matrix(np.asarray(quaternion_a, dtype=float)),
                             quaternion_to_matrix(np.asarray(quaternion_b, dtype=float)))
