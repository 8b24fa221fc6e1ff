# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Timing helpers and the result row shared by every benchmark."""

from dataclasses import dataclass
import statistics
import time


@dataclass(frozen=True)
class Row:
    """
    One benchmark figure, optionally next to a baseline measured in the same run.

    :ivar name: what was measured.
    :ivar value: the figure, in ``unit``.
    :ivar unit: e.g. ``'us/call'``, ``'poses/s'``.
    :ivar target: the figure to meet, in the same unit (None: no target).
    :ivar baseline: name and figure of the baseline, in the same unit (None: no baseline).
    :ivar lower_is_better: True for times, False for rates.
    """

    name: str
    value: float
    unit: str
    target: float | None = None
    baseline_name: str | None = None
    baseline: float | None = None
    lower_is_better: bool = True

    @property
    def ratio(self) -> float | None:
        """Ratio value / baseline for times, baseline / value for rates (<1: faster than it)."""
        if self.baseline is None or self.value == 0 or self.baseline == 0:
            return None
        return self.value / self.baseline if self.lower_is_better else self.baseline / self.value

    @property
    def meets_target(self) -> bool | None:
        """Whether the figure meets its target (None without one)."""
        if self.target is None:
            return None
        met = self.value <= self.target if self.lower_is_better else self.value >= self.target
        return bool(met)


def time_per_call(fn, *, repeat: int = 7, min_time: float = 0.05) -> float:
    """
    Median over ``repeat`` rounds of the time of one call of ``fn()``, in seconds.

    Each round calls ``fn`` often enough to last at least ``min_time`` seconds.
    """
    number = 1
    while True:
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        elapsed = time.perf_counter() - t0
        if elapsed >= min_time:
            break
        number *= 2 if elapsed <= 0 else max(2, int(min_time / elapsed * 1.2))
    rounds = [elapsed / number]
    for _ in range(repeat - 1):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        rounds.append((time.perf_counter() - t0) / number)
    return statistics.median(rounds)


def format_table(rows) -> str:
    """Rows as an aligned plain-text table with ratio and target columns."""
    header = ('benchmark', 'value', 'unit', 'baseline', 'ratio', 'target', 'met')
    lines = [header]
    for r in rows:
        ratio = r.ratio
        met = r.meets_target
        lines.append((r.name, f'{r.value:.4g}', r.unit,
                      '' if r.baseline is None else f'{r.baseline_name} {r.baseline:.4g}',
                      '' if ratio is None else f'{ratio:.3g}x',
                      '' if r.target is None else f'{"<=" if r.lower_is_better else ">="}'
                                                  f'{r.target:.4g}',
                      '' if met is None else ('yes' if met else 'NO')))
    widths = [max(len(line[k]) for line in lines) for k in range(len(header))]
    return '\n'.join('  '.join(cell.ljust(w) for cell, w in zip(line, widths)).rstrip()
                     for line in lines)
