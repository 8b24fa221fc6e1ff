# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The hexapod's parameter schema and its geometry built from parameters or a params file."""

import math

from stewart_ros.core.hexapod.geometry import make_stewart_geometry, StewartGeometry
from stewart_ros.core.params import (build_from_file, DOUBLE, DOUBLE_ARRAY, factory_arguments,
                                     LENGTH_BOUND, MECHANISM_PARAMETER, ParamSpec, STRING,
                                     STRING_ARRAY)

GEOMETRY_PARAMETERS = (
    MECHANISM_PARAMETER,
    ParamSpec('base_joints', DOUBLE_ARRAY, 'Base joint points b_1..b_6 in the base frame '
              '(x, y, z each), m.', size=18, low=-LENGTH_BOUND, high=LENGTH_BOUND,
              read_only=True),
    ParamSpec('platform_joints', DOUBLE_ARRAY, 'Platform joint points a_1..a_6 in the '
              'platform frame (x, y, z each), m. Pairwise equal points give the 6-3 class.',
              size=18, low=-LENGTH_BOUND, high=LENGTH_BOUND, read_only=True),
    ParamSpec('leg_names', STRING_ARRAY, 'Names of the six legs, in leg order (joint names '
              'in JointState messages).', [f'leg_{i}' for i in range(1, 7)], size=6,
              read_only=True),
    ParamSpec('leg_min_length', DOUBLE_ARRAY, 'Stroke lower limit of each leg, m.', size=6,
              low=0.0, high=LENGTH_BOUND, read_only=True),
    ParamSpec('leg_max_length', DOUBLE_ARRAY, 'Stroke upper limit of each leg, m.', size=6,
              low=0.0, high=LENGTH_BOUND, read_only=True),
    ParamSpec('base_joint_axes', DOUBLE_ARRAY, 'Neutral axis of each base joint in the base '
              'frame (x, y, z each; normalised).', [0.0, 0.0, 1.0] * 6, size=18,
              low=-LENGTH_BOUND, high=LENGTH_BOUND, read_only=True),
    ParamSpec('platform_joint_axes', DOUBLE_ARRAY, 'Neutral axis of each platform joint in '
              'the platform frame, pointing towards the base (normalised).',
              [0.0, 0.0, -1.0] * 6, size=18, low=-LENGTH_BOUND, high=LENGTH_BOUND,
              read_only=True),
    ParamSpec('base_joint_max_angle', DOUBLE, 'Cone half-angle of the base joints: largest '
              'angle between a leg and its base joint axis, rad (pi: unlimited).', math.pi,
              low=1e-6, high=math.pi, read_only=True),
    ParamSpec('platform_joint_max_angle', DOUBLE, 'Cone half-angle of the platform joints, '
              'rad (pi: unlimited).', math.pi, low=1e-6, high=math.pi, read_only=True),
    ParamSpec('home_pose', DOUBLE_ARRAY, 'Home pose of the platform frame in the base frame: '
              'x, y, z (m), qx, qy, qz, qw.', size=7, low=-LENGTH_BOUND, high=LENGTH_BOUND,
              read_only=True),
    ParamSpec('base_frame', STRING, 'Frame id of the base frame B.', 'base', read_only=True),
    ParamSpec('platform_frame', STRING, 'Frame id of the platform frame P.', 'platform',
              read_only=True),
)


def stewart_geometry_from_parameters(params: dict) -> StewartGeometry:
    """
    Build the hexapod geometry from a flat parameter dict (ROS parameters or YAML).

    :raises GeometryError: naming the missing or invalid parameter.
    """
    return make_stewart_geometry(**factory_arguments(params, GEOMETRY_PARAMETERS))


def geometry_from_file(path) -> StewartGeometry:
    """Load and validate the geometry of a params file (what ``stewart --config`` does)."""
    return build_from_file(path, GEOMETRY_PARAMETERS, stewart_geometry_from_parameters,
                           mechanism='stewart')
