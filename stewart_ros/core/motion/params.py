# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Parameters of the motion layer (frames, Cartesian soft limits, moves) and their validation.

:data:`MOTION_PARAMETERS` are :class:`~stewart_ros.core.params.ParamSpec` objects for a node
to declare (descriptions with units, ranges); :func:`motion_config_from_parameters` checks a
flat parameter dict and builds the frozen :class:`MotionConfig` the motion generator takes,
raising :class:`MotionParameterError` naming the first bad parameter;
:func:`motion_config_from_file_values` does the same for values as a params file types them
(the ``stewart`` commands).
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.motion.cartesian_limits import cartesian_limits, CartesianLimits
from stewart_ros.core.motion.frames import (BASE, Frames, frames_from_values, IDENTITY_POSE, TOOL,
                                            WORK)
from stewart_ros.core.params import (check_values, ConfigError, DOUBLE, DOUBLE_ARRAY, ParamSpec,
                                     STRING)
from stewart_ros.core.pose import PoseError

SERVO = 'servo'
MOVE = 'move'
MOTION_MODES = (SERVO, MOVE)

#: Largest accepted | |q| - 1 | of the frame quaternions (they are normalised).
FRAME_QUATERNION_TOLERANCE = 1e-6

_INF = math.inf

#: The actuators' speed bound, shared by ik_node (moves) and fk_node (its jump check): one
#: spec, read-only (it describes the actuators; fk_node builds its tracker with it).
LEG_MAX_SPEED = ParamSpec(
    'leg_max_speed', DOUBLE_ARRAY, 'Largest speed of each actuator, m/s: one value for all '
    'or one per actuator (.inf: no bound). ik_node (move mode) slows down a move that would '
    'exceed it; fk_node refuses a measurement in which an actuator moved farther since the '
    'last accepted one than this speed allows (a jump).', [1.0], low=1e-9, high=_INF,
    read_only=True)

