"""The true peaks of the limit ratios between constraint points: parabolas through samples, then climbing.

:func:`find_peaks` reads every interval at its ``2**level + 1`` samples, estimates
each ratio's peak between samples by the parabola through neighbouring samples
(and, for the joint velocities, from their slopes at the samples), and climbs
those that may exceed the limit to their true peak on the path (:func:`_climb`).
"""

from __future__ import annotations

import numpy as np

from .dynamic import point_data
from .knots import knot_pieces
from .path_geometry import path_states
from .rows import SAFETY, fractions


#: A triple of samples whose parabola may peak above ``1 - EXCHANGE_RTOL`` of a limit, its peak plus
#: ``PARABOLA_TRUST`` times an estimate of its error (the change of the second difference to the
#: neighbouring triples, ``~ h^3 |g'''|`` in the sample spacing ``h``; the parabola's error at its peak is
#: below ``0.07 h^3 |g'''|``), is climbed to its true peak on the path; otherwise the parabola's peak is
#: taken for the peak (exact for a quadratic ratio: the acceleration of a cubic spline path).
PARABOLA_TRUST = 2.0


#: Ratios below ``1 - NEAR_RTOL`` at every sample of an interval are not examined between its samples. A ratio
#: rises above its samples between them by up to ``h^2 |g''| / 8`` in the sample spacing ``h``: 0.02 held at 9
#: samples per interval; at 5 (twice the spacing) a blend's arc turning a joint's rate through its largest within
#: one grid interval peaked 2.3 % above its samples, unexamined (velocity 1.0025 of its limit, fuzz seed 17), so
#: four times that.
NEAR_RTOL = 0.08


#: Parabolic steps at most per climbed peak.
PEAK_STEPS = 6


#: A true peak above ``1 - EXCHANGE_RTOL`` of its limit becomes a constraint point for the next solve (the
#: solver holds ``1 - SAFETY`` there), so every peak of the result is at most ``1 - EXCHANGE_RTOL``.
EXCHANGE_RTOL = 0.5 * SAFETY


def _ratios(G, P, x, u):
    """Signed ``q' sqrt(x) / vmax`` and ``(q' u + q'' x) / amax`` at the group's samples, side by side:
    ``(m, S, 2 n)``, velocity first; with torque or tool limits, their ratios after them
    (:meth:`armtraj.timing.dynamic.DynamicLimits.ratios`). Computed component by component (memory ``(C, m, S)``,
    the joint-major order of the group's ``q'`` and ``q''``: each operation runs over contiguous samples) and
    returned as the view ``(m, S, C)``."""
    m, S, n = G.dq.shape
    f = fractions(S)[None, :]
    i = G.idx
    xs = np.maximum(x[i, None] + 2 * (u[i] * P.delta[i])[:, None] * f, 0.0)  # x(s) is linear in s
    extra = 0 if P.dyn is None else P.dyn.n_torque + P.dyn.tool.size
    g = np.empty((2 * n + extra, m, S))
    dq, ddq = G.dq.transpose(2, 0, 1), G.ddq.transpose(2, 0, 1)  # (n, m, S)
    np.multiply(dq, np.sqrt(xs)[None], out=g[:n])
    g[:n] /= P.vmax[:, None, None]
    np.multiply(dq, u[i][None, :, None], out=g[n:2 * n])
    g[n:2 * n] += ddq * xs[None]
    g[n:2 * n] /= P.amax[:, None, None]
    if extra:
        g[2 * n:] = P.dyn.ratios(G.feat, xs, u[i, None].repeat(S, axis=1)).transpose(2, 0, 1)
    return g.transpose(1, 2, 0)


def straddling(P, idx, S):
    """``(rows, cols)`` of the sample triples (intervals ``idx``, ``S`` samples each; triple ``j`` centred on
    sample ``j + 1``) that straddle one of the path's knots, ``rows`` positions in ``idx`` (computed once per
    problem for all intervals)."""
    key = ("straddle", S)
    if key not in P.cache:
        P.cache[key] = _straddling(P, np.arange(P.delta.size), S)
    rows, cols = P.cache[key]
    if idx.size == P.delta.size:  # the group of every interval, in order
        return rows, cols
    loc = np.full(P.delta.size, -1)
    loc[idx] = np.arange(idx.size)
    keep = loc[rows] >= 0
    return loc[rows[keep]], cols[keep]


