# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What ``dynamics_node`` answers to a desired trajectory: checked samples in, forces out.

Messages and the core only (no node): :func:`trajectory_forces` answers a trajectory of
any length through arrays (the general path), :func:`setpoint_forces` a one-point
trajectory on Python floats (the setpoint path), which answers exactly what the general
path answers and leaves everything else to it, so that a refusal is always the general
path's. A refusal is a :class:`~stewart_ros.nodes.conversions.MessageError` naming the
point's field (``desired_trajectory.points[3].transforms[0].rotation``), ``limits`` (a
point outside the limits) or ``dynamics`` (the model refuses, or its results are not
finite).
"""

from typing import NamedTuple

from stewart_ros.core.trajectory import check_sample, check_samples, DynamicsError, SampleError
from stewart_ros.nodes.conversions import MessageError, POINT_FIELDS, point_values, \
    trajectory_arrays

#: The field of a trajectory's points.
POINTS = 'desired_trajectory.points'


class Answer(NamedTuple):
    """
    The actuator motion and forces answering a trajectory.

    :ivar forces: the core's :class:`~stewart_ros.core.dynamics.ActuatorDynamics` (general
        path) or :class:`~stewart_ros.core.dynamics.ActuatorSample` (setpoint path).
    :ivar times: ``time_from_start`` of each point, s.
    :ivar zero_filled: the fields of the last point without velocities and of the last
        without accelerations (taken as zero).
    """

    forces: object
    times: object
    zero_filled: list


def trajectory_forces(msg, dynamics, wrench, *, norm_tolerance: float) -> Answer:
    """
    Answer a MultiDOFJointTrajectory with at least one point (the general path).

    :param dynamics: the :class:`~stewart_ros.core.dynamics.MechanismDynamics`.
    :param wrench: the external :class:`~stewart_ros.core.rigid_body.Wrench`, or None.
    :raises MessageError: naming the point's field, ``limits`` or ``dynamics``.
    """
    arrays = trajectory_arrays(msg.points, POINTS)
    try:
        positions, quaternions, twists, accelerations, _, times = check_samples(
            arrays.positions, arrays.quaternions, arrays.twists, arrays.accelerations,
            times=arrays.times, norm_tolerance=norm_tolerance)
    except SampleError as err:
        raise MessageError(f'{POINTS}[{err.index}].{POINT_FIELDS[err.field]}',
                           err.reason) from err
    try:
        out = dynamics.compute(positions, quaternions, twists, accelerations,
                               None if wrench is None else wrench.in_base_batch(quaternions))
    except DynamicsError as err:
        raise MessageError('dynamics', str(err)) from err
    k = out.first_unreachable
    if k is not None:
        raise MessageError('limits', f'point {k} (t = {times[k]:.6g} s) unreachable: '
                           + '; '.join(map(str, out.violations[k])))
    k = out.first_not_finite
    if k is not None:
        raise MessageError('dynamics', f'point {k} (t = {times[k]:.6g} s): actuator rates, '
                           'accelerations or forces are not finite (velocities, '
                           'accelerations or wrench too large)')
    zero_filled = [f'{POINTS}[{k}].{group}' for group, missing in (
        ('velocities', arrays.missing_velocities),
        ('accelerations', arrays.missing_accelerations)) for k in missing[-1:]]
    return Answer(out, times, zero_filled)


def setpoint_forces(point, dynamics, wrench, *, norm_tolerance: float):
    """
    Answer a one-point trajectory on Python floats, or return None for the general path.

    The point passes the general path's checks here (the core's
    :func:`~stewart_ros.core.trajectory.check_sample`, the limits, finite actuator values)
    or is left to the general path.

    :param point: the MultiDOFJointTrajectoryPoint.
    :returns: an :class:`Answer` (its times: the point's time, s), or None.
    """
    values = point_values(point)
    if values is None:
        return None
    position, quaternion, twist, acceleration = values
    try:
        quaternion = check_sample(position, quaternion, twist, acceleration,
                                  norm_tolerance=norm_tolerance)
        out = dynamics.compute_one(position, quaternion, twist, acceleration,
                                   None if wrench is None else wrench.in_base(quaternion))
    except DynamicsError:
        return None
    if not (out.reachable and out.finite()):
        return None
    t = point.time_from_start
    return Answer(out, (t.sec + 1e-9 * t.nanosec,),
                  [f'{POINTS}[0].{group}' for group, missing in (
                      ('velocities', twist), ('accelerations', acceleration))
                   if missing is None])
