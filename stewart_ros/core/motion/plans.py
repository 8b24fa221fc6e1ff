# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Planned motions: Ruckig trajectories in plan coordinates, sampled at the command period.

Two kinds of plan (see :mod:`stewart_ros.core.motion.check` for how they are chosen and
checked):

* **along a line**: one Ruckig DOF, the path parameter ``s`` from 0 to 1, and
  ``c(t) = c0 + s(t) (c1 - c0)``; its bounds are ``magnitude / |c1 - c0|`` per group of
  coordinates (:func:`line_bounds`), so the magnitude bounds hold exactly;
* **free**: one Ruckig DOF per coordinate with the per-axis bounds of
  :func:`~stewart_ros.core.motion.spaces.axis_bounds`. Ruckig meets the target to about 1e-8
  then (its profile tolerance); a move whose end misses the target by more than
  :data:`EXACT` gets a second, from-rest segment of that size.

Every trajectory is computed with a discrete duration (a whole number of command periods),
so that its last cycle falls on its end.
"""

from dataclasses import dataclass
import math

import numpy as np
import ruckig

from stewart_ros.core.motion.ruckig_sampling import final_state, SampledTrajectory
from stewart_ros.core.motion.spaces import axis_bounds

#: Largest distance (m or rad) of Ruckig's end from the target left to rounding.
EXACT = 1e-12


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


def ruckig_trajectory(generator, dofs, kind, c0, v0, a0, target, bounds):
    """
    Compute one Ruckig trajectory (phase-synchronised when possible, discrete duration).

    :param kind: ``'move'`` (to ``target`` at rest) or ``'stop'`` (velocity interface: to
        zero velocity).
    :param bounds: ``(max_velocity, max_acceleration, max_jerk)``, one list each.
    :raises ValueError: when Ruckig refuses the input or finds no trajectory.
    """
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


def segments(generator, kind, coords, goal, scale, line, path):
    """Compute the Ruckig segments of a plan at ``scale``."""
    period = generator.period
    if line is not None:
        bounds = [[b * scale ** (k + 1)] for k, b in enumerate(line.bounds)]
        s0, sd, sdd = path
        traj = ruckig_trajectory(generator, 1, kind, [s0], [sd], [sdd],
                                 None if goal is None else [1.0], bounds)
        return [Segment(traj, 0, period, line)]
    c0, v0, a0 = coords
    delta = [g - c for g, c in zip(goal, c0)] if goal is not None else list(v0)
    bounds = axis_bounds(generator.space.groups, delta, v0, a0, generator.config.kinematic,
                         scale)
    dofs = generator.space.dofs
    first = Segment(ruckig_trajectory(generator, dofs, kind, c0, v0, a0, goal, bounds), 0,
                    period, None)
    if kind == 'stop':
        return [first]
    end = final_state(first.trajectory)[0]
    if max(abs(e - t) for e, t in zip(end, goal)) <= EXACT:
        return [first]
    zero = [0.0] * dofs
    return [first, Segment(ruckig_trajectory(generator, dofs, kind, end, zero, zero, goal, bounds),
                           first.steps, period, None)]
