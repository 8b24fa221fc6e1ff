# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Lock-step simulated time for nodes in one process: results that do not drift with load.

Every node runs with ``use_sim_time``; a driver publishes ``/clock``. :class:`LockstepClock`
moves the clock to the next moment something is due (a timer of one of the nodes, or an
input the caller schedules) and then spins until that moment is fully processed: every
message the nodes published has been taken by every subscription of the nodes on its
topic (:class:`MessageLedger`), and no timer is due any more. Only then does time move on.
Each run of the same nodes from the same inputs sees the same messages in the same
simulated instants, on an idle machine as on a loaded one; only the wall time it takes
changes.

Within one instant the executor may run the callbacks in any order, so whoever schedules
inputs publishes each one after the previous has been settled when their order matters.
"""

import collections
import functools
import time

from rclpy.time import Time
from rosgraph_msgs.msg import Clock


class LockstepError(RuntimeError):
    """The nodes did not settle an instant (a message lost, a node stuck): says which."""


class LockstepStopped(LockstepError):
    """The spin was asked to stop (SIGINT, SIGTERM) while an instant was being settled."""


class MessageLedger:
    """
    Counts what the nodes publish per topic and what each of their subscriptions takes.

    The publishers' ``publish`` and the subscriptions' callbacks are wrapped once, at
    construction; entities created later are not counted.
    """

    def __init__(self, nodes):
        self.published = collections.Counter()
        self._subscriptions = []        # [topic, node name, [taken]]
        for node in nodes:
            for pub in node.publishers:
                self._count_publisher(pub)
            for sub in node.subscriptions:
                self._count_subscription(node, sub)

    def _count_publisher(self, pub):
        topic, publish, published = pub.topic_name, pub.publish, self.published

        def counted(msg):
            published[topic] += 1
            publish(msg)
        pub.publish = counted

    def _count_subscription(self, node, sub):
        taken = [0]
        callback = sub.callback

        @functools.wraps(callback)              # rclpy inspects the signature
        def counted(*args):
            taken[0] += 1
            return callback(*args)
        sub.callback = counted
        self._subscriptions.append((sub.topic_name, node.get_fully_qualified_name(), taken))

    def reset(self) -> None:
        """Start counting from zero (after discovery, before the first instant)."""
        self.published.clear()
        for _, _, taken in self._subscriptions:
            taken[0] = 0

    def pending(self) -> list:
        """Return ``(topic, node, published, taken)`` of every subscription still behind."""
        return [(topic, node, self.published[topic], taken[0])
                for topic, node, taken in self._subscriptions
                if taken[0] < self.published[topic]]

    def matched(self, nodes) -> bool:
        """Tell whether every publisher of the nodes sees every subscription of its topic."""
        wanted = collections.Counter(topic for topic, _, _ in self._subscriptions)
        return all(pub.get_subscription_count() >= wanted[pub.topic_name]
                   for node in nodes for pub in node.publishers)


class LockstepClock:
    """
    Drives ``/clock`` for nodes spun by a :class:`~stewart_ros.nodes.spin.ResilientSpin`.

    :param spin: the resilient spin of the nodes and of ``driver``.
    :param nodes: the nodes on simulated time (``use_sim_time`` true).
    :param driver: a node of the same context that publishes ``/clock``.
    :param settle_timeout: longest wall time to settle one instant, s.
    """

    def __init__(self, spin, nodes, driver, *, settle_timeout: float = 10.0):
        self.spin = spin
        self.nodes = list(nodes)
        self.settle_timeout = settle_timeout
        self._clock = driver.create_publisher(Clock, '/clock', 10)
        self.ledger = MessageLedger(self.nodes + [driver])
        self._all = self.nodes + [driver]
        self.now_ns = None

    def start(self, t0_ns: int, *, timeout: float = 30.0) -> None:
        """Wait for discovery within the process, then set the clock to ``t0_ns``."""
        deadline = time.monotonic() + timeout
        self.spin.spin(until=lambda: self.ledger.matched(self._all), duration=timeout,
                       timeout_sec=0.01)
        if time.monotonic() > deadline:
            raise LockstepError('the nodes did not discover each other within '
                                f'{timeout:g} s')
        self.ledger.reset()
        self.advance(t0_ns)

    def next_timer_ns(self):
        """Return the simulated time of the next timer of the nodes (None: no timer)."""
        waits = [t.time_until_next_call() for node in self.nodes for t in node.timers
                 if not t.is_canceled()]
        waits = [w for w in waits if w is not None]
        return None if not waits else self.now_ns + max(0, min(waits))

    def advance(self, t_ns: int) -> None:
        """Publish ``/clock`` = ``t_ns`` and settle that instant."""
        if self.now_ns is not None and t_ns < self.now_ns:
            raise ValueError(f'time goes back: {t_ns} ns < {self.now_ns} ns')
        self.now_ns = int(t_ns)
        self._clock.publish(Clock(clock=Time(nanoseconds=self.now_ns).to_msg()))
        self.settle()

    def _due(self) -> bool:
        return any(w is not None and w <= 0 for node in self.nodes for t in node.timers
                   if not t.is_canceled() for w in (t.time_until_next_call(),))

    def settled(self) -> bool:
        """Tell whether every message was taken and no timer is due."""
        return not self.ledger.pending() and not self._due()

    def settle(self) -> None:
        """
        Spin until the current instant is processed.

        :raises LockstepError: naming what is still pending after ``settle_timeout``.
        """
        self.spin.spin(until=self.settled, duration=self.settle_timeout, timeout_sec=0.05)
        if not self.settled():
            if self.spin.stopping:
                raise LockstepStopped(f'stopped at {self.now_ns * 1e-9:.9f} s')
            pending = '; '.join(f'{topic}: {published} published, {taken} taken by {node}'
                                for topic, node, published, taken in self.ledger.pending())
            raise LockstepError(f'instant {self.now_ns * 1e-9:.9f} s not settled within '
                                f'{self.settle_timeout:g} s: {pending or "a timer is due"}')
