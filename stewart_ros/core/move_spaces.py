# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The coordinates a move is planned in, and what each sample of them commands.

:class:`HexapodSpace` (six DOF): the tool origin ``p_WT`` (m, in W) and a rotation vector
``r`` (rad, in W) with ``R_WT = exp([r]x) R0``, the anchor ``R0`` being the tool orientation
at the (re)plan (see :mod:`stewart_ros.core.rotation_vectors`): at the start ``r = 0`` and
``r_dot`` is the angular velocity, so a re-plan continues velocity and acceleration; a move
from rest along ``r_target = log(R_target R0^T)`` turns about a fixed axis through the pivot.

:class:`Prs3Space` (three DOF): the platform's own coordinates ``(z, psi, theta)``; see
:meth:`Prs3Space.target` for what a tool-frame target means for a 3-PRS.

Both give one sample in pure Python (:meth:`setpoint`, the command cycle) and N samples with
numpy (:meth:`evaluate`, the pre-check), and the per-axis Ruckig bounds of a plan
(:func:`axis_bounds`).
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core import prs3
from stewart_ros.core.frames import BASE, pose_error
from stewart_ros.core.limits import LimitViolation, REACH, SLIDER_MAX, SLIDER_MIN
from stewart_ros.core.pose import rotate_by_vector, rotation_vector_between
from stewart_ros.core.prs3.fast import fast_kinematics
from stewart_ros.core.prs3.fast_motion import fast_motion
from stewart_ros.core.prs3.orientation import euler_to_matrix, parasitic_yaw
from stewart_ros.core.rotation_vectors import (angular_motion, angular_motions, columns,
                                               quaternion_product,
                                               quaternions_from_rotation_vectors, rotate, rows)

#: Smallest share of a group's bound that every axis keeps (Ruckig needs positive bounds).
AXIS_FLOOR = 1e-3


@dataclass(frozen=True)
class Target:
    """
    A target in plan coordinates.

    :ivar coordinates: where the move ends, one value per DOF.
    :ivar anchor: the anchor orientation the coordinates refer to (hexapod), else None.
    :ivar requested: ``(p_WT, q_WT)`` asked for.
    :ivar reached: ``(p_WT, q_WT)`` the mechanism reaches there (= requested for a hexapod).
    :ivar error: ``(distance m, angle rad)`` between requested and reached.
    """

    coordinates: tuple
    anchor: tuple | None
    requested: tuple
    reached: tuple
    error: tuple = (0.0, 0.0)


@dataclass(frozen=True)
class Samples:
    """
    N samples of a planned motion, everything the pre-check looks at (arrays of N rows).

    :ivar within: actuator strokes and joint cones (tightened by the margin) hold, (N,).
    :ivar tool_position, tool_quaternion: ``X_WT``, (N, 3) and (N, 4).
    :ivar tool_twist: velocity of the tool origin and angular velocity, in W, (N, 6).
    :ivar tool_acceleration: their derivatives, (N, 6).
    :ivar rates, accelerations: actuator rates and accelerations, (N, n).
    """

    within: np.ndarray
    tool_position: np.ndarray
    tool_quaternion: np.ndarray
    tool_twist: np.ndarray
    tool_acceleration: np.ndarray
    rates: np.ndarray
    accelerations: np.ndarray


def axis_bounds(groups, delta, velocity, acceleration, kinematic, scale: float) -> tuple:
    """
    Per-axis velocity, acceleration and jerk bounds for Ruckig, from magnitude bounds.

    Each group of axes (translation, rotation) has magnitude bounds ``(V, A, J)``; its axes
    get ``V w_i``, ``A w_i``, ``J w_i`` with ``sum(w_i^2) = 1``, a box inscribed in the
    ball, so no vector inside the box exceeds the magnitude. ``w`` follows the move:
    ``w_i^2 ~ d_i^2 + (v0_i / V)^2 + (a0_i / A)^2 + f^2`` with ``d`` the unit displacement,
    ``(v0, a0)`` the current motion and ``f`` = :data:`AXIS_FLOOR`. From rest ``w`` is the
    direction of the displacement (to ``f^2``), so a straight move reaches the full bound
    along its path. The bounds are scaled by ``s``, ``s^2``, ``s^3`` (uniform slow-down).

    :param groups: ``((indices, (V, A, J)), ...)``.
    :returns: ``(max_velocity, max_acceleration, max_jerk)`` lists.
    """
    n = len(delta)
    vmax, amax, jmax = [0.0] * n, [0.0] * n, [0.0] * n
    for axes, (V, A, J) in groups:
        norm = math.sqrt(sum(delta[i] * delta[i] for i in axes))
        u2 = [(delta[i] / norm) ** 2 if norm > 0.0 else 0.0 for i in axes]
        u2 = [u + (velocity[i] / V) ** 2 + (acceleration[i] / A) ** 2 + AXIS_FLOOR ** 2
              for u, i in zip(u2, axes)]
        total = math.sqrt(sum(u2))
        for u, i in zip(u2, axes):
            w = math.sqrt(u) / total
            vmax[i], amax[i], jmax[i] = V * w * scale, A * w * scale ** 2, J * w * scale ** 3
    return vmax, amax, jmax


