# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Orientation of the 3-PRS platform: the paper's Euler angles and the parasitic yaw.

Convention (Li & Xu 2005, eq. 2): the platform is rotated first by the yaw ``phi`` about the
z axis, then by ``psi`` about the *fixed* x axis, then by ``theta`` about the *fixed* y axis,
so that ``R_BP = Ry(theta) @ Rx(psi) @ Rz(phi)`` (extrinsic ``'zxy'`` in scipy's notation,
angles ``[phi, psi, theta]``).

The three limb-plane constraints leave only ``(z, psi, theta)`` free. Summing them gives
``R_xy = R_yx``, i.e. ``qw * qz = 0`` for the unit quaternion (x, y, z, w): the physical
branch is ``qz = 0`` (a pure tilt about a horizontal axis), which in the Euler angles is

    ``phi = atan2(sin psi sin theta, cos psi + cos theta)``, in (-pi/2, pi/2),

(eq. 23). The other branch, ``phi + pi`` (``qw = 0``), is the platform turned half a turn
and is never chosen. The remaining two constraints fix the parasitic translation
``p_x = b (R_xx - R_yy) / 2``, ``p_y = -b R_yx`` (eqs. 21-22).

All functions here accept scalars or arrays of equal shape (broadcast), and are written
without scipy in the hot paths (trajectories of many samples); the tests compare them with
:class:`scipy.spatial.transform.Rotation`.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.shapes import FloatArray


def parasitic_yaw(psi, theta) -> FloatArray:
    """Yaw ``phi`` (rad) that the constraints impose for the tilts ``psi``, ``theta`` (rad)."""
    return np.arctan2(np.sin(psi) * np.sin(theta), np.cos(psi) + np.cos(theta))


def yaw_derivatives(psi, theta):
    """
    Compute the yaw and its first and second partial derivatives in (psi, theta).

    :returns: ``(phi, (phi_psi, phi_theta), (phi_psipsi, phi_psitheta, phi_thetatheta))``.
    """
    sp, cp, st, ct = np.sin(psi), np.cos(psi), np.sin(theta), np.cos(theta)
    first, second = yaw_partials(sp, cp, st, ct)
    return np.arctan2(sp * st, cp + ct), first, second


def yaw_partials(sp, cp, st, ct):
    """
    First and second partial derivatives of the yaw from the tilts' sines and cosines.

    ``phi = atan2(n, d)`` with ``n = sin(psi) sin(theta)``, ``d = cos(psi) + cos(theta)``.
    Arithmetic only, so arrays and Python floats both work (the single-sample path passes
    floats from :mod:`math`).

    :returns: ``((phi_psi, phi_theta), (phi_psipsi, phi_psitheta, phi_thetatheta))``.
    """
    n, d = sp * st, cp + ct
    n_p, n_t, n_pp, n_pt, n_tt = cp * st, sp * ct, -sp * st, cp * ct, -sp * st
    d_p, d_t, d_pp, d_tt = -sp, -st, -cp, -ct
    s = n * n + d * d
    g_p, g_t = n_p * d - n * d_p, n_t * d - n * d_t
    s_p, s_t = 2.0 * (n * n_p + d * d_p), 2.0 * (n * n_t + d * d_t)
    g_pp = n_pp * d - n * d_pp
    g_pt = n_pt * d + n_p * d_t - n_t * d_p
    g_tt = n_tt * d - n * d_tt
    ss = s * s
    return ((g_p / s, g_t / s),
            ((g_pp * s - g_p * s_p) / ss, (g_pt * s - g_p * s_t) / ss,
             (g_tt * s - g_t * s_t) / ss))


def euler_to_matrix(phi, psi, theta) -> FloatArray:
    """``R_BP = Ry(theta) Rx(psi) Rz(phi)``, shape ``(..., 3, 3)``."""
    sf, cf = np.sin(phi), np.cos(phi)
    sp, cp = np.sin(psi), np.cos(psi)
    st, ct = np.sin(theta), np.cos(theta)
    R = np.empty(np.broadcast(phi, psi, theta).shape + (3, 3))
    R[..., 0, 0] = ct * cf + sp * st * sf
    R[..., 0, 1] = -ct * sf + sp * st * cf
    R[..., 0, 2] = cp * st
    R[..., 1, 0] = cp * sf
    R[..., 1, 1] = cp * cf
    R[..., 1, 2] = -sp
    R[..., 2, 0] = -st * cf + ct * sp * sf
    R[..., 2, 1] = st * sf + ct * sp * cf
    R[..., 2, 2] = cp * ct
    return R


