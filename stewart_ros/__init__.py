# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Kinematics and dynamics of parallel manipulators, with ROS 2 nodes on top.

The numerical core lives in :mod:`stewart_ros.core` and never imports ROS; the nodes in
:mod:`stewart_ros.nodes` convert messages to arrays, call the core and publish.
"""

__version__ = '0.1.0'
