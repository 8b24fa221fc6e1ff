# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Vectorised sampling of Ruckig trajectories against Ruckig's own ``at_time``."""

import numpy as np
import pytest
import ruckig

from stewart_ros.core.motion.ruckig_sampling import sample_with_at_time, SampledTrajectory


def random_trajectory(rng, *, moving, interface, synchronization, dofs=6):
    otg = ruckig.Ruckig(dofs, 1e-3)
    inp = ruckig.InputParameter(dofs)
    inp.current_position = list(rng.normal(0.0, 0.05, dofs))
    # a moving start beyond the bounds makes Ruckig brake first (the brake phases)
    inp.current_velocity = list(rng.normal(0.0, 0.08, dofs) * moving)
    inp.current_acceleration = list(rng.normal(0.0, 0.5, dofs) * moving)
    inp.target_position = list(rng.normal(0.0, 0.05, dofs))
    inp.max_velocity = list(0.1 * rng.uniform(0.2, 1.0, dofs))
    inp.max_acceleration = list(rng.uniform(0.2, 1.0, dofs))
    inp.max_jerk = list(10.0 * rng.uniform(0.2, 1.0, dofs))
    inp.synchronization = synchronization
    inp.control_interface = interface
    inp.duration_discretization = ruckig.DurationDiscretization.Discrete
    traj = ruckig.Trajectory(dofs)
    assert otg.calculate(inp, traj) == ruckig.Result.Working
    return traj


@pytest.mark.parametrize('interface', [ruckig.ControlInterface.Position,
                                       ruckig.ControlInterface.Velocity])
@pytest.mark.parametrize('synchronization', [ruckig.Synchronization.Phase,
                                             ruckig.Synchronization.Time])
@pytest.mark.parametrize('moving', [0.0, 1.0])
def test_vectorised_sampling_equals_at_time(interface, synchronization, moving):
    position = interface == ruckig.ControlInterface.Position
    rng = np.random.default_rng(int(moving) + 2 * int(position))
    braked = 0
    for _ in range(25):
        traj = random_trajectory(rng, moving=moving, interface=interface,
                                 synchronization=synchronization)
        braked += any(p.brake.duration > 0.0 for p in traj.profiles[0])
        # every command time, and times between and beyond the end
        times = np.r_[np.arange(0, round(traj.duration / 1e-3) + 5) * 1e-3,
                      rng.uniform(0.0, traj.duration * 1.1, 50)]
        ours = SampledTrajectory(traj).sample(times)
        reference = sample_with_at_time(traj, times)
        for a, b in zip(ours, reference):
            assert a.shape == (times.size, 6)
            np.testing.assert_allclose(a, b, rtol=0.0, atol=1e-13)
    if moving:
        assert braked > 0, 'no trajectory with a brake pre-trajectory was sampled'
