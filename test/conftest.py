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


#: Test modules that run the package as installed (console scripts, shipped params files,
#: processes started and signalled): marked ``installed``, the set that CI runs again from a
#: colcon install tree (``scripts/colcon_check -m installed``).
INSTALLED_PACKAGE_MODULES = frozenset({
    'test_bringup', 'test_cli_hostile', 'test_configs', 'test_shutdown', 'test_two_process',
})


def pytest_collection_modifyitems(config, items):
    """Mark the tests of :data:`INSTALLED_PACKAGE_MODULES` ``installed``."""
    for item in items:
        if item.module is not None and item.module.__name__ in INSTALLED_PACKAGE_MODULES:
            item.add_marker(pytest.mark.installed)


@pytest.fixture
def rng():
    """Return a seeded generator (each test gets the same sequence)."""
    return np.random.default_rng(20261214)
