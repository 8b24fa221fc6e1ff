# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""What the motion generator hands out: setpoints, its status, prepared moves."""

from dataclasses import dataclass

from stewart_ros.core.motion.plans import MovePlan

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


@dataclass(frozen=True)
class PreparedMove:
    """
    A move planned to take over at a given command cycle (see ``MotionGenerator.prepare``).

    :ivar result: its :class:`~stewart_ros.core.motion.plans.MovePlan`.
    :ivar takeover: the cycle of the running motion from whose state it starts.
    """

    result: MovePlan
    takeover: int
    plan: object
    coords: tuple
    anchor: object
    base: object
    version: int
