"""The discretised TOPP-RA problem: the path's derivatives at the grid and inside every interval, and its rows.

:func:`build_problem` evaluates the path once at every interval's ``2**level + 1``
samples (``LEVEL``; ``KNOT_SEARCH_LEVEL`` on a path that names no knots) and at
both sides of the path's knots; :func:`group_rows` turns them
into the interval LPs (:class:`armtraj.timing.rows.IntervalRows`) the passes read.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .grid import on_grid
from .knots import detect_knots, knot_pieces, path_knots, side_points
from .dynamic import point_data, torque_rows
from .path_geometry import PathError, path_derivatives, path_states
from .peaks import straddling
from .rows import (FOLD_FLOOR, FOLD_MAX, ROW_FIELDS, SAFETY, IntervalRows, abs_rows, bump_margins, extra_columns, fractions,
                   pair_caps, speed_columns, velocity_cap)


#: Each grid interval starts with ``2**LEVEL + 1`` equally spaced samples (both ends included); the limits
#: are imposed at every other one (the ends and the middle) and estimated between all of them, and checked
#: between them too (:mod:`armtraj.timing.peaks`). At 9 samples (level 3) every solve evaluated the path (and
#: under torque or tool-speed limits the robot's generated dynamics or Jacobian, about 1 us a sample) twice as
#: often: on the benchmark's grids 0.71-0.93 of toppra's speed under torque limits and 0.84-1.64 along IK paths,
#: against 0.89-1.42 and 0.95-2.50 at 5 (one A/B run each way); the durations 1e-4 (100 grid points) to 1e-6 (1000)
#: of themselves longer (bump margins read from fewer samples), no limit exceeded between grid points in the
#: benchmark's 20001 samples nor in 1.5e4 fuzzed problems (``harness.py --kinds time_optimal,blend_through
#: --fraction 0.5 --seed 12``).
LEVEL = 2


#: ... and ``2**KNOT_SEARCH_LEVEL + 1`` on a path that names no knots: its knots are found between the samples
#: (:func:`detect_knots`), and at 5 samples two knots 0.4 of a grid interval apart were found as one.
KNOT_SEARCH_LEVEL = 3


@dataclass
class IntervalSamples:
    """Intervals sampled at one level: ``2**level + 1`` equally spaced points each, both ends included."""

    level: int
    idx: np.ndarray  # (m,) interval indices
    dq: np.ndarray  # (m, 2**level + 1, n)
    ddq: np.ndarray
    rows: object = None  # its IntervalRows, once computed
    fine: tuple | None = None  # interpolated velocity rows, if any: (positions in idx, q' (len, U, n) at U fine points)
    feat: np.ndarray | None = None  # (m, 2**level + 1, F): torque and tool coefficients (DynamicLimits.features)


@dataclass
class Problem:
    """The path's derivatives where the limits are imposed and checked, and the limits."""

    path: object
    grid: np.ndarray  # (N,)
    delta: np.ndarray  # (M,) = diff(grid)
    vmax: np.ndarray  # (n,)
    amax: np.ndarray
    xv: np.ndarray  # (N,) velocity bound on x = s'^2 at the grid points
    groups: list  # of IntervalSamples: every interval in exactly one
    extra: tuple  # constraint points inside intervals: (interval (E,), fraction (E,), dq (E, n), ddq (E, n))
    kinks: tuple = (np.zeros(0, dtype=int), np.zeros(0), np.zeros(0))  # knot sides: (interval, fraction, side)
    tau_v: np.ndarray | None = None  # (M,) fraction of vmax imposed at each interval's constraint points
    tau_a: np.ndarray | None = None  # (M,) ... of amax

    knots: np.ndarray | None = None  # knots found by detect_knots, if the path names none
    extra_width: int = 0  # extra constraint points per interval in the rows (padded)
    prior: tuple = ()  # speed-only constraint points inside intervals: (interval (E,), fraction (E,), dq (E, n), features)
    prior_width: int = 0  # prior points per interval in the rows (padded)
    cache: dict = field(default_factory=dict)  # what the check reads every round and that depends on kinks only
    dyn: object = None  # DynamicLimits (torque, tool speed), or None
    extra_feat: np.ndarray | None = None  # (E, F): the extra points' torque and tool coefficients, with dyn
    xw: np.ndarray | None = None  # (N,) tool-speed bound on x at the grid points, with dyn (inf without tool limits)
    tau_t: np.ndarray | None = None  # (M,) fraction of effort imposed at each interval's constraint points
    tau_w: np.ndarray | None = None  # (M,) ... of the tool-speed limits

    def __post_init__(self):
        M = self.delta.size
        if not self.prior:
            self.prior = (np.zeros(0, dtype=int), np.zeros(0), np.zeros((0, self.vmax.size)), None)
        full = np.full(M, 1 - SAFETY)
        for name in ("tau_v", "tau_a", "tau_t", "tau_w"):
            if getattr(self, name) is None:
                setattr(self, name, full.copy())

    def kinds(self):
        """The limit kinds checked and tightened: ``(name, tau, rides)`` (``rides``: a speed limit, on ``x`` alone)."""
        out = [("velocity", self.tau_v, True), ("acceleration", self.tau_a, False)]
        if self.dyn is not None:
            if self.dyn.effort is not None:
                out.append(("torque", self.tau_t, False))
            if self.dyn.tool.size:
                out.append(("tool", self.tau_w, True))
        return out

    def kind_of(self):
        """The kind (index into :meth:`kinds`) of every signed ratio column: velocity, acceleration per joint, then
        torque per joint and the tool limits (:func:`armtraj.timing.dynamic.DynamicLimits.ratios`)."""
        n = self.vmax.size
        k = [0] * n + [1] * n
        if self.dyn is not None:
            k += [2] * self.dyn.n_torque + [len(self.kinds()) - 1] * self.dyn.tool.size
        return np.array(k)


