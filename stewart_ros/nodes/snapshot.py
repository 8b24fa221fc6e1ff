# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
A node's parameters as one typed, frozen snapshot, validated when set and swapped after.

:func:`snapshot_type` turns ParamSpecs into a frozen dataclass with one typed field per
parameter (``float``, ``int``, ``bool``, ``str``; arrays as tuples): one generic mechanism
for every node, no class written by hand. :func:`declare_node` runs the start-up gate,
declares the mechanism's and the node's parameters and gives the node a
:class:`NodeParameters`, which keeps ``node.params`` (the snapshot) current, following the
pattern of ros2/demos' ``set_parameters_callback.py``:

* the on-set callback validates: the snapshot with the new values goes through the checks
  of start-up, the node module's ``check`` (the node's own objects: a dynamics model names
  the limit a mass property violates) and then
  :func:`stewart_ros.nodes.gate.check_parameters` for this node (the schema, the
  mechanism, the node's checks again); a refusal gives the first failing check's reason
  and changes nothing;
* the post-set callback applies: :meth:`NodeParameters.swap` puts the new snapshot in
  ``node.params`` at once, re-times the timers whose period is a parameter
  (:meth:`NodeParameters.timer`) and calls the node's ``apply_parameters(old, new)``, if
  it has one, to rebuild what it derives from the values (a dynamics model). A lifecycle
  node's configure step can do the same with ``swap(read())``.

Callbacks read ``self.params.<name>``; nothing copies values by hand.
"""

import dataclasses
import functools

from rcl_interfaces.msg import SetParametersResult

from stewart_ros.core.params import (BOOL, DOUBLE, DOUBLE_ARRAY, INTEGER, MECHANISM_PARAMETER,
                                     STRING, STRING_ARRAY)
from stewart_ros.nodes.declare import (current_values, declare_mechanism, declare_parameters,
                                       mechanism_specs)
from stewart_ros.nodes.gate import check_parameters, summary
from stewart_ros.nodes.specs import default_node_name, node_specs, SUITE_PARAMETERS

#: The Python type of each parameter kind in a snapshot (arrays are frozen as tuples).
FIELD_TYPES = {DOUBLE: float, INTEGER: int, BOOL: bool, STRING: str,
               DOUBLE_ARRAY: tuple[float, ...], STRING_ARRAY: tuple[str, ...]}


@functools.cache
def _snapshot_type(fields: tuple) -> type:
    cls = dataclasses.make_dataclass(
        'Parameters', [(name, FIELD_TYPES[kind]) for name, kind in fields], frozen=True,
        slots=True)
    cls.__module__ = __name__
    return cls


def snapshot_type(specs) -> type:
    """Return the frozen dataclass of a list of ParamSpecs (one per distinct set)."""
    return _snapshot_type(tuple((s.name, s.kind) for s in specs))


def _frozen(value):
    return tuple(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') \
        else value


def make_snapshot(specs, values: dict):
    """Return the snapshot of ``values`` (name -> value; arrays become tuples)."""
    return snapshot_type(specs)(**{s.name: _frozen(values[s.name]) for s in specs})


def values_of(snapshot) -> dict:
    """Return a snapshot's values as a dict, name -> value (what the pure checks take)."""
    return {f.name: getattr(snapshot, f.name) for f in dataclasses.fields(snapshot)}


def node_parameter_specs(mechanism: str, module) -> tuple:
    """
    Return every spec a node declares: the suite's, the mechanism's, the node module's.

    :param module: the node's parameter module (``stewart_ros.nodes.ik_params``).
    """
    seen, out = set(), []
    for spec in (SUITE_PARAMETERS + (MECHANISM_PARAMETER,) + mechanism_specs(mechanism)
                 + node_specs(module, mechanism)):
        if spec.name not in seen:
            seen.add(spec.name)
            out.append(spec)
    return tuple(out)


def declare_node(node, module):
    """
    Check and declare a node's parameters, and keep ``node.params`` their snapshot.

    :param module: the node's parameter module (``PARAMETERS``, optionally
        ``node_parameters(mechanism)`` and ``check``).
    :returns: ``(mechanism adapter, NodeParameters)``; ``node.params`` is set.
    :raises StartupError: naming every problem (the gate).
    """
    mechanism = declare_mechanism(node)
    specs = node_parameter_specs(mechanism.name, module)
    declare_parameters(node, specs)
    return mechanism, NodeParameters(node, specs, check=functools.partial(
        module.check, mechanism=mechanism) if hasattr(module, 'check') else None)


class NodeParameters:
    """
    Keeps ``node.params`` the snapshot of the node's declared parameters.

    :param node: the node, its parameters declared.
    :param specs: the specs of every parameter in the snapshot.
    :param check: the node's own check, ``check(values) -> [Problem]``, or None.
    """

    def __init__(self, node, specs, check=None):
        self._node = node
        self._check = check
        self.specs = tuple(specs)
        self._names = frozenset(s.name for s in self.specs)
        self._node_name = default_node_name(type(node))
        self._timers = []               # (parameter, timer) pairs
        node.params = self.read()
        node.add_on_set_parameters_callback(self._validate)
        node.add_post_set_parameters_callback(self._apply)

    def read(self):
        """Return the snapshot of the node's parameters as they are set now."""
        return make_snapshot(self.specs, current_values(self._node, self.specs))

    def _changed(self, params):
        """Return the current snapshot with the values of ``params``, or None if no change."""
        changes = {p.name: _frozen(p.value) for p in params if p.name in self._names}
        return dataclasses.replace(self._node.params, **changes) if changes else None

    def _validate(self, params) -> SetParametersResult:
        candidate = self._changed(params)
        if candidate is not None:
            values = values_of(candidate)
            problems = self._check(values) if self._check is not None else []
            if problems:
                return SetParametersResult(successful=False, reason='; '.join(problems))
            checked = check_parameters(values, self._node_name)
            if not checked.ok:
                return SetParametersResult(successful=False, reason=summary(checked))
        return SetParametersResult(successful=True)

    def _apply(self, params) -> None:
        candidate = self._changed(params)
        if candidate is not None:
            self.swap(candidate)

    def swap(self, params) -> None:
        """
        Make ``params`` the node's snapshot: re-time its timers, let it re-derive its state.

        :param params: a snapshot of the node's parameters (validated).
        """
        node = self._node
        old, node.params = node.params, params
        for name, timer in self._timers:
            if getattr(params, name) != getattr(old, name):
                timer.timer_period_ns = int(getattr(params, name) * 1e9)
        apply = getattr(node, 'apply_parameters', None)
        if apply is not None:
            apply(old, params)

    def timer(self, parameter: str, callback):
        """Create a timer of the node whose period (s) is the parameter ``parameter``."""
        timer = self._node.create_timer(getattr(self._node.params, parameter), callback)
        self._timers.append((parameter, timer))
        return timer
