"""time_optimal's automatic grid (``n_grid=None``): its duration within ``grid_rtol`` of the grid-converged one.

Seeded blended paths (``blend_through``, which stop at their cusps; waypoints drawn as the fuzz draws them) and
splines, against a converged duration: the automatic grid's start halved until a halving changes the duration by
less than a quarter of ``grid_rtol``, extrapolated to zero spacing (first order). The motion is checked too: the
limits on 32 samples per grid interval and beside every knot, the path's end reached at rest. A direct test of a
dip (a near stop one constant ``s''`` per interval leaves where a long interval brakes into a tightly curved blend),
one of the causes of the 0.4 % found on blended paths (the knots' sides: tests/lib/test_timing_problem.py).
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from draws import grid_blend_problem, grid_spline_problem  # tests/fuzz/draws.py, on pytest's pythonpath
from armtraj.timing.grid import GRID_RTOL, GRID_START, halved, knot_grid
from armtraj.timing.knots import path_knots
from armtraj.timing.path_geometry import check_path
from armtraj.timing.solve import _dips, _timed_on_grid, _timed_without_dips

LIMIT_RTOL = 1e-9
PER_INTERVAL = 32


def blend_problem(seed, kind):
    """A blended path through the fuzz's waypoints at a random scale, and limits in the same units (draws.py)."""
    pts, dev, vmax, amax = grid_blend_problem(seed)
    return armtraj.blend_through(pts, dev, kind=kind), vmax, amax


def spline_problem(seed):
    """A natural spline through random waypoints of 2-7 joints at a random scale (draws.py)."""
    times, points, vmax, amax = grid_spline_problem(seed)
    return armtraj.spline_through(times, points), vmax, amax


def _read(path, vmax, amax):
    p, s0, sf, n = check_path(path)
    knots = path_knots(p, s0, sf)
    return p, s0, sf, (np.zeros(0) if knots is None else knots), np.broadcast_to(vmax, (n,)) * 1.0, \
        np.broadcast_to(amax, (n,)) * 1.0


def converged(path, vmax, amax, rtol):
    """The duration at zero spacing: the automatic grid's start halved until a halving changes the duration by
    less than ``rtol / 4``, the last two extrapolated to first order (TOPP-RA's order)."""
    p, s0, sf, knots, vmax, amax = _read(path, vmax, amax)
    grid = knot_grid(s0, sf, knots, GRID_START)
    prev = None
    for _ in range(9):
        timed, grid, _ = _timed_without_dips(p, grid, vmax, amax, 0.0, 0.0, knots, None)
        if prev is not None and abs(prev - timed.tf) <= rtol / 4 * timed.tf:
            return 2 * timed.tf - prev
        prev, grid = timed.tf, halved(grid)
    raise AssertionError(f"no converged duration: the last halving still changed it by {abs(prev / timed.tf - 1):.2e}")


def knot_list(path):
    knots = getattr(path, "breakpoints", None)
    return np.zeros(0) if knots is None else np.asarray(knots, dtype=float)


def assert_holds_and_ends(timed, knots):
    t = [np.linspace(a, b, PER_INTERVAL, endpoint=False) for a, b in zip(timed.times[:-1], timed.times[1:])]
    span = timed.grid[-1] - timed.grid[0]
    # every knot's time and one float either side of it (a knot is a grid point: each side reads its own piece)
    tk = timed.time_at(np.clip(knots, timed.grid[0], timed.grid[-1]))
    tk = np.concatenate([tk, np.nextafter(tk, -np.inf), np.nextafter(tk, np.inf)])
    rv, ra = timed.limit_ratios(np.clip(np.concatenate(t + [tk, [timed.tf]]), 0.0, timed.tf))
    assert rv.max() <= 1 + LIMIT_RTOL and ra.max() <= 1 + LIMIT_RTOL
    s, sd, _ = timed.s(timed.tf)
    assert s == pytest.approx(timed.grid[-1], abs=1e-12 * span)
    assert sd == pytest.approx(0.0, abs=1e-9 * np.sqrt(timed.x.max()))
    np.testing.assert_allclose(timed([0.0, timed.tf]), timed.path.evaluate(timed.grid[[0, -1]])[0], rtol=1e-12,
                               atol=1e-12 * float(np.abs(timed.path.evaluate(timed.grid[[0, -1]])[0]).max()))


# circular 7 was 1.07 % above the converged duration (a dip on the halved grid made it longer than the coarse one:
# the estimate read 0), circular 0 0.3 % (a knot's side read before its grid point, and a dip); smooth 1 and the
# splines as drawn
CASES = [("circular", 7), ("circular", 0), ("smooth", 1), ("spline", 0), ("spline", 1)]


@pytest.mark.parametrize("kind,seed", CASES)
def test_the_automatic_grid_is_within_grid_rtol_of_the_converged_duration(kind, seed):
    path, vmax, amax = spline_problem(seed) if kind == "spline" else blend_problem(seed, kind)
    timed = armtraj.time_optimal(path, vmax, amax)
    assert timed.info["grid"] == "auto" and timed.info["grid_error"] * 1.2 <= GRID_RTOL
    best = converged(path, vmax, amax, GRID_RTOL)
    assert abs(timed.tf / best - 1) <= GRID_RTOL, (timed.tf, best)
    assert_holds_and_ends(timed, knot_list(path))


def test_the_grid_error_is_the_same_in_any_units():
    # a change of the path's units (s and q scaled, the limits with them) changes neither the grid nor the estimate
    path, vmax, amax = blend_problem(7, "circular")
    base = armtraj.time_optimal(path, vmax, amax)
    pts = path.waypoints
    scaled = armtraj.blend_through(pts * 1e3, path.max_deviation * 1e3, kind="circular")
    other = armtraj.time_optimal(scaled, vmax * 1e3, amax * 1e3)
    assert other.info["n_grid"] == base.info["n_grid"] and other.info["grid_solves"] == base.info["grid_solves"]
    assert other.tf == pytest.approx(base.tf, rel=1e-9)
    assert other.info["grid_error"] == pytest.approx(base.info["grid_error"], rel=1e-6, abs=1e-12)


def test_a_dip_is_refined_away_and_the_motion_is_shorter_and_holds():
    # circular 7 on the automatic grid's start halved: braking into a tightly curved blend, the passes leave a
    # near stop at one grid point; refined there, the dip goes and the duration falls
    path, vmax, amax = blend_problem(7, "circular")
    p, s0, sf, knots, vmax, amax = _read(path, vmax, amax)
    grid = halved(knot_grid(s0, sf, knots, GRID_START))
    plain, P = _timed_on_grid(p, grid, vmax, amax, 0.0, 0.0, knots=knots)
    dips = _dips(plain, P)
    assert dips.size >= 1
    sd = np.sqrt(plain.x)
    assert np.all(sd[dips] < 0.8 * np.minimum(sd[dips - 1], sd[dips + 1]))
    refined, rgrid, count = _timed_without_dips(p, grid, vmax, amax, 0.0, 0.0, knots, None)
    assert count >= dips.size and rgrid.size > grid.size and np.all(np.isin(grid, rgrid))
    _, P2 = _timed_on_grid(p, rgrid, vmax, amax, 0.0, 0.0, knots=knots)
    assert _dips(refined, P2).size == 0
    assert refined.tf < plain.tf
    assert_holds_and_ends(refined, knot_list(path))
