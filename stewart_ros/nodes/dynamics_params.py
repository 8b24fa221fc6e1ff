# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Parameters of ``dynamics_node`` beyond the shared geometry (pure data, no ROS import).

:data:`PARAMETERS` lists every one (for the README and ``stewart check-config``); the node
declares only those of its mechanism (:func:`node_parameters`): the parameters its
dynamics read (the hexapod's mass properties, the 3-PRS's ``actuator_force_limit``, whose
masses, inertia and gravity are mechanism parameters).
"""

from stewart_ros.core.dynamics import dynamics_from_parameters, DYNAMICS_MODEL_PARAMETER
from stewart_ros.core.params import DOUBLE, INTEGER, ParamSpec, Problem
from stewart_ros.core.registry import mechanism_class, MECHANISMS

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

PARAMETERS = ((DYNAMICS_MODEL_PARAMETER,)
              + tuple(s for m in MECHANISMS.values() for s in m.dynamics_parameters)
              + COMMON_PARAMETERS)


def node_parameters(mechanism: str) -> tuple:
    """Return the specs the node declares for a mechanism (its ``dynamics_parameters``)."""
    return ((DYNAMICS_MODEL_PARAMETER,) + mechanism_class(mechanism).dynamics_parameters
            + COMMON_PARAMETERS)


def model_values(values: dict, mechanism: str) -> dict:
    """Return the values of the model's own parameters (not the common ones) among ``values``."""
    common = {s.name for s in COMMON_PARAMETERS}
    return {s.name: values[s.name] for s in node_parameters(mechanism)
            if s.name not in common and s.name in values}


def make_dynamics(values: dict, mechanism):
    """
    Build the dynamics the parameters describe, as ``dynamics_node`` does.

    :param values: parameter values (those of the model are read, defaults where absent).
    :raises ValueError: naming the parameter.
    """
    return dynamics_from_parameters(model_values(values, mechanism.name), mechanism)


def check(values: dict, mechanism) -> list:
    """
    Return what ``dynamics_node`` refuses at start-up beyond the schema (empty when all is well).

    Builds the dynamics model as the node does: the model name, the mass properties (leg
    lengths against the strokes, the inertia tensor, magnitudes), the force limits.

    :param values: every parameter, coerced, defaults filled in.
    :param mechanism: the validated :mod:`stewart_ros.core.mechanism` adapter.
    :returns: :class:`~stewart_ros.core.params.Problem` list.
    """
    try:
        make_dynamics(values, mechanism)
    except ValueError as err:
        return [Problem.of(err)]
    return []
