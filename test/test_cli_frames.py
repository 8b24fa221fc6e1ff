# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart ik --frame base|work|tool``: targets in the work and tool frames.

Each answer is checked against the transforms built here with scipy and numpy (``X_BP =
X_BW X_WT X_PT^-1``) and the leg lengths ``|p + R a_i - b_i|`` (hexapod) or the leg
constraint ``|p + R a_i - (A_i + d_i e_i)| = l`` (3-PRS) computed in the test.
"""

import json
import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import main
from stewart_ros.core.registry import mechanism_from_file
from support.mechanisms import CONFIG_DIR

GENG = CONFIG_DIR / 'geng1992_example.yaml'          # a 6-3 hexapod
PRS3 = CONFIG_DIR / 'prs3_li_xu2005.yaml'
IDENTITY = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, (json.loads(out) if out else None), err


def matrix(pose) -> np.ndarray:
    M = np.eye(4)
    M[:3, :3] = Rotation.from_quat(pose[3:]).as_matrix()
    M[:3, 3] = pose[:3]
    return M


def pose_of(M) -> list:
    return list(M[:3, 3]) + list(Rotation.from_matrix(M[:3, :3]).as_quat())


def same_pose(a, b, *, atol) -> None:
    assert_allclose(matrix(a), matrix(b), atol=atol)


def hexapod_lengths(geometry, M) -> np.ndarray:
    a, b = np.asarray(geometry.platform_joints), np.asarray(geometry.base_joints)
    return np.linalg.norm(M[:3, 3] + a @ M[:3, :3].T - b, axis=1)


def frame_options(work, tool) -> list:
    return ['--work-frame-pose', *work, '--tool-frame-pose', *tool]


#: A work frame tilted and shifted in B, and a tool 8 cm above the platform, turned.
WORK = [0.02, -0.01, 0.05] + Rotation.from_rotvec([0.03, -0.02, 0.4]).as_quat().tolist()
TOOL = [0.01, 0.0, 0.08] + Rotation.from_rotvec([0.0, 0.0, 0.3]).as_quat().tolist()


def test_a_work_frame_target_is_the_tool_pose_in_w_6_3(capsys):
    geometry = mechanism_from_file(GENG).geometry
    home = np.r_[geometry.home_position, geometry.home_quaternion]
    X_BW, X_PT = matrix(WORK), matrix(TOOL)
    # A tool pose in W near the one of the home pose, moved and turned by hand.
    X_WT = np.linalg.inv(X_BW) @ matrix(home) @ X_PT @ matrix(
        [0.01, -0.005, 0.012] + list(Rotation.from_rotvec([0.04, -0.03, 0.05]).as_quat()))
    target = pose_of(X_WT)
    code, data, _ = run(capsys, 'ik', '--config', GENG, '--pose', *target, '--frame', 'work',
                        *frame_options(WORK, TOOL))
    assert code == 0 and data['frame'] == 'work'
    X_BP = X_BW @ X_WT @ np.linalg.inv(X_PT)
    same_pose(data['platform_pose'], pose_of(X_BP), atol=1e-14)
    same_pose(data['tool_pose'], target, atol=1e-14)
    assert_allclose(data['lengths'], hexapod_lengths(geometry, X_BP), atol=1e-13)
    # The same pose in the base frame gives the same lengths (today's behaviour).
    code, base, _ = run(capsys, 'ik', '--config', GENG, '--pose', *pose_of(X_BP))
    assert code == 0 and base['frame'] == 'base'
    assert_allclose(base['lengths'], data['lengths'], atol=1e-13)


def test_frames_come_from_the_params_file_and_the_options_replace_them(tmp_path, capsys):
    path = tmp_path / 'frames.yaml'
    path.write_text(GENG.read_text() + f'    work_frame_pose: {[float(v) for v in WORK]}\n'
                    f'    tool_frame_pose: {[float(v) for v in TOOL]}\n')
    target = [0.0, 0.0, 0.25, 0.0, 0.0, 0.0, 1.0]
    _, from_file, _ = run(capsys, 'ik', '--config', path, '--pose', *target, '--frame',
                          'work')
    _, from_options, _ = run(capsys, 'ik', '--config', GENG, '--pose', *target, '--frame',
                             'work', *frame_options(WORK, TOOL))
    assert from_file == from_options
    _, replaced, _ = run(capsys, 'ik', '--config', path, '--pose', *target, '--frame', 'work',
                         *frame_options(IDENTITY, IDENTITY))
    same_pose(replaced['platform_pose'], target, atol=0.0)


@pytest.mark.parametrize('rotvec', [[0.1, 0.0, 0.0], [0.0, -0.08, 0.0], [0.05, 0.05, 0.3]])
def test_a_tool_frame_rotation_turns_the_platform_about_the_pivot(capsys, rotvec):
    geometry = mechanism_from_file(GENG).geometry
    home = np.r_[geometry.home_position, geometry.home_quaternion]
    relative = [0.0, 0.0, 0.0] + list(Rotation.from_rotvec(rotvec).as_quat())
    code, data, _ = run(capsys, 'ik', '--config', GENG, '--pose', *relative, '--frame', 'tool',
                        *frame_options(WORK, TOOL))
    assert code == 0 and data['frame'] == 'tool'
    X_PT = matrix(TOOL)
    before, after = matrix(home) @ X_PT, matrix(data['platform_pose']) @ X_PT
    assert_allclose(after[:3, 3], before[:3, 3], atol=1e-12)        # the tool point stays
    assert_allclose(after[:3, :3], before[:3, :3] @ Rotation.from_rotvec(rotvec).as_matrix(),
                    atol=1e-14)
    assert_allclose(data['lengths'], hexapod_lengths(geometry, matrix(data['platform_pose'])),
                    atol=1e-13)


def test_a_tool_frame_target_is_relative_to_from_pose(capsys):
    start = [0.11, 0.09, 0.31] + list(Rotation.from_rotvec([0.02, 0.01, -0.05]).as_quat())
    relative = [0.01, 0.0, -0.02] + list(Rotation.from_rotvec([0.0, 0.03, 0.0]).as_quat())
    code, data, _ = run(capsys, 'ik', '--config', GENG, '--pose', *relative, '--frame', 'tool',
                        '--from-pose', *start, *frame_options(WORK, TOOL))
    assert code == 0
    X_PT = matrix(TOOL)
    expected = matrix(start) @ X_PT @ matrix(relative) @ np.linalg.inv(X_PT)
    same_pose(data['platform_pose'], pose_of(expected), atol=1e-14)
    code, _, err = run(capsys, 'ik', '--config', GENG, '--pose', *relative, '--frame', 'work',
                       '--from-pose', *start)
    assert code == 2 and '--from-pose: only a --frame tool target' in err


def test_a_work_frame_twist_gives_the_leg_rates_of_the_tool_motion(capsys):
    geometry = mechanism_from_file(GENG).geometry
    X_BW, X_PT = matrix(WORK), matrix(TOOL)
    home = np.r_[geometry.home_position, geometry.home_quaternion]
    X_WT = np.linalg.inv(X_BW) @ matrix(home) @ X_PT
    v, w = np.array([0.01, -0.02, 0.015]), np.array([0.1, -0.05, 0.2])

    def lengths(t):
        M = np.eye(4)
        M[:3, :3] = Rotation.from_rotvec(w * t).as_matrix() @ X_WT[:3, :3]
        M[:3, 3] = X_WT[:3, 3] + v * t
        return hexapod_lengths(geometry, X_BW @ M @ np.linalg.inv(X_PT))

    h = 1e-6
    rates = (lengths(h) - lengths(-h)) / (2.0 * h)
    code, data, _ = run(capsys, 'ik', '--config', GENG, '--pose', *pose_of(X_WT), '--frame',
                        'work', '--twist', *v, *w, *frame_options(WORK, TOOL))
    assert code == 0
    assert_allclose(data['leg_rates'], rates, atol=1e-8)
    # In the tool frame the same motion is expressed in the axes of the tool.
    R_WT = X_WT[:3, :3]
    code, tool, _ = run(capsys, 'ik', '--config', GENG, '--pose', *IDENTITY, '--frame',
                        'tool', '--twist', *(R_WT.T @ v), *(R_WT.T @ w),
                        *frame_options(WORK, TOOL))
    assert code == 0
    assert_allclose(tool['leg_rates'], rates, atol=1e-8)


def prs3_leg_residuals(geometry, pose, sliders) -> np.ndarray:
    """|p + R a_i - (A_i + d_i e_i)| - l for each leg (zero when the legs close)."""
    M = matrix(pose)
    upper = M[:3, 3] + np.asarray(geometry.platform_points) @ M[:3, :3].T
    lower = np.asarray(geometry.rail_points) + np.asarray(sliders)[:, None] * np.asarray(
        geometry.rail_directions)
    return np.linalg.norm(upper - lower, axis=1) - geometry.leg_length


@pytest.mark.parametrize('frame', ['work', 'tool'])
def test_3prs_follows_the_tool_axis_and_height_its_x_y_yaw_are_parasitic(capsys, frame):
    geometry = mechanism_from_file(PRS3).geometry
    work = [0.0, 0.0, 0.1] + list(Rotation.from_rotvec([0.02, 0.0, 0.5]).as_quat())
    tool = [0.03, 0.0, 0.06, 0.0, 0.0, 0.0, 1.0]
    turn = Rotation.from_rotvec([0.06, -0.04, 0.0])
    if frame == 'work':
        # The tool at home seen in W, turned and raised by hand.
        X_WT0 = np.linalg.inv(matrix(work)) @ matrix(
            np.r_[geometry.home_position, geometry.home_quaternion]) @ matrix(tool)
        X_WT = X_WT0.copy()
        X_WT[:3, :3] = turn.as_matrix() @ X_WT0[:3, :3]
        X_WT[2, 3] += 0.01
        target = pose_of(X_WT)
    else:
        target = [0.0, 0.0, 0.01] + list(turn.as_quat())
        X_WT0 = np.linalg.inv(matrix(work)) @ matrix(
            np.r_[geometry.home_position, geometry.home_quaternion]) @ matrix(tool)
        X_WT = X_WT0 @ matrix(target)
    code, data, _ = run(capsys, 'ik', '--config', PRS3, '--pose', *target, '--frame', frame,
                        *frame_options(work, tool))
    assert code == 0, data
    same_pose(data['requested_tool_pose'], pose_of(X_WT), atol=1e-14)
    X_WT_reached = np.linalg.inv(matrix(work)) @ matrix(data['platform_pose']) @ matrix(tool)
    # What a 3-PRS follows: the tool z axis and the height of the tool origin in W ...
    assert_allclose(X_WT_reached[:3, 2], X_WT[:3, 2], atol=1e-12)
    assert X_WT_reached[2, 3] == pytest.approx(X_WT[2, 3], abs=1e-12)
    same_pose(data['tool_pose'], pose_of(X_WT_reached), atol=1e-12)
    # ... and the rest is parasitic: reported, and measured by the tool error.
    distance = np.linalg.norm(X_WT_reached[:3, 3] - X_WT[:3, 3])
    assert data['tool_error']['distance'] == pytest.approx(distance, abs=1e-12)
    assert distance > 1e-4
    assert_allclose(prs3_leg_residuals(geometry, data['platform_pose'], data['lengths']), 0.0,
                    atol=1e-12)


@pytest.mark.parametrize('tool, target', [([1.2, 0.0, 0.0], [math.pi, 0.0, 0.0]),
                                          ([0.0, 1.5707963, 0.0], [2.5, 0.0, 0.0])])
def test_3prs_refuses_a_tool_axis_it_cannot_point(capsys, tool, target):
    tool_pose = [0.0, 0.0, 0.05] + list(Rotation.from_rotvec(tool).as_quat())
    pose = [0.0, 0.0, 0.4] + list(Rotation.from_rotvec(target).as_quat())
    code, data, err = run(capsys, 'ik', '--config', PRS3, '--pose', *pose, '--frame', 'work',
                          '--tool-frame-pose', *tool_pose)
    assert code == 1 and data is None
    assert 'the 3-PRS cannot point its tool z axis' in err and '--frame work' in err


def test_3prs_refuses_a_horizontal_work_axis(capsys):
    side = [0.0, 0.0, 0.0] + list(Rotation.from_rotvec([math.pi / 2, 0.0, 0.0]).as_quat())
    code, _, err = run(capsys, 'ik', '--config', PRS3, '--pose', *IDENTITY, '--frame', 'work',
                       '--work-frame-pose', *side)
    assert code == 2 and 'work_frame_pose: the work z axis is horizontal' in err
    # A platform target keeps today's meaning, whatever the frames.
    code, data, _ = run(capsys, 'ik', '--config', PRS3, '--pose', 0.0, 0.0, 0.46, *IDENTITY[3:],
                        '--work-frame-pose', *side)
    assert code == 0 and data['frame'] == 'base'


@pytest.mark.parametrize('argv, fragment', [
    (['--work-frame-pose', 'nan', 0, 0, 0, 0, 0, 1], '--work-frame-pose: position has '
     'non-finite'),
    (['--tool-frame-pose', 0, 0, 1e308, 0, 0, 0, 1], '--tool-frame-pose: position'),
    (['--work-frame-pose', 0, 0, 0, 0, 0, 0, 2], '--work-frame-pose: quaternion norm'),
    (['--tool-frame-pose', 0, 0, 0, 0, 0, 0, 'inf'], '--tool-frame-pose: quaternion has '
     'non-finite'),
    (['--frame', 'tool', '--from-pose', 0, 0, 0.3, 0, 0, 0, 0], '--from-pose: quaternion norm'),
    (['--frame', 'tool', '--from-pose', 0, 1e308, 0, 0, 0, 0, 1], '--from-pose: position'),
])
def test_hostile_frame_options_exit_2_with_a_reason(capsys, argv, fragment):
    for command in ('ik', 'check-pose'):
        code, data, err = run(capsys, command, '--config', GENG, '--pose', 0.1, 0.1, 0.3,
                              *IDENTITY[3:], *argv)
        assert code == 2 and fragment in err and data is None, err


@pytest.mark.parametrize('argv', [['--work-frame-pose', 0, 0, 0, 0, 0, 1],
                                  ['--frame', 'pivot'], ['--tool-frame-pose', 'x', 0, 0, 0, 0,
                                                         0, 1]])
def test_malformed_frame_options_are_usage_errors(capsys, argv):
    with pytest.raises(SystemExit) as done:
        main(['ik', '--config', str(GENG), '--pose', '0.1', '0.1', '0.3', '0', '0', '0', '1']
             + [str(a) for a in argv])
    assert done.value.code == 2
    assert 'usage:' in capsys.readouterr().err


@pytest.mark.parametrize('line, fragment', [
    ('work_frame_pose: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0]', 'work_frame_pose: expected 7 values'),
    ('work_frame_pose: [.nan, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]', 'work_frame_pose: position has '
     'non-finite'),
    ('tool_frame_pose: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.1]', 'tool_frame_pose: quaternion'),
    ('tool_frame_pose: [1e308, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]', 'tool_frame_pose: position'),
    ("work_frame_pose: '0 0 0 0 0 0 1'", 'work_frame_pose: expected a list'),
    ('cartesian_max_tilt: -0.1', 'cartesian_max_tilt'),
    ('cartesian_max_tilt: .nan', 'cartesian_max_tilt'),
    ("cartesian_max_tilt: '0.1'", 'cartesian_max_tilt: expected a float, got a string'),
    ('cartesian_max_tilt: true', 'cartesian_max_tilt: expected a float'),
    ('cartesian_x_range: [0.1, -0.1]', 'cartesian_x_range: min 0.1 is above max -0.1'),
    ('cartesian_z_range: [0.1]', 'cartesian_z_range: expected 2 values'),
    ('cartesian_yaw_range: [-4.0, 0.0]', 'cartesian_yaw_range'),
    ('cartesian_max_radius: 1e400', 'cartesian_max_radius: expected a float, got a string'),
])
def test_hostile_motion_parameters_in_the_file_exit_2_naming_them(tmp_path, capsys, line,
                                                                  fragment):
    path = tmp_path / 'motion.yaml'
    path.write_text(GENG.read_text() + f'    {line}\n')
    for argv in (['ik', '--pose', 0.1, 0.1, 0.3, *IDENTITY[3:]],
                 ['check-pose', '--pose', 0.1, 0.1, 0.3, *IDENTITY[3:]],
                 ['workspace', '--no-plots', '--points', 5, '--jobs', 1]):
        code, data, err = run(capsys, *argv[:1], '--config', path, *argv[1:])
        assert code == 2 and fragment in err and data is None, (argv, err)


def test_an_integer_for_a_float_is_that_float_as_the_nodes_read_it(tmp_path, capsys):
    path = tmp_path / 'motion.yaml'
    path.write_text(GENG.read_text() + '    cartesian_max_tilt: 1\n')
    code, data, _ = run(capsys, 'ik', '--config', path, '--pose', 0.1, 0.1, 0.3,
                        *IDENTITY[3:])
    assert code == 0 and data['within_limits'] is True


@pytest.mark.parametrize('degrees', [50.0, 70.0, 89.0])
def test_3prs_points_a_tool_turned_sideways_along_its_axis_not_its_mirror_image(capsys,
                                                                                degrees):
    # A tool turned about the platform y axis, asked for exactly as it stands at the home
    # orientation: the level platform points it there. Solving only the x and y components
    # of the axis equation also admits the axis mirrored in the horizontal plane.
    turn = Rotation.from_rotvec([0.0, math.radians(degrees), 0.0])
    tool = [0.0, 0.0, 0.05] + list(turn.as_quat())
    target = [0.0, 0.0, 0.5] + list(turn.as_quat())
    code, data, err = run(capsys, 'ik', '--config', PRS3, '--pose', *target, '--frame', 'work',
                          '--tool-frame-pose', *tool)
    assert code == 0, err
    reached = matrix(data['platform_pose']) @ matrix(tool)
    assert_allclose(reached[:3, 2], turn.as_matrix()[:, 2], atol=1e-9)
    assert_allclose(matrix(data['platform_pose'])[:3, :3], np.eye(3), atol=1e-9)


def test_3prs_tool_targets_answered_point_the_tool_axis_where_asked(capsys):
    """Seeded tool frames and targets: every answer (exit 0 or 1) points the axis as asked."""
    rng = np.random.default_rng(7)
    answered = 0
    for _ in range(40):
        tool = [0.0, 0.0, 0.05] + list(Rotation.from_rotvec(rng.uniform(-1.4, 1.4, 3)).as_quat())
        turn = Rotation.from_rotvec(rng.uniform(-0.3, 0.3, 3)) * Rotation.from_quat(tool[3:])
        code, data, err = run(capsys, 'ik', '--config', PRS3, '--pose', 0.0, 0.0, 0.5,
                              *turn.as_quat(), '--frame', 'work', '--tool-frame-pose', *tool)
        if data is None:
            assert code == 1 and 'cannot point its tool z axis' in err
            continue
        answered += 1
        reached = matrix(data['platform_pose']) @ matrix(tool)
        assert_allclose(reached[:3, 2], turn.as_matrix()[:, 2], atol=1e-9)
    assert answered >= 30
