# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""ik_node against bad messages (hexapod, 3-PRS): nothing unsafe, a diagnostic, still alive."""

import copy
import math
import time
import warnings

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TwistStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.ik_node import IKNode
from support.hardening import (actuator_residuals, assert_ik_outputs_safe,
                               assert_refusal_diagnosed, call_counted, capture, extreme_variants,
                               finite, header_variants, long_trajectory, Matrix, messages,
                               pose_msg, rotation_matrix, statuses, trajectory_msg, twist_msg,
                               values, warned_fields)
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides, RosHarness

from trajectory_msgs.msg import MultiDOFJointTrajectory

CONFIGS = {'hexapod': CONFIG_DIR / 'hexapod.yaml', 'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
MECHANISMS = {k: mechanism_from_file(v) for k, v in CONFIGS.items()}
HEX = MECHANISMS['hexapod'].geometry
IDENTITY = (0.0, 0.0, 0.0, 1.0)
NAN, INF = math.nan, math.inf


class Platform:
    """One ik_node in its own namespace, the probe's publishers and the captured output."""

    def __init__(self, ros, kind):
        self.ros, self.kind = ros, kind
        self.node = IKNode(context=ros.context, namespace=kind, parameter_overrides=overrides(
            CONFIGS[kind], diagnostics_period=0.1, warn_throttle_period=10.0))
        ros.executor.add_node(self.node)
        ros.nodes.append(self.node)
        self.mechanism = self.node.mechanism
        self.out = capture(self.node)
        probe = ros.probe
        self.pubs = {
            'target': probe.create_publisher(PoseStamped, f'/{kind}/target_pose', 10),
            'twist': probe.create_publisher(TwistStamped, f'/{kind}/target_twist', 10),
            'check_pose': probe.create_publisher(PoseStamped, f'/{kind}/check_pose', 10),
            'check_trajectory': probe.create_publisher(MultiDOFJointTrajectory,
                                                       f'/{kind}/check_trajectory', 10)}
        for pub in self.pubs.values():
            assert ros.wait_for_subscribers(pub)

    def home_target(self, **kw):
        return pose_msg(self.mechanism.geometry.home_position, IDENTITY, **kw)

    def expect_alive(self):
        """Check that the next good target gives the correct commands."""
        self.out.clear()
        self.pubs['target'].publish(self.home_target(sec=99, nanosec=1))
        assert self.ros.wait_for(lambda: messages(self.out, 'leg_lengths'))
        msg = messages(self.out, 'leg_lengths')[0]
        assert_allclose(msg.position, self.mechanism.home_actuators(), atol=1e-12)
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (99, 1)
        assert_ik_outputs_safe(self.node, self.out)


@pytest.fixture(scope='module')
def platforms():
    with RosHarness() as ros:
        yield {kind: Platform(ros, kind) for kind in CONFIGS}


def _q(axis, angle):
    return Rotation.from_euler(axis, angle).as_quat()


def _zero_leg_target(m):
    g = m.geometry
    return pose_msg(g.base_joints[0] - g.platform_joints[0], IDENTITY)


HUGE_TWIST = (1.7e308, -1.7e308, 1.7e308, 1.7e308, -1.7e308, 1.7e308)

# id -> (mechanisms, [(publisher, message factory of the mechanism)], field).
CASES = {
    'position_nan_x': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [NAN, 0, 0.5], IDENTITY))], 'target_pose.pose.position'),
    'position_inf_y': (('hexapod',), [('target', lambda m: pose_msg(
        [0, INF, 0.5], IDENTITY))], 'target_pose.pose.position'),
    'position_minus_inf_z': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [0, 0, -INF], IDENTITY))], 'target_pose.pose.position'),
    'orientation_nan': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [0, 0, 0.5], [0, NAN, 0, 1]))], 'target_pose.pose.orientation'),
    'orientation_inf': (('hexapod',), [('target', lambda m: pose_msg(
        [0, 0, 0.5], [INF, 0, 0, 1]))], 'target_pose.pose.orientation'),
    'quaternion_zero': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [0, 0, 0.5], [0, 0, 0, 0]))], 'target_pose.pose.orientation'),
    'quaternion_non_unit': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [0, 0, 0.5], [0, 0, 0, 1.2]))], 'target_pose.pose.orientation'),
    'quaternion_huge': (('hexapod',), [('target', lambda m: pose_msg(
        [0, 0, 0.5], [1e300, 0, 0, 1e300]))], 'target_pose.pose.orientation'),
    'frame_wrong': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        m.geometry.home_position, IDENTITY, frame='world'))], 'target_pose.header.frame_id'),
    'outside_workspace_high': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [0, 0, 0.8], IDENTITY))], 'limits'),
    'outside_workspace_tilt': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        m.geometry.home_position, _q('x', 1.2)))], 'limits'),
    'outside_workspace_huge': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        [1e300, -1e300, 1e300], IDENTITY))], 'limits'),
    'turned_over': (('hexapod', 'prs3'), [('target', lambda m: pose_msg(
        m.geometry.home_position, [1.0, 0.0, 0.0, 0.0]))], 'limits'),
    'turned_over_with_twist': (('hexapod', 'prs3'), [
        ('twist', lambda m: twist_msg([0, 0, 0.1, 0, 0, 0])),
        ('target', lambda m: pose_msg(m.geometry.home_position, [1.0, 0.0, 0.0, 0.0]))],
        'limits'),
    'singular_pose': (('hexapod',), [('target', lambda m: pose_msg(
        m.geometry.home_position, _q('z', math.pi / 2)))], 'limits'),
    'zero_length_leg_with_twist': (('hexapod',), [
        ('twist', lambda m: twist_msg([0, 0, 0.1, 0, 0, 0])),
        ('target', _zero_leg_target)], 'limits'),
    'twist_nan': (('hexapod', 'prs3'), [('twist', lambda m: twist_msg(
        [0, NAN, 0, 0, 0, 0]))], 'target_twist.twist'),
    'twist_inf': (('hexapod',), [('twist', lambda m: twist_msg(
        [0, 0, 0, INF, 0, 0]))], 'target_twist.twist'),
    'twist_frame_wrong': (('hexapod', 'prs3'), [('twist', lambda m: twist_msg(
        [0, 0, 0.1, 0, 0, 0], frame='platform'))], 'target_twist.header.frame_id'),
    'twist_overflowing_rates': (('hexapod', 'prs3'), [
        ('twist', lambda m: twist_msg(HUGE_TWIST)),
        ('target', lambda m: pose_msg(m.geometry.home_position, IDENTITY))],
        'target_twist.twist'),
}

