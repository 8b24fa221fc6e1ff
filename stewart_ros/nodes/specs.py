# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every public parameter of the suite, collected without importing ROS.

Node parameter modules are the modules ``stewart_ros.nodes.*_params``; each has a tuple
``PARAMETERS`` of :class:`stewart_ros.core.config.ParamSpec`.
"""

import importlib
import pkgutil

from stewart_ros.core.mechanism import parameter_specs, STEWART


def node_parameter_modules() -> dict:
    """Node name -> its parameter module, for every ``*_params`` module of this package."""
    import stewart_ros.nodes as package
    out = {}
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda m: m.name):
        if info.name.endswith('_params'):
            node = info.name[:-len('_params')] + '_node'
            out[node] = importlib.import_module(f'{package.__name__}.{info.name}')
    return out


def all_parameter_specs(mechanism: str = STEWART) -> tuple:
    """Return the mechanism's specs, then each node's (first occurrence of a name wins)."""
    seen, out = set(), []
    for spec in parameter_specs(mechanism) + tuple(
            s for m in node_parameter_modules().values() for s in m.PARAMETERS):
        if spec.name not in seen:
            seen.add(spec.name)
            out.append(spec)
    return tuple(out)
