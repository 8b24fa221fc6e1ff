# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Planning a move or a stop with Ruckig, and checking every sample it will command.

The pre-check samples the plan at the command times ``k / command_rate``, ``k = 1..K`` (the
last, ``K``, at the end of the Ruckig trajectory, which is a whole number of periods), in
one vectorised pass (:class:`~stewart_ros.core.ruckig_sampling.SampledTrajectory`, batch
inverse kinematics with rates and accelerations). Position limits are checked with bounds
tightened by :data:`MARGIN`; a sample that fails there is checked again by the exact
single-sample code of the command cycle, which decides, so the pre-check and the cycle never
disagree. Speeds and accelerations (actuators, tool magnitudes) are compared with their
bounds; when one is exceeded by the ratio ``rho`` the move is planned again with its bounds
scaled by ``s, s^2, s^3``, ``s <- s min(1 / rho_v, 1 / sqrt(rho_a)) (1 - 0.005)`` (from rest
that is an exact time scaling: rates scale with ``s``, accelerations with ``s^2``), until
they hold or ``s`` would fall below ``move_min_scale``.

Ruckig meets the target to about 1e-8 after a re-plan from a moving state (its profile
tolerance); a move whose end misses the target by more than 1e-12 gets a second,
from-rest Ruckig segment of that size (exact to rounding), so the stream reaches the target
without a step.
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
#: Cycles evaluated at once by the pre-check.
CHUNK = 8192
SHRINK = 0.995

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
    :ivar violations: the limits it violates.
    :ivar target: tool pose ``(p_WT, q_WT)`` asked for (moves).
    :ivar reached: tool pose the mechanism reaches at the end (differs from ``target`` for a
        3-PRS, whose x, y and yaw follow from its constraints).
    :ivar tool_error: ``(distance m, angle rad)`` from ``target`` to ``reached``.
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
    peak_actuator_speed: float = 0.0
    peak_actuator_acceleration: float = 0.0
    iterations: int = 0

    def as_dict(self) -> dict:
        """Plain-data form for JSON output and diagnostics."""
        return {'accepted': self.accepted, 'kind': self.kind, 'reason': self.reason,
                'duration': self.duration, 'scale': self.scale, 'limiting': self.limiting,
                'first_failure_time': self.first_failure_time,
                'violations': [v.as_dict() for v in self.violations],
                'tool_error': list(self.tool_error),
                'peak_actuator_speed': self.peak_actuator_speed,
                'peak_actuator_acceleration': self.peak_actuator_acceleration}


class Plan:
    """
    A planned motion: one or two Ruckig segments, sampled at the command period.

    :ivar kind: ``'move'`` or ``'stop'``.
    :ivar steps: number of command cycles to the end; the last gives :attr:`final`.
    :ivar final: coordinates ``(c, c_dot, c_ddot)`` at the end (target, at rest).
    :ivar final_tool_quaternion: exact tool orientation at the end (hexapod moves), or None.
    """

    def __init__(self, kind, trajectories, period, anchor, final, final_tool_quaternion,
                 scale, result=None):
        self.kind = kind
        self.anchor = anchor
        self.period = period
        self.scale = scale
        self.final = final
        self.final_tool_quaternion = final_tool_quaternion
        self.segments = []
        first = 0
        for traj in trajectories:
            steps = int(round(traj.duration / period))
            self.segments.append((traj, first, steps))
            first += steps
        self.steps = first
        self.duration = first * period
        self._sampled = [SampledTrajectory(traj) for traj in trajectories]
        self.result = result

    def coordinates(self, k: int) -> tuple:
        """Coordinates ``(c, c_dot, c_ddot)`` of command cycle ``k`` (1-based), as tuples."""
        if k >= self.steps:
            return self.final
        for traj, first, steps in self.segments:
            if k <= first + steps:
                p, v, a = traj.at_time((k - first) * self.period)[:3]
                return tuple(p), tuple(v), tuple(a)
        return self.final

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
        for (traj, seg_first, steps), sampled in zip(self.segments, self._sampled):
            lo, hi = max(first, seg_first + 1), min(last, seg_first + steps)
            if lo > hi:
                continue
            times = np.arange(lo - seg_first, hi - seg_first + 1) * self.period
            for o, values in zip(out, sampled.sample(times)):
                o[:, lo - first:hi - first + 1] = values.T
        if last == self.steps and n > 0:
            for o, values in zip(out, self.final):
                o[:, -1] = values
        return tuple(o.T for o in out)


