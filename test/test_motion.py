# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The demo/test motion: twists and accelerations against finite differences."""

import numpy as np
from numpy.testing import assert_allclose
from scipy.spatial.transform import Rotation

from stewart_ros.sim.motion import demo_motion


def test_twist_and_acceleration_match_finite_differences():
    motion = demo_motion([0.0, 0.0, 0.55], scale=3.0)
    h = 1e-5
    for t in np.linspace(0.0, 4.0, 9):
        s, sp, sm = motion.sample(t), motion.sample(t + h), motion.sample(t - h)
        assert_allclose(s.twist[:3], (sp.position - sm.position) / (2 * h), atol=1e-8)
        R, Rp, Rm = (Rotation.from_quat(x.quaternion) for x in (s, sp, sm))
        # w in the base frame: R(t + h) = exp(w h) R(t).
        omega = (Rp * Rm.inv()).as_rotvec() / (2 * h)
        assert_allclose(s.twist[3:], omega, atol=1e-8)
        assert_allclose(s.acceleration, (sp.twist - sm.twist) / (2 * h), atol=1e-6)
        assert abs(np.linalg.norm(s.quaternion) - 1.0) < 1e-12
        assert R.magnitude() < 0.5
