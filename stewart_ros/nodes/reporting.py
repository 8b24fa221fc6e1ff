# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What a node refused and warned about: counted, logged throttled, reported on /diagnostics.

Every node keeps one :class:`Reporter`: its counters (inputs received, accepted,
refused; warnings), the last refusal (field and reason, and details such as the violated
limits), throttled warnings in the log (:class:`~stewart_ros.nodes.throttle.ThrottledWarnings`,
at most one per ``warn_throttle_period`` for each kind, 1 s for a node without that
parameter), an immediate status when a refusal comes (at most every 100 ms of the node
clock, so that a flood of bad inputs is not a flood of statuses) and what happened since
the last report. The node's own ``_publish_diagnostics`` builds its status from these and
the core's results and publishes it with :meth:`Reporter.publish`.
"""

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from stewart_ros.nodes.throttle import ThrottledWarnings

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
STALE = DiagnosticStatus.STALE

#: Smallest interval between two immediate statuses, ns (node clock).
IMMEDIATE_PERIOD_NS = 100_000_000


def _text(value) -> str:
    if isinstance(value, float):
        return f'{value:.6g}'
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_text(v) for v in value) + ']'
    return str(value)


class Reporter:
    """
    The bookkeeping of a node's refusals and warnings, and its ``/diagnostics`` status.

    :param node: the node: its ``mechanism`` (the platform frame is the hardware id), its
        ``params`` snapshot (``warn_throttle_period``, when it has that parameter).
    :param title: what the status is about; the status is named ``'<node name>: <title>'``
        (:attr:`name`).
    :param status: the node's method that builds and publishes its status (called for an
        immediate report); None: no immediate reports.
    :param suffix: appended to each refusal logged (``'; nothing commanded'``).
    :param counters: diagnostic key of each counter reported (``{'received':
        'targets_received', ...}``), in the order of :meth:`counter_values`.
    :ivar received: inputs received (the node counts them).
    :ivar accepted: inputs answered (the node counts them).
    :ivar rejected: inputs refused.
    :ivar warned: warnings about inputs that were used (not refusals).
    :ivar last_rejection: ``(field, reason)`` of the last refusal or warning, or None.
    :ivar details: diagnostic values of the last refusal (``violation.<leg>.<limit>``).
    """

    def __init__(self, node, title: str, *, status=None, suffix: str = '', counters=None):
        self._node = node
        self._counters = dict(counters or {})
        self._status = status
        self._suffix = suffix
        self._log = ThrottledWarnings(node.get_logger())
        self.name = f'{node.get_name()}: {title}'
        self._hardware_id = node.mechanism.geometry.platform_frame
        self._publisher = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.received = self.accepted = self.rejected = self.warned = 0
        self.last_rejection = None
        self.details = {}
        self._reported = (0, 0)
        self._last_immediate_ns = None

    def _period(self) -> float:
        return getattr(self._node.params, 'warn_throttle_period', 1.0)

    def reject(self, field: str, reason: str, *, details=None, key: str = '') -> None:
        """
        Count a refused input, keep it as the last refusal, log it (throttled), report it.

        :param field: what was wrong (``target_pose.pose.orientation``, ``limits``...).
        :param reason: why, a sentence without the field.
        :param details: diagnostic values of this refusal (kept until the next one).
        :param key: the kind of refusal the log throttles separately ('' for all).
        """
        self.rejected += 1
        self.last_rejection = (field, reason)
        self.details = details or {}
        self._log.warning(f'{field}: {reason}{self._suffix}', self._period(), key)
        self.immediate()

    def warn(self, field: str, reason: str, *, key: str = '') -> None:
        """Count a warning about an input that was used, kept and logged like a refusal."""
        self.warned += 1
        self.last_rejection = (field, reason)
        self.details = {}
        self._log.warning(f'{field}: {reason}', self._period(), key)
        self.immediate()

    def log(self, text, *, key: str = '', counted: bool = False) -> None:
        """
        Log a warning (throttled by ``key``), not kept as a refusal.

        :param text: the line, or a callable making it (called only when logged).
        :param counted: count it among the warnings and report it at once.
        """
        self._log.warning(text, self._period(), key)
        if counted:
            self.warned += 1
            self.immediate()

    def immediate(self) -> None:
        """Publish the status now, unless one went out within the last 100 ms."""
        if self._status is None:
            return
        now = self._node.get_clock().now().nanoseconds
        if self._last_immediate_ns is None or \
                now - self._last_immediate_ns > IMMEDIATE_PERIOD_NS:
            self._last_immediate_ns = now
            self._status()

    def since_last_report(self) -> tuple:
        """Return ``(refusals, warnings)`` since the last call (the last report)."""
        rejected, warned = self._reported
        self._reported = (self.rejected, self.warned)
        return self.rejected - rejected, self.warned - warned

    def counter_values(self) -> dict:
        """Return the counters under their diagnostic keys."""
        return {key: getattr(self, counter) for counter, key in self._counters.items()}

    def rejection_values(self) -> dict:
        """Return the diagnostic values of the last refusal (none before the first)."""
        if self.last_rejection is None:
            return {}
        field, reason = self.last_rejection
        return {'last_rejection_field': field, 'last_rejection': reason, **self.details}

    def publish(self, level: int, message: str, values: dict) -> None:
        """
        Publish the node's status; ``values`` become KeyValue pairs (str of each value).

        A managed node's status also carries its lifecycle values
        (:meth:`~stewart_ros.nodes.lifecycle.ManagedNodeMixin.lifecycle_values`), and its
        message starts with the state when the node is not active.
        """
        lifecycle = getattr(self._node, 'lifecycle_values', None)
        if lifecycle is not None:
            values = {**lifecycle(), **values}
            if values['lifecycle_state'] != 'active':
                message = f'{values["lifecycle_state"]}: {message}'
        status = DiagnosticStatus(level=level, name=self.name, message=message,
                                  hardware_id=self._hardware_id,
                                  values=[KeyValue(key=k, value=_text(v))
                                          for k, v in values.items()])
        array = DiagnosticArray(status=[status])
        array.header.stamp = self._node.get_clock().now().to_msg()
        self._publisher.publish(array)