def _ruckig_trajectory(generator, kind, c0, v0, a0, target, bounds):
    dofs = generator.space.dofs
    otg = ruckig.Ruckig(dofs, generator.period)
    inp = ruckig.InputParameter(dofs)
    inp.current_position, inp.current_velocity = list(c0), list(v0)
    inp.current_acceleration = list(a0)
    inp.target_position = list(target) if target is not None else list(c0)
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
        raise ValueError(f'trajectory generation failed: {str(err).strip().splitlines()[0]}') \
            from err
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise ValueError(f'trajectory generation failed: {result}')
    return traj


def _trajectories(generator, kind, coords, target, bounds) -> list:
    c0, v0, a0 = coords
    first = _ruckig_trajectory(generator, kind, c0, v0, a0, target, bounds)
    if kind == 'stop':
        return [first]
    end = final_state(first)[0]
    if max(abs(e - t) for e, t in zip(end, target)) <= EXACT:
        return [first]
    zero = [0.0] * len(end)
    return [first, _ruckig_trajectory(generator, kind, end, zero, zero, target, bounds)]


def check_setpoint(generator, out) -> tuple:
    """
    Check one command cycle's sample beyond what its inverse kinematics checks.

    :param out: the tuple of :meth:`~stewart_ros.core.move_spaces.HexapodSpace.setpoint`.
    :returns: Cartesian soft-limit, actuator speed and acceleration, and tool magnitude
        violations (with :data:`CYCLE_TOLERANCE`).
    """
    cfg = generator.config
    found = cfg.cartesian.check(out[7], out[8]) if cfg.cartesian.active else ()
    names = generator.mechanism.actuator_names
    slack = 1.0 + CYCLE_TOLERANCE
    for limit, values, bounds in ((MAX_SPEED, out[5], cfg.leg_max_speed),
                                  (MAX_ACCELERATION, out[6], cfg.leg_max_acceleration)):
        for i, (v, bound) in enumerate(zip(values, bounds)):
            if abs(v) > bound * slack:
                found += (MotionViolation(i, names[i], limit, abs(v), bound),)
    k = cfg.kinematic
    for limit, vector, bound in ((LINEAR_VELOCITY, out[9][:3], k.linear[0]),
                                 (ANGULAR_VELOCITY, out[9][3:], k.angular[0]),
                                 (LINEAR_ACCELERATION, out[10][:3], k.linear[1]),
                                 (ANGULAR_ACCELERATION, out[10][3:], k.angular[1])):
        value = math.sqrt(vector[0] ** 2 + vector[1] ** 2 + vector[2] ** 2)
        if value > bound * slack:
            found += (MotionViolation(-1, 'cartesian', limit, value, bound),)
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
        sp = generator._make(plan.coordinates(k), plan.anchor, 'check',
                             tool_quaternion=plan.tool_quaternion(k))
        position = _position_violations(sp.violations)
        if position:
            return k, sp, position
    return None


def _position_violations(violations) -> tuple:
    return tuple(v for v in violations if not isinstance(v, MotionViolation))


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
        peaks = tuple(max(a, b) for a, b in zip(peaks, _peaks(samples)))
    return None, rho_v, rho_a, peaks


def _peaks(samples) -> tuple:
    if not len(samples.rates):
        return 0.0, 0.0
    return float(np.max(np.abs(samples.rates))), float(np.max(np.abs(samples.accelerations)))


