# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Helpers shared by the ``stewart`` subcommands."""

import json
import math
import sys

from stewart_ros.core.config import ConfigError
from stewart_ros.core.mechanism import mechanism_from_file
from stewart_ros.core.pose import PoseError, validate_pose


def fail(message: str) -> int:
    """Print ``message`` to stderr and return the exit code for invalid input (2)."""
    print(f'stewart: {message}', file=sys.stderr)
    return 2


def load_mechanism(path):
    """Load the validated mechanism of a params file, or print why not and return None."""
    try:
        return mechanism_from_file(path)
    except ConfigError as err:
        fail(str(err))
        return None


def pose_or_fail(values, flag: str):
    """Return ``(position, unit quaternion)`` of 7 values, or print why not and return None."""
    try:
        return validate_pose(values[:3], values[3:])
    except PoseError as err:
        fail(f'{flag}: {err}')
        return None


def mechanism_and_pose(args):
    """
    Return ``(mechanism, position, quaternion)`` of ``--config`` and ``--pose``.

    Prints why not and returns None when either is invalid.
    """
    mechanism = load_mechanism(args.config)
    if mechanism is None:
        return None
    pose = pose_or_fail(args.pose, '--pose')
    if pose is None:
        return None
    return (mechanism,) + tuple(pose)


def _clean(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ('inf' if value > 0 else '-inf')
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    return value


def print_json(data) -> None:
    """Print ``data`` as indented JSON (non-finite floats as strings / null)."""
    print(json.dumps(_clean(data), indent=2))
