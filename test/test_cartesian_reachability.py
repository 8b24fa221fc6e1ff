# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Cartesian soft limits in the reachability queries and the workspace, core and CLI.

The tool pose in W, its tilt (the angle of its z axis from the W z axis), its yaw and its
distance from the W z axis are computed here with scipy and numpy from hand-built
transforms, and compared with what the queries report.
"""

import json
import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import main
from stewart_ros.core.motion.params import motion_config_from_parameters, MotionConfig
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.core.trajectory_csv import POSE, write_csv
from support.mechanisms import CONFIG_DIR

GENG = CONFIG_DIR / 'geng1992_example.yaml'          # a 6-3 hexapod
HEXAPOD = CONFIG_DIR / 'hexapod.yaml'
PRS3 = CONFIG_DIR / 'prs3_li_xu2005.yaml'
#: W tilted by 0.03 rad about x and raised; the tool 5 cm above the platform.
WORK = [0.0, 0.0, 0.1] + Rotation.from_rotvec([0.03, 0.0, 0.0]).as_quat().tolist()
TOOL = [0.0, 0.0, 0.05, 0.0, 0.0, 0.0, 1.0]


def matrix(pose) -> np.ndarray:
    M = np.eye(4)
    M[:3, :3] = Rotation.from_quat(pose[3:]).as_matrix()
    M[:3, 3] = pose[:3]
    return M


def tool_in_work(platform_pose) -> np.ndarray:
    return np.linalg.inv(matrix(WORK)) @ matrix(platform_pose) @ matrix(TOOL)


def tilt_by_hand(platform_pose) -> float:
    z = tool_in_work(platform_pose)[:3, 2]
    return math.acos(max(-1.0, min(1.0, z[2])))


def params_file(tmp_path, config, **limits):
    lines = [f'    work_frame_pose: {WORK}', f'    tool_frame_pose: {TOOL}']
    lines += [f'    {name}: {value}' for name, value in limits.items()]
    path = tmp_path / 'limits.yaml'
    path.write_text(config.read_text() + '\n'.join(lines) + '\n')
    return path


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return code, (json.loads(out) if out else None), err


def tilted(angle, axis=(0.0, 1.0, 0.0), position=(0.1, 0.1, 0.3)) -> list:
    return list(position) + Rotation.from_rotvec(np.array(axis) * angle).as_quat().tolist()


@pytest.mark.parametrize('angle, expected', [(0.02, True), (0.035, True), (0.06, False),
                                             (-0.06, False)])
def test_check_pose_names_the_tilt_limit_with_the_tilt_by_hand(tmp_path, capsys, angle,
                                                               expected):
    path = params_file(tmp_path, GENG, cartesian_max_tilt=0.05)
    pose = tilted(angle)
    code, data, _ = run(capsys, 'check-pose', '--config', path, '--pose', *pose)
    tilt = tilt_by_hand(pose)
    assert (tilt <= 0.05) is expected              # W is tilted 0.03 rad about x
    assert data['reachable'] is expected and code == (0 if expected else 1)
    if not expected:
        (v,) = data['violations']
        assert (v['leg'], v['limit']) == ('cartesian', 'tilt')
        assert v['value'] == pytest.approx(tilt, abs=1e-12) and v['bound'] == 0.05
    # stewart ik refuses the same pose for the same reason
    code, ik, _ = run(capsys, 'ik', '--config', path, '--pose', *pose)
    assert ik['within_limits'] is expected
    assert [v for v in ik['violations'] if v['leg'] == 'cartesian'] == data['violations']


def test_every_cartesian_limit_is_named(tmp_path, capsys):
    path = params_file(tmp_path, GENG, cartesian_x_range=[-0.05, 0.05],
                       cartesian_max_radius=0.12, cartesian_z_range=[0.2, 0.24],
                       cartesian_yaw_range=[-0.1, 0.2])
    pose = [0.2, 0.05, 0.3] + Rotation.from_rotvec([0.0, 0.0, 0.3]).as_quat().tolist()
    code, data, _ = run(capsys, 'check-pose', '--config', path, '--pose', *pose)
    assert code == 1
    X_WT = tool_in_work(pose)
    found = {v['limit']: v['value'] for v in data['violations'] if v['leg'] == 'cartesian'}
    # The twist about the W z axis of the swing-twist decomposition R_WT = R_z(yaw) R_swing:
    # the quaternion's projection on z (W is tilted, so R_WT is not a pure turn about z).
    qx, qy, qz, qw = Rotation.from_matrix(X_WT[:3, :3]).as_quat()
    yaw = 2.0 * math.atan2(qz, qw)
    swing = Rotation.from_rotvec([0.0, 0.0, yaw]).inv() * Rotation.from_matrix(X_WT[:3, :3])
    assert abs(swing.as_rotvec()[2]) < 1e-15                   # horizontal axis: no twist
    assert found == pytest.approx({'x_max': X_WT[0, 3], 'radius': math.hypot(*X_WT[:2, 3]),
                                   'z_max': X_WT[2, 3], 'yaw_max': yaw}, abs=1e-12)


def test_check_trajectory_reports_the_first_sample_beyond_the_tilt(tmp_path, capsys):
    path = params_file(tmp_path, GENG, cartesian_max_tilt=0.05)
    angles = np.linspace(0.0, 0.08, 17)
    poses = np.array([tilted(a) for a in angles])
    csv = tmp_path / 'tilt.csv'
    write_csv(csv, POSE, np.c_[np.arange(17) * 0.25, poses])
    code, data, _ = run(capsys, 'check-trajectory', '--config', path, '--trajectory', csv)
    tilts = np.array([tilt_by_hand(p) for p in poses])
    first = int(np.argmax(tilts > 0.05))
    assert code == 1 and data['first_failure_index'] == first
    assert data['first_failure_time'] == pytest.approx(first * 0.25)
    assert data['unreachable_poses'] == int(np.count_nonzero(tilts > 0.05))
    assert [v['limit'] for v in data['violations']] == ['tilt']
    # Without the limit, the same file is reachable.
    code, data, _ = run(capsys, 'check-trajectory', '--config', GENG, '--trajectory', csv)
    assert code == 0 and data['reachable'] is True


def test_check_poses_stays_what_it_was_without_limits():
    mechanism = mechanism_from_file(HEXAPOD)
    rng = np.random.default_rng(7)
    P = np.c_[rng.normal(0.0, 0.08, (200, 2)), rng.normal(0.55, 0.06, 200)]
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.15, (200, 3))).as_quat()
    plain = check_poses(mechanism, P, Q, np.arange(200.0))
    assert not plain.reachable                     # some fail their strokes or cones
    for motion in (MotionConfig(), motion_config_from_parameters(
            {'work_frame_pose': WORK, 'tool_frame_pose': TOOL}, 6)):
        same = check_poses(mechanism, P, Q, np.arange(200.0), motion=motion)
        assert same.as_dict() == plain.as_dict()
        assert np.array_equal(same.within, plain.within)


def test_check_poses_with_limits_is_the_pose_by_pose_answer():
    mechanism = mechanism_from_file(HEXAPOD)
    motion = motion_config_from_parameters(
        {'work_frame_pose': WORK, 'tool_frame_pose': TOOL, 'cartesian_max_tilt': 0.12,
         'cartesian_max_radius': 0.08}, 6)
    rng = np.random.default_rng(11)
    P = np.c_[rng.normal(0.0, 0.06, (300, 2)), rng.normal(0.55, 0.03, 300)]
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.08, (300, 3))).as_quat()
    answer = check_poses(mechanism, P, Q, motion=motion)
    X = [tool_in_work(np.r_[p, q]) for p, q in zip(P, Q)]
    soft = np.array([math.acos(min(1.0, x[2, 2])) <= 0.12 and math.hypot(*x[:2, 3]) <= 0.08
                     for x in X])
    strokes = np.array([not mechanism.ik(*p, *q).violations for p, q in zip(P, Q)])
    assert 0 < soft.sum() < len(P) and (strokes & ~soft).any()
    first = int(np.argmin(strokes & soft))
    assert answer.first_failure == first
    assert answer.failures == int(np.count_nonzero(~(strokes & soft)))


def test_the_workspace_excludes_what_the_limits_exclude_hexapod(tmp_path, capsys):
    mechanism = mechanism_from_file(GENG)
    motion = motion_config_from_parameters(
        {'work_frame_pose': WORK, 'tool_frame_pose': TOOL, 'cartesian_max_radius': 0.1}, 6)
    grid = np.linspace(-0.3, 0.4, 41)
    q = mechanism.geometry.home_quaternion
    plain = mechanism.workspace_slice(0.3, q, grid, grid)
    limited = mechanism.workspace_slice(0.3, q, grid, grid, motion.within_cartesian)
    X, Y = np.meshgrid(grid, grid)
    inside = np.array([math.hypot(*tool_in_work([x, y, 0.3, *q])[:2, 3]) <= 0.1
                       for x, y in zip(X.ravel(), Y.ravel())]).reshape(X.shape)
    assert np.array_equal(limited.reachable, plain.reachable & inside)
    assert 0 < limited.reachable.sum() < plain.reachable.sum()
    assert np.all(np.isnan(limited.condition[~limited.reachable]))
    path = params_file(tmp_path, GENG, cartesian_max_radius=0.1)
    code, data, _ = run(capsys, 'workspace', '--config', path, '--z', 0.3, '--extent', 0.35,
                        '--points', 41, '--jobs', 1, '--no-plots')
    assert code == 0 and data['cartesian_limits'] == {'cartesian_max_radius': 0.1}
    code, free, _ = run(capsys, 'workspace', '--config', GENG, '--z', 0.3, '--extent', 0.35,
                        '--points', 41, '--jobs', 1, '--no-plots')
    assert 'cartesian_limits' not in free
    assert 0 < data['slices'][0]['reachable_fraction'] < free['slices'][0]['reachable_fraction']


def test_the_orientation_range_stops_at_the_tilt_and_yaw_limits():
    mechanism = mechanism_from_file(HEXAPOD)
    home = mechanism.geometry.home_position
    motion = motion_config_from_parameters({'cartesian_max_tilt': 0.1,
                                            'cartesian_yaw_range': [-0.05, 0.2]}, 6)
    plain = mechanism.orientation_range(home)
    limited = mechanism.orientation_range(home, motion.within_cartesian)
    assert plain.max_tilt.min() > 0.2 and plain.yaw_range[1] > 0.25
    assert_allclose(limited.max_tilt, 0.1, atol=1e-6)      # the bisection's resolution
    assert_allclose(limited.yaw_range, (-0.05, 0.2), atol=1e-6)


def test_the_3prs_workspace_and_checks_see_the_pose_reached(tmp_path, capsys):
    mechanism = mechanism_from_file(PRS3)
    grid = np.linspace(-0.3, 0.3, 25)
    motion = motion_config_from_parameters({'cartesian_max_tilt': 0.2}, 3)
    plain = mechanism.workspace_slice(0.46, None, grid, grid)
    limited = mechanism.workspace_slice(0.46, None, grid, grid, motion.within_cartesian)
    A, B = np.meshgrid(grid, grid)                 # psi, theta: R = Ry(theta) Rx(psi) Rz(phi)
    tilt = np.arccos(np.cos(A) * np.cos(B))        # angle of the z axis, whatever the yaw
    assert np.array_equal(limited.reachable, plain.reachable & (tilt <= 0.2))
    assert 0 < limited.reachable.sum() < plain.reachable.sum()
    # The radius of a 3-PRS tool point is its parasitic x, y (the target's are ignored).
    path = tmp_path / 'radius.yaml'
    path.write_text(PRS3.read_text() + '    cartesian_max_radius: 0.001\n')
    pose = [0.0, 0.0, 0.46] + Rotation.from_euler('YX', [0.0, 0.15]).as_quat().tolist()
    code, ik, _ = run(capsys, 'ik', '--config', path, '--pose', *pose)
    radius = math.hypot(*ik['reached_pose'][:2])
    assert radius > 0.001
    code, data, _ = run(capsys, 'check-pose', '--config', path, '--pose', *pose)
    assert code == 1
    (v,) = data['violations']
    assert (v['leg'], v['limit']) == ('cartesian', 'radius')
    assert v['value'] == pytest.approx(radius, abs=1e-12)
    # and the same target with x, y asking for the axis is refused alike: they are ignored
    code, again, _ = run(capsys, 'check-pose', '--config', path, '--pose', *(
        [-ik['reached_pose'][0], -ik['reached_pose'][1]] + pose[2:]))
    assert code == 1 and again['violations'] == data['violations']
