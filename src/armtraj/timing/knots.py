"""The knots of a path, where ``q''`` may jump or kink: named by the path, or found on its samples."""

from __future__ import annotations

import numpy as np

from .dynamic import add_extra
from .path_geometry import path_derivatives
from .rows import STILL_RTOL, still


def path_knots(path, s0, sf):
    """The path's own breakpoints strictly inside ``(s0, sf)`` (where ``q''`` or ``q'''`` may jump), or None
    if the path names none (no ``breakpoints``: :func:`detect_knots` looks for them)."""
    b = getattr(path, "breakpoints", None)
    if b is None:
        return None
    try:
        b = np.asarray(b, dtype=float).ravel()
    except (TypeError, ValueError):
        return None
    tol = 1e-12 * (sf - s0)
    return np.unique(b[np.isfinite(b) & (b > s0 + tol) & (b < sf - tol)])


#: A knot's two sides are read at ``b -+ KNOT_SIDE * Delta`` (``Delta`` the grid spacing), at least 4 ulps away.
KNOT_SIDE = 1e-12


def side_points(knots, grid):
    """``(interval, fraction, s, side)`` of the points just left (``side = -1``) and just right (``+1``) of every
    knot, sorted by ``s``.

    A path's second derivative may jump at a knot: the limits must hold with either side's value, so
    each side gets its own constraint point (the acceleration rows there), and no parabola of the check
    is drawn across a knot."""
    N = grid.size
    if knots is None or knots.size == 0:
        return np.zeros(0, dtype=int), np.zeros(0), np.zeros(0), np.zeros(0)
    eps = np.maximum(KNOT_SIDE * (grid[-1] - grid[0]) / (N - 1), 4 * np.spacing(np.abs(knots)))
    pts = np.concatenate([knots - eps, knots + eps])
    side = np.concatenate([-np.ones(knots.size), np.ones(knots.size)])
    o = np.argsort(pts, kind="stable")
    pts, side = pts[o], side[o]
    inside = (pts > grid[0]) & (pts < grid[-1])
    pts, side = pts[inside], side[inside]
    k = np.minimum(np.maximum(np.searchsorted(grid, pts, side="right") - 1, 0), N - 2)  # np.clip's values
    f = np.minimum(np.maximum((pts - grid[k]) / (grid[k + 1] - grid[k]), 0.0), 1.0)
    return k, f, pts, side


def knot_pieces(kinks, grid, delta, S):
    """The pieces between every knot side and the second sample beside it (``S`` samples per interval), as
    ``s`` at their ends and middle ``(K, 3)``: where the check reads the ratios beside the knots
    (:func:`armtraj.timing.peaks.find_peaks`)."""
    ki, kf, side = kinks
    w = 2.0 / (S - 1)
    lo = np.where(side < 0, np.maximum(kf - w, 0.0), kf)
    hi = np.where(side < 0, kf, np.minimum(kf + w, 1.0))
    return np.stack([grid[ki] + f * delta[ki] for f in (lo, 0.5 * (lo + hi), hi)], axis=1)


#: Bisection steps at most that locate a knot the path does not name (a jump or kink of ``q''`` between two samples):
#: enough to bring a bracket as wide as the path to neighbouring floats.
KNOT_STEPS = 64


#: ... and floats at most that a bracket's end is moved while the path reads the other piece there.
KNOT_EDGE = 8


