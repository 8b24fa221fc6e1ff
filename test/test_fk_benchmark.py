# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The FK benchmark's fsolve baseline reaches every mode the closed form finds."""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.benchmarks.fk import fsolve_fk, fsolve_starts_for_all_modes
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK
from stewart_ros.core.hexapod.params import geometry_from_file
from support.mechanisms import CONFIG_DIR


def test_fsolve_baseline_starts_reach_every_closed_form_mode():
    geng = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')
    lengths = ik.leg_lengths(geng, geng.home_position, np.eye(3))
    solved = ClosedFormFK(geng).solve(lengths)
    starts = fsolve_starts_for_all_modes(geng, lengths, solved, np.random.default_rng(7))
    assert len(starts) < 2000
    targets = [p + geng.platform_joints @ R.T
               for p, R in zip(solved.positions, solved.rotations)]
    reached = set()
    for start in starts:
        x, _, ier, _ = fsolve_fk(geng, lengths, *start)
        if ier == 1:
            points = x[:3] + geng.platform_joints @ Rotation.from_rotvec(x[3:]).as_matrix().T
            reached |= {k for k, t in enumerate(targets) if np.abs(points - t).max() < 1e-6}
    assert reached == set(range(solved.num_modes)) and solved.num_modes == 8
