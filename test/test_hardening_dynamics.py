# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""dynamics_node against bad trajectories and wrenches (hexapod, 3-PRS); huge trajectories."""

import copy
import math
import time
import warnings

from geometry_msgs.msg import WrenchStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core import prs3
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.core.trajectory import make_trajectory
from stewart_ros.nodes.dynamics_node import DynamicsNode
from support.hardening import (assert_dynamics_outputs_safe, assert_refusal_diagnosed,
                               call_counted, capture, extreme_variants, header_variants,
                               HOSTILE_TEXTS, long_trajectory, Matrix, messages, statuses,
                               trajectory_msg, values, warned_fields)
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides, RosHarness

from trajectory_msgs.msg import MultiDOFJointTrajectory

CONFIGS = {'hexapod': CONFIG_DIR / 'hexapod.yaml', 'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
HEX = geometry_from_file(CONFIGS['hexapod'])
MASS = mass_properties_from_parameters(load_params_file(CONFIGS['hexapod']), HEX)
PRS3 = prs3.prs3_geometry_from_file(CONFIGS['prs3'])
IDENTITY = (0.0, 0.0, 0.0, 1.0)
NAN, INF = math.nan, math.inf


def reference_forces(kind, P, Q):
    """Return the forces of the core models for poses at rest (independent of the node)."""
    if kind == 'hexapod':
        return make_dynamics_model('lagrange', HEX, MASS).trajectory_forces(
            make_trajectory(P, Q)).forces
    return np.array([prs3.inverse_dynamics_from_motion(PRS3, 'full', p, q, np.zeros(6),
                                                       np.zeros(6)) for p, q in zip(P, Q)])


def assert_forces_agree(actual, expected):
    """
    Check forces against the reference to 1e-9 of each sample's largest force (+ 1e-9 N).

    The forces come from a linear solve, so each one is exact only to rounding of the
    largest: at absurd inputs (an acceleration of 1e308) a force that cancels to 1e290 next
    to others of 1e306 is rounding noise, whose bits differ between BLAS kernels.
    """
    actual, expected = np.atleast_2d(actual), np.atleast_2d(expected)
    scale = np.max(np.abs(expected), axis=-1, keepdims=True)
    assert np.all(np.abs(actual - expected) <= 1e-9 * scale + 1e-9), (actual, expected)


class Platform:
    """One dynamics_node in its own namespace with its output captured."""

    def __init__(self, ros, kind):
        self.ros, self.kind = ros, kind
        self.node = DynamicsNode(context=ros.context, namespace=kind,
                                 parameter_overrides=overrides(
                                     CONFIGS[kind], diagnostics_period=0.1,
                                     warn_throttle_period=10.0, wrench_timeout=0.1))
        ros.executor.add_node(self.node)
        ros.nodes.append(self.node)
        self.mechanism = self.node.mechanism
        self.out = capture(self.node)
        probe = ros.probe
        self.trajectory = probe.create_publisher(MultiDOFJointTrajectory,
                                                 f'/{kind}/desired_trajectory', 10)
        self.wrench = probe.create_publisher(WrenchStamped, f'/{kind}/external_wrench', 10)
        assert ros.wait_for_subscribers(self.trajectory)
        home = self.mechanism.geometry.home_position
        self.P = home + np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.004], [0.0, 0.0, 0.008]])
        self.Q = Rotation.from_euler('x', [[0.0], [0.01], [0.02]]).as_quat()
        if kind == 'prs3':
            g = self.mechanism.geometry
            self.P, self.Q = prs3.constrained_poses(g, np.c_[self.P[:, 2], [0.0, 0.01, 0.02],
                                                             np.zeros(3)])
        self.expected = reference_forces(kind, self.P, self.Q)

    def good(self, **kw):
        return trajectory_msg(self.P, self.Q, np.zeros((3, 6)), np.zeros((3, 6)), **kw)

    def expect_alive(self):
        """Check that the next good trajectory gives the correct forces of every point."""
        self.out.clear()
        self.trajectory.publish(self.good())
        assert self.ros.wait_for(lambda: messages(self.out, 'leg_trajectory'))
        legs = messages(self.out, 'leg_trajectory')[0]
        assert_allclose([p.effort for p in legs.points], self.expected, rtol=1e-9)
        assert_dynamics_outputs_safe(self.node, self.out)


