# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The 3-PRS adapter: what the rest of the suite asks of a 3-PRS mechanism.

See :class:`stewart_ros.core.mechanism.Mechanism` for the interface; registered as
``mechanism: 3prs`` in :mod:`stewart_ros.core.registry`. A target pose gives its height and
tilts; the pose reached (parasitic x, y and yaw) is reported with the IK answer.
"""

import math

import numpy as np

from stewart_ros.core.candidates import AUTO, NEWTON
from stewart_ros.core.limits import LimitViolation, REACH
from stewart_ros.core.mechanism import IKAnswer, SceneParts
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.core.prs3.backend import Prs3FKBackend
from stewart_ros.core.prs3.config import MECHANISM, prs3_geometry_from_parameters, PRS3_PARAMETERS
from stewart_ros.core.prs3.kinematics import batch_solve, condition_number, jacobian, solve_ik
from stewart_ros.core.prs3.models import DYNAMICS_MODELS, DYNAMICS_PARAMETERS, Prs3DynamicsModel
from stewart_ros.core.prs3.motion import platform_motion
from stewart_ros.core.prs3.move_space import Prs3Space
from stewart_ros.core.prs3.poses import (constrained_poses, coordinates_from_motion,
                                         coordinates_from_pose)
from stewart_ros.core.prs3.workspace import tilt_slice
from stewart_ros.core.workspace import Slice


class Prs3Mechanism:
    """Adapter of a 3-PRS mechanism (a :class:`~.geometry.Prs3Geometry`)."""

    name = MECHANISM
    title = '3-PRS'
    parameters = PRS3_PARAMETERS
    has_parasitic_motion = True
    dynamics_models = DYNAMICS_MODELS
    dynamics_parameters = DYNAMICS_PARAMETERS

    @classmethod
    def from_parameters(cls, values: dict) -> 'Prs3Mechanism':
        """
        Build the adapter from checked parameter values.

        :raises GeometryError: naming a missing or invalid parameter.
        """
        return cls(prs3_geometry_from_parameters(values))

    def __init__(self, geometry):
        self.geometry = geometry
        self.actuator_names = geometry.leg_names
        self.actuator_min = geometry.slider_min
        self.actuator_max = geometry.slider_max

    def ik(self, x, y, z, qx, qy, qz, qw, twist=None) -> IKAnswer:
        """Slider positions for the target's height and tilts, and the pose reached."""
        coords, coords_dot, _ = coordinates_from_motion(
            (x, y, z), (qx, qy, qz, qw), None if twist is None else twist)
        solution = solve_ik(self.geometry, *coords, x_dot=coords_dot)
        violations = solution.violations + tuple(
            LimitViolation(i, self.actuator_names[i], REACH, math.nan, self.geometry.leg_length)
            for i in solution.unreachable)
        rates = None if solution.rates is None else solution.rates.tolist()
        return IKAnswer(solution.sliders.tolist(), rates, violations,
                        (solution.position, solution.quaternion))

    def within_limits(self, positions, quaternions) -> np.ndarray:
        """Reachability of N poses from their heights and tilts, shape (N,)."""
        x = np.array([coordinates_from_pose(p, q)
                      for p, q in zip(positions, quaternions)]).reshape(-1, 3)
        return batch_solve(self.geometry, x)[1]

    def reached_poses(self, positions, quaternions) -> tuple:
        """
        Return the poses reached for N target poses: their heights and tilts, parasitic motion.

        :returns: ``(positions (N, 3), quaternions (N, 4))``, the x, y and yaw those of
            the constraints.
        """
        x = np.array([coordinates_from_pose(p, q)
                      for p, q in zip(positions, quaternions)]).reshape(-1, 3)
        return constrained_poses(self.geometry, x)

    def home_actuators(self) -> np.ndarray:
        """Return the slider positions at the home pose, m."""
        return solve_ik(self.geometry, *self.geometry.home).sliders

    def condition_number(self, position, quaternion) -> float:
        """Condition number of the constrained 3x3 Jacobian at a pose's height and tilts."""
        coords = coordinates_from_pose(position, quaternion)
        return condition_number(self.geometry, jacobian(self.geometry, *coords))

    def twist_from_rates(self, position, quaternion, rates) -> np.ndarray:
        """
        Full twist (v, w), parasitic motion included, from slider rates.

        ``(z_dot, psi_dot, theta_dot) = J^-1 d_dot`` with the constrained Jacobian, then the
        platform motion of those rates.

        :raises numpy.linalg.LinAlgError: at a singular pose.
        """
        coords = coordinates_from_pose(position, quaternion)
        J = jacobian(self.geometry, *coords)
        if not np.all(np.isfinite(J)):
            raise np.linalg.LinAlgError('a leg cannot reach at this pose')
        x_dot = np.linalg.solve(J, np.asarray(rates, dtype=float))
        m = platform_motion(self.geometry, coords, x_dot)
        return np.r_[m.velocity[0], m.omega[0]]

    def joint_angles(self, position, quaternion) -> dict:
        """Return no joint angles: the 3-PRS joints have no cone limits."""
        return {}

    def fk_backend(self, **options) -> Prs3FKBackend:
        """
        Return the tracker's candidate solver: Newton in (z, psi, theta), modes by elimination.

        :raises ValueError: naming ``fk_method`` for anything but auto or newton.
        """
        if options.pop('method', AUTO) not in (AUTO, NEWTON):
            raise ValueError('fk_method: a 3-PRS is tracked with newton (every mode at '
                             'start-up); use auto or newton')
        return Prs3FKBackend(self.geometry, **options)

    def dynamics_model(self, model: str, values: dict) -> Prs3DynamicsModel:
        """Return the inverse-dynamics model ``model`` (``actuator_force_limit`` of ``values``)."""
        return Prs3DynamicsModel(model, self.geometry, values)

    def move_space(self, config) -> Prs3Space:
        """Return the coordinates a move is planned in: the height and the two tilts."""
        return Prs3Space(self, config)

    def scene_parts(self, position, quaternion) -> SceneParts:
        """Return the rail points, the legs from slider to spherical joint, the rails."""
        g = self.geometry
        position = np.asarray(position, dtype=float)
        R = quaternion_to_matrix(np.asarray(quaternion, dtype=float))
        sliders = solve_ik(g, *coordinates_from_pose(position, quaternion)).sliders
        upper = position + g.platform_points @ R.T
        lower = g.rail_points + sliders[:, None] * g.rail_directions
        rails = np.stack((g.rail_points + g.slider_min[:, None] * g.rail_directions,
                          g.rail_points + g.slider_max[:, None] * g.rail_directions), axis=1)
        return SceneParts(np.array(g.rail_points), lower, upper, rails, sliders)

    def workspace_extent(self) -> float:
        """Half-width of the default workspace grid of the tilts: 1 rad."""
        return 1.0

    def workspace_slice(self, z: float, quaternion, u, v, admissible=None) -> Slice:
        """Reachable tilts (psi, theta) on a grid at height ``z`` (the orientation is the grid)."""
        return tilt_slice(self.geometry, z, u, v, admissible)

    def orientation_range(self, position, admissible=None) -> None:
        """Return None: the tilt slices are the 3-PRS's orientation range."""
        return None

    def describe(self) -> str:
        """Name the mechanism and its actuators."""
        return f'{self.name} mechanism, actuators ' + ', '.join(self.actuator_names)
