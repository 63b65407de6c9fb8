"""A lower bound on the duration of every time law that holds the limits: :func:`duration_lower_bound`."""

from __future__ import annotations

import numpy as np

from .knots import KNOT_SIDE, path_knots
from .path_geometry import path_derivatives
from .result import TimeOptimal


#: Fixed-point steps per cell of :func:`duration_lower_bound`'s passes (rate on ``[y, top]``, then ``top``).
BOUND_STEPS = 4


def _cell_boxes(path, cells):
    """Bounds on ``q'`` and ``q''`` over every cell ``[cells[c], cells[c + 1]]``: ``(p_lo, p_hi, r_lo, r_hi)``
    ``(C, n)``, from the path at each cell's ends (read just inside) and midpoint.

    ``q''`` over a cell: the range of its three samples widened by the largest change between them (a
    kink or jump between samples moves ``q''`` by at most about that much beyond them); ``q'``: the range
    of its samples widened by ``h / 2`` times the largest ``|q''|`` of the cell's box (``h`` the sample
    spacing; the bound of a Lipschitz function between two samples).
    """
    L = np.diff(cells)
    eps = KNOT_SIDE * L  # the ends read from inside the cell (one side of a knot on a cell boundary)
    pts = np.stack([cells[:-1] + eps, 0.5 * (cells[:-1] + cells[1:]), cells[1:] - eps], axis=1).ravel()
    dq, ddq = path_derivatives(path, pts, "sample")
    a, m, b = slice(0, None, 3), slice(1, None, 3), slice(2, None, 3)
    r3 = np.stack([ddq[a], ddq[m], ddq[b]])
    w2 = np.maximum(np.abs(ddq[m] - ddq[a]), np.abs(ddq[b] - ddq[m]))
    r_lo, r_hi = r3.min(axis=0) - w2, r3.max(axis=0) + w2
    p3 = np.stack([dq[a], dq[m], dq[b]])
    w1 = 0.25 * np.diff(cells)[:, None] * np.maximum(np.abs(r_lo), np.abs(r_hi))
    return p3.min(axis=0) - w1, p3.max(axis=0) + w1, r_lo, r_hi


def _relaxed(p_lo, p_hi, r_lo, r_hi, amax, vmax):
    """The acceleration limits over a cell with ``q'``, ``q''`` anywhere in their boxes, as bounds on ``u = s''``.

    For a joint whose ``q'`` keeps one sign on the cell (flipped to positive: ``0 < p1 <= p2``, ``q''``
    in ``[r1, r2]``), ``|q' u + q'' x| <= a`` for some box point allows at most
    ``g(x) = max((a - r1 x) / p1, (a - r1 x) / p2)`` (convex) and at least
    ``h(x) = min((-a - r2 x) / p1, (-a - r2 x) / p2)`` (concave); a joint whose ``q'`` may vanish bounds
    nothing. Returns ``(p1, p2, r1, r2, active)`` per joint and the velocity cap
    ``min_j (vmax_j / p1_j)^2`` ``(C,)``.
    """
    neg = p_hi < 0
    p1 = np.where(neg, -p_hi, p_lo)
    p2 = np.where(neg, -p_lo, p_hi)
    r1 = np.where(neg, -r_hi, r_lo)
    r2 = np.where(neg, -r_lo, r_hi)
    active = p1 > 0
    with np.errstate(divide="ignore"):
        xv = np.where(active, (vmax / np.where(active, p1, 1.0)) ** 2, np.inf).min(axis=1)
    return p1, p2, r1, r2, active, xv


def _upper_u(x, a, p1, p2, r1, active):
    """The relaxed upper bounds on ``u`` at ``x`` (see :func:`_relaxed`), per joint (inf where inactive)."""
    num = a - r1 * x
    return np.where(active, np.where(num >= 0, num / p1, num / p2), np.inf)


def _lower_u(x, a, p1, p2, r2, active):
    num = -a - r2 * x
    return np.where(active, np.where(num <= 0, num / p1, num / p2), -np.inf)


