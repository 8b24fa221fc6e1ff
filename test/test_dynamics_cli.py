# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart dynamics`` (hexapod and 3-PRS): CSV in, positions and forces out, peaks on stderr."""

import argparse
import csv

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import dynamics
from stewart_ros.core import prs3
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.core.prs3.energy import mechanism_energy
from stewart_ros.core.trajectory import make_trajectory
from support.mechanisms import CONFIG_DIR

CONFIG = CONFIG_DIR / 'hexapod.yaml'
GEOMETRY = geometry_from_file(CONFIG)
MASS = mass_properties_from_parameters(load_params_file(CONFIG), GEOMETRY)
COLUMNS = ('t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz').split(',')
WRENCH = ['fx', 'fy', 'fz', 'mx', 'my', 'mz']


def stewart(argv):
    """Run ``stewart <argv>`` through the subcommand's own parser; returns the exit code."""
    parser = argparse.ArgumentParser(prog='stewart')
    dynamics.register(parser.add_subparsers(dest='command', required=True))
    args = parser.parse_args(argv)
    return args.func(args)


def _samples(n, seed=9):
    rng = np.random.default_rng(seed)
    t = np.arange(n) * 0.01
    P = GEOMETRY.home_position + rng.normal(0.0, 0.01, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (n, 3))).as_quat()
    return t, P, Q, rng.normal(0.0, 0.2, (n, 6)), rng.normal(0.0, 3.0, (n, 6)), \
        rng.normal(0.0, 20.0, (n, 6))


def _write(path, columns, rows):
    with open(path, 'w', newline='', encoding='utf-8') as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows([repr(float(v)) for v in row] for row in rows)


@pytest.mark.parametrize('model', ['lagrange', 'energy_balance'])
def test_forces_written_and_summarised(tmp_path, capsys, model):
    t, P, Q, XI, XID, W = _samples(30)
    src, out = tmp_path / 'traj.csv', tmp_path / 'forces.csv'
    _write(src, COLUMNS + WRENCH, np.c_[t, P, Q, XI, XID, W])
    rc = stewart(['dynamics', '--config', str(CONFIG), '--trajectory', str(src),
                  '--model', model, '--out', str(out)])
    assert rc == 0
    with open(out, encoding='utf-8') as f:
        rows = list(csv.reader(f))
    assert rows[0] == ['t'] + [f'l{i}' for i in range(1, 7)] + [f'f{i}' for i in range(1, 7)]
    data = np.array(rows[1:], dtype=float)
    expected = make_dynamics_model(model, GEOMETRY, MASS).trajectory_forces(
        make_trajectory(P, Q, XI, XID, W))
    assert_allclose(data[:, 0], t)
    assert_allclose(data[:, 1:7], expected.lengths, rtol=1e-15)
    assert_allclose(data[:, 7:], expected.forces, rtol=1e-15)
    err = capsys.readouterr().err
    assert f'{model}: 30 samples' in err
    assert all(f'leg_{i}: peak' in err for i in range(1, 7))


def test_pose_only_file_to_stdout_is_statics(tmp_path, capsys):
    t, P, Q, *_ = _samples(3)
    src = tmp_path / 'poses.csv'
    _write(src, COLUMNS[:8], np.c_[t, P, Q])
    assert stewart(['dynamics', '--config', str(CONFIG), '--trajectory', str(src)]) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    data = np.array([line.split(',') for line in lines[1:]], dtype=float)
    R = Rotation.from_quat(Q).as_matrix()
    model = make_dynamics_model('lagrange', GEOMETRY, MASS)
    for k in range(3):
        assert_allclose(data[k, 7:], model.forces(P[k], R[k]).forces, rtol=1e-12)


def test_unreachable_sample_and_force_limit(tmp_path, capsys):
    t, P, Q, XI, XID, _ = _samples(4)
    P[2, 2] = 0.9
    src = tmp_path / 'bad.csv'
    _write(src, COLUMNS, np.c_[t, P, Q, XI, XID])
    out = tmp_path / 'never.csv'
    assert stewart(['dynamics', '--config', str(CONFIG), '--trajectory', str(src),
                    '--out', str(out)]) == 1
    assert 'sample 2 (t = 0.02 s) is unreachable' in capsys.readouterr().err
    assert not out.exists()
    t, P, Q, XI, XID, _ = _samples(4)
    XID *= 200.0
    _write(src, COLUMNS, np.c_[t, P, Q, XI, XID])
    assert stewart(['dynamics', '--config', str(CONFIG), '--trajectory', str(src),
                    '--out', str(out)]) == 1
    assert 'EXCEEDS leg_force_limit 2000 N' in capsys.readouterr().err
    assert out.exists()


