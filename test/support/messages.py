# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Message builders shared by the node tests."""

from builtin_interfaces.msg import Duration
from geometry_msgs.msg import Transform, Twist
import numpy as np
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint


def joint_state(names, positions, velocities=(), sec=7, nanosec=0):
    """Build a JointState with the given names, positions (m) and velocities (m/s)."""
    msg = JointState()
    msg.header.stamp.sec, msg.header.stamp.nanosec = sec, nanosec
    msg.name = list(names)
    msg.position = [float(v) for v in positions]
    msg.velocity = [float(v) for v in velocities]
    return msg


def _twist(values6):
    t = Twist()
    t.linear.x, t.linear.y, t.linear.z, t.angular.x, t.angular.y, t.angular.z = values6
    return t


def trajectory_msg(P, Q, XI=None, XID=None, dt=0.01, frame='base'):
    """Build a MultiDOFJointTrajectory of the given samples (velocities optional)."""
    msg = MultiDOFJointTrajectory()
    msg.header.frame_id = frame
    msg.header.stamp.sec, msg.header.stamp.nanosec = 7, 500
    msg.joint_names = ['platform']
    P, Q = np.asarray(P, float).tolist(), np.asarray(Q, float).tolist()
    XI = None if XI is None else np.asarray(XI, float).tolist()
    XID = None if XID is None else np.asarray(XID, float).tolist()
    points = []
    for k in range(len(P)):
        tr = Transform()
        tr.translation.x, tr.translation.y, tr.translation.z = P[k]
        tr.rotation.x, tr.rotation.y, tr.rotation.z, tr.rotation.w = Q[k]
        pt = MultiDOFJointTrajectoryPoint(transforms=[tr])
        if XI is not None:
            pt.velocities = [_twist(XI[k])]
        if XID is not None:
            pt.accelerations = [_twist(XID[k])]
        ns = int(round(k * dt * 1e9))
        pt.time_from_start = Duration(sec=ns // 10**9, nanosec=ns % 10**9)
        points.append(pt)
    msg.points = points
    return msg
