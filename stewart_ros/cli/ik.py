# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart ik``: actuator positions, rates, limits and conditioning of one pose.

The pose is given in the base frame (the platform pose, the default), the work frame (the
tool pose in W) or the tool frame (relative to the tool frame at ``--from-pose``, the home
pose by default); see :mod:`stewart_ros.core.motion.targets`. The Cartesian soft limits of
the params file apply, as the IK node applies them.
"""

import numpy as np

from stewart_ros.cli.common import (add_frame_options, bounded_or_fail, fail, load_motion,
                                    POSE_METAVAR, print_json, target_or_fail)
from stewart_ros.core.motion.frames import pose_error
from stewart_ros.core.trajectory_csv import BOUNDS

#: Largest |value| of --twist (m/s, rad/s), as in trajectory files.
TWIST_BOUND = BOUNDS['vx'][0]


def register(subparsers) -> None:
    """Add the ``ik`` subcommand."""
    p = subparsers.add_parser('ik', help='inverse kinematics of one pose (JSON)')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--pose', required=True, nargs=7, type=float, metavar=POSE_METAVAR,
                   help='the target: m and quaternion, in the frame --frame names (default: '
                   'the platform pose in the base frame)')
    p.add_argument('--twist', nargs=6, type=float,
                   metavar=('VX', 'VY', 'VZ', 'WX', 'WY', 'WZ'),
                   help='m/s and rad/s: the twist of the platform origin in the base frame '
                   '(--frame base), of the tool origin in the work frame (work) or in the '
                   'tool frame of --from-pose (tool)')
    add_frame_options(p, targets=True)
    p.set_defaults(func=run)


def _pose(position, quaternion) -> list:
    return np.r_[position, quaternion].tolist()


def run(args) -> int:
    """Solve and print JSON; exit 0 when within limits, 1 when not, 2 on bad input."""
    loaded = load_motion(args)
    if loaded is None:
        return 2
    mechanism, motion = loaded
    twist = None if args.twist is None else tuple(args.twist)
    if twist is not None and not bounded_or_fail(twist, TWIST_BOUND, '--twist', 'm/s or rad/s'):
        return 2
    target = target_or_fail(args, mechanism, motion, twist)
    if isinstance(target, int):
        return target
    position, quaternion = np.array(target.position), np.array(target.quaternion)
    answer = mechanism.ik(*target.position, *target.quaternion, target.twist)
    if answer.rates is not None and not all(np.isfinite(answer.rates)):
        return fail(f'--twist: the actuator rates are not finite for {list(twist)}')
    reached = (position, quaternion) if answer.reached is None else answer.reached
    violations = answer.violations + motion.cartesian_violations(*reached)
    data = {
        'mechanism': mechanism.name,
        'leg_names': list(mechanism.actuator_names),
        'lengths': list(answer.commands),
        'leg_rates': answer.rates,
        'within_limits': not violations,
        'violations': [v.as_dict() for v in violations],
    }
    data['jacobian_condition_number'] = mechanism.condition_number(*reached)
    if answer.reached is not None:
        data['reached_pose'] = _pose(*answer.reached)
    data.update(mechanism.joint_angles(position, quaternion))
    tool = motion.frames.tool_pose(tuple(reached[0]), tuple(reached[1]))
    data.update(frame=args.frame, platform_pose=_pose(position, quaternion),
                tool_pose=_pose(*tool))
    if mechanism.has_parasitic_motion:
        distance, angle = pose_error(*target.requested, *tool)
        data.update(requested_tool_pose=_pose(*target.requested),
                    tool_error={'distance': distance, 'angle': angle})
    print_json(data)
    return 0 if not violations else 1
