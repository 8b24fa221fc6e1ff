# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Parameters of ``marker_node`` beyond the shared mechanism (pure data, no ROS import)."""

from stewart_ros.core.params import DOUBLE, ParamSpec

PARAMETERS = (
    ParamSpec('marker_rate', DOUBLE, 'Largest rate of the markers, Hz (poses arriving faster '
              'are drawn at this rate).', 30.0, low=0.1, high=1000.0),
    ParamSpec('leg_width', DOUBLE, 'Line width of the legs in RViz, m.', 0.01, low=1e-4,
              high=1.0),
)
