# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Time between measurements from their stamps, bounded by their arrival times.

A measurement stream carries the time of each sample in its stamp; the receiver also knows
when each message arrived (on a clock that never jumps). Stamps are the better cycle time,
since transport and scheduling delay the arrivals; but stamps come from another program and
may go backwards, repeat or jump. A message can be late by any amount (a stalled sender,
transport or receiver) but it cannot arrive before it was stamped: its lead, stamp minus
arrival, is at most the largest lead of the stream so far (the least delayed message, which
also absorbs the offset between the two clocks) plus a tolerance (the transport delay's
jitter downwards, and the clocks' drift). :class:`MeasurementClock` applies that rule to
every message:

* a stamp later than the last used one whose lead is within the bound: its stamp
  difference is the cycle time (a receiver catching up after a stall uses many messages
  in quick succession, each with its real stamp difference);
* an unstamped stream (every stamp zero): the arrival difference is the cycle time;
* a stamp that is not later (repeated or going backwards) or that leads its arrival by more
  than the bound: the message is refused with the reason, and the reference stays the last
  used message, so a hostile stamp can never widen the time a later measurement is given
  (each used message can raise the largest lead by at most the tolerance);
* when every message has been refused for longer than ``resync_after`` (arrival time: the
  sender's clock was reset, or jumped for good), the clock takes the next message as a new
  start and says so; its user must then forget what it tracked (the gap is unknown).

Pure Python and ROS-free: the node feeds it stamps and arrival times in nanoseconds.
"""

from dataclasses import dataclass
import math

#: Outcomes of :meth:`MeasurementClock.step`.
USE = 'use'            #: use the measurement with ``dt``
REFUSE = 'refuse'      #: refuse the measurement (``reason`` says why)
RESTART = 'restart'    #: a new start after a long refusal: forget the state, then use it


@dataclass(frozen=True)
class ClockStep:
    """
    Verdict on one message's time.

    :ivar action: :data:`USE`, :data:`REFUSE` or :data:`RESTART`.
    :ivar dt: time since the last used message, s (stamp or arrival difference); NaN when
        refused, or for the first message after a start.
    :ivar reason: why a message is refused or restarts the stream, else empty.
    """

    action: str
    dt: float
    reason: str = ''


class MeasurementClock:
    """
    Cycle times of a measurement stream, guarded against hostile stamps.

    :param tolerance: how far a message's stamp may lead its arrival beyond the largest lead
        of the stream so far, s (the transport delay's jitter downwards, the clocks' drift).
    :param resync_after: after refusing every message for this long (arrival clock, s), take
        the next one as a new start.
    :param default_period: cycle time when two used messages arrive at the same instant and
        carry no stamps, s.
    """

    def __init__(self, *, tolerance: float, resync_after: float, default_period: float):
        for name, value in (('tolerance', tolerance), ('resync_after', resync_after),
                            ('default_period', default_period)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name}: {value!r} is not a finite value >= 0')
        self._tolerance_ns = int(tolerance * 1e9)
        self._resync_ns = int(resync_after * 1e9)
        self.default_period = float(default_period)
        self.reset()

    def reset(self) -> None:
        """Forget the stream: the next message is a new start."""
        self._stamp_ns = self._arrival_ns = self._lead_ns = None
        self._refusing_since_ns = None

    def step(self, stamp_ns: int, arrival_ns: int) -> ClockStep:
        """
        Judge the time of one message.

        :param stamp_ns: the message's stamp, ns (0: unstamped).
        :param arrival_ns: its arrival on a clock that never goes backwards, ns.
        """
        if self._arrival_ns is None:
            self._use(stamp_ns, arrival_ns)
            return ClockStep(USE, math.nan)
        arrival_dt = max(0, arrival_ns - self._arrival_ns)
        if stamp_ns == 0 and self._stamp_ns == 0:
            dt = arrival_dt * 1e-9 if arrival_dt > 0 else self.default_period
            self._use(stamp_ns, arrival_ns)
            return ClockStep(USE, dt)
        stamp_dt = stamp_ns - self._stamp_ns
        problem = ''
        if stamp_dt <= 0:
            problem = (f'stamp {_seconds(stamp_ns)} s is not later than the last used '
                       f'{_seconds(self._stamp_ns)} s')
        elif stamp_ns - arrival_ns > self._lead_ns + self._tolerance_ns:
            ahead = stamp_ns - arrival_ns - self._lead_ns
            problem = (f'stamp {_seconds(stamp_ns)} s jumps {stamp_dt * 1e-9:.9g} s ahead of '
                       f'the last used one while {arrival_dt * 1e-9:.9g} s passed: '
                       f'{ahead * 1e-9:.9g} s earlier than any message of the stream could '
                       f'arrive (arrival clock; tolerance {self._tolerance_ns * 1e-9:.3g} s)')
        if not problem:
            self._use(stamp_ns, arrival_ns)
            return ClockStep(USE, stamp_dt * 1e-9)
        if self._refusing_since_ns is None:
            self._refusing_since_ns = arrival_ns
        elif arrival_ns - self._refusing_since_ns > self._resync_ns:
            self._use(stamp_ns, arrival_ns, start=True)
            return ClockStep(RESTART, math.nan, f'{problem}; every stamp refused for more '
                             f'than {self._resync_ns * 1e-9:.3g} s: the stream starts anew '
                             'from this message')
        return ClockStep(REFUSE, math.nan, f'{problem}: measurement not used')

    def _use(self, stamp_ns: int, arrival_ns: int, start: bool = False) -> None:
        lead = stamp_ns - arrival_ns
        if start or self._lead_ns is None or self._stamp_ns == 0:
            self._lead_ns = lead
        else:
            self._lead_ns = max(self._lead_ns, lead)
        self._stamp_ns, self._arrival_ns = stamp_ns, arrival_ns
        self._refusing_since_ns = None


def _seconds(ns: int) -> str:
    return f'{ns * 1e-9:.9f}'