def _located(exc, where):
    """Re-raise a :class:`PathError` with the grid index of the failing sample."""
    return ValueError(f"{exc} (grid index {where(exc.index)})")


#: A knot where ``q'`` differs between its sides by more than this (relative to the path's largest ``|q'|``) is a
#: cusp (a reversal, a corner without a blend): the motion stops there.
CUSP_RTOL = 1e-6


def cusps(left: np.ndarray, right: np.ndarray, dq: np.ndarray) -> np.ndarray:
    """Which knots are cusps: ``(k,)`` bools from ``q'`` just left and right of them ``(k, n)`` and samples ``dq``."""
    scale = float(np.abs(dq).max()) if dq.size else 0.0
    return np.abs(left - right).max(axis=1) > CUSP_RTOL * scale


def build_problem(path, grid, vmax, amax, knots=None, dyn=None):
    """Derivatives at the grid, at ``2**level - 1`` inner points per interval (``LEVEL``; ``KNOT_SEARCH_LEVEL`` on a
    path that names no knots: they are found between the samples) and at the path's breakpoints.

    One evaluation of the path for all of them, in increasing ``s`` (a sorted evaluation is the
    paths' fast case). Should it fail, the path is evaluated again in the order grid points first,
    so that the error names the first failing grid point as such (:func:`_problem_errors`).
    """
    M = grid.size - 1
    named = knots is not None
    knots = knots if named else path_knots(path, grid[0], grid[-1])
    level = LEVEL if knots is not None else KNOT_SEARCH_LEVEL
    S = 2**level
    frac = np.arange(S) / S  # 0, 1/S, ..., (S - 1) / S
    ek, ef, _, side = side_points(knots, grid)
    delta = np.diff(grid)
    main = np.empty((M, S))
    main[:, 0] = grid[:-1]
    main[:, 1:] = grid[:-1, None] + frac[None, 1:] * delta[:, None]
    main = np.append(main.ravel(), grid[-1])  # grid point i at i * S, sorted
    on = np.zeros(0, dtype=int)
    if knots is not None and knots.size:  # knots on grid points: each interval reads its own side there
        on, b = on_grid(grid, knots)
    if on.size:  # a side at the end of the interval that reads it there needs no constraint point of its own
        ek, ef, side = _own_sides(ek, ef, side, on, M)
    kinks = (ek, ef, side)
    bp = grid[ek] + ef * delta[ek]
    if on.size:  # both sides one float either side of the knot (as the result reads them), with the other points
        bp = np.concatenate([bp, np.nextafter(b, -np.inf), np.nextafter(b, np.inf)])
    if bp.size:
        ob = np.argsort(bp, kind="stable")
        pos = np.searchsorted(main, bp[ob], side="right")
        ins = pos + np.arange(pos.size)  # where np.insert puts them
        pts = np.insert(main, pos, bp[ob])
    else:
        pts = main
    pieces = None
    try:
        if dyn is not None and kinks[0].size:  # the check's points beside the knots too: one call of the dynamics
            dq_all, ddq_all, feat_all, pieces = _with_knot_pieces(path, dyn, pts, knot_pieces(kinks, grid, delta, S + 1))
        else:
            dq_all, ddq_all, feat_all = point_data(path, dyn, pts, "sample")
    except PathError:
        _problem_errors(path, grid, ek, ef, delta, level)
        raise
    n = dq_all.shape[1]
    efeat = None
    if bp.size:
        keep = np.ones(pts.size, dtype=bool)
        keep[ins] = False
        edq, eddq = np.empty((bp.size, n)), np.empty((bp.size, n))
        edq[ob], eddq[ob] = dq_all[ins], ddq_all[ins]
        dq_all, ddq_all = dq_all[keep], ddq_all[keep]
        if dyn is not None:
            efeat = np.empty((bp.size, feat_all.shape[1]))
            efeat[ob] = feat_all[ins]
            feat_all = feat_all[keep]
    else:
        edq, eddq = np.zeros((0, n)), np.zeros((0, n))
        efeat = None if dyn is None else np.zeros((0, dyn.width))
    # joint-major memory (as the paths return them): reductions over the joints are then elementwise
    dq, ddq = np.empty((n, M, S + 1)), np.empty((n, M, S + 1))
    for buf, v in ((dq, dq_all.T), (ddq, ddq_all.T)):
        buf[:, :, :S] = v[:, :-1].reshape(n, M, S)
        buf[:, :, S] = v[:, S::S]
    if on.size:
        k = on.size
        dqs, ddqs = edq[ek.size:], eddq[ek.size:]
        edq, eddq = edq[:ek.size], eddq[:ek.size]
        dq[:, on - 1, S], ddq[:, on - 1, S] = dqs[:k].T, ddqs[:k].T
        dq[:, on, 0], ddq[:, on, 0] = dqs[k:].T, ddqs[k:].T
    G = IntervalSamples(level, np.arange(M), dq.transpose(1, 2, 0), ddq.transpose(1, 2, 0))
    xv = velocity_cap(dq_all[::S], vmax * (1 - SAFETY))
    xw = None
    if dyn is not None:
        F = feat_all.shape[1]
        G.feat = np.empty((M, S + 1, F))
        G.feat[:, :S] = feat_all[:-1].reshape(M, S, F)
        G.feat[:, S] = feat_all[S::S]
        if on.size:
            fs = efeat[ek.size:]
            efeat = efeat[:ek.size]
            G.feat[on - 1, S], G.feat[on, 0] = fs[:k], fs[k:]
        xw = np.append(dyn.tool_cap(G.feat[:, 0], 1 - SAFETY), dyn.tool_cap(G.feat[-1, S], 1 - SAFETY))
        _check_gravity(dyn, G.feat, grid, delta)
    if on.size:
        cusp = cusps(dqs[:k], dqs[k:], dq_all)
        xv[on[cusp]] = 0.0  # q' jumps there: the joint velocity q' s' is continuous only at rest
    P = Problem(path, grid, delta, vmax, amax, xv, [G], (kinks[0], kinks[1], edq, eddq), kinks, dyn=dyn,
                extra_feat=efeat, xw=xw)
    if pieces is not None:
        P.cache["knot pieces"] = pieces
    if knots is None and not named:
        detect_knots(P)  # on the uniform grid
    return P


