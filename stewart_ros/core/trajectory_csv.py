# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Trajectory files: CSV with a header row, SI units, base frame.

Columns ``t,px,py,pz,qx,qy,qz,qw`` are required; ``vx,vy,vz,wx,wy,wz`` (twist of the
platform origin), ``ax,ay,az,dwx,dwy,dwz`` (its derivative) and ``fx,fy,fz,mx,my,mz``
(external wrench at the tool point) are optional groups: all or none of a group. Every
value must be finite and inside :data:`BOUNDS` (far beyond any real motion: a value of
1e308 is finite and absurd, and would make the models overflow).
"""

import csv
from dataclasses import dataclass

import numpy as np

from stewart_ros.core.params import FORCE_BOUND, LENGTH_BOUND

POSE = ('t', 'px', 'py', 'pz', 'qx', 'qy', 'qz', 'qw')
TWIST = ('vx', 'vy', 'vz', 'wx', 'wy', 'wz')
ACCELERATION = ('ax', 'ay', 'az', 'dwx', 'dwy', 'dwz')
WRENCH = ('fx', 'fy', 'fz', 'mx', 'my', 'mz')

#: Largest magnitude of each column group, SI units: times (s), positions (m), quaternion
#: components, velocities (m/s, rad/s), accelerations (m/s^2, rad/s^2), wrench (N, N m).
BOUNDS = {'t': (1e9, 's'), 'px': (LENGTH_BOUND, 'm'), 'qx': (10.0, ''),
          'vx': (1e3, 'm/s'), 'wx': (1e3, 'rad/s'), 'ax': (1e6, 'm/s^2'),
          'dwx': (1e6, 'rad/s^2'), 'fx': (FORCE_BOUND, 'N'), 'mx': (FORCE_BOUND, 'N m')}
_GROUPS = (('t',), ('px', 'py', 'pz'), ('qx', 'qy', 'qz', 'qw'), ('vx', 'vy', 'vz'),
           ('wx', 'wy', 'wz'), ('ax', 'ay', 'az'), ('dwx', 'dwy', 'dwz'), ('fx', 'fy', 'fz'),
           ('mx', 'my', 'mz'))
_GROUP_OF = {name: group[0] for group in _GROUPS for name in group}


class TrajectoryFileError(ValueError):
    """A trajectory file that cannot be used; the message names the row or column."""


@dataclass(frozen=True)
class TrajectoryTable:
    """
    Samples of a trajectory file (N rows).

    :ivar t: times, shape (N,), s.
    :ivar positions: shape (N, 3), m.
    :ivar quaternions: shape (N, 4), x, y, z, w, normalised.
    :ivar twists: shape (N, 6) or None.
    :ivar accelerations: shape (N, 6) or None.
    :ivar wrenches: shape (N, 6) or None.
    """

    t: np.ndarray
    positions: np.ndarray
    quaternions: np.ndarray
    twists: np.ndarray | None = None
    accelerations: np.ndarray | None = None
    wrenches: np.ndarray | None = None

    def __len__(self) -> int:
        """Return the number of samples."""
        return len(self.t)


def _group(header, rows, names, path, required=False):
    present = [n in header for n in names]
    if not any(present):
        if required:
            raise TrajectoryFileError(f'{path}: missing columns {", ".join(names)}')
        return None
    if not all(present):
        missing = [n for n, p in zip(names, present) if not p]
        raise TrajectoryFileError(f'{path}: column group {",".join(names)} is incomplete '
                                  f'(missing {", ".join(missing)})')
    return rows[:, [header.index(n) for n in names]]


def read_trajectory(path, *, quaternion_tolerance: float = 1e-3) -> TrajectoryTable:
    """
    Read and validate a trajectory CSV file.

    :raises TrajectoryFileError: naming the file, row and column of the first problem.
    """
    table = []                        # (line number, fields) of each non-comment row
    try:
        with open(path, newline='', encoding='utf-8') as f:
            reader = csv.reader(f)
            for row in reader:
                if row and not row[0].startswith('#'):
                    table.append((reader.line_num, row))
    except OSError as err:
        raise TrajectoryFileError(f'{path}: cannot read: {err.strerror or err}') from err
    except UnicodeDecodeError as err:
        raise TrajectoryFileError(f'{path}: not UTF-8 text (byte {err.start})') from err
    except csv.Error as err:
        raise TrajectoryFileError(f'{path}: not a CSV file: {err}') from err
    if not table:
        raise TrajectoryFileError(f'{path}: empty file')
    header = [h.strip() for h in table[0][1]]
    if len(table) < 2:
        raise TrajectoryFileError(f'{path}: no samples after the header')
    for line, row in table[1:]:
        if len(row) != len(header):
            raise TrajectoryFileError(f'{path}: line {line}: {len(row)} values, the header '
                                      f'has {len(header)}')
    try:
        rows = np.array([[float(v) for v in row] for _, row in table[1:]])
    except ValueError as err:
        raise TrajectoryFileError(f'{path}: not a number: {err}') from err
    bad = np.argwhere(~np.isfinite(rows))
    if bad.size:
        r, c = bad[0]
        raise TrajectoryFileError(f'{path}: line {table[r + 1][0]}, column {header[c]}: '
                                  'not finite')
    for c, name in enumerate(header):
        bound, unit = BOUNDS.get(_GROUP_OF.get(name), (None, ''))
        if bound is not None and np.any(np.abs(rows[:, c]) > bound):
            r = int(np.flatnonzero(np.abs(rows[:, c]) > bound)[0])
            unit = f' {unit}' if unit else ''
            raise TrajectoryFileError(f'{path}: line {table[r + 1][0]}, column {name}: '
                                      f'{rows[r, c]:g}{unit} is outside [-{bound:g}, '
                                      f'{bound:g}]{unit}')
    pose = _group(header, rows, POSE, path, required=True)
    t = pose[:, 0]
    if np.any(np.diff(t) <= 0.0):
        r = int(np.flatnonzero(np.diff(t) <= 0.0)[0]) + 3
        raise TrajectoryFileError(f'{path}: row {r}, column t: times must increase')
    q = pose[:, 4:8]
    norms = np.linalg.norm(q, axis=1)
    off = np.flatnonzero(np.abs(norms - 1.0) > quaternion_tolerance)
    if off.size:
        raise TrajectoryFileError(f'{path}: row {off[0] + 2}: quaternion norm '
                                  f'{norms[off[0]]:.6g} is not within '
                                  f'{quaternion_tolerance:g} of 1')
    twists = _group(header, rows, TWIST, path)
    accelerations = _group(header, rows, ACCELERATION, path)
    if accelerations is not None and twists is None:
        raise TrajectoryFileError(f'{path}: accelerations given without velocities')
    return TrajectoryTable(t, pose[:, 1:4], q / norms[:, None], twists, accelerations,
                           _group(header, rows, WRENCH, path))


def write_csv(path, header, rows) -> None:
    """Write rows of numbers under a header row (full double precision)."""
    with open(path, 'w', newline='', encoding='utf-8') as f:
        writer = csv.writer(f)
        writer.writerow(header)
        for row in rows:
            writer.writerow([repr(float(v)) for v in row])
