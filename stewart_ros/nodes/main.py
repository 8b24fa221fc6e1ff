# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
A node's ``main()``: init, resilient spin, clean shutdown, and why it could not start.

Every node module ends with ``def main(args=None): exit_with(run(NodeClass, args))``:
``-h``/``--help`` prints its usage, a command line or params file that rcl refuses and a
start-up refusal (:class:`~stewart_ros.nodes.declare.StartupError`) are one FATAL line
under the node's name (exit code 1), SIGINT and SIGTERM stop the spin cleanly (exit code
0), and no exception in a callback ends the node (:mod:`stewart_ros.nodes.spin`).
``-p managed:=true`` (or ``managed: true`` in the params file) starts the node managed.
"""

from contextlib import contextmanager
import os
import re
import signal
import sys
import threading

import rclpy
from rclpy.exceptions import ParameterException
from rclpy.executors import ExternalShutdownException
from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args

from stewart_ros.cli.common import quiet_on_a_closed_pipe
from stewart_ros.core import input_files
from stewart_ros.core.input_files import is_fifo, is_stream, nothing_to_read
from stewart_ros.core.params_file import ParamsFileError, read_params_file
from stewart_ros.nodes.declare import startup_failure, StartupError
from stewart_ros.nodes.lifecycle import managed_class
from stewart_ros.nodes.specs import default_node_name, usage
from stewart_ros.nodes.spin import spin_until_stopped
from stewart_ros.nodes.start_parameters import wants_managed


def wants_help(argv) -> bool:
    """Tell whether the command line asks for usage (``-h``/``--help`` outside --ros-args)."""
    in_ros_args = False
    for arg in list(argv)[1:]:
        if arg == '--ros-args':
            in_ros_args = True
        elif arg == '--':
            in_ros_args = False
        elif not in_ros_args and arg in ('-h', '--help'):
            return True
    return False


def _params_files(argv) -> list:
    files, args = [], list(argv)
    for k, arg in enumerate(args[:-1]):
        if arg == '--params-file':
            files.append(args[k + 1])
    return files


#: What rcl raises for a command line it refuses: unknown arguments inside a
#: ``--ros-args`` section are not an RCLError.
ROS_ARGUMENT_ERRORS = (_rclpy.RCLError, _rclpy.UnknownROSArgsError)


def ros_arguments_problem(err) -> str:
    """Say in one line why rcl refused ROS arguments (without its source locations)."""
    if isinstance(err, _rclpy.UnknownROSArgsError):
        return (f'unknown ROS arguments {err} after --ros-args '
                "(a command's own options go before --ros-args or after a closing --)")
    return re.sub(r', at [^,]*:[0-9]+', '', str(err)).strip()


#: Highest domain id Fast DDS can map to ports (its default port base and gains): above
#: it, Fast DDS ends the process from inside rcl (``exit(1)``) at the first node.
DOMAIN_ID_MAX = 232
_DOMAIN_ID = re.compile(r'[ \t\n\r\f\v]*(0|[1-9][0-9]*|0[xX][0-9a-fA-F]+)')


def domain_id_problem(value) -> str | None:
    """
    Say why rcl or Fast DDS would misread ``ROS_DOMAIN_ID`` (None when it is sound).

    rcl reads it with ``strtoul(value, &end, 0)`` (rcl/src/rcl/domain_id.c): ``-1`` wraps
    to ``SIZE_MAX``, which is rcl's "default domain" and becomes domain 0 without a word;
    ``010`` is octal, domain 8; and a domain above :data:`DOMAIN_ID_MAX` makes Fast DDS
    print a port error and end the process. Unset or empty is the default domain 0.
    """
    if value is None or value == '':
        return None
    match = _DOMAIN_ID.fullmatch(value)
    if match is None:
        hint = ('; rcl would read a negative number as the default domain 0'
                if value.strip().startswith('-') else
                '; rcl would read a leading 0 as octal' if value.strip().isdigit() else '')
        return (f'ROS_DOMAIN_ID={value[:40]!r} is not a domain id (an integer in '
                f'[0, {DOMAIN_ID_MAX}]){hint}')
    number = int(match.group(1), 0)
    if number > DOMAIN_ID_MAX:
        return (f'ROS_DOMAIN_ID={number} is beyond {DOMAIN_ID_MAX}, the highest domain Fast '
                'DDS can map to ports')
    return None


def arguments_problem(argv) -> str | None:
    """
    Say why rcl cannot take a command line (None when it can): an argument not UTF-8 text.

    rcl takes C strings of UTF-8; an argument Python decoded with surrogate escapes (bytes
    that are not UTF-8) makes rclpy raise ``UnicodeEncodeError`` from ``rclpy.init``.
    """
    for k, arg in enumerate(list(argv)[1:], start=1):
        try:
            arg.encode('utf-8')
        except UnicodeEncodeError:
            shown = arg.encode('utf-8', 'surrogateescape').decode('utf-8', 'backslashreplace')
            return f"argument {k} '{shown[:60]}' is not UTF-8 text"
    return None


def start_problem(argv) -> str | None:
    """Say why the process cannot start ROS with ``argv`` and its environment, or None."""
    return arguments_problem(argv) or domain_id_problem(os.environ.get('ROS_DOMAIN_ID'))


def own_arguments(program: str, argv) -> list:
    """
    Return the command's own arguments: ``argv`` without its ``--ros-args ... [--]`` parts.

    rclpy's own reading (``remove_ros_args``), so options before ``--ros-args`` and after
    a closing ``--`` are the command's and everything in a section goes to rcl.

    :raises ValueError: with :func:`ros_arguments_problem`'s line when rcl refuses a
        section (an unknown or incomplete ROS argument), or
        :func:`arguments_problem`'s (an argument that is not UTF-8).
    """
    problem = arguments_problem([program, *argv])
    if problem is not None:
        raise ValueError(problem)
    # remove_ros_args parses the sections with rcl, which reads every params file named
    # there (rcl/src/rcl/arguments.c): a FIFO would be read, or waited for, before
    # rclpy.init. The split does not depend on the files: the null device stands in.
    args, in_section = list(argv), False
    for k, arg in enumerate(args[:-1]):
        if arg in ('--ros-args', '--'):
            in_section = arg == '--ros-args'
        elif in_section and arg == '--params-file':
            args[k + 1] = os.devnull
    try:
        own = remove_ros_args([program, *args])[1:]
    except ROS_ARGUMENT_ERRORS as err:
        raise ValueError(ros_arguments_problem(err)) from None
    return own


def _init_failure(err, argv) -> str:
    """Explain why rcl refused the command line: our reading of a params file, or rcl's."""
    for path in _params_files(argv):
        if is_fifo(path):           # a FIFO rcl has read cannot be read again
            continue
        try:
            read_params_file(path)
        except ParamsFileError as problem:
            return str(problem)
    return ros_arguments_problem(err)


