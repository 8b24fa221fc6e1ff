# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Offered load: a wall-clock paced stream of valid inputs into nodes, and what comes back.

Shared by the ``soak`` and ``rate`` benchmarks and their tests. Everything runs in one
process and one executor (the events executor of ``stewart_bringup``): a probe node
publishes the k-th input at ``t0 + k / rate`` on the wall clock (inputs that fell due while
the executor was busy go out at once, so the offered rate does not drift with the
callbacks' duration), spins the executor between the deadlines and records, for every
output topic, the arrival time of the answer to each input, keyed by its stamp (stamps of
outputs are the stamps of the inputs they answer).

Inputs are the demo motion sampled every :data:`STEP_NS` (1 ms) whatever the offered rate:
sample and stamp ``k`` belong together, stamps increase by 1 ms, so ``fk_node`` sees a
1 kHz measurement stream and tracks one assembly mode through it. The demo motion's
frequencies are multiples of 0.05 Hz, so one period (20 s, :data:`PERIOD_SAMPLES` samples)
wraps seamlessly and a stream of any length cycles through it.

Per output the result counts received answers, **loss** (inputs never answered after a
drain), the **backlog** (inputs queued when the last one went out: answered only during the
drain), the
**lag of the latest stamp** (from sending the last input to its answer), latencies
(arrival minus send time), the achieved rate, and the process's resident memory (VmRSS)
after the warm-up, at the end of the stream and after the drain.
"""

import contextlib
from dataclasses import dataclass
import functools
import math
import resource
import time

from geometry_msgs.msg import PoseStamped, Transform, Twist
import numpy as np
import rclpy
import rclpy.qos
from rclpy.qos import QoSProfile, ReliabilityPolicy
from scipy.spatial.transform import Rotation
from sensor_msgs.msg import JointState

from stewart_ros.core.hexapod import ik
from stewart_ros.core.registry import mechanism_from_file
from stewart_ros.nodes.spin import make_executor
from stewart_ros.sim.motion import demo_motion

from trajectory_msgs.msg import MultiDOFJointTrajectory, MultiDOFJointTrajectoryPoint

#: Time between the stamps (and motion samples) of consecutive inputs, ns.
STEP_NS = 1_000_000
#: Stamp of input 0, ns (not zero, so that a zero stamp is never a valid answer).
BASE_NS = 1_000_000_000
#: Samples in one period of the demo motion (20 s at 1 ms).
PERIOD_SAMPLES = 20_000
#: History depth of the probe's publishers and subscriptions (never the bottleneck).
PROBE_DEPTH = 1000
#: Policies of a QoSProfile, in the order they are restored.
_POLICIES = ('history', 'depth', 'reliability', 'durability', 'lifespan', 'deadline',
             'liveliness', 'liveliness_lease_duration', 'avoid_ros_namespace_conventions')


@contextlib.contextmanager
def sensor_qos_preserved():
    """
    Restore ``rclpy.qos.qos_profile_sensor_data`` on exit.

    rclpy applies ``qos_overrides.*`` parameters to the profile object a subscription is
    created with, in place; a node that passes the shared sensor-data profile (fk_node's
    ``joint_states``) with an override would change it for every later user in the
    process.
    """
    profile = rclpy.qos.qos_profile_sensor_data
    saved = {name: getattr(profile, name) for name in _POLICIES}
    try:
        yield
    finally:
        for name in _POLICIES:
            setattr(profile, name, saved[name])


def rss_kb(pid=None) -> float:
    """
    Resident set size now, kB: VmRSS of this process, or of process ``pid``.

    Where /proc is missing: the peak RSS of this process (NaN for another one).
    """
    try:
        with open(f'/proc/{pid or "self"}/status') as f:
            for line in f:
                if line.startswith('VmRSS:'):
                    return float(line.split()[1])
    except OSError:
        pass
    if pid is not None:
        return math.nan
    return float(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def reliable(depth: int) -> QoSProfile:
    """Reliable keep-last QoS of the given depth."""
    return QoSProfile(depth=depth, reliability=ReliabilityPolicy.RELIABLE)


def _stamp(msg, k: int) -> None:
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(BASE_NS + k * STEP_NS,
                                                            1_000_000_000)


def index_of(stamp) -> int:
    """Input index k of a stamp made by this module (negative for foreign stamps)."""
    ns = stamp.sec * 1_000_000_000 + stamp.nanosec - BASE_NS
    return ns // STEP_NS if ns >= 0 and ns % STEP_NS == 0 else -1


class MotionStream:
    """
    The demo motion at 1 ms and its IK lengths, as input messages.

    Message ``k`` carries sample ``k % PERIOD_SAMPLES`` and stamp ``BASE_NS + k STEP_NS``.
    Samples are computed up front, as many as asked for (one period at most, which then
    cycles): :meth:`prepare` before offering a stream, since a sample costs about 0.5 ms.
    """

    def __init__(self, config):
        mech = mechanism_from_file(config)
        self.geometry = mech.geometry
        self.names = list(mech.actuator_names)
        self.base_frame = self.geometry.base_frame
        self._motion = demo_motion(self.geometry.home_position)
        self.positions = np.empty((0, 3))
        self.quaternions = np.empty((0, 4))
        self.twists = np.empty((0, 6))
        self.accelerations = np.empty((0, 6))
        self.lengths = np.empty((0, len(self.names)))

    def prepare(self, count: int) -> 'MotionStream':
        """Compute the samples of messages ``0 .. count - 1`` (one period at most)."""
        have, need = len(self.positions), min(count, PERIOD_SAMPLES)
        if need > have:
            samples = [self._motion.sample(k * STEP_NS * 1e-9) for k in range(have, need)]
            P = np.array([s.position for s in samples])
            Q = np.array([s.quaternion for s in samples])
            R = Rotation.from_quat(Q).as_matrix()
            L = np.array([ik.leg_lengths(self.geometry, p, r) for p, r in zip(P, R)])
            self.positions = np.r_[self.positions, P]
            self.quaternions = np.r_[self.quaternions, Q]
            self.twists = np.r_[self.twists, [s.twist for s in samples]]
            self.accelerations = np.r_[self.accelerations, [s.acceleration for s in samples]]
            self.lengths = np.r_[self.lengths, L]
        return self

    def initial_pose(self, k: int = 0) -> list:
        """Pose of sample ``k`` as x, y, z, qx, qy, qz, qw (for ``fk_initial_pose``)."""
        i = k % PERIOD_SAMPLES
        return np.r_[self.positions[i], self.quaternions[i]].tolist()

    def target_pose(self, k: int) -> PoseStamped:
        """Input of ik_node: the target pose of sample ``k``."""
        i = k % PERIOD_SAMPLES
        msg = PoseStamped()
        _stamp(msg, k)
        msg.header.frame_id = self.base_frame
        p, o = msg.pose.position, msg.pose.orientation
        p.x, p.y, p.z = self.positions[i].tolist()
        o.x, o.y, o.z, o.w = self.quaternions[i].tolist()
        return msg

    def joint_state(self, k: int) -> JointState:
        """Input of fk_node: the leg lengths of sample ``k``."""
        msg = JointState(name=self.names, position=self.lengths[k % PERIOD_SAMPLES].tolist())
        _stamp(msg, k)
        return msg

    def trajectory(self, k: int) -> MultiDOFJointTrajectory:
        """Input of dynamics_node: a one-point setpoint (pose, twist, acceleration)."""
        i = k % PERIOD_SAMPLES
        tf = Transform()
        tf.translation.x, tf.translation.y, tf.translation.z = self.positions[i].tolist()
        r = tf.rotation
        r.x, r.y, r.z, r.w = self.quaternions[i].tolist()
        v, a = Twist(), Twist()
        v.linear.x, v.linear.y, v.linear.z, v.angular.x, v.angular.y, v.angular.z = \
            self.twists[i].tolist()
        a.linear.x, a.linear.y, a.linear.z, a.angular.x, a.angular.y, a.angular.z = \
            self.accelerations[i].tolist()
        msg = MultiDOFJointTrajectory(points=[MultiDOFJointTrajectoryPoint(
            transforms=[tf], velocities=[v], accelerations=[a])])
        _stamp(msg, k)
        msg.header.frame_id = self.base_frame
        return msg


@functools.lru_cache(maxsize=4)
def _streams(config) -> MotionStream:
    return MotionStream(config)


def motion_stream(config, count: int) -> MotionStream:
    """Return the :class:`MotionStream` of a params file (one per file) with ``count`` ready."""
    return _streams(config).prepare(count)


class Recorder:
    """Arrival times, by input index, of the answers on one output topic."""

    def __init__(self, probe, msg_type, topic: str, capacity: int):
        self.topic = topic
        self.arrivals = np.full(capacity, np.nan)
        self.received = 0           # answers with an index inside [start, start + count)
        self.foreign = 0            # answers whose stamp is not one of this window's
        self.hooks = []             # hook(k, msg) for each answer recorded
        self._start = 0
        self._count = 0
        probe.create_subscription(msg_type, topic, self._on_output, reliable(PROBE_DEPTH))

    def arm(self, start: int, count: int) -> None:
        """Start counting answers to inputs ``start .. start + count - 1``."""
        if count > self.arrivals.size:
            self.arrivals = np.full(count, np.nan)
        self.arrivals[:count] = np.nan
        self._start, self._count = start, count
        self.received = self.foreign = 0

    def _on_output(self, msg) -> None:
        i = index_of(msg.header.stamp) - self._start
        if 0 <= i < self._count and math.isnan(self.arrivals[i]):
            self.arrivals[i] = time.perf_counter()
            self.received += 1
            for hook in self.hooks:
                hook(self._start + i, msg)
        else:
            self.foreign += 1


@dataclass(frozen=True)
class OutputResult:
    """
    What came back on one output topic for one offered stream.

    :ivar topic: the output topic.
    :ivar sent: inputs sent.
    :ivar received: answers received (after the drain).
    :ivar backlog: inputs not yet answered when the last input went out but answered
        during the drain (the queue at the end; lost inputs are not in it).
    :ivar latest_lag: time from sending the last input to its answer, s (nan: lost).
    :ivar latencies: answer arrival minus input send time of every answer, s.
    :ivar rate: answers per second between the first and the last answer, Hz.
    :ivar foreign: answers with a stamp outside the stream (duplicates, stale ones).
    """

    topic: str
    sent: int
    received: int
    backlog: int
    latest_lag: float
    latencies: np.ndarray
    rate: float
    foreign: int

    @property
    def lost(self) -> int:
        """Count the inputs never answered."""
        return self.sent - self.received


@dataclass(frozen=True)
class StreamResult:
    """
    One offered stream: the sender's figures, memory and one result per output topic.

    :ivar offered: the rate asked for, Hz.
    :ivar sender_rate: the rate the inputs actually went out at, Hz.
    :ivar late: largest delay of a send behind its wall-clock deadline, s.
    :ivar rss_warm, rss_end, rss_drained: VmRSS after the warm-up inputs, after the last
        input and after the drain, kB.
    :ivar measured_s: wall time from the end of the warm-up to the last input, s.
    :ivar outputs: topic -> :class:`OutputResult`.
    """

    offered: float
    sender_rate: float
    late: float
    rss_warm: float
    rss_end: float
    rss_drained: float
    measured_s: float
    outputs: dict

    @property
    def rss_growth(self) -> float:
        """RSS growth from the end of the warm-up to the last input, kB."""
        return self.rss_end - self.rss_warm

    @property
    def rss_growth_per_minute(self) -> float:
        """RSS growth per minute of measured stream, kB/min."""
        return self.rss_growth / self.measured_s * 60.0 if self.measured_s > 0 else math.nan


class Load:
    """
    A probe in an executor that offers paced input streams and records the answers.

    :param executor: the executor spinning the probe and the nodes under test.
    :param probe: the node that publishes inputs and subscribes outputs.
    :param inputs: ``(msg_type, topic, make_input)`` per input topic; ``make_input(k)``
        returns the k-th input with its stamp set.
    :param outputs: ``(msg_type, topic)`` per output topic answering the inputs.
    """

    def __init__(self, executor, probe, inputs, outputs, capacity: int = 1):
        self.executor = executor
        self._probe = probe
        self._inputs = [(probe.create_publisher(t, topic, reliable(PROBE_DEPTH)), make)
                        for t, topic, make in inputs]
        self._recorders = [Recorder(probe, t, topic, capacity) for t, topic in outputs]
        self.next_index = 0

    def watch(self, topic: str, hook) -> None:
        """Call ``hook(k, msg)`` with each answer to input ``k`` recorded on ``topic``."""
        (rec,) = [r for r in self._recorders if r.topic == topic]
        rec.hooks.append(hook)

    def spin_for(self, seconds: float) -> None:
        """Spin the executor for ``seconds``."""
        deadline = time.perf_counter() + seconds
        while time.perf_counter() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def wait_connected(self, timeout: float = 10.0) -> bool:
        """Spin until every input has a subscriber and every output a publisher."""
        deadline = time.perf_counter() + timeout
        while time.perf_counter() < deadline:
            if all(pub.get_subscription_count() >= 1 for pub, _ in self._inputs) and all(
                    self._probe.count_publishers(rec.topic) >= 1 for rec in self._recorders):
                return True
            self.executor.spin_once(timeout_sec=0.01)
        return False

    def offer(self, rate: float, count: int, *, warmup: int = 0,
              drain: float = 2.0) -> StreamResult:
        """
        Offer ``count`` inputs on every input topic at ``rate`` Hz and collect the answers.

        The first ``warmup`` inputs are sent and answered like the others but left out of
        the latency figures; the RSS baseline is taken when the last of them went out.
        After the last input the executor spins until every answer is in or ``drain``
        seconds passed without a new one.
        """
        start = self.next_index
        self.next_index += count
        for rec in self._recorders:
            rec.arm(start, count)
        sends = np.full(count, np.nan)
        publish = [(pub.publish, make) for pub, make in self._inputs]
        spin_once = self.executor.spin_once
        clock = time.perf_counter
        period = 1.0 / rate
        rss_warm = rss_kb() if warmup <= 0 else math.nan
        t_warm = math.nan
        late = 0.0
        t0 = clock() + 0.001
        k = 0
        while k < count:
            now = clock()
            due = min(count, int((now - t0) * rate) + 1)
            while k < due:
                msgs = [make(start + k) for _, make in publish]
                sends[k] = t = clock()
                for (pub, _), msg in zip(publish, msgs):
                    pub(msg)
                late = max(late, t - (t0 + k * period))
                k += 1
                if k == warmup:
                    rss_warm, t_warm = rss_kb(), clock()
            if k < count:
                wait = t0 + k * period - clock()
                spin_once(timeout_sec=wait if wait > 0.0 else 0.0)
        t_end = clock()
        rss_end = rss_kb()
        at_end = [rec.received for rec in self._recorders]
        received = [rec.received for rec in self._recorders]
        quiet_since = clock()
        while clock() - quiet_since < drain and any(
                rec.received < count for rec in self._recorders):
            spin_once(timeout_sec=0.01)
            now_received = [rec.received for rec in self._recorders]
            if now_received != received:
                received, quiet_since = now_received, clock()
        rss_drained = rss_kb()
        outputs = {}
        for rec, answered in zip(self._recorders, at_end):
            arrivals = rec.arrivals[:count]
            ok = ~np.isnan(arrivals)
            lat = (arrivals - sends)[ok]
            lat_measured = (arrivals - sends)[warmup:][ok[warmup:]]
            got = np.flatnonzero(ok)
            span = arrivals[got].max() - arrivals[got].min() if got.size > 1 else 0.0
            outputs[rec.topic] = OutputResult(
                topic=rec.topic, sent=count, received=rec.received,
                backlog=rec.received - answered,
                latest_lag=float(arrivals[-1] - sends[-1]),
                latencies=lat_measured if lat_measured.size else lat,
                rate=(got.size - 1) / span if span > 0 else math.nan, foreign=rec.foreign)
        if math.isnan(t_warm):
            t_warm = t0
        sender_rate = (count - 1) / (sends[-1] - sends[0]) if count > 1 else math.nan
        return StreamResult(offered=rate, sender_rate=sender_rate, late=late,
                            rss_warm=rss_warm, rss_end=rss_end, rss_drained=rss_drained,
                            measured_s=t_end - t_warm, outputs=outputs)


class Session:
    """
    A private context, the events executor, a probe and the nodes made by the factories.

    Usage: ``with Session([lambda ctx: IKNode(context=ctx, ...)]) as s: s.load(...)``.
    """

    def __init__(self, factories, executor: str = 'events'):
        self._factories = factories
        self._kind = executor
        self.nodes = []

    def __enter__(self):
        from rclpy.context import Context

        self.context = Context()
        rclpy.init(context=self.context)
        self.executor = make_executor(self._kind, self.context)
        self.probe = rclpy.create_node('load_probe', context=self.context)
        self.executor.add_node(self.probe)
        try:
            for make in self._factories:
                with sensor_qos_preserved():
                    node = make(self.context)
                self.nodes.append(node)
                self.executor.add_node(node)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        return self

    def load(self, inputs, outputs) -> Load:
        """Return a :class:`Load` on this session's probe and executor."""
        return Load(self.executor, self.probe, inputs, outputs)

    def __exit__(self, *exc):
        for node in self.nodes + [self.probe]:
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        rclpy.shutdown(context=self.context)
        return False


def passes(result: StreamResult, backlog_time: float = 0.01) -> bool:
    """
    Whether a stream was sustained: nothing lost, the sender kept its rate, no backlog.

    The backlog allowed is ``backlog_time`` of stream (at least 10 inputs): what is in
    flight within one latency, not a queue that grows.
    """
    limit = max(10, int(result.offered * backlog_time))
    return (result.sender_rate >= 0.98 * result.offered
            and all(o.lost == 0 and o.backlog <= limit for o in result.outputs.values()))


@dataclass(frozen=True)
class RateSearch:
    """
    Highest offered rate sustained (see :func:`passes`) and how the search ended.

    :ivar rate: highest rate that passed, Hz (0: none did).
    :ivar failed: lowest rate that failed, Hz (inf: none did within ``max_rate``).
    :ivar sender_limited: the failure was the sender not reaching the offered rate.
    :ivar steps: ``(offered rate, passed)`` in the order tried.
    """

    rate: float
    failed: float
    sender_limited: bool
    steps: tuple


def max_rate(load: Load, *, start: float = 250.0, factor: float = 1.5,
             max_rate: float = 20_000.0, step_s: float = 1.0, refine: int = 3,
             settle_s: float = 0.2, tries: int = 2) -> RateSearch:
    """
    Step the offered rate up by ``factor`` until a stream fails, then bisect ``refine`` times.

    Each step offers ``step_s`` seconds of inputs on the same nodes (stamps keep
    increasing) and passes when one of ``tries`` streams passes :func:`passes` (a stall of
    the shared machine can spoil one); between streams the executor spins ``settle_s`` so
    that a failed stream's leftovers do not count against the next.
    """
    steps = []
    good, bad, limited = 0.0, math.inf, False

    def trial(rate):
        nonlocal limited
        for _ in range(tries):
            load.spin_for(settle_s)
            result = load.offer(rate, max(20, int(rate * step_s)), drain=1.0)
            if passes(result):
                steps.append((rate, True))
                return True
        steps.append((rate, False))
        limited = result.sender_rate < 0.98 * rate
        return False

    rate = start
    while rate <= max_rate:
        if not trial(rate):
            bad = rate
            break
        good = rate
        rate *= factor
    if good == 0.0 and math.isfinite(bad):
        # Even the first step failed: step down instead.
        rate = start / factor
        while rate >= 1.0:
            if trial(rate):
                good = rate
                break
            bad = rate
            rate /= factor
    if math.isfinite(bad) and good > 0.0:
        for _ in range(refine):
            mid = math.sqrt(good * bad)
            if trial(mid):
                good = mid
            else:
                bad = mid
    return RateSearch(rate=good, failed=bad, sender_limited=limited, steps=tuple(steps))