def matrix_to_euler(R) -> tuple:
    """
    Angles ``(phi, psi, theta)`` (rad) of ``R = Ry(theta) Rx(psi) Rz(phi)``.

    ``psi`` is in [-pi/2, pi/2]; the decomposition is singular at ``psi = +-pi/2``.
    """
    R = np.asarray(R, dtype=float)
    psi = np.arcsin(np.clip(-R[..., 1, 2], -1.0, 1.0))
    theta = np.arctan2(R[..., 0, 2], R[..., 2, 2])
    phi = np.arctan2(R[..., 1, 0], R[..., 1, 1])
    return phi, psi, theta


def tilt_quaternion(psi, theta) -> FloatArray:
    """
    Return the unit quaternion (x, y, z, w) of the constrained orientation (``z`` = 0).

    Computed through the rotation matrix and scipy (not a hot path).
    """
    R = euler_to_matrix(parasitic_yaw(psi, theta), psi, theta)
    q = Rotation.from_matrix(R).as_quat()
    return np.where(q[..., 3:4] < 0.0, -q, q)


def angular_velocity(psi, theta, phi, psi_d, theta_d, phi_d) -> FloatArray:
    """
    Angular velocity ``w_BP_B`` (rad/s) for Euler angle rates, shape ``(..., 3)``.

    ``w = theta_d e_y + psi_d Ry(theta) e_x + phi_d Ry(theta) Rx(psi) e_z``.
    """
    sp, cp, st, ct = np.sin(psi), np.cos(psi), np.sin(theta), np.cos(theta)
    return np.stack((psi_d * ct + phi_d * st * cp,
                     theta_d - phi_d * sp,
                     -psi_d * st + phi_d * ct * cp), axis=-1)


def angular_acceleration(psi, theta, phi, rates, accelerations) -> FloatArray:
    """
    Angular acceleration (rad/s^2) of P for Euler rates and accelerations.

    :param rates: ``(psi_d, theta_d, phi_d)``, rad/s.
    :param accelerations: ``(psi_dd, theta_dd, phi_dd)``, rad/s^2.
    """
    sp, cp, st, ct = np.sin(psi), np.cos(psi), np.sin(theta), np.cos(theta)
    pd, td, fd = rates
    pdd, tdd, fdd = accelerations
    return np.stack((
        pdd * ct - pd * td * st + fdd * st * cp + fd * (td * ct * cp - pd * st * sp),
        tdd - fdd * sp - fd * pd * cp,
        -pdd * st - pd * td * ct + fdd * ct * cp - fd * (td * st * cp + pd * ct * sp)),
        axis=-1)


def euler_rates_matrix(psi, theta) -> FloatArray:
    """Matrix E with ``w = E @ (psi_d, theta_d, phi_d)``, shape ``(..., 3, 3)``."""
    sp, cp, st, ct = np.sin(psi), np.cos(psi), np.sin(theta), np.cos(theta)
    E = np.zeros(np.broadcast(psi, theta).shape + (3, 3))
    E[..., 0, 0], E[..., 0, 2] = ct, st * cp
    E[..., 1, 1], E[..., 1, 2] = 1.0, -sp
    E[..., 2, 0], E[..., 2, 2] = -st, ct * cp
    return E


def constrained_position_xy(R, b: float) -> tuple:
    """Parasitic translation ``(p_x, p_y)`` (m) of a constrained orientation R (eqs. 21-22)."""
    return 0.5 * b * (R[..., 0, 0] - R[..., 1, 1]), -b * R[..., 1, 0]


def skew(w) -> FloatArray:
    """Cross-product matrices ``[w]x`` of vectors of shape ``(..., 3)``."""
    w = np.asarray(w, dtype=float)
    S = np.zeros(w.shape + (3,))
    S[..., 0, 1], S[..., 0, 2] = -w[..., 2], w[..., 1]
    S[..., 1, 0], S[..., 1, 2] = w[..., 2], -w[..., 0]
    S[..., 2, 0], S[..., 2, 1] = -w[..., 1], w[..., 0]
    return S