def _straddling(P, idx, S):
    ek, ef = P.kinks[0], P.kinks[1]
    if not ek.size:
        return ek, ek
    loc = np.full(P.delta.size, -1)
    loc[idx] = np.arange(idx.size)
    mine = loc[ek] >= 0
    pos = ef[mine] * (S - 1)  # in sample spacings; triple j spans (j, j + 2)
    rows, cols = [], []
    for j in (np.floor(pos) - 1, np.floor(pos), np.ceil(pos) - 1, np.ceil(pos)):
        j = j.astype(int)
        ok = (j >= 0) & (j <= S - 3) & (j < pos) & (pos < j + 2)
        rows.append(loc[ek[mine]][ok])
        cols.append(j[ok])
    return np.concatenate(rows), np.concatenate(cols)


def _knot_pieces(P, x, u, S):
    """The pieces between every knot side and the second sample beside it, read at their ends and middle:
    ``(s (K, 3), |ratio| (K * C, 3))``, the ratios of every component (velocity of each joint, then
    acceleration) of knot side ``k`` in rows ``k * C ...``. The path is evaluated there once per problem."""
    if "knot pieces" not in P.cache:  # (with torque or tool limits, build_problem has filled it)
        sk = knot_pieces(P.kinks, P.grid, P.delta, S)
        dq, ddq, feat = _sorted_points(P, sk.ravel())
        shape = sk.shape + (-1,)
        P.cache["knot pieces"] = (sk, dq.reshape(shape), ddq.reshape(shape),
                                  None if feat is None else feat.reshape(shape))
    sk, dq, ddq, feat = P.cache["knot pieces"]
    ki = P.kinks[0]
    ui = u[ki][:, None]
    xs = np.maximum(x[ki][:, None] + 2 * ui * (sk - P.grid[ki][:, None]), 0.0)
    vk = np.abs(_all_ratios(P, dq, ddq, feat, xs, np.broadcast_to(ui, xs.shape)))  # (K, 3, C)
    return sk, vk.transpose(0, 2, 1).reshape(-1, 3)


def _sorted_points(P, s):
    """``(q', q'', features)`` at ``s`` (any order), the path evaluated in increasing ``s`` (its fast case)."""
    order = np.argsort(s, kind="stable")
    dq_s, ddq_s, feat_s = point_data(P.path, P.dyn, s[order], "check point")
    dq, ddq = np.empty_like(dq_s), np.empty_like(ddq_s)
    dq[order], ddq[order] = dq_s, ddq_s
    feat = None
    if feat_s is not None:
        feat = np.empty_like(feat_s)
        feat[order] = feat_s
    return dq, ddq, feat


def _all_ratios(P, dq, ddq, feat, xs, u):
    """Signed ratios of every component ``(..., C)`` (velocity, acceleration, then torque and tool) at points with
    ``(q', q'', features)`` and the motion's ``x``, ``u`` there (``xs``, ``u`` ``(...)``)."""
    with np.errstate(invalid="ignore"):
        parts = [dq * np.sqrt(xs)[..., None] / P.vmax, (dq * u[..., None] + ddq * xs[..., None]) / P.amax]
        if P.dyn is not None:
            parts.append(P.dyn.ratios(feat, xs, u))
    return np.concatenate(parts, axis=-1)


def _abs_ratios(P, x, u, i, c, s):
    """``|ratio|`` of component ``c`` (``< n``: velocity of joint ``c``; ``< 2 n``: acceleration of joint
    ``c - n``; then torque and tool, :func:`_all_ratios`) at path parameters ``s`` inside intervals ``i``, with
    the intervals' ``(u, x)``. The dynamics (the Jacobian) are evaluated only at the points whose component
    needs them."""
    order = np.argsort(s, kind="stable")  # sorted: the paths' fast case
    q_s, dq_s, ddq_s = path_states(P.path, s[order], "check point")
    q, dq, ddq = np.empty_like(q_s), np.empty_like(dq_s), np.empty_like(ddq_s)
    q[order], dq[order], ddq[order] = q_s, dq_s, ddq_s
    n = P.vmax.size
    xs = np.maximum(x[i] + 2 * u[i] * (s - P.grid[i]), 0.0)
    j = c % n
    r = np.arange(s.size)
    a, b = dq[r, j], ddq[r, j]
    with np.errstate(invalid="ignore"):
        val = np.where(c < n, np.abs(a) * np.sqrt(xs) / P.vmax[j], np.abs(a * u[i] + b * xs) / P.amax[j])
    dyn = c >= 2 * n
    if dyn.any():
        k = dyn.nonzero()[0]
        ck = c[k] - 2 * n
        nt = P.dyn.n_torque
        feat = P.dyn.features(q[k], dq[k], ddq[k], torque=bool((ck < nt).any()), tool=bool((ck >= nt).any()))
        with np.errstate(invalid="ignore"):
            val[k] = np.abs(P.dyn.ratios(feat, xs[k], u[i[k]])[np.arange(k.size), ck])
    return val


