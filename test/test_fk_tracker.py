# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Assembly-mode tracking: no branch jumps near other modes, jumps flagged, re-acquisition."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation, Slerp

from stewart_ros.core.candidates import FKInputError
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import check_lengths, check_lengths_list, ClosedFormFK
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.core.tracking import FKTracker, pose_distance, TrackStatus
from stewart_ros.sim.actuators import ActuatorBank, ActuatorParams
from stewart_ros.sim.motion import demo_motion
from support.mechanisms import CONFIG_DIR, mechanism_of, random_geometry

GENG = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')
HEXAPOD = geometry_from_file(CONFIG_DIR / 'hexapod.yaml')

pytestmark = pytest.mark.numerics


def lengths_of(geometry, p, q):
    return ik.leg_lengths(geometry, np.asarray(p), quaternion_to_matrix(q))


def joint_error(geometry, p_a, q_a, p_b, q_b):
    return np.abs(p_a + geometry.platform_joints @ quaternion_to_matrix(q_a).T
                  - p_b - geometry.platform_joints @ quaternion_to_matrix(q_b).T).max()


def path(p0, q0, p1, q1, steps):
    """Straight line and slerp from pose 0 to pose 1: positions (n, 3), quaternions (n, 4)."""
    s = np.linspace(0.0, 1.0, steps)
    slerp = Slerp([0.0, 1.0], Rotation.from_quat([q0, q1]))
    return p0 + s[:, None] * (np.asarray(p1) - p0), slerp(s).as_quat()


def pose_near_another_mode(rng, geometry, draws=300):
    """Find a random pose whose nearest other assembly mode is 1..10 mm away."""
    fk = ClosedFormFK(geometry)
    best = None
    for _ in range(draws):
        p = geometry.home_position + rng.normal(0.0, 0.05, 3)
        q = Rotation.from_rotvec(rng.normal(0.0, 0.2, 3)).as_quat()
        modes = fk.solve(lengths_of(geometry, p, q))
        R = quaternion_to_matrix(q)
        d = sorted(pose_distance(p, R, x, S, geometry.characteristic_length)
                   for x, S in zip(modes.positions, modes.rotations))
        if len(d) > 1 and d[0] < 1e-8 and 1e-3 < d[1] < 1e-2 and (best is None
                                                                  or d[1] < best[2]):
            best = (p, q, d[1])
    return best


@pytest.mark.parametrize('seed', [2, 3, 4])
def test_trajectory_past_another_mode_is_tracked_without_jump(seed):
    rng = np.random.default_rng(seed)
    geometry = random_geometry(rng, six_three=True)
    found = pose_near_another_mode(rng, geometry)
    assert found is not None
    p1, q1, separation = found
    p0, q0 = geometry.home_position, geometry.home_quaternion
    dt = 1e-3
    tracker = FKTracker(mechanism_of(geometry), delta_floor=2e-4, delta_margin=2.0,
                        initial_pose=(p0, q0))
    positions, quats = path(p0, q0, p1, q1, 500)
    closest_other = math.inf
    for p, q in zip(positions[1:], quats[1:]):
        result = tracker.update(lengths_of(geometry, p, q), dt)
        assert result.accepted, result.reason
        assert joint_error(geometry, result.position, result.quaternion, p, q) < 1e-8
        closest_other = min(closest_other, result.next_distance)
    # The path came within a few millimetres of another assembly mode (pose metric).
    assert closest_other < 1.5 * separation < 1.5e-2


def test_newton_tracks_a_6_6_trajectory():
    p0, q0 = HEXAPOD.home_position, HEXAPOD.home_quaternion
    p1 = p0 + [0.04, -0.03, 0.05]
    q1 = Rotation.from_rotvec([0.1, 0.05, -0.2]).as_quat()
    tracker = FKTracker(mechanism_of(HEXAPOD), initial_pose=(p0, q0))
    assert tracker.method == 'newton'
    for p, q in zip(*path(p0, q0, p1, q1, 200)):
        result = tracker.update(lengths_of(HEXAPOD, p, q), 0.005)
        assert result.status is TrackStatus.OK, result.reason
        assert joint_error(HEXAPOD, result.position, result.quaternion, p, q) < 1e-9
        assert result.iterations <= 3


