# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Inverse-kinematics benchmarks: one pose, a batch, and the IK node against a relay."""

from geometry_msgs.msg import PoseStamped
import numpy as np
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.benchmarks.latency import latency_rows, node_latency
from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.nodes.ik_node import IKNode
from stewart_ros.parameters import parameter_overrides


def _poses(geometry, n, seed=1):
    rng = np.random.default_rng(seed)
    P = geometry.home_position + rng.normal(0.0, 0.01, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (n, 3))).as_quat()
    return P, Q


def naive_lengths(geometry, p, q):
    """Baseline: the obvious numpy code for one pose (scipy rotation, array maths)."""
    R = Rotation.from_quat(q).as_matrix()
    return np.linalg.norm(p + geometry.platform_joints @ R.T - geometry.base_joints, axis=1)


def run(config, quick: bool = False) -> list:
    """Benchmark IK on the hexapod of ``config``; returns rows."""
    geometry = geometry_from_file(config)
    fast = ik.FastIK(geometry)
    P, Q = _poses(geometry, 1)
    x, y, z = P[0].tolist()
    qx, qy, qz, qw = Q[0].tolist()
    p, q = P[0], Q[0]
    t_naive = time_per_call(lambda: naive_lengths(geometry, p, q))
    t_fast = time_per_call(lambda: fast.lengths(x, y, z, qx, qy, qz, qw))
    rows = [
        Row('IK one pose (lengths)', t_fast * 1e6, 'us', 5.0, 'numpy+scipy', t_naive * 1e6),
        Row('IK one pose (lengths, limits)', time_per_call(
            lambda: fast.solve(x, y, z, qx, qy, qz, qw)) * 1e6, 'us', None, 'numpy+scipy',
            t_naive * 1e6),
        Row('IK one pose (full numpy solve)', time_per_call(
            lambda: ik.solve(geometry, p, Rotation.from_quat(q).as_matrix())) * 1e6, 'us'),
    ]
    n = 200_000 if quick else 2_000_000
    P, Q = _poses(geometry, n)
    batch = ik.BatchIK(geometry)
    rate = n / time_per_call(lambda: batch.lengths(P, Q), repeat=3 if quick else 5)
    loop_n = 2000
    loop_rate = loop_n / time_per_call(
        lambda: [naive_lengths(geometry, P[i], Q[i]) for i in range(loop_n)], repeat=3)
    rows.append(Row('IK batch (lengths)', rate, 'poses/s', 5e6, 'per-pose loop', loop_rate,
                    lower_is_better=False))
    rate_solve = n / time_per_call(lambda: ik.batch_solve(geometry, P, Q), repeat=3)
    rows.append(Row('IK batch (lengths, limits)', rate_solve, 'poses/s', None,
                    'per-pose loop', loop_rate, lower_is_better=False))
    rows.extend(node_rows(config, count=400 if quick else 2000))
    return rows


def node_rows(config, count: int) -> list:
    """Pose-to-lengths latency of ik_node next to a relay (same executor and messages)."""
    geometry = geometry_from_file(config)
    params = load_params_file(config)
    P, Q = _poses(geometry, count + 100)

    def make_input(k):
        msg = PoseStamped()
        msg.header.frame_id = geometry.base_frame
        i = k % len(P)
        msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = P[i].tolist()
        o = msg.pose.orientation
        o.x, o.y, o.z, o.w = Q[i].tolist()
        return msg

    names = list(geometry.leg_names)

    def relay_output():
        return JointState(name=names, position=[0.6] * 6)

    rows = []
    for executor in ('events', 'single'):
        node_lat, relay_lat = node_latency(
            lambda ctx: IKNode(context=ctx, parameter_overrides=parameter_overrides(params)),
            PoseStamped, 'target_pose', JointState, 'leg_lengths', make_input, relay_output,
            count=count, executor=executor)
        rows += latency_rows(f'ik_node pose->lengths ({executor} executor)', node_lat,
                             relay_lat, target_ratio=1.5)
    return rows
