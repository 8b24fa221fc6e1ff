# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Latency of fk_node and dynamics_node next to a bare relay (same executor and messages).

Measured with the events executor (what ``stewart_bringup`` uses); the single-threaded
executor's own overhead (about 2 ms a round trip with these nodes' parameter services in
the wait set) would hide the nodes' work, see the IK suite for both.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.benchmarks.latency import latency_rows, node_latency, STAMP_STEP_NS
from stewart_ros.core.hexapod import ik
from stewart_ros.core.params import load_params_file
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.dynamics_node import DynamicsNode
from stewart_ros.nodes.fk_node import FKNode
from stewart_ros.parameters import parameter_overrides
from stewart_ros.sim.motion import demo_motion


def _stream(geometry, count):
    """Poses of the demo motion sampled every STAMP_STEP_NS, and their leg lengths."""
    motion = demo_motion(geometry.home_position)
    samples = [motion.sample(k * STAMP_STEP_NS * 1e-9) for k in range(count)]
    lengths = [ik.leg_lengths(geometry, s.position, Rotation.from_quat(s.quaternion)
                              .as_matrix()) for s in samples]
    return samples, lengths


def fk_rows(config, label, count):
    """Lengths-to-pose latency of fk_node on one config."""
    from geometry_msgs.msg import PoseStamped
    from sensor_msgs.msg import JointState

    geometry = mechanism_from_file(config).geometry
    params = load_params_file(config)
    samples, lengths = _stream(geometry, count + 80)
    names = list(geometry.leg_names)
    s0 = samples[0]
    params['fk_initial_pose'] = np.r_[s0.position, s0.quaternion].tolist()

    def make_input(k):
        return JointState(name=names, position=lengths[k % len(lengths)].tolist())

    def relay_output():
        return PoseStamped()

    node_lat, relay_lat = node_latency(
        lambda ctx: FKNode(context=ctx, parameter_overrides=parameter_overrides(params)),
        JointState, 'joint_states', PoseStamped, 'estimated_pose', make_input, relay_output,
        count=count, executor='events')
    return latency_rows(f'fk_node lengths->pose ({label})', node_lat, relay_lat,
                        target_ratio=1.5)


def dynamics_rows(config, count):
    """Setpoint-to-forces latency of dynamics_node (one-point trajectories)."""
    from geometry_msgs.msg import Transform, Twist
    from sensor_msgs.msg import JointState
    from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

    geometry = mechanism_from_file(config).geometry
    params = load_params_file(config)
    samples, _ = _stream(geometry, count + 80)
    names = list(geometry.leg_names)

    def make_input(k):
        s = samples[k % len(samples)]
        tf = Transform()
        tf.translation.x, tf.translation.y, tf.translation.z = s.position.tolist()
        r = tf.rotation
        r.x, r.y, r.z, r.w = s.quaternion.tolist()
        v, a = Twist(), Twist()
        v.linear.x, v.linear.y, v.linear.z = s.twist[:3].tolist()
        v.angular.x, v.angular.y, v.angular.z = s.twist[3:].tolist()
        a.linear.x, a.linear.y, a.linear.z = s.acceleration[:3].tolist()
        a.angular.x, a.angular.y, a.angular.z = s.acceleration[3:].tolist()
        point = MultiDOFJointTrajectoryPoint(transforms=[tf], velocities=[v],
                                             accelerations=[a])
        return MultiDOFJointTrajectory(points=[point])

    def relay_output():
        return JointState(name=names, position=[0.6] * 6, velocity=[0.0] * 6,
                          effort=[0.0] * 6)

    node_lat, relay_lat = node_latency(
        lambda ctx: DynamicsNode(context=ctx, parameter_overrides=parameter_overrides(params)),
        MultiDOFJointTrajectory, 'desired_trajectory', JointState, 'leg_forces', make_input,
        relay_output, count=count, executor='events')
    return latency_rows('dynamics_node setpoint->forces', node_lat, relay_lat,
                        target_ratio=1.5)


def run(config, quick: bool = False) -> list:
    """Benchmark the FK node on the 6-3 example and the hexapod, and the dynamics node."""
    count = 300 if quick else 1500
    folder = config.parent
    return (fk_rows(folder / 'geng1992_example.yaml', '6-3 closed form', count)
            + fk_rows(folder / 'hexapod.yaml', '6-6 Newton', count)
            + dynamics_rows(folder / 'hexapod.yaml', count))
