# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
3-PRS benchmarks: IK, tracked and all-modes FK, inverse dynamics, each beside a naive baseline.

The baselines are measured in the same run: scipy's ``fsolve`` for the constraint solution
of the inverse kinematics and for the forward kinematics (one start from the seed, or a grid
of starts for all modes), and per-sample calls for the vectorised trajectory dynamics.
"""

import math
from pathlib import Path

import numpy as np
from scipy.optimize import fsolve

from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.configs import config_path
from stewart_ros.core.prs3 import (forward_kinematics_all, forward_kinematics_newton, FULL,
                                   inverse_dynamics, inverse_dynamics_trajectory,
                                   prs3_geometry_from_file, SIMPLIFIED, slider_positions, solve_ik)
from stewart_ros.core.prs3.fk_all import pair_coefficients
from stewart_ros.core.prs3.orientation import euler_to_matrix

CONFIG = 'prs3_li_xu2005.yaml'


def _config_path() -> Path:
    source = Path(__file__).resolve().parents[2] / 'config' / CONFIG
    if source.exists():
        return source
    return config_path(CONFIG)


def naive_ik(geometry, z, psi, theta):
    """Baseline: solve the three plane constraints for (p_x, p_y, yaw) by fsolve, then eq. 30."""
    def planes(u):
        R = euler_to_matrix(u[2], psi, theta)
        joints = np.array([u[0], u[1], z]) + geometry.platform_points @ R.T
        return np.einsum('ij,ij->i', joints, geometry.normals)
    px, py, yaw = fsolve(planes, [0.0, 0.0, 0.0], xtol=1e-12)
    R = euler_to_matrix(yaw, psi, theta)
    L = np.array([px, py, z]) + geometry.platform_points @ R.T - geometry.rail_points
    ld = np.einsum('ij,ij->i', L, geometry.rail_directions)
    return ld - np.sqrt(ld * ld - np.einsum('ij,ij->i', L, L) + geometry.leg_length ** 2)


def naive_fk(geometry, sliders, seed):
    """Baseline: fsolve on ``d(x) - d = 0`` with the vectorised IK, from the seed."""
    return fsolve(lambda x: slider_positions(geometry, x)[0] - sliders, seed, xtol=1e-12)


def naive_all_modes(geometry, sliders, starts: int = 4):
    """Baseline: fsolve on the pair equations from a grid of ``starts^3`` leg angles."""
    E = pair_coefficients(geometry, sliders)
    pairs = ((0, 1), (1, 2), (2, 0))

    def f(phi):
        c, s = np.cos(phi), np.sin(phi)
        return [e[0] * c[i] * c[j] + e[1] * s[i] * s[j] + e[2] * c[i] + e[3] * s[i]
                + e[4] * c[j] + e[5] * s[j] + e[6] for (i, j), e in zip(pairs, E)]
    grid = np.linspace(-math.pi, math.pi, starts, endpoint=False)
    found = []
    for a in grid:
        for b in grid:
            for c in grid:
                phi, _, ok, _ = fsolve(f, [a, b, c], full_output=True)
                if ok == 1:
                    found.append(np.angle(np.exp(1j * phi)))
    return found


def _trajectory(n):
    t = np.linspace(0.0, 2.0, n)
    w = 2.0 * math.pi
    x = np.column_stack((0.46 + 0.02 * np.sin(w * t), 0.2 * np.sin(1.5 * w * t),
                         0.15 * np.cos(w * t)))
    xd = np.column_stack((0.02 * w * np.cos(w * t), 0.3 * w * np.cos(1.5 * w * t),
                          -0.15 * w * np.sin(w * t)))
    xdd = np.column_stack((-0.02 * w * w * np.sin(w * t),
                           -0.45 * w * w * np.sin(1.5 * w * t),
                           -0.15 * w * w * np.cos(w * t)))
    return x, xd, xdd


def run(quick: bool = False) -> list:
    """Benchmark the 3-PRS core on the Li & Xu (2005) design; returns rows."""
    g = prs3_geometry_from_file(_config_path())
    opts = {'repeat': 3, 'min_time': 0.02} if quick else {}
    x = (0.45, 0.1, -0.15)
    d = solve_ik(g, *x).sliders
    seed = (0.451, 0.11, -0.14)
    us = 1e6
    t_naive_ik = time_per_call(lambda: naive_ik(g, *x), **opts)
    t_naive_fk = time_per_call(lambda: naive_fk(g, d, seed), **opts)
    t_naive_all = time_per_call(lambda: naive_all_modes(g, d), repeat=3, min_time=0.0)
    rows = [
        Row('3-PRS IK one sample (solve_ik)', time_per_call(lambda: solve_ik(g, *x), **opts)
            * us, 'us', None, 'fsolve constraints + eq. 30', t_naive_ik * us),
        Row('3-PRS FK tracked Newton', time_per_call(
            lambda: forward_kinematics_newton(g, d, seed), **opts) * us, 'us', None,
            'fsolve from the seed', t_naive_fk * us),
        Row('3-PRS FK all modes (degree-16 eliminant)', time_per_call(
            lambda: forward_kinematics_all(g, d), **opts) * us, 'us', None,
            'fsolve from 64 starts', t_naive_all * us),
    ]
    n = 200 if quick else 2000
    traj = _trajectory(n)
    loop_n = 50 if quick else 200

    def loop(model):
        return [inverse_dynamics(g, model, traj[0][k], traj[1][k], traj[2][k])
                for k in range(loop_n)]
    for model in (FULL, SIMPLIFIED):
        t_batch = time_per_call(lambda m=model: inverse_dynamics_trajectory(g, m, *traj),
                                **opts) / n
        t_loop = time_per_call(lambda m=model: loop(m), repeat=3, min_time=0.0) / loop_n
        rows.append(Row(f'3-PRS inverse dynamics ({model}) per trajectory sample',
                        t_batch * us, 'us', None, 'per-sample calls', t_loop * us))
    return rows
