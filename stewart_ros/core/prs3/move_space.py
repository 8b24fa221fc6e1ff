# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The coordinates a 3-PRS move is planned in: its own ``(z, psi, theta)`` (three DOF).

See :meth:`Prs3Space.target` for what a tool-frame target means for a 3-PRS. One sample in
pure Python (:meth:`Prs3Space.setpoint`, the command cycle) and N samples with numpy
(:meth:`Prs3Space.evaluate`, the pre-check), as :mod:`stewart_ros.core.motion.spaces`
describes.
"""

import math

import numpy as np

from stewart_ros.core.limits import LimitViolation, REACH, SLIDER_MAX, SLIDER_MIN
from stewart_ros.core.motion.frames import BASE, pose_error
from stewart_ros.core.motion.spaces import Samples, Target
from stewart_ros.core.prs3.fast import fast_kinematics
from stewart_ros.core.prs3.fast_motion import fast_motion
from stewart_ros.core.prs3.orientation import euler_to_matrix, parasitic_yaw
from stewart_ros.core.prs3.poses import constrained_pose, coordinates_from_pose
from stewart_ros.core.rotation_vectors import columns, rotate, rows


class Prs3Space:
    """
    The 3-PRS coordinates ``(z, psi, theta)`` of the platform (three DOF).

    :param mechanism: a :class:`~stewart_ros.core.mechanism.Prs3Mechanism`.
    :param config: a :class:`~stewart_ros.core.motion.params.MotionConfig`.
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
        x = coordinates_from_pose(position, quaternion)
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

        A platform target (:data:`~stewart_ros.core.motion.frames.BASE`) gives its height and
        tilts,
        as in servo mode. A tool target (W, or relative to the tool) gives the direction of
        the tool z axis (two tilts) and the height of the tool origin along the work z
        axis: ``(psi, theta)`` solve ``R_BP(psi, theta) z_T^P = R_BW z_T^W`` (closed form
        when the tool z axis is the platform's, else Newton from there), then ``z`` follows
        linearly. The tool origin's other two coordinates and the yaw are what the
        constraints give; ``error`` is how far the reached tool pose is from the requested.
        """
        f = self.frames
        if kind == BASE:
            x = coordinates_from_pose(position, quaternion)
            requested = f.tool_pose(tuple(position), tuple(quaternion))
        else:
            requested = f.resolve_target(kind, position, quaternion, current_tool_pose)
            x = self._tool_coordinates(*requested)
        p, q = constrained_pose(self.geometry, *x)
        reached = f.tool_pose(tuple(p.tolist()), tuple(q.tolist()))
        return Target(tuple(float(v) for v in x), None, requested, reached,
                      pose_error(*requested, *reached))

    def _tool_coordinates(self, p_WT, q_WT) -> tuple:
        f = self.frames
        n = np.array(rotate(f.work_quaternion, rotate(q_WT, (0.0, 0.0, 1.0))))
        tilts = point_axis(np.array(self._tool_z), n)
        if tilts is None:
            raise ValueError(f'the 3-PRS cannot point its tool z axis along {n.tolist()} '
                             '(base frame) without turning its platform over')
        x, R = tilts
        psi, theta = x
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


def point_axis(u, n, *, tolerance: float = 1e-12):
    """
    Tilts ``(psi, theta)`` of the least tilted platform that turns its axis ``u`` onto ``n``.

    ``R_BP(psi, theta) u = n`` with the parasitic yaw of the constraints: two equations in
    two tilts, solved by Newton from three starts (the tilts that point the platform z axis
    along ``n``, the level platform, and those of the least rotation taking ``u`` to ``n``),
    since one start alone misses solutions far from it (a tool axis tilted on the platform).
    Of the solutions with the platform up (its z axis above the horizon,
    ``R[2, 2] > 0``), the least tilted (largest ``R[2, 2]``) is taken.

    :param u: unit axis in the platform frame.
    :param n: unit direction in the base frame.
    :param tolerance: largest error of ``R u`` normal to ``n`` of a solution.
    :returns: ``((psi, theta), R_BP)``, or None when no platform that is up points it.
    """
    # R u is parallel to n where its components along two axes normal to n vanish (two
    # components of R u - n would also vanish at n mirrored in their plane).
    side = np.cross(n, np.eye(3)[int(np.argmin(np.abs(n)))])
    side /= np.linalg.norm(side)
    normal = np.array([side, np.cross(n, side)])

    def residual(angles):
        R = euler_to_matrix(parasitic_yaw(*angles), *angles)
        return normal @ (R @ u), R

    def tilts_of(axis):           # the tilts whose platform z axis is ``axis`` (yaw aside)
        return np.array([-math.asin(max(-1.0, min(1.0, axis[1]))),
                         math.atan2(axis[0], axis[2])])

    # The least rotation taking u to n (quaternion (u x n, 1 + u . n)), applied to z.
    turn, w = np.cross(u, n), 1.0 + float(u @ n)
    if w > 1e-12:
        norm = math.sqrt(float(turn @ turn) + w * w)
        least = rotate((*(turn / norm).tolist(), w / norm), (0.0, 0.0, 1.0))
    else:                         # u opposite n: turned over whichever way
        least = (0.0, 0.0, -1.0)
    # The platform z axis keeps its angle to u, so it lies on a cone about n: no solution is
    # less tilted than the angle of n to the vertical less that of u to the platform z axis.
    # A solution that tilt is the answer, and the other starts are not tried.
    up = math.cos(abs(math.acos(max(-1.0, min(1.0, float(n[2]))))
                      - math.acos(max(-1.0, min(1.0, float(u[2]))))))
    best = None
    for x in (tilts_of(n), np.zeros(2), tilts_of(least)):
        if best is not None and best[1][2, 2] >= up - 1e-12:
            break
        for _ in range(30):
            F, R = residual(x)
            if np.max(np.abs(F)) < 0.01 * tolerance:
                break
            h = 1e-7
            J = np.column_stack([(residual(x + h * e)[0] - F) / h for e in np.eye(2)])
            if not abs(np.linalg.det(J)) > 1e-12:
                break                   # a singular step: no tilts point the axis there
            step = np.linalg.solve(J, F)
            x = x - step * min(1.0, 0.5 / max(float(np.max(np.abs(step))), 1e-300))
        F, R = residual(x)
        if (np.max(np.abs(F)) < tolerance and (R @ u) @ n > 0.0 and R[2, 2] > 0.0
                and (best is None or R[2, 2] > best[1][2, 2])):
            best = (_level_tilts(float(x[0]), float(x[1])), R)
    return best


def _level_tilts(psi: float, theta: float) -> tuple:
    """
    Return the tilts in (-pi/2, pi/2) of an orientation whose platform is up.

    With ``cos psi cos theta > 0``, Newton may have returned angles a turn away, or
    ``(pi - psi, theta + pi)`` (the same rotation, yaw included).
    """
    psi, theta = math.remainder(psi, 2.0 * math.pi), math.remainder(theta, 2.0 * math.pi)
    if math.cos(psi) < 0.0:
        psi, theta = math.remainder(math.pi - psi, 2.0 * math.pi), math.remainder(
            theta + math.pi, 2.0 * math.pi)
    return psi, theta
