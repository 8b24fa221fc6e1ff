# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The start-up gate (pure): every problem at once, unknown keys, ints for floats, magnitudes."""

import math

import pytest

from stewart_ros.core.params import load_params_file
from stewart_ros.nodes.gate import check_parameters, summary
from support.mechanisms import CONFIG_DIR

HEXAPOD = load_params_file(CONFIG_DIR / 'hexapod.yaml')
PRS3 = load_params_file(CONFIG_DIR / 'prs3_li_xu2005.yaml')
SHIPPED = sorted(CONFIG_DIR.glob('*.yaml'))


@pytest.mark.parametrize('path', SHIPPED, ids=lambda p: p.name)
@pytest.mark.parametrize('node', [None, 'ik_node', 'fk_node', 'dynamics_node', 'sim_node',
                                  'marker_node'])
def test_shipped_configs_pass(path, node):
    checked = check_parameters(load_params_file(path), node)
    assert checked.problems == ()
    assert checked.mechanism is not None


def test_the_misspelled_limit_is_refused_with_the_nearest_name():
    params = dict(HEXAPOD)
    params['platform_joint_max_angel'] = params.pop('platform_joint_max_angle')
    for node in (None, 'ik_node', 'fk_node', 'dynamics_node', 'sim_node', 'marker_node'):
        checked = check_parameters(params, node)
        assert checked.problems == ('platform_joint_max_angel: unknown parameter (did you mean '
                                    'platform_joint_max_angle?)',)
        assert checked.unknown == checked.problems
    assert 'allow_unknown_parameters: true' in summary(checked)
    allowed = check_parameters(dict(params, allow_unknown_parameters=True), 'ik_node')
    assert allowed.ok
    # Accepted, the limit really is the default (unlimited): why the typo must be refused.
    assert allowed.mechanism.geometry.platform_joint_max_angle == math.pi


def test_every_problem_is_reported_at_once():
    params = dict(HEXAPOD, platform_mass='heavy', base_joint_max_angle=[1.0],
                  fk_delta_floor=-1.0, leg_namez=['a'])
    del params['home_pose']
    checked = check_parameters(params)
    text = '\n'.join(checked.problems)
    for fragment in ('leg_namez: unknown parameter (did you mean leg_names?)',
                     "platform_mass: expected a float, got a string 'heavy'",
                     'base_joint_max_angle: expected a float, got a list',
                     'fk_delta_floor: -1.0 is outside [0, 10]',
                     'home_pose: required parameter is missing'):
        assert fragment in text
    assert len(checked.problems) == 5
    assert checked.skipped and checked.mechanism is None


def test_integers_are_the_floats_they_mean():
    params = dict(HEXAPOD, platform_mass=12, gravity=[0, 0, -10], fk_delta_floor=0,
                  base_joint_max_angle=1)
    checked = check_parameters(params)
    assert checked.ok
    for name, value in (('platform_mass', 12.0), ('gravity', [0.0, 0.0, -10.0]),
                        ('fk_delta_floor', 0.0), ('base_joint_max_angle', 1.0)):
        assert checked.values[name] == value
        assert all(isinstance(v, float) for v in (value if isinstance(value, list)
                                                  else [checked.values[name]]))
    # The other way round is refused: a float is not an integer, a bool not a number.
    bad = check_parameters(dict(HEXAPOD, qos_depth=10.0, platform_mass=True))
    assert set(bad.problems) == {'qos_depth: expected an integer, got a float 10.0',
                                 'platform_mass: expected a float, got a boolean True'}


@pytest.mark.parametrize('name, value, fragment', [
    ('gravity', [1.7e308] * 3, 'gravity[0]: 1.7e+308 is outside [-1000, 1000]'),
    ('platform_com', [1.7e308] * 3, 'platform_com[0]: 1.7e+308 is outside [-1000, 1000]'),
    ('leg_rod_mass', [1.7e308] * 6, 'leg_rod_mass[0]: 1.7e+308 is outside [0, 1e+06]'),
    ('platform_inertia', [1e300] * 9, 'outside [-1e+09, 1e+09]'),
    ('base_joints', [1e308] * 18, 'base_joints[0]: 1e+308 is outside [-1000, 1000]'),
    ('tool_point', [0.0, math.inf, 0.0], 'tool_point[1]: inf is not finite'),
    ('leg_cylinder_length', [0.95] + [0.45] * 5, 'dynamics_node: leg_cylinder_length: leg_1: '
     'cylinder of 0.95 m is longer than the minimum leg length 0.5 m'),
    ('leg_rod_length', [0.2] * 6, 'dynamics_node: leg_rod_length: leg_1: cylinder 0.45 m + '
     'rod 0.2 m is shorter than the maximum leg length 0.7 m'),
    ('fk_method', 'bogus', "fk_node: fk_method: 'bogus' is not one of"),
    ('fk_initial_pose', [0.0] * 7, 'fk_node: fk_initial_pose: '),
    ('dynamics_model', 'full', "dynamics_node: dynamics_model: unknown model 'full'"),
])
def test_magnitudes_and_node_checks_are_refused(name, value, fragment):
    checked = check_parameters(dict(HEXAPOD, **{name: value}))
    assert any(fragment in p for p in checked.problems), checked.problems


def test_node_checks_apply_to_their_node_only():
    # The hardening geometry: legs down to 0.1 m, where the default rod (0.35 m) cannot be.
    params = dict(HEXAPOD, leg_min_length=[0.1] * 6)
    assert check_parameters(params, 'ik_node').ok
    assert check_parameters(params, 'fk_node').ok
    assert not check_parameters(params, 'dynamics_node').ok
    assert any(p.startswith('dynamics_node: leg_rod_length')
               for p in check_parameters(params).problems)
    # Other nodes' keys are known (not unknown) and theirs to check.
    assert check_parameters(dict(HEXAPOD, fk_method='bogus'), 'ik_node').ok


def test_keys_of_the_other_mechanism_and_ros_parameters():
    checked = check_parameters(dict(PRS3, base_joints=[0.0] * 18))
    assert checked.problems == ('base_joints: not a parameter of this mechanism (set '
                                '"mechanism" for it, or leave it out)',)
    ros = dict(HEXAPOD, use_sim_time=True, start_type_description_service=False,
               **{'qos_overrides./joint_states.subscription.reliability': 'reliable',
                  'qos_overrides./leg_lengths.publisher.depth': 20})
    assert check_parameters(ros).ok
    bad = check_parameters(dict(HEXAPOD, use_sim_time=1, use_sim_timex=True, **{
        'qos_overrides./joint_states.subscription.reliability': 'sometimes',
        'qos_overrides./joint_states.subscription.depth': -1,
        'qos_overrides./joint_states.subscription.reliabilty': 'reliable'}))
    text = '\n'.join(bad.problems)
    assert 'use_sim_time: expected true or false, got an integer 1' in text
    assert 'use_sim_timex: unknown parameter (did you mean use_sim_time?)' in text
    assert 'reliability: expected one of reliable, best_effort' in text
    assert 'depth: expected an integer >= 0, got -1' in text
    assert 'reliabilty: not a QoS override the nodes accept' in text
    assert '(did you mean reliability?)' in text


@pytest.mark.parametrize('value', ['stewart ', 7, '6-6', None])
def test_an_unknown_mechanism_stops_every_other_check(value):
    checked = check_parameters(dict(HEXAPOD, mechanism=value))
    assert len(checked.problems) == 1 and checked.problems[0].startswith('mechanism: ')
