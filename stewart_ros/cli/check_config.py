# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart check-config``: validate a params file exactly as the nodes do, every problem at once.

The file is read as the nodes' ROS client library reads it
(:mod:`stewart_ros.core.params_file`), then each node's view of it (the ``/**`` section,
and each node section over it) goes through the gate every node runs at start-up
(:func:`stewart_ros.nodes.gate.check_parameters`). Exit codes: 0 valid, 2 invalid (the
file, or a node's view of it, would stop a node).
"""

from stewart_ros.cli.common import fail
from stewart_ros.core.params import ConfigError
from stewart_ros.core.params_file import ALL_NODES, ParamsFileError, read_params_file
from stewart_ros.nodes.gate import check_parameters, UNKNOWN_HINT


def register(subparsers) -> None:
    """Add the ``check-config`` subcommand."""
    p = subparsers.add_parser('check-config', help='validate a params file as the nodes do')
    p.add_argument('file', help='params file (YAML)')
    p.set_defaults(func=run)


def views(parsed) -> list:
    """
    Return ``(section, parameters)`` as each node sees the file.

    ``/**`` alone (what a node without a section of its own gets), then each node section
    merged over it.
    """
    base = parsed.sections.get(ALL_NODES)
    out = [(ALL_NODES, base)] if base is not None else []
    for name, section in parsed.sections.items():
        if name != ALL_NODES:
            out.append((name, dict(base or {}, **section)))
    return out


def _line(parsed, section: str, problem):
    """Return the line of the parameter a problem concerns, in the section or in ``/**``."""
    name = problem.parameter
    return parsed.lines.get((section, name), parsed.lines.get((ALL_NODES, name)))


def run(args) -> int:
    """Print every problem (exit 2) or a one-line summary (exit 0)."""
    try:
        parsed = read_params_file(args.file)
    except (ParamsFileError, ConfigError) as err:
        return fail(str(err))
    for section, name, first, later in parsed.duplicates:
        print(f'warning: line {later}: {name}: given twice in {section} (first at line '
              f'{first}); the nodes take this last value')
    reported, notes, unknown, results = set(), set(), False, []
    for section, params in views(parsed):
        checked = check_parameters(params)
        results.append(checked)
        where = '' if section == ALL_NODES else f'{section}: '
        for problem in checked.problems:
            if problem in reported:
                continue
            reported.add(problem)
            line = _line(parsed, section, problem)
            print(f'error: {where}{problem}{f" (line {line})" if line else ""}')
        unknown = unknown or bool(checked.unknown)
        notes.update(checked.skipped)
    if reported:
        for skipped in sorted(notes):
            print(f'note: {skipped} were not checked: fix the errors above first')
        if unknown:
            print(f'note: {UNKNOWN_HINT}')
        return 2
    mechanism = results[0].mechanism
    count = len(set().union(*parsed.sections.values()))
    sections = '' if list(parsed.sections) == [ALL_NODES] else \
        '; sections ' + ', '.join(parsed.sections)
    print(f'{args.file}: OK ({mechanism.describe()}; {count} parameters{sections})')
    return 0
