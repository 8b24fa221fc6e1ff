# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``fk_node``: measured actuator positions -> estimated platform pose, one mode tracked.

Subscribes ``joint_states`` (sensor_msgs/JointState, sensor-data QoS): the legs are picked
by the configured leg names in any order, other joints are ignored; a message missing a leg,
naming one twice, with fewer or more positions than names or carrying a non-finite length
is rejected with a diagnostic. Velocities of the wrong count or non-finite are not used (the
pose is still estimated, and the diagnostics say why no twist came). Stamps give the cycle
time, bounded by the arrival times (:class:`stewart_ros.core.stamps.MeasurementClock`): a
stamp that is not later than the last used one, or that jumps ahead of the arrivals by more
than ``fk_stamp_tolerance``, is refused; an unstamped stream (zero stamps) is timed by its
arrivals. Each measurement goes
through :class:`stewart_ros.core.tracking.FKTracker` (closed form with every real mode
for a 6-3 platform, Newton from the predicted pose otherwise; for a 3-PRS, Newton in its
three coordinates with every mode at start-up), which accepts only a solution inside the
delta-neighbourhood of the previous pose. For a 3-PRS the positions are slider positions and
the estimated pose is the full 6-DOF pose, parasitic motion included.

Publishes ``estimated_pose`` (geometry_msgs/PoseStamped, stamp of the measurement, base
frame) when a pose is accepted, ``fk_solutions`` (geometry_msgs/PoseArray, every real mode)
when every mode was computed and the topic has a subscriber, ``estimated_twist``
(geometry_msgs/TwistStamped) when the measurement carries leg velocities (``J^-1 ldot`` at
the estimated pose), and
``estimated_tool_pose`` (PoseStamped, frame ``work_frame``: the pose of the tool frame in
the work frame, from ``work_frame_pose`` and ``tool_frame_pose``) when it has a subscriber,
``/diagnostics`` (method, status, number of modes, chosen index, distance to the next
mode, residual, Jacobian condition number, solve time, TF state). With ``publish_tf`` and
where tf2_ros can be imported, broadcasts each estimate of status ok as the transform
base_frame -> platform_frame on ``/tf`` (stamp of the measurement), and the tool frame as
platform_frame -> tool_frame on ``/tf_static`` (:mod:`stewart_ros.nodes.tf`). Service
``reacquire``
(std_srvs/Trigger) forgets the tracked pose; the next measurement re-acquires it by the
start-up rule.
"""

import math
import time

from geometry_msgs.msg import PoseArray, PoseStamped, TwistStamped
import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from stewart_ros.core.params import ConfigError
from stewart_ros.core.stamps import MeasurementClock, REFUSE, RESTART
from stewart_ros.core.tracking import CLOSED_FORM, TrackStatus
from stewart_ros.nodes import fk_params
from stewart_ros.nodes.conversions import (leg_values, MessageError, track_values, write_pose,
                                           write_poses)
from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.qos import command_qos, data_publisher, data_subscription, sensor_data_qos
from stewart_ros.nodes.reporting import ERROR, OK, Reporter, STALE, WARN
from stewart_ros.nodes.snapshot import declare_node, values_of
from stewart_ros.nodes.tf import TFBroadcast

_LEVELS = {TrackStatus.OK: OK, TrackStatus.AMBIGUOUS: WARN,
           TrackStatus.NO_SOLUTION_IN_DELTA: WARN, TrackStatus.NOT_ACQUIRED: WARN,
           TrackStatus.INVALID_INPUT: WARN, TrackStatus.NO_REAL_SOLUTION: ERROR}
_COUNTERS = {'received': 'measurements_received', 'accepted': 'poses_published',
             'rejected': 'measurements_rejected'}


class FKNode(Node):
    """Forward-kinematics node of a parallel manipulator (hexapod or 3-PRS)."""

    #: Managed and inactive, the tracker follows the measurements; no estimate goes out.
    INACTIVE_INPUTS = ('joint_states',)

    def __init__(self, **kwargs):
        super().__init__('fk_node', **kwargs)
        self.mechanism, self.parameters = declare_node(self, fk_params)
        self.geometry = self.mechanism.geometry
        p = self.params
        try:                # the tracker the start-up gate has checked (fk_params.check)
            self.tracker = fk_params.make_tracker(values_of(p), self.mechanism)
        except ConfigError as err:
            raise StartupError(str(err)) from err
        self._stamps = MeasurementClock(tolerance=p.fk_stamp_tolerance,
                                        resync_after=p.fk_track_timeout,
                                        default_period=p.fk_default_period)
        # Arrival times on the steady clock (cheap, never jumps), on the node's clock when it
        # follows simulated time (stamps are then simulated times too).
        self._sim_time = bool(self.get_parameter('use_sim_time').value)
        self._names = list(self.mechanism.actuator_names)
        self._index = {name: i for i, name in enumerate(self._names)}
        self._last_receive_ns = None
        self._last = None               # last TrackResult
        self._solve_us = math.nan
        self.tf = None                  # TFBroadcast, made with the interfaces
        self._frames = fk_params.make_frames(values_of(p))
        self.create_interfaces()

    def apply_parameters(self, old, new) -> None:
        """Take new work and tool frames (checked by the on-set callback); re-send TF's."""
        self._frames = fk_params.make_frames(values_of(new))
        self._tool_msg.header.frame_id = new.work_frame
        if self.tf is not None:
            self.tf.send_tool()

    def on_activated(self) -> None:
        """Send the static tool transform again (a managed node dropped it while inactive)."""
        if self.tf is not None:
            self.tf.resend_tool()

    def create_interfaces(self) -> None:
        """Create the publishers, subscriptions, service and timers (all of them: here)."""
        qos = command_qos(10)
        self._pose_pub = data_publisher(self, PoseStamped, 'estimated_pose', qos)
        self._solutions_pub = data_publisher(self, PoseArray, 'fk_solutions', qos)
        self._twist_pub = data_publisher(self, TwistStamped, 'estimated_twist', qos)
        self._tool_pub = data_publisher(self, PoseStamped, 'estimated_tool_pose', qos)
        data_subscription(self, JointState, 'joint_states', self._on_joint_states,
                          sensor_data_qos())
        self.create_service(Trigger, 'reacquire', self._on_reacquire)
        self.report = Reporter(self, 'forward kinematics', status=self._publish_diagnostics,
                               counters=_COUNTERS)
        # Outgoing messages are filled in place (publishing serialises them): building
        # fresh ones costs more than the forward kinematics of a Newton cycle.
        self._pose_msg = PoseStamped()
        self._pose_msg.header.frame_id = self.geometry.base_frame
        self._solutions_msg = PoseArray()
        self._solutions_msg.header.frame_id = self.geometry.base_frame
        self._pose_pool = []
        self.tf = TFBroadcast(self, self.params.publish_tf, self.geometry.base_frame,
                              self.geometry.platform_frame)
        self._tool_msg = PoseStamped()
        self._tool_msg.header.frame_id = self.params.work_frame
        self.parameters.timer('diagnostics_period', self._publish_diagnostics)

    def _on_joint_states(self, msg: JointState) -> None:
        report = self.report
        report.received += 1
        try:
            lengths, rates, rates_problem = leg_values(msg, self._names, self._index)
        except MessageError as err:
            report.reject(err.field, str(err))
            return
        stamp = msg.header.stamp
        # Staleness is judged on the steady clock (cheap, never jumps), whatever the stamps.
        self._last_receive_ns = arrival = time.monotonic_ns()
        if self._sim_time:              # the stamps are simulated times too
            arrival = self.get_clock().now().nanoseconds
        step = self._stamps.step(stamp.sec * 1_000_000_000 + stamp.nanosec, arrival)
        if step.action == REFUSE:
            report.reject('joint_states.header.stamp', step.reason)
            return
        if step.action == RESTART:
            self.tracker.reset()
            report.warn('joint_states.header.stamp', f'{step.reason}; the pose is '
                        're-acquired by the start-up rule')
        dt = self._stamps.default_period if math.isnan(step.dt) else step.dt
        every_mode = (self.tracker.method == CLOSED_FORM
                      and self._solutions_pub.get_subscription_count() > 0)
        was_acquired = self.tracker.acquired
        t0 = time.perf_counter()        # compute time only; stamps come from the messages
        try:
            result = self.tracker.update(lengths, dt, every_mode=every_mode)
        except (ArithmeticError, ValueError) as err:
            # Arithmetic the input checks did not foresee: no pose for this measurement.
            report.reject('joint_states.position', f'joint_states: lengths {lengths} m '
                          f'could not be solved ({type(err).__name__}: {err})')
            return
        self._solve_us = (time.perf_counter() - t0) * 1e6
        self._last = result
        if result.accepted:                 # the estimate first: it is what control waits for
            out = self._pose_msg
            out.header.stamp = stamp
            position, quaternion = result.position.tolist(), result.quaternion.tolist()
            write_pose(out.pose, position, quaternion)
            self._pose_pub.publish(out)
            if result.status is TrackStatus.OK:     # never an ambiguous pose on TF
                self.tf.send(stamp, position, quaternion)
            if self._tool_pub.get_subscription_count():
                tool = self._tool_msg
                tool.header.stamp = stamp
                write_pose(tool.pose, *self._frames.tool_pose(result.position.tolist(),
                                                              result.quaternion.tolist()))
                self._tool_pub.publish(tool)
        if result.num_modes and result.every_mode and \
                self._solutions_pub.get_subscription_count():
            self._publish_solutions(result, stamp)
        if not result.accepted:
            report.reject(result.status.value, result.reason)
            return
        report.accepted += 1
        if rates is not None:
            self._publish_twist(result, rates, stamp)
        elif rates_problem is not None:
            report.warn('joint_states.velocity', rates_problem)
        if result.status is TrackStatus.AMBIGUOUS:
            report.warn(result.status.value, result.reason)
        elif result.status is not TrackStatus.OK:
            report.reject(result.status.value, result.reason)
        elif result.acquired and was_acquired:
            report.warn('reacquired', result.reason)

    def _publish_solutions(self, result, stamp) -> None:
        out = self._solutions_msg
        out.header.stamp = stamp
        out.poses = write_poses(self._pose_pool, result.candidate_positions.tolist(),
                                result.candidate_quaternions.tolist())
        self._solutions_pub.publish(out)

    def _publish_twist(self, result, rates, stamp) -> None:
        cond = self.mechanism.condition_number(result.position, result.quaternion)
        try:
            if not cond <= fk_params.CONDITION_WARNING:
                raise np.linalg.LinAlgError(f'condition number {cond:.3g}')
            twist = self.mechanism.twist_from_rates(result.position, result.quaternion, rates)
        except np.linalg.LinAlgError as err:
            self.report.warn('estimated_twist', f'singular Jacobian ({err}): no twist from '
                             'leg rates')
            return
        if not np.all(np.isfinite(twist)):
            self.report.warn('estimated_twist', f'leg rates {rates} m/s give a non-finite '
                             'twist')
            return
        out = TwistStamped()
        out.header.stamp, out.header.frame_id = stamp, self.geometry.base_frame
        lin, ang = out.twist.linear, out.twist.angular
        lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = (float(v) for v in twist)
        self._twist_pub.publish(out)

    def _on_reacquire(self, request, response):
        self.tracker.reset()
        self._stamps.reset()
        response.success = True
        response.message = 'tracked pose forgotten; the next measurement re-acquires'
        self.get_logger().info(response.message)
        return response

    def _publish_diagnostics(self) -> None:
        r, report = self._last, self.report
        values = {'method': self.tracker.method, **report.counter_values(),
                  'solve_time_us': self._solve_us, **self.tf.values()}
        level, message = OK, 'waiting for joint_states'
        if r is not None:
            values.update(track_values(r))
            level, message = _LEVELS[r.status], r.status.value
        pose = self.tracker.pose
        if pose is not None:
            cond = self.mechanism.condition_number(*pose)
            values['jacobian_condition_number'] = cond
            if cond > fk_params.CONDITION_WARNING and level == OK:
                level, message = WARN, f'near a singular pose (condition number {cond:.3g})'
        rejected, warned = report.since_last_report()
        values.update(report.rejection_values())
        if (rejected or warned) and report.last_rejection is not None and level == OK:
            level = WARN
            message = (f'{rejected} measurement(s) rejected and {warned} warning(s) since '
                       f'the last report, last: {report.last_rejection[0]}')
        if self._last_receive_ns is not None:
            age = (time.monotonic_ns() - self._last_receive_ns) * 1e-9
            values['measurement_age'] = age
            if age > self.params.fk_stale_timeout:
                level, message = STALE, f'no joint_states for {age:.3g} s'
        report.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``fk_node``."""
    exit_with(run(FKNode, args))


if __name__ == '__main__':
    main()