def _own_sides(ek, ef, side, on, M):
    """The knot sides ``(interval ek, fraction ef, side)`` less those of the knots on grid points ``on`` that the
    interval's own end sample reads (the left side at the end of interval ``on - 1``, the right one at the start
    of interval ``on``): those need no constraint point of their own, and the check's samples and parabolas
    read them as any others (no triple of samples straddles a knot at a grid point): a knot on the grid is the
    grid point itself (:func:`armtraj.timing.grid.on_grid`), so neither interval runs on the other's piece."""
    at = np.zeros(M + 1, dtype=bool)
    at[on] = True
    own = ((side < 0) & at[np.minimum(ek + 1, M)] & (ef > 1 - 1e-6)) | ((side > 0) & at[ek] & (ef < 1e-6))
    return ek[~own], ef[~own], side[~own]


def _with_knot_pieces(path, dyn, pts, sk):
    """:func:`point_data` at ``pts`` (sorted) and at the knot pieces ``sk`` ``(K, 3)``, the dynamics called once:
    ``(dq, ddq, features)`` at ``pts`` and the knot pieces' ``(sk, dq, ddq, features)``, each ``(K, 3, ...)``."""
    q, dq, ddq = path_states(path, pts, "sample")
    flat = sk.ravel()
    o = np.argsort(flat, kind="stable")  # sorted: the paths' fast case
    qk, dqk, ddqk = (np.empty((flat.size, q.shape[1])) for _ in range(3))
    qk[o], dqk[o], ddqk[o] = path_states(path, flat[o], "check point")
    feat = dyn.features(np.concatenate([q, qk]), np.concatenate([dq, dqk]), np.concatenate([ddq, ddqk]))
    shape = sk.shape + (-1,)
    pieces = (sk, dqk.reshape(shape), ddqk.reshape(shape), feat[pts.size:].reshape(shape))
    return dq, ddq, feat[:pts.size], pieces


