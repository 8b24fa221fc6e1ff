# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Moves of a hexapod: exact ends, bounds on the command stream, re-plans, refusals, stops.

The stream is checked by finite differences of the commanded samples. A first difference
over one period is the mean of the velocity over it, a second difference a weighted mean of
the acceleration (a nonnegative kernel of unit mass), a third of the jerk; so a bound that
holds in continuous time holds for the differences up to rounding, ``2^k eps |x| / dt^k``.
Quantities bounded only at the samples (actuator speeds and accelerations) may exceed the
bound between samples by their next derivative times ``dt / 2``.
"""

import math
import threading
import time

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.motion.frames import BASE, TOOL, WORK
from stewart_ros.core.motion.moves import IDLE, MotionError, MotionGenerator, MOVING, STOPPING
from stewart_ros.core.motion.params import motion_config_from_parameters
from stewart_ros.core.pose import PoseError
from stewart_ros.core.registry import mechanism_from_file
from support.mechanisms import CONFIG_DIR
from support.motion_cases import homogeneous, make_generator, run

HEXAPOD = CONFIG_DIR / 'hexapod.yaml'
EPS = np.finfo(float).eps
DT = 1e-3


def generator(config_file=HEXAPOD, **params):
    return make_generator(config_file, **params)


def quat(rotvec):
    return tuple(Rotation.from_rotvec(rotvec).as_quat())


def differences(x, order):
    """k-th finite differences of rows over the period, divided by ``dt^k``."""
    return np.diff(np.asarray(x, dtype=float), order, axis=0) / DT ** order


def rounding(x, order):
    return 2 ** order * EPS * np.max(np.abs(x)) / DT ** order


def assert_tool_stream_within(stream, config, *, start=None, rotation=True):
    """Tool translation (and, for a fixed axis, rotation) bounds of the stream, by FD."""
    P = np.array(([start] if start else []) + [s.tool_position for s in stream])
    for order, bound in zip((1, 2, 3), config.kinematic.linear):
        worst = np.max(np.linalg.norm(differences(P, order), axis=1))
        assert worst <= bound + rounding(P, order), (order, worst, bound)
    if rotation:
        q0 = Rotation.from_quat(stream[0].tool_quaternion)
        angles = [(Rotation.from_quat(s.tool_quaternion) * q0.inv()).magnitude()
                  for s in stream]
        for order, bound in zip((1, 2, 3), config.kinematic.angular):
            worst = np.max(np.abs(differences(angles, order)))
            assert worst <= bound + rounding(angles, order) + 1e-6, (order, worst, bound)


TARGETS = [((0.05, 0.02, 0.58), quat([0.0, 0.0, 0.0]), BASE),
           ((0.0, -0.04, 0.60), quat([0.05, -0.08, 0.2]), BASE),
           ((-0.03, 0.01, 0.57), quat([0.1, 0.0, 0.0]), WORK)]


@pytest.mark.parametrize('position, quaternion, frame', TARGETS)
def test_move_ends_exactly_at_the_target_at_rest(position, quaternion, frame):
    gen = generator(motion_mode='move', tool_frame_pose=[0.0, 0.0, 0.06, 0.0, 0.0, 0.0, 1.0],
                    work_frame_pose=[0.01, 0.0, 0.02, *quat([0.0, 0.0, 0.3])])
    plan = gen.start(position, quaternion, frame)
    assert plan.accepted, plan.reason
    assert gen.state == MOVING
    stream = run(gen)
    assert len(stream) == round(plan.duration / DT)
    last = stream[-1]
    # exactly the accepted target, and that is the requested one (normalised), by scipy
    assert (last.tool_position, last.tool_quaternion) == plan.target
    f = gen.config.frames
    requested = homogeneous(position, quaternion)
    if frame == BASE:
        requested = (np.linalg.inv(homogeneous(f.work_position, f.work_quaternion)) @ requested
                     @ homogeneous(f.tool_position, f.tool_quaternion))
    np.testing.assert_allclose(homogeneous(last.tool_position, last.tool_quaternion), requested,
                               atol=1e-15)
    assert last.twist == (0.0,) * 6 and last.acceleration == (0.0,) * 6
    assert last.tool_twist == (0.0,) * 6 and last.tool_acceleration == (0.0,) * 6
    assert last.remaining == 0.0 and last.state == IDLE
    # the platform pose and the legs of the last sample, independently
    R = Rotation.from_quat(last.quaternion).as_matrix()
    if frame == BASE:
        np.testing.assert_allclose(last.position, position, atol=1e-15)
        assert (Rotation.from_quat(last.quaternion).inv()
                * Rotation.from_quat(quaternion)).magnitude() < 1e-15
    np.testing.assert_allclose(last.actuator_positions,
                               ik.leg_lengths(gen.mechanism.geometry,
                                              np.array(last.position), R), atol=1e-15)
    np.testing.assert_allclose(last.actuator_rates, 0.0, atol=0.0)
    # idle afterwards: the same pose, at rest
    assert gen.step() == last and gen.state == IDLE


def test_stream_respects_velocity_acceleration_and_jerk_bounds():
    gen = generator(max_linear_velocity=0.05, max_linear_acceleration=0.4,
                    max_linear_jerk=3.0, max_angular_velocity=0.2,
                    max_angular_acceleration=1.5, max_angular_jerk=12.0)
    start = gen.setpoint.tool_position
    plan = gen.start((0.06, -0.03, 0.60), quat([0.1, -0.05, 0.15]), BASE)
    stream = run(gen)
    assert_tool_stream_within(stream, gen.config, start=start)
    # the bounds are reached (time-optimal, not merely safe): the speed along the path
    speed = np.max(np.linalg.norm([s.tool_twist[:3] for s in stream], axis=1))
    angular = np.max(np.linalg.norm([s.tool_twist[3:] for s in stream], axis=1))
    assert max(speed / 0.05, angular / 0.2) > 0.999
    assert plan.scale == 1.0 and plan.limiting == ''


def test_move_from_rest_is_a_straight_line_and_a_fixed_axis_rotation():
    gen = generator(tool_frame_pose=[0.01, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0])
    p0, q0 = np.array(gen.setpoint.tool_position), Rotation.from_quat(gen.setpoint.tool_quaternion)
    target_p, target_r = np.array([0.04, 0.03, 0.62]), np.array([0.08, -0.12, 0.1])
    gen.start(tuple(target_p), quat(target_r), WORK)
    stream = run(gen)
    P = np.array([s.tool_position for s in stream])
    d = (target_p - p0) / np.linalg.norm(target_p - p0)
    s_lin = (P - p0) @ d / np.linalg.norm(target_p - p0)
    off_line = np.linalg.norm((P - p0) - np.outer((P - p0) @ d, d), axis=1)
    assert np.max(off_line) < 1e-12
    r = np.array([(Rotation.from_quat(s.tool_quaternion) * q0.inv()).as_rotvec()
                  for s in stream])
    rotation_target = (Rotation.from_rotvec(target_r) * q0.inv()).as_rotvec()
    s_rot = r @ rotation_target / (rotation_target @ rotation_target)
    off_axis = np.linalg.norm(r - np.outer(s_rot, rotation_target), axis=1)
    assert np.max(off_axis) < 1e-12
    # translation and rotation progress together (phase synchronisation), monotonically
    np.testing.assert_allclose(s_lin, s_rot, atol=1e-9)
    assert np.all(np.diff(s_lin) >= -1e-15) and s_lin[-1] == pytest.approx(1.0, abs=1e-15)


def test_setpoint_twists_and_rates_match_the_commanded_poses():
    """Feed-forward: the twists, accelerations and rates are derivatives of the stream."""
    gen = generator(tool_frame_pose=[0.0, 0.02, 0.08, *quat([0.1, 0.0, 0.0])],
                    work_frame_pose=[0.0, 0.0, 0.1, *quat([0.0, 0.1, 0.2])])
    gen.start((0.03, -0.02, 0.5), quat([0.05, 0.1, -0.1]), WORK)
    stream = run(gen)
    P = np.array([s.position for s in stream])
    T = np.array([s.twist for s in stream])
    A = np.array([s.acceleration for s in stream])
    L = np.array([s.actuator_positions for s in stream])
    Ld = np.array([s.actuator_rates for s in stream])
    Ldd = np.array([s.actuator_accelerations for s in stream])
    R = Rotation.from_quat([s.quaternion for s in stream])
    # central differences: error below jerk-ish * dt^2 (bounds of about 10 here) + rounding
    v_fd = (P[2:] - P[:-2]) / (2 * DT)
    w_fd = (R[2:] * R[:-2].inv()).as_rotvec() / (2 * DT)
    np.testing.assert_allclose(T[1:-1], np.c_[v_fd, w_fd], atol=2e-5)
    np.testing.assert_allclose(A[1:-1], (T[2:] - T[:-2]) / (2 * DT), atol=2e-2)
    np.testing.assert_allclose(Ld[1:-1], (L[2:] - L[:-2]) / (2 * DT), atol=2e-5)
    np.testing.assert_allclose(Ldd[1:-1], (Ld[2:] - Ld[:-2]) / (2 * DT), atol=2e-2)


def test_replan_mid_move_continues_velocity_and_acceleration():
    gen = generator()
    cfg = gen.config
    start = gen.setpoint.tool_position
    assert gen.start((0.06, 0.0, 0.60), quat([0.0, 0.1, 0.0]), BASE).accepted
    first = [gen.step() for _ in range(350)]
    assert first[-1].state == MOVING and np.linalg.norm(first[-1].tool_twist[:3]) > 0.05
    plan = gen.start((-0.04, 0.05, 0.58), quat([0.05, -0.05, 0.1]), BASE)
    assert plan.accepted, plan.reason
    second = run(gen)
    stream = first + second
    V = np.array([s.tool_twist for s in stream])
    A = np.array([s.tool_acceleration for s in stream])
    k = len(first)
    # no jump in velocity or acceleration at the re-plan: the changes over one period stay
    # within what the acceleration and jerk bounds allow
    lin_a, lin_j = cfg.kinematic.linear[1:]
    ang_a, ang_j = cfg.kinematic.angular[1:]
    for i in (k - 1, k):
        assert np.linalg.norm(V[i + 1, :3] - V[i, :3]) <= lin_a * DT * (1 + 1e-9)
        assert np.linalg.norm(A[i + 1, :3] - A[i, :3]) <= lin_j * DT * (1 + 1e-9)
        assert np.linalg.norm(V[i + 1, 3:] - V[i, 3:]) <= ang_a * DT * (1 + 1e-6)
        assert np.linalg.norm(A[i + 1, 3:] - A[i, 3:]) <= 2 * ang_j * DT
    assert_tool_stream_within(stream, cfg, start=start, rotation=False)
    assert second[-1].tool_position == gen.config.frames.tool_pose(
        (-0.04, 0.05, 0.58), quat([0.05, -0.05, 0.1]))[0]


def test_straight_path_through_an_unreachable_middle_is_refused_before_any_command():
    """6-3 example: both ends are reachable, the straight path between violates a stroke."""
    p1, p2 = np.array([0.1042, 0.0598, 0.2521]), np.array([0.1586, 0.0686, 0.2587])
    gen = generator(CONFIG_DIR / 'geng1992_example.yaml')
    g = gen.mechanism.geometry
    assert len(g.pairs) == 3                                      # the 6-3 class
    # independently of the motion code: the ends are fine, part of the segment is not
    assert ik.solve(g, p1, np.eye(3)).within_limits and ik.solve(g, p2, np.eye(3)).within_limits
    fractions = np.linspace(0.0, 1.0, 201)
    bad = [s for s in fractions if not ik.solve(g, p1 + s * (p2 - p1), np.eye(3)).within_limits]
    assert bad and 0.0 < bad[0] and bad[-1] < 1.0
    middle = ik.solve(g, p1 + bad[len(bad) // 2] * (p2 - p1), np.eye(3)).violations
    assert {(v.leg_name, v.limit) for v in middle} == {('leg_1', 'min_length')}
    before = gen.reset(tuple(p1), (0.0, 0.0, 0.0, 1.0))
    plan = gen.start(tuple(p2), (0.0, 0.0, 0.0, 1.0), BASE)
    assert not plan.accepted
    assert gen.state == IDLE and gen.step() == before
    assert {(v.leg_name, v.limit) for v in plan.violations} == {('leg_1', 'min_length')}
    assert 0.0 < plan.first_failure_time
    assert 'leg_1: min_length' in plan.reason and 't = ' in plan.reason
    # the failing pose lies on the segment and violates the limit named
    p_fail = np.array(plan.failure_tool_pose[0])
    s = (p_fail - p1) @ (p2 - p1) / ((p2 - p1) @ (p2 - p1))
    assert 0.0 < s < 1.0
    np.testing.assert_allclose(p_fail, p1 + s * (p2 - p1), atol=1e-12)
    assert not ik.solve(g, p_fail, np.eye(3)).within_limits
    # it is the first failure: a little earlier on the segment everything holds
    assert bad[0] - 0.01 <= s <= bad[0] + 0.005
    assert ik.solve(g, p1 + (s - 1e-3) * (p2 - p1), np.eye(3)).within_limits


def test_target_outside_the_limits_is_refused_at_once():
    gen = generator()
    plan = gen.start((0.0, 0.0, 0.9), (0.0, 0.0, 0.0, 1.0), BASE)
    assert not plan.accepted and plan.first_failure_time is None
    assert 'the target violates' in plan.reason
    assert {v.limit for v in plan.violations} == {'max_length'}
    # hostile but finite: refused, nothing raised, nothing moves
    for p in ((1e308, 0.0, 0.5), (0.0, -1e300, 1e300)):
        assert not gen.start(p, (0.0, 0.0, 0.0, 1.0), BASE).accepted
    assert gen.state == IDLE
    for p, q in (((math.nan, 0.0, 0.5), (0.0, 0.0, 0.0, 1.0)),
                 ((0.0, 0.0, 0.5), (0.0, 0.0, 0.0, 0.0)),
                 ((0.0, 0.0, 0.5), (0.0, 0.0, math.inf, 1.0))):
        with pytest.raises(PoseError):
            gen.start(p, q, BASE)
    unknown = gen.start((0.0, 0.0, 0.55), (0.0, 0.0, 0.0, 1.0), 'map')
    assert not unknown.accepted and 'unknown target frame' in unknown.reason


def test_cartesian_limits_refuse_targets_and_paths():
    # the tilt cone refuses the target; the yaw range refuses the short way through pi
    gen = generator(cartesian_max_tilt=0.1)
    plan = gen.start((0.0, 0.0, 0.55), quat([0.15, 0.0, 0.0]), BASE)
    assert not plan.accepted
    assert [(v.leg_name, v.limit) for v in plan.violations] == [('cartesian', 'tilt')]
    assert plan.violations[0].value == pytest.approx(0.15)
    # a tool frame turned by pi about z: platform yaw 0 is tool yaw pi, outside [-3, 3];
    # yaw +-0.15 are inside, and the straight rotation between them passes through pi
    mechanism = mechanism_from_file(HEXAPOD)
    config = motion_config_from_parameters({'cartesian_yaw_range': [-3.0, 3.0],
                                            'tool_frame_pose': [0.0] * 5 + [1.0, 0.0]}, 6)
    gen = MotionGenerator(mechanism, config, position=(0.0, 0.0, 0.55),
                          quaternion=quat([0.0, 0.0, 0.15]))
    plan = gen.start((0.0, 0.0, 0.55), quat([0.0, 0.0, -0.15]), BASE)
    assert not plan.accepted and plan.first_failure_time > 0.0
    # tool yaw -2.99 decreasing through -3 (and on to -pi = pi)
    assert {v.limit for v in plan.violations} == {'yaw_min'}
    # the cylinder
    gen = generator(cartesian_max_radius=0.03)
    plan = gen.start((0.025, 0.025, 0.55), (0.0, 0.0, 0.0, 1.0), BASE)
    assert [v.limit for v in plan.violations] == ['radius']
    assert plan.violations[0].value == pytest.approx(math.hypot(0.025, 0.025))


@pytest.mark.parametrize('limit, value', [('leg_max_speed', 0.02),
                                          ('leg_max_acceleration', 0.15)])
def test_actuator_limits_slow_the_move_down(limit, value):
    target = ((0.05, 0.02, 0.60), quat([0.02, 0.0, 0.05]))
    free = generator()
    free_plan = free.start(*target, BASE)
    gen = generator(**{limit: [value]})
    plan = gen.start(*target, BASE)
    assert plan.accepted and plan.scale < 0.9 and plan.iterations >= 2
    assert plan.limiting.startswith('leg_') and plan.limiting.endswith(
        'max_speed' if limit == 'leg_max_speed' else 'max_acceleration')
    assert plan.duration > free_plan.duration
    stream = run(gen)
    L = np.array([free.setpoint.actuator_positions] + [s.actuator_positions for s in stream])
    jerk = np.max(np.abs(differences(L, 3)))
    if limit == 'leg_max_speed':
        worst = np.max(np.abs(differences(L, 1)))
        tolerance = np.max(np.abs(differences(L, 2))) * DT / 2 + rounding(L, 1)
        assert plan.peak_actuator_speed <= value * (1 + 1e-9)
    else:
        worst = np.max(np.abs(differences(L, 2)))
        tolerance = jerk * DT / 2 + rounding(L, 2)
        assert plan.peak_actuator_acceleration <= value * (1 + 1e-9)
    assert worst <= value + tolerance
    # slowed no more than needed: the limit is reached to within the last shrink step
    assert worst >= 0.97 * value
    assert stream[-1].scale == plan.scale or stream[-1].state == IDLE


def test_actuator_limits_too_tight_refuse_the_move():
    gen = generator(leg_max_speed=[1e-4], move_min_scale=0.05)
    plan = gen.start((0.05, 0.02, 0.60), (0.0, 0.0, 0.0, 1.0), BASE)
    assert not plan.accepted and 'move_min_scale' in plan.reason
    assert plan.limiting.endswith('.max_speed')


def test_stop_brings_the_motion_to_rest_within_the_bounds():
    gen = generator()
    start = gen.setpoint.tool_position
    target = (0.07, -0.04, 0.58)
    assert gen.start(target, quat([0.0, 0.0, 0.3]), BASE).accepted
    moving = [gen.step() for _ in range(400)]
    assert np.linalg.norm(moving[-1].tool_twist[:3]) > 0.05
    plan = gen.stop()
    assert plan.accepted and plan.kind == 'stop' and plan.violations == ()
    assert gen.state == STOPPING
    stopping = run(gen)
    assert len(stopping) == round(plan.duration / DT)
    assert all(s.state == STOPPING for s in stopping[:-1]) and stopping[-1].state == IDLE
    last = stopping[-1]
    assert last.tool_twist == (0.0,) * 6 and last.actuator_rates == (0.0,) * 6
    stream = moving + stopping
    assert_tool_stream_within(stream, gen.config, start=start)
    # at rest on the straight path, short of the target
    p = np.array(last.tool_position)
    d = np.array(target) - np.array(start)
    s = (p - start) @ d / (d @ d)
    assert 0.0 < s < 1.0
    np.testing.assert_allclose(p, np.array(start) + s * d, atol=1e-12)
    # and turned about the move's axis by the same fraction
    angle = Rotation.from_quat(last.tool_quaternion).as_rotvec()
    np.testing.assert_allclose(angle, [0.0, 0.0, 0.3 * s], atol=1e-12)
    assert gen.status().state == IDLE
    assert gen.stop().duration == 0.0


@pytest.mark.parametrize('config_file', [HEXAPOD, CONFIG_DIR / 'prs3_li_xu2005.yaml'],
                         ids=['hexapod', 'prs3'])
@pytest.mark.parametrize('pending', [False, True], ids=['alone', 'with_a_pending_move'])
def test_stop_before_the_first_cycle_of_a_move_that_is_already_there(config_file, pending):
    # A target at the commanded pose (sent again; for a 3-PRS any target of the same height
    # and tilts) is a plan of no cycles; stop may come before the next cycle.
    gen = generator(config_file)
    home = gen.setpoint
    assert gen.start(home.position, home.quaternion, BASE).duration == 0.0
    if pending:
        ahead = gen.prepare(home.position, home.quaternion, BASE, lead=20)
        assert gen.adopt(ahead)
    plan = gen.stop()
    assert plan.accepted and plan.duration == 0.0
    stopped = run(gen)
    assert stopped[-1].state == IDLE
    for sp in stopped:                  # nothing moved
        assert (sp.position, sp.quaternion) == (home.position, home.quaternion)
        assert sp.actuator_positions == home.actuator_positions
        assert not any(sp.actuator_rates) and not any(sp.tool_twist)
    assert gen.stop().duration == 0.0


def test_a_refused_replan_leaves_the_running_move_alone():
    gen = generator()
    first = gen.start((0.05, 0.0, 0.6), (0.0, 0.0, 0.0, 1.0), BASE)
    [gen.step() for _ in range(100)]
    refused = gen.start((0.0, 0.0, 0.9), (0.0, 0.0, 0.0, 1.0), BASE)
    assert not refused.accepted and gen.state == MOVING
    assert gen.status().last_plan == refused
    rest = run(gen)
    assert 100 + len(rest) == round(first.duration / DT)
    assert rest[-1].position == (0.05, 0.0, 0.6)


def test_relative_tool_move_turns_about_the_pivot():
    """A rotation in the tool frame: the tool point stays put through the whole stream."""
    pivot = (0.02, -0.01, 0.12)
    gen = generator(tool_frame_pose=[*pivot, 0.0, 0.0, 0.0, 1.0])
    point = np.array(gen.setpoint.position) + np.array(pivot)
    plan = gen.start((0.0, 0.0, 0.0), quat([0.1, -0.08, 0.12]), TOOL)
    assert plan.accepted, plan.reason
    stream = run(gen)
    tool_points = np.array([np.array(s.position) + Rotation.from_quat(s.quaternion).apply(pivot)
                            for s in stream])
    np.testing.assert_allclose(tool_points, np.broadcast_to(point, tool_points.shape),
                               atol=1e-12)
    assert (Rotation.from_quat(stream[-1].tool_quaternion)
            * Rotation.from_rotvec([0.1, -0.08, 0.12]).inv()).magnitude() < 1e-15


def test_a_cycle_violating_a_limit_aborts_and_holds_the_last_pose():
    gen = generator(cartesian_x_range=[-0.1, 0.1])
    gen.start((0.08, 0.0, 0.55), (0.0, 0.0, 0.0, 1.0), BASE)
    stream = [gen.step() for _ in range(200)]
    # limits tightened under the running move (a configuration the pre-check did not see)
    gen.config = motion_config_from_parameters({'cartesian_x_range': [-0.1, 0.02]}, 6)
    out = [gen.step() for _ in range(300)]
    held = next(s for s in out if s.violations)
    assert held.state == IDLE and held.twist == (0.0,) * 6
    assert [v.limit for v in held.violations] == ['x_max']
    assert held.position[0] <= 0.02 + 1e-12
    assert gen.status().fault == held.violations
    assert gen.step().violations == () and gen.step().position == held.position
    assert stream[-1].state == MOVING


def test_reset_refuses_a_pose_outside_the_limits_and_status_reports_progress():
    gen = generator()
    with pytest.raises(MotionError, match='max_length'):
        gen.reset((0.0, 0.0, 0.9), (0.0, 0.0, 0.0, 1.0))
    plan = gen.start((0.05, 0.0, 0.6), (0.0, 0.0, 0.0, 1.0), BASE)
    [gen.step() for _ in range(100)]
    status = gen.status()
    assert status.state == MOVING and status.duration == plan.duration
    assert status.elapsed == pytest.approx(0.1) and status.remaining == pytest.approx(
        plan.duration - 0.1)
    assert gen.setpoint.remaining == pytest.approx(status.remaining)


def test_configuration_changes_only_while_idle_and_keeps_the_pose():
    gen = generator()
    pose = (gen.setpoint.position, gen.setpoint.quaternion)
    tool = motion_config_from_parameters({'tool_frame_pose': [0.0, 0.0, 0.1, 0.0, 0.0, 0.0,
                                                              1.0]}, 6)
    gen.configure(tool)
    assert (gen.setpoint.position, gen.setpoint.quaternion) == pose
    assert gen.setpoint.tool_position == pytest.approx((0.0, 0.0, 0.65), abs=1e-15)
    tight = motion_config_from_parameters({'cartesian_z_range': [0.7, 0.8]}, 6)
    with pytest.raises(MotionError, match='z_min'):
        gen.configure(tight)
    assert gen.config is tool
    gen.start((0.02, 0.0, 0.56), (0.0, 0.0, 0.0, 1.0), BASE)
    gen.step()
    with pytest.raises(MotionError, match='only while idle'):
        gen.configure(tool)
    status = gen.status().as_dict()
    assert status['state'] == MOVING and status['last_plan']['accepted']


def test_a_move_prepared_ahead_takes_over_at_its_cycle():
    """prepare() in a worker thread while step() runs; adopt() switches at the cycle."""
    target = ((-0.03, 0.05, 0.57), quat([0.0, 0.05, 0.1]))
    gen, twin = generator(max_linear_velocity=0.02), generator(max_linear_velocity=0.02)
    for g in (gen, twin):
        assert g.start((0.06, 0.0, 0.58), (0.0, 0.0, 0.0, 1.0), BASE).accepted
        for _ in range(300):
            g.step()
    box = {}
    worker = threading.Thread(target=lambda: box.setdefault(
        'prepared', gen.prepare(*target, BASE, lead=1000)))
    worker.start()
    before = []
    while worker.is_alive():                    # the command timer goes on meanwhile
        before.append(gen.step())
        time.sleep(2e-4)
    worker.join()
    prepared = box['prepared']
    takeover = prepared.takeover
    assert prepared.result.accepted and 1300 <= takeover < 300 + len(before) + 1000
    assert gen.adopt(prepared)
    stream = before + run(gen)
    assert all(s.state == MOVING for s in stream[:takeover - 300])
    # the same as starting the move at that cycle (a second generator)
    for _ in range(takeover - 300):
        twin.step()
    assert twin.start(*target, BASE).accepted
    expected = run(twin)
    after = stream[takeover - 300:]
    assert len(after) == len(expected)
    assert all(a.position == b.position and a.twist == b.twist for a, b in zip(after, expected))
    assert stream[-1].position == pytest.approx(target[0], abs=1e-15)
    # outdated: another start came in between; too late: its cycle has passed
    outdated = gen.prepare((0.0, 0.0, 0.56), (0.0, 0.0, 0.0, 1.0), BASE)
    assert gen.start((0.02, 0.0, 0.56), (0.0, 0.0, 0.0, 1.0), BASE).accepted
    assert not gen.adopt(outdated)
    late = gen.prepare((0.0, 0.0, 0.56), (0.0, 0.0, 0.0, 1.0), BASE, lead=5)
    for _ in range(10):
        gen.step()
    assert not gen.adopt(late) and gen.state == MOVING


def test_a_move_too_long_or_of_too_many_cycles_is_refused_before_it_is_checked():
    home = generator().setpoint
    far = tuple(np.add(home.position, (0.0, 0.0, 0.05)))
    # 5 cm at 0.5 mm/s: about 100 s, longer than 10 s
    gen = generator(max_linear_velocity=5e-4, move_max_duration=10.0)
    plan = gen.start(far, home.quaternion, BASE)
    assert not plan.accepted and 'longer than move_max_duration 10 s' in plan.reason
    # the same 100 s at 10 kHz is a million cycles, whatever move_max_duration allows
    gen = generator(max_linear_velocity=5e-4, move_max_duration=86400.0, command_rate=1e4)
    started = time.monotonic()
    plan = gen.start(far, home.quaternion, BASE)
    assert not plan.accepted and 'command cycles at command_rate 10000 Hz' in plan.reason
    assert 'more than the 600000 cycles' in plan.reason
    assert time.monotonic() - started < 60.0          # refused, not pre-checked (a hang guard)
    assert gen.state == IDLE and gen.step() == home
    # at 1 kHz, 1e5 cycles: checked, and it runs
    gen = generator(max_linear_velocity=5e-4, move_max_duration=86400.0)
    assert gen.start(far, home.quaternion, BASE).accepted
