# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Trajectory files: CSV with a header row, SI units, base frame.

Columns ``t,px,py,pz,qx,qy,qz,qw`` are required; ``vx,vy,vz,wx,wy,wz`` (twist of the
platform origin), ``ax,ay,az,dwx,dwy,dwz`` (its derivative) and ``fx,fy,fz,mx,my,mz``
(external wrench at the tool point) are optional groups: all or none of a group. Every
value must be finite and inside :data:`BOUNDS` (far beyond any real motion: a value of
1e308 is finite and absurd, and would make the models overflow), the times must increase
and the quaternions be of unit norm within the tolerance: the checks of
:mod:`stewart_ros.core.trajectory`, reported by line (or row) and column.
"""

import csv
from dataclasses import dataclass
import errno
import io

import numpy as np

from stewart_ros.core.input_files import is_stream, open_output, read_bytes
from stewart_ros.core.params import FORCE_BOUND, LENGTH_BOUND
from stewart_ros.core.trajectory import (check_bounds, check_finite, check_increasing,
                                         check_unit_quaternions, QUATERNION_NORM_TOLERANCE,
                                         SampleError)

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


#: Longest line read, characters (an endless stream such as /dev/zero is refused, not read
#: until memory runs out; a field longer than the csv module's limit is refused before).
MAX_LINE_CHARS = 1_000_000
#: Most bytes read of a trajectory given as a FIFO or a device (a regular file: no limit).
MAX_STREAM_BYTES = 64_000_000


class TrajectoryFileError(ValueError):
    """
    A trajectory file that cannot be used.

    :ivar path: the file.
    :ivar line: the line of the file at fault (comments counted), or None.
    :ivar row: the row at fault (the header is row 1, comments not counted), or None.
    :ivar column: the column's name, or None.
    :ivar reason: why, without the file and the place.
    """

    def __init__(self, path, reason: str, *, line: int | None = None, row: int | None = None,
                 column: str | None = None):
        where = ', '.join(part for part in (
            line is not None and f'line {line}', row is not None and f'row {row}',
            column is not None and f'column {column}') if part)
        super().__init__(f'{path}: {where}: {reason}' if where else f'{path}: {reason}')
        self.path, self.line, self.row, self.column = path, line, row, column
        self.reason = reason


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
            raise TrajectoryFileError(path, f'missing columns {", ".join(names)}')
        return None
    if not all(present):
        missing = [n for n, p in zip(names, present) if not p]
        raise TrajectoryFileError(path, f'column group {",".join(names)} is incomplete '
                                  f'(missing {", ".join(missing)})')
    return rows[:, [header.index(n) for n in names]]


class _CutStream(io.BytesIO):
    """The bytes read of a stream, at most ``limit``: reading on past them is an error."""

    def __init__(self, data: bytes, limit: int):
        super().__init__(data[:limit])
        self._limit, self._more = limit, len(data) > limit

    def read(self, size=-1):
        return self._checked(super().read(size), size)

    def read1(self, size=-1):
        return self._checked(super().read1(size), size)

    def _checked(self, chunk: bytes, size) -> bytes:
        if not chunk and size != 0 and self._more:
            raise OSError(errno.EFBIG, f'a FIFO or a device of more than {self._limit} bytes')
        return chunk


def _open_text(path):
    """
    Open a trajectory file as text: a regular file as it is, a FIFO or a device read first.

    A stream is read in a bounded time (:func:`~stewart_ros.core.input_files.read_bytes`),
    at most :data:`MAX_STREAM_BYTES` of it; its lines are checked as a file's are.
    """
    if not is_stream(path):
        return open(path, newline='', encoding='utf-8')
    data = read_bytes(path, MAX_STREAM_BYTES)
    return io.TextIOWrapper(_CutStream(data, MAX_STREAM_BYTES), encoding='utf-8', newline='')


def _bounded_lines(f, path):
    """Yield the lines of a text file, refusing one longer than :data:`MAX_LINE_CHARS`."""
    number = 0
    while line := f.readline(MAX_LINE_CHARS + 1):
        number += 1
        if len(line) > MAX_LINE_CHARS:
            raise TrajectoryFileError(path, f'longer than {MAX_LINE_CHARS} characters',
                                      line=number)
        yield line


def read_trajectory(path, *,
                    quaternion_tolerance: float = QUATERNION_NORM_TOLERANCE) -> TrajectoryTable:
    """
    Read and validate a trajectory CSV file.

    :raises TrajectoryFileError: naming the file, row and column of the first problem.
    """
    table = []                        # (line number, fields) of each non-comment row
    try:
        with _open_text(path) as f:
            reader = csv.reader(_bounded_lines(f, path))
            for row in reader:
                if row and not row[0].startswith('#'):
                    table.append((reader.line_num, row))
    except OSError as err:
        raise TrajectoryFileError(path, f'cannot read: {err.strerror or err}') from err
    except UnicodeDecodeError as err:
        raise TrajectoryFileError(path, f'not UTF-8 text (byte {err.start})') from err
    except csv.Error as err:
        raise TrajectoryFileError(path, f'not a CSV file: {err}') from err
    if not table:
        raise TrajectoryFileError(path, 'empty file')
    header = [h.strip() for h in table[0][1]]
    if len(table) < 2:
        raise TrajectoryFileError(path, 'no samples after the header')
    for line, row in table[1:]:
        if len(row) != len(header):
            raise TrajectoryFileError(path, f'{len(row)} values, the header has {len(header)}',
                                      line=line)
    try:
        rows = np.array([[float(v) for v in row] for _, row in table[1:]])
    except ValueError as err:
        raise TrajectoryFileError(path, f'not a number: {err}') from err
    try:
        check_finite('rows', rows)
    except SampleError as err:
        raise TrajectoryFileError(path, 'not finite', line=table[err.index + 1][0],
                                  column=header[err.component]) from err
    for c, name in enumerate(header):
        bound, unit = BOUNDS.get(_GROUP_OF.get(name), (None, ''))
        if bound is None:
            continue
        try:
            check_bounds(name, rows[:, c], bound, unit)
        except SampleError as err:
            raise TrajectoryFileError(path, err.reason, line=table[err.index + 1][0],
                                      column=name) from err
    pose = _group(header, rows, POSE, path, required=True)
    t, q = pose[:, 0], pose[:, 4:8]
    try:
        check_increasing(t)
    except SampleError as err:
        raise TrajectoryFileError(path, 'times must increase', row=err.index + 2,
                                  column='t') from err
    try:
        norms = check_unit_quaternions(q, norm_tolerance=quaternion_tolerance)
    except SampleError as err:
        raise TrajectoryFileError(path, err.reason, row=err.index + 2) from err
    twists = _group(header, rows, TWIST, path)
    accelerations = _group(header, rows, ACCELERATION, path)
    if accelerations is not None and twists is None:
        raise TrajectoryFileError(path, 'accelerations given without velocities')
    return TrajectoryTable(t, pose[:, 1:4], q / norms[:, None], twists, accelerations,
                           _group(header, rows, WRENCH, path))


def write_rows(f, header, rows) -> None:
    """Write rows of numbers under a header row to an open text file (full precision)."""
    writer = csv.writer(f)
    writer.writerow(header)
    writer.writerows([repr(float(v)) for v in row] for row in rows)


def write_csv(path, header, rows) -> None:
    """Write rows of numbers under a header row to a file (full double precision)."""
    with open_output(path, 'w', newline='', encoding='utf-8') as f:
        write_rows(f, header, rows)
