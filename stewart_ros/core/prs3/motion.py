# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Positions, velocities and accelerations of every body for given ``(z, psi, theta)``.

The independent coordinates are ``x = (z, psi, theta)`` (m, rad, rad; Euler angles as in
:mod:`stewart_ros.core.prs3.orientation`). From them follow the parasitic yaw and
translation, the spherical joints ``B_i = p + R b e_i``, and for each limb the slider
position ``d_i`` and the leg angle ``phi_i`` (the paper's eq. 31):

    ``B_i = A_i + d_i d0_i + l u_i``,  ``u_i = -cos(phi_i) e_i + sin(phi_i) e_z``,

so ``phi_i`` is the elevation of the leg above the base plane, pointing inward. Squaring
gives ``d_i = L.d0 + s sqrt((L.d0)^2 - |L|^2 + l^2)`` with ``L = B_i - A_i`` (eq. 30). The
root ``s = -1`` (:data:`ROOT_LOWER`, the paper's choice and the default) puts the slider
below the spherical joint along the rail, ``u_i . d0_i > 0``; ``s = +1``
(:data:`ROOT_UPPER`) is the mirrored leg. Rates and accelerations follow from
``v_B = d_dot d0 + l phi_dot du`` and its derivative, ``du = dot(u)/phi_dot``.

Every function is vectorised over a leading axis of N samples.
"""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.prs3.orientation import (angular_acceleration, constrained_position_xy,
                                               euler_rates_matrix, euler_to_matrix, skew,
                                               yaw_derivatives)
from stewart_ros.core.shapes import FloatArray

ROOT_LOWER = -1
ROOT_UPPER = 1
DEFAULT_ROOTS = (ROOT_LOWER, ROOT_LOWER, ROOT_LOWER)


@dataclass(frozen=True)
class Prs3Motion:
    """
    State of all bodies for N samples (all arrays have the leading axis N).

    :ivar x: independent coordinates ``(z, psi, theta)``, shape (N, 3).
    :ivar yaw: parasitic yaw ``phi``, shape (N,), rad.
    :ivar R: ``R_BP``, shape (N, 3, 3).
    :ivar position: platform origin (= centre of mass) in B, shape (N, 3), m.
    :ivar joints: ``B_i`` in B, shape (N, 3, 3), m.
    :ivar sliders: ``d_i``, shape (N, 3), m (NaN where a leg cannot reach).
    :ivar leg_angles: ``phi_i``, shape (N, 3), rad.
    :ivar leg_units: ``u_i``, shape (N, 3, 3).
    :ivar twist_matrix: ``G`` with ``(v, w) = G @ x_dot``, shape (N, 6, 3).
    :ivar velocity, omega: platform origin velocity (m/s), angular velocity (rad/s), or None.
    :ivar acceleration, omega_dot: their derivatives (m/s^2, rad/s^2), or None.
    :ivar slider_rates, leg_rates: ``d_dot`` (m/s), ``phi_dot`` (rad/s), or None.
    :ivar slider_accelerations, leg_accelerations: second derivatives, or None.
    """

    x: FloatArray
    yaw: FloatArray
    R: FloatArray
    position: FloatArray
    joints: FloatArray
    sliders: FloatArray
    leg_angles: FloatArray
    leg_units: FloatArray
    twist_matrix: FloatArray
    velocity: FloatArray | None = None
    omega: FloatArray | None = None
    acceleration: FloatArray | None = None
    omega_dot: FloatArray | None = None
    slider_rates: FloatArray | None = None
    leg_rates: FloatArray | None = None
    slider_accelerations: FloatArray | None = None
    leg_accelerations: FloatArray | None = None

    @property
    def reachable(self) -> FloatArray:
        """Bool array (N, 3): where each leg can reach its spherical joint."""
        return np.isfinite(self.sliders)


def _rows(a, name: str) -> FloatArray:
    a = np.asarray(a, dtype=float)
    a = a.reshape(1, 3) if a.shape == (3,) else a
    if a.ndim != 2 or a.shape[1] != 3:
        raise ValueError(f'{name}: expected shape (3,) or (N, 3), got {a.shape}')
    return a


def _position_rates(R, omega, b: float) -> FloatArray:
    """``d/dt (p_x, p_y)`` for ``R_dot = [w] R`` (the derivative of eqs. 21-22), (N, 2)."""
    wx, wy, wz = omega[:, 0], omega[:, 1], omega[:, 2]
    r_xx_d = -wz * R[:, 1, 0] + wy * R[:, 2, 0]
    r_yy_d = wz * R[:, 0, 1] - wx * R[:, 2, 1]
    r_yx_d = wz * R[:, 0, 0] - wx * R[:, 2, 0]
    return np.stack((0.5 * b * (r_xx_d - r_yy_d), -b * r_yx_d), axis=-1)


def platform_motion(geometry, x, x_dot=None, x_ddot=None, *, roots=DEFAULT_ROOTS,
                    with_limbs: bool = True) -> Prs3Motion:
    """
    Kinematics of all bodies for coordinates x (and optionally rates and accelerations).

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param x: ``(z, psi, theta)``, shape (3,) or (N, 3), m and rad.
    :param x_dot: their rates, same shape, m/s and rad/s (or None).
    :param x_ddot: their second derivatives (or None; needs ``x_dot``).
    :param roots: root of eq. 30 for each leg, :data:`ROOT_LOWER` or :data:`ROOT_UPPER`.
    :param with_limbs: False skips the slider and leg variables (left NaN).
    """
    x = _rows(x, 'x')
    n = x.shape[0]
    z, psi, theta = x[:, 0], x[:, 1], x[:, 2]
    b = geometry.platform_radius
    yaw, (f_p, f_t), (f_pp, f_pt, f_tt) = yaw_derivatives(psi, theta)
    R = euler_to_matrix(yaw, psi, theta)
    px, py = constrained_position_xy(R, b)
    position = np.stack((px, py, z), axis=-1)
    r = np.einsum('nij,kj->nki', R, geometry.platform_points)        # R b e_i, (N, 3, 3)
    joints = position[:, None, :] + r
    # G: columns of (v, w) for unit rates of z, psi, theta.
    E = euler_rates_matrix(psi, theta)
    W = np.stack((E[:, :, 0] + E[:, :, 2] * f_p[:, None],
                  E[:, :, 1] + E[:, :, 2] * f_t[:, None]), axis=-1)   # (N, 3, 2)
    G = np.zeros((n, 6, 3))
    G[:, 2, 0] = 1.0
    G[:, 3:, 1:] = W
    for k in (1, 2):
        G[:, :2, k] = _position_rates(R, W[:, :, k - 1], b)
    fields = {'x': x, 'yaw': yaw, 'R': R, 'position': position, 'joints': joints,
              'twist_matrix': G}
    velocity = omega = acceleration = omega_dot = None
    vj = aj = None
    if x_dot is not None:
        x_dot = _rows(x_dot, 'x_dot')
        twist = np.einsum('nij,nj->ni', G, x_dot)
        velocity, omega = twist[:, :3], twist[:, 3:]
        vj = velocity[:, None, :] + np.cross(omega[:, None, :], r)
        if x_ddot is not None:
            x_ddot = _rows(x_ddot, 'x_ddot')
            pd, td = x_dot[:, 1], x_dot[:, 2]
            fd = f_p * pd + f_t * td
            fdd = (f_pp * pd * pd + 2.0 * f_pt * pd * td + f_tt * td * td
                   + f_p * x_ddot[:, 1] + f_t * x_ddot[:, 2])
            omega_dot = angular_acceleration(psi, theta, yaw, (pd, td, fd),
                                             (x_ddot[:, 1], x_ddot[:, 2], fdd))
            S = skew(omega)
            R_dd = (skew(omega_dot) + S @ S) @ R
            acceleration = np.stack((0.5 * b * (R_dd[:, 0, 0] - R_dd[:, 1, 1]),
                                     -b * R_dd[:, 1, 0], x_ddot[:, 0]), axis=-1)
            aj = (acceleration[:, None, :] + np.cross(omega_dot[:, None, :], r)
                  + np.cross(omega[:, None, :], np.cross(omega[:, None, :], r)))
    fields.update(velocity=velocity, omega=omega, acceleration=acceleration,
                  omega_dot=omega_dot)
    if with_limbs:
        fields.update(_limbs(geometry, joints, vj, aj, np.asarray(roots, dtype=float)))
    else:
        nan = np.full((n, 3), np.nan)
        fields.update(sliders=nan, leg_angles=nan, leg_units=np.full((n, 3, 3), np.nan))
    return Prs3Motion(**fields)


def _limbs(geometry, joints, vj, aj, roots) -> dict:
    """Slider and leg variables of the three limbs from the spherical joint motion."""
    leg = geometry.leg_length
    d0, e = geometry.rail_directions, geometry.radial
    L = joints - geometry.rail_points                          # (N, 3, 3)
    with np.errstate(over='ignore', invalid='ignore'):         # 1e308 m away: unreachable
        ld = np.einsum('nij,ij->ni', L, d0)
        disc = ld * ld - np.einsum('nij,nij->ni', L, L) + leg * leg
        d = ld + roots * np.sqrt(disc)
    d = np.where(disc >= 0.0, d, np.nan)
    u = (L - d[:, :, None] * d0) / leg
    phi = np.arctan2(u[:, :, 2], -np.einsum('nij,ij->ni', u, e))
    out = {'sliders': d, 'leg_angles': phi, 'leg_units': u}
    if vj is None:
        return out
    s_a, c_a = np.sin(geometry.rail_angle), np.cos(geometry.rail_angle)
    w = s_a * e + c_a * np.array([0.0, 0.0, 1.0])               # in-plane normal to d0
    ud0 = np.einsum('nij,ij->ni', u, d0)                       # cos(alpha - phi)
    d_dot = np.einsum('nij,nij->ni', u, vj) / ud0
    phi_dot = np.einsum('ij,nij->ni', w, vj) / (leg * ud0)
    out.update(slider_rates=d_dot, leg_rates=phi_dot)
    if aj is not None:
        wu = np.einsum('ij,nij->ni', w, u)
        out['slider_accelerations'] = (np.einsum('nij,nij->ni', u, aj)
                                       + leg * phi_dot * phi_dot) / ud0
        out['leg_accelerations'] = (np.einsum('ij,nij->ni', w, aj)
                                    + leg * phi_dot * phi_dot * wu) / (leg * ud0)
    return out


def limb_jacobians(motion: Prs3Motion, geometry) -> tuple:
    """
    Jacobians of the slider positions and leg angles with respect to ``x = (z, psi, theta)``.

    Row i of ``J_d`` is ``u_i . (dB_i/dx) / (u_i . d0_i)`` (eq. 25, the constrained
    Jacobian); row i of ``J_phi`` is ``w_i . (dB_i/dx) / (l u_i . d0_i)`` with ``w_i`` the
    in-plane normal of the rail. Columns are ``z, psi, theta``.

    :returns: ``(J_d, J_phi)``, each of shape (N, 3, 3).
    """
    r = motion.joints - motion.position[:, None, :]
    G = motion.twist_matrix
    # dB_i/dx_k = v_k + w_k x r_i, shape (N, leg, 3 components, 3 coordinates).
    dB = G[:, None, :3, :] + np.cross(np.moveaxis(G[:, None, 3:, :], 2, 3),
                                      r[:, :, None, :]).transpose(0, 1, 3, 2)
    u = motion.leg_units
    ud0 = np.einsum('nij,ij->ni', u, geometry.rail_directions)
    s_a, c_a = np.sin(geometry.rail_angle), np.cos(geometry.rail_angle)
    w = s_a * geometry.radial + c_a * np.array([0.0, 0.0, 1.0])
    J_d = np.einsum('nij,nijk->nik', u, dB) / ud0[:, :, None]
    J_phi = np.einsum('ij,nijk->nik', w, dB) / (geometry.leg_length * ud0[:, :, None])
    return J_d, J_phi


def slider_jacobian(motion: Prs3Motion, geometry) -> FloatArray:
    """
    Compute the constrained Jacobian ``J = dd/dx`` (eq. 25) of each sample, shape (N, 3, 3).

    The columns are ``z, psi, theta`` (units 1 and m/rad).
    """
    return limb_jacobians(motion, geometry)[0]
