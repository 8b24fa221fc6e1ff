# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The hexapod's inverse-dynamics models by name, as the dynamics facade builds them.

:data:`DYNAMICS_MODELS` lists the models (the default first): ``lagrange`` (massive legs,
:mod:`.lagrange`) and ``energy_balance`` (massless rods, :mod:`.energy_balance`). A
:class:`HexapodDynamicsModel` evaluates one of them for :mod:`stewart_ros.core.dynamics`:
N samples with numpy (one vectorised pass over the reachable samples) or one sample on
Python floats; mass properties and the leg force limit come from the parameters
(:data:`~stewart_ros.core.hexapod.mass_properties.MASS_PARAMETERS`).
"""

import numpy as np

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.dynamics.energy_balance import EnergyBalanceDynamics
from stewart_ros.core.hexapod.dynamics.lagrange import LagrangeDynamics
from stewart_ros.core.hexapod.dynamics.legs import LegForces
from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.hexapod.mass_properties import (mass_properties_from_parameters,
                                                      MassProperties)
from stewart_ros.core.trajectory import DynamicsError, Trajectory

#: The hexapod's models (the ``dynamics_model`` parameter), the default first.
DYNAMICS_MODELS = ('lagrange', 'energy_balance')


def make_dynamics_model(name: str, geometry: StewartGeometry, mass: MassProperties):
    """
    Build the dynamics model called ``name`` (one of :data:`DYNAMICS_MODELS`).

    :raises DynamicsError: for an unknown name.
    """
    if name == 'lagrange':
        return LagrangeDynamics(geometry, mass)
    if name == 'energy_balance':
        return EnergyBalanceDynamics(geometry, mass)
    reason = f'unknown model {name!r}; expected one of {", ".join(DYNAMICS_MODELS)}'
    raise DynamicsError(f'dynamics_model: {reason}', field='dynamics_model', reason=reason)


class HexapodDynamicsModel:
    """
    One hexapod model with its mass properties, for the dynamics facade.

    See :class:`stewart_ros.core.dynamics.MechanismDynamics`.

    :param name: one of :data:`DYNAMICS_MODELS`.
    :param geometry: the hexapod.
    :param values: checked parameter values (the mass properties; defaults where absent).
    :raises ValueError: (``MassPropertiesError`` or ``DynamicsError``) naming the parameter.
    """

    accepts_wrench = True
    force_limit_parameter = 'leg_force_limit'

    def __init__(self, name: str, geometry: StewartGeometry, values: dict):
        self.geometry = geometry
        self.mass = mass_properties_from_parameters(values, geometry)
        self.force_limit = self.mass.leg_force_limit
        self._model = make_dynamics_model(name, geometry, self.mass)

    def trajectory(self, traj: Trajectory, q) -> tuple:
        """
        Leg lengths, rates, accelerations and forces of N samples, and their reachability.

        The model runs on the reachable samples only (one vectorised pass; a single one on
        Python floats); unreachable samples get their lengths and NaN elsewhere.
        """
        n, k = len(traj), 6
        lengths, reachable = ik.batch_solve(self.geometry, traj.positions, q)
        idx = np.flatnonzero(reachable)
        out = [np.full((n, k), np.nan) for _ in range(4)]
        if idx.size == 1:      # the pure-Python per-sample path
            i = int(idx[0])
            one = self._model.forces(traj.positions[i], traj.rotations[i], traj.twists[i],
                                     traj.accelerations[i], traj.wrenches[i])
            part = LegForces(*(np.asarray(a)[None, :] for a in (
                one.forces, one.lengths, one.rates, one.accelerations)))
        elif idx.size:
            sub = traj if idx.size == n else Trajectory(
                traj.positions[idx], traj.rotations[idx], traj.twists[idx],
                traj.accelerations[idx], traj.wrenches[idx])
            part = self._model.trajectory_forces(sub)
        if idx.size:
            for a, b in zip(out, (part.forces, part.lengths, part.rates, part.accelerations)):
                a[idx] = b
        forces, positions, rates, accelerations = out
        positions[~reachable] = lengths[~reachable]
        return positions, rates, accelerations, forces, reachable

    def sample(self, position, R, twist, acceleration, wrench):
        """Return the leg lengths, rates, accelerations and forces of one sample, or None."""
        forces, lengths, rates, accelerations = self._model.sample(position, R, twist,
                                                                   acceleration, wrench)
        if forces is None:
            return None
        return lengths, rates, accelerations, forces.tolist()
