# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Trajectory samples as the dynamics take them: one validation for every input path.

A sample is the pose ``(p, R)`` of the platform frame P in the base frame B, the twist
``xi = (v, w)`` of the platform origin (both in B), its time derivative ``xidot = (a, wdot)``
and an optional external wrench ``(F, M)`` acting on the platform, the force applied at the
tool point and both expressed in B. Every helper works on a leading batch axis of N samples
so that a whole trajectory is one set of array operations.
"""

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.shapes import FloatArray


class DynamicsError(ValueError):
    """Input the dynamics cannot use: wrong shapes, non-finite values, a singular pose."""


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