@pytest.fixture(scope='module')
def platforms():
    with RosHarness() as ros:
        yield {kind: Platform(ros, kind) for kind in CONFIGS}


def _edit(pl, edit, **kw):
    msg = pl.good(**kw)
    edit(msg)
    return msg


def _times(pl, seconds):
    msg = pl.good()
    for pt, t in zip(msg.points, seconds):
        pt.time_from_start.sec, pt.time_from_start.nanosec = int(t), 0
    return msg


def _wrench(force, frame='base'):
    msg = WrenchStamped()
    msg.header.frame_id = frame
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = force
    return msg


def _point(k, group):
    return f'desired_trajectory.points[{k}].{group}'


BIG = 1.7e308
# id -> (mechanisms, [(publisher, factory)], field)
CASES = {
    'frame_wrong': (('hexapod', 'prs3'), [('trajectory', lambda pl: pl.good(frame='world'))],
                    'desired_trajectory.header.frame_id'),
    'empty': (('hexapod', 'prs3'), [('trajectory', lambda pl: MultiDOFJointTrajectory())],
              'desired_trajectory.points'),
    'point_without_transforms': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[1], 'transforms', [])))], _point(1, 'transforms')),
    'translation_nan': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[1].transforms[0].translation, 'y', NAN)))],
        _point(1, 'transforms[0].translation')),
    'rotation_inf': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[2].transforms[0].rotation, 'x', INF)))],
        _point(2, 'transforms[0].rotation')),
    'velocity_nan': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[1].velocities[0].angular, 'z', NAN)))],
        _point(1, 'velocities[0]')),
    'acceleration_minus_inf': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[2].accelerations[0].linear, 'x', -INF)))],
        _point(2, 'accelerations[0]')),
    'quaternion_zero': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[0].transforms[0].rotation, 'w', 0.0)))],
        _point(0, 'transforms[0].rotation')),
    'quaternion_non_unit': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[1].transforms[0].rotation, 'w', 1.3)))],
        _point(1, 'transforms[0].rotation')),
    'outside_workspace': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[2].transforms[0].translation, 'z', 0.8)))], 'limits'),
    'outside_workspace_huge': (('hexapod', 'prs3'), [('trajectory', lambda pl: _edit(
        pl, lambda m: setattr(m.points[0].transforms[0].translation, 'z', 1e300)))],
        'limits'),
    'singular_pose': (('hexapod',), [('trajectory', lambda pl: trajectory_msg(
        [HEX.home_position], [Rotation.from_euler('z', math.pi / 2).as_quat()]))], 'limits'),
    'time_backwards': (('hexapod', 'prs3'), [('trajectory', lambda pl: _times(pl, [0, 2, 1]))],
                       _point(2, 'time_from_start')),
    'time_repeated': (('hexapod', 'prs3'), [('trajectory', lambda pl: _times(pl, [1, 1, 2]))],
                      _point(1, 'time_from_start')),
    'velocities_overflowing': (('hexapod', 'prs3'), [('trajectory', lambda pl: trajectory_msg(
        pl.P, pl.Q, np.full((3, 6), BIG), np.zeros((3, 6))))], 'dynamics'),
    'wrench_nan': (('hexapod',), [('wrench', lambda pl: _wrench([0.0, NAN, 0.0]))],
                   'external_wrench.wrench'),
    'wrench_frame_wrong': (('hexapod',), [('wrench', lambda pl: _wrench([0.0, 0.0, 1.0],
                                                                        'world'))],
                           'external_wrench.header.frame_id'),
    'wrench_overflowing': (('hexapod',), [('wrench', lambda pl: _wrench([BIG, -BIG, BIG])),
                                          ('trajectory', lambda pl: pl.good())], 'dynamics'),
}

PARAMS = [pytest.param(kind, case, id=f'{kind}-{case}')
          for case, (kinds, _, _) in CASES.items() for kind in kinds]


