# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
The Newton-Kantorovich uniqueness certificate of the hexapod FK, against every mode.

The certificate claims: the measured lengths have exactly one pose within ``rho`` of the
anchor, and it lies within ``t*``. The checks are independent of its arithmetic: the
closed form's every mode (6-3), Newton from many seeds (6-6), and finite differences for
the bounds its constants rest on.
"""

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.certificate import UniquenessCertificate
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK
from stewart_ros.core.hexapod.fk.newton import NewtonFK
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.pose import quaternion_to_matrix
from stewart_ros.core.tracking import pose_distance
from support.mechanisms import CONFIG_DIR, random_geometry

HEXAPOD = geometry_from_file(CONFIG_DIR / 'hexapod.yaml')
GENG = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')

pytestmark = pytest.mark.numerics


def lengths_at(geometry, p, q):
    return ik.leg_lengths(geometry, np.asarray(p), quaternion_to_matrix(q))


def chart_pose(anchor_p, anchor_q, y, c):
    """Pose of chart coordinates ``y``: ``p_a + y_p``, ``exp([y_w / c]) R_a``."""
    R = Rotation.from_rotvec(np.asarray(y[3:]) / c) * Rotation.from_quat(anchor_q)
    return np.asarray(anchor_p) + y[:3], R.as_quat()


def test_rotation_second_derivative_bound_of_the_docstring(rng):
    # |d^2/dt^2 exp([theta0 + t w]) b| <= |w|^2 |b| for |theta0| <= 0.5 rad (the module
    # uses twice this).
    worst = 0.0
    h = 1e-4
    for _ in range(3000):
        theta = rng.normal(size=3)
        theta *= rng.uniform(0.0, 0.5) / np.linalg.norm(theta)
        w = rng.normal(size=3)
        w /= np.linalg.norm(w)
        b = rng.normal(size=3)
        b /= np.linalg.norm(b)

        def f(t, theta=theta, w=w, b=b):
            return Rotation.from_rotvec(theta + t * w).apply(b)
        worst = max(worst, np.linalg.norm(f(h) - 2.0 * f(0.0) + f(-h)) / h ** 2)
    assert worst <= 1.0 + 1e-5


@pytest.mark.parametrize('geometry', [HEXAPOD, GENG], ids=['6-6', '6-3'])
def test_leg_second_derivatives_in_the_ball_stay_below_the_lipschitz_constant(geometry, rng):
    cert = UniquenessCertificate(geometry)
    p0, q0 = geometry.home_position, geometry.home_quaternion
    assert cert.set_anchor(p0, q0)
    c = geometry.characteristic_length
    K = cert._beta_k / _beta(cert)
    radius = cert._radius
    h = 1e-4
    for _ in range(300):
        y0 = rng.normal(size=6)
        y0 *= rng.uniform(0.0, radius - 2 * h) / (np.linalg.norm(y0[:3])
                                                  + np.linalg.norm(y0[3:]))
        u = rng.normal(size=6)
        u /= np.linalg.norm(u[:3]) + np.linalg.norm(u[3:])

        def legs(t, y0=y0, u=u):
            return lengths_at(geometry, *chart_pose(p0, q0, y0 + t * u, c))
        second = (legs(h) - 2.0 * legs(0.0) + legs(-h)) / h ** 2
        assert np.abs(second).max() <= K


def _beta(cert):
    images = np.array([cert.apply(v) for v in np.eye(6)]).T      # columns: J^-1 e_j
    vertices = np.array(np.meshgrid(*[[-1.0, 1.0]] * 6)).reshape(6, -1).T
    y = vertices @ images.T
    return float((np.linalg.norm(y[:, :3], axis=1) + np.linalg.norm(y[:, 3:], axis=1)).max())


def random_pose_near(rng, geometry, scale):
    p = geometry.home_position + rng.normal(0.0, scale, 3)
    q = (Rotation.from_rotvec(rng.normal(0.0, scale, 3))
         * Rotation.from_quat(geometry.home_quaternion)).as_quat()
    return p, q


@pytest.mark.parametrize('seed', range(6))
def test_no_other_mode_lies_inside_the_certified_radius_6_3(seed):
    rng = np.random.default_rng(700 + seed)
    geometry = random_geometry(rng, six_three=True)
    cert = UniquenessCertificate(geometry)
    fk = ClosedFormFK(geometry)
    c = geometry.characteristic_length
    certified = 0
    for _ in range(40):
        pa, qa = random_pose_near(rng, geometry, 0.05)
        if not cert.set_anchor(pa, qa):
            continue
        # A measurement whose pose lies within a fraction of 1 / (beta K) of the anchor
        # (random designs are often poorly conditioned: then the certified ball is small).
        scale = rng.uniform(0.05, 0.3) / cert._beta_k
        p1 = pa + rng.normal(0.0, scale, 3)
        q1 = (Rotation.from_rotvec(rng.normal(0.0, scale / c, 3))
              * Rotation.from_quat(qa)).as_quat()
        L = lengths_at(geometry, p1, q1)
        radii = cert.radii(cert.apply(L.tolist()))
        if radii is None:
            continue
        certified += 1
        t_star, rho = radii
        Ra = quaternion_to_matrix(qa)
        assert pose_distance(pa, Ra, p1, quaternion_to_matrix(q1), c) <= t_star + 1e-12
        modes = fk.solve(L)
        d = sorted(pose_distance(pa, Ra, x, R, c)
                   for x, R in zip(modes.positions, modes.rotations))
        assert d[0] <= t_star + 1e-9            # the one inside
        assert len(d) == 1 or d[1] >= rho       # no other inside rho
    assert certified >= 10


def test_no_other_newton_solution_lies_inside_the_certified_radius_6_6(rng):
    geometry = HEXAPOD
    cert = UniquenessCertificate(geometry)
    newton = NewtonFK(geometry)
    c = geometry.characteristic_length
    pa, qa = geometry.home_position + [0.01, -0.02, 0.03], \
        Rotation.from_rotvec([0.05, -0.1, 0.2]).as_quat()
    assert cert.set_anchor(pa, qa)
    Ra = quaternion_to_matrix(qa)
    p1 = pa + [2e-3, 1e-3, -1e-3]
    q1 = (Rotation.from_rotvec([3e-3, 0.0, 4e-3]) * Rotation.from_quat(qa)).as_quat()
    L = lengths_at(geometry, p1, q1)
    t_star, rho = cert.radii(cert.apply(L.tolist()))
    assert rho > 0.01
    # Newton from 400 seeds spread over (and beyond) the certified ball: whatever it
    # converges to inside rho is the one pose.
    inside = 0
    for _ in range(400):
        y = rng.normal(size=6)
        y *= rng.uniform(0.0, 1.5 * rho) / (np.linalg.norm(y[:3]) + np.linalg.norm(y[3:]))
        sp, sq = chart_pose(pa, qa, y, c)
        r = newton.solve(L, sp, sq, tolerance=1e-12)
        if not r.converged:
            continue
        d = pose_distance(pa, Ra, np.array(r.position), quaternion_to_matrix(r.quaternion), c)
        if d < rho:
            inside += 1
            assert d <= t_star + 1e-9
            assert pose_distance(p1, quaternion_to_matrix(q1), np.array(r.position),
                                 quaternion_to_matrix(r.quaternion), c) < 1e-7
    assert inside > 100


def test_far_lengths_are_not_certified():
    cert = UniquenessCertificate(HEXAPOD)
    assert cert.set_anchor(HEXAPOD.home_position, HEXAPOD.home_quaternion)
    L = lengths_at(HEXAPOD, HEXAPOD.home_position + [0.0, 0.0, 0.08], [0.0, 0.0, 0.0, 1.0])
    assert cert.radii(cert.apply(L.tolist())) is None


def test_a_singular_pose_gives_no_anchor():
    # All platform joints in the base plane, legs horizontal: the Jacobian has no z column.
    cert = UniquenessCertificate(HEXAPOD)
    assert not cert.set_anchor([0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
    assert not cert.anchored
