# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Forward simulation driven by the inverse-dynamics forces follows the desired motion.

The leg forces of the desired trajectory are applied open loop to the forward dynamics
``xidot = M^{-1} (J^T f + Q_ext - C xi - G)``, integrated with ``solve_ivp`` from the
desired initial state. The open-loop system is unstable, so the check is per short window:
the drift over each window must stay at the integrator's tolerance level.
"""

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod.dynamics.lagrange import LagrangeDynamics
from stewart_ros.core.trajectory import make_trajectory
from support.dynamics_cases import CASES, SmoothMotion

WINDOW = 0.2        # s
STARTS = (0.1, 0.6)


def _wrench(case, t):
    force = 0.2 * case.mass.platform_mass * 9.81
    return np.array([force * np.sin(2 * t), -0.5 * force, 0.3 * force * np.cos(t),
                     0.02 * force, 0.01 * force * np.sin(t), -0.03 * force])


@pytest.mark.parametrize('make_case', CASES, ids=[c.__name__ for c in CASES])
def test_open_loop_simulation_tracks_the_desired_trajectory(make_case):
    """Drift per window at the integrator's tolerance, and zero acceleration residual."""
    case = make_case()
    model = LagrangeDynamics(case.geometry, case.mass)
    motion = SmoothMotion(case)

    def desired(t):
        p, q, xi, xid = motion.sample(t)
        return p[0], Rotation.from_quat(q[0]).as_matrix(), xi[0], xid[0]

    def rhs(t, y):
        p, q, xi = y[:3], y[3:7], y[7:]
        R = Rotation.from_quat(q).as_matrix()
        pd, Rd, xid_, xidd = desired(t)
        wrench = _wrench(case, t)
        f = model.forces(pd, Rd, xid_, xidd, wrench).forces
        acc = model.forward_acceleration(p, R, xi, f, wrench)
        w, u, s = xi[3:], q[:3], q[3]
        qdot = np.r_[0.5 * (s * w + np.cross(w, u)), -0.5 * w @ u]
        return np.r_[xi[:3], qdot, acc]

    for t0 in STARTS:
        p0, q0, xi0, xid0 = motion.sample(t0)
        # Acceleration residual at the desired state: forward(inverse(x)) = x.
        f0 = model.forces(p0[0], Rotation.from_quat(q0[0]).as_matrix(), xi0[0], xid0[0],
                          _wrench(case, t0)).forces
        acc0 = model.forward_acceleration(p0[0], Rotation.from_quat(q0[0]).as_matrix(),
                                          xi0[0], f0, _wrench(case, t0))
        np.testing.assert_allclose(acc0, xid0[0], rtol=1e-9, atol=1e-9 * np.abs(xid0).max())
        sol = solve_ivp(rhs, (t0, t0 + WINDOW), np.r_[p0[0], q0[0], xi0[0]], method='DOP853',
                        rtol=1e-10, atol=1e-12, dense_output=False,
                        t_eval=np.linspace(t0, t0 + WINDOW, 11))
        assert sol.success, sol.message
        p_d, q_d, _, _ = motion.sample(sol.t)
        drift = np.linalg.norm(sol.y[:3].T - p_d, axis=1).max()
        angle = (Rotation.from_quat(sol.y[3:7].T) * Rotation.from_quat(q_d).inv()).magnitude()
        # Metres and radians over 0.2 s, against motion amplitudes of cm and 0.1 rad.
        assert drift < 1e-7 * case.amplitude + 1e-9, (t0, drift)
        assert angle.max() < 1e-7 * case.angle + 1e-9, (t0, angle.max())


def test_without_feedforward_the_platform_falls():
    """Sanity of the simulation itself: with static forces of the start only, it drifts."""
    case = CASES[2]()
    model = LagrangeDynamics(case.geometry, case.mass)
    motion = SmoothMotion(case)
    p0, q0, xi0, xid0 = motion.sample(0.1)
    R0 = Rotation.from_quat(q0[0]).as_matrix()
    f_static = model.forces(p0[0], R0).forces

    def rhs(t, y):
        R = Rotation.from_quat(y[3:7]).as_matrix()
        acc = model.forward_acceleration(y[:3], R, y[7:], f_static)
        w, u, s = y[10:], y[3:6], y[6]
        return np.r_[y[7:10], 0.5 * (s * w + np.cross(w, u)), -0.5 * w @ u, acc]

    sol = solve_ivp(rhs, (0.1, 0.3), np.r_[p0[0], q0[0], xi0[0]], rtol=1e-9, atol=1e-12)
    p_d = motion.sample(sol.t[-1:])[0][0]
    assert np.linalg.norm(sol.y[:3, -1] - p_d) > 1e-4
    traj = make_trajectory(p0, q0)
    assert np.all(np.isfinite(model.trajectory_forces(traj).forces))
