# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
In-process ROS test harness: a private context, one executor, a probe node.

Usage::

    with RosHarness() as ros:
        node = ros.add(IKNode, params_file)
        probe = ros.probe
        pub = probe.create_publisher(PoseStamped, 'target_pose', 10)
        inbox = ros.collect(JointState, 'leg_lengths')
        pub.publish(msg)
        assert ros.wait_for(lambda: inbox)
"""

import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from stewart_ros.core.params import load_params_file
from stewart_ros.parameters import parameter_overrides


def overrides(params_file, **extra):
    """Parameter overrides from a params file (``/**`` section) plus keyword values."""
    params = dict(load_params_file(params_file)) if params_file else {}
    params.update(extra)
    return parameter_overrides(params)


class RosHarness:
    """A private rclpy context with a SingleThreadedExecutor and a probe node."""

    def __init__(self):
        self.context = Context()
        self.nodes = []

    def __enter__(self):
        rclpy.init(context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.probe = rclpy.create_node('probe', context=self.context)
        self.executor.add_node(self.probe)
        return self

    def __exit__(self, *exc):
        for node in self.nodes + [self.probe]:
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        rclpy.shutdown(context=self.context)
        return False

    def add(self, node_class, params_file=None, *, namespace=None, **extra):
        """Create a node of ``node_class`` in this context with the given parameters."""
        node = node_class(context=self.context, namespace=namespace,
                          parameter_overrides=overrides(params_file, **extra))
        self.executor.add_node(node)
        self.nodes.append(node)
        return node

    def collect(self, msg_type, topic, qos=10):
        """Subscribe the probe to ``topic``; returns the list messages are appended to."""
        inbox = []
        self.probe.create_subscription(msg_type, topic, inbox.append, qos)
        return inbox

    def wait_for(self, predicate, timeout=5.0) -> bool:
        """Spin until ``predicate()`` is true or ``timeout`` seconds pass."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return bool(predicate())

    def spin_for(self, seconds: float) -> None:
        """Spin for a fixed time (to show that something does *not* arrive)."""
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def wait_for_subscribers(self, publisher, count=1, timeout=5.0) -> bool:
        """Spin until ``publisher`` sees ``count`` subscriptions (discovery is done)."""
        return self.wait_for(lambda: publisher.get_subscription_count() >= count, timeout)
