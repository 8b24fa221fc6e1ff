# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart params``: every public parameter as Markdown tables (``docs/parameters.md``)."""

import argparse
import math
from pathlib import Path
import re

from stewart_ros.cli.common import fail
from stewart_ros.core.input_files import is_stream
from stewart_ros.core.registry import MECHANISMS
from stewart_ros.nodes.specs import node_parameter_modules, SUITE_PARAMETERS


def register(subparsers) -> None:
    """Add the ``params`` subcommand."""
    p = subparsers.add_parser('params', help='print the parameter reference (Markdown)')
    p.add_argument('--write', type=Path, metavar='FILE',
                   help='instead of printing, rewrite the block between the params markers '
                   'of FILE (docs/parameters.md)')
    # The flag's earlier name, kept so that existing scripts go on working.
    p.add_argument('--readme', type=Path, dest='write', help=argparse.SUPPRESS)
    p.set_defaults(func=run)


def _default(spec) -> str:
    if spec.default is None:
        return 'required'
    if isinstance(spec.default, bool):
        return str(spec.default).lower()
    if isinstance(spec.default, float) and spec.default == math.pi:
        return 'pi'
    d = spec.default
    if isinstance(d, list) and len(d) > 6 and len(d) % 3 == 0 and d == d[:3] * (len(d) // 3):
        return f'{d[:3]} x {len(d) // 3}'.replace("'", '')       # one triple repeated
    return str(d).replace("'", '')


def _number(x: float) -> str:
    """Return a bound as written in the code: ``pi``, else the shortest exact form."""
    if x == math.pi:
        return 'pi'
    short = f'{x:g}'
    if float(short) == x:
        return short
    return str(int(x)) if float(x).is_integer() else repr(float(x))


def table(specs) -> str:
    """Return a Markdown table of parameter specs."""
    lines = ['| name | type | default | description |', '|---|---|---|---|']
    for s in specs:
        kind = s.kind + (f'[{s.size}]' if s.size else '')
        ro = ' Read-only.' if s.read_only else ''
        rng = ''
        if s.low is not None and s.high is not None:
            rng = f' {"Each value in" if s.size or s.kind.endswith("array") else "Range"} ' \
                f'[{_number(s.low)}, {_number(s.high)}].'
        text = (s.description + rng + ro).replace('|', '\\|')
        lines.append(f'| `{s.name}` | {kind} | {_default(s)} | {text} |')
    return '\n'.join(lines)


def reference() -> str:
    """Return each mechanism's parameter table, the suite's, then each node's own."""
    sections = [(f'{m.title} mechanism, `mechanism: {name}` (every node)', m.parameters)
                for name, m in MECHANISMS.items()]
    sections.append(('Every node, either mechanism', SUITE_PARAMETERS))
    sections += [(f'`{node}`', module.PARAMETERS)
                 for node, module in node_parameter_modules().items()]
    return '\n\n'.join(f'#### {title}\n\n{table(specs)}' for title, specs in sections)


#: The block of a Markdown file that :func:`reference` fills, markers included.
BLOCK = re.compile(r'<!-- params:begin -->.*<!-- params:end -->', re.S)


def parameter_block() -> str:
    """Return the block (markers included) that ``stewart params --write FILE`` writes."""
    return f'<!-- params:begin -->\n{reference()}\n<!-- params:end -->'


def run(args) -> int:
    """Print the reference, or write it into a Markdown file (exit 2 when it cannot)."""
    if args.write is None:
        print(reference())
        return 0
    path = args.write
    if is_stream(path):
        return fail(f'--write {path}: not a regular file (the block is rewritten in place)')
    try:
        text = path.read_text(encoding='utf-8')
    except OSError as err:
        return fail(f'--write {path}: cannot read: {err.strerror or err}')
    except UnicodeDecodeError as err:
        return fail(f'--write {path}: not UTF-8 text (byte {err.start})')
    if not BLOCK.search(text):
        return fail(f'--write {path}: no <!-- params:begin --> ... <!-- params:end --> '
                    'block to fill')
    try:
        path.write_text(BLOCK.sub(lambda _: parameter_block(), text), encoding='utf-8')
    except OSError as err:
        return fail(f'--write {path}: cannot write: {err.strerror or err}')
    return 0
