# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The suite's main job: the closed loop in one process, on simulated time, and its report.

Two modes. ``move`` (the demo's default; :mod:`stewart_ros.closed_loop_moves`): a few
targets far apart, each a smooth move that ``ik_node`` streams at its command rate, with
the feed-forward forces of the generated setpoints. ``servo`` (below): a continuous
motion sampled at the target rate, each target commanded at once.

A trajectory generator publishes target poses and twists (``target_pose``,
``target_twist``) and the matching setpoints (``desired_trajectory``: pose, twist and
acceleration of one point); ``ik_node`` turns targets into length commands, ``sim_node``
moves simulated actuators and publishes ``joint_states``, ``fk_node`` estimates the pose,
``dynamics_node`` computes the feed-forward forces and ``marker_node`` draws the result.
Everything runs in one resilient executor; a recorder subscribes to what a user would look
at.

Every node runs on simulated time (``use_sim_time``) driven in lock-step
(:mod:`stewart_ros.lockstep`): the clock moves to the next timer or target, and only once
everything that instant caused has been processed. So a run gives the same numbers on an
idle and on a loaded machine. At an instant with a target, the simulation step comes first
(it uses the commands of the earlier targets), then the twist, then the pose and setpoint.

The report counts what happened, exactly: the status of every FK cycle (the tracker's
result of each measurement, checked against the poses published), the targets ``ik_node``
refused (matched by stamp), the simulation steps in which an actuator ran at its rate limit
or sat at a hard stop, and the setpoints whose forces exceed the force limit.
"""

from contextlib import nullcontext
from dataclasses import dataclass, field

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped, Transform, Twist, TwistStamped
import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.node import Node
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from stewart_ros.bringup import create_nodes, make_executor
from stewart_ros.closed_loop_moves import (AcceptedMoves, command_profile, CommandProfile,
                                           drive_waypoints, DYNAMICS_REMAP, MOVE_PARAMETERS,
                                           WaypointGenerator, waypoints)
from stewart_ros.core.params import load_params_file
from stewart_ros.core.pose import quaternion_to_matrix, rotation_angle
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.lockstep import LockstepClock
from stewart_ros.nodes.spin import ResilientSpin, stop_on_signals
from stewart_ros.parameters import parameter_overrides
from stewart_ros.sim.motion import demo_motion
from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

#: Nodes of the closed loop, in creation order.
LOOP_NODES = ('sim_node', 'ik_node', 'fk_node', 'dynamics_node', 'marker_node')
#: Simulated time of the first instant, s (no zero stamps).
START = 1.0
SIM_TIME = [Parameter('use_sim_time', value=True)]


def _stamp_s(header) -> float:
    return header.stamp.sec + 1e-9 * header.stamp.nanosec


def _stamp_ns(header) -> int:
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


def _vec(v):
    return (float(v[0]), float(v[1]), float(v[2]))


class TrajectoryGenerator(Node):
    """Publishes the motion as targets and one-point MultiDOF setpoints, when told to."""

    def __init__(self, motion, frame: str, **kwargs):
        super().__init__('trajectory_generator', **kwargs)
        self.motion = motion
        self.frame = frame
        self.pose_pub = self.create_publisher(PoseStamped, 'target_pose', 10)
        self.twist_pub = self.create_publisher(TwistStamped, 'target_twist', 10)
        self.traj_pub = self.create_publisher(MultiDOFJointTrajectory, 'desired_trajectory', 10)
        self.sent = []              # (stamp s, MotionSample)
        self.stamps_ns = set()      # stamps of the targets sent
        self._sample = self._twist = None

    def publish_twist(self, t_ns: int, t0_ns: int) -> None:
        """Sample the motion at ``t_ns`` (``t0_ns``: its start) and publish the twist."""
        s = self._sample = self.motion.sample((t_ns - t0_ns) * 1e-9)
        twist = self._twist = TwistStamped()
        twist.header.stamp = rclpy.time.Time(nanoseconds=t_ns).to_msg()
        twist.header.frame_id = self.frame
        twist.twist.linear.x, twist.twist.linear.y, twist.twist.linear.z = _vec(s.twist[:3])
        twist.twist.angular.x, twist.twist.angular.y, twist.twist.angular.z = \
            _vec(s.twist[3:])
        self.twist_pub.publish(twist)

    def publish_target(self) -> None:
        """Publish the pose and the setpoint of the sample of :meth:`publish_twist`."""
        s, twist = self._sample, self._twist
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
        self.sent.append((_stamp_s(twist.header), s))
        self.stamps_ns.add(_stamp_ns(twist.header))


@dataclass
class Record:
    """What the recorder saw, as lists of (time s, values) rows."""

    estimated: list = field(default_factory=list)     # t, x, y, z, qx, qy, qz, qw
    reached: list = field(default_factory=list)       # t, 7 values (3-PRS reachable pose)
    joint_states: list = field(default_factory=list)  # t, positions..., velocities...
    forces: list = field(default_factory=list)        # t, efforts...
    commanded: set = field(default_factory=set)       # stamps (ns) of the targets answered
    measured: set = field(default_factory=set)        # stamps (ns) of the measurements
    estimated_stamps: set = field(default_factory=set)  # stamps (ns) of the poses
    diagnostics: dict = field(default_factory=dict)   # status name -> last (level, message)
    commanded_poses: list = field(default_factory=list)  # t, 7 values (move mode)
    commands: list = field(default_factory=list)      # t, positions..., rates... (move mode)


class Recorder(Node):
    """Subscribes to the loop's outputs and keeps them for the report."""

    def __init__(self, **kwargs):
        super().__init__('loop_recorder', **kwargs)
        self.record = Record()
        self.create_subscription(PoseStamped, 'estimated_pose', self._estimated, 10)
        self.create_subscription(PoseStamped, 'reachable_pose', self._pose(
            self.record.reached), 10)
        self.create_subscription(JointState, 'joint_states', self._joints, 10)
        self.create_subscription(JointState, 'leg_lengths', self._commanded, 10)
        self.create_subscription(JointState, 'leg_forces', self._forces, 10)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._diag, 100)
        self.create_subscription(PoseStamped, 'commanded_pose', self._pose(
            self.record.commanded_poses), 100)

    @staticmethod
    def _pose(rows):
        def on_pose(msg):
            p, o = msg.pose.position, msg.pose.orientation
            rows.append((_stamp_s(msg.header), p.x, p.y, p.z, o.x, o.y, o.z, o.w))
        return on_pose

    def _estimated(self, msg):
        self._pose(self.record.estimated)(msg)
        self.record.estimated_stamps.add(_stamp_ns(msg.header))

    def _joints(self, msg):
        self.record.joint_states.append((_stamp_s(msg.header), *msg.position, *msg.velocity))
        self.record.measured.add(_stamp_ns(msg.header))

    def _commanded(self, msg):
        self.record.commanded.add(_stamp_ns(msg.header))
        if len(msg.velocity):
            self.record.commands.append((_stamp_s(msg.header), *msg.position, *msg.velocity))

    def _forces(self, msg):
        self.record.forces.append((_stamp_s(msg.header), *msg.effort))

    def _diag(self, msg):
        for s in msg.status:
            level = int.from_bytes(s.level, 'little') if isinstance(s.level, bytes) \
                else int(s.level)
            self.record.diagnostics[s.name] = (level, s.message)


