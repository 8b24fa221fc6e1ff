# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Input-to-output latency of a node, next to a bare relay measured in the same run.

The relay subscribes the same input type and publishes the same output type with the
stamp copied and no math, on the same executor, so the ratio isolates the node's own
work. Messages go one at a time (publish, wait for the answer), so the figure is latency,
not queueing.
"""

import statistics
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.node import Node

from stewart_ros.benchmarks.timing import Row
from stewart_ros.nodes.spin import make_executor


#: Time between the stamps of consecutive inputs, ns.
STAMP_STEP_NS = 1_000_000
#: Longest time an input's stamp runs ahead of the wall clock when it is published, ns.
LEAD_NS = 50_000_000


class Relay(Node):
    """Subscribes ``relay_in`` and republishes a prepared output message on ``relay_out``."""

    def __init__(self, in_type, out_type, make_output, depth: int = 10, **kwargs):
        super().__init__('relay', **kwargs)
        self._make_output = make_output
        self._pub = self.create_publisher(out_type, 'relay_out', depth)
        self.create_subscription(in_type, 'relay_in', self._on_input, depth)

    def _on_input(self, msg) -> None:
        out = self._make_output()
        out.header.stamp = msg.header.stamp
        self._pub.publish(out)


def _measure(executor, probe, in_type, in_topic, out_type, out_topic, make_input, count,
             first: int = 0):
    pub = probe.create_publisher(in_type, in_topic, 10)
    arrivals = {}

    def key(stamp):
        return stamp.sec * 1_000_000_000 + stamp.nanosec

    probe.create_subscription(
        out_type, out_topic,
        lambda m: arrivals.setdefault(key(m.header.stamp), time.perf_counter()), 10)
    deadline = time.monotonic() + 5.0
    while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.01)
    latencies = []
    # Stamps 1 ms apart identify the answers and look like a 1 kHz stream of measurements
    # taken now: they start at the wall clock and are published no more than LEAD_NS ahead
    # of it, as a real stream's are (fk_node refuses stamps far from their arrival).
    start = time.time_ns()
    for k in range(count + 20):
        msg = make_input(first + k)
        ns = start + k * STAMP_STEP_NS
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(ns, 1_000_000_000)
        ahead = (ns - LEAD_NS - time.time_ns()) * 1e-9
        if ahead > 0:
            time.sleep(ahead)
        t0 = time.perf_counter()
        pub.publish(msg)
        limit = time.monotonic() + 1.0
        while ns not in arrivals and time.monotonic() < limit:
            executor.spin_once(timeout_sec=0.001)
        if ns in arrivals and k >= 20:           # the first 20 warm up
            latencies.append(arrivals[ns] - t0)
    return np.array(latencies)


def node_latency(node_factory, in_type, in_topic, out_type, out_topic, make_input,
                 make_relay_output, *, count: int = 1000, executor: str = 'single'):
    """
    Latency of a node and of the relay, in seconds.

    :param node_factory: ``node_factory(context) -> Node`` building the node under test.
    :param make_input: ``make_input(k) -> msg``, the k-th of a stream of valid inputs
        ``STAMP_STEP_NS`` apart, for k up to ``count + 80``; its stamp is overwritten.
    :param make_relay_output: returns the relay's output message (same type as the node's).
    :param executor: ``single`` (SingleThreadedExecutor) or ``events`` (EventsExecutor).
    :returns: ``(node_latencies, relay_latencies)`` as arrays (lost messages left out).
    """
    context = Context()
    rclpy.init(context=context)
    executor = make_executor(executor, context)
    probe = rclpy.create_node('latency_probe', context=context)
    node = node_factory(context)
    relay = Relay(in_type, out_type, make_relay_output, context=context)
    for n in (probe, node, relay):
        executor.add_node(n)
    try:
        # Interleave the two measurements so machine noise hits both alike.
        # The node's inputs go on where the last run stopped (a jump back to the first
        # input would be a step of the whole motion, which fk_node rightly refuses).
        node_runs, relay_runs = [], []
        for run in range(4):
            node_runs.append(_measure(executor, probe, in_type, in_topic, out_type, out_topic,
                                      make_input, count // 4, first=run * (count // 4 + 20)))
            relay_runs.append(_measure(executor, probe, in_type, 'relay_in', out_type,
                                       'relay_out', make_input, count // 4))
        return np.concatenate(node_runs), np.concatenate(relay_runs)
    finally:
        for n in (probe, node, relay):
            executor.remove_node(n)
            n.destroy_node()
        executor.shutdown()
        rclpy.shutdown(context=context)


def latency_rows(name, node_lat, relay_lat, *, target_ratio=None):
    """Median and p99 rows (µs) of a node next to the relay."""
    med, relay_med = statistics.median(node_lat) * 1e6, statistics.median(relay_lat) * 1e6
    p99, relay_p99 = np.percentile(node_lat, 99) * 1e6, np.percentile(relay_lat, 99) * 1e6
    return [Row(f'{name} latency median', med, 'us', None if target_ratio is None
                else target_ratio * relay_med, 'relay', relay_med),
            Row(f'{name} latency p99', float(p99), 'us', None, 'relay', float(relay_p99))]
