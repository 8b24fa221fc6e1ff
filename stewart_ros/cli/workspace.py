# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
``stewart workspace``: reachable workspace slices, orientation range, plots, all cores.

Hexapod: constant-orientation slices of reachable positions at several heights, with the
Jacobian condition number, and the tilt/yaw range at the home position. 3-PRS: maps of the
reachable tilts at several heights. When the params file sets Cartesian soft limits of the
tool in the work frame, a pose outside them is not in the workspace (the JSON lists the
limits applied). Slices run in parallel processes (``--jobs``) with a progress bar; a JSON
summary goes to stdout and PNG plots to ``--out``.
"""

from concurrent.futures import ProcessPoolExecutor
import math
import multiprocessing
import os
from pathlib import Path

import numpy as np

from stewart_ros.cli.common import add_frame_options, fail, load_motion, print_json
from stewart_ros.core.params import LENGTH_BOUND
from stewart_ros.core.registry import mechanism_from_file


def register(subparsers) -> None:
    """Add the ``workspace`` subcommand."""
    p = subparsers.add_parser('workspace', help='reachable workspace slices and plots')
    p.add_argument('--config', required=True, help='params file (YAML)')
    p.add_argument('--z', nargs='+', type=float,
                   help='slice heights, m (default: five within half a stroke of the home '
                        'height)')
    p.add_argument('--extent', type=float,
                   help='half-width of the grid: m for positions (hexapod), rad for tilts '
                        '(3-PRS); default from the mechanism size')
    p.add_argument('--points', type=int, default=81, help='grid points per axis (default 81)')
    p.add_argument('--orientation', nargs=4, type=float, metavar=('QX', 'QY', 'QZ', 'QW'),
                   help='orientation of the position slices (default: home)')
    p.add_argument('--out', type=Path, default=Path('workspace'),
                   help='folder for the plots (default ./workspace)')
    p.add_argument('--jobs', type=int, default=os.cpu_count() or 1,
                   help='parallel processes (default: all cores)')
    p.add_argument('--no-plots', action='store_true', help='skip the PNG plots')
    add_frame_options(p)
    p.set_defaults(func=run)


#: Bounds of the grid arguments (a finer grid or more slices takes minutes to hours).
MAX_POINTS = 1001
MAX_SLICES = 100
MAX_JOBS = 256


def _argument_problem(args) -> str | None:
    """Return why the grid arguments cannot be used, or None."""
    if not 3 <= args.points <= MAX_POINTS:
        return f'--points: {args.points} is not in [3, {MAX_POINTS}]'
    if not 1 <= args.jobs <= MAX_JOBS:
        return f'--jobs: {args.jobs} is not in [1, {MAX_JOBS}]'
    if args.z is not None:
        if len(args.z) > MAX_SLICES:
            return f'--z: {len(args.z)} heights, at most {MAX_SLICES}'
        if not all(math.isfinite(z) and abs(z) <= LENGTH_BOUND for z in args.z):
            return f'--z: every height must be finite and within +-{LENGTH_BOUND:g} m'
    if args.extent is not None and not (math.isfinite(args.extent)
                                        and 0.0 < args.extent <= LENGTH_BOUND):
        return f'--extent: {args.extent} is not in (0, {LENGTH_BOUND:g}]'
    return None


def admissible(motion):
    """Return the test of the Cartesian soft limits of ``motion``, or None when none is set."""
    return motion.within_cartesian if motion.cartesian.active else None


def compute_slice(task):
    """Compute one slice in a worker process: ``task = (config, z, quaternion, grid, motion)``."""
    config, z, quaternion, grid, motion = task
    return mechanism_from_file(config).workspace_slice(z, quaternion, grid, grid,
                                                       admissible(motion))


def cartesian_summary(limits) -> dict:
    """Return the Cartesian soft limits that are set, by parameter name."""
    default = type(limits)()
    return {f'cartesian_{name}': list(value) if isinstance(value, tuple) else value
            for name, value in vars(limits).items() if value != getattr(default, name)}


def _progress(iterable, total):
    try:
        from tqdm import tqdm
    except ImportError:
        return iterable
    return tqdm(iterable, total=total, desc='slices', unit='slice')


def volume_between(slices) -> float:
    """
    Reachable volume between the lowest and the highest slice, m^3 (trapezoid rule).

    Heights may come in any order and spacing; slices at one height count once.
    """
    by_height = {}
    for s in slices:
        by_height.setdefault(s.level, s.area)
    z = sorted(by_height)
    return float(sum(0.5 * (by_height[a] + by_height[b]) * (b - a) for a, b in zip(z, z[1:])))


def _summary(s) -> dict:
    cond = s.condition[s.reachable]
    return {'z': s.level, 'axes': list(s.axes), 'reachable_fraction': float(s.reachable.mean()),
            'area': s.area,
            'condition_min': float(cond.min()) if cond.size else None,
            'condition_median': float(np.median(cond)) if cond.size else None,
            'condition_max': float(cond.max()) if cond.size else None}


def _plot_slice(s, path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    image = ax.pcolormesh(s.u, s.v, np.where(s.reachable, s.condition, np.nan),
                          shading='nearest', cmap='viridis')
    fig.colorbar(image, ax=ax, label='Jacobian condition number')
    unit = 'm' if s.axes[0] == 'x' else 'rad'
    ax.set_xlabel(f'{s.axes[0]} [{unit}]')
    ax.set_ylabel(f'{s.axes[1]} [{unit}]')
    ax.set_title(f'reachable {s.axes[0]}-{s.axes[1]} at z = {s.level:.3f} m')
    ax.set_aspect('equal')
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _plot_orientation(r, path) -> None:
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(4.5, 4.5))
    ax = fig.add_subplot(projection='polar')
    tilt = np.degrees(np.r_[r.max_tilt, r.max_tilt[:1]])
    ax.plot(np.r_[r.directions, r.directions[:1]], tilt)
    ax.set_title('largest tilt [deg] about each horizontal axis\n'
                 f'yaw range {np.degrees(r.yaw_range[0]):.1f} .. '
                 f'{np.degrees(r.yaw_range[1]):.1f} deg', fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run(args) -> int:
    """Compute the slices (in parallel), print a JSON summary, write plots."""
    loaded = load_motion(args)
    if loaded is None:
        return 2
    mechanism, motion = loaded
    problem = _argument_problem(args)
    if problem:
        return fail(problem)
    if not args.no_plots:
        try:
            args.out.mkdir(parents=True, exist_ok=True)
        except OSError as err:
            return fail(f'--out {args.out}: cannot create the folder: {err.strerror or err}')
        if not args.out.is_dir():
            return fail(f'--out {args.out}: not a folder')
    g = mechanism.geometry
    home_z = float(g.home_position[2])
    half_stroke = 0.5 * float(np.mean(mechanism.actuator_max - mechanism.actuator_min))
    heights = args.z or list(home_z + np.linspace(-1.0, 1.0, 5) * half_stroke)
    extent = args.extent or mechanism.workspace_extent()
    grid = np.linspace(-extent, extent, args.points)
    quaternion = g.home_quaternion
    if args.orientation is not None:
        norm = float(np.linalg.norm(args.orientation))
        if not (math.isfinite(norm) and norm > 1e-9):
            return fail(f'--orientation: {args.orientation} is not a rotation (zero or not '
                        'finite)')
        quaternion = np.asarray(args.orientation) / norm
    tasks = [(str(args.config), float(z), quaternion, grid, motion) for z in heights]
    if args.jobs == 1:
        slices = [compute_slice(t) for t in _progress(tasks, len(tasks))]
    else:
        # 'spawn': forking a process that runs threads (rclpy, BLAS) may deadlock.
        with ProcessPoolExecutor(max_workers=min(args.jobs, len(tasks)),
                                 mp_context=multiprocessing.get_context('spawn')) as pool:
            slices = list(_progress(pool.map(compute_slice, tasks), len(tasks)))
    result = {'mechanism': mechanism.name, 'grid_points': args.points, 'extent': extent,
              'slices': [_summary(s) for s in slices]}
    if motion.cartesian.active:
        result['cartesian_limits'] = cartesian_summary(motion.cartesian)
    if len(slices) > 1 and slices[0].axes == ('x', 'y'):      # slices of positions
        result['volume_estimate'] = volume_between(slices)
    orientation = mechanism.orientation_range(g.home_position, admissible(motion))
    if orientation is not None:
        result['orientation_range_at_home'] = {
            'max_tilt_min': float(orientation.max_tilt.min()),
            'max_tilt_max': float(orientation.max_tilt.max()),
            'yaw_range': list(orientation.yaw_range)}
    if not args.no_plots:
        files = []
        try:
            for s in slices:
                path = args.out / f'slice_z{s.level:+.4f}.png'
                _plot_slice(s, path)
                files.append(str(path))
            if orientation is not None:
                path = args.out / 'orientation_range.png'
                _plot_orientation(orientation, path)
                files.append(str(path))
        except OSError as err:
            return fail(f'--out {args.out}: cannot write the plots: {err.strerror or err}')
        result['plots'] = files
    print_json(result)
    return 0
