# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``ik_node``: target pose -> actuator commands, refusing unreachable targets.

Subscribes ``target_pose`` (geometry_msgs/PoseStamped). Its frame_id says what it is: the
base frame (or empty): the platform pose in B; ``work_frame``: the pose of the tool frame
in the work frame W; ``tool_frame``: the new tool frame in the commanded one (a move
relative to the tool, turning about the pivot, the tool origin). Subscribes
``target_twist`` (geometry_msgs/TwistStamped in the base frame, optional, for actuator
rates in servo mode). Publishes ``leg_lengths`` (sensor_msgs/JointState: names, positions in
m, rates in m/s) and ``leg_length_commands`` (std_msgs/Float64MultiArray in leg order, for
ros2_control's forward_command_controller). For a mechanism with parasitic motion (3-PRS)
the positions are slider positions.

``motion_mode`` servo (the default): each target is commanded at once (rates when a fresh
twist is known, stamp of the target); a 3-PRS publishes the pose reached on
``reachable_pose`` (PoseStamped). ``motion_mode`` move: each target starts a smooth,
jerk-limited move from the commanded state, pre-checked against every limit, streamed at
``command_rate`` while it runs (stamps of the node clock): positions and rates on
``leg_lengths`` and ``leg_length_commands``; when they have subscribers, the platform pose
on ``commanded_pose`` (PoseStamped, base frame) and the pose, twist and acceleration on
``commanded_trajectory`` (trajectory_msgs/MultiDOFJointTrajectory, one point, every
``commanded_trajectory_decimation`` cycles: remap dynamics_node's desired_trajectory onto
it for feed-forward forces). Service ``stop``
(std_srvs/Trigger) brings a motion to rest within the limits; the progress of a move is on
``/diagnostics``.

An invalid or unreachable target (the strokes, the joint cones, the Cartesian soft
limits; in move mode anywhere on its path) publishes nothing; the node warns (throttled)
and reports the leg and limit on ``/diagnostics``.
"""

import math

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray
from std_srvs.srv import Trigger

from stewart_ros.core.motion.frames import BASE
from stewart_ros.core.motion.params import MOVE
from stewart_ros.core.pose import checked_pose, PoseError
from stewart_ros.nodes import ik_params
from stewart_ros.nodes.conversions import pose_stamped, quoted
from stewart_ros.nodes.ik_moves import MoveMode, violation_details
from stewart_ros.nodes.ik_queries import ReachabilityQueries
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.move_planner import BackgroundPlanner
from stewart_ros.nodes.qos import command_qos, data_publisher, data_subscription
from stewart_ros.nodes.reporting import OK, Reporter, WARN
from stewart_ros.nodes.setpoint_messages import SetpointMessages
from stewart_ros.nodes.snapshot import declare_node, values_of
from trajectory_msgs.msg import MultiDOFJointTrajectory

_COUNTERS = {'received': 'targets_received', 'accepted': 'targets_accepted',
             'rejected': 'targets_rejected'}


class IKNode(MoveMode, ReachabilityQueries, Node):
    """Inverse-kinematics node of a parallel manipulator (hexapod or 3-PRS)."""

    #: Managed and inactive, the reachability queries are answered, no target is taken.
    INACTIVE_INPUTS = ('check_pose', 'check_trajectory')
    INACTIVE_OUTPUTS = ('reachability',)

    def __init__(self, **kwargs):
        super().__init__('ik_node', **kwargs)
        self.mechanism, self.parameters = declare_node(self, ik_params)
        self.geometry = self.mechanism.geometry
        self._solve = self.mechanism.ik
        self._names = list(self.mechanism.actuator_names)
        self._base_frame = self.geometry.base_frame
        self._twist = None              # (v, w) of the last target_twist, and when it came
        self._twist_time_ns = 0
        self._last_pose = self._last_lengths = None
        # The motion layer: frames, soft limits; in move mode the generator, at home.
        self.motion_config = ik_params.motion_config(values_of(self.params), self.mechanism)
        self._space = self.mechanism.move_space(self.motion_config)
        self.motion = None
        if self.motion_config.mode == MOVE:
            self.motion = ik_params.start_generator(self.motion_config, self.mechanism)
        self._planner = BackgroundPlanner()
        self._cycles = self._late_cycles = 0
        self._cycle_ns = None           # steady time of the last cycle of a running stream
        self._max_gap = 0.0
        self.add_on_set_parameters_callback(self._check_motion_change)
        self.create_interfaces()

    def create_interfaces(self) -> None:
        """Create the publishers, subscriptions, service and timers (all of them: here)."""
        qos = command_qos(self.params.qos_depth)
        self._lengths_pub = data_publisher(self, JointState, 'leg_lengths', qos)
        self._commands_pub = data_publisher(self, Float64MultiArray, 'leg_length_commands', qos)
        self._reached_pub = None
        if self.mechanism.has_parasitic_motion:
            self._reached_pub = data_publisher(self, PoseStamped, 'reachable_pose', qos)
        self._pose_pub = data_publisher(self, PoseStamped, 'commanded_pose', qos)
        self._trajectory_pub = data_publisher(self, MultiDOFJointTrajectory,
                                              'commanded_trajectory', qos)
        data_subscription(self, PoseStamped, 'target_pose', self._on_target, qos)
        data_subscription(self, TwistStamped, 'target_twist', self._on_twist, qos)
        self._reach_pub = self.create_publisher(DiagnosticArray, 'reachability', qos)
        self.create_subscription(PoseStamped, 'check_pose', self._on_check_pose, qos)
        self.create_subscription(MultiDOFJointTrajectory, 'check_trajectory',
                                 self._on_check_trajectory, qos)
        self.create_service(Trigger, 'stop', self._on_stop)
        self.report = Reporter(self, 'inverse kinematics', status=self._publish_diagnostics,
                               suffix='; nothing commanded', counters=_COUNTERS)
        self._messages = SetpointMessages(self._names, self._base_frame)
        # The command stream runs while a motion does (canceled at rest).
        self._command_timer = self.create_timer(self.motion_config.period, self._on_command_cycle)
        self._command_timer.cancel()
        self.parameters.timer('diagnostics_period', self._publish_diagnostics)

    # --- inputs --------------------------------------------------------------------------

    def _on_twist(self, msg: TwistStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._base_frame:
            self.report.reject('target_twist.header.frame_id', f'twist frame '
                               f'{quoted(msg.header.frame_id)} is not the base frame '
                               f'"{self._base_frame}"')
            return
        lin, ang = msg.twist.linear, msg.twist.angular
        twist = (lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
        if not all(math.isfinite(v) for v in twist):
            self._twist = None
            self.report.reject('target_twist.twist', f'non-finite twist {twist}')
            return
        self._twist = twist
        self._twist_time_ns = self.get_clock().now().nanoseconds

    def _on_target(self, msg: PoseStamped) -> None:
        self.report.received += 1
        frame, config = msg.header.frame_id, self.motion_config
        try:
            kind = config.frame_kind(frame, self._base_frame)
        except ValueError:
            self.report.reject('target_pose.header.frame_id', f'target frame {quoted(frame)} '
                               f'is none of the base frame "{self._base_frame}", the work '
                               f'frame "{config.work_frame}" and the tool frame '
                               f'"{config.tool_frame}"')
            return
        pos, ori = msg.pose.position, msg.pose.orientation
        try:
            pose = checked_pose(pos.x, pos.y, pos.z, ori.x, ori.y, ori.z, ori.w,
                                norm_tolerance=self.params.quaternion_tolerance)
        except PoseError as err:
            self.report.reject(f'target_pose.pose.{err.field}', err.reason)
            return
        if self.motion is not None:
            self._request_move(pose, kind)
            return
        if kind != BASE:
            try:
                pose = self._platform_pose(kind, pose)
            except ValueError as err:
                self.report.reject('target_pose', str(err))
                return
        self._servo(pose, msg.header.stamp)

    def _platform_pose(self, kind: str, pose) -> tuple:
        """Return the platform pose ``X_BP`` a work or tool target asks for (7 values)."""
        frames = self.motion_config.frames
        current = frames.tool_pose(*self._commanded_pose())
        target = self._space.target(kind, pose[:3], pose[3:], current, current[1])
        p_BP, q_BP = frames.platform_pose(*target.reached)
        return tuple(p_BP) + tuple(q_BP)

    def _servo(self, pose, stamp) -> None:
        """Command one target at once (servo mode)."""
        twist = self._twist
        if twist is not None and (self.get_clock().now().nanoseconds - self._twist_time_ns
                                  > int(self.params.twist_timeout * 1e9)):
            twist = None
        answer = self._solve(*pose, twist)
        violations = answer.violations
        if not violations and self.motion_config.cartesian.active:
            reached = answer.reached or (pose[:3], pose[3:])
            violations = self.motion_config.cartesian_violations(*reached)
        if violations:
            self.report.reject('limits', 'target unreachable: ' + '; '.join(
                map(str, violations)), details=violation_details(violations))
            return
        if answer.rates is not None and not all(math.isfinite(v) for v in answer.rates):
            self._twist = None
            self.report.reject('target_twist.twist', f'leg rates not finite for the twist '
                               f'{twist}')
            return
        lengths, rates = answer.commands, answer.rates
        out = JointState()
        out.header.stamp = stamp
        out.name = self._names
        out.position = lengths
        if rates is not None:
            out.velocity = rates
        self._lengths_pub.publish(out)
        self._commands_pub.publish(Float64MultiArray(data=lengths))
        if answer.reached is not None:
            position, quaternion = answer.reached
            self._reached_pub.publish(pose_stamped(position, quaternion, stamp,
                                                   self._base_frame))
            pose = tuple(position.tolist()) + tuple(quaternion.tolist())
        self.report.accepted += 1
        self._last_pose = pose
        self._last_lengths = lengths

    def release(self) -> None:
        """Stop the planning thread (when destroyed, or when a managed node cleans up)."""
        planner = getattr(self, '_planner', None)      # a managed node: once configured
        if planner is not None:
            planner.shutdown()

    def destroy_node(self):
        """Stop the planning thread, then destroy the node."""
        self.release()
        return super().destroy_node()

    def _publish_diagnostics(self) -> None:
        report = self.report
        values = {'motion_mode': self.motion_config.mode, **report.counter_values()}
        pose, lengths = self._last_pose, self._last_lengths
        if self.motion is not None:
            values.update(self._motion_values())
            sp = self.motion.setpoint
            pose, lengths = tuple(sp.position) + tuple(sp.quaternion), sp.actuator_positions
        if lengths is not None:
            m = self.mechanism
            margin = np.minimum(np.subtract(lengths, m.actuator_min),
                                np.subtract(m.actuator_max, lengths))
            values.update(last_lengths=list(lengths), min_stroke_margin=float(margin.min()),
                          min_stroke_margin_leg=self._names[int(np.argmin(margin))],
                          jacobian_condition_number=m.condition_number(pose[:3], pose[3:]))
        values.update(report.rejection_values())
        rejected, _ = report.since_last_report()
        if rejected:
            level = WARN
            message = (f'{rejected} target(s) rejected since the last report, last: '
                       f'{report.last_rejection[0]}')
        elif self.motion is not None and self.motion.busy:
            status = self.motion.status()
            level, message = OK, (f'{status.state}: {status.remaining:.3f} s to rest (scale '
                                  f'{status.scale:.3g})')
        else:
            level = OK
            message = 'tracking targets' if report.accepted else 'waiting for target_pose'
        report.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``ik_node``."""
    exit_with(run(IKNode, args))


if __name__ == '__main__':
    main()