#: The offsets of a triple's points from its middle one (:func:`_climb`).
_TRIPLE = np.array([-1, 0, 1])


def _climb(P, x, u, i, c, s3, v3):
    """The largest ``|ratio|`` of each candidate on its bracket ``[s3[:, 0], s3[:, 2]]``: successive parabolic
    interpolation (Brent's parabolic step; a bisection of the wider side where the parabola fails), from
    the three points ``s3`` ``(K, 3)`` (increasing) with values ``v3``. A candidate whose best point is an
    end of its bracket, with no concave parabola through its points, stops there.

    Exact in one step for a quadratic ratio (the acceleration of a cubic spline path); superlinear for a
    smooth one. Returns ``(value, s)`` of the best point evaluated, per candidate.
    """
    K = i.size
    r = np.arange(K)
    kb = np.argmax(v3, axis=1)
    best_v, best_s = v3[r, kb].copy(), s3[r, kb].copy()
    tol = 1e-7 * P.delta[i]  # the peak's value is then exact to O(tol^2)
    active = np.ones(K, dtype=bool)
    for _ in range(PEAK_STEPS):
        a, b, e = s3[:, 0], s3[:, 1], s3[:, 2]
        fa, fb, fe = v3[:, 0], v3[:, 1], v3[:, 2]
        p, q = (b - a) * (fb - fe), (b - e) * (fb - fa)
        den = 2.0 * (p - q)
        with np.errstate(invalid="ignore", divide="ignore"):
            v = b - ((b - a) * p - (b - e) * q) / den
            concave = (fe - fb) / (e - b) < (fb - fa) / (b - a)
        middle = (fb >= fa) & (fb >= fe)
        ok = concave & (den != 0) & (v > a) & (v < e)
        wider = np.where(b - a > e - b, 0.5 * (a + b), 0.5 * (b + e))
        v = np.where(ok, v, wider)
        # the best point at an end of the bracket, no concave parabola: the peak is that end (a knot's side,
        # a constraint point) or beyond it (a neighbouring triple's)
        active &= (ok | middle) & (np.abs(v - b) > tol) & (e - a > tol)
        if not active.any():
            break
        k = active.nonzero()[0]
        fv = _abs_ratios(P, x, u, i[k], c[k], v[k])
        fv = np.where(np.isnan(fv), -np.inf, fv)
        better = fv > best_v[k]
        # converged in value, or settled below the limit by more than ten times its last step
        step = np.abs(fv - best_v[k])
        active[k] &= (step > 1e-13) & (np.maximum(fv, best_v[k]) + 10 * step > 1 - EXCHANGE_RTOL)
        best_v[k[better]], best_s[k[better]] = fv[better], v[k][better]
        # the new triple: the best of the four points with its neighbours
        s4 = np.concatenate([s3[k], v[k, None]], axis=1)
        v4 = np.concatenate([v3[k], fv[:, None]], axis=1)
        o = np.argsort(s4, axis=1)
        rk = r[:k.size, None]  # take_along_axis by hand: the same entries, without its index building
        s4, v4 = s4[rk, o], v4[rk, o]
        pick = np.minimum(np.maximum(np.argmax(v4, axis=1), 1), 2)[:, None] + _TRIPLE
        s3[k], v3[k] = s4[rk, pick], v4[rk, pick]
    return best_v, best_s


