# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The ``stewart`` command: a thin layer over :mod:`stewart_ros.core`.

Each subcommand lives in a module of this package exposing ``register(subparsers)``,
which adds its parser and sets ``func`` (called with the parsed arguments, returning the
exit code). Results go to stdout as JSON; problems to stderr with exit code 2. A closed
output pipe (``stewart dynamics ... | head``) ends the command quietly with the status of
a process ended by SIGPIPE (141), as Unix tools do; an output that cannot be written
(``> /dev/full``, a closed stdout) is one line on stderr and exit code 2.
"""

import argparse
import importlib
import sys

from stewart_ros.cli.common import CLOSED_PIPE, quiet_on_a_closed_pipe

__all__ = ['CLOSED_PIPE', 'build_parser', 'main']

#: Modules of this package that provide subcommands, in help order.
SUBCOMMAND_MODULES = ('ik', 'fk', 'dynamics', 'reach', 'workspace', 'sample_trajectory',
                      'check_config', 'params')


def build_parser() -> argparse.ArgumentParser:
    """Build the argument parser with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog='stewart', description='Kinematics and dynamics of parallel manipulators.')
    subparsers = parser.add_subparsers(dest='command', required=True)
    for name in SUBCOMMAND_MODULES:
        importlib.import_module(f'{__name__}.{name}').register(subparsers)
    return parser


def main(argv=None) -> int:
    """Entry point of the ``stewart`` console script."""
    def run():
        args = build_parser().parse_args(argv)
        return args.func(args)
    return quiet_on_a_closed_pipe(run)


if __name__ == '__main__':
    sys.exit(main())
