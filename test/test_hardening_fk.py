# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""fk_node against bad joint_states (6-3 closed form, 6-6 Newton, 3-PRS), and at a singularity."""

import math

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.nodes import fk_params
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from support.hardening import (actuator_residuals, assert_fk_outputs_safe,
                               assert_refusal_diagnosed, call_counted, capture, extreme_variants,
                               finite, header_variants, HOSTILE_STAMPS, HOSTILE_TEXTS, joint_state,
                               Matrix, messages, pose_msg, statuses, twist_msg, values,
                               warned_fields)
from support.mechanisms import CONFIG_DIR
from support.ros_harness import overrides, RosHarness

CONFIGS = {'geng': CONFIG_DIR / 'geng1992_example.yaml', 'hexapod': CONFIG_DIR / 'hexapod.yaml',
           'prs3': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
NAN, INF = math.nan, math.inf
#: Statuses of lengths that no pose can have (closed form, Newton or the overflow guard).
NO_POSE = ('no_real_solution', 'no_solution_in_delta', 'invalid_input', 'joint_states.position')


class Platform:
    """One fk_node in its own namespace, fed at 100 Hz stamps, with its output captured."""

    def __init__(self, ros, kind):
        self.ros, self.kind = ros, kind
        self.node = FKNode(context=ros.context, namespace=kind, parameter_overrides=overrides(
            CONFIGS[kind], diagnostics_period=0.1, warn_throttle_period=10.0,
            fk_stale_timeout=60.0))
        ros.executor.add_node(self.node)
        ros.nodes.append(self.node)
        self.mechanism = self.node.mechanism
        self.names = list(self.mechanism.actuator_names)
        self.home = self.mechanism.home_actuators().tolist()
        self.out = capture(self.node)
        self.pub = ros.probe.create_publisher(JointState, f'/{kind}/joint_states', 10)
        assert ros.wait_for_subscribers(self.pub)
        self.stamp_ns = 1_000_000_000

    def stamp(self):
        """Return the next stamp, 10 ms after the previous one."""
        self.stamp_ns += 10_000_000
        return divmod(self.stamp_ns, 1_000_000_000)

    def state(self, names=None, positions=None, velocities=(), stamp=None):
        sec, nanosec = stamp if stamp is not None else self.stamp()
        return joint_state(self.names if names is None else names,
                           self.home if positions is None else positions, velocities,
                           sec=sec, nanosec=nanosec)

    def send(self, msg):
        self.pub.publish(msg)

    def expect_pose_of(self, lengths, count=1):
        """Wait for ``count`` poses and check the last reproduces ``lengths`` (IK)."""
        assert self.ros.wait_for(lambda: len(messages(self.out, 'estimated_pose')) >= count)
        pose = messages(self.out, 'estimated_pose')[-1].pose
        p, o = pose.position, pose.orientation
        answer = self.mechanism.ik(p.x, p.y, p.z, o.x, o.y, o.z, o.w)
        assert_allclose(answer.commands, lengths, atol=1e-9)

    def at_home(self):
        """Track the home pose (acquire it after a reset)."""
        self.out.clear()
        self.send(self.state())
        self.expect_pose_of(self.home)
        self.out.clear()


@pytest.fixture(scope='module')
def platforms():
    with RosHarness() as ros:
        yield {kind: Platform(ros, kind) for kind in CONFIGS}


def _perturbed(pl, index, value):
    lengths = list(pl.home)
    lengths[index] = value
    return lengths


def _jump(pl):
    g = pl.mechanism.geometry
    return pl.mechanism.ik(*(g.home_position + [0.0, 0.0, 0.05]), 0.0, 0.0, 0.0, 1.0).commands


def _stamps(pl, offset_ns):
    first = pl.stamp()
    ns = first[0] * 1_000_000_000 + first[1] + offset_ns
    return [pl.state(stamp=first), pl.state(stamp=divmod(ns, 1_000_000_000))]


# id -> (message factory -> list of JointState, expected field(s), pose published?)
CASES = {
    'names_missing_leg': (lambda pl: [pl.state(pl.names[:-1], pl.home[:-1])],
                          'joint_states.name', False),
    'names_empty': (lambda pl: [pl.state([], [])], 'joint_states.name', False),
    'names_duplicate_leg': (lambda pl: [pl.state(pl.names + pl.names[:1],
                                                 pl.home + [pl.home[0] + 0.05])],
                            'joint_states.name', False),
    'position_fewer_than_names': (lambda pl: [pl.state(positions=pl.home[:-1])],
                                  'joint_states.position', False),
    'position_more_than_names': (lambda pl: [pl.state(positions=pl.home + [0.5])],
                                 'joint_states.position', False),
    'position_nan': (lambda pl: [pl.state(positions=_perturbed(pl, 1, NAN))],
                     'joint_states.position', False),
    'position_inf': (lambda pl: [pl.state(positions=_perturbed(pl, 0, INF))],
                     'joint_states.position', False),
    'position_minus_inf': (lambda pl: [pl.state(positions=_perturbed(pl, 2, -INF))],
                           'joint_states.position', False),
    'length_negative': (lambda pl: [pl.state(positions=[-abs(v) - 0.1 for v in pl.home])],
                        ('invalid_input', 'no_solution_in_delta'), False),
    'length_zero': (lambda pl: [pl.state(positions=[0.0] * len(pl.home))],
                    ('invalid_input', 'no_solution_in_delta'), False),
    'lengths_without_real_solution': (lambda pl: [pl.state(positions=[
        5.0 if i % 2 else 0.01 for i in range(len(pl.home))])], NO_POSE, False),
    'lengths_huge': (lambda pl: [pl.state(positions=[1e308] * len(pl.home))], NO_POSE, False),
    'one_length_1e308': (lambda pl: [pl.state(positions=_perturbed(pl, 2, 1e308))],
                         'invalid_input', False),
    'one_length_minus_1e308': (lambda pl: [pl.state(positions=_perturbed(pl, 1, -1e308))],
                               'invalid_input', False),
    'one_length_denormal': (lambda pl: [pl.state(positions=_perturbed(pl, 0, 5e-324))],
                            NO_POSE, False),
    'jump_beyond_delta': (lambda pl: [pl.state(positions=_jump(pl))], 'no_solution_in_delta',
                          False),
    'velocity_fewer_than_names': (lambda pl: [pl.state(velocities=[0.01])],
                                  'joint_states.velocity', True),
    'velocity_nan': (lambda pl: [pl.state(velocities=[NAN] * len(pl.home))],
                     'joint_states.velocity', True),
    'velocity_overflowing_twist': (lambda pl: [pl.state(velocities=[
        1.7e308 * (-1) ** i for i in range(len(pl.home))])], 'estimated_twist', True),
    'stamp_backwards': (lambda pl: _stamps(pl, -500_000_000), 'joint_states.header.stamp',
                        True),
    'stamp_repeated': (lambda pl: _stamps(pl, 0), 'joint_states.header.stamp', True),
}


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('case', list(CASES))
def test_bad_measurement_is_diagnosed_nothing_wrong_published_and_survived(platforms, kind,
                                                                           case):
    pl = platforms[kind]
    make, fields, published = CASES[case]
    fields = (fields,) if isinstance(fields, str) else fields
    pl.at_home()
    for msg in make(pl):
        pl.send(msg)
    assert pl.ros.wait_for(lambda: set(fields) & set(warned_fields(pl.out)), timeout=3.0), \
        warned_fields(pl.out)
    assert_fk_outputs_safe(pl.node, pl.out)
    if published:
        pl.expect_pose_of(pl.home)
        assert not messages(pl.out, 'estimated_twist')
    else:
        assert not messages(pl.out, 'estimated_pose')
        assert not messages(pl.out, 'estimated_twist')
    status = [s for s in statuses(pl.out) if values(s).get('last_rejection_field') in fields]
    assert status[-1].level >= DiagnosticStatus.WARN and values(status[-1])['last_rejection']
    # Alive and correct on the next good measurement.
    pl.out.clear()
    pl.send(pl.state())
    pl.expect_pose_of(pl.home)


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('case', ['extra_joint', 'extra_joint_nan', 'reordered'])
def test_extra_and_reordered_names_give_the_correct_pose(platforms, kind, case):
    pl = platforms[kind]
    pl.at_home()
    g = pl.mechanism.geometry
    q = Rotation.from_euler('xy', [0.001, -0.0005]).as_quat()
    answer = pl.mechanism.ik(*(g.home_position + [0.0, 0.0, 0.0005]), *q)
    lengths = answer.commands
    order = list(reversed(range(len(pl.names))))
    names = [pl.names[i] for i in order]
    positions = [lengths[i] for i in order]
    if case != 'reordered':
        names = ['gripper'] + names + ['wrist']
        positions = [0.1 if case == 'extra_joint' else NAN] + positions + [INF]
    pl.send(pl.state(names, positions))
    pl.expect_pose_of(lengths)
    assert not [s for s in statuses(pl.out) if s.level >= DiagnosticStatus.WARN
                and values(s).get('last_rejection_field', '').startswith('joint_states')]


WIDE = {'leg_min_length': [0.1] * 6, 'leg_max_length': [1.0] * 6,
        'base_joint_max_angle': 1.5, 'platform_joint_max_angle': 1.5}


@pytest.mark.parametrize('kind', ['geng', 'hexapod'])
def test_tracking_into_a_singular_pose_publishes_no_wrong_twist(kind):
    """Rotate the platform about z up to the singular 90 degrees, leg rates included."""
    with RosHarness() as ros:
        ik = ros.add(IKNode, CONFIGS[kind], **WIDE)
        fk = ros.add(FKNode, CONFIGS[kind], **WIDE)
        ik_out, fk_out = capture(ik), capture(fk)
        g = fk.geometry
        rate = 0.5
        for k, psi in enumerate(np.linspace(0.0, math.pi / 2, 46)):
            ik_out.clear()
            ik._on_twist(twist_msg([0, 0, 0, 0, 0, rate]))
            ik._on_target(pose_msg(g.home_position, Rotation.from_euler('z', psi).as_quat()))
            command = messages(ik_out, 'leg_lengths')[0]
            assert len(command.velocity) == 6      # IK is regular at the singular pose
            fk._on_joint_states(joint_state(g.leg_names, command.position, command.velocity,
                                            sec=10, nanosec=20_000_000 * k))
        assert_fk_outputs_safe(fk, fk_out)
        cond = fk.mechanism.condition_number(*fk.tracker.pose)
        assert cond > fk_params.CONDITION_WARNING
        # Every twist published is the commanded one; at the singular pose none is.
        twists = messages(fk_out, 'estimated_twist')
        assert 40 <= len(twists) < 46
        assert_allclose([t.twist.angular.z for t in twists], rate, atol=1e-6)
        assert fk.report.last_rejection[0] == 'estimated_twist'
        fk._publish_diagnostics()
        last = statuses(fk_out)[-1]
        assert last.level == DiagnosticStatus.WARN
        assert float(values(last)['jacobian_condition_number']) > fk_params.CONDITION_WARNING


def _pose_lengths(pl, dz):
    g = pl.mechanism.geometry
    return pl.mechanism.ik(*(g.home_position + [0.0, 0.0, dz]), 0.0, 0.0, 0.0, 1.0).commands


MS, S = 1_000_000, 1_000_000_000
# id -> [(stamp offset from now (ns), height above home (m), may it be published?)]: stamps
# chosen to widen delta (future, backwards, equal, 1 ns apart) around a jump of the legs.
STAMP_ATTACKS = {
    'home_1ns_move_then_home_1000s_later': [(MS, 0.0, True), (MS + 1, 5e-4, True),
                                            (1000 * S, 0.0, False), (2 * MS, 0.0, True)],
    'backwards_stamp_with_a_jump': [(MS, 0.0, True), (-S // 2, 0.08, False),
                                    (2 * MS, 0.0, True)],
    'equal_stamp_with_a_jump': [(MS, 0.0, True), (MS, 0.05, False), (2 * MS, 0.0, True)],
    'one_nanosecond_with_a_jump': [(MS, 0.0, True), (MS + 1, 0.05, False),
                                   (2 * MS, 0.0, True)],
    'future_stamp_with_a_jump': [(MS, 0.0, True), (1000 * S, 0.1, False),
                                 (2 * MS, 0.0, True)],
    'future_then_jump_on_the_new_timeline': [(MS, 0.0, True), (1000 * S, 0.0, False),
                                             (1000 * S + MS, 0.07, False),
                                             (2 * MS, 0.0, True)],
}


@pytest.mark.parametrize('kind', sorted(CONFIGS))
@pytest.mark.parametrize('attack', list(STAMP_ATTACKS))
def test_no_stamp_sequence_lets_a_jump_or_another_mode_through(platforms, kind, attack):
    """Every pose published is the continuation of the motion; what it cannot be is refused."""
    pl = platforms[kind]
    pl.at_home()
    base_ns = pl.stamp_ns
    sent = []
    for offset, dz, allowed in STAMP_ATTACKS[attack]:
        stamp = divmod(base_ns + offset, S)
        sent.append((stamp, dz, allowed))
        pl.send(pl.state(positions=_pose_lengths(pl, dz), stamp=stamp))
    pl.stamp_ns = base_ns + 3 * MS
    last = sent[-1][0]

    def stamps():
        return [(m.header.stamp.sec, m.header.stamp.nanosec)
                for m in messages(pl.out, 'estimated_pose')]
    assert pl.ros.wait_for(lambda: last in stamps(), timeout=3.0)
    g = pl.mechanism.geometry
    for m in messages(pl.out, 'estimated_pose'):
        stamp = (m.header.stamp.sec, m.header.stamp.nanosec)
        p, o = m.pose.position, m.pose.orientation
        truths = [dz for s, dz, allowed in sent if s == stamp and allowed]
        assert truths, f'published the pose stamped {stamp}, a measurement to refuse'
        assert min(abs(p.z - g.home_position[2] - dz) for dz in truths) < 1e-9
        assert_allclose([p.x, p.y], g.home_position[:2], atol=1e-9)
        assert abs(abs(o.w) - 1.0) < 1e-12
    # Every measurement that may be published was, and the node says why it refused.
    assert sorted(stamps()) == sorted(s for s, _, allowed in sent if allowed)
    pl.node._publish_diagnostics()          # the immediate report is throttled to 10 Hz
    assert set(warned_fields(pl.out)) & {'joint_states.header.stamp', 'no_solution_in_delta'}
    assert_fk_outputs_safe(pl.node, pl.out)


# -- the hostile matrix: every field at every extreme, hostile headers and names, bursts --
# Callbacks are called directly. Each measurement either gives a pose that reproduces its
# lengths (checked against the geometry alone) and continues the tracked mode, or is
# refused, counted and diagnosed with the field; nothing unsafe is published.

def _measurement(pl, lengths=None, rates=None, names=None, stamp=None):
    msg = pl.state(names, list(pl.home if lengths is None else lengths),
                   list(rates) if rates is not None else [0.0] * len(pl.home), stamp)
    msg.effort = [1.5] * len(msg.name)
    return msg


def _restart(pl):
    """Forget the tracked pose and the last stamp; acquire home again."""
    node = pl.node
    node.tracker.reset()
    node._last_stamp_ns = node._last_receive_ns = None
    node._twist = None
    pl.out.clear()
    node._on_joint_states(_measurement(pl))
    assert messages(pl.out, 'estimated_pose'), 'home not acquired'


def judge_measurement(pl, msg, previous=None, *, tol=1e-9):
    """Check the node's answer to one measurement: a correct pose, or refused and diagnosed."""
    node, out, m = pl.node, pl.out, pl.mechanism
    rejected = call_counted(node, out, node._on_joint_states, msg, assert_fk_outputs_safe)
    poses = messages(out, 'estimated_pose')
    index = {name: k for k, name in enumerate(msg.name)}
    if poses:
        assert node.report.rejected == rejected, 'a pose published and the measurement refused'
        assert len(poses) == 1 and sorted(set(msg.name) & set(pl.names)) == sorted(pl.names)
        assert len(msg.position) == len(msg.name)
        lengths = [msg.position[index[n]] for n in pl.names]
        assert finite(lengths)
        pose = poses[0]
        assert (pose.header.stamp.sec, pose.header.stamp.nanosec) == (
            msg.header.stamp.sec, msg.header.stamp.nanosec)
        p, o = pose.pose.position, pose.pose.orientation
        residual = actuator_residuals(m, lengths, [p.x, p.y, p.z], [o.x, o.y, o.z, o.w])
        assert np.abs(residual).max() < tol, residual
        if previous is not None:        # the tracked mode continues: no branch jump
            jump = np.linalg.norm(np.array([p.x, p.y, p.z]) - previous)
            assert jump < 0.02, f'the pose jumped by {jump:.3g} m'
        for twist in messages(out, 'estimated_twist'):
            rates = [msg.velocity[index[n]] for n in pl.names]
            assert finite(rates)
        return np.array([p.x, p.y, p.z])
    assert not messages(out, 'estimated_twist')
    assert node.report.rejected == rejected + 1, 'no pose and no refusal counted'
    field, reason = node.report.last_rejection
    assert reason and len(reason) < 2000, len(reason)
    assert_refusal_diagnosed(node, out, field, 'measurements_rejected')
    return None


def _variants(pl):
    """Every float field at every extreme, hostile headers, and bad names."""
    good = _measurement(pl, stamp=(50, 0))
    yield from ((case, msg) for case, _, msg in extreme_variants(good, skip=('header',)))
    yield from header_variants(good)
    n = len(pl.names)
    for label, text in HOSTILE_TEXTS.items():
        yield f'name={label}', _measurement(pl, names=[text] + pl.names[1:], stamp=(50, 0))
        yield f'extra_name={label}', _measurement(pl, names=pl.names + [text],
                                                  lengths=pl.home + [0.1],
                                                  rates=[0.0] * (n + 1), stamp=(50, 0))
    yield 'names_duplicate_extra_joint', _measurement(
        pl, names=pl.names + ['gripper', 'gripper'], lengths=pl.home + [0.1, 0.2],
        rates=[0.0] * (n + 2), stamp=(50, 0))
    yield 'names_mismatched', _measurement(pl, names=[f'leg_{k}' for k in range(7, 7 + n)],
                                           stamp=(50, 0))
    yield 'names_one_leg_twice', _measurement(pl, names=pl.names[:-1] + pl.names[:1],
                                              stamp=(50, 0))
    yield 'names_empty_strings', _measurement(pl, names=[''] * n, stamp=(50, 0))
    yield 'names_more_than_positions', _measurement(pl, names=pl.names + ['gripper'],
                                                    stamp=(50, 0))


def _matrix_params():
    out = []
    for kind in sorted(CONFIGS):
        pl_names = ['leg_1', 'leg_2', 'leg_3'] if kind == 'prs3' else [
            f'leg_{k}' for k in range(1, 7)]
        for i in range(len(pl_names)):
            out.append(pytest.param(kind, i, id=f'{kind}-position[{i}]=1e308'))
    return out


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_matrix_every_measurement_field_at_every_extreme(platforms, kind):
    pl = platforms[kind]
    matrix = Matrix()
    for case, msg in _variants(pl):
        if kind == 'hexapod' and case.startswith('position[') and case.endswith('=1e308'):
            continue            # one leg at 1e308: a test of its own below
        _restart(pl)
        if not case.startswith('stamp='):
            msg.header.stamp.sec, msg.header.stamp.nanosec = pl.stamp()     # 10 ms later
        matrix.check(case, judge_measurement, pl, msg, pl.node.tracker.pose[0])
    _restart(pl)
    matrix.check('next good measurement', judge_measurement, pl,
                 _measurement(pl, stamp=(60, 0)), pl.node.tracker.pose[0])
    matrix.assert_clean()
    assert matrix.cases >= 18 * len(pl.names) + 15


@pytest.mark.parametrize('kind, leg', _matrix_params())
def test_matrix_one_leg_at_1e308(platforms, kind, leg):
    pl = platforms[kind]
    _restart(pl)
    lengths = list(pl.home)
    lengths[leg] = 1e308
    assert judge_measurement(pl, _measurement(pl, lengths, stamp=(50, 0))) is None
    _restart(pl)


def _path_lengths(pl, count):
    """Actuator positions along a slow smooth motion about home (1 mm at most)."""
    g, m = pl.mechanism.geometry, pl.mechanism
    t = np.linspace(0.0, 1.0, count)
    out = []
    for k in range(count):
        p = g.home_position + 1e-3 * np.array([np.sin(3 * t[k]), np.cos(2 * t[k]) - 1.0,
                                               0.5 * np.sin(5 * t[k])])
        q = Rotation.from_euler('xy', [2e-3 * np.sin(4 * t[k]), 1e-3 * t[k]]).as_quat()
        out.append(m.ik(*p, *q).commands)
    return out


@pytest.mark.parametrize('kind', sorted(CONFIGS))
def test_burst_of_random_good_and_bad_measurements(platforms, kind):
    """Good measurements along a motion, hostile ones mixed in; each judged on its own."""
    pl = platforms[kind]
    node = pl.node
    count = 2_000 if kind == 'geng' else 10_000     # every mode in closed form: 0.7 ms each
    rng = np.random.default_rng(16)
    path = _path_lengths(pl, count)
    _restart(pl)
    # Hostile stamps are left to test_a_hostile_stamp_does_not_make_the_tracked_mode_jump.
    bad = [(case, msg) for case, msg in _variants(pl) if not (
        kind == 'hexapod' and case.startswith('position[') and case.endswith('=1e308'))
        and not case.startswith('stamp=')]
    matrix = Matrix()
    previous = node.tracker.pose[0]
    good = 0
    history = []
    pl.out.copying = False          # each output is judged before the next input
    try:
        for k in range(count):
            stamp = pl.stamp()
            if rng.random() < 0.5:          # velocities in one in ten (a 3-PRS twist: 2 ms)
                rates = None if rng.random() < 0.1 else ()
                case, msg = 'good', _measurement(pl, path[k], rates, stamp=stamp)
                good += 1
            else:
                case, msg = bad[rng.integers(len(bad))]
                if not case.startswith('stamp='):
                    msg.header.stamp.sec, msg.header.stamp.nanosec = stamp
            history = history[-3:] + [case]
            matrix.check(f'{k} (after {", ".join(history[:-1])}): {case}', judge_measurement,
                         pl, msg, previous, tol=1e-8)
            poses = messages(pl.out, 'estimated_pose')
            if poses:
                p = poses[0].pose.position
                previous = np.array([p.x, p.y, p.z])
            elif case == 'good':
                matrix.failures.append(f'{k} (after {", ".join(history[:-1])}): good '
                                       'measurement refused')
    finally:
        pl.out.copying = True
    matrix.assert_clean()
    node._publish_diagnostics()
    status = statuses(pl.out)[-1]
    assert int(values(status)['measurements_rejected']) == node.report.rejected
    assert good > count // 3


def assert_true(value):
    """Assert, as a function (for Matrix.check)."""
    assert value


@pytest.mark.parametrize('kind', ['geng', 'hexapod', 'prs3'])
def test_a_hostile_stamp_does_not_make_the_tracked_mode_jump(platforms, kind):
    """Along a motion, now and then home again (1 mm off) with each hostile stamp."""
    pl = platforms[kind]
    path = _path_lengths(pl, 800)
    _restart(pl)
    previous = pl.node.tracker.pose[0]
    jumps = []
    hostile = list(HOSTILE_STAMPS.values())
    for k, lengths in enumerate(path):
        stamp = pl.stamp()
        if k % 20 == 10:
            msg = _measurement(pl, stamp=hostile[(k // 20) % len(hostile)])
        else:
            msg = _measurement(pl, lengths, stamp=stamp)
        pl.out.clear()
        pl.node._on_joint_states(msg)
        poses = messages(pl.out, 'estimated_pose')
        if poses:
            p = poses[0].pose.position
            now = np.array([p.x, p.y, p.z])
            if np.linalg.norm(now - previous) > 0.02:
                jumps.append((k, float(np.linalg.norm(now - previous))))
            previous = now
    _restart(pl)
    assert not jumps, jumps
