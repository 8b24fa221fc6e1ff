# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Batched leg kinematics and leg forces of a hexapod, shared by its dynamics models.

Each leg joins the base joint ``b_i`` to the platform joint ``a_i``; with the platform pose
``(p, R)``, the arm ``r_i = R a_i``, the leg vector ``s_i = p + r_i - b_i`` and its unit
direction ``n_i``. Every function works on a leading batch axis of N samples.
"""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.rigid_body import cross, skew
from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.trajectory import DynamicsError, Trajectory

#: Default number of samples per vectorised pass.
CHUNK = 4096


@dataclass(frozen=True)
class LegForces:
    """
    Leg forces and leg motion of one sample (shape (6,)) or of N samples (shape (N, 6)).

    :ivar forces: f_i, N; positive extends the leg (pushes the platform away from the base).
    :ivar lengths: l_i, m.
    :ivar rates: dl_i/dt, m/s.
    :ivar accelerations: d^2 l_i/dt^2, m/s^2.
    """

    forces: FloatArray
    lengths: FloatArray
    rates: FloatArray
    accelerations: FloatArray

    @property
    def power(self) -> FloatArray:
        """Power delivered by the actuators, sum of f_i dl_i/dt, W (shape () or (N,))."""
        return np.sum(self.forces * self.rates, axis=-1)


def in_chunks(fn, traj: Trajectory, size: int) -> LegForces:
    """
    Apply ``fn`` (Trajectory -> LegForces) chunk by chunk and join the results.

    Chunks of a few thousand samples keep the (N, 6, 3) temporaries in cache; on long
    trajectories this is about twice as fast as one pass over everything.
    """
    if len(traj) <= size:
        return fn(traj)
    parts = [fn(c) for c in traj.chunks(size)]
    return LegForces(*(np.concatenate([getattr(p, f) for p in parts])
                       for f in ('forces', 'lengths', 'rates', 'accelerations')))


@dataclass(frozen=True)
class LegKinematics:
    """
    Batched leg kinematics (shapes (N, 6, 3) for vectors, (N, 6) for scalars).

    :ivar arms: r_i = R a_i, platform joints relative to the origin, in B, m.
    :ivar directions: unit n_i from base to platform joint.
    :ivar lengths: l_i, m.
    :ivar tip_velocities: qdot_i = v + w x r_i, velocity of the platform joint, m/s.
    :ivar tip_accelerations: qddot_i = a + wdot x r_i + w x (w x r_i), m/s^2.
    :ivar rates: dl_i/dt = n_i . qdot_i, m/s.
    :ivar accelerations: d^2 l_i/dt^2 = n_i . qddot_i + |qdot_i perp|^2 / l_i, m/s^2.
    """

    arms: FloatArray
    directions: FloatArray
    lengths: FloatArray
    tip_velocities: FloatArray
    tip_accelerations: FloatArray
    rates: FloatArray
    accelerations: FloatArray


def leg_kinematics(base_joints, platform_joints, traj: Trajectory) -> LegKinematics:
    """
    Leg vectors, lengths, rates and accelerations of every sample of ``traj``.

    With the arm ``r_i = p_PoPi_B = R_BP a_i`` and the leg vector
    ``s_i = p_BiPi_B = p_BP + r_i - b_i``, the platform joint moves at
    ``qdot_i = v + w x r_i`` and accelerates at ``qddot_i = a + wdot x r_i + w x (w x r_i)``
    (all in B); the leg rate is ``n_i . qdot_i`` and its acceleration
    ``n_i . qddot_i + |qdot_i perp n_i|^2 / l_i``.
    """
    R_BP = traj.rotations
    p_PoPi_B = platform_joints @ np.swapaxes(R_BP, 1, 2)       # (N, 6, 3): rows (R a_i)^T
    p_BiPi_B = p_PoPi_B + (traj.positions[:, None, :] - base_joints)
    lengths = np.sqrt(np.einsum('nij,nij->ni', p_BiPi_B, p_BiPi_B))
    n_B = p_BiPi_B / lengths[..., None]
    v_BPo_B, w_BP_B = traj.twists[:, None, :3], traj.twists[:, 3:]
    a_BPo_B, alpha_BP_B = traj.accelerations[:, None, :3], traj.accelerations[:, 3:]
    W = skew(w_BP_B)
    v_BPi_B = v_BPo_B + p_PoPi_B @ np.swapaxes(W, 1, 2)
    a_BPi_B = a_BPo_B + p_PoPi_B @ np.swapaxes(skew(alpha_BP_B) + W @ W, 1, 2)
    rates = np.einsum('nij,nij->ni', n_B, v_BPi_B)
    perp2 = np.einsum('nij,nij->ni', v_BPi_B, v_BPi_B) - rates * rates
    accelerations = np.einsum('nij,nij->ni', n_B, a_BPi_B) + perp2 / lengths
    return LegKinematics(p_PoPi_B, n_B, lengths, v_BPi_B, a_BPi_B, rates, accelerations)


def transpose_jacobians(kin: LegKinematics) -> FloatArray:
    """J^T for every sample, shape (N, 6, 6): column i is (n_i, r_i x n_i)."""
    return np.concatenate((kin.directions, cross(kin.arms, kin.directions)),
                          axis=-1).swapaxes(1, 2)


def solve_leg_forces(jt: FloatArray, tau: FloatArray) -> FloatArray:
    """
    Leg forces f with ``J^T f = tau`` for every sample; (N, 6, 6), (N, 6) -> (N, 6).

    :raises DynamicsError: when J is singular at some sample.
    """
    try:
        return np.linalg.solve(jt, tau[..., None])[..., 0]
    except np.linalg.LinAlgError as err:
        raise DynamicsError('the Jacobian is singular at a sample: leg forces are not '
                            'determined there') from err


def external_generalized_force(R: FloatArray, tool_point, wrench: FloatArray) -> FloatArray:
    """Wrench about the platform origin of (F, M) applied at the tool point; (N, 6)."""
    r_n = R @ tool_point
    force = wrench[:, :3]
    return np.concatenate((force, cross(r_n, force) + wrench[:, 3:]), axis=1)