class FKCycles:
    """
    The status of every FK cycle of an ``fk_node`` in this process, counted as it happens.

    Wraps the ``update`` of the node's tracker (the node's code is unchanged): one count
    per measurement that reaches the forward kinematics. Measurements refused before it
    (wrong names or sizes) never do: :func:`_report` counts them against the measurements.
    """

    def __init__(self, fk_node):
        self.counts = {}
        tracker = fk_node.tracker
        update = tracker.update

        def counted(*args, **kwargs):
            result = update(*args, **kwargs)
            self.counts[result.status.value] = self.counts.get(result.status.value, 0) + 1
            return result
        tracker.update = counted


@dataclass(frozen=True)
class Report:
    """
    Summary of a closed-loop run (SI units, simulated time).

    :ivar mechanism: mechanism type.
    :ivar duration: simulated run time, s.
    :ivar targets: targets sent.
    :ivar estimates: poses estimated by fk_node.
    :ivar measurements: joint_states published by sim_node.
    :ivar position_error_rms, position_error_max: |estimated - reference| after the
        settling time, m (reference: target, or the reachable pose of a 3-PRS).
    :ivar angle_error_rms, angle_error_max: rotation error after settling, rad.
    :ivar fk_status: status of every FK cycle, with counts (``rejected before FK`` for
        measurements refused before the forward kinematics).
    :ivar actuator_range: per actuator (min, max) measured position, m.
    :ivar actuator_limits: per actuator (lower, upper) stroke, m.
    :ivar peak_rate: largest measured actuator speed, m/s.
    :ivar peak_force: largest feed-forward |force|, N (nan without forces).
    :ivar limits_hit: {limit: what hit it}: targets refused by ik_node, simulation steps
        at the rate limit or at a hard stop per actuator, setpoints over the force limit.
    :ivar warnings: diagnostics last at WARN or ERROR, as {status name: message}; STALE is
        left out (judged on the steady clock, not on simulated time), and so is sim_node's
        status (its counts are in ``limits_hit``).
    :ivar series: the raw rows, for plots (and ``rate_limit``, m/s).
    :ivar mode: ``move`` or ``servo``.
    :ivar commands: move mode: the commanded actuator profile against the move limits
        (:class:`~stewart_ros.closed_loop_moves.CommandProfile`), else None.
    """

    mechanism: str
    duration: float
    targets: int
    estimates: int
    measurements: int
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
    warnings: dict
    series: dict
    mode: str = 'servo'
    commands: CommandProfile | None = None

    def numbers(self) -> dict:
        """Return every figure of the summary (what two runs must agree on)."""
        return {k: v for k, v in self.__dict__.items() if k != 'series'}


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
                    executor: str = 'events', extra_params=None,
                    handle_signals: bool = False, mode: str = 'servo') -> Report:
    """
    Run the whole loop for ``duration`` seconds of simulated time and summarise it.

    :param config: params file (any shipped mechanism).
    :param mode: ``servo`` (targets sampled at ``rate`` from a continuous motion) or
        ``move`` (a few targets far apart, moves streamed by ``ik_node``; ``rate`` unused).
    :param rate: target and setpoint rate, Hz.
    :param settle: time after the start excluded from the tracking errors, s.
    :param motion_scale: scale of the demo motion's amplitudes.
    :param executor: ``events`` or ``single``.
    :param extra_params: parameter values overriding the file (e.g. ``sim_noise_std``).
    :param handle_signals: let SIGINT and SIGTERM stop the run between two callbacks (it
        raises :class:`stewart_ros.lockstep.LockstepStopped`).
    :raises stewart_ros.lockstep.LockstepError: when an instant cannot be settled.
    """
    mechanism = mechanism_from_file(config)
    moving = mode == 'move'
    params = dict(load_params_file(config))
    params.update(MOVE_PARAMETERS if moving else {})
    params.update(extra_params or {})
    context = Context()
    rclpy.init(context=context)
    nodes, spin = [], None
    try:
        nodes = create_nodes(LOOP_NODES, context=context,
                             cli_args={'dynamics_node': DYNAMICS_REMAP} if moving else None,
                             parameter_overrides=parameter_overrides(params) + SIM_TIME)
        loop = dict(zip(LOOP_NODES, nodes))
        g = mechanism.geometry
        if moving:
            generator = WaypointGenerator(waypoints(g.home_position, g.home_quaternion,
                                                    scale=motion_scale), g.base_frame,
                                          context=context, parameter_overrides=SIM_TIME)
            moves = AcceptedMoves(loop['ik_node'])
        else:
            generator = TrajectoryGenerator(demo_motion(g.home_position, scale=motion_scale),
                                            g.base_frame, context=context,
                                            parameter_overrides=SIM_TIME)
        recorder = Recorder(context=context, parameter_overrides=SIM_TIME)
        driver = Node('loop_clock', context=context)
        cycles = FKCycles(loop['fk_node'])
        nodes += [generator, recorder, driver]
        spin = ResilientSpin(make_executor(executor, context), nodes)
        clock = LockstepClock(spin, nodes[:-1], driver)
        with stop_on_signals(spin) if handle_signals else nullcontext():
            if moving:
                drive_waypoints(clock, generator, duration, START)
            else:
                _drive(clock, generator, duration, rate)
        profile = command_profile(recorder.record.commands, loop['ik_node'],
                                  moves.slowed()) if moving else None
        return _report(mechanism, duration, generator, recorder.record, settle,
                       cycles.counts, loop, profile)
    finally:
        if spin is not None:
            spin.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def _drive(clock, generator, duration: float, rate: float) -> None:
    """Step simulated time from START over ``duration``: timers, then targets at ``rate``."""
    t0 = int(round(START * 1e9))
    end = t0 + int(round(duration * 1e9))
    clock.start(t0)
    k = 0
    target = t0
    while True:
        if clock.now_ns == target:
            generator.publish_twist(target, t0)
            clock.settle()
            generator.publish_target()
            clock.settle()
            k += 1
            target = t0 + int(round(k * 1e9 / rate))
        nxt = clock.next_timer_ns()
        t = target if nxt is None else min(target, nxt)
        if t >= end:
            return
        clock.advance(t)


