# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart check-config``: validate a params file and explain what is wrong."""

from stewart_ros.cli.common import fail
from stewart_ros.core.config import (check_types, ConfigError, geometry_from_file,
                                     GEOMETRY_PARAMETERS, load_params_file,
                                     unknown_parameters)


def known_parameters():
    """Return every public parameter spec of the suite (geometry and node parameters)."""
    from stewart_ros.nodes.specs import all_parameter_specs
    return all_parameter_specs()


def register(subparsers) -> None:
    """Add the ``check-config`` subcommand."""
    p = subparsers.add_parser('check-config', help='validate a params file')
    p.add_argument('file', help='params file (YAML)')
    p.set_defaults(func=run)


def run(args) -> int:
    """Print what is wrong (exit 2) or a one-line summary (exit 0)."""
    try:
        params = load_params_file(args.file)
    except ConfigError as err:
        return fail(str(err))
    specs = known_parameters()
    problems = check_types(params, specs)
    warnings = unknown_parameters(params, specs)
    if not problems:
        try:
            geometry = geometry_from_file(args.file)
        except ConfigError as err:
            problems.append(str(err).split(': ', 1)[1])
    for w in warnings:
        print(f'warning: {w}')
    if problems:
        for p in problems:
            print(f'error: {p}')
        return 2
    kind = '6-3 class, legs meeting at ' + ', '.join(
        f'{geometry.leg_names[i]}/{geometry.leg_names[j]}' for i, j in geometry.pairs
    ) if geometry.is_6_3 else 'general 6-6 geometry'
    print(f'{args.file}: OK ({kind}; {len(params)} parameters, '
          f'{len(GEOMETRY_PARAMETERS)} geometry parameters known)')
    return 0
