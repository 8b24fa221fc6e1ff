# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Cartesian soft limits and the motion parameters: names, values, vectorised agreement."""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.motion.cartesian_limits import (cartesian_limits, CartesianLimits,
                                                      tilt_and_yaw, tilts_and_yaws)
from stewart_ros.core.motion.frames import BASE, TOOL, WORK
from stewart_ros.core.motion.params import (motion_config_from_parameters, MOTION_PARAMETERS,
                                            MotionParameterError)
from stewart_ros.core.params import check_types

IDENTITY = (0.0, 0.0, 0.0, 1.0)


def swing_twist(tilt, azimuth, yaw):
    """R_z(yaw) then a tilt about the horizontal axis at ``azimuth``, built by scipy."""
    axis = np.array([math.cos(azimuth), math.sin(azimuth), 0.0])
    return (Rotation.from_rotvec(tilt * axis) * Rotation.from_euler('z', yaw)).as_quat()


@pytest.mark.parametrize('seed', range(4))
def test_tilt_and_yaw_of_constructed_orientations(seed):
    rng = np.random.default_rng(seed)
    for _ in range(50):
        tilt, azimuth, yaw = (rng.uniform(0, 3.0), rng.uniform(-math.pi, math.pi),
                              rng.uniform(-3.1, 3.1))
        q = swing_twist(tilt, azimuth, yaw)
        t, y = tilt_and_yaw(*q)
        # independent: the tilt is the angle of R e_z from e_z
        z_axis = Rotation.from_quat(q).apply([0.0, 0.0, 1.0])
        assert t == pytest.approx(math.acos(np.clip(z_axis[2], -1, 1)), abs=1e-7)
        assert t == pytest.approx(tilt, abs=1e-12)
        assert y == pytest.approx(yaw, abs=1e-12)
        # the sign of the quaternion does not matter; yaw applied last gives the same angle
        assert tilt_and_yaw(*(-q)) == pytest.approx((t, y), abs=1e-12)
        q_last = (Rotation.from_euler('z', yaw) * Rotation.from_rotvec(
            tilt * np.array([math.cos(azimuth), math.sin(azimuth), 0.0]))).as_quat()
        assert tilt_and_yaw(*q_last)[1] == pytest.approx(yaw, abs=1e-12)


def test_each_limit_is_named_with_value_bound_and_excess():
    limits = cartesian_limits(x_range=(-0.1, 0.1), y_range=(-0.05, 0.2), z_range=(0.2, 0.4),
                              max_radius=0.15, max_tilt=0.2, yaw_range=(-0.3, 0.5))
    assert limits.check((0.0, 0.0, 0.3), IDENTITY) == ()
    cases = [((0.12, 0.0, 0.3), IDENTITY, {('x_max', 0.12, 0.1)}),
             ((0.0, -0.06, 0.3), IDENTITY, {('y_min', -0.06, -0.05)}),
             ((0.0, 0.0, 0.45), IDENTITY, {('z_max', 0.45, 0.4)}),
             ((0.09, 0.13, 0.3), IDENTITY, {('radius', math.hypot(0.09, 0.13), 0.15)}),
             ((0.0, 0.0, 0.3), swing_twist(0.25, 1.0, 0.0), {('tilt', 0.25, 0.2)}),
             ((0.0, 0.0, 0.3), swing_twist(0.1, 1.0, -0.4), {('yaw_min', -0.4, -0.3)}),
             ((0.0, 0.0, 0.3), swing_twist(0.1, 1.0, 0.6), {('yaw_max', 0.6, 0.5)})]
    for p, q, expected in cases:
        found = limits.check(p, q)
        names = {v.limit for v in found}
        assert names == {e[0] for e in expected}
        for v in found:
            value, bound = next((e[1], e[2]) for e in expected if e[0] == v.limit)
            assert v.leg_name == 'cartesian' and v.leg == -1
            assert v.value == pytest.approx(value, abs=1e-12)
            assert v.bound == bound and v.excess == pytest.approx(abs(value - bound), abs=1e-12)
            assert v.as_dict()['leg'] == 'cartesian'
            assert str(v).startswith(f'cartesian: {v.limit} ')
            assert str(v).endswith(' rad)') == (v.limit in ('tilt', 'yaw_min', 'yaw_max'))
        within = limits.within(np.array([p]), np.array([q]))
        assert not within[0]


def test_vectorised_check_agrees_with_the_single_pose_check():
    limits = cartesian_limits(x_range=(-0.03, 0.04), z_range=(0.25, 0.35), max_radius=0.045,
                              max_tilt=0.15, yaw_range=(-0.2, 0.1))
    rng = np.random.default_rng(7)
    n = 4000
    P = np.c_[rng.uniform(-0.045, 0.05, (n, 2)), rng.uniform(0.24, 0.36, n)]
    P[:100, 0], P[100:200, 2] = 0.04, 0.25          # exactly on a bound: within
    Q = np.array([swing_twist(t, a, y) for t, a, y in zip(
        rng.uniform(0, 0.17, n), rng.uniform(-3, 3, n), rng.uniform(-0.22, 0.12, n))])
    single = np.array([not limits.check(p, q) for p, q in zip(P, Q)])
    assert 0.05 < single.mean() < 0.95
    np.testing.assert_array_equal(limits.within(P, Q), single)
    # with a margin, nothing the vectorised check passes fails the exact one
    np.testing.assert_array_equal(limits.within(P, Q, margin=1e-9) & ~single, False)
    tilt, yaw = tilts_and_yaws(Q)
    np.testing.assert_allclose(np.c_[tilt, yaw], [tilt_and_yaw(*q) for q in Q], atol=1e-15)


