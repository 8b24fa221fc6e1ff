# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
A client of the suite: send target poses, report how the estimated pose settles on each.

It is written as a node of another package would be (rclpy, standard messages and the
Python standard library only, nothing imported from stewart_ros), to be copied into a
control stack. It sends a few target poses to a running suite (``ik_node``, the actuators
or ``sim_node``, ``fk_node``), waits on each for the estimated pose to settle and prints,
per target, the tracking error (position in m, angle in rad), the settle time and what
``fk_node`` reports of its forward kinematics. For each target it

1. asks ``ik_node`` whether the pose is reachable (``check_pose`` -> ``reachability``,
   matched by stamp): an unreachable target is reported with the limits it violates and
   never sent;
2. streams it on ``target_pose`` (PoseStamped, base frame, fresh stamp at ``RATE`` Hz);
   where the mechanism cannot reach the pose exactly (a 3-PRS: parasitic motion),
   ``ik_node`` answers on ``reachable_pose`` and that pose is the reference;
3. takes it as settled once every ``estimated_pose`` stays within both tolerances of the
   reference for ``--hold`` seconds; the settle time runs from the first send to the first
   estimate of that stretch, on the node's clock;
4. then waits for the next ``fk_node`` status on ``/diagnostics`` and reports it.

Exit code: 0 when every target settled, 1 when one did not (unreachable, or not within the
tolerances before ``--timeout``), 2 for a bad command line or targets file, 3 when the suite
does not answer (no ``ik_node``/``fk_node`` within ``--discovery-timeout``), 130 on SIGINT
or SIGTERM. Arguments in a ``--ros-args`` section (to a closing ``--`` or the end) go to
rclpy (``-r __ns:=/rig``, ...).
"""

import argparse
from collections import deque
import csv
from dataclasses import dataclass
import json
import math
import os
import re
import signal
import stat
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseStamped
from rcl_interfaces.srv import GetParameters
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from rclpy.utilities import remove_ros_args

#: Rate at which the current target is sent again, Hz (a setpoint stream, as stacks send).
RATE = 10.0
#: Longest wait for an answer of ``ik_node`` to ``check_pose``, s.
CHECK_TIMEOUT = 2.0
#: Longest wait for a status of ``fk_node`` after settling, s (it reports every second).
STATUS_TIMEOUT = 2.5
#: Most estimates kept between two looks at them (a few seconds at the suite's 200 Hz).
ESTIMATES_KEPT = 2000
#: Longest text quoted from an answer of the suite in a report.
QUOTED_CHARS = 200
#: Exit codes (141: the reader of the output went away, 128 + SIGPIPE).
OK, NOT_SETTLED, USAGE, NO_SUITE, INTERRUPTED, CLOSED_PIPE = 0, 1, 2, 3, 130, 141


@dataclass
class Result:
    """What happened to one target (``outcome``: settled, timeout or unreachable)."""

    index: int
    label: str
    target: tuple
    outcome: str = 'timeout'
    reference: tuple = None
    reference_topic: str = 'target_pose'
    estimate: tuple = None
    estimate_stamp: tuple = None
    position_error: float = math.nan
    angle_error: float = math.nan
    settle_time: float = math.nan
    fk_status: str = 'no status received'
    fk_certified: str = ''
    message: str = ''


# --- targets ---------------------------------------------------------------------------
# Kept in this file with the client (past the ~300 lines of a module of the suite) so that
# the example is one file to copy.

#: Largest targets file read, bytes, and most targets taken from it.
MAX_FILE_BYTES = 1_000_000
MAX_TARGETS = 1000
#: Largest magnitude of a value of a targets file (m or rad): anything beyond is a typo.
MAX_VALUE = 1000.0
#: Largest accepted | |q| - 1 | of a quaternion in a targets file (it is then normalised).
QUATERNION_TOLERANCE = 1e-3
QUATERNION_COLUMNS = ('x', 'y', 'z', 'qx', 'qy', 'qz', 'qw')
RPY_COLUMNS = ('x', 'y', 'z', 'roll', 'pitch', 'yaw')


class TargetsError(ValueError):
    """A targets file that cannot be used; the message names the file, line and column."""


def quaternion_product(q1, q2) -> tuple:
    """Return ``q1 * q2`` (x, y, z, w): the rotation ``q2`` followed by ``q1``."""
    x1, y1, z1, w1 = q1
    x2, y2, z2, w2 = q2
    return (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def quaternion_from_rpy(roll: float, pitch: float, yaw: float) -> tuple:
    """Quaternion (x, y, z, w) of fixed-axis roll, pitch, yaw (rad; REP-103, Rz Ry Rx)."""
    cr, sr = math.cos(roll / 2), math.sin(roll / 2)
    cp, sp = math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy)


#: The built-in set: (label, offset from home x, y, z in m, roll, pitch, yaw in rad about
#: the base axes). Small moves that every shipped mechanism reaches from its home pose.
BUILTIN = (('home', 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
           ('up 20 mm', 0.0, 0.0, 0.02, 0.0, 0.0, 0.0),
           ('x+15 y-10 mm', 0.015, -0.01, 0.0, 0.0, 0.0, 0.0),
           ('roll 3 deg', 0.0, 0.0, 0.0, math.radians(3.0), 0.0, 0.0),
           ('pitch-3 yaw5', 0.0, 0.0, 0.01, 0.0, math.radians(-3.0), math.radians(5.0)),
           ('home', 0.0, 0.0, 0.0, 0.0, 0.0, 0.0))


def builtin_targets(home) -> list:
    """Return ``[(label, pose)]`` of the built-in set around ``home`` (x, y, z, qx..qw)."""
    out = []
    for label, dx, dy, dz, roll, pitch, yaw in BUILTIN:
        q = quaternion_product(quaternion_from_rpy(roll, pitch, yaw), home[3:])
        out.append((label, (home[0] + dx, home[1] + dy, home[2] + dz) + q))
    return out


def _number(text: str, where: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise TargetsError(f'{where}: {text[:40]!r} is not a number') from None
    if not abs(value) <= MAX_VALUE:
        raise TargetsError(f'{where}: {value} is not finite or beyond {MAX_VALUE:g}')
    return value


def _pose(row: dict, where: str) -> tuple:
    values = {k: _number(v, f'{where}, column {k}') for k, v in row.items() if k != 'label'}
    if 'qw' in values:
        q = tuple(values[k] for k in ('qx', 'qy', 'qz', 'qw'))
        norm = math.hypot(*q)
        if abs(norm - 1.0) > QUATERNION_TOLERANCE:
            raise TargetsError(f'{where}: quaternion norm {norm:.6g} is not within '
                               f'{QUATERNION_TOLERANCE:g} of 1')
        q = tuple(v / norm for v in q)
    else:
        q = quaternion_from_rpy(values['roll'], values['pitch'], values['yaw'])
    return (values['x'], values['y'], values['z']) + q


def _cells(line: str, where: str) -> list:
    """Split one line of a targets file (a quote left open ends there: it is an error)."""
    try:
        return next(csv.reader([line], skipinitialspace=True, strict=True))
    except csv.Error as err:
        raise TargetsError(f'{where}: not a CSV line ({err})') from None


def read_targets(path: str) -> list:
    """
    Read a targets file: CSV, a header line, one target pose (of P in B) per line.

    Header ``x,y,z,qx,qy,qz,qw`` (m, quaternion x, y, z, w) or ``x,y,z,roll,pitch,yaw``
    (m, rad), in any order, with an optional ``label`` column; blank lines and lines
    starting with ``#`` are skipped.

    :returns: ``[(label, (x, y, z, qx, qy, qz, qw))]``.
    :raises TargetsError: naming the file, the line and the column of what is wrong.
    """
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):     # a FIFO nobody writes to waits forever
            raise TargetsError(f'{path}: not a regular file')
        with open(path, 'rb') as stream:
            data = stream.read(MAX_FILE_BYTES + 1)
    except OSError as err:
        raise TargetsError(f'{path}: {err.strerror or err}') from None
    if len(data) > MAX_FILE_BYTES:
        raise TargetsError(f'{path}: larger than {MAX_FILE_BYTES} bytes')
    try:
        text = data.decode('utf-8')
    except UnicodeDecodeError:
        raise TargetsError(f'{path}: not a UTF-8 text file') from None
    if '\0' in text:
        raise TargetsError(f'{path}: not a text file (NUL bytes)')
    lines = [(n, line) for n, line in enumerate(text.splitlines(), start=1)
             if line.strip() and not line.lstrip().startswith('#')]
    if not lines:
        raise TargetsError(f'{path}: no header line')
    rows = [_cells(line, f'{path}, line {number}') for number, line in lines]
    header = [name.strip().lower() for name in rows[0]]
    columns = sorted(set(header) - {'label'})
    if len(set(header)) != len(header) or columns not in (sorted(QUATERNION_COLUMNS),
                                                          sorted(RPY_COLUMNS)):
        raise TargetsError(f'{path}, line {lines[0][0]}: header {",".join(header)[:80]!r}; '
                           f'expected {",".join(QUATERNION_COLUMNS)} or '
                           f'{",".join(RPY_COLUMNS)} (and optionally label)')
    targets = []
    for (number, _), cells in zip(lines[1:], rows[1:]):
        where = f'{path}, line {number}'
        if len(cells) != len(header):
            raise TargetsError(f'{where}: {len(cells)} values, the header has {len(header)}')
        if len(targets) == MAX_TARGETS:
            raise TargetsError(f'{path}: more than {MAX_TARGETS} targets')
        row = dict(zip(header, cells))
        label = ''.join(c if c.isprintable() else '?' for c in row.get('label', ''))[:40]
        targets.append((label or f'target {len(targets) + 1}', _pose(row, where)))
    if not targets:
        raise TargetsError(f'{path}: no target after the header')
    return targets


def angle_between(q1, q2) -> float:
    """Rotation angle between two unit quaternions (x, y, z, w), rad, in [0, pi]."""
    x, y, z, w = quaternion_product((-q1[0], -q1[1], -q1[2], q1[3]), q2)
    return 2.0 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w))


def pose_error(reference, estimate):
    """Return the position error (m) and the angle error (rad) of a pose against another."""
    return math.dist(reference[:3], estimate[:3]), angle_between(reference[3:], estimate[3:])


def pose_tuple(pose) -> tuple:
    """Return a geometry_msgs/Pose as (x, y, z, qx, qy, qz, qw)."""
    p, o = pose.position, pose.orientation
    return (p.x, p.y, p.z, o.x, o.y, o.z, o.w)


class TargetClient(Node):
    """Publishes targets and queries; keeps what the suite answers, for :func:`run`."""

    def __init__(self, ik_node: str, fk_node: str, **kwargs):
        super().__init__('stewart_target_client', **kwargs)
        self.target_pub = self.create_publisher(PoseStamped, 'target_pose', 10)
        self.check_pub = self.create_publisher(PoseStamped, 'check_pose', 10)
        self.create_subscription(PoseStamped, 'estimated_pose', self._on_estimate, 50)
        self.create_subscription(PoseStamped, 'reachable_pose', self._on_reachable, 10)
        self.create_subscription(DiagnosticArray, 'reachability', self._on_reachability, 10)
        self.create_subscription(DiagnosticArray, '/diagnostics', self._on_diagnostics, 50)
        self.parameters = self.create_client(GetParameters, f'{ik_node}/get_parameters')
        self._fk_status_name = f'{fk_node}: forward kinematics'
        self._ik_status_name = f'{ik_node}: inverse kinematics'
        self.target = None              # (x, y, z, qx, qy, qz, qw) being sent, or None
        self.base_frame = ''
        self.sent_stamps = set()        # (sec, nanosec) of the current target's messages
        self.estimates = deque(maxlen=ESTIMATES_KEPT)  # (receipt ns, pose, frame, stamp)
        self.reached = None             # the reference ik_node gave for the current target
        self.query = None               # stamp of the reachability query awaiting its answer
        self.answer = None              # the answer to it (DiagnosticStatus)
        self.fk_status = None           # (receipt ns, DiagnosticStatus)
        self.ik_status = None
        self._last_stamp_ns = 0
        self.create_timer(1.0 / RATE, self.send)

    def now_ns(self) -> int:
        """Return the time on the node's clock, ns."""
        return self.get_clock().now().nanoseconds

    def _stamped(self, pose) -> PoseStamped:
        """Return a PoseStamped of a pose tuple, stamped later than every earlier one."""
        stamp_ns = max(self.now_ns(), self._last_stamp_ns + 1)
        self._last_stamp_ns = stamp_ns
        msg = PoseStamped()
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
        msg.header.frame_id = self.base_frame
        p, o = msg.pose.position, msg.pose.orientation
        p.x, p.y, p.z, o.x, o.y, o.z, o.w = (float(v) for v in pose)
        return msg

    def check(self, pose) -> None:
        """Publish a reachability query; its answer (same stamp) lands in ``answer``."""
        msg = self._stamped(pose)
        self.query, self.answer = (msg.header.stamp.sec, msg.header.stamp.nanosec), None
        self.check_pub.publish(msg)

    def send(self) -> None:
        """Send the current target again, with a fresh stamp (the timer's callback)."""
        if self.target is not None:
            msg = self._stamped(self.target)
            self.sent_stamps.add((msg.header.stamp.sec, msg.header.stamp.nanosec))
            self.target_pub.publish(msg)

    def start(self, target) -> None:
        """Make ``target`` the current target and send it at once."""
        self.target, self.sent_stamps, self.reached = target, set(), None
        self.estimates.clear()
        self.send()

    def _on_estimate(self, msg: PoseStamped) -> None:
        stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        self.estimates.append((self.now_ns(), pose_tuple(msg.pose), msg.header.frame_id, stamp))

    def _on_reachable(self, msg: PoseStamped) -> None:
        if (msg.header.stamp.sec, msg.header.stamp.nanosec) in self.sent_stamps:
            self.reached = pose_tuple(msg.pose)

    def _on_reachability(self, msg: DiagnosticArray) -> None:
        # Other clients' queries are answered on the same topic: keep the answer to ours.
        if msg.status and (msg.header.stamp.sec, msg.header.stamp.nanosec) == self.query:
            self.answer = msg.status[0]

    def _on_diagnostics(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == self._fk_status_name:
                self.fk_status = (self.now_ns(), status)
            elif status.name == self._ik_status_name:
                self.ik_status = (self.now_ns(), status)


def shortened(text: str) -> str:
    """Return an answer of the suite shortened to ``QUOTED_CHARS`` for a report."""
    return text if len(text) <= QUOTED_CHARS else text[:QUOTED_CHARS - 3] + '...'


def status_values(status: DiagnosticStatus) -> dict:
    """Return the key-value pairs of a diagnostic status as a dict."""
    return {kv.key: kv.value for kv in status.values}


class Runner:
    """
    The sequence of targets: spins the client, stops on a signal.

    :param signals: a list the signal handlers append to (non-empty: stop).
    """

    def __init__(self, client: TargetClient, args, signals: list):
        self.client, self.args, self._signals = client, args, signals
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(client)

    @property
    def interrupted(self) -> bool:
        """Tell whether SIGINT or SIGTERM arrived."""
        return bool(self._signals)

    def spin_until(self, predicate, timeout: float) -> bool:
        """Spin until ``predicate()`` holds, ``timeout`` s pass (steady clock) or a signal."""
        # Timeouts run on the steady clock: a person is waiting, whatever ROS time does.
        deadline = time.monotonic() + timeout
        while not self.interrupted:
            if predicate():
                return True
            if time.monotonic() >= deadline:
                return False
            self.executor.spin_once(timeout_sec=0.02)
        return False

    def discover(self) -> str:
        """Wait for the suite; return what is missing ('' when everything answers)."""
        c = self.client
        needs = {'subscriber of target_pose': c.target_pub.get_subscription_count,
                 'subscriber of check_pose': c.check_pub.get_subscription_count,
                 'publisher of estimated_pose': lambda: c.count_publishers('estimated_pose'),
                 f'service {c.parameters.srv_name}': c.parameters.service_is_ready}
        self.spin_until(lambda: all(f() for f in needs.values()), self.args.discovery_timeout)
        return ', '.join(name for name, f in needs.items() if not f())

    def suite_parameters(self) -> dict:
        """Read ``base_frame`` and ``home_pose`` from ``ik_node``'s parameter service."""
        future = self.client.parameters.call_async(
            GetParameters.Request(names=['base_frame', 'home_pose']))
        if not self.spin_until(future.done, self.args.discovery_timeout) or \
                future.result() is None or len(future.result().values) != 2:
            return None
        frame, home = future.result().values
        home = tuple(home.double_array_value)
        if len(home) != 7 or not all(math.isfinite(v) for v in home):
            return None
        return {'base_frame': frame.string_value, 'home_pose': home}

    def track(self, result: Result) -> Result:
        """Send one target and follow the estimate until it settles or time runs out."""
        c, args = self.client, self.args
        c.check(result.target)
        if self.spin_until(lambda: c.answer is not None, CHECK_TIMEOUT) and \
                c.answer.level != DiagnosticStatus.OK:
            result.outcome = 'unreachable'
            result.message = f'{args.ik_node}: {shortened(c.answer.message)}'
            return result
        started = c.now_ns()
        c.start(result.target)
        settling = Settling(result, args, c)
        if self.spin_until(settling.settled, args.timeout):
            result.outcome = 'settled'
            result.settle_time = (settling.within_since - started) * 1e-9
        elif c.ik_status is not None and c.ik_status[0] > started and \
                c.ik_status[1].level != DiagnosticStatus.OK:
            values = status_values(c.ik_status[1])
            reason = values.get('last_rejection', c.ik_status[1].message)
            result.message = f'{args.ik_node}: {shortened(reason)}'
        asked = c.now_ns()
        self.spin_until(lambda: c.fk_status is not None and c.fk_status[0] > asked,
                        STATUS_TIMEOUT)
        settling.settled()              # the estimates that came in meanwhile
        if c.fk_status is not None and c.fk_status[0] > started:
            values = status_values(c.fk_status[1])
            result.fk_status = shortened(values.get('status', c.fk_status[1].message))
            result.fk_certified = shortened(values.get('certified_unique', ''))
        return result


class Settling:
    """
    The settle rule over the estimates of one target, filling its :class:`Result`.

    Settled: every estimate since ``within_since`` (receipt time, ns on the node's clock)
    within both tolerances of the reference, for at least ``args.hold`` s.
    """

    def __init__(self, result: Result, args, client: TargetClient):
        self.result, self.args, self.client = result, args, client
        self.within_since = None

    def settled(self) -> bool:
        """Take the estimates received since the last call; tell whether it has settled."""
        c, r, args = self.client, self.result, self.args
        while c.estimates:
            received, pose, frame, stamp = c.estimates.popleft()
            if frame not in ('', c.base_frame):
                r.message = f'estimate in frame {frame[:40]!r}, not {c.base_frame!r}'
                continue
            r.reference = c.reached or r.target
            r.reference_topic = 'target_pose' if c.reached is None else 'reachable_pose'
            r.estimate, r.estimate_stamp = pose, stamp
            r.position_error, r.angle_error = pose_error(r.reference, pose)
            if not (r.position_error <= args.position_tolerance
                    and r.angle_error <= args.angle_tolerance):
                self.within_since = None
            elif self.within_since is None:
                self.within_since = received
        return (self.within_since is not None
                and c.now_ns() - self.within_since >= args.hold * 1e9)


def report(result: Result, args) -> str:
    """Return the line of one target: JSON, or text (errors in m and rad)."""
    if args.json:                   # NaN (nothing measured) as null: strict JSON
        return json.dumps({k: None if isinstance(v, float) and not math.isfinite(v) else v
                           for k, v in vars(result).items()})
    head = f'{result.index:3d} {result.label:<12.12}'
    if result.outcome == 'unreachable':
        return f'{head} unreachable: {result.message}'
    when = (f'settled in {result.settle_time:5.3f} s' if result.outcome == 'settled'
            else f'NOT settled in {args.timeout:g} s')
    certified = {'True': ', certified unique', 'False': ', not certified'}.get(
        result.fk_certified, '')
    against = '' if result.reference_topic == 'target_pose' else ' (to reachable_pose)'
    error = ('no estimate' if result.estimate is None else
             f'error {result.position_error:.1e} m {result.angle_error:.1e} rad{against}')
    line = f'{head} {when}  {error}  FK {result.fk_status}{certified}'
    return line + (f'  ({result.message})' if result.message else '')


def parse_args(argv) -> argparse.Namespace:
    """Read the command line (the part before ``--ros-args``); exit 2 when it is wrong."""
    parser = argparse.ArgumentParser(
        prog='target_client', description='Send target poses to a running stewart_ros suite '
        'and report how the estimated pose settles on each.')
    parser.add_argument('--targets', metavar='CSV', help='targets file (header x,y,z,qx,qy,'
                        'qz,qw or x,y,z,roll,pitch,yaw, optional label; m, rad); default: '
                        'a built-in set of small moves around the home pose')
    parser.add_argument('--position-tolerance', type=float, default=0.5e-3, metavar='M',
                        help='settled when the position error is at most this, m '
                        '(default 0.0005)')
    parser.add_argument('--angle-tolerance', type=float, default=1e-3, metavar='RAD',
                        help='... and the angle error at most this, rad (default 0.001)')
    parser.add_argument('--hold', type=float, default=0.2, metavar='S',
                        help='for this long, s (default 0.2)')
    parser.add_argument('--timeout', type=float, default=5.0, metavar='S',
                        help='time allowed to settle on each target, s (default 5)')
    parser.add_argument('--discovery-timeout', type=float, default=10.0, metavar='S',
                        help='time allowed to find the suite, s (default 10)')
    parser.add_argument('--ik-node', default='ik_node', help='name of the IK node')
    parser.add_argument('--fk-node', default='fk_node', help='name of the FK node')
    parser.add_argument('--json', action='store_true', help='one JSON object per target')
    args = parser.parse_args(argv)
    for name in ('position_tolerance', 'angle_tolerance', 'hold', 'timeout',
                 'discovery_timeout'):
        value = getattr(args, name)
        if not 0.0 < value <= 3600.0:
            parser.error(f'--{name.replace("_", "-")} must be in (0, 3600], got {value}')
    return args


def _ros_args_reason(err) -> str:
    """Say in one line why rcl refused a ``--ros-args`` section (no source locations)."""
    reason = re.sub(r', at [^,]*:[0-9]+', '', str(err)).strip()
    if type(err).__name__ == 'UnknownROSArgsError':
        reason = (f'unknown ROS arguments {reason} after --ros-args (the options of '
                  'target_client go before --ros-args or after a closing --)')
    return reason


#: Highest ROS_DOMAIN_ID Fast DDS maps to ports; above it, it ends the process itself.
DOMAIN_ID_MAX = 232


def start_problem(argv) -> str:
    """
    Say why ROS cannot start with ``argv`` and the environment ('' when it can).

    rcl takes UTF-8 arguments only (rclpy raises ``UnicodeEncodeError`` for bytes Python
    decoded with surrogate escapes); rcl reads ``ROS_DOMAIN_ID`` with ``strtoul``, so
    ``-1`` silently becomes the default domain 0 and ``010`` octal 8, and Fast DDS ends the
    process for a domain above 232.
    """
    for k, arg in enumerate(argv, start=1):
        try:
            arg.encode('utf-8')
        except UnicodeEncodeError:
            return f'argument {k} is not UTF-8 text'
    domain = os.environ.get('ROS_DOMAIN_ID', '').strip()
    if domain and not (re.fullmatch(r'0|[1-9][0-9]*', domain)
                       and int(domain) <= DOMAIN_ID_MAX):
        return f'ROS_DOMAIN_ID={domain[:40]!r} is not a domain id in [0, {DOMAIN_ID_MAX}]'
    return ''


def run(argv) -> int:
    """Run the client; ``argv`` without the program name. Returns the exit code."""
    problem = start_problem(argv)
    if problem:
        print(f'target_client: {problem}', file=sys.stderr)
        return USAGE
    try:
        # rclpy's own reading: options before --ros-args and after a closing -- are ours.
        # It parses the sections with rcl, which reads every params file there: the null
        # device stands in (a FIFO would be read here, then waited for by rclpy.init).
        split, in_section = list(argv), False
        for k, arg in enumerate(split[:-1]):
            if arg in ('--ros-args', '--'):
                in_section = arg == '--ros-args'
            elif in_section and arg == '--params-file':
                split[k + 1] = os.devnull
        own = remove_ros_args(['target_client', *split])[1:]
    except RuntimeError as err:      # rclpy's errors for a section it cannot parse
        print(f'target_client: {_ros_args_reason(err)}', file=sys.stderr)
        return USAGE
    args = parse_args(own)
    try:
        targets = read_targets(args.targets) if args.targets else None
    except TargetsError as err:
        print(f'target_client: {err}', file=sys.stderr)
        return USAGE
    interrupted = []
    for signum in (signal.SIGINT, signal.SIGTERM):
        # A flag only: the loops leave between two callbacks (rcl is not re-entered here).
        signal.signal(signum, lambda *_: interrupted.append(True))
    try:
        rclpy.init(args=['target_client', *argv], signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as err:      # rclpy's RCLError: the arguments after --ros-args
        print(f'target_client: {_ros_args_reason(err)}', file=sys.stderr)
        return USAGE
    client = TargetClient(args.ik_node, args.fk_node)
    runner = Runner(client, args, interrupted)
    try:
        return _run_targets(runner, targets, args)
    finally:
        runner.executor.remove_node(client)
        client.destroy_node()
        rclpy.try_shutdown()


def _run_targets(runner: Runner, targets, args) -> int:
    client = runner.client
    print(f'target_client: waiting for the suite (up to {args.discovery_timeout:g} s)',
          file=sys.stderr)
    missing = runner.discover()
    suite = None if missing else runner.suite_parameters()
    if runner.interrupted:
        print('target_client: interrupted', file=sys.stderr)
        return INTERRUPTED
    if suite is None:
        what = missing or f'answer from the parameter service of {args.ik_node}'
        print(f'target_client: the suite does not answer after {args.discovery_timeout:g} s '
              f'(no {what}). Is it running, in this ROS_DOMAIN_ID and namespace? For '
              'example: stewart_bringup --params-file config/hexapod.yaml --nodes ik_node '
              'sim_node fk_node', file=sys.stderr)
        return NO_SUITE
    client.base_frame = suite['base_frame']
    targets = targets or builtin_targets(suite['home_pose'])
    settled = 0
    for index, (label, pose) in enumerate(targets, start=1):
        result = runner.track(Result(index, label, pose))
        if runner.interrupted:
            print(f'target_client: interrupted at target {index}', file=sys.stderr)
            return INTERRUPTED
        print(report(result, args), flush=True)
        settled += result.outcome == 'settled'
    print(f'{settled} of {len(targets)} targets settled within {args.position_tolerance:g} m '
          f'and {args.angle_tolerance:g} rad', file=sys.stderr if args.json else sys.stdout)
    return OK if settled == len(targets) else NOT_SETTLED


def main() -> None:
    """Entry point: ``python3 examples/target_client.py [options] [--ros-args ...]``."""
    try:
        code = run(sys.argv[1:])
    except BrokenPipeError:
        # Whatever is still buffered would fail again at exit: send it nowhere.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        code = CLOSED_PIPE
    sys.exit(code)


if __name__ == '__main__':
    main()