@pytest.mark.parametrize('kind, case', PARAMS)
def test_bad_input_publishes_nothing_is_diagnosed_and_survived(platforms, kind, case):
    pl = platforms[kind]
    _, steps, field = CASES[case]
    pl.out.clear()
    for pub, make in steps:
        getattr(pl, pub).publish(make(pl))
        pl.ros.spin_for(0.02)
    assert pl.ros.wait_for(lambda: field in warned_fields(pl.out), timeout=3.0), \
        warned_fields(pl.out)
    for topic in ('leg_forces', 'leg_force_commands', 'leg_trajectory'):
        assert not messages(pl.out, topic), topic
    if any(pub == 'wrench' for pub, _ in steps):
        pl.ros.spin_for(0.15)            # let the wrench time out (wrench_timeout 0.1 s)
    pl.expect_alive()


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_overflowing_setpoint_is_refused_without_numpy_warnings(platforms, kind):
    # A one-point trajectory (the setpoint stream) takes its own path; the 1e308 rates
    # overflow in the model, which is refused, not printed on stderr (and not raised
    # where warnings are errors).
    pl = platforms[kind]
    pl.out.clear()
    msg = trajectory_msg(pl.P[:1], pl.Q[:1], np.full((1, 6), BIG), np.zeros((1, 6)))
    with warnings.catch_warnings():
        warnings.simplefilter('error', RuntimeWarning)
        pl.trajectory.publish(msg)
        assert pl.ros.wait_for(lambda: 'dynamics' in warned_fields(pl.out), timeout=3.0), \
            warned_fields(pl.out)
    for topic in ('leg_forces', 'leg_force_commands', 'leg_trajectory'):
        assert not messages(pl.out, topic), topic
    pl.expect_alive()


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('group', ['velocities', 'accelerations'])
def test_point_without_velocities_or_accelerations_is_zero_filled(platforms, kind, group):
    pl = platforms[kind]
    pl.out.clear()
    msg = pl.good()
    setattr(msg.points[1], group, [])
    pl.trajectory.publish(msg)
    assert pl.ros.wait_for(lambda: messages(pl.out, 'leg_trajectory'))
    legs = messages(pl.out, 'leg_trajectory')[0]
    assert_allclose([p.effort for p in legs.points], pl.expected, rtol=1e-9)
    assert_dynamics_outputs_safe(pl.node, pl.out)
    assert pl.ros.wait_for(lambda: any(values(s).get('last_zero_filled') == _point(1, group)
                                       for s in statuses(pl.out)), timeout=3.0)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_header_stamps_backwards_or_repeated_are_answered_with_their_stamp(platforms, kind):
    pl = platforms[kind]
    pl.out.clear()
    stamps = [(9, 0), (8, 0), (8, 0)]
    for sec, nanosec in stamps:
        msg = pl.good()
        msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
        pl.trajectory.publish(msg)
    assert pl.ros.wait_for(lambda: len(messages(pl.out, 'leg_forces')) == 3)
    got = [(m.header.stamp.sec, m.header.stamp.nanosec) for m in messages(pl.out, 'leg_forces')]
    assert got == stamps
    for m in messages(pl.out, 'leg_forces'):
        assert_allclose(m.effort, pl.expected[0], rtol=1e-9)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_huge_trajectory_is_answered_within_seconds(platforms, kind):
    pl = platforms[kind]
    n = 20_000 if kind == 'hexapod' else 10_000      # the 3-PRS costs twice as much
    rng = np.random.default_rng(5)
    P = np.repeat(pl.P[:1], n, axis=0)
    Q = np.repeat(pl.Q[:1], n, axis=0)
    XI = rng.normal(0.0, 0.01, (n, 6))
    msg = trajectory_msg(P, Q, XI, np.zeros((n, 6)), dt=1e-3)
    pl.out.clear()
    t0 = time.monotonic()
    pl.trajectory.publish(msg)
    assert pl.ros.wait_for(lambda: messages(pl.out, 'leg_trajectory'), timeout=20.0)
    elapsed = time.monotonic() - t0
    assert elapsed < 10.0, elapsed
    assert len(messages(pl.out, 'leg_trajectory')[0].points) == n
    assert_dynamics_outputs_safe(pl.node, pl.out)
    pl.expect_alive()


# -- the hostile matrix: every field at every extreme, hostile headers, bursts ------------
# Callbacks are called directly. Each trajectory is either answered with the forces of the
# core models computed here on the same samples, or refused, counted and diagnosed with its
# field; nothing unsafe is published.

XI = np.array([[0.01, -0.02, 0.015, 0.05, -0.03, 0.02]] * 3)
XID = np.array([[0.1, 0.05, -0.2, 0.3, 0.2, -0.1]] * 3)


