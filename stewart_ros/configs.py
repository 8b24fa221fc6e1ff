# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Where the shipped params files are: the source tree, or the installed share folder."""

from pathlib import Path
import sys

#: The params file of the demo and of most benchmarks.
DEFAULT_CONFIG = 'hexapod.yaml'


def config_path(name: str = DEFAULT_CONFIG) -> Path:
    """
    Return the path of a shipped params file (``config/<name>``).

    :raises FileNotFoundError: when neither the source tree nor an install has it.
    """
    here = Path(__file__).resolve().parent
    for candidate in (here.parent / 'config' / name,
                      Path(sys.prefix) / 'share' / 'stewart_ros' / 'config' / name):
        if candidate.exists():
            return candidate
    raise FileNotFoundError(f'{name} not found; pass --config')


def default_config() -> Path:
    """Return the shipped hexapod config."""
    return config_path(DEFAULT_CONFIG)
