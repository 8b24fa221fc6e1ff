# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The actuator simulator in-process: starts at home, follows commands, holds its stops."""

import numpy as np
from numpy.testing import assert_allclose
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.sim_node import SimNode
from support.mechanisms import CONFIG_DIR
from support.ros_harness import RosHarness


def test_sim_follows_commands_from_home():
    config = CONFIG_DIR / 'hexapod.yaml'
    mechanism = mechanism_from_file(config)
    with RosHarness() as ros:
        ros.add(SimNode, config, sim_time_constant=0.01, sim_max_rate=1.0)
        states = ros.collect(JointState, 'joint_states')
        commands = ros.probe.create_publisher(Float64MultiArray, 'leg_length_commands', 10)
        assert ros.wait_for(lambda: states)
        assert_allclose(states[0].position, mechanism.home_actuators(), atol=1e-12)
        assert list(states[0].name) == list(mechanism.actuator_names)
        target = np.array([0.62, 0.60, 0.61, 0.63, 0.59, 0.60])
        assert ros.wait_for_subscribers(commands)
        commands.publish(Float64MultiArray(data=target.tolist()))
        assert ros.wait_for(lambda: np.allclose(states[-1].position, target, atol=1e-6),
                            timeout=5.0)
        # A command beyond the stroke stops at the hard stop; a malformed one is ignored.
        commands.publish(Float64MultiArray(data=[0.9] * 6))
        assert ros.wait_for(lambda: np.allclose(states[-1].position, 0.7, atol=1e-9),
                            timeout=5.0)
        commands.publish(Float64MultiArray(data=[0.6] * 5))
        ros.spin_for(0.1)
        assert_allclose(states[-1].position, 0.7, atol=1e-9)
