# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The parameter schema shared by every mechanism and node, and the checks of its values.

Every node of the suite reads one params file whose keys sit under
``/**: ros__parameters:``. A :class:`ParamSpec` describes one parameter (kind, size, range,
default, read-only); the mechanisms (``stewart_ros.core.<mechanism>.params``) and the nodes
(``stewart_ros.nodes.*_params``) list theirs, and the same specs drive the nodes'
declarations, the CLI, which reads the file directly (:mod:`stewart_ros.core.params_file`),
and ``stewart check-config``: :func:`check_values` coerces and checks a flat dict against
specs, :func:`unknown_parameters` finds what no spec knows. Each problem found is a
:class:`Problem`: its text, and the parameter it concerns.
"""

from dataclasses import dataclass
import difflib
import math
import re

from stewart_ros.core.params_file import ALL_NODES, ParamsFileError, read_params_file
from stewart_ros.core.validation import GeometryError

DOUBLE = 'double'
DOUBLE_ARRAY = 'double_array'
STRING = 'string'
STRING_ARRAY = 'string_array'
INTEGER = 'integer'
BOOL = 'bool'


@dataclass(frozen=True)
class ParamSpec:
    """
    One public parameter.

    :ivar default: value when absent; ``None`` marks a required parameter.
    :ivar size: required length of an array parameter (``None``: any).
    :ivar low, high: inclusive range of a scalar parameter, or of each value of an array
        (rclpy checks only scalar ranges; :func:`coerce` checks both). The arrays' ranges
        bound the magnitudes well inside what the models compute without overflow.
    :ivar read_only: True for what defines the mechanism (cannot change at runtime).
    """

    name: str
    kind: str
    description: str
    default: object = None
    size: int | None = None
    low: float | None = None
    high: float | None = None
    read_only: bool = False


#: Largest magnitudes of the values of array parameters, SI units: lengths and coordinates
#: (m), leg masses (kg), inertia tensor entries (kg m^2), gravity (m/s^2), force limits
#: (N). Far beyond any real mechanism, and far enough below overflow that the models'
#: products of them stay finite.
LENGTH_BOUND = 1e3
MASS_BOUND = 1e6
INERTIA_BOUND = 1e9
GRAVITY_BOUND = 1e3
FORCE_BOUND = 1e9

MECHANISM_PARAMETER = ParamSpec(
    'mechanism', STRING, 'Mechanism type: "stewart" (Gough-Stewart hexapod) or "3prs" '
    '(3-PRS); chooses which parameter set follows.', 'stewart', read_only=True)


class ConfigError(ValueError):
    """
    A params file or parameter set that cannot be used; the message says why.

    :ivar parameter: the parameter at fault, when there is one.
    :ivar reason: why, without the parameter's name (the message when none is named).
    """

    def __init__(self, message: str, *, parameter: str | None = None,
                 reason: str | None = None):
        super().__init__(message)
        self.parameter = parameter
        self.reason = message if reason is None else reason


class Problem(str):
    """
    One problem of a parameter set: its text (this string), and the parameter it concerns.

    :ivar parameter: the parameter's name (as in the params file), or None when the
        problem is not about one parameter.
    """

    def __new__(cls, text: str, parameter: str | None = None):
        """Make the problem ``text`` about ``parameter``."""
        problem = super().__new__(cls, text)
        problem.parameter = parameter
        return problem

    @classmethod
    def of(cls, err: Exception, prefix: str = ''):
        """
        Return the problem an exception describes, with the parameter it names.

        The parameter is the exception's ``parameter`` (GeometryError, ConfigError) or
        ``field`` (DynamicsError, PoseError), when it has one.
        """
        parameter = getattr(err, 'parameter', None) or getattr(err, 'field', None)
        return cls(f'{prefix}{err}', parameter)

    def prefixed(self, prefix: str):
        """Return the same problem with ``prefix`` in front of its text."""
        return Problem(prefix + self, self.parameter)


#: Every node of the suite declares this; true lets a params file hold parameters that no
#: node of the suite declares (a file shared with other software).
ALLOW_UNKNOWN_PARAMETER = ParamSpec(
    'allow_unknown_parameters', BOOL, 'Accept parameters that no node of the suite declares '
    '(a params file shared with other nodes); by default a node refuses to start on them, '
    'naming the nearest known name, so that a misspelled limit cannot go unnoticed.', False,
    read_only=True)

MANAGED_PARAMETER = ParamSpec(
    'managed', BOOL, 'Run the node as a managed (lifecycle) node: it starts unconfigured and '
    'reads, checks and applies its parameters when configured, commands only while active '
    '(docs/nodes.md#managed-nodes). Read from the command line and the params file before '
    'the node is created.', False, read_only=True)

#: Parameters that rclpy itself declares on every node.
ROS_PARAMETERS = (
    ParamSpec('use_sim_time', BOOL, 'Use the /clock topic as the node clock (rclpy).', False),
    ParamSpec('start_type_description_service', BOOL, 'Start the ~/get_type_description '
              'service (rclpy).', True, read_only=True),
)

#: Prefix of the QoS override parameters (rclpy), and the policies the nodes let override.
QOS_OVERRIDES = 'qos_overrides.'
QOS_POLICIES = {'history': ('keep_last', 'keep_all', 'system_default'),
                'reliability': ('reliable', 'best_effort', 'system_default', 'best_available'),
                'depth': None}

#: rclpy accepts a double within this relative distance of a range bound.
RANGE_TOLERANCE = 1e-6


def load_params_file(path, node_name: str | None = None) -> dict:
    """
    Parameters of a ROS 2 params file, as a flat dict (read as the nodes read it).

    Sections are merged in file order: ``/**`` first, then the section of ``node_name``
    (with or without a leading slash), or every other section when no name is given.

    :raises ConfigError: naming the file, the line and the reason.
    """
    sections = read_sections(path)
    params: dict = dict(sections.get(ALL_NODES, {}))
    for key, section in sections.items():
        if key != ALL_NODES and (node_name is None
                                 or key.lstrip('/') == node_name.lstrip('/')):
            params.update(section)
    if not params:
        raise ConfigError(f'{path}: no ros__parameters found')
    return params


def read_sections(path) -> dict:
    """
    Return the sections of a params file: node name -> flat parameters.

    :raises ConfigError: naming the file, the line and the reason.
    """
    try:
        return read_params_file(path).sections
    except ParamsFileError as err:
        raise ConfigError(str(err)) from err


def _show(value, limit: int = 60) -> str:
    """Return a short repr of a value for a message (huge strings and lists cut)."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 5] + ' ...' + text[-1]


def _kind_of(value) -> str:
    if isinstance(value, bool):
        return 'a boolean'
    if isinstance(value, int):
        return 'an integer'
    if isinstance(value, float):
        return 'a float'
    if isinstance(value, str):
        return 'a string'
    if isinstance(value, (list, tuple)):
        return 'a list' if value else 'an empty list'
    return type(value).__name__


_NUMBER_TEXT = re.compile(r'\s*[+-]?(?:[0-9][0-9_]*\.?[0-9_]*|\.[0-9_]+)(?:[eE][+-]?[0-9]+)?\s*')


def _number_hint(value) -> str:
    """Explain why text that reads like a number is not one (out of range, or quoted)."""
    if isinstance(value, str) and _NUMBER_TEXT.fullmatch(value):
        return (' (a number the params-file reader cannot hold: out of range, underscores, '
                'or quoted, is read as text)')
    return ''


def in_range(value, low, high) -> bool:
    """Tell whether a number is inside ``[low, high]`` as rclpy checks a range (NaN: no)."""
    if low is not None and not (value >= low or math.isclose(value, low,
                                                             rel_tol=RANGE_TOLERANCE)):
        return False
    return high is None or value <= high or math.isclose(value, high, rel_tol=RANGE_TOLERANCE)


def _range_text(spec) -> str:
    return f'[{spec.low:g}, {spec.high:g}]'


def _as_float(value):
    """Return the float an int or float means, or None (bools, huge ints, other types)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    try:
        return float(value)
    except OverflowError:
        return None


def coerce(spec, value):
    """
    Return ``(value as the node declares it, problem or None)`` for one parameter.

    An integer where a float is required is the float it means (``1`` is ``1.0``; in lists
    too), so that a params file, ``-p name:=1`` and a runtime change may write either;
    a float where an integer is required is refused, and so is a boolean for a number.
    """
    value, problem = _coerce(spec, value)
    return value, None if problem is None else Problem(problem, spec.name)


def _coerce(spec, value):
    name = spec.name
    if spec.kind in (DOUBLE_ARRAY, STRING_ARRAY):
        if not isinstance(value, (list, tuple)):
            return None, f'{name}: expected a list, got {_kind_of(value)} {_show(value)}'
        out = []
        for k, v in enumerate(value):
            item = _as_float(v) if spec.kind == DOUBLE_ARRAY else (
                v if isinstance(v, str) else None)
            if item is None:
                expected = 'a number' if spec.kind == DOUBLE_ARRAY else 'a string'
                hint = _number_hint(v) if spec.kind == DOUBLE_ARRAY else ''
                return None, (f'{name}[{k}]: expected {expected}, got {_kind_of(v)} '
                              f'{_show(v)}{hint}')
            if spec.kind == DOUBLE_ARRAY and not in_range(item, spec.low, spec.high):
                return None, (f'{name}[{k}]: {item!r} is outside {_range_text(spec)}'
                              if math.isfinite(item) else f'{name}[{k}]: {item!r} is not '
                              'finite')
            out.append(item)
        if spec.size is not None and len(out) != spec.size:
            return None, f'{name}: expected {spec.size} values, got {len(out)}'
        return out, None
    if spec.kind == DOUBLE:
        number = _as_float(value)
        if number is None:
            return None, (f'{name}: expected a float, got {_kind_of(value)} {_show(value)}'
                          f'{_number_hint(value)}')
        if not in_range(number, spec.low, spec.high):
            return None, f'{name}: {number!r} is outside {_range_text(spec)}'
        return number, None
    if spec.kind == INTEGER:
        if isinstance(value, bool) or not isinstance(value, int):
            return None, (f'{name}: expected an integer, got {_kind_of(value)} '
                          f'{_show(value)}{_number_hint(value)}')
        if not ((spec.low is None or spec.low <= value)
                and (spec.high is None or value <= spec.high)):
            return None, f'{name}: {value} is outside [{spec.low}, {spec.high}]'
        return value, None
    if spec.kind == STRING and not isinstance(value, str):
        return None, f'{name}: expected a string, got {_kind_of(value)} {_show(value)}'
    if spec.kind == BOOL and not isinstance(value, bool):
        return None, f'{name}: expected true or false, got {_kind_of(value)} {_show(value)}'
    return value, None


def check_values(params: dict, specs) -> tuple:
    """
    Coerce the given parameters of ``specs`` and report what a node would refuse.

    :returns: ``(values, problems)``: the coerced values of the valid parameters (absent
        ones left out) and one message per invalid one (types, sizes, ranges).
    """
    values, problems = {}, []
    for spec in specs:
        if spec.name in params:
            value, problem = coerce(spec, params[spec.name])
            if problem is None:
                values[spec.name] = value
            else:
                problems.append(problem)
    return values, problems


def build_from_file(path, specs, build, *, mechanism: str | None = None):
    """
    Load a params file, check its values of ``specs`` and return ``build(values)``.

    :param specs: the ParamSpecs, or ``specs(params)`` choosing them from the file's values.
    :param build: ``build(values)``, raising ValueError (GeometryError...) with the reason.
    :param mechanism: the ``mechanism`` the file must describe (None: whichever it names).
    :raises ConfigError: with the file name: every problem of the values at once, or why
        the file describes another mechanism, or why ``build`` refused them.
    """
    params = load_params_file(path)
    given = params.get('mechanism', MECHANISM_PARAMETER.default)
    if mechanism is not None and given != mechanism:
        raise ConfigError(f'{path}: mechanism: expected {mechanism!r}, got {given!r}')
    values, problems = check_values(params, specs(params) if callable(specs) else specs)
    if problems:
        raise ConfigError(f'{path}: ' + '; '.join(problems))
    try:
        return build(values)
    except ValueError as err:
        raise ConfigError(f'{path}: {err}') from err


def check_types(params: dict, specs) -> list:
    """Problems a ROS node would refuse at start-up: wrong types, sizes and ranges."""
    return check_values(params, specs)[1]


def qos_override_problems(params: dict) -> tuple:
    """
    Check the ``qos_overrides.*`` parameters: ``(problems, unknown)`` message lists.

    rclpy refuses a wrong type or an unknown policy value only when the node creates the
    topic (with a traceback); the nodes let history, depth and reliability be overridden,
    so another policy, or a misspelled one, would be ignored without a word: ``unknown``.
    """
    problems, unknown = [], []
    for name, value in params.items():
        if not name.startswith(QOS_OVERRIDES):
            continue
        policy = name.rsplit('.', 1)[-1]
        entity = name.rsplit('.', 2)[-2] if name.count('.') >= 3 else ''
        if not entity.startswith(('publisher', 'subscription')) or policy not in QOS_POLICIES:
            close = difflib.get_close_matches(policy, list(QOS_POLICIES), n=1)
            hint = f' (did you mean {close[0]}?)' if close else ''
            unknown.append(Problem(f'{name}: not a QoS override the nodes accept: expected '
                                   f'qos_overrides.<topic>.<publisher|subscription>.<history|'
                                   f'depth|reliability>{hint}', name))
        elif policy == 'depth':
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                problems.append(Problem(f'{name}: expected an integer >= 0, got '
                                        f'{_show(value)}', name))
        elif not isinstance(value, str) or value.lower() not in QOS_POLICIES[policy]:
            problems.append(Problem(f'{name}: expected one of '
                                    f'{", ".join(QOS_POLICIES[policy])}, got {_show(value)}',
                                    name))
    return problems, unknown


def unknown_parameters(params: dict, specs, other_specs=()) -> list:
    """
    Messages for keys that no spec knows, with the closest known name as a hint.

    rclpy's own parameters (``use_sim_time``...) and the QoS overrides are not unknown
    (see :func:`qos_override_problems`). A key of ``other_specs`` (the parameters of the
    other mechanism) is named as such.
    """
    known = {s.name for s in specs} | {s.name for s in ROS_PARAMETERS}
    known.add(ALLOW_UNKNOWN_PARAMETER.name)
    other = {s.name for s in other_specs} - known
    out = []
    for key in params:
        if key in known or key.startswith(QOS_OVERRIDES):
            continue
        if key in other:
            out.append(Problem(f'{key}: not a parameter of this mechanism (set "mechanism" '
                               'for it, or leave it out)', key))
            continue
        close = difflib.get_close_matches(key, sorted(known | other), n=1)
        hint = ''
        if close:
            hint = f' (did you mean {close[0]}?' + (
                ' a parameter of the other mechanism)' if close[0] in other else ')')
        name = key if len(key) <= 80 else key[:70] + ' ... ' + key[-5:]
        out.append(Problem(f'{name}: unknown parameter{hint}', key))
    return out


def factory_arguments(params: dict, specs) -> dict:
    """
    Return the value of every spec but ``mechanism``: given, else its default.

    :raises GeometryError: naming a required parameter that is missing.
    """
    values = {}
    for spec in specs:
        if spec.name == 'mechanism':
            continue
        value = params.get(spec.name, spec.default)
        if value is None:
            raise GeometryError(spec.name, 'required parameter is missing')
        values[spec.name] = value
    return values