def detect_knots(P):
    """Find the knots of a path that names none: where ``q''`` jumps or has a kink between samples.

    With ``d_k`` the second difference of ``q''`` at sample ``k`` (every interval's samples in one
    sequence, equally spaced), a jump or kink between samples ``k`` and ``k + 1`` makes ``d_k`` and
    ``d_{k+1}`` large against ``d_{k-1}`` and ``d_{k+2}`` (smooth there); one at a sample makes ``d_k``
    large against both neighbours. Each such place is bisected: a point belongs to the left piece
    where ``q''`` there is nearer the line through the two samples on the left than the line through
    the two on the right (exact for piecewise linear ``q''``, as a cubic spline's), until the bracket's ends
    are neighbouring floats; the knot is its right end, the first float read on the right piece (so that a
    grid point there reads the right piece and the float before it the left one, as for a named knot:
    :func:`armtraj.timing.grid.on_grid`). The knots found become knots of the problem (:func:`side_points`):
    constraint points on both sides, no parabola across them.
    """
    (G,) = P.groups
    m, S, n = G.dq.shape
    seq = np.concatenate([G.ddq[:, :-1].reshape(-1, n), G.ddq[-1, -1:]], axis=0)  # (L, n)
    L = seq.shape[0]
    if L < 6:
        return
    h = float(P.delta[0]) / (S - 1)
    scale = np.abs(seq).max(axis=0)
    # in units of the limits (the acceleration ratio): a joint whose q'' is rounding noise beside the path's
    # largest is still (STILL_RTOL) and has no knots; differences at that noise level never count as one. With
    # torque limits every joint's q'' reaches every torque (whatever its own acceleration limit): none is still
    if P.dyn is None or P.dyn.effort is None:
        move = ~still(scale, P.amax)
        noise = STILL_RTOL * P.amax * float((scale / P.amax).max())
    else:
        move, noise = scale > 0, 0.0
    if not move.any():
        return
    floor = np.where(move, 1e-9 * scale + noise, np.inf)
    d = np.abs(seq[:-2] - 2 * seq[1:-1] + seq[2:])  # d[k - 1] centred on sample k, k = 1 .. L - 2
    dd = np.zeros((L, n))
    dd[1:-1] = d
    # pair rule: a knot in (k, k + 1), k = 2 .. L - 4
    k = np.arange(2, L - 3)
    pair = (np.minimum(dd[k], dd[k + 1]) > 8 * np.maximum(dd[k - 1], dd[k + 2]) + floor).any(axis=1)
    # single rule: a knot at (or very near) sample k, k = 2 .. L - 3
    k1 = np.arange(2, L - 2)
    one = (dd[k1] > 8 * np.maximum(dd[k1 - 1], dd[k1 + 1]) + floor).any(axis=1)
    lo = np.concatenate([k[pair], k1[one] - 1])  # brackets [lo, lo + 1] or [k - 1, k + 1] in samples
    hi = np.concatenate([k[pair] + 1, k1[one] + 1])
    if not lo.size:
        return
    # drop brackets inside another (a knot near a sample flags both rules)
    o = np.lexsort((-hi, lo))
    lo, hi = lo[o], hi[o]
    keep = np.ones(lo.size, dtype=bool)
    reach = -1
    for t in range(lo.size):
        if hi[t] <= reach:
            keep[t] = False
        reach = max(reach, hi[t])
    lo, hi = lo[keep], hi[keep]
    s0 = float(P.grid[0])
    at = lambda kk: s0 + kk * h  # noqa: E731
    # the lines through the two samples left of the bracket and the two right of it
    yl0, yl1, yr0, yr1 = seq[lo - 1], seq[lo], seq[hi], seq[hi + 1]
    a, b = at(lo).astype(float), at(hi).astype(float)
    sl, sr = a.copy(), b.copy()
    w = np.where(move, 1.0 / np.where(scale > 0, scale, 1.0), 0.0)  # a still joint's noise must not steer it

    def on_left(mid):  # which of the points mid (one per bracket) the path reads on the left piece
        ddq = path_derivatives(P.path, mid, "sample")[1]
        left = yl1 + (yl1 - yl0) * ((mid - sl) / h)[:, None]
        right = yr0 + (yr0 - yr1) * ((sr - mid) / h)[:, None]
        return (np.abs(ddq - left) * w).sum(axis=1) <= (np.abs(ddq - right) * w).sum(axis=1)

    for _ in range(KNOT_STEPS):
        wide = b > np.nextafter(a, np.inf)
        if not wide.any():
            break
        mid = np.where(wide, 0.5 * (a + b), b)
        left_side = on_left(mid)
        a, b = np.where(wide & left_side, mid, a), np.where(wide & ~left_side, mid, b)
    # a bracket's end on a sample a float or two beside the knot was taken to be on its side without a look: the
    # ends moved (a float at a time) until the left one reads the left piece and the right one the right piece
    for _ in range(KNOT_EDGE):
        right_side = ~on_left(a)
        if not right_side.any():
            break
        b, a = np.where(right_side, a, b), np.where(right_side, np.nextafter(a, -np.inf), a)
    for _ in range(KNOT_EDGE):
        left_side = on_left(b)
        if not left_side.any():
            break
        a, b = np.where(left_side, b, a), np.where(left_side, np.nextafter(b, np.inf), b)
    knots = np.unique(b)
    ek, ef, pts, side = side_points(knots, P.grid)
    if not pts.size:
        return
    add_extra(P, ek, ef, pts)
    P.kinks = (np.concatenate([P.kinks[0], ek]), np.concatenate([P.kinks[1], ef]),
               np.concatenate([P.kinks[2], side]))
    P.knots = knots