def test_bad_input_exit_code_2(tmp_path, capsys):
    src = tmp_path / 'x.csv'
    _write(src, ['t', 'px', 'py'], [[0.0, 0.0, 0.0]])
    assert stewart(['dynamics', '--config', str(CONFIG), '--trajectory', str(src)]) == 2
    assert 'missing pz, qx' in capsys.readouterr().err
    bad = tmp_path / 'bad.yaml'
    bad.write_text(CONFIG.read_text().replace('platform_mass: 10.0', 'platform_mass: -1.0'))
    t, P, Q, *_ = _samples(2)
    _write(src, COLUMNS[:8], np.c_[t, P, Q])
    assert stewart(['dynamics', '--config', str(bad), '--trajectory', str(src)]) == 2
    assert 'platform_mass' in capsys.readouterr().err


PRS3_CONFIG = CONFIG_DIR / 'prs3_li_xu2005.yaml'
PRS3 = prs3.prs3_geometry_from_file(PRS3_CONFIG)


def _prs3_config(tmp_path, old, new):
    path = tmp_path / 'prs3.yaml'
    text = PRS3_CONFIG.read_text(encoding='utf-8')
    assert old in text
    path.write_text(text.replace(old, new), encoding='utf-8')
    return path


def _smooth_prs3_path(geometry, n=1201, duration=1.0):
    """Height and tilts on a rest-to-rest cosine blend, as full motion of the platform."""
    t = np.linspace(0.0, duration, n)
    w = np.pi / duration
    s, sd, sdd = 0.5 - 0.5 * np.cos(w * t), 0.5 * w * np.sin(w * t), 0.5 * w * w * np.cos(w * t)
    amp = np.array([0.04, 0.12, -0.08])
    m = prs3.platform_motion(geometry, np.array(geometry.home) + np.outer(s, amp),
                             np.outer(sd, amp), np.outer(sdd, amp))
    Q = Rotation.from_matrix(m.R).as_quat()
    return t, m, np.c_[t, m.position, Q, m.velocity, m.omega, m.acceleration, m.omega_dot]


@pytest.mark.parametrize('model', ['full', 'full_virtual_work', 'simplified'])
def test_prs3_forces_written_and_summarised(tmp_path, capsys, model):
    rng = np.random.default_rng(5)
    x = np.array(PRS3.home) + rng.normal(0.0, [0.01, 0.05, 0.05], (8, 3))
    P, Q = prs3.constrained_poses(PRS3, x)
    XI, XID = rng.normal(0.0, 0.1, (8, 6)), rng.normal(0.0, 1.0, (8, 6))
    t = np.arange(8) * 0.01
    src, out = tmp_path / 'traj.csv', tmp_path / 'forces.csv'
    _write(src, COLUMNS, np.c_[t, P, Q, XI, XID])
    argv = ['dynamics', '--config', str(PRS3_CONFIG), '--trajectory', str(src), '--out',
            str(out)] + ([] if model == 'full' else ['--model', model])
    assert stewart(argv) == 0
    with open(out, encoding='utf-8') as f:
        rows = list(csv.reader(f))
    assert rows[0] == ['t', 'l1', 'l2', 'l3', 'f1', 'f2', 'f3']
    data = np.array(rows[1:], dtype=float)
    for k in range(8):
        expected = prs3.inverse_dynamics_from_motion(PRS3, model, P[k], Q[k], XI[k], XID[k])
        assert_allclose(data[k, 4:], expected, rtol=1e-12)
        assert_allclose(data[k, 1:4], prs3.solve_ik(PRS3, *prs3.coordinates_from_pose(
            P[k], Q[k])).sliders, atol=1e-12)
    err = capsys.readouterr().err
    assert f'{model}: 8 samples' in err
    assert all(f'leg_{i}: peak' in err for i in range(1, 4))
    assert 'no force limit for leg_1, leg_2, leg_3' in err


