# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Inverse dynamics of either supported mechanism behind one interface.

:func:`dynamics_from_parameters` builds a :class:`MechanismDynamics` from the flat parameters
and a mechanism adapter (:mod:`stewart_ros.core.mechanism`); its
:meth:`~MechanismDynamics.compute` takes N trajectory samples (poses, twists and
accelerations of the platform origin in the base frame) and returns the actuator positions,
rates, accelerations and forces, with the reachability of every sample.

``dynamics_model`` chooses the model; ``auto`` (the default) or empty takes the mechanism's
default:

* hexapod (``mechanism: stewart``): ``lagrange`` (massive legs, the default) or
  ``energy_balance`` (massless rods); mass properties from
  :data:`~stewart_ros.core.mass_properties.MASS_PARAMETERS`; an optional external wrench
  per sample; forces positive extending the leg; limit ``leg_force_limit``.
* 3-PRS (``mechanism: 3prs``): ``full`` (the default), ``full_virtual_work`` or
  ``simplified`` (:mod:`stewart_ros.core.prs3.dynamics`); masses, inertia and gravity are
  the mechanism's own parameters; forces along each rail (positive pushes the slider up
  its rising-inward rail); limit ``actuator_force_limit``; no external wrench. Only the
  height, the tilts and their derivatives are taken from each sample
  (:func:`stewart_ros.core.prs3.coordinates_from_motion`, batched in
  :func:`prs3_coordinates`): its x, y and yaw, and their rates, are parasitic and follow
  from the constraints, whatever the sample says.
