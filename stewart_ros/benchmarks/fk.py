# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forward-kinematics benchmarks, each next to a baseline measured in the same run.

* All-modes closed form (6-3, the paper's example, eight modes) against two baselines: the
  floor below (target: at most 4 times it) and scipy.optimize.fsolve from as many random
  starts as it takes to reach every one of the eight modes (target: 60 times slower at
  least); the number of starts is in the row's name.
* Tracked Newton update: one cycle of the tracker on the demo motion sampled at 1 kHz
  (6-6 hexapod; Newton from the pose predicted by the last two), against fsolve from the
  previous pose; and the bare Newton solve from the previous pose (no prediction).
* One tracker cycle with the closed form on the same motion, and a reference figure of the
  machine (six leg lengths in pure Python), so figures from different machines compare.
* The floor of the closed form: the eigenvalues of the 16x16 companion matrix alone (one
  LAPACK call, which every all-modes solve makes). The closed-form tracker cycle's target is
  1.5 times it.
"""

import math
import time

import numpy as np
from scipy.linalg import lapack
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.configs import config_path
from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK
from stewart_ros.core.hexapod.fk.newton import NewtonFK
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.mechanism import StewartMechanism
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.core.tracking import FKTracker
from stewart_ros.sim.motion import demo_motion


def _config(name):
    return geometry_from_file(config_path(name))


def fsolve_fk(geometry, lengths, position, rotvec):
    """Baseline: fsolve on the six length equations in (p, rotation vector), scipy rotations."""
    def residual(x):
        R = Rotation.from_rotvec(x[3:]).as_matrix()
        return np.linalg.norm(x[:3] + geometry.platform_joints @ R.T - geometry.base_joints,
                              axis=1) - lengths
    return fsolve(residual, np.r_[position, rotvec], xtol=1e-12, full_output=True)


def fsolve_starts_for_all_modes(geometry, lengths, solved, rng, *, limit: int = 2000,
                                tolerance: float = 1e-6) -> list:
    """
    Random fsolve starts, drawn until fsolve has reached every mode of ``solved``.

    Positions uniform in the box of the base joints widened by the longest leg, orientations
    uniform on SO(3): every assembly mode, above or below the base, has a basin there.

    :param solved: the closed-form result whose modes must all be reached.
    :param limit: the most starts drawn (then some modes were not reached).
    :param tolerance: largest platform-joint distance (m) of a reached mode.
    :returns: the starts ``(position, rotation vector)`` up to the one reaching the last mode.
    """
    b = geometry.base_joints
    reach = float(np.max(lengths))
    low, high = b.min(axis=0) - reach, b.max(axis=0) + reach
    targets = [p + geometry.platform_joints @ R.T
               for p, R in zip(solved.positions, solved.rotations)]
    missing, starts = set(range(len(targets))), []
    while missing and len(starts) < limit:
        start = (rng.uniform(low, high), Rotation.random(random_state=rng).as_rotvec())
        starts.append(start)
        x, info, ier, _ = fsolve_fk(geometry, lengths, *start)
        if ier != 1:
            continue
        points = x[:3] + geometry.platform_joints @ Rotation.from_rotvec(x[3:]).as_matrix().T
        missing -= {k for k in missing if np.abs(points - targets[k]).max() < tolerance}
    return starts


def run(quick: bool = False) -> list:
    """Run the FK benchmarks; returns rows (µs per call, lower is better)."""
    repeat = 3 if quick else 7
    min_time = 0.02 if quick else 0.1
    rows = []
    rng = np.random.default_rng(7)

    geng = _config('geng1992_example.yaml')
    cf = ClosedFormFK(geng)
    L63 = ik.leg_lengths(geng, geng.home_position, np.eye(3))
    L63_list = L63.tolist()
    solved = cf.solve(L63)
    poly = solved.polynomial
    companion = np.zeros((16, 16))
    companion[0] = -poly[15::-1] / poly[16]
    companion.reshape(-1)[16::17] = 1.0
    # The floor and the solve alternate, so that both see the same load.
    t_floor, t_cf = math.inf, math.inf
    for _ in range(repeat):
        t_floor = min(t_floor, time_per_call(
            lambda: lapack.dgeev(companion, compute_vl=0, compute_vr=0), repeat=1,
            min_time=min_time))
        t_cf = min(t_cf, time_per_call(lambda: cf.solve_checked(L63_list), repeat=1,
                                       min_time=min_time))
    starts = fsolve_starts_for_all_modes(geng, L63, solved, rng)
    t_fs = time_per_call(lambda: [fsolve_fk(geng, L63, p, w) for p, w in starts],
                         repeat=repeat, min_time=min_time)
    found = solved.num_modes
    rows.append(Row(f'FK closed form, all {found} modes (6-3), target 4x the floor',
                    t_cf * 1e6, 'us', 4.0 * t_floor * 1e6, 'dgeev floor', t_floor * 1e6))
    rows.append(Row(f'FK closed form, all {found} modes (6-3), target 1/60 of fsolve',
                    t_cf * 1e6, 'us', t_fs / 60.0 * 1e6,
                    f'fsolve x{len(starts)} starts (all {found} modes)', t_fs * 1e6))
    rows.append(Row('FK closed form floor: dgeev of the 16x16 companion', t_floor * 1e6, 'us'))

    hexapod = _config('hexapod.yaml')
    newton = NewtonFK(hexapod)
    p = hexapod.home_position + [0.01, -0.005, 0.02]
    q = Rotation.from_rotvec([0.02, -0.01, 0.05]).as_quat()
    L66 = ik.leg_lengths(hexapod, p, quaternion_to_matrix(q)).tolist()
    # Previous pose: one 1 kHz cycle earlier at 0.1 m/s and 0.2 rad/s.
    p_prev = p - [1e-4, 0.0, 0.0]
    q_prev = (Rotation.from_rotvec([0.0, 0.0, -2e-4]) * Rotation.from_quat(q)).as_quat()
    p_prev_l, q_prev_l = p_prev.tolist(), q_prev.tolist()
    t_nt = time_per_call(lambda: newton.solve(L66, p_prev_l, q_prev_l, tolerance=1e-10),
                         repeat=repeat, min_time=min_time)
    w_prev = Rotation.from_quat(q_prev).as_rotvec()
    L66a = np.array(L66)
    t_fp = time_per_call(lambda: fsolve_fk(hexapod, L66a, p_prev, w_prev), repeat=repeat,
                         min_time=min_time)
    its = newton.solve(L66, p_prev_l, q_prev_l, tolerance=1e-10).iterations
    per_solve, steps, factorizations = _newton_replay(hexapod, repeat)
    rows.append(Row(f'FK Newton tracked update (1 kHz, {steps:.2f} steps, {factorizations:.2f}'
                    ' factorisations, 6-6)', per_solve * 1e6, 'us', 30.0,
                    'fsolve from previous', t_fp * 1e6))
    rows.append(Row(f'FK Newton solve from the previous pose ({its} iterations, 6-6)',
                    t_nt * 1e6, 'us'))
    rows.append(Row('FK tracker cycle (Newton, 6-6 at 1 kHz)',
                    _tracker_per_update(hexapod, repeat) * 1e6, 'us'))
    rows.append(Row('FK tracker cycle (closed form, 6-3 at 1 kHz), target 1.5x the floor',
                    _tracker_per_update(geng, repeat) * 1e6, 'us', 1.5 * t_floor * 1e6,
                    'dgeev floor', t_floor * 1e6))

    fast = ik.FastIK(hexapod)
    x, y, z = p.tolist()
    qx, qy, qz, qw = q.tolist()
    rows.append(Row('machine reference: six leg lengths, pure Python', time_per_call(
        lambda: fast.lengths(x, y, z, qx, qy, qz, qw), repeat=repeat,
        min_time=min_time) * 1e6, 'us'))
    rows.append(_random_geometry_row(rng, repeat, min_time, t_floor))
    return rows


def _stream(geometry, count: int):
    """Sample the demo motion at 1 kHz: ``count + 1`` samples and their leg lengths."""
    motion = demo_motion(geometry.home_position)
    samples = [motion.sample(k * 1e-3) for k in range(count + 1)]
    lengths = [ik.leg_lengths(geometry, s.position, quaternion_to_matrix(s.quaternion))
               .tolist() for s in samples]
    return samples, lengths


def _tracker_per_update(geometry, repeat: int, count: int = 400) -> float:
    """
    Time (s) per cycle of the tracker on the demo motion sampled at 1 kHz.

    The best of ``repeat`` passes over the same ``count`` measurements, each pass starting
    from the first pose (so every pass does the same work).
    """
    samples, lengths = _stream(geometry, count)
    tracker = FKTracker(StewartMechanism(geometry))
    best = float('inf')
    for _ in range(repeat):
        tracker.reset(samples[0].position, samples[0].quaternion)
        t0 = time.perf_counter()
        results = [tracker.update(L, 1e-3) for L in lengths[1:]]
        best = min(best, (time.perf_counter() - t0) / count)
        if any(not r.accepted for r in results):
            raise RuntimeError('tracker lost the demo motion')
    return best


def _newton_replay(geometry, repeat: int, count: int = 400):
    """
    Newton's share of tracking: the tracker's own solves, replayed in order.

    The tracker runs the demo motion at 1 kHz once while its solver's calls (lengths,
    predicted seed, options) are recorded; a fresh solver then repeats them in the same
    order, so that the chord steps meet the Jacobians they met in tracking.

    :returns: ``(seconds per solve, mean steps, mean factorisations)``.
    """
    samples, lengths = _stream(geometry, count)
    tracker = FKTracker(StewartMechanism(geometry),
                        initial_pose=(samples[0].position, samples[0].quaternion))
    solver = tracker.backend._newton
    calls = []
    solve = solver.solve

    def recording(*args, **kwargs):
        calls.append((args, kwargs))
        return solve(*args, **kwargs)
    solver.solve = recording
    for L in lengths[1:]:
        if not tracker.update(L, 1e-3).accepted:
            raise RuntimeError('tracker lost the demo motion')
    best = float('inf')
    for _ in range(repeat):
        fresh = NewtonFK(geometry)
        t0 = time.perf_counter()
        results = [fresh.solve(*args, **kwargs) for args, kwargs in calls]
        best = min(best, (time.perf_counter() - t0) / len(calls))
    steady = results[2:]
    return (best, sum(r.iterations for r in steady) / len(steady),
            sum(r.factorizations for r in steady) / len(steady))


def _random_geometry_row(rng, repeat, min_time, floor) -> Row:
    """Time the closed form on a random non-symmetric, non-coplanar 6-3 design."""
    angles = np.sort(rng.uniform(0.0, 2 * np.pi, 6))
    b = np.c_[0.5 * np.cos(angles), 0.5 * np.sin(angles), rng.uniform(-0.05, 0.05, 6)]
    pa = np.sort(rng.uniform(0.0, 2 * np.pi, 3))
    a = np.repeat(np.c_[0.3 * np.cos(pa), 0.3 * np.sin(pa), np.zeros(3)], 2, axis=0)
    home = np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 1.0])
    lengths = np.linalg.norm(home[:3] + a - b, axis=1)
    geometry = make_stewart_geometry(base_joints=b.ravel(), platform_joints=a.ravel(),
                                     leg_min_length=lengths - 0.3,
                                     leg_max_length=lengths + 0.3, home_pose=home)
    cf = ClosedFormFK(geometry)
    n = cf.solve(lengths).num_modes
    return Row(f'FK closed form, random 6-3 design ({n} modes), target 4x the floor',
               time_per_call(lambda: cf.solve(lengths), repeat=repeat, min_time=min_time)
               * 1e6, 'us', 4.0 * floor * 1e6, 'dgeev floor', floor * 1e6)
