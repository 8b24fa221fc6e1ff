# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The 3-PRS benchmark runs, and its naive baselines compute the same answers as the core."""

import math

import numpy as np
from numpy.testing import assert_allclose

from stewart_ros.benchmarks import prs3
from stewart_ros.core.prs3 import (forward_kinematics_all, forward_kinematics_newton,
                                   prs3_geometry_from_file, solve_ik)


def test_baselines_agree_with_the_core():
    g = prs3_geometry_from_file(prs3._config_path())
    x = (0.45, 0.1, -0.15)
    d = solve_ik(g, *x).sliders
    assert_allclose(prs3.naive_ik(g, *x), d, atol=1e-12)
    assert_allclose(prs3.naive_fk(g, d, (0.451, 0.11, -0.14)),
                    forward_kinematics_newton(g, d, (0.451, 0.11, -0.14)).mode.x, atol=1e-10)
    modes = [m.leg_angles for m in forward_kinematics_all(g, d).modes]
    reached = set()
    for phi in prs3.naive_all_modes(g, d, starts=3):
        gaps = [np.max(np.abs(np.angle(np.exp(1j * (phi - m))))) for m in modes]
        assert min(gaps) < 1e-5
        reached.add(int(np.argmin(gaps)))
    # The baseline is honest: its starts reach every mode (the benchmark uses 4^3 of them).
    assert reached == set(range(len(modes)))


def test_quick_run_gives_finite_figures_next_to_baselines():
    rows = prs3.run(quick=True)
    assert len(rows) == 5
    for row in rows:
        assert math.isfinite(row.value) and row.value > 0.0
        assert row.baseline_name and math.isfinite(row.baseline)
