# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Cycle times from stamps bounded by arrival times: hostile stamps cannot stretch time."""

import math

import pytest

from stewart_ros.core.stamps import MeasurementClock, REFUSE, RESTART, USE

MS = 1_000_000
S = 1_000_000_000


def clock(**options):
    return MeasurementClock(**{'tolerance': 0.1, 'resync_after': 0.5, 'default_period': 0.01,
                               **options})


def feed(c, pairs):
    """Step the clock through ``(stamp_ns, arrival_ns)`` pairs; return the verdicts."""
    return [c.step(stamp, arrival) for stamp, arrival in pairs]


def test_stamps_give_the_cycle_time_when_consistent_with_the_arrivals():
    steps = feed(clock(), [(5 * S + k * MS, 77 * S + k * MS + (k % 3) * 50_000)
                           for k in range(10)])
    assert steps[0].action == USE and math.isnan(steps[0].dt)
    assert [s.action for s in steps[1:]] == [USE] * 9
    assert all(s.dt == pytest.approx(1e-3, abs=1e-15) for s in steps[1:])


def test_a_stalled_receiver_uses_the_stamps_not_the_late_arrivals():
    # Three messages queued during a 200 ms stall, then handled at once.
    steps = feed(clock(), [(S, S), (S + MS, S + 201 * MS), (S + 2 * MS, S + 201 * MS + 10),
                           (S + 3 * MS, S + 201 * MS + 20)])
    assert [s.action for s in steps] == [USE] * 4
    assert [s.dt for s in steps[1:]] == pytest.approx([1e-3] * 3)


@pytest.mark.parametrize('bad_stamp, why', [
    (S + MS, 'not later'),                  # repeated
    (S, 'not later'),                       # backwards
    (-5 * S, 'not later'),                  # negative
    (S + MS + 1000 * S, 'jumps'),            # far in the future
    (S + MS + 200 * MS, 'jumps'),            # 200 ms ahead of a 1 ms arrival gap
])
def test_a_hostile_stamp_is_refused_and_never_stretches_the_next_cycle(bad_stamp, why):
    c = clock()
    feed(c, [(S, S), (S + MS, S + MS)])
    refused = c.step(bad_stamp, S + 2 * MS)
    assert refused.action == REFUSE and why in refused.reason
    # The next good message is timed from the last used one: 2 ms, not from the bad stamp.
    good = c.step(S + 3 * MS, S + 3 * MS)
    assert good.action == USE and good.dt == pytest.approx(2e-3)


def test_stamps_one_nanosecond_apart_are_used_as_such():
    steps = feed(clock(), [(S, S), (S + 1, S + MS), (S + 2, S + 2 * MS)])
    assert [s.action for s in steps] == [USE] * 3
    assert [s.dt for s in steps[1:]] == pytest.approx([1e-9, 1e-9])


def test_an_unstamped_stream_is_timed_by_its_arrivals():
    steps = feed(clock(), [(0, S), (0, S + 3 * MS), (0, S + 3 * MS), (0, S + 7 * MS)])
    assert [s.action for s in steps] == [USE] * 4
    assert [s.dt for s in steps[1:]] == pytest.approx([3e-3, 0.01, 4e-3])


def test_a_clock_that_jumped_for_good_restarts_the_stream_after_the_resync_time():
    c = clock()
    feed(c, [(100 * S, S), (100 * S + MS, S + MS)])
    # The sender's clock is reset to 0 s (a simulation restart); every stamp is then older.
    verdicts = [c.step(k * MS + 1, S + (2 + k) * MS) for k in range(600)]
    actions = [v.action for v in verdicts]
    first_restart = actions.index(RESTART)
    assert set(actions[:first_restart]) == {REFUSE}
    assert 0.5 <= first_restart * 1e-3 <= 0.51
    assert 'starts anew' in verdicts[first_restart].reason
    assert set(actions[first_restart + 1:]) == {USE}


def test_reset_forgets_the_stream():
    c = clock()
    feed(c, [(5 * S, S), (5 * S + MS, S + MS)])
    c.reset()
    first = c.step(S, S + 2 * MS)               # older stamp, but a new start
    assert first.action == USE and math.isnan(first.dt)


def test_invalid_options_are_refused():
    for bad in ({'tolerance': -1.0}, {'resync_after': math.nan}, {'default_period': math.inf}):
        with pytest.raises(ValueError):
            clock(**bad)


def test_a_receiver_catching_up_after_a_stall_uses_every_message_with_its_stamps():
    # The receiver handles message 2 150 ms late (a stall), then the newest one at once:
    # its stamp difference (150 ms) is far more than the arrival difference (1 ms), yet
    # it arrived after it was stamped, like every message before it.
    steps = feed(clock(), [(S, S), (S + MS, S + MS), (S + 2 * MS, S + 152 * MS),
                           (S + 152 * MS, S + 153 * MS), (S + 153 * MS, S + 154 * MS)])
    assert [s.action for s in steps] == [USE] * 5
    assert [s.dt for s in steps[1:]] == pytest.approx([1e-3, 1e-3, 0.15, 1e-3])


def test_stamps_may_lead_the_arrivals_by_a_constant_clock_offset():
    # The sender's clock runs 3 s ahead of the receiver's: a constant lead is no jump.
    steps = feed(clock(), [(3 * S + k * MS, k * MS) for k in range(1, 50)])
    assert [s.action for s in steps] == [USE] * 49


def test_each_message_can_raise_the_largest_lead_by_the_tolerance_at_most():
    c = clock()
    feed(c, [(S, S), (S + MS, S + MS)])
    # Stamps creeping ahead by 90 ms per message are each within the tolerance...
    creeping = [c.step(S + (1 + k) * MS + (k - 1) * 90 * MS, S + (1 + k) * MS)
                for k in range(2, 6)]
    assert [s.action for s in creeping] == [USE] * 4
    # ...but one that leads the latest by more than the tolerance is refused.
    jump = c.step(S + 7 * MS + 4 * 90 * MS + 150 * MS, S + 7 * MS)
    assert jump.action == REFUSE and 'earlier than any message' in jump.reason


@pytest.mark.parametrize('first_stamp', [S + 1000 * S, 1, -5 * S],
                         ids=['future', 'past', 'negative'])
def test_a_hostile_first_stamp_locks_the_stream_out_for_resync_after_at_most(first_stamp):
    # The first message sets the reference lead; honest stamps after a far-off first one
    # are refused (not later, or leading too far) only until the stream starts anew.
    c = clock()
    assert c.step(first_stamp, S).action == USE
    steps = feed(c, [(S + k * MS, S + k * MS) for k in range(1, 700)])
    actions = [s.action for s in steps]
    restart = actions.index(RESTART)
    assert set(actions[:restart]) == {REFUSE} and 500 <= restart + 1 <= 502
    assert actions[restart + 1:] == [USE] * (len(actions) - restart - 1)
    assert all(s.dt == pytest.approx(1e-3) for s in steps[restart + 1:])
