# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Trajectory samples as the dynamics take them, and the one validation of samples.

A sample is the pose ``(p, R)`` of the platform frame P in the base frame B, the twist
``xi = (v, w)`` of the platform origin (both in B), its time derivative ``xidot = (a, wdot)``
and an optional external wrench ``(F, M)`` acting on the platform, the force applied at the
tool point and both expressed in B. Every helper works on a leading batch axis of N samples
so that a whole trajectory is one set of array operations.

Every input path checks samples with the functions here: :func:`check_samples` (N samples:
:func:`check_finite` of each array, :func:`check_unit_quaternions`, :func:`check_increasing`
of the times), :func:`check_sample` (one sample on Python floats, the same checks in the
same order) and :func:`check_bounds` (magnitudes, for files). A failed check raises
:class:`SampleError`, which names the array (``field``), the sample (``index``), the column
(``component``) and the ``reason``: the nodes put the message field in front of the reason,
a trajectory file the line and the column.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.shapes import FloatArray

#: Default tolerance on | |q| - 1 | of a sample's quaternion (it is normalised).
QUATERNION_NORM_TOLERANCE = 1e-3


class DynamicsError(ValueError):
    """
    Input the dynamics cannot use: wrong shapes, non-finite values, a singular pose.

    :ivar field: what is wrong, where one thing is: a parameter (``dynamics_model``), an
        input array (``positions``...); None for a pose the model cannot take (singular).
    :ivar reason: why, without the field (the message when no field is named).
    """

    def __init__(self, message: str, *, field: str | None = None, reason: str | None = None):
        super().__init__(message)
        self.field = field
        self.reason = message if reason is None else reason


class SampleError(DynamicsError):
    """
    Samples that fail a check: which array, which sample, which column, and why.

    :ivar field: the array: ``times``, ``positions``, ``quaternions``, ``twists``,
        ``accelerations``, ``wrenches`` (or the caller's name for it).
    :ivar index: the sample (row), or None for a wrong shape.
    :ivar component: the column of the value at fault, or None.
    :ivar reason: why, without the array and the sample (``non-finite values [...]``).
    """

    def __init__(self, field: str, index: int | None, reason: str, *,
                 message: str | None = None, component: int | None = None):
        if message is None:
            message = f'{field}: {reason}' if index is None else \
                f'{field}: sample {index}: {reason}'
        super().__init__(message, field=field, reason=reason)
        self.index = index
        self.component = component


def _rows(field: str, value, width: int, n: int | None) -> FloatArray:
    """Return ``value`` as a float array (N, width), N = ``n`` when given."""
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise SampleError(field, None, f'expected numbers, got {type(value).__name__}') \
            from err
    if a.ndim == 1:
        a = a[None, :]
    if a.ndim != 2 or a.shape[1] != width or (n is not None and a.shape[0] != n):
        expected = f'({width},) or (N, {width})' if n is None else f'({n}, {width})'
        raise SampleError(field, None, f'expected shape {expected}, got {np.shape(value)}')
    return a


def check_finite(field: str, values: FloatArray) -> None:
    """
    Check that every value of an array (N,) or (N, k) is finite.

    :raises SampleError: naming the first sample (row) with a non-finite value, and its
        first non-finite column.
    """
    finite = np.isfinite(values)
    if finite.all():
        return
    rows = finite if finite.ndim == 1 else finite.all(axis=1)
    k = int(np.flatnonzero(~rows)[0])
    row = values[k]
    component = None if finite.ndim == 1 else int(np.flatnonzero(~finite[k])[0])
    shown = row.tolist()
    raise SampleError(field, k, f'non-finite values {shown}', component=component,
                      message=f'{field}: sample {k} has non-finite values')


def check_bounds(field: str, values: FloatArray, bound: float, unit: str = '') -> None:
    """
    Check that every value of an array (N,) or (N, k) lies in ``[-bound, bound]``.

    :param unit: the values' unit, for the reason (``'m/s'``).
    :raises SampleError: naming the first value outside (by sample, then column).
    """
    outside = np.abs(values) > bound
    if not outside.any():
        return
    k, *column = (int(i) for i in np.argwhere(outside)[0])
    value = float(values[(k, *column)])
    unit = f' {unit}' if unit else ''
    raise SampleError(field, k, f'{value:g}{unit} is outside [-{bound:g}, {bound:g}]{unit}',
                      component=column[0] if column else None)


def check_unit_quaternions(quaternions: FloatArray, *,
                           norm_tolerance: float = QUATERNION_NORM_TOLERANCE,
                           field: str = 'quaternions') -> FloatArray:
    """
    Check that finite quaternions (N, 4) have norms within ``norm_tolerance`` of 1.

    :returns: the norms, (N,), to normalise with.
    :raises SampleError: naming the first sample too far from unit norm.
    """
    with np.errstate(over='ignore'):        # the norm of 1e200 is inf, and is refused
        norms = np.linalg.norm(quaternions, axis=1)
    bad = np.flatnonzero(np.abs(norms - 1.0) > norm_tolerance)
    if bad.size:
        k = int(bad[0])
        raise SampleError(field, k, _norm_reason(norms[k], norm_tolerance),
                          message=f'{field}: sample {k} has norm {norms[k]:.6g}, not within '
                          f'{norm_tolerance:g} of 1')
    return norms


