# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The messages one move-mode command cycle publishes, built once and filled in place.

At 1 kHz building fresh messages costs more than the cycle's kinematics; publishing
serialises a message at once, so one instance of each can be reused:

* ``leg_lengths`` (sensor_msgs/JointState: names, positions m, rates m/s),
* ``leg_length_commands`` (std_msgs/Float64MultiArray, positions in actuator order),
* ``commanded_pose`` (geometry_msgs/PoseStamped: the platform pose ``X_BP`` in the base frame),
* ``commanded_trajectory`` (trajectory_msgs/MultiDOFJointTrajectory of one point: pose,
  twist of the platform origin in B and its derivative, what ``dynamics_node`` takes for
  feed-forward forces).
"""

from array import array

from geometry_msgs.msg import PoseStamped, Transform, Twist
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray

from stewart_ros.nodes.conversions import write_pose
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint


def _write_twist(msg: Twist, values) -> None:
    lin, ang = msg.linear, msg.angular
    lin.x, lin.y, lin.z, ang.x, ang.y, ang.z = values


class SetpointMessages:
    """
    One reusable message per topic of the command stream.

    :param names: the actuator names.
    :param base_frame: frame id of the poses and of the trajectory.
    """

    def __init__(self, names, base_frame: str):
        self.lengths = JointState(name=list(names))
        self.commands = Float64MultiArray()
        self.pose = PoseStamped()
        self.pose.header.frame_id = base_frame
        self._point = MultiDOFJointTrajectoryPoint(transforms=[Transform()],
                                                   velocities=[Twist()],
                                                   accelerations=[Twist()])
        self.trajectory = MultiDOFJointTrajectory(points=[self._point])
        self.trajectory.header.frame_id = base_frame

    def fill(self, setpoint, stamp) -> None:
        """Write a setpoint and its stamp into the actuator and pose messages."""
        self.lengths.header.stamp = self.pose.header.stamp = stamp
        positions = array('d', setpoint.actuator_positions)
        self.lengths.position = positions
        self.lengths.velocity = array('d', setpoint.actuator_rates)
        self.commands.data = positions
        write_pose(self.pose.pose, setpoint.position, setpoint.quaternion)

    def fill_trajectory(self, setpoint, stamp) -> None:
        """Write a setpoint (pose, twist, acceleration in B) into the one-point trajectory."""
        self.trajectory.header.stamp = stamp
        tf = self._point.transforms[0]
        t, r = tf.translation, tf.rotation
        t.x, t.y, t.z = setpoint.position
        r.x, r.y, r.z, r.w = setpoint.quaternion
        _write_twist(self._point.velocities[0], setpoint.twist)
        _write_twist(self._point.accelerations[0], setpoint.acceleration)
