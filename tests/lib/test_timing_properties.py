"""time_optimal on any smooth path (issue 18): seeded random paths of every kind, checked densely.

Kinds: scipy ``CubicSpline`` (given directly: its knots are read), scipy ``CubicHermiteSpline``
behind an object that names no knots (its second derivative jumps at knots the solver must find),
``armtraj.spline_through`` and ``armtraj.lspb_via`` used as paths; 2 to 7 joints, scaled in space
by 1e-3 to 1e3 and stretched in ``s``. Every motion is checked on 32 samples per grid interval plus
both sides of every knot, for velocity and acceleration against the limits (1e-9 relative), for its
end state, and its duration against toppra on a fine grid and against the lower bound.
"""

import numpy as np
import pytest
from scipy.interpolate import CubicHermiteSpline, CubicSpline

import armtraj
from timing_paths import KnotlessPath
from armtraj.timing import duration_lower_bound, time_optimal, toppra_reference

#: Relative excess over a limit allowed anywhere on the motion.
LIMIT_RTOL = 1e-9
#: Samples per grid interval of the dense check.
PER_INTERVAL = 32



def random_problem(rng, kind):
    """``(path, knots, vmax, amax)`` of one kind, scaled in space and stretched in s at random."""
    n, m = int(rng.integers(2, 8)), int(rng.integers(3, 7))
    space, stretch = 10 ** rng.uniform(-3, 3), 10 ** rng.uniform(-1, 1)
    s = np.linspace(0.0, 1.0, m) * stretch
    pts = rng.uniform(-1.0, 1.0, (m, n)) * space
    if kind == "CubicSpline":
        path = CubicSpline(s, pts)
    elif kind == "CubicHermiteSpline":
        path = KnotlessPath(CubicHermiteSpline(s, pts, rng.uniform(-1.0, 1.0, (m, n)) * space / stretch))
    elif kind == "spline_through":
        h = stretch / (m - 1)
        path = armtraj.spline_through(s, pts, v0=(pts[1] - pts[0]) / h, vf=(pts[-1] - pts[-2]) / h)
    else:  # the smallest of these blend accelerations that fits every segment
        for blend in (60.0, 120.0, 240.0, 480.0, 960.0):
            try:
                path = armtraj.lspb_via(s, pts, amax=blend * space / stretch**2)
                break
            except ValueError:
                continue
    knots = s if kind != "lspb_via" else path.breakpoints
    vmax = rng.uniform(0.5, 3.0, n) * space / stretch
    amax = rng.uniform(1.0, 10.0, n) * space / stretch**2
    return path, knots, vmax, amax


def dense_times(timed, knots):
    """32 times per grid interval, and every knot's time, 1e-12 of the duration and one float either side of it."""
    t = [np.linspace(a, b, PER_INTERVAL, endpoint=False) for a, b in zip(timed.times[:-1], timed.times[1:])]
    tk = np.interp(knots, timed.grid, timed.times)
    eps = 1e-12 * timed.tf
    return np.clip(np.concatenate(t + [tk - eps, tk, tk + eps, np.nextafter(tk, -np.inf), np.nextafter(tk, np.inf),
                                       [timed.tf]]), 0.0, timed.tf)


