# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Plumbing shared by the nodes: parameters from ParamSpecs, diagnostics, QoS, main().

Conventions every node follows:

* Node-specific parameters are a tuple ``PARAMETERS`` of
  :class:`stewart_ros.core.params.ParamSpec` in a pure module ``stewart_ros.nodes.<x>_params``
  (no rclpy import), so that ``stewart check-config`` and the README know them without ROS.
  The node declares them with :func:`declare_parameters`.
* Mechanism-defining parameters are read-only. At start-up :func:`declare_mechanism` runs
  the suite's one gate (:mod:`stewart_ros.nodes.gate`, the check of ``stewart
  check-config``) over every parameter the node was given, before declaring any: a
  problem stops the node with one FATAL line naming every problem.
* An integer where a float is required is the float it means, in a params file, with
  ``-p name:=1`` and at runtime.
* Topics are relative; ``/diagnostics`` is absolute by ROS convention. Publishers and
  subscriptions accept ``qos_overrides.<topic>.*`` parameters.
* Logging through the node logger only, throttled on the hot path.
"""

import copy
import re
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
import rclpy
from rclpy.exceptions import ParameterException, ParameterUninitializedException
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.signals import SignalHandlerOptions

from stewart_ros.core.params import (BOOL, coerce, DOUBLE, DOUBLE_ARRAY, INTEGER,
                                     MECHANISM_PARAMETER, STRING, STRING_ARRAY)
from stewart_ros.core.params_file import ParamsFileError, read_params_file
from stewart_ros.core.registry import parameter_specs
from stewart_ros.nodes.gate import check_parameters, summary
from stewart_ros.nodes.specs import SUITE_PARAMETERS, usage
from stewart_ros.nodes.spin import spin_until_stopped

_TYPES = {DOUBLE: Parameter.Type.DOUBLE, DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
          STRING: Parameter.Type.STRING, STRING_ARRAY: Parameter.Type.STRING_ARRAY,
          INTEGER: Parameter.Type.INTEGER, BOOL: Parameter.Type.BOOL}

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
STALE = DiagnosticStatus.STALE


class StartupError(RuntimeError):
    """
    The node cannot start with its parameters; the message says which and why.

    :ivar logger_name: the ROS logger name of the node that refuses (``ik_node``,
        ``hexapod.ik_node``), when the node got that far; :func:`run` logs under it.
    """

    def __init__(self, message: str, node=None):
        super().__init__(message)
        self.logger_name = node.get_logger().name if node is not None else None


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
    default is declared statically typed too (rclpy would infer a byte array from ``[]``)
    and reads as the empty list when not set.

    :raises StartupError: naming a value that cannot be used (when the gate of
        :func:`declare_mechanism` did not run first).
    """
    overrides = given_parameters(node)
    values = {}
    for spec in specs:
        empty = isinstance(spec.default, list) and not spec.default
        if not node.has_parameter(spec.name):
            value = spec.default
            if spec.name in overrides:
                value, problem = coerce(spec, overrides[spec.name])
                if problem is not None:
                    raise StartupError(problem, node)
            try:
                if value is None or (isinstance(value, list) and not value):
                    node.declare_parameter(spec.name, _TYPES[spec.kind], descriptor(spec),
                                           ignore_override=True)
                else:
                    node.declare_parameter(spec.name, value, descriptor(spec),
                                           ignore_override=True)
            except ParameterException as err:
                raise StartupError(f'{spec.name}: {err}', node) from err
        try:
            value = node.get_parameter(spec.name).value
        except ParameterUninitializedException:
            if empty:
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
    values = declare_parameters(node, SUITE_PARAMETERS + (MECHANISM_PARAMETER,))
    specs = parameter_specs(values['mechanism'])
    declare_parameters(node, tuple(s for s in specs if s.name != 'mechanism'))
    return checked.mechanism