PARAMS = [pytest.param(kind, case, id=f'{kind}-{case}')
          for case, (kinds, _, _) in CASES.items() for kind in kinds]


@pytest.mark.parametrize('kind, case', PARAMS)
def test_bad_message_is_refused_diagnosed_and_survived(platforms, kind, case):
    platform = platforms[kind]
    _, steps, field = CASES[case]
    platform.out.clear()
    for pub, make in steps:
        platform.pubs[pub].publish(make(platform.mechanism))
        platform.ros.spin_for(0.02)
    assert platform.ros.wait_for(lambda: field in warned_fields(platform.out), timeout=3.0)
    assert not messages(platform.out, 'leg_lengths')
    assert not messages(platform.out, 'leg_length_commands')
    assert not messages(platform.out, 'reachable_pose')
    if field == 'limits':
        last = [v for v in map(values, (s for a in messages(platform.out, '/diagnostics')
                                        for s in a.status))
                if v.get('last_rejection_field') == 'limits'][-1]
        assert any(k.startswith('violation.') for k in last), last
    if any(pub == 'twist' for pub, _ in steps):
        platform.ros.spin_for(0.15)      # let the twist time out (twist_timeout 0.1 s)
    platform.expect_alive()


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('stamps', [[(5, 0), (4, 0)], [(5, 0), (5, 0)], [(0, 0), (0, 0)]],
                         ids=['backwards', 'repeated', 'unset'])
def test_target_stamps_backwards_or_repeated_are_answered(platforms, kind, stamps):
    # The inverse kinematics has no state across targets: every target gets its own answer.
    platform = platforms[kind]
    platform.out.clear()
    for sec, nanosec in stamps:
        platform.pubs['target'].publish(platform.home_target(sec=sec, nanosec=nanosec))
    assert platform.ros.wait_for(lambda: len(messages(platform.out, 'leg_lengths')) == 2)
    got = [(m.header.stamp.sec, m.header.stamp.nanosec)
           for m in messages(platform.out, 'leg_lengths')]
    assert got == stamps
    for msg in messages(platform.out, 'leg_lengths'):
        assert_allclose(msg.position, platform.mechanism.home_actuators(), atol=1e-12)
    assert_ik_outputs_safe(platform.node, platform.out)


