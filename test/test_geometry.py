# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Validation of hexapod geometries and the shipped configs."""

import math

import numpy as np
import pytest

from stewart_ros.core.hexapod.geometry import find_pairs, make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file, stewart_geometry_from_parameters
from stewart_ros.core.params import ConfigError, load_params_file
from stewart_ros.core.validation import GeometryError
from support.mechanisms import CONFIG_DIR, DATA_DIR, random_geometry

import yaml

HEXAPOD = CONFIG_DIR / 'hexapod.yaml'
GENG = CONFIG_DIR / 'geng1992_example.yaml'


def stewart_configs():
    """Every shipped config of the hexapod mechanism."""
    out = []
    for path in sorted(CONFIG_DIR.glob('*.yaml')):
        params = load_params_file(path)
        if params.get('mechanism', 'stewart') == 'stewart':
            out.append(path)
    return out


@pytest.mark.parametrize('path', stewart_configs(), ids=lambda p: p.name)
def test_every_shipped_hexapod_config_loads(path):
    geometry = geometry_from_file(path)
    assert geometry.base_joints.shape == (6, 3)


def test_shipped_configs_recognised():
    assert geometry_from_file(HEXAPOD).pairs is None
    assert geometry_from_file(GENG).pairs == ((0, 1), (2, 3), (4, 5))


def test_broken_config_is_rejected_with_reason():
    with pytest.raises(ConfigError, match='leg_max_length: leg leg_3'):
        geometry_from_file(DATA_DIR / 'broken.yaml')


def test_geometry_arrays_are_read_only():
    geometry = geometry_from_file(HEXAPOD)
    with pytest.raises(ValueError):
        geometry.base_joints[0, 0] = 1.0
    with pytest.raises(AttributeError):
        geometry.base_frame = 'x'


def test_find_pairs_any_pairing(rng):
    points = rng.normal(size=(3, 3))
    a = points[[0, 1, 0, 2, 1, 2]]
    assert find_pairs(a) == ((0, 2), (1, 4), (3, 5))
    assert find_pairs(rng.normal(size=(6, 3))) is None
    assert find_pairs(points[[0, 0, 0, 1, 1, 2]]) is None


def base_params():
    return dict(load_params_file(HEXAPOD))


def _set(key, value):
    def change(p):
        p[key] = value
    return change


def _edit(key, index, value):
    def change(p):
        p[key] = list(p[key])
        p[key][index] = value
    return change


BAD = {
    'base_joints_size': (_set('base_joints', [0.0] * 17), 'base_joints: expected 18'),
    'platform_joints_nan': (_edit('platform_joints', 4, math.nan), 'platform_joints: value '
                            'at index 4 is not finite'),
    'base_joints_inf': (_edit('base_joints', 0, math.inf), 'base_joints'),
    'min_length_negative': (_edit('leg_min_length', 2, -0.1), 'leg_min_length: leg leg_3'),
    'min_above_max': (_edit('leg_min_length', 5, 0.8), 'leg_max_length: leg leg_6'),
    'names_duplicate': (_edit('leg_names', 1, 'leg_1'), 'leg_names: names must be distinct'),
    'names_count': (_set('leg_names', ['a', 'b']), 'leg_names: expected 6'),
    'home_quaternion_zero': (_set('home_pose', [0.0, 0.0, 0.55, 0.0, 0.0, 0.0, 0.0]),
                             'home_pose: quaternion norm'),
    'home_outside_stroke': (_set('home_pose', [0.0, 0.0, 0.9, 0.0, 0.0, 0.0, 1.0]),
                            'home_pose: home pose is outside the limits: leg_1: max_length'),
    'home_outside_cone': (_set('base_joint_max_angle', 0.2),
                          'home_pose: .*base_joint_angle'),
    'cone_out_of_range': (_set('platform_joint_max_angle', 4.0), 'platform_joint_max_angle'),
    'axis_zero': (_set('base_joint_axes', [0.0] * 18), 'base_joint_axes: axis of joint 1'),
    'missing': (lambda p: p.pop('leg_max_length'), 'leg_max_length: required parameter'),
    'frame_empty': (_set('base_frame', ''), 'base_frame'),
}


@pytest.mark.parametrize('case', sorted(BAD))
def test_invalid_geometry_named(case):
    change, pattern = BAD[case]
    params = base_params()
    change(params)
    with pytest.raises(GeometryError, match=pattern):
        stewart_geometry_from_parameters(params)


def test_degenerate_layouts_rejected():
    b = np.array(load_params_file(HEXAPOD)['base_joints']).reshape(6, 3)
    a = np.array(load_params_file(HEXAPOD)['platform_joints']).reshape(6, 3)
    common = {'leg_min_length': [0.1] * 6, 'leg_max_length': [2.0] * 6,
              'home_pose': [0.0, 0.0, 0.55, 0.0, 0.0, 0.0, 1.0]}
    line = np.c_[np.linspace(-0.3, 0.3, 6), np.zeros(6), np.zeros(6)]
    with pytest.raises(GeometryError, match='base_joints: all base joints lie on one line'):
        make_stewart_geometry(base_joints=line, platform_joints=a, **common)
    with pytest.raises(GeometryError, match='platform_joints: all platform joints'):
        make_stewart_geometry(base_joints=b, platform_joints=line, **common)
    same = b.copy()
    same[1] = same[0]
    a_same = a.copy()
    a_same[1] = a_same[0]
    with pytest.raises(GeometryError, match='legs leg_1 and leg_2 join the same'):
        make_stewart_geometry(base_joints=same, platform_joints=a_same, **common)
    # Base and platform joints at the same azimuths: the classic architecture singularity.
    radial_a = b * 0.6
    with pytest.raises(GeometryError, match='singular at the home pose'):
        make_stewart_geometry(base_joints=b, platform_joints=radial_a, **common)


def test_random_geometries_validate(rng):
    for _ in range(20):
        assert random_geometry(rng).pairs is None
        assert random_geometry(rng, six_three=True).pairs == ((0, 1), (2, 3), (4, 5))


def test_params_file_sections_merge(tmp_path):
    params = load_params_file(HEXAPOD)
    data = {'/**': {'ros__parameters': params},
            'ik_node': {'ros__parameters': {'base_frame': 'world'}}}
    path = tmp_path / 'p.yaml'
    path.write_text(yaml.safe_dump(data))
    assert load_params_file(path, 'ik_node')['base_frame'] == 'world'
    assert load_params_file(path, 'fk_node')['base_frame'] == 'base'
    with pytest.raises(ConfigError, match='ros__parameters'):
        path.write_text('foo: 1\n')
        load_params_file(path)