MOTION_PARAMETERS = (
    ParamSpec('motion_mode', STRING, 'How target_pose is followed: "servo" (each target '
              'commanded at once, as today) or "move" (a smooth, jerk-limited move from the '
              'commanded state to each target, checked against every limit before it '
              'starts, streamed at command_rate).', SERVO),
    ParamSpec('command_rate', DOUBLE, 'Rate of the move-mode command stream, Hz; each '
              'cycle advances the motion by 1 / command_rate.', 1000.0, low=1.0,
              high=10000.0, read_only=True),
    ParamSpec('work_frame_pose', DOUBLE_ARRAY, 'Pose of the work frame W in the base frame: '
              'x, y, z (m), qx, qy, qz, qw. Targets in W and the Cartesian limits are poses '
              'of the tool frame in W.', list(IDENTITY_POSE), size=7),
    ParamSpec('work_frame', STRING, 'Frame id of the work frame W: a target_pose in it is '
              'the pose of the tool frame in W.', 'work'),
    ParamSpec('tool_frame_pose', DOUBLE_ARRAY, 'Pose of the tool frame T in the platform '
              'frame: x, y, z (m), qx, qy, qz, qw. Its origin is the pivot: rotations of '
              'the tool turn about it.', list(IDENTITY_POSE), size=7),
    ParamSpec('tool_frame', STRING, 'Frame id of the tool frame T: a target_pose in it is '
              'the new tool frame in the commanded one (a move relative to the tool).',
              'tool'),
    ParamSpec('cartesian_x_range', DOUBLE_ARRAY, 'Soft limits [min, max] of the tool origin '
              'x in the work frame, m (-.inf, .inf: none).', [-_INF, _INF], size=2),
    ParamSpec('cartesian_y_range', DOUBLE_ARRAY, 'Soft limits [min, max] of the tool origin '
              'y in the work frame, m (-.inf, .inf: none).', [-_INF, _INF], size=2),
    ParamSpec('cartesian_z_range', DOUBLE_ARRAY, 'Soft limits [min, max] of the tool origin '
              'z in the work frame, m (-.inf, .inf: none).', [-_INF, _INF], size=2),
    ParamSpec('cartesian_max_radius', DOUBLE, 'Largest distance of the tool origin from the '
              'work z axis (with cartesian_z_range: a cylinder), m (.inf: none).', _INF,
              low=0.0, high=_INF),
    ParamSpec('cartesian_max_tilt', DOUBLE, 'Largest angle between the tool z axis and the '
              'work z axis, rad (pi: none).', math.pi, low=0.0, high=math.pi),
    ParamSpec('cartesian_yaw_range', DOUBLE_ARRAY, 'Soft limits [min, max] of the tool yaw '
              'about the work z axis (the twist angle of the swing-twist decomposition), '
              'rad, within [-pi, pi] ([-pi, pi]: none).', [-math.pi, math.pi], size=2),
    ParamSpec('max_linear_velocity', DOUBLE, 'Largest speed of the tool origin in a move, '
              'm/s.', 0.1, low=1e-6, high=100.0),
    ParamSpec('max_linear_acceleration', DOUBLE, 'Largest acceleration of the tool origin in '
              'a move, m/s^2.', 1.0, low=1e-6, high=1e4),
    ParamSpec('max_linear_jerk', DOUBLE, 'Largest jerk of the tool origin in a move, m/s^3.',
              10.0, low=1e-6, high=1e6),
    ParamSpec('max_angular_velocity', DOUBLE, 'Largest angular speed of the tool in a move, '
              'rad/s.', 0.5, low=1e-6, high=100.0),
    ParamSpec('max_angular_acceleration', DOUBLE, 'Largest angular acceleration of the tool '
              'in a move, rad/s^2.', 5.0, low=1e-6, high=1e4),
    ParamSpec('max_angular_jerk', DOUBLE, 'Largest angular jerk of the tool in a move (of '
              'its rotation vector), rad/s^3.', 50.0, low=1e-6, high=1e6),
    LEG_MAX_SPEED,
    ParamSpec('leg_max_acceleration', DOUBLE_ARRAY, 'Largest acceleration of each actuator, '
              'm/s^2: one value for all or one per actuator (.inf: no bound). A move that '
              'would exceed it is slowed down.', [10.0], low=1e-9, high=_INF),
    ParamSpec('move_min_scale', DOUBLE, 'Smallest uniform slow-down s of a move for the '
              'actuator and Cartesian speed limits (velocity, acceleration and jerk limits '
              'scaled by s, s^2, s^3); a move that needs a smaller s is refused.', 0.01,
              low=1e-4, high=1.0),
    ParamSpec('move_max_duration', DOUBLE, 'Longest accepted move, s: every command cycle of '
              'a move is checked before it starts, so a longer move is refused rather than '
              'pre-checked for minutes (and so is one of more than 600000 command cycles, '
              'whatever the duration).', 600.0, low=0.001, high=86400.0),
)


class MotionParameterError(ValueError):
    """An invalid motion parameter; ``parameter`` names it, ``reason`` says why."""

    def __init__(self, parameter: str, message: str):
        super().__init__(f'{parameter}: {message}')
        self.parameter = self.field = parameter
        self.reason = message


@dataclass(frozen=True)
class KinematicLimits:
    """
    Bounds of a move's tool motion (magnitudes, all positive and finite).

    :ivar linear: ``(velocity, acceleration, jerk)`` of the tool origin, m/s, m/s^2, m/s^3.
    :ivar angular: ``(velocity, acceleration, jerk)`` of the tool rotation, rad/s, rad/s^2,
        rad/s^3.
    """

    linear: tuple = (0.1, 1.0, 10.0)
    angular: tuple = (0.5, 5.0, 50.0)


