# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""Checks shared by the mechanism factories: arrays of the right size, finite, frozen."""

import numpy as np

from stewart_ros.core.shapes import FloatArray


class GeometryError(ValueError):
    """
    An invalid mechanism description.

    :ivar parameter: the offending parameter (also as ``field``, as in the other input errors).
    :ivar reason: why, without the parameter's name.
    """

    def __init__(self, parameter: str, message: str):
        super().__init__(f'{parameter}: {message}')
        self.parameter = self.field = parameter
        self.reason = message


def frozen(a) -> FloatArray:
    """Return a read-only float copy of ``a``."""
    a = np.array(a, dtype=float)
    a.setflags(write=False)
    return a


def checked_array(name: str, value, shape, error=GeometryError) -> FloatArray:
    """
    Convert a parameter to a finite float array of the given shape.

    :param name: parameter name, for the message.
    :param shape: required shape; the value may come flat (e.g. 18 numbers for (6, 3)).
    :param error: exception class taking ``(parameter, message)``.
    :raises error: on non-numbers, a wrong number of values, or a non-finite value.
    """
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as err:
        raise error(name, f'expected numbers, got {value!r}') from err
    size = int(np.prod(shape))
    if a.size != size:
        raise error(name, f'expected {size} values, got {a.size}')
    a = a.reshape(shape)
    bad = np.flatnonzero(~np.isfinite(a.reshape(-1)))
    if bad.size:
        raise error(name, f'value at index {int(bad[0])} is not finite')
    return a
