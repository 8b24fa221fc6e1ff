# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Mechanisms, smooth trajectories and independent energies for the dynamics tests.

Nothing here uses the dynamics models: energies come from the positions of material
points of every body (Gauss-Legendre quadrature along the legs), velocities from
fourth-order central differences of those positions in time.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.mass_properties import (make_mass_properties,
                                                      mass_properties_from_parameters)
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.params import load_params_file
from support.mechanisms import CONFIG_DIR

GAUSS_S, GAUSS_W = np.polynomial.legendre.leggauss(4)


@dataclass(frozen=True)
class Case:
    """A mechanism with mass properties and a trajectory scale."""

    name: str
    geometry: object
    mass: object
    amplitude: float        # translation amplitude, m
    angle: float            # rotation amplitude, rad
    frequency: float        # base frequency, Hz


def _ring(radius, centres_deg, spread_deg, z):
    angles = np.deg2rad(np.repeat(centres_deg, 2) + np.tile([-spread_deg, spread_deg], 3))
    return np.c_[radius * np.cos(angles), radius * np.sin(angles), np.broadcast_to(z, 6)]


def _geometry(b, a, home, *, stroke):
    lengths = np.linalg.norm(home[:3] + a - b, axis=1)
    return make_stewart_geometry(base_joints=b.ravel(), platform_joints=a.ravel(),
                                 leg_min_length=lengths - stroke,
                                 leg_max_length=lengths + stroke, home_pose=home)


def flight_simulator() -> Case:
    """Build a symmetric motion base: 1.5 t payload, 2 m legs, legs light relative to it."""
    b = _ring(2.0, [0.0, 120.0, 240.0], 10.0, np.zeros(6))
    a = np.roll(_ring(1.2, [60.0, 180.0, 300.0], 10.0, np.zeros(6)), 1, axis=0)
    geo = _geometry(b, a, np.array([0.0, 0.0, 1.9, 0.0, 0.0, 0.0, 1.0]), stroke=0.45)
    lmin, lmax = geo.leg_min_length.min(), geo.leg_max_length.max()
    mass = make_mass_properties(
        geo, platform_mass=1500.0, platform_com=[0.0, 0.0, 0.5],
        platform_inertia=np.diag([1200.0, 1300.0, 2000.0]), gravity=[0.0, 0.0, -9.80665],
        leg_cylinder_mass=[60.0] * 6, leg_cylinder_length=[0.95 * lmin] * 6,
        leg_rod_mass=[25.0] * 6, leg_rod_length=[lmax - 0.9 * lmin] * 6,
        tool_point=[0.0, 0.0, 1.0], leg_force_limit=[5e4] * 6)
    return Case('flight_simulator', geo, mass, 0.08, 0.08, 1.0)


def precision_hexapod() -> Case:
    """Build an irregular precision hexapod: non-coplanar joints, CoM offset, full tensor."""
    rng = np.random.default_rng(7)
    b = _ring(0.15, [0.0, 120.0, 240.0], 15.0, 0.0) + rng.normal(0.0, 0.01, (6, 3))
    a = np.roll(_ring(0.09, [60.0, 180.0, 300.0], 12.0, 0.0), 1, axis=0)
    a += rng.normal(0.0, 0.008, (6, 3))
    geo = _geometry(b, a, np.array([0.003, -0.002, 0.17, 0.0, 0.0, 0.0, 1.0]), stroke=0.03)
    lmin, lmax = geo.leg_min_length, geo.leg_max_length
    Q = Rotation.from_rotvec([0.3, -0.5, 0.8]).as_matrix()
    mass = make_mass_properties(
        geo, platform_mass=3.0, platform_com=[0.012, -0.007, 0.025],
        platform_inertia=Q @ np.diag([0.011, 0.014, 0.021]) @ Q.T,
        gravity=[0.3, -0.2, -9.81], leg_cylinder_mass=rng.uniform(0.2, 0.4, 6),
        leg_cylinder_length=0.9 * lmin, leg_rod_mass=rng.uniform(0.1, 0.2, 6),
        leg_rod_length=lmax - 0.85 * lmin, tool_point=[0.01, 0.02, 0.06],
        leg_force_limit=[500.0] * 6)
    return Case('precision_hexapod', geo, mass, 0.01, 0.06, 2.0)