def _first_root_caps(a, p1, p2, r1, r2, active):
    """Per cell, the first ``x > 0`` at which some pair of joints' relaxed bounds cross (``g_j < h_k``): every
    time law's ``x`` on the cell lies below it (its feasible ``x`` form an interval from 0, inside the
    relaxed set). ``g_j - h_k`` is convex with at most three linear pieces and positive at 0."""
    C, n = p1.shape
    # the kinks: where a - r1 x and -a - r2 x change sign
    with np.errstate(divide="ignore", invalid="ignore"):
        kg = np.where(r1 > 0, a / r1, np.inf)
        kh = np.where(r2 < 0, -a / r2, np.inf)
    best = np.full(C, np.inf)
    big = 1e300
    for j in range(n):
        for k in range(n):
            if j == k:
                continue  # one joint alone: its bounds never cross (the box holds its own point)
            ok = active[:, j] & active[:, k]
            if not ok.any():
                continue
            pts = np.sort(np.stack([np.zeros(C), np.minimum(kg[:, j], big), np.minimum(kh[:, k], big)], axis=1), axis=1)
            prev_x, prev_f = pts[:, 0], _bound_gap(pts[:, 0], a, p1, p2, r1, r2, j, k)
            root = np.full(C, np.inf)
            for q in (1, 2):
                xq = pts[:, q]
                fq = _bound_gap(xq, a, p1, p2, r1, r2, j, k)
                hit = np.isinf(root) & (fq <= 0) & (prev_f > 0)
                with np.errstate(divide="ignore", invalid="ignore"):
                    xr = prev_x - prev_f * (xq - prev_x) / (fq - prev_f)
                root = np.where(hit, xr, root)
                prev_x, prev_f = xq, fq
            # beyond the last kink, the last piece's slope
            slope = _bound_gap(prev_x + 1.0, a, p1, p2, r1, r2, j, k) - prev_f
            with np.errstate(divide="ignore", invalid="ignore"):
                tail = np.where((slope < 0) & (prev_f > 0), prev_x - prev_f / slope, np.inf)
            root = np.where(np.isinf(root), tail, root)
            best = np.where(ok, np.minimum(best, root), best)
    return best


def _bound_gap(x, a, p1, p2, r1, r2, j, k):
    """``g_j(x) - h_k(x)`` (see :func:`_relaxed`)."""
    nj = a[j] - r1[:, j] * x
    gj = np.where(nj >= 0, nj / p1[:, j], nj / p2[:, j])
    nk = -a[k] - r2[:, k] * x
    hk = np.where(nk <= 0, nk / p1[:, k], nk / p2[:, k])
    return gj - hk


def duration_lower_bound(timed: TimeOptimal, n_points: int = 17) -> float:
    """A lower bound on the duration of every time law that traverses ``timed``'s path within the limits.

    Every ``s(t)`` from ``timed``'s start speed to its end speed whose joint velocities and accelerations
    stay within ``vmax``, ``amax`` at every instant takes at least the returned time, whatever its form
    (not only the constant ``s''`` per grid interval of TOPP-RA). The path is cut into cells,
    ``n_points - 1`` per grid interval of ``timed``, and at the knots the path names; on each cell ``q'`` and ``q''`` are bounded by boxes
    (:func:`_cell_boxes`), and the limits relaxed to "for some ``(q', q'')`` in the boxes" give, with
    ``x = s'^2`` and ``u = s'' = x' / 2``: a cap on ``x`` (the velocity limits, and where two joints'
    acceleration bounds on ``u`` cross) and bounds ``h(x) <= u <= g(x)``, piecewise linear in ``x``.
    By the comparison theorem for ``x' = 2 u``, ``x`` stays below the solution of ``y' = 2 g(y)`` from
    the start speed (forward) and of ``y' = 2 h(y)`` back from the end speed, each bounded on a cell
    through the convexity of ``g`` (concavity of ``h``); on each cell ``x`` is at most the larger of
    the bounds at its ends, and the duration at least ``sum_cells length / sqrt(x_bound)``.

    The bound is first order in the cell length: its gap to the optimum shrinks with the grid and
    ``n_points`` (0.1-1 % below the optimum on fine grids at ``n_points = 17``, a few percent on
    coarse ones: 2.3 % on one seeded 5-knot spline on a 60-point grid, where
    tests/lib/test_timing_bound.py allows 5 %); it is rigorous if ``q''`` does not move between the cell's three samples by
    more than it does across them (true for piecewise polynomial paths of degree <= 3 whose knots are
    not closer than a cell, and for smooth paths resolved by the cells).

    Parameters
    ----------
    timed : TimeOptimal
        A result of :func:`time_optimal` or :func:`toppra_reference`: its path, limits, boundary speeds
        and grid are used (not its profile).
    n_points : int
        Cell boundaries per grid interval, both ends included, >= 2.

    Returns
    -------
    float
        Duration (s), at most the duration of any time law that holds the limits (``timed`` too).

    Raises
    ------
    ValueError
        ``timed`` not a :class:`TimeOptimal`, or ``n_points`` not an integer >= 2.

    >>> from armtraj.timing import straight_path, time_optimal
    >>> line = straight_path([0.0], [1.0])
    >>> timed = time_optimal(line, vmax=0.5, amax=1.0, n_grid=9)
    >>> bound = duration_lower_bound(timed)
    >>> round(bound, 6), round(timed.tf, 6)  # the minimum-time trapezoid: exact on a line
    (2.5, 2.5)
    """
    if not isinstance(timed, TimeOptimal):
        raise ValueError(f"timed must be a TimeOptimal (from time_optimal), got {type(timed).__name__}")
    if isinstance(n_points, (bool, np.bool_)) or not isinstance(n_points, (int, np.integer)) or n_points < 2:
        raise ValueError(f"n_points must be an integer >= 2 (points per grid interval), got {n_points!r}")
    g = timed.grid
    f = np.linspace(0.0, 1.0, int(n_points))[:-1]
    cells = np.append((g[:-1, None] + f[None, :] * np.diff(g)[:, None]).ravel(), g[-1])
    knots = path_knots(timed.path, g[0], g[-1])
    if knots is not None and knots.size:  # the path's knots are cell boundaries: no box spans a jump of q''
        cells = np.unique(np.concatenate([cells, knots]))
        cells = cells[np.concatenate([[True], np.diff(cells) > 1e-9 * (g[-1] - g[0]) / cells.size])]
        cells[-1] = g[-1]
    p_lo, p_hi, r_lo, r_hi = _cell_boxes(timed.path, cells)
    a, v = timed.amax, timed.vmax
    p1, p2, r1, r2, active, xv = _relaxed(p_lo, p_hi, r_lo, r_hi, a, v)
    cap = np.minimum(xv, _first_root_caps(a, p1, p2, r1, r2, active))  # (C,)
    L = np.diff(cells)
    C = L.size
    capb = np.minimum(np.append(cap, np.inf), np.concatenate([[np.inf], cap]))  # at cell boundaries
    x0, xf = float(timed.x[0]), float(timed.x[-1])
    # backward: y' = 2 h(y), from the end speed; on cell c, x(s) <= Z[c + 1] + kb[c] (s_{c+1} - s)
    Z, kb = np.empty(C + 1), np.zeros(C)
    Z[C] = min(xf, capb[C])
    for c in range(C - 1, -1, -1):
        z = Z[c + 1]
        args = (a, p1[c], p2[c], r2[c], active[c])
        if np.max(_lower_u(z, *args)) >= 0:  # y falls going backward: stays below z
            Z[c] = min(z, capb[c])
            continue
        top, rate = cap[c], np.inf
        for _ in range(BOUND_STEPS):  # the rate of rise (-h) on [z, top], then top from it
            rate = -np.max(np.minimum(_lower_u(z, *args), _lower_u(min(top, 1e300), *args)))
            top = min(cap[c], z + 2 * L[c] * rate) if np.isfinite(rate) else cap[c]
        kb[c] = 2 * rate
        Z[c] = min(top, capb[c])
    # forward: y' = 2 g(y), from the start speed, below the backward bound; x(s) <= Y[c] + kf[c] (s - s_c)
    Y, kf = np.empty(C + 1), np.zeros(C)
    Y[0] = min(x0, Z[0])
    for c in range(C):
        y = Y[c]
        args = (a, p1[c], p2[c], r1[c], active[c])
        if np.min(_upper_u(y, *args)) <= 0:
            Y[c + 1] = min(y, Z[c + 1])
            continue
        top, rate = cap[c], np.inf
        for _ in range(BOUND_STEPS):
            rate = np.min(np.maximum(_upper_u(y, *args), _upper_u(min(top, 1e300), *args)))
            top = min(cap[c], y + 2 * L[c] * rate) if np.isfinite(rate) else cap[c]
        kf[c] = 2 * rate
        Y[c + 1] = min(top, Z[c + 1], capb[c + 1])
    return float(np.sum(_cell_times(Y[:-1], kf, Z[1:], kb, cap, L)))


