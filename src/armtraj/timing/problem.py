"""The discretised TOPP-RA problem: the path's derivatives at the grid and inside every interval, and its rows.

:func:`build_problem` evaluates the path once at every interval's ``2**LEVEL + 1``
samples and at both sides of the path's knots; :func:`group_rows` turns them
into the interval LPs (:class:`armtraj.timing.rows.IntervalRows`) the passes read.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .grid import on_grid
from .knots import KNOT_SIDE, detect_knots, knot_pieces, path_knots, side_points
from .dynamic import point_data
from .path_geometry import PathError, path_derivatives, path_states
from .rows import ROW_FIELDS, SAFETY, extra_columns, fractions, offset_rows, pair_caps, abs_rows, IntervalRows, velocity_cap


#: Each grid interval starts with ``2**LEVEL + 1`` equally spaced samples (both ends included); the limits
#: are imposed at every other one (the ends and the quarter points) and estimated between all of them.
LEVEL = 3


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
    cache: dict = field(default_factory=dict)  # what the check reads every round and that depends on kinks only
    dyn: object = None  # DynamicLimits (torque, tool speed), or None
    extra_feat: np.ndarray | None = None  # (E, F): the extra points' torque and tool coefficients, with dyn
    xw: np.ndarray | None = None  # (N,) tool-speed bound on x at the grid points, with dyn (inf without tool limits)
    tau_t: np.ndarray | None = None  # (M,) fraction of effort imposed at each interval's constraint points
    tau_w: np.ndarray | None = None  # (M,) ... of the tool-speed limits

    def __post_init__(self):
        M = self.delta.size
        for name in ("tau_v", "tau_a", "tau_t", "tau_w"):
            if getattr(self, name) is None:
                setattr(self, name, np.full(M, 1 - SAFETY))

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
    """Derivatives at the grid, at ``2**LEVEL - 1`` inner points per interval and at the path's breakpoints.

    One evaluation of the path for all of them, in increasing ``s`` (a sorted evaluation is the
    paths' fast case). Should it fail, the path is evaluated again in the order grid points first,
    so that the error names the first failing grid point as such (:func:`_problem_errors`).
    """
    M = grid.size - 1
    S = 2**LEVEL
    frac = np.arange(S) / S  # 0, 1/8, ..., 7/8
    named = knots is not None
    knots = knots if named else path_knots(path, grid[0], grid[-1])
    ek, ef, _, side = side_points(knots, grid)
    delta = np.diff(grid)
    main = np.empty((M, S))
    main[:, 0] = grid[:-1]
    main[:, 1:] = grid[:-1, None] + frac[None, 1:] * delta[:, None]
    main = np.append(main.ravel(), grid[-1])  # grid point i at i * S, sorted
    bp = grid[ek] + ef * delta[ek]
    on = np.zeros(0, dtype=int)
    if knots is not None and knots.size:  # knots on grid points: each interval reads its own side there
        on, b = on_grid(grid, knots)
        if on.size:  # both sides, evaluated with the other points
            eps = np.maximum(KNOT_SIDE * (grid[-1] - grid[0]) / M, 4 * np.spacing(np.abs(b)))
            bp = np.concatenate([bp, b - eps, b + eps])
    if bp.size:
        ob = np.argsort(bp, kind="stable")
        pos = np.searchsorted(main, bp[ob], side="right")
        ins = pos + np.arange(pos.size)  # where np.insert puts them
        pts = np.insert(main, pos, bp[ob])
    else:
        pts = main
    pieces = None
    try:
        if dyn is not None and ek.size:  # the check's points beside the knots too: one call of the dynamics
            dq_all, ddq_all, feat_all, pieces = _with_knot_pieces(path, dyn, pts, knot_pieces((ek, ef, side), grid,
                                                                                             delta, S + 1))
        else:
            dq_all, ddq_all, feat_all = point_data(path, dyn, pts, "sample")
    except PathError:
        _problem_errors(path, grid, ek, ef, delta)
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
    G = IntervalSamples(LEVEL, np.arange(M), dq.transpose(1, 2, 0), ddq.transpose(1, 2, 0))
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
        xv[on[cusps(dqs[:k], dqs[k:], dq_all)]] = 0.0  # q' jumps there: the joint velocity q' s' is continuous only at rest
    P = Problem(path, grid, delta, vmax, amax, xv, [G], (ek, ef, edq, eddq), (ek, ef, side), dyn=dyn,
                extra_feat=efeat, xw=xw)
    if pieces is not None:
        P.cache["knot pieces"] = pieces
    if knots is None and not named:
        detect_knots(P)  # on the uniform grid
    return P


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


def _problem_errors(path, grid, ek, ef, delta):
    """Raise the error of evaluating the points of :func:`build_problem` grid points first, with the grid index.

    The grid points, then the inner points interval by interval, then the breakpoints: the first
    failing sample in that order is named (a grid point by its index, any other by its interval).
    """
    N, M = grid.size, grid.size - 1
    c = 2**LEVEL - 1
    frac = np.arange(1, c + 1) / 2**LEVEL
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


def group_rows(G, P, width=None):
    """Rows of the group's intervals from their constraint points: every other sample, and the path's breakpoints.

    Acceleration ``|q'(s) u + q''(s) x(s)| <= amax`` and velocity ``|q'(s)| sqrt(x(s)) <= vmax`` with the
    interval's constant ``u`` and ``x(s) = x_i + 2 (s - s_i) u`` (Pham & Pham eqs. 1, 3): at the fraction
    ``f``, ``(q'_f + 2 f Delta q''_f) u + q''_f x_i``. The ends are toppra's collocation and interpolation
    points; the inner points are ours.
    """
    m, n = G.idx.size, P.vmax.size
    c = 2 ** (G.level - 1) + 1
    f = fractions(c)
    dq, ddq = G.dq[:, ::2], G.ddq[:, ::2]
    d = P.delta[G.idx]
    A = (dq + 2 * f[None, :, None] * d[:, None, None] * ddq).reshape(m, -1)
    B = ddq.reshape(m, -1)
    fv = np.empty((m, c - 2))
    fv[:] = f[1:-1]
    dqv = dq[:, 1:-1]
    ek, ef, edq, eddq = P.extra
    if width is None:  # all intervals: as many extra columns as the interval with the most extra points
        P.extra_width = int(np.bincount(ek).max()) if ek.size else 0
    dyn = P.dyn
    if dyn is not None:
        feat = G.feat[:, ::2]  # (m, c, F) at the constraint points
        fa, fw, fr = feat, feat[:, 1:-1], np.broadcast_to(f, (m, f.size))
    if P.extra_width:
        loc = np.full(P.delta.size, -1)
        loc[G.idx] = np.arange(m)
        mine = loc[ek] >= 0
        cols = extra_columns(m, d, loc[ek[mine]], ef[mine], edq[mine], eddq[mine], P.extra_width,
                             None if dyn is None else P.extra_feat[mine])
        A2, B2, fv2, dqv2 = cols[:4]
        A, B = np.concatenate([A, A2], axis=1), np.concatenate([B, B2], axis=1)
        fv, dqv = np.concatenate([fv, fv2], axis=1), np.concatenate([dqv, dqv2], axis=1)
        if dyn is not None:
            fa, fw = np.concatenate([fa, cols[4]], axis=1), np.concatenate([fw, cols[5]], axis=1)
            fr = np.concatenate([fr, cols[6]], axis=1)
    tv, ta = P.tau_v[G.idx], P.tau_a[G.idx]
    amax = ta[:, None] * np.tile(P.amax, A.shape[1] // n)[None, :]
    alpha, beta, xcap = abs_rows(A, B, amax, n)
    alpha_lo = None
    xvv = velocity_cap(dqv, tv[:, None, None] * P.vmax)  # (m, Rv); inf where q' = 0 (padding)
    # the velocity cap at the interval's start: the tighter of the two intervals that share it
    tg = np.minimum(P.tau_v, np.concatenate([P.tau_v[:1], P.tau_v[:-1]]))[G.idx] / (1 - SAFETY)
    xg = P.xv[G.idx] * tg**2
    if dyn is not None:
        alpha, alpha_lo, beta, xcap, xvv, xg = _dynamic_rows(G, P, d, (alpha, beta, xcap, xvv, xg), fr, fa, fw)
    # Fourier-Motzkin caps: every lower acceleration row against every upper row (acceleration and velocity)
    fd2 = 2 * fv * d[:, None]
    av, bv = xvv / fd2, 1.0 / fd2  # velocity rows as u <= av - bv x
    cap = np.minimum(np.minimum(xg, xcap), pair_caps(alpha, beta, av, bv, alpha_lo))
    return IntervalRows(G.idx, alpha, beta, fv, xvv, cap, alpha_lo, xcap, np.stack([ta, tv]))


def _dynamic_rows(G, P, d, rows, f, fa, fw):
    """The torque rows (offset, :func:`offset_rows`) beside the acceleration rows, and the tool-speed caps in the
    velocity rows and at the interval's start. ``fa`` ``(m, R, F)``: features at the acceleration rows' points
    (the constraint points, then the extra points), at fractions ``f`` ``(m, R)``; ``fw`` ``(m, Rv, F)`` at the
    velocity rows' points.

    Torque at the fraction ``f`` with the interval's ``u`` and ``x(s) = x_i + 2 f Delta u``:
    ``(a + 2 f Delta b) u + b x_i + c``.
    """
    alpha, beta, xcap, xvv, xg = rows
    dyn, m = P.dyn, G.idx.size
    alpha_lo = alpha
    if dyn.effort is not None:
        a, b, c = dyn.torque_coefficients(fa)
        At = (a + 2 * (f * d[:, None])[..., None] * b).reshape(m, -1)
        e = P.tau_t[G.idx][:, None] * np.tile(dyn.effort, fa.shape[1])[None, :]
        up, dn, bt, xct = offset_rows(At, b.reshape(m, -1), c.reshape(m, -1), e)
        alpha, alpha_lo = np.concatenate([alpha, up], axis=1), np.concatenate([alpha, dn], axis=1)
        beta, xcap = np.concatenate([beta, bt], axis=1), np.minimum(xcap, xct)
    if dyn.tool.size:
        tw = P.tau_w[G.idx]
        xvv = np.minimum(xvv, dyn.tool_cap(fw, tw[:, None]))
        tgw = np.minimum(P.tau_w, np.concatenate([P.tau_w[:1], P.tau_w[:-1]]))[G.idx] / (1 - SAFETY)
        xg = np.minimum(xg, P.xw[G.idx] * tgw**2)
    return alpha, alpha_lo, beta, xcap, xvv, xg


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
    cap = np.minimum(np.minimum(P.xv[idx] * tg**2, xcap), pair_caps(alpha, R.beta[sel], xvv / fd2, 1.0 / fd2))
    R.alpha[sel], R.xvv[sel], R.xcap[sel], R.cap[sel] = alpha, xvv, xcap, cap
