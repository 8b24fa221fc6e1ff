# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Parameters of ``dynamics_node`` beyond the shared geometry (pure data, no ROS import)."""

from stewart_ros.core.config import DOUBLE, INTEGER, ParamSpec, STRING
from stewart_ros.core.mass_properties import MASS_PARAMETERS

PARAMETERS = (
    ParamSpec('dynamics_model', STRING, 'Dynamics model: "lagrange" (massive legs, after Geng '
              'et al. 1992) or "energy_balance" (rigid platform on massless rods, after '
              'Alyushin & Elenev 2010; leg masses ignored).', 'lagrange'),
) + MASS_PARAMETERS + (
    ParamSpec('quaternion_tolerance', DOUBLE, 'Largest accepted | |q| - 1 | of a trajectory '
              'orientation; accepted quaternions are normalised.', 1e-3, low=1e-9, high=0.5),
    ParamSpec('wrench_timeout', DOUBLE, 'An external_wrench older than this (s, node clock) '
              'is not applied; 0 applies the last wrench forever.', 0.5, low=0.0,
              high=3600.0),
    ParamSpec('diagnostics_period', DOUBLE, 'Period of the /diagnostics status, s.', 1.0,
              low=0.01, high=3600.0),
    ParamSpec('warn_throttle_period', DOUBLE, 'Smallest interval between two warnings about '
              'rejected trajectories or force limits, s.', 1.0, low=0.0, high=3600.0),
    ParamSpec('qos_depth', INTEGER, 'History depth of the trajectory and command topics.', 10,
              low=1, high=10000, read_only=True),
)