@pytest.mark.parametrize('geometry', [GENG, HEXAPOD], ids=['6-3', '6-6'])
def test_measurement_jump_is_flagged_and_pose_kept(geometry):
    p0, q0 = geometry.home_position, geometry.home_quaternion
    tracker = FKTracker(mechanism_of(geometry), initial_pose=(p0, q0), delta_floor=1e-3)
    for k in range(1, 11):                     # 1 mm/s at 100 Hz: 0.01 mm per cycle
        result = tracker.update(lengths_of(geometry, p0 + [0.0, 0.0, 1e-5 * k], q0), 0.01)
        assert result.status is TrackStatus.OK
    before = tracker.pose
    jumped = tracker.update(lengths_of(geometry, p0 + [0.03, 0.0, 0.0], q0), 0.01)
    assert jumped.status is TrackStatus.NO_SOLUTION_IN_DELTA
    assert jumped.position is None
    # The legs moved more than 1 m/s (the default actuator speed limit) allows in 10 ms.
    assert 'speed limit' in jumped.reason and jumped.distance == pytest.approx(0.03, rel=1e-3)
    assert_allclose(tracker.pose[0], before[0], atol=0.0)
    # The next plausible measurement is accepted again.
    result = tracker.update(lengths_of(geometry, p0 + [0.0, 0.0, 1.1e-4], q0), 0.01)
    assert result.status is TrackStatus.OK
    assert_allclose(result.position, p0 + [0.0, 0.0, 1.1e-4], atol=1e-9)


def test_restart_reacquires_by_rule():
    tracker = FKTracker(mechanism_of(GENG))
    assert not tracker.acquired
    p = GENG.home_position + [0.01, -0.005, 0.02]
    q = Rotation.from_rotvec([0.05, 0.0, 0.02]).as_quat()
    first = tracker.update(lengths_of(GENG, p, q), 0.01)
    assert first.status is TrackStatus.OK and first.acquired
    assert first.num_modes == 8 or first.num_modes >= 2
    assert joint_error(GENG, first.position, first.quaternion, p, q) < 1e-9
    tracker.reset()
    assert tracker.pose is None
    again = tracker.update(lengths_of(GENG, p, q), 0.01)
    assert again.acquired
    assert_allclose(again.position, first.position, atol=1e-12)
    # Reset onto a known pose: continues from it without the start-up rule.
    tracker.reset(GENG.home_position, GENG.home_quaternion)
    result = tracker.update(lengths_of(GENG, GENG.home_position, GENG.home_quaternion), 0.01)
    assert result.status is TrackStatus.OK and not result.acquired


def test_startup_refuses_to_guess_between_admissible_modes():
    for seed in range(40):
        rng = np.random.default_rng(300 + seed)
        geometry = random_geometry(rng, six_three=True)
        p = geometry.home_position + rng.normal(0.0, 0.02, 3)
        q = Rotation.from_rotvec(rng.normal(0.0, 0.1, 3)).as_quat()
        probe = FKTracker(mechanism_of(geometry), acquisition_margin=0.0)
        result = probe.update(lengths_of(geometry, p, q), 0.01)
        if result.acquired and math.isfinite(result.next_distance):
            break
    else:
        pytest.fail('no geometry with two admissible modes found')
    # Two modes pass limits and "above the base"; the rule picks the nearer to home only
    # with a clear margin.
    strict = FKTracker(mechanism_of(geometry), acquisition_margin=result.next_distance + 1.0)
    refused = strict.update(lengths_of(geometry, p, q), 0.01)
    assert refused.status is TrackStatus.NOT_ACQUIRED
    assert 'not guessing' in refused.reason
    assert not strict.acquired


def test_ambiguity_is_reported_with_the_margin():
    lengths = lengths_of(GENG, GENG.home_position, GENG.home_quaternion)
    tracker = FKTracker(mechanism_of(GENG), delta_floor=1.0,
                        initial_pose=(GENG.home_position, GENG.home_quaternion))
    result = tracker.update(lengths, 0.01)
    assert result.status is TrackStatus.AMBIGUOUS
    assert result.distance < 1e-9                   # the nearest is still the home pose
    assert result.distance < result.next_distance <= result.delta
    assert 'inside delta' in result.reason


@pytest.mark.parametrize('lengths, dt', [
    ([0.3] * 5, 0.01),
    ([0.3, 0.3, math.nan, 0.3, 0.3, 0.3], 0.01),
    ([0.3, -0.3, 0.3, 0.3, 0.3, 0.3], 0.01),
    ([0.3] * 6, 0.0),
    ([0.3] * 6, math.nan),
])
def test_invalid_input(lengths, dt):
    tracker = FKTracker(mechanism_of(GENG),
                        initial_pose=(GENG.home_position, GENG.home_quaternion))
    result = tracker.update(lengths, dt)
    assert result.status is TrackStatus.INVALID_INPUT
    assert result.reason
    assert tracker.pose is not None


