# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What one configure step of a managed node created, and undoing it (cleanup, a failure).

:class:`ConfigureStep` compares the node before and after the step: the entities
(publishers, subscriptions, services, timers, clients, guard conditions), the parameters and
parameter callbacks, and the attributes the step created are destroyed, undeclared,
removed and deleted by :meth:`ConfigureStep.destroy`, and nothing else: an entity that
rclpy creates later (the ``/clock`` subscription when ``use_sim_time`` is set) stays.
"""

from rclpy.lifecycle.publisher import LifecyclePublisher

_ENTITIES = (('_publishers', 'destroy_publisher'), ('_subscriptions', 'destroy_subscription'),
             ('_services', 'destroy_service'), ('_timers', 'destroy_timer'),
             ('_clients', 'destroy_client'), ('_guards', 'destroy_guard_condition'))


def forget_parameter(node, name: str) -> None:
    """Undeclare a parameter, read-only or not (rclpy refuses read-only ones)."""
    node._descriptors[name].read_only = False
    node.undeclare_parameter(name)


class ConfigureStep:
    """What one configure step created: entities, parameters, callbacks, attributes."""

    def __init__(self, node):
        self._node = node
        self._before = self._now()

    def _now(self) -> dict:
        node = self._node
        return {'entities': {kind: list(getattr(node, kind)) for kind, _ in _ENTITIES},
                'parameters': set(node._parameters),
                'callbacks': [list(node._pre_set_parameters_callbacks),
                              list(node._on_set_parameters_callbacks),
                              list(node._post_set_parameters_callbacks)],
                'attributes': set(vars(node))}

    def close(self) -> None:
        """Record what was created since (call once, when the step ends)."""
        after, before = self._now(), self._before
        self.entities = [(destroy, e) for kind, destroy in _ENTITIES
                         for e in after['entities'][kind] if e not in before['entities'][kind]]
        self.parameters = after['parameters'] - before['parameters']
        self.callbacks = [[c for c in now if c not in then]
                          for now, then in zip(after['callbacks'], before['callbacks'])]
        self.attributes = after['attributes'] - before['attributes']

    def destroy(self) -> None:
        """Destroy what the step created, lifecycle publishers first (they command)."""
        node = self._node
        self.entities.sort(key=lambda item: not isinstance(item[1], LifecyclePublisher))
        for destroy, entity in self.entities:
            if isinstance(entity, LifecyclePublisher):
                node.destroy_lifecycle_publisher(entity)
            else:
                getattr(node, destroy)(entity)
        for name in self.parameters:
            if node.has_parameter(name):
                forget_parameter(node, name)
        pre, on, post = self.callbacks
        for callback in pre:
            node.remove_pre_set_parameters_callback(callback)
        for callback in on:
            node.remove_on_set_parameters_callback(callback)
        for callback in post:
            node.remove_post_set_parameters_callback(callback)
        for name in self.attributes:
            vars(node).pop(name, None)
