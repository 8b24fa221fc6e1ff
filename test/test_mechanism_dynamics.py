# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""One dynamics interface for both mechanisms: models, defaults, reachability and physics."""

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core import prs3
from stewart_ros.core.dynamics import dynamics_from_parameters, force_limits, resolve_model
from stewart_ros.core.hexapod.dynamics.models import make_dynamics_model
from stewart_ros.core.hexapod.mass_properties import mass_properties_from_parameters
from stewart_ros.core.params import load_params_file
from stewart_ros.core.prs3.energy import mechanism_energy
from stewart_ros.core.prs3.models import coordinates_of_motions
from stewart_ros.core.registry import mechanism_class, MECHANISMS
from stewart_ros.core.registry import mechanism_from_parameters
from stewart_ros.core.trajectory import DynamicsError, make_trajectory
from support.mechanisms import CONFIG_DIR

#: The models of each mechanism, the default first.
MODELS = {name: m.dynamics_models for name, m in MECHANISMS.items()}

HEXAPOD = load_params_file(CONFIG_DIR / 'hexapod.yaml')
PRS3 = load_params_file(CONFIG_DIR / 'prs3_li_xu2005.yaml')


def build(params, **extra):
    """Mechanism adapter and dynamics of a parameter dict with overrides."""
    params = dict(params, **extra)
    mechanism = mechanism_from_parameters(params)
    return mechanism, dynamics_from_parameters(params, mechanism)


def prs3_samples(geometry, n, seed=3):
    """Constrained 3-PRS poses near home with random twists and accelerations."""
    rng = np.random.default_rng(seed)
    x = np.array(geometry.home) + rng.normal(0.0, [0.01, 0.05, 0.05], (n, 3))
    P, Q = prs3.constrained_poses(geometry, x)
    return P, Q, rng.normal(0.0, 0.1, (n, 6)), rng.normal(0.0, 1.0, (n, 6))


def test_defaults_resolve_per_mechanism_and_bad_names_are_named():
    assert build(HEXAPOD)[1].model == 'lagrange'
    assert build(PRS3)[1].model == 'full'
    assert build(PRS3, dynamics_model='auto')[1].model == 'full'
    assert resolve_model(mechanism_class('3prs'), 'simplified') == 'simplified'
    with pytest.raises(DynamicsError, match='dynamics_model.*full, full_virtual_work'):
        build(PRS3, dynamics_model='lagrange')
    with pytest.raises(DynamicsError, match='dynamics_model.*lagrange, energy_balance'):
        build(HEXAPOD, dynamics_model='full')
    with pytest.raises(ValueError, match='platform_mass'):
        build(HEXAPOD, platform_mass=-1.0)


def test_force_limit_parameter():
    assert_allclose(force_limits([0.0], 3), [np.inf] * 3)
    assert_allclose(force_limits([5.0, 0.0, 7.0], 3), [5.0, np.inf, 7.0])
    for bad, why in (([1.0, 2.0], '1 or 3 values'), ([-1.0], '>= 0')):
        with pytest.raises(DynamicsError, match=f'actuator_force_limit.*{why}'):
            force_limits(bad, 3)
    _, dyn = build(PRS3, actuator_force_limit=[4.0])
    assert_allclose(dyn.force_limit, [4.0] * 3)
    assert_allclose(build(HEXAPOD)[1].force_limit, [2000.0] * 6)


@pytest.mark.parametrize('model', MODELS['3prs'])
def test_prs3_equals_the_core_per_sample(model):
    mechanism, dyn = build(PRS3, dynamics_model=model)
    g = mechanism.geometry
    P, Q, XI, XID = prs3_samples(g, 6)
    out = dyn.compute(P, Q, XI, XID)
    assert out.reachable.all() and out.names == g.leg_names
    for k in range(6):
        expected = prs3.inverse_dynamics_from_motion(g, model, P[k], Q[k], XI[k], XID[k])
        assert_allclose(out.forces[k], expected, rtol=1e-12)
        ik = mechanism.ik(*P[k], *Q[k], twist=XI[k])
        assert_allclose(out.positions[k], ik.commands, atol=1e-12)
        assert_allclose(out.rates[k], ik.rates, atol=1e-12)


