# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse dynamics of any mechanism behind one interface.

:func:`dynamics_from_parameters` builds a :class:`MechanismDynamics` from the flat parameters
and a mechanism adapter (:mod:`stewart_ros.core.mechanism`); its
:meth:`~MechanismDynamics.compute` takes N trajectory samples (poses, twists and
accelerations of the platform origin in the base frame) and returns the actuator positions,
rates, accelerations and forces, with the reachability of every sample, and
:meth:`~MechanismDynamics.compute_one` does the same for one sample on Python floats (the
control-rate path).

``dynamics_model`` chooses the model among the mechanism's ``dynamics_models``; ``auto``
(the default) or empty takes the first. The mechanism builds the model
(``mechanism.dynamics_model(name, values)``, see ``stewart_ros.core.hexapod.dynamics.models``
and ``stewart_ros.core.prs3.models``); a model has:

* ``force_limit`` (one value per actuator, N, inf: none) and ``force_limit_parameter`` (the
  parameter that sets it, for messages);
* ``accepts_wrench``: whether it takes an external wrench at the tool point;
* ``trajectory(traj, quaternions)``: positions, rates, accelerations and forces of N
  samples (NaN where unreachable) and the reachability of each;
* ``sample(position, R, twist, acceleration, wrench)``: the same for one regular, reachable
  sample on Python floats, or None for anything it does not take (then :meth:`compute`
  decides and names the limits).
"""

from dataclasses import dataclass
import math
from typing import NamedTuple

import numpy as np

from stewart_ros.core.params import ParamSpec, STRING
from stewart_ros.core.pose import quaternion_to_matrix_tuple
from stewart_ros.core.shapes import FloatArray
from stewart_ros.core.trajectory import DynamicsError, make_trajectory

#: ``dynamics_model`` values that take the mechanism's default model.
AUTO_MODEL = ('', 'auto')

DYNAMICS_MODEL_PARAMETER = ParamSpec(
    'dynamics_model', STRING, 'Dynamics model; "auto" (or empty) takes the mechanism\'s '
    'default. Hexapod: "lagrange" (default; massive legs, after Geng et al. 1992) or '
    '"energy_balance" (rigid platform on massless rods, after Alyushin & Elenev 2010; leg '
    'masses ignored). 3-PRS: "full" (default; Lagrange multipliers, Li & Xu 2005), '
    '"full_virtual_work" (the same model by virtual work) or "simplified" (leg masses '
    'lumped at the ends, leg rotational inertia neglected).', 'auto')


@dataclass(frozen=True)
class ActuatorDynamics:
    """
    Actuator motion and forces of N samples (k actuators: 6 legs or 3 sliders).

    :ivar model: the model used.
    :ivar names: actuator names, k.
    :ivar positions: leg lengths or slider positions, shape (N, k), m (NaN where a 3-PRS
        leg cannot reach).
    :ivar rates: their rates, (N, k), m/s (NaN at unreachable samples).
    :ivar accelerations: their accelerations, (N, k), m/s^2 (NaN at unreachable samples).
    :ivar forces: actuator forces, (N, k), N (NaN at unreachable samples).
    :ivar reachable: (N,) bool, every actuator and joint inside its limits.
    :ivar violations: per sample, the tuple of violated limits (empty where reachable);
        each has ``leg_name``, ``limit``, ``value``, ``bound`` and a readable ``str``.
    :ivar force_limit: largest admissible |force| of each actuator, (k,), N (inf: none).
    """

    model: str
    names: tuple
    positions: FloatArray
    rates: FloatArray
    accelerations: FloatArray
    forces: FloatArray
    reachable: FloatArray
    violations: tuple
    force_limit: FloatArray

    def __len__(self) -> int:
        """Return the number of samples N."""
        return self.forces.shape[0]

    @property
    def first_unreachable(self) -> int | None:
        """Index of the first unreachable sample, or None."""
        bad = np.flatnonzero(~self.reachable)
        return int(bad[0]) if bad.size else None

    @property
    def first_not_finite(self) -> int | None:
        """Index of the first sample whose actuator values are not all finite, or None."""
        finite = np.all(np.isfinite(np.c_[self.positions, self.rates, self.accelerations,
                                          self.forces]), axis=1)
        bad = np.flatnonzero(~finite)
        return int(bad[0]) if bad.size else None

    @property
    def over_limit(self) -> FloatArray:
        """Bool (N, k): where a force exceeds its actuator's limit."""
        with np.errstate(invalid='ignore'):
            return np.abs(self.forces) > self.force_limit

    @property
    def power(self) -> FloatArray:
        """Actuator power ``sum_i f_i rate_i`` of each sample, W."""
        return np.einsum('ni,ni->n', self.forces, self.rates)


