# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Planning moves in a worker thread while the command timer keeps streaming.

The pre-check of a move takes milliseconds, several cycles at 1 kHz. A target that arrives
during a motion is prepared (:meth:`~stewart_ros.core.motion.moves.MotionGenerator.prepare`,
thread-safe) from the state the motion will have some cycles ahead; the node's timer
polls for the result and adopts it (the generator's other methods stay in the node's
callbacks). One plan runs at a time; a target that arrives meanwhile waits, and a newer
one replaces it (the latest target wins). :meth:`BackgroundPlanner.cancel` drops what is
queued and makes the plan running now come back as stale.
"""

from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class MoveRequest:
    """
    A target to plan.

    :ivar position, quaternion: the target (checked), m; x, y, z, w.
    :ivar kind: the frame it is given in (``base``, ``work``, ``tool``).
    :ivar lead: command cycles from now until the move takes over.
    :ivar epoch: :attr:`BackgroundPlanner.epoch` when it was made.
    """

    position: tuple
    quaternion: tuple
    kind: str
    lead: int
    epoch: int = 0


class BackgroundPlanner:
    """One worker thread that prepares moves of a motion generator."""

    def __init__(self):
        self._pool = None
        self._running = None            # (request, future)
        self._queued = None             # (generator, request)
        self.epoch = 0

    @property
    def busy(self) -> bool:
        """Tell whether a plan runs or waits."""
        return self._running is not None or self._queued is not None

    def submit(self, generator, request: MoveRequest) -> None:
        """Plan ``request`` for ``generator`` now, or after the plan that runs."""
        request = replace(request, epoch=self.epoch)
        if self._running is None:
            self._start(generator, request)
        else:
            self._queued = (generator, request)

    def _start(self, generator, request) -> None:
        if self._pool is None:
            self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix='move_planner')
        future = self._pool.submit(generator.prepare, request.position, request.quaternion,
                                   request.kind, lead=request.lead)
        self._running = (request, future)

    def poll(self):
        """
        Return ``(request, prepared)`` of a finished plan, or None (none finished, or stale).

        Starts the queued plan, if any. ``prepared`` is the
        :class:`~stewart_ros.core.motion.setpoints.PreparedMove`; a plan that raised
        re-raises here.
        """
        if self._running is None or not self._running[1].done():
            return None
        request, future = self._running
        self._running = None
        if self._queued is not None:
            generator, queued = self._queued
            self._queued = None
            self._start(generator, queued)
        if request.epoch != self.epoch:
            return None
        return request, future.result()

    def cancel(self) -> None:
        """Drop the queued request; the running plan's result will be stale."""
        self.epoch += 1
        self._queued = None

    def shutdown(self) -> None:
        """Stop the worker thread (waits for a plan that runs, milliseconds)."""
        self.cancel()
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