def test_non_unit_quaternion_within_tolerance_is_normalised(platforms):
    platform = platforms['hexapod']
    platform.out.clear()
    platform.pubs['target'].publish(pose_msg(HEX.home_position, [0, 0, 0, 1.0005]))
    assert platform.ros.wait_for(lambda: messages(platform.out, 'leg_lengths'))
    assert_allclose(messages(platform.out, 'leg_lengths')[0].position,
                    platform.mechanism.home_actuators(), atol=1e-12)


def _answers(platform):
    return [a.status[0] for a in messages(platform.out, 'reachability')]


QUERY_CASES = {
    'check_pose_nan': ('check_pose', lambda m: pose_msg([NAN, 0, 0.5], IDENTITY),
                       'check_pose[0].position'),
    'check_pose_zero_quaternion': ('check_pose', lambda m: pose_msg([0, 0, 0.5], [0] * 4),
                                   'check_pose[0].orientation'),
    'check_pose_frame_wrong': ('check_pose', lambda m: pose_msg(
        [0, 0, 0.5], IDENTITY, frame='world'), 'check_pose.header.frame_id'),
    'check_trajectory_empty': ('check_trajectory', lambda m: MultiDOFJointTrajectory(),
                               'check_trajectory.points'),
    'check_trajectory_no_transforms': ('check_trajectory', lambda m: _without_transforms(m),
                                       'check_trajectory.points[1].transforms'),
    'check_trajectory_time_backwards': ('check_trajectory', lambda m: trajectory_msg(
        [m.geometry.home_position] * 3, [IDENTITY] * 3, dt=-0.1),
        'check_trajectory.points[1].time_from_start'),
    'check_trajectory_inf': ('check_trajectory', lambda m: trajectory_msg(
        [m.geometry.home_position, [0, INF, 0.5]], [IDENTITY] * 2),
        'check_trajectory[1].position'),
}


def _without_transforms(m):
    msg = trajectory_msg([m.geometry.home_position] * 3, [IDENTITY] * 3)
    msg.points[1].transforms = []
    return msg


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('case', sorted(QUERY_CASES))
def test_bad_reachability_query_is_an_invalid_query_naming_the_field(platforms, kind, case):
    platform = platforms[kind]
    topic, make, field = QUERY_CASES[case]
    platform.out.clear()
    platform.pubs[topic].publish(make(platform.mechanism))
    assert platform.ros.wait_for(lambda: _answers(platform))
    status = _answers(platform)[0]
    assert status.level == DiagnosticStatus.ERROR and 'invalid query' in status.message
    assert values(status)['invalid_field'] == field
    assert not messages(platform.out, 'leg_lengths')
    platform.expect_alive()


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_query_of_a_turned_over_pose_is_unreachable_without_numpy_warnings(platforms, kind):
    # A 3-PRS turned over is where its parasitic yaw has no derivative (0 / 0).
    platform = platforms[kind]
    home = platform.mechanism.geometry.home_position
    queries = {'check_pose': pose_msg(home, [1.0, 0.0, 0.0, 0.0]),
               'check_trajectory': trajectory_msg([home] * 2, [IDENTITY, [0.0, 1.0, 0.0, 0.0]])}
    platform.out.clear()
    with warnings.catch_warnings():
        warnings.simplefilter('error', RuntimeWarning)
        for topic, msg in queries.items():
            platform.pubs[topic].publish(msg)
            platform.ros.spin_for(0.02)
        assert platform.ros.wait_for(lambda: len(_answers(platform)) == 2)
    for status in _answers(platform):
        assert status.level == DiagnosticStatus.ERROR, status.message
        assert 'invalid query' not in status.message
        assert any(k.startswith('violation.') for k in values(status)), values(status)
    platform.expect_alive()


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_huge_trajectory_query_answers_within_seconds(platforms, kind):
    platform = platforms[kind]
    rng = np.random.default_rng(3)
    n = 20_000 if kind == 'hexapod' else 10_000      # the 3-PRS costs twice as much
    home = platform.mechanism.geometry.home_position
    P = home + rng.normal(0.0, 0.002, (n, 3))
    Q = Rotation.from_rotvec(np.c_[rng.normal(0.0, 0.01, (n, 2)), np.zeros(n)]).as_quat()
    msg = trajectory_msg(P, Q)
    platform.out.clear()
    t0 = time.monotonic()
    platform.pubs['check_trajectory'].publish(msg)
    assert platform.ros.wait_for(lambda: _answers(platform), timeout=20.0)
    elapsed = time.monotonic() - t0
    assert elapsed < 10.0, elapsed
    status = _answers(platform)[0]
    assert values(status)['poses'] == str(n)
    # The executor is free again: the next target is answered at once.
    platform.expect_alive()


