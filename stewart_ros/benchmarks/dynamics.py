# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse-dynamics benchmarks: one sample and whole trajectories, both models.

Baselines measured in the same run: the numerically differentiated Lagrangian and the
canonical form assembled the obvious way (M, C, G, then a solve) for the massive-leg
model, plain per-sample numpy for the energy-balance model, and a per-sample loop for the
vectorised trajectory path.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.configs import config_path
from stewart_ros.core.hexapod.dynamics.energy_balance import EnergyBalanceDynamics
from stewart_ros.core.hexapod.dynamics.lagrange import LagrangeDynamics
from stewart_ros.core.hexapod.dynamics.reference import LagrangianReference
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from stewart_ros.core.trajectory import make_trajectory

#: Per-sample target of the massive-leg model, us.
TARGET_US = 100.0


def _samples(geometry, n, seed=2):
    rng = np.random.default_rng(seed)
    p = geometry.home_position + rng.normal(0.0, 0.01, (n, 3))
    q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (n, 3))).as_quat()
    xi = rng.normal(0.0, 0.2, (n, 6))
    xid = rng.normal(0.0, 2.0, (n, 6))
    wr = rng.normal(0.0, 5.0, (n, 6))
    return make_trajectory(p, q, xi, xid, wr)


def naive_energy_balance(geometry, mass, p, q, xi, xid, wrench):
    """Baseline: the power balance written the obvious way for one sample (numpy, scipy)."""
    R = Rotation.from_quat(q).as_matrix()
    arms = geometry.platform_joints @ R.T
    s = p + arms - geometry.base_joints
    n = s / np.linalg.norm(s, axis=1)[:, None]
    jt = np.vstack((n.T, np.cross(arms, n).T))
    w, alpha = xi[3:], xid[3:]
    r_c = R @ mass.platform_com
    a_c = xid[:3] + np.cross(alpha, r_c) + np.cross(w, np.cross(w, r_c))
    force = mass.platform_mass * (a_c - mass.gravity)
    inertia = R @ mass.platform_inertia @ R.T
    moment = np.cross(r_c, force) + inertia @ alpha + np.cross(w, inertia @ w)
    r_n = R @ mass.tool_point
    tau = np.r_[force - wrench[:3], moment - np.cross(r_n, wrench[:3]) - wrench[3:]]
    return np.linalg.solve(jt, tau)


def canonical_form_forces(model, p, R, xi, xid, wrench):
    """Baseline: assemble M, C, G and Q_ext, then solve J^T f = M xidot + C xi + G - Q."""
    t = model.terms(p, R, xi, wrench)
    return np.linalg.solve(t.jacobian.T, t.mass_matrix @ xid + t.coriolis_matrix @ xi
                           + t.gravity_terms - t.external)


def run(quick: bool = False) -> list:
    """Benchmark both models on the shipped laboratory hexapod; returns rows."""
    path = config_path('hexapod.yaml')
    geometry = geometry_from_file(path)
    mass = mass_properties_from_parameters(load_params_file(path), geometry)
    lagrange = LagrangeDynamics(geometry, mass)
    energy = EnergyBalanceDynamics(geometry, mass)
    one = _samples(geometry, 1)
    p, R, xi, xid, wr = (one.positions[0], one.rotations[0], one.twists[0],
                         one.accelerations[0], one.wrenches[0])
    q = Rotation.from_matrix(R).as_quat()
    repeat = 3 if quick else 7
    us = 1e6
    t_lag = time_per_call(lambda: lagrange.forces(p, R, xi, xid, wr), repeat=repeat) * us
    reference = LagrangianReference(geometry, mass)
    t_ref = time_per_call(lambda: reference.forces(p, R, xi, xid, wr), repeat=3,
                          min_time=0.02) * us
    t_canon = time_per_call(lambda: canonical_form_forces(lagrange, p, R, xi, xid, wr),
                            repeat=repeat) * us
    t_eb = time_per_call(lambda: energy.forces(p, R, xi, xid, wr), repeat=repeat) * us
    t_eb_naive = time_per_call(
        lambda: naive_energy_balance(geometry, mass, p, q, xi, xid, wr), repeat=repeat) * us
    rows = [
        Row('lagrange one sample', t_lag, 'us', TARGET_US, 'numerical Lagrangian', t_ref),
        Row('lagrange one sample (vs canonical form)', t_lag, 'us', TARGET_US,
            'M, C, G assembled', t_canon),
        Row('energy_balance one sample', t_eb, 'us', None, 'per-sample numpy', t_eb_naive),
    ]
    n = 20_000 if quick else 200_000
    traj = _samples(geometry, n)
    loop_n = 1000
    for name, model in (('lagrange', lagrange), ('energy_balance', energy)):
        rate = n / time_per_call(lambda: model.trajectory_forces(traj), repeat=3)

        def loop():
            for k in range(loop_n):
                model.forces(traj.positions[k], traj.rotations[k], traj.twists[k],
                             traj.accelerations[k], traj.wrenches[k])

        loop_rate = loop_n / time_per_call(loop, repeat=3)
        rows.append(Row(f'{name} trajectory', rate, 'samples/s', None, 'per-sample loop',
                        loop_rate, lower_is_better=False))
    return rows
