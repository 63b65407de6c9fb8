"""armtraj.timing.solve: the grid chosen or given, the problem built and solved.

Regression (issue 18): on a blended path whose two cusps (reversals) lie within one grid spacing, both are
snapped onto neighbouring grid points, and the interval between them ran from rest to rest: a uniform
``n_grid`` raised "the path speed must be zero on the whole interval" where the automatic grid worked. A grid
point is now put between two stops (:func:`armtraj.timing.solve._between_stops`).
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj


def _reversal_path(rng):
    """A blended path through seeded random waypoints with a reversal pair: ``B``, a point a hair behind it on the
    way back, and ``B`` again (two cusps closer than any grid spacing), then more waypoints."""
    n = int(rng.integers(2, 6))
    a, b, c = rng.uniform(-1.0, 1.0, (3, n))
    step = rng.uniform(1e-4, 3e-3) * (a - b) / np.linalg.norm(a - b)  # back toward a, then forward again
    pts = np.stack([a, b, b + step, b, c])
    return armtraj.blend_through(pts, rng.uniform(0.05, 0.3)), n


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("n_grid", [100, 400])
def test_two_cusps_within_one_grid_spacing_are_timed_and_stopped_at(seed, n_grid):
    rng = np.random.default_rng(seed)
    path, n = _reversal_path(rng)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)
    cusps = np.asarray(path.cusps, dtype=float)
    assert cusps.size == 2 and np.diff(cusps)[0] < (path.tf - path.t0) / (n_grid - 1)  # the problem as intended
    timed = armtraj.time_optimal(path, vmax, amax, n_grid=n_grid)
    # the motion: from the path's start to its end, at rest at both ends and at both cusps
    q0, qf = path.evaluate(np.array([path.t0, path.tf]))[0]
    q, qd, _ = timed.evaluate(np.array([0.0, timed.tf]))
    scale = max(float(np.abs(np.stack([q0, qf])).max()), 1.0)
    assert np.abs(q - np.stack([q0, qf])).max() <= 1e-9 * scale
    assert np.abs(qd).max() <= 1e-9 * float(vmax.max())
    at = np.abs(timed.grid[:, None] - cusps[None, :]).argmin(axis=0)  # the grid points beside the cusps
    assert np.all(timed.x[at] == 0.0)
    assert np.all(np.diff(timed.times) > 0)  # every interval takes a finite, positive time
    # the limits between grid points, relative (the same test as for any path)
    rv, ra = timed.limit_ratios(timed.sample(20001))
    assert max(rv.max(), ra.max()) <= 1 + 1e-9
    # and the duration converges: the automatic grid's is shorter, by at most the uniform grid's first-order error
    auto = armtraj.time_optimal(path, vmax, amax).tf
    assert auto <= timed.tf * (1 + 1e-3)
    assert timed.tf <= auto * (1 + 10.0 / n_grid)


def test_a_cusp_next_to_a_resting_end_gets_a_grid_point_between():
    # the path reverses a hair before its end: the last interval would run from rest (the cusp) to rest (sdf = 0)
    pts = np.array([[0.0, 0.0], [1.0, 0.5], [1.0005, 0.5], [1.0, 0.5]])
    path = armtraj.blend_through(pts, 0.1)
    timed = armtraj.time_optimal(path, [1.0, 1.0], [2.0, 2.0], n_grid=100)
    assert np.all(np.diff(timed.times) > 0)
    assert timed.info["n_grid"] > 100  # the grid point added between the stops is counted
    rv, ra = timed.limit_ratios(timed.sample(20001))
    assert max(rv.max(), ra.max()) <= 1 + 1e-9