def test_no_real_solution_keeps_pose():
    tracker = FKTracker(mechanism_of(GENG),
                        initial_pose=(GENG.home_position, GENG.home_quaternion))
    result = tracker.update([0.25, 0.9, 0.3, 0.4, 0.4, 0.3], 0.01)
    assert result.status is TrackStatus.NO_REAL_SOLUTION
    assert_allclose(tracker.pose[0], GENG.home_position)
    assert tracker.consecutive_failures == 1


def first_order_motion(geometry, p, q, dL):
    """|J^-1 dL| in the pose metric, from the Jacobian of :mod:`ik` at the pose."""
    J = ik.jacobian(geometry, np.asarray(p), quaternion_to_matrix(q))
    step = np.linalg.solve(J, dL)
    return np.linalg.norm(step[:3]) + np.linalg.norm(step[3:]) * geometry.characteristic_length


@pytest.mark.parametrize('geometry', [GENG, HEXAPOD], ids=['6-3', '6-6'])
def test_delta_follows_the_measured_leg_motion_not_the_clock(geometry):
    p0, q0 = geometry.home_position, geometry.home_quaternion
    L0 = lengths_of(geometry, p0, q0)
    p1 = p0 + [2e-3, -1e-3, 1.5e-3]
    q1 = Rotation.from_rotvec([4e-3, 0.0, -2e-3]).as_quat()
    L1 = lengths_of(geometry, p1, q1)
    expected = 1e-3 + 2.0 * first_order_motion(geometry, p0, q0, L1 - L0)
    for dt in (1e-9, 1e-3, 0.3):
        tracker = FKTracker(mechanism_of(geometry), delta_floor=1e-3, delta_margin=2.0,
                            max_actuator_speed=math.inf, initial_pose=(p0, q0))
        result = tracker.update(L1, dt)
        assert result.status is TrackStatus.OK, result.reason
        # First order at the previous pose, to the second-order term (here about 1e-6 m).
        assert result.delta == pytest.approx(expected, abs=1e-5)
        assert result.distance == pytest.approx(
            pose_distance(p0, quaternion_to_matrix(q0), p1, quaternion_to_matrix(q1),
                          geometry.characteristic_length), abs=1e-9)
    # Legs at rest: delta is the floor, however long ago the last measurement was.
    tracker = FKTracker(mechanism_of(geometry), initial_pose=(p0, q0), delta_floor=1e-3)
    assert tracker.update(L0, 0.4).delta == pytest.approx(1e-3, abs=1e-15)


def test_bad_configuration_rejected():
    with pytest.raises(ValueError, match='closed_form'):
        FKTracker(mechanism_of(HEXAPOD), method='closed_form')
    with pytest.raises(ValueError, match='unknown'):
        FKTracker(mechanism_of(HEXAPOD), method='magic')
    with pytest.raises(ValueError, match='delta_floor'):
        FKTracker(mechanism_of(HEXAPOD), delta_floor=-1.0)


def test_platform_starting_from_rest_stays_tracked():
    """
    A platform at rest that starts moving is not lost (delta follows the leg motion).

    After an accepted pose identical to the previous one the platform's velocity is zero;
    the next cycle must still admit the distance covered under acceleration. Here 2 mm in
    the first 20 ms cycle at 10 m/s^2: more than the 1 mm floor.
    """
    g = HEXAPOD
    tracker = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion),
                        max_actuator_speed=3.0)
    dt = 0.02
    R = np.eye(3)
    for k in range(12):
        # z(t) = z0 + a t^2 / 2 with a = 10 m/s^2 (below the 12 m/s^2 bound), from rest.
        z = g.home_position[2] + 0.5 * 10.0 * (k * dt) ** 2
        p = g.home_position.copy()
        p[2] = z
        result = tracker.update(ik.leg_lengths(g, p, R), dt)
        assert result.status is TrackStatus.OK, (k, result.reason)
        assert abs(result.position[2] - z) < 1e-9


def test_prediction_saves_an_iteration_and_keeps_the_pose_exact():
    """
    At 1 kHz on a smooth motion Newton starts from the predicted pose: one iteration.

    The same stream from the previous pose (a tracker reset to it every cycle, so it has
    no velocity) takes two; both land on the commanded pose.
    """
    g = HEXAPOD
    motion = demo_motion(g.home_position)
    samples = [motion.sample(k * 1e-3) for k in range(300)]
    predicted = FKTracker(mechanism_of(g),
                          initial_pose=(samples[0].position, samples[0].quaternion))
    plain = FKTracker(mechanism_of(g), initial_pose=(samples[0].position, samples[0].quaternion))
    its_predicted, its_plain = [], []
    for previous, s in zip(samples, samples[1:]):
        L = lengths_of(g, s.position, s.quaternion)
        a = predicted.update(L, 1e-3)
        plain.reset(*plain.pose)
        b = plain.update(L, 1e-3)
        for r in (a, b):
            assert r.status is TrackStatus.OK, r.reason
            assert joint_error(g, r.position, r.quaternion, s.position, s.quaternion) < 1e-9
        its_predicted.append(a.iterations)
        its_plain.append(b.iterations)
    assert max(its_predicted[2:]) == 1 and min(its_plain) == 2


