# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart sample-trajectory``: the demo motion about the home pose, as a trajectory file.

Writes ``t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz`` (the format that
``stewart dynamics`` and ``stewart check-trajectory`` read; base frame, SI units) for
:func:`~stewart_ros.sim.motion.demo_trajectory`: the gentle 6-DOF sine motion of
``scripts/demo`` about the params file's home pose (for a 3-PRS its height
and tilts, with the parasitic x, y and yaw they force), with exact twists and
accelerations, at ``--rate`` samples per second from t = 0 for ``--duration`` seconds.
``--scale`` multiplies every amplitude (1: about 2 cm and 3 degrees). Nothing here checks
the limits: ``stewart check-trajectory`` says whether the motion is reachable.
Exit codes: 0 written, 2 bad input or the output cannot be written.
"""

import math

import numpy as np

from stewart_ros.cli.common import fail, load_mechanism, write_table
from stewart_ros.core.trajectory_csv import ACCELERATION, POSE, TWIST
from stewart_ros.sim.motion import demo_trajectory

#: Most samples written (about 80 MB of CSV): a longer motion is refused, not written.
MAX_SAMPLES = 200_000
#: Bounds of the options: duration (s), rate (Hz), scale.
DURATION_BOUND, RATE_BOUND, SCALE_BOUND = 3600.0, 10_000.0, 10.0


def register(subparsers) -> None:
    """Add the ``sample-trajectory`` subcommand."""
    p = subparsers.add_parser('sample-trajectory',
                              help='the demo motion about the home pose as a trajectory CSV')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--duration', type=float, default=2.0, metavar='S',
                   help=f'length of the motion, s (default 2; at most {DURATION_BOUND:g})')
    p.add_argument('--rate', type=float, default=100.0, metavar='HZ',
                   help=f'samples per second (default 100; at most {RATE_BOUND:g}; at most '
                   f'{MAX_SAMPLES} samples in all)')
    p.add_argument('--scale', type=float, default=1.0, metavar='K',
                   help=f'multiplies every amplitude (default 1; 0 to {SCALE_BOUND:g})')
    p.add_argument('--out', help='output CSV file (default: stdout)')
    p.set_defaults(func=run)


def _sample_count(args) -> int:
    """Count the samples from t = 0 to the duration (included) at the rate."""
    return math.floor(args.duration * args.rate + 1e-9) + 1


def _options_problem(args) -> str:
    """Say what is wrong with the numeric options, or return ''."""
    for flag, value, low, high, closed in (
            ('--duration', args.duration, 0.0, DURATION_BOUND, False),
            ('--rate', args.rate, 0.0, RATE_BOUND, False),
            ('--scale', args.scale, 0.0, SCALE_BOUND, True)):
        inside = (low <= value if closed else low < value) and value <= high
        if not inside:                      # NaN is never inside
            bracket = '[' if closed else '('
            return f'{flag}: {value!r} is not in {bracket}{low:g}, {high:g}]'
    count = _sample_count(args)
    if count > MAX_SAMPLES:
        return (f'--duration {args.duration:g} s at --rate {args.rate:g} Hz is {count} '
                f'samples, more than {MAX_SAMPLES}')
    return ''


def run(args) -> int:
    """Write the trajectory; see the module docstring for the exit codes."""
    problem = _options_problem(args)
    if problem:
        return fail(problem)
    mechanism = load_mechanism(args.config)
    if mechanism is None:
        return 2
    times = np.arange(_sample_count(args)) / args.rate
    positions, quaternions, twists, accelerations = demo_trajectory(mechanism, times,
                                                                    scale=args.scale)
    rows = np.c_[times, positions, quaternions, twists, accelerations]
    return write_table(args.out, list(POSE + TWIST + ACCELERATION), rows) or 0
