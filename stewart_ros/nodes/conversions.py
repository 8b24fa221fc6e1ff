# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Conversions between standard messages and the core's arrays (no maths here)."""

from dataclasses import dataclass

from geometry_msgs.msg import Pose, PoseStamped
import numpy as np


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


def trajectory_arrays(points, field: str = 'points') -> TrajectoryArrays:
    """
    Convert MultiDOFJointTrajectory points (platform pose, twist, acceleration each).

    :raises MessageError: when a point has no transforms.
    """
    n = len(points)
    P, Q = np.empty((n, 3)), np.empty((n, 4))
    XI, XID = np.zeros((n, 6)), np.zeros((n, 6))
    times = np.empty(n)
    no_vel, no_acc = [], []
    for k, pt in enumerate(points):
        if not pt.transforms:
            raise MessageError(f'{field}[{k}].transforms', 'missing transforms[0] (the '
                               'platform pose)')
        tr, rot = pt.transforms[0].translation, pt.transforms[0].rotation
        P[k] = tr.x, tr.y, tr.z
        Q[k] = rot.x, rot.y, rot.z, rot.w
        for target, values, missing in ((XI, pt.velocities, no_vel),
                                        (XID, pt.accelerations, no_acc)):
            if values:
                lin, ang = values[0].linear, values[0].angular
                target[k] = lin.x, lin.y, lin.z, ang.x, ang.y, ang.z
            else:
                missing.append(k)
        times[k] = pt.time_from_start.sec + 1e-9 * pt.time_from_start.nanosec
    return TrajectoryArrays(times, P, Q, XI, XID, tuple(no_vel), tuple(no_acc))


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
