# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ROS 2 nodes of the suite, and the pieces they share.

A node converts messages to the core's arrays, makes one core call and publishes; what is
not that is shared:

* :mod:`.declare` and :mod:`.snapshot`: the parameters. ``declare_node(node,
  <x>_params)`` runs the start-up gate (:mod:`.gate`, as ``stewart check-config``),
  declares the mechanism's and the node's parameters from their ParamSpecs and keeps
  ``node.params`` a typed, frozen snapshot of them: validated with the start-up checks in
  the on-set callback, swapped in by the post-set callback, which also re-times the
  timers made with ``node.parameters.timer(name, callback)`` and calls the node's
  ``apply_parameters(old, new)``, if any.
* :mod:`.reporting`: ``node.report``, a :class:`~.reporting.Reporter`: counters, the
  last refusal, throttled warnings, the immediate and the periodic ``/diagnostics``
  status.
* :mod:`.conversions` (messages <-> arrays and results), :mod:`.qos` (profiles and
  overridable topics), :mod:`.main` (``main()``: init, resilient spin, shutdown),
  :mod:`.spin`, :mod:`.parameter_requests`, :mod:`.specs` (every parameter, no ROS).

A node module reads, top to bottom: its docstring (the ``--help`` text: topics and
behaviour); ``__init__``: ``super().__init__(name, **kwargs)``, ``declare_node``, the core
objects built from ``self.params``, the state between messages, then
``create_interfaces()``, the one place that creates its publishers, subscriptions,
services, ``self.report`` and timers (a managed variant calls it when it configures,
after ``self.parameters.swap(self.parameters.read())``); ``apply_parameters(old, new)``
when the node derives objects from values that may change; one callback per input (check
the message, call the core, publish; a refusal is ``self.report.reject(field, reason)``);
``_publish_diagnostics()``; ``main()``.
"""