def test_sudden_reversal_is_tracked_from_the_prediction_or_the_previous_pose():
    """A motion that reverses at once (infinite jerk) is still tracked without a jump."""
    g = HEXAPOD
    p0 = g.home_position
    tracker = FKTracker(mechanism_of(g), initial_pose=(p0, g.home_quaternion), delta_floor=1e-3)
    q = g.home_quaternion
    for k in list(range(20)) + list(range(20, -20, -1)):
        p = p0 + [1e-3 * k, 0.0, 5e-4 * k]
        result = tracker.update(lengths_of(g, p, q), 0.01)
        assert result.status is TrackStatus.OK, result.reason
        assert joint_error(g, result.position, result.quaternion, p, q) < 1e-9


@pytest.mark.parametrize('lengths', [[0.6] * 5, [0.6] * 5 + [math.nan], [0.6] * 5 + [-0.1],
                                     [0.6] * 5 + [math.inf], ['a'] * 6, [0.6] * 7])
def test_list_validation_names_what_the_array_validation_names(lengths):
    with pytest.raises(FKInputError) as fast:
        check_lengths_list(lengths)
    with pytest.raises(FKInputError) as reference:
        check_lengths(lengths)
    assert str(fast.value) == str(reference.value)
    for good in (np.full(6, 0.6), [[0.6] * 6], (0.6,) * 6):
        assert check_lengths_list(good) == [0.6] * 6


def mounted(geometry, R_mount):
    """Turn the base of a mechanism by ``R_mount`` (a ceiling or wall mount)."""
    R = Rotation.from_matrix(R_mount)
    home_p = R.apply(np.array(geometry.home_position))
    home_q = (R * Rotation.from_quat(np.array(geometry.home_quaternion))).as_quat()
    return make_stewart_geometry(
        base_joints=R.apply(np.array(geometry.base_joints)).ravel(),
        platform_joints=geometry.platform_joints.ravel(),
        leg_min_length=geometry.leg_min_length, leg_max_length=geometry.leg_max_length,
        base_joint_axes=R.apply(np.array(geometry.base_joint_axes)).ravel(),
        platform_joint_axes=geometry.platform_joint_axes.ravel(),
        base_joint_max_angle=geometry.base_joint_max_angle,
        platform_joint_max_angle=geometry.platform_joint_max_angle,
        home_pose=np.r_[home_p, home_q])


MOUNTS = {'floor': np.eye(3), 'ceiling': Rotation.from_euler('x', 180, degrees=True),
          'wall': Rotation.from_euler('y', 90, degrees=True)}


@pytest.mark.parametrize('mount', MOUNTS)
@pytest.mark.parametrize('geometry', [GENG, HEXAPOD], ids=['6-3', '6-6'])
def test_startup_takes_the_home_side_of_the_base_for_any_mount(geometry, mount):
    R_mount = MOUNTS[mount]
    R_mount = R_mount if isinstance(R_mount, np.ndarray) else R_mount.as_matrix()
    g = mounted(geometry, R_mount)
    # A pose near home, 1 cm and 3 degrees off.
    p = g.home_position + R_mount @ [0.01, -0.005, 0.008]
    q = (Rotation.from_rotvec(R_mount @ [0.05, 0.0, -0.02])
         * Rotation.from_quat(g.home_quaternion)).as_quat()
    result = FKTracker(mechanism_of(g)).update(lengths_of(g, p, q), 0.01)
    assert result.status is TrackStatus.OK and result.acquired, result.reason
    assert joint_error(g, result.position, result.quaternion, p, q) < 1e-9
    if geometry is GENG:
        # The mirror image of the platform through the base plane is also a mode; the
        # start-up rule must not take it (a ceiling mount has the platform below the base).
        assert result.num_modes >= 2


def test_mounts_of_the_6_3_example_have_a_mirror_mode_on_the_other_side():
    g = mounted(GENG, MOUNTS['ceiling'].as_matrix())
    modes = ClosedFormFK(g).solve(lengths_of(g, g.home_position, g.home_quaternion))
    normal = g.home_position - g.base_joints.mean(axis=0)
    sides = {bool((p - g.base_joints.mean(axis=0)) @ normal > 0) for p in modes.positions}
    assert sides == {True, False}


