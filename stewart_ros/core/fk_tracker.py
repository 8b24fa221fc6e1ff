# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Assembly-mode tracking: the delta-neighbourhood selection of Geng et al. (1992), section 3.3.

In one control cycle the platform moves at most a distance delta, estimated from its current
velocity. The tracker keeps the previous pose, computes the candidates of the new leg
lengths (every real mode of the closed form for a 6-3 platform, Newton's answer from the
previous pose otherwise) and accepts only a candidate inside delta of the previous pose, so
it never jumps silently to another assembly mode. When several lie inside delta (two modes
about to merge near a singular pose) the status is AMBIGUOUS and the one nearest to the
motion extrapolated at constant velocity (on the platform joints) is taken.

Pose metric (m): ``d = |p_1 - p_2| + angle(R_1^T R_2) * geometry.characteristic_length``.
Radius: ``delta = delta_floor + delta_margin * (speed * T + accel * T**2 / 2)`` with ``T``
the time since the last accepted pose, ``speed = |v| + |w| * characteristic_length`` from a
measured twist when given, else from the last two accepted poses, capped at
``max_linear_speed + max_angular_speed * length`` (the cap is the estimate right after a
reset, when the velocity is unknown), and ``accel = max_linear_acceleration +
max_angular_acceleration * length``, the most the speed can grow meanwhile (a platform
starting from rest), never beyond the speed cap.

Newton's seed is the previous pose extrapolated over the cycle at the velocity and
acceleration of the last three accepted poses (fewer after a reset: constant velocity, or
the pose itself), which in steady motion leaves Newton at most one step; should Newton fail
from there, the previous pose itself is tried. Either way the answer must lie inside delta
of the previous pose.

Start-up without a previous pose (after construction without ``initial_pose``, or
:meth:`FKTracker.reset` without a pose): the backend's candidates (every mode where it has
them) are filtered by its admissibility rule (hexapod: stroke and joint limits and every
platform joint higher than the highest base joint; 3-PRS: physical branch, assembled leg
roots, platform above the base); one survivor is accepted; among several, the one nearest
to the home pose is accepted only if the next is at least ``acquisition_margin`` farther;
otherwise the tracker refuses to guess (NOT_ACQUIRED).

