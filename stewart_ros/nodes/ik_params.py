# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Parameters of ``ik_node`` beyond the shared geometry (pure data, no ROS import).

Besides its own, the node declares every parameter of the motion layer
(:data:`~stewart_ros.core.motion.params.MOTION_PARAMETERS`: the mode, the frames, the
Cartesian soft limits, the bounds of a move) and two of the move mode's stream.
"""

from stewart_ros.core.motion.moves import MotionError, MotionGenerator
from stewart_ros.core.motion.params import (motion_config_from_parameters,
                                            MOTION_PARAMETER_NAMES, MOTION_PARAMETERS,
                                            MotionConfig, MotionParameterError, MOVE)
from stewart_ros.core.params import DOUBLE, INTEGER, ParamSpec, Problem

PARAMETERS = (
    ParamSpec('quaternion_tolerance', DOUBLE, 'Largest accepted | |q| - 1 | of a target '
              'orientation; accepted quaternions are normalised.', 1e-3, low=1e-9, high=0.5),
    ParamSpec('twist_timeout', DOUBLE, 'A target_twist older than this (s, node clock) is '
              'not used for leg rates.', 0.1, low=0.0, high=3600.0),
    ParamSpec('diagnostics_period', DOUBLE, 'Period of the /diagnostics status, s.', 1.0,
              low=0.01, high=3600.0),
    ParamSpec('warn_throttle_period', DOUBLE, 'Smallest interval between two warnings about '
              'rejected targets, s.', 1.0, low=0.0, high=3600.0),
    ParamSpec('qos_depth', INTEGER, 'History depth of the command and setpoint topics.', 10,
              low=1, high=10000, read_only=True),
) + MOTION_PARAMETERS + (
    ParamSpec('move_plan_lead', DOUBLE, 'Move mode: a target that arrives during a motion is '
              'planned and pre-checked in a worker thread while the stream goes on, and takes '
              'over this long (s) after it arrived (doubled and tried again if planning took '
              'longer); 0: planned in the target callback from the current cycle (the stream '
              'waits for the pre-check; what lock-step simulated time needs). A target at rest '
              'is always planned in the callback.', 0.02, low=0.0, high=1.0),
    ParamSpec('commanded_trajectory_decimation', INTEGER, 'Move mode: commanded_trajectory '
              '(the setpoint for dynamics_node) is published every this many command cycles, '
              'when it has a subscriber.', 1, low=1, high=10000),
)

#: Names of the parameters that may change only while no motion runs (the rest: any time).
MOTION_NAMES = MOTION_PARAMETER_NAMES


def motion_config(values: dict, mechanism) -> MotionConfig:
    """
    Build the motion configuration the parameters describe, as ``ik_node`` does.

    :param values: every parameter of the node (coerced, defaults filled in).
    :raises MotionParameterError: naming the first bad parameter, ``work_frame`` or
        ``tool_frame`` when it is the base frame id (a target in it is a platform pose), or
        ``work_frame_pose`` when the mechanism cannot follow targets in these frames (a
        3-PRS whose work z axis is horizontal).
    """
    config = motion_config_from_parameters(values, len(mechanism.actuator_names))
    base = mechanism.geometry.base_frame
    for name in ('work_frame', 'tool_frame'):
        if getattr(config, name) == base:
            raise MotionParameterError(name, f'{base!r} is the base frame id (a target in it '
                                       'is a platform pose)')
    try:
        mechanism.move_space(config)
    except ValueError as err:
        raise MotionParameterError('work_frame_pose', str(err).split(': ', 1)[-1]) from err
    return config


def start_generator(config: MotionConfig, mechanism, position=None,
                    quaternion=None) -> MotionGenerator:
    """
    Return the motion generator of move mode, at rest at a platform pose (default: home).

    :raises MotionParameterError: naming ``motion_mode`` when the pose violates a limit
        (the strokes, or the Cartesian soft limits): no move could start from it.
    """
    try:
        return MotionGenerator(mechanism, config, position=position, quaternion=quaternion)
    except (MotionError, ValueError) as err:
        raise MotionParameterError('motion_mode', f'move mode cannot start at the commanded '
                                   f'pose: {err}') from err


def check(values: dict, mechanism) -> list:
    """
    Return what ``ik_node`` refuses at start-up beyond the schema (empty when all is well).

    The motion parameters (frames, soft limits, bounds, as
    :func:`~stewart_ros.core.motion.params.motion_config_from_parameters` checks them) and,
    in move mode, the start of the motion at the home pose.

    :returns: :class:`~stewart_ros.core.params.Problem` list.
    """
    try:
        config = motion_config(values, mechanism)
        if config.mode == MOVE:
            start_generator(config, mechanism)
    except MotionParameterError as err:
        return [Problem(str(err), err.parameter)]
    return []