def _check_gravity(dyn, feat, grid, delta):
    """Refuse a path along which the gravity load alone reaches a joint's torque limit (the arm cannot hold it)."""
    if dyn.effort is None:
        return
    c = dyn.torque_coefficients(feat)[2]  # (M, S + 1, n)
    over = np.abs(c) >= (1 - 1e-3) * dyn.effort
    if over.any():
        i, k, j = (int(v[0]) for v in np.nonzero(over))
        s = grid[i] + k / (feat.shape[1] - 1) * delta[i]
        raise ValueError(
            f"effort: the gravity load of joint {j + 1} reaches {abs(c[i, k, j]):.6g} at s = {s:.6g} (grid interval "
            f"{i}), at or above its torque limit {dyn.effort[j]:.6g} less 0.1 %: the arm cannot hold that posture, so no "
            "speed along the path keeps the torque within effort; raise effort or move the path")


def _problem_errors(path, grid, ek, ef, delta, level):
    """Raise the error of evaluating the points of :func:`build_problem` grid points first, with the grid index.

    The grid points, then the inner points interval by interval, then the breakpoints: the first
    failing sample in that order is named (a grid point by its index, any other by its interval).
    """
    N, M = grid.size, grid.size - 1
    c = 2**level - 1
    frac = np.arange(1, c + 1) / 2**level
    pts = np.concatenate([grid, (grid[:-1, None] + frac[None, :] * delta[:, None]).ravel(), grid[ek] + ef * delta[ek]])

    def where(k):
        if k < N:
            return k
        k -= N
        i = k // c if k < M * c else ek[k - M * c]
        return f"between {i} and {i + 1}"

    try:
        path_derivatives(path, pts, "sample")
    except PathError as exc:
        raise _located(exc, where) from exc


#: Every acceleration (and torque) row is imposed twice at each of its points, with its coefficient of ``u``
#: raised and lowered by the row's bump margin (:func:`group_rows`).
ROW_COPIES = 2


@dataclass
class PointColumns:
    """The group's constraint points as columns, padded to the same count per interval (padding never binds).

    Acceleration (and torque) points ``(m, R, ...)``: ``A``, ``B`` (the coefficients of ``u`` and ``x_i``),
    their bump margins ``cA``, ``cB``, their fractions ``fr`` and features ``fa`` (torque, tool), ``extra``
    ``(m, E)`` which extra points are not padding; speed points ``(m, Rv, ...)``: fractions ``fv``, ``q'``
    ``dqv`` and features ``fw``.
    """

    A: np.ndarray
    B: np.ndarray
    cA: np.ndarray
    cB: np.ndarray
    fv: np.ndarray
    dqv: np.ndarray
    fr: np.ndarray | None = None
    fa: np.ndarray | None = None
    fw: np.ndarray | None = None
    extra: np.ndarray | None = None


