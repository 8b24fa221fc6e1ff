# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The coordinates a move is planned in: what a planning space is, and the Ruckig bounds.

Each mechanism gives its own space (``mechanism.move_space(config)``): the hexapod plans the
tool pose in the work frame (``stewart_ros.core.hexapod.move_space``), the 3-PRS its three
coordinates (``stewart_ros.core.prs3.move_space``). A space has ``dofs``, ``groups`` (the
DOFs that share one Cartesian bound: translation, rotation), and turns a target into plan
coordinates (``target``, a :class:`Target`), one sample into a setpoint in pure Python
(``setpoint``, the command cycle) and N samples into :class:`Samples` with numpy
(``evaluate``, the pre-check). :func:`axis_bounds` splits a group's bound over its axes.
"""

from dataclasses import dataclass
import math

import numpy as np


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
