# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Moves: a target pose becomes a smooth, limit-respecting stream of setpoints.

A node holds one :class:`MotionGenerator` and calls :meth:`~MotionGenerator.start` when a
target arrives, :meth:`~MotionGenerator.step` on each tick of its command timer (publishing
the :class:`Setpoint` it returns) and :meth:`~MotionGenerator.stop` on a stop request.

* A move goes from the commanded state (position, velocity and acceleration of the tool
  frame in W) to the target at rest, time-optimal under jerk, acceleration and velocity
  bounds (Ruckig, phase-synchronised: from rest the tool origin moves on a straight line
  and the tool turns about a fixed axis through the pivot). A new target during a move is
  planned from the current state, without a jump in velocity or acceleration.
* Before a move starts, every sample it will command (one per ``1 / command_rate``, the
  last exactly the target) is checked (:mod:`stewart_ros.core.move_check`): strokes, joint
  cones, Cartesian soft limits, actuator speed and acceleration, and the magnitudes of the
  tool's velocity and acceleration. A position limit anywhere refuses the move (first
  failing time, limits, pose), and the running move, if any, goes on. If only speeds or
  accelerations fail, the bounds are scaled by ``s, s^2, s^3`` until they hold (``s`` is
  reported). Each cycle's setpoint is checked again as it is computed.
* :meth:`~MotionGenerator.stop` brings the motion to rest with Ruckig's velocity interface
  (target velocity zero) within the same bounds; its path is checked as well.
