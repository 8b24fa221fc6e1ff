# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Smooth 6-DOF test and demo motions with exact twists and accelerations.

:class:`SineMotion` moves the platform origin along ``p(t) = p0 + A sin(2 pi f t + phase)``
per axis and turns it by ``R(t) = Rz(yaw) Ry(pitch) Rx(roll)`` (base-fixed z, y, x axes)
with each angle a sine of its own. The angular velocity and acceleration in the base frame
follow from the composition exactly, so the motion can drive the dynamics and check the
kinematics without finite differences.
"""

from dataclasses import dataclass
import math

import numpy as np
from scipy.spatial.transform import Rotation


@dataclass(frozen=True)
class MotionSample:
    """
    State of the platform at one time, all in the base frame.

    :ivar t: time, s.
    :ivar position: platform origin, m.
    :ivar quaternion: orientation x, y, z, w.
    :ivar twist: (v, w) of the platform origin, m/s and rad/s.
    :ivar acceleration: (dv/dt, dw/dt), m/s^2 and rad/s^2.
    """

    t: float
    position: np.ndarray
    quaternion: np.ndarray
    twist: np.ndarray
    acceleration: np.ndarray


@dataclass(frozen=True)
class SineMotion:
    """
    Sinusoidal motion about a centre pose.

    :ivar centre: (x, y, z, roll, pitch, yaw), m and rad.
    :ivar amplitude: six amplitudes, m and rad.
    :ivar frequency: six frequencies, Hz.
    :ivar phase: six phases, rad.
    """

    centre: tuple
    amplitude: tuple
    frequency: tuple
    phase: tuple = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0)

    def sample(self, t: float) -> MotionSample:
        """Evaluate the motion at time ``t`` (s)."""
        c, a = np.asarray(self.centre, float), np.asarray(self.amplitude, float)
        w = 2.0 * np.pi * np.asarray(self.frequency, float)
        arg = w * t + np.asarray(self.phase, float)
        q = c + a * np.sin(arg)
        qd = a * w * np.cos(arg)
        qdd = -a * w * w * np.sin(arg)
        roll, pitch, yaw = q[3:]
        Rz = Rotation.from_euler('z', yaw).as_matrix()
        Rzy = Rz @ Rotation.from_euler('y', pitch).as_matrix()
        ez, ey, ex = np.array([0.0, 0.0, 1.0]), Rz[:, 1], Rzy[:, 0]
        w_zy = qd[5] * ez + qd[4] * ey          # angular velocity of the Rz Ry part
        omega = w_zy + qd[3] * ex
        omega_dot = (qdd[5] * ez + qdd[4] * ey + qd[4] * np.cross(qd[5] * ez, ey)
                     + qdd[3] * ex + qd[3] * np.cross(w_zy, ex))
        R = Rzy @ Rotation.from_euler('x', roll).as_matrix()
        return MotionSample(t, q[:3], Rotation.from_matrix(R).as_quat(),
                            np.r_[qd[:3], omega], np.r_[qdd[:3], omega_dot])


def demo_motion(home_position, *, scale: float = 1.0) -> SineMotion:
    """
    Build a gentle 6-DOF motion about a home position (a few cm and degrees).

    Every phase is 0 or pi, so the motion starts at the home pose.

    :param home_position: centre of the motion, m.
    :param scale: multiplies every amplitude (1.0: +-2 cm, +-3 degrees or so).
    """
    x, y, z = (float(v) for v in home_position)
    return SineMotion(centre=(x, y, z, 0.0, 0.0, 0.0),
                      amplitude=tuple(scale * v for v in (0.02, 0.02, 0.015, 0.05, 0.05,
                                                          0.06)),
                      frequency=(0.5, 0.35, 0.8, 0.6, 0.45, 0.3),
                      phase=(0.0, math.pi, 0.0, math.pi, 0.0, math.pi))
