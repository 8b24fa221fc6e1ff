# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Kinetic and potential energy of the 3-PRS mechanism, body by body, for energy balances.

The energies are summed over the bodies from their positions and velocities (slider point
masses, legs as slender rods, the rigid platform), independently of the equations of motion,
so that ``integral of sum_i f_i d_dot_i dt`` = change of ``kinetic + potential`` checks an
inverse dynamics model. :func:`mechanism_energy` takes the mass model of either dynamics
model (:data:`~stewart_ros.core.prs3.dynamics.FULL` or ``SIMPLIFIED``).
"""

import numpy as np

from stewart_ros.core.prs3.dynamics import (FULL, FULL_VIRTUAL_WORK, lumped_platform_inertia,
                                            SIMPLIFIED)


def body_states(geometry, motion) -> dict:
    """
    Centres of mass and their velocities of every body, in B.

    :returns: a dict with ``slider`` and ``leg`` entries ``(positions (N, 3, 3),
        velocities (N, 3, 3))``, ``leg_rates`` (N, 3) and ``platform`` ``(position (N, 3),
        velocity (N, 3), omega (N, 3), R (N, 3, 3))``.
    """
    d, dd = motion.sliders, motion.slider_rates
    sliders = geometry.rail_points + d[:, :, None] * geometry.rail_directions
    v_sliders = dd[:, :, None] * geometry.rail_directions
    u = motion.leg_units
    phi, dphi = motion.leg_angles, motion.leg_rates
    du = (np.sin(phi)[:, :, None] * geometry.radial
          + np.cos(phi)[:, :, None] * np.array([0.0, 0.0, 1.0]))
    half = 0.5 * geometry.leg_length
    legs = sliders + half * u
    v_legs = v_sliders + half * dphi[:, :, None] * du
    return {'slider': (sliders, v_sliders), 'leg': (legs, v_legs), 'leg_rates': dphi,
            'platform': (motion.position, motion.velocity, motion.omega, motion.R)}


def mechanism_energy(geometry, motion, model: str = FULL) -> tuple:
    """
    Kinetic and potential energy (J) of each sample, shape (N,) each.

    :param motion: a :class:`~stewart_ros.core.prs3.motion.Prs3Motion` with velocities.
    :param model: :data:`FULL` (or :data:`FULL_VIRTUAL_WORK`): the bodies as they are;
        :data:`SIMPLIFIED`: half of each leg's mass on its slider, half at its spherical
        joint, no leg rotational inertia.
    """
    s = body_states(geometry, motion)
    g = geometry.gravity
    (cs, vs), (cl, vl) = s['slider'], s['leg']
    p, v, w, R = s['platform']
    ms, ml, mp = geometry.slider_mass, geometry.leg_mass, geometry.platform_mass

    def sq(a):
        return np.einsum('...i,...i->...', a, a)
    if model in (FULL, FULL_VIRTUAL_WORK):
        inertia_p = geometry.platform_inertia
        kinetic = (0.5 * ms * sq(vs).sum(axis=1) + 0.5 * ml * sq(vl).sum(axis=1)
                   + ml * geometry.leg_length ** 2 / 24.0 * (s['leg_rates'] ** 2).sum(axis=1))
        potential = -(ms * (cs @ g).sum(axis=1) + ml * (cl @ g).sum(axis=1))
    elif model == SIMPLIFIED:
        mp, inertia_p = lumped_platform_inertia(geometry)
        mp_s = ms + 0.5 * ml
        kinetic = 0.5 * mp_s * sq(vs).sum(axis=1)
        potential = -mp_s * (cs @ g).sum(axis=1)
    else:
        raise ValueError(f'model: unknown model {model!r}')
    w_p = np.einsum('nji,nj->ni', R, w)                 # angular velocity in P axes
    kinetic = kinetic + 0.5 * mp * sq(v) + 0.5 * np.einsum('ni,ij,nj->n', w_p, inertia_p, w_p)
    potential = potential - mp * (p @ g)
    return kinetic, potential