class ActuatorSample(NamedTuple):
    """
    Actuator motion and forces of one sample (k actuators), as Python lists.

    The single-sample counterpart of :class:`ActuatorDynamics` (its row 0), from
    :meth:`MechanismDynamics.compute_one`.

    :ivar positions: leg lengths or slider positions, k values, m.
    :ivar rates: their rates, m/s (NaN when unreachable).
    :ivar accelerations: their accelerations, m/s^2 (NaN when unreachable).
    :ivar forces: actuator forces, N (NaN when unreachable).
    :ivar reachable: every actuator and joint inside its limits.
    :ivar violations: the violated limits (empty when reachable).
    """

    positions: list
    rates: list
    accelerations: list
    forces: list
    reachable: bool
    violations: tuple

    def finite(self) -> bool:
        """Tell whether each actuator value (positions, rates, forces...) is finite."""
        isfinite = math.isfinite
        for values in (self.positions, self.rates, self.accelerations, self.forces):
            for v in values:
                if not isfinite(v):
                    return False
        return True


def force_excess(forces, force_limit) -> dict:
    """
    Where forces exceed the actuator limits: the largest excess of each actuator.

    :param forces: (N, k), N (NaN where unknown: not an excess).
    :param force_limit: (k,), N (inf: none).
    :returns: actuator index -> sample index of its largest |force| above the limit, for
        each actuator that exceeds its limit (empty: none does).
    """
    forces = np.asarray(forces, dtype=float)
    with np.errstate(invalid='ignore'):
        excess = np.abs(forces) > force_limit
    return {int(i): int(np.argmax(np.abs(forces[:, i]) * excess[:, i]))
            for i in np.flatnonzero(excess.any(axis=0))}


def peak_force(forces) -> tuple:
    """Return ``(actuator index, |force|)`` of the largest |force| of N samples (N, k), N."""
    peak = np.abs(np.asarray(forces, dtype=float)).max(axis=0)
    leg = int(np.argmax(peak))
    return leg, float(peak[leg])


def resolve_model(mechanism, name) -> str:
    """
    Return the model ``dynamics_model`` names for a mechanism (its default when empty/auto).

    :param mechanism: a mechanism adapter or its class (``dynamics_models``, ``name``).
    :raises DynamicsError: naming ``dynamics_model`` and the accepted values.
    """
    models = mechanism.dynamics_models
    if name is None or name in AUTO_MODEL:
        return models[0]
    if name not in models:
        reason = (f'unknown model {name!r} for mechanism {mechanism.name!r}; expected one of '
                  f'{", ".join(models)} (or auto for the default)')
        raise DynamicsError(f'dynamics_model: {reason}', field='dynamics_model', reason=reason)
    return name


