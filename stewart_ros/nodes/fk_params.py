# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Parameters of ``fk_node`` beyond the shared geometry (pure data, no ROS import)."""

from stewart_ros.core.motion.frames import frames_from_values
from stewart_ros.core.motion.params import (FRAME_QUATERNION_TOLERANCE, LEG_MAX_SPEED,
                                            MOTION_SPECS)
from stewart_ros.core.params import (BOOL, ConfigError, DOUBLE, DOUBLE_ARRAY, INTEGER,
                                     LENGTH_BOUND, ParamSpec, Problem, STRING)
from stewart_ros.core.pose import PoseError
from stewart_ros.core.tracking import FKTracker

PARAMETERS = (
    ParamSpec('fk_method', STRING, 'Forward kinematics: "auto" (closed form for a 6-3 '
              'platform, Newton otherwise), "closed_form" (6-3 only) or "newton".', 'auto',
              read_only=True),
    ParamSpec('fk_delta_floor', DOUBLE, 'Smallest radius of the neighbourhood of the '
              'previous pose in which a solution is accepted, m (pose metric: translation + '
              'rotation angle x characteristic length); covers measurement noise.', 1e-3,
              low=0.0, high=10.0, read_only=True),
    ParamSpec('fk_delta_margin', DOUBLE, 'Factor on the first-order pose change of the '
              'measured actuator motion since the last accepted pose (|J^-1 dL|, pose '
              'metric).', 2.0, low=0.0, high=1000.0, read_only=True),
    LEG_MAX_SPEED,
    ParamSpec('fk_track_timeout', DOUBLE, 'After this long without an accepted measurement '
              '(s, from the stamps) the pose is re-acquired by the start-up rule.', 0.5,
              low=1e-3, high=3600.0, read_only=True),
    ParamSpec('fk_stamp_tolerance', DOUBLE, 'How far the stamp of a joint_states may lead '
              'its arrival beyond the largest lead of the stream so far (its least delayed '
              'message), s; a stamp that is not later than the last used one or leads '
              'further is refused.', 0.1, low=0.0, high=3600.0, read_only=True),
    ParamSpec('fk_stale_timeout', DOUBLE, 'Diagnostics report STALE when no joint_states '
              'arrived for this long (steady clock, s).', 0.5, low=1e-3, high=3600.0),
    ParamSpec('fk_acquisition_margin', DOUBLE, 'At start-up, how much farther from home (m, '
              'pose metric) the second admissible mode must be for the nearest to be '
              'taken.', 0.01, low=0.0, high=100.0, read_only=True),
    ParamSpec('fk_initial_pose', DOUBLE_ARRAY, 'Known start pose x, y, z (m), qx, qy, qz, '
              'qw; empty: acquire by the start-up rule (limits, the home side of the base, '
              'nearest to home, unique).', [], low=-LENGTH_BOUND, high=LENGTH_BOUND,
              read_only=True),
    ParamSpec('fk_newton_tolerance', DOUBLE, 'Newton convergence tolerance on the leg '
              'lengths, m.', 1e-10, low=1e-15, high=1e-2, read_only=True),
    ParamSpec('fk_newton_max_iterations', INTEGER, 'Newton iteration limit per measurement.',
              20, low=1, high=1000, read_only=True),
    ParamSpec('fk_default_period', DOUBLE, 'Cycle time assumed for unstamped joint_states '
              'that arrive at the same instant, s.', 0.01, low=1e-6, high=10.0, read_only=True),
    ParamSpec('diagnostics_period', DOUBLE, 'Period of the /diagnostics status, s.', 1.0,
              low=0.01, high=3600.0),
    ParamSpec('warn_throttle_period', DOUBLE, 'Smallest interval between two warnings about '
              'rejected measurements, s.', 1.0, low=0.0, high=3600.0),
    ParamSpec('publish_tf', BOOL, 'Broadcast on TF: base_frame -> platform_frame on /tf with '
              'each estimate of status ok (stamp of the measurement), and platform_frame -> '
              'tool_frame on /tf_static (tool_frame_pose; identity by default). Where '
              'tf2_ros cannot be imported (the ROS 2 Jazzy wheels on PyPI lack it) nothing '
              'is broadcast, and the start-up log line and the diagnostics say so.', True,
              read_only=True),
    # The frames of the motion layer: estimated_tool_pose is the tool pose in W.
    MOTION_SPECS['work_frame_pose'], MOTION_SPECS['work_frame'],
    MOTION_SPECS['tool_frame_pose'], MOTION_SPECS['tool_frame'],
)