@dataclass(frozen=True)
class MotionConfig:
    """
    Everything the motion generator needs besides the mechanism.

    :ivar mode: :data:`SERVO` or :data:`MOVE`.
    :ivar command_rate: Hz.
    :ivar frames: work and tool frames.
    :ivar work_frame: frame id of W.
    :ivar tool_frame: frame id of T.
    :ivar cartesian: soft limits of the tool pose in W.
    :ivar kinematic: velocity, acceleration and jerk bounds of a move.
    :ivar leg_max_speed: one bound per actuator, m/s (inf: none).
    :ivar leg_max_acceleration: one bound per actuator, m/s^2 (inf: none).
    :ivar min_scale: smallest uniform slow-down before a move is refused.
    :ivar max_duration: longest accepted move, s.
    """

    mode: str = SERVO
    command_rate: float = 1000.0
    frames: Frames = Frames()
    work_frame: str = 'work'
    tool_frame: str = 'tool'
    cartesian: CartesianLimits = CartesianLimits()
    kinematic: KinematicLimits = KinematicLimits()
    leg_max_speed: tuple = (1.0,) * 6
    leg_max_acceleration: tuple = (10.0,) * 6
    min_scale: float = 0.01
    max_duration: float = 600.0

    @property
    def period(self) -> float:
        """Return the command period, s."""
        return 1.0 / self.command_rate

    def frame_kind(self, frame_id: str, base_frame: str) -> str:
        """
        Which frame a target's ``frame_id`` names.

        :returns: :data:`~stewart_ros.core.motion.frames.BASE` (``base_frame`` or empty),
            :data:`~stewart_ros.core.motion.frames.WORK` (``work_frame``) or
            :data:`~stewart_ros.core.motion.frames.TOOL` (``tool_frame``).
        :raises ValueError: for any other frame id.
        """
        if not frame_id or frame_id == base_frame:
            return BASE
        if frame_id == self.work_frame:
            return WORK
        if frame_id == self.tool_frame:
            return TOOL
        raise ValueError(f'frame "{frame_id}" is none of the base frame "{base_frame}", the '
                         f'work frame "{self.work_frame}" and the tool frame '
                         f'"{self.tool_frame}"')

    def cartesian_violations(self, position, quaternion) -> tuple:
        """Cartesian soft limits the platform pose ``X_BP`` violates (its tool pose in W)."""
        if not self.cartesian.active:
            return ()
        return self.cartesian.check(*self.frames.tool_pose(tuple(position), tuple(quaternion)))

    def within_cartesian(self, positions, quaternions, *, margin: float = 0.0) -> np.ndarray:
        """Which of N platform poses (rows) keep their tool pose within the soft limits."""
        if not self.cartesian.active:
            return np.ones(len(np.asarray(positions).reshape(-1, 3)), dtype=bool)
        return self.cartesian.within(*self.frames.tool_poses(positions, quaternions),
                                     margin=margin)


def _get(params: dict, spec: ParamSpec):
    return params.get(spec.name, spec.default)


def _positive(name: str, value, *, allow_inf: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError) as err:
        raise MotionParameterError(name, f'expected a number, got {value!r}') from err
    if not (v > 0.0 and (allow_inf or math.isfinite(v))):
        raise MotionParameterError(name, f'{value!r} is not a positive finite number'
                                   if not allow_inf else f'{value!r} is not positive')
    return v


def _per_actuator(name: str, value, count: int) -> tuple:
    try:
        a = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise MotionParameterError(name, f'expected numbers, got {value!r}') from err
    if a.size not in (1, count):
        raise MotionParameterError(name, f'expected 1 or {count} values, got {a.size}')
    for v in a:
        _positive(name, v, allow_inf=True)
    return tuple(float(v) for v in np.broadcast_to(a, (count,)))