# -- the hostile matrix: every field at every extreme, hostile headers, bursts ------------
# Callbacks are called directly (what a callback published is known when it returns); each
# input is either answered correctly, checked against the geometry alone, or refused with
# the refusal counted and a diagnostic naming the field. Nothing unsafe is published.

REASON_CHARS = 2000        # a refusal quotes what it refuses, shortened


def _good_target(m, k=0, sec=40, nanosec=0):
    g = m.geometry
    wobble = 0.001 * math.sin(0.37 * k)
    return pose_msg(g.home_position + [0.002 + wobble, -0.001, 0.003 - wobble],
                    Rotation.from_euler('xy', [0.01 + wobble, -0.02]).as_quat(), sec=sec,
                    nanosec=nanosec)


def judge_target(platform, msg):
    """Check the node's answer to one target: correct, or refused and diagnosed."""
    node, out, m = platform.node, platform.out, platform.mechanism
    rejected = call_counted(node, out, node._on_target, msg, assert_ik_outputs_safe)
    answers = messages(out, 'leg_lengths')
    if answers:
        assert node.report.rejected == rejected, 'answered and counted as rejected'
        p, o = msg.pose.position, msg.pose.orientation
        assert finite((p.x, p.y, p.z, o.x, o.y, o.z, o.w)), 'non-finite target answered'
        answer = answers[0]
        assert (answer.header.stamp.sec, answer.header.stamp.nanosec) == (
            msg.header.stamp.sec, msg.header.stamp.nanosec)
        assert list(messages(out, 'leg_length_commands')[0].data) == list(answer.position)
        q = np.array([o.x, o.y, o.z, o.w])
        if m.has_parasitic_motion:
            reached = messages(out, 'reachable_pose')[0].pose
            rp, ro = reached.position, reached.orientation
            r = [ro.x, ro.y, ro.z, ro.w]
            assert abs(rp.z - p.z) < 1e-9
            assert_allclose(rotation_matrix(r)[:, 2], rotation_matrix(q / np.linalg.norm(q))
                            [:, 2], atol=1e-9)
            residual = actuator_residuals(m, answer.position, [rp.x, rp.y, rp.z], r)
        else:
            residual = actuator_residuals(m, answer.position, [p.x, p.y, p.z], q)
        assert np.abs(residual).max() < 1e-9, residual
        return True
    assert node.report.rejected == rejected + 1, 'refused but not counted'
    field, reason = node.report.last_rejection
    assert field.startswith(('target_pose', 'target_twist')) or field == 'limits', field
    assert reason and len(reason) < REASON_CHARS, len(reason)
    assert_refusal_diagnosed(node, out, field, 'targets_rejected')
    return False


def judge_twist(platform, msg):
    """Check that a twist is stored or refused and diagnosed, and a good target answered."""
    node = platform.node
    rejected = node.report.rejected
    node._on_twist(msg)
    t = msg.twist
    values6 = (t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z)
    frame_ok = msg.header.frame_id in ('', node.geometry.base_frame)
    if frame_ok and finite(values6):
        assert node.report.rejected == rejected
    else:
        assert node.report.rejected == rejected + 1
        assert len(node.report.last_rejection[1]) < REASON_CHARS
        if frame_ok:
            assert node._twist is None          # a non-finite twist is forgotten
    judge_target(platform, _good_target(platform.mechanism))


