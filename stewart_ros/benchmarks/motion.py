# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Motion-layer benchmarks: the command cycle and the pre-check of a move.

* One command cycle (:meth:`~stewart_ros.core.motion.moves.MotionGenerator.step`: Ruckig sample,
  frames, actuator lengths, rates and accelerations, every limit check) next to the
  single-pose inverse kinematics with rates that servo mode runs per target.
* The pre-check of a 2 s move at 1 kHz
  (:meth:`~stewart_ros.core.motion.moves.MotionGenerator.check`:
  plan, sample every cycle, batch kinematics with rates and accelerations, strokes, cones,
  Cartesian and actuator limits) next to the batch inverse kinematics (lengths and limits)
  of as many poses, and the vectorised sampling of a Ruckig trajectory next to ``at_time``
  per cycle.
"""

import numpy as np
import ruckig

from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.configs import config_path
from stewart_ros.core import prs3
from stewart_ros.core.hexapod import ik
from stewart_ros.core.motion.frames import BASE
from stewart_ros.core.motion.moves import MotionGenerator, MOVING
from stewart_ros.core.motion.params import motion_config_from_parameters
from stewart_ros.core.motion.ruckig_sampling import sample_with_at_time, SampledTrajectory
from stewart_ros.core.registry import mechanism_from_file

#: A target 0.07 m and 0.1 rad from home, for the hexapod; a height and tilts for the 3-PRS.
HEXAPOD_TARGET = ((0.06, 0.04, 0.60), (0.0, 0.05, 0.0, float(np.sqrt(1.0 - 0.05 ** 2))))
PRS3_TARGET = ((0.0, 0.0, 0.50), (0.05, 0.03, 0.0, float(np.sqrt(1.0 - 0.05 ** 2 - 0.03 ** 2))))
TWIST = (0.01, 0.0, 0.0, 0.0, 0.02, 0.0)


def _generator(mechanism, **params) -> MotionGenerator:
    return MotionGenerator(mechanism, motion_config_from_parameters(
        params, len(mechanism.actuator_names)))


def cycle_rows(mechanism, target, label: str) -> list:
    """Time one step of a long move (so that it runs through the measurement), next to IK."""
    gen = _generator(mechanism, max_linear_velocity=0.0015, max_angular_velocity=0.002)
    plan = gen.start(*target, BASE)
    assert plan.accepted and plan.duration > 30.0, plan
    straight = time_per_call(gen.step)
    assert gen.state == MOVING
    assert gen.start(target[0], (0.0, 0.0, 0.0, 1.0), BASE).accepted   # re-planned, moving
    free = time_per_call(gen.step)
    assert gen.state == MOVING
    p, q = target
    base = time_per_call(lambda: mechanism.ik(*p, *q, TWIST))
    name = f'{mechanism.title} IK one pose with rates'
    return [Row(f'{label} command cycle (straight move)', straight * 1e6, 'us', 50.0, name,
                base * 1e6),
            Row(f'{label} command cycle (re-planned move)', free * 1e6, 'us', 50.0, name,
                base * 1e6)]


def precheck_rows(mechanism, target, label: str, quick: bool, batch_baseline, *,
                  target_ms=None, **params) -> list:
    """Time the pre-check of a move of about 2 s, and of the same move slowed down."""
    repeat = 3 if quick else 7
    gen = _generator(mechanism, **params)
    plan = gen.check(*target, BASE)
    assert plan.accepted, plan.reason
    cycles = round(plan.duration / gen.period)
    t_check = time_per_call(lambda: gen.check(*target, BASE), repeat=repeat)
    baseline = batch_baseline(mechanism.geometry, cycles, repeat)
    rows = [Row(f'{label} move pre-check ({plan.duration:.2f} s, {cycles} cycles)',
                t_check * 1e3, 'ms', target_ms, *baseline)]
    slowed = _generator(mechanism, leg_max_speed=[0.3 * plan.peak_actuator_speed], **params)
    result = slowed.check(*target, BASE)
    assert result.accepted and result.scale < 1.0
    t_slow = time_per_call(lambda: slowed.check(*target, BASE), repeat=repeat)
    rows.append(Row(f'{label} move pre-check, slowed to {result.scale:.2f} by '
                    f'{result.limiting} ({result.iterations} plans, '
                    f'{round(result.duration / slowed.period)} cycles)', t_slow * 1e3, 'ms'))
    return rows


def hexapod_batch_baseline(g, n: int, repeat: int) -> tuple:
    """Batch IK (lengths and limits) of n hexapod poses near home, ms."""
    rng = np.random.default_rng(1)
    P = g.home_position + rng.normal(0.0, 0.01, (n, 3))
    Q = np.tile(g.home_quaternion, (n, 1))
    t = time_per_call(lambda: ik.batch_solve(g, P, Q), repeat=repeat)
    return f'IK batch {n} poses', t * 1e3


def prs3_batch_baseline(g, n: int, repeat: int) -> tuple:
    """Batch IK (sliders and limits) of n 3-PRS coordinate triples near home, ms."""
    rng = np.random.default_rng(1)
    X = np.array(g.home) + rng.normal(0.0, 0.01, (n, 3))
    t = time_per_call(lambda: prs3.batch_solve(g, X), repeat=repeat)
    return f'3-PRS IK batch {n} poses', t * 1e3


def sampling_row(quick: bool) -> Row:
    """Sample a 6-DOF Ruckig trajectory from a moving state at every cycle."""
    otg, inp, traj = ruckig.Ruckig(6, 1e-3), ruckig.InputParameter(6), ruckig.Trajectory(6)
    inp.current_position = [0.0] * 6
    inp.current_velocity = [0.02, -0.01, 0.0, 0.05, 0.0, 0.02]
    inp.current_acceleration = [0.1, 0.0, 0.0, 0.0, 0.2, 0.0]
    inp.target_position = [0.06, 0.04, -0.02, 0.1, -0.05, 0.08]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [0.05] * 6, [0.5] * 6, [5.0] * 6
    inp.duration_discretization = ruckig.DurationDiscretization.Discrete
    otg.calculate(inp, traj)
    times = np.arange(1, round(traj.duration / 1e-3) + 1) * 1e-3
    repeat = 3 if quick else 7
    fast = time_per_call(lambda: SampledTrajectory(traj).sample(times), repeat=repeat)
    slow = time_per_call(lambda: sample_with_at_time(traj, times), repeat=repeat)
    return Row(f'Ruckig sampling, 6 DOF, {len(times)} cycles (vectorised phase tables)',
               fast * 1e6, 'us', None, 'at_time per cycle', slow * 1e6)


def run(config, quick: bool = False) -> list:
    """Benchmark the motion layer on the hexapod of ``config`` and the shipped 3-PRS."""
    hexapod = mechanism_from_file(config)
    rows = cycle_rows(hexapod, HEXAPOD_TARGET, 'hexapod')
    rows += precheck_rows(hexapod, HEXAPOD_TARGET, 'hexapod', quick, hexapod_batch_baseline,
                          target_ms=5.0, max_linear_velocity=0.045)
    rows.append(sampling_row(quick))
    prs = mechanism_from_file(config_path('prs3_li_xu2005.yaml'))
    rows += cycle_rows(prs, PRS3_TARGET, '3-PRS')
    rows += precheck_rows(prs, PRS3_TARGET, '3-PRS', quick, prs3_batch_baseline,
                          max_angular_velocity=0.04)
    return rows