The candidates come from a backend (:mod:`stewart_ros.core.fk_backends`), so the same
rule serves the hexapod (closed form or Newton) and the 3-PRS (Newton, all modes at start-up).
"""

from dataclasses import dataclass, field
import enum
import math

import numpy as np

from stewart_ros.core.fk_backends import (AUTO, CLOSED_FORM, make_backend, NEWTON,
                                          NoCandidates)
from stewart_ros.core.fk_closed_form import FKInputError
from stewart_ros.core.pose import (quaternion_to_matrix, rotate_by_vector,
                                   rotation_vector_between, validate_pose)

__all__ = ['AUTO', 'CLOSED_FORM', 'FKTracker', 'NEWTON', 'TrackResult', 'TrackStatus',
           'pose_distance']


class TrackStatus(enum.Enum):
    """Outcome of one tracking cycle."""

    OK = 'ok'                                        #: one candidate inside delta: accepted
    AMBIGUOUS = 'ambiguous'                          #: several inside delta: nearest accepted
    NO_SOLUTION_IN_DELTA = 'no_solution_in_delta'    #: nothing inside delta: pose kept
    NO_REAL_SOLUTION = 'no_real_solution'            #: the lengths admit no real pose
    INVALID_INPUT = 'invalid_input'                  #: NaN, wrong size, negative lengths, dt
    NOT_ACQUIRED = 'not_acquired'                    #: start-up rule undecided: no guess


@dataclass(frozen=True)
class TrackResult:
    """
    Result of one tracking cycle.

    :ivar status: see :class:`TrackStatus`.
    :ivar position: accepted platform origin (base frame, m), or None.
    :ivar quaternion: accepted orientation x, y, z, w, or None.
    :ivar method: ``'closed_form'`` or ``'newton'``.
    :ivar delta: radius of the neighbourhood used, m (pose metric); inf at acquisition.
    :ivar distance: pose distance of the chosen candidate to the reference pose (the
        previous pose, or home at acquisition), m; inf when none.
    :ivar next_distance: distance of the next-nearest candidate, m; inf when there is none.
    :ivar chosen: index of the chosen candidate in ``candidate_positions``, or -1.
    :ivar candidate_positions: every candidate, shape (n, 3), m.
    :ivar candidate_quaternions: every candidate, shape (n, 4).
    :ivar residual: largest leg length error of the chosen candidate, m (nan: none).
    :ivar iterations: Newton iterations (0 for the closed form).
    :ivar acquired: True when this cycle (re)acquired the pose by the start-up rule.
    :ivar reason: explanation for every status but OK.
    """

    status: TrackStatus
    position: np.ndarray | None
    quaternion: np.ndarray | None
    method: str
    delta: float = math.inf
    distance: float = math.inf
    next_distance: float = math.inf
    chosen: int = -1
    candidate_positions: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    candidate_quaternions: np.ndarray = field(default_factory=lambda: np.empty((0, 4)))
    residual: float = math.nan
    iterations: int = 0
    acquired: bool = False
    reason: str = ''

    @property
    def accepted(self) -> bool:
        """Tell whether this cycle produced a publishable pose (OK or AMBIGUOUS)."""
        return self.status in (TrackStatus.OK, TrackStatus.AMBIGUOUS)

    @property
    def num_modes(self) -> int:
        """Count the candidates of this cycle."""
        return int(self.candidate_positions.shape[0])


def _second(d, best: int) -> float:
    """Smallest entry of ``d`` other than ``d[best]`` (inf when there is none)."""
    if len(d) == 1:
        return math.inf
    return min(x for k, x in enumerate(d) if k != best)


def _distance(p_a, R_a, p_b, R_b, length_scale: float) -> float:
    # Positions as 3 floats, rotations as 9 row-major floats: trace(R_a^T R_b) = sum R_a R_b.
    a0, a1, a2, a3, a4, a5, a6, a7, a8 = R_a
    b0, b1, b2, b3, b4, b5, b6, b7, b8 = R_b
    c = 0.5 * (a0 * b0 + a1 * b1 + a2 * b2 + a3 * b3 + a4 * b4 + a5 * b5 + a6 * b6 + a7 * b7
               + a8 * b8 - 1.0)
    angle = math.acos(min(1.0, max(-1.0, c)))
    dx, dy, dz = p_a[0] - p_b[0], p_a[1] - p_b[1], p_a[2] - p_b[2]
    return math.sqrt(dx * dx + dy * dy + dz * dz) + angle * length_scale


def pose_distance(p_a, R_a, p_b, R_b, length_scale: float) -> float:
    """Pose metric (m): translation distance + rotation angle (rad) x ``length_scale`` (m)."""
    return _distance(np.ravel(p_a).tolist(), np.ravel(R_a).tolist(), np.ravel(p_b).tolist(),
                     np.ravel(R_b).tolist(), length_scale)


class FKTracker:
    """
    Forward kinematics that follows one assembly mode from cycle to cycle.

    :param geometry: the mechanism (a hexapod or a 3-PRS geometry).
    :param method: ``'auto'`` (closed form for 6-3, Newton otherwise), ``'closed_form'``
        (6-3 only) or ``'newton'``.
    :param delta_floor: smallest neighbourhood radius, m (covers noise and estimate lag).
    :param delta_margin: factor on the distance predicted from the speed.
    :param max_linear_speed: cap on the platform speed, m/s.
    :param max_angular_speed: cap on the platform angular speed, rad/s.
    :param max_linear_acceleration: largest platform acceleration, m/s^2.
    :param max_angular_acceleration: largest platform angular acceleration, rad/s^2.
    :param acquisition_margin: at start-up, how much farther from home (m, pose metric) the
        second-nearest admissible mode must be for the nearest to be accepted.
    :param initial_pose: optional known start pose ``(position, quaternion)``; without it
        the first update acquires by the start-up rule.
    :param newton_tolerance: Newton convergence tolerance on leg lengths, m.
    :param newton_max_iterations: Newton iteration limit.
    """

    def __init__(self, geometry, *, method: str = AUTO,
                 delta_floor: float = 1e-3, delta_margin: float = 2.0,
                 max_linear_speed: float = 0.5, max_angular_speed: float = 2.0,
                 max_linear_acceleration: float = 10.0,
                 max_angular_acceleration: float = 40.0, acquisition_margin: float = 0.01,
                 initial_pose=None,
                 newton_tolerance: float = 1e-10, newton_max_iterations: int = 20):
        for name, value in (('delta_floor', delta_floor), ('delta_margin', delta_margin),
                            ('max_linear_speed', max_linear_speed),
                            ('max_angular_speed', max_angular_speed),
                            ('max_linear_acceleration', max_linear_acceleration),
                            ('max_angular_acceleration', max_angular_acceleration),
                            ('acquisition_margin', acquisition_margin)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name}: {value!r} is not a finite value >= 0')
        self.geometry = geometry
        self.backend = make_backend(geometry, method=method,
                                    newton_tolerance=newton_tolerance,
                                    newton_max_iterations=newton_max_iterations)
        self.method = self.backend.method
        self._points = self.backend.platform_points
        self.delta_floor, self.delta_margin = float(delta_floor), float(delta_margin)
        self.acquisition_margin = float(acquisition_margin)
        self._length = geometry.characteristic_length
        self._speed_cap = max_linear_speed + max_angular_speed * self._length
        self._accel = max_linear_acceleration + max_angular_acceleration * self._length
        self._home_R = quaternion_to_matrix(geometry.home_quaternion)
        self.reset(*(initial_pose if initial_pose is not None else (None, None)))

    # -- state ------------------------------------------------------------------------

    def reset(self, position=None, quaternion=None, branch=None) -> None:
        """
        Forget the tracked pose; with a pose, continue from it, otherwise re-acquire.

        ``branch`` is the backend's assembly-mode data of that pose (None: the default).

        :raises stewart_ros.core.pose.PoseError: for an invalid pose.
        """
        # The pose is kept in plain floats: position (3), quaternion (4), rotation rows (9).
        self._pose = self._R_list = None
        if position is not None:
            p, q = validate_pose(position, quaternion)
            self._set_pose(p.tolist(), q.tolist(), quaternion_to_matrix(q).reshape(9).tolist())
        self._branch = branch
        # The accepted pose before the last, and the time between the two (for AMBIGUOUS).
        self._before, self._elapsed = None, math.inf
        self._rate = None               # twist (v, w) of the last two accepted poses
        self._rate_change = None        # its rate of change over the last three
        self._speed = self._speed_cap
        self._since = 0.0
        self.consecutive_failures = 0

    @property
    def acquired(self) -> bool:
        """Tell whether the tracker holds a pose."""
        return self._pose is not None

    @property
    def pose(self):
        """Return the tracked ``(position, quaternion)`` as new arrays, or None if not acquired."""
        if self._pose is None:
            return None
        return np.array(self._pose[:3]), np.array(self._pose[3:])

    # -- one cycle --------------------------------------------------------------------

    def delta(self, dt: float, twist=None) -> float:
        """Neighbourhood radius (m) for a cycle of ``dt`` s since the last measurement."""
        speed = self._speed
        if twist is not None:
            t = np.asarray(twist, dtype=float)
            speed = float(np.linalg.norm(t[:3]) + np.linalg.norm(t[3:]) * self._length)
        speed = min(speed, self._speed_cap)
        T = self._since + dt
        reach = min(speed * T + 0.5 * self._accel * T * T, self._speed_cap * T)
        return self.delta_floor + self.delta_margin * reach

    def update(self, lengths, dt: float, *, twist=None) -> TrackResult:
        """
        Process one measurement of the six leg lengths.

        :param lengths: six leg lengths, m, in leg order.
        :param dt: time since the previous measurement, s (> 0).
        :param twist: optional measured twist (v, w) of the platform, m/s and rad/s.
        """
        method = self.method
        try:
            L = self.backend.check(lengths)
            if not (math.isfinite(dt) and dt > 0.0):
                raise FKInputError(f'dt = {dt!r} s is not a positive time step')
            if twist is not None and not np.all(np.isfinite(np.asarray(twist, float))):
                raise FKInputError('twist has non-finite values')
        except (FKInputError, TypeError, ValueError) as err:
            return TrackResult(TrackStatus.INVALID_INPUT, None, None, method, reason=str(err))
        if self._pose is None:
            return self._acquire(L)
        delta = self.delta(dt, twist)
        try:
            c = self._candidates(L, dt)
        except NoCandidates as err:
            status = TrackStatus.NO_SOLUTION_IN_DELTA if err.real else \
                TrackStatus.NO_REAL_SOLUTION
            return self._fail(status, delta, dt, err.reason)
        p0, R0, length = self._pose, self._R_list, self._length
        d = [_distance(p0, R0, p, R, length) for p, R in zip(c.positions, c.rotations)]
        inside = [k for k, x in enumerate(d) if x <= delta]
        positions = np.array(c.positions)
        quaternions = np.array(c.quaternions)
        if not inside:
            best = d.index(min(d))
            return self._fail(TrackStatus.NO_SOLUTION_IN_DELTA, delta, dt,
                              f'nearest solution is {d[best]:.4g} m away, outside delta = '
                              f'{delta:.4g} m: not accepted', distance=d[best],
                              next_distance=_second(d, best), candidate_positions=positions,
                              candidate_quaternions=quaternions, iterations=c.iterations)
        status, reason = TrackStatus.OK, ''
        best = inside[0]
        if len(inside) > 1:
            # Several inside delta (modes about to merge): take the one that continues the
            # motion, judged on the platform joints extrapolated at constant velocity.
            joints = self._joint_positions(self._pose, self._R_list)
            predicted = joints
            if self._before is not None:
                rate = (joints - self._joint_positions(*self._before)) / self._elapsed
                predicted = joints + rate * (self._since + dt)
            k = np.array(inside)
            rotations = np.array(c.rotations).reshape(-1, 3, 3)[k]
            joints = positions[k, None, :] + np.einsum('kij,nj->kni', rotations, self._points)
            miss = np.abs(joints - predicted).max(axis=(1, 2))
            best = inside[int(np.argmin(miss))]
            status = TrackStatus.AMBIGUOUS
            reason = (f'{len(inside)} solutions inside delta = {delta:.4g} m; chosen at '
                      f'{d[best]:.4g} m (nearest to the extrapolated motion), next at '
                      f'{_second(d, best):.4g} m')
        self._accept(c.positions[best], c.quaternions[best], c.rotations[best], dt, d[best],
                     c.branches[best])
        return TrackResult(status, positions[best].copy(), quaternions[best].copy(),
                           self.method, delta=delta, distance=d[best],
                           next_distance=_second(d, best), chosen=best,
                           candidate_positions=positions, candidate_quaternions=quaternions,
                           residual=float(c.residuals[best]), iterations=c.iterations,
                           reason=reason)

    def _candidates(self, L, dt):
        """Candidates of the backend, seeded by the predicted pose (or the previous one)."""
        x, y, z, qx, qy, qz, qw = self._pose
        if self._rate is None or self.backend.all_modes:
            return self.backend.cycle(L, (x, y, z), (qx, qy, qz, qw), self._branch)
        T = self._since + dt
        vx, vy, vz, wx, wy, wz = self._rate
        if self._rate_change is not None:
            # The rate is the mean over the last interval, the velocity at its midpoint:
            # displacement (v + a h) T + a T^2 / 2 = v T + a T (h + T / 2).
            ax, ay, az, bx, by, bz = self._rate_change
            k = 0.5 * (self._elapsed + T)
            vx, vy, vz = vx + ax * k, vy + ay * k, vz + az * k
            wx, wy, wz = wx + bx * k, wy + by * k, wz + bz * k
        try:
            return self.backend.cycle(L, (x + vx * T, y + vy * T, z + vz * T),
                                      rotate_by_vector(wx * T, wy * T, wz * T, qx, qy, qz, qw),
                                      self._branch)
        except NoCandidates:
            return self.backend.cycle(L, (x, y, z), (qx, qy, qz, qw), self._branch)

    def _set_pose(self, p, q, R) -> None:
        """Keep the pose from its position (3), quaternion (4) and rotation rows (9)."""
        self._pose = tuple(p) + tuple(q)
        self._R_list = tuple(R)

    def _joint_positions(self, pose, R) -> np.ndarray:
        """Platform joints of a pose (7 floats, rotation rows) in the base frame, (n, 3)."""
        return np.array(pose[:3]) + self._points @ np.reshape(R, (3, 3)).T

    def _accept(self, p, q, R, dt, distance, branch) -> None:
        elapsed = self._since + dt
        self._speed = distance / elapsed
        previous, previous_R = self._pose, self._R_list
        self._set_pose(p, q, R)
        new = self._pose
        w = rotation_vector_between(previous[3:], new[3:])
        rate = ((new[0] - previous[0]) / elapsed, (new[1] - previous[1]) / elapsed,
                (new[2] - previous[2]) / elapsed, w[0] / elapsed, w[1] / elapsed,
                w[2] / elapsed)
        if self._rate is not None:
            k = 2.0 / (elapsed + self._elapsed)
            r0, r1, r2, r3, r4, r5 = self._rate
            self._rate_change = ((rate[0] - r0) * k, (rate[1] - r1) * k, (rate[2] - r2) * k,
                                 (rate[3] - r3) * k, (rate[4] - r4) * k, (rate[5] - r5) * k)
        self._rate = rate
        self._branch = branch
        self._before, self._elapsed = (previous, previous_R), elapsed
        self._since = 0.0
        self.consecutive_failures = 0

    def _fail(self, status, delta, dt, reason, **extra) -> TrackResult:
        self._since += dt
        self.consecutive_failures += 1
        return TrackResult(status, None, None, self.method, delta=delta, reason=reason,
                           **extra)

    def _acquire(self, L) -> TrackResult:
        """Start-up rule: admissible modes, nearest to home, by a margin."""
        g = self.geometry
        try:
            c, source = self.backend.acquisition(L)
        except NoCandidates as err:
            status = TrackStatus.NOT_ACQUIRED if err.real else TrackStatus.NO_REAL_SOLUTION
            reason = err.reason + ('; not guessing a pose' if err.real else '')
            return TrackResult(status, None, None, self.method, reason=reason)
        positions, quats, rots = c.arrays()
        res = c.residuals
        d = np.array([pose_distance(g.home_position, self._home_R, p, R, self._length)
                      for p, R in zip(positions, rots)])
        ok = np.array([self.backend.admissible(p, R, b)
                       for p, R, b in zip(positions, rots, c.branches)])
        common = {'candidate_positions': positions, 'candidate_quaternions': quats}
        if not ok.any():
            return TrackResult(TrackStatus.NOT_ACQUIRED, None, None, self.method,
                               reason=f'{source}: none {self.backend.admissibility}; not '
                               'guessing a pose', **common)
        idx = np.flatnonzero(ok)[np.argsort(d[ok], kind='stable')]
        best = int(idx[0])
        nxt = float(d[idx[1]]) if idx.size > 1 else math.inf
        common.update(distance=float(d[best]), next_distance=nxt)
        if nxt - d[best] < self.acquisition_margin:
            return TrackResult(TrackStatus.NOT_ACQUIRED, None, None, self.method,
                               reason=f'{source}: {idx.size} admissible modes at '
                               f'{d[best]:.4g} m and {nxt:.4g} m from home, closer than the '
                               f'acquisition margin {self.acquisition_margin:.4g} m; not '
                               'guessing a pose', **common)
        self.reset(positions[best], quats[best], c.branches[best])
        return TrackResult(TrackStatus.OK, positions[best].copy(), quats[best].copy(),
                           self.method, chosen=best, residual=float(res[best]),
                           acquired=True, reason=f'acquired by the start-up rule from '
                           f'{source} ({idx.size} admissible)', **common)
