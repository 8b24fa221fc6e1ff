# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The one-point path of dynamics_node against its general (array) path, on the same messages.

Both are called directly on one node per mechanism and model, in a private context, with
every publish captured: on random points the published forces, positions and rates agree
to 1e-12 (the one-point path answering them without the general path), and every bad
point is refused with the field and reason the general path gives.
"""

import math

from geometry_msgs.msg import WrenchStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
import rclpy
from rclpy.context import Context
from scipy.spatial.transform import Rotation

from stewart_ros.core import prs3
from stewart_ros.core.registry import MECHANISMS
from stewart_ros.nodes.dynamics_node import DynamicsNode
from support.hardening import capture, messages, trajectory_msg
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides

from trajectory_msgs.msg import MultiDOFJointTrajectory

CONFIGS = {'stewart': CONFIG_DIR / 'hexapod.yaml', '3prs': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
NAN, INF, BIG = math.nan, math.inf, 1.7e308
CASES = [pytest.param(kind, model, id=model) for kind in CONFIGS
         for model in MECHANISMS[kind].dynamics_models]


@pytest.fixture(scope='module')
def context():
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


@pytest.fixture
def make_node(context):
    built = []

    def make(kind, **extra):
        node = DynamicsNode(context=context, namespace=f'single_{len(built)}',
                            parameter_overrides=overrides(CONFIGS[kind], **extra))
        built.append(node)
        return node, capture(node)
    yield make
    for node in built:
        node.destroy_node()


def random_points(node, n, seed):
    """Random one-point samples near home (some outside the limits), as arrays."""
    rng = np.random.default_rng(seed)
    g = node.geometry
    if node.mechanism.name == 'stewart':
        P = g.home_position + rng.normal(0.0, 0.04, (n, 3))
        Q = Rotation.from_rotvec(rng.normal(0.0, 0.1, (n, 3))).as_quat()
        # Inputs within the quaternion tolerance but not exactly unit.
        Q *= 1.0 + rng.uniform(-5e-4, 5e-4, (n, 1))
    else:
        x = np.array(g.home) + rng.normal(0.0, [0.1, 0.3, 0.3], (n, 3))
        P, Q = prs3.constrained_poses(g, x)
    return P, Q, rng.normal(0.0, 0.5, (n, 6)), rng.normal(0.0, 5.0, (n, 6))


def outcome(node, out, run, msg):
    """Publish-by-publish snapshot (values copied) and the diagnostics state after ``run``."""
    out.clear()
    node.report.last_rejection, node._last_excess, node._defaulted = None, {}, []
    run(msg)
    published = [(topic.rsplit('/', 1)[1], tuple(getattr(m, 'data', ())),
                  tuple(getattr(m, 'position', ())), tuple(getattr(m, 'velocity', ())),
                  tuple(getattr(m, 'effort', ())),
                  (m.header.stamp.sec, m.header.stamp.nanosec) if hasattr(m, 'header') else None)
                 for topic, m in out if not topic.endswith('diagnostics')]
    return published, node.report.last_rejection, dict(node._last_excess), list(node._defaulted)


def one_point_path_only(node, monkeypatch):
    """Make the general path fail the test while the one-point path answers."""
    monkeypatch.setattr(node, '_trajectory', lambda msg: pytest.fail('general path used'))


def assert_same(fast, general):
    published_fast, *rest_fast = fast
    published_general, *rest_general = general
    assert rest_fast == rest_general
    assert [p[0] for p in published_fast] == [p[0] for p in published_general]
    for a, b in zip(published_fast, published_general):
        assert a[5] == b[5]
        for x, y in zip(a[1:5], b[1:5]):
            assert_allclose(x, y, rtol=1e-14, atol=1e-12)


@pytest.mark.parametrize('kind, model', CASES)
def test_one_point_path_equals_the_general_path(make_node, kind, model, monkeypatch):
    node, out = make_node(kind, dynamics_model=model)
    P, Q, XI, XID = random_points(node, 40, seed=21)
    answered = 0
    for k in range(40):
        msg = trajectory_msg(P[k:k + 1], Q[k:k + 1], XI[k:k + 1], XID[k:k + 1])
        general = outcome(node, out, node._trajectory, msg)
        if general[1] is None:           # accepted: the one-point path must answer alone
            answered += 1
            with monkeypatch.context() as patch:
                one_point_path_only(node, patch)
                fast = outcome(node, out, node._on_trajectory, msg)
            assert [p[0] for p in fast[0]] == ['leg_forces', 'leg_force_commands']
        else:
            fast = outcome(node, out, node._on_trajectory, msg)
            assert not fast[0]
        assert_same(fast, general)
    assert 10 < answered < 40


@pytest.mark.parametrize('frame', ['', 'base', 'platform'])
def test_one_point_path_applies_the_wrench_like_the_general_path(make_node, frame,
                                                                 monkeypatch):
    node, out = make_node('stewart', wrench_timeout=0.0)
    wrench = WrenchStamped()
    wrench.header.frame_id = frame
    f, m = wrench.wrench.force, wrench.wrench.torque
    f.x, f.y, f.z, m.x, m.y, m.z = 30.0, -20.0, -80.0, 2.0, -5.0, 1.5
    node._on_wrench(wrench)
    P, Q, XI, XID = random_points(node, 10, seed=5)
    for k in range(10):
        msg = trajectory_msg(P[k:k + 1], Q[k:k + 1], XI[k:k + 1], XID[k:k + 1])
        general = outcome(node, out, node._trajectory, msg)
        if general[1] is None:
            with monkeypatch.context() as patch:
                one_point_path_only(node, patch)
                assert_same(outcome(node, out, node._on_trajectory, msg), general)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_force_limit_and_zero_filling_are_reported_alike(make_node, kind, monkeypatch):
    limit = {'leg_force_limit': [10.0] * 6} if kind == 'stewart' else {
        'actuator_force_limit': [3.0]}
    node, out = make_node(kind, **limit)
    g = node.geometry
    if kind == 'stewart':
        P, Q = [g.home_position], [[0.0, 0.0, 0.0, 1.0]]
    else:
        P, Q = prs3.constrained_poses(g, g.home)
    for XI, XID in ((None, None), ([[0.0, 0.0, 0.1, 0.0, 0.0, 0.0]], None),
                    ([[0.0] * 6], [[0.0, 0.0, 50.0, 0.0, 0.0, 0.0]])):
        msg = trajectory_msg(P, Q, XI, XID, dt=0.0)
        msg.points[0].time_from_start.sec = 3
        general = outcome(node, out, node._trajectory, msg)
        assert general[1] is None and general[2]         # accepted, over the limit
        assert all('t = 3 s (point 0)' in v for v in general[2].values())
        with monkeypatch.context() as patch:
            one_point_path_only(node, patch)
            fast = outcome(node, out, node._on_trajectory, msg)
        assert_same(fast, general)
        assert len(fast[3]) == (XI is None) + (XID is None)


def _bad_points(node):
    """One-point trajectories that must be refused: (name, message, field)."""
    g = node.geometry
    if node.mechanism.name == 'stewart':
        p, q = g.home_position.tolist(), [0.0, 0.0, 0.0, 1.0]
    else:
        P, Q = prs3.constrained_poses(g, g.home)
        p, q = P[0].tolist(), Q[0].tolist()
    zero = [0.0] * 6

    def point(pp=p, qq=q, xi=zero, xid=zero, edit=None):
        msg = trajectory_msg([pp], [qq], [xi], [xid])
        if edit:
            edit(msg)
        return msg
    field = 'desired_trajectory.points[0].'
    cases = [
        ('frame', point(edit=lambda m: setattr(m.header, 'frame_id', 'world')),
         'desired_trajectory.header.frame_id'),
        ('empty', MultiDOFJointTrajectory(), 'desired_trajectory.points'),
        ('no_transforms', point(edit=lambda m: setattr(m.points[0], 'transforms', [])),
         field + 'transforms'),
        ('translation_nan', point(pp=[p[0], NAN, p[2]]), field + 'transforms[0].translation'),
        ('rotation_inf', point(qq=[INF] + q[1:]), field + 'transforms[0].rotation'),
        ('velocity_nan', point(xi=zero[:5] + [NAN]), field + 'velocities[0]'),
        ('acceleration_inf', point(xid=[-INF] + zero[1:]), field + 'accelerations[0]'),
        ('quaternion_zero', point(qq=[0.0] * 4), field + 'transforms[0].rotation'),
        ('quaternion_non_unit', point(qq=[v * 1.3 for v in q]),
         field + 'transforms[0].rotation'),
        ('quaternion_huge', point(qq=[BIG, BIG, 0.0, 0.0]), field + 'transforms[0].rotation'),
        ('outside_workspace', point(pp=[p[0], p[1], 0.8]), 'limits'),
        ('outside_workspace_huge', point(pp=[p[0], p[1], 1e300]), 'limits'),
        ('below_the_base', point(pp=[p[0], p[1], -0.3]), 'limits'),
        ('velocities_overflowing', point(xi=[BIG] * 6), 'dynamics'),
        ('accelerations_overflowing', point(xid=[BIG] * 6), 'dynamics'),
    ]
    if node.mechanism.name == 'stewart':
        cases.append(('singular_pose', point(qq=Rotation.from_euler(
            'z', math.pi / 2).as_quat().tolist()), 'limits'))
        cases.append(('upside_down', point(qq=[1.0, 0.0, 0.0, 0.0]), 'limits'))
    else:
        cases.append(('upside_down', point(qq=[0.0, 1.0, 0.0, 0.0]), 'limits'))
        cases.append(('leg_cannot_reach', point(pp=[p[0], p[1], 1.5]), 'limits'))
    return cases


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_bad_one_point_trajectories_are_refused_like_by_the_general_path(make_node, kind):
    node, out = make_node(kind)
    for name, msg, field in _bad_points(node):
        with np.errstate(all='ignore'):
            fast = outcome(node, out, node._on_trajectory, msg)
            if field.startswith('desired_trajectory.points[0]') or field in ('limits',
                                                                             'dynamics'):
                assert outcome(node, out, node._trajectory, msg) == fast, name
        assert fast[0] == [], name                       # nothing published
        assert fast[1] is not None and fast[1][0] == field, (name, fast[1])
    # Still answering.
    out.clear()
    g = node.geometry
    if kind == 'stewart':
        node._on_trajectory(trajectory_msg([g.home_position], [[0.0, 0.0, 0.0, 1.0]]))
    else:
        node._on_trajectory(trajectory_msg(*prs3.constrained_poses(g, g.home)))
    assert messages(out, 'leg_forces') and np.all(np.isfinite(
        messages(out, 'leg_forces')[0].effort))


def test_overflowing_wrench_is_refused_like_by_the_general_path(make_node):
    node, out = make_node('stewart', wrench_timeout=0.0)
    for frame in ('base', 'platform'):
        wrench = WrenchStamped()
        wrench.header.frame_id = frame
        wrench.wrench.force.x, wrench.wrench.force.y, wrench.wrench.force.z = BIG, -BIG, BIG
        node._on_wrench(wrench)
        msg = trajectory_msg([node.geometry.home_position], [[0.0, 0.0, 0.0, 1.0]])
        with np.errstate(all='ignore'):
            fast = outcome(node, out, node._on_trajectory, msg)
            assert outcome(node, out, node._trajectory, msg) == fast
        assert fast[0] == [] and fast[1][0] == 'dynamics'
