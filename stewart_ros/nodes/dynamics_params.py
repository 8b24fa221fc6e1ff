# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Parameters of ``dynamics_node`` beyond the shared geometry (pure data, no ROS import).

:data:`PARAMETERS` lists every one (for the README and ``stewart check-config``); the node
declares only those of its mechanism (:func:`node_parameters`): the hexapod's mass
properties, or the 3-PRS's ``actuator_force_limit`` (whose masses, inertia and gravity are
mechanism parameters).
"""

from stewart_ros.core.config import DOUBLE, INTEGER, ParamSpec
from stewart_ros.core.mass_properties import MASS_PARAMETERS
from stewart_ros.core.mechanism import STEWART
from stewart_ros.core.mechanism_dynamics import (DYNAMICS_MODEL_PARAMETER,
                                                 PRS3_DYNAMICS_PARAMETERS)

COMMON_PARAMETERS = (
    ParamSpec('quaternion_tolerance', DOUBLE, 'Largest accepted | |q| - 1 | of a trajectory '
              'orientation; accepted quaternions are normalised.', 1e-3, low=1e-9, high=0.5),
    ParamSpec('wrench_timeout', DOUBLE, 'An external_wrench older than this (s, node clock) '
              'is not applied; 0 applies the last wrench forever (hexapod only).', 0.5,
              low=0.0, high=3600.0),
    ParamSpec('diagnostics_period', DOUBLE, 'Period of the /diagnostics status, s.', 1.0,
              low=0.01, high=3600.0),
    ParamSpec('warn_throttle_period', DOUBLE, 'Smallest interval between two warnings about '
              'rejected trajectories or force limits, s.', 1.0, low=0.0, high=3600.0),
    ParamSpec('qos_depth', INTEGER, 'History depth of the trajectory and command topics.', 10,
              low=1, high=10000, read_only=True),
)

PARAMETERS = ((DYNAMICS_MODEL_PARAMETER,) + MASS_PARAMETERS + PRS3_DYNAMICS_PARAMETERS
              + COMMON_PARAMETERS)


def node_parameters(mechanism: str) -> tuple:
    """Return the specs the node declares for a mechanism (``stewart`` or ``3prs``)."""
    own = MASS_PARAMETERS if mechanism == STEWART else PRS3_DYNAMICS_PARAMETERS
    return (DYNAMICS_MODEL_PARAMETER,) + own + COMMON_PARAMETERS


def check(values: dict, mechanism) -> list:
    """
    Return what ``dynamics_node`` refuses at start-up beyond the schema (empty when all is well).

    Builds the dynamics model as the node does: the model name, the mass properties (leg
    lengths against the strokes, the inertia tensor, magnitudes), the force limits.

    :param values: every parameter, coerced, defaults filled in.
    :param mechanism: the validated :mod:`stewart_ros.core.mechanism` adapter.
    """
    from stewart_ros.core.mechanism_dynamics import dynamics_from_parameters
    own = {s.name for s in node_parameters(mechanism.name)}
    try:
        dynamics_from_parameters({k: v for k, v in values.items() if k in own}, mechanism)
    except ValueError as err:
        return [str(err)]
    return []