def test_batched_coordinates_equal_the_per_sample_conversion():
    rng = np.random.default_rng(8)
    n = 50
    P = rng.normal(0.0, 0.3, (n, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.6, (n, 3))).as_quat()
    XI, XID = rng.normal(0.0, 1.0, (n, 6)), rng.normal(0.0, 5.0, (n, 6))
    x, xd, xdd = coordinates_of_motions(P, Rotation.from_quat(Q).as_matrix(), XI, XID)
    for k in range(n):
        expected = prs3.coordinates_from_motion(P[k], Q[k], XI[k], XID[k])
        for got, want in zip((x[k], xd[k], xdd[k]), expected):
            assert_allclose(got, want, rtol=1e-12, atol=1e-12)


def test_prs3_parasitic_components_of_the_input_are_ignored():
    mechanism, dyn = build(PRS3)
    P, Q, XI, XID = prs3_samples(mechanism.geometry, 3)
    exact = dyn.compute(P, Q, XI, XID)
    P2, XI2, XID2 = P.copy(), XI.copy(), XID.copy()
    P2[:, :2] += 0.01          # x, y
    XI2[:, :2] += 0.3          # vx, vy
    XID2[:, :2] -= 2.0         # ax, ay
    shifted = dyn.compute(P2, Q, XI2, XID2)
    assert_allclose(shifted.forces, exact.forces, rtol=1e-13)
    assert_allclose(shifted.positions, exact.positions, atol=1e-15)


def test_hexapod_equals_the_existing_models_with_wrench():
    mechanism, dyn = build(HEXAPOD, dynamics_model='energy_balance')
    rng = np.random.default_rng(2)
    P = mechanism.geometry.home_position + rng.normal(0.0, 0.01, (5, 3))
    Q = Rotation.from_rotvec(rng.normal(0.0, 0.03, (5, 3))).as_quat()
    XI, XID, W = (rng.normal(0.0, s, (5, 6)) for s in (0.2, 3.0, 20.0))
    out = dyn.compute(P, Q, XI, XID, W)
    mass = mass_properties_from_parameters(HEXAPOD, mechanism.geometry)
    expected = make_dynamics_model('energy_balance', mechanism.geometry, mass) \
        .trajectory_forces(make_trajectory(P, Q, XI, XID, W))
    assert_allclose(out.forces, expected.forces, rtol=1e-12)
    assert_allclose(out.accelerations, expected.accelerations, rtol=1e-12)
    assert dyn.accepts_wrench


def test_unreachable_samples_carry_their_violations():
    mechanism, dyn = build(PRS3)
    P, Q, XI, XID = prs3_samples(mechanism.geometry, 4)
    P[1, 2] = 0.70             # above the strokes
    P[3, 2] = 1.50             # beyond the legs' reach
    out = dyn.compute(P, Q, XI, XID)
    assert out.reachable.tolist() == [True, False, True, False]
    assert out.first_unreachable == 1
    assert out.violations[0] == () and 'slider_max' in str(out.violations[1][0])
    assert len(out.violations[3]) == 3 and np.isnan(out.forces[3]).all()
    assert np.isfinite(out.forces[[0, 2]]).all()
    mechanism, dyn = build(HEXAPOD)
    P = np.array([mechanism.geometry.home_position, [0.0, 0.0, 0.80]])
    out = dyn.compute(P, [[0.0, 0.0, 0.0, 1.0]] * 2)
    assert out.reachable.tolist() == [True, False]
    assert any('max_length' in str(v) for v in out.violations[1])