def force_limits(values, count: int) -> FloatArray:
    """
    Per-actuator force limits from ``actuator_force_limit`` (1 or ``count`` values, 0: none).

    :raises DynamicsError: naming ``actuator_force_limit``.
    """
    def refused(reason):
        return DynamicsError(f'actuator_force_limit: {reason}', field='actuator_force_limit',
                             reason=reason)

    try:
        a = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise refused(f'expected numbers, got {values!r}') from err
    if a.size not in (1, count):
        raise refused(f'expected 1 or {count} values, got {a.size}')
    if not np.all(np.isfinite(a)) or np.any(a < 0.0):
        raise refused(f'{a.tolist()} N: every value must be finite and >= 0 (0: no limit)')
    a = np.where(a == 0.0, math.inf, a)
    return np.broadcast_to(a, (count,)).copy()


class MechanismDynamics:
    """
    Inverse dynamics of one mechanism with one model; build with :func:`dynamics_from_parameters`.

    :param mechanism: a :mod:`stewart_ros.core.mechanism` adapter.
    :param model: a model name of the mechanism (its ``dynamics_models``) or auto/empty.
    :param values: checked parameter values the model reads (its ``dynamics_parameters``;
        defaults where absent).
    :raises ValueError: (a ``DynamicsError`` or the mechanism's own) naming the parameter.
    """

    def __init__(self, mechanism, model: str = 'auto', values=None):
        self.mechanism = mechanism
        self.geometry = mechanism.geometry
        self.model = resolve_model(mechanism, model)
        self.actuator_names = tuple(mechanism.actuator_names)
        self._impl = mechanism.dynamics_model(self.model, {} if values is None else values)
        k = len(self.actuator_names)
        self.force_limit = np.broadcast_to(np.asarray(self._impl.force_limit, dtype=float),
                                           (k,)).copy()
        #: The parameter that sets :attr:`force_limit`, for messages.
        self.force_limit_parameter = self._impl.force_limit_parameter
        #: Mass properties of the model, where it has them (hexapod), else None.
        self.mass = getattr(self._impl, 'mass', None)

    @property
    def accepts_wrench(self) -> bool:
        """Tell whether the model takes an external wrench (the hexapod's do)."""
        return self._impl.accepts_wrench

    def compute(self, positions, quaternions, twists=None, accelerations=None,
                wrenches=None) -> ActuatorDynamics:
        """
        Actuator motion and forces of N samples.

        :param positions: platform origin in B, shape (N, 3) or (3,), m.
        :param quaternions: x, y, z, w, (N, 4) or (4,); normalised here (norm within 1e-3).
        :param twists: ``(v, w)`` of the platform origin in B, (N, 6), m/s and rad/s, or None
            (zero).
        :param accelerations: ``(a, w_dot)``, (N, 6), m/s^2 and rad/s^2, or None (zero).
        :param wrenches: external ``(F, M)`` on the platform at the tool point in B, (N, 6),
            N and N m, or None (only for a model that :attr:`accepts_wrench`).
        :raises DynamicsError: for bad shapes or values, a wrench given to a model without
            one, or forces that are not determined at a reachable sample (singular pose).
        """
        traj = make_trajectory(positions, quaternions, twists, accelerations, wrenches)
        q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
        q = q / np.linalg.norm(q, axis=1)[:, None]
        if not self._impl.accepts_wrench and wrenches is not None and np.any(traj.wrenches):
            raise DynamicsError(f'wrenches: the {self.mechanism.name} models take no external '
                                'wrench')
        positions, rates, accel, forces, reachable = self._impl.trajectory(traj, q)
        return ActuatorDynamics(self.model, self.actuator_names, positions, rates, accel,
                                forces, reachable,
                                self._violations(traj.positions, q, reachable),
                                self.force_limit)

    def compute_one(self, position, quaternion, twist=None, acceleration=None,
                    wrench=None) -> ActuatorSample:
        """
        Actuator motion and forces of one sample, in pure Python (the control-rate path).

        Equal to row 0 of :meth:`compute` on the same sample (the tests compare them): a
        reachable, regular sample is evaluated on Python floats without numpy or scipy
        (apart from one small LAPACK solve); any other (unreachable, singular, not finite,
        an arithmetic exception) is handed to :meth:`compute`, which decides and names the
        violated limits.

        :param position: platform origin in B, 3 floats, m.
        :param quaternion: x, y, z, w, 4 floats; normalised here (norm within 1e-3, as in
            :meth:`compute`).
        :param twist: 6 floats or None (zero); :param acceleration: 6 floats or None.
        :param wrench: hexapod only: external ``(F, M)`` at the tool point in B, 6 floats,
            or None.
        :raises DynamicsError: as :meth:`compute`.
        """
        ok = len(position) == 3 and len(quaternion) == 4
        values = tuple(position) + tuple(quaternion)
        for extra, width in ((twist, 6), (acceleration, 6), (wrench, 6)):
            if extra is not None:
                ok = ok and len(extra) == width
                values += tuple(extra)
        out = None
        if ok and all(math.isfinite(v) for v in values):
            qx, qy, qz, qw = quaternion
            norm = math.sqrt(qx * qx + qy * qy + qz * qz + qw * qw)
            if abs(norm - 1.0) <= 1e-3:
                R = quaternion_to_matrix_tuple(qx / norm, qy / norm, qz / norm, qw / norm)
                out = self._one(position, R, twist, acceleration, wrench)
        if out is not None:
            return out
        row = self.compute(*(None if a is None else np.asarray(a, dtype=float)[None, :]
                             for a in (position, quaternion, twist, acceleration, wrench)))
        return ActuatorSample(row.positions[0].tolist(), row.rates[0].tolist(),
                              row.accelerations[0].tolist(), row.forces[0].tolist(),
                              bool(row.reachable[0]), row.violations[0])

    def _one(self, position, R, twist, acceleration, wrench) -> ActuatorSample | None:
        """Pure-Python evaluation of a regular, reachable sample, else None."""
        try:
            got = self._impl.sample(position, R, twist, acceleration, wrench)
        except (ArithmeticError, ValueError):        # DynamicsError: singular
            return None
        if got is None:
            return None
        lengths, rates, accelerations, forces = got
        for values in (lengths, rates, accelerations, forces):
            for v in values:
                if not math.isfinite(v):
                    return None
        return ActuatorSample(lengths, rates, accelerations, forces, True, ())

    def _violations(self, positions, quaternions, reachable) -> tuple:
        out = []
        for k, ok in enumerate(reachable):
            if ok:
                out.append(())
                continue
            try:
                found = tuple(self.mechanism.ik(*positions[k].tolist(),
                                                *quaternions[k].tolist()).violations)
            except ArithmeticError:      # no per-pose answer at all (a 3-PRS turned over)
                found = ()
            out.append(found or (_Unreachable(),))
        return tuple(out)


@dataclass(frozen=True)
class _Unreachable:
    """Stand-in violation when a sample fails a limit the per-pose check did not name."""

    leg_name: str = ''
    limit: str = 'unreachable'
    value: float = math.nan
    bound: float = math.nan

    def __str__(self) -> str:
        return 'outside the limits'

    def as_dict(self) -> dict:
        """Plain-data form for JSON output and diagnostics."""
        return {'leg': self.leg_name, 'limit': self.limit}


def dynamics_from_parameters(params: dict, mechanism) -> MechanismDynamics:
    """
    Build the inverse dynamics of a mechanism from flat parameters (ROS or YAML).

    Reads ``dynamics_model`` and the parameters of the mechanism's dynamics (hexapod: the
    mass properties; 3-PRS: ``actuator_force_limit``, its masses being part of its
    geometry), defaults where absent.

    :param params: parameter names to values.
    :param mechanism: the adapter built from the same parameters.
    :raises ValueError: (a ``DynamicsError`` or the mechanism's own error) naming the
        parameter.
    """
    name = params.get('dynamics_model', DYNAMICS_MODEL_PARAMETER.default)
    return MechanismDynamics(mechanism, name, params)