def test_prs3_csv_output_balances_energy(tmp_path, capsys):
    # Actuator work from the written columns alone (trapezoidal forces times slider
    # increments) equals the change of the bodies' kinetic plus potential energy.
    t, m, rows = _smooth_prs3_path(PRS3)
    src, out = tmp_path / 'path.csv', tmp_path / 'forces.csv'
    _write(src, COLUMNS, rows)
    assert stewart(['dynamics', '--config', str(PRS3_CONFIG), '--trajectory', str(src),
                    '--out', str(out)]) == 0
    with open(out, encoding='utf-8') as f:
        data = np.array(list(csv.reader(f))[1:], dtype=float)
    d, forces = data[:, 1:4], data[:, 4:]
    work = np.sum(0.5 * (forces[1:] + forces[:-1]) * np.diff(d, axis=0))
    kinetic, potential = mechanism_energy(PRS3, m, 'full')
    change = kinetic[-1] + potential[-1] - kinetic[0] - potential[0]
    assert abs(change) > 0.1
    assert work == pytest.approx(change, rel=1e-5)
    capsys.readouterr()


def test_prs3_vertical_rails_statics_and_force_limit(tmp_path, capsys):
    config = _prs3_config(tmp_path, 'rail_angle: 0.5235987755982988',
                          'rail_angle: 1.5707963267948966')
    g = prs3.prs3_geometry_from_file(config)
    z = np.linspace(0.42, 0.50, 6)
    P, Q = prs3.constrained_poses(g, np.c_[z, np.zeros((6, 2))])
    XI = np.tile([0.0, 0.0, -0.03, 0.0, 0.0, 0.0], (6, 1))
    src = tmp_path / 'line.csv'
    _write(src, COLUMNS, np.c_[np.arange(6) * 0.1, P, Q, XI, np.zeros((6, 6))])
    assert stewart(['dynamics', '--config', str(config), '--trajectory', str(src),
                    '--model', 'simplified']) == 0
    lines = capsys.readouterr().out.strip().splitlines()
    forces = np.array([line.split(',') for line in lines[1:]], dtype=float)[:, 4:]
    assert_allclose(forces, (g.platform_mass / 3.0 + g.slider_mass + g.leg_mass) * 9.8,
                    rtol=1e-12)
    limited = _prs3_config(tmp_path, 'slider_mass: 0.2', 'slider_mass: 0.2\n'
                           '    actuator_force_limit: [3.0, 0.0, 3.0]')
    assert stewart(['dynamics', '--config', str(limited), '--trajectory', str(src)]) == 1
    err = capsys.readouterr().err
    assert err.count('EXCEEDS actuator_force_limit 3 N') == 2
    assert 'no force limit for leg_2' in err


def test_prs3_bad_input(tmp_path, capsys):
    rng = np.random.default_rng(1)
    x = np.array(PRS3.home) + rng.normal(0.0, [0.01, 0.05, 0.05], (3, 3))
    P, Q = prs3.constrained_poses(PRS3, x)
    src = tmp_path / 'x.csv'
    _write(src, COLUMNS[:8], np.c_[np.arange(3) * 0.1, P, Q])
    assert stewart(['dynamics', '--config', str(PRS3_CONFIG), '--trajectory', str(src),
                    '--model', 'lagrange']) == 2
    assert 'dynamics_model' in capsys.readouterr().err
    _write(src, COLUMNS[:8] + WRENCH, np.c_[np.arange(3) * 0.1, P, Q, np.ones((3, 6))])
    assert stewart(['dynamics', '--config', str(PRS3_CONFIG), '--trajectory', str(src)]) == 2
    assert 'no external wrench' in capsys.readouterr().err
    P[2, 2] = 0.7
    _write(src, COLUMNS[:8], np.c_[np.arange(3) * 0.1, P, Q])
    out = tmp_path / 'never.csv'
    assert stewart(['dynamics', '--config', str(PRS3_CONFIG), '--trajectory', str(src),
                    '--out', str(out)]) == 1
    err = capsys.readouterr().err
    assert 'sample 2 (t = 0.2 s) is unreachable' in err and 'slider_max' in err
    assert not out.exists()
