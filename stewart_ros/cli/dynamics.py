# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart dynamics``: leg forces along a trajectory file (inverse dynamics).

Reads a trajectory CSV (``t,px,py,pz,qx,qy,qz,qw,vx,vy,vz,wx,wy,wz,ax,ay,az,dwx,dwy,dwz``,
optionally ``fx,fy,fz,mx,my,mz``: the external wrench on the platform at the tool point, in
the base frame; missing velocity or acceleration columns mean zero), writes
``t,l1..l6,f1..f6`` (leg lengths in m, leg forces in N, positive extending) as CSV to
``--out`` or stdout, and prints the peak force of each leg to stderr.
Exit codes: 0 all well, 1 a sample is unreachable (nothing written) or a force exceeds
``leg_force_limit`` (everything written), 2 bad input.
"""

import csv
import sys

import numpy as np

from stewart_ros.cli.common import fail, load_mechanism
from stewart_ros.core.config import ConfigError, load_params_file
from stewart_ros.core.dynamics import make_dynamics_model, MODEL_NAMES
from stewart_ros.core.dynamics_base import DynamicsError, make_trajectory
from stewart_ros.core.mass_properties import mass_properties_from_parameters
from stewart_ros.core.mechanism import STEWART
from stewart_ros.core.reachability import check_poses
from stewart_ros.core.trajectory_csv import read_trajectory, TrajectoryFileError, write_csv


def register(subparsers) -> None:
    """Add the ``dynamics`` subcommand."""
    p = subparsers.add_parser('dynamics', help='leg forces along a trajectory (CSV)')
    p.add_argument('--config', required=True, help='params file (YAML) with mass properties')
    p.add_argument('--trajectory', required=True, help='trajectory CSV file (SI, base frame)')
    p.add_argument('--model', choices=MODEL_NAMES, default=None,
                   help='dynamics model (default: dynamics_model of the config, else '
                        'lagrange)')
    p.add_argument('--out', help='output CSV file (default: stdout)')
    p.set_defaults(func=run)


def header(leg_count: int = 6) -> list:
    """Column names of the output: ``t, l1..l6, f1..f6``."""
    return (['t'] + [f'l{i + 1}' for i in range(leg_count)]
            + [f'f{i + 1}' for i in range(leg_count)])


def _summary(names, t, forces, limits) -> tuple:
    lines, over = [], False
    for i, name in enumerate(names):
        k = int(np.argmax(np.abs(forces[:, i])))
        flag = ''
        if abs(forces[k, i]) > limits[i]:
            over = True
            flag = f'  EXCEEDS leg_force_limit {limits[i]:.6g} N'
        lines.append(f'{name}: peak {forces[k, i]:+.6g} N at t = {t[k]:.6g} s{flag}')
    return lines, over


def run(args) -> int:
    """Compute, write the CSV and print the summary; see the module docstring for codes."""
    mechanism = load_mechanism(args.config)
    if mechanism is None:
        return 2
    if mechanism.name != STEWART:
        return fail(f'{args.config}: mechanism: dynamics supports "{STEWART}" only')
    geometry = mechanism.geometry
    try:
        params = load_params_file(args.config)
        mass = mass_properties_from_parameters(params, geometry)
        name = args.model or params.get('dynamics_model', 'lagrange')
        model = make_dynamics_model(name, geometry, mass)
    except (ConfigError, ValueError) as err:
        return fail(f'{args.config}: {err}')
    try:
        table = read_trajectory(args.trajectory)
    except TrajectoryFileError as err:
        return fail(str(err))
    reach = check_poses(mechanism, table.positions, table.quaternions, table.t)
    if not reach.reachable:
        print(f'stewart: {args.trajectory}: sample {reach.first_failure} (t = '
              f'{reach.first_failure_time:.6g} s) is unreachable: '
              + '; '.join(map(str, reach.violations)), file=sys.stderr)
        return 1
    try:
        out = model.trajectory_forces(make_trajectory(
            table.positions, table.quaternions, table.twists, table.accelerations,
            table.wrenches))
    except DynamicsError as err:
        return fail(f'{args.trajectory}: {err}')
    rows = np.c_[table.t, out.lengths, out.forces]
    if args.out:
        write_csv(args.out, header(), rows)
    else:
        writer = csv.writer(sys.stdout)
        writer.writerow(header())
        writer.writerows([repr(float(v)) for v in row] for row in rows)
    lines, over = _summary(geometry.leg_names, table.t, out.forces, mass.leg_force_limit)
    print(f'{model.name}: {len(table)} samples; peak leg forces:', file=sys.stderr)
    for line in lines:
        print('  ' + line, file=sys.stderr)
    return 1 if over else 0
