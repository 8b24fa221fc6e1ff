# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Frozen, validated geometry of a Gough-Stewart platform (general 6-6 and the 6-3 class).

Leg i joins the base joint ``b_i = p_BBi`` (base frame B) to the platform joint
``a_i = p_PPi`` (platform frame P); its length is ``l_i = |p + R a_i - b_i|``. Build a
geometry with :func:`make_stewart_geometry`, which validates everything and raises
:class:`GeometryError` naming the offending parameter.
"""

from dataclasses import dataclass
import math

import numpy as np

from stewart_ros.core.hexapod import ik
from stewart_ros.core.pose import PoseError, quaternion_to_matrix, validate_pose
from stewart_ros.core.shapes import FloatArray, JointPoints, Quaternion, Vector3
from stewart_ros.core.validation import checked_array, frozen, GeometryError

#: Two platform joints closer than this (m) count as one point (the 6-3 class).
COINCIDENCE_TOLERANCE = 1e-9


@dataclass(frozen=True, eq=False)
class StewartGeometry:
    """
    Geometry and limits of a hexapod. All arrays are read-only; all values SI.

    :ivar base_joints: ``b_i`` in the base frame, shape (6, 3), m.
    :ivar platform_joints: ``a_i`` in the platform frame, shape (6, 3), m.
    :ivar leg_names: six names, in leg order.
    :ivar leg_min_length: stroke lower limits, shape (6,), m.
    :ivar leg_max_length: stroke upper limits, shape (6,), m.
    :ivar base_joint_axes: neutral axes of the base joints (unit, base frame), shape (6, 3).
    :ivar platform_joint_axes: neutral axes of the platform joints (unit, platform frame).
    :ivar base_joint_max_angle: cone half-angle between leg and base axis, rad (pi: none).
    :ivar platform_joint_max_angle: cone half-angle between the leg (pointing from the
        platform joint to the base joint) and the platform axis, rad (pi: none).
    :ivar home_position: home platform origin in the base frame, m.
    :ivar home_quaternion: home orientation, x, y, z, w.
    :ivar base_frame: frame id of B.
    :ivar platform_frame: frame id of P.
    :ivar pairs: for the 6-3 class, the three index pairs of legs meeting on the platform
        (e.g. ``((0, 1), (2, 3), (4, 5))``); ``None`` for general geometry.
    :ivar characteristic_length: largest distance of a platform joint from the platform
        origin, m; scales rotations against translations in pose metrics and conditioning.
    """

    base_joints: JointPoints
    platform_joints: JointPoints
    leg_names: tuple
    leg_min_length: FloatArray
    leg_max_length: FloatArray
    base_joint_axes: JointPoints
    platform_joint_axes: JointPoints
    base_joint_max_angle: float
    platform_joint_max_angle: float
    home_position: Vector3
    home_quaternion: Quaternion
    base_frame: str
    platform_frame: str
    pairs: tuple | None
    characteristic_length: float

    @property
    def is_6_3(self) -> bool:
        """Tell whether the platform joints coincide pairwise at three points (6-3 class)."""
        return self.pairs is not None

    @property
    def num_legs(self) -> int:
        """Return the number of actuated legs (6)."""
        return 6


def _unit_axes(name: str, value) -> FloatArray:
    axes = checked_array(name, value, (6, 3))
    norms = np.linalg.norm(axes, axis=1)
    for i, n in enumerate(norms):
        if n < 1e-12:
            raise GeometryError(name, f'axis of joint {i + 1} is zero')
    return axes / norms[:, None]


def _collinear(points: FloatArray, tol: float) -> bool:
    centred = points - points.mean(axis=0)
    s = np.linalg.svd(centred, compute_uv=False)
    return s[1] <= tol * max(1.0, s[0])


def find_pairs(platform_joints: JointPoints, tol: float = COINCIDENCE_TOLERANCE):
    """
    Index pairs of coinciding platform joints when they form exactly three pairs.

    :returns: e.g. ``((0, 1), (2, 3), (4, 5))`` sorted by first index, or ``None`` when the
        joints do not meet pairwise at three distinct points.
    """
    groups: list[list[int]] = []
    for i, a in enumerate(platform_joints):
        for g in groups:
            if np.linalg.norm(platform_joints[g[0]] - a) <= tol:
                g.append(i)
                break
        else:
            groups.append([i])
    if len(groups) == 3 and all(len(g) == 2 for g in groups):
        return tuple(tuple(g) for g in groups)
    return None


def make_stewart_geometry(*, base_joints, platform_joints, leg_min_length, leg_max_length,
                          home_pose, leg_names=None, base_joint_axes=None,
                          platform_joint_axes=None, base_joint_max_angle=math.pi,
                          platform_joint_max_angle=math.pi, base_frame='base',
                          platform_frame='platform') -> StewartGeometry:
    """
    Validate a hexapod description and build its :class:`StewartGeometry`.

    :param base_joints: 18 values, b_1..b_6 in the base frame, m.
    :param platform_joints: 18 values, a_1..a_6 in the platform frame, m (a 6-3 platform has
        a_1 = a_2, a_3 = a_4, a_5 = a_6 or another pairing).
    :param leg_min_length: 6 values, m.
    :param leg_max_length: 6 values, m.
    :param home_pose: 7 values x, y, z, qx, qy, qz, qw; must be inside every limit.
    :param leg_names: 6 distinct non-empty names (default ``leg_1`` .. ``leg_6``).
    :param base_joint_axes: 18 values, neutral axes of the base joints (default +z of B).
    :param platform_joint_axes: 18 values, neutral axes of the platform joints, pointing
        towards the base (default -z of P).
    :param base_joint_max_angle: cone half-angle at the base joints, rad, in (0, pi].
    :param platform_joint_max_angle: cone half-angle at the platform joints, rad, in (0, pi].
    :raises GeometryError: naming the parameter, the value and the reason.
    """
    b = checked_array('base_joints', base_joints, (6, 3))
    a = checked_array('platform_joints', platform_joints, (6, 3))
    lmin = checked_array('leg_min_length', leg_min_length, (6,))
    lmax = checked_array('leg_max_length', leg_max_length, (6,))
    names = tuple(f'leg_{i + 1}' for i in range(6)) if leg_names is None else tuple(leg_names)
    if len(names) != 6 or not all(isinstance(n, str) and n for n in names):
        raise GeometryError('leg_names', f'expected 6 non-empty names, got {list(names)!r}')
    if len(set(names)) != 6:
        raise GeometryError('leg_names', f'names must be distinct, got {list(names)!r}')
    for i in range(6):
        if lmin[i] <= 0.0:
            raise GeometryError('leg_min_length', f'leg {names[i]}: {lmin[i]:g} m is not > 0')
        if lmin[i] >= lmax[i]:
            raise GeometryError('leg_max_length', f'leg {names[i]}: l_max = {lmax[i]:g} m is '
                                f'not greater than l_min = {lmin[i]:g} m')
    for name, angle in (('base_joint_max_angle', base_joint_max_angle),
                        ('platform_joint_max_angle', platform_joint_max_angle)):
        if not (isinstance(angle, (int, float)) and 0.0 < angle <= math.pi):
            raise GeometryError(name, f'{angle!r} rad is not in (0, pi]')
    b_axes = _unit_axes('base_joint_axes', [0.0, 0.0, 1.0] * 6
                        if base_joint_axes is None else base_joint_axes)
    a_axes = _unit_axes('platform_joint_axes', [0.0, 0.0, -1.0] * 6
                        if platform_joint_axes is None else platform_joint_axes)
    size = max(np.ptp(b, axis=0).max(), np.ptp(a, axis=0).max())
    if size <= 0.0:
        raise GeometryError('base_joints', 'all joints coincide')
    tol = 1e-9 * max(1.0, size)
    for i in range(6):
        for j in range(i + 1, 6):
            if (np.linalg.norm(b[i] - b[j]) <= tol and np.linalg.norm(a[i] - a[j]) <= tol):
                raise GeometryError('platform_joints', f'legs {names[i]} and {names[j]} join '
                                    'the same base and platform points')
    if _collinear(b, 1e-9):
        raise GeometryError('base_joints', 'all base joints lie on one line')
    if _collinear(a, 1e-9):
        raise GeometryError('platform_joints', 'all platform joints lie on one line')
    home = checked_array('home_pose', home_pose, (7,))
    try:
        home_p, home_q = validate_pose(home[:3], home[3:])
    except PoseError as err:
        raise GeometryError('home_pose', str(err)) from err
    for name, frame in (('base_frame', base_frame), ('platform_frame', platform_frame)):
        if not isinstance(frame, str) or not frame:
            raise GeometryError(name, f'expected a non-empty frame id, got {frame!r}')
    geometry = StewartGeometry(
        base_joints=frozen(b), platform_joints=frozen(a), leg_names=names,
        leg_min_length=frozen(lmin), leg_max_length=frozen(lmax),
        base_joint_axes=frozen(b_axes), platform_joint_axes=frozen(a_axes),
        base_joint_max_angle=float(base_joint_max_angle),
        platform_joint_max_angle=float(platform_joint_max_angle),
        home_position=frozen(home_p), home_quaternion=frozen(home_q),
        base_frame=base_frame, platform_frame=platform_frame,
        pairs=find_pairs(a, tol),
        characteristic_length=float(np.linalg.norm(a, axis=1).max()) or float(size))
    _check_home(geometry)
    return geometry


def _check_home(geometry: StewartGeometry) -> None:
    R = quaternion_to_matrix(geometry.home_quaternion)
    solution = ik.solve(geometry, geometry.home_position, R)
    if solution.violations:
        raise GeometryError('home_pose', 'home pose is outside the limits: '
                            + '; '.join(str(v) for v in solution.violations))
    J = ik.jacobian(geometry, geometry.home_position, R)
    cond = ik.condition_number(J, geometry.characteristic_length)
    if not cond < 1e8:
        raise GeometryError('home_pose', f'the mechanism is singular at the home pose '
                            f'(Jacobian condition number {cond:.3g}): check the joint layout')
