# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Reference leg forces by numerical differentiation of the Lagrangian (slow, for checks).

The Lagrangian ``L = T - V`` of the platform and its six massive legs is written directly
in the generalised coordinates ``x = (p, theta)``, with ``R = exp([theta]) R_0`` and
``w = J_l(theta) thetadot`` (``J_l`` the left Jacobian of SO(3)), and Lagrange's equations
``d/dt dL/dxdot - dL/dx = J^T f + Q_ext`` are evaluated at ``theta = 0`` by central
differences with Richardson extrapolation. Nothing of the closed-form model in
:mod:`.lagrange` is used, so the two check each other; this is also the
"obvious" baseline of the benchmarks. About a millisecond per sample.
"""

import math

import numpy as np

from stewart_ros.core.hexapod.dynamics.legs import external_generalized_force
from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.hexapod.mass_properties import MassProperties
from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.trajectory import single_sample


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def _exp_and_left_jacobian(theta):
    """Rotation exp([theta]) and left Jacobian J_l(theta) (w = J_l thetadot)."""
    angle = math.sqrt(float(theta @ theta))
    S = _skew(theta)
    S2 = S @ S
    if angle < 1e-4:
        a, b, c = 1.0 - angle ** 2 / 6.0, 0.5 - angle ** 2 / 24.0, 1.0 / 6.0 - angle ** 2 / 120.0
    else:
        a = math.sin(angle) / angle
        b = (1.0 - math.cos(angle)) / angle ** 2
        c = (angle - math.sin(angle)) / angle ** 3
    eye = np.eye(3)
    return eye + a * S + b * S2, eye + b * S + c * S2


class LagrangianReference:
    """
    The Lagrangian of the mechanism and leg forces from it by finite differences.

    :param geometry: the hexapod.
    :param mass: its mass properties.
    :param step: relative finite-difference step for coordinates and time.
    """

    def __init__(self, geometry: StewartGeometry, mass: MassProperties, *,
                 step: float = 1e-4):
        self.geometry = geometry
        self.mass = mass
        self.step = step
        half = 0.5 * np.asarray(mass.leg_cylinder_length)
        m, eta = np.asarray(mass.leg_rod_mass), np.asarray(mass.leg_rod_length)
        self._m, self._eta = m, eta
        # Moment of inertia about the base joint: cylinder (2d)^2 mbar / 3 plus the rod's
        # m/eta * integral of s^2 over [l - eta, l].
        self._cyl = 4.0 / 3.0 * np.asarray(mass.leg_cylinder_mass) * half ** 2
        self._first = np.asarray(mass.leg_cylinder_mass) * half    # + m (l - eta/2)

    def lagrangian(self, x, xdot, R0) -> float:
        """``L = T - V`` at coordinates x = (p, theta) about R0 and rates xdot, J."""
        mp, geo = self.mass, self.geometry
        R, Jl = _exp_and_left_jacobian(x[3:])
        R = R @ R0
        v, w = xdot[:3], Jl @ xdot[3:]
        r_c = R @ mp.platform_com
        v_c = v + np.cross(w, r_c)
        I_c = R @ mp.platform_inertia @ R.T
        kinetic = 0.5 * mp.platform_mass * v_c @ v_c + 0.5 * w @ I_c @ w
        potential = -mp.platform_mass * mp.gravity @ (x[:3] + r_c)
        arms = geo.platform_joints @ R.T
        q = x[:3] + arms - geo.base_joints
        qdot = v + np.cross(w, arms)
        lengths = np.linalg.norm(q, axis=1)
        n = q / lengths[:, None]
        ldot = np.einsum('ij,ij->i', n, qdot)
        ndot2 = (np.einsum('ij,ij->i', qdot, qdot) - ldot ** 2) / lengths ** 2
        m, eta = self._m, self._eta
        rod = m / (3.0 * eta) * (lengths ** 3 - (lengths - eta) ** 3)
        kinetic += np.sum(0.5 * m * ldot ** 2 + 0.5 * (rod + self._cyl) * ndot2)
        potential -= np.sum((self._first + m * (lengths - 0.5 * eta)) * (n @ mp.gravity))
        return float(kinetic - potential)

    def _momentum(self, x, xdot, R0):
        """dL/dxdot; exact by central differences because L is quadratic in xdot."""
        out = np.empty(6)
        for k in range(6):
            e = np.zeros(6)
            e[k] = 1.0
            out[k] = 0.5 * (self.lagrangian(x, xdot + e, R0)
                            - self.lagrangian(x, xdot - e, R0))
        return out

    def _richardson(self, fn, h):
        return (4.0 * fn(0.5 * h) - fn(h)) / 3.0

    def generalized_force(self, position, R, twist, acceleration) -> FloatArray:
        """``d/dt dL/dxdot - dL/dx`` at theta = 0 (equals J^T f + Q_ext), (6,)."""
        x0 = np.r_[np.asarray(position, dtype=float), 0.0, 0.0, 0.0]
        xd = np.asarray(twist, dtype=float)
        xdd = np.asarray(acceleration, dtype=float)
        scale = max(self.geometry.characteristic_length, 1e-3)
        speed = max(float(np.abs(xd).max()), float(np.sqrt(np.abs(xdd).max() * scale)),
                    1e-3 * scale)
        dt = self.step * scale / speed

        def ddt(h):
            ahead = self._momentum(x0 + xd * h + 0.5 * xdd * h * h, xd + xdd * h, R)
            back = self._momentum(x0 - xd * h + 0.5 * xdd * h * h, xd - xdd * h, R)
            return (ahead - back) / (2.0 * h)

        def ddx(h):
            out = np.empty(6)
            for k in range(6):
                e = np.zeros(6)
                e[k] = h * (1.0 if k < 3 else 1.0 / scale)
                out[k] = (self.lagrangian(x0 + e, xd, R)
                          - self.lagrangian(x0 - e, xd, R)) / (2.0 * e[k])
            return out

        return self._richardson(ddt, dt) - self._richardson(ddx, self.step * scale)

    def forces(self, position, R, twist, acceleration, wrench=None) -> FloatArray:
        """Leg forces f from ``J^T f = d/dt dL/dxdot - dL/dx - Q_ext``, (6,), N."""
        traj = single_sample(position, R, twist, acceleration, wrench)
        q = external_generalized_force(traj.rotations, self.mass.tool_point, traj.wrenches)[0]
        s = traj.positions[0] + self.geometry.platform_joints @ traj.rotations[0].T
        s -= self.geometry.base_joints
        n = s / np.linalg.norm(s, axis=1)[:, None]
        jt = np.vstack((n.T, np.cross(s + self.geometry.base_joints - traj.positions[0], n).T))
        return np.linalg.solve(jt, self.generalized_force(position, R, twist, acceleration) - q)
