# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Limit violations of every mechanism: which leg, which limit, value, bound, excess."""

from dataclasses import dataclass

MIN_LENGTH = 'min_length'
MAX_LENGTH = 'max_length'
BASE_JOINT_ANGLE = 'base_joint_angle'
PLATFORM_JOINT_ANGLE = 'platform_joint_angle'
#: A leg that cannot reach its platform joint at all (mechanisms with fixed-length legs).
REACH = 'reach'
SLIDER_MIN = 'slider_min'
SLIDER_MAX = 'slider_max'
_UNITS = {MIN_LENGTH: 'm', MAX_LENGTH: 'm', BASE_JOINT_ANGLE: 'rad', PLATFORM_JOINT_ANGLE: 'rad',
          REACH: 'm', SLIDER_MIN: 'm', SLIDER_MAX: 'm'}
_LOWER = (MIN_LENGTH, SLIDER_MIN)


@dataclass(frozen=True)
class LimitViolation:
    """One limit that one actuator or joint violates, and by how much (``excess`` > 0)."""

    leg: int
    leg_name: str
    limit: str
    value: float
    bound: float

    @property
    def excess(self) -> float:
        """Amount beyond the bound (m or rad), always positive."""
        return abs(self.value - self.bound)

    def __str__(self) -> str:
        if self.limit == REACH:
            return f'{self.leg_name}: the leg cannot reach its platform joint'
        unit = _UNITS[self.limit]
        side = 'below' if self.limit in _LOWER else 'above'
        return (f'{self.leg_name}: {self.limit} {side} bound {self.bound:.6g} {unit} '
                f'(value {self.value:.6g} {unit}, by {self.excess:.3g} {unit})')

    def as_dict(self) -> dict:
        """Plain-data form for JSON output and diagnostics."""
        return {'leg': self.leg_name, 'limit': self.limit, 'value': self.value,
                'bound': self.bound, 'excess': self.excess}
