# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Conversions between standard messages and the core's arrays and results (no maths here)."""

from dataclasses import dataclass
import math

from diagnostic_msgs.msg import DiagnosticStatus, KeyValue
from geometry_msgs.msg import Pose, PoseStamped
import numpy as np
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint


#: Longest part of a text from a message (a frame id, a name) quoted in a log or diagnostic.
QUOTE_CHARS = 80


def _escaped(c: str) -> str:
    if c == '"':
        return '\\"'
    if c == '\\' or not c.isprintable():
        return c.encode('unicode_escape').decode('ascii')
    return c


def quoted(text: str) -> str:
    """
    Quote a text from a message for a log line or a diagnostic: escaped, and shortened.

    A frame id may be 100 kB long or hold a newline that would forge a log line; this gives
    ``"world"``, ``"base"`` followed by an escaped newline, or
    ``"bbbb..." (100000 characters)``.
    """
    text = str(text)
    escaped = ''.join(map(_escaped, text[:QUOTE_CHARS]))
    if len(text) <= QUOTE_CHARS:
        return f'"{escaped}"'
    return f'"{escaped}..." ({len(text)} characters)'


class MessageError(ValueError):
    """
    A message that cannot be used.

    :ivar field: the offending field (``desired_trajectory.points[2].transforms``).
    :ivar reason: why, without the field.
    """

    def __init__(self, field: str, message: str):
        super().__init__(f'{field}: {message}')
        self.field = field
        self.reason = message


@dataclass(frozen=True)
class TrajectoryArrays:
    """
    The points of a MultiDOFJointTrajectory as arrays (N points).

    :ivar times: time_from_start of each point, s.
    :ivar positions: transforms[0].translation, shape (N, 3), m.
    :ivar quaternions: transforms[0].rotation, shape (N, 4), x, y, z, w (as given).
    :ivar twists: velocities[0], shape (N, 6) (zero where a point has none).
    :ivar accelerations: accelerations[0], shape (N, 6) (zero where a point has none).
    :ivar missing_velocities: indices of points without velocities.
    :ivar missing_accelerations: indices of points without accelerations.
    """

    times: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    twists: np.ndarray
    accelerations: np.ndarray
    missing_velocities: tuple
    missing_accelerations: tuple


#: The field of a MultiDOFJointTrajectory point that holds each array of the core's samples
#: (:mod:`stewart_ros.core.trajectory`), for messages naming a point's field.
POINT_FIELDS = {'positions': 'transforms[0].translation', 'quaternions': 'transforms[0].rotation',
                'twists': 'velocities[0]', 'accelerations': 'accelerations[0]',
                'times': 'time_from_start'}


def trajectory_arrays(points, field: str = 'points') -> TrajectoryArrays:
    """
    Convert MultiDOFJointTrajectory points (platform pose, twist, acceleration each).

    :raises MessageError: when a point has no transforms.
    """
    n = len(points)
    positions, quaternions = np.empty((n, 3)), np.empty((n, 4))
    twists, accelerations = np.zeros((n, 6)), np.zeros((n, 6))
    times = np.empty(n)
    no_twist, no_acceleration = [], []
    for k, pt in enumerate(points):
        if not pt.transforms:
            raise MessageError(f'{field}[{k}].transforms', 'missing transforms[0] (the '
                               'platform pose)')
        tr, rot = pt.transforms[0].translation, pt.transforms[0].rotation
        positions[k] = tr.x, tr.y, tr.z
        quaternions[k] = rot.x, rot.y, rot.z, rot.w
        for target, values, missing in ((twists, pt.velocities, no_twist),
                                        (accelerations, pt.accelerations, no_acceleration)):
            if values:
                lin, ang = values[0].linear, values[0].angular
                target[k] = lin.x, lin.y, lin.z, ang.x, ang.y, ang.z
            else:
                missing.append(k)
        times[k] = pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec
    return TrajectoryArrays(times, positions, quaternions, twists, accelerations,
                            tuple(no_twist), tuple(no_acceleration))


