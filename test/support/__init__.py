# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Helpers shared by the tests (no tests here): configs, messages, harnesses, references."""
