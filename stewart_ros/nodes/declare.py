# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Declaring a node's parameters from the ParamSpecs: descriptors, the start-up gate, overrides.

* Node-specific parameters are a tuple ``PARAMETERS`` of
  :class:`stewart_ros.core.params.ParamSpec` in a pure module ``stewart_ros.nodes.<x>_params``
  (no rclpy import), so that ``stewart check-config`` and the README know them without ROS.
* Mechanism-defining parameters are read-only. At start-up :func:`declare_mechanism` runs
  the suite's one gate (:mod:`stewart_ros.nodes.gate`, the check of ``stewart
  check-config``) over every parameter the node was given, before declaring any: a
  problem stops the node with one FATAL line naming every problem.
* An integer where a float is required is the float it means, in a params file, with
  ``-p name:=1`` and at runtime.

What the node then reads is a snapshot of the declared values
(:mod:`stewart_ros.nodes.snapshot`).
"""

from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
from rclpy.exceptions import ParameterException, ParameterUninitializedException
from rclpy.parameter import Parameter

from stewart_ros.core.params import (BOOL, coerce, DOUBLE, DOUBLE_ARRAY, INTEGER,
                                     MECHANISM_PARAMETER, STRING, STRING_ARRAY)
from stewart_ros.core.registry import parameter_specs
from stewart_ros.nodes.gate import check_parameters, summary
from stewart_ros.nodes.specs import default_node_name, SUITE_PARAMETERS

_TYPES = {DOUBLE: Parameter.Type.DOUBLE, DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
          STRING: Parameter.Type.STRING, STRING_ARRAY: Parameter.Type.STRING_ARRAY,
          INTEGER: Parameter.Type.INTEGER, BOOL: Parameter.Type.BOOL}


class StartupError(RuntimeError):
    """
    The node cannot start with its parameters; the message says which and why.

    :ivar logger_name: the ROS logger name of the node that refuses (``ik_node``,
        ``hexapod.ik_node``), when the node got that far; :func:`run` logs under it.
    """

    def __init__(self, message: str, node=None):
        super().__init__(message)
        self.logger_name = node.get_logger().name if node is not None else None


def startup_failure(err: Exception) -> str:
    """
    Return the text of the line that says why a node cannot start with its parameters.

    The unmanaged start logs it as FATAL and exits, a managed node's failed configure as
    an error (the node stays up).

    :param err: a :class:`StartupError`, or rclpy's ``ParameterException`` (rclpy itself
        refusing a value, ``use_sim_time: 1``).
    """
    return str(err) if isinstance(err, StartupError) else f'invalid parameter: {err}'


def descriptor(spec) -> ParameterDescriptor:
    """Build the ROS parameter descriptor of a ParamSpec (description, range, read-only)."""
    d = ParameterDescriptor(description=spec.description, read_only=spec.read_only,
                            type=_TYPES[spec.kind].value)
    if spec.kind == DOUBLE and spec.low is not None and spec.high is not None:
        d.floating_point_range = [FloatingPointRange(from_value=float(spec.low),
                                                     to_value=float(spec.high), step=0.0)]
    if spec.kind == INTEGER and spec.low is not None and spec.high is not None:
        d.integer_range = [IntegerRange(from_value=int(spec.low), to_value=int(spec.high),
                                        step=1)]
    constraints = []
    if spec.size is not None:
        constraints.append(f'exactly {spec.size} values')
    if spec.kind == DOUBLE_ARRAY and spec.low is not None and spec.high is not None:
        constraints.append(f'each in [{spec.low:g}, {spec.high:g}]')
    d.additional_constraints = ', '.join(constraints)
    return d


def given_parameters(node) -> dict:
    """
    Return the parameter values the node was started with: name -> Python value.

    rclpy (Jazzy) keeps them in ``Node._parameter_overrides`` (no public accessor): the
    ``/**`` section and the node's own sections of every params file, ``-p name:=value``
    arguments, and the ``parameter_overrides`` given to the constructor. Arrays come as
    lists; an empty list (rcl gives it no type) as ``[]``.
    """
    out = {}
    for name, param in node._parameter_overrides.items():
        value = param.value
        if param.type_ == Parameter.Type.NOT_SET:
            value = []
        elif not isinstance(value, (str, bytes)) and hasattr(value, '__len__'):
            value = list(value)
        out[name] = value
    return out


def _integers_as_floats(node):
    """
    Return a pre-set callback that turns an integer for a float parameter into that float.

    Runtime changes through ``set_parameters`` and the parameter service then accept
    ``1`` for ``1.0`` as the params file and ``-p`` do; rclpy would refuse the type.
    """
    def convert(params):
        out = []
        for param in params:
            try:
                declared = node.describe_parameter(param.name).type \
                    if node.has_parameter(param.name) else None
                if param.type_ == Parameter.Type.INTEGER and \
                        declared == Parameter.Type.DOUBLE.value:
                    param = Parameter(param.name, Parameter.Type.DOUBLE, float(param.value))
                elif param.type_ == Parameter.Type.INTEGER_ARRAY and \
                        declared == Parameter.Type.DOUBLE_ARRAY.value:
                    param = Parameter(param.name, Parameter.Type.DOUBLE_ARRAY,
                                      [float(v) for v in param.value])
            except (TypeError, ValueError, OverflowError):
                pass            # left as given: rclpy refuses the type with its reason
            out.append(param)
        return out
    return convert


def declare_parameters(node, specs) -> dict:
    """
    Declare every spec on ``node`` and return the values that are set.

    The value of a parameter is its override (coerced: an integer given for a float is
    that float), else its default. Required parameters (no default) are declared
    statically typed and left out of the result when nothing sets them. An empty-list
    default is declared statically typed too (rclpy would infer a byte array from ``[]``),
    then set to the typed empty list.

    :raises StartupError: naming a value that cannot be used (when the gate of
        :func:`declare_mechanism` did not run first).
    """
    overrides = given_parameters(node)
    for spec in specs:
        if node.has_parameter(spec.name):
            continue
        value = spec.default
        if spec.name in overrides:
            value, problem = coerce(spec, overrides[spec.name])
            if problem is not None:
                raise StartupError(problem, node)
        try:
            if value is None:
                node.declare_parameter(spec.name, _TYPES[spec.kind], descriptor(spec),
                                       ignore_override=True)
            elif isinstance(value, list) and not value:
                _declare_empty_list(node, spec)
            else:
                node.declare_parameter(spec.name, value, descriptor(spec),
                                       ignore_override=True)
        except ParameterException as err:
            raise StartupError(f'{spec.name}: {err}', node) from err
    return current_values(node, specs)


def _declare_empty_list(node, spec) -> None:
    """
    Declare an array parameter whose value is the empty list, typed.

    Declared without a value, a get of it would empty the parameter service's whole reply
    (``ros2 param dump`` would read nothing); so it is declared writable, set to the typed
    empty list, then given its own (possibly read-only) descriptor.
    """
    kind = _TYPES[spec.kind]
    final = descriptor(spec)
    writable = descriptor(spec)
    writable.read_only = False
    node.declare_parameter(spec.name, kind, writable, ignore_override=True)
    result = node.set_parameters([Parameter(spec.name, kind, [])])[0]
    if not result.successful:
        raise StartupError(f'{spec.name}: {result.reason}', node)
    final.type = kind.value
    node.set_descriptor(spec.name, final)


def current_values(node, specs) -> dict:
    """
    Return the values of declared parameters: name -> value (arrays as lists).

    A required parameter that nothing set is left out; an empty-list default that nothing
    set reads as ``[]``.
    """
    values = {}
    for spec in specs:
        try:
            value = node.get_parameter(spec.name).value
        except ParameterUninitializedException:
            if isinstance(spec.default, list) and not spec.default:
                values[spec.name] = []
            continue
        if value is not None and spec.kind in (DOUBLE_ARRAY, STRING_ARRAY):
            value = list(value)
        values[spec.name] = value
    return values


def declare_mechanism(node):
    """
    Check every parameter the node was given, then declare the mechanism's.

    The check is :func:`stewart_ros.nodes.gate.check_parameters` for this node, the one
    ``stewart check-config`` runs for every node: a parameter that no node of the suite
    declares, a wrong type or value of the mechanism's or this node's parameters, an
    invalid geometry, this node's own checks (``dynamics_node``: the mass properties...)
    stop the node, naming every problem at once. ``allow_unknown_parameters`` and ``mechanism``
    (read-only, default ``stewart``, which chooses the parameter set that follows) are
    declared first. Integers given at runtime for float parameters are taken as floats.

    :returns: a :mod:`stewart_ros.core.mechanism` adapter.
    :raises StartupError: naming every problem.
    """
    checked = check_parameters(given_parameters(node), default_node_name(type(node)))
    if not checked.ok:
        raise StartupError(summary(checked), node)
    node.add_pre_set_parameters_callback(_integers_as_floats(node))
    declare_parameters(node, SUITE_PARAMETERS + (MECHANISM_PARAMETER,))
    declare_parameters(node, mechanism_specs(checked.mechanism.name))
    return checked.mechanism


def mechanism_specs(mechanism: str) -> tuple:
    """Return the specs of a mechanism's parameters but ``mechanism`` (declared first)."""
    return tuple(s for s in parameter_specs(mechanism) if s.name != MECHANISM_PARAMETER.name)
