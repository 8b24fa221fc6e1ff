# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
TF: the estimated pose as the transform base -> platform, and the tool frame on the platform.

A node that has the parameter ``publish_tf`` (``fk_node``) keeps one :class:`TFBroadcast`:

* ``base_frame -> platform_frame`` on ``/tf``, sent with each estimate whose tracking status
  is ``ok`` (never a refused or held pose, nor an ``ambiguous`` one: a listener cannot tell
  a transform that may be another assembly mode from a good one), stamped with the
  measurement's stamp, as ``estimated_pose``; a measurement without a stamp (zero) is
  stamped with its arrival on the node clock, since TF drops repeated stamps;
* ``platform_frame -> tool_frame`` on ``/tf_static`` (``tool_frame_pose``, the pose of T in
  P; fk_node declares it, identity by default; a node without the tool parameters sends
  none): sent once, and again when they
  change (a static transform is latched: a listener that starts later gets it too).

Both topics are absolute, as TF listeners and RViz expect (remap ``/tf:=tf`` and
``/tf_static:=tf_static`` for a namespaced TF tree).
"""

from geometry_msgs.msg import TransformStamped

from stewart_ros.core.motion.frames import pose_from_values
from stewart_ros.core.motion.params import FRAME_QUATERNION_TOLERANCE
from stewart_ros.core.pose import PoseError
from stewart_ros.nodes.conversions import quoted

# tf2_ros is imported optionally: the ROS 2 Jazzy wheels on PyPI, with which the suite is
# installed and tested without a ROS installation, include neither tf2_ros nor tf2_msgs
# (the type of /tf); a ROS installation always has them. Without it there is no broadcast,
# and the start-up log line and the diagnostics say so.
try:
    import tf2_ros
except ImportError:
    tf2_ros = None

BROADCASTING = 'broadcasting'
DISABLED = 'disabled'
UNAVAILABLE = 'unavailable'


def write_transform(transform: TransformStamped, position, quaternion) -> None:
    """
    Write a pose into a TransformStamped in place: the pose of the child frame in the parent.

    :param position: x, y, z of the child origin in the parent frame, m (floats).
    :param quaternion: x, y, z, w of the child orientation in the parent frame (floats).
    """
    t, r = transform.transform.translation, transform.transform.rotation
    t.x, t.y, t.z = position
    r.x, r.y, r.z, r.w = quaternion


def transform_stamped(parent: str, child: str, position, quaternion,
                      stamp=None) -> TransformStamped:
    """
    Build the TransformStamped of the pose of frame ``child`` in frame ``parent``.

    :param position: m; :param quaternion: x, y, z, w (unit).
    :param stamp: a builtin_interfaces/Time, or None (zero).
    """
    out = TransformStamped(child_frame_id=child)
    out.header.frame_id = parent
    if stamp is not None:
        out.header.stamp = stamp
    write_transform(out, [float(v) for v in position], [float(v) for v in quaternion])
    return out


def tool_transform(params, platform_frame: str):
    """
    Return the transform platform -> tool of a node's parameters, or None.

    :param params: the node's parameter snapshot; None unless it has ``tool_frame`` and
        ``tool_frame_pose`` (x, y, z in m, qx, qy, qz, qw: the pose of T in P).
    :raises PoseError: naming ``tool_frame_pose`` when it is not a pose.
    """
    if not (hasattr(params, 'tool_frame') and hasattr(params, 'tool_frame_pose')):
        return None
    position, quaternion = pose_from_values('tool_frame_pose', params.tool_frame_pose,
                                            norm_tolerance=FRAME_QUATERNION_TOLERANCE)
    return transform_stamped(platform_frame, params.tool_frame, position, quaternion)


class TFBroadcast:
    """
    A node's TF output: the pose transform with each good estimate, the static tool frame.

    :param node: the node (its logger, clock and parameter snapshot ``params``).
    :param enabled: the node's ``publish_tf``.
    :param parent: the base frame id; :param child: the platform frame id.
    :ivar state: :data:`BROADCASTING`, :data:`DISABLED` (``publish_tf`` false) or
        :data:`UNAVAILABLE` (tf2_ros cannot be imported).
    :ivar active: True when transforms are sent.
    :ivar sent: pose transforms sent.
    """

    def __init__(self, node, enabled: bool, parent: str, child: str):
        self._node = node
        self._parent, self._child = parent, child
        self.sent = 0
        self._tool = None               # the static transform last sent
        self._static = None
        if not enabled:
            self.state = DISABLED
            text = 'publish_tf is false; no broadcast'
        elif tf2_ros is None:
            self.state = UNAVAILABLE
            text = 'tf2_ros not importable here (the Jazzy wheels lack it); no broadcast'
        else:
            self.state = BROADCASTING
            text = f'broadcasting {parent} -> {child}'
        self.active = self.state == BROADCASTING
        self._dynamic = tf2_ros.TransformBroadcaster(node) if self.active else None
        self._message = transform_stamped(parent, child, (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
        self.summary = text
        node.get_logger().info(f'TF: {text}')
        self.send_tool()

    def send(self, stamp, position, quaternion) -> None:
        """
        Broadcast the platform pose of one good estimate (the caller checks the status).

        :param stamp: the measurement's stamp (zero: the arrival time on the node clock).
        :param position: m, :param quaternion: x, y, z, w; floats, as in ``estimated_pose``.
        """
        if not self.active:
            return
        out = self._message             # filled in place: publishing serialises it
        out.header.stamp = stamp if (stamp.sec or stamp.nanosec) else \
            self._node.get_clock().now().to_msg()
        write_transform(out, position, quaternion)
        self._dynamic.sendTransform(out)
        self.sent += 1

    def resend_tool(self) -> None:
        """Broadcast the static tool transform again (a managed node dropped it inactive)."""
        self._tool = None
        self.send_tool()

    def send_tool(self) -> None:
        """Broadcast the static transform platform -> tool when it exists and changed."""
        if not self.active:
            return
        try:
            tool = tool_transform(self._node.params, self._child)
        except PoseError as err:        # the start-up gate refuses it first
            self._node.get_logger().error(f'TF: no tool frame ({err})')
            return
        if tool is None or (self._tool is not None and _same(tool, self._tool)):
            return
        if tool.child_frame_id in ('', self._parent, self._child):
            # A transform of a frame to itself or to its parent would break the TF tree.
            self._node.get_logger().error(
                f'TF: tool_frame {quoted(tool.child_frame_id)} is empty or the base or '
                'platform frame; no tool transform')
            return
        tool.header.stamp = self._node.get_clock().now().to_msg()
        if self._static is None:
            self._static = tf2_ros.StaticTransformBroadcaster(self._node)
        # One message holds every static transform of this publisher: it replaces the last.
        self._static.sendTransform(tool)
        self._tool = tool
        self._node.get_logger().info(f'TF: static {self._child} -> {tool.child_frame_id}')

    def values(self) -> dict:
        """Return the diagnostic values: the state and the number of transforms sent."""
        return {'tf': self.summary, 'tf_transforms_sent': self.sent}


def _same(a: TransformStamped, b: TransformStamped) -> bool:
    return a.child_frame_id == b.child_frame_id and a.transform == b.transform