def judge_query(platform, msg, topic):
    """Check that a reachability query gets exactly one answer, safe and short."""
    node, out = platform.node, platform.out
    out.clear()
    (node._on_check_pose if topic == 'check_pose' else node._on_check_trajectory)(msg)
    answers = messages(out, 'reachability')
    assert len(answers) == 1 and len(answers[0].status) == 1
    status = answers[0].status[0]
    assert status.level in (DiagnosticStatus.OK, DiagnosticStatus.ERROR)
    assert len(status.message) < REASON_CHARS
    assert (answers[0].header.stamp.sec, answers[0].header.stamp.nanosec) == (
        msg.header.stamp.sec, msg.header.stamp.nanosec)
    assert not messages(out, 'leg_lengths')


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_matrix_every_target_field_at_every_extreme(platforms, kind):
    platform = platforms[kind]
    m = platform.mechanism
    matrix = Matrix()
    good = _good_target(m)
    for case, _, msg in extreme_variants(good, skip=('header',)):
        matrix.check(case, judge_target, platform, msg)
    for case, msg in header_variants(good):
        matrix.check(case, judge_target, platform, msg)
    for case, _, msg in extreme_variants(twist_msg([0.01, 0.0, -0.02, 0.0, 0.05, 0.0])):
        matrix.check(f'twist.{case}', judge_twist, platform, msg)
    for case, msg in header_variants(twist_msg([0.01, 0.0, -0.02, 0.0, 0.05, 0.0])):
        matrix.check(f'twist.{case}', judge_twist, platform, msg)
    for case, _, msg in extreme_variants(good, skip=('header',)):
        matrix.check(f'check_pose.{case}', judge_query, platform, msg, 'check_pose')
    for case, msg in header_variants(good):
        matrix.check(f'check_pose.{case}', judge_query, platform, msg, 'check_pose')
    path = trajectory_msg([m.geometry.home_position] * 2, [IDENTITY] * 2, [[0.0] * 6] * 2,
                          [[0.0] * 6] * 2)
    for case, _, msg in extreme_variants(path):
        matrix.check(f'check_trajectory.{case}', judge_query, platform, msg, 'check_trajectory')
    for case, msg in header_variants(path):
        matrix.check(f'check_trajectory.{case}', judge_query, platform, msg, 'check_trajectory')
    node = platform.node
    node._twist = None
    matrix.check('next good target', lambda: assert_true(judge_target(platform, good)))
    matrix.assert_clean()
    assert matrix.cases > 300


def assert_true(value):
    """Assert, as a function (for Matrix.check)."""
    assert value


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_burst_of_random_good_and_bad_targets(platforms, kind):
    """10 000 targets and twists, good and hostile mixed: each judged on its own."""
    platform = platforms[kind]
    node, m = platform.node, platform.mechanism
    rng = np.random.default_rng(15)
    pool = [msg for _, _, msg in extreme_variants(_good_target(m), skip=('header',))]
    pool += [msg for _, msg in header_variants(_good_target(m))]
    twists = [msg for _, _, msg in extreme_variants(twist_msg([0.0] * 6))]
    matrix = Matrix()
    node._twist = None
    answered = 0
    received, rejected = node.report.received, node.report.rejected
    platform.out.copying = False        # each output is judged before the next input
    try:
        for k in range(10_000):
            draw = rng.random()
            if draw < 0.5:
                matrix.check(k, lambda k=k: judge_target(platform, _good_target(m, k, sec=k)))
                answered += 1
            elif draw < 0.9:
                matrix.check(k, judge_target, platform, pool[rng.integers(len(pool))])
            else:
                node._on_twist(twists[rng.integers(len(twists))])
    finally:
        platform.out.copying = True
    matrix.assert_clean()
    node._twist = None
    assert judge_target(platform, _good_target(m))
    assert node.report.received - received == matrix.cases + 1
    assert node.report.accepted >= answered
    node._publish_diagnostics()
    status = statuses(platform.out)[-1]
    assert int(values(status)['targets_rejected']) == node.report.rejected > rejected


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_reachability_query_of_10_5_points_names_a_bad_last_point(platforms, kind):
    platform = platforms[kind]
    node, out = platform.node, platform.out
    n = 100_000
    home = platform.mechanism.geometry.home_position
    msg = long_trajectory(home, IDENTITY, n)
    last = copy.deepcopy(msg.points[-1])
    last.transforms = [copy.deepcopy(last.transforms[0])]
    last.transforms[0].translation.z = 5.0
    msg.points = msg.points[:-1] + [last]
    out.clear()
    node._on_check_trajectory(msg)
    status = _answers(platform)[0]
    assert status.level == DiagnosticStatus.ERROR and not messages(out, 'leg_lengths')
    assert values(status)['poses'] == str(n)
    assert values(status)['first_failure_index'] == str(n - 1)
    assert len(status.message) < REASON_CHARS
    platform.expect_alive()
