# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The public parameter schema and loading of ROS params files without ROS.

Every node of the suite reads one params file whose keys sit under
``/**: ros__parameters:``. The schema below is the single source for the nodes' parameter
declarations (descriptions, units, ranges, read-only flags), for the CLI, which reads the
same YAML file directly, and for ``stewart check-config``.
"""

from dataclasses import dataclass
import difflib
import math

from stewart_ros.core.geometry import GeometryError, make_stewart_geometry, StewartGeometry
import yaml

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
    :ivar low, high: inclusive range of a scalar parameter.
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


MECHANISM_PARAMETER = ParamSpec(
    'mechanism', STRING, 'Mechanism type: "stewart" (Gough-Stewart hexapod) or "3prs" '
    '(3-PRS); chooses which parameter set follows.', 'stewart', read_only=True)

GEOMETRY_PARAMETERS = (
    MECHANISM_PARAMETER,
    ParamSpec('base_joints', DOUBLE_ARRAY, 'Base joint points b_1..b_6 in the base frame '
              '(x, y, z each), m.', size=18, read_only=True),
    ParamSpec('platform_joints', DOUBLE_ARRAY, 'Platform joint points a_1..a_6 in the '
              'platform frame (x, y, z each), m. Pairwise equal points give the 6-3 class.',
              size=18, read_only=True),
    ParamSpec('leg_names', STRING_ARRAY, 'Names of the six legs, in leg order (joint names '
              'in JointState messages).', [f'leg_{i}' for i in range(1, 7)], size=6,
              read_only=True),
    ParamSpec('leg_min_length', DOUBLE_ARRAY, 'Stroke lower limit of each leg, m.', size=6,
              read_only=True),
    ParamSpec('leg_max_length', DOUBLE_ARRAY, 'Stroke upper limit of each leg, m.', size=6,
              read_only=True),
    ParamSpec('base_joint_axes', DOUBLE_ARRAY, 'Neutral axis of each base joint in the base '
              'frame (x, y, z each; normalised).', [0.0, 0.0, 1.0] * 6, size=18,
              read_only=True),
    ParamSpec('platform_joint_axes', DOUBLE_ARRAY, 'Neutral axis of each platform joint in '
              'the platform frame, pointing towards the base (normalised).',
              [0.0, 0.0, -1.0] * 6, size=18, read_only=True),
    ParamSpec('base_joint_max_angle', DOUBLE, 'Cone half-angle of the base joints: largest '
              'angle between a leg and its base joint axis, rad (pi: unlimited).', math.pi,
              low=1e-6, high=math.pi, read_only=True),
    ParamSpec('platform_joint_max_angle', DOUBLE, 'Cone half-angle of the platform joints, '
              'rad (pi: unlimited).', math.pi, low=1e-6, high=math.pi, read_only=True),
    ParamSpec('home_pose', DOUBLE_ARRAY, 'Home pose of the platform frame in the base frame: '
              'x, y, z (m), qx, qy, qz, qw.', size=7, read_only=True),
    ParamSpec('base_frame', STRING, 'Frame id of the base frame B.', 'base', read_only=True),
    ParamSpec('platform_frame', STRING, 'Frame id of the platform frame P.', 'platform',
              read_only=True),
)


class ConfigError(ValueError):
    """A params file or parameter set that cannot be used; the message says why."""


def load_params_file(path, node_name: str | None = None) -> dict:
    """
    Parameters of a ROS 2 params file, as a flat dict.

    Sections are merged in file order: ``/**`` first, then the section of ``node_name``
    (with or without a leading slash), or every other section when no name is given.
    """
    try:
        with open(path, encoding='utf-8') as f:
            data = yaml.safe_load(f)
    except OSError as err:
        raise ConfigError(f'{path}: cannot read: {err.strerror}') from err
    except yaml.YAMLError as err:
        raise ConfigError(f'{path}: not valid YAML: {err}') from err
    if not isinstance(data, dict):
        raise ConfigError(f'{path}: expected a mapping of node names to ros__parameters')
    sections = [data['/**']] if '/**' in data else []
    for key, value in data.items():
        if key == '/**':
            continue
        if node_name is None or key.lstrip('/') == node_name.lstrip('/'):
            sections.append(value)
    params: dict = {}
    for section in sections:
        if not isinstance(section, dict) or not isinstance(section.get('ros__parameters'),
                                                           dict):
            raise ConfigError(f'{path}: every section needs a "ros__parameters" mapping')
        params.update(section['ros__parameters'])
    if not params:
        raise ConfigError(f'{path}: no ros__parameters found')
    return params


def check_types(params: dict, specs) -> list:
    """
    Problems a ROS node would refuse at start-up: wrong types, sizes and ranges.

    Integers where doubles are expected are reported, because rclpy does not coerce them
    (write ``1.0``, not ``1``). Returns a list of messages (empty when all is well).
    """
    problems = []
    for spec in specs:
        if spec.name not in params:
            continue
        value = params[spec.name]
        where = f'{spec.name}'
        if spec.kind in (DOUBLE_ARRAY, STRING_ARRAY):
            if not isinstance(value, list):
                problems.append(f'{where}: expected a list, got {value!r}')
                continue
            item = float if spec.kind == DOUBLE_ARRAY else str
            for k, v in enumerate(value):
                if not isinstance(v, item) or isinstance(v, bool):
                    hint = ' (write 1.0, not 1)' if isinstance(v, int) else ''
                    problems.append(f'{where}[{k}]: expected a {item.__name__}, got {v!r}'
                                    f'{hint}')
                    break
            if spec.size is not None and len(value) != spec.size:
                problems.append(f'{where}: expected {spec.size} values, got {len(value)}')
        elif spec.kind == DOUBLE:
            if not isinstance(value, float):
                hint = ' (write 1.0, not 1)' if isinstance(value, int) else ''
                problems.append(f'{where}: expected a float, got {value!r}{hint}')
            elif not (spec.low is None or spec.low <= value) or not (
                    spec.high is None or value <= spec.high):
                problems.append(f'{where}: {value!r} is outside [{spec.low}, {spec.high}]')
        elif spec.kind == INTEGER and (not isinstance(value, int) or isinstance(value, bool)):
            problems.append(f'{where}: expected an integer, got {value!r}')
        elif spec.kind == STRING and not isinstance(value, str):
            problems.append(f'{where}: expected a string, got {value!r}')
        elif spec.kind == BOOL and not isinstance(value, bool):
            problems.append(f'{where}: expected true or false, got {value!r}')
    return problems


def unknown_parameters(params: dict, specs) -> list:
    """Messages for keys that no spec knows, with the closest known name as a hint."""
    known = [s.name for s in specs]
    out = []
    for key in params:
        if key not in known and not key.startswith(('qos_overrides', 'use_sim_time')):
            close = difflib.get_close_matches(key, known, n=1)
            hint = f' (did you mean {close[0]}?)' if close else ''
            out.append(f'{key}: unknown parameter{hint}')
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


def stewart_geometry_from_parameters(params: dict) -> StewartGeometry:
    """
    Build the hexapod geometry from a flat parameter dict (ROS parameters or YAML).

    :raises GeometryError: naming the missing or invalid parameter.
    """
    return make_stewart_geometry(**factory_arguments(params, GEOMETRY_PARAMETERS))


def geometry_from_file(path) -> StewartGeometry:
    """Load and validate the geometry of a params file (what ``stewart --config`` does)."""
    params = load_params_file(path)
    problems = check_types(params, GEOMETRY_PARAMETERS)
    if problems:
        raise ConfigError(f'{path}: ' + '; '.join(problems))
    mechanism = params.get('mechanism', 'stewart')
    if mechanism != 'stewart':
        raise ConfigError(f'{path}: mechanism: unknown mechanism {mechanism!r}')
    try:
        return stewart_geometry_from_parameters(params)
    except GeometryError as err:
        raise ConfigError(f'{path}: {err}') from err
