# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The 3-PRS workspace: reachable tilts per height, and the conditioning of each."""

import numpy as np

from stewart_ros.core.prs3.kinematics import batch_solve, condition_number, jacobian
from stewart_ros.core.workspace import Slice


def tilt_slice(geometry, z: float, u, v) -> Slice:
    """
    Reachable tilts ``(psi, theta)`` (rad) of a 3-PRS at height ``z``.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    A, B = np.meshgrid(u, v)
    x = np.c_[np.full(A.size, float(z)), A.ravel(), B.ravel()]
    _, within = batch_solve(geometry, x)
    cond = np.full(A.size, np.nan)
    for k in np.flatnonzero(within):
        cond[k] = condition_number(geometry, jacobian(geometry, *x[k]))
    return Slice(('psi', 'theta'), u, v, float(z), within.reshape(A.shape),
                 cond.reshape(A.shape))
