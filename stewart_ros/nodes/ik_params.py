# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Parameters of ``ik_node`` beyond the shared geometry (pure data, no ROS import)."""

from stewart_ros.core.params import DOUBLE, INTEGER, ParamSpec

PARAMETERS = (
    ParamSpec('quaternion_tolerance', DOUBLE, 'Largest accepted | |q| - 1 | of a target '
              'orientation; accepted quaternions are normalised.', 1e-3, low=1e-9, high=0.5),
    ParamSpec('twist_timeout', DOUBLE, 'A target_twist older than this (s, node clock) is '
              'not used for leg rates.', 0.1, low=0.0, high=3600.0),
    ParamSpec('diagnostics_period', DOUBLE, 'Period of the /diagnostics status, s.', 1.0,
              low=0.01, high=3600.0),
    ParamSpec('warn_throttle_period', DOUBLE, 'Smallest interval between two warnings about '
              'rejected targets, s.', 1.0, low=0.0, high=3600.0),
    ParamSpec('qos_depth', INTEGER, 'History depth of the command and setpoint topics.', 10,
              low=1, high=10000, read_only=True),
)
