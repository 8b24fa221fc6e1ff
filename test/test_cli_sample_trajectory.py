# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart sample-trajectory``: the demo motion as a trajectory file the suite reads."""

import csv
import io
import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import main
from stewart_ros.cli.sample_trajectory import MAX_SAMPLES
from stewart_ros.core.params import load_params_file
from stewart_ros.core.prs3.config import prs3_geometry_from_file as prs3_geometry
from stewart_ros.core.prs3.poses import constraint_residuals
from stewart_ros.core.trajectory_csv import read_trajectory
from support.mechanisms import CONFIG_DIR

CONFIGS = ['hexapod.yaml', 'geng1992_example.yaml', 'prs3_li_xu2005.yaml']
#: The demo motion written out: amplitudes (m, rad), frequencies (Hz) and phases of x, y, z,
#: roll, pitch, yaw, as the documentation states them.
AMPLITUDE = np.array([0.02, 0.02, 0.015, 0.05, 0.05, 0.06])
FREQUENCY = np.array([0.5, 0.35, 0.8, 0.6, 0.45, 0.3])
PHASE = np.array([0.0, math.pi, 0.0, math.pi, 0.0, math.pi])


def table(text):
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array(rows[1:], dtype=float)


def sample(capsys, config, *options):
    code = main(['sample-trajectory', '--config', str(CONFIG_DIR / config), *options])
    out, err = capsys.readouterr()
    assert code == 0 and err == '', err
    return table(out)


def sines(t):
    """Evaluate the six coordinates of the demo motion about the origin by definition."""
    return AMPLITUDE * np.sin(2.0 * np.pi * FREQUENCY * t[:, None] + PHASE)


def home(config):
    return np.array(load_params_file(CONFIG_DIR / config)['home_pose'][:3])


@pytest.mark.parametrize('config', CONFIGS)
def test_the_file_is_read_checked_and_its_forces_computed_by_the_suite(capsys, tmp_path,
                                                                       config):
    path = tmp_path / 'motion.csv'
    assert main(['sample-trajectory', '--config', str(CONFIG_DIR / config), '--duration',
                 '3', '--rate', '50', '--out', str(path)]) == 0
    trajectory = read_trajectory(path)
    assert len(trajectory) == 151 and trajectory.t[-1] == pytest.approx(3.0)
    assert trajectory.twists is not None and trajectory.accelerations is not None
    capsys.readouterr()
    # The shipped mechanisms reach the whole motion, and their dynamics take it.
    assert main(['check-trajectory', '--config', str(CONFIG_DIR / config), '--trajectory',
                 str(path)]) == 0
    assert main(['dynamics', '--config', str(CONFIG_DIR / config), '--trajectory',
                 str(path), '--out', str(tmp_path / 'forces.csv')]) == 0
    # stdout carries the same table.
    capsys.readouterr()
    header, rows = sample(capsys, config, '--duration', '3', '--rate', '50')
    assert header == path.read_text().splitlines()[0].split(',')
    assert_allclose(rows, table(path.read_text())[1], rtol=0, atol=0)


@pytest.mark.parametrize('config', ['hexapod.yaml', 'geng1992_example.yaml'])
def test_a_hexapod_follows_the_documented_sines_in_all_six_coordinates(capsys, config):
    header, rows = sample(capsys, config, '--duration', '4', '--rate', '25', '--scale', '1.5')
    t = rows[:, 0]
    assert_allclose(t, np.arange(101) / 25.0, atol=1e-15)
    expected = 1.5 * sines(t)
    assert_allclose(rows[:, 1:4], home(config) + expected[:, :3], atol=1e-15)
    # Orientation Rz(yaw) Ry(pitch) Rx(roll): intrinsic z-y-x angles in scipy's reading.
    angles = Rotation.from_quat(rows[:, 4:8]).as_euler('ZYX')
    assert_allclose(angles, expected[:, [5, 4, 3]], atol=1e-13)