def test_prs3_rejects_an_external_wrench():
    mechanism, dyn = build(PRS3)
    P, Q, XI, XID = prs3_samples(mechanism.geometry, 2)
    assert not dyn.accepts_wrench
    with pytest.raises(DynamicsError, match='no external wrench'):
        dyn.compute(P, Q, XI, XID, np.ones((2, 6)))
    assert np.isfinite(dyn.compute(P, Q, XI, XID, np.zeros((2, 6))).forces).all()


def vertical_rails():
    """Return the Li & Xu parameters with vertical rails (alpha = 90 degrees)."""
    return dict(PRS3, rail_angle=np.pi / 2)


@pytest.mark.parametrize('model', MODELS['3prs'])
def test_vertical_rails_constant_velocity_carry_the_weights(model):
    # With vertical rails a level platform rising at constant speed moves every body at
    # constant velocity: each slider carries its own weight, its leg's and a third of the
    # platform's, whatever the leg inclination.
    mechanism, dyn = build(vertical_rails(), dynamics_model=model)
    g = mechanism.geometry
    z = np.linspace(0.42, 0.50, 9)
    P, Q = prs3.constrained_poses(g, np.c_[z, np.zeros((9, 2))])
    twist = np.tile([0.0, 0.0, 0.05, 0.0, 0.0, 0.0], (9, 1))
    out = dyn.compute(P, Q, twist, np.zeros((9, 6)))
    weight = (g.platform_mass / 3.0 + g.slider_mass + g.leg_mass) * 9.8
    assert_allclose(out.forces, weight, rtol=1e-12)
    assert_allclose(out.rates, 0.05, rtol=1e-12)
    assert_allclose(out.accelerations, 0.0, atol=1e-12)


def test_prs3_energy_balance_along_a_smooth_path():
    # Work of the actuators = change of kinetic + potential energy (bodies summed from
    # their own motion, independently of the equations of motion).
    mechanism, dyn = build(PRS3)
    g = mechanism.geometry
    t = np.linspace(0.0, 1.0, 2001)
    s = 0.5 - 0.5 * np.cos(np.pi * t)
    sd, sdd = 0.5 * np.pi * np.sin(np.pi * t), 0.5 * np.pi ** 2 * np.cos(np.pi * t)
    amp = np.array([0.04, 0.15, -0.10])
    x = np.array(g.home) + np.outer(s, amp)
    m = prs3.platform_motion(g, x, np.outer(sd, amp), np.outer(sdd, amp))
    Q = Rotation.from_matrix(m.R).as_quat()
    twist = np.c_[m.velocity, m.omega]
    accel = np.c_[m.acceleration, m.omega_dot]
    out = dyn.compute(m.position, Q, twist, accel)
    assert out.reachable.all()
    power = out.power
    work = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t))
    kinetic, potential = mechanism_energy(g, m, 'full')
    change = (kinetic[-1] + potential[-1]) - (kinetic[0] + potential[0])
    assert abs(change) > 0.1
    assert work == pytest.approx(change, rel=1e-5)


def spread_samples(mechanism, n, seed):
    """Random samples around home, wide enough that some violate a limit."""
    rng = np.random.default_rng(seed)
    g = mechanism.geometry
    if mechanism.name == 'stewart':
        P = g.home_position + rng.normal(0.0, 0.04, (n, 3))
        Q = Rotation.from_rotvec(rng.normal(0.0, 0.1, (n, 3))).as_quat()
        W = rng.normal(0.0, 30.0, (n, 6))
    else:
        x = np.array(g.home) + rng.normal(0.0, [0.1, 0.3, 0.3], (n, 3))
        P, Q = prs3.constrained_poses(g, x)
        W = None
    return P, Q, rng.normal(0.0, 0.5, (n, 6)), rng.normal(0.0, 5.0, (n, 6)), W


ALL_MODELS = [pytest.param(params, model, id=model) for params, name in
              ((HEXAPOD, 'stewart'), (PRS3, '3prs')) for model in MODELS[name]]


