# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart fk``: forward kinematics of the actuator positions, every mode or the one near a pose.

For a 6-3 platform the closed form gives every real assembly mode; with ``--near`` the mode
inside the delta-neighbourhood of that pose is selected, with the tracker's status (ok,
ambiguous, no_solution_in_delta). For general geometry Newton runs from ``--near`` (or from
the home pose) and gives one solution. For a 3-PRS (three slider positions) every real mode
comes from the elimination of Li & Xu, and ``--near`` selects as for the hexapod.

``status`` is the outcome and agrees with the exit code (0 for ``ok``, ``converged`` or
``ambiguous``, else 1): the solver's status, or with ``--near`` the selection's when the
selection or the solver failed; ``solver_status`` is always the solver's own.
``next_distance`` is the distance from the selected mode to the next one, of the kind
``next_distance_kind`` says: ``exact`` (from every mode), ``lower_bound`` (certified, a
hexapod solved by Newton) or ``unknown``; infinite distances are written as ``null``.
"""

import math

from stewart_ros.cli.common import bounded_or_fail, fail, load_mechanism, pose_or_fail, print_json
from stewart_ros.core.candidates import FKInputError
from stewart_ros.core.params import LENGTH_BOUND
from stewart_ros.core.tracking import FKTracker


def register(subparsers) -> None:
    """Add the ``fk`` subcommand."""
    p = subparsers.add_parser('fk', help='forward kinematics of measured actuator positions '
                              '(JSON)')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--lengths', required=True, nargs='+', type=float, metavar='L',
                   help='leg lengths (6, hexapod) or slider positions (3, 3-PRS), m')
    p.add_argument('--near', nargs=7, type=float, metavar=('X', 'Y', 'Z', 'QX', 'QY', 'QZ',
                                                           'QW'),
                   help='select the solution near this pose (m, quaternion x, y, z, w)')
    p.add_argument('--delta', type=float, default=0.05,
                   help='radius of the neighbourhood of --near, m (pose metric: translation '
                   '+ angle x characteristic length; default 0.05)')
    p.add_argument('--all', action='store_true',
                   help='list every real mode also when --near is given')
    p.set_defaults(func=run)


def _mode(position, quaternion, residual) -> dict:
    return {'position': [float(v) for v in position],
            'quaternion': [float(v) for v in quaternion], 'residual': float(residual)}


def run(args) -> int:
    """Solve and print JSON; exit 0 on a solution, 1 on none, 2 on bad input."""
    mechanism = load_mechanism(args.config, 'fk_node')
    if mechanism is None:
        return 2
    geometry = mechanism.geometry
    if not bounded_or_fail(args.lengths, LENGTH_BOUND, '--lengths', 'm'):
        return 2
    backend = mechanism.fk_backend()
    try:
        lengths = backend.check(args.lengths)
    except FKInputError as err:
        return fail(f'--lengths: {err}')
    near = None
    if args.near is not None:
        near = pose_or_fail(args.near, '--near')
        if near is None:
            return 2
    if not (math.isfinite(args.delta) and args.delta > 0.0):
        return fail(f'--delta: {args.delta} m is not a finite positive distance')
    data = {'mechanism': mechanism.name, 'leg_names': list(geometry.leg_names),
            'lengths': [float(v) for v in lengths]}
    seed = near if near is not None else (geometry.home_position, geometry.home_quaternion)
    solved = backend.solve(lengths, *seed)
    c = solved.candidates
    data.update(method=solved.method, status=solved.status)
    if solved.every_mode:
        data['num_modes'] = len(c.residuals)
    else:
        data['iterations'] = solved.iterations
    if solved.reason:
        data['reason'] = solved.reason
    if args.all or near is None or not solved.every_mode or not c.residuals:
        data['modes'] = [_mode(p, q, r) for p, q, r in zip(c.positions, c.quaternions,
                                                           c.residuals)]
    ok = bool(c.residuals)
    data['solver_status'] = data['status']
    if near is not None:
        # A fixed delta about the given pose: no actuator speed or motion bound applies.
        tracker = FKTracker(mechanism, delta_floor=args.delta, delta_margin=0.0,
                            max_actuator_speed=math.inf, max_motion=math.inf,
                            initial_pose=near)
        chosen = tracker.update(lengths, 1e-3, every_mode=True)
        selected = {'status': chosen.status.value, 'delta': chosen.delta,
                    'distance': chosen.distance, 'next_distance': chosen.next_distance,
                    'next_distance_kind': chosen.next_distance_kind}
        if chosen.accepted:
            selected.update(_mode(chosen.position, chosen.quaternion, chosen.residual))
        if chosen.reason:
            selected['reason'] = chosen.reason
        data['selected'] = selected
        if not (ok and chosen.accepted):
            data['status'] = chosen.status.value     # the outcome: agrees with the exit code
        ok = chosen.accepted
    print_json(data)
    return 0 if ok else 1
