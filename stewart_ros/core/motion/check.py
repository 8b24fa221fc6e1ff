# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Planning a move or a stop, and checking every sample it will command.

A move from rest is planned along the line to the target, a move from a moving state freely
(:mod:`stewart_ros.core.motion.plans`); a stop of a straight plan stays on its line, other
stops use Ruckig's velocity interface in every coordinate.

The pre-check samples the plan at the command times ``k / command_rate``, ``k = 1..K`` (the
last at the end of the Ruckig trajectory, a whole number of periods, and exactly the
target), :data:`CHUNK` cycles at a time, in one vectorised pass each
(:class:`~stewart_ros.core.motion.ruckig_sampling.SampledTrajectory`, batch kinematics with rates
and accelerations). Position limits are checked with bounds tightened by :data:`MARGIN`; a
sample failing there is checked again by the exact single-sample code of the command cycle,
which decides, so the pre-check and the cycle never disagree. Speeds and accelerations
(actuators; magnitudes of the tool's velocity and acceleration) exceeding their bounds by
the ratio ``rho`` make the move planned again with its bounds scaled by ``s, s^2, s^3``,
``s <- 0.995 s min(1 / rho_v, 1 / sqrt(rho_a))`` (from rest an exact time scaling: rates
scale with ``s``, accelerations with ``s^2``), until they hold or ``s`` would fall below
``move_min_scale``.
"""

import math

import numpy as np

from stewart_ros.core.limits import LimitViolation
from stewart_ros.core.motion.plans import EXACT, Line, line_bounds, MovePlan, Plan, segments
from stewart_ros.core.motion.ruckig_sampling import final_state

#: Position bounds are tightened by this much (m, rad) in the vectorised pass.
MARGIN = 1e-9
#: Relative excess of a speed or acceleration the pre-check lets pass (rounding).
RATIO_TOLERANCE = 1e-9
#: Relative excess the check of each command cycle lets pass (the pre-check is stricter).
CYCLE_TOLERANCE = 1e-6
MAX_ITERATIONS = 12
SHRINK = 0.995
#: Cycles evaluated at once by the pre-check.
CHUNK = 8192
#: Most command cycles of an accepted move (600 s at 1 kHz): the pre-check checks every one,
#: about a second per pass at this size, whatever ``move_max_duration`` and ``command_rate``.
MAX_CYCLES = 600_000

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


def check_setpoint(generator, out) -> tuple:
    """
    Check one command cycle's sample beyond what its inverse kinematics checks.

    :param out: the tuple of :meth:`~stewart_ros.core.motion.spaces.HexapodSpace.setpoint`.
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
        parts = segments(generator, kind, coords, goal, scale, line, path)
        if kind == 'stop':
            end = (parts[-1].at(parts[-1].trajectory.duration)[0] if line is not None
                   else tuple(final_state(parts[-1].trajectory)[0]))
            final, quaternion = (tuple(end), zero, zero), None
        else:
            final = (tuple(goal), zero, zero)
            quaternion = target.requested[1] if target.anchor is not None else None
        plan = Plan(kind, parts, generator.period, anchor, final, quaternion, scale, line)
        if kind == 'move' and plan.duration > generator.config.max_duration:
            raise ValueError(f'the move would take {plan.duration:.6g} s, longer than '
                             f'move_max_duration {generator.config.max_duration:g} s')
        if kind == 'move' and plan.steps > MAX_CYCLES:
            raise ValueError(f'the move would take {plan.duration:.6g} s, {plan.steps} command '
                             f'cycles at command_rate {generator.config.command_rate:g} Hz: more '
                             f'than the {MAX_CYCLES} cycles a move is checked in')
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
    :param target: a :class:`~stewart_ros.core.motion.spaces.Target`.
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
    except ValueError as err:                   # no trajectory to rest: hold at once
        zero = (0.0,) * generator.space.dofs
        plan = Plan('stop', [], generator.period, anchor, (tuple(coords[0]), zero, zero),
                    None, running.scale, line)
        plan.result = MovePlan(True, 'stop', reason=f'{err}: the motion is held',
                               scale=running.scale, straight=line is not None)
        return plan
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
