# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Benchmarks that print figures next to baselines measured in the same run."""