def motion_config_from_parameters(params: dict, actuator_count: int) -> MotionConfig:
    """
    Validate the motion parameters of a flat dict and build :class:`MotionConfig`.

    Absent parameters take their defaults.

    :param actuator_count: number of actuators (6 for a hexapod, 3 for a 3-PRS).
    :raises MotionParameterError: naming the parameter and the reason.
    """
    specs = {s.name: s for s in MOTION_PARAMETERS}
    value = {name: _get(params, spec) for name, spec in specs.items()}
    mode = value['motion_mode']
    if mode not in MOTION_MODES:
        raise MotionParameterError('motion_mode', f'{mode!r} is not one of '
                                   f'{", ".join(MOTION_MODES)}')
    rate = _positive('command_rate', value['command_rate'])
    if not 1.0 <= rate <= 10000.0:
        raise MotionParameterError('command_rate', f'{rate!r} Hz is outside [1, 10000]')
    try:
        frames = frames_from_values(value['work_frame_pose'], value['tool_frame_pose'],
                                    norm_tolerance=FRAME_QUATERNION_TOLERANCE)
    except PoseError as err:
        raise MotionParameterError(err.field, err.reason) from err
    for name in ('work_frame', 'tool_frame'):
        if not isinstance(value[name], str) or not value[name]:
            raise MotionParameterError(name, f'expected a non-empty frame id, got '
                                       f'{value[name]!r}')
    if value['work_frame'] == value['tool_frame']:
        raise MotionParameterError('tool_frame', f'{value["tool_frame"]!r} is also the work '
                                   'frame id')
    names = {'x_range': 'cartesian_x_range', 'y_range': 'cartesian_y_range',
             'z_range': 'cartesian_z_range', 'max_radius': 'cartesian_max_radius',
             'max_tilt': 'cartesian_max_tilt', 'yaw_range': 'cartesian_yaw_range'}
    try:
        limits = cartesian_limits(**{k: value[v] for k, v in names.items()}, names=names)
    except ConfigError as err:
        raise MotionParameterError(err.parameter, err.reason) from err
    kinematic = KinematicLimits(
        tuple(_positive(f'max_linear_{k}', value[f'max_linear_{k}'])
              for k in ('velocity', 'acceleration', 'jerk')),
        tuple(_positive(f'max_angular_{k}', value[f'max_angular_{k}'])
              for k in ('velocity', 'acceleration', 'jerk')))
    min_scale = _positive('move_min_scale', value['move_min_scale'])
    if min_scale > 1.0:
        raise MotionParameterError('move_min_scale', f'{min_scale!r} is above 1')
    max_duration = _positive('move_max_duration', value['move_max_duration'])
    return MotionConfig(
        mode=mode, command_rate=rate, frames=frames, work_frame=value['work_frame'],
        tool_frame=value['tool_frame'], cartesian=limits, kinematic=kinematic,
        leg_max_speed=_per_actuator('leg_max_speed', value['leg_max_speed'], actuator_count),
        leg_max_acceleration=_per_actuator('leg_max_acceleration',
                                           value['leg_max_acceleration'], actuator_count),
        min_scale=min_scale, max_duration=max_duration)


def motion_config_from_file_values(params: dict, actuator_count: int) -> MotionConfig:
    """
    Build :class:`MotionConfig` from a params file's values, typed as rcl types them.

    Each motion parameter given is first checked against its declaration, as a node that
    declares it would (an integer where a float is meant is that float; a string, a
    boolean or a list of the wrong size is refused), then the whole set goes through
    :func:`motion_config_from_parameters`. Other keys of ``params`` are ignored.

    :raises MotionParameterError: naming the first bad parameter (``name[k]`` for an
        element of a list).
    """
    values, problems = check_values(params, MOTION_PARAMETERS)
    if problems:
        name, message = problems[0].split(': ', 1)
        raise MotionParameterError(name, message)
    return motion_config_from_parameters(values, actuator_count)


#: The motion parameters by name, and their names.
MOTION_SPECS = {s.name: s for s in MOTION_PARAMETERS}
MOTION_PARAMETER_NAMES = frozenset(MOTION_SPECS)
