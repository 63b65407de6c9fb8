"""armtraj.timing.problem: the knots' sides read where the interval LPs need them, at any grid size and scale.

A knot on the grid is the grid point itself (:func:`armtraj.timing.grid.on_grid`): the interval before it reads the
path's left piece at its end (one float below the knot), the interval after it the right piece at its start (one
float above), and neither needs a constraint point of its own there. Properties, on blended paths with smooth knots
and a cusp, at 100 to 12800 points and two scales: those end samples are the two pieces' values, no knot side on
the grid is an extra constraint point, and the cusp (where ``q'`` jumps) is a stop.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.timing.grid import knot_grid, on_grid
from armtraj.timing.problem import build_problem

# a corner (smooth knots: a blend's ends), then a U-turn (a cusp) and another corner
POINTS = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [1.0, 0.3], [0.2, 0.6]])


@pytest.mark.parametrize("scale", [1.0, 1e4])
@pytest.mark.parametrize("kind", ["circular", "smooth"])
def test_knot_sides_before_grid_points_at_any_grid_size(kind, scale):
    path = armtraj.blend_through(POINTS * scale, 0.05 * scale, kind=kind)
    assert path.cusps.size == 1
    s0, sf, knots = path.t0, path.tf, np.asarray(path.breakpoints, dtype=float)[1:-1]
    vmax, amax = np.full(2, scale), np.full(2, 4 * scale)
    for N in (100, 1600, 12800):
        grid = knot_grid(s0, sf, knots, N)
        P = build_problem(path, grid, vmax, amax, knots)
        on, _ = on_grid(grid, knots)
        cusp, smooth = on[P.xv[on] == 0], on[P.xv[on] > 0]
        assert cusp.size == 1 and smooth.size == knots.size - 1
        ek, ef, side = P.kinks
        assert ek.size == P.extra[0].size == P.extra[2].shape[0] and np.array_equal(P.extra[0], ek)
        assert ek.size == 0, N  # every knot is on the grid: each interval's own end sample reads its side
        G = P.groups[0]
        _, dl, ddl = path.evaluate(np.nextafter(grid[on], -np.inf))
        _, dr, ddr = path.evaluate(np.nextafter(grid[on], np.inf))
        np.testing.assert_array_equal(G.dq[on - 1, -1], dl)  # the left piece at the end of the interval before
        np.testing.assert_array_equal(G.ddq[on - 1, -1], ddl)
        np.testing.assert_array_equal(G.dq[on, 0], dr)  # the right piece at the start of the interval after
        np.testing.assert_array_equal(G.ddq[on, 0], ddr)
        jump = np.abs(dr - dl).max(axis=1)
        assert np.all(jump[np.isin(on, cusp)] > 0.1)  # unit tangents: a reversal flips q'
        assert np.all(jump[np.isin(on, smooth)] <= 1e-9)  # a blend's end: q' continuous
        if kind == "circular":  # ... and q'' jumps there (0 on the segment, 1 / radius on the arc)
            k = np.flatnonzero(np.isin(on, smooth))
            assert np.abs(ddr[k] - ddl[k]).max(axis=1).min() > 0.1 / scale
