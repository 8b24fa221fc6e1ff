# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``ik_node``: target platform pose -> actuator commands, refusing unreachable targets.

Subscribes ``target_pose`` (geometry_msgs/PoseStamped, in the base frame; an empty
frame_id means the base frame) and ``target_twist`` (geometry_msgs/TwistStamped, optional,
for actuator rates). Publishes ``leg_lengths`` (sensor_msgs/JointState: names, positions in
m, rates in m/s when a fresh twist is known, stamp of the target) and
``leg_length_commands`` (std_msgs/Float64MultiArray in leg order, for ros2_control's
forward_command_controller). For a mechanism with parasitic motion (3-PRS) the positions are
slider positions and ``reachable_pose`` (PoseStamped) carries the pose actually reached.
An invalid or unreachable target publishes nothing on these topics; the node warns
(throttled) and reports the leg and limit on ``/diagnostics``.
"""

import math

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.pose import checked_pose, PoseError, validate_pose
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.trajectory import check_increasing, SampleError
from stewart_ros.nodes import ik_params
from stewart_ros.nodes.conversions import (invalid_query_status, MessageError, POINT_FIELDS,
                                           pose_arrays, pose_stamped, quoted,
                                           reachability_status, trajectory_arrays)
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.qos import command_qos, data_publisher, data_subscription
from stewart_ros.nodes.reporting import OK, Reporter, WARN
from stewart_ros.nodes.snapshot import declare_node
from trajectory_msgs.msg import MultiDOFJointTrajectory

_COUNTERS = {'received': 'targets_received', 'accepted': 'targets_accepted',
             'rejected': 'targets_rejected'}


class IKNode(Node):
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
        self.create_interfaces()

    def create_interfaces(self) -> None:
        """Create the publishers, subscriptions and timers (all of them: here)."""
        qos = command_qos(self.params.qos_depth)
        self._lengths_pub = data_publisher(self, JointState, 'leg_lengths', qos)
        self._commands_pub = data_publisher(self, Float64MultiArray, 'leg_length_commands', qos)
        self._reached_pub = None
        if self.mechanism.has_parasitic_motion:
            self._reached_pub = data_publisher(self, PoseStamped, 'reachable_pose', qos)
        data_subscription(self, PoseStamped, 'target_pose', self._on_target, qos)
        data_subscription(self, TwistStamped, 'target_twist', self._on_twist, qos)
        self._reach_pub = self.create_publisher(DiagnosticArray, 'reachability', qos)
        self.create_subscription(PoseStamped, 'check_pose', self._on_check_pose, qos)
        self.create_subscription(MultiDOFJointTrajectory, 'check_trajectory',
                                 self._on_check_trajectory, qos)
        self.report = Reporter(self, 'inverse kinematics', status=self._publish_diagnostics,
                               suffix='; nothing commanded', counters=_COUNTERS)
        self.parameters.timer('diagnostics_period', self._publish_diagnostics)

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
        frame = msg.header.frame_id
        if frame and frame != self._base_frame:
            self.report.reject('target_pose.header.frame_id', f'target frame {quoted(frame)} '
                               f'is not the base frame "{self._base_frame}"')
            return
        pos, ori = msg.pose.position, msg.pose.orientation
        try:
            pose = checked_pose(pos.x, pos.y, pos.z, ori.x, ori.y, ori.z, ori.w,
                                norm_tolerance=self.params.quaternion_tolerance)
        except PoseError as err:
            self.report.reject(f'target_pose.pose.{err.field}', err.reason)
            return
        twist = self._twist
        if twist is not None and (self.get_clock().now().nanoseconds - self._twist_time_ns
                                  > int(self.params.twist_timeout * 1e9)):
            twist = None
        answer = self._solve(*pose, twist)
        if answer.violations:
            self.report.reject('limits', 'target unreachable: ' + '; '.join(
                map(str, answer.violations)), details={
                f'violation.{v.leg_name}.{v.limit}': v.value for v in answer.violations})
            return
        if answer.rates is not None and not all(math.isfinite(v) for v in answer.rates):
            self._twist = None
            self.report.reject('target_twist.twist', f'leg rates not finite for the twist '
                               f'{twist}')
            return
        lengths, rates = answer.commands, answer.rates
        out = JointState()
        out.header.stamp = msg.header.stamp
        out.name = self._names
        out.position = lengths
        if rates is not None:
            out.velocity = rates
        self._lengths_pub.publish(out)
        self._commands_pub.publish(Float64MultiArray(data=lengths))
        if answer.reached is not None:
            position, quaternion = answer.reached
            self._reached_pub.publish(pose_stamped(position, quaternion, msg.header.stamp,
                                                   self._base_frame))
            pose = tuple(position.tolist()) + tuple(quaternion.tolist())
        self.report.accepted += 1
        self._last_pose = pose
        self._last_lengths = lengths

    def _on_check_pose(self, msg: PoseStamped) -> None:
        self._answer_query(msg.header, 'check_pose', lambda: ([pose_arrays(msg.pose)], None))

    def _on_check_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        def poses():
            arrays = trajectory_arrays(msg.points, 'check_trajectory.points')
            try:
                check_increasing(arrays.times)
            except SampleError as err:
                raise MessageError(f'check_trajectory.points[{err.index}].'
                                   f'{POINT_FIELDS[err.field]}', err.reason) from err
            return list(zip(arrays.positions, arrays.quaternions)), arrays.times
        self._answer_query(msg.header, 'check_trajectory', poses)

    def _answer_query(self, header, topic: str, extract) -> None:
        # extract() -> ([(position, quaternion), ...], times or None)
        name, hardware_id = f'{self.get_name()}: {topic}', self.geometry.platform_frame
        try:
            if header.frame_id and header.frame_id != self._base_frame:
                raise MessageError(f'{topic}.header.frame_id', f'{quoted(header.frame_id)} is '
                                   f'not the base frame "{self._base_frame}"')
            poses, times = extract()
            if not poses:
                raise MessageError(f'{topic}.points', 'no points to check')
            checked = []
            for k, (p, q) in enumerate(poses):
                try:
                    checked.append(validate_pose(
                        p, q, norm_tolerance=self.params.quaternion_tolerance))
                except PoseError as err:
                    raise MessageError(f'{topic}[{k}].{err.field}', err.reason) from err
            answer = check_poses(self.mechanism, [p for p, _ in checked],
                                 [q for _, q in checked], times)
        except MessageError as err:
            status = invalid_query_status(err, name, hardware_id)
        else:
            status = reachability_status(answer, name, hardware_id)
        out = DiagnosticArray(status=[status])
        out.header.stamp = header.stamp
        self._reach_pub.publish(out)

    def _publish_diagnostics(self) -> None:
        report = self.report
        values = report.counter_values()
        if self._last_lengths is not None:
            m = self.mechanism
            lengths = np.array(self._last_lengths)
            margin = np.minimum(lengths - m.actuator_min, m.actuator_max - lengths)
            values.update(last_lengths=list(self._last_lengths),
                          min_stroke_margin=float(margin.min()),
                          min_stroke_margin_leg=self._names[int(np.argmin(margin))],
                          jacobian_condition_number=m.condition_number(
                              self._last_pose[:3], self._last_pose[3:]))
        values.update(report.rejection_values())
        rejected, _ = report.since_last_report()
        if rejected:
            level = WARN
            message = (f'{rejected} target(s) rejected since the last report, last: '
                       f'{report.last_rejection[0]}')
        else:
            level = OK
            message = 'tracking targets' if report.accepted else 'waiting for target_pose'
        report.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``ik_node``."""
    exit_with(run(IKNode, args))


if __name__ == '__main__':
    main()
