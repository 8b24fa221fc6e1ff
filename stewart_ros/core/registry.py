# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The registry of mechanisms: the ``mechanism`` parameter's values and their adapters.

The only module of the core that knows every mechanism: the nodes, the CLI and the
benchmarks build their adapter here and talk to it through
:class:`stewart_ros.core.mechanism.Mechanism`. Adding a mechanism is a folder of its own
under ``stewart_ros/core/`` with an adapter class, and one line in :data:`MECHANISMS`.
"""

from stewart_ros.core.hexapod.mechanism import StewartMechanism
from stewart_ros.core.params import build_from_file, ConfigError
from stewart_ros.core.prs3.mechanism import Prs3Mechanism

#: The ``mechanism`` parameter's values and the adapter class of each, the default first.
MECHANISMS = {StewartMechanism.name: StewartMechanism, Prs3Mechanism.name: Prs3Mechanism}

#: The mechanism of a parameter set that does not name one.
DEFAULT_MECHANISM = StewartMechanism.name

#: Every dynamics model name of every mechanism (``stewart dynamics --model`` choices).
DYNAMICS_MODEL_NAMES = tuple(dict.fromkeys(name for m in MECHANISMS.values()
                                           for name in m.dynamics_models))


def mechanism_class(name: str):
    """
    Return the adapter class of a ``mechanism`` value.

    :raises ConfigError: for an unknown mechanism.
    """
    try:
        return MECHANISMS[name]
    except (KeyError, TypeError):
        reason = f'unknown mechanism {name!r} (expected one of {", ".join(MECHANISMS)})'
        raise ConfigError(f'mechanism: {reason}', parameter='mechanism', reason=reason) \
            from None


def parameter_specs(mechanism: str) -> tuple:
    """Return the parameter specs that describe a mechanism of the given type."""
    return mechanism_class(mechanism).parameters


def mechanism_from_parameters(params: dict):
    """
    Build the adapter of the mechanism a flat parameter dict describes.

    :raises ConfigError: for an unknown ``mechanism``.
    :raises GeometryError: naming a missing or invalid parameter.
    """
    return mechanism_class(params.get('mechanism', DEFAULT_MECHANISM)).from_parameters(params)


def mechanism_from_file(path):
    """
    Load, type-check and validate the mechanism of a params file.

    :raises ConfigError: with the file name and every problem found.
    """
    return build_from_file(
        path, lambda params: parameter_specs(params.get('mechanism', DEFAULT_MECHANISM)),
        mechanism_from_parameters)
