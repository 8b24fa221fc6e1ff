# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart ik``: actuator positions, rates, limits and conditioning of one pose."""

import numpy as np

from stewart_ros.cli.common import bounded_or_fail, fail, mechanism_and_pose, print_json
from stewart_ros.core.trajectory_csv import BOUNDS

#: Largest |value| of --twist (m/s, rad/s), as in trajectory files.
TWIST_BOUND = BOUNDS['vx'][0]


def register(subparsers) -> None:
    """Add the ``ik`` subcommand."""
    p = subparsers.add_parser('ik', help='inverse kinematics of one pose (JSON)')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--pose', required=True, nargs=7, type=float,
                   metavar=('X', 'Y', 'Z', 'QX', 'QY', 'QZ', 'QW'),
                   help='platform pose in the base frame: m and quaternion')
    p.add_argument('--twist', nargs=6, type=float,
                   metavar=('VX', 'VY', 'VZ', 'WX', 'WY', 'WZ'),
                   help='twist of the platform origin in the base frame: m/s and rad/s')
    p.set_defaults(func=run)


def run(args) -> int:
    """Solve and print JSON; exit 0 when within limits, 1 when not, 2 on bad input."""
    loaded = mechanism_and_pose(args)
    if loaded is None:
        return 2
    mechanism, position, quaternion = loaded
    twist = None if args.twist is None else tuple(args.twist)
    if twist is not None and not bounded_or_fail(twist, TWIST_BOUND, '--twist', 'm/s or rad/s'):
        return 2
    answer = mechanism.ik(*position.tolist(), *quaternion.tolist(), twist)
    if answer.rates is not None and not all(np.isfinite(answer.rates)):
        return fail(f'--twist: the actuator rates are not finite for {list(twist)}')
    data = {
        'mechanism': mechanism.name,
        'leg_names': list(mechanism.actuator_names),
        'lengths': list(answer.commands),
        'leg_rates': answer.rates,
        'within_limits': not answer.violations,
        'violations': [v.as_dict() for v in answer.violations],
    }
    reached = (position, quaternion) if answer.reached is None else answer.reached
    data['jacobian_condition_number'] = mechanism.condition_number(*reached)
    if answer.reached is not None:
        data['reached_pose'] = np.r_[answer.reached[0], answer.reached[1]].tolist()
    data.update(mechanism.joint_angles(position, quaternion))
    print_json(data)
    return 0 if not answer.violations else 1
