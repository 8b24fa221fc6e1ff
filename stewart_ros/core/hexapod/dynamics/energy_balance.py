# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Rod forces from the power balance of a rigid platform on massless rods.

After Alyushin & Elenev (2010). Every particle of the platform moves with
``xdot = v + Phi w`` where (v, w) is the twist of the pole (here the platform origin) and
``Phi = -[r]`` for the particle at r from the pole. The power of the six rod forces must
equal the rate of change of the platform's kinetic and potential energy plus the power of
the technological force ``T`` that the tool exerts on its surroundings at the point N::

    sum_i f_i ldot_i = m a_M . xdot_M - m g . xdot_M + (I_c wdot + w x I_c w) . w
                       + T . xdot_N + T_m . w

with ``ldot_i = n_i . (v + Phi_i w)``. The balance holds for every admissible velocity, so
the coefficients of the six velocity components give six linear equations for the rod
forces (Jourdain's principle). Two deviations from the printed paper, both needed for the
equations to be right: the inertia torque carries the gyroscopic term ``w x I_c w`` (its
power vanishes along the actual motion, so the paper's rate of kinetic energy, written
with principal moments only, loses it when coefficients are equated) and the full inertia
tensor is used instead of three principal moments.

In the suite's convention the external wrench (F, M_ext) acts ON the platform, so the
technological force is ``T = -F`` and ``T_m = -M_ext``. Leg masses are ignored.
"""

import numpy as np

from stewart_ros.core.hexapod.dynamics.legs import (CHUNK, in_chunks, leg_kinematics, LegForces,
                                                    solve_leg_forces)
from stewart_ros.core.hexapod.dynamics.single_sample import FastForces
from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.hexapod.mass_properties import MassProperties
from stewart_ros.core.rigid_body import cross
from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.trajectory import Trajectory


def _phi_transpose(r: FloatArray, y: FloatArray) -> FloatArray:
    """Phi^T y for Phi = -[r]: the angular-velocity coefficient r x y of the power y . xdot."""
    return cross(r, y)


class EnergyBalanceDynamics:
    """
    The massless-rod model; one instance per mechanism.

    :param geometry: the hexapod.
    :param mass: mass properties; only the platform's mass, CoM, inertia, the gravity and
        the tool point are used.
    """

    name = 'energy_balance'

    def __init__(self, geometry: StewartGeometry, mass: MassProperties):
        self.geometry = geometry
        self.mass = mass
        self._b = np.array(geometry.base_joints)
        self._a = np.array(geometry.platform_joints)
        # Same balance on Python floats for one sample (the legs' masses left out).
        self._fast = FastForces(geometry, mass, legs=False)

    def _coefficients(self, traj: Trajectory, kin):
        """Velocity coefficients of the rod power (N, 6, 6) and of the other powers (N, 6)."""
        mp = self.mass
        R = traj.rotations
        w, alpha = traj.twists[:, 3:], traj.accelerations[:, 3:]
        # Rod power sum_i f_i n_i . (v + Phi_i w): coefficients of v and of w per rod.
        rods = np.concatenate((kin.directions, _phi_transpose(kin.arms, kin.directions)),
                              axis=-1).swapaxes(1, 2)
        # Kinetic and potential energy of the platform: m (a_M - g) . xdot_M.
        r_m = R @ mp.platform_com
        a_m = traj.accelerations[:, :3] + cross(alpha, r_m) + cross(w, cross(w, r_m))
        inertial = mp.platform_mass * (a_m - mp.gravity)
        I_c = R @ mp.platform_inertia @ np.swapaxes(R, 1, 2)
        torque = (I_c @ alpha[..., None])[..., 0] + cross(w, (I_c @ w[..., None])[..., 0])
        # Technological force T = -F at N and moment T_m = -M_ext.
        r_n = R @ mp.tool_point
        tech, tech_m = -traj.wrenches[:, :3], -traj.wrenches[:, 3:]
        rhs_v = inertial + tech
        rhs_w = _phi_transpose(r_m, inertial) + torque + _phi_transpose(r_n, tech) + tech_m
        return rods, np.concatenate((rhs_v, rhs_w), axis=1)

    def trajectory_forces(self, traj: Trajectory, *, chunk: int = CHUNK) -> LegForces:
        """
        Rod forces of every sample in one vectorised call; arrays of shape (N, 6).

        :param chunk: samples per vectorised pass (memory and cache use).
        :raises DynamicsError: when the rod directions are singular at a sample.
        """
        return in_chunks(self._forces, traj, chunk)

    def _forces(self, traj: Trajectory) -> LegForces:
        kin = leg_kinematics(self._b, self._a, traj)
        rods, rhs = self._coefficients(traj, kin)
        return LegForces(solve_leg_forces(rods, rhs), kin.lengths, kin.rates,
                         kin.accelerations)

    def forces(self, position, R, twist=None, acceleration=None, wrench=None) -> LegForces:
        """Rod forces of one sample; arrays of shape (6,). Arguments as in LagrangeDynamics."""
        return self._fast.leg_forces(position, R, twist, acceleration, wrench)

    def sample(self, position, R, twist=None, acceleration=None, wrench=None):
        """Rod forces of one sample inside the limits; as :meth:`LagrangeDynamics.sample`."""
        return self._fast.sample(position, R, twist, acceleration, wrench)


def static_forces(geometry: StewartGeometry, mass: MassProperties, position, R,
                  wrench=None) -> FloatArray:
    """
    Rod forces that hold the platform, its payload and an external wrench at rest, (6,).

    The quasi-static special case of the power balance: zero velocity and acceleration.

    :param position: platform origin in B, m.
    :param R: rotation matrix R_BP.
    :param wrench: external (F, M) on the platform at the tool point, in B (None: zero).
    """
    model = EnergyBalanceDynamics(geometry, mass)
    return model.forces(position, R, None, None, wrench).forces
