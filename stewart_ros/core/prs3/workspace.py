# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""The 3-PRS workspace: reachable tilts per height, and the conditioning of each."""

import numpy as np

from stewart_ros.core.prs3.kinematics import batch_solve, condition_number, jacobian
from stewart_ros.core.prs3.poses import constrained_poses
from stewart_ros.core.workspace import Slice


def tilt_slice(geometry, z: float, u, v, admissible=None) -> Slice:
    """
    Reachable tilts ``(psi, theta)`` (rad) of a 3-PRS at height ``z``.

    :param geometry: a :class:`~stewart_ros.core.prs3.geometry.Prs3Geometry`.
    :param admissible: None, or a function of platform poses ``(P (N, 3), Q (N, 4))``
        returning which of them are allowed, shape (N,) bool (e.g. the Cartesian soft
        limits); it sees the poses reached, parasitic motion included.
    """
    u, v = np.asarray(u, float), np.asarray(v, float)
    A, B = np.meshgrid(u, v)
    x = np.c_[np.full(A.size, float(z)), A.ravel(), B.ravel()]
    _, within = batch_solve(geometry, x)
    if admissible is not None:
        within &= np.asarray(admissible(*constrained_poses(geometry, x)), dtype=bool)
    cond = np.full(A.size, np.nan)
    for k in np.flatnonzero(within):
        cond[k] = condition_number(geometry, jacobian(geometry, *x[k]))
    return Slice(('psi', 'theta'), u, v, float(z), within.reshape(A.shape),
                 cond.reshape(A.shape))
