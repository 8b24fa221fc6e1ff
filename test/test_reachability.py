# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Reachability answers with reasons, trajectory files, and the CLI commands."""

import json

import numpy as np
import pytest

from stewart_ros.cli import main
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.core.trajectory_csv import (ACCELERATION, POSE, read_trajectory,
                                             TrajectoryFileError, TWIST, write_csv)
from support.mechanisms import CONFIG_DIR

HEXAPOD = CONFIG_DIR / 'hexapod.yaml'


def vertical_sweep(z_values):
    n = len(z_values)
    positions = np.c_[np.zeros(n), np.zeros(n), z_values]
    return positions, np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))


def test_first_failure_named_with_leg_and_limit():
    mechanism = mechanism_from_file(HEXAPOD)
    z = np.linspace(0.50, 0.70, 41)
    P, Q = vertical_sweep(z)
    answer = check_poses(mechanism, P, Q, times=np.arange(41) * 0.1)
    assert not answer.reachable
    # Independent: the legs reach l_max = 0.70 m where |p + a_i - b_i| = 0.70.
    b, a = mechanism.geometry.base_joints, mechanism.geometry.platform_joints
    horizontal = np.linalg.norm((a - b)[0, :2])
    z_limit = np.sqrt(0.70 ** 2 - horizontal ** 2)
    k = answer.first_failure
    assert z[k] > z_limit >= z[k - 1]
    assert answer.first_failure_time == pytest.approx(0.1 * k)
    assert {v.limit for v in answer.violations} == {'max_length'}
    assert {v.leg_name for v in answer.violations} == set(mechanism.actuator_names)
    assert answer.failures == int(np.sum(z > z_limit))


def test_trajectory_file_round_trip_and_errors(tmp_path):
    path = tmp_path / 'traj.csv'
    P, Q = vertical_sweep(np.linspace(0.52, 0.58, 5))
    rows = np.c_[np.arange(5) * 0.01, P, Q, np.zeros((5, 12))]
    write_csv(path, POSE + TWIST + ACCELERATION, rows)
    table = read_trajectory(path)
    assert len(table) == 5 and table.twists.shape == (5, 6) and table.wrenches is None
    np.testing.assert_array_equal(table.positions, P)
    bad = tmp_path / 'bad.csv'
    write_csv(bad, POSE + ('vx',), np.c_[rows[:, :8], np.zeros(5)])
    with pytest.raises(TrajectoryFileError, match='incomplete'):
        read_trajectory(bad)
    rows_back = rows.copy()
    rows_back[3, 0] = 0.0
    write_csv(bad, POSE + TWIST + ACCELERATION, rows_back)
    with pytest.raises(TrajectoryFileError, match='row 5, column t: times must increase'):
        read_trajectory(bad)


def test_cli_check_pose_and_trajectory(tmp_path, capsys):
    assert main(['check-pose', '--config', str(HEXAPOD), '--pose', '0', '0', '0.55', '0', '0',
                 '0', '1']) == 0
    assert json.loads(capsys.readouterr().out)['reachable'] is True
    assert main(['check-pose', '--config', str(HEXAPOD), '--pose', '0', '0', '0.40', '0', '0',
                 '0', '1']) == 1
    out = json.loads(capsys.readouterr().out)
    assert {v['limit'] for v in out['violations']} == {'min_length'}
    path = tmp_path / 'traj.csv'
    P, Q = vertical_sweep(np.linspace(0.55, 0.68, 14))
    write_csv(path, POSE, np.c_[np.arange(14) * 0.5, P, Q])
    assert main(['check-trajectory', '--config', str(HEXAPOD), '--trajectory',
                 str(path)]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out['first_failure_index'] > 0
    assert out['first_failure_time'] == pytest.approx(out['first_failure_index'] * 0.5)
    prs3 = CONFIG_DIR / 'prs3_li_xu2005.yaml'
    assert main(['check-pose', '--config', str(prs3), '--pose', '0', '0', '0.9', '0', '0',
                 '0', '1']) == 1
    out = json.loads(capsys.readouterr().out)
    assert {v['limit'] for v in out['violations']} == {'reach'}
