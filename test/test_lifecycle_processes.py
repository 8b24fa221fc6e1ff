# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Managed nodes in processes of their own, driven over DDS through their lifecycle services.

* ``stewart_bringup --managed`` brings every node up unconfigured (no topic of the suite in
  the graph), and SIGINT ends it cleanly with its nodes in every state at once.
* ``ik_node --ros-args -p managed:=true`` (or ``managed: true`` in a params file) starts
  managed; SIGINT ends it cleanly (exit code 0, no traceback, no FATAL) in each state.
* A params file that the unmanaged start refuses (its FATAL line) fails the managed node's
  configure with the same text; the node stays up, and configures once the parameter is
  set right.
* An active managed ``ik_node`` answers a target within the latency of an unmanaged one,
  both measured in the same run (the ratio of the medians, with a generous bound).
"""

import re
import signal
import statistics
import time

from geometry_msgs.msg import PoseStamped
from rclpy.qos import QoSProfile, ReliabilityPolicy
from sensor_msgs.msg import JointState

from stewart_ros.bringup import NODES
from stewart_ros.core.params import load_params_file
from support.lifecycle import LifecycleClient
from support.mechanisms import CONFIG_DIR
from support.node_processes import NodeProcess, unclean_end
from support.ros_harness import RosHarness

CONFIG = CONFIG_DIR / 'hexapod.yaml'
RUNNING = r'\[stewart_bringup\]: running '
UNCONFIGURED = r'managed node, unconfigured'
#: Round trips per node in the latency comparison, and the bound on the ratio of medians.
ROUND_TRIPS = 300
LATENCY_RATIO = 2.0
#: What every node has in the graph besides its own topics.
ROS_TOPICS = {'/rosout', '/parameter_events'}


def _target(z: float, stamp_ns: int) -> PoseStamped:
    msg = PoseStamped()
    msg.header.frame_id = 'base'
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.pose.position.z = z
    msg.pose.orientation.w = 1.0
    return msg


def test_bringup_managed_starts_unconfigured_and_stops_cleanly_in_every_state():
    process = NodeProcess('stewart_bringup', [
        '--params-file', str(CONFIG), '--managed', '--nodes', *NODES, '--ros-args', '-r',
        '__ns:=/lc_bringup'], tag='lifecycle_bringup')
    try:
        assert process.wait_for_output(RUNNING, timeout=60.0), process.output()[-2000:]
        with RosHarness() as ros:
            lifecycle = LifecycleClient(ros)
            for name in NODES:
                assert lifecycle.state(f'/lc_bringup/{name}') == 'unconfigured', name
                assert ros.wait_for(lambda: (name, '/lc_bringup') in
                                    ros.probe.get_node_names_and_namespaces()), name
                topics = {t for t, _ in ros.probe.get_publisher_names_and_types_by_node(
                    name, '/lc_bringup')}
                # the lifecycle's own transition_event: nothing of the suite
                assert topics <= ROS_TOPICS | {f'/lc_bringup/{name}/transition_event'}, topics
                assert not ros.probe.get_subscriber_names_and_types_by_node(
                    name, '/lc_bringup'), name
            walk = {'ik_node': ['configure'], 'fk_node': ['configure', 'activate'],
                    'dynamics_node': ['configure', 'activate'], 'sim_node': ['shutdown'],
                    'marker_node': []}
            for name, labels in walk.items():
                for label in labels:
                    assert lifecycle.change(f'/lc_bringup/{name}', label), (name, label)
            states = {name: lifecycle.state(f'/lc_bringup/{name}') for name in NODES}
        assert set(states.values()) == {'unconfigured', 'inactive', 'active', 'finalized'}
        assert process.alive()
        verdict = unclean_end(process, process.stop(signal.SIGINT, timeout=10.0))
    finally:
        process.stop(signal.SIGKILL)
    assert not verdict, verdict


def test_a_node_started_managed_stops_cleanly_on_sigint_in_each_state(tmp_path):
    section = tmp_path / 'managed.yaml'
    # rcl's rule: "ik_node:" is the node /ik_node only; "/**/ik_node:" in any namespace.
    section.write_text('/**/ik_node:\n  ros__parameters:\n    managed: true\n')
    walks = {'unconfigured': [], 'inactive': ['configure'], 'active': ['configure', 'activate'],
             'finalized': ['configure', 'shutdown']}
    processes = {}
    for state in walks:
        # managed from the command line, or (finalized) from the node's section of a file
        managed = ['--params-file', str(section)] if state == 'finalized' else \
            ['-p', 'managed:=true']
        processes[state] = NodeProcess('ik_node', [
            '--ros-args', '--params-file', str(CONFIG), *managed, '-r',
            f'__ns:=/lc_{state}'], tag=f'lifecycle_ik_{state}')
    try:
        for process in processes.values():
            assert process.wait_for_output(UNCONFIGURED), process.output()[-2000:]
        with RosHarness() as ros:
            lifecycle = LifecycleClient(ros)
            for state, labels in walks.items():
                for label in labels:
                    assert lifecycle.change(f'/lc_{state}/ik_node', label), (state, label)
                assert lifecycle.state(f'/lc_{state}/ik_node') == state
        for process in processes.values():
            process.process.send_signal(signal.SIGINT)
        verdicts = {state: unclean_end(p, p.stop(None, timeout=10.0))
                    for state, p in processes.items()}
    finally:
        for process in processes.values():
            process.stop(signal.SIGKILL)
    assert not any(verdicts.values()), verdicts


def _line(process, level: str) -> str:
    match = re.search(rf'\[{level}\] \[[0-9.]+\] \[[\w.]*ik_node\]: (.*)', process.output())
    assert match, process.output()[-2000:]
    return match.group(1).strip()


def test_configure_fails_on_a_bad_params_file_as_the_start_up_does_then_succeeds(tmp_path):
    bad = tmp_path / 'bad.yaml'
    params = dict(load_params_file(CONFIG), leg_max_length=[0.4] * 6)
    bad.write_text('/**:\n  ros__parameters:\n' + ''.join(
        f'    {k}: {v!r}\n'.replace("'", '"') for k, v in params.items()))
    plain = NodeProcess('ik_node', ['--ros-args', '--params-file', str(bad), '-r',
                                    '__ns:=/lc_bad_plain'], tag='lifecycle_bad_plain')
    managed = NodeProcess('ik_node', ['--ros-args', '--params-file', str(bad), '-p',
                                      'managed:=true', '-r', '__ns:=/lc_bad'],
                          tag='lifecycle_bad_managed')
    try:
        assert plain.stop(None, timeout=60.0) == 1, plain.output()[-2000:]
        fatal = _line(plain, 'FATAL')
        assert 'leg_max_length' in fatal, fatal
        assert managed.wait_for_output(UNCONFIGURED), managed.output()[-2000:]
        with RosHarness() as ros:
            lifecycle = LifecycleClient(ros)
            assert not lifecycle.change('/lc_bad/ik_node', 'configure')
            assert lifecycle.state('/lc_bad/ik_node') == 'unconfigured'
            assert managed.wait_for_output(r'\[ERROR\]')
            assert _line(managed, 'ERROR') == fatal
            result, = lifecycle.set_parameters('/lc_bad/ik_node', leg_max_length=[0.7] * 6)
            assert result.successful, result.reason
            assert lifecycle.change('/lc_bad/ik_node', 'configure')
            assert lifecycle.change('/lc_bad/ik_node', 'activate')
            lengths = ros.collect(JointState, '/lc_bad/leg_lengths')
            target = ros.probe.create_publisher(PoseStamped, '/lc_bad/target_pose', 10)
            assert ros.wait_for_subscribers(target)
            target.publish(_target(0.55, 1))
            assert ros.wait_for(lambda: lengths), 'configured after the fix: no command'
        verdict = unclean_end(managed, managed.stop(signal.SIGINT))
    finally:
        for process in (plain, managed):
            process.stop(signal.SIGKILL)
    assert not verdict, verdict


def test_an_active_managed_ik_node_answers_within_the_unmanaged_latency():
    namespaces = {'plain': [], 'managed': ['-p', 'managed:=true']}
    processes = {kind: NodeProcess('ik_node', ['--ros-args', '--params-file', str(CONFIG),
                                               *extra, '-r', f'__ns:=/lat_{kind}'],
                                   tag=f'lifecycle_latency_{kind}')
                 for kind, extra in namespaces.items()}
    try:
        with RosHarness() as ros:
            lifecycle = LifecycleClient(ros)
            assert lifecycle.change('/lat_managed/ik_node', 'configure')
            assert lifecycle.change('/lat_managed/ik_node', 'activate')
            qos = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)
            targets, answers = {}, {}
            for kind in namespaces:
                targets[kind] = ros.probe.create_publisher(PoseStamped,
                                                           f'/lat_{kind}/target_pose', qos)
                answers[kind] = ros.collect(JointState, f'/lat_{kind}/leg_lengths', qos)
                assert ros.wait_for_subscribers(targets[kind], timeout=30.0), kind
            times = {kind: [] for kind in namespaces}
            for k in range(1, ROUND_TRIPS + 1):
                for kind in namespaces:         # alternately: the same load for both
                    inbox = answers[kind]
                    start = time.perf_counter()
                    targets[kind].publish(_target(0.55 + 1e-5 * (k % 100), k))
                    assert ros.wait_for(lambda: inbox and inbox[-1].header.stamp.nanosec == k,
                                        timeout=5.0), (kind, k)
                    times[kind].append(time.perf_counter() - start)
        medians = {kind: statistics.median(t) for kind, t in times.items()}
        ratio = medians['managed'] / medians['plain']
        print(f'round trip target_pose -> leg_lengths, median of {ROUND_TRIPS}: unmanaged '
              f'{medians["plain"] * 1e6:.0f} us, managed (active) '
              f'{medians["managed"] * 1e6:.0f} us, ratio {ratio:.2f}')
        assert ratio < LATENCY_RATIO, medians
    finally:
        for process in processes.values():
            process.stop(signal.SIGINT)