@pytest.mark.parametrize('config', ['hexapod.yaml', 'geng1992_example.yaml',
                                    'prs3_li_xu2005.yaml'])
def test_a_step_target_through_rate_limited_actuators_stays_tracked(config):
    """
    A far target commanded at once: the actuators run at their rate limit (0.25 m/s).

    The shipped defaults of the simulated actuators and of fk_node, measured at 200 Hz; the
    estimate must stay OK and exact all the way (delta follows the measured leg motion).
    """
    mechanism = mechanism_from_file(CONFIG_DIR / config)
    g = mechanism.geometry
    home = mechanism.home_actuators()
    p = g.home_position + [0.0, 0.0, 0.03]
    q = Rotation.from_euler('xy', [0.06, -0.05]).as_quat()
    target = mechanism.ik(*p, *q)
    assert not target.violations
    bank = ActuatorBank(home, mechanism.actuator_min, mechanism.actuator_max,
                        ActuatorParams())
    bank.set_command(target.commands)
    tracker = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion))
    dt = 1.0 / 200.0
    fastest = 0.0
    for _ in range(100):
        bank.step(dt)
        measured, velocity = bank.measure()
        fastest = max(fastest, float(np.abs(velocity).max()))
        result = tracker.update(measured, dt)
        assert result.status is TrackStatus.OK, result.reason
        answer = mechanism.ik(*result.position, *result.quaternion)
        assert_allclose(answer.commands, measured, atol=1e-9)
    assert fastest == pytest.approx(0.25)
    assert_allclose(bank.position, target.commands, atol=1e-6)


def test_a_gap_longer_than_the_timeout_reacquires_and_says_so():
    g = HEXAPOD
    tracker = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion),
                        track_timeout=0.5)
    p = g.home_position + [0.02, 0.0, 0.01]
    result = tracker.update(lengths_of(g, p, g.home_quaternion), 0.6)
    assert result.status is TrackStatus.OK and result.acquired
    assert 'track timeout' in result.reason and 're-acquired by the start-up rule' in result.reason
    assert joint_error(g, result.position, result.quaternion, p, g.home_quaternion) < 1e-9
    # Within the timeout the pose is tracked (not re-acquired).
    again = tracker.update(lengths_of(g, p + [0.0, 0.0, 1e-4], g.home_quaternion), 0.4)
    assert again.status is TrackStatus.OK and not again.acquired


def test_delta_never_admits_the_whole_workspace():
    """A measurement whose first-order motion is beyond a linear bound is re-acquired."""
    g = HEXAPOD
    tracker = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion),
                        max_actuator_speed=math.inf)
    assert tracker.max_motion == pytest.approx(0.5 * g.characteristic_length)
    p = g.home_position
    q = Rotation.from_euler('z', 0.55).as_quat()       # a far turn inside the limits
    L = lengths_of(g, p, q)
    assert first_order_motion(g, g.home_position, g.home_quaternion,
                              L - lengths_of(g, g.home_position, g.home_quaternion)) > 0.125
    result = tracker.update(L, 0.01)
    assert result.status is TrackStatus.OK and result.acquired
    assert 'first-order bound' in result.reason and math.isinf(result.delta)
    assert joint_error(g, result.position, result.quaternion, p, q) < 1e-9


def test_certified_tracking_equals_selection_among_every_mode_on_the_demo_motion():
    """
    The 6-3 tracker proves uniqueness instead of computing every mode; same answers.

    Over 3000 cycles of the demo motion at 1 kHz (and the same stream with every mode each
    cycle): identical poses and statuses; nearly every cycle certified, and the certified
    lower bound on the next mode's distance never exceeds the exact distance.
    """
    g = GENG
    motion = demo_motion(g.home_position)
    lazy = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion))
    full = FKTracker(mechanism_of(g), initial_pose=(g.home_position, g.home_quaternion))
    certified = 0
    for k in range(1, 3001):
        s = motion.sample(k * 1e-3)
        L = lengths_of(g, s.position, s.quaternion)
        a = lazy.update(L, 1e-3)
        b = full.update(L, 1e-3, every_mode=True)
        assert a.status is b.status is TrackStatus.OK, (a.reason, b.reason)
        assert joint_error(g, a.position, a.quaternion, b.position, b.quaternion) < 1e-9
        assert b.every_mode and b.next_distance_kind == 'exact'
        if a.certified:
            certified += 1
            assert not a.every_mode and a.next_distance_kind == 'lower_bound'
            assert a.next_distance <= b.next_distance
    assert certified >= 2990
