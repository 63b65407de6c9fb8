"""armtraj.timing.grid: the grid of the path parameter, tested directly on seeded random knots.

Properties: every knot is a grid point, exactly (no sliver of one interval on the next piece), the grid is
increasing and keeps its ends, the spacing stays near uniform (snapped) or proportional per span
(knot_grid), halving doubles the intervals, and the same choices come out at any scale and offset of ``s``.
"""

from __future__ import annotations

import numpy as np
import pytest

from armtraj.timing.grid import GRID_SPAN_MIN, distinct, halved, knot_grid, on_grid, snapped


def _knots(rng, s0, sf, k):
    return np.sort(rng.uniform(s0, sf, k))


@pytest.mark.parametrize("seed", range(6))
def test_snapped_grid_holds_every_knot_and_stays_near_uniform(seed):
    rng = np.random.default_rng(seed)
    s0 = rng.uniform(-5.0, 5.0)
    sf = s0 + 10.0 ** rng.uniform(-2, 2)
    N = int(rng.integers(20, 400))
    knots = _knots(rng, s0, sf, int(rng.integers(1, 8)))
    grid = snapped(np.linspace(s0, sf, N), knots)
    assert grid[0] == s0 and grid[-1] == sf and np.all(np.diff(grid) > 0)
    on, near = on_grid(grid, knots)
    h = (sf - s0) / (N - 1)
    inside = knots[(knots > s0 + 1e-6 * h) & (knots < sf - 1e-6 * h)]
    # every knot inside is a grid point, exactly, and on_grid names those
    assert np.all(np.isin(inside, grid)) and np.all(np.isin(inside, near))
    np.testing.assert_array_equal(grid[on], near)
    assert grid.size <= N + knots.size  # a grid point moved or one added per knot
    # no interval grows beyond 1.3 spacings (a point moves at most 0.3 spacings); none shrinks to nothing
    assert np.diff(grid).max() <= 1.3 * h * (1 + 1e-12)
    assert np.diff(grid).min() > 1e-6 * h


@pytest.mark.parametrize("seed", range(6))
def test_snapped_grid_keeps_knots_closer_than_a_millionth_of_a_spacing(seed):
    # clusters of knots 1e-9..1e-6 spacings apart, some that close to a uniform point: every knot stays (a cusp
    # left out of the grid falls inside an interval and is passed at speed: fuzz seed 12), the uniform point beside
    # it goes, and the grid stays increasing with its ends
    rng = np.random.default_rng(70 + seed)
    s0, N = rng.uniform(-5.0, 5.0), int(rng.integers(20, 200))
    sf = s0 + 10.0 ** rng.uniform(-2, 2)
    h = (sf - s0) / (N - 1)
    base = np.concatenate([rng.uniform(s0 + h, sf - h, 3), s0 + h * rng.integers(1, N - 1, 2)])  # two on uniform points
    gaps = h * 10.0 ** rng.uniform(-9, -6, (base.size, 2))
    knots = np.unique(np.concatenate([base, base + gaps[:, 0], base + gaps.sum(axis=1)]))
    grid = snapped(np.linspace(s0, sf, N), knots)
    assert grid[0] == s0 and grid[-1] == sf and np.all(np.diff(grid) > 0)
    assert np.all(np.isin(knots, grid))
    np.testing.assert_array_equal(on_grid(grid, knots)[1], knots)
    uniform = grid[~np.isin(grid, knots)][1:-1]  # the points that are no knot, less the ends
    assert np.abs(uniform[:, None] - knots[None, :]).min() > 1e-6 * h


