# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Resilient spinning: an exception in one callback is logged and the node goes on.

rclpy lets an exception raised in a callback end the process: the single-threaded executor
re-raises it from ``spin_once`` (``handler.result()``), and the events executor logs it as
FATAL with a traceback and rethrows it from ``spin_once`` (leaving the rest of that batch
of messages untaken). One malformed ``SetParameters`` request (a parameter type of 99:
``Parameter.Type(99)`` raises ``ValueError`` in rclpy's parameter service) ends any node.

:class:`ResilientSpin` therefore wraps the callback of every subscription, timer and
service of its nodes before the executor sees them: an exception is caught where it is
raised, logged as an error naming the callback and the cause (the first time a cause is
seen, then at most once per ``throttle`` seconds with the number of repeats; a cause is
the exception type and the place that raised it), and the callback counts as done. A
service answers with its default response; the parameter services answer every parameter
(:mod:`stewart_ros.nodes.parameter_requests`). An exception that still escapes the
executor (raised while taking a message, or by an entity created after the last check) is
caught around ``spin_once`` and logged the same way; the entities a service creates (a
lifecycle transition) are guarded as soon as it returns. The loop calls ``spin_once`` with a
timeout rather than ``spin()``: the events executor's ``spin()`` does not return on
shutdown in this rclpy release.

Shutdown: rclpy's own SIGINT handler shuts the contexts down from a thread of its own,
while a callback may be running and about to publish ("publisher's context is invalid").
The suite's processes install :func:`stop_on_signals` instead (with rclpy's handlers off):
SIGINT and SIGTERM only ask the spin loop to stop between two callbacks, after which the
nodes are destroyed and then the context shut down. A callback that fails while its
context is already shut down (someone else called ``rclpy.shutdown``) ends the spin
quietly: it is the end, not an error.
"""

from contextlib import contextmanager
import functools
import signal
import threading
import time
import traceback

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

from stewart_ros.nodes.parameter_requests import harden_parameter_services

#: Longest text of an exception message in a log line (a message may carry a 1 MB string).
MESSAGE_CHARS = 300


def make_executor(kind: str, context=None):
    """Return an executor: ``events`` (falls back to ``single`` when absent) or ``single``."""
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:
            kind = 'single'
        else:
            return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def _short(text: str) -> str:
    return text if len(text) <= MESSAGE_CHARS else (
        f'{text[:MESSAGE_CHARS]}... ({len(text)} characters)')


def describe_exception(err: BaseException) -> str:
    """Return ``Type: message (at file:line in function)`` of an exception, shortened."""
    frames = traceback.extract_tb(err.__traceback__)
    where = f' (at {frames[-1].filename}:{frames[-1].lineno} in {frames[-1].name})' \
        if frames else ''
    return f'{type(err).__name__}: {_short(str(err))}{where}'


class CallbackErrors:
    """
    Logs exceptions caught in callbacks: once per cause, then throttled per cause.

    :param throttle: smallest interval between two reports of the same cause, s (steady
        clock: the rate of the log does not depend on simulated time).
    """

    def __init__(self, throttle: float = 10.0):
        self.throttle = throttle
        self.count = 0
        self._causes = {}       # cause -> [last report time, repeats since]

    @staticmethod
    def cause(where: str, err: BaseException) -> tuple:
        """Return the key of a cause: the callback, the exception type, where it was raised."""
        frames = traceback.extract_tb(err.__traceback__)
        origin = (frames[-1].filename, frames[-1].lineno) if frames else None
        return where, type(err).__name__, origin

    def report(self, logger, where: str, err: BaseException) -> None:
        """Log ``err`` raised in ``where`` (e.g. ``the callback of service /ik_node/x``)."""
        self.count += 1
        key = self.cause(where, err)
        now = time.monotonic()
        seen = self._causes.get(key)
        if seen is not None and now - seen[0] < self.throttle:
            seen[1] += 1
            return
        again = '' if seen is None else f' ({seen[1] + 1} times since the last report)'
        self._causes[key] = [now, 0]
        try:
            logger.error(f'exception in {where}{again}: {describe_exception(err)}; '
                         'callback skipped, the node goes on')
            logger.debug(''.join(traceback.format_exception(err)))
        except Exception:       # noqa: B902 - a logger that fails must not end the node
            pass


def _entities(node):
    """Yield ``(entity, description, is a service)`` of every callback a node has."""
    for sub in node.subscriptions:
        yield sub, f'the callback of subscription {sub.topic_name}', False
    for timer in node.timers:
        yield timer, f'the callback of a timer of {timer.timer_period_ns * 1e-9:g} s', False
    for service in node.services:
        yield service, f'the callback of service {service.srv_name}', True


def _guarded(callback, node, where, service, errors, stopped, after=None):
    @functools.wraps(callback)          # keeps the signature rclpy inspects
    def guarded(*args):
        try:
            return callback(*args)
        except Exception as err:        # noqa: B902 - the point of the guard
            if not node.context.ok():
                stopped.set()           # a context shut down under a callback: the end
            else:
                errors.report(node.get_logger(), where, err)
            # A service answers with the response it was given (its defaults).
            return args[-1] if service else None
        finally:
            if after is not None:
                after()
    guarded.stewart_guarded = True
    return guarded


class ResilientSpin:
    """
    Spins nodes in one executor so that no callback's exception ends them.

    :param executor: an rclpy executor (events or single-threaded).
    :param nodes: nodes to add; their callbacks are wrapped (:func:`guard`).
    :param throttle: see :class:`CallbackErrors`.
    """

    def __init__(self, executor, nodes=(), *, throttle: float = 10.0):
        self.executor = executor
        self.context = executor.context
        self.errors = CallbackErrors(throttle)
        self.nodes = []
        self._stop = threading.Event()
        self._stopped = threading.Event()       # set by a guard: context shut down
        self.spinning = False
        self._next_check = 0.0
        for node in nodes:
            self.add_node(node)

    def add_node(self, node) -> None:
        """Guard the callbacks of ``node`` and add it to the executor."""
        self.guard(node)
        self.nodes.append(node)
        self.executor.add_node(node)

    def guard(self, node) -> int:
        """Wrap every callback of ``node`` not wrapped yet; return how many were wrapped."""
        harden_parameter_services(node, self.errors)
        wrapped = 0
        for entity, where, service in _entities(node):
            if not getattr(entity.callback, 'stewart_guarded', False):
                # A service may create entities (a lifecycle transition): guarded at once.
                after = functools.partial(self.guard, node) if service else None
                entity.callback = _guarded(entity.callback, node, where, service, self.errors,
                                           self._stopped, after)
                wrapped += 1
        return wrapped

    def request_stop(self) -> None:
        """Make :meth:`spin` return after the callback that runs now (signal-safe)."""
        self._stop.set()

    @property
    def stop_requested(self) -> bool:
        """Whether a stop was requested or a guard saw the context go (flags only)."""
        return self._stop.is_set() or self._stopped.is_set()

    @property
    def stopping(self) -> bool:
        """Whether a stop was requested or the context went away."""
        return self._stop.is_set() or self._stopped.is_set() or not self.context.ok()

    def spin_once(self, timeout_sec: float = 0.1) -> None:
        """Run at most one callback; an exception that escapes the executor is logged."""
        try:
            self.executor.spin_once(timeout_sec=timeout_sec)
        except ExternalShutdownException:
            self._stopped.set()
        except Exception as err:        # noqa: B902 - a node must survive its callbacks
            if not self.context.ok():
                self._stopped.set()
                return
            self.errors.report(rclpy.logging.get_logger('stewart_ros.spin'),
                               'the executor (a callback not guarded yet, or taking a '
                               'message)', err)
            self._recheck()
        now = time.monotonic()
        if now >= self._next_check:     # entities created since (e.g. the /clock one)
            self._next_check = now + 1.0
            self._recheck()

    def _recheck(self) -> None:
        for node in self.nodes:
            self.guard(node)

    def spin(self, *, until=None, duration: float = None, timeout_sec: float = 0.1) -> None:
        """
        Spin until a stop is requested, the context shuts down or ``until()`` is true.

        :param until: optional predicate checked between callbacks.
        :param duration: optional longest time to spin, s (steady clock).
        :param timeout_sec: longest wait for one callback, s (how soon a stop is seen).
        """
        deadline = None if duration is None else time.monotonic() + duration
        self.spinning = True
        try:
            while not self.stopping and not (until is not None and until()):
                if deadline is not None and time.monotonic() >= deadline:
                    return
                self.spin_once(timeout_sec)
        finally:
            self.spinning = False

    def shutdown(self) -> None:
        """Stop the executor and remove the nodes from it (they are not destroyed)."""
        for node in self.nodes:
            self.executor.remove_node(node)
        self.executor.shutdown()


@contextmanager
def stop_on_signals(spin: ResilientSpin, signals=(signal.SIGINT, signal.SIGTERM)):
    """
    Make SIGINT and SIGTERM ask ``spin`` to stop, inside the ``with`` block.

    The handler only sets a flag; the spin loop sees it between two callbacks. Another
    signal while the loop has still not returned (a callback that hangs) raises
    KeyboardInterrupt; once the loop has returned, further signals are ignored while the
    caller tears down. The previous handlers come back on exit. Outside the main thread
    nothing is installed.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    # Flags only: the signal may arrive while the main thread is inside rcl (context.ok()
    # included), and calling into rcl again from the handler aborts the process.
    def handler(signum, frame):
        if not spin.stop_requested:
            spin.request_stop()
        elif spin.spinning:
            raise KeyboardInterrupt

    previous = {s: signal.signal(s, handler) for s in signals}
    try:
        yield
    finally:
        for s, h in previous.items():
            signal.signal(s, h)


def spin_until_stopped(make_nodes, *, executor: str = 'single', context=None) -> None:
    """
    Create nodes, spin them resiliently until SIGINT, SIGTERM or shutdown, then tear down.

    The ``main()`` of every node and ``stewart_bringup`` end here. SIGINT and SIGTERM are
    handled from before the nodes exist until the context is shut down: the executor stops
    between two callbacks, then the nodes are destroyed, then the context shut down, so no
    callback ever runs on a dead context. Call after ``rclpy.init`` with rclpy's signal
    handlers off (``signal_handler_options=SignalHandlerOptions.NO``).

    :param make_nodes: ``() -> list of nodes`` (an exception, e.g. a start-up error,
        propagates after the teardown).
    :param executor: ``events`` or ``single``.
    """
    spin = ResilientSpin(make_executor(executor, context))
    nodes = []
    with stop_on_signals(spin):
        try:
            nodes = make_nodes()
            for node in nodes:
                spin.add_node(node)
            spin.spin()
        finally:
            spin.shutdown()
            for node in nodes:
                node.destroy_node()
            rclpy.try_shutdown(context=context)
