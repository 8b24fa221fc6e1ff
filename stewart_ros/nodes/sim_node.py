# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``sim_node``: simulated actuators that follow the length commands, for closed-loop demos.

Subscribes ``leg_length_commands`` (std_msgs/Float64MultiArray in leg order, as published by
``ik_node``). Each actuator follows its command with a first-order lag, a rate limit and hard
stops at its stroke (:mod:`stewart_ros.core.actuators`), starting at the home pose.
Publishes ``joint_states`` (sensor_msgs/JointState: leg names, measured positions with
optional noise, velocities) every ``1 / sim_rate`` seconds, and its own status on
``/diagnostics``.
"""

import math

from rcl_interfaces.msg import SetParametersResult
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.actuators import ActuatorBank, ActuatorParams
from stewart_ros.nodes import sim_params
from stewart_ros.nodes.common import (command_qos, declare_mechanism, declare_parameters,
                                      DiagnosticsReporter, exit_with, OK, overridable, run,
                                      WARN)
from stewart_ros.nodes.throttle import ThrottledWarnings


def _shown(values, count: int = 8) -> str:
    """Return the first values of a long command for a log line."""
    shown = ', '.join(f'{v:.6g}' for v in list(values[:count]))
    return f'[{shown}{", ..." if len(values) > count else ""}]'


class SimNode(Node):
    """Actuator simulator of a parallel manipulator."""

    def __init__(self, **kwargs):
        super().__init__('sim_node', **kwargs)
        self.mechanism = declare_mechanism(self)
        p = declare_parameters(self, sim_params.PARAMETERS)
        self._params = ActuatorParams(p['sim_time_constant'], p['sim_max_rate'],
                                      p['sim_noise_std'])
        m = self.mechanism
        self.bank = ActuatorBank(m.home_actuators(), m.actuator_min, m.actuator_max,
                                 self._params, seed=p['sim_seed'])
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self._names = list(m.actuator_names)
        self._pub = self.create_publisher(JointState, 'joint_states', command_qos(10),
                                          qos_overriding_options=overridable())
        self.create_subscription(Float64MultiArray, 'leg_length_commands', self._on_command,
                                 command_qos(10), qos_overriding_options=overridable())
        self._diagnostics = DiagnosticsReporter(self, f'{self.get_name()}: actuators',
                                                m.geometry.platform_frame)
        self._rejected = 0
        self._warnings = ThrottledWarnings(self.get_logger())
        self._last_ns = None
        self.create_timer(1.0 / p['sim_rate'], self._step)
        self.create_timer(1.0, self._publish_diagnostics)

    def _on_set_parameters(self, params):
        values = {'sim_time_constant': self._params.time_constant,
                  'sim_max_rate': self._params.max_rate,
                  'sim_noise_std': self._params.noise_std}
        for param in params:
            if param.name in values:
                values[param.name] = param.value
        try:
            self._params = ActuatorParams(values['sim_time_constant'], values['sim_max_rate'],
                                          values['sim_noise_std'])
        except ValueError as err:
            return SetParametersResult(successful=False, reason=str(err))
        self.bank.params = self._params
        return SetParametersResult(successful=True)

    def _on_command(self, msg: Float64MultiArray) -> None:
        data = msg.data
        if len(data) != len(self._names) or not all(math.isfinite(v) for v in data):
            self._rejected += 1
            self._warnings.warning(lambda: f'leg_length_commands: expected '
                                   f'{len(self._names)} finite values, got {len(data)}: '
                                   f'{_shown(data)}; ignored', 1.0)
            return
        self.bank.set_command(list(data))

    def _step(self) -> None:
        now = self.get_clock().now()
        if self._last_ns is not None:
            self.bank.step((now.nanoseconds - self._last_ns) * 1e-9)
        self._last_ns = now.nanoseconds
        position, velocity = self.bank.measure()
        msg = JointState()
        msg.header.stamp = now.to_msg()
        msg.name = self._names
        msg.position = position.tolist()
        msg.velocity = velocity.tolist()
        self._pub.publish(msg)

    def _publish_diagnostics(self) -> None:
        at_stop = [n for n, s in zip(self._names, self.bank.at_stop) if s]
        level = WARN if at_stop or self._rejected else OK
        message = (f'at hard stop: {", ".join(at_stop)}' if at_stop else
                   f'{self._rejected} command(s) rejected' if self._rejected else 'running')
        self._diagnostics.publish(level, message, {
            'positions': self.bank.position.tolist(), 'commands': self.bank.command.tolist(),
            'commands_rejected': self._rejected})


def main(args=None) -> None:
    """Console entry point ``sim_node``."""
    exit_with(run(SimNode, args))


if __name__ == '__main__':
    main()
