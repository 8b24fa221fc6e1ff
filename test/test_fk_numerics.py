# Copyright 2026 stewart_ros contributors
# SPDX-License-Identifier: Apache-2.0
"""
Every assembly mode, on every BLAS kernel: the all-modes solvers against multi-start Newton.

The reference (``fk_reference``) solves the distance equations of the platform points by
Newton from thousands of random starts, with no circle, tangent or eliminant; the solvers
must find exactly its modes. The cases are the ones that broke the elimination before: the
symmetric 3-PRS home pose of Table I (three modes share each of two roots of the
eliminant) and its perturbations from 1e-13 to 1e-4 m, random symmetric and non-symmetric
designs, a mode at a half-angle of pi (a root at infinity), and a 6-3 fold where two modes
3e-5 rad apart are about to become complex. CI runs this file under several
``OPENBLAS_CORETYPE`` kernels and with numpy's SIMD paths off; nothing here depends on one
machine's rounding.
"""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.optimize import fsolve
from scipy.spatial.transform import Rotation

from stewart_ros.core.hexapod import ik
from stewart_ros.core.hexapod.fk.closed_form import ClosedFormFK
from stewart_ros.core.hexapod.geometry import make_stewart_geometry
from stewart_ros.core.hexapod.params import geometry_from_file
from stewart_ros.core.prs3 import forward_kinematics_all, prs3_geometry_from_file, solve_ik
from stewart_ros.core.prs3.fk_all import leg_circles
from stewart_ros.core.prs3.fk_result import joints_from_leg_angles
from stewart_ros.core.prs3.geometry import make_prs3_geometry
from stewart_ros.core.three_circles.modes import ThreeCircles
from stewart_ros.core.three_circles.polynomial import INTERPOLATION
from stewart_ros.core.three_circles.roots import group_angles, root_groups, RootGroup
from stewart_ros.core.three_circles.search import solve_modes
from support.fk_reference import match, prs3_system, random_starts, six_three_system
from support.mechanisms import CONFIG_DIR, random_geometry

pytestmark = pytest.mark.numerics

TABLE1 = prs3_geometry_from_file(CONFIG_DIR / 'prs3_li_xu2005.yaml')
GENG = geometry_from_file(CONFIG_DIR / 'geng1992_example.yaml')
PERTURBATIONS = [0.0, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4]


def prs3_joints(g, d, result):
    """Spherical joints of every mode of a 3-PRS result, rows of nine coordinates (m)."""
    return np.array([joints_from_leg_angles(g, d, m.leg_angles).ravel()
                     for m in result.modes]).reshape(-1, 9)


def six_three_points(g, result):
    """R, S, T of every mode of a 6-3 result, rows of nine coordinates (m)."""
    out = []
    for p, R in zip(result.positions, result.rotations):
        pts = p + g.platform_joints @ R.T
        out.append(np.concatenate([pts[i] for i, _ in g.pairs]))
    return np.array(out).reshape(-1, 9)


def prs3_reference(g, d, seed=0, count=2500):
    centre = [0.0, 0.0, 0.5 * g.leg_length]
    return prs3_system(g, d).solve(random_starts(np.random.default_rng(seed), centre,
                                                 1.5 * g.leg_length, count))


def six_three_reference(g, lengths, seed=0, count=4000):
    size = float(np.abs(g.base_joints).max() + lengths.max())
    return six_three_system(g, lengths).solve(
        random_starts(np.random.default_rng(seed), [0.0, 0.0, 0.0], size, count))


def assert_same_modes(found, reference, tolerance=1e-8):
    missing, extra = match(found, reference, tolerance)
    assert not missing, f'{len(missing)} reference modes not found (of {len(reference)})'
    assert not extra, f'{len(extra)} modes the reference does not have (of {len(found)})'


@pytest.mark.parametrize('leg', [0, 2])
@pytest.mark.parametrize('offset', PERTURBATIONS)
def test_table1_home_and_perturbations_have_the_reference_modes(leg, offset):
    """Eight modes at home and after every perturbation of one slider, as the reference."""
    d = np.array(solve_ik(TABLE1, *TABLE1.home).sliders)
    d[leg] += offset
    result = forward_kinematics_all(TABLE1, d)
    reference = prs3_reference(TABLE1, d)
    assert len(reference) == 8
    assert_same_modes(prs3_joints(TABLE1, d, result), reference)
    for mode in result.modes:
        assert mode.residual < 1e-12


def test_table1_perturbation_of_all_sliders_keeps_the_modes():
    d0 = np.array(solve_ik(TABLE1, *TABLE1.home).sliders)
    for offset in (1e-12, 1e-9, 1e-6):
        d = d0 + offset * np.array([1.0, -0.5, 0.25])
        assert len(forward_kinematics_all(TABLE1, d).modes) == 8


