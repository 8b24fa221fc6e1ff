# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Orientations as rotation vectors about an anchor, with their angular velocity and acceleration.

A move plans the orientation as ``R(t) = exp([r(t)]x) R0``: ``r`` is a rotation vector
(rad) expressed in the fixed frame, turning the anchor orientation ``R0``. Its angular
velocity and acceleration (fixed frame) are, with the left Jacobian of SO(3)
``J(r) = I + a(t) [r]x + b(t) [r]x^2``, ``t = |r|``, ``a = (1 - cos t) / t^2``,
``b = (t - sin t) / t^3``:

    ``w = J(r) r_dot``,
    ``w_dot = J(r) r_ddot + (r . r_dot) (a'/t (r x r_dot) + b'/t (r x (r x r_dot)))
    + b (r_dot x (r x r_dot))``.

At ``r = 0`` these are ``w = r_dot`` and ``w_dot = r_ddot``, so a move re-anchored at the
current orientation starts from ``r = 0, r_dot = w, r_ddot = w_dot`` without a jump; along
a fixed axis (``r x r_dot = 0``) they hold everywhere. ``|J(r) x| <= |x|`` for every ``x``
(the singular values of ``J`` are 1 and ``2 sin(t/2) / t``), so ``|w| <= |r_dot|``.

Vectors are 3-sequences and quaternions 4-sequences (x, y, z, w) of components; the
functions use arithmetic only, so the components may be floats (one sample, the command
cycle) or equal-shape numpy arrays (N samples, the pre-check of a move): one formula serves
both. Near ``t = 0`` the coefficients ``a, b, a'/t, b'/t`` come from their Taylor series,
whose closed forms cancel.
"""

import math

import numpy as np

#: Below this angle (rad) the coefficients come from their series (truncation < 1e-16).
SERIES_ANGLE = 0.2


def cross(a, b) -> tuple:
    """Cross product of two 3-vectors of components."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def quaternion_product(a, b) -> tuple:
    """Hamilton product ``a * b`` of two quaternions (x, y, z, w)."""
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
            aw * bw - ax * bx - ay * by - az * bz)


def conjugate(q) -> tuple:
    """Conjugate (the inverse of a unit quaternion)."""
    return (-q[0], -q[1], -q[2], q[3])


def rotate(q, v) -> tuple:
    """Rotate the vector ``v`` by the unit quaternion ``q`` (x, y, z, w)."""
    qx, qy, qz, qw = q
    vx, vy, vz = v
    # t = 2 q_v x v; v' = v + w t + q_v x t
    tx, ty, tz = (2.0 * (qy * vz - qz * vy), 2.0 * (qz * vx - qx * vz),
                  2.0 * (qx * vy - qy * vx))
    return (vx + qw * tx + qy * tz - qz * ty, vy + qw * ty + qz * tx - qx * tz,
            vz + qw * tz + qx * ty - qy * tx)


def _series(t2) -> tuple:
    """Taylor series of ``(a, b, a'/t, b'/t)`` in ``t2 = t^2`` (floats or arrays)."""
    return (0.5 - t2 * (1 / 24 - t2 * (1 / 720 - t2 * (1 / 40320 - t2 / 3628800))),
            1 / 6 - t2 * (1 / 120 - t2 * (1 / 5040 - t2 * (1 / 362880 - t2 / 39916800))),
            -1 / 12 + t2 * (1 / 180 - t2 * (1 / 6720 - t2 * (1 / 453600 - t2 / 47900160))),
            -1 / 60 + t2 * (1 / 1260 - t2 * (1 / 60480
                                             - t2 * (1 / 4989600 - t2 / 622702080))))


def _closed_form(t2, t, sin, cos) -> tuple:
    """Compute ``(a, b, a'/t, b'/t)`` in closed form (``sin``, ``cos``: math or numpy)."""
    s, c = sin(t), cos(t)
    t3 = t2 * t
    return ((1.0 - c) / t2, (t - s) / t3, (t * s - 2.0 * (1.0 - c)) / (t2 * t2),
            (3.0 * s - 2.0 * t - t * c) / (t3 * t2))