def _cell_times(Fa, kF, Bb, kB, K, L):
    """``int_0^L dt / sqrt(min(Fa + kF t, Bb + kB (L - t), K))`` per cell (``kF, kB >= 0``; inf slopes: no bound)."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        Fa = np.where(np.isfinite(kF), Fa, np.inf)  # no rate bound: no bound but the cap
        Bb = np.where(np.isfinite(kB), Bb, np.inf)
        kF = np.where(np.isfinite(kF), kF, 0.0)
        kB = np.where(np.isfinite(kB), kB, 0.0)
        tot = kF + kB
        tx = np.where(tot > 0, (Bb + kB * L - Fa) / np.where(tot > 0, tot, 1.0), np.where(Fa <= Bb, L, 0.0))
        tx = np.clip(tx, 0.0, L)
        left = _rise_time(Fa, kF, K, tx)  # [0, tx]: the forward bound (rising from Fa)
        right = _rise_time(Bb, kB, K, L - tx)  # [tx, L]: the backward one, read from the cell's end
    return left + right


def _rise_time(X0, k, K, T):
    """``int_0^T dt / sqrt(min(X0 + k t, K))``, ``k >= 0``."""
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        tK = np.where(k > 0, (K - X0) / np.where(k > 0, k, 1.0), np.where(X0 < K, np.inf, 0.0))
        tK = np.clip(tK, 0.0, T)
        lin = np.where(k > 0, 2 * (np.sqrt(X0 + k * tK) - np.sqrt(X0)) / np.where(k > 0, k, 1.0),
                       np.where(tK > 0, tK / np.sqrt(X0), 0.0))
        flat = np.where(T - tK > 0, (T - tK) / np.sqrt(K), 0.0)
    return np.where(np.isnan(lin), 0.0, lin) + flat