def reference_motion_forces(kind, P, Q, XI, XID, W=None):
    """Return the forces of the core models for the samples (None where they refuse them)."""
    Q = np.asarray(Q, dtype=float)
    Q = Q / np.linalg.norm(Q, axis=1)[:, None]
    try:
        with np.errstate(all='ignore'):
            if kind == 'hexapod':
                forces = make_dynamics_model('lagrange', HEX, MASS).trajectory_forces(
                    make_trajectory(P, Q, XI, XID, W)).forces
            else:
                forces = np.array([prs3.inverse_dynamics_from_motion(
                    PRS3, 'full', p, q, xi, xid) for p, q, xi, xid in zip(P, Q, XI, XID)])
    except (ValueError, ArithmeticError):
        return None
    return forces if np.all(np.isfinite(forces)) else None


def _arrays(msg):
    pts = msg.points
    P = [[p.transforms[0].translation.x, p.transforms[0].translation.y,
          p.transforms[0].translation.z] for p in pts]
    Q = [[p.transforms[0].rotation.x, p.transforms[0].rotation.y, p.transforms[0].rotation.z,
          p.transforms[0].rotation.w] for p in pts]

    def six(items):
        return [[t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z]
                for t in items]
    return (np.array(P), np.array(Q), np.array(six(p.velocities[0] for p in pts)),
            np.array(six(p.accelerations[0] for p in pts)))


def judge_trajectory(pl, msg, wrench=None, cache=None):
    """
    Check the answer to one trajectory: the reference forces, or refused and diagnosed.

    :param cache: optional dict keeping the reference forces of messages seen before.
    """
    node, out = pl.node, pl.out
    rejected = call_counted(node, out, node._on_trajectory, msg, assert_dynamics_outputs_safe)
    answers = messages(out, 'leg_forces')
    if answers:
        assert node.report.rejected == rejected, 'answered and counted as refused'
        assert msg.header.frame_id in ('', pl.mechanism.geometry.base_frame)
        P, Q, V, A = _arrays(msg)
        assert np.all(np.isfinite(np.c_[P, Q, V, A])), 'non-finite trajectory answered'
        W = None if wrench is None else np.tile(wrench, (len(P), 1))
        if cache is None or id(msg) not in cache:
            expected = reference_motion_forces(pl.kind, P, Q, V, A, W)
            if cache is not None:
                cache[id(msg)] = expected
        expected = cache[id(msg)] if cache is not None else expected
        assert expected is not None, 'answered where the reference model refuses'
        assert_forces_agree(answers[0].effort, expected[0])
        assert (answers[0].header.stamp.sec, answers[0].header.stamp.nanosec) == (
            msg.header.stamp.sec, msg.header.stamp.nanosec)
        if len(P) > 1:
            legs = messages(out, 'leg_trajectory')[0]
            assert_forces_agree([p.effort for p in legs.points], expected)
        return True
    assert node.report.rejected == rejected + 1, 'nothing published and no refusal counted'
    field, reason = node.report.last_rejection
    assert field.startswith('desired_trajectory') or field in ('limits', 'dynamics'), field
    assert reason and len(reason) < 2000, len(reason)
    assert_refusal_diagnosed(node, out, field, 'trajectories_rejected')
    return False


def _good_trajectory(pl, k=0, points=3):
    wobble = 0.002 * np.sin(0.37 * k)
    return trajectory_msg(pl.P[:points] + [wobble, 0.0, -wobble], pl.Q[:points],
                          XI[:points] * (1 + wobble), XID[:points], dt=0.01)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_matrix_every_trajectory_field_at_every_extreme(platforms, kind):
    pl = platforms[kind]
    matrix = Matrix()
    for points in (1, 3):       # the one-point path and the general one
        good = _good_trajectory(pl, points=points)
        for case, _, msg in extreme_variants(good):
            matrix.check(f'{points} points: {case}', judge_trajectory, pl, msg)
        for case, msg in header_variants(good):
            matrix.check(f'{points} points: {case}', judge_trajectory, pl, msg)
        for label, text in HOSTILE_TEXTS.items():
            msg = _good_trajectory(pl, points=points)
            msg.joint_names = [text] * 3            # not used: answered as usual
            matrix.check(f'{points} points: joint_names={label}', judge_trajectory, pl, msg)
    matrix.check('empty', judge_trajectory, pl, MultiDOFJointTrajectory())
    matrix.check('next good trajectory', lambda: assert_true(judge_trajectory(
        pl, _good_trajectory(pl))))
    matrix.assert_clean()
    assert matrix.cases > 500