def assert_holds_and_ends(timed, knots, sd0=0.0, sdf=0.0):
    rv, ra = timed.limit_ratios(dense_times(timed, knots))
    assert rv.max() <= 1 + LIMIT_RTOL and ra.max() <= 1 + LIMIT_RTOL
    # the reported peak is the true one: at least what the dense samples see, and within the limits
    assert max(rv.max(), ra.max()) <= timed.info["peak_ratio"] * (1 + 1e-9) <= 1 + LIMIT_RTOL
    s, sd, _ = timed.s(timed.tf)
    span = timed.grid[-1] - timed.grid[0]
    assert s == pytest.approx(timed.grid[-1], abs=1e-12 * span)
    assert sd == pytest.approx(sdf, abs=1e-9 * max(sdf, 1.0) * np.sqrt(timed.x.max()))
    assert timed.s(0.0)[1] == pytest.approx(sd0, abs=1e-12)
    q = timed([0.0, timed.tf])
    np.testing.assert_allclose(q, timed.path.evaluate(timed.grid[[0, -1]])[0], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("kind", ["CubicSpline", "CubicHermiteSpline", "spline_through", "lspb_via"])
@pytest.mark.parametrize("seed", range(3))
def test_limits_hold_everywhere_at_the_benchmark_grids(kind, seed):
    rng = np.random.default_rng(1800 + seed)
    path, knots, vmax, amax = random_problem(rng, kind)
    for n_grid in (51, 100, 101):
        timed = time_optimal(path, vmax, amax, n_grid=n_grid)
        # the uniform grid of n_grid points with every inner knot on it (moved or added), exactly
        assert timed.info["grid"].startswith("uniform")
        span = timed.grid[-1] - timed.grid[0]
        inner = np.asarray(knots)[(np.asarray(knots) > timed.grid[0]) & (np.asarray(knots) < timed.grid[-1])]
        assert np.all(np.isin(inner, timed.grid)) and timed.info["n_grid"] == timed.grid.size
        uniform = np.linspace(timed.grid[0], timed.grid[-1], n_grid)
        away = np.abs(uniform[:, None] - inner[None, :]).min(axis=1) > 0.35 * span / (n_grid - 1) if inner.size else \
            np.ones(n_grid, dtype=bool)
        assert np.all(np.isin(uniform[away], timed.grid))  # the points away from knots stay where they were
        assert n_grid <= timed.grid.size <= n_grid + inner.size
        assert_holds_and_ends(timed, knots)


@pytest.mark.parametrize("kind", ["CubicSpline", "CubicHermiteSpline", "spline_through", "lspb_via"])
@pytest.mark.parametrize("seed", range(1))
def test_default_grid_is_converged_and_matches_toppra_on_a_fine_grid(kind, seed):
    # the default grid (the path's knots on it, refined until the estimated grid error is below 1e-3)
    # gives the converged duration to 0.1 %: within 0.5 % of toppra's at 2000 points (whose own grid
    # error is up to 0.4 % on lspb paths, whose q'' jumps inside its intervals: ours may be faster)
    rng = np.random.default_rng(2800 + seed)
    path, knots, vmax, amax = random_problem(rng, kind)
    timed = time_optimal(path, vmax, amax)
    assert timed.info["grid"] == "auto" and 0 <= timed.info["grid_error"] <= 1e-3
    assert_holds_and_ends(timed, knots)
    ref = toppra_reference(path, vmax, amax, n_grid=2000)
    assert abs(timed.tf / ref.tf - 1) <= 5e-3
    assert duration_lower_bound(timed, n_points=3) <= timed.tf


@pytest.mark.parametrize("seed", range(3))
def test_boundary_speeds_are_held(seed):
    rng = np.random.default_rng(3800 + seed)
    path, knots, vmax, amax = random_problem(rng, "spline_through")
    _, dq, _ = path.evaluate(np.array([path.t0, path.tf]))
    # start and end at a quarter of the speed the velocity limits allow there
    sd0, sdf = (0.25 * np.min(vmax / np.abs(d)) for d in dq)
    timed = time_optimal(path, vmax, amax, n_grid=100, sd0=sd0, sdf=sdf)
    assert_holds_and_ends(timed, knots, sd0, sdf)


@pytest.mark.parametrize("seed", range(3))
def test_scaled_in_space_and_stretched_in_s_scales_the_result(seed):
    # q -> k q with limits k vmax, k amax: the same motion; s -> c s: the same duration
    rng = np.random.default_rng(4800 + seed)
    m, n = 5, 4
    pts = rng.uniform(-1.0, 1.0, (m, n))
    vmax, amax = rng.uniform(0.5, 3.0, n), rng.uniform(1.0, 10.0, n)
    base = time_optimal(CubicSpline(np.linspace(0, 1, m), pts), vmax, amax, n_grid=100)
    for k, c in ((1e-3, 10.0), (1e3, 0.1)):
        scaled = time_optimal(CubicSpline(np.linspace(0, c, m), k * pts), k * vmax, k * amax, n_grid=100)
        assert scaled.tf == pytest.approx(base.tf, rel=1e-9)
        t = base.sample(201)
        np.testing.assert_allclose(scaled(t), k * base(t), rtol=1e-7, atol=1e-9 * k)


def test_knotless_spline_at_51_points_and_its_knots_found():
    # issue 18: toppra's small_joint_1-like problem (a clamped 6-joint spline through 5 points) behind an
    # object naming no knots once gave "the limits cannot be held between grid points ... increase n_grid"
    rng = np.random.default_rng(51)
    s = np.linspace(0.0, 1.0, 5)
    sp = CubicHermiteSpline(s, rng.uniform(-1.0, 1.0, (5, 6)), rng.uniform(-1.0, 1.0, (5, 6)))
    path = KnotlessPath(sp)
    vmax, amax = np.full(6, 3.0), np.full(6, 10.0)
    timed = time_optimal(path, vmax, amax, n_grid=51)
    assert timed.info["knots_found"] == 3  # q'' jumps at the three inner knots
    assert_holds_and_ends(timed, s)
    # the same spline with its knots named: the same duration
    named = time_optimal(sp, vmax, amax, n_grid=51)
    assert named.tf == pytest.approx(timed.tf, rel=1e-6)


def test_lspb_via_path_at_101_points_reports_its_true_peak():
    # issue 18: a motion at 1.0013x its acceleration limit near a blend end, reported as 0.9999999999
    rng = np.random.default_rng(101)
    pts = rng.uniform(-1.0, 1.0, (5, 6))
    path = armtraj.lspb_via(np.linspace(0.0, 1.0, 5), pts, amax=200.0)
    timed = time_optimal(path, 3.0, 10.0, n_grid=101)
    assert_holds_and_ends(timed, path.breakpoints)


@pytest.mark.parametrize("seed", range(4))
def test_duration_lower_bound_bounds_fine_grid_results(seed):
    # issue 18: on a 6-joint spline_through path (4 waypoints, vmax 3.15-3.2, amax 8-10) the bound from
    # n_grid=50 was 1.7654 s while time_optimal at 1600 points gives 1.6309 s holding the limits
    rng = np.random.default_rng(5800 + seed)
    pts = rng.uniform(-2.0, 2.0, (4, 6))
    h = 1.0 / 3.0
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 4), pts, v0=(pts[1] - pts[0]) / h, vf=(pts[-1] - pts[-2]) / h)
    vmax, amax = rng.uniform(3.15, 3.2, 6), rng.uniform(8.0, 10.0, 6)
    coarse = time_optimal(path, vmax, amax, n_grid=50)
    fine = time_optimal(path, vmax, amax, n_grid=1600)
    assert_holds_and_ends(fine, path.breakpoints)
    bound = duration_lower_bound(coarse)
    assert fine.tf * 0.98 <= bound <= fine.tf <= coarse.tf


