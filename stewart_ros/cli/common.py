# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Helpers shared by the ``stewart`` subcommands."""

import json
import math
import os
import sys

import numpy as np

from stewart_ros.core.params import ConfigError, LENGTH_BOUND, load_params_file
from stewart_ros.core.pose import PoseError, validate_pose
from stewart_ros.nodes.gate import check_parameters, UNKNOWN_HINT


#: Exit status after the reader of the output went away (128 + SIGPIPE).
CLOSED_PIPE = 141


def quiet_on_a_closed_pipe(run) -> int:
    """
    Call ``run()`` (it returns an exit code) and flush stdout; end quietly on a closed pipe.

    When the reader of the output goes away (``... | head``), a command exits with the status
    of a process ended by SIGPIPE (:data:`CLOSED_PIPE`), as Unix tools do, not a traceback.
    """
    try:
        code = run()
        sys.stdout.flush()
    except BrokenPipeError:
        # Whatever is still buffered would fail again at exit: send it nowhere.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return CLOSED_PIPE
    return code


def fail(message: str) -> int:
    """Print ``message`` to stderr and return the exit code for invalid input (2)."""
    print(f'stewart: {message}', file=sys.stderr)
    return 2


def load_checked(path, node: str = 'ik_node'):
    """
    Read a params file and run the start-up gate of a node on it.

    :param node: the node whose checks apply (``ik_node`` for the kinematic commands,
        ``dynamics_node`` for ``stewart dynamics``): what it would refuse is refused here.
    :returns: the :class:`~stewart_ros.nodes.gate.Checked` result, or None after printing
        every problem.
    """
    try:
        params = load_params_file(path)
    except ConfigError as err:
        fail(str(err))
        return None
    checked = check_parameters(params, node)
    if not checked.ok:
        for problem in checked.problems:
            fail(f'{path}: {problem}')
        if checked.unknown:
            fail(f'{path}: {UNKNOWN_HINT}')
        return None
    return checked


def load_mechanism(path, node: str = 'ik_node'):
    """Load the validated mechanism of a params file, or print why not and return None."""
    checked = load_checked(path, node)
    return None if checked is None else checked.mechanism


def pose_or_fail(values, flag: str):
    """
    Return ``(position, unit quaternion)`` of 7 values, or print why not and return None.

    The position must lie within ``LENGTH_BOUND`` (1 km) of the base origin: farther is
    finite but absurd, and would overflow the kinematics.
    """
    try:
        position, quaternion = validate_pose(values[:3], values[3:])
    except PoseError as err:
        fail(f'{flag}: {err}')
        return None
    if np.any(np.abs(position) > LENGTH_BOUND):
        fail(f'{flag}: position {position.tolist()} m is beyond {LENGTH_BOUND:g} m')
        return None
    return position, quaternion


def bounded_or_fail(values, bound: float, flag: str, unit: str) -> bool:
    """Tell whether every value is finite and within ``bound``; else print why not."""
    bad = [v for v in values if not (math.isfinite(v) and abs(v) <= bound)]
    if bad:
        fail(f'{flag}: {bad[0]!r} {unit} is not finite or beyond {bound:g} {unit}')
        return False
    return True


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
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_clean(v) for v in value]
    return value


def print_json(data) -> None:
    """
    Print ``data`` as indented, strict JSON.

    Infinity and NaN have no JSON form: every non-finite number is written as ``null``
    (e.g. ``next_distance`` when there is no other mode), so that strict parsers read the
    output.
    """
    print(json.dumps(_clean(data), indent=2, allow_nan=False))
