# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The suite's main job: the closed loop in one process, and its report.

A trajectory generator publishes target poses and twists (``target_pose``,
``target_twist``) and the matching setpoints (``desired_trajectory``: pose, twist and
acceleration of one point); ``ik_node`` turns targets into length commands, ``sim_node``
moves simulated actuators and publishes ``joint_states``, ``fk_node`` estimates the pose,
``dynamics_node`` computes the feed-forward forces and ``marker_node`` draws the result.
Everything runs in one executor; a recorder subscribes to what a user would look at.
"""

from dataclasses import dataclass, field
import time

from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseStamped, Transform, Twist, TwistStamped
import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from sensor_msgs.msg import JointState

from stewart_ros.bringup import create_nodes, make_executor
from stewart_ros.core.config import load_params_file
from stewart_ros.core.mechanism import mechanism_from_file
from stewart_ros.core.motion import demo_motion
from stewart_ros.core.pose import quaternion_to_matrix, rotation_angle
from stewart_ros.parameters import parameter_overrides
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

#: Nodes of the closed loop, in creation order.
LOOP_NODES = ('sim_node', 'ik_node', 'fk_node', 'dynamics_node', 'marker_node')


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def _vec(v):
    return (float(v[0]), float(v[1]), float(v[2]))


class TrajectoryGenerator(Node):
    """Publishes the motion as targets and as one-point MultiDOF setpoints at a fixed rate."""

    def __init__(self, motion, rate: float, frame: str, **kwargs):
        super().__init__('trajectory_generator', **kwargs)
        self.motion = motion
        self.frame = frame
        self.pose_pub = self.create_publisher(PoseStamped, 'target_pose', 10)
        self.twist_pub = self.create_publisher(TwistStamped, 'target_twist', 10)
        self.traj_pub = self.create_publisher(MultiDOFJointTrajectory, 'desired_trajectory', 10)
        self.t0 = None
        self.sent = []              # (stamp s, MotionSample)
        self.create_timer(1.0 / rate, self._tick)

    def _tick(self) -> None:
        now = self.get_clock().now()
        if self.t0 is None:
            self.t0 = now.nanoseconds
        s = self.motion.sample((now.nanoseconds - self.t0) * 1e-9)
        stamp = now.to_msg()
        twist = TwistStamped()
        twist.header.stamp, twist.header.frame_id = stamp, self.frame
        twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z = _vec(s.twist[:3])
        twist.twist.angular.x, twist.twist.angular.y, twist.twist.angular.z = \
            _vec(s.twist[3:])
        self.twist_pub.publish(twist)
        pose = PoseStamped()
        pose.header = twist.header
        pose.pose.position.x, pose.pose.position.y, pose.pose.position.z = _vec(s.position)
        o = pose.pose.orientation
        o.x, o.y, o.z, o.w = (float(v) for v in s.quaternion)
        self.pose_pub.publish(pose)
        point = MultiDOFJointTrajectoryPoint()
        tf = Transform()
        tf.translation.x, tf.translation.y, tf.translation.z = _vec(s.position)
        tf.rotation = pose.pose.orientation
        point.transforms = [tf]
        point.velocities = [twist.twist]
        acc = Twist()
        acc.linear.x, acc.linear.y, acc.linear.z = _vec(s.acceleration[:3])
        acc.angular.x, acc.angular.y, acc.angular.z = _vec(s.acceleration[3:])
        point.accelerations = [acc]
        traj = MultiDOFJointTrajectory(points=[point])
        traj.header = twist.header
        self.traj_pub.publish(traj)
        self.sent.append((now.nanoseconds * 1e-9, s))


@dataclass
class Record:
    """What the recorder saw, as lists of (time s, values) rows."""

    estimated: list = field(default_factory=list)     # t, x, y, z, qx, qy, qz, qw
    reached: list = field(default_factory=list)       # t, 7 values (3-PRS reachable pose)
    joint_states: list = field(default_factory=list)  # t, positions..., velocities...
    forces: list = field(default_factory=list)        # t, efforts...
    fk_status: dict = field(default_factory=dict)     # status -> count
    diagnostics: dict = field(default_factory=dict)   # status name -> last (level, message)


class Recorder(Node):
    """Subscribes to the loop's outputs and keeps them for the report."""

    def __init__(self, **kwargs):
        super().__init__('loop_recorder', **kwargs)
        self.record = Record()
        self.create_subscription(PoseStamped, 'estimated_pose', self._pose(
            self.record.estimated), 10)
        self.create_subscription(PoseStamped, 'reachable_pose', self._pose(
            self.record.reached), 10)
        self.create_subscription(JointState, 'joint_states', self._joints, 10)
        self.create_subscription(JointState, 'leg_forces', self._forces, 10)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._diag, 10)

    @staticmethod
    def _pose(rows):
        def on_pose(msg):
            p, o = msg.pose.position, msg.pose.orientation
            rows.append((_stamp_s(msg.header), p.x, p.y, p.z, o.x, o.y, o.z, o.w))
        return on_pose

    def _joints(self, msg):
        self.record.joint_states.append((_stamp_s(msg.header), *msg.position, *msg.velocity))

    def _forces(self, msg):
        self.record.forces.append((self.get_clock().now().nanoseconds * 1e-9, *msg.effort))

    def _diag(self, msg):
        for s in msg.status:
            self.record.diagnostics[s.name] = (int.from_bytes(s.level, 'little')
                                               if isinstance(s.level, bytes) else int(s.level),
                                               s.message)
            if s.name.endswith('forward kinematics'):
                status = {kv.key: kv.value for kv in s.values}.get('status')
                if status:
                    self.record.fk_status[status] = self.record.fk_status.get(status, 0) + 1


