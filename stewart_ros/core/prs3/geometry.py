# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Frozen, validated geometry and mass properties of a general 3-PRS mechanism.

Limb i (azimuth ``beta_i`` = 0, 120, 240 degrees, unit radial vector ``e_i``) has its rail
point ``A_i = a e_i`` in the base plane and a rail of unit direction
``d0_i = -cos(alpha) e_i + sin(alpha) e_z`` (rising inward for ``alpha < pi/2``, Li & Xu
eq. 13). The slider sits at ``C_i = A_i + d_i d0_i``; a revolute joint with axis normal to the
limb's vertical plane carries a leg of length ``l`` to the spherical joint
``B_i = p + R b e_i`` on the platform. Build one with :func:`make_prs3_geometry`; it
raises :class:`~stewart_ros.core.hexapod.geometry.GeometryError` naming the offending parameter.
"""

from dataclasses import dataclass, replace
import math

import numpy as np

from stewart_ros.core.pose import PoseError, validate_pose
from stewart_ros.core.prs3.kinematics import condition_number, jacobian, solve_ik
from stewart_ros.core.prs3.poses import constrained_pose, coordinates_from_pose, pose_distance
from stewart_ros.core.shapes import FloatArray, Quaternion, Vector3
from stewart_ros.core.validation import checked_array, frozen, GeometryError

#: Largest accepted distance (m, with rotations scaled by the platform radius) between the
#: configured home pose and the constrained pose with the same height and tilts.
HOME_POSE_TOLERANCE = 1e-6

AZIMUTHS = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


@dataclass(frozen=True, eq=False)
class Prs3Geometry:
    """
    Geometry, limits and masses of a 3-PRS mechanism. Arrays are read-only; all SI.

    :ivar base_radius: ``a``, m.
    :ivar platform_radius: ``b``, m; also the characteristic length of pose metrics.
    :ivar leg_length: ``l``, m.
    :ivar rail_angle: ``alpha``, angle of the rails from the base plane, rad.
    :ivar slider_min: stroke lower limits of ``d_i``, shape (3,), m.
    :ivar slider_max: stroke upper limits of ``d_i``, shape (3,), m.
    :ivar platform_mass: kg (centre of mass at the platform origin P).
    :ivar slider_mass: kg, each slider.
    :ivar leg_mass: kg, each leg (uniform slender rod).
    :ivar platform_inertia: inertia tensor about the centre of mass in P axes, kg m^2.
    :ivar gravity: gravity acceleration in the base frame, m/s^2.
    :ivar leg_names: three names, in limb order.
    :ivar base_frame: frame id of B.
    :ivar platform_frame: frame id of P.
    :ivar home: home ``(z, psi, theta)``, m and rad.
    :ivar radial: unit radial vectors ``e_i`` in B (and in P), shape (3, 3).
    :ivar normals: unit normals ``n_i = e_z x e_i`` of the limb planes, shape (3, 3).
    :ivar rail_points: ``A_i`` in B, shape (3, 3), m.
    :ivar rail_directions: ``d0_i`` in B, shape (3, 3).
    :ivar platform_points: ``b e_i``, the spherical joints in P, shape (3, 3), m.
    """

    base_radius: float
    platform_radius: float
    leg_length: float
    rail_angle: float
    slider_min: FloatArray
    slider_max: FloatArray
    platform_mass: float
    slider_mass: float
    leg_mass: float
    platform_inertia: FloatArray
    gravity: Vector3
    leg_names: tuple
    base_frame: str
    platform_frame: str
    home: tuple
    radial: FloatArray
    normals: FloatArray
    rail_points: FloatArray
    rail_directions: FloatArray
    platform_points: FloatArray

    @property
    def characteristic_length(self) -> float:
        """Length (m) that scales rotations against translations: the platform radius."""
        return self.platform_radius

    @property
    def home_position(self) -> Vector3:
        """Home position of P in B (parasitic x, y included), m."""
        return constrained_pose(self, *self.home)[0]

    @property
    def home_quaternion(self) -> Quaternion:
        """Home orientation, quaternion x, y, z, w."""
        return constrained_pose(self, *self.home)[1]


def _scalar(name: str, value, low: float, *, strict: bool = True, high=None) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise GeometryError(name, f'expected a number, got {value!r}')
    v = float(value)
    if not math.isfinite(v) or (v <= low if strict else v < low) or (
            high is not None and v >= high):
        bound = f'> {low:g}' if strict else f'>= {low:g}'
        upper = '' if high is None else f' and < {high:g}'
        raise GeometryError(name, f'{v!r} is not {bound}{upper}')
    return v


def _inertia(value) -> FloatArray:
    inertia = checked_array('platform_inertia', value, (9,)).reshape(3, 3)
    if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12):
        raise GeometryError('platform_inertia', 'the inertia tensor is not symmetric')
    ev = np.linalg.eigvalsh(0.5 * (inertia + inertia.T))
    scale = max(float(ev.max()), 1e-300)
    if ev.min() < -1e-12 * scale:
        raise GeometryError('platform_inertia', f'principal moments {ev.tolist()} are not >= 0')
    if ev[0] + ev[1] < ev[2] * (1.0 - 1e-9):
        raise GeometryError('platform_inertia', f'principal moments {ev.tolist()} violate the '
                            'triangle inequality of a rigid body')
    return 0.5 * (inertia + inertia.T)


def make_prs3_geometry(*, base_radius, platform_radius, leg_length, rail_angle, slider_min,
                       slider_max, home_pose, platform_mass=0.0, slider_mass=0.0,
                       leg_mass=0.0, platform_inertia=(0.0,) * 9,
                       gravity=(0.0, 0.0, -9.80665), leg_names=None, base_frame='base',
                       platform_frame='platform',
                       home_tolerance: float = HOME_POSE_TOLERANCE) -> Prs3Geometry:
    """
    Validate a 3-PRS description and build its :class:`Prs3Geometry`.

    :param base_radius: ``a`` > 0, m.
    :param platform_radius: ``b`` > 0, m.
    :param leg_length: ``l`` > 0, m.
    :param rail_angle: ``alpha`` in [0, pi), rad.
    :param slider_min: 3 stroke lower limits, m.
    :param slider_max: 3 stroke upper limits, m, each above its lower limit.
    :param home_pose: 7 values x, y, z, qx, qy, qz, qw. Only z and the tilts are free: the
        pose must equal the constrained pose with the same ``(z, psi, theta)`` within
        ``home_tolerance``; it must be reachable with the default leg branch, inside the
        stroke limits and away from singularities.
    :param platform_mass: kg, >= 0.
    :param slider_mass: kg, >= 0.
    :param leg_mass: kg, >= 0.
    :param platform_inertia: 9 values, row-major, about the centre of mass in P axes, kg m^2.
    :param gravity: 3 values in B, m/s^2.
    :param leg_names: 3 distinct non-empty names (default ``leg_1`` .. ``leg_3``).
    :param home_tolerance: see ``home_pose``, m.
    :raises GeometryError: naming the parameter, the value and the reason.
    """
    a = _scalar('base_radius', base_radius, 0.0)
    b = _scalar('platform_radius', platform_radius, 0.0)
    leg = _scalar('leg_length', leg_length, 0.0)
    alpha = _scalar('rail_angle', rail_angle, 0.0, strict=False, high=math.pi)
    lo = checked_array('slider_min', slider_min, (3,))
    hi = checked_array('slider_max', slider_max, (3,))
    names = ('leg_1', 'leg_2', 'leg_3') if leg_names is None else tuple(leg_names)
    if len(names) != 3 or not all(isinstance(n, str) and n for n in names):
        raise GeometryError('leg_names', f'expected 3 non-empty names, got {list(names)!r}')
    if len(set(names)) != 3:
        raise GeometryError('leg_names', f'names must be distinct, got {list(names)!r}')
    for i in range(3):
        if not lo[i] < hi[i]:
            raise GeometryError('slider_max', f'leg {names[i]}: {hi[i]:g} m is not greater '
                                f'than slider_min {lo[i]:g} m')
    masses = [_scalar(n, v, 0.0, strict=False) for n, v in (
        ('platform_mass', platform_mass), ('slider_mass', slider_mass),
        ('leg_mass', leg_mass))]
    inertia = _inertia(platform_inertia)
    g = checked_array('gravity', gravity, (3,))
    for name, frame in (('base_frame', base_frame), ('platform_frame', platform_frame)):
        if not isinstance(frame, str) or not frame:
            raise GeometryError(name, f'expected a non-empty frame id, got {frame!r}')
    home = checked_array('home_pose', home_pose, (7,))
    try:
        home_p, home_q = validate_pose(home[:3], home[3:])
    except PoseError as err:
        raise GeometryError('home_pose', str(err)) from err
    radial = np.array([[math.cos(t), math.sin(t), 0.0] for t in AZIMUTHS])
    normals = np.array([[-math.sin(t), math.cos(t), 0.0] for t in AZIMUTHS])
    rails = np.hstack((-math.cos(alpha) * radial[:, :2], np.full((3, 1), math.sin(alpha))))
    geometry = Prs3Geometry(
        base_radius=a, platform_radius=b, leg_length=leg, rail_angle=alpha,
        slider_min=frozen(lo), slider_max=frozen(hi), platform_mass=masses[0],
        slider_mass=masses[1], leg_mass=masses[2], platform_inertia=frozen(inertia),
        gravity=frozen(g), leg_names=names, base_frame=base_frame,
        platform_frame=platform_frame, home=(0.0, 0.0, 0.0), radial=frozen(radial),
        normals=frozen(normals), rail_points=frozen(a * radial),
        rail_directions=frozen(rails), platform_points=frozen(b * radial))
    return _with_checked_home(geometry, home_p, home_q, home_tolerance)


def _with_checked_home(geometry, position, quaternion, tolerance) -> Prs3Geometry:
    z, psi, theta = coordinates_from_pose(position, quaternion)
    p, q = constrained_pose(geometry, z, psi, theta)
    gap = pose_distance(position, quaternion, p, q, geometry.platform_radius)
    if not gap <= tolerance:
        raise GeometryError('home_pose', f'not a pose of the mechanism: with z = {z:.6g} m, '
                            f'psi = {psi:.6g} rad, theta = {theta:.6g} rad the constraints '
                            f'give x = {p[0]:.6g} m, y = {p[1]:.6g} m, quaternion '
                            f'{np.round(q, 9).tolist()} (off by {gap:.3g} m)')
    geometry = replace(geometry, home=(float(z), float(psi), float(theta)))
    solution = solve_ik(geometry, z, psi, theta)
    if not solution.reachable:
        raise GeometryError('home_pose', 'the legs cannot reach the home pose: '
                            + ', '.join(geometry.leg_names[i] for i in solution.unreachable))
    if solution.violations:
        raise GeometryError('home_pose', 'home pose is outside the limits: '
                            + '; '.join(str(v) for v in solution.violations))
    cond = condition_number(geometry, jacobian(geometry, z, psi, theta))
    if not cond < 1e8:
        raise GeometryError('home_pose', f'the mechanism is singular at the home pose '
                            f'(Jacobian condition number {cond:.3g})')
    return geometry