def point_values(point):
    """
    One MultiDOFJointTrajectory point as tuples of floats (the one-point hot path).

    The same fields as :func:`trajectory_arrays` reads, without building arrays.

    :returns: ``(position (3,), quaternion (4,) as given, twist (6,) or None, acceleration
        (6,) or None)``, None for a missing velocity or acceleration; or None when the
        point has no transforms.
    """
    if not point.transforms:
        return None
    tf = point.transforms[0]
    tr, rot = tf.translation, tf.rotation
    out = [(tr.x, tr.y, tr.z), (rot.x, rot.y, rot.z, rot.w)]
    for values in (point.velocities, point.accelerations):
        if values:
            lin, ang = values[0].linear, values[0].angular
            out.append((lin.x, lin.y, lin.z, ang.x, ang.y, ang.z))
        else:
            out.append(None)
    return tuple(out)


def pose_arrays(pose: Pose):
    """Return ``(position (3,), quaternion (4,))`` of a geometry_msgs/Pose, as given."""
    p, o = pose.position, pose.orientation
    return np.array([p.x, p.y, p.z]), np.array([o.x, o.y, o.z, o.w])


def pose_message(position, quaternion) -> Pose:
    """Build a geometry_msgs/Pose from a position (m) and quaternion (x, y, z, w)."""
    pose = Pose()
    pose.position.x, pose.position.y, pose.position.z = (float(v) for v in position)
    o = pose.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in quaternion)
    return pose


def pose_stamped(position, quaternion, stamp, frame_id: str) -> PoseStamped:
    """Build a geometry_msgs/PoseStamped."""
    msg = PoseStamped(pose=pose_message(position, quaternion))
    msg.header.stamp = stamp
    msg.header.frame_id = frame_id
    return msg


def write_pose(pose: Pose, position, quaternion) -> None:
    """Write a position (m) and a quaternion (x, y, z, w), floats, into a Pose in place."""
    p, o = pose.position, pose.orientation
    p.x, p.y, p.z = position
    o.x, o.y, o.z, o.w = quaternion


def write_poses(pool: list, positions, quaternions) -> list:
    """
    Write N poses into Pose messages kept for reuse, and return the first N of them.

    :param pool: Pose messages, extended when shorter than N.
    :param positions: N positions (m), :param quaternions: N quaternions (x, y, z, w).
    """
    while len(pool) < len(positions):
        pool.append(Pose())
    for pose, position, quaternion in zip(pool, positions, quaternions):
        write_pose(pose, position, quaternion)
    return pool[:len(positions)]


def track_values(result) -> dict:
    """Return the diagnostic values of an FK cycle (a ``core.tracking.TrackResult``)."""
    r = result
    return {'status': r.status.value, 'num_modes': r.num_modes, 'chosen_index': r.chosen,
            'every_mode': r.every_mode, 'certified_unique': r.certified,
            'distance': r.distance, 'next_mode_distance': r.next_distance,
            'next_mode_distance_kind': r.next_distance_kind, 'delta': r.delta,
            'residual': r.residual, 'iterations': r.iterations}


