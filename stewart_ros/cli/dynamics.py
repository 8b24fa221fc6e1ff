# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart dynamics``: actuator forces along a trajectory file (inverse dynamics).

Reads a trajectory CSV (``t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz``,
optionally ``fx,fy,fz,mx,my,mz``: the external wrench on the platform at the tool point, in
the base frame, hexapod only; missing velocity or acceleration columns mean zero), writes
``t,l1..lk,f1..fk`` (k = 6 leg lengths or 3 slider positions in m, then the forces in N,
positive extending the leg or pushing the slider up its rail) as CSV to ``--out`` or
stdout, and prints the peak force of each actuator to stderr. For a 3-PRS
(``mechanism: 3prs``) only the height, the tilts and their rates are read from each row;
its x, y and yaw are parasitic and follow from the constraints.
Exit codes: 0 all well, 1 a sample is unreachable (nothing written) or a force exceeds
the force limit (``leg_force_limit``, or ``actuator_force_limit`` of a 3-PRS; everything
written), 2 bad input, also when the result would not be finite (velocities too large for
the model: refused, nothing written) or the output cannot be written.
"""

import math
import sys

import numpy as np

from stewart_ros.cli.common import fail, load_checked, write_table
from stewart_ros.core.dynamics import dynamics_from_parameters
from stewart_ros.core.registry import DYNAMICS_MODEL_NAMES
from stewart_ros.core.trajectory import DynamicsError
from stewart_ros.core.trajectory_csv import read_trajectory, TrajectoryFileError


def register(subparsers) -> None:
    """Add the ``dynamics`` subcommand."""
    p = subparsers.add_parser('dynamics', help='actuator forces along a trajectory (CSV)')
    p.add_argument('--config', required=True, help='params file (YAML) with mass properties')
    p.add_argument('--trajectory', required=True, help='trajectory CSV file (SI, base frame)')
    p.add_argument('--model', choices=DYNAMICS_MODEL_NAMES, default=None,
                   help='dynamics model (default: dynamics_model of the config, else '
                        'lagrange for a hexapod, full for a 3-PRS)')
    p.add_argument('--out', help='output CSV file (default: stdout)')
    p.set_defaults(func=run)


def header(leg_count: int = 6) -> list:
    """Column names of the output: ``t, l1..lk, f1..fk``."""
    return (['t'] + [f'l{i + 1}' for i in range(leg_count)]
            + [f'f{i + 1}' for i in range(leg_count)])


def _summary(names, t, forces, limits, limit_name) -> tuple:
    lines, over = [], False
    for i, name in enumerate(names):
        k = int(np.argmax(np.abs(forces[:, i])))
        flag = ''
        if abs(forces[k, i]) > limits[i]:
            over = True
            flag = f'  EXCEEDS {limit_name} {limits[i]:.6g} N'
        lines.append(f'{name}: peak {forces[k, i]:+.6g} N at t = {t[k]:.6g} s{flag}')
    return lines, over


def run(args) -> int:
    """Compute, write the CSV and print the summary; see the module docstring for codes."""
    checked = load_checked(args.config, 'dynamics_node')
    if checked is None:
        return 2
    mechanism = checked.mechanism
    params = dict(checked.values, dynamics_model=args.model) if args.model else checked.values
    try:
        dynamics = dynamics_from_parameters(params, mechanism)
    except ValueError as err:
        return fail(f'{args.config}: {err}')
    try:
        table = read_trajectory(args.trajectory)
    except TrajectoryFileError as err:
        return fail(str(err))
    if table.wrenches is not None and not dynamics.accepts_wrench and np.any(table.wrenches):
        return fail(f'{args.trajectory}: fx..mz: the {mechanism.name} models take no external '
                    'wrench')
    try:
        # Overflow is checked below, sample by sample: no numpy warnings on the way.
        with np.errstate(over='ignore', invalid='ignore'):
            out = dynamics.compute(table.positions, table.quaternions, table.twists,
                                   table.accelerations,
                                   table.wrenches if dynamics.accepts_wrench else None)
    except DynamicsError as err:
        return fail(f'{args.trajectory}: {err}')
    k = out.first_unreachable
    if k is not None:
        print(f'stewart: {args.trajectory}: sample {k} (t = {table.t[k]:.6g} s) is '
              'unreachable: ' + '; '.join(map(str, out.violations[k])), file=sys.stderr)
        return 1
    values = np.c_[out.positions, out.rates, out.accelerations, out.forces]
    unsafe = np.flatnonzero(~np.all(np.isfinite(values), axis=1))
    if unsafe.size:
        k = int(unsafe[0])
        return fail(f'{args.trajectory}: sample {k} (t = {table.t[k]:.6g} s): the actuator '
                    'rates, accelerations or forces are not finite (velocities, accelerations '
                    'or wrench too large); nothing written')
    count = len(out.names)
    rows = np.c_[table.t, out.positions, out.forces]
    unwritten = write_table(args.out, header(count), rows)
    if unwritten is not None:
        return unwritten
    limit_name = dynamics.force_limit_parameter
    lines, over = _summary(out.names, table.t, out.forces, out.force_limit, limit_name)
    print(f'{dynamics.model}: {len(table)} samples; peak actuator forces:', file=sys.stderr)
    for line in lines:
        print('  ' + line, file=sys.stderr)
    if not all(math.isfinite(v) for v in out.force_limit):
        print('  (no force limit for ' + ', '.join(
            n for n, v in zip(out.names, out.force_limit) if not math.isfinite(v)) + ')',
            file=sys.stderr)
    return 1 if over else 0
