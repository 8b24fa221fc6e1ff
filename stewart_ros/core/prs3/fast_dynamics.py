# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Single-sample 3-PRS inverse dynamics in pure Python, for the control-rate hot path.

The same equations as :mod:`stewart_ros.core.prs3.dynamics` (its vectorised functions are
the reference the tests compare with), evaluated on Python floats: one sample through the
vectorised path costs a few hundred microseconds of numpy call overhead, far more than its
arithmetic. The input is a full platform motion as in a MultiDOFJointTrajectory point; as
in :func:`stewart_ros.core.dynamics.prs3_coordinates`, only the height, the tilts
and their derivatives are taken from it. The linear systems (9x9 for the Lagrange
multipliers, 3x3 for virtual work) go to LAPACK's ``dgesv`` directly.

:meth:`Prs3FastDynamics.sample` returns None whenever the sample is not a regular,
reachable one (a leg that cannot reach, a slider outside its stroke, a singular or
non-finite system, an arithmetic exception): the caller then uses the vectorised path,
which decides and explains.
"""

import math

import numpy as np
from scipy.linalg import lapack

from stewart_ros.core.prs3.dynamics import (FULL, FULL_VIRTUAL_WORK, lumped_platform_inertia,
                                            MODELS, Prs3DynamicsError, SIMPLIFIED)
from stewart_ros.core.prs3.motion import DEFAULT_ROOTS
from stewart_ros.core.prs3.orientation import yaw_partials
from stewart_ros.core.rigid_body import euler_torque


def _body_wrench(R, mass, inertia, g, acc, omega, omega_dot):
    """Return ``(m (a - g), I w_dot + w x I w)`` in B, with the inertia I in P axes."""
    return (mass * (acc[0] - g[0]), mass * (acc[1] - g[1]), mass * (acc[2] - g[2])) \
        + euler_torque(R, inertia, omega, omega_dot)


def _solve(rows, rhs):
    """Solve ``A x = b`` (A given as a list of rows) by dgesv; None when singular or not finite."""
    A = np.array(rows)
    b = np.array(rhs)
    if not (np.isfinite(A).all() and np.isfinite(b).all()):
        return None
    _, _, x, info = lapack.dgesv(A, b)
    if info != 0:
        return None
    return x.tolist()


class Prs3FastDynamics:
    """
    Actuator motion and forces of one 3-PRS sample, in pure Python.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param model: :data:`~stewart_ros.core.prs3.dynamics.FULL`, ``FULL_VIRTUAL_WORK`` or
        ``SIMPLIFIED``.
    :param roots: root of eq. 30 for each leg.
    :raises Prs3DynamicsError: for an unknown model.
    """

    def __init__(self, geometry, model: str, roots=DEFAULT_ROOTS):
        if model not in MODELS:
            raise Prs3DynamicsError(f'model: unknown model {model!r}, expected one of '
                                    f'{MODELS}')
        self.geometry = geometry
        self.model = model
        g = geometry
        s_a, c_a = math.sin(g.rail_angle), math.cos(g.rail_angle)
        self._legs = tuple(
            (tuple(g.platform_points[i].tolist()), tuple(g.rail_points[i].tolist()),
             tuple(g.rail_directions[i].tolist()), tuple(g.radial[i].tolist()),
             tuple((s_a * g.radial[i] + c_a * np.array([0.0, 0.0, 1.0])).tolist()),
             float(roots[i]), float(g.slider_min[i]), float(g.slider_max[i]))
            for i in range(3))
        self._b = float(g.platform_radius)
        self._l = float(g.leg_length)
        self._alpha = float(g.rail_angle)
        self._g = tuple(float(v) for v in g.gravity)
        self._ms, self._ml = float(g.slider_mass), float(g.leg_mass)
        if model == SIMPLIFIED:
            mass, inertia = lumped_platform_inertia(g)
        else:
            mass, inertia = g.platform_mass, g.platform_inertia
        self._mass = float(mass)
        self._inertia = tuple(np.asarray(inertia, dtype=float).reshape(-1).tolist())

    def sample(self, position, R, twist, acceleration):
        """
        Sliders, their rates and accelerations, and the actuator forces of one sample.

        :param position: platform origin in B (only z is used), m.
        :param R: the nine entries of R_BP, row-major (a rotation matrix).
        :param twist: ``(v, w)`` of the origin in B, 6 values (only v_z and w are used).
        :param acceleration: ``(a, w_dot)``, 6 values (only a_z and w_dot are used).
        :returns: four lists of three floats (sliders in m, rates in m/s, accelerations in
            m/s^2, forces in N), or None when the sample is not regular and reachable.
        """
        try:
            return self._sample(position, R, twist, acceleration)
        except (ArithmeticError, ValueError):
            return None

    def _sample(self, position, R, twist, acceleration):
        b, leg = self._b, self._l
        gx, gy, gz = self._g
        # Coordinates and their rates from the full motion (prs3_coordinates).
        _, _, q2, _, _, q5, _, _, q8 = R
        psi = math.asin(min(1.0, max(-1.0, -q5)))
        theta = math.atan2(q2, q8)
        sp, cp, st, ct = math.sin(psi), math.cos(psi), math.sin(theta), math.cos(theta)
        wx_in, wy_in, wz_in = twist[3], twist[4], twist[5]
        # w = E (psi_d, theta_d, phi_d), E = [[ct, 0, st cp], [0, 1, -sp], [-st, 0, ct cp]].
        pd = ct * wx_in - st * wz_in
        fd_in = (st * wx_in + ct * wz_in) / cp
        td = wy_in + sp * fd_in
        # The same for w_dot minus the velocity-product part of the angular acceleration
        # (which does not depend on the yaw).
        bias_x = -pd * td * st + fd_in * (td * ct * cp - pd * st * sp)
        bias_y = -fd_in * pd * cp
        bias_z = -pd * td * ct - fd_in * (td * st * cp + pd * ct * sp)
        ax_, ay_, az_ = (acceleration[3] - bias_x, acceleration[4] - bias_y,
                         acceleration[5] - bias_z)
        pdd = ct * ax_ - st * az_
        tdd = ay_ + sp * (st * ax_ + ct * az_) / cp
        z, zd, zdd = position[2], twist[2], acceleration[2]
        # Parasitic yaw and its partial derivatives.
        (f_p, f_t), (f_pp, f_pt, f_tt) = yaw_partials(sp, cp, st, ct)
        phi = math.atan2(sp * st, cp + ct)
        sf, cf = math.sin(phi), math.cos(phi)
        r00, r01, r02 = ct * cf + sp * st * sf, -ct * sf + sp * st * cf, cp * st
        r10, r11, r12 = cp * sf, cp * cf, -sp
        r20, r21, r22 = -st * cf + ct * sp * sf, st * sf + ct * sp * cf, cp * ct
        px, py = 0.5 * b * (r00 - r11), -b * r10
        # Twist per unit psi_d and theta_d: angular part W_k, linear part from eqs. 21-22.
        w1 = (ct + st * cp * f_p, -sp * f_p, -st + ct * cp * f_p)
        w2 = (st * cp * f_t, 1.0 - sp * f_t, ct * cp * f_t)
        cols = []
        for wx, wy, wz in (w1, w2):
            rxx = -wz * r10 + wy * r20
            ryy = wz * r01 - wx * r21
            ryx = wz * r00 - wx * r20
            cols.append((0.5 * b * (rxx - ryy), -b * ryx, 0.0, wx, wy, wz))
        c1, c2 = cols
        vx, vy, vz = c1[0] * pd + c2[0] * td, c1[1] * pd + c2[1] * td, zd
        ox, oy, oz = w1[0] * pd + w2[0] * td, w1[1] * pd + w2[1] * td, \
            w1[2] * pd + w2[2] * td
        fd = f_p * pd + f_t * td
        fdd = (f_pp * pd * pd + 2.0 * f_pt * pd * td + f_tt * td * td
               + f_p * pdd + f_t * tdd)
        # orientation.angular_acceleration with the constrained yaw.
        ex = pdd * ct - pd * td * st + fdd * st * cp + fd * (td * ct * cp - pd * st * sp)
        ey = tdd - fdd * sp - fd * pd * cp
        ez = -pdd * st - pd * td * ct + fdd * ct * cp - fd * (td * st * cp + pd * ct * sp)
        # K = [w_dot] + [w]^2: w_dot x r + w x (w x r) = K r, and R_dd = K R.
        k0, k1, k2 = -oy * oy - oz * oz, ox * oy - ez, ox * oz + ey
        k3, k4, k5 = ox * oy + ez, -ox * ox - oz * oz, oy * oz - ex
        k6, k7, k8 = ox * oz - ey, oy * oz + ex, -ox * ox - oy * oy
        rdd00 = k0 * r00 + k1 * r10 + k2 * r20
        rdd11 = k3 * r01 + k4 * r11 + k5 * r21
        rdd10 = k3 * r00 + k4 * r10 + k5 * r20
        acc = (0.5 * b * (rdd00 - rdd11), -b * rdd10, zdd)
        sliders, rates, accs = [], [], []
        limbs = []
        for (cx, cy, cz), (ax, ay, az), (dx, dy, dz), (ux_e, uy_e, uz_e), \
                (nx, ny, nz), root, lo, hi in self._legs:
            rx = r00 * cx + r01 * cy + r02 * cz
            ry = r10 * cx + r11 * cy + r12 * cz
            rz = r20 * cx + r21 * cy + r22 * cz
            lx, ly, lz = px + rx - ax, py + ry - ay, z + rz - az
            ld = lx * dx + ly * dy + lz * dz
            disc = ld * ld - (lx * lx + ly * ly + lz * lz) + leg * leg
            if not disc >= 0.0:
                return None
            di = ld + root * math.sqrt(disc)
            if not lo <= di <= hi:
                return None
            ux, uy, uz = (lx - di * dx) / leg, (ly - di * dy) / leg, (lz - di * dz) / leg
            ang = math.atan2(uz, -(ux * ux_e + uy * uy_e + uz * uz_e))
            # Joint velocity and acceleration.
            jvx, jvy, jvz = vx + oy * rz - oz * ry, vy + oz * rx - ox * rz, \
                vz + ox * ry - oy * rx
            jax = acc[0] + k0 * rx + k1 * ry + k2 * rz
            jay = acc[1] + k3 * rx + k4 * ry + k5 * rz
            jaz = acc[2] + k6 * rx + k7 * ry + k8 * rz
            ud0 = ux * dx + uy * dy + uz * dz
            d_dot = (ux * jvx + uy * jvy + uz * jvz) / ud0
            a_dot = (nx * jvx + ny * jvy + nz * jvz) / (leg * ud0)
            wu = nx * ux + ny * uy + nz * uz
            d_dd = (ux * jax + uy * jay + uz * jaz + leg * a_dot * a_dot) / ud0
            a_dd = (nx * jax + ny * jay + nz * jaz + leg * a_dot * a_dot * wu) / (leg * ud0)
            sliders.append(di)
            rates.append(d_dot)
            accs.append(d_dd)
            limbs.append(((rx, ry, rz), (ux, uy, uz), (dx, dy, dz), (ux_e, uy_e, uz_e),
                          (nx, ny, nz), ud0, ang, a_dot, d_dd, a_dd))
        R_c = (r00, r01, r02, r10, r11, r12, r20, r21, r22)
        wrench = _body_wrench(R_c, self._mass, self._inertia, self._g, acc, (ox, oy, oz),
                              (ex, ey, ez))
        ms, ml = self._ms, self._ml
        if self.model == FULL:
            forces = self._full(limbs, wrench, ms, ml, leg, gx, gy, gz)
        else:
            forces = self._virtual_work(limbs, wrench, cols, ms, ml, leg, gx, gy, gz)
        if forces is None:
            return None
        for v in sliders + rates + accs + forces:
            if not math.isfinite(v):
                return None
        return sliders, rates, accs, forces

    def _limb_terms(self, limb, ms, ml, leg, gx, gy, gz):
        """Return ``(E_d, E_phi)`` of one limb (prs3.dynamics._limb_terms)."""
        _, _, (dx, dy, dz), (ex, ey, ez), _, _, ang, a_dot, d_dd, a_dd = limb
        sin_ap, cos_ap = math.sin(self._alpha - ang), math.cos(self._alpha - ang)
        m12 = 0.5 * ml * leg * sin_ap
        g_d0 = dx * gx + dy * gy + dz * gz
        g_du = math.sin(ang) * (ex * gx + ey * gy + ez * gz) + math.cos(ang) * gz
        e_d = ((ms + ml) * d_dd + m12 * a_dd - 0.5 * ml * leg * cos_ap * a_dot * a_dot
               - (ms + ml) * g_d0)
        e_phi = m12 * d_dd + ml * leg * leg / 3.0 * a_dd - 0.5 * ml * leg * g_du
        return e_d, e_phi

    def _full(self, limbs, wrench, ms, ml, leg, gx, gy, gz):
        """Lagrange multipliers: the 9x9 system of prs3.dynamics._full_multipliers."""
        A = [[0.0] * 9 for _ in range(9)]
        rhs = [0.0] * 9
        e_ds = []
        for i, limb in enumerate(limbs):
            (rx, ry, rz), _, _, (ex, ey, ez), _, _, ang, _, _, _ = limb
            e_d, e_phi = self._limb_terms(limb, ms, ml, leg, gx, gy, gz)
            e_ds.append(e_d)
            sa, ca = math.sin(ang), math.cos(ang)
            c = 3 * i
            A[i][c], A[i][c + 1], A[i][c + 2] = (leg * (sa * ex), leg * (sa * ey),
                                                 leg * (sa * ez + ca))
            A[3][c] = A[4][c + 1] = A[5][c + 2] = 1.0
            # Rows 6-8: r_i x F_i, the cross-product matrix of r_i.
            A[6][c + 1], A[6][c + 2] = -rz, ry
            A[7][c], A[7][c + 2] = rz, -rx
            A[8][c], A[8][c + 1] = -ry, rx
            rhs[i] = e_phi
        for j in range(6):
            rhs[3 + j] = -wrench[j]
        F = _solve(A, rhs)
        if F is None:
            return None
        return [e_ds[i] - (F[3 * i] * dx + F[3 * i + 1] * dy + F[3 * i + 2] * dz)
                for i, (_, _, (dx, dy, dz), *_) in enumerate(limbs)]

    def _virtual_work(self, limbs, wrench, cols, ms, ml, leg, gx, gy, gz):
        """``f = E_d + J_d^-T (J_phi^T E_phi + G^T W)`` (prs3.dynamics._virtual_work)."""
        full = self.model == FULL_VIRTUAL_WORK
        # Columns of G: z, then psi and theta (cols).
        g_cols = ((0.0, 0.0, 1.0, 0.0, 0.0, 0.0),) + tuple(cols)
        gen = [sum(c * w for c, w in zip(col, wrench)) for col in g_cols]
        jdt = [[0.0] * 3 for _ in range(3)]       # J_d^T: row k, column i
        e_ds = []
        for i, limb in enumerate(limbs):
            (rx, ry, rz), (ux, uy, uz), (dx, dy, dz), _, (nx, ny, nz), ud0 = limb[:6]
            if full:
                e_d, e_phi = self._limb_terms(limb, ms, ml, leg, gx, gy, gz)
            else:
                e_d = (ms + 0.5 * ml) * (limb[8] - (dx * gx + dy * gy + dz * gz))
                e_phi = 0.0
            e_ds.append(e_d)
            for k, (vx, vy, vz, wx, wy, wz) in enumerate(g_cols):
                bx, by, bz = vx + wy * rz - wz * ry, vy + wz * rx - wx * rz, \
                    vz + wx * ry - wy * rx
                jdt[k][i] = (ux * bx + uy * by + uz * bz) / ud0
                if full:
                    gen[k] += (nx * bx + ny * by + nz * bz) / (leg * ud0) * e_phi
        y = _solve(jdt, gen)
        if y is None:
            return None
        return [e + v for e, v in zip(e_ds, y)]
