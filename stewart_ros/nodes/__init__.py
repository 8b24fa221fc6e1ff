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
services, ``self.report`` and timers; ``apply_parameters(old, new)``
when the node derives objects from values that may change; one callback per input (check
the message, call the core, publish; a refusal is ``self.report.reject(field, reason)``);
``_publish_diagnostics()``; ``main()``.

Managed (lifecycle) variants (:mod:`.lifecycle`, ``managed:=true``, ``stewart_bringup
--managed``) are made from the node class, not written: their configure step runs the
node's ``__init__`` unchanged, so everything it creates must be created there (or in
``create_interfaces()``). What a node class may declare for them:

* ``INACTIVE_INPUTS``: the topics whose messages the node takes while inactive (queries;
  ``fk_node``'s measurements); every other subscription drops its messages while the node
  is not active, so no command input changes its state then.
* ``INACTIVE_OUTPUTS``: the topics it publishes while inactive (answers to queries, never
  a command, a force, an estimate or anything else a controller acts on); every other
  publisher is a lifecycle publisher, which drops what is published while the node is not
  active. So a timer made in ``create_interfaces()`` may run in every state: what it
  publishes on a command topic goes out only while active. A callback that would start
  something (a move) can ask ``getattr(self, 'commanding', True)``: false while a managed
  node is not active.
* ``prepare_to_deactivate(self) -> str | None``: called first by the deactivate
  transition. A text refuses it (logged, the transition fails, the node stays active and
  commanding), e.g. ``'a move is in progress; call stop and deactivate at rest'``; None
  lets it proceed, and the node stops commanding at once.
* ``on_activated(self)``: called when the node becomes active (send again what a lifecycle
  publisher dropped while inactive: ``fk_node``'s latched static tool transform).
* ``release(self)``: called at cleanup and shutdown before the entities are destroyed, for
  what the node runs beyond them (``ik_node``'s planning thread); its ``destroy_node``
  calls it too.
"""
