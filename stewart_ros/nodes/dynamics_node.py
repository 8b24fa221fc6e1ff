# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``dynamics_node``: desired platform trajectory -> actuator forces (inverse dynamics).

One node for both mechanisms; ``mechanism`` chooses the parameter set and
``dynamics_model`` the model (empty: the mechanism's default; see
:mod:`stewart_ros.core.mechanism_dynamics`).

Subscribes ``desired_trajectory`` (trajectory_msgs/MultiDOFJointTrajectory, header frame
empty or the base frame). In each point ``transforms[0]`` is the platform pose in the base
frame, ``velocities[0]`` the twist of the platform origin in the base frame and
``accelerations[0]`` its time derivative; a missing velocity or acceleration is taken as
zero (the diagnostics name the last such point). The points' ``time_from_start`` must
increase. For a 3-PRS only the height, the tilts and their rates are used: a point's x, y and
yaw (and their rates) are parasitic and follow from the constraints. Hexapod only:
``external_wrench`` (geometry_msgs/WrenchStamped, optional) is a force and moment acting on
the platform at the tool point, in the base frame (empty frame id) or in the platform
frame; it is applied to every point while younger than ``wrench_timeout`` (the 3-PRS
models take no external wrench, and the topic is not subscribed).

Publishes, for the first point, ``leg_forces`` (sensor_msgs/JointState: actuator names;
position = leg lengths or slider positions in m, velocity = their rates in m/s, effort =
forces in N, positive extending the leg or pushing the slider up its rising-inward rail)
and ``leg_force_commands`` (std_msgs/Float64MultiArray, N, actuator order); when the input
has several points also ``leg_trajectory`` (trajectory_msgs/JointTrajectory with positions,
rates, accelerations and forces of every point). A trajectory with an invalid or
unreachable point (stroke or joint-angle limits, a 3-PRS leg that cannot reach) or with
actuator values that are not finite (velocities or accelerations too large) publishes
nothing; forces above the limit (``leg_force_limit`` of the hexapod,
``actuator_force_limit`` of the 3-PRS, none by default) are published and reported on
``/diagnostics`` with the actuator and the time of the point.
"""

import math

from geometry_msgs.msg import WrenchStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.dynamics_base import DynamicsError
from stewart_ros.core.mechanism_dynamics import dynamics_from_parameters
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.nodes import dynamics_params
from stewart_ros.nodes.common import (command_qos, declare_mechanism, declare_parameters,
                                      DiagnosticsReporter, exit_with, OK, overridable, run,
                                      StartupError, WARN)
from stewart_ros.nodes.conversions import MessageError, trajectory_arrays
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint, MultiDOFJointTrajectory

_COMMON = {s.name for s in dynamics_params.COMMON_PARAMETERS}


class DynamicsNode(Node):
    """Inverse-dynamics node of a hexapod or a 3-PRS, chosen by ``mechanism``."""

    def __init__(self, **kwargs):
        super().__init__('dynamics_node', **kwargs)
        self.mechanism = declare_mechanism(self)
        self.geometry = self.mechanism.geometry
        specs = dynamics_params.node_parameters(self.mechanism.name)
        p = declare_parameters(self, specs)
        self._model_parameters = {s.name for s in specs} - _COMMON
        self._model_values = {k: v for k, v in p.items() if k in self._model_parameters}
        try:
            self.dynamics = dynamics_from_parameters(self._model_values, self.mechanism)
        except ValueError as err:
            raise StartupError(f'invalid parameter {err}') from err
        self._quaternion_tolerance = p['quaternion_tolerance']
        self._wrench_timeout_ns = int(p['wrench_timeout'] * 1e9)
        self._throttle = p['warn_throttle_period']
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._names = list(self.dynamics.actuator_names)
        self._base_frame = self.geometry.base_frame
        self._platform_frame = self.geometry.platform_frame
        depth = p['qos_depth']
        qos = command_qos(depth)
        self._forces_pub = self.create_publisher(JointState, 'leg_forces', qos,
                                                 qos_overriding_options=overridable())
        self._commands_pub = self.create_publisher(Float64MultiArray, 'leg_force_commands', qos,
                                                   qos_overriding_options=overridable())
        self._trajectory_pub = self.create_publisher(JointTrajectory, 'leg_trajectory', qos,
                                                     qos_overriding_options=overridable())
        self.create_subscription(MultiDOFJointTrajectory, 'desired_trajectory',
                                 self._on_trajectory, qos, qos_overriding_options=overridable())
        if self.dynamics.accepts_wrench:
            self.create_subscription(WrenchStamped, 'external_wrench', self._on_wrench, qos,
                                     qos_overriding_options=overridable())
        self._diagnostics = DiagnosticsReporter(self, f'{self.get_name()}: inverse dynamics',
                                                self.geometry.platform_frame)
        self._wrench = None
        self._received = self._accepted = self._rejected = self._over_limit = 0
        self._reported = (0, 0)
        self._last_rejection = None
        self._last_excess = {}
        self._peak = None
        self._defaulted = []
        self._last_immediate_ns = None
        self._diag_timer = self.create_timer(p['diagnostics_period'],
                                             self._publish_diagnostics)

    def _on_set_parameters(self, params):
        values = dict(self._model_values)
        for param in params:
            if param.name in self._model_parameters:
                value = param.value
                values[param.name] = list(value) if not isinstance(value, str) and hasattr(
                    value, '__len__') else value
        if values != self._model_values:
            try:
                dynamics = dynamics_from_parameters(values, self.mechanism)
            except ValueError as err:
                return SetParametersResult(successful=False, reason=str(err))
            self.dynamics = dynamics
            self._model_values = values
        for param in params:
            if param.name == 'quaternion_tolerance':
                self._quaternion_tolerance = param.value
            elif param.name == 'wrench_timeout':
                self._wrench_timeout_ns = int(param.value * 1e9)
            elif param.name == 'warn_throttle_period':
                self._throttle = param.value
            elif param.name == 'diagnostics_period':
                self._diag_timer.timer_period_ns = int(param.value * 1e9)
        return SetParametersResult(successful=True)

    def _on_wrench(self, msg: WrenchStamped) -> None:
        frame = msg.header.frame_id
        if frame and frame not in (self._base_frame, self._platform_frame):
            self._reject('external_wrench.header.frame_id', f'wrench frame "{frame}" is '
                         f'neither "{self._base_frame}" nor "{self._platform_frame}"')
            return
        f, m = msg.wrench.force, msg.wrench.torque
        values = (f.x, f.y, f.z, m.x, m.y, m.z)
        if not all(math.isfinite(v) for v in values):
            self._reject('external_wrench.wrench', f'non-finite wrench {values}')
            self._wrench = None
            return
        self._wrench = (np.array(values), frame == self._platform_frame,
                        self.get_clock().now().nanoseconds)

    def _wrenches(self, quaternions):
        if self._wrench is None:
            return None
        values, in_platform, stamp = self._wrench
        age = self.get_clock().now().nanoseconds - stamp
        if self._wrench_timeout_ns and age > self._wrench_timeout_ns:
            return None
        if not in_platform:
            return np.tile(values, (len(quaternions), 1))
        rotations = quaternion_to_matrix(quaternions)
        return np.concatenate((rotations @ values[:3], rotations @ values[3:]), axis=1)

    def _on_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        self._received += 1
        frame = msg.header.frame_id
        if frame and frame != self._base_frame:
            self._reject('desired_trajectory.header.frame_id', f'trajectory frame "{frame}" '
                         f'is not the base frame "{self._base_frame}"')
            return
        if not msg.points:
            self._reject('desired_trajectory.points', 'the trajectory has no points')
            return
        try:
            arrays = trajectory_arrays(msg.points, 'desired_trajectory.points')
        except MessageError as err:
            self._reject(err.field, str(err).split(': ', 1)[1])
            return
        P, Q, XI, XID = (arrays.positions, arrays.quaternions, arrays.twists,
                         arrays.accelerations)
        times = arrays.times
        for values, group in ((P, 'transforms[0].translation'), (Q, 'transforms[0].rotation'),
                              (XI, 'velocities[0]'), (XID, 'accelerations[0]')):
            bad = np.flatnonzero(~np.all(np.isfinite(values), axis=1))
            if bad.size:
                k = int(bad[0])
                self._reject(f'desired_trajectory.points[{k}].{group}',
                             f'non-finite values {values[k].tolist()}')
                return
        norms = np.linalg.norm(Q, axis=1)
        bad = np.flatnonzero(np.abs(norms - 1.0) > self._quaternion_tolerance)
        if bad.size:
            k = int(bad[0])
            self._reject(f'desired_trajectory.points[{k}].transforms[0].rotation',
                         f'quaternion norm {norms[k]:.6g} is not within '
                         f'{self._quaternion_tolerance:g} of 1')
            return
        bad = np.flatnonzero(np.diff(times) <= 0.0)
        if bad.size:
            k = int(bad[0]) + 1
            self._reject(f'desired_trajectory.points[{k}].time_from_start',
                         f'{times[k]:.9g} s is not later than the previous point '
                         f'({times[k - 1]:.9g} s)')
            return
        Q /= norms[:, None]
        try:
            out = self.dynamics.compute(P, Q, XI, XID, self._wrenches(Q))
        except DynamicsError as err:
            self._reject('dynamics', str(err))
            return
        k = out.first_unreachable
        if k is not None:
            self._reject('limits', f'point {k} (t = {times[k]:.6g} s) unreachable: '
                         + '; '.join(map(str, out.violations[k])))
            return
        finite = np.all(np.isfinite(np.c_[out.positions, out.rates, out.accelerations,
                                          out.forces]), axis=1)
        if not finite.all():
            k = int(np.flatnonzero(~finite)[0])
            self._reject('dynamics', f'point {k} (t = {times[k]:.6g} s): actuator rates, '
                         'accelerations or forces are not finite (velocities, accelerations '
                         'or wrench too large)')
            return
        self._defaulted = [f'desired_trajectory.points[{k}].{group}'
                           for group, missing in (('velocities', arrays.missing_velocities),
                                                  ('accelerations',
                                                   arrays.missing_accelerations))
                           for k in missing[-1:]]
        self._publish(msg, out)
        self._check_limits(out, times)
        self._accepted += 1

    def _publish(self, msg, out) -> None:
        state = JointState()
        state.header.stamp = msg.header.stamp
        state.name = self._names
        state.position = out.positions[0].tolist()
        state.velocity = out.rates[0].tolist()
        state.effort = out.forces[0].tolist()
        self._forces_pub.publish(state)
        self._commands_pub.publish(Float64MultiArray(data=out.forces[0].tolist()))
        if len(msg.points) > 1:
            traj = JointTrajectory()
            traj.header.stamp = msg.header.stamp
            traj.header.frame_id = self._base_frame
            traj.joint_names = self._names
            traj.points = [
                JointTrajectoryPoint(positions=out.positions[k].tolist(),
                                     velocities=out.rates[k].tolist(),
                                     accelerations=out.accelerations[k].tolist(),
                                     effort=out.forces[k].tolist(),
                                     time_from_start=pt.time_from_start)
                for k, pt in enumerate(msg.points)]
            self._trajectory_pub.publish(traj)
        peak = np.abs(out.forces).max(axis=0)
        leg = int(np.argmax(peak))
        self._peak = (self._names[leg], float(peak[leg]))

    def _check_limits(self, out, times) -> None:
        excess = out.over_limit
        if not excess.any():
            return
        forces, limit = out.forces, out.force_limit
        self._over_limit += 1
        self._last_excess = {}
        for i in np.flatnonzero(excess.any(axis=0)):
            k = int(np.argmax(np.abs(forces[:, i]) * excess[:, i]))
            self._last_excess[f'force_limit.{self._names[i]}'] = (
                f'{forces[k, i]:.6g} N at t = {times[k]:.6g} s (point {k}), limit '
                f'{limit[i]:.6g} N')
        self.get_logger().warning('actuator force limit exceeded: ' + '; '.join(
            f'{k.split(".", 1)[1]}: {v}' for k, v in self._last_excess.items()),
            throttle_duration_sec=self._throttle)
        self._immediate_diagnostics()

    def _reject(self, field: str, reason: str) -> None:
        self._rejected += 1
        self._last_rejection = (field, reason)
        self.get_logger().warning(f'{field}: {reason}; nothing published',
                                  throttle_duration_sec=self._throttle)
        self._immediate_diagnostics()

    def _immediate_diagnostics(self) -> None:
        now = self.get_clock().now().nanoseconds
        if self._last_immediate_ns is None or now - self._last_immediate_ns > 100_000_000:
            self._last_immediate_ns = now
            self._publish_diagnostics()

    def _publish_diagnostics(self) -> None:
        values = {'dynamics_model': self.dynamics.model, 'trajectories_received': self._received,
                  'trajectories_accepted': self._accepted,
                  'trajectories_rejected': self._rejected,
                  'trajectories_over_force_limit': self._over_limit}
        if self._peak is not None:
            values.update(last_peak_force_leg=self._peak[0], last_peak_force=self._peak[1])
        if self._last_rejection is not None:
            values.update(last_rejection_field=self._last_rejection[0],
                          last_rejection=self._last_rejection[1])
        values.update(self._last_excess)
        if self._defaulted:
            values['last_zero_filled'] = ', '.join(self._defaulted)
        rejected = self._rejected - self._reported[0]
        over = self._over_limit - self._reported[1]
        self._reported = (self._rejected, self._over_limit)
        if rejected or over:
            level = WARN
            parts = [f'{rejected} trajectory(ies) rejected'] if rejected else []
            parts += [f'{over} over the force limit'] if over else []
            message = ', '.join(parts) + ' since the last report'
        else:
            level = OK
            message = 'computing actuator forces' if self._accepted else \
                'waiting for desired_trajectory'
        self._diagnostics.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``dynamics_node``."""
    exit_with(run(DynamicsNode, args))


if __name__ == '__main__':
    main()
