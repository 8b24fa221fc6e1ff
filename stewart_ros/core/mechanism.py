# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What the rest of the suite asks of a mechanism: one adapter object per mechanism.

A mechanism lives in a folder of its own (``stewart_ros.core.hexapod``,
``stewart_ros.core.prs3``) and is known to the suite through one adapter class, registered
in :mod:`stewart_ros.core.registry`. The nodes, the CLI and the mechanism-independent
services of the core (tracking, dynamics facade, motion layer, reachability, workspace,
markers) are written once against :class:`Mechanism`; nothing outside a mechanism's
folder asks which mechanism it has. The shared result types are defined here.
"""

from dataclasses import dataclass
from typing import Protocol

import numpy as np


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


@dataclass(frozen=True)
class SceneParts:
    """
    What a viewer draws of a mechanism at a pose, in the base frame (m).

    :ivar base_points: the base joints or rail points, shape (k, 3).
    :ivar lower: the lower end of each leg (base joint or slider), shape (n, 3).
    :ivar upper: the upper end of each leg (platform joint), shape (n, 3).
    :ivar rails: start and end of each rail, shape (n, 2, 3) (empty without rails).
    :ivar actuators: the actuator positions, shape (n,), m (NaN where unknown).
    """

    base_points: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    rails: np.ndarray
    actuators: np.ndarray


class Mechanism(Protocol):
    """
    The adapter of one mechanism (see :mod:`stewart_ros.core.hexapod.mechanism`).

    Class attributes: ``name`` (the ``mechanism`` parameter's value), ``parameters`` (its
    :class:`~stewart_ros.core.params.ParamSpec` tuple), ``has_parasitic_motion`` (the pose
    reached differs from a 6-DOF target), ``dynamics_models`` (model names, the default
    first) and ``dynamics_parameters`` (the specs its dynamics read). Instance attributes:
    ``geometry`` (frozen), ``actuator_names``, ``actuator_min``, ``actuator_max``.
    """

    name: str
    parameters: tuple
    has_parasitic_motion: bool
    dynamics_models: tuple
    dynamics_parameters: tuple

    @classmethod
    def from_parameters(cls, values: dict) -> 'Mechanism':
        """Build the adapter from checked parameter values (raises GeometryError)."""

    def ik(self, x, y, z, qx, qy, qz, qw, twist=None) -> IKAnswer:
        """Actuator positions, rates and limit violations of one target pose."""

    def reached_poses(self, positions, quaternions) -> tuple:
        """Return the poses ``(P (N, 3), Q (N, 4))`` reached for N targets (parasitic motion)."""

    def home_actuators(self) -> np.ndarray:
        """Return the actuator positions at the home pose, m."""

    def within_limits(self, positions, quaternions) -> np.ndarray:
        """Reachability of N poses in one vectorised pass, shape (N,) bool."""

    def condition_number(self, position, quaternion) -> float:
        """Condition number of the actuator Jacobian at a pose (unit-free)."""

    def twist_from_rates(self, position, quaternion, rates) -> np.ndarray:
        """Twist of the platform origin from actuator rates (LinAlgError when singular)."""

    def joint_angles(self, position, quaternion) -> dict:
        """Named joint angles at a pose (rad) where the mechanism limits them, else empty."""

    def fk_backend(self, **options):
        """
        Return the candidate solver of :class:`~stewart_ros.core.tracking.FKTracker`.

        :raises ValueError: naming ``fk_method`` for a method the mechanism does not have.
        """

    def dynamics_model(self, model: str, values: dict):
        """Return the inverse-dynamics model ``model`` built from checked parameters."""

    def move_space(self, config):
        """Return the coordinates a move is planned in (:mod:`stewart_ros.core.motion`)."""

    def scene_parts(self, position, quaternion) -> SceneParts:
        """Return what a viewer draws at a pose."""

    def describe(self) -> str:
        """Summarise the mechanism in a few words (``stewart check-config``)."""

    def workspace_extent(self) -> float:
        """Half-width of the default grid of :meth:`workspace_slice`."""

    def workspace_slice(self, z: float, quaternion, u, v, admissible=None):
        """
        Reachability map at height ``z`` (:class:`~stewart_ros.core.workspace.Slice`).

        ``admissible``: None, or a further test of N platform poses (the poses reached),
        ``(P (N, 3), Q (N, 4)) -> (N,) bool``; what it refuses is unreachable.
        """

    def orientation_range(self, position, admissible=None):
        """Tilt and yaw range at a position (``admissible`` as above), or None (the slices)."""
