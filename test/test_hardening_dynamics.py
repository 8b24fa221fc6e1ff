# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""dynamics_node against bad trajectories and wrenches (hexapod, 3-PRS); huge trajectories."""

import math
import time

from conftest import CONFIG_DIR
from geometry_msgs.msg import WrenchStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from ros_harness import overrides, RosHarness
from scipy.spatial.transform import Rotation

from stewart_ros.core import prs3
from stewart_ros.core.config import geometry_from_file, load_params_file
from stewart_ros.core.dynamics import make_dynamics_model
from stewart_ros.core.dynamics_base import make_trajectory
from stewart_ros.core.mass_properties import mass_properties_from_parameters
from stewart_ros.nodes.dynamics_node import DynamicsNode
from test_hardening_support import (assert_dynamics_outputs_safe, capture, messages, statuses,
                                    trajectory_msg, values, warned_fields)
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
