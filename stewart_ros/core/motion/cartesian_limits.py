# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Cartesian soft limits of the tool frame in the work frame, on top of strokes and joint cones.

As commercial hexapod controllers layer them, each optional (an infinite bound is no limit):

* translation of the tool origin ``p_WT``: a box (``x``, ``y``, ``z`` ranges) and/or a
  cylinder about the work z axis (``radius`` of ``(x, y)``, with the ``z`` range);
* tilt: the angle between the tool z axis and the work z axis, ``acos(R_WT[2, 2])``, at
  most ``max_tilt``;
* yaw: the rotation about the work z axis, the twist angle ``2 atan2(q_z, q_w)`` of the
  swing-twist decomposition ``R_WT = R_z(yaw) R_swing`` (``R_swing`` a rotation about a
  horizontal axis; the same angle for ``R_swing R_z(yaw)``), in ``(-pi, pi]``, inside
  ``yaw_range``. A pure tilt has yaw 0, so does every 3-PRS orientation (``q_z = 0``).

A violation is a :class:`CartesianViolation` named ``cartesian.<limit>`` (``x_min``,
``x_max``, ..., ``radius``, ``tilt``, ``yaw_min``, ``yaw_max``) with value, bound and
excess, like the stroke violations. :meth:`CartesianLimits.check` is pure Python (one pose,
the command cycle); :meth:`CartesianLimits.within` is vectorised (trajectories, workspace)
and takes a margin, so that a pose it passes with a margin passes :meth:`check` too.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.limits import LimitViolation
from stewart_ros.core.params import ConfigError
from stewart_ros.core.shapes import FloatArray

#: ``leg_name`` of every Cartesian violation (diagnostics read ``violation.cartesian.tilt``).
CARTESIAN = 'cartesian'
RADIUS = 'radius'
TILT = 'tilt'
YAW_MIN = 'yaw_min'
YAW_MAX = 'yaw_max'
_RAD = (TILT, YAW_MIN, YAW_MAX)
_LOWER = ('x_min', 'y_min', 'z_min', YAW_MIN)


class CartesianViolation(LimitViolation):
    """A Cartesian soft limit the tool pose violates (``leg`` is -1, ``leg_name`` cartesian)."""

    def __str__(self) -> str:
        unit = 'rad' if self.limit in _RAD else 'm'
        side = 'below' if self.limit in _LOWER else 'above'
        return (f'{CARTESIAN}: {self.limit} {side} bound {self.bound:.6g} {unit} '
                f'(value {self.value:.6g} {unit}, by {self.excess:.3g} {unit})')


def _violation(limit, value, bound) -> CartesianViolation:
    return CartesianViolation(-1, CARTESIAN, limit, float(value), float(bound))


def tilt_and_yaw(qx: float, qy: float, qz: float, qw: float) -> tuple:
    """
    Tilt (rad, in [0, pi]) and yaw (rad, in (-pi, pi]) of a unit quaternion, pure Python.

    ``tilt = 2 atan2(|(q_x, q_y)|, |(q_z, q_w)|)`` (accurate near 0, unlike ``acos``);
    the yaw of a tool turned upside down (``q_z = q_w = 0``) is taken as 0.
    """
    tilt = 2.0 * math.atan2(math.sqrt(qx * qx + qy * qy), math.sqrt(qz * qz + qw * qw))
    yaw = 2.0 * math.atan2(qz, qw)
    if yaw > math.pi:
        yaw -= 2.0 * math.pi
    elif yaw <= -math.pi:
        yaw += 2.0 * math.pi
    return tilt, yaw


def tilts_and_yaws(q) -> tuple:
    """Vectorised :func:`tilt_and_yaw` of quaternions (N, 4): ``(tilt (N,), yaw (N,))``."""
    q = np.asarray(q, dtype=float).reshape(-1, 4)
    tilt = 2.0 * np.arctan2(np.hypot(q[:, 0], q[:, 1]), np.hypot(q[:, 2], q[:, 3]))
    yaw = 2.0 * np.arctan2(q[:, 2], q[:, 3])
    yaw = np.where(yaw > math.pi, yaw - 2.0 * math.pi, yaw)
    return tilt, np.where(yaw <= -math.pi, yaw + 2.0 * math.pi, yaw)


