"""armtraj.timing.problem: the knots' sides read where the interval LPs need them, at any grid size and scale.

A knot on the grid sits 16 ulps left of its grid point (:func:`armtraj.timing.grid.beside`), and its sides are read
``KNOT_SIDE`` spacings away: on coarse grids beyond the grid point, on fine ones (or far from ``s = 0``) between the
knot and it. Properties, on blended paths with smooth knots and cusps, at 100 to 12800 points and two scales: a
smooth knot's right side is never a constraint point of the interval before its grid point (it held that whole
interval's braking to the next piece's ``q''``: 0.5 % longer at some grid sizes), and before every cusp the next
piece's side is one, with the next piece's ``q'`` (the braking to rest holds with it over those ulps).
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
        end = (side > 0) & (ef > 1 - 1e-6)
        assert not np.any(end & np.isin(ek + 1, smooth)), N
        assert not np.any(np.isin(ek, on) & (ef < 1e-6)), N  # the next interval's start reads it
        (k,) = np.flatnonzero(end & (ek + 1 == cusp[0]))
        dq_right = P.groups[0].dq[cusp[0], 0]  # the next interval's start: the next piece's q'
        dq_left = P.groups[0].dq[cusp[0] - 1, -1]
        np.testing.assert_allclose(P.extra[2][k], dq_right, rtol=1e-6, atol=1e-9 * np.abs(dq_right).max())
        assert np.abs(dq_right - dq_left).max() > 0.1 * np.abs(dq_right).max()  # a cusp: q' jumps
