# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart check-config``: validate a params file and explain what is wrong."""

from stewart_ros.cli.common import fail
from stewart_ros.core.config import (check_types, ConfigError, load_params_file,
                                     unknown_parameters)
from stewart_ros.core.mechanism import mechanism_from_file, STEWART
from stewart_ros.nodes.specs import all_parameter_specs


def register(subparsers) -> None:
    """Add the ``check-config`` subcommand."""
    p = subparsers.add_parser('check-config', help='validate a params file')
    p.add_argument('file', help='params file (YAML)')
    p.set_defaults(func=run)


def describe(mechanism) -> str:
    """Summarise a mechanism in a few words."""
    if mechanism.name != STEWART:
        return f'{mechanism.name} mechanism, actuators ' + ', '.join(mechanism.actuator_names)
    g = mechanism.geometry
    if not g.is_6_3:
        return 'general 6-6 geometry'
    return '6-3 class, legs meeting at ' + ', '.join(
        f'{g.leg_names[i]}/{g.leg_names[j]}' for i, j in g.pairs)


def run(args) -> int:
    """Print what is wrong (exit 2) or a one-line summary (exit 0)."""
    try:
        params = load_params_file(args.file)
        specs = all_parameter_specs(params.get('mechanism', STEWART))
    except ConfigError as err:
        return fail(str(err))
    problems = check_types(params, specs)
    for w in unknown_parameters(params, specs):
        print(f'warning: {w}')
    mechanism = None
    if not problems:
        try:
            mechanism = mechanism_from_file(args.file)
        except ConfigError as err:
            problems.append(str(err).split(': ', 1)[1])
    if problems:
        for p in problems:
            print(f'error: {p}')
        return 2
    print(f'{args.file}: OK ({describe(mechanism)}; {len(params)} parameters)')
    return 0
