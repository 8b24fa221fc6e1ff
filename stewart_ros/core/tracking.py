# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Assembly-mode tracking: the delta-neighbourhood selection of Geng et al. (1992), section 3.3.

In one control cycle the platform moves only as far as its actuators moved. The tracker
keeps the previous pose and the actuator positions it was measured at, and accepts only a
solution of the new measurement inside ``delta`` of the previous pose, so it never jumps
silently to another assembly mode. The radius follows the measured actuator motion, never a
clock::

    delta = delta_floor + delta_margin * |J^-1 (L - L_prev)|

the pose metric (translation + rotation angle x ``geometry.characteristic_length``, m) of the
first-order pose change (the backend's ``first_order``), where ``J`` is the actuator Jacobian
near the previous pose. ``delta_floor`` covers measurement noise; ``delta_margin`` covers
the second-order term. Time enters only as a bound on what the actuators can do: a
measurement in which an actuator moved farther than ``max_actuator_speed * T +
delta_floor`` since the last accepted one (``T`` the time since then) is a jump of the
measurement and is refused. A hostile clock can therefore only make the tracker refuse,
never accept more: stamps decide ``T``, and :mod:`stewart_ros.core.stamps` bounds them by
the arrival clock.

Each cycle Newton starts from the previous pose extrapolated at the velocity and
acceleration of the last three accepted poses (at 1 kHz one step, usually a chord step),
falling back to the previous pose itself. Its answer must lie inside delta, and its
uniqueness there is then proved without computing every mode where the backend can
(hexapod: a Newton-Kantorovich certificate, :mod:`stewart_ros.core.hexapod.fk.certificate`, which
also bounds the distance to the nearest other mode from below). Where uniqueness is not
proved, or when asked (``every_mode``), every real mode is computed (closed form of the 6-3
class) and the rule applied to all of them: one inside delta is OK; several (modes about to
merge near a singular pose) is AMBIGUOUS, the one nearest to the motion extrapolated at
constant velocity (on the platform joints) taken; none is NO_SOLUTION_IN_DELTA, the pose
held. A general 6-6 platform has no closed form: an uncertified Newton answer inside delta
is accepted and reported as uncertified.

The tracker re-acquires by the start-up rule when nothing was accepted for longer than
``track_timeout`` (what the actuators did meanwhile is unknown) or when the first-order
motion since the last pose exceeds half the characteristic length (beyond what a linear
bound can follow).

Start-up without a previous pose (after construction without ``initial_pose``, or
:meth:`FKTracker.reset` without a pose): the backend's candidates (every mode where it has
them, else Newton from home) are filtered by its admissibility rule (limits, and the side of
the base on which the home pose lies: a floor, ceiling or wall mount alike; 3-PRS: also the
physical branch and the assembled leg roots); one survivor is accepted; among several, the
one nearest to the home pose is accepted only if the next is at least
``acquisition_margin`` farther; otherwise the tracker refuses to guess (NOT_ACQUIRED).
"""

from dataclasses import dataclass, field, replace
import enum
import math

import numpy as np

from stewart_ros.core.candidates import AUTO, CLOSED_FORM, FKInputError, NEWTON, NoCandidates
from stewart_ros.core.pose import (pose_distance_rows, quaternion_to_matrix, rotate_by_vector,
                                   rotation_vector_between, validate_pose)

__all__ = ['AUTO', 'CLOSED_FORM', 'FKTracker', 'NEWTON', 'NEXT_BOUND', 'NEXT_EXACT',
           'NEXT_UNKNOWN', 'TrackResult', 'TrackStatus', 'pose_distance']

#: ``TrackResult.next_distance_kind``: the distance to the nearest other mode computed from
#: every mode, a certified lower bound on it, or unknown.
NEXT_EXACT = 'exact'
NEXT_BOUND = 'lower_bound'
NEXT_UNKNOWN = 'unknown'


class TrackStatus(enum.Enum):
    """Outcome of one tracking cycle."""

    OK = 'ok'                                        #: one candidate inside delta: accepted
    AMBIGUOUS = 'ambiguous'                          #: several inside delta: nearest accepted
    NO_SOLUTION_IN_DELTA = 'no_solution_in_delta'    #: nothing inside delta: pose kept
    NO_REAL_SOLUTION = 'no_real_solution'            #: the lengths admit no real pose
    INVALID_INPUT = 'invalid_input'                  #: NaN, wrong size, absurd lengths, dt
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
    :ivar next_distance: distance of the next-nearest candidate, m (a lower bound when
        ``next_distance_kind`` says so); inf when there is none or it is unknown.
    :ivar next_distance_kind: :data:`NEXT_EXACT`, :data:`NEXT_BOUND` or :data:`NEXT_UNKNOWN`.
    :ivar chosen: index of the chosen candidate in ``candidate_positions``, or -1.
    :ivar candidate_positions: the candidates, shape (n, 3), m.
    :ivar candidate_quaternions: the candidates, shape (n, 4).
    :ivar every_mode: True when the candidates are every real assembly mode.
    :ivar certified: True when the accepted pose was proved the only one inside delta
        without computing every mode.
    :ivar residual: largest leg length error of the chosen candidate, m (nan: none).
    :ivar iterations: Newton iterations (0 for the closed form).
    :ivar acquired: True when this cycle (re)acquired the pose by the start-up rule.
    :ivar reason: explanation for every status but OK, and for a re-acquisition.
    """

    status: TrackStatus
    position: np.ndarray | None
    quaternion: np.ndarray | None
    method: str
    delta: float = math.inf
    distance: float = math.inf
    next_distance: float = math.inf
    next_distance_kind: str = NEXT_UNKNOWN
    chosen: int = -1
    candidate_positions: np.ndarray = field(default_factory=lambda: np.empty((0, 3)))
    candidate_quaternions: np.ndarray = field(default_factory=lambda: np.empty((0, 4)))
    every_mode: bool = False
    certified: bool = False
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