@pytest.mark.parametrize("seed", range(4))
def test_snapped_grid_is_the_same_at_any_scale_and_offset_of_s(seed):
    rng = np.random.default_rng(seed)
    knots = _knots(rng, 0.0, 1.0, 5)
    base = snapped(np.linspace(0.0, 1.0, 73), knots)
    a, b = 10.0 ** rng.uniform(-3, 3), rng.uniform(-100.0, 100.0)
    moved = snapped(np.linspace(b, b + a, 73), b + a * knots)
    np.testing.assert_allclose((moved - b) / a, base, rtol=0, atol=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_knot_grid_spans_each_knot_interval_proportionally(seed):
    rng = np.random.default_rng(seed)
    s0, sf = 0.0, 10.0 ** rng.uniform(-1, 2)
    knots = _knots(rng, s0, sf, int(rng.integers(1, 10)))
    n = int(rng.integers(50, 300))
    grid = knot_grid(s0, sf, knots, n)
    assert grid[0] == s0 and grid[-1] == sf and np.all(np.diff(grid) > 0)
    assert np.all(np.isin(knots, grid))  # every knot a grid point, exactly
    on, near = on_grid(grid, knots)
    np.testing.assert_array_equal(near, knots)
    b = np.concatenate([[s0], knots, [sf]])
    for lo, hi in zip(b[:-1], b[1:]):  # each span uniform, with at least GRID_SPAN_MIN intervals
        inner = grid[(grid >= lo) & (grid <= hi)]
        assert inner.size - 1 >= GRID_SPAN_MIN
        np.testing.assert_allclose(np.diff(inner), (hi - lo) / (inner.size - 1), rtol=1e-9)


def test_halved_adds_every_midpoint():
    rng = np.random.default_rng(0)
    grid = np.sort(rng.uniform(0.0, 1.0, 17))
    h = halved(grid)
    assert h.size == 2 * grid.size - 1
    np.testing.assert_array_equal(h[::2], grid)
    np.testing.assert_allclose(h[1::2], 0.5 * (grid[:-1] + grid[1:]), rtol=1e-15)


def test_snapped_without_knots_is_the_grid_itself():
    grid = np.linspace(0.0, 2.0, 11)
    assert snapped(grid, None) is grid and snapped(grid, np.zeros(0)) is grid


def test_on_grid_names_exact_grid_points_only():
    grid = np.linspace(0.0, 1.0, 11)
    knots = np.array([grid[3], np.nextafter(grid[5], 1.0), 0.75])  # a grid point, one float beside one, none
    on, near = on_grid(grid, knots)
    assert on.tolist() == [3] and near.tolist() == [grid[3]]


@pytest.mark.parametrize("count", [1, 5, 16, 17, 60])
@pytest.mark.parametrize("seed", range(4))
def test_on_grid_finds_the_inner_grid_points_numpys_isin_finds(seed, count):
    # a few knots are compared with every grid point, many through np.isin: either way exactly the inner grid points
    # equal to a knot (a knot on a grid point, one float beside one, the ends, off the grid), as np.isin says
    rng = np.random.default_rng(seed)
    grid = np.sort(rng.uniform(-3.0, 5.0, 200))
    pick = rng.integers(0, grid.size, count)
    kind = rng.integers(0, 3, count)
    knots = np.where(kind == 0, grid[pick], np.where(kind == 1, np.nextafter(grid[pick], np.inf),
                                                     rng.uniform(-3.0, 5.0, count)))
    knots[0] = grid[0]  # an end is never an inner grid point
    on, near = on_grid(grid, knots)
    want = np.flatnonzero(np.isin(grid[1:-1], knots)) + 1
    np.testing.assert_array_equal(on, want)
    np.testing.assert_array_equal(near, grid[want])
    assert np.isin(near, knots).all() and (want.size > 0) == bool(np.any((kind == 0)[1:] & (pick[1:] > 0)
                                                                         & (pick[1:] < grid.size - 1)))


@pytest.mark.parametrize("s", [19.0, 1e-300, 1e300])
def test_halving_a_grid_with_intervals_of_one_ulp_leaves_no_point_twice(s):
    """The midpoint of an interval one float spacing long rounds onto an end: it is left out, not repeated."""
    g = np.array([0.0, s, np.nextafter(s, np.inf), np.nextafter(np.nextafter(s, np.inf), np.inf), 2 * s])
    out = halved(g)
    assert np.all(np.diff(out) > 0)
    assert set(g.tolist()) <= set(out.tolist()) and out.size == 7  # the two long intervals halved, no more
    np.testing.assert_array_equal(distinct(np.array([1.0, 1.0, 2.0, 2.0, 3.0])), [1.0, 2.0, 3.0])