def point_columns(G, P, width=None):
    """:class:`PointColumns` of the group: every other sample, the extra points (knot sides, knots found: both
    kinds of rows) and the prior points (:func:`armtraj.timing.refine.solve_and_tighten`: speed rows only)."""
    m, n = G.idx.size, P.vmax.size
    c = 2 ** (G.level - 1) + 1
    f = fractions(c)
    dq, ddq = G.dq[:, ::2], G.ddq[:, ::2]
    d = P.delta[G.idx]
    straddle = straddling(P, G.idx, G.dq.shape[1])
    fs = fractions(G.dq.shape[1])
    C = PointColumns(dq + 2 * f[None, :, None] * d[:, None, None] * ddq, ddq,
                     bump_margins(G.dq + 2 * fs[None, :, None] * d[:, None, None] * G.ddq, straddle),
                     bump_margins(G.ddq, straddle), f[None, 1:-1].repeat(m, axis=0), dq[:, 1:-1])
    dyn = P.dyn
    if dyn is not None:
        feat = G.feat[:, ::2]  # (m, c, F) at the constraint points
        C.fa, C.fw, C.fr = feat, feat[:, 1:-1], f[None].repeat(m, axis=0)
    ek, ef, edq, eddq = P.extra
    if width is None:  # all intervals: as many extra columns as the interval with the most extra points
        P.extra_width = int(np.bincount(ek).max()) if ek.size else 0
    if P.extra_width:
        loc = _positions(P, G.idx)
        mine = loc[ek] >= 0
        cols = extra_columns(m, d, loc[ek[mine]], ef[mine], edq[mine], eddq[mine], P.extra_width,
                             None if dyn is None else P.extra_feat[mine])
        A2, B2 = cols[0].reshape(m, -1, n), cols[1].reshape(m, -1, n)
        C.extra = (A2 != 0).any(axis=2) | (B2 != 0).any(axis=2)  # (m, E): the points that are not padding
        C.A, C.B = np.concatenate([C.A, A2], axis=1), np.concatenate([C.B, B2], axis=1)
        C.cA, C.cB = (np.concatenate([v, _extra_margins(v, C.extra)], axis=1) for v in (C.cA, C.cB))
        C.fv, C.dqv = np.concatenate([C.fv, cols[2]], axis=1), np.concatenate([C.dqv, cols[3]], axis=1)
        if dyn is not None:
            C.fa, C.fw = np.concatenate([C.fa, cols[4]], axis=1), np.concatenate([C.fw, cols[5]], axis=1)
            C.fr = np.concatenate([C.fr, cols[6]], axis=1)
    if P.prior[0].size:
        C.fv, C.dqv, C.fw = _with_prior(G, P, C.fv, C.dqv, C.fw)
    return C


def _positions(P, idx):
    """Each interval's position in ``idx`` ``(M,)``, -1 where it is not there."""
    loc = np.full(P.delta.size, -1)
    loc[idx] = np.arange(idx.size)
    return loc


def _with_prior(G, P, fv, dqv, fw):
    """The speed columns ``(fv, dqv, fw)`` with the prior points' appended (padded to ``P.prior_width``)."""
    pk, pf, pdq, pfeat = P.prior
    loc = _positions(P, G.idx)
    mine = loc[pk] >= 0
    fv2, dqv2, fw2 = speed_columns(G.idx.size, loc[pk[mine]], pf[mine], pdq[mine], P.prior_width,
                                   None if pfeat is None else pfeat[mine])
    return (np.concatenate([fv, fv2], axis=1), np.concatenate([dqv, dqv2], axis=1),
            None if fw is None else np.concatenate([fw, fw2], axis=1))


