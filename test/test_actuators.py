# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Simulated actuators against the analytic first-order step response."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

from stewart_ros.sim.actuators import ActuatorBank, ActuatorParams


def test_step_response_is_exponential():
    bank = ActuatorBank([0.5], [0.4], [0.8], ActuatorParams(time_constant=0.05,
                                                            max_rate=math.inf))
    bank.set_command([0.6])
    dt = 0.001
    for k in range(1, 201):
        bank.step(dt)
        expected = 0.6 - 0.1 * math.exp(-k * dt / 0.05)
        assert bank.position[0] == pytest.approx(expected, abs=1e-12)


def test_rate_limit_and_hard_stops():
    bank = ActuatorBank([0.5, 0.5], [0.4, 0.4], [0.8, 0.8],
                        ActuatorParams(time_constant=0.0, max_rate=0.1))
    bank.set_command([0.9, 0.45])
    for _ in range(10):
        bank.step(0.01)
    assert_allclose(bank.position, [0.51, 0.49], atol=1e-12)
    assert_allclose(bank.velocity, [0.1, -0.1], atol=1e-9)
    for _ in range(1000):
        bank.step(0.01)
    assert_allclose(bank.position, [0.8, 0.45])
    assert bank.at_stop.tolist() == [True, False]


def test_noise_statistics_and_seed():
    params = ActuatorParams(noise_std=1e-4)
    a = ActuatorBank([0.5] * 6, [0.4] * 6, [0.8] * 6, params, seed=3)
    b = ActuatorBank([0.5] * 6, [0.4] * 6, [0.8] * 6, params, seed=3)
    samples = np.array([a.measure()[0] for _ in range(4000)])
    assert_allclose(samples.mean(), 0.5, atol=5e-6)
    assert samples.std() == pytest.approx(1e-4, rel=0.05)
    assert_allclose(b.measure()[0], samples[0])


def test_invalid_parameters_and_commands():
    with pytest.raises(ValueError, match='time_constant'):
        ActuatorParams(time_constant=-1.0)
    with pytest.raises(ValueError, match='max_rate'):
        ActuatorParams(max_rate=0.0)
    bank = ActuatorBank([0.5] * 3, [0.4] * 3, [0.8] * 3, ActuatorParams())
    with pytest.raises(ValueError, match='expected 3 finite commands'):
        bank.set_command([0.5, math.nan, 0.5])
