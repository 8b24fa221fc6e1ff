# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart fk``: every real mode as JSON, selection near a pose, bad input."""

import json

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.cli import build_parser
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from support.mechanisms import CONFIG_DIR

GENG_FILE = CONFIG_DIR / 'geng1992_example.yaml'
HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
PAPER = ['0.313048', '0.362831', '0.339809', '0.455407', '0.474476', '0.315523']


def stewart(argv, capsys):
    """Run ``stewart <argv>``; returns (exit code, parsed stdout or None, stderr)."""
    args = build_parser().parse_args(argv)
    code = args.func(args)
    out, err = capsys.readouterr()
    return code, (json.loads(out) if out.strip() else None), err


def test_paper_example_lists_every_mode(capsys):
    code, data, _ = stewart(['fk', '--config', str(GENG_FILE), '--lengths', *PAPER], capsys)
    assert code == 0
    assert data['method'] == 'closed_form' and data['num_modes'] == 8
    geometry = geometry_from_file(GENG_FILE)
    for mode in data['modes']:
        R = Rotation.from_quat(mode['quaternion']).as_matrix()
        assert_allclose(ik.leg_lengths(geometry, np.array(mode['position']), R),
                        np.array(PAPER, dtype=float), atol=1e-9)
    assert_allclose(data['modes'][0]['position'], [0.1, 0.1, 0.3], atol=5e-6)


def test_near_selects_with_status(capsys):
    code, data, _ = stewart(['fk', '--config', str(GENG_FILE), '--lengths', *PAPER,
                             '--near', '0.1', '0.1', '0.3', '0', '0', '0', '1', '--all'],
                            capsys)
    assert code == 0
    assert data['selected']['status'] == 'ok'
    assert_allclose(data['selected']['position'], [0.1, 0.1, 0.3], atol=5e-6)
    assert data['selected']['next_distance'] > data['selected']['delta']
    assert len(data['modes']) == 8


def test_near_far_from_every_mode_reports_no_solution(capsys):
    code, data, _ = stewart(['fk', '--config', str(GENG_FILE), '--lengths', *PAPER,
                             '--near', '0.5', '0.5', '0.9', '0', '0', '0', '1'], capsys)
    assert code == 1
    assert data['selected']['status'] == 'no_solution_in_delta'
    assert 'modes' not in data


def test_general_geometry_uses_newton_from_near(capsys):
    geometry = geometry_from_file(HEXAPOD_FILE)
    p = geometry.home_position + [0.01, 0.0, 0.02]
    lengths = ik.leg_lengths(geometry, p, np.eye(3))
    code, data, _ = stewart(['fk', '--config', str(HEXAPOD_FILE), '--lengths',
                             *map(str, lengths), '--near', *map(str, p), '0', '0', '0', '1'],
                            capsys)
    assert code == 0
    assert data['method'] == 'newton' and data['status'] == 'converged'
    assert_allclose(data['selected']['position'], p, atol=1e-9)


@pytest.mark.parametrize('lengths', [['0.3'] * 5 + ['-0.3'], ['0.3'] * 5 + ['nan']])
def test_bad_lengths_exit_2(capsys, lengths):
    code, data, err = stewart(['fk', '--config', str(GENG_FILE), '--lengths', *lengths],
                              capsys)
    assert code == 2 and data is None
    assert '--lengths' in err


def test_impossible_lengths_exit_1(capsys):
    code, data, _ = stewart(['fk', '--config', str(GENG_FILE), '--lengths', '0.05', '0.6',
                             '0.3', '0.3', '0.3', '0.3'], capsys)
    assert code == 1
    assert data['status'] == 'no_real_solution' and data['modes'] == []
