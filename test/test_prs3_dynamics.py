# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse dynamics of the 3-PRS mechanism against independent checks and the paper's claims.

Cross-checks: the Lagrange-multiplier model against the virtual-work projection of the
same bodies and against a reduced Lagrangian in ``(z, psi, theta)`` whose mass matrix is
read off the body-by-body kinetic energy and differentiated numerically; energy balances
(actuator work = change of total energy) with Gauss-Legendre quadrature.
"""

import math
from pathlib import Path

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.params import load_params_file
from stewart_ros.core.prs3 import (coordinates_from_motion, platform_motion,
                                   prs3_geometry_from_parameters)
from stewart_ros.core.prs3.dynamics import (FULL, FULL_VIRTUAL_WORK, inverse_dynamics,
                                            inverse_dynamics_from_motion,
                                            inverse_dynamics_trajectory, Prs3DynamicsError,
                                            SIMPLIFIED)
from stewart_ros.core.prs3.energy import mechanism_energy
from stewart_ros.core.prs3.motion import limb_jacobians
from stewart_ros.core.prs3.trajectories import helix, vertical_line

CONFIG = Path(__file__).resolve().parents[1] / 'config' / 'prs3_li_xu2005.yaml'
PARAMS = load_params_file(CONFIG)
WIDE = {'slider_min': [-1.0] * 3, 'slider_max': [1.0] * 3}


def geometry_at(alpha_deg, **changes):
    """Build the Table I geometry with rail angle ``alpha_deg`` and unlimited strokes."""
    return prs3_geometry_from_parameters({**PARAMS, **WIDE,
                                          'rail_angle': math.radians(alpha_deg), **changes})


def fast_trajectory(t):
    """Coordinates, rates and accelerations of a brisk 1-2 Hz motion about the home pose."""
    t = np.asarray(t, dtype=float)
    a = np.array([0.03, 0.2, 0.15])
    w = np.array([2.0 * math.pi, 3.0 * math.pi, 4.0 * math.pi])
    ph = np.array([0.3, 1.1, -0.4])
    s = np.sin(w * t[:, None] + ph)
    c = np.cos(w * t[:, None] + ph)
    x = np.array([0.46, 0.0, 0.0]) + a * s
    return x, a * w * c, -a * w * w * s


def gauss_legendre(t0, t1, panels, order=8):
    """Nodes and weights of composite Gauss-Legendre quadrature on [t0, t1]."""
    xg, wg = np.polynomial.legendre.leggauss(order)
    edges = np.linspace(t0, t1, panels + 1)
    half = 0.5 * np.diff(edges)
    mid = 0.5 * (edges[1:] + edges[:-1])
    return (mid[:, None] + half[:, None] * xg).ravel(), (half[:, None] * wg).ravel()


def random_states(rng, n):
    """Random coordinates, rates and accelerations within the workspace."""
    x = np.column_stack((rng.uniform(0.42, 0.5, n), rng.uniform(-0.3, 0.3, n),
                         rng.uniform(-0.3, 0.3, n)))
    return x, rng.normal(0.0, 1.0, (n, 3)) * [0.2, 1.0, 1.0], rng.normal(0.0, 10.0, (n, 3))


@pytest.mark.parametrize('alpha', [20.0, 30.0, 60.0, 90.0])
def test_multipliers_and_virtual_work_agree(alpha):
    g = geometry_at(alpha)
    x, xd, xdd = random_states(np.random.default_rng(10), 200)
    full = inverse_dynamics_trajectory(g, FULL, x, xd, xdd)
    vw = inverse_dynamics_trajectory(g, FULL_VIRTUAL_WORK, x, xd, xdd)
    assert np.all(full.valid)
    assert_allclose(full.forces, vw.forces, rtol=1e-9, atol=1e-9)


def kinetic(g, x, xd, model):
    """Kinetic energy of N samples (J)."""
    return mechanism_energy(g, platform_motion(g, x, xd), model)[0]


def potential(g, x, model):
    """Potential energy of N samples (J)."""
    return mechanism_energy(g, platform_motion(g, x, np.zeros_like(x)), model)[1]


def mass_matrix(g, x, model):
    """Reduced mass matrices (N, 3, 3) read off the kinetic energy (it is quadratic)."""
    n = x.shape[0]
    e = np.eye(3)
    M = np.empty((n, 3, 3))
    T1 = [kinetic(g, x, np.tile(e[j], (n, 1)), model) for j in range(3)]
    for j in range(3):
        M[:, j, j] = 2.0 * T1[j]
        for k in range(j + 1, 3):
            M[:, j, k] = M[:, k, j] = kinetic(g, x, np.tile(e[j] + e[k], (n, 1)),
                                              model) - T1[j] - T1[k]
    return M


@pytest.mark.parametrize('model', [FULL, SIMPLIFIED])
def test_reduced_lagrangian_with_numerical_mass_matrix_agrees(model):
    g = geometry_at(30.0)
    x, xd, xdd = random_states(np.random.default_rng(11), 20)
    h = 1e-5
    M = mass_matrix(g, x, model)
    dM = [(mass_matrix(g, x + h * e, model) - mass_matrix(g, x - h * e, model)) / (2 * h)
          for e in np.eye(3)]
    dV = np.column_stack([(potential(g, x + h * e, model) - potential(g, x - h * e, model))
                          / (2 * h) for e in np.eye(3)])
    M_dot = sum(dM[k] * xd[:, k, None, None] for k in range(3))
    dT = np.column_stack([0.5 * np.einsum('ni,nij,nj->n', xd, dM[k], xd) for k in range(3)])
    generalized = (np.einsum('nij,nj->ni', M, xdd) + np.einsum('nij,nj->ni', M_dot, xd)
                   - dT + dV)
    J_d = limb_jacobians(platform_motion(g, x), g)[0]
    expected = np.linalg.solve(np.transpose(J_d, (0, 2, 1)), generalized[:, :, None])[:, :, 0]
    forces = inverse_dynamics_trajectory(g, model, x, xd, xdd).forces
    assert_allclose(forces, expected, rtol=1e-6, atol=1e-6)


@pytest.mark.parametrize('model', [FULL, SIMPLIFIED])
@pytest.mark.parametrize('alpha', [30.0, 60.0])
def test_actuator_work_equals_energy_increase_on_a_fast_trajectory(model, alpha):
    g = geometry_at(alpha)
    t, w = gauss_legendre(0.0, 1.3, 200)
    result = inverse_dynamics_trajectory(g, model, *fast_trajectory(t))
    work = float(np.dot(w, result.power))
    ends = fast_trajectory(np.array([0.0, 1.3]))
    K, V = mechanism_energy(g, platform_motion(g, *ends), model)
    increase = float(K[1] + V[1] - K[0] - V[0])
    scale = float(np.dot(w, np.abs(result.power)))
    assert abs(work - increase) < 1e-11 * scale
    assert scale > 1.0          # a real test: joules flow in and out


@pytest.mark.parametrize('alpha', [30.0, 60.0, 90.0])
def test_vertical_line_work_equals_energy_increase(alpha):
    # Case 1: 5 mm/s down from z0 = 460 mm for 10 s. The paper's Table III deviation comes
    # from its trapezoid estimate (eq. 69); with exact quadrature it vanishes.
    g = geometry_at(alpha)
    t, w = gauss_legendre(0.0, 10.0, 20)
    result = inverse_dynamics_trajectory(g, FULL, *vertical_line(t, z0=0.46, speed=-0.005))
    ends = vertical_line(np.array([0.0, 10.0]), z0=0.46, speed=-0.005)
    K, V = mechanism_energy(g, platform_motion(g, *ends))
    assert_allclose(np.dot(w, result.power), K[1] + V[1] - K[0] - V[0], rtol=1e-12)


def test_forces_are_constant_and_equal_at_alpha_90_on_the_vertical_line():
    g = geometry_at(90.0)
    t = np.linspace(0.0, 10.0, 51)
    forces = inverse_dynamics_trajectory(g, FULL, *vertical_line(t, z0=0.46,
                                                                 speed=-0.005)).forces
    weight = (g.platform_mass / 3.0 + g.slider_mass + g.leg_mass) * 9.8
    assert_allclose(forces, weight, rtol=1e-12)       # 7.1867 N on every slider


def test_forces_vary_at_alpha_30_on_the_vertical_line():
    g = geometry_at(30.0)
    t = np.linspace(0.0, 10.0, 51)
    forces = inverse_dynamics_trajectory(g, FULL, *vertical_line(t, z0=0.46,
                                                                 speed=-0.005)).forces
    assert_allclose(forces, np.repeat(forces[:, :1], 3, axis=1), rtol=1e-12)   # symmetric
    assert np.ptp(forces[:, 0]) > 0.05


def paper_helix(g, t, eta=math.pi / 5.0):
    """Case 2: r = 5 mm, h = 10 mm per T = 10 s; one turn per pitch (eta T = 2 pi)."""
    return helix(g, t, z0=0.46, radius=0.005, pitch=0.01, period=10.0, eta=eta)


def test_helix_moves_the_platform_centre_on_the_printed_path():
    g = geometry_at(30.0)
    t = np.linspace(0.0, 10.0, 101)
    m = platform_motion(g, *paper_helix(g, t))
    eta = math.pi / 5.0
    assert_allclose(m.position, np.column_stack((0.005 * np.sin(eta * t), 0.005 * np.cos(
        eta * t), 0.46 + 0.001 * t)), atol=1e-15)
    # The tilt is constant: cos(sigma) = 1 - 2 r / b (the paper's theta_2).
    assert_allclose(m.R[:, 2, 2], 1.0 - 2.0 * 0.005 / 0.2, rtol=1e-13)


def test_stroke_smallest_and_force_largest_near_60_degrees_on_the_helix():
    t = np.linspace(0.0, 10.0, 401)
    alphas = np.arange(10.0, 91.0, 5.0)
    strokes, peaks = [], []
    for alpha in alphas:
        g = geometry_at(alpha)
        r = inverse_dynamics_trajectory(g, FULL, *paper_helix(g, t))
        d = r.motion.sliders
        strokes.append(np.max(d.max(axis=0) - d.min(axis=0)))
        peaks.append(np.max(np.abs(r.forces)))
    assert 55.0 <= alphas[int(np.argmin(strokes))] <= 70.0     # found: 65 degrees
    assert 55.0 <= alphas[int(np.argmax(peaks))] <= 70.0       # found: 65 degrees


def test_models_differ_negligibly_on_the_slow_helix_but_not_on_a_fast_motion():
    g = geometry_at(30.0)
    t = np.linspace(0.0, 10.0, 401)
    slow = paper_helix(g, t)
    full = inverse_dynamics_trajectory(g, FULL, *slow).forces
    static = inverse_dynamics_trajectory(g, FULL, slow[0], 0 * slow[1], 0 * slow[2]).forces
    simple = inverse_dynamics_trajectory(g, SIMPLIFIED, *slow).forces
    assert np.max(np.abs(full - static)) < 1e-3 * np.max(np.abs(full))   # inertia < 0.1 %
    assert np.max(np.abs(simple - full) / np.abs(full)) < 1e-3
    fast_t = np.linspace(0.0, 1.0, 401)
    fast = fast_trajectory(fast_t)
    full = inverse_dynamics_trajectory(g, FULL, *fast).forces
    simple = inverse_dynamics_trajectory(g, SIMPLIFIED, *fast).forces
    assert np.max(np.abs(simple - full)) > 0.02 * np.max(np.abs(full))


def test_models_agree_in_statics_and_without_leg_mass():
    g = geometry_at(30.0)
    x, xd, xdd = random_states(np.random.default_rng(12), 50)
    zero = np.zeros_like(x)
    assert_allclose(inverse_dynamics_trajectory(g, SIMPLIFIED, x, zero, zero).forces,
                    inverse_dynamics_trajectory(g, FULL, x, zero, zero).forces, rtol=1e-10)
    light = geometry_at(30.0, leg_mass=0.0)
    assert_allclose(inverse_dynamics_trajectory(light, SIMPLIFIED, x, xd, xdd).forces,
                    inverse_dynamics_trajectory(light, FULL, x, xd, xdd).forces, rtol=1e-10)


def test_joint_forces_balance_the_platform_at_rest():
    g = geometry_at(30.0)
    r = inverse_dynamics_trajectory(g, FULL, np.array([[0.45, 0.1, -0.2]]), np.zeros((1, 3)),
                                    np.zeros((1, 3)))
    F = r.joint_forces[0]
    assert_allclose(F.sum(axis=0), g.platform_mass * g.gravity, atol=1e-12)
    lever = r.motion.joints[0] - r.motion.position[0]
    assert_allclose(np.cross(lever, F).sum(axis=0), 0.0, atol=1e-12)


def test_single_sample_from_a_full_pose_twist_and_acceleration():
    g = geometry_at(30.0)
    x, xd, xdd = np.array([0.45, 0.1, -0.2]), np.array([0.02, 0.3, -0.4]), np.array(
        [0.5, -2.0, 1.0])
    m = platform_motion(g, x, xd, xdd)
    q = Rotation.from_matrix(m.R[0]).as_quat()
    back = coordinates_from_motion(m.position[0], q, np.r_[m.velocity[0], m.omega[0]],
                                   np.r_[m.acceleration[0], m.omega_dot[0]])
    assert_allclose(inverse_dynamics(g, FULL, *back), inverse_dynamics(g, FULL, x, xd, xdd),
                    rtol=1e-12)
    assert_allclose(inverse_dynamics_from_motion(g, SIMPLIFIED, m.position[0], q,
                                                 np.r_[m.velocity[0], m.omega[0]],
                                                 np.r_[m.acceleration[0], m.omega_dot[0]]),
                    inverse_dynamics(g, SIMPLIFIED, x, xd, xdd), rtol=1e-12)


def test_invalid_requests_raise():
    g = geometry_at(30.0)
    with pytest.raises(Prs3DynamicsError, match='model'):
        inverse_dynamics(g, 'newton', (0.46, 0.0, 0.0), (0, 0, 0), (0, 0, 0))
    with pytest.raises(Prs3DynamicsError, match='leg_1'):
        inverse_dynamics(g, FULL, (1.5, 0.0, 0.0), (0, 0, 0), (0, 0, 0))
