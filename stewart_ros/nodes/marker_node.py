# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``marker_node``: RViz markers of the mechanism at the estimated pose.

Subscribes ``estimated_pose`` (geometry_msgs/PoseStamped, from ``fk_node``; frame id the
base frame or empty, a pose in any other frame is not drawn) and publishes
``markers`` (visualization_msgs/MarkerArray, stamp of the pose) in the frame ``base_frame``,
the parent of fk_node's TF transform base -> platform, so RViz shows both together: the
base outline (grey), the platform outline (blue), the rails of a 3-PRS (grey), and each leg
coloured by its stroke usage (:func:`stewart_ros.core.visual.usage_colour`: green at
mid-stroke, red at a limit; a 3-PRS leg that cannot reach the pose is left out), at most
``marker_rate`` times a second. Its status (poses drawn, rejected, the largest stroke
usage, the reason of the last pose not drawn) goes to ``/diagnostics`` every second.
"""

import math

from geometry_msgs.msg import Point, PoseStamped
import numpy as np
from rclpy.node import Node
from std_msgs.msg import ColorRGBA

from stewart_ros.core.pose import checked_pose, PoseError
from stewart_ros.core.visual import scene, usage_colour
from stewart_ros.nodes import marker_params
from stewart_ros.nodes.conversions import quoted
from stewart_ros.nodes.main import exit_with, run
from stewart_ros.nodes.reporting import OK, Reporter, WARN
from stewart_ros.nodes.snapshot import declare_node
from visualization_msgs.msg import Marker, MarkerArray

#: Largest | |q| - 1 | of a pose drawn (the pose comes from fk_node: unit to rounding).
QUATERNION_TOLERANCE = 1e-3


def _points(array):
    return [Point(x=float(p[0]), y=float(p[1]), z=float(p[2])) for p in array]


class MarkerNode(Node):
    """Publishes MarkerArray views of the mechanism for RViz."""

    def __init__(self, **kwargs):
        super().__init__('marker_node', **kwargs)
        self.mechanism, self.parameters = declare_node(self, marker_params)
        self._frame = self.mechanism.geometry.base_frame
        self._last_ns = None
        self._usage = None
        self.create_interfaces()

    def create_interfaces(self) -> None:
        """Create the publisher, subscription and timer (all of them: here)."""
        self._pub = self.create_publisher(MarkerArray, 'markers', 10)
        self.create_subscription(PoseStamped, 'estimated_pose', self._on_pose, 10)
        self.report = Reporter(self, 'markers')
        self.create_timer(1.0, self._publish_diagnostics)

    def _publish_diagnostics(self) -> None:
        rejected, _ = self.report.since_last_report()
        values = {'poses_drawn': self.report.accepted, 'poses_rejected': self.report.rejected}
        if self.report.last_rejection is not None:
            values['last_rejection'] = ': '.join(self.report.last_rejection)
        if self._usage is not None:
            known = [u for u in self._usage if math.isfinite(u)]
            values['largest_stroke_usage'] = max(known) if known else math.nan
        if rejected:
            self.report.publish(WARN, f'{rejected} invalid pose(s) not drawn', values)
        else:
            self.report.publish(OK, 'drawing' if self.report.accepted else 'waiting for '
                                'estimated_pose', values)

    def _marker(self, stamp, ns, kind, points, rgb, width, colours=None) -> Marker:
        m = Marker(ns=ns, id=0, type=kind, action=Marker.ADD, points=_points(points))
        m.header.stamp = stamp
        m.header.frame_id = self._frame
        m.pose.orientation.w = 1.0
        m.scale.x = width
        m.color = ColorRGBA(r=rgb[0], g=rgb[1], b=rgb[2], a=1.0)
        if colours is not None:
            m.colors = colours
        return m

    def _on_pose(self, msg: PoseStamped) -> None:
        now = self.get_clock().now().nanoseconds
        if self._last_ns is not None and \
                now - self._last_ns < int(1e9 / self.params.marker_rate):
            return
        frame = msg.header.frame_id
        if frame and frame != self._frame:
            self.report.reject('estimated_pose', f'frame {quoted(frame)} is not the base '
                               f'frame "{self._frame}"; not drawn', key='frame')
            return
        p, o = msg.pose.position, msg.pose.orientation
        try:
            pose = checked_pose(p.x, p.y, p.z, o.x, o.y, o.z, o.w,
                                norm_tolerance=QUATERNION_TOLERANCE)
        except PoseError:
            self.report.reject('estimated_pose', 'not a finite pose with a unit quaternion; '
                               'not drawn', key='pose')
            return
        self._last_ns = now
        with np.errstate(over='ignore', invalid='ignore'):     # a pose 1e308 m away
            s = scene(self.mechanism, pose[:3], pose[3:])
        stamp = msg.header.stamp
        # A 3-PRS leg that cannot reach the pose has no lower end: it is left out.
        drawn, missing = [], []
        for k, leg in enumerate(s.legs.tolist()):
            finite = all(math.isfinite(v) for point in leg for v in point)
            (drawn if finite else missing).append(k)
        if missing:
            self.report.log(lambda: f'estimated_pose: leg(s) '
                            f'{", ".join(str(k + 1) for k in missing)} cannot reach it; not '
                            'drawn', key='legs')
        colours = []
        for k in drawn:
            r, g, b = usage_colour(float(s.usage[k]))
            colours += [ColorRGBA(r=r, g=g, b=b, a=1.0)] * 2
        markers = [
            self._marker(stamp, 'base', Marker.LINE_STRIP, s.base_outline, (0.6, 0.6, 0.6),
                         self.params.leg_width),
            self._marker(stamp, 'platform', Marker.LINE_STRIP, s.platform_outline,
                         (0.2, 0.4, 1.0), self.params.leg_width),
            self._marker(stamp, 'legs', Marker.LINE_LIST, s.legs[drawn].reshape(-1, 3),
                         (0, 1, 0), self.params.leg_width, colours),
        ]
        if len(s.rails):
            markers.append(self._marker(stamp, 'rails', Marker.LINE_LIST,
                                        s.rails.reshape(-1, 3), (0.6, 0.6, 0.6),
                                        self.params.leg_width / 2))
        self._pub.publish(MarkerArray(markers=markers))
        self.report.accepted += 1
        self._usage = s.usage.tolist()


def main(args=None) -> None:
    """Console entry point ``marker_node``."""
    exit_with(run(MarkerNode, args))


if __name__ == '__main__':
    main()
