# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Files named on a command line, read and written in a bounded time.

A path may name a FIFO nobody writes to, a terminal, or a FIFO nobody reads: a plain
``open()`` waits for the other end forever. A regular file is read as usual; anything
else (a FIFO, ``<(...)`` process substitution, a device) is read without blocking until
its end, for at most :data:`INPUT_WAIT` seconds; an output FIFO must have a reader.
Failures are ``OSError`` with a ``strerror`` a user can act on, as ``open()``'s are.
"""

import errno
import os
import select
import stat
import time

#: Longest wait for a FIFO or a device named as an input to deliver its end, s.
INPUT_WAIT = 5.0


def is_stream(path) -> bool:
    """Tell whether ``path`` names something other than a regular file or a folder."""
    try:
        mode = os.stat(path).st_mode
    except (OSError, ValueError):
        return False            # open() says why, in the caller's words
    return not (stat.S_ISREG(mode) or stat.S_ISDIR(mode))


def is_fifo(path) -> bool:
    """Tell whether ``path`` names a FIFO or a pipe (``<(...)``): its data is read once."""
    try:
        return stat.S_ISFIFO(os.stat(path).st_mode)
    except (OSError, ValueError):
        return False


def nothing_to_read(wait: float) -> OSError:
    """Return the error of an input that delivered no end within ``wait`` seconds."""
    return OSError(errno.ETIMEDOUT, f'no end of the data after {wait:g} s (a FIFO or a '
                   'device nobody writes to?)')


def read_bytes(path, limit: int, *, wait: float | None = None) -> bytes:
    """
    Return at most ``limit + 1`` bytes of ``path`` (more than ``limit``: too large).

    :param wait: longest time a FIFO or a device may take to deliver its end, s (default
        :data:`INPUT_WAIT`).
    :raises OSError: as ``open()`` does (a folder: ``EISDIR``), or
        :func:`nothing_to_read` when a stream has not ended in time.
    """
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    try:
        mode = os.fstat(fd).st_mode
        if stat.S_ISDIR(mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR))
        if stat.S_ISREG(mode):
            os.set_blocking(fd, True)
            with os.fdopen(os.dup(fd), 'rb') as f:
                return f.read(limit + 1)
        return _read_stream(fd, limit, INPUT_WAIT if wait is None else wait)
    finally:
        os.close(fd)


def _read_stream(fd: int, limit: int, wait: float) -> bytes:
    chunks, size = [], 0
    deadline = time.monotonic() + wait
    poller = select.poll()
    poller.register(fd, select.POLLIN)
    while size <= limit:
        remaining = deadline - time.monotonic()
        if remaining <= 0.0:
            raise nothing_to_read(wait)
        if not poller.poll(remaining * 1e3):
            continue
        try:
            chunk = os.read(fd, min(1 << 16, limit + 1 - size))
        except BlockingIOError:
            continue
        if not chunk:
            break                               # the writer closed it: the end
        chunks.append(chunk)
        size += len(chunk)
    return b''.join(chunks)


def open_output(path, mode: str = 'w', **options):
    """
    Open ``path`` for writing as ``open()`` does, but never wait for a FIFO's reader.

    :raises OSError: as ``open()`` does, and for a FIFO that nobody reads (``ENXIO``) with
        that reason.
    """
    try:
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_TRUNC | os.O_NONBLOCK, 0o666)
    except OSError as err:
        if err.errno == errno.ENXIO:
            raise OSError(errno.ENXIO, 'a FIFO nobody reads') from None
        raise
    if stat.S_ISDIR(os.fstat(fd).st_mode):      # not reached on Linux (EISDIR): portable
        os.close(fd)
        raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR))
    os.set_blocking(fd, True)
    return open(fd, mode, **options)
