# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every node applies the gate check-config applies: the same refusals, one FATAL line, --help.

The bad files are generated from the parameter schema (each parameter of each mechanism
with a wrong type, out of its range, of a wrong size, misspelled, and a few values in range
that the mechanism, the FK tracker or the dynamics refuse) and read by the nodes through
rcl, as a params file on their command line: a node refuses a file exactly when
``stewart check-config`` does (the check-config verdict is the union of the nodes').
"""

import gc
import math
import os
import subprocess
import sys
import time

import pytest
import rclpy
from rclpy.context import Context
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from stewart_ros.bringup import main as bringup
from stewart_ros.cli import main as stewart
from stewart_ros.core import input_files
from stewart_ros.core.params import (BOOL, DOUBLE, DOUBLE_ARRAY, INTEGER, load_params_file, STRING,
                                     STRING_ARRAY)
from stewart_ros.nodes.declare import StartupError
from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.nodes.main import init_or_fatal, run
from stewart_ros.nodes.marker_node import MarkerNode
from stewart_ros.nodes.sim_node import SimNode
from stewart_ros.nodes.specs import node_parameter_modules, node_specs, suite_specs
from support.hardening import trajectory_msg
from support.mechanisms import CONFIG_DIR, ROOT
from support.ros_harness import RosHarness

import yaml

NODES = (IKNode, FKNode, DynamicsNode, SimNode, MarkerNode)
CONFIGS = {'stewart': CONFIG_DIR / 'hexapod.yaml', '3prs': CONFIG_DIR / 'prs3_li_xu2005.yaml'}
TYPO = ('platform_joint_max_angle', 'platform_joint_max_angel')
TYPOS = {'stewart': TYPO, '3prs': ('slider_max', 'slider_maxx')}


def bad_values(spec) -> list:
    """Values of a spec that a node must refuse: wrong type, range and size (the schema)."""
    kind, out = spec.kind, []
    if kind == DOUBLE:
        out += ['text', math.nan] + ([spec.high * 10.0 + 1.0] if spec.high is not None else [])
    elif kind == INTEGER:
        out += [2.5] + ([int(spec.high) + 1] if spec.high is not None else [])
    elif kind == DOUBLE_ARRAY:
        out += ['text', [1.7e308] * (spec.size or 3)]
        if spec.size is not None:
            out.append([0.0] * (spec.size + 1))
    elif kind == STRING:
        out.append(1.5)
    elif kind == STRING_ARRAY:
        out.append([1.0, 2.0])
    elif kind == BOOL:
        out.append('maybe')
    return out


def in_range_values(spec) -> list:
    """Values a node must accept by type: an integer where a float is meant."""
    if spec.kind == DOUBLE and isinstance(spec.default, float) and spec.default.is_integer():
        return [int(spec.default)]
    if spec.kind == DOUBLE_ARRAY and spec.default and all(float(v).is_integer()
                                                          for v in spec.default):
        return [[int(v) for v in spec.default]]
    return []


def owners(mechanism: str) -> dict:
    """Parameter name -> the node classes that declare it as their own (none: the mechanism)."""
    out = {}
    for cls in NODES:
        module = node_parameter_modules()[cls.__module__.rsplit('.', 1)[-1]]
        for spec in node_specs(module, mechanism):
            out.setdefault(spec.name, []).append(cls)
    return out


#: Values in range that the mechanism or a node's own checks refuse.
SEMANTIC = {
    'stewart': [('leg_max_length', [0.45] * 6), ('home_pose', [0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 1.0]),
                ('leg_names', ['a', 'a', 'b', 'c', 'd', 'e']), ('fk_method', 'bogus'),
                ('fk_initial_pose', [0.0] * 7), ('fk_initial_pose', [0.0] * 3),
                ('dynamics_model', 'full'), ('leg_cylinder_length', [0.95] * 6),
                ('leg_rod_length', [0.2] * 6), ('platform_inertia', [1.0] * 9),
                ('leg_force_limit', [0.0] * 6), ('leg_min_length', [0.1] * 6),
                ('qos_overrides./joint_states.subscription.reliability', 'sometimes'),
                ('qos_overrides./leg_lengths.publisher.durability', 'transient_local'),
                ('use_sim_time', 1), ('allow_unknown_parameters', 'yes please')],
    '3prs': [('rail_angle', 0.0), ('slider_max', [-0.3] * 3), ('dynamics_model', 'lagrange'),
             ('actuator_force_limit', [1.0, 2.0]), ('fk_method', 'closed_form'),
             ('home_pose', [0.1, 0.0, 0.46, 0.0, 0.0, 0.0, 1.0]), ('base_joints', [0.0] * 18)],
}


def cases():
    out = []
    for mechanism in CONFIGS:
        own = owners(mechanism)
        for spec in suite_specs(mechanism):
            nodes = own.get(spec.name, [])
            # The nodes' parameters are the same for both mechanisms, but for dynamics_node's.
            if spec.name == 'mechanism' or (mechanism != 'stewart' and nodes
                                            and DynamicsNode not in nodes):
                continue
            nodes = tuple(nodes) + ((IKNode,) if IKNode not in nodes else (SimNode,))
            for k, value in enumerate(bad_values(spec) + in_range_values(spec)):
                out.append(pytest.param(mechanism, spec.name, value, nodes,
                                        id=f'{mechanism}-{spec.name}-{k}'))
        for k, (name, value) in enumerate(SEMANTIC[mechanism]):
            out.append(pytest.param(mechanism, name, value, NODES,
                                    id=f'{mechanism}-{name}-s{k}'))
        out.append(pytest.param(mechanism, TYPOS[mechanism], None, NODES,
                                id=f'{mechanism}-typo'))
    return out


def write_file(path, mechanism, name, value):
    params = load_params_file(CONFIGS[mechanism])
    if isinstance(name, tuple):
        params[name[1]] = params.pop(name[0], 0.5)
    else:
        params[name] = value
    path.write_text(yaml.safe_dump({'/**': {'ros__parameters': params}}))


@pytest.fixture(scope='module')
def context():
    ctx = Context()
    rclpy.init(context=ctx)
    yield ctx
    rclpy.shutdown(context=ctx)


def node_refuses(cls, path, ctx) -> str | None:
    """Start a node with the params file as rcl reads it: None, or why it refused."""
    try:
        node = cls(context=ctx, cli_args=['--ros-args', '--params-file', str(path)],
                   use_global_arguments=False)
    except StartupError as err:
        return str(err)
    except Exception as err:         # rcl's own refusals: RCLError, rclpy's parameter errors
        if type(err).__name__ not in ('RCLError', 'RCLInvalidROSArgsError',
                                      'InvalidParameterTypeException'):
            raise
        return str(err)
    node.destroy_node()
    return None


@pytest.mark.parametrize('mechanism, name, value, nodes', cases())
def test_a_node_refuses_a_file_exactly_when_check_config_does(tmp_path, capsys, context,
                                                              mechanism, name, value, nodes):
    # The nodes tried: those that declare the parameter, and one that does not (a
    # mechanism parameter is checked by every node alike: two of them are tried).
    path = tmp_path / 'params.yaml'
    write_file(path, mechanism, name, value)
    refusals = {cls.__name__: node_refuses(cls, path, context) for cls in nodes}
    gc.collect()                     # the nodes that refused, half-built
    code = stewart(['check-config', str(path)])
    out, err = capsys.readouterr()
    refused = {k: v for k, v in refusals.items() if v is not None}
    assert code in (0, 2) and 'Traceback' not in out + err
    if refused:
        assert code == 2, f'check-config passed what {sorted(refused)} refused: {refused}'
    else:
        # Every node that checks the value started: check-config accepts it too.
        assert code == 0, f'check-config refused what every node starts with: {out}{err}'
    if isinstance(name, tuple):
        assert len(refused) == len(NODES)       # a misspelled limit stops every node
        for reason in refused.values():
            assert f'{name[1]}: unknown parameter (did you mean {name[0]}?)' in reason


def _node_process(executable, *args, timeout=30.0):
    env = dict(os.environ, PYTHONUNBUFFERED='1')
    return subprocess.run([sys.executable, '-m', f'stewart_ros.nodes.{executable}', *args],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=timeout)


@pytest.mark.parametrize('executable', ['ik_node', 'fk_node', 'dynamics_node', 'sim_node',
                                        'marker_node'])
def test_misspelled_limit_stops_each_node_with_one_fatal_line(tmp_path, executable):
    path = tmp_path / 'typo.yaml'
    path.write_text((CONFIG_DIR / 'hexapod.yaml').read_text().replace(*TYPO))
    done = _node_process(executable, '--ros-args', '--params-file', str(path))
    assert done.returncode == 1
    lines = [line for line in done.stderr.splitlines() + done.stdout.splitlines() if line]
    fatal = [line for line in lines if '[FATAL]' in line]
    assert len(fatal) == 1 and len(lines) == 1, lines
    assert f'[{executable}]: {TYPO[1]}: unknown parameter (did you mean {TYPO[0]}?)' in fatal[0]


def test_fatal_lines_carry_the_ros_name_with_its_namespace(tmp_path):
    path = tmp_path / 'mixed.yaml'
    path.write_text((CONFIG_DIR / 'hexapod.yaml').read_text().replace(
        'gravity: [0.0, 0.0, -9.80665]', 'gravity: [0, 0, -9.80665]'))
    done = _node_process('dynamics_node', '--ros-args', '--params-file', str(path))
    assert done.returncode == 1 and 'Traceback' not in done.stderr
    assert '[dynamics_node]: cannot start: ' in done.stderr
    assert 'line 38: gravity: a list must hold values of one type' in done.stderr
    done = _node_process('ik_node', '--ros-args', '--params-file',
                         str(CONFIG_DIR / 'hexapod.yaml'), '-r', '__ns:=/rig',
                         '-p', 'quaternion_tolerance:=5.0')
    assert done.returncode == 1 and 'Traceback' not in done.stderr
    assert '[rig.ik_node]: quaternion_tolerance: 5.0 is outside [1e-09, 0.5]' in done.stderr


def test_help_prints_usage_and_exits_0(capsys):
    for cls in NODES:
        assert run(cls, [cls.__module__, '--help']) == 0
        out = capsys.readouterr().out
        name = cls.__module__.rsplit('.', 1)[-1]
        assert out.startswith(f'usage: {name} [-h] [--ros-args [--params-file FILE]')
        assert 'subscribes' in out.lower() and 'publishes' in out.lower()
        assert 'home_pose (double_array[7], required)' in out
        assert 'allow_unknown_parameters' in out
    assert 'fk_delta_floor (double, default 0.001)' in out or name != 'fk_node'
    done = _node_process('ik_node', '-h')
    assert done.returncode == 0 and 'target_pose' in done.stdout
    assert 'quaternion_tolerance (double, default 0.001)' in done.stdout


def test_integers_for_floats_in_file_command_line_and_at_runtime(tmp_path):
    path = tmp_path / 'ints.yaml'
    path.write_text((CONFIG_DIR / 'hexapod.yaml').read_text().replace(
        'platform_mass: 10.0', 'platform_mass: 12').replace(
        'gravity: [0.0, 0.0, -9.80665]', 'gravity: [0, 0, -10]'))
    with RosHarness() as ros:
        node = DynamicsNode(context=ros.context, cli_args=[
            '--ros-args', '--params-file', str(path), '-p', 'warn_throttle_period:=2'],
            use_global_arguments=False)
        ros.executor.add_node(node)
        ros.nodes.append(node)
        for name, value in (('platform_mass', 12.0), ('gravity', [0.0, 0.0, -10.0]),
                            ('warn_throttle_period', 2.0)):
            param = node.get_parameter(name)
            assert param.type_ in (Parameter.Type.DOUBLE, Parameter.Type.DOUBLE_ARRAY)
            assert (list(param.value) if isinstance(value, list) else param.value) == value
        assert node.dynamics.mass.platform_mass == 12.0
        client = AsyncParameterClient(ros.probe, 'dynamics_node')
        assert client.wait_for_services(timeout_sec=5.0)
        future = client.set_parameters([
            Parameter('platform_mass', value=20), Parameter('platform_com', value=[0, 0, 1]),
            Parameter('quaternion_tolerance', value=1)])
        ros.executor.spin_until_future_complete(future, timeout_sec=5.0)
        assert future.done()
        results = future.result().results
        assert [r.successful for r in results] == [True, True, False]
        assert 'quaternion_tolerance' in results[2].reason       # 1.0 is out of range
        assert node.get_parameter('platform_mass').value == 20.0
        assert node.get_parameter('platform_mass').type_ == Parameter.Type.DOUBLE
        assert node.dynamics.mass.platform_mass == 20.0
        assert list(node.dynamics.mass.platform_com) == [0.0, 0.0, 1.0]


def test_magnitudes_that_overflow_the_model_are_refused_at_runtime():
    with RosHarness() as ros:
        node = ros.add(DynamicsNode, CONFIGS['stewart'])
        out = []
        node._forces_pub.publish = out.append
        g = node.geometry
        for name, value in (('gravity', [1.7e308] * 3), ('platform_com', [1.7e308] * 3),
                            ('leg_rod_mass', [1.7e308] * 6), ('platform_inertia', [1e300] * 9),
                            ('tool_point', [1e300, 0.0, 0.0])):
            result = node.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful
            assert result.reason.startswith(f'{name}: ') and 'outside the admissible range' \
                in result.reason
        node._on_trajectory(trajectory_msg([g.home_position] * 2, [[0.0, 0.0, 0.0, 1.0]] * 2,
                                           dt=0.1))
        forces = out[-1].effort
        assert len(forces) == 6 and all(math.isfinite(f) for f in forces)


def test_a_params_file_rcl_cannot_read_and_rclpy_refusals_are_one_fatal_line(tmp_path, capfd):
    path = tmp_path / 'alias.yaml'
    path.write_text('/**:\n  ros__parameters:\n    a: &x [1.0]\n    b: *x\n')
    assert run(IKNode, ['ik_node', '--ros-args', '--params-file', str(path)]) == 1
    err = capfd.readouterr().err
    assert '[ik_node]: cannot start: ' in err and 'line 4: alias *x' in err
    assert 'Traceback' not in err
    assert run(IKNode, ['ik_node', '--ros-args', '--params-file',
                        str(CONFIG_DIR / 'hexapod.yaml'), '-p', 'use_sim_time:=1']) == 1
    err = capfd.readouterr().err
    assert "[ik_node]: invalid parameter: Trying to set parameter 'use_sim_time'" in err
    assert 'Traceback' not in err


def test_unknown_ros_arguments_are_one_fatal_line_not_a_traceback(capfd):
    # rcl raises UnknownROSArgsError, which is not an RCLError, for a flag in a section.
    assert run(FKNode, ['fk_node', '--ros-args', '--params-file',
                        str(CONFIG_DIR / 'hexapod.yaml'), '--bogus', 'x']) == 1
    err = capfd.readouterr().err
    assert "[fk_node]: cannot start: unknown ROS arguments ['--bogus', 'x'] after " \
        '--ros-args' in err
    assert 'Traceback' not in err


def test_bringup_reads_its_options_as_rclpy_splits_the_command_line(capfd):
    config = str(CONFIG_DIR / 'hexapod.yaml')
    # An option left inside an open ROS section is refused as a usage error (exit 2) ...
    with pytest.raises(SystemExit) as stop:
        bringup(['--params-file', config, '--ros-args', '--log-level', 'warn', '--nodes',
                 'ik_node'])
    assert stop.value.code == 2
    err = capfd.readouterr().err
    assert "unknown ROS arguments ['--nodes', 'ik_node'] after --ros-args" in err
    assert 'Traceback' not in err
    # ... options after a closing -- are bringup's: before, the params file went to rcl
    # after the --, which rcl skips, and every node lacked its parameters.
    assert bringup(['--ros-args', '-r', '__ns:=/split', '--', '--params-file',
                    str(CONFIG_DIR / 'missing.yaml'), '--nodes', 'ik_node']) == 1
    err = capfd.readouterr().err
    assert '[stewart_bringup]: cannot start: ' in err and 'missing.yaml: cannot read' in err
    assert 'Traceback' not in err and 'required parameter is missing' not in err


@pytest.mark.parametrize('domain, fragment', [
    ('-1', "ROS_DOMAIN_ID='-1' is not a domain id (an integer in [0, 232]); rcl would read "
     'a negative number as the default domain 0'),
    ('010', "ROS_DOMAIN_ID='010' is not a domain id (an integer in [0, 232]); rcl would read "
     'a leading 0 as octal'),
    ('abc', "ROS_DOMAIN_ID='abc' is not a domain id"),
])
def test_a_domain_id_rcl_would_misread_is_refused_before_rcl_starts(monkeypatch, capfd,
                                                                    domain, fragment):
    # rcl reads -1 as its default domain (0) without a word, and 010 as octal 8. No params
    # file: were the domain taken, the node would refuse its missing parameters instead.
    # (A domain above 232 is tried in a process of its own: Fast DDS would end this one.)
    monkeypatch.setenv('ROS_DOMAIN_ID', domain)
    assert run(IKNode, ['ik_node']) == 1
    err = capfd.readouterr().err
    assert '[ik_node]: cannot start: ROS_DOMAIN_ID=' in err and fragment in err, err
    assert 'required parameter is missing' not in err and 'Traceback' not in err


def test_a_domain_fast_dds_cannot_map_is_one_fatal_line_not_its_exit(tmp_path):
    # Fast DDS prints a port error and calls exit(1) itself at the first node of a domain
    # above 232: a process of its own (it would end this one).
    env = dict(os.environ, ROS_DOMAIN_ID='999', ROS_LOG_DIR=str(tmp_path))
    for command in (['-m', 'stewart_ros.nodes.ik_node', '--ros-args', '--params-file',
                     str(CONFIGS['stewart'])],
                    ['-m', 'stewart_ros.bringup', '--params-file', str(CONFIGS['stewart'])]):
        done = subprocess.run([sys.executable, *command], cwd=ROOT, env=env,
                              capture_output=True, text=True, timeout=30)
        lines = [line for line in done.stderr.splitlines() + done.stdout.splitlines() if line]
        assert done.returncode == 1 and len(lines) == 1, lines
        assert 'cannot start: ROS_DOMAIN_ID=999 is beyond 232, the highest domain Fast DDS ' \
            'can map to ports' in lines[0]


def test_an_argument_that_is_not_utf8_is_one_line_not_a_traceback(capfd):
    # Python decodes such bytes with surrogate escapes; rclpy.init raised UnicodeEncodeError.
    assert run(IKNode, ['ik_node', '--ros-args', '--params-file', 'caf\udce9.yaml']) == 1
    err = capfd.readouterr().err
    assert "[ik_node]: cannot start: argument 3 'caf\\xe9.yaml' is not UTF-8 text" in err
    assert 'Traceback' not in err
    with pytest.raises(SystemExit) as stop:
        bringup(['--params-file', str(CONFIG_DIR / 'hexapod.yaml'), '--ros-args', '-r',
                 '__ns:=/\udcff'])
    assert stop.value.code == 2
    err = capfd.readouterr().err
    assert "stewart_bringup: error: argument 5 '__ns:=/\\xff' is not UTF-8 text" in err


def test_a_params_file_fifo_nobody_writes_to_is_refused_in_a_bounded_time(tmp_path):
    # rcl opens params files with fopen, which waited forever for a writer (a process of
    # its own: rcl blocks in C).
    path = tmp_path / 'params.fifo'
    os.mkfifo(path)
    start = time.monotonic()
    done = _node_process('ik_node', '--ros-args', '--params-file', str(path), timeout=60)
    assert done.returncode == 1 and 'Traceback' not in done.stderr
    fatal = [line for line in done.stderr.splitlines() if '[FATAL]' in line]
    assert len(fatal) == 1 and f'[ik_node]: cannot start: {path}: cannot read: no end of the ' \
        f'data after {input_files.INPUT_WAIT:g} s' in fatal[0], done.stderr
    assert time.monotonic() - start < input_files.INPUT_WAIT + 20.0


def test_a_params_file_fifo_that_delivers_is_read_by_rcl(tmp_path):
    # ``ik_node --ros-args --params-file <(...)``, or a FIFO its writer fills a little later.
    # The writer is a process: rclpy keeps the GIL while rcl reads, a thread would wait.
    path = tmp_path / 'params.fifo'
    os.mkfifo(path)
    writer = subprocess.Popen(['sh', '-c', f'sleep 0.3; cat "{CONFIGS["stewart"]}" > "{path}"'])
    context = Context()
    try:
        assert init_or_fatal(['ik_node', '--ros-args', '--params-file', str(path),
                              '-r', '__node:=from_fifo'], 'ik_node', context=context)
        node = IKNode(context=context)
        assert node.get_name() == 'from_fifo'
        assert list(node.get_parameter('home_pose').value) == [0.0, 0.0, 0.55, 0.0, 0.0,
                                                               0.0, 1.0]
        node.destroy_node()
    finally:
        writer.kill()
        writer.wait()
        rclpy.try_shutdown(context=context)


def test_an_argument_outside_ros_args_is_refused_not_ignored(capfd):
    # ``ik_node --params-file FILE`` (--ros-args forgotten) started without its parameters
    # and said only that they were missing.
    config = str(CONFIG_DIR / 'hexapod.yaml')
    for argv, stray in ((['fk_node', '--params-file', config], '--params-file'),
                        (['fk_node', '--ros-args', '--params-file', config, '--', 'extra'],
                         'extra')):
        assert run(FKNode, argv) == 1
        err = capfd.readouterr().err
        assert f"[fk_node]: cannot start: unknown argument '{stray}' (a node takes " \
            '-h/--help; its params file, remaps and -p go in a --ros-args section: fk_node ' \
            '--ros-args --params-file FILE)' in err, err
        assert 'required parameter is missing' not in err and 'Traceback' not in err
