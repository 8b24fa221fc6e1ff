# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
What the assembly-mode tracker asks of a mechanism's forward kinematics, and its answers.

A backend turns measured actuator positions into candidate platform poses: Newton's answer
from the predicted or previous pose every cycle, and every real assembly mode where a closed
form or an elimination exists (at start-up, on demand, or when the Newton answer cannot be
certified unique). :class:`~stewart_ros.core.tracking.FKTracker` then applies the same
delta-neighbourhood rule whatever the mechanism. It asks a backend for:

* ``check``: the measurement as floats, refused when not finite or beyond any pose;
* ``actuators_at``: the actuator positions of a pose (for a tracker started from a pose);
* ``first_order``: how far the pose moves, to first order, when the actuators move from one
  measurement to the next (``|J^-1 dL|`` in the pose metric): the size of the motion;
* ``certify``: whether the solution found is provably the only one near the previous pose
  (hexapod: :mod:`stewart_ros.core.hexapod.fk.certificate`; None where no certificate exists);
* ``admissible``: the start-up rule's filter (limits, and the side of the base where the
  home pose is);
* ``solve``: one solve from a seed, with the solver's own status (:class:`FKSolve`).

A candidate may carry a ``branch`` (mechanism-specific data that identifies its assembly
mode, e.g. the leg roots of a 3-PRS), which the tracker hands back to the next Newton solve.
"""

from dataclasses import dataclass

import numpy as np

#: ``fk_method`` values: every mode in closed form (where a mechanism has one), Newton, or
#: the mechanism's choice.
CLOSED_FORM = 'closed_form'
NEWTON = 'newton'
AUTO = 'auto'
#: :attr:`FKSolve.method` of every mode found by an elimination.
ALL_MODES = 'all_modes'


class FKInputError(ValueError):
    """Actuator positions that cannot be used (wrong size, not finite, beyond any pose)."""


#: Measured actuator positions beyond this many times the mechanism's size are refused as
#: beyond any pose (finite but absurd values such as 1e308, which overflow the solvers).
MEASUREMENT_BOUND_FACTOR = 10.0


@dataclass(frozen=True)
class Candidates:
    """
    Candidate poses of one measurement, one entry per candidate, in plain Python floats.

    Plain sequences rather than arrays: a tracking cycle has one to a few dozen candidates,
    where numpy's per-call overhead would cost more than the arithmetic done on them.

    :ivar positions: ``(x, y, z)`` of each, m.
    :ivar quaternions: ``(x, y, z, w)`` of each.
    :ivar rotations: the nine row-major entries of each rotation matrix.
    :ivar residuals: largest actuator error of each, m.
    :ivar branches: per-candidate assembly-mode data (or None entries).
    :ivar iterations: Newton iterations spent (0 for a closed form).
    :ivar every_mode: True when these are every real assembly mode of the measurement.
    """

    positions: list
    quaternions: list
    rotations: list
    residuals: list
    branches: tuple
    iterations: int = 0
    every_mode: bool = False

    def arrays(self):
        """Return positions (n, 3), quaternions (n, 4) and rotations (n, 3, 3) as arrays."""
        return (np.array(self.positions, dtype=float).reshape(-1, 3),
                np.array(self.quaternions, dtype=float).reshape(-1, 4),
                np.array(self.rotations, dtype=float).reshape(-1, 3, 3))


@dataclass(frozen=True)
class FKSolve:
    """
    One forward-kinematics solve as reported to a user (``stewart fk``).

    :ivar method: ``'closed_form'`` (every mode of a 6-3 hexapod), ``'all_modes'`` (every
        mode by elimination) or ``'newton'`` (one solution from a seed).
    :ivar status: the solver's status (``ok``, ``no_real_solution``, ``converged``, ...).
    :ivar candidates: the solutions found (possibly none).
    :ivar reason: why there is none, else empty.
    :ivar iterations: Newton iterations (0 for every mode).
    """

    method: str
    status: str
    candidates: Candidates
    reason: str = ''
    iterations: int = 0

    @property
    def every_mode(self) -> bool:
        """Tell whether the solutions are every real assembly mode."""
        return self.method != NEWTON


class NoCandidates(Exception):
    """No candidate: ``real`` False means the measurement admits no real pose at all."""

    def __init__(self, reason: str, *, real: bool = True):
        super().__init__(reason)
        self.reason = reason
        self.real = real