def test_toppra_reference_takes_any_path_object():
    rng = np.random.default_rng(7)
    sp = CubicSpline(np.linspace(0.0, 1.0, 4), rng.uniform(-1.0, 1.0, (4, 3)))
    vmax, amax = np.full(3, 2.0), np.full(3, 5.0)
    a = toppra_reference(sp, vmax, amax, n_grid=300)
    b = toppra_reference(KnotlessPath(sp), vmax, amax, n_grid=300)
    assert a.tf == pytest.approx(b.tf, rel=1e-12)
    assert a.tf == pytest.approx(time_optimal(sp, vmax, amax, n_grid=300).tf, rel=5e-3)



@pytest.mark.parametrize("seed", range(4))
def test_tightened_rows_rescaled_equal_rows_rebuilt(seed):
    # a tightening changes only the fractions of the limits imposed: the rows rescaled (solve_and_tighten's way)
    # equal the rows rebuilt from the path's samples, caps included
    from armtraj.timing.inputs import limit_vector
    from armtraj.timing.problem import build_problem, group_rows, update_rows

    rng = np.random.default_rng(seed)
    path, _, vmax, amax = random_problem(rng, ["CubicSpline", "spline_through", "lspb_via", "CubicHermiteSpline"][seed])
    if isinstance(path, CubicSpline):
        path = KnotlessPath(path)
    n, grid = path.n_axes, np.linspace(path.t0, path.tf, 60)
    vmax, amax = limit_vector(vmax, "vmax", n), limit_vector(amax, "amax", n)
    sel = np.unique(rng.choice(grid.size - 1, 15))
    k = 1 + rng.uniform(1e-7, 1e-3, (2, sel.size))  # the same tightening for both
    touched = np.unique(np.concatenate([sel, sel + 1, sel - 1]).clip(0, grid.size - 2))
    rows = []
    for new_points in (False, True):
        P = build_problem(path, grid, vmax, amax)
        (G,) = P.groups
        G.rows = group_rows(G, P)
        P.tau_a[sel] /= k[0]
        P.tau_v[sel] /= k[1]
        update_rows(G, P, touched, new_points=new_points)
        rows.append(G.rows)
    untightened = group_rows(G, build_problem(path, grid, vmax, amax))
    assert np.any(rows[0].cap[sel] < untightened.cap[sel])  # the tightening changed the caps
    for name in ("alpha", "xvv", "cap", "xcap"):
        np.testing.assert_allclose(getattr(rows[0], name), getattr(rows[1], name), rtol=1e-13)


@pytest.mark.parametrize("kind", ["CubicHermiteSpline", "lspb_via"])
@pytest.mark.parametrize("seed", range(4))
def test_no_time_at_or_beside_a_knot_breaks_the_acceleration_limit(kind, seed):
    # issue 21: the grid point was put 16 ulps right of each knot, and on the sliver between (1e-11 s of motion)
    # the interval before it read the next piece's q'' with its own s'': up to 2.4x amax where q'' jumps. Now the
    # grid point is the knot, each interval reads its own side, and the motion at the knot's time reads the right
    rng = np.random.default_rng(2100 + seed)
    path, knots, vmax, amax = random_problem(rng, kind)
    knots = np.asarray(knots, dtype=float)
    for n_grid in (51, 100, 1000, None):
        timed = time_optimal(path, vmax, amax, n_grid=n_grid)
        inner = knots[(knots > timed.grid[0]) & (knots < timed.grid[-1])]
        tk = timed.time_at(inner)
        t = np.clip(np.concatenate([tk, np.nextafter(tk, -np.inf), np.nextafter(tk, np.inf)]), 0.0, timed.tf)
        _, qd, qdd = timed.evaluate(t)
        assert (np.abs(qdd) / amax).max() <= 1 + LIMIT_RTOL, n_grid
        assert (np.abs(qd) / vmax).max() <= 1 + LIMIT_RTOL, n_grid
        assert np.all(np.isin(inner, timed.grid))  # every knot a grid point, exactly
