# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The 3-PRS inverse-dynamics models by name, as the dynamics facade builds them.

:data:`DYNAMICS_MODELS` lists the models (the default first): ``full`` (Lagrange's equations
of the first kind), ``full_virtual_work`` (the same model by virtual work) and
``simplified`` (:mod:`.dynamics`). Masses, inertia and gravity are the mechanism's own
parameters; ``actuator_force_limit`` (:data:`DYNAMICS_PARAMETERS`) bounds the slider forces.
Only the height, the tilts and their derivatives are taken from each sample
(:func:`coordinates_of_motions`): its x, y and yaw, and their rates, are parasitic and
follow from the constraints, whatever the sample says. There is no external wrench.
"""

import numpy as np

from stewart_ros.core.dynamics import force_limits
from stewart_ros.core.params import DOUBLE_ARRAY, ParamSpec
from stewart_ros.core.prs3.dynamics import (FULL, FULL_VIRTUAL_WORK, inverse_dynamics_trajectory,
                                            SIMPLIFIED)
from stewart_ros.core.prs3.fast_dynamics import Prs3FastDynamics
from stewart_ros.core.prs3.orientation import (angular_acceleration, euler_rates_matrix,
                                               matrix_to_euler)
from stewart_ros.core.trajectory import DynamicsError, Trajectory

#: The 3-PRS models (the ``dynamics_model`` parameter), the default first.
DYNAMICS_MODELS = (FULL, FULL_VIRTUAL_WORK, SIMPLIFIED)

#: The parameters the 3-PRS dynamics read beyond the mechanism's own.
DYNAMICS_PARAMETERS = (
    ParamSpec('actuator_force_limit', DOUBLE_ARRAY, 'Largest admissible absolute slider '
              'force of a 3-PRS, N: one value for all three actuators or one each; 0 means '
              'no limit (reported on /diagnostics when exceeded). The hexapod uses '
              'leg_force_limit instead.', [0.0]),
)

_ZERO = (0.0,) * 6


def coordinates_of_motions(positions, rotations, twists, accelerations) -> tuple:
    """
    Batch form of :func:`stewart_ros.core.prs3.coordinates_from_motion` for N samples.

    Takes the height, the tilts ``psi``, ``theta`` and their first and second derivatives
    from full platform motion; x, y, the yaw and their rates are dropped (parasitic).

    :param positions: (N, 3), m.
    :param rotations: R_BP, (N, 3, 3).
    :param twists: ``(v, w)`` of the platform origin in B, (N, 6).
    :param accelerations: ``(a, w_dot)``, (N, 6).
    :returns: ``(x, x_dot, x_ddot)``, each (N, 3): ``(z, psi, theta)`` and derivatives.
    """
    phi, psi, theta = matrix_to_euler(rotations)
    E = euler_rates_matrix(psi, theta)
    rates = np.linalg.solve(E, twists[:, 3:, None])[:, :, 0]          # psi, theta, phi
    zero = np.zeros_like(psi)
    bias = angular_acceleration(psi, theta, phi, rates.T, (zero, zero, zero))
    second = np.linalg.solve(E, (accelerations[:, 3:] - bias)[:, :, None])[:, :, 0]
    return (np.stack((positions[:, 2], psi, theta), axis=-1),
            np.stack((twists[:, 2], rates[:, 0], rates[:, 1]), axis=-1),
            np.stack((accelerations[:, 2], second[:, 0], second[:, 1]), axis=-1))


class Prs3DynamicsModel:
    """
    One 3-PRS model, for :class:`~stewart_ros.core.dynamics.MechanismDynamics`.

    :param name: one of :data:`DYNAMICS_MODELS`.
    :param geometry: the 3-PRS (with its masses and inertia).
    :param values: checked parameter values (``actuator_force_limit``; default: none).
    :raises DynamicsError: naming ``actuator_force_limit``.
    """

    accepts_wrench = False
    force_limit_parameter = 'actuator_force_limit'

    def __init__(self, name: str, geometry, values: dict):
        self.geometry = geometry
        self.name = name
        self.force_limit = force_limits(values.get('actuator_force_limit',
                                                   DYNAMICS_PARAMETERS[0].default),
                                        len(geometry.leg_names))
        self._fast = Prs3FastDynamics(geometry, name)

    def trajectory(self, traj: Trajectory, q) -> tuple:
        """Slider positions, rates, accelerations and forces of N samples, and reachability."""
        g = self.geometry
        x, x_dot, x_ddot = coordinates_of_motions(traj.positions, traj.rotations,
                                                  traj.twists, traj.accelerations)
        # Rates of 1e308 overflow to inf, which the caller refuses: no numpy warning.
        with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
            result = inverse_dynamics_trajectory(g, self.name, x, x_dot, x_ddot)
        m = result.motion
        with np.errstate(invalid='ignore'):
            reachable = np.all((m.sliders >= g.slider_min) & (m.sliders <= g.slider_max),
                               axis=1)
        singular = np.flatnonzero(reachable & ~result.valid)
        if singular.size:
            i = int(singular[0])
            raise DynamicsError(f'sample {i}: the mechanism is singular at z = {x[i, 0]:.6g} '
                                f'm, psi = {x[i, 1]:.6g} rad, theta = {x[i, 2]:.6g} rad: '
                                'actuator forces are not determined there')
        keep = reachable[:, None]
        rates, accelerations, forces = (np.where(keep, a, np.nan) for a in (
            m.slider_rates, m.slider_accelerations, result.forces))
        return np.array(m.sliders), rates, accelerations, forces, reachable

    def sample(self, position, R, twist, acceleration, wrench):
        """Slider positions, rates, accelerations and forces of one sample, or None."""
        if wrench is not None and any(wrench):
            return None
        got = self._fast.sample(position, R, _ZERO if twist is None else twist,
                                _ZERO if acceleration is None else acceleration)
        if got is None:
            return None
        lengths, rates, accelerations, forces = got
        return lengths, rates, accelerations, forces