def group_rows(G, P, width=None):
    """Rows of the group's intervals from their constraint points (:func:`point_columns`).

    Acceleration ``|q'(s) u + q''(s) x(s)| <= amax`` and velocity ``|q'(s)| sqrt(x(s)) <= vmax`` with the
    interval's constant ``u`` and ``x(s) = x_i + 2 (s - s_i) u`` (Pham & Pham eqs. 1, 3): at the fraction
    ``f``, ``g(f) = (q'_f + 2 f Delta q''_f) u + q''_f x_i = A_f u + B_f x_i``. The ends are toppra's
    collocation and interpolation points; the inner points are ours.

    Between constraint points ``g`` may rise above its values there by ``cA |u| + cB x_i``, the bump margins
    of ``A`` and ``B`` (:func:`armtraj.timing.rows.bump_margins`; ``cB = 0`` on a cubic spline), so each
    point imposes ``|A u + B x_i| + cA |u| <= tau amax - cB X``, ``X`` the interval's largest feasible ``x_i``
    without the fold: two rows, ``|(A + cA) u + B x_i|`` and ``|(A - cA) u + B x_i|`` within it
    (``|y| + c |u|`` is the larger of them). The limits then hold between the constraint points too, and
    the check after the solve rarely has to tighten them (:func:`armtraj.timing.refine.solve_and_tighten`).
    Torque rows get the same treatment (:func:`_torque_rows`).
    """
    m, n = G.idx.size, P.vmax.size
    C = point_columns(G, P, width)
    d = P.delta[G.idx]
    ta = P.tau_a[G.idx]
    lim = ta[:, None, None] * P.amax  # (m, 1, n)
    A2, B2 = _copies(C.A, C.cA).reshape(m, -1), np.concatenate([C.B] * ROW_COPIES, axis=1).reshape(m, -1)
    xvv, xg = speed_caps(P, G.idx, C.dqv, C.fw)
    torque = None if P.dyn is None or P.dyn.effort is None else _torque_data(G, P, d, C.fr, C.fa, C.extra)
    fd2 = 2 * C.fv * d[:, None]
    av, bv = xvv / fd2, 1.0 / fd2  # velocity rows as u <= av - bv x

    def rows(X, upper=None):
        """The rows and caps with the ``x_i`` margins folded at ``x_i <= X`` ``(m,)`` (``upper``: a bound on the cap)."""
        fold = np.minimum(C.cB * X[:, None, None], FOLD_MAX * lim)
        L = np.broadcast_to(lim - fold, C.cB.shape)
        alpha, beta, xcap = abs_rows(A2, B2, np.concatenate([L] * ROW_COPIES, axis=1).reshape(m, -1), n)
        alpha_lo = None
        if torque is not None:
            alpha, alpha_lo, beta, xcap = _torque_rows(m, (alpha, beta, xcap), torque, X)
        # Fourier-Motzkin caps: every lower acceleration row against every upper row (acceleration and velocity)
        bound = np.minimum(xg, xcap) if upper is None else np.minimum(np.minimum(xg, xcap), upper)
        cap = np.minimum(bound, pair_caps(alpha, beta, av, bv, alpha_lo, bound))
        return IntervalRows(G.idx, alpha, beta, C.fv, xvv, cap, alpha_lo, xcap,
                            np.stack([ta, P.tau_v[G.idx]]), C.dqv, C.fw)

    R = rows(np.zeros(m))
    X = np.where(np.isfinite(R.cap), R.cap, 0.0)  # no fold where x is unbounded (the check reads it)
    big = bool((C.cB * X[:, None, None] > FOLD_FLOOR * lim).any())  # (the torque rows fold nothing: _torque_rows)
    return rows(X, R.cap) if big else R  # the folded rows are tighter: their caps lie below