def _coefficients(t2: float) -> tuple:
    t = math.sqrt(t2)
    return _series(t2) if t < SERIES_ANGLE else _closed_form(t2, t, math.sin, math.cos)


def _coefficient_arrays(t2) -> tuple:
    t = np.sqrt(t2)
    small = t < SERIES_ANGLE
    if small.all():
        return _series(t2)
    out = [np.empty_like(t) for _ in range(4)]
    for k, v in enumerate(_series(t2[small])):
        out[k][small] = v
    big = ~small
    for k, v in enumerate(_closed_form(t2[big], t[big], np.sin, np.cos)):
        out[k][big] = v
    return tuple(out)


def _angular(r, r_dot, r_ddot, coefficients) -> tuple:
    rx, ry, rz = r
    dx, dy, dz = r_dot
    ex, ey, ez = r_ddot
    a, b, ap, bp = coefficients(rx * rx + ry * ry + rz * rz)
    (c1x, c1y, c1z) = c1 = cross(r, r_dot)
    c2x, c2y, c2z = cross(r, c1)
    (f1x, f1y, f1z) = f1 = cross(r, r_ddot)
    f2x, f2y, f2z = cross(r, f1)
    gx, gy, gz = cross(r_dot, c1)
    k = rx * dx + ry * dy + rz * dz
    ka, kb = k * ap, k * bp
    return ((dx + a * c1x + b * c2x, dy + a * c1y + b * c2y, dz + a * c1z + b * c2z),
            (ex + a * f1x + b * f2x + ka * c1x + kb * c2x + b * gx,
             ey + a * f1y + b * f2y + ka * c1y + kb * c2y + b * gy,
             ez + a * f1z + b * f2z + ka * c1z + kb * c2z + b * gz))


def angular_motion(r, r_dot, r_ddot) -> tuple:
    """
    Angular velocity and acceleration of ``exp([r]x) R0``, one sample (floats).

    :param r: rotation vector, rad.
    :param r_dot: its rate, rad/s.
    :param r_ddot: its second derivative, rad/s^2.
    :returns: ``(w, w_dot)`` as 3-tuples, rad/s and rad/s^2, in the frame of ``r``.
    """
    return _angular(r, r_dot, r_ddot, _coefficients)


def angular_motions(r, r_dot, r_ddot) -> tuple:
    """:func:`angular_motion` of N samples: components are arrays of shape (N,)."""
    return _angular(r, r_dot, r_ddot, _coefficient_arrays)


def quaternions_from_rotation_vectors(r) -> tuple:
    """Compute the unit quaternions (x, y, z, w) of N rotation vectors (components (N,))."""
    t2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
    t = np.sqrt(t2)
    small = t < 1e-4
    k = 0.5 - t2 / 48.0 + t2 * t2 / 3840.0
    if not small.all():
        k = np.where(small, k, np.sin(0.5 * t) / np.where(small, 1.0, t))
    return k * r[0], k * r[1], k * r[2], np.cos(0.5 * t)


def columns(a) -> tuple:
    """
    Components of the rows of ``a`` (shape (N, k)) as k contiguous arrays of shape (N,).

    A tuple (already components) is returned as it is.
    """
    if isinstance(a, tuple):
        return a
    return tuple(np.ascontiguousarray(np.asarray(a, dtype=float).T))


def rows(components) -> np.ndarray:
    """
    Stack components (arrays of shape (N,), or floats) into rows, shape (N, k).

    The result is the transpose of a contiguous (k, N) array, so :func:`columns` of it
    copies nothing.
    """
    n = max((np.shape(c)[0] for c in components if np.ndim(c)), default=1)
    return np.stack([np.broadcast_to(c, (n,)) for c in components]).T
