# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Planning a move or a stop with Ruckig, and checking every sample it will command.

Two kinds of plan:

* **along a line** (a move from rest, and a stop of such a move): one Ruckig DOF, the path
  parameter ``s`` from 0 to 1, and ``c(t) = c0 + s(t) (c1 - c0)``. The path is straight and
  translation and rotation progress together exactly, and the magnitude bounds hold exactly:
  ``s_dot <= V / |c1 - c0|`` per group (translation, rotation), likewise for acceleration
  and jerk. This is phase synchronisation done exactly (Ruckig's own is straight to about
  1e-9).
* **free** (a re-plan from a moving state, and its stop): one Ruckig DOF per coordinate, the
  per-axis bounds of :func:`~stewart_ros.core.move_spaces.axis_bounds` (a box inscribed in
  each magnitude bound), phase synchronisation when possible, else time synchronisation.
  Ruckig meets the target to about 1e-8 then (its profile tolerance); a move whose end
  misses the target by more than 1e-12 gets a second, from-rest segment of that size.

The pre-check samples the plan at the command times ``k / command_rate``, ``k = 1..K`` (the
last at the end of the Ruckig trajectory, a whole number of periods, and exactly the
target), :data:`CHUNK` cycles at a time, in one vectorised pass each
(:class:`~stewart_ros.core.ruckig_sampling.SampledTrajectory`, batch kinematics with rates
and accelerations). Position limits are checked with bounds tightened by :data:`MARGIN`; a
sample failing there is checked again by the exact single-sample code of the command cycle,
which decides, so the pre-check and the cycle never disagree. Speeds and accelerations
(actuators; magnitudes of the tool's velocity and acceleration) exceeding their bounds by
the ratio ``rho`` make the move planned again with its bounds scaled by ``s, s^2, s^3``,
``s <- 0.995 s min(1 / rho_v, 1 / sqrt(rho_a))`` (from rest an exact time scaling: rates
scale with ``s``, accelerations with ``s^2``), until they hold or ``s`` would fall below
``move_min_scale``.
"""

from dataclasses import dataclass
import math

import numpy as np
import ruckig

from stewart_ros.core.limits import LimitViolation
from stewart_ros.core.move_spaces import axis_bounds
from stewart_ros.core.ruckig_sampling import final_state, SampledTrajectory

#: Position bounds are tightened by this much (m, rad) in the vectorised pass.
MARGIN = 1e-9
#: Relative excess of a speed or acceleration the pre-check lets pass (rounding).
RATIO_TOLERANCE = 1e-9
#: Relative excess the check of each command cycle lets pass (the pre-check is stricter).
CYCLE_TOLERANCE = 1e-6
#: Largest distance (m or rad) of Ruckig's end from the target left to rounding.
EXACT = 1e-12
MAX_ITERATIONS = 12
SHRINK = 0.995
#: Cycles evaluated at once by the pre-check.
CHUNK = 8192

MAX_SPEED = 'max_speed'
MAX_ACCELERATION = 'max_acceleration'
LINEAR_VELOCITY = 'linear_velocity'
ANGULAR_VELOCITY = 'angular_velocity'
LINEAR_ACCELERATION = 'linear_acceleration'
ANGULAR_ACCELERATION = 'angular_acceleration'
_UNITS = {MAX_SPEED: 'm/s', MAX_ACCELERATION: 'm/s^2', LINEAR_VELOCITY: 'm/s',
          ANGULAR_VELOCITY: 'rad/s', LINEAR_ACCELERATION: 'm/s^2',
          ANGULAR_ACCELERATION: 'rad/s^2'}


class MotionViolation(LimitViolation):
    """A speed or acceleration above its bound (an actuator's, or the tool's magnitude)."""

    def __str__(self) -> str:
        unit = _UNITS[self.limit]
        return (f'{self.leg_name}: {self.limit} above bound {self.bound:.6g} {unit} '
                f'(value {self.value:.6g} {unit}, by {self.excess:.3g} {unit})')


@dataclass(frozen=True)
class MovePlan:
    """
    The answer to a move (or stop) request.

    :ivar accepted: True when the motion runs (a stop always runs).
    :ivar kind: ``'move'`` or ``'stop'``.
    :ivar reason: why it was refused, or what to know about it; empty otherwise.
    :ivar duration: time to the target (to rest), s, a whole number of command periods.
    :ivar scale: uniform slow-down ``s`` applied (1.0: none).
    :ivar limiting: the bound that made the slow-down necessary, e.g. ``leg_2.max_speed``
        or ``cartesian.angular_acceleration``; empty when ``scale`` is 1.
    :ivar first_failure_time: time of the first sample violating a position limit, s.
    :ivar failure_tool_pose: tool pose ``(p_WT, q_WT)`` of that sample.
    :ivar violations: the limits it (or the target) violates.
    :ivar target: tool pose ``(p_WT, q_WT)`` asked for (moves).
    :ivar reached: tool pose the mechanism reaches at the end (differs from ``target`` for a
        3-PRS, whose x, y and yaw follow from its constraints).
    :ivar tool_error: ``(distance m, angle rad)`` from ``target`` to ``reached``.
    :ivar straight: True for a plan along a line (from rest, or the stop of one).
    :ivar peak_actuator_speed: largest actuator speed of the motion, m/s.
    :ivar peak_actuator_acceleration: largest actuator acceleration, m/s^2.
    :ivar iterations: plans computed (more than 1 when slowed down).
    """

    accepted: bool
    kind: str
    reason: str = ''
    duration: float = 0.0
    scale: float = 1.0
    limiting: str = ''
    first_failure_time: float | None = None
    failure_tool_pose: tuple | None = None
    violations: tuple = ()
    target: tuple | None = None
    reached: tuple | None = None
    tool_error: tuple = (0.0, 0.0)
    straight: bool = False
    peak_actuator_speed: float = 0.0
    peak_actuator_acceleration: float = 0.0
    iterations: int = 0

    def as_dict(self) -> dict:
        """Plain-data form for JSON output and diagnostics."""
        return {'accepted': self.accepted, 'kind': self.kind, 'reason': self.reason,
                'duration': self.duration, 'scale': self.scale, 'limiting': self.limiting,
                'first_failure_time': self.first_failure_time,
                'violations': [v.as_dict() for v in self.violations],
                'tool_error': list(self.tool_error), 'straight': self.straight,
                'peak_actuator_speed': self.peak_actuator_speed,
                'peak_actuator_acceleration': self.peak_actuator_acceleration}


@dataclass(frozen=True)
class Line:
    """
    A straight plan's line: ``c = origin + s direction``, with the bounds on ``s``.

    :ivar bounds: ``(s_dot, s_ddot, s_dddot)`` bounds at scale 1.
    """

    origin: tuple
    direction: tuple
    bounds: tuple

    def coordinates(self, s, s_dot, s_ddot) -> tuple:
        """Coordinates ``(c, c_dot, c_ddot)`` of a path state, tuples."""
        d = self.direction
        return (tuple([a + s * b for a, b in zip(self.origin, d)]),
                tuple([s_dot * b for b in d]), tuple([s_ddot * b for b in d]))


class Segment:
    """One Ruckig trajectory of a plan: cycles ``first + 1 .. first + steps``."""

    def __init__(self, trajectory, first: int, period: float, line: Line | None):
        self.trajectory = trajectory
        self.first = first
        self.steps = int(round(trajectory.duration / period))
        self.line = line
        self.sampled = SampledTrajectory(trajectory)

    def at(self, t: float) -> tuple:
        """Coordinates ``(c, c_dot, c_ddot)`` at time ``t`` of the segment, tuples."""
        p, v, a = self.trajectory.at_time(t)[:3]
        if self.line is None:
            return tuple(p), tuple(v), tuple(a)
        return self.line.coordinates(p[0], v[0], a[0])

    def sample(self, times) -> tuple:
        """Coordinates at N times, arrays of shape (dofs, N)."""
        P, V, A = (x.T for x in self.sampled.sample(times))
        if self.line is None:
            return P, V, A
        o = np.asarray(self.line.origin, dtype=float)[:, None]
        d = np.asarray(self.line.direction, dtype=float)[:, None]
        return o + d * P, d * V, d * A


class Plan:
    """
    A planned motion: one or two segments, sampled at the command period.

    :ivar kind: ``'move'`` or ``'stop'``.
    :ivar steps: number of command cycles to the end; the last gives :attr:`final`.
    :ivar final: coordinates ``(c, c_dot, c_ddot)`` at the end (target, at rest).
    :ivar final_tool_quaternion: exact tool orientation at the end (hexapod moves), or None.
    :ivar line: the :class:`Line` of a straight plan, else None.
    """

    def __init__(self, kind, segments, period, anchor, final, final_tool_quaternion, scale,
                 line=None):
        self.kind = kind
        self.anchor = anchor
        self.period = period
        self.scale = scale
        self.final = final
        self.final_tool_quaternion = final_tool_quaternion
        self.line = line
        self.segments = segments
        self.steps = sum(s.steps for s in segments)
        self.duration = self.steps * period
        self.result = None

    def coordinates(self, k: int) -> tuple:
        """Coordinates ``(c, c_dot, c_ddot)`` of command cycle ``k`` (1-based), as tuples."""
        if k >= self.steps:
            return self.final
        for seg in self.segments:
            if k <= seg.first + seg.steps:
                return seg.at((k - seg.first) * self.period)
        return self.final

    def path_state(self, k: int) -> tuple:
        """``(s, s_dot, s_ddot)`` of cycle ``k`` of a straight plan (1, 0, 0 at the end)."""
        if k >= self.steps:
            seg = self.segments[-1]
            p, v, a = final_state(seg.trajectory)
            return (p[0], 0.0, 0.0)
        seg = next(s for s in self.segments if k <= s.first + s.steps)
        return tuple(x[0] for x in seg.trajectory.at_time((k - seg.first) * self.period)[:3])

    def tool_quaternion(self, k: int):
        """Return the exact tool orientation of cycle ``k`` when it is the target's, else None."""
        return self.final_tool_quaternion if k >= self.steps else None

    def samples(self, first: int = 1, last: int | None = None) -> tuple:
        """
        Coordinates of the cycles ``first..last`` (default: all, ``1..steps``).

        :returns: ``(C, C_dot, C_ddot)``, shape (last - first + 1, dofs) each; the row of
            cycle ``steps`` is :attr:`final`.
        """
        last = self.steps if last is None else last
        n = last - first + 1
        dofs = len(self.final[0])
        out = [np.empty((dofs, n)) for _ in range(3)]
        for seg in self.segments:
            lo, hi = max(first, seg.first + 1), min(last, seg.first + seg.steps)
            if lo > hi:
                continue
            times = np.arange(lo - seg.first, hi - seg.first + 1) * self.period
            for o, values in zip(out, seg.sample(times)):
                o[:, lo - first:hi - first + 1] = values
        if last == self.steps and n > 0:
            for o, values in zip(out, self.final):
                o[:, -1] = values
        return tuple(o.T for o in out)


def _ruckig(generator, dofs, kind, c0, v0, a0, target, bounds):
    otg = ruckig.Ruckig(dofs, generator.period)
    inp = ruckig.InputParameter(dofs)
    inp.current_position, inp.current_velocity = list(c0), list(v0)
    inp.current_acceleration = list(a0)
    inp.target_position = list(c0 if target is None else target)
    inp.target_velocity = [0.0] * dofs
    inp.target_acceleration = [0.0] * dofs
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (list(b) for b in bounds)
    inp.synchronization = ruckig.Synchronization.Phase
    inp.duration_discretization = ruckig.DurationDiscretization.Discrete
    if kind == 'stop':
        inp.control_interface = ruckig.ControlInterface.Velocity
    traj = ruckig.Trajectory(dofs)
    try:
        result = otg.calculate(inp, traj)
    except ruckig.RuckigError as err:
        message = str(err).strip().splitlines()[0] if str(err).strip() else 'error'
        raise ValueError(f'trajectory generation failed: {message}') from err
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise ValueError(f'trajectory generation failed: {result}')
    return traj


def line_bounds(groups, delta) -> tuple:
    """Bounds on the path parameter of the line ``delta`` (per group: magnitude / length)."""
    out = [math.inf] * 3
    for axes, magnitudes in groups:
        length = math.sqrt(sum(delta[i] * delta[i] for i in axes))
        if length > 0.0:
            out = [min(o, m / length) for o, m in zip(out, magnitudes)]
    return tuple(out)


def _segments(generator, kind, coords, goal, scale, line, path):
    """Compute the Ruckig segments of a plan at ``scale``."""
    period = generator.period
    if line is not None:
        bounds = [[b * scale ** (k + 1)] for k, b in enumerate(line.bounds)]
        s0, sd, sdd = path
        traj = _ruckig(generator, 1, kind, [s0], [sd], [sdd], None if goal is None else [1.0],
                       bounds)
        return [Segment(traj, 0, period, line)]
    c0, v0, a0 = coords
    delta = [g - c for g, c in zip(goal, c0)] if goal is not None else list(v0)
    bounds = axis_bounds(generator.space.groups, delta, v0, a0, generator.config.kinematic,
                         scale)
    dofs = generator.space.dofs
    first = Segment(_ruckig(generator, dofs, kind, c0, v0, a0, goal, bounds), 0, period, None)
    if kind == 'stop':
        return [first]
    end = final_state(first.trajectory)[0]
    if max(abs(e - t) for e, t in zip(end, goal)) <= EXACT:
        return [first]
    zero = [0.0] * dofs
    return [first, Segment(_ruckig(generator, dofs, kind, end, zero, zero, goal, bounds),
                           first.steps, period, None)]


def check_setpoint(generator, out) -> tuple:
    """
    Check one command cycle's sample beyond what its inverse kinematics checks.

    :param out: the tuple of :meth:`~stewart_ros.core.move_spaces.HexapodSpace.setpoint`.
    :returns: Cartesian soft-limit, actuator speed and acceleration, and tool magnitude
        violations (with :data:`CYCLE_TOLERANCE`).
    """
    cfg = generator.config
    found = cfg.cartesian.check(out[7], out[8]) if cfg.cartesian.active else ()
    slack = 1.0 + CYCLE_TOLERANCE
    speed, acceleration = cfg.leg_max_speed, cfg.leg_max_acceleration
    for i, (v, a) in enumerate(zip(out[5], out[6])):
        if abs(v) > speed[i] * slack:
            found += (MotionViolation(i, generator.mechanism.actuator_names[i], MAX_SPEED,
                                      abs(v), speed[i]),)
        if abs(a) > acceleration[i] * slack:
            found += (MotionViolation(i, generator.mechanism.actuator_names[i],
                                      MAX_ACCELERATION, abs(a), acceleration[i]),)
    k = cfg.kinematic
    vx, vy, vz, wx, wy, wz = out[9]
    ax, ay, az, bx, by, bz = out[10]
    for limit, square, bound in ((LINEAR_VELOCITY, vx * vx + vy * vy + vz * vz, k.linear[0]),
                                 (ANGULAR_VELOCITY, wx * wx + wy * wy + wz * wz, k.angular[0]),
                                 (LINEAR_ACCELERATION, ax * ax + ay * ay + az * az, k.linear[1]),
                                 (ANGULAR_ACCELERATION, bx * bx + by * by + bz * bz,
                                  k.angular[1])):
        if square > (bound * slack) ** 2:
            found += (MotionViolation(-1, 'cartesian', limit, math.sqrt(square), bound),)
    return found


def _ratios(generator, samples) -> tuple:
    """Worst ratio of speed-type and of acceleration-type quantities to their bounds."""
    cfg = generator.config
    names = generator.mechanism.actuator_names
    k = cfg.kinematic
    candidates_v, candidates_a = [], []
    for out, values, bounds, suffix in (
            (candidates_v, samples.rates, cfg.leg_max_speed, MAX_SPEED),
            (candidates_a, samples.accelerations, cfg.leg_max_acceleration, MAX_ACCELERATION)):
        peaks = np.max(np.abs(values), axis=0)
        for i, (peak, bound) in enumerate(zip(peaks, bounds)):
            out.append((float(peak) / bound, f'{names[i]}.{suffix}'))
    for out, vectors, bound, name in (
            (candidates_v, samples.tool_twist[:, :3], k.linear[0], LINEAR_VELOCITY),
            (candidates_v, samples.tool_twist[:, 3:], k.angular[0], ANGULAR_VELOCITY),
            (candidates_a, samples.tool_acceleration[:, :3], k.linear[1], LINEAR_ACCELERATION),
            (candidates_a, samples.tool_acceleration[:, 3:], k.angular[1],
             ANGULAR_ACCELERATION)):
        peak = float(np.sqrt(np.max(np.einsum('ij,ij->i', vectors, vectors))))
        out.append((peak / bound, f'cartesian.{name}'))
    return max(candidates_v), max(candidates_a)


def _position_violations(violations) -> tuple:
    return tuple(v for v in violations if not isinstance(v, MotionViolation))


def _position_failure(generator, plan, samples, first: int):
    """
    First cycle of a chunk (cycles ``first..``) violating a position limit, or None.

    :returns: ``(k, setpoint, violations)`` from the exact single-sample check.
    """
    cfg = generator.config
    ok = samples.within
    if cfg.cartesian.active:
        ok = ok & cfg.cartesian.within(samples.tool_position, samples.tool_quaternion,
                                       margin=MARGIN)
    for index in np.flatnonzero(~ok):
        k = int(index) + first
        sp = generator.evaluate(plan.coordinates(k), plan.anchor,
                                tool_quaternion=plan.tool_quaternion(k))
        position = _position_violations(sp.violations)
        if position:
            return k, sp, position
    return None


def _evaluate(generator, plan) -> tuple:
    """
    Check every cycle of a plan, :data:`CHUNK` cycles at a time (bounded memory).

    :returns: ``(failure or None, (rho_v, name), (rho_a, name), (peak speed, peak
        acceleration))``; the ratios and peaks cover the cycles up to the failure.
    """
    rho_v = rho_a = (0.0, '')
    peaks = (0.0, 0.0)
    for first in range(1, plan.steps + 1, CHUNK):
        last = min(plan.steps, first + CHUNK - 1)
        C, CD, CDD = plan.samples(first, last)
        samples = generator.space.evaluate(C, CD, CDD, plan.anchor, margin=MARGIN)
        failure = _position_failure(generator, plan, samples, first)
        if failure is not None:
            return failure, rho_v, rho_a, peaks
        r_v, r_a = _ratios(generator, samples)
        rho_v, rho_a = max(rho_v, r_v), max(rho_a, r_a)
        peaks = (max(peaks[0], float(np.max(np.abs(samples.rates)))),
                 max(peaks[1], float(np.max(np.abs(samples.accelerations)))))
    return None, rho_v, rho_a, peaks


class _TooSlow(Exception):
    def __init__(self, plan, limiting, scale, peaks):
        super().__init__(limiting)
        self.plan, self.limiting, self.scale, self.peaks = plan, limiting, scale, peaks


def _plan(generator, kind, coords, anchor, target, scale, line=None, path=None):
    """
    Plan, check and slow down.

    :param line: the :class:`Line` of a straight plan (``path``: its start ``(s, s_dot,
        s_ddot)``), or None for a free plan.
    :returns: ``(plan, failure or None, limiting, iterations, (peak speed, peak
        acceleration))``.
    :raises _TooSlow: when the bounds would have to be scaled below ``move_min_scale``.
    :raises ValueError: when Ruckig fails or the move is too long.
    """
    dofs = generator.space.dofs
    zero = (0.0,) * dofs
    goal = None if target is None else target.coordinates
    limiting = ''
    for iteration in range(1, MAX_ITERATIONS + 1):
        segments = _segments(generator, kind, coords, goal, scale, line, path)
        if kind == 'stop':
            end = (segments[-1].at(segments[-1].trajectory.duration)[0] if line is not None
                   else tuple(final_state(segments[-1].trajectory)[0]))
            final, quaternion = (tuple(end), zero, zero), None
        else:
            final = (tuple(goal), zero, zero)
            quaternion = target.requested[1] if target.anchor is not None else None
        plan = Plan(kind, segments, generator.period, anchor, final, quaternion, scale, line)
        if kind == 'move' and plan.duration > generator.config.max_duration:
            raise ValueError(f'the move would take {plan.duration:.6g} s, longer than '
                             f'move_max_duration {generator.config.max_duration:g} s')
        failure, (rho_v, name_v), (rho_a, name_a), peaks = _evaluate(generator, plan)
        if failure is not None:
            return plan, failure, limiting, iteration, peaks
        if rho_v <= 1.0 + RATIO_TOLERANCE and rho_a <= 1.0 + RATIO_TOLERANCE:
            return plan, None, limiting, iteration, peaks
        if not limiting:
            limiting = name_v if rho_v >= math.sqrt(rho_a) else name_a
        new = scale * min(1.0, 1.0 / rho_v, 1.0 / math.sqrt(rho_a)) * SHRINK
        if new < generator.config.min_scale:
            raise _TooSlow(plan, limiting, new, peaks)
        scale = new
    raise _TooSlow(plan, limiting, scale, peaks)


def plan_move(generator, coords, anchor, target) -> Plan:
    """
    Plan a move from ``coords`` to ``target``; ``Plan.result`` says whether it may run.

    From rest the move is planned along the line to the target, else freely. A target
    outside a position limit is refused at once (no path is planned).

    :param coords: current ``(c, c_dot, c_ddot)`` (re-anchored).
    :param target: a :class:`~stewart_ros.core.move_spaces.Target`.
    """
    info = {'target': target.requested, 'reached': target.reached, 'tool_error': target.error}
    dofs = generator.space.dofs
    zero = (0.0,) * dofs
    with np.errstate(over='ignore', invalid='ignore'):      # a far target overflows: refused
        at_target = generator.evaluate((target.coordinates, zero, zero), target.anchor,
                                       tool_quaternion=target.requested[1] if target.anchor
                                       else None)
    violations = _position_violations(at_target.violations)
    if violations:
        return refused(f'the target violates {"; ".join(map(str, violations))}',
                       violations=violations, **info)
    c0, v0, a0 = coords
    line = path = None
    if not any(v0) and not any(a0):
        delta = tuple(g - c for g, c in zip(target.coordinates, c0))
        line = Line(tuple(c0), delta, line_bounds(generator.space.groups, delta))
        path = (0.0, 0.0, 0.0)
        if max(abs(d) for d in delta) <= EXACT:          # already there
            plan = Plan('move', [], generator.period, anchor,
                        (tuple(target.coordinates), zero, zero),
                        target.requested[1] if target.anchor else None, 1.0, line)
            plan.result = MovePlan(True, 'move', straight=True, **info)
            return plan
    try:
        plan, failure, limiting, iterations, peaks = _plan(generator, 'move', coords, anchor,
                                                           target, 1.0, line, path)
    except ValueError as err:
        return refused(str(err), **info)
    except _TooSlow as slow:
        return refused(f'the move would need slowing below move_min_scale '
                       f'{generator.config.min_scale:g} (to {slow.scale:.3g}) to respect '
                       f'{slow.limiting}', limiting=slow.limiting, scale=slow.scale, **info)
    if failure is not None:
        k, sp, violations = failure
        t = k * generator.period
        return refused(f'the move would violate {"; ".join(map(str, violations))} at '
                       f't = {t:.6g} s', first_failure_time=t, violations=violations,
                       failure_tool_pose=(sp.tool_position, sp.tool_quaternion),
                       scale=plan.scale, iterations=iterations, straight=line is not None,
                       **info)
    plan.result = MovePlan(True, 'move', duration=plan.duration, scale=plan.scale,
                           limiting=limiting, straight=line is not None,
                           peak_actuator_speed=peaks[0], peak_actuator_acceleration=peaks[1],
                           iterations=iterations, **info)
    return plan


def refused(reason, **fields) -> Plan:
    """Return a plan that does not run, with the reason and what else is known."""
    plan = Plan('move', [], 1.0, None, ((), (), ()), None, 1.0)
    plan.result = MovePlan(False, 'move', reason=reason, **fields)
    return plan


def plan_stop(generator, coords, anchor, running: Plan, k: int) -> Plan:
    """
    Plan a stop from cycle ``k`` of the running plan, at its bounds (and scale).

    A straight plan stops along its line, a free one with Ruckig's velocity interface in
    every coordinate. A stop always runs. If its path would violate a position limit
    (possible only after a re-plan turned the motion), the result names it: the cycle before
    it holds the pose.
    """
    line = running.line
    path = running.path_state(k) if line is not None else None
    try:
        plan, failure, limiting, iterations, peaks = _plan(
            generator, 'stop', coords, anchor, None, running.scale, line, path)
        reason = ''
    except _TooSlow as slow:
        plan, failure, limiting, iterations = slow.plan, None, slow.limiting, MAX_ITERATIONS
        peaks = slow.peaks
        reason = f'the stop exceeds {slow.limiting} even slowed to {slow.scale:.3g}'
    fields = {}
    if failure is not None:
        k, sp, violations = failure
        t = k * generator.period
        reason = (f'the stop path would violate {"; ".join(map(str, violations))} at '
                  f't = {t:.6g} s: the motion is held there')
        fields = {'first_failure_time': t, 'violations': violations,
                  'failure_tool_pose': (sp.tool_position, sp.tool_quaternion)}
    plan.result = MovePlan(True, 'stop', reason=reason, duration=plan.duration,
                           scale=plan.scale, limiting=limiting, straight=line is not None,
                           peak_actuator_speed=peaks[0], peak_actuator_acceleration=peaks[1],
                           iterations=iterations, **fields)
    return plan
