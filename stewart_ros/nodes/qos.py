# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The QoS profiles of the nodes' topics, and the overrides deployers may set.

Commands and setpoints are reliable keep-last (:func:`command_qos`); measurement streams
take a fresh copy of rclpy's sensor-data profile (:func:`sensor_data_qos`). Data topics
accept ``qos_overrides.<topic>.<publisher|subscription>.<history|depth|reliability>``
(:func:`overridable`, :func:`data_publisher`, :func:`data_subscription`); topics are
relative, ``/diagnostics`` is absolute by ROS convention.
"""

import copy

from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions


def command_qos(depth: int) -> QoSProfile:
    """Reliable keep-last QoS for commands and setpoints."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)


def sensor_data_qos() -> QoSProfile:
    """
    Return a fresh copy of rclpy's sensor-data QoS (best effort, keep last 5).

    rclpy applies ``qos_overrides.*`` parameters in place to the profile object that
    ``create_subscription`` gets; the shared ``qos_profile_sensor_data`` given with
    :func:`overridable` would carry one node's override into every later user of it in
    the process.
    """
    return copy.copy(qos_profile_sensor_data)


def overridable() -> QoSOverridingOptions:
    """Let deployers override history, depth and reliability through parameters."""
    return QoSOverridingOptions.with_default_policies()


def data_publisher(node, msg_type, topic: str, qos: QoSProfile):
    """
    Create a publisher of a data topic whose QoS deployers may override.

    rclpy writes the overrides into the profile it is given, so each entity gets a copy:
    one topic's override must not reach the next entity created with the same profile.
    """
    return node.create_publisher(msg_type, topic, copy.copy(qos),
                                 qos_overriding_options=overridable())


def data_subscription(node, msg_type, topic: str, callback, qos: QoSProfile):
    """Create a subscription of a data topic whose QoS deployers may override (a copy)."""
    return node.create_subscription(msg_type, topic, callback, copy.copy(qos),
                                    qos_overriding_options=overridable())
