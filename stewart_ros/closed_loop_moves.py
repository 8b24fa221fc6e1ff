# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The closed loop in move mode: a few targets far apart, ``ik_node`` streaming the moves.

:mod:`stewart_ros.closed_loop` runs it with ``mode='move'`` (the demo's default): a
:class:`WaypointGenerator` publishes one target pose at each of a few instants (targets far
apart: a step in leg space if commanded at once), ``ik_node`` in move mode turns each into
a smooth, pre-checked move at ``command_rate`` (planned in the target callback,
``move_plan_lead`` 0, which lock-step simulated time needs), and ``dynamics_node`` takes the
generated setpoints (its ``desired_trajectory`` remapped onto ``commanded_trajectory``).
The report adds the commanded actuator profiles (positions and rates as streamed, and the
accelerations by differences of the rates) against the limits of the moves.
"""

from dataclasses import dataclass

from geometry_msgs.msg import PoseStamped
import numpy as np
import rclpy
from rclpy.node import Node
from scipy.spatial.transform import Rotation

#: Offsets from home of the demo's targets: (dx, dy, dz) m, rotation vector rad; the last
#: is home again. Far apart: 60-90 mm and 4-6 degrees from one to the next.
WAYPOINTS = (((0.05, 0.0, 0.04), (0.0, 0.0, 0.0)),
             ((-0.04, 0.04, 0.0), (0.08, 0.0, 0.0)),
             ((0.0, -0.05, 0.03), (0.0, -0.06, 0.1)),
             ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)))
#: Parameters of ik_node in the demo's move mode (the leg limits bind: moves are slowed).
MOVE_PARAMETERS = {'motion_mode': 'move', 'command_rate': 1000.0, 'move_plan_lead': 0.0,
                   'leg_max_speed': [0.08], 'leg_max_acceleration': [0.6]}
#: dynamics_node takes ik_node's setpoints.
DYNAMICS_REMAP = ['--ros-args', '-r', 'desired_trajectory:=commanded_trajectory']


@dataclass(frozen=True)
class Waypoint:
    """A target pose sent at a time: ``t`` s from the start, ``position`` m, ``quaternion``."""

    t: float
    position: tuple
    quaternion: tuple


def waypoints(home_position, home_quaternion, *, scale: float = 1.0,
              period: float = 1.5) -> list:
    """Return the demo's targets about home, one every ``period`` seconds from t = 0."""
    home = Rotation.from_quat(home_quaternion)
    out = []
    for k, (offset, rotvec) in enumerate(WAYPOINTS):
        q = Rotation.from_rotvec(scale * np.asarray(rotvec)) * home
        p = np.asarray(home_position, dtype=float) + scale * np.asarray(offset)
        out.append(Waypoint(k * period, tuple(p.tolist()), tuple(q.as_quat().tolist())))
    return out


class WaypointGenerator(Node):
    """Publishes each waypoint's target pose (base frame) when told to."""

    def __init__(self, points, frame: str, **kwargs):
        super().__init__('waypoint_generator', **kwargs)
        self.points = list(points)
        self.frame = frame
        self.pose_pub = self.create_publisher(PoseStamped, 'target_pose', 10)
        self.sent = []              # (stamp s, Waypoint)

    def publish(self, k: int, t_ns: int) -> None:
        """Publish waypoint ``k``, stamped ``t_ns``."""
        w = self.points[k]
        msg = PoseStamped()
        msg.header.stamp = rclpy.time.Time(nanoseconds=t_ns).to_msg()
        msg.header.frame_id = self.frame
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = w.position
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = w.quaternion
        self.pose_pub.publish(msg)
        self.sent.append((t_ns * 1e-9, w))


def drive_waypoints(clock, generator, duration: float, start: float) -> None:
    """Step simulated time from ``start`` over ``duration``: timers, and each waypoint."""
    t0 = int(round(start * 1e9))
    end = t0 + int(round(duration * 1e9))
    clock.start(t0)
    due = [t0 + int(round(w.t * 1e9)) for w in generator.points]
    k = 0
    while True:
        if k < len(due) and clock.now_ns == due[k]:
            generator.publish(k, due[k])
            clock.settle()
            k += 1
        nxt = clock.next_timer_ns()
        candidates = [t for t in (nxt, due[k] if k < len(due) else None) if t is not None]
        if not candidates or min(candidates) >= end:
            return
        clock.advance(min(candidates))


@dataclass(frozen=True)
class CommandProfile:
    """
    What ik_node streamed: peaks of the commanded actuator motion against the move limits.

    :ivar peak_speed, peak_acceleration: largest |rate| (m/s) and |acceleration| (m/s^2,
        differences of the streamed rates over the command period) of any actuator.
    :ivar speed_limit, acceleration_limit: the smallest ``leg_max_speed`` and
        ``leg_max_acceleration``.
    :ivar moves, refused: targets moved to, refused.
    :ivar slowed: ``[(scale, limiting bound)]`` of the moves that were slowed down.
    """

    peak_speed: float
    peak_acceleration: float
    speed_limit: float
    acceleration_limit: float
    moves: int
    refused: int
    slowed: tuple


def command_profile(rows, ik_node, slowed) -> CommandProfile:
    """
    Summarise the streamed commands ``rows`` (t, positions..., rates...) of ``ik_node``.

    :param slowed: ``[(scale, limiting)]`` of every accepted move with a scale below 1.
    """
    config = ik_node.motion_config
    n = len(ik_node.mechanism.actuator_names)
    c = np.asarray(rows, dtype=float).reshape(-1, 1 + 2 * n)
    rates = c[:, 1 + n:]
    acc = np.diff(rates, axis=0) * config.command_rate
    return CommandProfile(
        peak_speed=float(np.abs(rates).max()) if len(c) else 0.0,
        peak_acceleration=float(np.abs(acc).max()) if len(acc) else 0.0,
        speed_limit=min(config.leg_max_speed), acceleration_limit=min(
            config.leg_max_acceleration), moves=ik_node.report.accepted,
        refused=ik_node.report.rejected, slowed=tuple(slowed))


class AcceptedMoves:
    """
    The plan of every move ``ik_node`` adopted, counted as it happens.

    Wraps the ``adopt`` of the node's motion generator (the node's code is unchanged).
    """

    def __init__(self, ik_node):
        self.plans = []
        motion = ik_node.motion
        adopt = motion.adopt

        def counted(prepared):
            taken = adopt(prepared)
            if taken:
                self.plans.append(prepared.result)
            return taken
        motion.adopt = counted

    def slowed(self) -> list:
        """Return ``[(scale, limiting bound)]`` of the moves slowed down."""
        return [(p.scale, p.limiting) for p in self.plans if p.scale < 1.0]
