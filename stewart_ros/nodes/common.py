# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Plumbing shared by the nodes: parameters from ParamSpecs, diagnostics, QoS, main().

Conventions every node follows:

* Node-specific parameters are a tuple ``PARAMETERS`` of
  :class:`stewart_ros.core.config.ParamSpec` in a pure module ``stewart_ros.nodes.<x>_params``
  (no rclpy import), so that ``stewart check-config`` and the README know them without ROS.
  The node declares them with :func:`declare_parameters`.
* Mechanism-defining parameters are read-only; the mechanism is validated once at start-up
  by the core's factory, whose exception (naming the parameter) stops the node.
* Topics are relative; ``/diagnostics`` is absolute by ROS convention. Publishers and
  subscriptions accept ``qos_overrides.<topic>.*`` parameters.
* Logging through the node logger only, throttled on the hot path.
"""

import copy
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
import rclpy
from rclpy.exceptions import ParameterUninitializedException
from rclpy.executors import ExternalShutdownException
from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data, QoSProfile, ReliabilityPolicy
from rclpy.qos_overriding_options import QoSOverridingOptions
from rclpy.signals import SignalHandlerOptions

from stewart_ros.core.config import (BOOL, ConfigError, DOUBLE, DOUBLE_ARRAY, INTEGER,
                                     MECHANISM_PARAMETER, STRING, STRING_ARRAY)
from stewart_ros.core.mechanism import mechanism_from_parameters, parameter_specs
from stewart_ros.nodes.spin import spin_until_stopped

_TYPES = {DOUBLE: Parameter.Type.DOUBLE, DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
          STRING: Parameter.Type.STRING, STRING_ARRAY: Parameter.Type.STRING_ARRAY,
          INTEGER: Parameter.Type.INTEGER, BOOL: Parameter.Type.BOOL}

OK = DiagnosticStatus.OK
WARN = DiagnosticStatus.WARN
ERROR = DiagnosticStatus.ERROR
STALE = DiagnosticStatus.STALE


class StartupError(RuntimeError):
    """The node cannot start with its parameters; the message says which and why."""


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
    if spec.size is not None:
        d.additional_constraints = f'exactly {spec.size} values'
    return d


def declare_parameters(node, specs) -> dict:
    """
    Declare every spec on ``node`` and return the values that are set.

    Required parameters (no default) are declared statically typed and left out of the
    result when no params file sets them, so the core's factory reports them as missing.
    An empty-list default is declared statically typed too (rclpy would infer a byte array
    from ``[]``) and reads as the empty list when not set.
    """
    values = {}
    for spec in specs:
        empty = isinstance(spec.default, list) and not spec.default
        if node.has_parameter(spec.name):
            pass
        elif spec.default is None or empty:
            node.declare_parameter(spec.name, _TYPES[spec.kind], descriptor(spec))
        else:
            node.declare_parameter(spec.name, spec.default, descriptor(spec))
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
    Declare the mechanism parameters of the configured ``mechanism`` and build its adapter.

    ``mechanism`` (read-only, default ``stewart``) is declared first; it chooses which
    parameter set follows (hexapod geometry or 3-PRS).

    :returns: a :mod:`stewart_ros.core.mechanism` adapter.
    :raises StartupError: when a parameter is missing or invalid (message names it).
    """
    values = declare_parameters(node, (MECHANISM_PARAMETER,))
    try:
        specs = parameter_specs(values['mechanism'])
    except ConfigError as err:
        raise StartupError(str(err)) from err
    values.update(declare_parameters(node, tuple(s for s in specs if s.name != 'mechanism')))
    try:
        return mechanism_from_parameters(values)
    except ValueError as err:
        raise StartupError(f'invalid parameter {err}') from err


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


def run(node_class, args=None) -> int:
    """
    Jazzy-correct main(): init, resilient spin, clean shutdown; exit code 1 on a bad start-up.

    rclpy's signal handlers are replaced by :func:`stewart_ros.nodes.spin.stop_on_signals`
    (SIGINT and SIGTERM stop the spin between callbacks, exit code 0), and no exception in
    a callback ends the node (:class:`stewart_ros.nodes.spin.ResilientSpin`).
    """
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    try:
        spin_until_stopped(lambda: [node_class()])
    except StartupError as err:
        rclpy.logging.get_logger(node_class.__name__).fatal(str(err))
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


def exit_with(code: int) -> None:
    """``sys.exit`` for console scripts, kept apart so tests can call :func:`run`."""
    sys.exit(code)
