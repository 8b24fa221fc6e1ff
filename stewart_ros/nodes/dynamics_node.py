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
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.dynamics import force_excess, peak_force
from stewart_ros.core.rigid_body import Wrench
from stewart_ros.nodes import dynamics_params
from stewart_ros.nodes.conversions import joint_state, joint_trajectory, MessageError, quoted
from stewart_ros.nodes.dynamics_answers import setpoint_forces, trajectory_forces
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.qos import command_qos, data_publisher, data_subscription
from stewart_ros.nodes.reporting import OK, Reporter, WARN
from stewart_ros.nodes.snapshot import declare_node, values_of
from trajectory_msgs.msg import JointTrajectory, MultiDOFJointTrajectory

#: Counters on /diagnostics; a warning is a trajectory over the force limit.
_COUNTERS = {'received': 'trajectories_received', 'accepted': 'trajectories_accepted',
             'rejected': 'trajectories_rejected', 'warned': 'trajectories_over_force_limit'}


class DynamicsNode(Node):
    """Inverse-dynamics node of a hexapod or a 3-PRS, chosen by ``mechanism``."""

    def __init__(self, **kwargs):
        super().__init__('dynamics_node', **kwargs)
        self.mechanism, self.parameters = declare_node(self, dynamics_params)
        self.geometry = self.mechanism.geometry
        self.dynamics = dynamics_params.make_dynamics(values_of(self.params), self.mechanism)
        self._names = list(self.dynamics.actuator_names)
        self._base_frame = self.geometry.base_frame
        self._wrench = None             # the last external_wrench (a Wrench), and when it came
        self._wrench_ns = 0
        self._peak_forces = None
        self._last_excess = {}
        self._defaulted = []
        self.create_interfaces()

    def apply_parameters(self, old, new) -> None:
        """Rebuild the dynamics model when one of its parameters changed (validated)."""
        model = dynamics_params.model_values
        if model(values_of(new), self.mechanism.name) != model(values_of(old),
                                                               self.mechanism.name):
            self.dynamics = dynamics_params.make_dynamics(values_of(new), self.mechanism)

    def create_interfaces(self) -> None:
        """Create the publishers, subscriptions and timers (all of them: here)."""
        qos = command_qos(self.params.qos_depth)
        # Prebuilt outputs of the one-point path (publishing serialises them at once).
        self._state = JointState(name=self._names)
        self._command = Float64MultiArray()
        self._forces_pub = data_publisher(self, JointState, 'leg_forces', qos)
        self._commands_pub = data_publisher(self, Float64MultiArray, 'leg_force_commands', qos)
        self._trajectory_pub = data_publisher(self, JointTrajectory, 'leg_trajectory', qos)
        data_subscription(self, MultiDOFJointTrajectory, 'desired_trajectory',
                          self._on_trajectory, qos)
        if self.dynamics.accepts_wrench:
            data_subscription(self, WrenchStamped, 'external_wrench', self._on_wrench, qos)
        self.report = Reporter(self, 'inverse dynamics', status=self._publish_diagnostics,
                               suffix='; nothing published', counters=_COUNTERS)
        self.parameters.timer('diagnostics_period', self._publish_diagnostics)

    def _on_wrench(self, msg: WrenchStamped) -> None:
        frame, platform = msg.header.frame_id, self.geometry.platform_frame
        if frame and frame not in (self._base_frame, platform):
            self.report.reject('external_wrench.header.frame_id', f'wrench frame '
                               f'{quoted(frame)} is neither "{self._base_frame}" nor '
                               f'"{platform}"')
            return
        f, m = msg.wrench.force, msg.wrench.torque
        values = (f.x, f.y, f.z, m.x, m.y, m.z)
        if not all(math.isfinite(v) for v in values):
            self._wrench = None
            self.report.reject('external_wrench.wrench', f'non-finite wrench {values}')
            return
        self._wrench = Wrench(values, in_platform=frame == platform)
        self._wrench_ns = self.get_clock().now().nanoseconds

    def _current_wrench(self):
        """Return the external wrench in force (a Wrench), or None (none, or too old)."""
        timeout_ns = int(self.params.wrench_timeout * 1e9)
        if self._wrench is None or (timeout_ns and self.get_clock().now().nanoseconds
                                    - self._wrench_ns > timeout_ns):
            return None
        return self._wrench

    def _on_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        self.report.received += 1
        frame = msg.header.frame_id
        if frame and frame != self._base_frame:
            self.report.reject('desired_trajectory.header.frame_id', f'trajectory frame '
                               f'{quoted(frame)} is not the base frame "{self._base_frame}"')
            return
        if not msg.points:
            self.report.reject('desired_trajectory.points', 'the trajectory has no points')
            return
        # Every value and every result is checked for finiteness (on both paths): numpy's
        # overflow warnings for hostile values (1e308) would only be noise on stderr.
        with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
            if len(msg.points) == 1 and self._single_point(msg, msg.points[0]):
                self.report.accepted += 1
                return
            self._trajectory(msg)

    def _single_point(self, msg, point) -> bool:
        """Answer a one-point trajectory on Python floats; False leaves it to the general path."""
        answer = setpoint_forces(point, self.dynamics, self._current_wrench(),
                                 norm_tolerance=self.params.quaternion_tolerance)
        if answer is None:
            return False
        out = answer.forces
        self._defaulted = answer.zero_filled
        state = self._state
        state.header.stamp = msg.header.stamp
        state.position = array('d', out.positions)
        state.velocity = array('d', out.rates)
        state.effort = array('d', out.forces)
        self._forces_pub.publish(state)
        self._command.data = array('d', out.forces)
        self._commands_pub.publish(self._command)
        self._peak_forces = forces = out.forces
        for f, limit in zip(forces, self.dynamics.force_limit.tolist()):
            if abs(f) > limit:
                self._check_limits(np.array([forces]), np.array(answer.times))
                break
        return True

    def _trajectory(self, msg) -> None:
        """Answer a trajectory of any length through arrays (the general path)."""
        try:
            out, times, self._defaulted = trajectory_forces(
                msg, self.dynamics, self._current_wrench(),
                norm_tolerance=self.params.quaternion_tolerance)
        except MessageError as err:
            self.report.reject(err.field, err.reason)
            return
        self._forces_pub.publish(joint_state(msg.header.stamp, self._names, out.positions[0],
                                             out.rates[0], out.forces[0]))
        self._commands_pub.publish(Float64MultiArray(data=out.forces[0].tolist()))
        if len(msg.points) > 1:
            self._trajectory_pub.publish(joint_trajectory(msg, self._names, out,
                                                          self._base_frame))
        self._peak_forces = out.forces
        self._check_limits(out.forces, times)
        self.report.accepted += 1

    def _check_limits(self, forces, times) -> None:
        """Diagnose forces (N, k) above the actuator limits at the points' times (N,)."""
        limit = self.dynamics.force_limit
        excess = force_excess(forces, limit)
        if not excess:
            return
        self._last_excess = {
            f'force_limit.{self._names[i]}': f'{forces[k, i]:.6g} N at t = {times[k]:.6g} s '
            f'(point {k}), limit {limit[i]:.6g} N' for i, k in excess.items()}
        self.report.log(lambda: 'actuator force limit exceeded: ' + '; '.join(
            f'{k.split(".", 1)[1]}: {v}' for k, v in self._last_excess.items()),
            key='force_limit', counted=True)

    def _publish_diagnostics(self) -> None:
        report = self.report
        values = {'dynamics_model': self.dynamics.model, **report.counter_values()}
        if self._peak_forces is not None:
            # The peak of the last answered trajectory, worked out only when reported.
            leg, peak = peak_force(np.reshape(self._peak_forces, (-1, len(self._names))))
            values.update(last_peak_force_leg=self._names[leg], last_peak_force=peak)
        values.update(report.rejection_values())
        values.update(self._last_excess)
        if self._defaulted:
            values['last_zero_filled'] = ', '.join(self._defaulted)
        rejected, over = report.since_last_report()
        if rejected or over:
            parts = [f'{rejected} trajectory(ies) rejected'] if rejected else []
            parts += [f'{over} over the force limit'] if over else []
            level, message = WARN, ', '.join(parts) + ' since the last report'
        else:
            level = OK
            message = 'computing actuator forces' if report.accepted else \
                'waiting for desired_trajectory'
        report.publish(level, message, values)


def main(args=None) -> None:
    """Console entry point ``dynamics_node``."""
    exit_with(run(DynamicsNode, args))


if __name__ == '__main__':
    main()