def leg_values(msg, names, index: dict):
    """
    Return the actuator positions and rates of a JointState in leg order.

    Legs are picked by name in any order, other joints ignored; the usual message (the
    legs alone, in leg order) takes a fast path.

    :param names: the actuator names in leg order (a list, compared with ``msg.name``).
    :param index: actuator name -> leg index.
    :returns: ``(lengths, rates, rates_problem)``; rates are None when the message has
        no usable velocities, and ``rates_problem`` then says why (None: none given).
    :raises MessageError: naming the field of a message that gives no lengths.
    """
    n = len(names)
    given = msg.name
    if given == names:
        order = range(n)            # the legs alone, in leg order (the usual message)
    else:
        found = {}
        for k, name in enumerate(given):
            i = index.get(name)
            if i is not None:
                if i in found:
                    raise MessageError('joint_states.name', f'joint_states: leg {name} '
                                       'named more than once')
                found[i] = k
        missing = [names[i] for i in range(n) if i not in found]
        if missing:
            raise MessageError('joint_states.name', f'joint_states: missing leg(s) '
                               f'{", ".join(missing)}')
        order = [found[i] for i in range(n)]
    positions = msg.position
    if len(positions) != len(given):
        raise MessageError('joint_states.position', f'joint_states: {len(given)} '
                           f'names but {len(positions)} positions')
    lengths = [positions[k] for k in order]
    bad = [names[i] for i in range(n) if not math.isfinite(lengths[i])]
    if bad:
        raise MessageError('joint_states.position', f'joint_states: non-finite length '
                           f'of {", ".join(bad)}')
    velocities = msg.velocity
    if not velocities:
        return lengths, None, None
    if len(velocities) != len(given):
        return lengths, None, (f'joint_states: {len(given)} names but '
                               f'{len(velocities)} velocities; no twist')
    rates = [velocities[k] for k in order]
    bad = [names[i] for i in range(n) if not math.isfinite(rates[i])]
    if bad:
        return lengths, None, (f'joint_states: non-finite velocity of {", ".join(bad)}; '
                               'no twist')
    return lengths, rates, None


def reachability_status(answer, name: str, hardware_id: str) -> DiagnosticStatus:
    """
    Return the answer to a reachability query as a DiagnosticStatus.

    :param answer: a :class:`stewart_ros.core.reachability.Reachability`.
    """
    data = answer.as_dict()
    status = DiagnosticStatus(name=name, hardware_id=hardware_id)
    status.level = DiagnosticStatus.OK if answer.reachable else DiagnosticStatus.ERROR
    status.message = 'reachable' if answer.reachable else (
        f'unreachable from point {answer.first_failure}: '
        + '; '.join(str(v) for v in answer.violations))
    status.values = [KeyValue(key=k, value=str(data[k])) for k in (
        'reachable', 'poses', 'unreachable_poses', 'first_failure_index',
        'first_failure_time')] + [
        KeyValue(key=f'violation.{v.leg_name}.{v.limit}', value=f'{v.value:.6g}')
        for v in answer.violations]
    return status


def invalid_query_status(err: MessageError, name: str, hardware_id: str) -> DiagnosticStatus:
    """Return the answer to a query that cannot be checked: ERROR, naming the field."""
    return DiagnosticStatus(level=DiagnosticStatus.ERROR, name=name, hardware_id=hardware_id,
                            message=f'invalid query: {err}',
                            values=[KeyValue(key='invalid_field', value=err.field)])


def joint_state(stamp, names, positions, velocities, efforts) -> JointState:
    """Build a JointState of the actuators (arrays or lists of floats, actuator order)."""
    msg = JointState(name=names, position=np.asarray(positions, dtype=float).tolist(),
                     velocity=np.asarray(velocities, dtype=float).tolist(),
                     effort=np.asarray(efforts, dtype=float).tolist())
    msg.header.stamp = stamp
    return msg


def joint_trajectory(msg, names, out, frame_id: str) -> JointTrajectory:
    """
    Build the actuator trajectory answering a MultiDOFJointTrajectory, point by point.

    :param msg: the trajectory answered (stamp and times of its points).
    :param names: the actuator names.
    :param out: its :class:`~stewart_ros.core.dynamics.ActuatorDynamics`.
    :param frame_id: the frame of the answer (the base frame).
    """
    traj = JointTrajectory(joint_names=names)
    traj.header.stamp = msg.header.stamp
    traj.header.frame_id = frame_id
    traj.points = [JointTrajectoryPoint(positions=out.positions[k].tolist(),
                                        velocities=out.rates[k].tolist(),
                                        accelerations=out.accelerations[k].tolist(),
                                        effort=out.forces[k].tolist(),
                                        time_from_start=point.time_from_start)
                   for k, point in enumerate(msg.points)]
    return traj
