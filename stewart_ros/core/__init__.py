# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Numerical core of stewart_ros: pure numpy/scipy, no ROS imports."""
