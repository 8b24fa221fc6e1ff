# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Helpers of the hardening tests: message builders, publish capture, output validity.

No tests here. Outputs are checked at the node's own ``publish`` (wrapped), so that what a
callback published is known exactly once the callback has run, without waiting to show
that something does not arrive.
"""

import copy
import math

from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import PoseStamped, TwistStamped
from messages import joint_state, trajectory_msg  # noqa: F401 (re-exported)
import numpy as np

#: Topics whose messages the capture ignores (rclpy's own).
_IGNORED = ('/parameter_events', '/rosout')


def capture(node):
    """
    Wrap every publisher of ``node`` so that a copy of each message is appended to a list.

    Copies, since nodes fill and publish the same message object again; and every
    captured topic gets a subscription of its own, since a node may skip an output that
    nobody listens to (``fk_solutions``).

    :returns: the list of ``(topic name, message)`` pairs, in publishing order.
    """
    out = []
    for pub in node.publishers:
        if pub.topic_name in _IGNORED:
            continue
        original = pub.publish

        def publish(msg, original=original, topic=pub.topic_name):
            out.append((topic, copy.deepcopy(msg)))
            original(msg)
        pub.publish = publish
        node.create_subscription(pub.msg_type, pub.topic_name, lambda msg: None, 10)
    return out


def messages(out, suffix):
    """Return the captured messages of the topic whose name ends with ``suffix``."""
    return [m for t, m in out if t.endswith(suffix)]


def statuses(out):
    """Return every DiagnosticStatus captured on ``/diagnostics``."""
    return [s for a in messages(out, '/diagnostics') for s in a.status]


def values(status) -> dict:
    """Return the key-value pairs of a DiagnosticStatus as a dict."""
    return {kv.key: kv.value for kv in status.values}


def warned_fields(out):
    """Return ``last_rejection_field`` of every captured WARN/ERROR/STALE status."""
    return [values(s).get('last_rejection_field') for s in statuses(out)
            if s.level >= DiagnosticStatus.WARN]


def pose_msg(p, q, frame='base', sec=12, nanosec=345, topic_type=PoseStamped):
    """Build a PoseStamped (position m, quaternion x, y, z, w)."""
    msg = topic_type()
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in p)
    o = msg.pose.orientation
    o.x, o.y, o.z, o.w = (float(v) for v in q)
    return msg


def twist_msg(values6, frame='base'):
    """Build a TwistStamped (v m/s, w rad/s, base frame)."""
    msg = TwistStamped()
    msg.header.frame_id = frame
    t = msg.twist
    t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = (
        float(v) for v in values6)
    return msg


def finite(values) -> bool:
    """Tell whether every value is a finite float."""
    return all(math.isfinite(v) for v in values)


def unit_pose(pose) -> bool:
    """Tell whether a geometry_msgs/Pose is finite with a unit quaternion."""
    p, o = pose.position, pose.orientation
    q = (o.x, o.y, o.z, o.w)
    return finite((p.x, p.y, p.z) + q) and abs(math.sqrt(sum(v * v for v in q)) - 1.0) < 1e-9


def within_strokes(mechanism, positions, tol=1e-12) -> bool:
    """Tell whether actuator positions are finite and inside the strokes."""
    x = np.asarray(positions, dtype=float)
    return (x.shape == (len(mechanism.actuator_names),) and bool(np.all(np.isfinite(x)))
            and bool(np.all(x >= mechanism.actuator_min - tol))
            and bool(np.all(x <= mechanism.actuator_max + tol)))


def assert_ik_outputs_safe(node, out):
    """Every command an ik_node published is inside the strokes, with finite rates."""
    m = node.mechanism
    for msg in messages(out, 'leg_lengths'):
        assert list(msg.name) == list(m.actuator_names)
        assert within_strokes(m, msg.position), list(msg.position)
        assert len(msg.velocity) in (0, len(m.actuator_names)) and finite(msg.velocity)
    for msg in messages(out, 'leg_length_commands'):
        assert within_strokes(m, msg.data), list(msg.data)
    for msg in messages(out, 'reachable_pose'):
        assert unit_pose(msg.pose)


def assert_fk_outputs_safe(node, out):
    """Every pose an fk_node published is finite, in the base frame, with a unit quaternion."""
    m = node.mechanism
    for msg in messages(out, 'estimated_pose'):
        assert msg.header.frame_id == node.geometry.base_frame
        assert unit_pose(msg.pose)
        p, o = msg.pose.position, msg.pose.orientation
        answer = m.ik(p.x, p.y, p.z, o.x, o.y, o.z, o.w)
        assert finite(answer.commands)
    for msg in messages(out, 'fk_solutions'):
        assert all(unit_pose(p) for p in msg.poses)
    for msg in messages(out, 'estimated_twist'):
        t = msg.twist
        assert finite((t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y,
                       t.angular.z))


def assert_dynamics_outputs_safe(node, out):
    """Every output a dynamics_node published is finite, in the strokes, times increasing."""
    m = node.mechanism
    for msg in messages(out, 'leg_forces'):
        assert within_strokes(m, msg.position)
        assert finite(msg.velocity) and finite(msg.effort)
    for msg in messages(out, 'leg_force_commands'):
        assert finite(msg.data) and len(msg.data) == len(m.actuator_names)
    for msg in messages(out, 'leg_trajectory'):
        times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in msg.points]
        assert all(b > a for a, b in zip(times, times[1:]))
        for p in msg.points:
            assert within_strokes(m, p.positions)
            assert finite(p.velocities) and finite(p.accelerations) and finite(p.effort)
