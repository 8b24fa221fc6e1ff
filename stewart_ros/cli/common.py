# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Helpers shared by the ``stewart`` subcommands."""

import json
import math
import os
import sys

import numpy as np

from stewart_ros.core.motion.frames import FRAME_KINDS, TOOL
from stewart_ros.core.motion.params import (motion_config_from_file_values,
                                            MOTION_PARAMETER_NAMES, MotionParameterError)
from stewart_ros.core.motion.targets import platform_target, TargetError
from stewart_ros.core.params import ConfigError, LENGTH_BOUND, load_params_file
from stewart_ros.core.pose import PoseError, validate_pose
from stewart_ros.core.trajectory_csv import write_csv, write_rows
from stewart_ros.nodes.gate import check_parameters, UNKNOWN_HINT


#: Exit status after the reader of the output went away (128 + SIGPIPE).
CLOSED_PIPE = 141


class OutputError(Exception):
    """stdout cannot take the output (a full disk, a closed descriptor): the reason."""


class _GuardedStdout:
    """
    stdout as the commands write to it, each failure of a write made an :class:`OutputError`.

    ``argparse`` swallows an ``OSError`` of its ``--help`` output, and a stdout closed when
    the process started is None (``print`` then writes nothing, ``csv.writer`` fails):
    here both are one reason that the commands report. A closed pipe stays a
    ``BrokenPipeError`` (the reader went away: not a failure of the command).
    """

    def __init__(self, stream):
        self._stream = stream

    def _call(self, method, *args):
        if self._stream is None:
            raise OutputError('stdout is closed')
        try:
            return getattr(self._stream, method)(*args)
        except BrokenPipeError:
            raise
        except (OSError, ValueError) as err:     # ValueError: a stream closed meanwhile
            raise OutputError(getattr(err, 'strerror', None) or str(err)) from None

    def write(self, text):
        return self._call('write', text)

    def flush(self):
        return self._call('flush')

    def __getattr__(self, name):
        return getattr(self._stream, name)


def _output_to_nowhere() -> None:
    """Send what is still buffered for stdout nowhere: it would fail again at exit."""
    os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
    sys.stdout = open(os.devnull, 'w')


def quiet_on_a_closed_pipe(run, program: str = 'stewart') -> int:
    """
    Call ``run()`` (it returns an exit code) and flush stdout; a failed output is one line.

    When the reader of the output goes away (``... | head``), a command exits with the status
    of a process ended by SIGPIPE (:data:`CLOSED_PIPE`), as Unix tools do, not a traceback.
    When stdout cannot take the output (``> /dev/full``, a closed descriptor), it says so in
    one line on stderr under ``program`` and exits 2. ``run()`` may end in ``SystemExit``
    (argparse's ``--help`` and usage errors): it goes on after the flush. A closed
    stderr is sent to the null device, so that no problem lands on stdout.
    """
    if sys.stderr is None:
        sys.stderr = open(os.devnull, 'w')
    sys.stdout = _GuardedStdout(sys.stdout)
    try:
        try:
            code = run()
        except SystemExit:
            sys.stdout.flush()
            raise
        sys.stdout.flush()
    except BrokenPipeError:
        _output_to_nowhere()
        return CLOSED_PIPE
    except OutputError as err:
        print(f'{program}: cannot write the output: {err}', file=sys.stderr)
        _output_to_nowhere()
        return 2
    finally:
        if isinstance(sys.stdout, _GuardedStdout):
            sys.stdout = sys.stdout._stream
    return code


def write_table(path, header, rows):
    """
    Write a CSV table to ``path`` (None: stdout), or print why not.

    :returns: None when written, the exit code 2 when the file cannot be written.
    """
    if path is None:
        write_rows(sys.stdout, header, rows)
        return None
    try:
        write_csv(path, header, rows)
    except OSError as err:
        return fail(f'--out {path}: cannot write: {err.strerror or err}')
    return None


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
    return _gate(path, params, node)


def _gate(path, params: dict, node: str):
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


