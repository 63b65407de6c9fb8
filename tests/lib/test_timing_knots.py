"""armtraj.timing.knots: a path's knots, named by it or found on its samples.

``path_knots`` returns a scipy spline's (or an armtraj trajectory's) interior breakpoints and None for a path
naming none; ``side_points`` puts one point just left and one just right of every knot, each with its
interval and fraction on the grid; ``knot_pieces`` spans a knot side and the samples beside it; and
``detect_knots``, on seeded scipy splines behind an object naming no knots, finds exactly the spline's knots.
"""

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline, CubicSpline

from timing_paths import KnotlessPath
from armtraj.timing import knots as timing_knots
from armtraj.timing.path_geometry import check_path, straight_path
from armtraj.timing.problem import build_problem



def _random_knots(rng, m, s0=0.0, sf=1.0):
    inner = np.sort(rng.uniform(s0, sf, m - 2))
    return np.concatenate([[s0], inner, [sf]])


def test_path_knots_are_a_splines_interior_breakpoints_and_none_for_a_path_naming_none():
    rng = np.random.default_rng(0)
    x = _random_knots(rng, 6, 2.0, 5.0)
    sp = CubicSpline(x, rng.normal(size=(6, 2)))
    path = check_path(sp)[0]
    np.testing.assert_array_equal(timing_knots.path_knots(path, 2.0, 5.0), x[1:-1])
    # a sub-range keeps the knots strictly inside it
    np.testing.assert_array_equal(timing_knots.path_knots(path, x[1], x[4]), x[2:4])
    assert timing_knots.path_knots(KnotlessPath(sp), 2.0, 5.0) is None
    assert timing_knots.path_knots(straight_path([0.0], [1.0]), 0.0, 1.0).size == 0


def test_side_points_straddle_every_knot_on_the_grid():
    rng = np.random.default_rng(1)
    grid = np.linspace(0.0, 10.0, 21)
    knots = np.sort(rng.uniform(0.1, 9.9, 5))
    k, f, s, side = timing_knots.side_points(knots, grid)
    assert s.size == 2 * knots.size
    assert np.all(np.diff(s) > 0)
    np.testing.assert_array_equal(side, np.tile([-1.0, 1.0], knots.size))
    np.testing.assert_allclose(s.reshape(-1, 2).mean(axis=1), knots, rtol=1e-14)
    gap = s[1::2] - s[0::2]
    eps = np.maximum(timing_knots.KNOT_SIDE * 10.0 / 20, 4 * np.spacing(knots))  # a fraction of the spacing, >= 4 ulps
    np.testing.assert_allclose(gap, 2 * eps, rtol=0, atol=2 * np.spacing(knots).max())  # each side rounded to s
    np.testing.assert_allclose(grid[k] + f * (grid[k + 1] - grid[k]), s, rtol=1e-14)
    assert np.all((f >= 0) & (f <= 1))
    assert all(x.size == 0 for x in timing_knots.side_points(None, grid))
    outside = timing_knots.side_points(np.array([0.0, 10.0]), grid)  # knots at the ends: only their inner sides
    np.testing.assert_array_equal(outside[3], [1.0, -1.0])


def test_knot_pieces_span_a_side_and_two_samples_beside_it():
    grid = np.linspace(0.0, 1.0, 5)
    delta = np.diff(grid)
    S = 9
    ki, kf = np.array([1, 2]), np.array([0.5, 0.1])
    pieces = timing_knots.knot_pieces((ki, kf, np.array([-1.0, 1.0])), grid, delta, S)
    w = 2.0 / (S - 1) * delta[0]  # two sample spacings
    at = grid[ki] + kf * delta[ki]
    np.testing.assert_allclose(pieces[0], [at[0] - w, at[0] - w / 2, at[0]], rtol=1e-14)  # left side: the piece to its left
    np.testing.assert_allclose(pieces[1], [at[1], at[1] + w / 2, at[1] + w], rtol=1e-14)
    clipped = timing_knots.knot_pieces((np.array([0]), np.array([0.1]), np.array([-1.0])), grid, delta, S)
    assert clipped[0, 0] == grid[0]  # not beyond the interval


@pytest.mark.parametrize("kind, seed", [("hermite", 2), ("clamped", 3), ("natural", 4)])
def test_detected_knots_of_a_knotless_spline_are_its_knots(kind, seed):
    rng = np.random.default_rng(seed)
    m, n = 6, 3
    scale = 10.0 ** rng.uniform(-2, 2)  # any unit of s
    x = scale * _random_knots(rng, m)
    y = rng.uniform(-1, 1, (m, n))
    if kind == "hermite":
        sp = CubicHermiteSpline(x, y, rng.uniform(-1, 1, (m, n)) / scale)
    else:
        sp = CubicSpline(x, y, bc_type=kind)
    grid = np.linspace(x[0], x[-1], 41)
    assert np.min(np.abs(grid[:, None] - x[None, 1:-1])) > 1e-6 * scale  # no knot on a grid point here
    P = build_problem(KnotlessPath(sp), grid, np.full(n, 2.0 / scale), np.full(n, 5.0 / scale**2))
    assert P.knots is not None
    np.testing.assert_allclose(P.knots, x[1:-1], rtol=0, atol=1e-9 * scale)
    if kind == "hermite":  # q'' jumps at every knot: found to the float, the first one read on the right piece
        np.testing.assert_array_equal(P.knots, x[1:-1])


@pytest.mark.parametrize("seed", range(4))
def test_a_knot_on_a_sample_is_found_to_the_float(seed):
    # knots at samples of the uniform grid (each interval's 2**LEVEL + 1 samples) and between them: every one
    # found exactly (a bracket starting or ending on a sample a float beside the knot is moved off its side)
    rng = np.random.default_rng(40 + seed)
    N, n = int(rng.integers(20, 200)), 3
    scale = 10.0 ** rng.uniform(-2, 2)
    grid = np.linspace(0.0, scale, N)
    h = (grid[1] - grid[0]) / 8
    at = np.sort(rng.choice(np.arange(16, 8 * (N - 1) - 16), 3, replace=False))
    x = np.unique(np.concatenate([[0.0, scale], at * h, rng.uniform(0.1, 0.9, 2) * scale]))
    m = x.size
    sp = CubicHermiteSpline(x, rng.uniform(-1, 1, (m, n)), rng.uniform(-1, 1, (m, n)) / scale)
    P = build_problem(KnotlessPath(sp), grid, np.full(n, 2.0 / scale), np.full(n, 5.0 / scale**2))
    np.testing.assert_array_equal(P.knots, x[1:-1])


def test_no_knots_are_found_on_a_single_cubic():
    rng = np.random.default_rng(5)
    x = np.array([0.0, 1.0])
    sp = CubicHermiteSpline(x, rng.normal(size=(2, 2)), rng.normal(size=(2, 2)))
    P = build_problem(KnotlessPath(sp), np.linspace(0.0, 1.0, 31), np.full(2, 2.0), np.full(2, 5.0))
    assert P.knots is None or P.knots.size == 0
