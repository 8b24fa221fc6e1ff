# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Public parameter schema of a 3-PRS mechanism and building its geometry from parameters.

The parameters are flat, ROS-style (``/**: ros__parameters:``, see
``config/prs3_li_xu2005.yaml``); the schema reuses :class:`~stewart_ros.core.params.ParamSpec`
so nodes can declare them with descriptors and ``stewart check-config`` can type-check them.
"""

import math

from stewart_ros.core.params import (build_from_file, DOUBLE, DOUBLE_ARRAY, factory_arguments,
                                     GRAVITY_BOUND, INERTIA_BOUND, LENGTH_BOUND, ParamSpec,
                                     STRING, STRING_ARRAY)
from stewart_ros.core.prs3.geometry import make_prs3_geometry, Prs3Geometry
from stewart_ros.core.validation import GeometryError

MECHANISM = '3prs'

PRS3_PARAMETERS = (
    ParamSpec('mechanism', STRING, 'Mechanism type: "3prs" (general 3-PRS, Li & Xu 2005).',
              MECHANISM, read_only=True),
    ParamSpec('base_radius', DOUBLE, 'Radius a of the rail points A_i in the base plane, m.',
              low=1e-6, high=1e3, read_only=True),
    ParamSpec('platform_radius', DOUBLE, 'Circumradius b of the spherical joints B_i on the '
              'platform, m.', low=1e-6, high=1e3, read_only=True),
    ParamSpec('leg_length', DOUBLE, 'Length l of each leg (revolute to spherical joint), m.',
              low=1e-6, high=1e3, read_only=True),
    ParamSpec('rail_angle', DOUBLE, 'Actuator layout angle alpha of the rails from the base '
              'plane (rails rise inward), rad.', low=0.0, high=math.pi, read_only=True),
    ParamSpec('slider_min', DOUBLE_ARRAY, 'Stroke lower limit of each slider position d_i '
              '(from A_i along the rail), m.', size=3, low=-LENGTH_BOUND, high=LENGTH_BOUND,
              read_only=True),
    ParamSpec('slider_max', DOUBLE_ARRAY, 'Stroke upper limit of each slider position, m.',
              size=3, low=-LENGTH_BOUND, high=LENGTH_BOUND, read_only=True),
    ParamSpec('platform_mass', DOUBLE, 'Mass of the platform (centre of mass at P), kg.', 0.0,
              low=0.0, high=1e6, read_only=True),
    ParamSpec('slider_mass', DOUBLE, 'Mass of each slider, kg.', 0.0, low=0.0, high=1e6,
              read_only=True),
    ParamSpec('leg_mass', DOUBLE, 'Mass of each leg (uniform slender rod), kg.', 0.0,
              low=0.0, high=1e6, read_only=True),
    ParamSpec('platform_inertia', DOUBLE_ARRAY, 'Inertia tensor of the platform about its '
              'centre of mass in platform axes, row-major, kg m^2.', [0.0] * 9, size=9,
              low=-INERTIA_BOUND, high=INERTIA_BOUND, read_only=True),
    ParamSpec('gravity', DOUBLE_ARRAY, 'Gravity acceleration in the base frame, m/s^2.',
              [0.0, 0.0, -9.80665], size=3, low=-GRAVITY_BOUND, high=GRAVITY_BOUND,
              read_only=True),
    ParamSpec('leg_names', STRING_ARRAY, 'Names of the three sliders, in limb order (azimuths '
              '0, 120, 240 degrees).', ['leg_1', 'leg_2', 'leg_3'], size=3, read_only=True),
    ParamSpec('base_frame', STRING, 'Frame id of the base frame B.', 'base', read_only=True),
    ParamSpec('platform_frame', STRING, 'Frame id of the platform frame P.', 'platform',
              read_only=True),
    ParamSpec('home_pose', DOUBLE_ARRAY, 'Home pose of P in B: x, y, z (m), qx, qy, qz, qw. '
              'Only z and the tilts are free; x, y and the yaw must match the constraints.',
              size=7, low=-LENGTH_BOUND, high=LENGTH_BOUND, read_only=True),
)


def prs3_geometry_from_parameters(params: dict) -> Prs3Geometry:
    """
    Build the 3-PRS geometry from a flat parameter dict (ROS parameters or YAML).

    :raises GeometryError: naming the missing or invalid parameter.
    """
    mechanism = params.get('mechanism', MECHANISM)
    if mechanism != MECHANISM:
        raise GeometryError('mechanism', f'expected {MECHANISM!r}, got {mechanism!r}')
    return make_prs3_geometry(**factory_arguments(params, PRS3_PARAMETERS))


def prs3_geometry_from_file(path) -> Prs3Geometry:
    """
    Load, type-check and validate the 3-PRS geometry of a params file.

    :raises ConfigError: with the file name and every reason (also when the file describes
        another mechanism).
    """
    return build_from_file(path, PRS3_PARAMETERS, prs3_geometry_from_parameters,
                           mechanism=MECHANISM)