def heavy_legs() -> Case:
    """Build the shipped laboratory hexapod with a 1 kg platform on 9 kg legs."""
    path = CONFIG_DIR / 'hexapod.yaml'
    geo = geometry_from_file(path)
    params = dict(load_params_file(path), platform_mass=1.0,
                  platform_inertia=[0.01, 0.0, 0.002, 0.0, 0.012, 0.0, 0.002, 0.0, 0.02],
                  platform_com=[0.02, 0.01, 0.03], leg_cylinder_mass=[5.0] * 6,
                  leg_rod_mass=[4.0] * 6)
    return Case('heavy_legs', geo, mass_properties_from_parameters(params, geo), 0.03, 0.08,
                1.5)


def geng_example() -> Case:
    """Build the 6-3 example of Geng et al. with its shipped (massless-leg) mass properties."""
    path = CONFIG_DIR / 'geng1992_example.yaml'
    geo = geometry_from_file(path)
    return Case('geng_6_3', geo, mass_properties_from_parameters(load_params_file(path), geo),
                0.02, 0.05, 1.5)


CASES = (flight_simulator, precision_hexapod, heavy_legs, geng_example)


class SmoothMotion:
    """Sums of sines in position and in z-y-x angles, with exact derivatives."""

    def __init__(self, case: Case, seed: int = 3):
        rng = np.random.default_rng(seed)
        self.home = np.array(case.geometry.home_position)
        self.freq = 2.0 * math.pi * case.frequency * rng.uniform(0.6, 1.6, (2, 6))
        self.phase = rng.uniform(0.0, 2.0 * math.pi, (2, 6))
        self.amp = np.r_[[case.amplitude] * 3, [case.angle] * 3] * rng.uniform(0.3, 0.6, (2, 6))

    def _coords(self, t):
        """Coordinates (x, y, z, psi, theta, phi) and two derivatives, each (N, 6)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))[:, None, None]
        arg = self.freq * t + self.phase
        c = np.sum(self.amp * np.sin(arg), axis=1)
        d = np.sum(self.amp * self.freq * np.cos(arg), axis=1)
        dd = -np.sum(self.amp * self.freq ** 2 * np.sin(arg), axis=1)
        c[:, :3] += self.home
        return c, d, dd

    def pose(self, t):
        """Positions (N, 3) and rotation matrices (N, 3, 3)."""
        c, _, _ = self._coords(t)
        return c[:, :3], Rotation.from_euler('ZYX', c[:, 3:]).as_matrix()

    def sample(self, t):
        """Positions, quaternions, twists (v, w) and accelerations (a, wdot), all (N, .)."""
        c, d, dd = self._coords(t)
        psi, th = c[:, 3], c[:, 4]
        ez = np.array([0.0, 0.0, 1.0])
        ey = np.c_[-np.sin(psi), np.cos(psi), np.zeros_like(psi)]            # Rz e_y
        ex = np.c_[np.cos(psi) * np.cos(th), np.sin(psi) * np.cos(th), -np.sin(th)]
        w = d[:, 3:4] * ez + d[:, 4:5] * ey + d[:, 5:6] * ex
        w1 = d[:, 3:4] * ez
        w2 = w1 + d[:, 4:5] * ey
        wdot = (dd[:, 3:4] * ez + dd[:, 4:5] * ey + d[:, 4:5] * np.cross(w1, ey)
                + dd[:, 5:6] * ex + d[:, 5:6] * np.cross(w2, ex))
        q = Rotation.from_euler('ZYX', c[:, 3:]).as_quat()
        return c[:, :3], q, np.c_[d[:, :3], w], np.c_[dd[:, :3], wdot]


def _velocity(fn, t, h):
    """Fourth-order central difference of fn (array-valued in t) at the times t."""
    return (fn(t - 2 * h) - 8.0 * fn(t - h) + 8.0 * fn(t + h) - fn(t + 2 * h)) / (12.0 * h)


def body_points(case: Case, positions, rotations):
    """
    Material points of every body and their masses, for N poses.

    :returns: ``(points (N, K, 3), masses (K,))``: the platform CoM (mass M), then for each
        leg four Gauss points of the cylinder and four of the rod.
    """
    geo, mp = case.geometry, case.mass
    arms = np.einsum('nij,kj->nki', rotations, geo.platform_joints)
    q = positions[:, None, :] + arms - geo.base_joints
    lengths = np.linalg.norm(q, axis=-1)
    n = q / lengths[..., None]
    pts = [positions + rotations @ mp.platform_com]
    masses = [mp.platform_mass]
    u, wts = 0.5 * (GAUSS_S + 1.0), 0.5 * GAUSS_W
    for i in range(6):
        two_d, eta = mp.leg_cylinder_length[i], mp.leg_rod_length[i]
        for k in range(4):
            pts.append(geo.base_joints[i] + two_d * u[k] * n[:, i])
            masses.append(mp.leg_cylinder_mass[i] * wts[k])
        for k in range(4):
            s = lengths[:, i] - eta * u[k]          # fixed material point of the rod
            pts.append(geo.base_joints[i] + s[:, None] * n[:, i])
            masses.append(mp.leg_rod_mass[i] * wts[k])
    return np.stack(pts, axis=1), np.array(masses)


def energies(case: Case, motion: SmoothMotion, t, *, h: float = 1e-4):
    """
    Kinetic and potential energy of platform and legs at times t, J (each (N,)).

    Leg points move with the leg: a Gauss point of the rod keeps its distance from the
    platform joint, a point of the cylinder its distance from the base joint, so their
    velocities are differences of positions. The platform adds its rotational energy
    with w from ``[w] = Rdot R^T``, Rdot by differences.
    """
    mp = case.mass
    t = np.asarray(t, dtype=float)

    def points(tt):
        return body_points(case, *motion.pose(tt))[0]

    pts = points(t)
    masses = body_points(case, *motion.pose(t[:1]))[1]
    vel = _velocity(points, t, h)
    kinetic = 0.5 * np.einsum('k,nk->n', masses, np.einsum('nki,nki->nk', vel, vel))
    R = motion.pose(t)[1]
    Rdot = _velocity(lambda tt: motion.pose(tt)[1], t, h)
    W = Rdot @ np.swapaxes(R, 1, 2)
    w = np.c_[W[:, 2, 1] - W[:, 1, 2], W[:, 0, 2] - W[:, 2, 0], W[:, 1, 0] - W[:, 0, 1]] / 2
    I_c = R @ mp.platform_inertia @ np.swapaxes(R, 1, 2)
    kinetic += 0.5 * np.einsum('ni,nij,nj->n', w, I_c, w)
    potential = -np.einsum('k,nki,i->n', masses, pts, mp.gravity)
    return kinetic, potential


def leg_rates(case: Case, motion: SmoothMotion, t, *, h: float = 1e-4):
    """Leg rates dl_i/dt by differences of the leg lengths, (N, 6)."""
    geo = case.geometry

    def lengths(tt):
        p, R = motion.pose(tt)
        return np.linalg.norm(p[:, None, :] + np.einsum('nij,kj->nki', R, geo.platform_joints)
                              - geo.base_joints, axis=-1)

    return _velocity(lengths, np.asarray(t, dtype=float), h)


def tool_velocity(case: Case, motion: SmoothMotion, t, *, h: float = 1e-4):
    """Velocity of the tool point by differences of its position, (N, 3)."""
    def point(tt):
        p, R = motion.pose(tt)
        return p + R @ case.mass.tool_point
    return _velocity(point, np.asarray(t, dtype=float), h)
