# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Lock-step simulated time: every instant settled before the next; a lost message named."""

import pytest
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import QoSProfile, ReliabilityPolicy
from std_msgs.msg import Int64

from stewart_ros.lockstep import LockstepClock, LockstepError
from stewart_ros.nodes.spin import make_executor, ResilientSpin

SIM_TIME = [Parameter('use_sim_time', value=True)]


class Ticker(Node):
    """Publishes its clock (ns) every 10 ms of simulated time; ``burst`` copies each time."""

    def __init__(self, context, burst=1):
        super().__init__('ticker', context=context, parameter_overrides=SIM_TIME)
        self.pub = self.create_publisher(Int64, 'ticks', 10)
        self.burst = burst
        self.create_timer(0.01, self._tick)

    def _tick(self):
        for _ in range(self.burst):
            self.pub.publish(Int64(data=self.get_clock().now().nanoseconds))


class Echo(Node):
    """Answers every tick with the tick and its own clock."""

    def __init__(self, context, qos=10):
        super().__init__('echo', context=context, parameter_overrides=SIM_TIME)
        self.heard = []
        self.create_subscription(Int64, 'ticks', self._heard, qos)

    def _heard(self, msg):
        self.heard.append((msg.data, self.get_clock().now().nanoseconds))


@pytest.fixture(params=['events', 'single'])
def world(request):
    context = Context()
    rclpy.init(context=context)
    built = []

    def build(burst=1, qos=10):
        nodes = [Ticker(context, burst), Echo(context, qos), Node('driver', context=context)]
        built.extend(nodes)
        spin = ResilientSpin(make_executor(request.param, context), nodes)
        built.append(spin)
        return LockstepClock(spin, nodes[:2], nodes[2], settle_timeout=2.0), nodes
    try:
        yield build
    finally:
        for item in built:
            if isinstance(item, ResilientSpin):
                item.shutdown()
        for item in built:
            if isinstance(item, Node):
                item.destroy_node()
        rclpy.try_shutdown(context=context)


def test_each_tick_is_heard_at_its_instant_before_time_moves_on(world):
    clock, (ticker, echo, _) = world()
    clock.start(1_000_000_000)
    while clock.now_ns < 1_500_000_000:
        clock.advance(clock.next_timer_ns())
    # Every 10 ms from 1 s on, each heard while the echo's clock still read its instant.
    instants = list(range(1_000_000_000, 1_500_000_001, 10_000_000))
    assert echo.heard == [(t, t) for t in instants]


def test_a_lost_message_is_named(world):
    # Five ticks per instant into a best-effort queue of one: four are lost.
    clock, _ = world(burst=5, qos=QoSProfile(depth=1,
                                             reliability=ReliabilityPolicy.BEST_EFFORT))
    with pytest.raises(LockstepError, match='/ticks: 5 published, 1 taken by /echo'):
        clock.start(1_000_000_000)
