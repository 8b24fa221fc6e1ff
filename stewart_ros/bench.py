# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart_bench``: benchmarks printing figures next to baselines measured in the same run.

Each figure stands beside a baseline measured in the same process minutes apart (a naive
implementation or a bare relay node), so the ratio column is meaningful on a shared,
noisy machine; absolute figures depend on the machine, printed in the header.
"""

import argparse
import importlib
import os
import platform
import sys

import numpy as np

from stewart_ros.benchmarks.timing import format_table
from stewart_ros.cli.common import quiet_on_a_closed_pipe
from stewart_ros.configs import config_path
from stewart_ros.nodes.main import domain_id_problem

#: Benchmark modules of stewart_ros.benchmarks and the config each one runs on.
SUITES = {
    'ik': 'hexapod.yaml',
    'fk': None,
    'dynamics': None,
    'prs3': None,
    'motion': 'hexapod.yaml',
    'nodes': 'hexapod.yaml',
    'soak': 'hexapod.yaml',
    'move_soak': 'hexapod.yaml',
    'rate': 'hexapod.yaml',
}


def machine() -> str:
    """Describe the machine the figures come from."""
    return (f'{platform.processor() or platform.machine()}, {os.cpu_count()} cores, '
            f'Python {platform.python_version()}, numpy {np.__version__}')


def main(argv=None) -> int:
    """Entry point of ``stewart_bench`` (a closed output pipe ends it quietly, status 141)."""
    return quiet_on_a_closed_pipe(lambda: _run(argv), 'stewart_bench')


def _run(argv) -> int:
    parser = argparse.ArgumentParser(prog='stewart_bench', description=__doc__.split('\n')[1])
    parser.add_argument('suites', nargs='*', metavar='SUITE',
                        help=f'which benchmarks: {", ".join(SUITES)} (default: all)')
    parser.add_argument('--quick', action='store_true', help='fewer repetitions')
    args = parser.parse_args(argv)
    unknown = sorted(set(args.suites) - set(SUITES))
    if unknown:
        parser.error(f'unknown suite(s): {", ".join(unknown)}')
    problem = domain_id_problem(os.environ.get('ROS_DOMAIN_ID'))
    if problem:                 # most suites time nodes too (and Fast DDS would end the run)
        parser.error(problem)
    os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
    print(f'stewart_bench on {machine()}')
    rows = []
    for name in args.suites or list(SUITES):
        try:
            module = importlib.import_module(f'stewart_ros.benchmarks.{name}')
        except ModuleNotFoundError:
            print(f'{name}: not available', file=sys.stderr)
            continue
        config = SUITES[name]
        result = module.run(config_path(config), args.quick) if config else module.run(
            quick=args.quick)
        rows.extend(result)
        print(format_table(result), flush=True)
        print()
    missed = [r.name for r in rows if r.meets_target is False]
    if missed:
        print('targets missed: ' + ', '.join(missed))
    return 0


if __name__ == '__main__':
    sys.exit(main())
