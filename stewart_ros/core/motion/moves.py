# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Moves: a target pose becomes a smooth, limit-respecting stream of setpoints.

A node holds one :class:`MotionGenerator` and calls :meth:`~MotionGenerator.start` when a
target arrives, :meth:`~MotionGenerator.step` on each tick of its command timer (publishing
the :class:`~stewart_ros.core.motion.setpoints.Setpoint` it returns) and
:meth:`~MotionGenerator.stop` on a stop request.

* A move goes from the commanded state (position, velocity and acceleration of the tool
  frame in W) to the target at rest, time-optimal under jerk, acceleration and velocity
  bounds (Ruckig): from rest along the straight line (the tool origin on a line, the tool
  turning about a fixed axis through the pivot); a new target during a move is planned
  from the current state, without a jump in velocity or acceleration.
* Before a move starts, every sample it will command is checked
  (:mod:`stewart_ros.core.motion.check`); a position limit anywhere refuses it (the running
  move goes on), speeds and accelerations alone slow it down uniformly. Each cycle's
  setpoint is checked again as it is computed.
* :meth:`~MotionGenerator.stop` brings the motion to rest within the same bounds.

Threads: the pre-check of a move takes milliseconds, so a node can run
:meth:`~MotionGenerator.prepare` in a worker thread for a move that takes over some cycles
ahead, while its timer thread keeps calling :meth:`~MotionGenerator.step`, then hand the
result to :meth:`~MotionGenerator.adopt`. Every other method is for one thread (the
timer's).
"""

from dataclasses import replace
import threading

from stewart_ros.core.motion.check import check_setpoint, plan_move, plan_stop, refused
from stewart_ros.core.motion.frames import WORK
from stewart_ros.core.motion.plans import MovePlan
from stewart_ros.core.motion.setpoints import (IDLE, MotionError, MotionStatus, MOVING,
                                               PreparedMove, Setpoint, STOPPING)
from stewart_ros.core.pose import validate_pose

__all__ = ['IDLE', 'MOVING', 'STOPPING', 'MotionError', 'MotionGenerator', 'MotionStatus',
           'MovePlan', 'PreparedMove', 'Setpoint']


def _zero(values) -> tuple:
    return (0.0,) * len(values)


class MotionGenerator:
    """
    Move, stop and step the commanded state of one mechanism.

    :param mechanism: an adapter of :mod:`stewart_ros.core.mechanism`.
    :param config: a :class:`~stewart_ros.core.motion.params.MotionConfig`.
    :param position: initial platform position ``p_BP`` at rest (default: home), m.
    :param quaternion: initial orientation ``q_BP`` (default: home).
    :raises MotionError: when the initial pose violates a limit.
    """

    def __init__(self, mechanism, config, *, position=None, quaternion=None):
        self.mechanism = mechanism
        self.config = config
        self.space = mechanism.move_space(config)
        self.period = config.period
        g = mechanism.geometry
        self._lock = threading.Lock()
        self._plan = None
        self._pending = None
        self._version = 0
        self._k = 0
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
    def busy(self) -> bool:
        """Tell whether a motion runs or a prepared move waits for its cycle (not at rest)."""
        return self._plan is not None or self._pending is not None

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
        with self._lock:
            self._coords, self._anchor, self._current = coords, anchor, sp
            self._plan = self._pending = None
            self._k = 0
            self._version += 1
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
        :param frame: :data:`~stewart_ros.core.motion.frames.WORK` (tool pose in W),
            :data:`~stewart_ros.core.motion.frames.BASE` (platform pose in B) or
            :data:`~stewart_ros.core.motion.frames.TOOL` (relative to the commanded tool frame).
        :returns: the :class:`~stewart_ros.core.motion.plans.MovePlan`; when it is not
            accepted nothing changes (the running motion, if any, goes on).
        :raises PoseError: on a non-finite target or a non-unit quaternion.
        """
        prepared = self.prepare(position, quaternion, frame)
        self.adopt(prepared)
        return prepared.result

    def check(self, position, quaternion, frame: str = WORK) -> MovePlan:
        """
        Answer what :meth:`start` would (plan and pre-check), changing nothing.

        :raises PoseError: on a non-finite target or a non-unit quaternion.
        """
        return self.prepare(position, quaternion, frame).result

    def prepare(self, position, quaternion, frame: str = WORK, *, lead: int = 0
                ) -> PreparedMove:
        """
        Plan and pre-check a move that takes over ``lead`` cycles from now; change nothing.

        The move starts from the state the running motion will have then (the tool pose
        of that cycle is also the reference of a :data:`~stewart_ros.core.motion.frames.TOOL`
        target). Safe to call from another thread while :meth:`step` runs; give the result
        to :meth:`adopt` before that cycle.

        :param lead: command cycles until the takeover (0: from the current state).
        :raises PoseError: on a non-finite target or a non-unit quaternion.
        """
        p, q = validate_pose(position, quaternion)
        with self._lock:
            base, k, version = self._plan, self._k, self._version
            coords, anchor, cur = self._coords, self._anchor, self._current
        takeover = k
        if base is not None and lead > 0:
            takeover = k + int(lead)
            coords, anchor = base.coordinates(takeover), base.anchor
            cur = self.evaluate(coords, anchor, tool_quaternion=base.tool_quaternion(takeover))
        coords, anchor = self.space.reanchor(coords, anchor)
        try:
            target = self.space.target(frame, tuple(p.tolist()), tuple(q.tolist()),
                                       (cur.tool_position, cur.tool_quaternion), anchor)
        except ValueError as err:
            plan = refused(str(err))
        else:
            plan = plan_move(self, coords, anchor, target)
        return PreparedMove(plan.result, takeover, plan, coords, anchor, base, version)

    def adopt(self, prepared: PreparedMove) -> bool:
        """
        Make a prepared move the running motion from its takeover cycle.

        :returns: True when it will run (now, or when :meth:`step` reaches its cycle);
            False, changing nothing, when it was refused or the motion has moved on since
            it was prepared (another start, stop or reset, or its cycle has passed).
        """
        self._last_plan = prepared.result
        if not prepared.result.accepted or prepared.version != self._version:
            return False
        base = prepared.base
        if self._plan is base and (base is None or self._k <= prepared.takeover):
            if base is None or self._k == prepared.takeover:
                self._begin(prepared.plan, prepared.coords, prepared.anchor)
            else:
                self._pending = prepared
            return True
        if self._plan is None and base is not None and prepared.takeover >= base.steps:
            self._begin(prepared.plan, prepared.coords, prepared.anchor)    # base finished
            return True
        return False

    def stop(self) -> MovePlan:
        """
        Bring the motion to rest within the bounds (Ruckig's velocity interface, v = 0).

        A straight move stops on its line. A prepared move not yet taken over is dropped.

        :returns: the plan of the stop; ``duration`` is the time to rest (0 when idle).
        """
        running = self._plan
        self._pending = None
        if running is None or running.steps == 0:  # idle, or a plan of no cycles: at rest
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
        pending = self._pending
        if pending is not None and (self._plan is None or self._k >= pending.takeover):
            self._begin(pending.plan, pending.coords, pending.anchor)
        plan = self._plan
        if plan is None:
            return self._current
        k = self._k + 1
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
            return self._abort(sp)
        anchor = plan.anchor
        if state == IDLE:
            coords, anchor = self.space.settled(coords, anchor, sp)
        with self._lock:
            self._k, self._coords, self._anchor, self._current = k, coords, anchor, sp
            if state == IDLE:
                self._plan = None
        return sp

    # --- internals -----------------------------------------------------------------------

    def _begin(self, plan, coords, anchor) -> None:
        with self._lock:
            self._plan, self._pending = plan, None
            self._k = 0
            self._coords, self._anchor = coords, anchor
            self._version += 1
        self._fault = ()

    def _abort(self, failed: Setpoint) -> Setpoint:
        """Hold the last commanded pose at rest; the setpoint names what the next violated."""
        cur = self._current
        hold = Setpoint(cur.position, cur.quaternion, _zero(cur.twist), _zero(cur.acceleration),
                        cur.actuator_positions, _zero(cur.actuator_rates),
                        _zero(cur.actuator_accelerations), cur.tool_position,
                        cur.tool_quaternion, _zero(cur.tool_twist), _zero(cur.tool_acceleration))
        c = self._coords[0]
        with self._lock:
            self._coords = (c, _zero(c), _zero(c))
            self._current = hold
            self._plan = self._pending = None
            self._version += 1
        self._fault = failed.violations
        return replace(hold, violations=failed.violations)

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
