# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Motion-layer benchmarks: the command cycle and the pre-check of a move.

* One command cycle (:meth:`~stewart_ros.core.moves.MotionGenerator.step`: Ruckig sample,
  frames, inverse kinematics with rates and accelerations, every limit check) next to the
  single-pose inverse kinematics with rates that servo mode runs per target.
* The pre-check of a 2 s move at 1 kHz (every cycle sampled, inverse kinematics with
  rates and accelerations, strokes, cones, Cartesian and actuator limits) next to the batch
  inverse kinematics of as many poses, and next to the same sampling done with Ruckig's
  ``at_time`` per cycle.
"""

import numpy as np

from stewart_ros.benchmarks.timing import Row, time_per_call
from stewart_ros.bench import config_path
from stewart_ros.core import ik, prs3
from stewart_ros.core.frames import BASE
from stewart_ros.core.mechanism import mechanism_from_file
from stewart_ros.core.motion_params import motion_config_from_parameters
from stewart_ros.core.move_check import Plan, plan_move
from stewart_ros.core.moves import MotionGenerator, MOVING
from stewart_ros.core.ruckig_sampling import sample_with_at_time, SampledTrajectory

#: A target 0.09 m and 0.1 rad from home, for the hexapod.
HEXAPOD_TARGET = ((0.06, 0.04, 0.60), (0.0, 0.05, 0.0, float(np.sqrt(1.0 - 0.05 ** 2))))
PRS3_TARGET = ((0.0, 0.0, 0.50), (0.05, 0.03, 0.0, float(np.sqrt(1.0 - 0.05 ** 2 - 0.03 ** 2))))


def _generator(mechanism, **params) -> MotionGenerator:
    return MotionGenerator(mechanism, motion_config_from_parameters(
        params, len(mechanism.actuator_names)))


def _cycle(mechanism, target, baseline_name, baseline_fn, label) -> list:
    """us per step of a long move (60 s, so that it runs through the measurement)."""
    gen = _generator(mechanism, max_linear_velocity=0.0015, max_angular_velocity=0.002)
    plan = gen.start(*target, BASE)
    assert plan.accepted and plan.duration > 30.0, plan
    line = time_per_call(gen.step)
    assert gen.state == MOVING
    # a re-planned (free) motion: one Ruckig DOF per coordinate
    gen.start(target[0], (0.0, 0.0, 0.0, 1.0), BASE)
    free = time_per_call(gen.step)
    assert gen.state == MOVING
    base = time_per_call(baseline_fn)
    return [Row(f'{label} cycle (straight move)', line * 1e6, 'us', 50.0, baseline_name,
                base * 1e6),
            Row(f'{label} cycle (re-planned move)', free * 1e6, 'us', 50.0, baseline_name,
                base * 1e6)]


def _two_second_move(mechanism, target, **params):
    """A generator and the coordinates of a move of about 2 s from home."""
    gen = _generator(mechanism, **params)
    coords, anchor = gen.space.reanchor(gen._coords, gen._anchor)
    cur = gen.setpoint
    goal = gen.space.target(BASE, *target, (cur.tool_position, cur.tool_quaternion), anchor)
    return gen, coords, anchor, goal


def _precheck_rows(mechanism, target, label, quick, **params) -> list:
    gen, coords, anchor, goal = _two_second_move(mechanism, target, **params)
    plan = plan_move(gen, coords, anchor, goal)
    assert plan.result.accepted, plan.result.reason
    n = plan.steps
    repeat = 3 if quick else 7
    t_check = time_per_call(lambda: plan_move(gen, coords, anchor, goal), repeat=repeat)
    rows = [Row(f'{label} move pre-check ({plan.duration:.2f} s, {n} cycles, '
                f'{plan.result.iterations} plan)', t_check * 1e3, 'ms', 5.0 if label ==
                'hexapod' else None, *_batch_baseline(mechanism, gen, plan, repeat))]
    slowed = _generator(mechanism, leg_max_speed=[0.3 * plan.result.peak_actuator_speed],
                        **params)
    result = slowed.start(*target, BASE)
    assert result.accepted and result.scale < 1.0
    t_slow = time_per_call(lambda: plan_move(slowed, coords, anchor, goal), repeat=repeat)
    rows.append(Row(f'{label} move pre-check, slowed to {result.scale:.2f} by '
                    f'{result.limiting} ({result.iterations} plans, '
                    f'{round(result.duration / slowed.period)} cycles)', t_slow * 1e3, 'ms'))
    return rows, plan


def _batch_baseline(mechanism, gen, plan, repeat) -> tuple:
    """IK batch of as many poses (lengths and limits), ms."""
    C, _, _ = plan.samples()
    if mechanism.name == 'stewart':
        samples = gen.space.evaluate(C, C * 0.0, C * 0.0, plan.anchor, margin=0.0)
        P, Q = gen.config.frames.platform_poses(samples.tool_position, samples.tool_quaternion)
        t = time_per_call(lambda: ik.batch_solve(mechanism.geometry, P, Q), repeat=repeat)
        return f'IK batch {len(C)} poses', t * 1e3
    t = time_per_call(lambda: prs3.batch_solve(mechanism.geometry, C), repeat=repeat)
    return f'3-PRS IK batch {len(C)} poses', t * 1e3


def _sampling_rows(plan: Plan, quick) -> list:
    segment = plan.segments[0]
    times = np.arange(1, segment.steps + 1) * plan.period
    repeat = 3 if quick else 7
    fast = time_per_call(lambda: SampledTrajectory(segment.trajectory).sample(times),
                         repeat=repeat)
    slow = time_per_call(lambda: sample_with_at_time(segment.trajectory, times), repeat=repeat)
    return [Row(f'Ruckig sampling, {len(times)} cycles (vectorised phase tables)', fast * 1e6,
                'us', None, 'at_time per cycle', slow * 1e6)]


def run(config, quick: bool = False) -> list:
    """Benchmark the motion layer on the hexapod of ``config`` and the shipped 3-PRS."""
    hexapod = mechanism_from_file(config)
    p, q = HEXAPOD_TARGET
    twist = (0.01, 0.0, 0.0, 0.0, 0.02, 0.0)
    rows = _cycle(hexapod, HEXAPOD_TARGET, 'IK one pose with rates',
                  lambda: hexapod.ik(*p, *q, twist), 'hexapod')
    params = {'max_linear_velocity': 0.045}
    check_rows, plan = _precheck_rows(hexapod, HEXAPOD_TARGET, 'hexapod', quick, **params)
    rows += check_rows
    gen, coords, anchor, goal = _two_second_move(hexapod, HEXAPOD_TARGET, **params)
    gen.start(*HEXAPOD_TARGET, BASE)
    gen.step()
    replanned = plan_move(gen, *gen.space.reanchor(gen._coords, gen._anchor)[:1],
                          gen.space.reanchor(gen._coords, gen._anchor)[1],
                          gen.space.target(BASE, p, (0.0, 0.0, 0.0, 1.0),
                                           (gen.setpoint.tool_position,
                                            gen.setpoint.tool_quaternion),
                                           gen.space.reanchor(gen._coords, gen._anchor)[1]))
    rows += _sampling_rows(replanned, quick)
    prs = mechanism_from_file(config_path('prs3_li_xu2005.yaml'))
    pp, pq = PRS3_TARGET
    rows += _cycle(prs, PRS3_TARGET, '3-PRS IK one pose with rates',
                   lambda: prs.ik(*pp, *pq, twist), '3-PRS')
    rows += _precheck_rows(prs, PRS3_TARGET, '3-PRS', quick, max_angular_velocity=0.04)[0]
    return rows
