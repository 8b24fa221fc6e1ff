# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Test trajectories of the paper's simulations, as ``(x, x_dot, x_ddot)`` in ``(z, psi, theta)``.

Case 1 (section 3.5) is a vertical line at constant speed. Case 2 is a helix traced by the
platform centre, ``p_x = r sin(eta t)``, ``p_y = r cos(eta t)``, ``z = z0 + h t / T``
(eq. 71). Since ``p_x`` and ``p_y`` are parasitic, the helix is reached by tilting: with the
constrained quaternion ``(q_x, q_y, 0, q_w)``, eqs. 21-22 read
``p_x + i p_y = b (q_x - i q_y)^2``, so the platform is tilted by the constant angle
``sigma`` with ``sin^2(sigma / 2) = r / b`` (``cos sigma = 1 - 2 r / b``, as in the paper)
about a horizontal axis at the azimuth ``kappa = eta t / 2 - pi / 4`` (the paper's
eqs. 65-67 give a different phase). The Euler angles and their derivatives follow from
``R = Rz(kappa) Rx(sigma) Rz(-kappa)``, ``w = kappa_dot (e_z - R e_z)``.
"""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.prs3.poses import coordinates_from_motion


def vertical_line(t, *, z0: float, speed: float) -> tuple:
    """``z = z0 + speed t`` with level platform; returns ``(x, x_dot, x_ddot)``, (N, 3) each."""
    t = np.asarray(t, dtype=float).reshape(-1)
    x = np.zeros((t.size, 3))
    x[:, 0] = z0 + speed * t
    xd = np.zeros_like(x)
    xd[:, 0] = speed
    return x, xd, np.zeros_like(x)


def helix(geometry, t, *, z0: float, radius: float, pitch: float, period: float,
          eta: float) -> tuple:
    """
    Coordinates that make the platform centre trace the helix of eq. 71.

    :param t: times, s.
    :param z0: start height, m.
    :param radius: helix radius r (m), at most the platform radius.
    :param pitch: rise h per ``period``, m.
    :param period: T, s.
    :param eta: angular frequency, rad/s.
    :returns: ``(x, x_dot, x_ddot)``, shape (N, 3) each.
    """
    t = np.asarray(t, dtype=float).reshape(-1)
    sigma = 2.0 * np.arcsin(np.sqrt(radius / geometry.platform_radius))
    kappa, kappa_d = 0.5 * eta * t - 0.25 * np.pi, 0.5 * eta
    rot = Rotation.from_euler('ZXZ', np.column_stack(
        (kappa, np.full_like(t, sigma), -kappa)))
    R = rot.as_matrix()
    ez = np.array([0.0, 0.0, 1.0])
    Rez = R[:, :, 2]
    w = kappa_d * (ez - Rez)
    w_dot = -kappa_d * np.cross(w, Rez)
    out = [], [], []
    for k in range(t.size):
        z, zd = z0 + pitch * t[k] / period, pitch / period
        px = radius * np.sin(eta * t[k])
        py = radius * np.cos(eta * t[k])
        xk, xdk, xddk = coordinates_from_motion(
            (px, py, z), rot[k].as_quat(), np.r_[0.0, 0.0, zd, w[k]],
            np.r_[0.0, 0.0, 0.0, w_dot[k]])
        for lst, v in zip(out, (xk, xdk, xddk)):
            lst.append(v)
    return tuple(np.array(v) for v in out)
