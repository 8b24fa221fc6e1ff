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
import numpy as np

from support.messages import joint_state, trajectory_msg  # noqa: F401 (re-exported)

#: Topics whose messages the capture ignores (rclpy's own).
_IGNORED = ('/parameter_events', '/rosout')


class Captured(list):
    """
    ``(topic name, message)`` pairs in publishing order.

    :ivar copying: keep copies (the default), since nodes fill and publish the same message
        object again; a test that looks at each output before the next input may turn it
        off (much faster: a deep copy of a message costs about 60 us).
    """

    copying = True


def capture(node):
    """
    Wrap every publisher of ``node`` so that each message is appended to a list.

    Every captured topic gets a subscription of its own, since a node may skip an output
    that nobody listens to (``fk_solutions``).

    :returns: a :class:`Captured` list.
    """
    out = Captured()
    for pub in node.publishers:
        if pub.topic_name in _IGNORED:
            continue
        original = pub.publish

        def publish(msg, original=original, topic=pub.topic_name):
            out.append((topic, copy.deepcopy(msg) if out.copying else msg))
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


# -- the hostile-value matrix ---------------------------------------------------------------

#: Extreme float values put into every float field, one field at a time.
EXTREMES = {'1e308': 1e308, '-1e308': -1e308, '5e-324': 5e-324, '-0.0': -0.0,
            'nan': math.nan, 'inf': math.inf, '-inf': -math.inf}
#: Frame ids and names a sender should never send: 100 kB, non-ASCII, control characters.
HOSTILE_TEXTS = {'100kB': 'b' * 100_000, 'non_ascii': 'báse_π_ベース', 'controls': 'base\x00\n\t',
                 'rtl': '\u202ebase'}
#: Header stamps (sec, nanosec): negative, zero, nanosec out of range, far in the future.
HOSTILE_STAMPS = {'negative': (-5, 0), 'zero': (0, 0), 'nanosec_overflow': (12, 4_294_967_295),
                  'far_future': (2_147_483_647, 999_999_999)}


def float_paths(msg, prefix=''):
    """
    Yield the path of every float field of a message, nested ones and sequence items too.

    Paths read like ``pose.position.x``, ``position[2]``, ``points[1].transforms[0].rotation.w``.
    """
    for name, kind in msg.get_fields_and_field_types().items():
        value = getattr(msg, name)
        path = f'{prefix}{name}'
        if kind in ('double', 'float'):
            yield path
        elif kind.startswith(('sequence<double', 'sequence<float', 'double[', 'float[')):
            for i in range(len(value)):
                yield f'{path}[{i}]'
        elif hasattr(value, 'get_fields_and_field_types'):
            yield from float_paths(value, f'{path}.')
        elif kind.startswith('sequence<') and len(value) and hasattr(
                value[0], 'get_fields_and_field_types'):
            for i, item in enumerate(value):
                yield from float_paths(item, f'{path}[{i}].')


def _steps(path):
    for part in path.split('.'):
        name, _, index = part.partition('[')
        yield name, int(index[:-1]) if index else None


def with_field(msg, path, value):
    """Return a deep copy of ``msg`` with the field at ``path`` set to ``value``."""
    out = copy.deepcopy(msg)
    steps = list(_steps(path))
    target = out
    for name, index in steps[:-1]:
        target = getattr(target, name)
        if index is not None:
            target = target[index]
    name, index = steps[-1]
    if index is None:
        setattr(target, name, value)
    else:
        items = list(getattr(target, name))
        items[index] = value
        setattr(target, name, items)
    return out


def extreme_variants(msg, skip=()):
    """Yield ``(case id, path, message)``: every float field of ``msg`` at every extreme."""
    for path in float_paths(msg):
        if not path.startswith(tuple(skip)):
            for label, value in EXTREMES.items():
                yield f'{path}={label}', path, with_field(msg, path, value)


def header_variants(msg):
    """Yield ``(case id, message)`` with hostile frame ids and stamps in its header."""
    for label, text in HOSTILE_TEXTS.items():
        out = copy.deepcopy(msg)
        out.header.frame_id = text
        yield f'frame_id={label}', out
    for label, (sec, nanosec) in HOSTILE_STAMPS.items():
        out = copy.deepcopy(msg)
        out.header.stamp.sec, out.header.stamp.nanosec = sec, nanosec
        yield f'stamp={label}', out


