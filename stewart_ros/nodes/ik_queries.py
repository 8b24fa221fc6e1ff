# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reachability queries of ``ik_node``: ``check_pose`` and ``check_trajectory``.

:class:`ReachabilityQueries` holds the methods of :class:`~stewart_ros.nodes.ik_node.IKNode`
that answer a query on ``reachability`` (diagnostic_msgs/DiagnosticArray, one status with
the stamp of the query): the strokes, the joint cones and the Cartesian soft limits of the
node's ``motion_config``, per pose, or the first failing sample of a trajectory. Nothing is
commanded. It uses the node's ``mechanism``, ``motion_config``, ``params``, ``geometry``,
``_base_frame`` and ``_reach_pub``.
"""

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped
import numpy as np

from stewart_ros.core.pose import PoseError, validate_pose
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.trajectory import check_increasing, SampleError
from stewart_ros.nodes.conversions import (invalid_query_status, MessageError, POINT_FIELDS,
                                           pose_arrays, quoted, reachability_status,
                                           trajectory_arrays)
from trajectory_msgs.msg import MultiDOFJointTrajectory


class ReachabilityQueries:
    """The query half of ``ik_node`` (a mixin of :class:`~rclpy.node.Node`)."""

    def _on_check_pose(self, msg: PoseStamped) -> None:
        self._answer_query(msg.header, 'check_pose', lambda: ([pose_arrays(msg.pose)], None))

    def _on_check_trajectory(self, msg: MultiDOFJointTrajectory) -> None:
        def poses():
            arrays = trajectory_arrays(msg.points, 'check_trajectory.points')
            try:
                check_increasing(arrays.times)
            except SampleError as err:
                raise MessageError(f'check_trajectory.points[{err.index}].'
                                   f'{POINT_FIELDS[err.field]}', err.reason) from err
            return list(zip(arrays.positions, arrays.quaternions)), arrays.times
        self._answer_query(msg.header, 'check_trajectory', poses)

    def _answer_query(self, header, topic: str, extract) -> None:
        """Answer one query on ``reachability``: ``extract() -> ([(p, q), ...], times)``."""
        name, hardware_id = f'{self.get_name()}: {topic}', self.geometry.platform_frame
        try:
            if header.frame_id and header.frame_id != self._base_frame:
                raise MessageError(f'{topic}.header.frame_id', f'{quoted(header.frame_id)} is '
                                   f'not the base frame "{self._base_frame}"')
            poses, times = extract()
            if not poses:
                raise MessageError(f'{topic}.points', 'no points to check')
            checked = []
            for k, (p, q) in enumerate(poses):
                try:
                    checked.append(validate_pose(
                        p, q, norm_tolerance=self.params.quaternion_tolerance))
                except PoseError as err:
                    raise MessageError(f'{topic}[{k}].{err.field}', err.reason) from err
            # numpy's warnings on hostile poses (a 3-PRS turned over: 0 / 0 in its yaw's
            # derivatives) would only be noise on stderr; the limits answer such a pose.
            with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
                answer = check_poses(self.mechanism, [p for p, _ in checked],
                                     [q for _, q in checked], times, motion=self.motion_config)
        except MessageError as err:
            status = invalid_query_status(err, name, hardware_id)
        else:
            status = reachability_status(answer, name, hardware_id)
        out = DiagnosticArray(status=[status])
        out.header.stamp = header.stamp
        self._reach_pub.publish(out)