def command_qos(depth: int) -> QoSProfile:
    """Reliable keep-last QoS for commands and setpoints."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)


def sensor_data_qos() -> QoSProfile:
    """
    Return a fresh copy of rclpy's sensor-data QoS (best effort, keep last 5).

    rclpy applies ``qos_overrides.*`` parameters in place to the profile object that
    ``create_subscription`` gets; the shared ``qos_profile_sensor_data`` given with
    :func:`overridable` would carry one node's override into every later user of it in
    the process.
    """
    return copy.copy(qos_profile_sensor_data)


def overridable() -> QoSOverridingOptions:
    """Let deployers override history, depth and reliability through parameters."""
    return QoSOverridingOptions.with_default_policies()


class DiagnosticsReporter:
    """Publishes one DiagnosticStatus of a node on ``/diagnostics``."""

    def __init__(self, node, name: str, hardware_id: str):
        self._node = node
        self._publisher = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self._name = name
        self._hardware_id = hardware_id

    def publish(self, level: int, message: str, values: dict, stamp=None) -> None:
        """Publish the status; ``values`` become KeyValue pairs (str of each value)."""
        status = DiagnosticStatus(level=level, name=self._name, message=message,
                                  hardware_id=self._hardware_id,
                                  values=[KeyValue(key=k, value=_text(v))
                                          for k, v in values.items()])
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp if stamp is not None else self._node.get_clock().now() \
            .to_msg()
        self._publisher.publish(array)


def _text(value) -> str:
    if isinstance(value, float):
        return f'{value:.6g}'
    if isinstance(value, (list, tuple)):
        return '[' + ', '.join(_text(v) for v in value) + ']'
    return str(value)


def default_node_name(node_class) -> str:
    """Return the ROS name a node class starts with: its module's name (``ik_node``)."""
    module = node_class.__module__
    if module == '__main__':            # python -m stewart_ros.nodes.ik_node
        spec = getattr(sys.modules['__main__'], '__spec__', None)
        module = spec.name if spec is not None else module
    return module.rsplit('.', 1)[-1]


def wants_help(argv) -> bool:
    """Tell whether the command line asks for usage (``-h``/``--help`` outside --ros-args)."""
    in_ros_args = False
    for arg in list(argv)[1:]:
        if arg == '--ros-args':
            in_ros_args = True
        elif arg == '--':
            in_ros_args = False
        elif not in_ros_args and arg in ('-h', '--help'):
            return True
    return False


def _params_files(argv) -> list:
    files, args = [], list(argv)
    for k, arg in enumerate(args[:-1]):
        if arg == '--params-file':
            files.append(args[k + 1])
    return files


def _init_failure(err, argv) -> str:
    """Explain why rcl refused the command line: our reading of a params file, or rcl's."""
    for path in _params_files(argv):
        try:
            read_params_file(path)
        except ParamsFileError as problem:
            return str(problem)
    return re.sub(r', at [^,]*:[0-9]+', '', str(err)).strip()


def init_or_fatal(args, name: str, **options) -> bool:
    """
    Call ``rclpy.init(args=args)``; when rcl refuses the command line, log why and say so.

    A params file that rcl cannot parse (a list mixing integers and floats, an alias...)
    is explained by :func:`~stewart_ros.core.params_file.read_params_file`, with its line,
    in one FATAL line under ``name``.

    :param options: further keyword arguments of ``rclpy.init`` (signal handler options).
    :returns: True when rclpy is initialised.
    """
    argv = sys.argv if args is None else args
    try:
        rclpy.init(args=args, **options)
    except _rclpy.RCLError as err:          # a params file or argument rcl cannot parse
        rclpy.logging.get_logger(name).fatal(f'cannot start: {_init_failure(err, argv)}')
        return False
    return True


def _create(node_class, name: str):
    """Construct the node, or log why it cannot start (one FATAL line) and return None."""
    try:
        return node_class()
    except StartupError as err:
        rclpy.logging.get_logger(err.logger_name or name).fatal(str(err))
    except ParameterException as err:      # refused by rclpy itself (use_sim_time: 1)
        rclpy.logging.get_logger(name).fatal(f'invalid parameter: {err}')
    return None


class _NotStarted(Exception):
    """The node refused to start (the reason is logged already)."""


def run(node_class, args=None) -> int:
    """
    Jazzy-correct main(): init, resilient spin, clean shutdown; exit code 1 on a bad start-up.

    ``-h``/``--help`` prints the node's usage and exits 0; a start-up refusal is one FATAL
    line under the node's ROS name. rclpy's signal handlers are replaced by
    :func:`stewart_ros.nodes.spin.stop_on_signals` (SIGINT and SIGTERM stop the spin between
    callbacks, exit code 0), and no exception in a callback ends the node
    (:class:`stewart_ros.nodes.spin.ResilientSpin`).
    """
    argv = sys.argv if args is None else args
    name = default_node_name(node_class)
    if wants_help(argv):
        print(usage(name, sys.modules[node_class.__module__].__doc__ or ''))
        return 0
    if not init_or_fatal(args, name, signal_handler_options=SignalHandlerOptions.NO):
        return 1

    def make_nodes():
        node = _create(node_class, name)
        if node is None:
            raise _NotStarted()
        return [node]
    try:
        spin_until_stopped(make_nodes)
    except _NotStarted:
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


def exit_with(code: int) -> None:
    """``sys.exit`` for console scripts, kept apart so tests can call :func:`run`."""
    sys.exit(code)