"""

from dataclasses import dataclass, replace

from stewart_ros.core.frames import WORK
from stewart_ros.core.mechanism import STEWART
from stewart_ros.core.move_check import check_setpoint, MovePlan, plan_move, plan_stop, refused
from stewart_ros.core.move_spaces import HexapodSpace, Prs3Space
from stewart_ros.core.pose import validate_pose

IDLE = 'idle'
MOVING = 'moving'
STOPPING = 'stopping'


class MotionError(ValueError):
    """A request the motion generator cannot take (e.g. a start pose outside the limits)."""


@dataclass(frozen=True)
class Setpoint:
    """
    What one command cycle commands.

    :ivar position, quaternion: platform pose ``X_BP`` (m; x, y, z, w).
    :ivar twist: ``(v, w)`` of the platform origin in B, m/s and rad/s.
    :ivar acceleration: its derivative, m/s^2 and rad/s^2 (feed-forward).
    :ivar actuator_positions, actuator_rates, actuator_accelerations: per actuator, m,
        m/s, m/s^2.
    :ivar tool_position, tool_quaternion: tool pose ``X_WT``.
    :ivar tool_twist, tool_acceleration: velocity of the tool origin and angular velocity,
        in W, and their derivatives.
    :ivar state: :data:`IDLE`, :data:`MOVING` or :data:`STOPPING`.
    :ivar elapsed: time since the running move (or stop) began, s.
    :ivar remaining: time until it is at rest, s (0 when idle).
    :ivar scale: uniform slow-down of the running move (1.0: none).
    :ivar violations: empty, except when the motion was aborted because its next sample
        would violate these limits; the setpoint then holds the last commanded pose.
    """

    position: tuple
    quaternion: tuple
    twist: tuple
    acceleration: tuple
    actuator_positions: tuple
    actuator_rates: tuple
    actuator_accelerations: tuple
    tool_position: tuple
    tool_quaternion: tuple
    tool_twist: tuple
    tool_acceleration: tuple
    state: str = IDLE
    elapsed: float = 0.0
    remaining: float = 0.0
    scale: float = 1.0
    violations: tuple = ()

    @property
    def at_rest(self) -> bool:
        """Tell whether nothing moves (idle)."""
        return self.state == IDLE


@dataclass(frozen=True)
class MotionStatus:
    """
    Progress of the motion, for diagnostics.

    :ivar state: :data:`IDLE`, :data:`MOVING` or :data:`STOPPING`.
    :ivar elapsed, remaining, duration: s.
    :ivar scale: uniform slow-down of the running motion.
    :ivar last_plan: the answer to the last start or stop, or None.
    :ivar fault: limits whose violation aborted the last motion (empty: none).
    """

    state: str
    elapsed: float
    remaining: float
    duration: float
    scale: float
    last_plan: MovePlan | None
    fault: tuple

    def as_dict(self) -> dict:
        """Plain-data form for diagnostics (key ``violation.<leg>.<limit>`` per fault)."""
        out = {'state': self.state, 'elapsed': self.elapsed, 'remaining': self.remaining,
               'duration': self.duration, 'scale': self.scale}
        if self.last_plan is not None:
            out['last_plan'] = self.last_plan.as_dict()
        for v in self.fault:
            out[f'violation.{v.leg_name}.{v.limit}'] = v.value
        return out


def _zero(values) -> tuple:
    return (0.0,) * len(values)


class MotionGenerator:
    """
    Move, stop and step the commanded state of one mechanism.

    :param mechanism: an adapter of :mod:`stewart_ros.core.mechanism`.
    :param config: a :class:`~stewart_ros.core.motion_params.MotionConfig`.
    :param position: initial platform position ``p_BP`` at rest (default: home), m.
    :param quaternion: initial orientation ``q_BP`` (default: home).
    :raises MotionError: when the initial pose violates a limit.
    """

    def __init__(self, mechanism, config, *, position=None, quaternion=None):
        self.mechanism = mechanism
        self.config = config
        space = HexapodSpace if mechanism.name == STEWART else Prs3Space
        self.space = space(mechanism, config)
        self.period = config.period
        g = mechanism.geometry
        self._plan = None
        self._last_plan = None
        self._fault = ()
        self.reset(g.home_position if position is None else position,
                   g.home_quaternion if quaternion is None else quaternion)

    # --- state ---------------------------------------------------------------------------

    @property
    def state(self) -> str:
        """Return :data:`IDLE`, :data:`MOVING` or :data:`STOPPING`."""
        if self._plan is None:
            return IDLE
        return STOPPING if self._plan.kind == 'stop' else MOVING

    @property
    def setpoint(self) -> Setpoint:
        """Return the setpoint commanded last."""
        return self._current

    def status(self) -> MotionStatus:
        """Progress of the running motion (or of none)."""
        plan = self._plan
        if plan is None:
            return MotionStatus(IDLE, 0.0, 0.0, 0.0, 1.0, self._last_plan, self._fault)
        elapsed = self._k * self.period
        return MotionStatus(self.state, elapsed, plan.duration - elapsed, plan.duration,
                            plan.scale, self._last_plan, self._fault)

    def reset(self, position, quaternion) -> Setpoint:
        """
        Make a platform pose ``X_BP`` the commanded state, at rest; any motion is dropped.

        :raises PoseError: on a non-finite pose or a non-unit quaternion.
        :raises MotionError: when the pose violates a limit (every move must start inside).
        """
        p, q = validate_pose(position, quaternion)
        coords, anchor = self.space.rest(p.tolist(), q.tolist())
        sp = self.evaluate(coords, anchor)
        if sp.violations:
            raise MotionError('the pose violates ' + '; '.join(map(str, sp.violations)))
        self._coords, self._anchor, self._current = coords, anchor, sp
        self._plan = None
        self._fault = ()
        return sp

    def configure(self, config) -> None:
        """
        Take a new configuration (frames, limits, bounds) while idle.

        The commanded pose stays where it is (the platform does not move); its tool pose
        follows the new frames.

        :raises MotionError: while a motion runs, or when the commanded pose violates the
            new limits (the configuration is then unchanged).
        """
        if self._plan is not None:
            raise MotionError('the configuration can change only while idle')
        old = self.config, self.space, self.period
        cur = self._current
        self.config = config
        self.space = type(self.space)(self.mechanism, config)
        self.period = config.period
        try:
            self.reset(cur.position, cur.quaternion)
        except (MotionError, ValueError):
            self.config, self.space, self.period = old
            raise

    # --- requests ------------------------------------------------------------------------

    def start(self, position, quaternion, frame: str = WORK) -> MovePlan:
        """
        Plan a move to a target, check it and, if it passes, make it the running motion.

        :param position: target position, m.
        :param quaternion: target orientation x, y, z, w (normalised if within 1e-3).
        :param frame: :data:`~stewart_ros.core.frames.WORK` (tool pose in W),
            :data:`~stewart_ros.core.frames.BASE` (platform pose in B) or
            :data:`~stewart_ros.core.frames.TOOL` (relative to the commanded tool frame).
        :returns: the :class:`~stewart_ros.core.move_check.MovePlan`; when it is not
            accepted nothing changes (the running motion, if any, goes on).
        :raises PoseError: on a non-finite target or a non-unit quaternion.
        """
        plan, coords, anchor = self._plan_to(position, quaternion, frame)
        self._last_plan = plan.result
        if plan.result.accepted:
            self._begin(plan, coords, anchor)
        return plan.result

    def check(self, position, quaternion, frame: str = WORK) -> MovePlan:
        """
        Answer what :meth:`start` would (plan and pre-check), changing nothing.

        :raises PoseError: on a non-finite target or a non-unit quaternion.
        """
        return self._plan_to(position, quaternion, frame)[0].result

    def _plan_to(self, position, quaternion, frame) -> tuple:
        p, q = validate_pose(position, quaternion)
        coords, anchor = self.space.reanchor(self._coords, self._anchor)
        cur = self._current
        try:
            target = self.space.target(frame, tuple(p.tolist()), tuple(q.tolist()),
                                       (cur.tool_position, cur.tool_quaternion), anchor)
        except ValueError as err:
            return refused(str(err)), coords, anchor
        return plan_move(self, coords, anchor, target), coords, anchor

    def stop(self) -> MovePlan:
        """
        Bring the motion to rest within the bounds (Ruckig's velocity interface, v = 0).

        :returns: the plan of the stop; ``duration`` is the time to rest (0 when idle).
        """
        running = self._plan
        if running is None:
            result = MovePlan(True, 'stop')
            self._last_plan = result
            return result
        if running.line is None:
            coords, anchor = self.space.reanchor(self._coords, self._anchor)
        else:                                   # along the line, in the line's coordinates
            coords, anchor = self._coords, self._anchor
        plan = plan_stop(self, coords, anchor, running, self._k)
        self._last_plan = plan.result
        self._begin(plan, coords, anchor)
        return plan.result

    def step(self) -> Setpoint:
        """
        Advance the motion by one command period and return the setpoint to command.

        Idle: the commanded pose, at rest. The last sample of a move is exactly the target.
        """
        plan = self._plan
        if plan is None:
            return self._current
        self._k += 1
        k = self._k
        if k >= plan.steps:
            state = IDLE
        else:
            state = STOPPING if plan.kind == 'stop' else MOVING
        coords = plan.coordinates(k)
        elapsed = k * self.period
        sp = self.evaluate(coords, plan.anchor, tool_quaternion=plan.tool_quaternion(k),
                           state=state, elapsed=elapsed,
                           remaining=max(0.0, plan.duration - elapsed), scale=plan.scale)
        if sp.violations:
            return self._abort(sp.violations)
        self._coords, self._anchor, self._current = coords, plan.anchor, sp
        if state == IDLE:
            self._plan = None
        return sp

    # --- internals -----------------------------------------------------------------------

    def _begin(self, plan, coords, anchor) -> None:
        self._plan = plan
        self._k = 0
        self._coords, self._anchor = coords, anchor
        self._fault = ()

    def _abort(self, violations) -> Setpoint:
        cur = self._current
        sp = replace(cur, twist=_zero(cur.twist), acceleration=_zero(cur.acceleration),
                     actuator_rates=_zero(cur.actuator_rates),
                     actuator_accelerations=_zero(cur.actuator_accelerations),
                     tool_twist=_zero(cur.tool_twist),
                     tool_acceleration=_zero(cur.tool_acceleration), state=IDLE, elapsed=0.0,
                     remaining=0.0, scale=1.0, violations=tuple(violations))
        c = self._coords[0]
        self._coords = (c, (0.0,) * len(c), (0.0,) * len(c))
        self._current = replace(sp, violations=())
        self._plan = None
        self._fault = tuple(violations)
        return sp

    def evaluate(self, coords, anchor, *, tool_quaternion=None, state: str = IDLE,
                 elapsed: float = 0.0, remaining: float = 0.0,
                 scale: float = 1.0) -> Setpoint:
        """
        Compute the setpoint of plan coordinates, with every limit it violates.

        The command cycle's computation (also what the pre-check asks about a sample it
        flags). ``tool_quaternion`` replaces the orientation of the coordinates (the exact
        target at the end of a move).
        """
        c, cd, cdd = coords
        out = self.space.setpoint(c, cd, cdd, anchor, tool_quaternion)
        return Setpoint(tuple(out[0]), tuple(out[1]), tuple(out[2]), tuple(out[3]),
                        tuple(out[4]), tuple(out[5]), tuple(out[6]), tuple(out[7]),
                        tuple(out[8]), tuple(out[9]), tuple(out[10]), state, elapsed,
                        remaining, scale, out[11] + check_setpoint(self, out))
