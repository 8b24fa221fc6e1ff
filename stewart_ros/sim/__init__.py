# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Simulation for demos and tests: simulated actuators and demo motions (no ROS)."""