def _plan(generator, kind, coords, anchor, target, scale):
    """
    Plan, check and slow down.

    :returns: ``(plan, failure or None, limiting, iterations, (peak speed, peak
        acceleration))``.
    :raises _TooSlow: when the bounds would have to be scaled below ``move_min_scale``.
    :raises ValueError: when Ruckig fails.
    """
    space = generator.space
    c0, v0, a0 = coords
    goal = target.coordinates if target is not None else None
    delta = [g - c for g, c in zip(goal, c0)] if goal is not None else list(v0)
    limiting = ''
    for iteration in range(1, MAX_ITERATIONS + 1):
        bounds = axis_bounds(space.groups, delta, v0, a0, generator.config.kinematic, scale)
        trajectories = _trajectories(generator, kind, coords, goal, bounds)
        if kind == 'stop':
            end = final_state(trajectories[-1])[0]
            final = (tuple(end), (0.0,) * space.dofs, (0.0,) * space.dofs)
            quaternion = None
        else:
            final = (tuple(goal), (0.0,) * space.dofs, (0.0,) * space.dofs)
            quaternion = target.requested[1] if target.anchor is not None else None
        plan = Plan(kind, trajectories, generator.period, anchor, final, quaternion, scale)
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


class _TooSlow(Exception):
    def __init__(self, plan, limiting, scale, peaks):
        super().__init__(limiting)
        self.plan, self.limiting, self.scale, self.peaks = plan, limiting, scale, peaks


def plan_move(generator, coords, anchor, target) -> Plan:
    """
    Plan a move from ``coords`` to ``target``; ``Plan.result`` says whether it may run.

    :param coords: current ``(c, c_dot, c_ddot)`` (re-anchored).
    :param target: a :class:`~stewart_ros.core.move_spaces.Target`.
    """
    info = {'target': target.requested, 'reached': target.reached,
            'tool_error': target.error}
    dofs = generator.space.dofs
    at_target = generator._make((target.coordinates, (0.0,) * dofs, (0.0,) * dofs),
                                target.anchor, 'check',
                                tool_quaternion=target.requested[1] if target.anchor else None)
    violations = _position_violations(at_target.violations)
    if violations:
        return _refused(f'the target violates {"; ".join(map(str, violations))}',
                        violations=violations, **info)
    try:
        plan, failure, limiting, iterations, peaks = _plan(generator, 'move', coords, anchor,
                                                           target, 1.0)
    except ValueError as err:
        return _refused(str(err), **info)
    except _TooSlow as slow:
        return _refused(f'the move would need slowing below move_min_scale '
                        f'{generator.config.min_scale:g} (to {slow.scale:.3g}) to respect '
                        f'{slow.limiting}', limiting=slow.limiting, scale=slow.scale, **info)
    if failure is not None:
        k, sp, violations = failure
        t = k * generator.period
        return _refused(f'the move would violate {"; ".join(map(str, violations))} at '
                        f't = {t:.6g} s', first_failure_time=t, violations=violations,
                        failure_tool_pose=(sp.tool_position, sp.tool_quaternion),
                        scale=plan.scale, iterations=iterations, **info)
    plan.result = MovePlan(True, 'move', duration=plan.duration, scale=plan.scale,
                           limiting=limiting, peak_actuator_speed=peaks[0],
                           peak_actuator_acceleration=peaks[1], iterations=iterations, **info)
    return plan


def _refused(reason, **fields) -> Plan:
    plan = Plan('move', [], 1.0, None, ((), (), ()), None, 1.0)
    plan.result = MovePlan(False, 'move', reason=reason, **fields)
    return plan


def plan_stop(generator, coords, anchor, scale) -> Plan:
    """
    Plan a stop from ``coords`` at the bounds of the running motion (scaled by ``scale``).

    A stop always runs. If its path would violate a position limit (possible only after a
    re-plan turned the motion), the result names it: the cycle before it holds the pose.
    """
    try:
        plan, failure, limiting, iterations, peaks = _plan(generator, 'stop', coords, anchor,
                                                           None, scale)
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
                           scale=plan.scale, limiting=limiting, peak_actuator_speed=peaks[0],
                           peak_actuator_acceleration=peaks[1], iterations=iterations,
                           **fields)
    return plan