#: The pose flags of the frames, and the motion parameter each one replaces.
FRAME_POSE_OPTIONS = (('work_frame_pose', '--work-frame-pose'),
                      ('tool_frame_pose', '--tool-frame-pose'))
POSE_METAVAR = ('X', 'Y', 'Z', 'QX', 'QY', 'QZ', 'QW')


def add_frame_options(parser, *, targets: bool = False) -> None:
    """
    Add ``--work-frame-pose`` and ``--tool-frame-pose`` (and, for targets, ``--frame``).

    :param targets: the command takes a pose: add ``--frame`` and ``--from-pose``.
    """
    if targets:
        parser.add_argument('--frame', choices=FRAME_KINDS, default='base',
                            help='frame of --pose: base (the platform pose in the base frame, '
                            'the default), work (the tool pose in the work frame) or tool '
                            '(the new tool frame in the tool frame at --from-pose: a move '
                            'relative to the tool, about the pivot)')
        parser.add_argument('--from-pose', nargs=7, type=float, metavar=POSE_METAVAR,
                            help='platform pose in the base frame that a --frame tool target '
                            'is relative to (default: the home pose)')
    parser.add_argument('--work-frame-pose', nargs=7, type=float, metavar=POSE_METAVAR,
                        help='pose of the work frame in the base frame (default: '
                        'work_frame_pose of the params file, else identity)')
    parser.add_argument('--tool-frame-pose', nargs=7, type=float, metavar=POSE_METAVAR,
                        help='pose of the tool frame in the platform frame (default: '
                        'tool_frame_pose of the params file, else identity)')


def load_motion(args):
    """
    Return ``(mechanism, motion config)`` of ``--config`` and the frame options.

    The motion parameters of the file (frames, Cartesian soft limits, ...:
    :data:`~stewart_ros.core.motion.params.MOTION_PARAMETERS`) are read as ``ik_node``
    reads them, after the whole file has passed its start-up gate. ``--work-frame-pose`` and
    ``--tool-frame-pose`` replace the file's frames. Prints why not and returns None when
    anything is invalid.
    """
    try:
        params = load_params_file(args.config)
    except ConfigError as err:
        fail(str(err))
        return None
    checked = _gate(args.config, params, 'ik_node')
    if checked is None:
        return None
    values = {k: v for k, v in params.items() if k in MOTION_PARAMETER_NAMES}
    for name, flag in FRAME_POSE_OPTIONS:
        given = getattr(args, name, None)
        if given is not None:
            pose = pose_or_fail(given, flag)
            if pose is None:
                return None
            values[name] = np.r_[pose[0], pose[1]].tolist()
    mechanism = checked.mechanism
    try:
        motion = motion_config_from_file_values(values, len(mechanism.actuator_names))
    except MotionParameterError as err:
        fail(f'{args.config}: {err}')
        return None
    return mechanism, motion


def reference_or_fail(args):
    """
    Return the ``--from-pose`` of a tool target (None: home), or False after saying why.

    ``--from-pose`` is refused with another ``--frame``: it would be silently ignored.
    """
    if args.from_pose is None:
        return None
    if args.frame != TOOL:
        fail(f'--from-pose: only a --frame tool target is relative to a pose (--frame is '
             f'{args.frame})')
        return False
    pose = pose_or_fail(args.from_pose, '--from-pose')
    return False if pose is None else pose


def target_or_fail(args, mechanism, motion, twist=None):
    """
    Return the :class:`~stewart_ros.core.motion.targets.PlatformTarget` of ``--pose``.

    :returns: the target; 2 after printing why the input is invalid; 1 after printing why
        the mechanism cannot take it (a 3-PRS tool axis it cannot point).
    """
    pose = pose_or_fail(args.pose, '--pose')
    reference = reference_or_fail(args)
    if pose is None or reference is False:
        return 2
    try:
        return platform_target(mechanism, motion, args.frame, *pose, reference=reference,
                               twist=twist)
    except TargetError as err:
        print(f'stewart: --pose (--frame {args.frame}): {err}', file=sys.stderr)
        return 1
    except ValueError as err:
        return fail(f'{args.config}: {err}')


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
