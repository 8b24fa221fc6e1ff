# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Invalid run-time parameters are refused with a reason; the running configuration holds."""

import itertools
import math

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rclpy.exceptions import ParameterUninitializedException
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.hardening import capture, joint_state, messages, pose_msg, statuses, trajectory_msg
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides, RosHarness

CONFIGS = {'hexapod': CONFIG_DIR / 'hexapod.yaml', 'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
NAN = math.nan


def _ik_answer(node, out):
    out.clear()
    g = node.geometry
    node._on_target(pose_msg(g.home_position + [0.0, 0.0, 0.004], [0.0, 0.0, 0.0, 1.0005]))
    return list(messages(out, 'leg_lengths')[0].position)


_FK_STAMPS = itertools.count(1)


def _fk_answer(node, out):
    out.clear()
    node.tracker.reset()
    # Each measurement later than the last (fk_node refuses a repeated stamp).
    node._on_joint_states(joint_state(node.mechanism.actuator_names,
                                      node.mechanism.home_actuators(),
                                      nanosec=next(_FK_STAMPS)))
    p = messages(out, 'estimated_pose')[0].pose
    return [p.position.x, p.position.y, p.position.z, p.orientation.w]


def _dynamics_answer(node, out):
    out.clear()
    g = node.geometry
    node._on_trajectory(trajectory_msg([g.home_position, g.home_position],
                                       [[0.0, 0.0, 0.0, 1.0]] * 2, dt=0.1))
    return list(messages(out, 'leg_forces')[0].effort)


def _value(node, name):
    try:
        value = node.get_parameter(name).value
    except ParameterUninitializedException:
        return None
    return list(value) if isinstance(value, (list, tuple)) or hasattr(value, 'tolist') \
        else value


ANSWERS = {IKNode: _ik_answer, FKNode: _fk_answer, DynamicsNode: _dynamics_answer}


@pytest.fixture(scope='module')
def ros():
    with RosHarness() as harness:
        harness.built = {}
        for cls in ANSWERS:
            for kind, config in CONFIGS.items():
                node = cls(context=harness.context, namespace=kind,
                           parameter_overrides=overrides(config, warn_throttle_period=10.0))
                harness.executor.add_node(node)
                harness.nodes.append(node)
                out = capture(node)
                harness.built[cls, kind] = (node, out, ANSWERS[cls](node, out))
        yield harness


BAD = {
    IKNode: {
        'both': [('quaternion_tolerance', 'abc'), ('quaternion_tolerance', 1),
                 ('quaternion_tolerance', 5.0), ('quaternion_tolerance', NAN),
                 ('quaternion_tolerance', -1e-3), ('twist_timeout', -1.0),
                 ('diagnostics_period', 0.0), ('warn_throttle_period', math.inf),
                 ('mechanism', 'stewart'), ('qos_depth', 5), ('leg_names', ['a', 'b', 'c']),
                 ('home_pose', [0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]), ('base_frame', 'world'),
                 ('work_frame', 'base'), ('tool_frame', 'base'), ('tool_frame', 'work'),
                 ('work_frame', '')],
        'hexapod': [('base_joints', [0.0] * 18), ('leg_max_length', [0.9] * 6),
                    ('base_joint_max_angle', 1.0)],
        'prs3': [('leg_length', 0.6), ('rail_angle', 0.3), ('slider_max', [0.3] * 3)],
    },
    FKNode: {
        'both': [('fk_stale_timeout', 0.0), ('fk_stale_timeout', 'soon'),
                 ('diagnostics_period', -1.0), ('fk_method', 'newton'),
                 ('fk_delta_floor', 0.1), ('fk_initial_pose', [0.0] * 7),
                 ('fk_newton_max_iterations', 3), ('mechanism', '3prs')],
        'hexapod': [('platform_joints', [0.0] * 18)],
        'prs3': [('base_radius', 0.5)],
    },
    DynamicsNode: {
        'both': [('dynamics_model', 'newton'), ('dynamics_model', 7),
                 ('quaternion_tolerance', 0.0), ('wrench_timeout', -0.5), ('qos_depth', 1)],
        'hexapod': [('platform_mass', -3.0), ('platform_mass', NAN), ('platform_mass', 'x'),
                    ('platform_inertia', [1.0] * 9), ('platform_inertia', [0.1] * 3),
                    ('platform_inertia', [NAN] * 9), ('platform_com', [0.0, 0.0]),
                    ('gravity', [0.0, 0.0, math.inf]), ('leg_rod_mass', [-1.0] * 6),
                    ('leg_rod_length', [0.9] * 6), ('leg_cylinder_mass', [0.1] * 5),
                    ('leg_force_limit', [-1.0] * 6), ('tool_point', [NAN] * 3),
                    ('dynamics_model', 'full')],
        'prs3': [('actuator_force_limit', [1.0, 2.0]), ('actuator_force_limit', [-1.0]),
                 ('dynamics_model', 'lagrange'), ('platform_mass', 2.0), ('slider_mass', -1.0),
                 ('gravity', [0.0, 0.0, 0.0])],
    },
}

PARAMS = [pytest.param(cls, kind, name, value, id=f'{cls.__name__}-{kind}-{name}={value!r}')
          for cls, table in BAD.items() for kind in CONFIGS
          for name, value in table['both'] + table[kind]]


@pytest.mark.parametrize('cls, kind, name, value', PARAMS)
def test_invalid_parameter_refused_configuration_intact(ros, cls, kind, name, value):
    node, out, expected = ros.built[cls, kind]
    before = _value(node, name)
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful
    assert result.reason
    assert _value(node, name) == before
    assert_allclose(ANSWERS[cls](node, out), expected, rtol=1e-12, atol=1e-15)


def test_atomic_set_with_one_invalid_value_changes_nothing(ros):
    node, out, expected = ros.built[DynamicsNode, 'hexapod']
    result = node.set_parameters_atomically([Parameter('platform_mass', value=20.0),
                                             Parameter('platform_inertia', value=[1.0] * 9)])
    assert not result.successful and 'platform_inertia' in result.reason
    assert node.get_parameter('platform_mass').value == 10.0
    assert_allclose(_dynamics_answer(node, out), expected, rtol=1e-12)


def test_invalid_values_over_the_parameter_service_are_refused(ros):
    node, out, expected = ros.built[IKNode, 'hexapod']
    client = AsyncParameterClient(ros.probe, '/hexapod/ik_node')
    assert client.wait_for_services(timeout_sec=5.0)
    future = client.set_parameters([Parameter('quaternion_tolerance', value=2.0),
                                    Parameter('base_joints', value=[0.0] * 18),
                                    Parameter('twist_timeout', value='long')])
    ros.executor.spin_until_future_complete(future, timeout_sec=5.0)
    assert future.done()
    results = future.result().results
    assert [r.successful for r in results] == [False, False, False]
    assert all(r.reason for r in results)
    assert_allclose(_ik_answer(node, out), expected, rtol=1e-12)


def test_valid_run_time_values_take_effect(ros):
    node, out, expected = ros.built[FKNode, 'hexapod']
    assert node.set_parameters([Parameter('fk_stale_timeout', value=0.05),
                                Parameter('diagnostics_period', value=0.05)])[0].successful
    try:
        out.clear()
        _fk_answer(node, out)
        assert ros.wait_for(lambda: any(s.level == DiagnosticStatus.STALE
                                        for s in statuses(out)), timeout=3.0)
    finally:
        node.set_parameters([Parameter('fk_stale_timeout', value=60.0),
                             Parameter('diagnostics_period', value=1.0)])
    ik, ik_out, ik_expected = ros.built[IKNode, 'prs3']
    assert ik.set_parameters([Parameter('quaternion_tolerance', value=1e-6)])[0].successful
    try:
        ik_out.clear()
        g = ik.geometry
        ik._on_target(pose_msg(g.home_position, [0.0, 0.0, 0.0, 1.0005]))
        assert not messages(ik_out, 'leg_lengths')
    finally:
        ik.set_parameters([Parameter('quaternion_tolerance', value=1e-3)])
    assert np.allclose(_ik_answer(ik, ik_out), ik_expected)