@pytest.mark.parametrize('config', CONFIGS)
def test_rates_and_accelerations_are_the_derivatives_of_the_poses(capsys, config):
    # Central differences at h = 1e-4 s: errors of order h^2 times the third derivative.
    header, rows = sample(capsys, config, '--duration', '2', '--rate', '10000', '--scale',
                          '2')
    t, p, q = rows[:, 0], rows[:, 1:4], rows[:, 4:8]
    v, w, a, dw = rows[:, 8:11], rows[:, 11:14], rows[:, 14:17], rows[:, 17:20]
    h = t[1] - t[0]
    inner = slice(1, -1)
    assert_allclose((p[2:] - p[:-2]) / (2 * h), v[inner], atol=1e-7)
    assert_allclose((v[2:] - v[:-2]) / (2 * h), a[inner], atol=1e-6)
    assert_allclose((w[2:] - w[:-2]) / (2 * h), dw[inner], atol=1e-6)
    # Angular velocity in the base frame: R(t + h) R(t - h)^T = exp(2 h [w]).
    turn = Rotation.from_quat(q[2:]) * Rotation.from_quat(q[:-2]).inv()
    assert_allclose(turn.as_rotvec() / (2 * h), w[inner], atol=1e-7)
    assert np.abs(w).max() > 0.1 and np.abs(a).max() > 0.05       # it does move


def test_a_3prs_moves_its_height_and_tilts_with_the_parasitic_motion_it_forces(capsys):
    config = 'prs3_li_xu2005.yaml'
    header, rows = sample(capsys, config, '--duration', '5', '--rate', '20')
    t, p, q = rows[:, 0], rows[:, 1:4], rows[:, 4:8]
    expected = sines(t)
    assert_allclose(p[:, 2], home(config)[2] + expected[:, 2], atol=1e-15)
    # Every pose satisfies the three limb-plane constraints: x, y and yaw are not free.
    geometry = prs3_geometry(CONFIG_DIR / config)
    worst = max(np.abs(constraint_residuals(geometry, pi, qi)).max() for pi, qi in zip(p, q))
    assert worst < 1e-12
    assert np.abs(p[:, :2]).max() > 1e-6        # the parasitic shift is there
    assert np.abs(Rotation.from_quat(q).magnitude()).max() > 0.04


@pytest.mark.parametrize('options, fragment', [
    (['--duration', 'nan'], '--duration: nan is not in (0, 3600]'),
    (['--duration', '0'], '--duration: 0.0 is not in (0, 3600]'),
    (['--duration', '1e308'], '--duration: 1e+308 is not in (0, 3600]'),
    (['--rate', '-5'], '--rate: -5.0 is not in (0, 10000]'),
    (['--rate', 'inf'], '--rate: inf is not in (0, 10000]'),
    (['--scale', '-1'], '--scale: -1.0 is not in [0, 10]'),
    (['--scale', 'nan'], '--scale: nan is not in [0, 10]'),
    (['--duration', '3600', '--rate', '10000'],
     f'is 36000001 samples, more than {MAX_SAMPLES}'),
], ids=['nan', 'zero', 'huge', 'negative-rate', 'infinite-rate', 'negative-scale',
        'nan-scale', 'too-many-samples'])
def test_bad_options_are_refused_with_the_reason_and_nothing_written(capsys, tmp_path, options,
                                                                     fragment):
    out = tmp_path / 'never.csv'
    code = main(['sample-trajectory', '--config', str(CONFIG_DIR / 'hexapod.yaml'), *options,
                 '--out', str(out)])
    _, err = capsys.readouterr()
    assert code == 2 and fragment in err, err
    assert not out.exists()


def test_an_unwritable_output_and_a_bad_config_exit_2(capsys, tmp_path):
    code = main(['sample-trajectory', '--config', str(CONFIG_DIR / 'hexapod.yaml'), '--out',
                 str(tmp_path)])
    assert code == 2 and f'--out {tmp_path}: cannot write' in capsys.readouterr().err
    bad = tmp_path / 'bad.yaml'
    text = (CONFIG_DIR / 'hexapod.yaml').read_text()
    bad.write_text(text.replace('leg_max_length', 'leg_max_lenght'))
    code = main(['sample-trajectory', '--config', str(bad)])
    out, err = capsys.readouterr()
    assert code == 2 and out == '' and 'leg_max_lenght: unknown parameter' in err
