# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``sim_node``: simulated actuators that follow the length commands, for closed-loop demos.

Subscribes ``leg_length_commands`` (std_msgs/Float64MultiArray in leg order, as published by
``ik_node``). Each actuator follows its command with a first-order lag, a rate limit and hard
stops at its stroke (:mod:`stewart_ros.sim.actuators`), starting at the home pose.
Publishes ``joint_states`` (sensor_msgs/JointState: leg names, measured positions with
optional noise, velocities) every ``1 / sim_rate`` seconds, and its own status on
``/diagnostics`` every second: WARN when an actuator ran at its rate limit or sat at a hard
stop since the last report (with the steps of each), and the counts since the start
(``steps``, ``rate_limited_steps``, ``hard_stop_steps``, also kept as attributes).
"""

import math

import numpy as np
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.nodes import sim_params
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.qos import command_qos, data_publisher, data_subscription
from stewart_ros.nodes.reporting import OK, Reporter, WARN
from stewart_ros.nodes.snapshot import declare_node
from stewart_ros.sim.actuators import ActuatorBank, ActuatorParams


def _actuator_params(params) -> ActuatorParams:
    """Return the actuators' lag, rate limit and noise of a parameter snapshot."""
    return ActuatorParams(params.sim_time_constant, params.sim_max_rate, params.sim_noise_std)


def _shown(values, count: int = 8) -> str:
    """Return the first values of a long command for a log line."""
    shown = ', '.join(f'{v:.6g}' for v in list(values[:count]))
    return f'[{shown}{", ..." if len(values) > count else ""}]'


class SimNode(Node):
    """Actuator simulator of a parallel manipulator."""

    def __init__(self, **kwargs):
        super().__init__('sim_node', **kwargs)
        self.mechanism, self.parameters = declare_node(self, sim_params)
        m, p = self.mechanism, self.params
        self.bank = ActuatorBank(m.home_actuators(), m.actuator_min, m.actuator_max,
                                 _actuator_params(p), seed=p.sim_seed)
        self._names = list(m.actuator_names)
        self._last_ns = None
        n = len(self._names)
        #: Simulation steps so far, and per actuator those at the rate limit and at a stop.
        self.steps = 0
        self.rate_limited_steps = np.zeros(n, dtype=int)
        self.hard_stop_steps = np.zeros(n, dtype=int)
        self._reported = (self.rate_limited_steps.copy(), self.hard_stop_steps.copy())
        self.create_interfaces()

    def create_interfaces(self) -> None:
        """Create the publisher, subscription and timers (all of them: here)."""
        self._pub = data_publisher(self, JointState, 'joint_states', command_qos(10))
        data_subscription(self, Float64MultiArray, 'leg_length_commands', self._on_command,
                          command_qos(10))
        self.report = Reporter(self, 'actuators')
        self.diagnostics_name = self.report.name
        self.create_timer(1.0 / self.params.sim_rate, self._step)
        self.create_timer(1.0, self._publish_diagnostics)

    def apply_parameters(self, old, new) -> None:
        """Give the actuators the new lag, rate limit and noise (validated)."""
        self.bank.params = _actuator_params(new)

    def _on_command(self, msg: Float64MultiArray) -> None:
        data = msg.data
        if len(data) != len(self._names) or not all(math.isfinite(v) for v in data):
            self.report.reject('leg_length_commands', f'expected {len(self._names)} finite '
                               f'values, got {len(data)}: {_shown(data)}; ignored')
            return
        self.bank.set_command(list(data))

    def _step(self) -> None:
        now = self.get_clock().now()
        if self._last_ns is not None:
            dt = (now.nanoseconds - self._last_ns) * 1e-9
            self.bank.step(dt)
            if dt > 0.0:
                self.steps += 1
                self.rate_limited_steps += self.bank.rate_limited
                self.hard_stop_steps += self.bank.at_stop
        self._last_ns = now.nanoseconds
        position, velocity = self.bank.measure()
        msg = JointState()
        msg.header.stamp = now.to_msg()
        msg.name = self._names
        msg.position = position.tolist()
        msg.velocity = velocity.tolist()
        self._pub.publish(msg)

    def _publish_diagnostics(self) -> None:
        rate = self.rate_limited_steps - self._reported[0]
        stop = self.hard_stop_steps - self._reported[1]
        self._reported = (self.rate_limited_steps.copy(), self.hard_stop_steps.copy())
        at_stop = [n for n, s in zip(self._names, self.bank.at_stop) if s]
        parts = []
        if rate.any():
            parts.append('rate limit: ' + ', '.join(
                f'{n} ({k} steps)' for n, k in zip(self._names, rate.tolist()) if k))
        if stop.any() or at_stop:
            parts.append('at hard stop: ' + ', '.join(
                f'{n} ({k} steps)' for n, k in zip(self._names, stop.tolist()) if k or n in
                at_stop))
        if self.report.rejected:
            parts.append(f'{self.report.rejected} command(s) rejected')
        self.report.publish(WARN if parts else OK, '; '.join(parts) or 'running', {
            'positions': self.bank.position.tolist(), 'commands': self.bank.command.tolist(),
            'commands_rejected': self.report.rejected, 'steps': self.steps,
            'rate_limited_steps': self.rate_limited_steps.tolist(),
            'hard_stop_steps': self.hard_stop_steps.tolist()})


def main(args=None) -> None:
    """Console entry point ``sim_node``."""
    exit_with(run(SimNode, args))


if __name__ == '__main__':
    main()
