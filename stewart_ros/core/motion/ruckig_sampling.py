# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Vectorised evaluation of a Ruckig trajectory at many times.

A Ruckig trajectory (one section, no intermediate waypoints) is, in each degree of freedom,
an optional two-phase brake pre-trajectory followed by seven constant-jerk phases, then
constant acceleration (zero at a target state) for ever. ``Trajectory.at_time`` evaluates one
time per call (about a microsecond, plus the Python call); the pre-check of a move needs
every sample of the command stream, so :class:`SampledTrajectory` reads the phase tables
(``Trajectory.profiles``) once and evaluates the cubic pieces of all samples with numpy,
in the same way as ``at_time``: the phase is found by the upper bound of the time among the
phase start times, then ``p + t (v + t (a/2 + t j/6))``, ``v + t (a + t j/2)``, ``a + t j``.
The tests compare it with ``at_time`` on random trajectories, brake phases included.
"""

import numpy as np


class SampledTrajectory:
    """
    Phase table of a Ruckig trajectory, evaluated at many times at once.

    :param trajectory: a ``ruckig.Trajectory`` computed by ``Ruckig.calculate``.
    """

    def __init__(self, trajectory):
        self.duration = float(trajectory.duration)
        profiles = trajectory.profiles
        if len(profiles) != 1:
            raise ValueError('only trajectories of one section are supported, got '
                             f'{len(profiles)}')
        self._tables = [_table(profile) for profile in profiles[0]]
        self.dofs = len(self._tables)

    def sample(self, times) -> tuple:
        """
        Position, velocity and acceleration at N times.

        :param times: shape (N,), s from the start of the trajectory.
        :returns: ``(P, V, A)``, each of shape (N, dofs) (transposes of contiguous
            (dofs, N) arrays).
        """
        t = np.asarray(times, dtype=float).reshape(-1)
        out = [np.empty((self.dofs, t.size)) for _ in range(3)]
        for k, (starts, p, v, a, j) in enumerate(self._tables):
            i = np.searchsorted(starts, t, side='right') - 1
            np.maximum(i, 0, out=i)
            dt = t - starts[i]
            jj, aa = j[i], a[i]
            out[0][k] = p[i] + dt * (v[i] + dt * (aa / 2 + dt * jj / 6))
            out[1][k] = v[i] + dt * (aa + dt * jj / 2)
            out[2][k] = aa + dt * jj
        return tuple(x.T for x in out)


def _table(profile) -> tuple:
    """Start times and initial (p, v, a) and jerk of every phase of one DOF's profile."""
    starts, p, v, a, j = [], [], [], [], []
    brake = profile.brake
    offset = 0.0
    if brake.duration > 0.0:
        starts += [0.0, brake.t[0]]
        p += list(brake.p[:2])
        v += list(brake.v[:2])
        a += list(brake.a[:2])
        j += list(brake.j[:2])
        offset = brake.duration
    t_sum = np.cumsum(profile.t)
    phase_starts = np.r_[0.0, t_sum[:-1]]
    starts += (offset + phase_starts).tolist()
    p += list(profile.p[:7])
    v += list(profile.v[:7])
    a += list(profile.a[:7])
    j += list(profile.j)
    # After the profile: its final state, integrated at constant acceleration.
    starts.append(offset + float(t_sum[-1]))
    p.append(profile.p[7])
    v.append(profile.v[7])
    a.append(profile.a[7])
    j.append(0.0)
    return tuple(np.asarray(x, dtype=float) for x in (starts, p, v, a, j))


def sample_with_at_time(trajectory, times) -> tuple:
    """Evaluate with ``Trajectory.at_time`` per time (the reference), shapes as in ``sample``."""
    rows = [trajectory.at_time(float(t)) for t in np.asarray(times, dtype=float).reshape(-1)]
    return tuple(np.array([r[k] for r in rows]).reshape(len(rows), -1) for k in range(3))


def final_state(trajectory) -> tuple:
    """Position, velocity and acceleration at the end of a trajectory, as lists."""
    p, v, a = trajectory.at_time(trajectory.duration)[:3]
    return list(p), list(v), list(a)