@dataclass(frozen=True)
class CartesianLimits:
    """
    Soft limits of the tool pose in the work frame (infinite bounds: no limit).

    :ivar x_range, y_range, z_range: ``(min, max)`` of the tool origin, m.
    :ivar max_radius: largest distance of the tool origin from the work z axis, m.
    :ivar max_tilt: largest angle of the tool z axis from the work z axis, rad (pi: none).
    :ivar yaw_range: ``(min, max)`` of the yaw about the work z axis, rad, within [-pi, pi].
    """

    x_range: tuple = (-math.inf, math.inf)
    y_range: tuple = (-math.inf, math.inf)
    z_range: tuple = (-math.inf, math.inf)
    max_radius: float = math.inf
    max_tilt: float = math.pi
    yaw_range: tuple = (-math.pi, math.pi)

    @property
    def active(self) -> bool:
        """Tell whether any limit is set."""
        return self != CartesianLimits()

    def check(self, p, q) -> tuple:
        """
        Every limit the tool pose ``(p_WT, q_WT)`` violates, in pure Python.

        :returns: a tuple of :class:`CartesianViolation` (empty when within every limit).
        """
        out = []
        for axis, value, (lo, hi) in (('x', p[0], self.x_range), ('y', p[1], self.y_range),
                                      ('z', p[2], self.z_range)):
            if value < lo:
                out.append(_violation(f'{axis}_min', value, lo))
            elif value > hi:
                out.append(_violation(f'{axis}_max', value, hi))
        if self.max_radius < math.inf:
            radius = math.hypot(p[0], p[1])
            if radius > self.max_radius:
                out.append(_violation(RADIUS, radius, self.max_radius))
        tilt, yaw = tilt_and_yaw(*q)
        if tilt > self.max_tilt:
            out.append(_violation(TILT, tilt, self.max_tilt))
        if yaw < self.yaw_range[0]:
            out.append(_violation(YAW_MIN, yaw, self.yaw_range[0]))
        elif yaw > self.yaw_range[1]:
            out.append(_violation(YAW_MAX, yaw, self.yaw_range[1]))
        return tuple(out)

    def within(self, positions, quaternions, *, margin: float = 0.0) -> FloatArray:
        """
        Which of N tool poses are within every limit, tightened by ``margin`` (m or rad).

        :param positions: ``p_WT``, shape (N, 3), m.
        :param quaternions: ``q_WT``, shape (N, 4).
        :returns: bool array (N,).
        """
        p = np.asarray(positions, dtype=float).reshape(-1, 3)
        ok = np.ones(len(p), dtype=bool)
        for k, (lo, hi) in enumerate((self.x_range, self.y_range, self.z_range)):
            if lo > -math.inf:
                ok &= p[:, k] >= lo + margin
            if hi < math.inf:
                ok &= p[:, k] <= hi - margin
        if self.max_radius < math.inf:
            ok &= np.hypot(p[:, 0], p[:, 1]) <= self.max_radius - margin
        if self.max_tilt < math.pi or self.yaw_range != (-math.pi, math.pi):
            tilt, yaw = tilts_and_yaws(quaternions)
            if self.max_tilt < math.pi:
                ok &= tilt <= self.max_tilt - margin
            if self.yaw_range[0] > -math.pi:
                ok &= yaw >= self.yaw_range[0] + margin
            if self.yaw_range[1] < math.pi:
                ok &= yaw <= self.yaw_range[1] - margin
        return ok


def cartesian_limits(x_range=(-math.inf, math.inf), y_range=(-math.inf, math.inf),
                     z_range=(-math.inf, math.inf), max_radius=math.inf, max_tilt=math.pi,
                     yaw_range=(-math.pi, math.pi), *, names=None) -> CartesianLimits:
    """
    Validate the limits and build :class:`CartesianLimits`.

    :param names: parameter name of each argument for the messages (default: the argument
        names).
    :raises ConfigError: (a ValueError) ``'<name>: <reason>'``, with ``parameter`` and
        ``reason``, for a NaN, a reversed range, a negative radius or tilt, or a yaw outside
        [-pi, pi].
    """
    names = names or {}

    def name(key):
        return names.get(key, key)

    ranges = {}
    for key, value in (('x_range', x_range), ('y_range', y_range), ('z_range', z_range),
                       ('yaw_range', yaw_range)):
        lo, hi = _pair(name(key), value)
        if key == 'yaw_range' and not (-math.pi <= lo and hi <= math.pi):
            raise _refused(name(key), f'[{lo}, {hi}] is not within [-pi, pi]')
        ranges[key] = (lo, hi)
    for key, value, top in (('max_radius', max_radius, math.inf),
                            ('max_tilt', max_tilt, math.pi)):
        if not (isinstance(value, (int, float)) and 0.0 <= value <= top):
            raise _refused(name(key), f'{value!r} is not in [0, {top}]')
    return CartesianLimits(ranges['x_range'], ranges['y_range'], ranges['z_range'],
                           float(max_radius), float(max_tilt), ranges['yaw_range'])


def _refused(name: str, reason: str) -> ConfigError:
    return ConfigError(f'{name}: {reason}', parameter=name, reason=reason)


def _pair(name: str, value) -> tuple:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError) as err:
        raise _refused(name, f'expected two numbers [min, max], got {value!r}') from err
    if math.isnan(lo) or math.isnan(hi):
        raise _refused(name, f'NaN in [{lo}, {hi}]')
    if lo > hi:
        raise _refused(name, f'min {lo} is above max {hi}')
    return lo, hi
