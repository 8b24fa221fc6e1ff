# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart dynamics``: CSV in, lengths and forces out, peak summary on stderr."""

import argparse
import csv

from conftest import CONFIG_DIR
import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import dynamics
from stewart_ros.core.config import geometry_from_file, load_params_file
from stewart_ros.core.dynamics import make_dynamics_model
from stewart_ros.core.dynamics_base import make_trajectory
from stewart_ros.core.mass_properties import mass_properties_from_parameters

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