@dataclass(frozen=True)
class Report:
    """
    Summary of a closed-loop run (SI units).

    :ivar mechanism: mechanism type.
    :ivar duration: run time, s.
    :ivar targets: targets sent.
    :ivar estimates: poses estimated by fk_node.
    :ivar position_error_rms, position_error_max: |estimated - reference| after the
        settling time, m (reference: target, or the reachable pose of a 3-PRS).
    :ivar angle_error_rms, angle_error_max: rotation error after settling, rad.
    :ivar fk_status: FK statuses seen in diagnostics, with counts.
    :ivar actuator_range: per actuator (min, max) measured position, m.
    :ivar actuator_limits: per actuator (lower, upper) stroke, m.
    :ivar peak_rate: largest measured actuator speed, m/s.
    :ivar peak_force: largest feed-forward |force|, N (nan without forces).
    :ivar limits_hit: diagnostics at WARN or worse, as {status name: message}.
    :ivar series: the raw rows, for plots.
    """

    mechanism: str
    duration: float
    targets: int
    estimates: int
    position_error_rms: float
    position_error_max: float
    angle_error_rms: float
    angle_error_max: float
    fk_status: dict
    actuator_names: tuple
    actuator_range: list
    actuator_limits: list
    peak_rate: float
    peak_force: float
    limits_hit: dict
    series: dict


def _errors(estimated, reference_rows, settle):
    """Pose errors of each estimate against the reference at the same stamp (interpolated)."""
    if not estimated or not reference_rows:
        return np.array([]), np.array([])
    ref = np.array(reference_rows)
    est = np.array(estimated)
    est = est[est[:, 0] >= ref[0, 0] + settle]
    est = est[est[:, 0] <= ref[-1, 0]]
    dp, da = [], []
    for row in est:
        k = int(np.clip(np.searchsorted(ref[:, 0], row[0]), 1, len(ref) - 1))
        a, b = ref[k - 1], ref[k]
        w = 0.0 if b[0] == a[0] else (row[0] - a[0]) / (b[0] - a[0])
        p = (1 - w) * a[1:4] + w * b[1:4]
        q = a[4:8] if w < 0.5 else b[4:8]
        dp.append(np.linalg.norm(row[1:4] - p))
        da.append(rotation_angle(quaternion_to_matrix(q), quaternion_to_matrix(row[4:8])))
    return np.array(dp), np.array(da)


def _stats(x):
    return (float(np.sqrt(np.mean(x ** 2))), float(x.max())) if x.size else (np.nan, np.nan)


def run_closed_loop(config, *, duration: float = 5.0, rate: float = 100.0,
                    settle: float = 0.5, motion_scale: float = 1.0,
                    executor: str = 'events', extra_params=None) -> Report:
    """
    Run the whole loop for ``duration`` seconds and summarise it.

    :param config: params file (any shipped mechanism).
    :param rate: target and setpoint rate, Hz.
    :param settle: time after the start excluded from the tracking errors, s.
    :param motion_scale: scale of the demo motion's amplitudes.
    :param executor: ``events`` or ``single``.
    :param extra_params: parameter values overriding the file (e.g. ``sim_noise_std``).
    """
    mechanism = mechanism_from_file(config)
    params = dict(load_params_file(config))
    params.update(extra_params or {})
    context = Context()
    rclpy.init(context=context)
    nodes = []
    try:
        nodes = create_nodes(LOOP_NODES, context=context,
                             parameter_overrides=parameter_overrides(params))
        g = mechanism.geometry
        generator = TrajectoryGenerator(demo_motion(g.home_position, scale=motion_scale),
                                        rate, g.base_frame, context=context)
        recorder = Recorder(context=context)
        nodes += [generator, recorder]
        ex = make_executor(executor, context)
        for node in nodes:
            ex.add_node(node)
        deadline = time.monotonic() + duration
        while time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.01)
        for node in nodes:
            ex.remove_node(node)
        ex.shutdown()
    finally:
        for node in nodes:
            node.destroy_node()
        rclpy.shutdown(context=context)
    return _report(mechanism, duration, generator.sent, recorder.record, settle)


def _report(mechanism, duration, sent, rec: Record, settle) -> Report:
    targets = [(t, *s.position, *s.quaternion) for t, s in sent]
    reference = rec.reached if mechanism.has_parasitic_motion else targets
    dp, da = _errors(rec.estimated, reference, settle)
    n = len(mechanism.actuator_names)
    js = np.array([r for r in rec.joint_states if len(r) == 1 + 2 * n]).reshape(-1, 1 + 2 * n)
    forces = np.array([r for r in rec.forces if len(r) == 1 + n]).reshape(-1, 1 + n)
    p_rms, p_max = _stats(dp)
    a_rms, a_max = _stats(da)
    return Report(
        mechanism=mechanism.name, duration=duration, targets=len(sent),
        estimates=len(rec.estimated), position_error_rms=p_rms, position_error_max=p_max,
        angle_error_rms=a_rms, angle_error_max=a_max, fk_status=dict(rec.fk_status),
        actuator_names=tuple(mechanism.actuator_names),
        actuator_range=[(float(js[:, 1 + i].min()), float(js[:, 1 + i].max()))
                        if len(js) else (np.nan, np.nan) for i in range(n)],
        actuator_limits=list(zip(mechanism.actuator_min.tolist(),
                                 mechanism.actuator_max.tolist())),
        peak_rate=float(np.abs(js[:, 1 + n:]).max()) if len(js) else np.nan,
        peak_force=float(np.abs(forces[:, 1:]).max()) if len(forces) else np.nan,
        limits_hit={k: m for k, (level, m) in rec.diagnostics.items() if level >= 1},
        series={'targets': targets, 'reference': reference, 'estimated': rec.estimated,
                'joint_states': js.tolist(), 'forces': forces.tolist()})