def speed_caps(P, idx, dqv, fw=None):
    """The speed rows' bounds on ``x`` ``xvv`` ``(m, Rv)`` at points with ``q'`` ``dqv`` ``(m, Rv, n)`` (and tool
    features ``fw``) of intervals ``idx``, and at each interval's start ``xg`` ``(m,)`` (the tighter of the two
    intervals that share it), with the fractions ``tau_v`` (``tau_w``) of the limits imposed there."""
    tv = P.tau_v[idx]
    xvv = velocity_cap(dqv, tv[:, None, None] * P.vmax)  # inf where q' = 0 (padding)
    tg = np.minimum(P.tau_v, np.concatenate([P.tau_v[:1], P.tau_v[:-1]]))[idx] / (1 - SAFETY)
    xg = P.xv[idx] * tg**2
    if P.dyn is not None and P.dyn.tool.size:
        tw = P.tau_w[idx]
        xvv = np.minimum(xvv, P.dyn.tool_cap(fw, tw[:, None]))
        tgw = np.minimum(P.tau_w, np.concatenate([P.tau_w[:1], P.tau_w[:-1]]))[idx] / (1 - SAFETY)
        xg = np.minimum(xg, P.xw[idx] * tgw**2)
    return xvv, xg


def update_speed_rows(G, P, sel, base):
    """Recompute the speed rows of the intervals ``sel`` (positions in ``G.idx``: new fractions ``tau_v``, ``tau_w``,
    or prior points; and the next interval, whose start's cap is shared) and their caps, the prior points'
    columns appended to the ``base`` speed columns of every interval (padding elsewhere); the acceleration and
    torque rows stay."""
    R = G.rows
    fv, dqv, fw = R.fv[:, :base], R.dqv[:, :base], None if R.fw is None else R.fw[:, :base]
    if P.prior[0].size:
        fv, dqv, fw = _with_prior(G, P, fv, dqv, fw)
    pad = fv.shape[1] - base
    R.fv, R.dqv, R.fw = fv, dqv, fw
    R.xvv = np.concatenate([R.xvv[:, :base], np.full((R.xvv.shape[0], pad), np.inf)], axis=1) if pad else R.xvv
    idx = G.idx[sel]
    xvv, xg = speed_caps(P, idx, dqv[sel], None if fw is None else fw[sel])
    R.xvv[sel] = xvv
    R.tau[1, sel] = P.tau_v[idx]
    fd2 = 2 * fv[sel] * P.delta[idx][:, None]
    bound = np.minimum(xg, R.xcap[sel])
    R.cap[sel] = np.minimum(bound, pair_caps(R.alpha[sel], R.beta[sel], xvv / fd2, 1.0 / fd2,
                                             None if R.alpha_lo is R.alpha else R.alpha_lo[sel], bound))


def _copies(A, c):
    """The coefficients of ``u`` of the ``ROW_COPIES`` rows imposed at each point ``(m, R, n)``: ``A + c`` and ``A - c``
    side by side (``|y| + c |u|`` is the larger of ``|y + c u|`` and ``|y - c u|``). One row with ``A`` moved away
    from zero by ``c`` holds only where ``u`` and the row's value have the same sign: the check then finds an
    excess in most problems."""
    return np.concatenate([A + c, A - c], axis=1)


def _extra_margins(v, real):
    """Bump margins of the extra constraint points ``(m, E, k)``: the interval's largest, zero for padding."""
    return np.where(real[..., None], v.max(axis=1)[:, None], 0.0)


def _torque_data(G, P, d, f, fa, extra):
    """The torque rows' data, ``((At, b, c, cAt), cB, cC, e, X0)``: ``At = a + 2 f Delta b`` ``(m, R, n)`` (the
    coefficient of ``u``), ``b`` and ``c`` (the gravity load) from the features ``fa`` ``(m, R, F)`` at
    fractions ``f`` ``(m, R)``; the bump margins ``cAt``, ``cB``, ``cC`` of ``At``, ``b`` and ``c`` from all
    samples (:func:`armtraj.timing.rows.bump_margins`; ``extra``: which extra points are not padding); the
    limits ``e`` ``(m, 1, n)``; and ``X0`` ``(m,)``, the velocity bound on ``x`` at either end of each interval (``x``
    is linear between them), an upper bound of ``x_i`` known before any projection (inf where ``q' = 0``)."""
    dyn = P.dyn
    a, b, c = dyn.torque_coefficients(fa)
    At = a + 2 * (f * d[:, None])[..., None] * b
    sa, sb, sc = dyn.torque_coefficients(G.feat)  # (m, S + 1, n) at every sample
    fs = fractions(G.feat.shape[1])
    straddle = straddling(P, G.idx, G.feat.shape[1])
    n = a.shape[-1]
    vals = np.empty(sa.shape[:-1] + (3 * n,))  # the three side by side: one call, elementwise the same
    vals[..., :n] = sa + 2 * fs[None, :, None] * d[:, None, None] * sb
    vals[..., n:2 * n], vals[..., 2 * n:] = sb, sc
    both = bump_margins(vals, straddle)
    marg = [both[..., :n], both[..., n:2 * n], both[..., 2 * n:]]
    if extra is not None:
        marg = [np.concatenate([v, _extra_margins(v, extra)], axis=1) for v in marg]
    e = P.tau_t[G.idx][:, None, None] * dyn.effort
    return (At, b, c, marg[0]), marg[1], marg[2], e, np.maximum(P.xv[G.idx], P.xv[G.idx + 1])


