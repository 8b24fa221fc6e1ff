# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Shared fixtures: an isolated ROS environment and a seeded random generator."""

import os

import numpy as np
import pytest

from support.mechanisms import ROOT

# Keep DDS on loopback and every test run on its own domain and log folder.
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(100 + os.getpid() % 100))
os.environ.setdefault('ROS_LOG_DIR', str(ROOT / 'build' / 'ros_log'))


@pytest.fixture
def rng():
    """Return a seeded generator (each test gets the same sequence)."""
    return np.random.default_rng(20261214)
