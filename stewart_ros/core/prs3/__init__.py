# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Kinematics and inverse dynamics of the general 3-PRS mechanism (Li & Xu 2005).

Independent coordinates ``x = (z, psi, theta)``: platform height (m) and the tilts about the
base x and y axes (rad) of ``R_BP = Ry(theta) Rx(psi) Rz(phi)``; the yaw ``phi`` and the
translation ``p_x``, ``p_y`` are parasitic (:mod:`.orientation`). Module map:

* :mod:`.geometry`, :mod:`.config`: frozen validated geometry, parameter schema, YAML;
* :mod:`.orientation`, :mod:`.poses`: Euler convention, parasitic motion, conversions;
* :mod:`.motion`: positions, velocities, accelerations of all bodies (vectorised);
* :mod:`.kinematics`: inverse kinematics, constrained Jacobian, limits;
* :mod:`.fk_all`, :mod:`.fk_newton`, :mod:`.fk_result`: forward kinematics;
* :mod:`.dynamics`, :mod:`.energy`: inverse dynamics (two models) and energies.
"""

from stewart_ros.core.prs3.config import (prs3_geometry_from_file, prs3_geometry_from_parameters,
                                          PRS3_PARAMETERS)
from stewart_ros.core.prs3.dynamics import (FULL, FULL_VIRTUAL_WORK, inverse_dynamics,
                                            inverse_dynamics_from_motion,
                                            inverse_dynamics_trajectory, Prs3DynamicsError,
                                            Prs3DynamicsResult, SIMPLIFIED)
from stewart_ros.core.prs3.fk_all import forward_kinematics_all
from stewart_ros.core.prs3.fk_newton import forward_kinematics_newton, Prs3FKTracker
from stewart_ros.core.prs3.fk_result import Prs3FKMode, Prs3FKResult, select_mode
from stewart_ros.core.prs3.geometry import make_prs3_geometry, Prs3Geometry
from stewart_ros.core.prs3.kinematics import (batch_solve, condition_number, jacobian,
                                              Prs3IKSolution, slider_positions, solve_ik)
from stewart_ros.core.prs3.motion import platform_motion, ROOT_LOWER, ROOT_UPPER
from stewart_ros.core.prs3.poses import (constrained_pose, constrained_poses, constraint_residuals,
                                         coordinates_from_motion, coordinates_from_pose,
                                         pose_distance)

__all__ = [
    'FULL', 'FULL_VIRTUAL_WORK', 'SIMPLIFIED', 'inverse_dynamics',
    'inverse_dynamics_from_motion', 'inverse_dynamics_trajectory', 'Prs3DynamicsError',
    'Prs3DynamicsResult',
    'PRS3_PARAMETERS', 'Prs3FKMode', 'Prs3FKResult', 'Prs3FKTracker', 'Prs3Geometry',
    'Prs3IKSolution', 'ROOT_LOWER', 'ROOT_UPPER', 'batch_solve', 'condition_number',
    'constrained_pose', 'constrained_poses', 'constraint_residuals',
    'coordinates_from_motion', 'coordinates_from_pose', 'forward_kinematics_all',
    'forward_kinematics_newton', 'jacobian', 'make_prs3_geometry', 'platform_motion',
    'pose_distance', 'prs3_geometry_from_file', 'prs3_geometry_from_parameters',
    'select_mode', 'slider_positions', 'solve_ik',
]
