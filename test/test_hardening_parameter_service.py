# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Malformed parameter-service requests over DDS: every node answers them and goes on.

Raw ``rcl_interfaces`` requests (unknown types, a type that does not name the filled field,
empty, huge and non-ASCII names, 1 MB strings, odd prefixes and depths) go to each node of
the suite: each running in a process of its own (started with its console script, one
namespace each), all five in one ``stewart_bringup`` process, and all five in this process
(with the events executor, as ``stewart_bringup`` spins them, and the single-threaded one).
After each request the node is still up and answers a good request correctly; at the end
it answers its next good message correctly and has printed no traceback and no FATAL line.
"""

import array
import time

from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import (DescribeParameters, GetParameters, GetParameterTypes,
                                ListParameters, SetParameters, SetParametersAtomically)
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.bringup import node_class
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.spin import make_executor, ResilientSpin
from support.hardening import joint_state, pose_msg, trajectory_msg
from support.mechanisms import CONFIG_DIR
from support.node_processes import NodeProcess, UNCLEAN
from support.ros_harness import overrides
from test_hardening_dynamics import reference_forces

from trajectory_msgs.msg import MultiDOFJointTrajectory
from visualization_msgs.msg import MarkerArray

CONFIG = CONFIG_DIR / 'hexapod.yaml'
MECHANISM = mechanism_from_file(CONFIG)
HOME = MECHANISM.geometry.home_position
IDENTITY = (0.0, 0.0, 0.0, 1.0)
#: Node -> a run-time parameter and a valid value of it (its configured value).
WRITABLE = {'ik_node': ('warn_throttle_period', 1.0), 'fk_node': ('warn_throttle_period', 1.0),
            'dynamics_node': ('warn_throttle_period', 1.0), 'sim_node': ('sim_noise_std', 0.0),
            'marker_node': ('leg_width', 0.01)}
MEGABYTE = 'x' * 1_000_000
ODD_NAMES = ['', ' ', 'größe_π_ノード', '\u202e\u0000?', 'a' * 100_000, '/' * 50, 'x.' * 500]
T = ParameterType


def _value(kind, **fields):
    return ParameterValue(type=kind, **fields)


def _param(name, kind, **fields):
    return Parameter(name=name, value=_value(kind, **fields))


# id -> (request parameters of (writable name w, its value v), which are set, a fragment
# of the first reason or None for any reason).
SET_CASES = {
    'type_99': (lambda w, v: [_param(w, 99, double_value=2.0)], [False],
                'unknown parameter type 99'),
    'type_255': (lambda w, v: [_param(w, 255)], [False], 'unknown parameter type 255'),
    'double_array_sent_as_integer_array': (lambda w, v: [_param(
        'home_pose', T.PARAMETER_INTEGER_ARRAY,
        double_array_value=array.array('d', [0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 1.0]))], [False],
        'double_array_value is filled'),
    'double_sent_as_string': (lambda w, v: [_param(w, T.PARAMETER_STRING, double_value=2.0)],
                              [False], 'double_value is filled'),
    'string_in_a_double': (lambda w, v: [_param(w, T.PARAMETER_DOUBLE, string_value='2.0')],
                           [False], 'string_value is filled'),
    'nan_in_a_stray_field': (lambda w, v: [_param(w, T.PARAMETER_BOOL,
                                                  double_value=float('nan'))],
                             [False], 'double_value is filled'),
    'two_fields_and_type_not_set': (lambda w, v: [_param(w, T.PARAMETER_NOT_SET,
                                                         integer_value=3, bool_value=True)],
                                    [False], 'no field only'),
    'not_set_undeclares': (lambda w, v: [_param(w, T.PARAMETER_NOT_SET)], [False], None),
    # An integer for a double is the float it means (accepted, then range-checked); a
    # string is a wrong type.
    'wrong_type_for_the_parameter': (lambda w, v: [_param(w, T.PARAMETER_STRING,
                                                          string_value='2')],
                                     [False], 'Wrong parameter type'),
    'byte_array_for_a_double': (lambda w, v: [_param(w, T.PARAMETER_BYTE_ARRAY,
                                                     byte_array_value=[b'\x00', b'\xff'])],
                                [False], None),
    'empty_name': (lambda w, v: [_param('', T.PARAMETER_DOUBLE, double_value=1.0)], [False],
                   'empty parameter name'),
    'non_ascii_name': (lambda w, v: [_param('größe_π_ノード', T.PARAMETER_DOUBLE,
                                            double_value=1.0)], [False], None),
    'megabyte_name': (lambda w, v: [_param(MEGABYTE, T.PARAMETER_DOUBLE, double_value=1.0)],
                      [False], None),
    'megabyte_string_value': (lambda w, v: [_param('base_frame', T.PARAMETER_STRING,
                                                   string_value=MEGABYTE)], [False],
                              'read-only'),
    'megabyte_string_for_a_double': (lambda w, v: [_param(w, T.PARAMETER_STRING,
                                                          string_value=MEGABYTE)],
                                     [False], None),
    'huge_string_array': (lambda w, v: [_param('leg_names', T.PARAMETER_STRING_ARRAY,
                                               string_array_value=['ü' * 1000] * 1000)],
                          [False], None),
    'read_only_mechanism_parameter': (lambda w, v: [_param(
        'leg_min_length', T.PARAMETER_DOUBLE_ARRAY,
        double_array_value=array.array('d', [0.0] * 6))], [False], 'read-only'),
    'bad_then_good_in_one_request': (lambda w, v: [_param(w, 99), _param(
        w, T.PARAMETER_DOUBLE, double_value=v)], [False, True], 'unknown parameter type 99'),
    'many_parameters': (lambda w, v: [_param(f'p{k}', k % 12, double_value=float(k))
                                      for k in range(300)], [False] * 300, None),
}
ATOMIC_CASES = {
    'atomic_type_99_with_a_good_one': (lambda w, v: [_param(w, T.PARAMETER_DOUBLE,
                                                            double_value=v), _param(w, 99)],
                                       'unknown parameter type 99'),
    'atomic_stray_field': (lambda w, v: [_param(w, T.PARAMETER_DOUBLE, double_value=v,
                                                string_array_value=['a'])],
                           'string_array_value is filled'),
    'atomic_empty_name': (lambda w, v: [_param('', T.PARAMETER_DOUBLE, double_value=1.0)],
                          'empty parameter name'),
}


class Client:
    """Raw parameter-service clients of one node, driven by a spin function."""

    def __init__(self, node, prefix, spin_until):
        self.node, self.prefix, self.spin_until = node, prefix, spin_until
        self.clients = {}

    def call(self, srv_type, service, request, timeout=10.0):
        key = (srv_type, service)
        if key not in self.clients:
            client = self.node.create_client(srv_type, f'{self.prefix}/{service}')
            assert self.spin_until(client.service_is_ready, 30.0), f'{service} not found'
            self.clients[key] = client
        future = self.clients[key].call_async(request)
        assert self.spin_until(future.done, timeout), f'no answer from {service}'
        return future.result()

    def set_parameters(self, params):
        return self.call(SetParameters, 'set_parameters',
                         SetParameters.Request(parameters=params)).results

    def get(self, names):
        return self.call(GetParameters, 'get_parameters',
                         GetParameters.Request(names=names)).values

    def expect_good_set(self, name, value):
        """Check that a well-formed set and get of the writable parameter work."""
        results = self.set_parameters([_param(name, T.PARAMETER_DOUBLE, double_value=value)])
        assert [r.successful for r in results] == [True], results
        got = self.get([name])
        assert len(got) == 1 and got[0].type == T.PARAMETER_DOUBLE
        assert got[0].double_value == value
        listed = self.call(ListParameters, 'list_parameters', ListParameters.Request()).result
        assert name in listed.names
        assert not set(listed.names) & set(ODD_NAMES + [MEGABYTE]), 'a bad name was declared'


def _check_set(client, name, value, case):
    params, expected, reason = SET_CASES[case]
    results = client.set_parameters(params(name, value))
    assert [r.successful for r in results] == expected, [r.reason[:200] for r in results]
    if reason is not None:
        assert reason in results[0].reason, results[0].reason[:300]
    assert all(r.reason for r, ok in zip(results, expected) if not ok)
    assert all(len(r.reason) < 2_000_000 for r in results)


def _check_atomic(client, name, value, case):
    params, reason = ATOMIC_CASES[case]
    result = client.call(SetParametersAtomically, 'set_parameters_atomically',
                         SetParametersAtomically.Request(parameters=params(name, value))).result
    assert not result.successful and result.reason
    if reason is not None:
        assert reason in result.reason, result.reason[:300]


def _check_queries(client, name, value):
    """get/describe/list/get_types with odd names, prefixes and depths are answered."""
    for names in ([], ODD_NAMES, [name] + ODD_NAMES, [MEGABYTE], [name] * 500):
        got = client.get(names)
        assert len(got) in (0, len(names))
        described = client.call(DescribeParameters, 'describe_parameters',
                                DescribeParameters.Request(names=names)).descriptors
        assert len(described) in (0, len(names))
        types = client.call(GetParameterTypes, 'get_parameter_types',
                            GetParameterTypes.Request(names=names)).types
        assert len(types) in (0, len(names))
    for prefixes, depth in (([], 0), ([''], 2 ** 64 - 1), (ODD_NAMES, 1), ([MEGABYTE], 0),
                            (['qos_overrides', 'qos_overrides.'], 3)):
        listed = client.call(ListParameters, 'list_parameters',
                             ListParameters.Request(prefixes=prefixes, depth=depth)).result
        assert all(isinstance(n, str) for n in listed.names)
    listed = client.call(ListParameters, 'list_parameters', ListParameters.Request()).result
    assert name in listed.names


CASES = ([pytest.param('set', c, id=c) for c in SET_CASES]
         + [pytest.param('atomic', c, id=c) for c in ATOMIC_CASES]
         + [pytest.param('queries', None, id='queries')])


def _run_case(client, node_name, what, case):
    name, value = WRITABLE[node_name]
    if what == 'set':
        _check_set(client, name, value, case)
    elif what == 'atomic':
        _check_atomic(client, name, value, case)
    else:
        _check_queries(client, name, value)
    client.expect_good_set(name, value)


# -- the nodes in processes of their own ---------------------------------------------------


class Remote:
    """
    The five nodes in other processes, one namespace each, and a client node in this one.

    :param bringup: one ``stewart_bringup`` process running the five (the namespaces by
        node-name remaps), else one console script each.
    """

    def __init__(self, bringup: bool):
        self.prefix = '/b' if bringup else ''
        if bringup:
            remaps = [a for name in WRITABLE for a in ('-r', f'{name}:__ns:=/b/{name[:-5]}')]
            process = NodeProcess('stewart_bringup', [
                '--params-file', str(CONFIG), '--nodes', *WRITABLE, '--ros-args', *remaps],
                tag='parameter_service_bringup')
            self.processes = dict.fromkeys(WRITABLE, process)
        else:
            self.processes = {name: NodeProcess(name, [
                '--ros-args', '--params-file', str(CONFIG), '-r', f'__ns:=/{name[:-5]}'],
                tag=f'parameter_service_{name}') for name in WRITABLE}
        self.context = Context()
        rclpy.init(context=self.context)
        self.node = Node('parameter_prober', context=self.context)
        self.executor = make_executor('single', self.context)
        self.executor.add_node(self.node)
        self.clients = {name: Client(self.node, f'{self.namespace(name)}/{name}',
                                     self.spin_until) for name in WRITABLE}

    def namespace(self, name) -> str:
        """Return the namespace of a node."""
        return f'{self.prefix}/{name[:-5]}'.replace('//', '/')

    def spin_until(self, predicate, timeout):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not predicate():
            self.executor.spin_once(timeout_sec=0.01)
        return bool(predicate())

    def alive(self, name) -> bool:
        """Tell whether the process of the node still runs."""
        return self.processes[name].alive()

    def assert_clean(self, name) -> None:
        """Check that the process still runs and printed no traceback and no FATAL."""
        process = self.processes[name]
        assert process.alive()
        assert not UNCLEAN.search(process.output()), process.output()[-3000:]

    def close(self):
        codes = {name: p.stop() for name, p in self.processes.items()}   # shared: once
        self.executor.remove_node(self.node)
        self.node.destroy_node()
        self.executor.shutdown()
        rclpy.shutdown(context=self.context)
        return codes


def _answers(node, spin_until, prefix, node_name):
    """Check that a node answers its next good message correctly (independent reference)."""
    topics = {
        'ik_node': (PoseStamped, 'target_pose', pose_msg(HOME, IDENTITY), JointState,
                    'leg_lengths'),
        'fk_node': (JointState, 'joint_states', joint_state(MECHANISM.actuator_names,
                                                            MECHANISM.home_actuators()),
                    PoseStamped, 'estimated_pose'),
        'dynamics_node': (MultiDOFJointTrajectory, 'desired_trajectory',
                          trajectory_msg([HOME], [IDENTITY]), JointState, 'leg_forces'),
        'sim_node': (Float64MultiArray, 'leg_length_commands',
                     Float64MultiArray(data=(MECHANISM.home_actuators() + 0.01).tolist()),
                     JointState, 'joint_states'),
        'marker_node': (PoseStamped, 'estimated_pose', pose_msg(HOME, IDENTITY), MarkerArray,
                        'markers'),
    }
    in_type, in_topic, msg, out_type, out_topic = topics[node_name]
    inbox = []
    sub = node.create_subscription(out_type, f'{prefix}/{out_topic}', inbox.append, 10)
    pub = node.create_publisher(in_type, f'{prefix}/{in_topic}', 10)
    try:
        assert spin_until(lambda: pub.get_subscription_count() >= 1, 30.0)

        def answered():
            if not inbox:
                pub.publish(msg)
                spin_until(lambda: bool(inbox), 0.2)
            return _correct(node_name, inbox)
        assert spin_until(answered, 10.0), inbox[-1:] if inbox else 'nothing'
    finally:
        node.destroy_subscription(sub)
        node.destroy_publisher(pub)


def _correct(node_name, inbox):
    if not inbox:
        return False
    msg = inbox[-1]
    if node_name == 'ik_node':
        return np.allclose(msg.position, MECHANISM.home_actuators(), atol=1e-12)
    if node_name == 'fk_node':
        p = msg.pose.position
        return np.allclose([p.x, p.y, p.z], HOME, atol=1e-9)
    if node_name == 'dynamics_node':
        expected = reference_forces('hexapod', [HOME], [IDENTITY])[0]
        assert_allclose(msg.effort, expected, rtol=1e-9)
        return True
    if node_name == 'sim_node':
        return np.allclose(msg.position, MECHANISM.home_actuators() + 0.01, atol=1e-9)
    points = [v for m in msg.markers for pt in m.points for v in (pt.x, pt.y, pt.z)]
    return bool(points) and all(np.isfinite(points))


# -- the same nodes in this process -------------------------------------------------------


class Local:
    """The five nodes and a client node in one private context, one resilient spin."""

    def __init__(self, executor):
        self.context = Context()
        rclpy.init(context=self.context)
        self.nodes = [node_class(name)(context=self.context, namespace=f'/{name[:-5]}',
                                       parameter_overrides=overrides(CONFIG))
                      for name in WRITABLE]
        self.node = Node('parameter_prober', context=self.context)
        self.spin = ResilientSpin(make_executor(executor, self.context),
                                  self.nodes + [self.node])
        self.clients = {name: Client(self.node, f'{self.namespace(name)}/{name}',
                                     self.spin_until) for name in WRITABLE}

    def namespace(self, name) -> str:
        """Return the namespace of a node."""
        return f'/{name[:-5]}'

    def spin_until(self, predicate, timeout):
        self.spin.spin(until=predicate, duration=timeout, timeout_sec=0.01)
        return bool(predicate())

    def alive(self, name) -> bool:
        """Tell whether the node is up: in this process, always (no exception escaped)."""
        return not self.spin.stopping

    def assert_clean(self, name) -> None:
        """Check that no exception had to be caught: every request was refused by a check."""
        assert self.spin.errors.count == 0

    def close(self):
        self.spin.shutdown()
        for node in self.nodes + [self.node]:
            node.destroy_node()
        rclpy.shutdown(context=self.context)


@pytest.fixture(scope='module', params=['processes', 'bringup', 'events', 'single'])
def nodes(request):
    """Return the five nodes: in processes of their own, in stewart_bringup, or here."""
    under_test = Remote(request.param == 'bringup') if request.param in (
        'processes', 'bringup') else Local(request.param)
    try:
        yield under_test
    finally:
        under_test.close()


@pytest.mark.parametrize('node_name', list(WRITABLE))
@pytest.mark.parametrize('what, case', CASES)
def test_node_answers_a_malformed_request_and_goes_on(nodes, node_name, what, case):
    _run_case(nodes.clients[node_name], node_name, what, case)
    assert nodes.alive(node_name)


@pytest.mark.parametrize('node_name', list(WRITABLE))
def test_node_answers_its_next_message_and_printed_no_traceback(nodes, node_name):
    _answers(nodes.node, nodes.spin_until, nodes.namespace(node_name), node_name)
    nodes.assert_clean(node_name)


@pytest.mark.parametrize('node_name', list(WRITABLE))
def test_every_listed_parameter_has_a_value_as_ros2_param_dump_reads_them(nodes, node_name):
    """One get of every listed name answers every one (an unset one would empty the reply)."""
    client = nodes.clients[node_name]
    names = client.call(ListParameters, 'list_parameters', ListParameters.Request()).result.names
    got = client.get(list(names))
    assert len(names) > 10 and len(got) == len(names)
    unset = [n for n, v in zip(names, got) if v.type == T.PARAMETER_NOT_SET]
    assert not unset
