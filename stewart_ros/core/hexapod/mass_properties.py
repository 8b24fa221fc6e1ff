# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Frozen, validated mass properties of a Gough-Stewart platform and its six legs.

The leg model follows Geng et al. (1992), section 2: each leg is a stationary cylinder of
length ``2 d`` and mass ``mbar``, uniform from the base joint, and a moving rod of fixed
length ``eta`` and mass ``m``, uniform over the last ``eta`` of the leg (ending at the
platform joint). Legs are slender: no inertia about their own axis. Build the properties
with :func:`make_mass_properties` or :func:`mass_properties_from_parameters`; both raise
:class:`MassPropertiesError` naming the parameter, the value and the reason.
"""

from dataclasses import dataclass

import numpy as np

from stewart_ros.core.hexapod.geometry import StewartGeometry
from stewart_ros.core.params import (DOUBLE, DOUBLE_ARRAY, FORCE_BOUND, GRAVITY_BOUND,
                                     INERTIA_BOUND, LENGTH_BOUND, MASS_BOUND, ParamSpec)
from stewart_ros.core.shapes import FloatArray, Vector3
from stewart_ros.core.validation import checked_array, frozen, GeometryError

#: Relative tolerance on the symmetry and the triangle inequality of the inertia tensor.
INERTIA_TOLERANCE = 1e-9

STANDARD_GRAVITY = 9.80665


class MassPropertiesError(GeometryError):
    """Invalid mass properties; ``parameter`` names the offending parameter."""


@dataclass(frozen=True, eq=False)
class MassProperties:
    """
    Masses, centre of mass, inertia, gravity and force limits. Arrays are read-only.

    :ivar platform_mass: M, kg.
    :ivar platform_com: centre of mass of the platform in P, shape (3,), m.
    :ivar platform_inertia: inertia tensor about the CoM in platform axes, (3, 3), kg m^2.
    :ivar gravity: gravitational acceleration in B, shape (3,), m/s^2.
    :ivar leg_cylinder_mass: mbar_i, shape (6,), kg.
    :ivar leg_cylinder_length: 2 d_i, shape (6,), m.
    :ivar leg_rod_mass: m_i, shape (6,), kg.
    :ivar leg_rod_length: eta_i, shape (6,), m.
    :ivar tool_point: point of application of the external wrench, in P, shape (3,), m.
    :ivar leg_force_limit: largest admissible |f_i|, shape (6,), N.
    """

    platform_mass: float
    platform_com: Vector3
    platform_inertia: FloatArray
    gravity: Vector3
    leg_cylinder_mass: FloatArray
    leg_cylinder_length: FloatArray
    leg_rod_mass: FloatArray
    leg_rod_length: FloatArray
    tool_point: Vector3
    leg_force_limit: FloatArray

    @property
    def legs_massless(self) -> bool:
        """Tell whether every cylinder and rod has zero mass."""
        return not (np.any(self.leg_cylinder_mass) or np.any(self.leg_rod_mass))

    def with_massless_legs(self) -> 'MassProperties':
        """Return a copy with zero leg masses (the rigid-platform, massless-rod model)."""
        zero = frozen(np.zeros(6))
        values = {k: getattr(self, k) for k in self.__dataclass_fields__}
        values.update(leg_cylinder_mass=zero, leg_rod_mass=zero)
        return MassProperties(**values)


MASS_PARAMETERS = (
    ParamSpec('platform_mass', DOUBLE, 'Mass of the moving platform with its payload, kg.',
              10.0, low=0.0, high=1e7),
    ParamSpec('platform_com', DOUBLE_ARRAY, 'Centre of mass of the platform in the platform '
              'frame (x, y, z), m.', [0.0, 0.0, 0.05], size=3, low=-LENGTH_BOUND,
              high=LENGTH_BOUND),
    ParamSpec('platform_inertia', DOUBLE_ARRAY, 'Inertia tensor of the platform about its '
              'centre of mass in platform axes, 9 values row-major, kg m^2.',
              [0.16, 0.0, 0.0, 0.0, 0.16, 0.0, 0.0, 0.0, 0.31], size=9, low=-INERTIA_BOUND,
              high=INERTIA_BOUND),
    ParamSpec('gravity', DOUBLE_ARRAY, 'Gravitational acceleration in the base frame, m/s^2.',
              [0.0, 0.0, -STANDARD_GRAVITY], size=3, low=-GRAVITY_BOUND, high=GRAVITY_BOUND),
    ParamSpec('leg_cylinder_mass', DOUBLE_ARRAY, 'Mass of the stationary cylinder of each '
              'leg (uniform from the base joint), kg.', [1.5] * 6, size=6, low=0.0,
              high=MASS_BOUND),
    ParamSpec('leg_cylinder_length', DOUBLE_ARRAY, 'Length 2d of the stationary cylinder of '
              'each leg, m; at most the minimum leg length.', [0.45] * 6, size=6, low=0.0,
              high=LENGTH_BOUND),
    ParamSpec('leg_rod_mass', DOUBLE_ARRAY, 'Mass of the moving rod of each leg (uniform '
              'over the last rod length, ending at the platform joint), kg.', [0.8] * 6,
              size=6, low=0.0, high=MASS_BOUND),
    ParamSpec('leg_rod_length', DOUBLE_ARRAY, 'Length eta of the moving rod of each leg, m; '
              'at most the minimum leg length.', [0.35] * 6, size=6, low=0.0,
              high=LENGTH_BOUND),
    ParamSpec('tool_point', DOUBLE_ARRAY, 'Point of application of the external wrench in '
              'the platform frame, m.', [0.0, 0.0, 0.0], size=3, low=-LENGTH_BOUND,
              high=LENGTH_BOUND),
    ParamSpec('leg_force_limit', DOUBLE_ARRAY, 'Largest admissible absolute leg force of '
              'each leg, N (reported on /diagnostics when exceeded).', [2000.0] * 6, size=6,
              low=0.0, high=FORCE_BOUND),
)

_SPECS = {spec.name: spec for spec in MASS_PARAMETERS}


def _bounded(name: str, values, unit: str, labels=None):
    """
    Return ``values`` when every one lies inside its spec's range, else raise.

    The ranges keep the products the models form (mass x gravity x lever arm, inertia x
    angular acceleration...) finite: beyond them a value is refused here rather than
    making every later trajectory come out as inf or NaN.
    """
    spec = _SPECS[name]
    flat = np.asarray(values, dtype=float).reshape(-1)
    for k, v in enumerate(flat):
        if not spec.low <= v <= spec.high:
            where = labels[k] if labels is not None else f'value {k}'
            raise MassPropertiesError(name, f'{where}: {v:g} {unit} is outside the admissible '
                                      f'range [{spec.low:g}, {spec.high:g}] {unit}')
    return values


def _check_inertia(inertia: FloatArray, mass: float, tol: float) -> None:
    name = 'platform_inertia'
    scale = float(np.abs(inertia).max())
    if mass == 0.0:
        if scale != 0.0:
            raise MassPropertiesError(name, 'a platform of zero mass must have zero inertia, '
                                      f'got {inertia.reshape(-1).tolist()}')
        return
    asym = float(np.abs(inertia - inertia.T).max())
    if asym > tol * max(scale, 1e-300):
        raise MassPropertiesError(name, f'tensor is not symmetric (largest |I - I^T| = '
                                  f'{asym:.3g} kg m^2): give the 9 values row-major')
    moments = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    if moments[0] <= 0.0:
        raise MassPropertiesError(name, f'tensor is not positive definite (principal '
                                  f'moments {moments.tolist()} kg m^2)')
    if moments[0] + moments[1] < moments[2] * (1.0 - tol):
        raise MassPropertiesError(name, f'principal moments {moments.tolist()} kg m^2 violate '
                                  'the triangle inequality I1 + I2 >= I3: no rigid body has '
                                  'them')


def make_mass_properties(geometry: StewartGeometry, *, platform_mass, platform_com,
                         platform_inertia, gravity, leg_cylinder_mass, leg_cylinder_length,
                         leg_rod_mass, leg_rod_length, tool_point, leg_force_limit,
                         inertia_tolerance: float = INERTIA_TOLERANCE) -> MassProperties:
    """
    Validate mass properties against a geometry and build :class:`MassProperties`.

    :param geometry: the hexapod whose legs these are (for the stroke limits).
    :param platform_mass: M, kg, >= 0.
    :param platform_com: 3 values, CoM in P, m.
    :param platform_inertia: 9 values row-major (or 3x3), about the CoM, platform axes.
    :param gravity: 3 values, m/s^2, in B.
    :param leg_cylinder_mass: 6 values, kg, >= 0.
    :param leg_cylinder_length: 6 values 2d, m, in [0, leg_min_length].
    :param leg_rod_mass: 6 values, kg, >= 0.
    :param leg_rod_length: 6 values eta, m, in (0, leg_min_length].
    :param tool_point: 3 values, point of the external wrench in P, m.
    :param leg_force_limit: 6 values, N, > 0.
    :param inertia_tolerance: relative tolerance of the symmetry and triangle checks.
    :raises MassPropertiesError: naming the parameter, the value and the reason.
    """
    mass = float(checked_array('platform_mass', platform_mass, (1,), MassPropertiesError)[0])
    if mass < 0.0:
        raise MassPropertiesError('platform_mass', f'{mass:g} kg is negative')
    if mass > _SPECS['platform_mass'].high:
        raise MassPropertiesError('platform_mass', f'{mass:g} kg is above '
                                  f'{_SPECS["platform_mass"].high:g} kg')
    com = _bounded('platform_com', checked_array('platform_com', platform_com, (3,),
                                                 MassPropertiesError), 'm')
    inertia = _bounded('platform_inertia', checked_array(
        'platform_inertia', platform_inertia, (3, 3), MassPropertiesError), 'kg m^2')
    _check_inertia(inertia, mass, inertia_tolerance)
    g = _bounded('gravity', checked_array('gravity', gravity, (3,), MassPropertiesError),
                 'm/s^2')
    raw = {'leg_cylinder_mass': (leg_cylinder_mass, 'kg'),
           'leg_cylinder_length': (leg_cylinder_length, 'm'),
           'leg_rod_mass': (leg_rod_mass, 'kg'), 'leg_rod_length': (leg_rod_length, 'm'),
           'leg_force_limit': (leg_force_limit, 'N')}
    legs = {}
    for name, (value, unit) in raw.items():
        values = checked_array(name, value, (6,), MassPropertiesError)
        for i, v in enumerate(values):
            if v < 0.0 or (v == 0.0 and name in ('leg_rod_length', 'leg_force_limit')):
                raise MassPropertiesError(name, f'{geometry.leg_names[i]}: {v:g} {unit} is '
                                          f'not {">" if v == 0.0 else ">="} 0')
        legs[name] = _bounded(name, values, unit, geometry.leg_names)
    for i, leg in enumerate(geometry.leg_names):
        lmin, lmax = geometry.leg_min_length[i], geometry.leg_max_length[i]
        eta, two_d = legs['leg_rod_length'][i], legs['leg_cylinder_length'][i]
        if eta > lmin:
            raise MassPropertiesError('leg_rod_length', f'{leg}: rod of {eta:g} m is longer '
                                      f'than the minimum leg length {lmin:g} m (it would '
                                      'reach past the base joint)')
        if two_d > lmin:
            raise MassPropertiesError('leg_cylinder_length', f'{leg}: cylinder of {two_d:g} '
                                      f'm is longer than the minimum leg length {lmin:g} m '
                                      '(it would reach past the platform joint)')
        heavy = legs['leg_rod_mass'][i] > 0.0 or legs['leg_cylinder_mass'][i] > 0.0
        if heavy and two_d + eta < lmax:
            raise MassPropertiesError('leg_rod_length', f'{leg}: cylinder {two_d:g} m + rod '
                                      f'{eta:g} m is shorter than the maximum leg length '
                                      f'{lmax:g} m (the rod would leave the cylinder)')
    return MassProperties(
        platform_mass=mass, platform_com=frozen(com),
        platform_inertia=frozen(0.5 * (inertia + inertia.T)), gravity=frozen(g),
        leg_cylinder_mass=frozen(legs['leg_cylinder_mass']),
        leg_cylinder_length=frozen(legs['leg_cylinder_length']),
        leg_rod_mass=frozen(legs['leg_rod_mass']),
        leg_rod_length=frozen(legs['leg_rod_length']),
        tool_point=frozen(_bounded('tool_point', checked_array(
            'tool_point', tool_point, (3,), MassPropertiesError), 'm')),
        leg_force_limit=frozen(legs['leg_force_limit']))


def mass_properties_from_parameters(params: dict, geometry: StewartGeometry,
                                    **tolerances) -> MassProperties:
    """
    Build mass properties from a flat parameter dict (ROS parameters or YAML).

    Absent parameters take the defaults of :data:`MASS_PARAMETERS`.

    :param params: parameter names to values.
    :param geometry: the validated hexapod geometry.
    :param tolerances: keyword-only tolerances forwarded to :func:`make_mass_properties`.
    :raises MassPropertiesError: naming the invalid parameter.
    """
    values = {spec.name: params.get(spec.name, spec.default) for spec in MASS_PARAMETERS}
    return make_mass_properties(geometry, **values, **tolerances)