class HexapodSpace:
    """
    Tool position and rotation vector about the anchor orientation, in W (six DOF).

    :param mechanism: a :class:`~stewart_ros.core.mechanism.StewartMechanism`.
    :param config: a :class:`~stewart_ros.core.motion_params.MotionConfig`.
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
        """Express a target in coordinates (its frame: see :mod:`stewart_ros.core.frames`)."""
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


class Prs3Space:
    """
    The 3-PRS coordinates ``(z, psi, theta)`` of the platform (three DOF).

    :param mechanism: a :class:`~stewart_ros.core.mechanism.Prs3Mechanism`.
    :param config: a :class:`~stewart_ros.core.motion_params.MotionConfig`.
    :raises ValueError: naming ``work_frame_pose`` when the work z axis is horizontal (no
        tool height can be commanded along it).
    """

    dofs = 3

    def __init__(self, mechanism, config):
        self.mechanism = mechanism
        self.geometry = g = mechanism.geometry
        self.frames = f = config.frames
        k = config.kinematic
        self.groups = (((0,), k.linear), ((1, 2), k.angular))
        self._fast = fast_motion(g)
        self._pose = fast_kinematics(g).pose
        self._names = g.leg_names
        self._min, self._max = tuple(g.slider_min.tolist()), tuple(g.slider_max.tolist())
        self._work_z = rotate(f.work_quaternion, (0.0, 0.0, 1.0))
        if abs(self._work_z[2]) < 1e-6:
            raise ValueError('work_frame_pose: the work z axis is horizontal; a 3-PRS moves '
                             'its tool along the base z axis only')
        self._tool_z = rotate(f.tool_quaternion, (0.0, 0.0, 1.0))

    def rest(self, position, quaternion) -> tuple:
        """Coordinates of the platform pose ``X_BP`` (its height and tilts) at rest."""
        x = prs3.coordinates_from_pose(position, quaternion)
        return (tuple(x), (0.0,) * 3, (0.0,) * 3), None

    def reanchor(self, coords, anchor) -> tuple:
        """Return the state unchanged: the coordinates need no anchor."""
        return coords, anchor

    def settled(self, coords, anchor, setpoint) -> tuple:
        """Return the state at the end of a move: its coordinates, at rest."""
        return coords, anchor

    def target(self, kind, position, quaternion, current_tool_pose, anchor) -> Target:
        """
        Express a target in the 3-PRS coordinates (it has three of the six DOF).

        A platform target (:data:`~stewart_ros.core.frames.BASE`) gives its height and tilts,
        as in servo mode. A tool target (W, or relative to the tool) gives the direction of
        the tool z axis (two tilts) and the height of the tool origin along the work z
        axis: ``(psi, theta)`` solve ``R_BP(psi, theta) z_T^P = R_BW z_T^W`` (closed form
        when the tool z axis is the platform's, else Newton from there), then ``z`` follows
        linearly. The tool origin's other two coordinates and the yaw are what the
        constraints give; ``error`` is how far the reached tool pose is from the requested.
        """
        f = self.frames
        if kind == BASE:
            x = prs3.coordinates_from_pose(position, quaternion)
            requested = f.tool_pose(tuple(position), tuple(quaternion))
        else:
            requested = f.resolve_target(kind, position, quaternion, current_tool_pose)
            x = self._tool_coordinates(*requested)
        p, q = prs3.constrained_pose(self.geometry, *x)
        reached = f.tool_pose(tuple(p.tolist()), tuple(q.tolist()))
        return Target(tuple(float(v) for v in x), None, requested, reached,
                      pose_error(*requested, *reached))

    def _tool_coordinates(self, p_WT, q_WT) -> tuple:
        f = self.frames
        n = np.array(rotate(f.work_quaternion, rotate(q_WT, (0.0, 0.0, 1.0))))
        u = np.array(self._tool_z)
        x = np.array([-math.asin(max(-1.0, min(1.0, n[1]))), math.atan2(n[0], n[2])])

        def residual(angles):
            R = euler_to_matrix(parasitic_yaw(*angles), *angles)
            return (R @ u - n)[:2], R

        for _ in range(30):
            F, R = residual(x)
            if np.max(np.abs(F)) < 1e-14:
                break
            h = 1e-7
            J = np.column_stack([(residual(x + h * e)[0] - F) / h for e in np.eye(2)])
            x = x - np.linalg.solve(J, F)
        F, R = residual(x)
        if not (np.max(np.abs(F)) < 1e-12 and (R @ u) @ n > 0.0):
            raise ValueError(f'the 3-PRS cannot point its tool z axis along {n.tolist()} '
                             '(base frame)')
        psi, theta = float(x[0]), float(x[1])
        b = self.geometry.platform_radius
        px, py = 0.5 * b * (R[0, 0] - R[1, 1]), -b * R[1, 0]          # parasitic, eqs. 21-22
        e = self._work_z
        offset = R @ np.array(f.tool_position) - np.array(f.work_position)
        # height of the tool origin along the work z axis: e . (p_BP + R p_PT - p_BW)
        z = (p_WT[2] - e[0] * px - e[1] * py - float(np.dot(e, offset))) / e[2]
        return z, psi, theta

    def setpoint(self, c, cd, cdd, anchor=None, tool_quaternion=None) -> tuple:
        """Everything one sample commands, in pure Python (as :meth:`HexapodSpace.setpoint`)."""
        out = self._fast.evaluate(c, cd, cdd)
        if out is None:
            return self._unreachable(c)
        p_BP, q_BP, twist, acc, sliders, rates, accelerations = out
        violations = self._strokes(sliders)
        p_WT, q_WT, tool_twist, tool_acc = self.frames.tool_motion(p_BP, q_BP, twist, acc)
        return (p_BP, q_BP, twist, acc, list(sliders), list(rates), list(accelerations), p_WT,
                q_WT, tool_twist, tool_acc, violations)

    def _strokes(self, sliders) -> tuple:
        """Stroke violations of slider positions, and ``reach`` for a leg that cannot."""
        out = ()
        for i, d in enumerate(sliders):
            if not math.isfinite(d):
                out += (LimitViolation(i, self._names[i], REACH, math.nan,
                                       self.geometry.leg_length),)
            elif d < self._min[i]:
                out += (LimitViolation(i, self._names[i], SLIDER_MIN, d, self._min[i]),)
            elif d > self._max[i]:
                out += (LimitViolation(i, self._names[i], SLIDER_MAX, d, self._max[i]),)
        return out

    def _unreachable(self, c) -> tuple:
        """Refuse a sample without second-order motion (a leg cannot reach, or turned over)."""
        p_BP, q_BP, _, _, sliders, _, _ = self._pose(*c)
        violations = self._strokes(sliders)
        if not violations:      # turned over, or a leg square to its rail: singular
            violations = tuple(LimitViolation(i, self._names[i], REACH, math.nan,
                                              self.geometry.leg_length) for i in range(3))
        p_WT, q_WT = self.frames.tool_pose(p_BP, q_BP)
        nan3 = [math.nan] * 3
        return (p_BP, q_BP, (0.0,) * 6, (0.0,) * 6, list(sliders), nan3, nan3, p_WT, q_WT,
                (0.0,) * 6, (0.0,) * 6, violations)

    def evaluate(self, C, CD, CDD, anchor=None, *, margin: float) -> Samples:
        """Evaluate N coordinate states (arrays (N, 3)) for the pre-check."""
        (p, q, twist, acc, sliders, rates, accs), within = self._fast.evaluate_arrays(
            columns(C), columns(CD), columns(CDD))
        for d, lo, hi in zip(sliders, self._min, self._max):
            within &= (d >= lo + margin) & (d <= hi - margin)
        tool = self.frames.tool_motion(p, q, twist, acc)
        return Samples(within, *(rows(x) for x in tool), rows(rates), rows(accs))
