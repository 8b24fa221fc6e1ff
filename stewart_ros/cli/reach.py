# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart check-pose`` and ``stewart check-trajectory``: reachability with reasons.

The strokes and joint cones of the mechanism and, when the params file sets any, the
Cartesian soft limits of the tool in the work frame (a violation named ``cartesian``, e.g.
limit ``tilt``). ``check-pose`` takes its pose in any frame (``--frame``, as ``stewart
ik``); a trajectory file holds platform poses in the base frame.
"""

from stewart_ros.cli.common import (add_frame_options, fail, load_motion, POSE_METAVAR,
                                    print_json, target_or_fail)
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.trajectory_csv import read_trajectory, TrajectoryFileError


def register(subparsers) -> None:
    """Add the ``check-pose`` and ``check-trajectory`` subcommands."""
    p = subparsers.add_parser('check-pose', help='is a pose reachable, and if not why (JSON)')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--pose', required=True, nargs=7, type=float, metavar=POSE_METAVAR,
                   help='the pose: m and quaternion, in the frame --frame names (default: '
                   'the platform pose in the base frame)')
    add_frame_options(p, targets=True)
    p.set_defaults(func=run_pose)
    t = subparsers.add_parser('check-trajectory',
                              help='is a trajectory reachable, where does it first fail (JSON)')
    t.add_argument('--config', required=True, help='params file (YAML)')
    t.add_argument('--trajectory', required=True,
                   help='CSV file with columns t,px,py,pz,qx,qy,qz,qw (more are ignored): '
                   'platform poses in the base frame')
    add_frame_options(t)
    t.set_defaults(func=run_trajectory)


def _report(answer) -> int:
    print_json(answer.as_dict())
    return 0 if answer.reachable else 1


def run_pose(args) -> int:
    """Check one pose; exit 0 when reachable, 1 when not, 2 on bad input."""
    loaded = load_motion(args)
    if loaded is None:
        return 2
    mechanism, motion = loaded
    target = target_or_fail(args, mechanism, motion)
    if isinstance(target, int):
        return target
    return _report(check_poses(mechanism, [target.position], [target.quaternion],
                               motion=motion))


def run_trajectory(args) -> int:
    """Check every sample of a trajectory file; exit 0 when all reachable, else 1 (2: bad)."""
    loaded = load_motion(args)
    if loaded is None:
        return 2
    mechanism, motion = loaded
    try:
        table = read_trajectory(args.trajectory)
    except TrajectoryFileError as err:
        return fail(str(err))
    return _report(check_poses(mechanism, table.positions, table.quaternions, table.t,
                               motion=motion))