"""

from dataclasses import dataclass
import math
from typing import NamedTuple

import numpy as np

from stewart_ros.core import ik
from stewart_ros.core.config import DOUBLE_ARRAY, ParamSpec, STRING
from stewart_ros.core.dynamics import make_dynamics_model
from stewart_ros.core.dynamics_base import (DynamicsError, LegForces, make_trajectory,
                                            Trajectory)
from stewart_ros.core.mass_properties import mass_properties_from_parameters
from stewart_ros.core.mechanism import PRS3, STEWART
from stewart_ros.core.pose import quaternion_to_matrix_tuple
from stewart_ros.core.shapes import FloatArray

#: ``dynamics_model`` values that take the mechanism's default model.
AUTO = ('', 'auto')

#: Models of each mechanism, the default first.
MODELS = {STEWART: ('lagrange', 'energy_balance'),
          PRS3: ('full', 'full_virtual_work', 'simplified')}

#: Every model name of every mechanism (``stewart dynamics --model`` choices).
MODEL_NAMES = tuple(name for names in MODELS.values() for name in names)

DYNAMICS_MODEL_PARAMETER = ParamSpec(
    'dynamics_model', STRING, 'Dynamics model; "auto" (or empty) takes the mechanism\'s '
    'default. Hexapod: "lagrange" (default; massive legs, after Geng et al. 1992) or '
    '"energy_balance" (rigid platform on massless rods, after Alyushin & Elenev 2010; leg '
    'masses ignored). 3-PRS: "full" (default; Lagrange multipliers, Li & Xu 2005), '
    '"full_virtual_work" (the same model by virtual work) or "simplified" (leg masses '
    'lumped at the ends, leg rotational inertia neglected).', 'auto')

PRS3_DYNAMICS_PARAMETERS = (
    ParamSpec('actuator_force_limit', DOUBLE_ARRAY, 'Largest admissible absolute slider '
              'force of a 3-PRS, N: one value for all three actuators or one each; 0 means '
              'no limit (reported on /diagnostics when exceeded). The hexapod uses '
              'leg_force_limit instead.', [0.0]),
)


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


def resolve_model(mechanism_name: str, name) -> str:
    """
    Return the model ``dynamics_model`` names for a mechanism (its default when empty/auto).

    :raises DynamicsError: naming ``dynamics_model`` and the accepted values.
    """
    models = MODELS[mechanism_name]
    if name is None or name in AUTO:
        return models[0]
    if name not in models:
        raise DynamicsError(f'dynamics_model: unknown model {name!r} for mechanism '
                            f'{mechanism_name!r}; expected one of {", ".join(models)} (or '
                            'auto for the default)')
    return name


def force_limits(values, count: int) -> FloatArray:
    """
    Per-actuator force limits from ``actuator_force_limit`` (1 or ``count`` values, 0: none).

    :raises DynamicsError: naming ``actuator_force_limit``.
    """
    try:
        a = np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError) as err:
        raise DynamicsError(f'actuator_force_limit: expected numbers, got {values!r}') from err
    if a.size not in (1, count):
        raise DynamicsError(f'actuator_force_limit: expected 1 or {count} values, got '
                            f'{a.size}')
    if not np.all(np.isfinite(a)) or np.any(a < 0.0):
        raise DynamicsError(f'actuator_force_limit: {a.tolist()} N: every value must be '
                            'finite and >= 0 (0: no limit)')
    a = np.where(a == 0.0, math.inf, a)
    return np.broadcast_to(a, (count,)).copy()


class MechanismDynamics:
    """
    Inverse dynamics of one mechanism with one model; build with :func:`dynamics_from_parameters`.

    :param mechanism: a :mod:`stewart_ros.core.mechanism` adapter.
    :param model: a model name of the mechanism (see :data:`MODELS`) or auto/empty.
    :param mass: hexapod mass properties (ignored for the 3-PRS).
    :param force_limit: per-actuator force limits, N (default: hexapod ``mass``'s
        ``leg_force_limit``; 3-PRS none).
    :raises DynamicsError: for a model the mechanism does not have.
    """

    def __init__(self, mechanism, model: str = 'auto', *, mass=None, force_limit=None):
        self.mechanism = mechanism
        self.geometry = mechanism.geometry
        self.model = resolve_model(mechanism.name, model)
        self.actuator_names = tuple(mechanism.actuator_names)
        k = len(self.actuator_names)
        if mechanism.name == STEWART:
            if mass is None:
                raise DynamicsError('the hexapod models need mass properties')
            self.mass = mass
            self._model = make_dynamics_model(self.model, self.geometry, mass)
            limit = mass.leg_force_limit if force_limit is None else force_limit
        else:
            from stewart_ros.core.prs3.fast_dynamics import Prs3FastDynamics
            self.mass = None
            self._model = None
            self._fast = Prs3FastDynamics(self.geometry, self.model)
            limit = np.full(k, math.inf) if force_limit is None else force_limit
        self.force_limit = np.broadcast_to(np.asarray(limit, dtype=float), (k,)).copy()

    @property
    def accepts_wrench(self) -> bool:
        """Tell whether the model takes an external wrench (the hexapod's do)."""
        return self.mechanism.name == STEWART

    def compute(self, positions, quaternions, twists=None, accelerations=None,
                wrenches=None) -> ActuatorDynamics:
        """
        Actuator motion and forces of N samples.

        :param positions: platform origin in B, shape (N, 3) or (3,), m.
        :param quaternions: x, y, z, w, (N, 4) or (4,); normalised here (norm within 1e-3).
        :param twists: ``(v, w)`` of the platform origin in B, (N, 6), m/s and rad/s, or None
            (zero).
        :param accelerations: ``(a, w_dot)``, (N, 6), m/s^2 and rad/s^2, or None (zero).
        :param wrenches: hexapod only: external ``(F, M)`` on the platform at the tool point
            in B, (N, 6), N and N m, or None.
        :raises DynamicsError: for bad shapes or values, a wrench given to a 3-PRS, or forces
            that are not determined at a reachable sample (singular mechanism).
        """
        traj = make_trajectory(positions, quaternions, twists, accelerations, wrenches)
        q = np.asarray(quaternions, dtype=float).reshape(-1, 4)
        q = q / np.linalg.norm(q, axis=1)[:, None]
        if self.mechanism.name == STEWART:
            return self._stewart(traj, q)
        if wrenches is not None and np.any(traj.wrenches):
            raise DynamicsError('wrenches: the 3-PRS models take no external wrench')
        return self._prs3(traj, q)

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
        zero = (0.0,) * 6
        if self.mechanism.name == STEWART:
            try:
                forces, lengths, rates, accelerations = self._model.sample(
                    position, R, twist, acceleration, wrench)
            except (ArithmeticError, ValueError):        # DynamicsError: singular
                return None
            if forces is None:
                return None
            forces = forces.tolist()
        else:
            if wrench is not None and any(wrench):
                return None
            got = self._fast.sample(position, R, zero if twist is None else twist,
                                    zero if acceleration is None else acceleration)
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

    def _result(self, positions, rates, accelerations, forces, reachable, violations):
        return ActuatorDynamics(self.model, self.actuator_names, positions, rates,
                                accelerations, forces, reachable, violations,
                                self.force_limit)

    def _stewart(self, traj: Trajectory, q) -> ActuatorDynamics:
        n, k = len(traj), len(self.actuator_names)
        lengths, reachable = ik.batch_solve(self.geometry, traj.positions, q)
        idx = np.flatnonzero(reachable)
        out = [np.full((n, k), np.nan) for _ in range(4)]
        if idx.size == 1:      # the pure-Python per-sample path
            i = int(idx[0])
            one = self._model.forces(traj.positions[i], traj.rotations[i], traj.twists[i],
                                     traj.accelerations[i], traj.wrenches[i])
            part = LegForces(*(np.asarray(a)[None, :] for a in (
                one.forces, one.lengths, one.rates, one.accelerations)))
        elif idx.size:
            sub = traj if idx.size == n else Trajectory(
                traj.positions[idx], traj.rotations[idx], traj.twists[idx],
                traj.accelerations[idx], traj.wrenches[idx])
            part = self._model.trajectory_forces(sub)
        if idx.size:
            for a, b in zip(out, (part.forces, part.lengths, part.rates, part.accelerations)):
                a[idx] = b
        forces, positions, rates, accel = out
        positions[~reachable] = lengths[~reachable]
        return self._result(positions, rates, accel, forces, reachable,
                            self._violations(traj.positions, q, reachable))

    def _prs3(self, traj: Trajectory, q) -> ActuatorDynamics:
        from stewart_ros.core import prs3
        g = self.geometry
        x, x_dot, x_ddot = prs3_coordinates(traj.positions, traj.rotations, traj.twists,
                                            traj.accelerations)
        # Rates of 1e308 overflow to inf, which the caller refuses: no numpy warning.
        with np.errstate(over='ignore', invalid='ignore', divide='ignore'):
            result = prs3.inverse_dynamics_trajectory(g, self.model, x, x_dot, x_ddot)
        m = result.motion
        with np.errstate(invalid='ignore'):
            reachable = np.all((m.sliders >= g.slider_min) & (m.sliders <= g.slider_max),
                               axis=1)
        singular = np.flatnonzero(reachable & ~result.valid)
        if singular.size:
            i = int(singular[0])
            raise DynamicsError(f'sample {i}: the mechanism is singular at z = {x[i, 0]:.6g} '
                                f'm, psi = {x[i, 1]:.6g} rad, theta = {x[i, 2]:.6g} rad: '
                                'actuator forces are not determined there')
        keep = reachable[:, None]
        rates, accel, forces = (np.where(keep, a, np.nan) for a in (
            m.slider_rates, m.slider_accelerations, result.forces))
        return self._result(np.array(m.sliders), rates, accel, forces, reachable,
                            self._violations(traj.positions, q, reachable))


def prs3_coordinates(positions, rotations, twists, accelerations) -> tuple:
    """
    Batch form of :func:`stewart_ros.core.prs3.coordinates_from_motion` for N samples.

    Takes the height, the tilts ``psi``, ``theta`` and their first and second derivatives
    from full platform motion; x, y, the yaw and their rates are dropped (parasitic).

    :param positions: (N, 3), m.
    :param rotations: R_BP, (N, 3, 3).
    :param twists: ``(v, w)`` of the platform origin in B, (N, 6).
    :param accelerations: ``(a, w_dot)``, (N, 6).
    :returns: ``(x, x_dot, x_ddot)``, each (N, 3): ``(z, psi, theta)`` and derivatives.
    """
    from stewart_ros.core.prs3.orientation import (angular_acceleration, euler_rates_matrix,
                                                   matrix_to_euler)
    phi, psi, theta = matrix_to_euler(rotations)
    E = euler_rates_matrix(psi, theta)
    rates = np.linalg.solve(E, twists[:, 3:, None])[:, :, 0]          # psi, theta, phi
    zero = np.zeros_like(psi)
    bias = angular_acceleration(psi, theta, phi, rates.T, (zero, zero, zero))
    second = np.linalg.solve(E, (accelerations[:, 3:] - bias)[:, :, None])[:, :, 0]
    return (np.stack((positions[:, 2], psi, theta), axis=-1),
            np.stack((twists[:, 2], rates[:, 0], rates[:, 1]), axis=-1),
            np.stack((accelerations[:, 2], second[:, 0], second[:, 1]), axis=-1))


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

    Reads ``dynamics_model``; for the hexapod the mass properties
    (:data:`~stewart_ros.core.mass_properties.MASS_PARAMETERS`, defaults where absent),
    for the 3-PRS ``actuator_force_limit`` (its masses are part of its geometry).

    :param params: parameter names to values.
    :param mechanism: the adapter built from the same parameters.
    :raises ValueError: (a ``DynamicsError`` or ``MassPropertiesError``) naming the
        parameter.
    """
    name = params.get('dynamics_model', DYNAMICS_MODEL_PARAMETER.default)
    if mechanism.name == STEWART:
        resolve_model(STEWART, name)
        mass = mass_properties_from_parameters(params, mechanism.geometry)
        return MechanismDynamics(mechanism, name, mass=mass)
    limit = force_limits(params.get('actuator_force_limit',
                                    PRS3_DYNAMICS_PARAMETERS[0].default),
                         len(mechanism.actuator_names))
    return MechanismDynamics(mechanism, name, force_limit=limit)