def _torque_rows(m, rows, torque, X):
    """The torque rows (offset, :func:`offset_rows`) beside the acceleration rows ``(alpha, beta, xcap)``:
    ``(alpha, alpha_lo, beta, xcap)`` (one-sided rows). ``torque``: :func:`_torque_data`; ``X`` ``(m,)``: the
    acceleration rows' fold (not read here).

    Torque at the fraction ``f`` with the interval's ``u`` and ``x(s) = x_i + 2 f Delta u``:
    ``(a + 2 f Delta b) u + b x_i + c = At u + b x_i + c``, imposed with the margins of :func:`group_rows` as
    ``(At -+ cAt) u + (b + cB) x_i + c <= e - cC`` and ``(At -+ cAt) u + (b - cB) x_i + c >= -(e - cC)``: the margin
    of ``b`` a term of ``x_i``, exact for every ``x_i``.
    """
    return torque_rows(m, rows, torque, X)  # a block of intervals at a time (armtraj.timing.dynamic)


def update_rows(G, P, sel, new_points=True):
    """Recompute the rows of the group's intervals ``sel`` (positions in ``G.idx``) in place (new limits).

    With ``new_points=False`` (the same constraint points, only the fractions ``tau_a``, ``tau_v`` of the limits
    changed: a tightening) and no torque or tool limits, the rows are rescaled instead of rebuilt: an
    acceleration row's ``alpha = tau_a amax / |a|`` and its ``x`` bound ``tau_a amax / |b|`` scale with
    ``tau_a``, a velocity row's ``xvv = (tau_v vmax / |q'|)^2`` with ``tau_v^2``; only the caps are projected
    again (:func:`pair_caps`). (A torque row's offset makes it affine in ``tau_t``: those are rebuilt.)
    """
    if new_points or P.dyn is not None:
        R = group_rows(IntervalSamples(G.level, G.idx[sel], G.dq[sel], G.ddq[sel],
                                       feat=None if G.feat is None else G.feat[sel]), P, width=P.extra_width)
        for name in ROW_FIELDS[1:]:
            if getattr(R, name) is not None:
                getattr(G.rows, name)[sel] = getattr(R, name)
        G.rows.tau[:, sel] = R.tau
        return
    R, idx = G.rows, G.idx[sel]
    ta, tv = P.tau_a[idx], P.tau_v[idx]
    ka, kv = ta / R.tau[0, sel], (tv / R.tau[1, sel]) ** 2
    alpha, xvv = R.alpha[sel] * ka[:, None], R.xvv[sel] * kv[:, None]
    xcap = R.xcap[sel] * ka
    R.tau[:, sel] = ta, tv
    tg = np.minimum(P.tau_v, np.concatenate([P.tau_v[:1], P.tau_v[:-1]]))[idx] / (1 - SAFETY)
    fd2 = 2 * R.fv[sel] * P.delta[idx][:, None]
    bound = np.minimum(P.xv[idx] * tg**2, xcap)
    cap = np.minimum(bound, pair_caps(alpha, R.beta[sel], xvv / fd2, 1.0 / fd2, upper=bound))
    R.alpha[sel], R.xvv[sel], R.xcap[sel], R.cap[sel] = alpha, xvv, xcap, cap
