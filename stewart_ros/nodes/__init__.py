# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 nodes: thin layers that convert messages and call :mod:`stewart_ros.core`."""
