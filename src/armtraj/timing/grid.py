"""The grid of the path parameter: uniform with the path's knots on it, or chosen from the knots and halved."""

from __future__ import annotations

import numpy as np


#: Default relative accuracy of an automatically chosen grid (``n_grid=None``): the estimated distance of the
#: duration from the grid-converged one.
GRID_RTOL = 1e-3


#: The automatic grid starts from this many grid points (plus the path's knots).
GRID_START = 100


#: ... and grows to at most this many.
GRID_MAX = 20001


#: Grid intervals at least per span between two knots of the automatic grid.
GRID_SPAN_MIN = 4


def knot_grid(s0, sf, knots, n):
    """About ``n`` grid points on ``[s0, sf]`` with every knot among them (exactly: :func:`on_grid`): each span
    between knots divided uniformly, into a number of intervals proportional to its length (at least
    ``GRID_SPAN_MIN``: a short span, such as a blend of ``lspb_via``, is where the path bends most)."""
    b = np.concatenate([[s0], knots, [sf]]) if knots is not None and knots.size else np.array([s0, sf])
    span = np.diff(b)
    k = np.maximum(GRID_SPAN_MIN, np.round(span / (sf - s0) * (n - 1)).astype(int))
    parts = [np.linspace(b[j], b[j + 1], k[j] + 1)[:-1] for j in range(span.size)]
    grid = np.append(np.concatenate(parts), sf)
    return grid


def halved(grid):
    """The grid with the midpoint of every interval added (:func:`distinct`: none where an interval is one ulp)."""
    out = np.empty(2 * grid.size - 1)
    out[::2] = grid
    out[1::2] = 0.5 * (grid[:-1] + grid[1:])
    return distinct(out)


def distinct(grid):
    """The sorted ``grid`` with repeated points left out: an interval divided below the spacing of the floats
    there (two cusps 2e-10 apart at ``s = 19``, graded towards and divided again) rounds points onto each other,
    and an interval of length 0 has no time (its ``s''`` would be ``0 / 0``)."""
    keep = np.empty(grid.size, dtype=bool)
    keep[0] = True
    np.greater(grid[1:], grid[:-1], out=keep[1:])
    return grid if keep.all() else grid[keep]


def on_grid(grid, knots):
    """``(indices, knots)`` of the inner grid points that are knots.

    A knot on the grid is the grid point itself, exactly: the interval to its left reads the path's left piece up
    to it and the interval to its right the right piece from it (:func:`armtraj.timing.problem.build_problem` reads
    the two sides one float either side of it, and the result evaluates them so:
    :meth:`armtraj.timing.result.TimeOptimal.evaluate`), so no point of the motion reads a piece with the other
    interval's ``s''``."""
    inner = grid[1:-1]
    knots = np.asarray(knots, dtype=float).ravel()
    if knots.size <= 16:  # a few knots: compared with every grid point (np.isin's sort costs more; the same test)
        on = (inner[:, None] == knots[None, :]).any(axis=1).nonzero()[0] + 1
    else:
        on = np.isin(inner, knots).nonzero()[0] + 1
    return on, grid[on]


def snapped(grid, knots):
    """The uniform grid with the path's knots on it: a grid point within 0.3 spacings of a knot moved
    onto it (:func:`on_grid`), the other knots added as grid points. A jump of ``q''`` then falls on a grid
    point instead of inside an interval, where one constant ``s''`` would have to hold the limits with both
    sides' ``q''`` (near a cluster of blend ends of ``lspb_via`` that can all but stop the motion).

    Every knot inside ``(s0, sf)`` is kept, however close to another (as :func:`knot_grid` keeps them): a
    uniform point within ``1e-6`` spacings of a knot is left out instead. (When the later of two points that
    close was left out, a cusp 8.9e-8 after a blend end, at 1.0e-6 spacings of a 62-point grid, fell inside an
    interval and the motion passed it at speed: the velocity 1.2 % over its limit after it, fuzz seed 12.)
    """
    if knots is None or not knots.size:
        return grid
    N = grid.size
    h = (grid[-1] - grid[0]) / (N - 1)
    pos = (knots - grid[0]) / h  # in spacings: the same choice at any scale of s
    near = np.rint(pos).astype(int)
    snap = (np.abs(pos - near) <= 0.3) & (near > 0) & (near < N - 1)  # not 0.25 or 0.5: knots at quarters
    k, first = np.unique(near[snap], return_index=True)
    out = grid.copy()
    out[k] = knots[snap.nonzero()[0][first]]
    taken = np.zeros(knots.size, dtype=bool)
    taken[snap.nonzero()[0][first]] = True
    inner = (knots > grid[0]) & (knots < grid[-1])
    pts = np.concatenate([out, knots[~taken & inner]])
    fixed = np.zeros(pts.size, dtype=bool)  # the knots and the ends: never left out
    fixed[k], fixed[N:], fixed[[0, N - 1]] = True, True, True
    o = np.argsort(pts, kind="stable")
    pts, fixed = pts[o], fixed[o]
    close = np.diff(pts) <= 1e-6 * h  # a pair of neighbours that close
    drop = ~fixed & (np.append(close, False) | np.insert(close, 0, False))  # the uniform points of such pairs
    out = distinct(pts[~drop])  # (a knot on an end, or two equal knots: one point)
    return out if out.size > 1 else grid
