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
``/diagnostics`` (method, status, number of modes, chosen index, distance to the next
mode, residual, Jacobian condition number, solve time). Service ``reacquire``
(std_srvs/Trigger) forgets the tracked pose; the next measurement re-acquires it by the
start-up rule.
"""

import math
import time

from geometry_msgs.msg import Pose, PoseArray, PoseStamped, TwistStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_srvs.srv import Trigger

from stewart_ros.core.pose import PoseError
from stewart_ros.core.stamps import MeasurementClock, REFUSE, RESTART
from stewart_ros.core.tracking import CLOSED_FORM, FKTracker, TrackStatus
from stewart_ros.nodes import fk_params
from stewart_ros.nodes.common import (command_qos, declare_mechanism, declare_parameters,
                                      DiagnosticsReporter, ERROR, exit_with, OK, overridable, run,
                                      sensor_data_qos, STALE, StartupError, WARN)
from stewart_ros.nodes.conversions import MessageError
from stewart_ros.nodes.throttle import ThrottledWarnings

_LEVELS = {TrackStatus.OK: OK, TrackStatus.AMBIGUOUS: WARN,
           TrackStatus.NO_SOLUTION_IN_DELTA: WARN, TrackStatus.NOT_ACQUIRED: WARN,
           TrackStatus.INVALID_INPUT: WARN, TrackStatus.NO_REAL_SOLUTION: ERROR}


def _write_pose(pose, position, quaternion) -> None:
    """Write a position (m) and a quaternion (x, y, z, w) into a geometry_msgs/Pose."""
    p, o = pose.position, pose.orientation
    p.x, p.y, p.z = position
    o.x, o.y, o.z, o.w = quaternion


class FKNode(Node):
    """Forward-kinematics node of a parallel manipulator (hexapod or 3-PRS)."""

    def __init__(self, **kwargs):
        super().__init__('fk_node', **kwargs)
        self.mechanism = declare_mechanism(self)
        self.geometry = g = self.mechanism.geometry
        p = declare_parameters(self, fk_params.PARAMETERS)
        self.tracker = self._make_tracker(p)
        self._stamps = MeasurementClock(tolerance=p['fk_stamp_tolerance'],
                                        resync_after=p['fk_track_timeout'],
                                        default_period=p['fk_default_period'])
        # Arrival times on the steady clock (cheap, never jumps), on the node's clock when it
        # follows simulated time (stamps are then simulated times too).
        self._sim_time = bool(self.get_parameter('use_sim_time').value)
        self._stale_timeout = p['fk_stale_timeout']
        self._throttle = p['warn_throttle_period']
        self._names = list(self.mechanism.actuator_names)
        self._index = {name: i for i, name in enumerate(self._names)}
        self._base_frame = g.base_frame
        self._pose_pub = self.create_publisher(PoseStamped, 'estimated_pose', command_qos(10),
                                               qos_overriding_options=overridable())
        self._solutions_pub = self.create_publisher(PoseArray, 'fk_solutions',
                                                    command_qos(10),
                                                    qos_overriding_options=overridable())
        self._twist_pub = self.create_publisher(TwistStamped, 'estimated_twist',
                                                command_qos(10),
                                                qos_overriding_options=overridable())
        self.create_subscription(JointState, 'joint_states', self._on_joint_states,
                                 sensor_data_qos(),
                                 qos_overriding_options=overridable())
        self.create_service(Trigger, 'reacquire', self._on_reacquire)
        self._diagnostics = DiagnosticsReporter(self, f'{self.get_name()}: forward kinematics',
                                                g.platform_frame)
        self._last_receive_ns = None
        self._last = None               # last TrackResult
        self._last_rejection = None
        self._solve_us = math.nan
        self._received = self._accepted = self._rejected = 0
        self._reported_rejected = 0
        self._warnings = self._reported_warnings = 0
        self._last_immediate_ns = None
        self._warning_log = ThrottledWarnings(self.get_logger())
        # Outgoing messages are filled in place (publishing serialises them): building
        # fresh ones costs more than the forward kinematics of a Newton cycle.
        self._pose_msg = PoseStamped()
        self._pose_msg.header.frame_id = self._base_frame
        self._solutions_msg = PoseArray()
        self._solutions_msg.header.frame_id = self._base_frame
        self._pose_pool = []
        self._diag_timer = self.create_timer(p['diagnostics_period'],
                                             self._publish_diagnostics)
        self.add_on_set_parameters_callback(self._on_set_parameters)

    def _on_set_parameters(self, params):
        for param in params:
            if param.name == 'fk_stale_timeout':
                self._stale_timeout = param.value
            elif param.name == 'warn_throttle_period':
                self._throttle = param.value
            elif param.name == 'diagnostics_period':
                self._diag_timer.timer_period_ns = int(param.value * 1e9)
        return SetParametersResult(successful=True)

    def _make_tracker(self, p) -> FKTracker:
        # The options the start-up gate has checked (fk_params.check builds the same).
        try:
            return FKTracker(self.mechanism, **fk_params.tracker_options(p))
        except (ValueError, PoseError) as err:
            raise StartupError(str(err)) from err

    # -- measurements -----------------------------------------------------------------

    def _lengths(self, msg: JointState):
        """
        Return the actuator positions and rates in leg order.

        :returns: ``(lengths, rates, rates_problem)``; rates are None when the message has
            no usable velocities, and ``rates_problem`` then says why (None: none given).
        :raises MessageError: naming the field of a message that gives no lengths.
        """
        n = len(self._names)
        names = msg.name
        if names == self._names:
            order = range(n)            # the legs alone, in leg order (the usual message)
        else:
            found = {}
            for k, name in enumerate(names):
                i = self._index.get(name)
                if i is not None:
                    if i in found:
                        raise MessageError('joint_states.name', f'joint_states: leg {name} '
                                           'named more than once')
                    found[i] = k
            missing = [self._names[i] for i in range(n) if i not in found]
            if missing:
                raise MessageError('joint_states.name', f'joint_states: missing leg(s) '
                                   f'{", ".join(missing)}')
            order = [found[i] for i in range(n)]
        positions = msg.position
        if len(positions) != len(names):
            raise MessageError('joint_states.position', f'joint_states: {len(names)} '
                               f'names but {len(positions)} positions')
        lengths = [positions[k] for k in order]
        bad = [self._names[i] for i in range(n) if not math.isfinite(lengths[i])]
        if bad:
            raise MessageError('joint_states.position', f'joint_states: non-finite length '
                               f'of {", ".join(bad)}')
        velocities = msg.velocity
        if not velocities:
            return lengths, None, None
        if len(velocities) != len(names):
            return lengths, None, (f'joint_states: {len(names)} names but '
                                   f'{len(velocities)} velocities; no twist')
        rates = [velocities[k] for k in order]
        bad = [self._names[i] for i in range(n) if not math.isfinite(rates[i])]
        if bad:
            return lengths, None, (f'joint_states: non-finite velocity of {", ".join(bad)}; '
                                   'no twist')
        return lengths, rates, None

    def _arrival_ns(self, steady_ns: int) -> int:
        """Arrival time for the stamp check: the node's clock when it follows simulated time."""
        if self._sim_time:
            return self.get_clock().now().nanoseconds
        return steady_ns

    def _on_joint_states(self, msg: JointState) -> None:
        self._received += 1
        try:
            lengths, rates, rates_problem = self._lengths(msg)
        except MessageError as err:
            self._reject(err.field, str(err))
            return
        stamp = msg.header.stamp
        # Staleness is judged on the steady clock (cheap, never jumps), whatever the stamps.
        self._last_receive_ns = time.monotonic_ns()
        step = self._stamps.step(stamp.sec * 1_000_000_000 + stamp.nanosec,
                                 self._arrival_ns(self._last_receive_ns))
        if step.action == REFUSE:
            self._reject('joint_states.header.stamp', step.reason)
            return
        if step.action == RESTART:
            self.tracker.reset()
            self._reject('joint_states.header.stamp', f'{step.reason}; the pose is '
                         're-acquired by the start-up rule', counted=False)
        dt = self._stamps.default_period if math.isnan(step.dt) else step.dt
        every_mode = (self.tracker.method == CLOSED_FORM
                      and self._solutions_pub.get_subscription_count() > 0)
        was_acquired = self.tracker.acquired
        t0 = time.perf_counter()        # compute time only; stamps come from the messages
        try:
            result = self.tracker.update(lengths, dt, every_mode=every_mode)
        except (ArithmeticError, ValueError) as err:
            # Arithmetic the input checks did not foresee: no pose for this measurement.
            self._reject('joint_states.position', f'joint_states: lengths {lengths} m '
                         f'could not be solved ({type(err).__name__}: {err})')
            return
        self._solve_us = (time.perf_counter() - t0) * 1e6
        self._last = result
        if result.accepted:                 # the estimate first: it is what control waits for
            out = self._pose_msg
            out.header.stamp = stamp
            _write_pose(out.pose, result.position.tolist(), result.quaternion.tolist())
            self._pose_pub.publish(out)
        if result.num_modes and result.every_mode and \
                self._solutions_pub.get_subscription_count():
            self._publish_solutions(result, stamp)
        if not result.accepted:
            self._reject(result.status.value, result.reason)
            return
        self._accepted += 1
        if rates is not None:
            self._publish_twist(result, rates, stamp)
        elif rates_problem is not None:
            self._reject('joint_states.velocity', rates_problem, counted=False)
        if result.status is not TrackStatus.OK:
            self._reject(result.status.value, result.reason,
                         counted=result.status is not TrackStatus.AMBIGUOUS)
        elif result.acquired and was_acquired:
            self._reject('reacquired', result.reason, counted=False)

    def _publish_solutions(self, result, stamp) -> None:
        positions = result.candidate_positions.tolist()
        pool = self._pose_pool
        while len(pool) < len(positions):
            pool.append(Pose())
        for pose, p, q in zip(pool, positions, result.candidate_quaternions.tolist()):
            _write_pose(pose, p, q)
        out = self._solutions_msg
        out.header.stamp = stamp
        out.poses = pool[:len(positions)]
        self._solutions_pub.publish(out)

    def _publish_twist(self, result, rates, stamp) -> None:
        cond = self.mechanism.condition_number(result.position, result.quaternion)
        try:
            if not cond <= fk_params.CONDITION_WARNING:
                raise np.linalg.LinAlgError(f'condition number {cond:.3g}')
            twist = self.mechanism.twist_from_rates(result.position, result.quaternion, rates)
        except np.linalg.LinAlgError as err:
            self._reject('estimated_twist', f'singular Jacobian ({err}): no twist from leg '
                         'rates', counted=False)
            return
        if not np.all(np.isfinite(twist)):
            self._reject('estimated_twist', f'leg rates {rates} m/s give a non-finite twist',
                         counted=False)
            return
        out = TwistStamped()
        out.header.stamp, out.header.frame_id = stamp, self._base_frame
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

    # -- diagnostics ------------------------------------------------------------------

    def _reject(self, field: str, reason: str, *, counted: bool = True) -> None:
        # counted=False: the measurement was used, the report is a warning about it.
        self._warnings += 1
        if counted:
            self._rejected += 1
        self._last_rejection = (field, reason)
        self._warning_log.warning(f'{field}: {reason}', self._throttle)
        now = self.get_clock().now().nanoseconds
        if self._last_immediate_ns is None or now - self._last_immediate_ns > 100_000_000:
            self._last_immediate_ns = now
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        r = self._last
        values = {'method': self.tracker.method, 'measurements_received': self._received,
                  'poses_published': self._accepted, 'measurements_rejected': self._rejected,
                  'solve_time_us': self._solve_us}
        level, message = OK, 'waiting for joint_states'
        if r is not None:
            values.update(status=r.status.value, num_modes=r.num_modes, chosen_index=r.chosen,
                          every_mode=r.every_mode, certified_unique=r.certified,
                          distance=r.distance, next_mode_distance=r.next_distance,
                          next_mode_distance_kind=r.next_distance_kind,
                          delta=r.delta, residual=r.residual, iterations=r.iterations)
            level, message = _LEVELS[r.status], r.status.value
        pose = self.tracker.pose
        if pose is not None:
            cond = self.mechanism.condition_number(*pose)
            values['jacobian_condition_number'] = cond
            if cond > fk_params.CONDITION_WARNING and level == OK:
                level, message = WARN, f'near a singular pose (condition number {cond:.3g})'
        rejected_since = self._rejected - self._reported_rejected
        warned_since = self._warnings - self._reported_warnings
        self._reported_rejected, self._reported_warnings = self._rejected, self._warnings
        if self._last_rejection is not None:
            values.update(last_rejection_field=self._last_rejection[0],
                          last_rejection=self._last_rejection[1])
            if warned_since and level == OK:
                level = WARN
                message = (f'{rejected_since} measurement(s) rejected and '
                           f'{warned_since - rejected_since} warning(s) since the last '
                           f'report, last: {self._last_rejection[0]}')
        if self._last_receive_ns is not None:
            age = (time.monotonic_ns() - self._last_receive_ns) * 1e-9
            values['measurement_age'] = age
            if age > self._stale_timeout:
                level, message = STALE, f'no joint_states for {age:.3g} s'
        self._diagnostics.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``fk_node``."""
    exit_with(run(FKNode, args))


if __name__ == '__main__':
    main()
