# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse dynamics of the 3-PRS mechanism: actuator forces along a trajectory of ``(z, psi, theta)``.

Bodies: three sliders (point masses ``m_s`` on the rails), three legs (uniform slender rods of
mass ``m_l`` and length ``l``, rotational inertia ``m_l l^2 / 12`` about the centre of mass
at ``l / 2``, rotating about the normal of their limb plane) and the platform (mass ``m_p``
with centre of mass at P, inertia tensor ``I`` in P axes). Forces are returned as the force
of each actuator on its slider along ``d0_i`` (N; positive pushes the slider up the rail).

Models (``model`` argument):

* :data:`FULL` -- Lagrange's equations of the first kind in body coordinates: each limb in
  ``(d_i, phi_i)`` with its exact Lagrangian, the platform by Euler's equations, joined by
  the nine constraints ``B_i(limb) = B_i(platform)``. Their multipliers are the forces
  ``F_i`` of the platform on the legs at the spherical joints; the leg-angle and platform
  equations (9) give ``F_i``, the slider equations then give the actuator forces (the
  scheme of eqs. 62-64, with joint instead of distance constraints).
* :data:`FULL_VIRTUAL_WORK` -- the same bodies and inertia projected by the principle of
  virtual work through the Jacobians ``dd/dx``, ``dphi/dx`` and ``G = d(v, w)/dx_dot``: an
  independent formulation of the same model, used as a cross-check.
