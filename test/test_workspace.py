# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Workspace maps against per-point IK, and the orientation range at its boundary."""

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.workspace import orientation_range, position_slice
from stewart_ros.core.prs3.workspace import tilt_slice
from stewart_ros.core.registry import mechanism_from_file
from support.mechanisms import CONFIG_DIR

HEXAPOD = mechanism_from_file(CONFIG_DIR / 'hexapod.yaml').geometry


def test_position_slice_matches_pointwise_ik():
    q = Rotation.from_euler('x', 0.1).as_quat()
    u = np.linspace(-0.15, 0.15, 13)
    s = position_slice(HEXAPOD, 0.56, q, u, u)
    R = Rotation.from_quat(q).as_matrix()
    for j, y in enumerate(u):
        for i, x in enumerate(u):
            solution = ik.solve(HEXAPOD, np.array([x, y, 0.56]), R)
            assert s.reachable[j, i] == solution.within_limits
            if solution.within_limits:
                J = ik.jacobian(HEXAPOD, np.array([x, y, 0.56]), R)
                assert s.condition[j, i] == pytest.approx(
                    ik.condition_number(J, HEXAPOD.characteristic_length), rel=1e-9)
    assert 0 < s.reachable.sum() < s.reachable.size
    assert s.area == s.reachable.sum() * (u[1] - u[0]) ** 2


def test_orientation_range_lies_on_the_boundary():
    position = HEXAPOD.home_position
    r = orientation_range(HEXAPOD, position, directions=12)
    for phi, tilt in zip(r.directions, r.max_tilt):
        axis = np.array([np.cos(phi), np.sin(phi), 0.0])
        inside = Rotation.from_rotvec(axis * (tilt - 1e-4)).as_matrix()
        outside = Rotation.from_rotvec(axis * (tilt + 1e-4)).as_matrix()
        assert ik.solve(HEXAPOD, position, inside).within_limits
        assert not ik.solve(HEXAPOD, position, outside).within_limits
    # The layout has three-fold symmetry: so has the tilt range (12 directions, 30 deg).
    assert_allclose(r.max_tilt[::4], r.max_tilt[0], rtol=1e-4)
    lo, hi = r.yaw_range
    assert lo < 0 < hi
    assert_allclose(-lo, hi, rtol=1e-4)             # mirror symmetry of the layout


def test_prs3_tilt_slice_matches_pointwise_ik():
    from stewart_ros.core import prs3
    g = mechanism_from_file(CONFIG_DIR / 'prs3_li_xu2005.yaml').geometry
    u = np.linspace(-1.2, 1.2, 9)
    s = tilt_slice(g, 0.46, u, u)
    for j, theta in enumerate(u):
        for i, psi in enumerate(u):
            assert s.reachable[j, i] == prs3.solve_ik(g, 0.46, psi, theta).within_limits
    assert s.reachable[4, 4] and not s.reachable.all()


def test_workspace_cli_small_grid_parallel(tmp_path, capsys):
    import json
    from stewart_ros.cli import main
    assert main(['workspace', '--config', str(CONFIG_DIR / 'hexapod.yaml'), '--points', '21',
                 '--z', '0.53', '0.55', '0.57', '--jobs', '2', '--out', str(tmp_path)]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [s['z'] for s in out['slices']] == [0.53, 0.55, 0.57]
    # The same slice computed in this process, without the CLI.
    grid = np.linspace(-out['extent'], out['extent'], 21)
    direct = position_slice(HEXAPOD, 0.55, HEXAPOD.home_quaternion, grid, grid)
    assert out['slices'][1]['reachable_fraction'] == pytest.approx(direct.reachable.mean())
    assert out['volume_estimate'] > 0.0
    assert all((tmp_path / name).stat().st_size > 1000 for name in
               ('slice_z+0.5300.png', 'orientation_range.png'))


def test_workspace_volume_is_the_trapezoid_rule_over_uneven_heights_in_any_order(capsys):
    import json
    from stewart_ros.cli import main
    heights = [0.57, 0.53, 0.54]
    assert main(['workspace', '--config', str(CONFIG_DIR / 'hexapod.yaml'), '--points', '15',
                 '--z', *map(str, heights), '--jobs', '1', '--no-plots']) == 0
    out = json.loads(capsys.readouterr().out)
    grid = np.linspace(-out['extent'], out['extent'], 15)
    z = sorted(heights)
    areas = [position_slice(HEXAPOD, h, HEXAPOD.home_quaternion, grid, grid).area for h in z]
    assert out['volume_estimate'] == pytest.approx(np.trapezoid(areas, z), rel=1e-12)
    assert out['volume_estimate'] > 0.0