def random_prs3(rng):
    """Draw a 3-PRS design whose level pose at a random height is reachable."""
    while True:
        a = rng.uniform(0.2, 0.6)
        b = rng.uniform(0.1, 0.9 * a)
        leg = rng.uniform(max(0.3, a - b), 2.0 * a)
        z = rng.uniform(0.4, 0.9) * leg
        try:
            g = make_prs3_geometry(base_radius=a, platform_radius=b, leg_length=leg,
                                   rail_angle=rng.uniform(0.0, 0.45 * math.pi),
                                   slider_min=[-5.0 * leg] * 3, slider_max=[5.0 * leg] * 3,
                                   home_pose=[0.0, 0.0, z, 0.0, 0.0, 0.0, 1.0])
        except ValueError:
            continue
        return g, z


@pytest.mark.parametrize('seed', range(4))
def test_random_prs3_designs_symmetric_and_not(seed):
    rng = np.random.default_rng(300 + seed)
    g, z = random_prs3(rng)
    symmetric = np.array(solve_ik(g, z, 0.0, 0.0).sliders)
    tilted = np.array(solve_ik(g, z, rng.normal(0.0, 0.15), rng.normal(0.0, 0.15)).sliders)
    nudged = symmetric + np.array([10.0 ** rng.uniform(-12.0, -5.0), 0.0, 0.0])
    for d in (symmetric, nudged, tilted):
        assert np.all(np.isfinite(d))
        result = forward_kinematics_all(g, d)
        assert_same_modes(prs3_joints(g, d, result), prs3_reference(g, d, seed), 1e-7)


def test_prs3_mode_with_a_horizontal_leg_is_found():
    """A mode at phi_1 = pi (t_1 infinite: the eliminant's leading coefficient vanishes)."""
    g = make_prs3_geometry(base_radius=0.3, platform_radius=0.35, leg_length=0.5,
                           rail_angle=math.radians(30.0), slider_min=[-2.0] * 3,
                           slider_max=[2.0] * 3, home_pose=[0.0, 0.0, 0.4, 0, 0, 0, 1.0])
    side = math.sqrt(3.0) * g.platform_radius

    def closure(x, d1, d2):
        d = np.array([d1, d2, x[0]])
        B = joints_from_leg_angles(g, d, np.array([math.pi, x[1], x[2]]))
        return [np.linalg.norm(B[i] - B[j]) - side for i, j in ((0, 1), (1, 2), (2, 0))]
    d1, d2 = 0.3, -0.125
    # fsolve's own status depends on rounding near its tolerance; the residual decides.
    x = fsolve(closure, [0.44, 0.85, -1.15], args=(d1, d2), xtol=1e-13)
    assert max(abs(v) for v in closure(x, d1, d2)) < 1e-12
    d = np.array([d1, d2, x[0]])
    result = forward_kinematics_all(g, d)
    angles = [m.leg_angles for m in result.modes]
    assert min(abs(math.remainder(a[0] - math.pi, 2 * math.pi)) for a in angles) < 1e-9
    assert_same_modes(prs3_joints(g, d, result), prs3_reference(g, d), 1e-7)


def d3_six_three(rng):
    """Build a 6-3 design with three-fold symmetry (base pairs straddle the platform)."""
    rb, rp, half = rng.uniform(0.4, 0.6), rng.uniform(0.2, 0.35), rng.uniform(0.1, 0.5)
    base = np.concatenate([[2 * math.pi * k / 3 - half, 2 * math.pi * k / 3 + half]
                           for k in range(3)])
    b = np.c_[rb * np.cos(base), rb * np.sin(base), np.zeros(6)]
    top = np.repeat(2 * math.pi * np.arange(3) / 3, 2)
    a = np.c_[rp * np.cos(top), rp * np.sin(top), np.zeros(6)]
    home = np.array([0.0, 0.0, 0.6, 0.0, 0.0, 0.0, 1.0])
    lengths = np.linalg.norm(home[:3] + a - b, axis=1)
    return make_stewart_geometry(base_joints=b.ravel(), platform_joints=a.ravel(),
                                 leg_min_length=lengths - 0.3, leg_max_length=lengths + 0.3,
                                 home_pose=home)


