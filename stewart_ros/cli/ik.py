# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""``stewart ik``: leg lengths, rates, limits and conditioning of one pose."""

import numpy as np

from stewart_ros.cli.common import fail, load_geometry, print_json
from stewart_ros.core import ik
from stewart_ros.core.pose import PoseError, quaternion_to_matrix, validate_pose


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
    geometry = load_geometry(args.config)
    if geometry is None:
        return 2
    try:
        position, quaternion = validate_pose(args.pose[:3], args.pose[3:])
    except PoseError as err:
        return fail(f'--pose: {err}')
    twist = None if args.twist is None else np.asarray(args.twist)
    if twist is not None and not np.all(np.isfinite(twist)):
        return fail('--twist: values must be finite')
    R = quaternion_to_matrix(quaternion)
    solution = ik.solve(geometry, position, R, twist)
    J = ik.jacobian(geometry, position, R)
    print_json({
        'leg_names': list(geometry.leg_names),
        'lengths': solution.lengths.tolist(),
        'leg_rates': None if solution.rates is None else solution.rates.tolist(),
        'base_joint_angles': solution.base_joint_angles.tolist(),
        'platform_joint_angles': solution.platform_joint_angles.tolist(),
        'within_limits': solution.within_limits,
        'violations': [v.as_dict() for v in solution.violations],
        'jacobian_condition_number': ik.condition_number(J, geometry.characteristic_length),
    })
    return 0 if solution.within_limits else 1