@contextmanager
def _deadline(seconds: float, fired: list):
    """
    Interrupt the system calls of the block after ``seconds`` (SIGALRM); say so in ``fired``.

    rcl opens a params file with ``fopen`` (rcl_yaml_param_parser/src/parser.c), which
    waits forever for a FIFO nobody writes to; interrupted (EINTR), rcl fails with "Error
    opening YAML file" and ``rclpy.init`` raises. Outside the main thread (where Python
    cannot take signals) the block runs without a deadline.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGALRM, lambda *_: fired.append(True))
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)


def init_or_fatal(args, name: str, **options) -> bool:
    """
    Call ``rclpy.init(args=args)``; when rcl refuses the command line, log why and say so.

    An argument that is not UTF-8 and a ``ROS_DOMAIN_ID`` rcl or Fast DDS would misread
    (:func:`start_problem`) are refused before rcl sees them; a params file that is a FIFO
    or a device gets :data:`~stewart_ros.core.input_files.INPUT_WAIT` seconds to deliver.

    A params file that rcl cannot parse (a list mixing integers and floats, an alias...)
    is explained by :func:`~stewart_ros.core.params_file.read_params_file`, with its line,
    in one FATAL line under ``name``.

    :param options: further keyword arguments of ``rclpy.init`` (signal handler options).
    :returns: True when rclpy is initialised.
    """
    argv = sys.argv if args is None else args
    problem = start_problem(argv)
    if problem is not None:
        rclpy.logging.get_logger(name).fatal(f'cannot start: {problem}')
        return False
    streams, fired = [p for p in dict.fromkeys(_params_files(argv)) if is_stream(p)], []
    try:
        if streams:                 # a FIFO or a device: rcl's fopen may never return
            with _deadline(input_files.INPUT_WAIT, fired):
                rclpy.init(args=args, **options)
        else:
            rclpy.init(args=args, **options)
    except ROS_ARGUMENT_ERRORS as err:      # a params file or argument rcl cannot parse
        reason = (f'{", ".join(streams)}: cannot read: '
                  f'{nothing_to_read(input_files.INPUT_WAIT).strerror}'
                  if fired else _init_failure(err, argv))
        rclpy.logging.get_logger(name).fatal(f'cannot start: {reason}')
        return False
    return True


def _create(node_class, name: str):
    """
    Construct the node, or log why it cannot start (one FATAL line) and return None.

    With ``managed: true`` among its start-up parameters (:func:`wants_managed`) the node
    is the managed variant of its class (:mod:`stewart_ros.nodes.lifecycle`), created
    unconfigured.
    """
    try:
        return (managed_class(node_class) if wants_managed(name) else node_class)()
    except StartupError as err:
        rclpy.logging.get_logger(err.logger_name or name).fatal(startup_failure(err))
    except ParameterException as err:      # refused by rclpy itself (use_sim_time: 1)
        rclpy.logging.get_logger(name).fatal(startup_failure(err))
    return None


def _stray_arguments(name: str, argv) -> list:
    """
    Return the arguments outside ``--ros-args`` sections (a node reads none of them).

    ``ik_node --params-file FILE`` (``--ros-args`` forgotten) would start without its
    parameters. A command line rcl refuses returns nothing here: rcl says why.
    """
    try:
        return own_arguments(name, list(argv)[1:])
    except ValueError:
        return []


class _NotStarted(Exception):
    """The node refused to start (the reason is logged already)."""


def run(node_class, args=None) -> int:
    """
    Jazzy-correct main(): init, resilient spin, clean shutdown; exit code 1 on a bad start-up.

    ``-h``/``--help`` prints the node's usage and exits 0; a start-up refusal is one FATAL
    line under the node's ROS name. rclpy's signal handlers are replaced by
    :func:`stewart_ros.nodes.spin.stop_on_signals` (SIGINT and SIGTERM stop the spin between
    callbacks, exit code 0), and no exception in a callback ends the node
    (:class:`stewart_ros.nodes.spin.ResilientSpin`).
    """
    argv = sys.argv if args is None else args
    name = default_node_name(node_class)
    if wants_help(argv):            # quiet when read by ``| head``, as the stewart commands
        return quiet_on_a_closed_pipe(lambda: print(usage(
            name, sys.modules[node_class.__module__].__doc__ or '')) or 0, name)
    stray = _stray_arguments(name, argv)
    if stray:
        rclpy.logging.get_logger(name).fatal(
            f'cannot start: unknown argument {stray[0][:80]!r} (a node takes -h/--help; its '
            f'params file, remaps and -p go in a --ros-args section: {name} --ros-args '
            '--params-file FILE)')
        return 1
    if not init_or_fatal(args, name, signal_handler_options=SignalHandlerOptions.NO):
        return 1

    def make_nodes():
        node = _create(node_class, name)
        if node is None:
            raise _NotStarted()
        return [node]
    return serve(make_nodes)


def serve(make_nodes, *, executor: str = 'single', logger=None) -> int:
    """
    Spin ``make_nodes()`` until SIGINT, SIGTERM or shutdown; shut rclpy down; the exit code.

    :returns: 0 after a stop; 1 when the nodes could not start (a
        :class:`~stewart_ros.nodes.declare.StartupError` is logged as FATAL on ``logger``).
    """
    try:
        spin_until_stopped(make_nodes, executor=executor)
    except _NotStarted:
        return 1
    except StartupError as err:
        (logger or rclpy.logging.get_logger('stewart_ros')).fatal(str(err))
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        rclpy.try_shutdown()
    return 0


def exit_with(code: int) -> None:
    """``sys.exit`` for console scripts, kept apart so tests can call :func:`run`."""
    sys.exit(code)
