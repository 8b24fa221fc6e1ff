# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse and forward dynamics of a Gough-Stewart platform with massive legs.

The mechanism is the one of Geng et al. (1992), section 2: a rigid platform (mass M, centre
of mass c anywhere in P, full inertia tensor I_c) and six slender legs, each a stationary
cylinder (length 2d, mass mbar, uniform from the base joint) and a moving rod (length eta,
mass m, uniform over the last eta of the leg). The equations are derived afresh rather
than taken from the paper's Table 1.

Generalised coordinates. ``x = (p, theta)``: the platform origin p (in B) and the rotation
vector theta of a local chart ``R = exp([theta]) R_0`` centred on the current orientation.
At the chart origin ``xdot = xi = (v, w)`` and ``xddot = xidot = (a, wdot)``, so the
canonical form (the structure of Geng's Table 1)::

    M(x) xidot + C(x, xi) xi + G(x) = J^T f + Q_ext

holds in these task coordinates, with f the six leg forces and
``Q_ext = (F, r_N x F + M_ext)`` the external wrench moved to the origin.

Leg model. With ``q = p + R a - b`` (length l, direction n) a leg is a 3-DOF system whose
kinetic energy is ``T = 1/2 qdot^T m_L(q) qdot`` with
``m_L = m n n^T + mu(l) (I - n n^T)``, ``mu = I_L / l^2`` and
``I_L(l) = m (l^2 - l eta + eta^2 / 3) + 4/3 mbar d^2`` the leg's moment of inertia
about its base joint; its potential energy is ``V = -(mbar d + m (l - eta / 2)) g . n``.
Each leg adds ``A^T m_L A`` to M, with ``A = [I, -[r]]`` mapping xi to qdot, and the
Christoffel-consistent ``C_L = mu'/2 ldot P + (m - mu)/l n qperp^T + mu'/2 (qperp n^T -
n qperp^T)`` (P = I - n n^T, qperp = P qdot) so that ``Mdot - 2 C`` is skew-symmetric.
The platform adds ``[[M I, -M [r_c]], [M [r_c], I_c - M [r_c]^2]]`` (r_c = R c) to M and,
through Euler's equation, ``1/2 ([w] I_c - I_c [w] - [I_c w])`` to the rotational block of C.

Inverse dynamics does not form M: ``tau`` is the platform's Newton-Euler wrench about the
origin plus, per leg, ``A^T (m_L qddot + C_L qdot + dV/dq)``, minus Q_ext; then
``f = J^{-T} tau``. The tests check both routes against a numerically differentiated
Lagrangian (:mod:`stewart_ros.core.hexapod.dynamics.reference`) and against the energy balance of
every body computed from material points.
"""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.hexapod.dynamics.legs import (CHUNK, external_generalized_force, in_chunks,
                                                    leg_kinematics, LegForces, solve_leg_forces,
                                                    transpose_jacobians)
from stewart_ros.core.hexapod.dynamics.single_sample import FastForces
from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.hexapod.mass_properties import MassProperties
from stewart_ros.core.rigid_body import cross, skew
from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.trajectory import DynamicsError, single_sample, Trajectory

_I3 = np.eye(3)


@dataclass(frozen=True)
class DynamicsTerms:
    """
    The canonical form at one state, all in task coordinates (see the module docstring).

    :ivar mass_matrix: M(x), symmetric positive definite, (6, 6).
    :ivar coriolis_matrix: C(x, xi), (6, 6); ``Mdot - 2 C`` is skew-symmetric.
    :ivar velocity_terms: C(x, xi) xi, (6,), N and N m.
    :ivar gravity_terms: G(x), (6,), N and N m.
    :ivar external: Q_ext, the external wrench about the origin, (6,).
    :ivar jacobian: J with ldot = J xi, (6, 6).
    """

    mass_matrix: FloatArray
    coriolis_matrix: FloatArray
    velocity_terms: FloatArray
    gravity_terms: FloatArray
    external: FloatArray
    jacobian: FloatArray


class LagrangeDynamics:
    """
    The massive-leg model; one instance per mechanism (constants are precomputed).

    :param geometry: the hexapod.
    :param mass: its mass properties.
    """

    name = 'lagrange'

    def __init__(self, geometry: StewartGeometry, mass: MassProperties):
        self.geometry = geometry
        self.mass = mass
        self._b = np.array(geometry.base_joints)
        self._a = np.array(geometry.platform_joints)
        self._m = np.array(mass.leg_rod_mass)
        self._eta = np.array(mass.leg_rod_length)
        half = 0.5 * np.asarray(mass.leg_cylinder_length)
        # I_L(l) = m l (l - eta) + inertia_0; first mass moment about the base: kappa + m l.
        self._inertia_0 = (self._m * self._eta ** 2 / 3.0
                           + 4.0 / 3.0 * mass.leg_cylinder_mass * half ** 2)
        self._kappa = mass.leg_cylinder_mass * half - 0.5 * self._m * self._eta
        self._g = np.array(mass.gravity)
        self._fast = FastForces(geometry, mass, legs=True)

    def _leg_mass(self, lengths):
        """Return mu = I_L / l^2 and its derivative d mu / dl for every leg, (N, 6) each."""
        m, eta = self._m, self._eta
        inertia = m * lengths * (lengths - eta) + self._inertia_0
        mu = inertia / lengths ** 2
        dmu = (m * (2.0 * lengths - eta) - 2.0 * mu * lengths) / lengths ** 2
        return mu, dmu

    def _tau(self, traj: Trajectory, kin) -> FloatArray:
        """Generalised force J^T f needed by the motion, (N, 6)."""
        mp = self.mass
        R = traj.rotations
        g = self._g
        # Legs: h = m_L qddot + C_L qdot + dV/dq, written with per-leg scalars.
        n, lengths, ldot = kin.directions, kin.lengths, kin.rates
        qd, qdd = kin.tip_velocities, kin.tip_accelerations
        mu, dmu = self._leg_mass(lengths)
        m = self._m
        perp2 = np.einsum('nij,nij->ni', qd, qd) - ldot * ldot
        scalar = ((m - mu) * np.einsum('nij,nij->ni', n, qdd)
                  + ((m - mu) / lengths - 0.5 * dmu) * perp2
                  + self._kappa * (n @ g) / lengths - dmu * ldot * ldot)
        h = (mu[..., None] * qdd + (dmu * ldot)[..., None] * qd
             - (self._kappa / lengths)[..., None] * g - m[:, None] * g
             + scalar[..., None] * n)
        # Platform: Newton-Euler about the origin.
        w, alpha = traj.twists[:, 3:], traj.accelerations[:, 3:]
        r_c = R @ mp.platform_com
        a_c = traj.accelerations[:, :3] + cross(alpha, r_c) + cross(w, cross(w, r_c))
        force = mp.platform_mass * (a_c - g)
        I_c = R @ mp.platform_inertia @ np.swapaxes(R, 1, 2)
        moment = (cross(r_c, force) + (I_c @ alpha[..., None])[..., 0]
                  + cross(w, (I_c @ w[..., None])[..., 0]))
        tau = np.concatenate((force + h.sum(axis=1),
                              moment + cross(kin.arms, h).sum(axis=1)), axis=1)
        return tau - external_generalized_force(R, mp.tool_point, traj.wrenches)

    def trajectory_forces(self, traj: Trajectory, *, chunk: int = CHUNK) -> LegForces:
        """
        Leg forces of every sample in one vectorised call; arrays of shape (N, 6).

        :param chunk: samples per vectorised pass (memory and cache use).
        :raises DynamicsError: when the Jacobian is singular at a sample.
        """
        return in_chunks(self._forces, traj, chunk)

    def _forces(self, traj: Trajectory) -> LegForces:
        kin = leg_kinematics(self._b, self._a, traj)
        forces = solve_leg_forces(transpose_jacobians(kin), self._tau(traj, kin))
        return LegForces(forces, kin.lengths, kin.rates, kin.accelerations)

    def forces(self, position, R, twist=None, acceleration=None, wrench=None) -> LegForces:
        """
        Leg forces of one sample; arrays of shape (6,).

        :param position: platform origin in B, m.
        :param R: rotation matrix R_BP.
        :param twist: (v, w) of the origin in B, m/s and rad/s (None: at rest).
        :param acceleration: (a, wdot), m/s^2 and rad/s^2 (None: zero).
        :param wrench: external (F, M) at the tool point, in B, N and N m (None: zero).
        """
        return self._fast.leg_forces(position, R, twist, acceleration, wrench)

    def sample(self, position, R, twist=None, acceleration=None, wrench=None):
        """
        Leg forces of one sample inside the limits, on Python floats (the control-rate path).

        :param position: 3 floats; :param R: the nine entries of R_BP, row-major;
            :param twist, acceleration, wrench: 6 floats each or None (zero).
        :returns: ``(forces array, lengths, rates, accelerations lists)``, or
            ``(None, lengths, None, None)`` when a stroke or joint-angle limit is violated.
        :raises DynamicsError: when the Jacobian is singular.
        """
        return self._fast.sample(position, R, twist, acceleration, wrench)

    def terms(self, position, R, twist=None, wrench=None) -> DynamicsTerms:
        """M, C, G, Q_ext and J at one state (the canonical form, for analysis and control)."""
        traj = single_sample(position, R, twist, None, wrench)
        kin = leg_kinematics(self._b, self._a, traj)
        mp = self.mass
        R = traj.rotations[0]
        w = traj.twists[0, 3:]
        big_m = mp.platform_mass
        r_c = R @ mp.platform_com
        S_c = skew(r_c)
        I_c = R @ mp.platform_inertia @ R.T
        M = np.zeros((6, 6))
        M[:3, :3] = big_m * _I3
        M[:3, 3:] = -big_m * S_c
        M[3:, :3] = big_m * S_c
        M[3:, 3:] = I_c - big_m * S_c @ S_c
        C = np.zeros((6, 6))
        C[:3, 3:] = -big_m * skew(np.cross(w, r_c))
        C[3:, 3:] = (-big_m * S_c @ skew(np.cross(w, r_c))
                     + 0.5 * (skew(w) @ I_c - I_c @ skew(w) - skew(I_c @ w)))
        G = np.zeros(6)
        G[:3] = -big_m * self._g
        G[3:] = -big_m * np.cross(r_c, self._g)
        mu, dmu = (x[0] for x in self._leg_mass(kin.lengths))
        for i in range(6):
            n, length, ldot = kin.directions[0, i], kin.lengths[0, i], kin.rates[0, i]
            r, qd = kin.arms[0, i], kin.tip_velocities[0, i]
            m = self._m[i]
            nn = np.outer(n, n)
            perp = _I3 - nn
            qp = qd - ldot * n
            m_leg = mu[i] * _I3 + (m - mu[i]) * nn
            c_leg = (0.5 * dmu[i] * ldot * perp + (m - mu[i]) / length * np.outer(n, qp)
                     + 0.5 * dmu[i] * (np.outer(qp, n) - np.outer(n, qp)))
            A = np.hstack((_I3, -skew(r)))
            A_dot = np.hstack((np.zeros((3, 3)), -skew(np.cross(w, r))))
            M += A.T @ m_leg @ A
            C += A.T @ (m_leg @ A_dot + c_leg @ A)
            dv = -m * self._g - self._kappa[i] / length * (perp @ self._g)
            G += A.T @ dv
        xi = traj.twists[0]
        Q = external_generalized_force(traj.rotations, mp.tool_point, traj.wrenches)[0]
        J = transpose_jacobians(kin)[0].T
        return DynamicsTerms(M, C, C @ xi, G, Q, J)

    def forward_acceleration(self, position, R, twist, forces, wrench=None) -> FloatArray:
        """
        Acceleration (a, wdot) of the origin produced by leg forces at a state, (6,).

        :param forces: the six leg forces, N.
        :raises DynamicsError: when M is not positive definite (massless mechanism).
        """
        t = self.terms(position, R, twist, wrench)
        rhs = t.jacobian.T @ np.asarray(forces, dtype=float) + t.external
        rhs = rhs - t.velocity_terms - t.gravity_terms
        try:
            factor = np.linalg.cholesky(t.mass_matrix)
        except np.linalg.LinAlgError as err:
            raise DynamicsError('the mass matrix is not positive definite: forward dynamics '
                                'needs a platform or legs with mass') from err
        y = np.linalg.solve(factor, rhs)
        return np.linalg.solve(factor.T, y)
