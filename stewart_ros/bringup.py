# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart_bringup``: any set of the suite's nodes in one process, one params file.

For users without ``ros2 launch``: ``stewart_bringup --params-file config/hexapod.yaml
--nodes ik_node fk_node`` creates the nodes in the default context and spins them with one
executor: the events executor when rclpy has it (the fastest; every node of the suite
publishes from its own callbacks only, as it requires), else a single-threaded one.
Arguments after ``--ros-args`` go to rclpy (remaps, ``-p name:=value``, log levels).
"""

import argparse
import importlib
import sys

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor

from stewart_ros.nodes.common import StartupError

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


def make_executor(kind: str, context=None):
    """Return an executor: ``events`` (falls back to ``single`` when absent) or ``single``."""
    if kind == 'events':
        try:
            from rclpy.experimental import EventsExecutor
        except ImportError:
            kind = 'single'
        else:
            return EventsExecutor(context=context)
    return SingleThreadedExecutor(context=context)


def create_nodes(names, context=None, **node_kwargs) -> list:
    """Create the named nodes (in order); on a failure destroy those already made."""
    nodes = []
    try:
        for name in names:
            nodes.append(node_class(name)(context=context, **node_kwargs))
    except BaseException:
        for node in nodes:
            node.destroy_node()
        raise
    return nodes


def main(argv=None) -> int:
    """Entry point of ``stewart_bringup``."""
    argv = sys.argv[1:] if argv is None else list(argv)
    ros_args = []
    if '--ros-args' in argv:
        k = argv.index('--ros-args')
        argv, ros_args = argv[:k], argv[k:]
    parser = argparse.ArgumentParser(prog='stewart_bringup',
                                     description=__doc__.split('\n\n')[0].split(': ')[1])
    parser.add_argument('--params-file', required=True, help='params file (YAML)')
    parser.add_argument('--nodes', nargs='+', default=['ik_node', 'fk_node'],
                        choices=list(NODES), help='nodes to run (default: ik_node fk_node)')
    parser.add_argument('--executor', choices=('events', 'single'), default='events')
    args = parser.parse_args(argv)
    ros_args = ros_args or ['--ros-args']
    rclpy.init(args=['stewart_bringup'] + ros_args + ['--params-file', args.params_file])
    nodes = []
    try:
        nodes = create_nodes(args.nodes)
        executor = make_executor(args.executor)
        for node in nodes:
            executor.add_node(node)
        # spin_once in a loop rather than spin(): the events executor's spin() does not
        # return on shutdown (SIGINT) in this rclpy release and keeps a core busy.
        while rclpy.ok():
            executor.spin_once(timeout_sec=0.1)
    except StartupError as err:
        rclpy.logging.get_logger('stewart_bringup').fatal(str(err))
        return 1
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
