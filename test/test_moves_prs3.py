# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Moves of a 3-PRS: planned in (z, psi, theta), tool targets by their tilt and height.

A 3-PRS follows three of a tool pose's six coordinates: the direction of the tool z axis
(two tilts) and the height of the tool origin along the work z axis. The tool origin's
other two coordinates and the yaw follow from the constraints; the plan reports how far
the reached tool pose is from the requested one.
"""

import warnings

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core import prs3
from stewart_ros.core.motion.frames import BASE, WORK
from stewart_ros.core.motion.moves import IDLE, MotionGenerator
from stewart_ros.core.motion.params import motion_config_from_parameters
from stewart_ros.core.prs3.fast import fast_kinematics
from stewart_ros.core.prs3.fast_motion import fast_motion
from stewart_ros.core.prs3.move_space import point_axis
from stewart_ros.core.prs3.orientation import euler_to_matrix, parasitic_yaw
from stewart_ros.core.registry import mechanism_from_file
from support.mechanisms import CONFIG_DIR
from support.motion_cases import homogeneous, make_generator, run

PRS3 = CONFIG_DIR / 'prs3_li_xu2005.yaml'
DT = 1e-3


def generator(**params):
    return make_generator(PRS3, **params)


def tilt_quat(psi, theta):
    return tuple(Rotation.from_euler('xy', [psi, theta]).as_quat())


def test_single_sample_motion_agrees_with_the_vectorised_kinematics():
    g = mechanism_from_file(PRS3).geometry
    rng = np.random.default_rng(4)
    fast = fast_motion(g)
    for _ in range(40):
        x = np.array(g.home) + rng.normal(0.0, [0.01, 0.05, 0.05])
        xd, xdd = rng.normal(0.0, 0.2, 3), rng.normal(0.0, 2.0, 3)
        ref = prs3.platform_motion(g, x, xd, xdd)
        p, q, twist, acc, d, dd, ddd = fast.evaluate(tuple(x), tuple(xd), tuple(xdd))
        np.testing.assert_allclose(p, ref.position[0], atol=1e-15)
        assert (Rotation.from_quat(q).inv() * Rotation.from_matrix(ref.R[0])).magnitude() < 1e-14
        np.testing.assert_allclose(twist, np.r_[ref.velocity[0], ref.omega[0]], atol=1e-14)
        np.testing.assert_allclose(acc, np.r_[ref.acceleration[0], ref.omega_dot[0]],
                                   atol=1e-13)
        np.testing.assert_allclose(d, ref.sliders[0], atol=1e-15)
        np.testing.assert_allclose(dd, ref.slider_rates[0], atol=1e-14)
        np.testing.assert_allclose(ddd, ref.slider_accelerations[0], atol=1e-13)
    far = fast.evaluate((2.0, 0.0, 0.0), (0.0,) * 3, (0.0,) * 3)
    assert far is None
    # the same formulas over arrays of samples (the pre-check)
    X = np.array(g.home) + rng.normal(0.0, [0.01, 0.05, 0.05], (200, 3))
    X[0] = (2.0, 0.0, 0.0)                                          # cannot reach
    XD, XDD = rng.normal(0.0, 0.2, (200, 3)), rng.normal(0.0, 2.0, (200, 3))
    arrays, regular = fast.evaluate_arrays(tuple(X.T), tuple(XD.T), tuple(XDD.T))
    assert not regular[0] and regular[1:].all()
    for k in range(1, 200):
        one = fast.evaluate(tuple(X[k]), tuple(XD[k]), tuple(XDD[k]))
        for a, b in zip(arrays, one):
            np.testing.assert_allclose([c[k] for c in a], b, rtol=0.0, atol=1e-14)


def test_platform_target_moves_the_height_and_tilts_and_reports_the_parasitic_rest():
    gen = generator()
    psi, theta, z = 0.06, -0.04, 0.48
    plan = gen.start((0.0, 0.0, z), tilt_quat(psi, theta), BASE)
    assert plan.accepted, plan.reason
    assert plan.straight
    stream = run(gen)
    last = stream[-1]
    # independently: the constrained pose of the same height and tilts (servo mode's answer)
    x = prs3.coordinates_from_pose((0.0, 0.0, z), tilt_quat(psi, theta))
    p, q = prs3.constrained_pose(gen.mechanism.geometry, *x)
    np.testing.assert_allclose(last.position, p, atol=1e-15)
    assert (Rotation.from_quat(last.quaternion).inv() * Rotation.from_quat(q)).magnitude() < 1e-15
    answer = gen.mechanism.ik(0.0, 0.0, z, *tilt_quat(psi, theta))
    np.testing.assert_allclose(last.actuator_positions, answer.commands, atol=1e-15)
    assert last.twist == (0.0,) * 6 and last.actuator_rates == (0.0, 0.0, 0.0)
    # the requested x = y = 0 is not reached: the parasitic shift is what is reported
    distance = np.linalg.norm(np.array(p) - (0.0, 0.0, z))
    assert distance > 1e-4
    assert plan.tool_error[0] == pytest.approx(distance, abs=1e-15)
    # straight in (z, psi, theta)
    X = np.array([prs3.coordinates_from_pose(s.position, s.quaternion) for s in stream])
    x0 = np.array(gen.mechanism.geometry.home)
    d = (np.array(x) - x0) / np.linalg.norm(np.array(x) - x0)
    assert np.max(np.linalg.norm((X - x0) - np.outer((X - x0) @ d, d), axis=1)) < 1e-12


def test_tool_target_fixes_the_tool_axis_and_height():
    tool = [0.03, -0.02, 0.1, *Rotation.from_euler('x', 0.2).as_quat()]
    work = [0.05, 0.0, 0.2, *Rotation.from_euler('xz', [0.1, 0.7]).as_quat()]
    gen = generator(tool_frame_pose=tool, work_frame_pose=work)
    p_req = (0.01, 0.02, 0.35)
    q_req = tuple((Rotation.from_euler('y', 0.05) * Rotation.from_euler('x', 0.15)).as_quat())
    plan = gen.start(p_req, q_req, WORK)
    assert plan.accepted, plan.reason
    last = run(gen)[-1]
    reached = homogeneous(last.tool_position, last.tool_quaternion)
    requested = homogeneous(p_req, q_req)
    # followed: the tool z axis (in W) and the height of the tool origin along W's z
    np.testing.assert_allclose(reached[:3, 2], requested[:3, 2], atol=1e-12)
    assert reached[2, 3] == pytest.approx(p_req[2], abs=1e-12)
    # the rest is the mechanism's: reported, by the independent distance and angle
    assert plan.tool_error[0] == pytest.approx(np.linalg.norm(reached[:3, 3] - p_req),
                                               abs=1e-12)
    angle = Rotation.from_matrix(reached[:3, :3].T @ requested[:3, :3]).magnitude()
    assert plan.tool_error[1] == pytest.approx(angle, abs=1e-12)
    assert plan.tool_error[0] > 1e-3
    # the platform pose is a constrained one (limb-plane residuals zero)
    residual = prs3.constraint_residuals(gen.mechanism.geometry, last.position, last.quaternion)
    np.testing.assert_allclose(residual, 0.0, atol=1e-15)
    # a tool pose the mechanism can reach is reached exactly
    gen2 = generator(tool_frame_pose=tool, work_frame_pose=work)
    p, q = prs3.constrained_pose(gen2.mechanism.geometry, 0.47, -0.05, 0.08)
    target = gen2.config.frames.tool_pose(tuple(p), tuple(q))
    plan2 = gen2.start(*target, WORK)
    assert plan2.accepted and plan2.tool_error[0] < 1e-12 and plan2.tool_error[1] < 1e-12
    last2 = run(gen2)[-1]
    np.testing.assert_allclose(last2.tool_position, target[0], atol=1e-12)


def test_slider_speed_limit_slows_the_move_and_the_stream_keeps_it():
    target = ((0.0, 0.0, 0.5), tilt_quat(0.1, 0.05))
    free = generator()
    free_plan = free.start(*target, BASE)
    gen = generator(leg_max_speed=[0.01])
    plan = gen.start(*target, BASE)
    assert plan.accepted and plan.scale < 0.5 and plan.limiting.endswith('.max_speed')
    assert plan.duration > free_plan.duration
    stream = run(gen)
    D = np.array([gen.mechanism.home_actuators()] + [s.actuator_positions for s in stream])
    speed = np.abs(np.diff(D, axis=0)) / DT
    tolerance = np.max(np.abs(np.diff(D, 2, axis=0))) / DT ** 2 * DT / 2
    assert np.max(speed) <= 0.01 + tolerance
    assert np.max(speed) >= 0.97 * 0.01
    # the setpoint rates and accelerations are the derivatives of the slider stream
    Dd = np.array([s.actuator_rates for s in stream])
    Ddd = np.array([s.actuator_accelerations for s in stream])
    np.testing.assert_allclose(Dd[1:-1], (D[3:] - D[1:-2]) / (2 * DT), atol=1e-6)
    np.testing.assert_allclose(Ddd[1:-1], (Dd[2:] - Dd[:-2]) / (2 * DT), atol=2e-3)


def test_tool_speed_bound_is_kept_by_slowing_down():
    """A tool far above the platform moves faster than the tilts: the magnitude is checked."""
    gen = generator(tool_frame_pose=[0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0],
                    max_linear_velocity=0.02, max_angular_velocity=0.5)
    plan = gen.start((0.0, 0.0, 0.47), tilt_quat(0.12, 0.0), BASE)
    assert plan.accepted and plan.scale < 1.0
    assert plan.limiting == 'cartesian.linear_velocity'
    stream = run(gen)
    P = np.array([s.tool_position for s in stream])
    speed = np.linalg.norm(np.diff(P, axis=0), axis=1) / DT
    accel = np.linalg.norm(np.diff(P, 2, axis=0), axis=1) / DT ** 2
    assert np.max(speed) <= 0.02 + np.max(accel) * DT / 2
    assert np.max(speed) >= 0.95 * 0.02


def test_stop_and_cartesian_limits():
    gen = generator(cartesian_max_tilt=0.08)
    refused = gen.start((0.0, 0.0, 0.47), tilt_quat(0.1, 0.0), BASE)
    assert not refused.accepted and [v.limit for v in refused.violations] == ['tilt']
    assert gen.start((0.0, 0.0, 0.5), tilt_quat(0.05, 0.0), BASE).accepted
    [gen.step() for _ in range(150)]
    plan = gen.stop()
    assert plan.accepted and plan.straight and plan.duration > 0.0
    stream = run(gen)
    assert stream[-1].actuator_rates == (0.0, 0.0, 0.0) and stream[-1].state == IDLE
    assert len(stream) == round(plan.duration / DT)


def test_a_horizontal_work_z_axis_is_refused():
    mechanism = mechanism_from_file(PRS3)
    config = motion_config_from_parameters(
        {'work_frame_pose': [0.0, 0.0, 0.0, *Rotation.from_euler('x', np.pi / 2).as_quat()]},
        3)
    with pytest.raises(ValueError, match='work_frame_pose: the work z axis is horizontal'):
        MotionGenerator(mechanism, config)


def test_hostile_targets_are_refused_without_an_exception():
    gen = generator(tool_frame_pose=[0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0])
    home = gen.setpoint
    for frame in (BASE, WORK, 'tool'):
        for p, q in (((0.0, 0.0, 0.46), (1.0, 0.0, 0.0, 0.0)),       # turned over
                     ((0.0, 0.0, 0.46), (0.0, 1.0, 0.0, 0.0)),
                     ((0.0, 0.0, 1e308), (0.0, 0.0, 0.0, 1.0)),
                     ((0.0, 0.0, -1e300), (0.0, 0.0, 0.0, 1.0)),
                     ((0.0, 0.0, 5.0), (0.0, 0.0, 0.0, 1.0))):
            with np.errstate(all='ignore'):
                plan = gen.start(p, q, frame)
            # a turned-over tool axis is no axis the platform points while up; the rest is
            # out of the sliders' reach
            turned_over = frame != BASE and q[3] == 0.0
            assert not plan.accepted, (frame, p, q)
            if turned_over:
                assert 'without turning its platform over' in plan.reason, plan.reason
            else:
                assert plan.violations, (frame, p, q)
            assert gen.state == IDLE and gen.step() == home


def test_a_far_platform_target_reports_its_distance_without_numpy_warnings():
    """The x and y of a target are parasitic: 1e200 m away, only height and tilts move."""
    gen = generator()
    home = gen.setpoint
    for x, distance in ((1e200, 1e200), (1.7e308, 1.7e308), (-1e154, 1e154)):
        with warnings.catch_warnings():
            warnings.simplefilter('error', RuntimeWarning)
            plan = gen.prepare((x, 0.0, home.position[2]), home.quaternion, BASE).result
        assert plan.accepted and plan.duration == 0.0
        assert plan.tool_error[0] == pytest.approx(distance, rel=1e-15)


def test_array_kinematics_of_large_tilts_agree_with_the_single_sample():
    """Tilts beyond what the direct quaternion formula handles (1 + trace(R) < 1/4)."""
    fast = fast_motion(mechanism_from_file(PRS3).geometry)
    X = np.array([[0.46, 2.8, 0.2], [0.46, 2.9, -0.3], [0.46, 0.1, 0.05]])
    Z = np.zeros_like(X)
    (p, q, *_), _ = fast.evaluate_arrays(tuple(X.T), tuple(Z.T), tuple(Z.T))
    traces = []
    for k, x in enumerate(X):
        one = fast_kinematics(fast.geometry).pose(*x)
        traces.append(one[2][0][0] + one[2][1][1] + one[2][2][2])
        np.testing.assert_allclose([c[k] for c in q], one[1], atol=1e-15)
        np.testing.assert_allclose([c[k] for c in p], one[0], atol=1e-15)
    assert min(traces) < -0.75 < max(traces)


@pytest.mark.parametrize('axis', [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.6, 0.8, 0.0)])
def test_a_tool_axis_tilted_far_on_the_platform_is_reached_by_the_level_platform(axis):
    """A tool mounted at up to 3 rad to the platform: its own axis is reached level."""
    for angle in (0.3, 1.0, 1.4, 1.6, 2.1, 2.6, 3.0):
        turn = Rotation.from_rotvec(angle * np.array(axis))
        gen = generator(tool_frame_pose=[0.0, 0.0, 0.05, *turn.as_quat()])
        plan = gen.start(gen.setpoint.tool_position, tuple(turn.as_quat()), WORK)
        assert plan.accepted, (angle, axis, plan.reason)
        last = run(gen)[-1]
        # the least tilted platform that points it: the level one (no parasitic yaw there)
        np.testing.assert_allclose(Rotation.from_quat(last.quaternion).as_matrix(), np.eye(3),
                                   atol=1e-9)
        reached = homogeneous(last.tool_position, last.tool_quaternion)
        np.testing.assert_allclose(reached[:3, 2], turn.as_matrix()[:, 2], atol=1e-12)


def test_point_axis_finds_the_least_tilted_platform_of_known_solutions():
    """Axes turned by constrained orientations: found, pointing, never more tilted."""
    rng = np.random.default_rng(11)
    for _ in range(200):
        psi, theta = rng.uniform(-0.5, 0.5, 2)
        R = euler_to_matrix(parasitic_yaw(psi, theta), psi, theta)
        u = Rotation.random(random_state=rng).apply([0.0, 0.0, 1.0])
        n = R @ u
        found = point_axis(u, n)
        assert found is not None, (psi, theta, u)
        (psi2, theta2), R2 = found
        assert abs(psi2) < np.pi / 2 and abs(theta2) < np.pi / 2
        np.testing.assert_allclose(R2 @ u, n, atol=1e-11)
        np.testing.assert_allclose(
            R2, euler_to_matrix(parasitic_yaw(psi2, theta2), psi2, theta2),
            atol=1e-15)
        assert R2[2, 2] >= R[2, 2] - 1e-12
    # the platform z axis cannot point down while the platform is up
    assert point_axis(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, -1.0])) is None
