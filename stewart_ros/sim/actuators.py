# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Simulated linear actuators: first-order lag, rate limit, hard stops, measurement noise.

Each actuator follows its position command ``u`` with ``tau dl/dt = u - l`` (exact
discretisation), its speed limited to ``max_rate`` and its position held inside its stroke
``[l_min, l_max]`` by hard stops. Measurements add zero-mean Gaussian noise. With ``tau = 0``
an actuator moves to its command as fast as the rate limit allows.
"""

from dataclasses import dataclass
import math

import numpy as np


@dataclass(frozen=True)
class ActuatorParams:
    """
    Parameters shared by all actuators.

    :ivar time_constant: first-order lag tau, s (0: none).
    :ivar max_rate: speed limit, m/s (inf: none).
    :ivar noise_std: standard deviation of the position measurement noise, m.
    """

    time_constant: float = 0.02
    max_rate: float = 0.25
    noise_std: float = 0.0

    def __post_init__(self):
        if not (self.time_constant >= 0.0 and math.isfinite(self.time_constant)):
            raise ValueError(f'time_constant: {self.time_constant!r} s is not >= 0')
        if not self.max_rate > 0.0:
            raise ValueError(f'max_rate: {self.max_rate!r} m/s is not > 0')
        if not (self.noise_std >= 0.0 and math.isfinite(self.noise_std)):
            raise ValueError(f'noise_std: {self.noise_std!r} m is not >= 0')


class ActuatorBank:
    """
    State of n actuators, advanced by :meth:`step`.

    :param initial: initial positions, m.
    :param lower: lower stroke limits, m.
    :param upper: upper stroke limits, m.
    :param params: lag, rate limit and noise.
    :param seed: seed of the measurement noise.
    """

    def __init__(self, initial, lower, upper, params: ActuatorParams, *, seed: int = 0):
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        self.position = np.clip(np.asarray(initial, dtype=float), self.lower, self.upper)
        self.velocity = np.zeros_like(self.position)
        self.command = self.position.copy()
        self.params = params
        self.at_stop = np.zeros(self.position.shape, dtype=bool)
        self.rate_limited = np.zeros(self.position.shape, dtype=bool)
        self._rng = np.random.default_rng(seed)

    def set_command(self, command) -> None:
        """Set the position commands (m); must be finite, one per actuator."""
        command = np.asarray(command, dtype=float)
        if command.shape != self.position.shape or not np.all(np.isfinite(command)):
            raise ValueError(f'expected {self.position.size} finite commands, got {command}')
        self.command = command

    def step(self, dt: float) -> None:
        """
        Advance the actuators by ``dt`` seconds.

        Afterwards ``rate_limited`` tells which actuators the speed limit held back in this
        step, and ``at_stop`` which ones sit at a hard stop.
        """
        if dt <= 0.0:
            return
        tau = self.params.time_constant
        target = self.command if tau == 0.0 else (
            self.command + (self.position - self.command) * math.exp(-dt / tau))
        wanted = target - self.position
        limit = self.params.max_rate * dt
        self.rate_limited = np.abs(wanted) > limit
        move = np.clip(wanted, -limit, limit)
        new = np.clip(self.position + move, self.lower, self.upper)
        self.at_stop = (new <= self.lower) | (new >= self.upper)
        self.velocity = (new - self.position) / dt
        self.position = new

    def measure(self):
        """Return (measured positions with noise, velocities), m and m/s."""
        noise = self.params.noise_std
        if noise == 0.0:
            return self.position.copy(), self.velocity.copy()
        return (self.position + self._rng.normal(0.0, noise, self.position.shape),
                self.velocity.copy())
