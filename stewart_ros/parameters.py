# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Conversion of a flat parameter dict (a params file) into rclpy parameter overrides."""

from rclpy.parameter import Parameter


def parameter_overrides(params: dict) -> list:
    """Return ``Parameter`` objects for ``Node(parameter_overrides=...)``."""
    return [Parameter(name, value=value) for name, value in params.items()]
