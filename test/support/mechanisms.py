# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Shipped configs, random geometries and the adapter of a geometry, for the tests."""

import math
from pathlib import Path

import numpy as np

from stewart_ros.core.hexapod.geometry import make_stewart_geometry, StewartGeometry
from stewart_ros.core.hexapod.mechanism import StewartMechanism
from stewart_ros.core.prs3.mechanism import Prs3Mechanism

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / 'config'
DATA_DIR = ROOT / 'test' / 'data'


def mechanism_of(geometry):
    """Return the adapter of a hexapod or a 3-PRS geometry (what the suite's services take)."""
    if isinstance(geometry, StewartGeometry):
        return StewartMechanism(geometry)
    return Prs3Mechanism(geometry)


def random_geometry(rng, *, six_three=False, coplanar=False):
    """
    Build a random, non-symmetric hexapod with limits wide enough for its home pose.

    Base joints on a perturbed circle of radius about 0.5 m (heights up to 0.1 m unless
    coplanar), platform joints about 0.3 m; home pose 0.6 m above the base.
    """
    angles = np.sort(rng.uniform(0.0, 2 * math.pi, 6))
    radius = rng.uniform(0.4, 0.6, 6)
    b = np.c_[radius * np.cos(angles), radius * np.sin(angles),
              np.zeros(6) if coplanar else rng.uniform(-0.05, 0.05, 6)]
    n = 3 if six_three else 6
    pa = np.sort(rng.uniform(0.0, 2 * math.pi, n)) + angles[0]
    pr = rng.uniform(0.2, 0.35, n)
    a = np.c_[pr * np.cos(pa), pr * np.sin(pa), rng.uniform(-0.03, 0.03, n)]
    if six_three:
        a = np.repeat(a, 2, axis=0)
    home = np.r_[rng.normal(0.0, 0.02, 2), 0.6, 0.0, 0.0, 0.0, 1.0]
    lengths = np.linalg.norm(home[:3] + a - b, axis=1)
    return make_stewart_geometry(
        base_joints=b.ravel(), platform_joints=a.ravel(), leg_min_length=lengths - 0.25,
        leg_max_length=lengths + 0.25, home_pose=home)