def test_no_limit_by_default():
    limits = CartesianLimits()
    assert not limits.active
    q = swing_twist(3.0, 0.3, -3.1)
    assert limits.check((1e6, -1e6, 1e6), q) == ()
    assert limits.within(np.array([[1e6, 0.0, 0.0]]), np.array([q])).all()


def test_motion_parameters_defaults_and_specs():
    config = motion_config_from_parameters({}, 6)
    assert config.mode == 'servo' and config.command_rate == 1000.0
    assert config.period == pytest.approx(1e-3)
    assert not config.cartesian.active
    assert config.leg_max_speed == (1.0,) * 6 and config.leg_max_acceleration == (10.0,) * 6
    defaults = {s.name: s.default for s in MOTION_PARAMETERS}
    assert check_types(defaults, MOTION_PARAMETERS) == []
    for spec in MOTION_PARAMETERS:
        assert spec.description.endswith('.') and len(spec.description) > 30
    assert config.frame_kind('', 'base') == BASE
    assert config.frame_kind('base', 'base') == BASE
    assert config.frame_kind('work', 'base') == WORK
    assert config.frame_kind('tool', 'base') == TOOL
    with pytest.raises(ValueError, match='"map" is none of'):
        config.frame_kind('map', 'base')


def test_motion_parameters_build_the_configuration():
    params = {'motion_mode': 'move', 'command_rate': 500.0,
              'work_frame_pose': [0.1, 0.0, 0.2, 0.0, 0.0, 0.0, 1.0],
              'tool_frame_pose': [0.0, 0.0, 0.08, 0.0, 0.0, 0.0, 1.0],
              'cartesian_z_range': [0.1, 0.5], 'cartesian_max_tilt': 0.3,
              'leg_max_speed': [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
              'leg_max_acceleration': [float('inf')], 'max_angular_jerk': 20.0}
    config = motion_config_from_parameters(params, 6)
    assert config.mode == 'move' and config.period == pytest.approx(2e-3)
    assert config.frames.work_position == (0.1, 0.0, 0.2)
    assert config.frames.tool_position == (0.0, 0.0, 0.08)
    assert config.cartesian.z_range == (0.1, 0.5) and config.cartesian.max_tilt == 0.3
    assert config.leg_max_speed == (0.1, 0.2, 0.3, 0.4, 0.5, 0.6)
    assert config.leg_max_acceleration == (math.inf,) * 6
    assert config.kinematic.angular == (0.5, 5.0, 20.0)
    # the platform at the base origin puts its tool 0.08 above, i.e. 0.12 below W's z range
    found = config.cartesian_violations((-0.1, 0.0, 0.0), IDENTITY)
    assert [v.limit for v in found] == ['z_min']
    assert found[0].value == pytest.approx(-0.12)
    within = config.within_cartesian(np.array([[-0.1, 0.0, 0.0], [0.0, 0.0, 0.4]]),
                                     np.array([IDENTITY, IDENTITY]))
    np.testing.assert_array_equal(within, [False, True])


@pytest.mark.parametrize('name, value, match', [
    ('motion_mode', 'fast', "'fast' is not one of servo, move"),
    ('command_rate', 0.0, 'not a positive'),
    ('command_rate', 20000.0, 'outside'),
    ('work_frame_pose', [0.0] * 7, 'norm'),
    ('tool_frame_pose', [0.0, 0.0, float('nan'), 0.0, 0.0, 0.0, 1.0], 'non-finite'),
    ('work_frame', '', 'non-empty'),
    ('tool_frame', 'work', 'also the work frame'),
    ('cartesian_x_range', [0.1, -0.1], 'above max'),
    ('cartesian_y_range', [0.1], 'two numbers'),
    ('cartesian_z_range', [float('nan'), 0.1], 'NaN'),
    ('cartesian_max_radius', -0.1, 'not in'),
    ('cartesian_max_tilt', 4.0, 'not in'),
    ('cartesian_yaw_range', [-4.0, 0.0], 'within \\[-pi, pi\\]'),
    ('max_linear_velocity', 0.0, 'not a positive'),
    ('max_angular_jerk', float('inf'), 'not a positive finite'),
    ('max_linear_acceleration', 'fast', 'expected a number'),
    ('leg_max_speed', [1.0, 1.0], 'expected 1 or 6 values'),
    ('leg_max_acceleration', [-1.0], 'not positive'),
    ('leg_max_speed', [float('nan')], 'not positive'),
    ('move_min_scale', 2.0, 'above 1'),
    ('move_max_duration', -1.0, 'not a positive'),
])
def test_motion_parameters_refuse_bad_values_naming_them(name, value, match):
    with pytest.raises(MotionParameterError, match=match) as err:
        motion_config_from_parameters({name: value}, 6)
    assert err.value.parameter == name
    assert str(err.value).startswith(f'{name}: ')
