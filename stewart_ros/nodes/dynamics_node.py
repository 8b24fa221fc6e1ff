# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``dynamics_node``: desired platform trajectory -> actuator forces (inverse dynamics).

One node for both mechanisms; ``mechanism`` chooses the parameter set and
``dynamics_model`` the model (empty: the mechanism's default; see
:mod:`stewart_ros.core.dynamics`).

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

A one-point trajectory (a setpoint stream) takes a path on Python floats
(:meth:`~stewart_ros.core.dynamics.MechanismDynamics.compute_one`, prebuilt
output messages) that accepts exactly what the general path accepts and publishes the same;
whatever it would not accept goes to the general path, which refuses it and diagnoses why.
"""

from array import array
import math

from geometry_msgs.msg import WrenchStamped
import numpy as np
from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.dynamics import dynamics_from_parameters
from stewart_ros.core.pose import quaternion_to_matrix, quaternion_to_matrix_tuple
from stewart_ros.core.trajectory import DynamicsError
from stewart_ros.nodes import dynamics_params
from stewart_ros.nodes.common import (command_qos, declare_mechanism, declare_parameters,
                                      DiagnosticsReporter, exit_with, OK, overridable, run,
                                      StartupError, WARN)
from stewart_ros.nodes.conversions import MessageError, point_values, quoted, trajectory_arrays
from stewart_ros.nodes.throttle import ThrottledWarnings
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint, MultiDOFJointTrajectory

_COMMON = {s.name for s in dynamics_params.COMMON_PARAMETERS}
_ZERO_FILLED = ('desired_trajectory.points[0].velocities',
                'desired_trajectory.points[0].accelerations')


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
        self._force_limit = tuple(self.dynamics.force_limit.tolist())
        self._quaternion_tolerance = p['quaternion_tolerance']
        self._wrench_timeout_ns = int(p['wrench_timeout'] * 1e9)
        self._throttle = p['warn_throttle_period']
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._names = list(self.dynamics.actuator_names)
        self._base_frame = self.geometry.base_frame
        self._platform_frame = self.geometry.platform_frame
        depth = p['qos_depth']
        qos = command_qos(depth)
        # Prebuilt outputs of the one-point path (publishing serialises them at once).
        self._state = JointState(name=self._names)
        self._command = Float64MultiArray()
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
        self._peak_forces = None
        self._defaulted = []
        self._last_immediate_ns = None
        self._warnings = ThrottledWarnings(self.get_logger())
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
            self._force_limit = tuple(dynamics.force_limit.tolist())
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
            self._reject('external_wrench.header.frame_id', f'wrench frame {quoted(frame)} is '
                         f'neither "{self._base_frame}" nor "{self._platform_frame}"')
            return
        f, m = msg.wrench.force, msg.wrench.torque
        values = (f.x, f.y, f.z, m.x, m.y, m.z)
        if not all(math.isfinite(v) for v in values):
            self._reject('external_wrench.wrench', f'non-finite wrench {values}')
            self._wrench = None
            return
        self._wrench = (np.array(values), frame == self._platform_frame,
                        self.get_clock().now().nanoseconds, values)

    def _current_wrench(self):
        """Return the wrench message in force, or None (none received, or too old)."""
        if self._wrench is None:
            return None
        age = self.get_clock().now().nanoseconds - self._wrench[2]
        if self._wrench_timeout_ns and age > self._wrench_timeout_ns:
            return None
        return self._wrench

    def _wrenches(self, quaternions):
        wrench = self._current_wrench()
        if wrench is None:
            return None
        values, in_platform, _, _ = wrench
        if not in_platform:
            return np.tile(values, (len(quaternions), 1))
        rotations = quaternion_to_matrix(quaternions)
        return np.concatenate((rotations @ values[:3], rotations @ values[3:]), axis=1)

    def _wrench_one(self, quaternion):
        """Return the wrench in force in B for one unit quaternion, 6 floats, or None."""
        wrench = self._current_wrench()
        if wrench is None:
            return None
        _, in_platform, _, values = wrench
        if not in_platform:
            return values
        r0, r1, r2, r3, r4, r5, r6, r7, r8 = quaternion_to_matrix_tuple(*quaternion)
        fx, fy, fz, mx, my, mz = values
        return (r0 * fx + r1 * fy + r2 * fz, r3 * fx + r4 * fy + r5 * fz,
                r6 * fx + r7 * fy + r8 * fz, r0 * mx + r1 * my + r2 * mz,
                r3 * mx + r4 * my + r5 * mz, r6 * mx + r7 * my + r8 * mz)

    def _on_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        self._received += 1
        frame = msg.header.frame_id
        if frame and frame != self._base_frame:
            self._reject('desired_trajectory.header.frame_id', f'trajectory frame '
                         f'{quoted(frame)} is not the base frame "{self._base_frame}"')
            return
        points = msg.points
        if not points:
            self._reject('desired_trajectory.points', 'the trajectory has no points')
            return
        if len(points) == 1 and self._single_point(msg, points[0]):
            self._accepted += 1
            return
        self._trajectory(msg)

    def _single_point(self, msg, point) -> bool:
        """
        Answer a one-point trajectory on Python floats; False leaves it to the general path.

        Every check of :meth:`_trajectory` is made here too (finite values, a quaternion
        norm within the tolerance, the limits, finite actuator values) and only a point
        that passes them all is answered here, with the same outputs and diagnostics. A
        point that fails one goes to the general path, so that its refusal and the
        diagnostic naming the field are the general path's own.
        """
        values = point_values(point)
        if values is None:
            return False
        isfinite = math.isfinite
        for group in values:
            if group is not None:
                for v in group:
                    if not isfinite(v):
                        return False
        position, (qx, qy, qz, qw), twist, acceleration = values
        norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
        if abs(norm - 1.0) > self._quaternion_tolerance:
            return False
        quaternion = (qx / norm, qy / norm, qz / norm, qw / norm)
        try:
            out = self.dynamics.compute_one(position, quaternion, twist, acceleration,
                                            self._wrench_one(quaternion))
        except DynamicsError:
            return False
        if not out.reachable:
            return False
        positions, rates, accelerations, forces = out[:4]
        for group in (positions, rates, accelerations, forces):
            for v in group:
                if not isfinite(v):
                    return False
        zero_filled = [name for name, missing in zip(_ZERO_FILLED, (twist, acceleration))
                       if missing is None]
        self._defaulted = zero_filled
        state = self._state
        state.header.stamp = msg.header.stamp
        state.position = array('d', positions)
        state.velocity = array('d', rates)
        state.effort = array('d', forces)
        self._forces_pub.publish(state)
        command = self._command
        command.data = array('d', forces)
        self._commands_pub.publish(command)
        self._peak_forces = forces
        for f, limit in zip(forces, self._force_limit):
            if abs(f) > limit:
                t = point.time_from_start
                self._check_limits(np.array([forces]), np.array([t.sec + 1e-9 * t.nanosec]))
                break
        return True

    def _trajectory(self, msg) -> None:
        """Answer a trajectory of any length through arrays (the general path)."""
        # Every value and every result is checked for finiteness here: numpy's overflow
        # warnings for hostile values (1e308) would only be noise on stderr.
        with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
            self._checked_trajectory(msg)

    def _checked_trajectory(self, msg) -> None:
        try:
            arrays = trajectory_arrays(msg.points, 'desired_trajectory.points')
        except MessageError as err:
            self._reject(err.field, err.reason)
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
        self._check_limits(out.forces, times)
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
        self._peak_forces = out.forces

    def _check_limits(self, forces, times) -> None:
        """Diagnose forces (N, k) above the actuator limits at the points' times (N,)."""
        limit = self.dynamics.force_limit
        with np.errstate(invalid='ignore'):
            excess = np.abs(forces) > limit
        if not excess.any():
            return
        self._over_limit += 1
        self._last_excess = {}
        for i in np.flatnonzero(excess.any(axis=0)):
            k = int(np.argmax(np.abs(forces[:, i]) * excess[:, i]))
            self._last_excess[f'force_limit.{self._names[i]}'] = (
                f'{forces[k, i]:.6g} N at t = {times[k]:.6g} s (point {k}), limit '
                f'{limit[i]:.6g} N')
        self._warnings.warning(lambda: 'actuator force limit exceeded: ' + '; '.join(
            f'{k.split(".", 1)[1]}: {v}' for k, v in self._last_excess.items()),
            self._throttle, 'force_limit')
        self._immediate_diagnostics()

    def _reject(self, field: str, reason: str) -> None:
        self._rejected += 1
        self._last_rejection = (field, reason)
        self._warnings.warning(f'{field}: {reason}; nothing published', self._throttle,
                               'rejected')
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
        if self._peak_forces is not None:
            # The peak of the last answered trajectory, worked out only when reported.
            peak = np.abs(np.asarray(self._peak_forces, dtype=float)).reshape(
                -1, len(self._names)).max(axis=0)
            leg = int(np.argmax(peak))
            values.update(last_peak_force_leg=self._names[leg],
                          last_peak_force=float(peak[leg]))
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
