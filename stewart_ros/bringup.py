# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart_bringup``: any set of the suite's nodes in one process, one params file.

For users without ``ros2 launch``: ``stewart_bringup --params-file config/hexapod.yaml
--nodes ik_node fk_node`` creates the nodes in the default context and spins them with one
executor: the events executor when rclpy has it (the fastest; every node of the suite
publishes from its own callbacks only, as it requires), else a single-threaded one.
Arguments in a ``--ros-args`` section (up to a closing ``--`` or the end) go to rclpy
(remaps, ``-p name:=value``, log levels); the others are stewart_bringup's.
``--managed`` runs every node managed (:mod:`stewart_ros.nodes.lifecycle`), as
``managed: true`` in the params file does for the nodes it applies to.
The spin is resilient (:mod:`stewart_ros.nodes.spin`): an exception in one callback is
logged and the nodes go on; SIGINT and SIGTERM stop it between callbacks (exit code 0).
"""

import argparse
import importlib
import sys

import rclpy
from rclpy.signals import SignalHandlerOptions

from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.lifecycle import managed_class
from stewart_ros.nodes.main import init_or_fatal, own_arguments, serve
# make_executor lives with the spin now; it stays importable from here (benchmarks, tests).
from stewart_ros.nodes.spin import make_executor  # noqa: F401
from stewart_ros.nodes.start_parameters import wants_managed

#: Node name -> "module:class" of every node the suite provides.
NODES = {
    'ik_node': 'stewart_ros.nodes.ik_node:IKNode',
    'fk_node': 'stewart_ros.nodes.fk_node:FKNode',
    'dynamics_node': 'stewart_ros.nodes.dynamics_node:DynamicsNode',
    'sim_node': 'stewart_ros.nodes.sim_node:SimNode',
    'marker_node': 'stewart_ros.nodes.marker_node:MarkerNode',
}


def node_class(name: str):
    """Import and return the Node subclass of a suite node name."""
    module, cls = NODES[name].split(':')
    return getattr(importlib.import_module(module), cls)


def create_nodes(names, context=None, cli_args=None, *, managed: bool = False,
                 **node_kwargs) -> list:
    """
    Create the named nodes (in order); on a failure destroy those already made.

    :param cli_args: node name -> its ``cli_args`` (remaps), for the nodes that have some.
    :param managed: create every node managed (unconfigured); otherwise a node is managed
        when its start-up parameters say ``managed: true``
        (:func:`~stewart_ros.nodes.start_parameters.wants_managed`).
    """
    nodes, cli_args = [], cli_args or {}
    try:
        for name in names:
            cls = node_class(name)
            if managed or wants_managed(name, context=context, **node_kwargs):
                cls = managed_class(cls)
            nodes.append(cls(context=context, cli_args=cli_args.get(name), **node_kwargs))
    except BaseException:
        for node in nodes:
            node.destroy_node()
        raise
    return nodes


def ros_arguments(argv, params_file) -> list:
    """
    Return the command line rcl reads: the params file first, in a section of its own.

    rcl applies overrides in the order of the line, the last one winning; with the file
    first, ``-p name:=value`` in the user's sections overrides the file, as it does for a
    node (``ik_node --ros-args --params-file FILE -p ...``). The closing ``--`` keeps the
    section from swallowing the user's own arguments.
    """
    return ['stewart_bringup', '--ros-args', '--params-file', params_file, '--', *argv]


def distinct_names(nodes) -> None:
    """
    Refuse nodes with one fully qualified name (a global ``-r __node:=x``, a node twice).

    :raises StartupError: naming the name and how to rename one node only.
    """
    seen = set()
    for node in nodes:
        name = node.get_fully_qualified_name()
        if name in seen:
            raise StartupError(f'two nodes named {name}: each node needs a name of its own '
                               '(rename one with -r NODE:__node:=NEW, not -r __node:=NEW, '
                               'which renames every node of the process)')
        seen.add(name)


def main(argv=None) -> int:
    """Entry point of ``stewart_bringup``."""
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = argparse.ArgumentParser(prog='stewart_bringup',
                                     description=__doc__.split('\n\n')[0].split(': ')[1])
    parser.add_argument('--params-file', required=True, help='params file (YAML)')
    parser.add_argument('--nodes', nargs='+', default=['ik_node', 'fk_node'],
                        choices=list(NODES), help='nodes to run (default: ik_node fk_node)')
    parser.add_argument('--executor', choices=('events', 'single'), default='events')
    parser.add_argument('--managed', action='store_true',
                        help='run every node managed (lifecycle): each starts unconfigured')
    try:
        own = own_arguments('stewart_bringup', argv)
    except ValueError as err:
        parser.error(str(err))
    args = parser.parse_args(own)
    if not init_or_fatal(ros_arguments(argv, args.params_file), 'stewart_bringup',
                         signal_handler_options=SignalHandlerOptions.NO):
        return 1
    logger = rclpy.logging.get_logger('stewart_bringup')

    def make_nodes():
        nodes = create_nodes(args.nodes, managed=args.managed)
        try:
            distinct_names(nodes)
        except StartupError:
            for node in nodes:
                node.destroy_node()
            raise
        managed = [n.get_name() for n in nodes if hasattr(n, 'lifecycle_state')]
        logger.info(f'running {", ".join(args.nodes)} ({args.executor} executor'
                    f'{"; managed, unconfigured: " + ", ".join(managed) if managed else ""}'
                    '); Ctrl-C or SIGTERM stops')
        return nodes
    return serve(make_nodes, executor=args.executor, logger=logger)


if __name__ == '__main__':
    sys.exit(main())