* :data:`SIMPLIFIED` -- section 4: the legs' rotational inertia is neglected and each leg's
  mass is split into halves at its ends, one on the slider (``m_s + m_l / 2``) and one at
  the spherical joint on the platform (three point masses ``m_l / 2`` at ``b e_i``, which
  add to the platform's mass and inertia), projected by virtual work (eq. 77) with the
  platform's full rigid-body motion (parasitic motion and gyroscopic term kept). The
  potential energy of a uniform leg is exactly that of its two half-masses, so the models
  agree in statics and differ only in inertia.
"""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.prs3.motion import DEFAULT_ROOTS, limb_jacobians, platform_motion
from stewart_ros.core.prs3.poses import coordinates_from_motion
from stewart_ros.core.shapes import FloatArray

FULL = 'full'
FULL_VIRTUAL_WORK = 'full_virtual_work'
SIMPLIFIED = 'simplified'
MODELS = (FULL, FULL_VIRTUAL_WORK, SIMPLIFIED)


class Prs3DynamicsError(ValueError):
    """Inverse dynamics that cannot be evaluated: unknown model, unreachable or singular pose."""


@dataclass(frozen=True)
class Prs3DynamicsResult:
    """
    Actuator forces along a trajectory of N samples.

    :ivar model: the model used.
    :ivar forces: actuator forces, shape (N, 3), N (NaN where not ``valid``).
    :ivar valid: bool (N,): every leg reaches and the mechanism is not singular.
    :ivar joint_forces: forces of the platform on the legs at ``B_i`` in B, shape (N, 3, 3),
        N, for :data:`FULL`; None otherwise.
    :ivar motion: the :class:`~stewart_ros.core.prs3.motion.Prs3Motion` of all bodies.
    """

    model: str
    forces: FloatArray
    valid: FloatArray
    joint_forces: FloatArray | None
    motion: object

    @property
    def power(self) -> FloatArray:
        """Actuator power ``sum_i f_i d_dot_i`` of each sample, W."""
        return np.einsum('ni,ni->n', self.forces, self.motion.slider_rates)


def _platform_wrench(geometry, m, mass, inertia_p):
    """Inertial minus gravity wrench of the platform: ``(m (a - g), I w_dot + w x I w)``."""
    inertia = np.einsum('nij,jk,nlk->nil', m.R, inertia_p, m.R)
    Iw = np.einsum('nij,nj->ni', inertia, m.omega)
    moment = np.einsum('nij,nj->ni', inertia, m.omega_dot) + np.cross(m.omega, Iw)
    return np.concatenate((mass * (m.acceleration - geometry.gravity), moment), axis=1)


def _limb_terms(geometry, m):
    """Left-hand sides ``(E_d, E_phi)`` of the limb Lagrange equations (inertia + gravity)."""
    ms, ml, leg = geometry.slider_mass, geometry.leg_mass, geometry.leg_length
    phi, dphi = m.leg_angles, m.leg_rates
    sin_ap, cos_ap = np.sin(geometry.rail_angle - phi), np.cos(geometry.rail_angle - phi)
    m12 = 0.5 * ml * leg * sin_ap
    g_d0 = geometry.rail_directions @ geometry.gravity                    # (3,)
    du_z = np.cos(phi) * geometry.gravity[2]
    g_du = np.sin(phi) * (geometry.radial @ geometry.gravity) + du_z      # g . du/dphi
    e_d = ((ms + ml) * m.slider_accelerations + m12 * m.leg_accelerations
           - 0.5 * ml * leg * cos_ap * dphi * dphi - (ms + ml) * g_d0)
    e_phi = (m12 * m.slider_accelerations + ml * leg * leg / 3.0 * m.leg_accelerations
             - 0.5 * ml * leg * g_du)
    return e_d, e_phi


def _solve_where(A, b, valid, *, rcond: float = 1e-12):
    """
    Solve ``A x = b`` batch-wise where ``valid``; NaN elsewhere and where A is singular.

    When the batched solve meets an exactly singular matrix, the samples whose smallest
    singular value is below ``rcond`` times the largest are left NaN and the rest solved.
    """
    x = np.full(b.shape, np.nan)
    idx = np.flatnonzero(valid)
    if idx.size == 0:
        return x
    try:
        x[idx] = np.linalg.solve(A[idx], b[idx][:, :, None])[:, :, 0]
    except np.linalg.LinAlgError:
        s = np.linalg.svd(A[idx], compute_uv=False)
        ok = s[:, -1] > rcond * s[:, 0]
        x[idx[ok]] = np.linalg.solve(A[idx[ok]], b[idx[ok]][:, :, None])[:, :, 0]
    return x


def _full_multipliers(geometry, m):
    """Actuator forces and joint forces of the full model by its Lagrange multipliers."""
    n = m.x.shape[0]
    e_d, e_phi = _limb_terms(geometry, m)
    wrench = _platform_wrench(geometry, m, geometry.platform_mass, geometry.platform_inertia)
    phi = m.leg_angles
    du = (np.sin(phi)[:, :, None] * geometry.radial
          + np.cos(phi)[:, :, None] * np.array([0.0, 0.0, 1.0]))         # (N, 3, 3)
    r = m.joints - m.position[:, None, :]
    A = np.zeros((n, 9, 9))
    rhs = np.empty((n, 9))
    eye = np.eye(3)
    for i in range(3):
        cols = slice(3 * i, 3 * i + 3)
        A[:, i, cols] = geometry.leg_length * du[:, i]                  # leg-angle equations
        A[:, 3:6, cols] = eye                                           # sum F_i = -m (a - g)
        A[:, 6:9, cols] = np.cross(r[:, i, None, :], eye[None, :, :]).transpose(0, 2, 1)
    rhs[:, :3] = e_phi
    rhs[:, 3:] = -wrench
    valid = np.all(np.isfinite(A), axis=(1, 2)) & np.all(np.isfinite(rhs), axis=1)
    F = _solve_where(A, rhs, valid).reshape(n, 3, 3)
    forces = e_d - np.einsum('nij,ij->ni', F, geometry.rail_directions)
    return forces, F, valid & np.all(np.isfinite(forces), axis=1)


def _virtual_work(geometry, m, e_d, e_phi, wrench):
    """``f = E_d + J_d^-T (J_phi^T E_phi + G^T W)`` for N samples."""
    J_d, J_phi = limb_jacobians(m, geometry)
    gen = np.einsum('nki,nk->ni', m.twist_matrix, wrench)
    if e_phi is not None:
        gen = gen + np.einsum('nki,nk->ni', J_phi, e_phi)
    valid = np.all(np.isfinite(J_d), axis=(1, 2)) & np.all(np.isfinite(gen), axis=1)
    forces = e_d + _solve_where(np.transpose(J_d, (0, 2, 1)), gen, valid)
    return forces, valid & np.all(np.isfinite(forces), axis=1)


def lumped_platform_inertia(geometry) -> tuple:
    """Mass (kg) and inertia (P axes, kg m^2) of the platform with the three half-legs."""
    half = 0.5 * geometry.leg_mass
    extra = sum(half * (np.dot(p, p) * np.eye(3) - np.outer(p, p))
                for p in geometry.platform_points)
    return geometry.platform_mass + 3.0 * half, geometry.platform_inertia + extra


def inverse_dynamics_trajectory(geometry, model: str, x, x_dot, x_ddot, *,
                                roots=DEFAULT_ROOTS) -> Prs3DynamicsResult:
    """
    Actuator forces for N samples of ``x = (z, psi, theta)`` and its derivatives.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param model: :data:`FULL`, :data:`FULL_VIRTUAL_WORK` or :data:`SIMPLIFIED`.
    :param x: shape (N, 3), m and rad.
    :param x_dot: shape (N, 3), m/s and rad/s.
    :param x_ddot: shape (N, 3), m/s^2 and rad/s^2.
    :param roots: root of eq. 30 for each leg.
    :raises Prs3DynamicsError: for an unknown model.
    """
    if model not in MODELS:
        raise Prs3DynamicsError(f'model: unknown model {model!r}, expected one of {MODELS}')
    m = platform_motion(geometry, x, x_dot, x_ddot, roots=roots)
    joint_forces = None
    if model == FULL:
        forces, joint_forces, valid = _full_multipliers(geometry, m)
    elif model == FULL_VIRTUAL_WORK:
        e_d, e_phi = _limb_terms(geometry, m)
        wrench = _platform_wrench(geometry, m, geometry.platform_mass,
                                  geometry.platform_inertia)
        forces, valid = _virtual_work(geometry, m, e_d, e_phi, wrench)
    else:
        ms = geometry.slider_mass + 0.5 * geometry.leg_mass
        g_d0 = geometry.rail_directions @ geometry.gravity
        e_d = ms * (m.slider_accelerations - g_d0)
        mass, inertia = lumped_platform_inertia(geometry)
        forces, valid = _virtual_work(geometry, m, e_d, None,
                                      _platform_wrench(geometry, m, mass, inertia))
    valid &= np.all(np.isfinite(forces), axis=1)
    forces = np.where(valid[:, None], forces, np.nan)
    return Prs3DynamicsResult(model, forces, valid, joint_forces, m)


def inverse_dynamics(geometry, model: str, x, x_dot, x_ddot, *,
                     roots=DEFAULT_ROOTS) -> FloatArray:
    """
    Actuator forces (N, shape (3,)) for one sample ``(x, x_dot, x_ddot)``.

    :raises Prs3DynamicsError: for an unknown model, or when a leg cannot reach or the
        mechanism is singular at ``x``.
    """
    result = inverse_dynamics_trajectory(geometry, model, x, x_dot, x_ddot, roots=roots)
    if not result.valid[0]:
        reach = result.motion.reachable[0]
        reason = ('legs cannot reach: ' + ', '.join(
            geometry.leg_names[i] for i in np.flatnonzero(~reach))) if not np.all(reach) \
            else 'the mechanism is singular'
        raise Prs3DynamicsError(f'x = {np.round(np.asarray(x, float), 6).tolist()}: {reason}')
    return result.forces[0]


def inverse_dynamics_from_motion(geometry, model: str, position, quaternion, twist,
                                 acceleration, *, roots=DEFAULT_ROOTS) -> FloatArray:
    """
    Actuator forces (N, shape (3,)) for a full pose, twist and acceleration of the platform.

    The input is a MultiDOFJointTrajectory point: position (m) and quaternion x, y, z, w of
    P in B, twist ``(v, w)`` and acceleration ``(a, w_dot)`` of the platform origin in B.
    Only the height, the tilts and their derivatives are used; the parasitic components
    follow from the constraints (:func:`~stewart_ros.core.prs3.poses.coordinates_from_motion`).

    :raises Prs3DynamicsError: as :func:`inverse_dynamics`.
    """
    x, x_dot, x_ddot = coordinates_from_motion(position, quaternion, twist, acceleration)
    return inverse_dynamics(geometry, model, x, x_dot, x_ddot, roots=roots)