@pytest.mark.parametrize('design', ['paper', 'd3_a', 'd3_b', 'random_a', 'random_b'])
def test_six_three_modes_equal_the_reference(design):
    rng = np.random.default_rng(sum(map(ord, design)))
    g = {'paper': lambda: GENG, 'd3_a': lambda: d3_six_three(rng),
         'd3_b': lambda: d3_six_three(rng),
         'random_a': lambda: random_geometry(rng, six_three=True),
         'random_b': lambda: random_geometry(rng, six_three=True)}[design]()
    fk = ClosedFormFK(g)
    home = ik.leg_lengths(g, g.home_position, np.eye(3))
    tilted = ik.leg_lengths(g, g.home_position + rng.normal(0.0, 0.03, 3),
                            Rotation.from_rotvec(rng.normal(0.0, 0.1, 3)).as_matrix())
    nudged = home * (1.0 + np.r_[10.0 ** rng.uniform(-12.0, -6.0), np.zeros(5)])
    for lengths in (home, nudged, tilted):
        result = fk.solve(lengths)
        assert_same_modes(six_three_points(g, result), six_three_reference(g, lengths), 1e-7)
        for p, R in zip(result.positions, result.rotations):
            assert_allclose(ik.leg_lengths(g, p, R), lengths, atol=1e-11)


def _fold_lengths(offset):
    """Paper lengths with leg 1 shortened to ``offset`` (relative) before an 8 -> 6 fold."""
    fk = ClosedFormFK(GENG)
    base = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    direction = -np.eye(6)[0] * base

    def count(t):
        return fk.solve(base + t * direction).num_modes
    lo, hi = 0.09, 0.095
    assert count(lo) == 8 and count(hi) == 6
    while hi - lo > 1e-16:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if count(mid) == 8 else (lo, mid)
    step = offset * np.linalg.norm(base) / np.linalg.norm(direction)
    return base + (lo - step) * direction, base + (hi + step) * direction


def _closest_pair(result):
    pts = [p + GENG.platform_joints @ R.T for p, R in zip(result.positions, result.rotations)]
    return min((np.abs(pts[i] - pts[j]).max(), i, j) for i in range(len(pts))
               for j in range(i))


@pytest.mark.parametrize('offset', [5e-11, 1e-13])
def test_six_three_fold_keeps_two_close_modes_apart(offset):
    """
    Two genuine modes about to merge stay two (Geng example, leg 1 shortened).

    Found where the count drops from 8 to 6 along the path, then backed off by ``offset``
    of the lengths: the two modes nearest each other are 3e-5 rad apart at 5e-11 and
    1.3e-6 rad at 1e-13 (separation ~ sqrt(offset), the signature of a fold). Each is a
    root of the independent distance equations (Newton there stays there, residual at
    rounding level), both reproduce all six lengths to 1e-12 m, and past the fold no root
    is left near them (Newton stalls at a residual of the size of the offset).
    """
    before, after = _fold_lengths(offset)
    result = ClosedFormFK(GENG).solve(before)
    assert result.num_modes == 8
    gap, i, j = _closest_pair(result)
    turn = Rotation.from_matrix(result.rotations[i] @ result.rotations[j].T).magnitude()
    expected = 2.92e-5 * math.sqrt(offset / 5e-11)
    assert expected / 1.5 < turn < expected * 1.5
    system = six_three_system(GENG, before)
    points = six_three_points(GENG, result)
    for k in (i, j):
        assert_allclose(ik.leg_lengths(GENG, result.positions[k], result.rotations[k]),
                        before, atol=1e-12)
        again = system.solve(points[k:k + 1], iterations=5, tolerance=1e-30)
        assert len(again) == 1 and np.abs(again[0] - points[k]).max() < 1e-3 * gap
    assert np.abs(points[i] - points[j]).max() > 1e3 * 1e-12
    # Past the fold: six modes, and Newton from where the pair was finds no root.
    beyond = ClosedFormFK(GENG).solve(after)
    assert beyond.num_modes == 6
    stalled = six_three_system(GENG, after).solve(points[[i, j]], iterations=40,
                                                  tolerance=1e-30)
    assert len(stalled) == 0


def test_fold_pair_behind_one_complex_eigenvalue_pair_is_found():
    """
    Where rounding turns two real roots into a complex pair, both modes are still found.

    The fold case above, its two close modes' eigenvalues replaced by a conjugate pair at
    their midpoint (the Jacobian is singular there, Newton from it fails): the starts
    ``Re -+ Im`` of the pair reach both. And from one start off the midpoint, Newton
    reaches one mode and the partner search across the fold the other.
    """
    before, _ = _fold_lengths(5e-11)
    fk = ClosedFormFK(GENG)
    problem = fk.circles(before.tolist())
    result = fk.solve(before)
    _, i, j = _closest_pair(result)
    pts = six_three_points(GENG, result)
    a, b = ([problem.angle_of(c, pts[k][3 * c:3 * c + 3]) for c in range(3)] for k in (i, j))
    mid, half = 0.5 * (a[0] + b[0]), 0.5 * abs(a[0] - b[0])
    assert solve_modes(problem, [RootGroup((mid,), 2, mid, mid)]) == []
    for groups in (group_angles([(mid, 1.3 * half), (mid, -1.3 * half)], 0.02, 0.02),
                   [RootGroup((mid + 0.4 * (b[0] - a[0]),), 2, mid, mid)]):
        found = solve_modes(problem, groups)
        assert len(found) == 2
        for mode, target in zip(sorted(found, key=lambda m: abs(m.angles[0] - a[0])), (a, b)):
            assert np.abs(np.array(mode.angles) - target).max() < 1e-10
            assert mode.uniqueness > 0.0


