# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Malformed requests to a node's parameter services are refused, not raised.

rclpy's ``set_parameters`` and ``set_parameters_atomically`` services convert each
``rcl_interfaces/Parameter`` with ``Parameter.from_parameter_msg``, which raises
``ValueError`` on an unknown type (``Parameter.Type(99)``) and so ends the node; a value
whose ``type`` does not name the field that is filled (``DOUBLE_ARRAY`` values sent as
type ``INTEGER_ARRAY``) is read from the empty field of that type and set as such (an
empty array, a 0.0); and a parameter with an empty name passes rclpy's test for undeclared
names (``any()`` of the names) and is declared. :func:`harden_parameter_services` puts a
check in front of both services: a parameter without a name, of an unknown type, or that
fills any field other than the one its type names, gets ``successful: false`` with the
reason, and the well-formed ones
are set by rclpy's own service as before (one at a time for ``set_parameters``, all or
none for ``set_parameters_atomically``). Every request gets one result per parameter,
even when setting one raises.
"""

import functools

from rcl_interfaces.msg import ParameterType, SetParametersResult
from rcl_interfaces.srv import SetParameters, SetParametersAtomically

#: ParameterType value -> (name, the ParameterValue field that carries it).
VALUE_FIELDS = {
    ParameterType.PARAMETER_NOT_SET: ('NOT_SET', None),
    ParameterType.PARAMETER_BOOL: ('BOOL', 'bool_value'),
    ParameterType.PARAMETER_INTEGER: ('INTEGER', 'integer_value'),
    ParameterType.PARAMETER_DOUBLE: ('DOUBLE', 'double_value'),
    ParameterType.PARAMETER_STRING: ('STRING', 'string_value'),
    ParameterType.PARAMETER_BYTE_ARRAY: ('BYTE_ARRAY', 'byte_array_value'),
    ParameterType.PARAMETER_BOOL_ARRAY: ('BOOL_ARRAY', 'bool_array_value'),
    ParameterType.PARAMETER_INTEGER_ARRAY: ('INTEGER_ARRAY', 'integer_array_value'),
    ParameterType.PARAMETER_DOUBLE_ARRAY: ('DOUBLE_ARRAY', 'double_array_value'),
    ParameterType.PARAMETER_STRING_ARRAY: ('STRING_ARRAY', 'string_array_value'),
}
_FIELDS = [f for _, f in VALUE_FIELDS.values() if f is not None]
#: Longest parameter name quoted in a reason.
NAME_CHARS = 80


def _filled(value, field: str) -> bool:
    v = getattr(value, field)
    if isinstance(v, (bool, int, float)):
        return not v == 0       # NaN counts as filled
    return len(v) > 0


def quoted_name(name: str) -> str:
    """Return the parameter name quoted for a reason, shortened when very long."""
    return repr(name) if len(name) <= NAME_CHARS else (
        f'{name[:NAME_CHARS]!r}... ({len(name)} characters)')


def parameter_problem(parameter) -> str:
    """
    Say why an ``rcl_interfaces/Parameter`` message cannot be set, or return ''.

    :returns: '' for a named parameter of a known type with no field filled but its own;
        else the reason.
    """
    if not parameter.name:
        # rclpy's check for undeclared names tests the truth of each name: '' slips
        # through and is declared on the node.
        return 'empty parameter name'
    value = parameter.value
    known = VALUE_FIELDS.get(value.type)
    if known is None:
        return (f'parameter {quoted_name(parameter.name)}: unknown parameter type '
                f'{value.type} (rcl_interfaces/ParameterType has 0 to 9)')
    name, own = known
    stray = [f for f in _FIELDS if f != own and _filled(value, f)]
    if stray:
        return (f'parameter {quoted_name(parameter.name)}: type {name} ({value.type}) but '
                f'{", ".join(stray)} is filled; send the value in '
                f'{own or "no field"} only')
    return ''


def _refused(reason: str) -> SetParametersResult:
    return SetParametersResult(successful=False, reason=reason)


def _set_parameters(original, node, errors, request, response):
    for parameter in request.parameters:
        problem = parameter_problem(parameter)
        if problem:
            response.results.append(_refused(problem))
            continue
        try:
            one = original(SetParameters.Request(parameters=[parameter]),
                           SetParameters.Response())
            result = one.results[0]
        except Exception as err:        # noqa: B902 - one result per parameter, always
            errors.report(node.get_logger(), 'the callback of service set_parameters', err)
            result = _refused(f'parameter {quoted_name(parameter.name)} not set: '
                              f'{type(err).__name__}: {err}'[:1000])
        response.results.append(result)
    return response


def _set_parameters_atomically(original, node, errors, request, response):
    problems = [p for p in map(parameter_problem, request.parameters) if p]
    if problems:
        response.result = _refused('; '.join(problems) + '; no parameter set')
        return response
    return original(request, response)


def _checked(check, original, node, errors):
    @functools.wraps(original)
    def checked(request, response):
        return check(original, node, errors, request, response)
    checked.stewart_checked = True
    return checked


#: Service name suffix and type -> the check in front of rclpy's callback.
_CHECKS = {('/set_parameters', SetParameters): _set_parameters,
           ('/set_parameters_atomically', SetParametersAtomically): _set_parameters_atomically}


def harden_parameter_services(node, errors) -> None:
    """
    Check the requests of the node's ``set_parameters*`` services before rclpy reads them.

    :param errors: a :class:`stewart_ros.nodes.spin.CallbackErrors` for what still raises.
    """
    for service in node.services:
        if getattr(service.callback, 'stewart_checked', False):
            continue
        for (suffix, srv_type), check in _CHECKS.items():
            if service.srv_type is srv_type and service.srv_name.endswith(suffix):
                service.callback = _checked(check, service.callback, node, errors)