#: Accepted values of ``fk_method``.
FK_METHODS = ('auto', 'closed_form', 'newton')

#: Condition numbers above this make the diagnostics warn (near a singular pose), and no twist
#: is estimated from leg rates there (the pose, and so the Jacobian, is not accurate enough).
CONDITION_WARNING = 1e4


#: Tracker keyword arguments given by the parameter ``fk_<name>``.
_TRACKER_OPTIONS = ('delta_floor', 'delta_margin', 'track_timeout', 'acquisition_margin',
                    'newton_tolerance', 'newton_max_iterations')


def tracker_options(values: dict) -> dict:
    """
    Keyword arguments of :class:`~stewart_ros.core.tracking.FKTracker` from the parameters.

    :param values: every parameter of :data:`PARAMETERS` (coerced, defaults filled in).
    :raises ConfigError: naming ``fk_method`` or ``fk_initial_pose``.
    """
    method = values['fk_method']
    if method not in FK_METHODS:
        raise ConfigError(f'fk_method: {method!r} is not one of {", ".join(FK_METHODS)}',
                          parameter='fk_method')
    initial = list(values['fk_initial_pose'])
    if initial and len(initial) != 7:
        raise ConfigError(f'fk_initial_pose: expected 7 values (x, y, z, qx, qy, qz, qw) or '
                          f'none, got {len(initial)}', parameter='fk_initial_pose')
    options = {'method': method, 'max_actuator_speed': list(values['leg_max_speed']),
               'initial_pose': (initial[:3], initial[3:]) if initial else None}
    for option in _TRACKER_OPTIONS:
        options[option] = values[f'fk_{option}']
    return options


def make_tracker(values: dict, mechanism) -> FKTracker:
    """
    Build the tracker the parameters describe, as ``fk_node`` does.

    :raises ConfigError: naming the parameter (``fk_method``, ``fk_initial_pose``) or, for
        the tracker's own checks, with no parameter named.
    """
    options = tracker_options(values)
    try:
        # The mechanism refuses a method it does not have (ValueError naming fk_method).
        mechanism.fk_backend(method=options['method'],
                             newton_tolerance=options['newton_tolerance'],
                             newton_max_iterations=options['newton_max_iterations'])
    except ValueError as err:
        raise ConfigError(str(err), parameter='fk_method') from err
    try:
        return FKTracker(mechanism, **options)
    except PoseError as err:
        raise ConfigError(f'fk_initial_pose: {err}', parameter='fk_initial_pose',
                          reason=str(err)) from err
    except ValueError as err:
        raise ConfigError(str(err)) from err


def make_frames(values: dict):
    """
    Build the work and tool frames of ``estimated_tool_pose`` from the parameters.

    :raises PoseError: naming ``work_frame_pose`` or ``tool_frame_pose``.
    """
    return frames_from_values(values['work_frame_pose'], values['tool_frame_pose'],
                              norm_tolerance=FRAME_QUATERNION_TOLERANCE)


def check(values: dict, mechanism) -> list:
    """
    Return what ``fk_node`` refuses at start-up beyond the schema (empty when all is well).

    Builds the tracker as the node does (method for this geometry, initial pose), and the
    frames of the tool pose.

    :param values: every parameter, coerced, defaults filled in.
    :param mechanism: the validated :mod:`stewart_ros.core.mechanism` adapter.
    :returns: :class:`~stewart_ros.core.params.Problem` list.
    """
    problems = []
    try:
        make_tracker(values, mechanism)
    except ConfigError as err:
        problems.append(Problem.of(err))
    try:
        make_frames(values)
    except PoseError as err:
        problems.append(Problem.of(err))
    return problems
