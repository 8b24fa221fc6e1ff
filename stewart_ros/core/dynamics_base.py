# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Pieces shared by the dynamics models: trajectory input, batched kinematics, results.

A trajectory sample is the pose ``(p, R)`` of the platform frame P in the base frame B,
the twist ``xi = (v, w)`` of the platform origin (both in B), its time derivative
``xidot = (a, wdot)`` and an optional external wrench ``(F, M)`` acting on the platform,
the force applied at the tool point and both expressed in B. Every helper works on a
leading batch axis of N samples so that a whole trajectory is one set of array operations.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.shapes import FloatArray


#: Default number of samples per vectorised pass.
CHUNK = 4096


class DynamicsError(ValueError):
    """Input the dynamics cannot use: wrong shapes, non-finite values, a singular pose."""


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


def skew(v: FloatArray) -> FloatArray:
    """Cross-product matrices ``[v]`` with ``[v] @ u = v x u``; shape (..., 3) -> (..., 3, 3)."""
    out = np.zeros(v.shape + (3,))
    out[..., 0, 1], out[..., 0, 2] = -v[..., 2], v[..., 1]
    out[..., 1, 0], out[..., 1, 2] = v[..., 2], -v[..., 0]
    out[..., 2, 0], out[..., 2, 1] = -v[..., 1], v[..., 0]
    return out


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """Cross product over the last axis with broadcasting; cheaper than np.cross when small."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)


def euler_torque(R, inertia, omega, omega_dot) -> tuple:
    """
    Torque ``I w_dot + w x I w`` of a rigid body, in B, for an inertia given in body axes.

    Pure Python on floats (the single-sample hot paths): ``R`` and ``inertia`` as nine
    row-major entries (R_BP; I about the point of interest, in P axes), ``omega`` and
    ``omega_dot`` in B. The rates go to P axes, Euler's equation is formed there and the
    torque comes back to B.
    """
    r0, r1, r2, r3, r4, r5, r6, r7, r8 = R
    wx, wy, wz = omega
    bx, by, bz = omega_dot
    i0, i1, i2, i3, i4, i5, i6, i7, i8 = inertia
    ox, oy, oz = r0 * wx + r3 * wy + r6 * wz, r1 * wx + r4 * wy + r7 * wz, \
        r2 * wx + r5 * wy + r8 * wz
    ex, ey, ez = r0 * bx + r3 * by + r6 * bz, r1 * bx + r4 * by + r7 * bz, \
        r2 * bx + r5 * by + r8 * bz
    hx, hy, hz = i0 * ox + i1 * oy + i2 * oz, i3 * ox + i4 * oy + i5 * oz, \
        i6 * ox + i7 * oy + i8 * oz
    tx = i0 * ex + i1 * ey + i2 * ez + oy * hz - oz * hy
    ty = i3 * ex + i4 * ey + i5 * ez + oz * hx - ox * hz
    tz = i6 * ex + i7 * ey + i8 * ez + ox * hy - oy * hx
    return (r0 * tx + r1 * ty + r2 * tz, r3 * tx + r4 * ty + r5 * tz,
            r6 * tx + r7 * ty + r8 * tz)


def _batch(name: str, value, width: int, n: int | None) -> FloatArray:
    a = np.asarray(value, dtype=float)
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != width or (n is not None and a.shape[0] != n):
        expected = f'({width},) or (N, {width})' if n is None else f'({n}, {width})'
        raise DynamicsError(f'{name}: expected shape {expected}, got {np.shape(value)}')
    if not np.all(np.isfinite(a)):
        row = int(np.flatnonzero(~np.all(np.isfinite(a), axis=1))[0])
        raise DynamicsError(f'{name}: sample {row} has non-finite values')
    return a


@dataclass(frozen=True)
class Trajectory:
    """
    N validated samples; see the module docstring for the meaning of each array.

    :ivar positions: (N, 3), m.
    :ivar rotations: (N, 3, 3), R_BP.
    :ivar twists: (N, 6), (v, w) of the platform origin in B, m/s and rad/s.
    :ivar accelerations: (N, 6), (a, wdot), m/s^2 and rad/s^2.
    :ivar wrenches: (N, 6), external (F, M) on the platform at the tool point, N and N m.
    """

    positions: FloatArray
    rotations: FloatArray
    twists: FloatArray
    accelerations: FloatArray
    wrenches: FloatArray

    def __len__(self) -> int:
        """Return the number of samples N."""
        return self.positions.shape[0]

    def chunks(self, size: int):
        """Yield consecutive sub-trajectories of at most ``size`` samples (views, no copy)."""
        for start in range(0, len(self), size):
            s = slice(start, start + size)
            yield Trajectory(self.positions[s], self.rotations[s], self.twists[s],
                             self.accelerations[s], self.wrenches[s])


def make_trajectory(positions, quaternions, twists=None, accelerations=None,
                    wrenches=None, *, norm_tolerance: float = 1e-3) -> Trajectory:
    """
    Validate N samples given with quaternions (x, y, z, w) and build a :class:`Trajectory`.

    Missing twists, accelerations or wrenches are zero.

    :param positions: (N, 3) or (3,), m.
    :param quaternions: (N, 4) or (4,), x, y, z, w; normalised here.
    :param twists: (N, 6), m/s and rad/s, or None.
    :param accelerations: (N, 6), m/s^2 and rad/s^2, or None.
    :param wrenches: (N, 6), N and N m, or None.
    :param norm_tolerance: largest accepted deviation of a quaternion norm from 1.
    :raises DynamicsError: on wrong shapes, non-finite values or non-unit quaternions.
    """
    p = _batch('positions', positions, 3, None)
    n = p.shape[0]
    q = _batch('quaternions', quaternions, 4, n)
    norms = np.linalg.norm(q, axis=1)
    bad = np.flatnonzero(np.abs(norms - 1.0) > norm_tolerance)
    if bad.size:
        raise DynamicsError(f'quaternions: sample {int(bad[0])} has norm '
                            f'{norms[bad[0]]:.6g}, not within {norm_tolerance:g} of 1')
    R = Rotation.from_quat(q / norms[:, None]).as_matrix()
    zeros = np.zeros((n, 6))
    return Trajectory(
        p, R, zeros if twists is None else _batch('twists', twists, 6, n),
        zeros if accelerations is None else _batch('accelerations', accelerations, 6, n),
        zeros if wrenches is None else _batch('wrenches', wrenches, 6, n))


def single_sample(position, R, twist, acceleration, wrench) -> Trajectory:
    """
    Wrap one sample (position, rotation matrix, 6-vectors) as a :class:`Trajectory`.

    Unlike :func:`make_trajectory` this does no validation: it is the per-sample hot path,
    called by code that has already checked its input.
    """
    zeros = np.zeros((1, 6))
    return Trajectory(
        np.reshape(np.asarray(position, dtype=float), (1, 3)),
        np.reshape(np.asarray(R, dtype=float), (1, 3, 3)),
        zeros if twist is None else np.reshape(np.asarray(twist, dtype=float), (1, 6)),
        zeros if acceleration is None else np.reshape(np.asarray(acceleration, dtype=float),
                                                      (1, 6)),
        zeros if wrench is None else np.reshape(np.asarray(wrench, dtype=float), (1, 6)))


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
    """Leg vectors, lengths, rates and accelerations of every sample of ``traj``."""
    R = traj.rotations
    arms = platform_joints @ np.swapaxes(R, 1, 2)          # (N, 6, 3): rows (R a_i)^T
    s = arms + (traj.positions[:, None, :] - base_joints)
    lengths = np.sqrt(np.einsum('nij,nij->ni', s, s))
    n = s / lengths[..., None]
    v, w = traj.twists[:, None, :3], traj.twists[:, 3:]
    a, alpha = traj.accelerations[:, None, :3], traj.accelerations[:, 3:]
    W = skew(w)
    qdot = v + arms @ np.swapaxes(W, 1, 2)
    qddot = a + arms @ np.swapaxes(skew(alpha) + W @ W, 1, 2)
    rates = np.einsum('nij,nij->ni', n, qdot)
    perp2 = np.einsum('nij,nij->ni', qdot, qdot) - rates * rates
    accelerations = np.einsum('nij,nij->ni', n, qddot) + perp2 / lengths
    return LegKinematics(arms, n, lengths, qdot, qddot, rates, accelerations)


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
