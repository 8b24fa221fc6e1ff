# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The closed loop in one process reaches steady tracking (the tolerance docs/testing.md states).

Generator -> ik_node -> sim_node -> fk_node, with dynamics_node and marker_node running,
on simulated time in lock-step. With the default actuator lag (20 ms) the estimated pose
follows the reference within 5 mm RMS and 0.6 degree RMS after 0.5 s; every FK cycle is
an accepted solution. The report counts exactly: the same numbers on every run, with the
machine idle or loaded, with either executor; every FK cycle's status; the steps at the
rate limit, against the measured speeds; the targets refused, against the IK of the core.
"""

import math
import re
import subprocess
import sys

import numpy as np
import pytest

from stewart_ros import demo
from stewart_ros.closed_loop import run_closed_loop
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.plots import plot_report
from support.mechanisms import CONFIG_DIR, ROOT

POSITION_RMS = 5e-3        # m
ANGLE_RMS = 0.6 * math.pi / 180.0
CONFIGS = ['hexapod.yaml', 'prs3_li_xu2005.yaml']


@pytest.mark.parametrize('config', CONFIGS)
def test_loop_reaches_steady_tracking(config, tmp_path):
    report = run_closed_loop(CONFIG_DIR / config, duration=3.0, rate=100.0)
    assert report.targets > 150 and report.estimates > 150
    assert report.targets == 300 and report.measurements == 600     # 100 Hz, 200 Hz
    assert report.position_error_rms < POSITION_RMS
    assert report.angle_error_rms < ANGLE_RMS
    assert set(report.fk_status) == {'ok'}, report.fk_status
    assert report.fk_status['ok'] == report.measurements == report.estimates
    assert report.limits_hit == {}
    assert report.peak_force > 0.0
    for (lo, hi), (smin, smax) in zip(report.actuator_range, report.actuator_limits):
        assert smin < lo < hi < smax
    paths = plot_report(report, tmp_path)
    assert len(paths) == 3


def _hogs(count=2):
    """Start processes that keep ``count`` cores busy."""
    return [subprocess.Popen([sys.executable, '-c', 'while True: pass'])
            for _ in range(count)]


def _stop(processes):
    for process in processes:
        process.kill()
        process.wait(timeout=10)


@pytest.mark.parametrize('config', CONFIGS)
def test_two_runs_give_the_same_numbers_on_a_loaded_machine(config):
    kwargs = {'duration': 1.5, 'rate': 100.0}
    idle = run_closed_loop(CONFIG_DIR / config, **kwargs).numbers()
    hogs = _hogs()
    try:
        loaded = run_closed_loop(CONFIG_DIR / config, **kwargs).numbers()
        other = run_closed_loop(CONFIG_DIR / config, executor='single', **kwargs).numbers() \
            if config == 'hexapod.yaml' else loaded
    finally:
        _stop(hogs)
    assert loaded == idle
    assert other == idle
    assert idle['targets'] == 150 and idle['measurements'] == 300


def test_every_fk_cycle_is_counted_with_its_status():
    # Noise of 2 mm on the measured lengths: about half the cycles fall outside delta.
    report = run_closed_loop(CONFIG_DIR / 'hexapod.yaml', duration=1.0,
                             extra_params={'sim_noise_std': 0.002})
    assert sum(report.fk_status.values()) == report.measurements == 200
    assert report.fk_status.get('no_solution_in_delta', 0) > 20
    assert report.fk_status['ok'] + report.fk_status.get('ambiguous', 0) == report.estimates
    assert 'forward kinematics' in ' '.join(report.warnings)


def test_rate_limit_and_refused_targets_are_reported_exactly():
    config = CONFIG_DIR / 'hexapod.yaml'
    mechanism = mechanism_from_file(config)
    report = run_closed_loop(config, duration=1.5, motion_scale=5.0)
    js = np.asarray(report.series['joint_states'])
    n = len(mechanism.actuator_names)
    speeds = np.abs(js[:, 1 + n:])
    at_limit = (speeds >= 0.25 * (1 - 1e-9)).sum(axis=0)        # sim_max_rate 0.25 m/s
    assert at_limit.sum() > 0 and speeds.max() <= 0.25 * (1 + 1e-9)
    expected = ', '.join(f'{name} {k}' for name, k in
                         zip(mechanism.actuator_names, at_limit.tolist()) if k)
    assert report.limits_hit['rate limit'].startswith(expected + ' of ')
    unreachable = sum(bool(mechanism.ik(*p[1:4], *p[4:8]).violations)
                      for p in report.series['targets'])
    assert unreachable > 0
    assert report.limits_hit['ik_node'].startswith(f'{unreachable} target(s) refused')


#: A number as the demo prints it (not the digit of a name such as leg_1 or x1200).
NUMBER = re.compile(r'(?<![\w.])-?\d+(?:\.\d+)?')


def _readme_block():
    text = (ROOT / 'README.md').read_text()
    start = text.index('```\nstewart_demo: ') + 4
    return text[start:text.index('```', start)].splitlines()


def test_the_readme_shows_what_the_demo_prints(capfd):
    assert demo.main(['--no-plots']) == 0
    sys.stdout.flush()
    printed = capfd.readouterr().out.splitlines()
    for line in _readme_block():
        if line.strip() == '...' or 'plots written' in line:
            continue
        skeleton = NUMBER.sub('#', line)
        matches = [p for p in printed if NUMBER.sub('#', p) == skeleton]
        assert matches, f'README line not printed: {line!r}\n' + '\n'.join(printed)
        for want, got in zip(NUMBER.findall(line), NUMBER.findall(matches[0])):
            digits = len(want.split('.')[1]) if '.' in want else 0
            assert abs(float(want) - float(got)) <= 1.5 * 10 ** -digits, (line, matches[0])


@pytest.mark.parametrize('config', CONFIGS)
def test_move_mode_streams_smooth_moves_within_the_leg_limits(config):
    """The demo's default: targets far apart, each a move streamed at 1 kHz by ik_node."""
    report = run_closed_loop(CONFIG_DIR / config, duration=3.0, mode='move')
    c = report.commands
    assert report.mode == 'move' and report.targets == 2
    assert c.moves == 2 and c.refused == 0 and report.limits_hit == {}
    # the commanded legs keep the move limits, and the limits are what shaped the moves
    assert 0.5 * c.speed_limit < c.peak_speed <= c.speed_limit * (1 + 1e-6)
    assert c.peak_acceleration <= c.acceleration_limit * (1 + 1e-6)
    assert c.slowed and all(0.0 < s < 1.0 for s, _ in c.slowed)
    rows = np.asarray(report.series['commands'])
    n = len(report.actuator_names)
    assert len(rows) > 1000 and np.all(rows[-1, 1 + n:] == 0.0)     # the last move ended
    assert set(report.fk_status) == {'ok'}
    assert report.position_error_rms < POSITION_RMS and report.angle_error_rms < ANGLE_RMS
    assert report.peak_force > 0.0