def test_root_groups_resolve_multiple_and_clustered_roots():
    """A triple root, a pair 1e-6 apart and a simple root, from eigenvalues that split."""
    u = [0.3, 0.3, 0.3, -1.2, -1.2 + 1e-6, 2.0]
    poly = np.polynomial.polynomial.polyfromroots(u + [0.5 + 2j, 0.5 - 2j]).real
    poly = np.r_[poly, np.zeros(17 - poly.size)] * (1.0 + 1e-15 * np.arange(17))
    groups = root_groups(poly)
    starts = [t for g in groups for t in g.starts]
    for root in (0.3, -1.2, 2.0):
        assert min(abs(t - 2 * math.atan(root)) for t in starts) < 1e-7
    triple = next(g for g in groups if abs(g.starts[0] - 2 * math.atan(0.3)) < 1e-3)
    assert triple.size == 3 and abs(triple.starts[0] - 2 * math.atan(0.3)) < 1e-9
    # Degree 8 in a degree-16 frame: the vanishing leading coefficients put roots at pi.
    assert any(g.starts == (math.pi,) and g.size == 8 for g in groups)
    # Two roots on either side of pi (u = +-1e3) are one group, its mean at pi.
    poly = np.polynomial.polynomial.polyfromroots([1e3, -1e3, 0.1, 0.5 + 1j, 0.5 - 1j]).real
    across = [g for g in root_groups(np.r_[poly, np.zeros(11)]) if g.size == 2]
    assert len(across) == 1 and abs(math.remainder(across[0].starts[0] - math.pi,
                                                   2 * math.pi)) < 1e-9
    assert 0.0 < across[0].high - across[0].low < 0.01


def test_certificate_contains_the_root_and_excludes_the_others():
    """Kantorovich radii at perturbed points against the modes found independently."""
    lengths = ik.leg_lengths(GENG, GENG.home_position, np.eye(3))
    fk = ClosedFormFK(GENG)
    problem = fk.circles(lengths.tolist())
    reference = six_three_reference(GENG, lengths)
    roots = np.array([[problem.angle_of(c, row[3 * c:3 * c + 3]) for c in range(3)]
                      for row in reference])
    rng = np.random.default_rng(5)
    certified = 0
    for root in roots:
        for size in (1e-8, 1e-5, 1e-3, 3e-2):
            start = root + rng.uniform(-size, size, 3)
            cs = sum(((math.cos(t), math.sin(t)) for t in start), ())
            mode = problem.refine(cs, max_steps=0, finish=False)
            if mode is None or mode.uniqueness == 0.0:
                continue
            certified += 1
            gaps = np.abs(np.angle(np.exp(1j * (roots - np.array(mode.angles))))).max(axis=1)
            assert gaps.min() <= mode.existence + 1e-13
            assert np.sort(gaps)[1] >= mode.uniqueness
    assert certified >= 3 * len(roots)


def test_interpolation_matrix_recovers_any_degree_16_polynomial():
    """Values P(u_k) / (1 + u_k^2)^8 at u_k = tan(pi k / 17) map back to P's coefficients."""
    rng = np.random.default_rng(11)
    u = np.tan(np.pi * np.arange(17) / 17)
    for _ in range(5):
        c = rng.normal(0.0, 1.0, 17) * 10.0 ** rng.uniform(-3, 3, 17)
        values = np.polynomial.polynomial.polyval(u, c) / (1.0 + u * u) ** 8
        assert_allclose(INTERPOLATION @ values, c, rtol=0, atol=1e-11 * np.abs(c).max())


def test_leg_circles_carry_the_leg_angles():
    """The 3-PRS circles' angle is the leg angle phi_i of the paper."""
    d = np.array(solve_ik(TABLE1, 0.45, 0.1, -0.05).sliders)
    problem = leg_circles(TABLE1, d)
    assert isinstance(problem, ThreeCircles)
    for mode in forward_kinematics_all(TABLE1, d).modes:
        B = joints_from_leg_angles(TABLE1, d, mode.leg_angles)
        for i in range(3):
            assert abs(math.remainder(problem.angle_of(i, B[i]) - mode.leg_angles[i],
                                      2 * math.pi)) < 1e-12
