# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The resilient spin: callbacks that raise are logged once per cause, the node goes on."""

import os
import signal
import threading
import time

import pytest
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from std_msgs.msg import String
from std_srvs.srv import Trigger

from stewart_ros.nodes.spin import (CallbackErrors, describe_exception, make_executor,
                                    ResilientSpin, stop_on_signals)

EXECUTORS = ['events', 'single']


class FakeLogger:
    """Collects the lines logged through it."""

    def __init__(self):
        self.errors, self.debug_lines = [], []

    def error(self, text):
        self.errors.append(text)

    def debug(self, text):
        self.debug_lines.append(text)


def _raise(kind, text):
    raise kind(text)


def _caught(kind, text):
    try:
        _raise(kind, text)
    except Exception as err:      # noqa: B902
        return err


def test_one_report_per_cause_then_throttled_with_the_count():
    errors, logger = CallbackErrors(throttle=0.2), FakeLogger()
    for k in range(50):
        errors.report(logger, 'subscription /a', _caught(ValueError, f'bad value {k}'))
    errors.report(logger, 'subscription /a', _caught(KeyError, 'k'))        # another type
    errors.report(logger, 'a timer', _caught(ValueError, 'bad value'))      # another callback
    assert errors.count == 52
    assert len(logger.errors) == 3
    assert 'subscription /a' in logger.errors[0] and 'ValueError: bad value 0' in logger.errors[0]
    assert 'in _raise' in logger.errors[0] and 'the node goes on' in logger.errors[0]
    time.sleep(0.25)
    errors.report(logger, 'subscription /a', _caught(ValueError, 'bad value 50'))
    assert len(logger.errors) == 4 and '(50 times since the last report)' in logger.errors[3]
    assert all('Traceback' in line for line in logger.debug_lines)


def test_a_huge_exception_message_is_shortened():
    text = describe_exception(_caught(ValueError, 'x' * 1_000_000))
    assert len(text) < 1000 and '1000000 characters' in text


class Victim(Node):
    """A node whose subscription, timer and service raise on demand."""

    def __init__(self, context):
        super().__init__('victim', context=context)
        self.good = []
        self.ticks = 0
        self.raise_on_tick = None
        self.create_subscription(String, 'input', self._on_input, 10)
        self.create_service(Trigger, 'poke', self._on_poke)
        self.timer = self.create_timer(0.01, self._on_timer)

    def _on_input(self, msg):
        if msg.data == 'bad':
            raise ValueError('a bad message')
        self.good.append(msg.data)

    def _on_timer(self):
        self.ticks += 1
        if self.ticks == self.raise_on_tick:
            raise ZeroDivisionError(f'tick {self.ticks}')

    def _on_poke(self, request, response):
        raise RuntimeError('poked')


@pytest.fixture(params=EXECUTORS)
def world(request):
    context = Context()
    rclpy.init(context=context)
    victim, probe = Victim(context), Node('probe', context=context)
    spin = ResilientSpin(make_executor(request.param, context), [victim, probe])
    try:
        yield spin, victim, probe
    finally:
        spin.shutdown()
        for node in (victim, probe):
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_callbacks_that_raise_are_survived(world):
    spin, victim, probe = world
    victim.raise_on_tick = victim.ticks + 2
    pub = probe.create_publisher(String, 'input', 10)
    spin.spin(until=lambda: pub.get_subscription_count() > 0, duration=5.0)
    for data in ('bad', 'one', 'bad', 'two'):
        pub.publish(String(data=data))
    spin.spin(until=lambda: len(victim.good) == 2 and victim.ticks > 3, duration=5.0)
    assert victim.good == ['one', 'two'] and victim.ticks > 3
    client = probe.create_client(Trigger, 'poke')
    future = client.call_async(Trigger.Request())
    spin.spin(until=future.done, duration=5.0)
    assert future.done() and future.result().success is False    # the default response
    assert spin.errors.count == 4 and not spin.stopping
    pub.publish(String(data='three'))
    spin.spin(until=lambda: len(victim.good) == 3, duration=5.0)
    assert victim.good[-1] == 'three'


def test_an_exception_that_escapes_the_executor_is_caught_and_the_entity_guarded(world):
    spin, victim, probe = world
    late = []

    def on_late(msg):
        late.append(msg.data)
        raise ValueError('created after the guard')
    victim.create_subscription(String, 'late', on_late, 10)     # not guarded yet
    pub = probe.create_publisher(String, 'late', 10)
    spin.spin(until=lambda: pub.get_subscription_count() > 0, duration=5.0)
    pub.publish(String(data='a'))
    spin.spin(until=lambda: late, duration=5.0)
    spin.spin(duration=0.05)
    assert late == ['a'] and spin.errors.count == 1 and not spin.stopping
    assert spin.guard(victim) == 0          # guarded by now
    pub.publish(String(data='b'))
    spin.spin(until=lambda: len(late) == 2, duration=5.0)
    assert late == ['a', 'b'] and spin.errors.count == 2


def test_a_context_shut_down_under_a_callback_ends_the_spin_quietly(world):
    spin, victim, probe = world
    out = victim.create_publisher(String, 'output', 10)

    def shut_down_then_publish(msg):
        rclpy.shutdown(context=victim.context)
        out.publish(msg)            # raises: the publisher's context is invalid
    victim.create_subscription(String, 'stop', shut_down_then_publish, 10)
    spin.guard(victim)
    pub = probe.create_publisher(String, 'stop', 10)
    spin.spin(until=lambda: pub.get_subscription_count() > 0, duration=5.0)
    pub.publish(String(data='x'))
    spin.spin(duration=5.0)
    assert spin.stopping and spin.errors.count == 0


@pytest.mark.parametrize('signum', [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_spin_between_callbacks(world, signum):
    spin, victim, probe = world
    before = signal.getsignal(signum)
    with stop_on_signals(spin):
        victim.create_timer(0.05, lambda: os.kill(os.getpid(), signum))
        spin.guard(victim)
        t0 = time.monotonic()
        spin.spin(duration=5.0)
        assert time.monotonic() - t0 < 2.0
    assert spin.stopping and spin.errors.count == 0
    assert signal.getsignal(signum) is before


class _ContextThatMustNotBeCalled:
    """A context whose ``ok()`` fails the test: what rcl does when re-entered from a signal."""

    def ok(self):
        raise AssertionError('the signal handler called into rcl')


class _SpinInsideRcl(ResilientSpin):
    """A spin whose context stands for rcl in the middle of a call on the main thread."""

    def __init__(self):
        self._stop, self._stopped = threading.Event(), threading.Event()
        self.spinning = True
        self.context = _ContextThatMustNotBeCalled()


def test_the_signal_handler_sets_flags_only_and_a_second_signal_interrupts():
    spin = _SpinInsideRcl()
    with stop_on_signals(spin):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.01)
        assert spin.stop_requested
        with pytest.raises(KeyboardInterrupt):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)
