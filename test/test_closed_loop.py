# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The closed loop in one process reaches steady tracking (the README's stated tolerance).

Generator -> ik_node -> sim_node -> fk_node, with dynamics_node and marker_node running.
With the default actuator lag (20 ms) the estimated pose follows the reference within
5 mm RMS and 0.6 degree RMS after 0.5 s; every estimate is an accepted FK solution.
"""

from conftest import CONFIG_DIR
import pytest

from stewart_ros.closed_loop import run_closed_loop
from stewart_ros.plots import plot_report

POSITION_RMS = 5e-3        # m
ANGLE_RMS = 0.6 * 3.141592653589793 / 180.0


@pytest.mark.parametrize('config', ['hexapod.yaml', 'prs3_li_xu2005.yaml'])
def test_loop_reaches_steady_tracking(config, tmp_path):
    report = run_closed_loop(CONFIG_DIR / config, duration=3.0, rate=100.0)
    assert report.targets > 150 and report.estimates > 150
    assert report.position_error_rms < POSITION_RMS
    assert report.angle_error_rms < ANGLE_RMS
    assert set(report.fk_status) == {'ok'}, report.fk_status
    assert report.limits_hit == {}
    assert report.peak_force > 0.0
    for (lo, hi), (smin, smax) in zip(report.actuator_range, report.actuator_limits):
        assert smin < lo < hi < smax
    paths = plot_report(report, tmp_path)
    assert len(paths) == 3