def _rising_velocities(P, G, x, u, ii, cc, gs):
    """The velocity ratios near their limit (``gs`` ``(K, S)``: component ``cc`` of group interval ``ii``) that rise
    into a sample spacing and fall out of it, read from their slopes at the samples (``d(q' s')/ds = q'' s' +
    q' u / s'``, exact: the path's ``q''``): ``(interval, component, s3, |ratio| at s3)`` for :func:`_climb`, the
    triple the spacing's ends and the point where the slope's chord crosses 0, or None where there is none.

    A peak near a sample whose triple the parabola reads as monotone: an arc of a blend that starts at a grid point
    and turns a joint's rate past its value there within a few percent of the spacing (``|q'|`` rising from
    0.961 to 0.991 where ``s'`` falls; at 5 samples per interval the parabola through the first triple was concave
    with its vertex three spacings before it, and the velocity 2.8e-4 over its limit went unseen, fuzz seed 13).
    Spacings with a knot inside are left out (their pieces are climbed: :func:`_knot_pieces`)."""
    n = P.vmax.size
    vel = cc < n
    if not vel.any():
        return None
    i, c, g = G.idx[ii[vel]], cc[vel], gs[vel]
    S = g.shape[1]
    f = fractions(S)[None, :]
    xs = np.maximum(x[i, None] + 2 * (u[i] * P.delta[i])[:, None] * f, 0.0)
    rows = ii[vel]
    dq, ddq = G.dq[rows, :, c], G.ddq[rows, :, c]  # (K, S) of the component's joint
    with np.errstate(invalid="ignore", divide="ignore"):
        sx = np.sqrt(xs)
        slope = np.sign(g) * (ddq * sx + dq * u[i, None] / sx)  # d|ratio|/ds up to the positive 1 / vmax
    slope = np.where(xs > 0, slope, 0.0)
    turn = (slope[:, :-1] > 0) & (slope[:, 1:] < 0)  # (K, S - 1) spacings it rises into and falls out of
    if P.kinks[0].size:  # not across a knot, nor beside one on a sample (its slope there is one side's)
        blocked = np.zeros((P.delta.size, S - 1), dtype=bool)
        pos = P.kinks[1] * (S - 1)  # the knots in spacings
        for col in (np.floor(pos), np.ceil(pos) - 1):
            blocked[P.kinks[0], np.clip(col.astype(int), 0, S - 2)] = True
        turn &= ~blocked[i]
    # the tangents at both ends meet above any concave rise and fall between them: only where they meet above the
    # limit can the ratio exceed it there (the parabolas' own candidates are mostly such spacings' neighbours)
    h = (P.delta[i] / (S - 1) / P.vmax[c])[:, None]  # a slope (of |q' s'|) to the ratio's, per spacing
    p0, p1 = np.abs(g[:, :-1]), np.abs(g[:, 1:])
    with np.errstate(invalid="ignore", divide="ignore"):
        m0, m1 = slope[:, :-1] * h, slope[:, 1:] * h
        t = (p1 - p0 - m1) / (m0 - m1)
    turn &= p0 + m0 * np.clip(t, 0.0, 1.0) > 1 - EXCHANGE_RTOL
    kq, kk = np.nonzero(turn)
    if not kq.size:
        return None
    at = i[kq]
    h = P.delta[at] / (S - 1)
    a, b = slope[kq, kk], slope[kq, kk + 1]
    s_lo = P.grid[at] + f[0, kk] * P.delta[at]
    s_hi = P.grid[at] + f[0, kk + 1] * P.delta[at]
    mid = s_lo + h * a / (a - b)  # where the slope's chord crosses 0: inside the spacing
    mid = np.clip(mid, s_lo + 0.01 * h, s_hi - 0.01 * h)
    v_mid = _abs_ratios(P, x, u, at, c[kq], mid)
    v_mid = np.where(np.isnan(v_mid), -np.inf, v_mid)
    s3 = np.stack([s_lo, mid, s_hi], axis=1)
    v3 = np.stack([np.abs(g[kq, kk]), v_mid, np.abs(g[kq, kk + 1])], axis=1)
    return at, c[kq], s3, v3


