# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Bringup: every registered node builds from one params file; the launch file is sound."""

import ast
import importlib.util
import re

import pytest
import rclpy
from rclpy.context import Context

from stewart_ros.bringup import create_nodes, main as bringup, make_executor, node_class, NODES
from stewart_ros.bringup import ros_arguments
from stewart_ros.core.params import load_params_file
from stewart_ros.nodes.declare import StartupError
from stewart_ros.parameters import parameter_overrides
from support.mechanisms import CONFIG_DIR, ROOT


def console_scripts():
    text = (ROOT / 'setup.py').read_text()
    return dict(re.findall(r"'(\w+) = (stewart_ros[\w.]+):main'", text))


def test_registry_matches_console_scripts():
    scripts = console_scripts()
    for name, target in NODES.items():
        assert scripts[name] == target.split(':')[0]
        assert node_class(name).__name__ == target.split(':')[1]


@pytest.mark.parametrize('config', ['hexapod.yaml', 'geng1992_example.yaml',
                                    'prs3_li_xu2005.yaml'])
@pytest.mark.parametrize('executor', ['events', 'single'])
def test_all_nodes_start_in_one_process(config, executor):
    context = Context()
    rclpy.init(context=context)
    try:
        params = parameter_overrides(load_params_file(CONFIG_DIR / config))
        nodes = create_nodes(list(NODES), context=context, parameter_overrides=params)
        ex = make_executor(executor, context)
        for node in nodes:
            ex.add_node(node)
        ex.spin_once(timeout_sec=0.05)
        assert sorted(n.get_name() for n in nodes) == sorted(NODES)
        for node in nodes:
            ex.remove_node(node)
            node.destroy_node()
        ex.shutdown()
    finally:
        rclpy.shutdown(context=context)


def test_launch_file_names_only_suite_nodes():
    path = ROOT / 'launch' / 'stewart.launch.py'
    tree = ast.parse(path.read_text())
    suite = next(n.value for n in ast.walk(tree) if isinstance(n, ast.Assign)
                 and getattr(n.targets[0], 'id', '') == 'SUITE')
    assert set(ast.literal_eval(suite)) == set(NODES)
    assert set(NODES) <= set(console_scripts())


def test_launch_description_builds_where_launch_is_installed():
    if importlib.util.find_spec('launch_ros') is None:
        pytest.skip('launch_ros is not installed (no ROS 2 installation): not testable here')
    spec = importlib.util.spec_from_file_location('stewart_launch',
                                                  ROOT / 'launch' / 'stewart.launch.py')
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.generate_launch_description().entities


def test_a_command_line_override_wins_over_the_params_file():
    # rcl applies overrides in the order of the line: with the params file after the
    # user's sections, -p of a parameter the file sets was ignored without a word.
    context = Context()
    rclpy.init(context=context, args=ros_arguments(
        ['--nodes', 'ik_node', '--ros-args', '-p', 'leg_max_length:=[0.1, 0.1, 0.1, 0.1, '
         '0.1, 0.1]'], str(CONFIG_DIR / 'hexapod.yaml')))
    try:
        with pytest.raises(StartupError, match='leg_max_length: leg leg_1: l_max = 0.1 m'):
            create_nodes(['ik_node'], context=context)
    finally:
        rclpy.shutdown(context=context)


@pytest.mark.parametrize('names, ros_args, duplicate', [
    (['ik_node', 'ik_node'], [], '/ik_node'),
    (['ik_node', 'fk_node'], ['-r', '__node:=x'], '/x'),
])
def test_two_nodes_of_one_name_are_refused(capfd, names, ros_args, duplicate):
    config = str(CONFIG_DIR / 'hexapod.yaml')
    code = bringup(['--params-file', config, '--nodes', *names, '--ros-args', *ros_args])
    err = capfd.readouterr().err
    assert code == 1 and 'Traceback' not in err
    assert f'[stewart_bringup]: two nodes named {duplicate}: each node needs a name of its ' \
        'own (rename one with -r NODE:__node:=NEW' in err
