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

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.pose import checked_pose, PoseError, validate_pose
from stewart_ros.core.reachability import check_poses
from stewart_ros.nodes import ik_params
from stewart_ros.nodes.common import (command_qos, declare_mechanism, declare_parameters,
                                      DiagnosticsReporter, exit_with, OK, overridable, run, WARN)
from stewart_ros.nodes.conversions import (MessageError, pose_arrays, pose_stamped, quoted,
                                           trajectory_arrays)
from stewart_ros.nodes.throttle import ThrottledWarnings
from trajectory_msgs.msg import MultiDOFJointTrajectory


class IKNode(Node):
    """Inverse-kinematics node of a parallel manipulator (hexapod or 3-PRS)."""

    def __init__(self, **kwargs):
        super().__init__('ik_node', **kwargs)
        self.mechanism = declare_mechanism(self)
        self.geometry = self.mechanism.geometry
        p = declare_parameters(self, ik_params.PARAMETERS)
        self._quaternion_tolerance = p['quaternion_tolerance']
        self._twist_timeout_ns = int(p['twist_timeout'] * 1e9)
        self._throttle = p['warn_throttle_period']
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._solve = self.mechanism.ik
        self._names = list(self.mechanism.actuator_names)
        self._base_frame = self.geometry.base_frame
        depth = p['qos_depth']
        self._lengths_pub = self.create_publisher(
            JointState, 'leg_lengths', command_qos(depth), qos_overriding_options=overridable())
        self._commands_pub = self.create_publisher(
            Float64MultiArray, 'leg_length_commands', command_qos(depth),
            qos_overriding_options=overridable())
        self._reached_pub = None
        if self.mechanism.has_parasitic_motion:
            self._reached_pub = self.create_publisher(
                PoseStamped, 'reachable_pose', command_qos(depth),
                qos_overriding_options=overridable())
        self.create_subscription(PoseStamped, 'target_pose', self._on_target,
                                 command_qos(depth), qos_overriding_options=overridable())
        self.create_subscription(TwistStamped, 'target_twist', self._on_twist,
                                 command_qos(depth), qos_overriding_options=overridable())
        self._reach_pub = self.create_publisher(DiagnosticArray, 'reachability',
                                                command_qos(depth))
        self.create_subscription(PoseStamped, 'check_pose', self._on_check_pose,
                                 command_qos(depth))
        self.create_subscription(MultiDOFJointTrajectory, 'check_trajectory',
                                 self._on_check_trajectory, command_qos(depth))
        self._diagnostics = DiagnosticsReporter(self, f'{self.get_name()}: inverse kinematics',
                                                self.geometry.platform_frame)
        self._twist = None
        self._twist_time_ns = 0
        self._received = self._accepted = self._rejected = 0
        self._reported_rejected = 0
        self._last_pose = None
        self._last_lengths = None
        self._last_rejection = None
        self._last_violations = ()
        self._last_immediate_ns = None
        self._warnings = ThrottledWarnings(self.get_logger())
        self._diag_timer = self.create_timer(p['diagnostics_period'],
                                             self._publish_diagnostics)

    def _on_set_parameters(self, params):
        for param in params:
            if param.name == 'quaternion_tolerance':
                self._quaternion_tolerance = param.value
            elif param.name == 'twist_timeout':
                self._twist_timeout_ns = int(param.value * 1e9)
            elif param.name == 'warn_throttle_period':
                self._throttle = param.value
            elif param.name == 'diagnostics_period':
                self._diag_timer.timer_period_ns = int(param.value * 1e9)
        return SetParametersResult(successful=True)

    def _on_twist(self, msg: TwistStamped) -> None:
        if msg.header.frame_id and msg.header.frame_id != self._base_frame:
            self._reject('target_twist.header.frame_id', f'twist frame '
                         f'{quoted(msg.header.frame_id)} is not the base frame '
                         f'"{self._base_frame}"')
            return
        lin, ang = msg.twist.linear, msg.twist.angular
        twist = (lin.x, lin.y, lin.z, ang.x, ang.y, ang.z)
        if not all(math.isfinite(v) for v in twist):
            self._reject('target_twist.twist', f'non-finite twist {twist}')
            self._twist = None
            return
        self._twist = twist
        self._twist_time_ns = self.get_clock().now().nanoseconds

    def _on_target(self, msg: PoseStamped) -> None:
        self._received += 1
        frame = msg.header.frame_id
        if frame and frame != self._base_frame:
            self._reject('target_pose.header.frame_id', f'target frame {quoted(frame)} is not '
                         f'the base frame "{self._base_frame}"')
            return
        pos, ori = msg.pose.position, msg.pose.orientation
        try:
            x, y, z, *q = checked_pose(pos.x, pos.y, pos.z, ori.x, ori.y, ori.z, ori.w,
                                       norm_tolerance=self._quaternion_tolerance)
        except PoseError as err:
            self._reject(f'target_pose.pose.{err.field}', err.reason)
            return
        q = tuple(q)
        twist = self._twist
        if twist is not None and (self.get_clock().now().nanoseconds - self._twist_time_ns
                                  > self._twist_timeout_ns):
            twist = None
        answer = self._solve(x, y, z, *q, twist)
        if answer.violations:
            self._last_violations = answer.violations
            self._reject('limits', 'target unreachable: ' + '; '.join(
                map(str, answer.violations)))
            return
        if answer.rates is not None and not all(math.isfinite(v) for v in answer.rates):
            self._twist = None
            self._reject('target_twist.twist', f'leg rates not finite for the twist {twist}')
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
            self._publish_reached(msg.header.stamp, *answer.reached)
            x, y, z = answer.reached[0].tolist()
            q = tuple(answer.reached[1].tolist())
        self._accepted += 1
        self._last_pose = (x, y, z) + q
        self._last_lengths = lengths

    def _publish_reached(self, stamp, position, quaternion) -> None:
        self._reached_pub.publish(pose_stamped(position, quaternion, stamp, self._base_frame))

    def _on_check_pose(self, msg: PoseStamped) -> None:
        self._answer_query(msg.header, 'check_pose', lambda: ([pose_arrays(msg.pose)], None))

    def _on_check_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        def poses():
            arrays = trajectory_arrays(msg.points, 'check_trajectory.points')
            late = np.flatnonzero(np.diff(arrays.times) <= 0.0)
            if late.size:
                k = int(late[0]) + 1
                raise MessageError(f'check_trajectory.points[{k}].time_from_start',
                                   f'{arrays.times[k]:.9g} s is not later than the previous '
                                   'point')
            return list(zip(arrays.positions, arrays.quaternions)), arrays.times
        self._answer_query(msg.header, 'check_trajectory', poses)

    def _answer_query(self, header, topic: str, extract) -> None:
        # extract() -> ([(position, quaternion), ...], times or None)
        status = DiagnosticStatus(name=f'{self.get_name()}: {topic}',
                                  hardware_id=self.geometry.platform_frame)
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
                    checked.append(validate_pose(p, q, norm_tolerance=self._quaternion_tolerance))
                except PoseError as err:
                    raise MessageError(f'{topic}[{k}].{err.field}', str(err)) from err
            answer = check_poses(self.mechanism, [p for p, _ in checked],
                                 [q for _, q in checked], times)
        except MessageError as err:
            status.level, status.message = DiagnosticStatus.ERROR, f'invalid query: {err}'
            status.values = [KeyValue(key='invalid_field', value=err.field)]
        else:
            data = answer.as_dict()
            status.level = DiagnosticStatus.OK if answer.reachable else DiagnosticStatus.ERROR
            status.message = 'reachable' if answer.reachable else (
                f'unreachable from point {answer.first_failure}: '
                + '; '.join(str(v) for v in answer.violations))
            status.values = [KeyValue(key=k, value=str(data[k])) for k in (
                'reachable', 'poses', 'unreachable_poses', 'first_failure_index',
                'first_failure_time')] + [
                KeyValue(key=f'violation.{v.leg_name}.{v.limit}', value=f'{v.value:.6g}')
                for v in answer.violations]
        out = DiagnosticArray(status=[status])
        out.header.stamp = header.stamp
        self._reach_pub.publish(out)

    def _reject(self, field: str, reason: str) -> None:
        self._rejected += 1
        self._last_rejection = (field, reason)
        if field != 'limits':
            self._last_violations = ()
        self._warnings.warning(f'{field}: {reason}; nothing commanded', self._throttle)
        now = self.get_clock().now().nanoseconds
        if self._last_immediate_ns is None or now - self._last_immediate_ns > 100_000_000:
            self._last_immediate_ns = now
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        values = {'targets_received': self._received, 'targets_accepted': self._accepted,
                  'targets_rejected': self._rejected}
        if self._last_lengths is not None:
            m = self.mechanism
            lengths = np.array(self._last_lengths)
            margin = np.minimum(lengths - m.actuator_min, m.actuator_max - lengths)
            values.update(last_lengths=list(self._last_lengths),
                          min_stroke_margin=float(margin.min()),
                          min_stroke_margin_leg=self._names[int(np.argmin(margin))],
                          jacobian_condition_number=m.condition_number(
                              self._last_pose[:3], self._last_pose[3:]))
        rejected_since = self._rejected - self._reported_rejected
        self._reported_rejected = self._rejected
        if self._last_rejection is not None:
            field, reason = self._last_rejection
            values.update(last_rejection_field=field, last_rejection=reason)
            for v in self._last_violations:
                values[f'violation.{v.leg_name}.{v.limit}'] = v.value
        if rejected_since:
            level = WARN
            message = (f'{rejected_since} target(s) rejected since the last report, last: '
                       f'{self._last_rejection[0]}')
        else:
            level = OK
            message = 'tracking targets' if self._accepted else 'waiting for target_pose'
        self._diagnostics.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``ik_node``."""
    exit_with(run(IKNode, args))


if __name__ == '__main__':
    main()
