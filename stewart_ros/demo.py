# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart_demo``: the closed loop in one process, a summary, and plots.

Targets -> ``ik_node`` -> ``sim_node`` (simulated actuators) -> ``fk_node`` -> estimated
pose, with ``dynamics_node`` computing the feed-forward forces and ``marker_node`` drawing
the mechanism, on simulated time in lock-step (the same numbers on every run, on an idle or
a loaded machine); see :mod:`stewart_ros.closed_loop`. By default (``--mode move``) a few
targets far apart, each a smooth move that ``ik_node`` streams at 1 kHz within the leg
speed and acceleration limits; ``--mode servo``: a continuous motion sampled at ``--rate``,
each target commanded at once. Prints the tracking error, the status of every FK cycle,
actuator ranges against their strokes, peak rates and forces (move mode: the commanded
peaks against the limits of the moves), and the limits hit (targets refused, actuators at
their rate limit or at a hard stop, forces over the limit); writes PNG plots to ``--out``.
"""

import argparse
import math
import os
from pathlib import Path
import sys

from stewart_ros.cli.common import quiet_on_a_closed_pipe
from stewart_ros.closed_loop import run_closed_loop
from stewart_ros.configs import default_config
from stewart_ros.core.params import ConfigError
from stewart_ros.lockstep import LockstepStopped
from stewart_ros.nodes.main import domain_id_problem
from stewart_ros.plots import plot_report


def print_report(report, config, out=None) -> None:
    """Print the compact summary of a run (to ``out``, default the current sys.stdout)."""
    out = sys.stdout if out is None else out

    def mm(x):
        return f'{x * 1e3:.3f} mm' if math.isfinite(x) else 'n/a'

    def deg(x):
        return f'{math.degrees(x):.3f} deg' if math.isfinite(x) else 'n/a'

    print(f'stewart_demo: {Path(config).name} ({report.mechanism}), {report.duration:g} s '
          f'simulated, {report.targets} targets, {report.estimates} estimated poses', file=out)
    print(f'  tracking error (after settling): position RMS {mm(report.position_error_rms)}, '
          f'max {mm(report.position_error_max)}; angle RMS {deg(report.angle_error_rms)}, '
          f'max {deg(report.angle_error_max)}', file=out)
    statuses = ', '.join(f'{k} x{v}' for k, v in sorted(report.fk_status.items())) or 'none'
    print(f'  FK cycles: {report.measurements} measurements, {statuses}', file=out)
    for name, (lo, hi), (smin, smax) in zip(report.actuator_names, report.actuator_range,
                                            report.actuator_limits):
        print(f'  {name}: {lo * 1e3:9.2f} .. {hi * 1e3:9.2f} mm   stroke [{smin * 1e3:.1f}, '
              f'{smax * 1e3:.1f}] mm', file=out)
    print(f'  peak actuator speed {report.peak_rate * 1e3:.1f} mm/s, peak feed-forward force '
          f'{report.peak_force:.2f} N', file=out)
    c = report.commands
    if c is not None:
        slowed = ', '.join(f'{scale:.2f} by {limiting}' for scale, limiting in c.slowed)
        print(f'  moves: {c.moves} started, {c.refused} refused, {len(c.slowed)} slowed down'
              + (f' ({slowed})' if slowed else ''), file=out)
        print(f'  commanded legs: peak speed {c.peak_speed * 1e3:.1f} mm/s (limit '
              f'{c.speed_limit * 1e3:.1f}), peak acceleration {c.peak_acceleration * 1e3:.0f} '
              f'mm/s^2 (limit {c.acceleration_limit * 1e3:.0f})', file=out)
    for name, message in sorted(report.limits_hit.items()):
        print(f'  limit hit: {name}: {message}', file=out)
    if not report.limits_hit:
        print('  limits hit: none', file=out)
    for name, message in sorted(report.warnings.items()):
        print(f'  warning: {name}: {message}', file=out)


#: Admissible ranges of the numeric options: simulated s, Hz, motion amplitude factor.
OPTION_RANGES = {'duration': (0.0, 3600.0), 'rate': (1.0, 1000.0), 'scale': (0.0, 10.0)}


def _options_problem(args) -> str | None:
    """Say which option is out of its range (NaN included), or that --out cannot be made."""
    for name, (low, high) in OPTION_RANGES.items():
        value = getattr(args, name)
        if not low < value <= high:
            return f'--{name}: {value:g} is not in ({low:g}, {high:g}]'
    if not args.no_plots:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            return f'--out {args.out}: cannot make the folder: {err.strerror or err}'
        if not os.access(args.out, os.W_OK):
            return f'--out {args.out}: the folder is not writable'
    return None


def main(argv=None) -> int:
    """Entry point of ``stewart_demo`` (a closed output pipe ends it quietly, status 141)."""
    return quiet_on_a_closed_pipe(lambda: _run(argv), 'stewart_demo')


def _run(argv) -> int:
    parser = argparse.ArgumentParser(prog='stewart_demo', description=__doc__.split('\n\n')[0])
    parser.add_argument('--config', type=Path,
                        help='params file (default: the shipped hexapod.yaml)')
    parser.add_argument('--duration', type=float, default=6.0,
                        help='simulated seconds (default 6)')
    parser.add_argument('--mode', choices=('move', 'servo'), default='move',
                        help='move: a few targets far apart, streamed as smooth moves '
                        '(default); servo: a continuous motion, each target at once')
    parser.add_argument('--rate', type=float, default=100.0,
                        help='target rate of servo mode, Hz')
    parser.add_argument('--scale', type=float, default=1.0, help='motion amplitude factor')
    parser.add_argument('--out', type=Path, default=Path('demo_output'),
                        help='folder for the plots (default ./demo_output)')
    parser.add_argument('--no-plots', action='store_true', help='skip the plots')
    parser.add_argument('--executor', choices=('events', 'single'), default='events')
    args = parser.parse_args(argv)
    problem = domain_id_problem(os.environ.get('ROS_DOMAIN_ID')) or _options_problem(args)
    if problem:
        parser.error(problem)
    config = args.config or default_config()
    try:
        report = run_closed_loop(config, duration=args.duration, rate=args.rate,
                                 motion_scale=args.scale, executor=args.executor,
                                 handle_signals=True, mode=args.mode)
    except ConfigError as err:
        print(f'stewart_demo: {err}', file=sys.stderr)
        return 2
    except LockstepStopped:
        print('stewart_demo: stopped', file=sys.stderr)
        return 130
    print_report(report, config)
    if not args.no_plots:
        paths = plot_report(report, args.out)
        print(f'  plots written to {args.out}/: ' + ', '.join(Path(p).name for p in paths))
    return 0 if report.estimates else 1


if __name__ == '__main__':
    sys.exit(main())
