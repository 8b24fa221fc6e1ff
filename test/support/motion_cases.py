# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Helpers of the motion-layer tests: generators from shipped configs, streams, transforms."""

import numpy as np
from scipy.spatial.transform import Rotation

from stewart_ros.core.motion.moves import IDLE, MotionGenerator
from stewart_ros.core.motion.params import motion_config_from_parameters
from stewart_ros.core.registry import mechanism_from_file


def make_generator(config_file, **params) -> MotionGenerator:
    """Build a motion generator of a shipped config with motion parameters ``params``."""
    mechanism = mechanism_from_file(config_file)
    return MotionGenerator(mechanism, motion_config_from_parameters(
        params, len(mechanism.actuator_names)))


def run(gen, limit: int = 200000) -> list:
    """Step until idle; return the setpoints of the cycles."""
    out = []
    for _ in range(limit):
        out.append(gen.step())
        if out[-1].state == IDLE:
            return out
    raise AssertionError('the motion did not end')


def homogeneous(p, q) -> np.ndarray:
    """4x4 transform of a pose, from scipy (independent of the code under test)."""
    M = np.eye(4)
    M[:3, :3] = Rotation.from_quat(q).as_matrix()
    M[:3, 3] = p
    return M
