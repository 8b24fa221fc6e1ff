# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Move mode of ``ik_node``: planning targets, the command stream, ``stop``, the progress.

:class:`MoveMode` holds the methods of :class:`~stewart_ros.nodes.ik_node.IKNode` that only
move mode runs (the node is the one class that uses it): a target becomes a prepared move
(in the callback at rest, in the :class:`~stewart_ros.nodes.move_planner.BackgroundPlanner`
during a motion), the command timer adopts it and publishes each setpoint
(:class:`~stewart_ros.nodes.setpoint_messages.SetpointMessages`), ``stop`` brings the
motion to rest; the motion parameters change only at rest (``_check_motion_change``, the
node's on-set check, and ``apply_parameters``). It uses the node's ``motion`` (the
generator; None in servo mode), ``motion_config``, ``params``, ``report``, its publishers
and ``_command_timer``.
"""

import time

from rcl_interfaces.msg import SetParametersResult

from stewart_ros.core.motion.params import MotionParameterError, MOVE
from stewart_ros.nodes import ik_params
from stewart_ros.nodes.move_planner import MoveRequest
from stewart_ros.nodes.snapshot import values_of

#: Why ``prepare_to_deactivate`` refuses, and motion parameters cannot change, during a move.
MOVE_IN_PROGRESS = 'a move is in progress; call stop and deactivate at rest'
#: A re-plan whose pre-check outlasts this many command cycles of lead is refused.
MAX_LEAD_CYCLES = 100_000


def violation_details(violations) -> dict:
    """Return the diagnostic values of violated limits: ``violation.<leg>.<limit>``."""
    return {f'violation.{v.leg_name}.{v.limit}': v.value for v in violations}


class MoveMode:
    """The move-mode half of ``ik_node`` (a mixin of :class:`~rclpy.node.Node`)."""

    def _commanded_pose(self) -> tuple:
        """Return the platform pose commanded last ``(p_BP, q_BP)`` (home before any)."""
        if self.motion is not None:
            sp = self.motion.setpoint
            return sp.position, sp.quaternion
        if self._last_pose is not None:
            return self._last_pose[:3], self._last_pose[3:]
        return tuple(self.geometry.home_position), tuple(self.geometry.home_quaternion)

    def _check_motion_change(self, params) -> SetParametersResult:
        """Refuse a change of the motion parameters during a motion, or one no move starts."""
        changes = {p.name: p.value for p in params if p.name in ik_params.MOTION_NAMES}
        if not changes:
            return SetParametersResult(successful=True)
        if self.prepare_to_deactivate() is not None:
            return SetParametersResult(successful=False, reason=f'{", ".join(changes)}: '
                                       f'{MOVE_IN_PROGRESS} (motion parameters change only '
                                       'at rest)')
        try:
            config = ik_params.motion_config({**values_of(self.params), **changes},
                                             self.mechanism)
            if config.mode == MOVE:
                ik_params.start_generator(config, self.mechanism, *self._commanded_pose())
        except MotionParameterError as err:
            return SetParametersResult(successful=False, reason=str(err))
        return SetParametersResult(successful=True)

    def apply_parameters(self, old, new) -> None:
        """Take new motion parameters (checked at rest by the on-set callback)."""
        if all(getattr(old, n) == getattr(new, n) for n in ik_params.MOTION_NAMES):
            return
        pose = self._commanded_pose()
        if self.motion is not None:
            sp = self.motion.setpoint
            self._last_pose = tuple(sp.position) + tuple(sp.quaternion)
            self._last_lengths = list(sp.actuator_positions)
        self.motion_config = ik_params.motion_config(values_of(new), self.mechanism)
        self._space = self.mechanism.move_space(self.motion_config)
        self.motion = None
        if self.motion_config.mode == MOVE:
            self.motion = ik_params.start_generator(self.motion_config, self.mechanism, *pose)

    def prepare_to_deactivate(self) -> str | None:
        """
        Tell whether the node may be deactivated now: None at rest, else why not.

        Servo mode is always at rest (nothing moves on its own); in move mode a motion that
        runs, or a target being planned, refuses with :data:`MOVE_IN_PROGRESS`.
        """
        if self.motion is None or not (self.motion.busy or self._planner.busy):
            return None
        return MOVE_IN_PROGRESS

    def _request_move(self, pose, kind: str) -> None:
        """Plan a move now (at rest, or without lead) or in the worker (during a motion)."""
        lead = round(self.params.move_plan_lead * self.motion_config.command_rate)
        if lead <= 0 or not (self.motion.busy or self._planner.busy):
            self._take(MoveRequest(pose[:3], pose[3:], kind, 0),
                       self.motion.prepare(pose[:3], pose[3:], kind))
        else:
            self._planner.submit(self.motion, MoveRequest(pose[:3], pose[3:], kind, lead))
        if self._command_timer.is_canceled() and (self.motion.busy or self._planner.busy):
            self._cycle_ns = None
            self._command_timer.reset()

    def _take(self, request: MoveRequest, prepared) -> None:
        """Adopt a prepared move, or report why not (planned too late: again, lead doubled)."""
        plan = prepared.result
        if not plan.accepted:
            details = violation_details(plan.violations)
            if plan.first_failure_time is not None:
                details['first_failure_time'] = plan.first_failure_time
            self.report.reject('move', plan.reason, details=details)
            return
        if self.motion.adopt(prepared):
            self.report.accepted += 1
        elif request.lead and request.lead < MAX_LEAD_CYCLES:
            self._planner.submit(self.motion, MoveRequest(
                request.position, request.quaternion, request.kind, 2 * request.lead))
        else:
            self.report.reject('move', 'the move was planned for a cycle that has passed')

    def _on_command_cycle(self) -> None:
        """Step the motion by one command period and publish its setpoint."""
        if self.motion is None:
            self._command_timer.cancel()
            return
        done = self._planner.poll()
        if done is not None:
            self._take(*done)
        if not self.motion.busy:
            if not self._planner.busy:
                self._command_timer.cancel()
            return
        sp = self.motion.step()
        now = time.monotonic_ns()
        if self._cycle_ns is not None:
            gap = (now - self._cycle_ns) * 1e-9
            self._max_gap = max(self._max_gap, gap)
            self._late_cycles += gap > 1.5 * self.motion_config.period
        self._cycle_ns = now
        stamp = self.get_clock().now().to_msg()
        messages = self._messages
        messages.fill(sp, stamp)
        self._lengths_pub.publish(messages.lengths)
        self._commands_pub.publish(messages.commands)
        if self._pose_pub.get_subscription_count():
            self._pose_pub.publish(messages.pose)
        self._cycles += 1
        if self._cycles % self.params.commanded_trajectory_decimation == 0 and \
                self._trajectory_pub.get_subscription_count():
            messages.fill_trajectory(sp, stamp)
            self._trajectory_pub.publish(messages.trajectory)
        if sp.violations:
            self.report.reject('move', 'the motion was aborted and holds the last '
                               'commanded pose: the next cycle would violate ' + '; '.join(
                                   map(str, sp.violations)),
                               details=violation_details(sp.violations))
        if not self.motion.busy:
            self._cycle_ns = None

    def _on_stop(self, request, response):
        if self.motion is None:
            response.success = True
            response.message = 'servo mode: nothing moves on its own'
            return response
        self._planner.cancel()
        plan = self.motion.stop()
        response.success = True
        response.message = (f'stopping: at rest in {plan.duration:.6g} s'
                            if self.motion.busy else 'at rest')
        if plan.reason:
            response.message += f' ({plan.reason})'
        return response

    def _motion_values(self) -> dict:
        """Return the diagnostic values of move mode: the motion's progress, the stream."""
        status = self.motion.status()
        values = {'motion_state': status.state, 'move_elapsed': status.elapsed,
                  'move_remaining': status.remaining, 'move_duration': status.duration,
                  'move_scale': status.scale, 'command_cycles': self._cycles,
                  'late_command_cycles': self._late_cycles,
                  'max_command_gap': self._max_gap}
        last = status.last_plan
        if last is not None:
            values.update(last_plan=f'{last.kind} {"accepted" if last.accepted else "refused"}',
                          last_plan_duration=last.duration, last_plan_scale=last.scale)
            if last.limiting:
                values['last_plan_limiting'] = last.limiting
        if status.fault:
            values['motion_fault'] = '; '.join(map(str, status.fault))
        return values
