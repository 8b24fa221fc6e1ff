# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Markers: scene geometry against IK, colours at the limits, the node in-process."""

from geometry_msgs.msg import PoseStamped
import numpy as np
from numpy.testing import assert_allclose
import pytest

from stewart_ros.core.hexapod import ik
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.core.visual import scene, usage_colour
from stewart_ros.nodes.marker_node import MarkerNode
from support.mechanisms import CONFIG_DIR
from support.ros_harness import RosHarness

from visualization_msgs.msg import MarkerArray


def test_colours():
    assert usage_colour(0.5) == (0.0, 1.0, 0.0)
    assert usage_colour(0.0) == (1.0, 0.0, 0.0) == usage_colour(1.0) == usage_colour(1.3)
    assert usage_colour(0.25) == pytest.approx((1.0, 1.0, 0.0))


@pytest.mark.parametrize('name', ['hexapod.yaml', 'geng1992_example.yaml',
                                  'prs3_li_xu2005.yaml'])
def test_scene_legs_have_actuator_lengths(name):
    mechanism = mechanism_from_file(CONFIG_DIR / name)
    g = mechanism.geometry
    s = scene(mechanism, g.home_position, g.home_quaternion)
    legs = np.linalg.norm(s.legs[:, 1] - s.legs[:, 0], axis=1)
    if mechanism.has_parasitic_motion:
        assert_allclose(legs, g.leg_length, atol=1e-12)
        assert len(s.rails) == 3
    else:
        assert_allclose(legs, mechanism.home_actuators(), atol=1e-12)
        expected = (legs - g.leg_min_length) / (g.leg_max_length - g.leg_min_length)
        assert_allclose(s.usage, expected)
    assert_allclose(s.base_outline[0], s.base_outline[-1])          # closed polygons
    three_points = mechanism.has_parasitic_motion or g.is_6_3
    assert len(s.platform_outline) == (3 if three_points else 6) + 1


def marker_node(ros, config):
    """Add a marker_node; return its collected markers and a publisher of estimated_pose."""
    ros.add(MarkerNode, config)
    out = ros.collect(MarkerArray, 'markers')
    pub = ros.probe.create_publisher(PoseStamped, 'estimated_pose', 10)
    assert ros.wait_for_subscribers(pub)
    return out, pub


def test_node_draws_estimated_pose_with_limit_colour():
    config = CONFIG_DIR / 'hexapod.yaml'
    mechanism = mechanism_from_file(config)
    with RosHarness() as ros:
        out, pub = marker_node(ros, config)
        msg = PoseStamped()
        # Every leg exactly at l_max: the legs are drawn red.
        g = mechanism.geometry
        z = np.sqrt(0.70 ** 2 - np.linalg.norm((g.platform_joints - g.base_joints)[0, :2]) ** 2)
        msg.pose.position.z = float(z)
        msg.pose.orientation.w = 1.0
        pub.publish(msg)
        assert ros.wait_for(lambda: out)
        by_ns = {m.ns: m for m in out[0].markers}
        assert set(by_ns) == {'base', 'platform', 'legs'}
        legs = by_ns['legs']
        assert len(legs.points) == 12 and len(legs.colors) == 12
        assert legs.colors[0].r == pytest.approx(1.0) and legs.colors[0].g == pytest.approx(
            0.0, abs=1e-5)
        top = np.array([[p.x, p.y, p.z] for p in legs.points[1::2]])
        lengths = ik.leg_lengths(mechanism.geometry, np.array([0, 0, z]), np.eye(3))
        assert_allclose(np.linalg.norm(top - mechanism.geometry.base_joints, axis=1), lengths,
                        atol=1e-12)
        assert legs.header.frame_id == 'base'


def test_node_leaves_out_3prs_legs_that_cannot_reach():
    """A 3-PRS pose out of reach (z = 1 m): unreachable legs are not drawn, no NaN point."""
    with RosHarness() as ros:
        out, pub = marker_node(ros, CONFIG_DIR / 'prs3_li_xu2005.yaml')
        msg = PoseStamped()
        msg.pose.position.z = 1.0
        msg.pose.orientation.w = 1.0
        pub.publish(msg)
        assert ros.wait_for(lambda: out)
        by_ns = {m.ns: m for m in out[0].markers}
        legs = by_ns['legs']
        assert len(legs.points) < 6 and len(legs.colors) == len(legs.points)
        for marker in out[0].markers:
            assert all(np.isfinite([p.x, p.y, p.z]).all() for p in marker.points)