def assert_true(value):
    """Assert, as a function (for Matrix.check)."""
    assert value


def judge_wrench(pl, msg):
    """Check that a wrench is applied (reference forces) or refused and diagnosed."""
    node = pl.node
    rejected = node.report.rejected
    node._on_wrench(msg)
    f, m = msg.wrench.force, msg.wrench.torque
    values6 = [f.x, f.y, f.z, m.x, m.y, m.z]
    if node.report.rejected == rejected + 1:
        assert len(node.report.last_rejection[1]) < 2000
        node._wrench = None
        return
    assert node.report.rejected == rejected and msg.header.frame_id in ('', 'base')
    assert np.all(np.isfinite(values6))
    try:
        judge_trajectory(pl, _good_trajectory(pl), np.array(values6))
    finally:
        node._wrench = None


def test_matrix_every_wrench_field_at_every_extreme(platforms):
    pl = platforms['hexapod']
    matrix = Matrix()
    good = _wrench([1.0, -2.0, 3.0])
    good.wrench.torque.x = 0.2
    for case, _, msg in extreme_variants(good, skip=('header',)):
        matrix.check(case, judge_wrench, pl, msg)
    for case, msg in header_variants(good):
        if not case.startswith('frame_id'):
            msg.header.frame_id = ''
        matrix.check(case, judge_wrench, pl, msg)
    matrix.assert_clean()
    assert matrix.cases > 40


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_burst_of_random_good_and_bad_trajectories(platforms, kind):
    """10 000 setpoints and trajectories, good and hostile mixed: each judged on its own."""
    pl = platforms[kind]
    node = pl.node
    rng = np.random.default_rng(17)
    pool = [msg for points in (1, 3) for _, _, msg in extreme_variants(
        _good_trajectory(pl, points=points))]
    pool += [msg for _, msg in header_variants(_good_trajectory(pl, points=1))]
    good = [_good_trajectory(pl, k, points=1 + 2 * (k % 10 == 0)) for k in range(40)]
    matrix, cache = Matrix(), {}
    received = node.report.received
    pl.out.copying = False          # each output is judged before the next input
    try:
        for k in range(10_000):
            if rng.random() < 0.5:
                msg = good[rng.integers(len(good))]
                matrix.check(k, lambda msg=msg: assert_true(judge_trajectory(pl, msg,
                                                                             cache=cache)))
            else:
                matrix.check(k, judge_trajectory, pl, pool[rng.integers(len(pool))],
                             cache=cache)
    finally:
        pl.out.copying = True
    matrix.assert_clean()
    assert node.report.received - received == 10_000
    node._publish_diagnostics()
    assert int(values(statuses(pl.out)[-1])['trajectories_rejected']) == node.report.rejected


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_trajectory_of_10_5_points_is_answered_and_with_a_bad_last_point_refused(
        platforms, kind):
    pl = platforms[kind]
    node, out = pl.node, pl.out
    n = 100_000
    msg = long_trajectory(pl.P[0], pl.Q[0], n)
    out.clear()
    out.copying = False             # looked at before the next input; a copy takes seconds
    try:
        node._on_trajectory(msg)
    finally:
        out.copying = True
    legs = messages(out, 'leg_trajectory')
    assert len(legs) == 1 and len(legs[0].points) == n
    assert_dynamics_outputs_safe(node, out)
    expected = reference_forces(kind, pl.P[:1], pl.Q[:1])[0]
    assert_allclose(legs[0].points[-1].effort, expected, rtol=1e-9)
    if kind != 'hexapod':
        return
    # The same with the last point out of reach: refused, and the point named.
    last = copy.deepcopy(msg.points[-1])
    last.transforms = [copy.deepcopy(last.transforms[0])]
    last.transforms[0].translation.z = 5.0
    msg.points = msg.points[:-1] + [last]
    out.clear()
    rejected = node.report.rejected
    node._on_trajectory(msg)
    assert not messages(out, 'leg_forces') and node.report.rejected == rejected + 1
    assert node.report.last_rejection[0] == 'limits'
    assert f'point {n - 1} ' in node.report.last_rejection[1]
    pl.expect_alive()
