# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
ik_node in a subprocess, fk_node and the probe here: the closed chain over DDS on loopback.

The subprocess shares this test run's private ``ROS_DOMAIN_ID`` (set by conftest) and stays
on loopback (``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``); its logs go under ``build/``.
"""

import os
import signal
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation
from std_srvs.srv import Trigger

from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.nodes.fk_node import FKNode
from support.hardening import pose_msg
from support.mechanisms import CONFIG_DIR, ROOT
from support.ros_harness import RosHarness

HEXAPOD_FILE = CONFIG_DIR / 'hexapod.yaml'
HEXAPOD = geometry_from_file(HEXAPOD_FILE)
LOG_DIR = ROOT / 'build' / 'ros_log' / 'two_process'


def start_ik_node():
    """Start ``ik_node`` in its own process, publishing its lengths on ``joint_states``."""
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               ROS_DOMAIN_ID=os.environ['ROS_DOMAIN_ID'], ROS_LOG_DIR=str(LOG_DIR),
               PYTHONPATH=os.pathsep.join(filter(None, [str(ROOT),
                                                        os.environ.get('PYTHONPATH')])))
    LOG_DIR.mkdir(parents=True, exist_ok=True)
    with open(LOG_DIR / 'ik_node.out', 'ab') as log:
        return subprocess.Popen(
            [sys.executable, '-m', 'stewart_ros.nodes.ik_node', '--ros-args', '--params-file',
             str(HEXAPOD_FILE), '-r', 'leg_lengths:=joint_states'],
            cwd=ROOT, env=env, stdout=log, stderr=subprocess.STDOUT)


def stop(process, timeout=5.0):
    """Stop a process: SIGINT, then kill after ``timeout`` s; return its exit code."""
    if process.poll() is None:
        process.send_signal(signal.SIGINT)
        try:
            process.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            process.kill()
            process.wait(timeout=timeout)
    return process.returncode


def _fk_levels(diagnostics):
    return [s.level for a in diagnostics for s in a.status if 'forward kinematics' in s.name]


def test_targets_come_back_as_estimated_poses_through_a_second_process():
    process = start_ik_node()
    try:
        with RosHarness() as ros:
            fk = ros.add(FKNode, HEXAPOD_FILE, fk_stale_timeout=0.3, diagnostics_period=0.1)
            target = ros.probe.create_publisher(PoseStamped, 'target_pose', 10)
            poses = ros.collect(PoseStamped, 'estimated_pose')
            diagnostics = ros.collect(DiagnosticArray, '/diagnostics')
            stamp = [100.0]

            def connected():
                return (target.get_subscription_count() >= 1
                        and fk.count_publishers('joint_states') >= 1)

            def send_and_check(k):
                """Publish the k-th target and check the pose that comes back."""
                p = HEXAPOD.home_position + [0.0005 * k, -0.0003 * k, 0.0004 * k]
                q = Rotation.from_rotvec([0.0008 * k, -0.0005 * k, 0.0006 * k]).as_quat()
                stamp[0] += 0.01
                sec = int(stamp[0])
                nanosec = int(round((stamp[0] - sec) * 1e9))
                count = len(poses)
                target.publish(pose_msg(p, q, sec=sec, nanosec=nanosec))
                assert ros.wait_for(lambda: len(poses) > count, timeout=5.0), \
                    f'no estimated pose for target {k}'
                msg = poses[-1]
                assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (sec, nanosec)
                got = msg.pose.position
                assert_allclose([got.x, got.y, got.z], p, atol=1e-9)
                o = msg.pose.orientation
                assert abs(abs(np.dot([o.x, o.y, o.z, o.w], q)) - 1.0) < 1e-12

            assert ros.wait_for(connected, timeout=30.0), 'ik_node process not discovered'
            for k in range(5):
                send_and_check(k)
            assert ros.wait_for(lambda: _fk_levels(diagnostics)[-1] < DiagnosticStatus.ERROR)

            # Nothing arrives any more: the FK reports STALE.
            assert ros.wait_for(lambda: _fk_levels(diagnostics)[-1] == DiagnosticStatus.STALE,
                                timeout=3.0)
            # reacquire forgets the pose; the next measurement acquires it again.
            client = ros.probe.create_client(Trigger, 'reacquire')
            assert client.wait_for_service(timeout_sec=5.0)
            future = client.call_async(Trigger.Request())
            ros.executor.spin_until_future_complete(future, timeout_sec=5.0)
            assert future.done() and future.result().success
            assert not fk.tracker.acquired
            send_and_check(5)
            assert fk.tracker.acquired

            # The upstream process stops (cleanly, exit code 0) and a new one starts.
            assert stop(process) == 0
            assert ros.wait_for(lambda: _fk_levels(diagnostics)[-1] == DiagnosticStatus.STALE,
                                timeout=3.0)
            process = start_ik_node()
            assert ros.wait_for(connected, timeout=30.0), 'restarted ik_node not discovered'
            for k in range(6, 9):
                send_and_check(k)
            assert ros.wait_for(lambda: _fk_levels(diagnostics)[-1] in (
                DiagnosticStatus.OK, DiagnosticStatus.WARN))
    finally:
        stop(process)