def pose_distance(p_a, R_a, p_b, R_b, length_scale: float) -> float:
    """Pose metric (m): translation distance + rotation angle (rad) x ``length_scale`` (m)."""
    return pose_distance_rows(np.ravel(p_a).tolist(), np.ravel(R_a).tolist(),
                              np.ravel(p_b).tolist(), np.ravel(R_b).tolist(), length_scale)


def _per_actuator(name: str, value, count: int) -> tuple:
    """One positive limit per actuator from a scalar or a sequence of ``count`` (inf: none)."""
    values = np.atleast_1d(np.asarray(value, dtype=float)).reshape(-1).tolist()
    if len(values) == 1:
        values = values * count
    if len(values) != count or not all(v > 0.0 for v in values):
        raise ValueError(f'{name}: expected one positive value or {count}, got {value!r}')
    return tuple(values)


class FKTracker:
    """
    Forward kinematics that follows one assembly mode from cycle to cycle.

    :param mechanism: the mechanism's adapter (:mod:`stewart_ros.core.mechanism`), which
        gives the candidate solver (``fk_backend``).
    :param method: ``'auto'`` (closed form for 6-3, Newton otherwise), ``'closed_form'``
        (6-3 only) or ``'newton'``.
    :param delta_floor: smallest neighbourhood radius, m (covers measurement noise).
    :param delta_margin: factor on the first-order pose change of the measured actuator
        motion.
    :param max_actuator_speed: largest speed of each actuator, m/s (one value or one per
        actuator; inf: no bound).
    :param track_timeout: after this long (s) without an accepted measurement the pose is
        re-acquired by the start-up rule.
    :param max_motion: largest first-order motion (m, pose metric) followed from one accepted
        pose to the next; a larger one re-acquires (default: half the characteristic
        length).
    :param acquisition_margin: at start-up, how much farther from home (m, pose metric) the
        second-nearest admissible mode must be for the nearest to be accepted.
    :param initial_pose: optional known start pose ``(position, quaternion)``; without it
        the first update acquires by the start-up rule.
    :param newton_tolerance: Newton convergence tolerance on leg lengths, m.
    :param newton_max_iterations: Newton iteration limit.
    """

    def __init__(self, mechanism, *, method: str = AUTO,
                 delta_floor: float = 1e-3, delta_margin: float = 2.0,
                 max_actuator_speed=1.0, track_timeout: float = 0.5, max_motion=None,
                 acquisition_margin: float = 0.01, initial_pose=None,
                 newton_tolerance: float = 1e-10, newton_max_iterations: int = 20):
        for name, value in (('delta_floor', delta_floor), ('delta_margin', delta_margin),
                            ('acquisition_margin', acquisition_margin)):
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f'{name}: {value!r} is not a finite value >= 0')
        if not track_timeout > 0.0:
            raise ValueError(f'track_timeout: {track_timeout!r} is not a time > 0')
        self.mechanism = mechanism
        self.geometry = geometry = mechanism.geometry
        self.backend = mechanism.fk_backend(method=method, newton_tolerance=newton_tolerance,
                                            newton_max_iterations=newton_max_iterations)
        self.method = self.backend.method
        self._points = self.backend.platform_points
        self.delta_floor, self.delta_margin = float(delta_floor), float(delta_margin)
        self.acquisition_margin = float(acquisition_margin)
        self.track_timeout = float(track_timeout)
        count = len(geometry.leg_names)
        self.max_actuator_speed = _per_actuator('max_actuator_speed', max_actuator_speed,
                                                count)
        self._length = geometry.characteristic_length
        #: Largest first-order motion (m) followed from one accepted pose to the next.
        self.max_motion = 0.5 * self._length if max_motion is None else float(max_motion)
        self._home_R = quaternion_to_matrix(geometry.home_quaternion)
        self.reset(*(initial_pose if initial_pose is not None else (None, None)))

    # -- state ------------------------------------------------------------------------

    def reset(self, position=None, quaternion=None, branch=None, lengths=None) -> None:
        """
        Forget the tracked pose; with a pose, continue from it, otherwise re-acquire.

        :param branch: the backend's assembly-mode data of that pose (None: the default).
        :param lengths: the actuator positions measured at that pose (default: those of
            the pose, by inverse kinematics).
        :raises stewart_ros.core.pose.PoseError: for an invalid pose.
        """
        # The pose is kept in plain floats: position (3), quaternion (4), rotation rows (9).
        self._pose = self._R_list = self._lengths = None
        if position is not None:
            p, q = validate_pose(position, quaternion)
            self._set_pose(p.tolist(), q.tolist(), quaternion_to_matrix(q).reshape(9).tolist())
            self._lengths = (list(map(float, lengths)) if lengths is not None
                             else self.backend.actuators_at(self._pose[:3], self._R_list))
        self._branch = branch
        # The accepted pose before the last, and the time between the two (for AMBIGUOUS).
        self._before, self._elapsed = None, math.inf
        self._rate = None               # twist (v, w) of the last two accepted poses
        self._rate_change = None        # its rate of change over the last three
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

    def update(self, lengths, dt: float, *, every_mode: bool = False) -> TrackResult:
        """
        Process one measurement of the actuator positions.

        :param lengths: leg lengths (slider positions for a 3-PRS), m, in leg order.
        :param dt: time since the previous measurement, s (> 0).
        :param every_mode: compute every real mode this cycle (where the backend can) and
            select among them, instead of certifying Newton's answer.
        """
        try:
            L = self.backend.check(lengths)
            if not (math.isfinite(dt) and dt > 0.0):
                raise FKInputError(f'dt = {dt!r} s is not a positive time step')
        except (FKInputError, TypeError, ValueError) as err:
            return TrackResult(TrackStatus.INVALID_INPUT, None, None, self.method,
                               reason=str(err))
        if self._pose is None:
            return self._acquire(L)
        T = self._since + dt
        if T > self.track_timeout:
            return self._reacquire(L, f'nothing accepted for {T:.4g} s, more than the track '
                                   f'timeout of {self.track_timeout:.4g} s: the actuators may '
                                   'have moved anywhere meanwhile')
        L0, x0, R0 = self._lengths, self._pose, self._R_list
        floor = self.delta_floor
        jump = [k for k, (a, b, v) in enumerate(zip(L0, L, self.max_actuator_speed))
                if abs(b - a) > v * T + floor]
        motion = self.backend.first_order(L0, L, x0[:3], x0[3:])
        delta = floor + self.delta_margin * motion
        if jump:
            # Refused whatever the pose: the actuator cannot have moved that far.
            k = jump[0]
            return self._refuse_jump(L, dt, delta, motion, (
                f'{self.geometry.leg_names[k]} moved {abs(L[k] - L0[k]):.4g} m in {T:.4g} s, '
                f'more than its speed limit of {self.max_actuator_speed[k]:.4g} m/s allows: a '
                'jump of the measurement'))
        if not motion <= self.max_motion:
            return self._reacquire(L, f'the measured actuator motion moves the pose by about '
                                   f'{motion:.4g} m since the last accepted pose, more than '
                                   f'{self.max_motion:.4g} m that a first-order bound can '
                                   'follow')
        if every_mode and self.backend.all_modes:
            return self._select_among_all(L, dt, delta)
        try:
            c, d = self._candidates(L, dt, delta)
        except NoCandidates as err:
            if self.backend.all_modes and self.backend.certifies:
                return self._select_among_all(L, dt, delta)
            status = TrackStatus.NO_SOLUTION_IN_DELTA if err.real else \
                TrackStatus.NO_REAL_SOLUTION
            return self._fail(status, delta, dt, err.reason)
        p, q, R = c.positions[0], c.quaternions[0], c.rotations[0]
        if not d <= delta:
            if self.backend.all_modes and self.backend.certifies:
                return self._select_among_all(L, dt, delta)
            return self._fail(TrackStatus.NO_SOLUTION_IN_DELTA, delta, dt,
                              f"Newton's solution is {d:.4g} m away, outside delta = "
                              f'{delta:.4g} m: not accepted', distance=d,
                              candidate_positions=np.array([p]),
                              candidate_quaternions=np.array([q]), iterations=c.iterations)
        bound = self.backend.certify(L, (x0[:3], x0[3:], R0), delta, (p, q, R))
        if bound is None and self.backend.all_modes and self.backend.certifies:
            return self._select_among_all(L, dt, delta)
        self._accept(p, q, R, dt, d, c.branches[0], L)
        pose = np.array((tuple(p) + tuple(q),))         # one array, the fields are views
        return TrackResult(TrackStatus.OK, pose[0, :3], pose[0, 3:], self.method,
                           delta=delta, distance=d,
                           next_distance=math.inf if bound is None else bound,
                           next_distance_kind=NEXT_UNKNOWN if bound is None else NEXT_BOUND,
                           chosen=0, candidate_positions=pose[:, :3],
                           candidate_quaternions=pose[:, 3:], certified=bound is not None,
                           residual=float(c.residuals[0]), iterations=c.iterations)

    def _select_among_all(self, L, dt, delta) -> TrackResult:
        """Every real mode, and the delta rule applied to all of them."""
        try:
            c = self.backend.every_mode(L)
        except NoCandidates as err:
            status = TrackStatus.NO_SOLUTION_IN_DELTA if err.real else \
                TrackStatus.NO_REAL_SOLUTION
            return self._fail(status, delta, dt, err.reason)
        p0, R0, length = self._pose, self._R_list, self._length
        d = [pose_distance_rows(p0, R0, p, R, length) for p, R in zip(c.positions, c.rotations)]
        inside = [k for k, x in enumerate(d) if x <= delta]
        positions = np.array(c.positions)
        quaternions = np.array(c.quaternions)
        common = {'candidate_positions': positions, 'candidate_quaternions': quaternions,
                  'every_mode': True, 'next_distance_kind': NEXT_EXACT}
        if not inside:
            best = d.index(min(d))
            return self._fail(TrackStatus.NO_SOLUTION_IN_DELTA, delta, dt,
                              f'nearest solution is {d[best]:.4g} m away, outside delta = '
                              f'{delta:.4g} m: not accepted', distance=d[best],
                              next_distance=_second(d, best), **common)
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
                     c.branches[best], L)
        return TrackResult(status, positions[best].copy(), quaternions[best].copy(),
                           self.method, delta=delta, distance=d[best],
                           next_distance=_second(d, best), chosen=best,
                           residual=float(c.residuals[best]), iterations=c.iterations,
                           reason=reason, **common)

    def _candidates(self, L, dt, delta):
        """
        Newton's answer from the predicted pose, else from the previous one.

        :returns: ``(candidates, distance of the answer from the previous pose)``.
        """
        x, y, z, qx, qy, qz, qw = self._pose
        pose, R0, length = self._pose, self._R_list, self._length
        if self._rate is not None:
            T = self._since + dt
            vx, vy, vz, wx, wy, wz = self._rate
            if self._rate_change is not None:
                # The rate is the mean over the last interval, the velocity at its midpoint:
                # displacement (v + a h) T + a T^2 / 2 = v T + a T (h + T / 2).
                ax, ay, az, bx, by, bz = self._rate_change
                k = 0.5 * (self._elapsed + T)
                vx, vy, vz = vx + ax * k, vy + ay * k, vz + az * k
                wx, wy, wz = wx + bx * k, wy + by * k, wz + bz * k
            # A prediction beyond delta (the motion stopped or reversed) is no better a seed.
            reach = (math.sqrt(vx * vx + vy * vy + vz * vz)
                     + math.sqrt(wx * wx + wy * wy + wz * wz) * length) * T
            if reach <= delta:
                try:
                    c = self.backend.cycle(
                        L, (x + vx * T, y + vy * T, z + vz * T),
                        rotate_by_vector(wx * T, wy * T, wz * T, qx, qy, qz, qw), self._branch)
                except NoCandidates:
                    c = None
                if c is not None:
                    d = pose_distance_rows(pose, R0, c.positions[0], c.rotations[0], length)
                    if d <= delta:
                        return c, d
        c = self.backend.cycle(L, (x, y, z), (qx, qy, qz, qw), self._branch)
        return c, pose_distance_rows(pose, R0, c.positions[0], c.rotations[0], length)

    def _set_pose(self, p, q, R) -> None:
        """Keep the pose from its position (3), quaternion (4) and rotation rows (9)."""
        self._pose = tuple(p) + tuple(q)
        self._R_list = tuple(R)

    def _joint_positions(self, pose, R) -> np.ndarray:
        """Platform joints of a pose (7 floats, rotation rows) in the base frame, (n, 3)."""
        return np.array(pose[:3]) + self._points @ np.reshape(R, (3, 3)).T

    def _accept(self, p, q, R, dt, distance, branch, L) -> None:
        elapsed = self._since + dt
        previous, previous_R = self._pose, self._R_list
        self._set_pose(p, q, R)
        self._lengths = L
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

    def _refuse_jump(self, L, dt, delta, motion, reason) -> TrackResult:
        """Refuse a measurement the actuators cannot have reached; report its solutions."""
        x, y, z, qx, qy, qz, qw = self._pose
        extra = {}
        try:
            if self.backend.all_modes:
                c = self.backend.every_mode(L)
                extra = {'every_mode': True, 'next_distance_kind': NEXT_EXACT}
            else:
                c = self.backend.cycle(L, (x, y, z), (qx, qy, qz, qw), self._branch)
        except NoCandidates as err:
            if not err.real:
                return self._fail(TrackStatus.NO_REAL_SOLUTION, delta, dt, err.reason)
            return self._fail(TrackStatus.NO_SOLUTION_IN_DELTA, delta, dt,
                              f'{reason}; not accepted', distance=motion)
        d = [pose_distance_rows(self._pose, self._R_list, p, R, self._length)
             for p, R in zip(c.positions, c.rotations)]
        best = d.index(min(d))
        return self._fail(TrackStatus.NO_SOLUTION_IN_DELTA, delta, dt,
                          f'{reason}; its nearest solution is {d[best]:.4g} m away: not '
                          'accepted', distance=d[best], next_distance=_second(d, best),
                          candidate_positions=np.array(c.positions),
                          candidate_quaternions=np.array(c.quaternions), **extra)

    def _reacquire(self, L, why: str) -> TrackResult:
        """Forget the pose and acquire by the start-up rule, saying why."""
        self.reset()
        result = self._acquire(L)
        return replace(result, reason=f'{why}; re-acquired by the start-up rule: '
                       f'{result.reason}')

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
        common = {'candidate_positions': positions, 'candidate_quaternions': quats,
                  'every_mode': c.every_mode,
                  'next_distance_kind': NEXT_EXACT if c.every_mode else NEXT_UNKNOWN}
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
        self.reset(positions[best], quats[best], c.branches[best], lengths=L)
        return TrackResult(TrackStatus.OK, positions[best].copy(), quats[best].copy(),
                           self.method, chosen=best, residual=float(res[best]),
                           acquired=True, reason=f'acquired by the start-up rule from '
                           f'{source} ({idx.size} admissible)', **common)