@pytest.mark.parametrize('params, model', ALL_MODELS)
def test_one_sample_path_equals_the_vectorised_path(params, model, monkeypatch):
    # compute() over N samples runs the vectorised models (N x 6 x 3 arrays, batched
    # solves); compute_one() evaluates one sample on Python floats. Neither uses the other
    # for a reachable sample (compute is disabled while compute_one answers those).
    mechanism, dyn = build(params, dynamics_model=model)
    P, Q, XI, XID, W = spread_samples(mechanism, 80, seed=12)
    general = dyn.compute(P, Q, XI, XID, W)
    reachable = general.reachable
    assert 20 < reachable.sum() < 80            # both kinds are exercised

    def args(k):
        return (P[k].tolist(), Q[k].tolist(), XI[k].tolist(), XID[k].tolist(),
                None if W is None else W[k].tolist())
    with monkeypatch.context() as patch:
        patch.setattr(dyn, 'compute', lambda *a, **kw: pytest.fail('general path used'))
        fast = {k: dyn.compute_one(*args(k)) for k in np.flatnonzero(reachable)}
    for k in range(80):
        one = fast[k] if reachable[k] else dyn.compute_one(*args(k))
        assert one.reachable == reachable[k]
        assert list(map(str, one.violations)) == list(map(str, general.violations[k]))
        assert_allclose(one.forces, general.forces[k], rtol=1e-14, atol=1e-12)
        for got, want in ((one.positions, general.positions), (one.rates, general.rates),
                          (one.accelerations, general.accelerations)):
            assert_allclose(got, want[k], rtol=1e-14, atol=1e-13)
        assert all(isinstance(v, float) for v in one.forces + one.positions)


@pytest.mark.parametrize('params', [HEXAPOD, PRS3], ids=['hexapod', 'prs3'])
def test_one_sample_path_refuses_what_compute_refuses(params):
    mechanism, dyn = build(params)
    P, Q, XI, XID, _ = spread_samples(mechanism, 1, seed=3)
    p, q, xi, xid = P[0].tolist(), Q[0].tolist(), XI[0].tolist(), XID[0].tolist()
    bad = [(
        [p[0], np.nan, p[2]], q, xi, xid, None), (p, q, xi, [np.inf] + xid[1:], None),
        (p, [2.0 * v for v in q], xi, xid, None), (p, [0.0] * 4, xi, xid, None),
        (p, q, xi[:5], xid, None)]
    for sample in bad:
        with pytest.raises(DynamicsError) as general:
            dyn.compute(*(None if a is None else np.asarray(a, float)[None] for a in sample))
        with pytest.raises(DynamicsError) as one:
            dyn.compute_one(*sample)
        assert str(one.value) == str(general.value)
    if mechanism.name == '3prs':
        with pytest.raises(DynamicsError, match='no external wrench'):
            dyn.compute_one(p, q, xi, xid, [0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    # Rates so large that the forces overflow are not finite in either path.
    huge = [1e155] * 6
    with np.errstate(over='ignore', invalid='ignore'):
        one = dyn.compute_one(p, q, huge, xid)
        general = dyn.compute(*(np.asarray(a, float)[None] for a in (p, q, huge, xid)))
    assert not np.all(np.isfinite(one.forces + one.rates + one.accelerations))
    assert_allclose(one.forces, general.forces[0], rtol=1e-14)


def test_prs3_turned_over_is_unreachable_not_an_exception():
    # Half a turn about a horizontal axis has no parasitic yaw (0/0) and no per-pose IK
    # answer; the sample is refused as outside the limits.
    mechanism, dyn = build(PRS3)
    P, Q, _, _, _ = spread_samples(mechanism, 1, seed=1)
    with np.errstate(all='ignore'):
        out = dyn.compute(np.r_[P, P], np.r_[Q, [[0.0, 1.0, 0.0, 0.0]]])
        one = dyn.compute_one(P[0].tolist(), [1.0, 0.0, 0.0, 0.0])
    assert out.reachable.tolist() == [True, False] and out.violations[1]
    assert not one.reachable and one.violations and np.isnan(one.forces).all()