class Matrix:
    """Runs every variant through a check and collects what went wrong, to report at once."""

    def __init__(self):
        self.cases = 0
        self.failures = []

    def check(self, case, function, *args, **kwargs):
        """Run ``function(*args, **kwargs)``; an AssertionError or any exception is a failure."""
        self.cases += 1
        try:
            function(*args, **kwargs)
        except Exception as err:        # noqa: B902 - every failure is collected
            self.failures.append(f'{case}: {type(err).__name__}: {str(err)[:400]}')

    def assert_clean(self):
        """Fail with every collected failure."""
        assert not self.failures, (f'{len(self.failures)} of {self.cases} cases failed:\n'
                                   + '\n'.join(self.failures[:60]))


def rotation_matrix(q):
    """Return the rotation matrix of a unit quaternion (x, y, z, w) (written out here)."""
    x, y, z, w = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def actuator_residuals(mechanism, positions, p, q):
    """
    How far actuator positions are from putting the platform at pose (p, q), m.

    Hexapod: leg length minus ``|p + R a_i - b_i|``. 3-PRS: ``|A_i + d_i d0_i - B_i| - l``,
    the leg length reached with slider position ``d_i``. Written from the geometry alone,
    independent of the solvers under test.
    """
    g = mechanism.geometry
    R = rotation_matrix(np.asarray(q, dtype=float) / np.linalg.norm(q))
    x = np.asarray(positions, dtype=float)
    if mechanism.name == 'stewart':
        legs = np.asarray(p) + g.platform_joints @ R.T - g.base_joints
        return x - np.linalg.norm(legs, axis=1)
    joints = np.asarray(p) + g.platform_points @ R.T
    sliders = g.rail_points + x[:, None] * g.rail_directions
    return np.linalg.norm(joints - sliders, axis=1) - g.leg_length


def assert_refusal_diagnosed(node, out, field, counter):
    """
    Check the diagnostic of a refusal just made: WARN or ERROR, the field, the count.

    A node reports a refusal at once, at most every 0.1 s; when that report was held back
    its next periodic report carries it, so that one is asked for.
    """
    fresh = statuses(out)
    if not fresh:
        node._publish_diagnostics()
        fresh = statuses(out)
    last = fresh[-1]
    assert last.level in (DiagnosticStatus.WARN, DiagnosticStatus.ERROR), last
    assert values(last)['last_rejection_field'] == field
    assert int(values(last)[counter]) == node.report.rejected


def long_trajectory(position, quaternion, count: int, dt: float = 1e-3):
    """
    Build a MultiDOFJointTrajectory of ``count`` points at one pose, at rest, ``dt`` apart.

    The points share their transform and twist objects (only the times differ), so that
    10^5 points take a fraction of a second to build; what goes on the wire is the same.
    """
    from builtin_interfaces.msg import Duration
    from geometry_msgs.msg import Transform, Twist
    from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint
    tf = Transform()
    tf.translation.x, tf.translation.y, tf.translation.z = (float(v) for v in position)
    r = tf.rotation
    r.x, r.y, r.z, r.w = (float(v) for v in quaternion)
    transforms, rest = [tf], [Twist()]
    msg = MultiDOFJointTrajectory()
    msg.header.frame_id = 'base'
    points = []
    for k in range(count):
        ns = int(round(k * dt * 1e9))
        points.append(MultiDOFJointTrajectoryPoint(
            transforms=transforms, velocities=rest, accelerations=rest,
            time_from_start=Duration(sec=ns // 10**9, nanosec=ns % 10**9)))
    msg.points = points
    return msg


def call_counted(node, out, callback, msg, assert_safe) -> int:
    """
    Call one callback of ``node`` with ``msg``, its outputs captured afresh in ``out``.

    Checks that the input was counted as received and that every output is safe
    (``assert_safe(node, out)``).

    :returns: the node's count of refused inputs before the call.
    """
    out.clear()
    received, rejected = node.report.received, node.report.rejected
    callback(msg)
    assert node.report.received == received + 1
    assert_safe(node, out)
    return rejected
