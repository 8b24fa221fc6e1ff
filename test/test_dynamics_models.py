# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The two dynamics models against physics computed independently of them.

Energy balance along smooth trajectories (energies from material points), the Newton-Euler
equations of the platform alone, a numerically differentiated Lagrangian, and the
agreement of the two models and of the per-sample and vectorised paths.
"""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.integrate import simpson
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.dynamics.energy_balance import EnergyBalanceDynamics, static_forces
from stewart_ros.core.hexapod.dynamics.lagrange import LagrangeDynamics
from stewart_ros.core.hexapod.dynamics.legs import solve_leg_forces
from stewart_ros.core.hexapod.dynamics.models import DYNAMICS_MODELS
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.dynamics.reference import LagrangianReference
from stewart_ros.core.trajectory import DynamicsError, make_trajectory
from support.dynamics_cases import CASES, energies, leg_rates, SmoothMotion, tool_velocity

IDS = [c.__name__ for c in CASES]


@pytest.fixture(params=CASES, ids=IDS)
def case(request):
    """Each mechanism of :mod:`dynamics_cases`."""
    return request.param()


def _trajectory(case, t, *, wrench_scale=0.0, seed=5):
    p, q, xi, xid = SmoothMotion(case).sample(t)
    rng = np.random.default_rng(seed)
    scale = case.mass.platform_mass * 9.81 * wrench_scale
    base = rng.normal(size=6) * np.r_[[scale] * 3, [scale * 0.1] * 3]
    wrenches = base * (1.0 + 0.3 * np.sin(3.0 * t))[:, None]
    return make_trajectory(p, q, xi, xid, wrenches)


def _random_states(case, rng, n):
    geo = case.geometry
    p = geo.home_position + rng.normal(0.0, 0.3 * case.amplitude, (n, 3))
    q = Rotation.from_rotvec(rng.normal(0.0, 0.5 * case.angle, (n, 3))).as_quat()
    speed = 2.0 * np.pi * case.frequency
    scale = np.r_[[case.amplitude] * 3, [case.angle] * 3]
    xi = rng.normal(size=(n, 6)) * scale * speed
    xid = rng.normal(size=(n, 6)) * scale * speed ** 2
    force = case.mass.platform_mass * 9.81
    wr = rng.normal(size=(n, 6)) * np.r_[[force] * 3, [0.1 * force] * 3]
    return make_trajectory(p, q, xi, xid, wr)


@pytest.mark.parametrize('wrench_scale', [0.0, 0.5])
@pytest.mark.parametrize('model_name', DYNAMICS_MODELS)
def test_actuator_work_equals_energy_change(case, wrench_scale, model_name):
    """
    Work of the leg forces + external work = change of kinetic + potential energy.

    The energy-balance model is checked on the mechanism with its legs made massless.
    """
    if model_name == 'energy_balance':
        case = dataclasses.replace(case, mass=case.mass.with_massless_legs())
    model = make_dynamics_model(model_name, case.geometry, case.mass)
    t = np.linspace(0.0, 1.0, 2001)
    traj = _trajectory(case, t, wrench_scale=wrench_scale)
    out = model.trajectory_forces(traj)
    motion = SmoothMotion(case)
    rates = leg_rates(case, motion, t)
    assert_allclose(out.rates, rates, rtol=1e-7, atol=1e-9 * case.amplitude)
    power = np.sum(out.forces * rates, axis=1)
    power += np.einsum('ni,ni->n', traj.wrenches[:, :3], tool_velocity(case, motion, t))
    power += np.einsum('ni,ni->n', traj.wrenches[:, 3:], traj.twists[:, 3:])
    kinetic, potential = energies(case, motion, t)
    energy = kinetic + potential
    scale = simpson(np.abs(power), x=t)
    for k in (500, 1000, 2000):         # checkpoints along the trajectory
        work = simpson(power[:k + 1], x=t[:k + 1])
        assert abs(work - (energy[k] - energy[0])) <= 1e-7 * scale, (k, work, scale)


def test_massless_legs_obey_newton_euler_of_the_platform(case, rng):
    """Sum f_i n_i = M a_c - M g - F and the moment equation about the CoM."""
    mp = case.mass.with_massless_legs()
    model = LagrangeDynamics(case.geometry, mp)
    t = np.linspace(0.2, 0.8, 7)
    traj = _trajectory(case, t, wrench_scale=0.5)
    f = model.trajectory_forces(traj).forces
    motion = SmoothMotion(case)
    h = 1e-3

    def com(tt):
        p, R = motion.pose(tt)
        return p + R @ mp.platform_com

    # CoM acceleration by a fourth-order second difference of its position.
    a_c = (-com(t - 2 * h) + 16 * com(t - h) - 30 * com(t) + 16 * com(t + h)
           - com(t + 2 * h)) / (12 * h * h)
    p, R = motion.pose(t)
    s = p[:, None, :] + np.einsum('nij,kj->nki', R, case.geometry.platform_joints)
    s -= case.geometry.base_joints
    n = s / np.linalg.norm(s, axis=-1)[..., None]
    legs = f[..., None] * n
    F, M = traj.wrenches[:, :3], traj.wrenches[:, 3:]
    big_m = mp.platform_mass
    scale = big_m * (np.abs(a_c).max() + 9.81) + np.abs(F).max()
    assert_allclose(legs.sum(axis=1), big_m * a_c - big_m * mp.gravity - F, atol=1e-6 * scale)
    r_c = R @ mp.platform_com
    joints = s + case.geometry.base_joints - p[:, None, :]
    moment = np.cross(joints - r_c[:, None, :], legs).sum(axis=1)
    moment += np.cross(R @ mp.tool_point - r_c, F) + M
    w, wdot = traj.twists[:, 3:], traj.accelerations[:, 3:]
    I_c = R @ mp.platform_inertia @ np.swapaxes(R, 1, 2)
    euler = np.einsum('nij,nj->ni', I_c, wdot) + np.cross(w, np.einsum('nij,nj->ni', I_c, w))
    arm = case.geometry.characteristic_length
    assert_allclose(moment, euler, atol=1e-7 * scale * arm + 1e-7 * np.abs(euler).max())


def test_models_agree_for_massless_legs(case, rng):
    """Lagrange with zero leg masses and the energy-balance model give the same forces."""
    traj = _random_states(case, rng, 50)
    lag = LagrangeDynamics(case.geometry, case.mass.with_massless_legs()).trajectory_forces(traj)
    eb = EnergyBalanceDynamics(case.geometry, case.mass).trajectory_forces(traj)
    assert_allclose(eb.forces, lag.forces, rtol=1e-9, atol=1e-9 * np.abs(lag.forces).max())


def test_energy_balance_ignores_leg_masses(case, rng):
    """The energy-balance model is the massless-rod model whatever the leg masses."""
    traj = _random_states(case, rng, 5)
    a = EnergyBalanceDynamics(case.geometry, case.mass).trajectory_forces(traj).forces
    b = EnergyBalanceDynamics(case.geometry,
                              case.mass.with_massless_legs()).trajectory_forces(traj).forces
    assert_allclose(a, b, rtol=1e-12, atol=1e-12 * np.abs(a).max())


@pytest.mark.parametrize('model_name', DYNAMICS_MODELS)
def test_per_sample_path_equals_vectorised_path(case, rng, model_name):
    """The pure-Python per-sample path and the batched path give the same numbers."""
    model = make_dynamics_model(model_name, case.geometry, case.mass)
    traj = _random_states(case, rng, 20)
    batch = model.trajectory_forces(traj)
    scale = np.abs(batch.forces).max()
    for k in range(len(traj)):
        one = model.forces(traj.positions[k], traj.rotations[k], traj.twists[k],
                           traj.accelerations[k], traj.wrenches[k])
        assert_allclose(one.forces, batch.forces[k], rtol=1e-10, atol=1e-11 * scale)
        assert_allclose(one.lengths, batch.lengths[k], rtol=1e-13)
        assert_allclose(one.rates, batch.rates[k], rtol=1e-10, atol=1e-13)
        assert_allclose(one.accelerations, batch.accelerations[k], rtol=1e-10, atol=1e-12)


def test_closed_form_equals_numerically_differentiated_lagrangian(case, rng):
    """Full model against d/dt dL/dxdot - dL/dx by finite differences of T - V."""
    model = LagrangeDynamics(case.geometry, case.mass)
    ref = LagrangianReference(case.geometry, case.mass)
    traj = _random_states(case, rng, 2)
    for k in range(len(traj)):
        args = (traj.positions[k], traj.rotations[k], traj.twists[k], traj.accelerations[k],
                traj.wrenches[k])
        f = model.forces(*args).forces
        assert_allclose(ref.forces(*args), f, rtol=1e-6, atol=1e-7 * np.abs(f).max())


def test_statics_special_case(case, rng):
    """At rest both models reduce to statics; static_forces is the massless-leg case."""
    traj = _random_states(case, rng, 3)
    model = LagrangeDynamics(case.geometry, case.mass.with_massless_legs())
    for k in range(len(traj)):
        p, R, wr = traj.positions[k], traj.rotations[k], traj.wrenches[k]
        f = static_forces(case.geometry, case.mass, p, R, wr)
        assert_allclose(f, model.forces(p, R, None, None, wr).forces, rtol=1e-10,
                        atol=1e-10 * np.abs(f).max())
        # Virtual work: the forces balance gravity and the wrench for any small motion.
        J = model.terms(p, R).jacobian
        for xi in rng.normal(size=(3, 6)):
            weight = case.mass.platform_mass * case.mass.gravity
            r_c = R @ case.mass.platform_com
            v_c = xi[:3] + np.cross(xi[3:], r_c)
            v_n = xi[:3] + np.cross(xi[3:], R @ case.mass.tool_point)
            power = f @ (J @ xi) + weight @ v_c + wr[:3] @ v_n + wr[3:] @ xi[3:]
            assert abs(power) <= 1e-9 * np.abs(f).max() * np.abs(J @ xi).max() * 6


def test_gravity_velocity_and_inertia_terms_separately(case, rng):
    """G, C xi and M xidot each against the numerical Lagrangian, term by term."""
    model = LagrangeDynamics(case.geometry, case.mass)
    ref = LagrangianReference(case.geometry, case.mass)
    traj = _random_states(case, rng, 1)
    p, R, xi, xid = traj.positions[0], traj.rotations[0], traj.twists[0], traj.accelerations[0]
    t = model.terms(p, R, xi)
    zero = np.zeros(6)
    gravity = ref.generalized_force(p, R, zero, zero)
    assert_allclose(t.gravity_terms, gravity, rtol=1e-7, atol=1e-8 * np.abs(gravity).max())
    # Velocity and inertia terms: differences remove gravity.
    velocity = ref.generalized_force(p, R, xi, zero) - gravity
    assert_allclose(t.velocity_terms, velocity, rtol=1e-6,
                    atol=1e-7 * np.abs(velocity).max())
    inertia = ref.generalized_force(p, R, zero, xid) - gravity
    assert_allclose(t.mass_matrix @ xid, inertia, rtol=1e-6, atol=1e-7 * np.abs(inertia).max())


def test_zero_velocity_and_acceleration_is_pure_gravity(case, rng):
    """With xi = xidot = 0 and no wrench, J^T f = G; C vanishes at zero velocity."""
    model = LagrangeDynamics(case.geometry, case.mass)
    traj = _random_states(case, rng, 3)
    for k in range(3):
        p, R = traj.positions[k], traj.rotations[k]
        t = model.terms(p, R)
        assert np.all(t.coriolis_matrix == 0.0) and np.all(t.velocity_terms == 0.0)
        f = model.forces(p, R).forces
        assert_allclose(t.jacobian.T @ f, t.gravity_terms, rtol=1e-10,
                        atol=1e-10 * np.abs(t.gravity_terms).max())


def test_mass_matrix_is_the_kinetic_energy(case, rng):
    """1/2 xi^T M xi equals the kinetic energy of every body, M symmetric positive definite."""
    model = LagrangeDynamics(case.geometry, case.mass)
    traj = _random_states(case, rng, 2)

    class Straight:
        """Constant-twist motion through the sample, for the independent energy."""

        def __init__(self, p, R, xi):
            self.p, self.R, self.xi = p, R, xi

        def pose(self, tt):
            tt = np.atleast_1d(tt)
            rot = Rotation.from_rotvec(np.outer(tt, self.xi[3:])).as_matrix() @ self.R
            return self.p + np.outer(tt, self.xi[:3]), rot

    for k in range(2):
        p, R, xi = traj.positions[k], traj.rotations[k], traj.twists[k]
        M = model.terms(p, R).mass_matrix
        assert_allclose(M, M.T, atol=1e-12 * np.abs(M).max())
        assert np.linalg.eigvalsh(M)[0] > 0.0
        kinetic, _ = energies(case, Straight(p, R, xi), np.array([0.0]), h=1e-5)
        assert_allclose(0.5 * xi @ M @ xi, kinetic[0], rtol=1e-8)


def test_coriolis_matrix_makes_mdot_minus_2c_skew(case, rng):
    """Mdot - 2 C is skew-symmetric (passivity), Mdot by differences along the motion."""
    model = LagrangeDynamics(case.geometry, case.mass)
    traj = _random_states(case, rng, 1)
    p, R, xi = traj.positions[0], traj.rotations[0], traj.twists[0]
    h = 1e-6

    def mass(tt):
        rot = Rotation.from_rotvec(tt * xi[3:]).as_matrix() @ R
        return model.terms(p + tt * xi[:3], rot).mass_matrix

    m_dot = (mass(h) - mass(-h)) / (2 * h)
    C = model.terms(p, R, xi).coriolis_matrix
    S = m_dot - 2.0 * C
    assert_allclose(S, -S.T, atol=1e-6 * np.abs(m_dot).max())


def test_canonical_form_reproduces_the_forces(case, rng):
    """J^{-T} (M xidot + C xi + G - Q_ext) equals the inverse-dynamics forces."""
    model = LagrangeDynamics(case.geometry, case.mass)
    traj = _random_states(case, rng, 4)
    for k in range(4):
        args = traj.positions[k], traj.rotations[k], traj.twists[k]
        t = model.terms(*args, wrench=traj.wrenches[k])
        f = np.linalg.solve(t.jacobian.T, t.mass_matrix @ traj.accelerations[k]
                            + t.velocity_terms + t.gravity_terms - t.external)
        expected = model.forces(*args, traj.accelerations[k], traj.wrenches[k]).forces
        assert_allclose(f, expected, rtol=1e-9, atol=1e-10 * np.abs(expected).max())


def test_singular_jacobian_raises():
    """A rank-deficient J^T is reported, not turned into garbage forces."""
    jt = np.ones((2, 6, 6))
    with pytest.raises(DynamicsError, match='singular'):
        solve_leg_forces(jt, np.ones((2, 6)))


def test_unknown_model_name_is_rejected(case):
    """The factory names the valid models."""
    with pytest.raises(DynamicsError, match='lagrange'):
        make_dynamics_model('newton', case.geometry, case.mass)


def test_trajectory_input_is_validated():
    """Shapes, finiteness and quaternion norms are checked with the sample named."""
    with pytest.raises(DynamicsError, match='positions'):
        make_trajectory(np.zeros((2, 2)), np.zeros((2, 4)))
    with pytest.raises(DynamicsError, match='quaternions'):
        make_trajectory(np.zeros((2, 3)), [[0.0, 0.0, 0.0, 1.0]])
    with pytest.raises(DynamicsError, match='sample 1 has norm'):
        make_trajectory(np.zeros((2, 3)), [[0.0, 0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 2.0]])
    with pytest.raises(DynamicsError, match='twists: sample 0'):
        make_trajectory(np.zeros(3), [0.0, 0.0, 0.0, 1.0], [np.nan] * 6)
    traj = make_trajectory(np.zeros(3), [0.0, 0.0, 0.0, 1.0])
    assert len(traj) == 1 and np.all(traj.twists == 0.0) and np.all(traj.wrenches == 0.0)


@pytest.mark.parametrize('model_name', DYNAMICS_MODELS)
def test_chunked_passes_equal_one_pass(case, rng, model_name):
    """Splitting a trajectory into chunks changes nothing."""
    model = make_dynamics_model(model_name, case.geometry, case.mass)
    traj = _random_states(case, rng, 37)
    whole = model.trajectory_forces(traj, chunk=1000)
    parts = model.trajectory_forces(traj, chunk=8)
    for field in ('forces', 'lengths', 'rates', 'accelerations'):
        assert_allclose(getattr(parts, field), getattr(whole, field), rtol=0, atol=0)


def test_jacobian_is_the_inverse_kinematics_jacobian(case, rng):
    """The J of the canonical form is ik.jacobian (rows n_i, (R a_i) x n_i)."""
    traj = _random_states(case, rng, 2)
    model = LagrangeDynamics(case.geometry, case.mass)
    for k in range(2):
        p, R = traj.positions[k], traj.rotations[k]
        assert_allclose(model.terms(p, R).jacobian, ik.jacobian(case.geometry, p, R),
                        rtol=1e-14, atol=1e-15)