def _norm_reason(norm: float, tolerance: float) -> str:
    return f'quaternion norm {norm:.6g} is not within {tolerance:g} of 1'


def check_increasing(times: FloatArray, *, field: str = 'times') -> None:
    """
    Check that times (N,), s, increase strictly from sample to sample.

    :raises SampleError: naming the first sample that is not later than the one before.
    """
    late = np.flatnonzero(np.diff(times) <= 0.0)
    if late.size:
        k = int(late[0]) + 1
        raise SampleError(field, k, f'{times[k]:.9g} s is not later than the previous point '
                          f'({times[k - 1]:.9g} s)')


def check_samples(positions, quaternions, twists=None, accelerations=None, wrenches=None,
                  times=None, *, norm_tolerance: float = QUATERNION_NORM_TOLERANCE) -> tuple:
    """
    Check N samples and return them as float arrays, the quaternions normalised.

    In this order: the shapes and finiteness of each array (positions, quaternions, twists,
    accelerations, wrenches, times), the quaternion norms, the order of the times.

    :param positions: (N, 3) or (3,), m.
    :param quaternions: (N, 4) or (4,), x, y, z, w.
    :param twists: (N, 6), m/s and rad/s, or None.
    :param accelerations: (N, 6), m/s^2 and rad/s^2, or None.
    :param wrenches: (N, 6), N and N m, or None.
    :param times: (N,), s, or None.
    :param norm_tolerance: largest accepted deviation of a quaternion norm from 1.
    :returns: ``(positions, quaternions, twists, accelerations, wrenches, times)``, None
        where not given.
    :raises SampleError: for the first failed check.
    """
    p = _rows('positions', positions, 3, None)
    n = p.shape[0]
    arrays = [p, _rows('quaternions', quaternions, 4, n)]
    for field, value in (('twists', twists), ('accelerations', accelerations),
                         ('wrenches', wrenches)):
        arrays.append(None if value is None else _rows(field, value, 6, n))
    t = None if times is None else _rows('times', np.reshape(times, (-1, 1)), 1, n)[:, 0]
    for field, value in zip(('positions', 'quaternions', 'twists', 'accelerations',
                             'wrenches', 'times'), arrays + [t]):
        if value is not None:
            check_finite(field, value)
    arrays[1] = arrays[1] / check_unit_quaternions(arrays[1],
                                                   norm_tolerance=norm_tolerance)[:, None]
    if t is not None:
        check_increasing(t)
    return tuple(arrays) + (t,)


def check_sample(position, quaternion, twist=None, acceleration=None, *,
                 norm_tolerance: float = QUATERNION_NORM_TOLERANCE) -> tuple:
    """
    Check one sample given as Python floats; return its quaternion normalised.

    The checks of :func:`check_samples` for N = 1, in the same order and with the same
    reasons, without numpy (the control-rate path).

    :param position: 3 floats, m; :param quaternion: 4 floats, x, y, z, w.
    :param twist: 6 floats or None; :param acceleration: 6 floats or None.
    :returns: the unit quaternion, 4 floats.
    :raises SampleError: as :func:`check_samples` (sample 0).
    """
    isfinite = math.isfinite
    for field, values in (('positions', position), ('quaternions', quaternion),
                          ('twists', twist), ('accelerations', acceleration)):
        if values is None:
            continue
        for i, v in enumerate(values):
            if not isfinite(v):
                raise SampleError(field, 0, f'non-finite values {list(values)}', component=i,
                                  message=f'{field}: sample 0 has non-finite values')
    qx, qy, qz, qw = quaternion
    norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)      # inf for 1e200, refused
    if abs(norm - 1.0) > norm_tolerance:
        raise SampleError('quaternions', 0, _norm_reason(norm, norm_tolerance),
                          message=f'quaternions: sample 0 has norm {norm:.6g}, not within '
                          f'{norm_tolerance:g} of 1')
    return qx / norm, qy / norm, qz / norm, qw / norm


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
                    wrenches=None, *,
                    norm_tolerance: float = QUATERNION_NORM_TOLERANCE) -> Trajectory:
    """
    Validate N samples given with quaternions (x, y, z, w) and build a :class:`Trajectory`.

    Missing twists, accelerations or wrenches are zero.

    :param positions: (N, 3) or (3,), m.
    :param quaternions: (N, 4) or (4,), x, y, z, w; normalised here.
    :param twists: (N, 6), m/s and rad/s, or None.
    :param accelerations: (N, 6), m/s^2 and rad/s^2, or None.
    :param wrenches: (N, 6), N and N m, or None.
    :param norm_tolerance: largest accepted deviation of a quaternion norm from 1.
    :raises SampleError: (a DynamicsError) on wrong shapes, non-finite values or non-unit
        quaternions (:func:`check_samples`).
    """
    p, q, xi, xid, w, _ = check_samples(positions, quaternions, twists, accelerations,
                                        wrenches, norm_tolerance=norm_tolerance)
    zeros = np.zeros((p.shape[0], 6))
    return Trajectory(p, Rotation.from_quat(q).as_matrix(), zeros if xi is None else xi,
                      zeros if xid is None else xid, zeros if w is None else w)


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
