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

from stewart_ros.core.prs3.motion import platform_motion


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
        positions, quaternions, twists, accelerations = self.samples([t])
        return MotionSample(t, positions[0], quaternions[0], twists[0], accelerations[0])

    def coordinates(self, times) -> tuple:
        """
        Evaluate the six coordinates ``(x, y, z, roll, pitch, yaw)`` and two derivatives.

        :param times: N times, s.
        :returns: three arrays of shape (N, 6), m and rad (per s, per s^2).
        """
        t = np.asarray(times, dtype=float).reshape(-1, 1)
        a = np.asarray(self.amplitude, float)
        w = 2.0 * np.pi * np.asarray(self.frequency, float)
        arg = w * t + np.asarray(self.phase, float)
        sine = np.sin(arg)
        return (np.asarray(self.centre, float) + a * sine, a * w * np.cos(arg),
                -a * w * w * sine)

    def samples(self, times) -> tuple:
        """
        Evaluate the motion at N times (s), at once.

        :returns: ``(positions (N, 3), quaternions (N, 4), twists (N, 6), accelerations
            (N, 6))``, as the fields of :class:`MotionSample`.
        """
        q, qd, qdd = self.coordinates(times)
        Rz = Rotation.from_euler('z', q[:, 5:6]).as_matrix()
        Rzy = Rz @ Rotation.from_euler('y', q[:, 4:5]).as_matrix()
        ez, ey, ex = np.array([0.0, 0.0, 1.0]), Rz[:, :, 1], Rzy[:, :, 0]
        roll_rate, pitch_rate, yaw_rate = qd[:, 3:4], qd[:, 4:5], qd[:, 5:6]
        w_zy = yaw_rate * ez + pitch_rate * ey          # angular velocity of the Rz Ry part
        omega = w_zy + roll_rate * ex
        omega_dot = (qdd[:, 5:6] * ez + qdd[:, 4:5] * ey
                     + pitch_rate * np.cross(yaw_rate * ez, ey)
                     + qdd[:, 3:4] * ex + roll_rate * np.cross(w_zy, ex))
        R = Rzy @ Rotation.from_euler('x', q[:, 3:4]).as_matrix()
        return (q[:, :3], Rotation.from_matrix(R).as_quat(), np.c_[qd[:, :3], omega],
                np.c_[qdd[:, :3], omega_dot])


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


def demo_trajectory(mechanism, times, *, scale: float = 1.0) -> tuple:
    """
    Sample the demo motion about the home pose of a mechanism at N times.

    A hexapod follows :func:`demo_motion` in all six coordinates. A 3-PRS has three
    (:mod:`stewart_ros.core.prs3.motion`): its height and the two tilts ``psi``, ``theta``
    follow the demo motion's z, roll and pitch, and its x, y and yaw are the parasitic
    motion they force, with their exact rates and accelerations.

    :param mechanism: the mechanism of a params file.
    :param times: N times, s.
    :param scale: multiplies every amplitude.
    :returns: ``(positions (N, 3), quaternions (N, 4), twists (N, 6), accelerations
        (N, 6))``: poses of the platform in the base frame, twists of its origin and their
        derivatives.
    """
    geometry = mechanism.geometry
    motion = demo_motion(geometry.home_position, scale=scale)
    if not mechanism.has_parasitic_motion:
        return motion.samples(times)
    q, qd, qdd = motion.coordinates(times)
    state = platform_motion(geometry, q[:, 2:5], qd[:, 2:5], qdd[:, 2:5], with_limbs=False)
    return (state.position, Rotation.from_matrix(state.R).as_quat(),
            np.c_[state.velocity, state.omega], np.c_[state.acceleration, state.omega_dot])