def _limits(mechanism, rec: Record, generator, loop, forces, profile) -> dict:
    """Return what hit a limit, counted exactly (see :class:`Report`)."""
    names = tuple(mechanism.actuator_names)
    out = {}
    refused = profile.refused if profile is not None else \
        len(generator.stamps_ns - rec.commanded)
    if refused:
        out['ik_node'] = f'{refused} target(s) refused (unreachable or invalid)'
    sim = loop['sim_node']
    for label, steps in (('rate limit', sim.rate_limited_steps),
                         ('hard stop', sim.hard_stop_steps)):
        hit = [f'{n} {k}' for n, k in zip(names, steps.tolist()) if k]
        if hit:
            extra = f' ({sim.bank.params.max_rate * 1e3:g} mm/s)' if label == 'rate limit' \
                else ''
            out[label] = (f'{", ".join(hit)} of {sim.steps} simulation steps{extra}')
    limit = np.asarray(loop['dynamics_node'].dynamics.force_limit, dtype=float)
    if len(forces):
        over = np.any(np.abs(forces[:, 1:]) > limit, axis=1)
        if over.any():
            out['force limit'] = f'{int(over.sum())} of {len(forces)} setpoints'
    return out


def _report(mechanism, duration, generator, rec: Record, settle, cycles, loop,
            profile=None) -> Report:
    sent = generator.sent
    targets = [(t, *s.position, *s.quaternion) for t, s in sent]
    reference = rec.reached if mechanism.has_parasitic_motion else targets
    if profile is not None:             # the moves' setpoints, as streamed
        reference = rec.commanded_poses
    dp, da = _errors(rec.estimated, reference, settle)
    n = len(mechanism.actuator_names)
    js = np.array([r for r in rec.joint_states if len(r) == 1 + 2 * n]).reshape(-1, 1 + 2 * n)
    forces = np.array([r for r in rec.forces if len(r) == 1 + n]).reshape(-1, 1 + n)
    p_rms, p_max = _stats(dp)
    a_rms, a_max = _stats(da)
    statuses = dict(cycles)
    before = len(rec.measured) - sum(statuses.values())
    if before:
        statuses['rejected before FK'] = before
    published = statuses.get('ok', 0) + statuses.get('ambiguous', 0)
    if published != len(rec.estimated_stamps & rec.measured):
        statuses['poses published'] = len(rec.estimated_stamps & rec.measured)
    return Report(
        mechanism=mechanism.name, duration=duration, targets=len(sent),
        estimates=len(rec.estimated), measurements=len(rec.measured),
        position_error_rms=p_rms, position_error_max=p_max,
        angle_error_rms=a_rms, angle_error_max=a_max, fk_status=statuses,
        actuator_names=tuple(mechanism.actuator_names),
        actuator_range=[(float(js[:, 1 + i].min()), float(js[:, 1 + i].max()))
                        if len(js) else (np.nan, np.nan) for i in range(n)],
        actuator_limits=list(zip(mechanism.actuator_min.tolist(),
                                 mechanism.actuator_max.tolist())),
        peak_rate=float(np.abs(js[:, 1 + n:]).max()) if len(js) else np.nan,
        peak_force=float(np.abs(forces[:, 1:]).max()) if len(forces) else np.nan,
        limits_hit=_limits(mechanism, rec, generator, loop, forces, profile),
        warnings={k: m for k, (level, m) in rec.diagnostics.items()
                  if DiagnosticStatus.WARN[0] <= level <= DiagnosticStatus.ERROR[0]
                  and k != loop['sim_node'].diagnostics_name},
        series={'targets': targets, 'reference': reference, 'estimated': rec.estimated,
                'joint_states': js.tolist(), 'forces': forces.tolist(),
                'rate_limit': float(loop['sim_node'].bank.params.max_rate),
                'commands': rec.commands},
        mode='servo' if profile is None else 'move', commands=profile)