def find_peaks(P, x, u):
    """The true peaks of the limit ratios between the constraint points: ``(peak, pk)``.

    ``peak`` is the largest ratio of any joint's velocity or acceleration (torque, tool speed) to its limit
    anywhere on the motion; ``pk`` ``(K, M)`` the largest ratio per interval of each of the problem's limit
    kinds (:meth:`armtraj.timing.problem.Problem.kinds`: velocity, acceleration, then torque and tool).
    The ratios are computed at every interval's ``2**level + 1`` samples and their peaks between
    samples estimated by the parabolas through neighbouring triples (not across a knot of the path:
    the ratios may jump there). Should an estimate exceed ``1 - EXCHANGE_RTOL``, that is the answer
    (the limits will be tightened and the problem solved again); otherwise each triple whose parabola
    may peak above it (``PARABOLA_TRUST``) is climbed to its true peak (:func:`_climb`, the path
    evaluated there), and so is every piece between a knot and the second sample beside it, and every sample
    spacing a velocity ratio's slope says it peaks in above the limit (:func:`_rising_velocities`).
    """
    (G,) = P.groups
    m, S, n = G.dq.shape
    g = _ratios(G, P, x, u)
    C = g.shape[2]
    kind = P.kind_of()
    ag = np.abs(g)
    top = ag.max(axis=1)  # (m, C) at the samples
    pk = np.zeros((len(P.kinds()), P.delta.size))
    for k in range(pk.shape[0]):
        pk[k, G.idx] = top[:, kind == k].max(axis=1)
    peak = float(np.nanmax(top))
    # only the ratios near their limit at some sample can peak above it between samples
    ii, cc = np.nonzero(top > 1 - NEAR_RTOL)
    gs = g[ii, :, cc]  # (K, S)
    # the parabola through every triple of neighbouring samples, of |g| with the middle sample's sign; a
    # candidate where it is concave with its vertex within the middle sample's half spacings (the whole
    # first and last spacing for the end triples: every point of the interval belongs to one triple)
    sig = np.sign(gs[:, 1:-1])
    hl, hm, hr = sig * gs[:, :-2], np.abs(gs[:, 1:-1]), sig * gs[:, 2:]
    c2 = hl - 2 * hm + hr
    bb = 0.5 * (hr - hl)
    conc = c2 < 0
    c2s = np.where(conc, c2, -1.0)
    t = np.where(conc, -bb / c2s, 0.0)  # vertex, in spacings from the middle
    pred = np.where(conc, hm - bb * bb / (2 * c2s), hm)
    lo_t = np.full(S - 2, -0.5)
    hi_t = np.full(S - 2, 0.5)
    lo_t[0], hi_t[-1] = -1.0, 1.0
    inside = (conc & (t >= lo_t) & (t <= hi_t)) | ((hm >= hl) & (hm >= hr))
    est = np.where(inside & (hm > 0), pred, 0.0)  # (K, S - 2): the parabolas' peaks
    # the parabola's error, of the order of the change of the second difference to the neighbouring triples
    dc = np.zeros_like(c2)
    if S > 3:
        d3 = np.abs(np.diff(c2, axis=1))
        dc[:, :-1] = d3
        dc[:, 1:] = np.maximum(dc[:, 1:], d3)
    cand = inside & (hm > 0) & (pred + PARABOLA_TRUST * dc > 1 - EXCHANGE_RTOL)
    if P.kinks[0].size:
        rows, cols = straddling(P, G.idx, S)
        straddle = np.zeros((m, S - 2), dtype=bool)
        straddle[rows, cols] = True
        st = straddle[ii]
        cand &= ~st
        est[st] = 0.0
    e = est.max(axis=1)
    np.maximum.at(pk, (kind[cc], G.idx[ii]), e)
    top_est = float(pk.max())
    if top_est > 1 - EXCHANGE_RTOL:  # the parabolas already exceed: no need to climb
        return max(peak, top_est), pk
    kq, kk = np.nonzero(cand)
    idx = G.idx[ii[kq]]
    f = fractions(S)
    s_of = lambda i_, frac: P.grid[i_] + frac * P.delta[i_]  # noqa: E731
    s3 = np.stack([s_of(idx, f[kk]), s_of(idx, f[kk + 1]), s_of(idx, f[kk + 2])], axis=1)
    v3 = np.stack([hl[kq, kk], hm[kq, kk], hr[kq, kk]], axis=1)
    ci = [idx]
    cc_all = [cc[kq]]
    s3_all, v3_all = [s3], [v3]
    ki = P.kinks[0]
    if ki.size:  # the pieces beside every knot, for every component
        sk, vk = _knot_pieces(P, x, u, S)
        kic, ccc = np.repeat(ki, C), np.tile(np.arange(C), ki.size)
        sk = np.repeat(sk, C, axis=0)
        peak = max(peak, float(np.nanmax(vk)))
        keep = np.nanmax(vk, axis=1) > 1 - 1e-3
        ci.append(kic[keep])
        cc_all.append(ccc[keep])
        s3_all.append(sk[keep])
        v3_all.append(vk[keep])
    rise = _rising_velocities(P, G, x, u, ii, cc, gs)  # peaks the parabolas miss: |q' s'| rising into a spacing
    if rise is not None:
        ci.append(rise[0])
        cc_all.append(rise[1])
        s3_all.append(rise[2])
        v3_all.append(rise[3])
    ci, cc_all = np.concatenate(ci), np.concatenate(cc_all)
    peak = max(peak, top_est)
    if ci.size:
        best_v, _ = _climb(P, x, u, ci, cc_all, np.concatenate(s3_all), np.concatenate(v3_all))
        peak = max(peak, float(best_v.max()))
        np.maximum.at(pk, (kind[cc_all], ci), best_v)
    return peak, pk
