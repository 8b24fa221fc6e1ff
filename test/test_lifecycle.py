# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Managed nodes through their lifecycle services (in one process, over DDS).

Each node of the suite, managed, is walked through its states by ``change_state`` and
``get_state`` (as a lifecycle manager does): unconfigured it has what a bare rclpy
lifecycle node has and nothing else; configured it has exactly what the unmanaged node has;
cleanup and shutdown take it back. Transitions the state does not have are refused and the
node goes on answering. While inactive a node publishes no command, force, estimate or
marker although its inputs arrive (counted on a probe), answers its queries, and says its
state on /diagnostics; activated it commands, deactivated it stops at once. The
deactivation contract (``prepare_to_deactivate``) is checked with a node that refuses.
"""

import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Transform, Vector3
import pytest
from rclpy.lifecycle import LifecycleNode
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.bringup import node_class, NODES
from stewart_ros.core.params import load_params_file
from stewart_ros.core.registry import mechanism_from_parameters
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.nodes.lifecycle import managed_class
from support.lifecycle import LifecycleClient, WALK
from support.mechanisms import CONFIG_DIR
from support.ros_harness import RosHarness
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
from visualization_msgs.msg import MarkerArray

CONFIG = CONFIG_DIR / 'hexapod.yaml'
MECHANISM = mechanism_from_parameters(load_params_file(CONFIG))


def _entities(node) -> set:
    """``(kind, name relative to the node, type)`` of every endpoint and timer of a node."""
    ns = f'{node.get_namespace().rstrip("/")}/'
    own = f'{ns}{node.get_name()}/'

    def relative(full):
        if full.startswith(own):
            return '~/' + full[len(own):]
        return full[len(ns):] if full.startswith(ns) and ns != '/' else full
    out = {('pub', relative(p.topic_name), p.msg_type.__name__) for p in node.publishers}
    out |= {('sub', relative(s.topic_name), s.msg_type.__name__) for s in node.subscriptions}
    out |= {('service', relative(node.resolve_service_name(s.srv_name)), s.srv_type.__name__)
            for s in node.services}
    out |= {('timer', t.timer_period_ns) for t in node.timers}
    return out


def _home_pose() -> PoseStamped:
    msg = PoseStamped()
    msg.header.frame_id = 'base'
    x, y, z, qx, qy, qz, qw = load_params_file(CONFIG)['home_pose']
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = x, y, z
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = qx, qy, qz, qw
    return msg


def _home_lengths() -> JointState:
    return JointState(name=list(MECHANISM.actuator_names),
                      position=[float(v) for v in MECHANISM.home_actuators()])


def _home_trajectory() -> MultiDOFJointTrajectory:
    pose = _home_pose().pose
    point = MultiDOFJointTrajectoryPoint(transforms=[Transform(
        translation=Vector3(x=pose.position.x, y=pose.position.y, z=pose.position.z),
        rotation=pose.orientation)])
    return MultiDOFJointTrajectory(points=[point])


@pytest.mark.parametrize('name', list(NODES))
def test_every_node_walks_its_states_in_order(name):
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        bare = LifecycleNode('bare', namespace='bare', context=ros.context)
        ros.nodes.append(bare)
        plain = ros.add(node_class(name), CONFIG, namespace='plain')
        node = ros.add(managed_class(node_class(name)), CONFIG, namespace='managed')
        path = f'/managed/{name}'
        unconfigured = _entities(node)
        assert unconfigured == _entities(bare), 'unconfigured: only the lifecycle services'
        assert lifecycle.state(path) == 'unconfigured'
        for label, goal in WALK:
            assert lifecycle.change(path, label), (label, node.lifecycle_state)
            assert lifecycle.state(path) == goal
            if goal in ('inactive', 'active'):
                # Configured: what the unmanaged node has, and the lifecycle services.
                assert _entities(node) == _entities(plain) | unconfigured, goal
                assert node.params.managed is True
            else:
                assert _entities(node) == unconfigured, goal
                assert not hasattr(node, 'params')


def test_transitions_out_of_order_are_refused_and_the_node_answers():
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        ros.add(managed_class(IKNode), CONFIG)
        path = '/ik_node'
        for label in ('activate', 'deactivate', 'cleanup'):
            assert not lifecycle.change(path, label), label
            assert lifecycle.state(path) == 'unconfigured'
        assert not lifecycle.change(path, transition_id=3)          # activate, by id
        assert not lifecycle.change(path, label='no such transition')
        assert lifecycle.change(path, 'configure')
        reachability = ros.collect(DiagnosticArray, 'reachability')
        check = ros.probe.create_publisher(PoseStamped, 'check_pose', 10)
        for label in ('configure', 'deactivate'):
            assert not lifecycle.change(path, label), label
            assert lifecycle.state(path) == 'inactive'
        assert ros.wait_for_subscribers(check)
        check.publish(_home_pose())
        assert ros.wait_for(lambda: reachability), 'inactive: check_pose not answered'
        assert lifecycle.change(path, 'activate')
        for label in ('activate', 'configure', 'cleanup'):
            assert not lifecycle.change(path, label), label
            assert lifecycle.state(path) == 'active'
        assert lifecycle.change(path, 'shutdown')
        for label in ('configure', 'activate', 'cleanup', 'shutdown'):
            assert not lifecycle.change(path, label), label
            assert lifecycle.state(path) == 'finalized'


#: node, input topic and message, command output topic and type.
INPUT_OUTPUT = {
    'ik_node': ('target_pose', _home_pose, 'leg_length_commands', Float64MultiArray),
    'dynamics_node': ('desired_trajectory', _home_trajectory, 'leg_force_commands',
                      Float64MultiArray),
    'fk_node': ('joint_states', _home_lengths, 'estimated_pose', PoseStamped),
    'marker_node': ('estimated_pose', _home_pose, 'markers', MarkerArray),
    'sim_node': ('leg_length_commands', lambda: Float64MultiArray(
        data=[float(v) for v in MECHANISM.home_actuators()]), 'joint_states', JointState),
}


def _status(diagnostics, name):
    statuses = [s for a in diagnostics for s in a.status if s.name.startswith(f'{name}:')]
    return statuses[-1] if statuses else None


@pytest.mark.parametrize('name', list(INPUT_OUTPUT))
def test_inactive_publishes_nothing_a_controller_acts_on(name):
    topic, make_input, output, out_type = INPUT_OUTPUT[name]
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        node = ros.add(managed_class(node_class(name)), CONFIG)
        path = f'/{name}'
        outputs = ros.collect(out_type, output)
        diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
        source = ros.probe.create_publisher(type(make_input()), topic, 10)
        assert lifecycle.change(path, 'configure')
        assert ros.wait_for_subscribers(source)

        def feed(seconds):
            deadline = time.monotonic() + seconds
            while time.monotonic() < deadline:
                msg = make_input()
                if hasattr(msg, 'header'):
                    msg.header.stamp = ros.probe.get_clock().now().to_msg()
                source.publish(msg)
                ros.spin_for(0.02)
        feed(1.2)
        assert outputs == [], f'inactive {name} published {len(outputs)} on {output}'
        status = _status(diagnostics, name)
        assert status is not None and status.message.startswith('inactive: '), status
        assert {kv.key: kv.value for kv in status.values}['lifecycle_state'] == 'inactive'
        assert node.lifecycle_values()['inputs_ignored_while_inactive'] > 0 or \
            name == 'fk_node'           # the tracker follows joint_states while inactive
        assert lifecycle.change(path, 'activate')
        feed(0.6)
        assert outputs, f'active {name} published nothing on {output}'
        status = _status(diagnostics, name)
        assert {kv.key: kv.value for kv in status.values}['lifecycle_state'] == 'active'
        assert lifecycle.change(path, 'deactivate')
        count = len(outputs)
        feed(0.6)
        assert len(outputs) == count, f'{name} published after the deactivation'


def test_ik_answers_queries_while_inactive_and_stops_commanding_at_once():
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        ros.add(managed_class(IKNode), CONFIG)
        lengths = ros.collect(JointState, 'leg_lengths')
        reachability = ros.collect(DiagnosticArray, 'reachability')
        target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        check = ros.probe.create_publisher(PoseStamped, 'check_pose', 10)
        assert lifecycle.change('/ik_node', 'configure')
        assert ros.wait_for_subscribers(target) and ros.wait_for_subscribers(check)
        check.publish(_home_pose())
        assert ros.wait_for(lambda: reachability)
        assert reachability[-1].status[0].message == 'reachable'
        assert lifecycle.change('/ik_node', 'activate')

        def send():
            msg = _home_pose()
            msg.header.stamp = ros.probe.get_clock().now().to_msg()
            target.publish(msg)
        for _ in range(20):
            send()
            ros.spin_for(0.01)
        assert ros.wait_for(lambda: lengths)
        assert lifecycle.change('/ik_node', 'deactivate')
        stopped = ros.probe.get_clock().now().nanoseconds
        for _ in range(30):
            send()
            ros.spin_for(0.01)
        late = [m for m in lengths if m.header.stamp.sec * 10**9 + m.header.stamp.nanosec
                > stopped]
        assert late == [], 'a target sent after the deactivation was commanded'


class _Moving(IKNode):
    """An ik node in the middle of a move: refuses to deactivate until told it is at rest."""

    refusal = 'a move is in progress; call stop and deactivate at rest'
    __module__ = IKNode.__module__      # a node's name and parameter set follow its module

    def prepare_to_deactivate(self):
        return self.refusal


def test_deactivation_waits_for_prepare_to_deactivate():
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        node = ros.add(managed_class(_Moving), CONFIG)
        commands = ros.collect(Float64MultiArray, 'leg_length_commands')
        target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
        assert lifecycle.change('/ik_node', 'configure')
        assert lifecycle.change('/ik_node', 'activate')
        assert ros.wait_for_subscribers(target)
        assert not lifecycle.change('/ik_node', 'deactivate')
        assert lifecycle.state('/ik_node') == 'active'
        target.publish(_home_pose())
        assert ros.wait_for(lambda: commands), 'refused deactivation: still commanding'
        node.refusal = None
        assert lifecycle.change('/ik_node', 'deactivate')
        assert lifecycle.state('/ik_node') == 'inactive'


def test_parameters_set_while_unconfigured_are_checked_at_configure_and_kept_by_cleanup():
    with RosHarness() as ros:
        lifecycle = LifecycleClient(ros)
        node = ros.add(managed_class(IKNode), CONFIG)
        path = '/ik_node'
        assert not lifecycle.set_parameters(path, managed=False)[0].successful
        assert lifecycle.set_parameters(path, leg_max_length=[0.4] * 6)[0].successful
        assert not lifecycle.change(path, 'configure')
        assert lifecycle.state(path) == 'unconfigured'
        assert list(node.get_parameter('leg_max_length').value) == [0.4] * 6
        assert lifecycle.set_parameters(path, leg_max_length=[0.72] * 6)[0].successful
        assert lifecycle.set_parameters(path, leg_max_lenght=[0.72] * 6)[0].successful
        assert not lifecycle.change(path, 'configure'), 'a misspelled name is refused'
        assert lifecycle.set_parameters(path, leg_max_lenght=None)[0].successful  # removed
        assert lifecycle.change(path, 'configure')
        assert node.params.leg_max_length == (0.72,) * 6
        assert not lifecycle.set_parameters(path, leg_max_length=[0.8] * 6)[0].successful, \
            'read-only once configured'
        assert lifecycle.set_parameters(path, quaternion_tolerance=0.01)[0].successful
        assert lifecycle.change(path, 'cleanup')
        assert lifecycle.change(path, 'configure')
        assert node.params.leg_max_length == (0.72,) * 6
        assert node.params.quaternion_tolerance == 0.01
