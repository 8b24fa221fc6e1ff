# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Launch the stewart_ros nodes with one params file (for a ROS 2 installation with launch).

``ros2 launch stewart_ros stewart.launch.py params_file:=/path/to/params.yaml
nodes:=ik_node,fk_node,dynamics_node namespace:=hexapod [managed:=true]``; with
``managed:=true`` every node starts managed (lifecycle), unconfigured.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, OpaqueFunction
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

#: Every node of the suite, in start order.
SUITE = ('sim_node', 'ik_node', 'fk_node', 'dynamics_node', 'marker_node')


def _nodes(context):
    params_file = LaunchConfiguration('params_file').perform(context)
    names = [n.strip() for n in LaunchConfiguration('nodes').perform(context).split(',')]
    unknown = sorted(set(names) - set(SUITE))
    if unknown:
        raise RuntimeError(f'unknown node(s) {unknown}; choose from {list(SUITE)}')
    namespace = LaunchConfiguration('namespace').perform(context)
    parameters = [params_file]
    if LaunchConfiguration('managed').perform(context).lower() == 'true':
        parameters.append({'managed': True})
    return [Node(package='stewart_ros', executable=name, name=name, namespace=namespace,
                 parameters=parameters, output='screen')
            for name in SUITE if name in names]


def generate_launch_description():
    """Declare the arguments and start the chosen nodes."""
    default = os.path.join(get_package_share_directory('stewart_ros'), 'config',
                           'hexapod.yaml')
    return LaunchDescription([
        DeclareLaunchArgument('params_file', default_value=default,
                              description='params file shared by every node'),
        DeclareLaunchArgument('nodes', default_value='ik_node,fk_node,dynamics_node',
                              description='comma-separated nodes to start'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of every node'),
        DeclareLaunchArgument('managed', default_value='false',
                              description='true: every node managed (lifecycle), unconfigured'),
        OpaqueFunction(function=_nodes),
    ])
