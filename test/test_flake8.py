# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Code style under the ament flake8 rules (99 columns, single quotes)."""

from ament_flake8.main import main_with_errors
import pytest


@pytest.mark.flake8
@pytest.mark.linter
def test_flake8():
    rc, errors = main_with_errors(argv=[])
    assert rc == 0, f'Found {len(errors)} code style errors / warnings:\n' + '\n'.join(errors)
