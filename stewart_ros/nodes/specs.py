# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every public parameter of the suite, collected without importing ROS.

Node parameter modules are the modules ``stewart_ros.nodes.*_params``; each has a tuple
``PARAMETERS`` of :class:`stewart_ros.core.params.ParamSpec` (every parameter it may
declare), optionally ``node_parameters(mechanism)`` (those it declares for one mechanism)
and ``check(values, mechanism)`` (what the node refuses beyond the schema).
"""

import importlib
import pkgutil
import sys
import textwrap

from stewart_ros.core.params import ALLOW_UNKNOWN_PARAMETER, MANAGED_PARAMETER
from stewart_ros.core.registry import DEFAULT_MECHANISM, MECHANISMS, parameter_specs
import stewart_ros.nodes as nodes_package

#: Parameters every node declares whatever its mechanism.
SUITE_PARAMETERS = (ALLOW_UNKNOWN_PARAMETER, MANAGED_PARAMETER)


def node_parameter_modules() -> dict:
    """Node name -> its parameter module, for every ``*_params`` module of this package."""
    out = {}
    for info in sorted(pkgutil.iter_modules(nodes_package.__path__), key=lambda m: m.name):
        if info.name.endswith('_params'):
            node = info.name[:-len('_params')] + '_node'
            out[node] = importlib.import_module(f'{nodes_package.__name__}.{info.name}')
    return out


def default_node_name(node_class) -> str:
    """Return the ROS name a node class starts with: its module's name (``ik_node``)."""
    module = node_class.__module__
    if module == '__main__':            # python -m stewart_ros.nodes.ik_node
        spec = getattr(sys.modules['__main__'], '__spec__', None)
        module = spec.name if spec is not None else module
    return module.rsplit('.', 1)[-1]


def node_specs(module, mechanism: str) -> tuple:
    """Return the specs a node module declares for a mechanism (its own, not the geometry)."""
    if hasattr(module, 'node_parameters'):
        return module.node_parameters(mechanism)
    return module.PARAMETERS


def all_parameter_specs(mechanism: str = DEFAULT_MECHANISM) -> tuple:
    """Return the mechanism's specs, then each node's (first occurrence of a name wins)."""
    seen, out = set(), []
    for spec in parameter_specs(mechanism) + tuple(
            s for m in node_parameter_modules().values() for s in m.PARAMETERS):
        if spec.name not in seen:
            seen.add(spec.name)
            out.append(spec)
    return tuple(out)


def suite_specs(mechanism: str) -> tuple:
    """
    Return every spec that some node of the suite declares for a mechanism.

    The suite-wide parameters, the mechanism's, then each node's own for that mechanism
    (first occurrence of a name wins: the 3-PRS's ``gravity`` is a mechanism parameter).
    """
    seen, out = set(), []
    for spec in SUITE_PARAMETERS + parameter_specs(mechanism) + tuple(
            s for m in node_parameter_modules().values() for s in node_specs(m, mechanism)):
        if spec.name not in seen:
            seen.add(spec.name)
            out.append(spec)
    return tuple(out)


def other_mechanism_specs(mechanism: str) -> tuple:
    """Return the specs the suite declares only for the other mechanisms."""
    own = {s.name for s in suite_specs(mechanism)}
    return tuple(s for m in MECHANISMS if m != mechanism for s in suite_specs(m)
                 if s.name not in own)


def _describe(spec) -> str:
    kind = spec.kind + (f'[{spec.size}]' if spec.size else '')
    default = 'required' if spec.default is None else f'default {spec.default!r}'
    return f'{spec.name} ({kind}, {default})'


def usage(node_name: str, summary: str) -> str:
    """
    Return the ``--help`` text of a node: how to start it, its topics, its parameters.

    :param node_name: the node's default ROS name (``ik_node``).
    :param summary: the node module's docstring (topics and behaviour).
    """
    wrap = textwrap.TextWrapper(width=99, initial_indent='    ', subsequent_indent='    ')
    text = textwrap.TextWrapper(width=99)
    lines = [f'usage: {node_name} [-h] [--ros-args [--params-file FILE] [-p NAME:=VALUE ...] '
             '[-r FROM:=TO ...]]', '', textwrap.dedent(summary).strip().replace('``', ''), '']
    lines += text.wrap('Parameters come from a params file: keys under "/**: '
                       f'ros__parameters:" (every node) or "{node_name}: ros__parameters:", '
                       'and from -p NAME:=VALUE. An integer is accepted where a float is '
                       'expected (1 means 1.0). Check a file with: stewart check-config '
                       'FILE. Example:')
    lines += [f'  {node_name} --ros-args --params-file config/hexapod.yaml -p '
              'warn_throttle_period:=2.0', '']
    module = node_parameter_modules().get(node_name)
    groups = [(f'mechanism: {m}', parameter_specs(m)) for m in MECHANISMS]
    groups.append(('every node', SUITE_PARAMETERS))
    if module is not None:
        for m in MECHANISMS:
            own = node_specs(module, m)
            title = f'{node_name} ({m})' if hasattr(module, 'node_parameters') else node_name
            groups.append((title, own))
            if not hasattr(module, 'node_parameters'):
                break
    for title, specs in groups:
        lines.append(f'Parameters, {title}:')
        for spec in specs:
            lines.append('  ' + _describe(spec))
            lines += wrap.wrap(spec.description)
        lines.append('')
    return '\n'.join(lines)
