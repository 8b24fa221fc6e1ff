# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Where the shipped params files are: the source tree, or an installed share folder."""

from pathlib import Path
import sys

#: The params file of the demo and of most benchmarks.
DEFAULT_CONFIG = 'hexapod.yaml'


def config_path(name: str = DEFAULT_CONFIG) -> Path:
    """
    Return the path of a shipped params file (``config/<name>``).

    :raises FileNotFoundError: when neither the source tree nor an install has it.
    """
    for folder in _config_folders():
        candidate = folder / name
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'{name} not found; pass --config')


def _config_folders():
    """
    Yield the folders that may hold the shipped params files, nearest first.

    The source tree (``<repo>/config``); an install prefix of the package, which is
    ``<prefix>/lib/pythonX.Y/site-packages/stewart_ros`` for a colcon or pip install into a
    prefix other than the interpreter's (``<prefix>/share/stewart_ros/config``); and the
    interpreter's own prefix (a pip install into the virtual environment).
    """
    here = Path(__file__).resolve().parent
    yield here.parent / 'config'
    for prefix in here.parents[1:4]:
        yield prefix / 'share' / 'stewart_ros' / 'config'
    yield Path(sys.prefix) / 'share' / 'stewart_ros' / 'config'


def default_config() -> Path:
    """Return the shipped hexapod config."""
    return config_path(DEFAULT_CONFIG)
