# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""fk_node against bad joint_states (6-3 closed form, 6-6 Newton, 3-PRS), and at a singularity."""

import math

from conftest import CONFIG_DIR
from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest
from ros_harness import overrides, RosHarness
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.nodes import fk_params
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from test_hardening_support import (assert_fk_outputs_safe, capture, joint_state, messages,
                                    pose_msg, statuses, twist_msg, values, warned_fields)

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
        assert fk._last_rejection[0] == 'estimated_twist'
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
