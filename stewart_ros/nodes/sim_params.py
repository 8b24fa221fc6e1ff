# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Parameters of ``sim_node`` beyond the shared mechanism (pure data, no ROS import)."""

from stewart_ros.core.params import DOUBLE, INTEGER, ParamSpec

PARAMETERS = (
    ParamSpec('sim_rate', DOUBLE, 'Rate of the simulation step and of joint_states, Hz.',
              200.0, low=1.0, high=10000.0, read_only=True),
    ParamSpec('sim_time_constant', DOUBLE, 'First-order lag of each actuator, s (0: none).',
              0.02, low=0.0, high=100.0),
    ParamSpec('sim_max_rate', DOUBLE, 'Speed limit of each actuator, m/s.', 0.25, low=1e-9,
              high=1e3),
    ParamSpec('sim_noise_std', DOUBLE, 'Standard deviation of the measured positions, m.', 0.0,
              low=0.0, high=1.0),
    ParamSpec('sim_seed', INTEGER, 'Seed of the measurement noise.', 0, low=0,
              high=2 ** 31 - 1, read_only=True),
)
