"""The backward and forward passes of TOPP-RA (Pham & Pham 2018, Sec. IV) in closed form.

Backward: the controllable sets ``K_i = [lo_i, hi_i]`` from the end speed
(:func:`backward_pass`). Forward: the greedy largest ``u_i`` keeping ``x_{i+1}`` in
``K_{i+1}``, with a two-interval look-ahead where greedy is not optimal
(:func:`forward_pass`, :func:`_lookahead`).
"""

from __future__ import annotations

import math

import numpy as np

from .._roots import illinois
from .rows import IntervalRows, blocks, whole


#: The forward pass looks ahead where a smaller path speed could allow a next one larger by this ratio.
LOOKAHEAD_RTOL = 2e-3


#: Root-finding steps at most of the forward pass's two-interval look-ahead.
LOOKAHEAD_STEPS = 8


#: Where the greedy forward pass leaves an inner grid point at below ``STOP_RTOL`` of the largest
#: controllable ``x`` there (rows whose bound on the next speed falls with the speed: the greedy largest
#: speed can leave only zero next; a stop costs ``~ Delta / sqrt(x)``, infinite at two neighbouring
#: points), the controllable set there is cut to its upper ``1 - STOP_FLOOR`` part and the passes repeated
#: (``MAX_STOPS`` times at most).
STOP_RTOL = 1e-6


STOP_FLOOR = 0.5


MAX_STOPS = 8


#: Relative slack for round-off when testing membership of the controllable sets.
SET_RTOL = 1e-9


def _prune(slope, icpt, z0, z1, ceiling):
    """Which lines ``icpt + slope z`` (rows ``(M, R)``) can be the smallest one below ``ceiling`` on ``[z0, z1]``.

    A line is dropped where it lies at or above ``ceiling`` at both ends, or at
    or above the lower envelope of the two lines smallest at ``z0`` and at
    ``z1`` (checked at both ends and at their crossing: the difference is
    convex piecewise linear). Only lines that cannot bind are dropped. A block of intervals at a time
    (:func:`armtraj.timing.rows.blocks`: small temporaries).
    """
    M = slope.shape[0]
    if whole(slope.size):
        return _prune_block(slope, icpt, z0, z1, ceiling)
    out = np.empty(slope.shape, dtype=bool)
    for sl in blocks(M, slope.shape[1]):
        out[sl] = _prune_block(slope[sl], icpt[sl], z0[sl], z1[sl], ceiling[sl])
    return out


def _prune_block(slope, icpt, z0, z1, ceiling):
    """:func:`_prune` on one block of intervals."""
    M = slope.shape[0]
    r = np.arange(M)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        v0, v1 = icpt + slope * z0[:, None], icpt + slope * z1[:, None]
        j0, j1 = np.argmin(v0, axis=1), np.argmin(v1, axis=1)
        s0, s1, c0, c1 = slope[r, j0], slope[r, j1], icpt[r, j0], icpt[r, j1]
        ds = s0 - s1
        zk = np.where(ds != 0, (c1 - c0) / np.where(ds != 0, ds, 1.0), z0)
        zk = np.minimum(np.maximum(np.where(np.isnan(zk), z0, zk), z0), z1)
        env_k = np.minimum(c0 + s0 * zk, c1 + s1 * zk)
        # every line is at or above the two smallest at the ends (v0 >= v0[j0], v1 >= v1[j1]: no test needed; a NaN
        # there makes env_k NaN, so nothing is dominated); the difference to their envelope is convex: at or
        # above it at its kink zk means at or above it on the whole range
        dominated = (icpt + slope * zk[:, None]) >= env_k[:, None]
    dominated[r, j0] = False
    dominated[r, j1] = False
    above = (v0 >= ceiling[:, None]) & (v1 >= ceiling[:, None])
    return ~(dominated | above | np.isnan(v0) | np.isnan(v1))


def _dominated(slope, icpt, z1, negated=False):
    """Which lines ``icpt + slope z`` (rows ``(M, R)``) never lie strictly below the lower envelope of the two lines
    smallest at ``z = 0`` and at ``z = z1`` ``(M,)`` on ``[0, z1]``: at or above it at both ends and at their
    crossing (the difference is convex piecewise linear). Those can never be the smallest line there.

    ``negated``: the lines are ``icpt - slope z`` (the same numbers as with ``-slope``: negation is exact), without
    an array ``-slope`` of their size."""
    M = slope.shape[0]
    r = np.arange(M)
    along = np.subtract if negated else np.add
    with np.errstate(invalid="ignore", over="ignore"):
        v1 = along(icpt, slope * z1[:, None])
        j0, j1 = np.argmin(icpt, axis=1), np.argmin(v1, axis=1)
        s0, s1, c0, c1 = slope[r, j0], slope[r, j1], icpt[r, j0], icpt[r, j1]
        if negated:
            s0, s1 = -s0, -s1
        ds = s0 - s1
        zk = np.where(ds != 0, (c1 - c0) / np.where(ds != 0, ds, 1.0), 0.0)
        zk = np.minimum(np.maximum(np.where(np.isnan(zk), 0.0, zk), 0.0), z1)
        env = np.minimum(c0 + s0 * zk, c1 + s1 * zk)
        out = along(icpt, slope * zk[:, None]) >= env[:, None]
    out[r, j0] = False
    out[r, j1] = False
    return out


#: :func:`binding_rows` puts the intervals into groups by how many of their rows can bind: at most this many, ...
BINDING_WIDTHS = (4, 16)


#: ... where the rows have more entries than this (fewer: the passes read them all, which costs less than pruning
#: them at 100 grid points: 8.1 ms a torque-limited UR5 solve against 8.7).
BINDING_MIN = 32768


def binding_rows(R):
    """The interval rows ``R`` (:class:`armtraj.timing.rows.IntervalRows`) with only the acceleration (and torque) rows
    that can bind for some ``x`` in ``[0, cap]``: a list of groups of intervals (the passes read any), by how many
    rows remain (``BINDING_WIDTHS``, then the rest), each packed to the left and padded to the same count per
    interval (padding: ``alpha = alpha_lo = inf``, ``beta = 0``, which never binds); the speed rows as they are.

    Every ``x_i`` the passes consider lies in ``[0, cap_i]`` (the controllable sets do), and there a row whose
    upper bound ``alpha - beta x`` never lies below the smallest of the others' and whose lower bound
    ``-alpha_lo - beta x`` never above the largest (:func:`_dominated`) changes neither pass: the passes read the
    rows only through those envelopes. Typically 2 of the Panda's 70 rows an interval remain (140 with torque limits:
    2 to 12); intervals whose ``cap`` is not finite keep all of theirs (the backward pass refuses them). Rows of
    at most ``BINDING_MIN`` entries in all are returned as they are (one group)."""
    if R.alpha.size <= BINDING_MIN:  # few rows: the passes' vectorised work is cheaper than the pruning
        return [R]
    beta, alpha, lo = R.beta, R.alpha, R.alpha_lo
    width = alpha.shape[1]
    keep = np.empty(alpha.shape, dtype=bool)
    for sl in blocks(alpha.shape[0], width):  # small temporaries
        cap = R.cap[sl]
        unbounded = ~np.isfinite(cap)
        cap = np.where(unbounded, 0.0, cap)
        k = ~_dominated(beta[sl], alpha[sl], cap, negated=True)  # upper bounds alpha - beta x: the smallest binds
        k |= ~_dominated(beta[sl], lo[sl], cap)  # lower bounds -(alpha_lo + beta x): the largest binds
        k |= unbounded[:, None]
        keep[sl] = k
    count = keep.sum(axis=1)
    out, done = [], np.zeros(count.size, dtype=bool)
    for W in (*BINDING_WIDTHS, width):
        sel = np.flatnonzero(~done & (count <= W))
        if not sel.size:
            continue
        done[sel] = True
        W = max(int(count[sel].max()), 1)
        if W > width // 2:  # little to gain: these intervals' rows as they are
            out.append(_subset(R, sel, alpha[sel], beta[sel], None if lo is alpha else lo[sel]))
            continue
        rows, cols = np.nonzero(keep[sel])
        rank = np.cumsum(keep[sel], axis=1)[rows, cols] - 1
        a2, b2 = np.full((sel.size, W), np.inf), np.zeros((sel.size, W))
        a2[rows, rank], b2[rows, rank] = alpha[sel[rows], cols], beta[sel[rows], cols]
        l2 = None
        if lo is not alpha:
            l2 = np.full((sel.size, W), np.inf)
            l2[rows, rank] = lo[sel[rows], cols]
        out.append(_subset(R, sel, a2, b2, l2))
    return out


def _subset(R, sel, alpha, beta, alpha_lo):
    """The intervals ``sel`` (positions in ``R.idx``) of ``R`` with the rows ``(alpha, beta, alpha_lo)`` (None: no
    offsets, ``alpha_lo`` is ``alpha``): what the passes read (not ``xcap``, ``tau``, ``dqv``, ``fw``: None)."""
    if sel.size == R.idx.size and alpha is R.alpha:
        return R
    return IntervalRows(R.idx[sel], alpha, beta, R.fv[sel], R.xvv[sel], R.cap[sel], alpha_lo)


def _packed(M, parts):
    """Lines of every interval as flat lists in interval order, and where each interval's lines start ``(M + 1,)``.

    ``parts``: per group ``(idx (m,), keep (m, R), slope (m, R), icpt (m, R))``.
    """
    ids, sl, ic = [], [], []
    for idx, keep, a, b in parts:
        rows, cols = np.nonzero(keep)
        ids.append(idx[rows])
        sl.append(a[rows, cols])
        ic.append(b[rows, cols])
    ids, sl, ic = np.concatenate(ids), np.concatenate(sl), np.concatenate(ic)
    if len(parts) > 1:
        order = np.argsort(ids, kind="stable")
        ids, sl, ic = ids[order], sl[order], ic[order]
    return np.searchsorted(ids, np.arange(M + 1)).tolist(), sl.tolist(), ic.tolist()


def _infeasible(msg, i, grid):
    return ValueError(f"{msg} at grid index {i} (s = {grid[i]:.6g})")


def _backward_lines(R, P, full=True):
    """``x <= hi' P + Q`` (``cc > 0``, the lower rows) and ``x <= Q2 - lo' P2`` (``cc < 0`` and velocity rows) of one
    group, and ``Qu``, the upper rows' ``Q`` for ``x >= lo' P - Qu`` (``cc > 0``): ``Q`` itself where no row has an
    offset (``alpha_lo`` is ``alpha``). ``full=False`` (``lo' = 0`` everywhere): ``(P, Q, None, Q2min, None)``, only
    the smallest ``Q2`` of each interval ``(m,)``."""
    d = P.delta[R.idx][:, None]
    same = R.alpha_lo is R.alpha
    m, Ra = R.beta.shape
    if whole(R.beta.size):
        return _backward_block(d, R.beta, R.alpha, R.alpha_lo, same, R.fv, R.xvv, full)
    Rv = R.fv.shape[1]
    Pp, Qp = np.empty((m, Ra)), np.empty((m, Ra))
    P2, Q2 = (np.empty((m, Ra + Rv)), np.empty((m, Ra + Rv))) if full else (None, np.empty(m))
    Qu = Qp if same or not full else np.empty((m, Ra))
    for sl in blocks(m, Ra):  # small temporaries
        a, b, c, e, w = _backward_block(d[sl], R.beta[sl], R.alpha[sl], R.alpha_lo[sl], same, R.fv[sl], R.xvv[sl],
                                        full)
        Pp[sl], Qp[sl], Q2[sl] = a, b, e
        if full:
            P2[sl] = c
        if Qu is not Qp:
            Qu[sl] = w
    return Pp, Qp, P2, Q2, (Qu if full else None)


def _backward_block(d, beta, alpha, alpha_lo, same, fv, xvv, full=True):
    """:func:`_backward_lines` of one block of intervals (``same``: no offsets, ``Qu`` is ``Qp``)."""
    cc = 1 - 2 * d * beta
    pos, neg = cc > 0, cc < 0
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        Pp = np.where(pos, 1 / np.where(pos, cc, 1.0), 0.0)
        Qp = np.where(pos, 2 * d * alpha_lo * Pp, np.inf)  # alpha > 0, P > 0: never -inf
        Qu = Qp if same or not full else np.where(pos, 2 * d * alpha * Pp, np.inf)
        P2 = np.where(neg, 1 / np.where(neg, -cc, 1.0), 0.0)
        Q2 = np.where(neg, 2 * d * alpha * P2, np.inf)
    Qp[np.isnan(Qp)] = np.inf
    if Qu is not Qp:
        Qu[np.isnan(Qu)] = np.inf
    Q2[np.isnan(Q2)] = np.inf
    if not full:  # the smallest of the rows' and the velocity rows' Q2
        q2 = np.minimum(Q2.min(axis=1, initial=np.inf), (xvv / (1 - fv)).min(axis=1, initial=np.inf))
        return Pp, Qp, None, q2, None
    P2 = np.concatenate([P2, fv / (1 - fv)], axis=1)
    Q2 = np.concatenate([Q2, xvv / (1 - fv)], axis=1)
    return Pp, Qp, P2, Q2, Qu


def backward_pass(rows, P, xf, floors=None):
    """Controllable sets ``K_i = [lo_i, hi_i]`` (Pham & Pham Sec. IV-A, eq. 12), last to first.

    ``K_i`` holds the ``x_i`` in the feasible set ``[0, cap_i]`` from which some
    admissible ``u`` reaches ``K_{i+1} = [lo', hi']``. Eliminating ``u`` (Fourier-Motzkin)
    leaves, with ``cc = 1 - 2 Delta beta`` per acceleration row:
    ``x + 2 Delta L(x) <= hi'`` -> ``x <= hi' P + Q`` (rows with ``cc > 0``);
    ``x + 2 Delta U(x) >= lo'`` -> ``x >= lo' P - Q`` (``cc > 0``) and
    ``x <= Q2 - lo' P2`` (``cc < 0``); a velocity row at ``f`` with
    ``x_{i+1} >= lo'``: ``x <= (xv_f - f lo') / (1 - f)``.
    """
    grid = P.grid
    N, M = grid.size, grid.size - 1
    fast = xf == 0.0 and not floors  # lo' = 0 all the way: only P, Q and the smallest Q2 per interval are read
    lines = [_backward_lines(R, P, full=not fast) for R in rows]
    cap, capz = np.empty(M), np.empty(M)
    for R, (_, _, _, Q2, _) in zip(rows, lines):
        cap[R.idx] = R.cap
        # with lo' = 0 the bounds Q2 - lo' P2 are fixed
        capz[R.idx] = np.minimum(R.cap, Q2 if fast else Q2.min(axis=1))
    if not np.all(np.isfinite(capz)):
        i = int(np.flatnonzero(~np.isfinite(capz))[0])
        raise _infeasible("the path does not move (q' = q'' = 0 in every joint), so its path speed is unbounded,",
                          i, grid)
    xend = float(P.xv[-1]) if P.xw is None else min(float(P.xv[-1]), float(P.xw[-1]))  # and the tool's speed limits
    if xf > xend * (1 + SET_RTOL):
        raise _infeasible(
            f"sdf = {math.sqrt(xf):.6g} exceeds the largest path speed the velocity limits allow at the end, "
            f"{math.sqrt(xend):.6g},", N - 1, grid)
    lo = [0.0] * N
    hi = [0.0] * N
    lo[-1] = hi[-1] = xf
    h, l = xf, xf
    if fast:  # lo' = 0 all the way: only the rows x <= hi' P + Q that can bind for hi' in [0, capz_{i+1}]
        H = np.append(capz[1:], xf)
        parts = [(R.idx, _prune(Pp, Qp, np.zeros(R.idx.size), H[R.idx], capz[R.idx]), Pp, Qp)
                 for R, (Pp, Qp, _, _, _) in zip(rows, lines)]
        st, P_l, Q_l = _packed(M, parts)
        capz_l = capz.tolist()
        for i in range(N - 2, -1, -1):
            hb = capz_l[i]
            for r in range(st[i], st[i + 1]):
                v = h * P_l[r] + Q_l[r]
                if v < hb:
                    hb = v
            hi[i] = h = hb
    else:  # lo' > 0: every row
        full = [None] * M
        for R, (Pp, Qp, P2, Q2, Qu) in zip(rows, lines):
            for k, a, b, c, e, w in zip(R.idx.tolist(), Pp.tolist(), Qp.tolist(), P2.tolist(), Q2.tolist(),
                                        Qu.tolist()):
                full[k] = (list(zip(a, b, w)), list(zip(c, e)))
        cap_l = cap.tolist()
        for i in range(N - 2, -1, -1):
            hb, lb = cap_l[i], 0.0
            for p, q, w in full[i][0]:
                v = h * p + q
                if v < hb:
                    hb = v
                v = l * p - w
                if v > lb:
                    lb = v
            for p, q in full[i][1]:
                v = q - l * p
                if v < hb:
                    hb = v
            if not hb >= lb * (1 - SET_RTOL) or hb < 0:
                raise _infeasible(
                    "the controllable set is empty: no path speed there can be brought to sdf = "
                    f"{math.sqrt(xf):.6g} within the limits", i, grid)
            lb = min(lb, hb)
            if floors and i in floors:  # a grid point where the path speed must not fall to zero
                lb = max(lb, floors[i] * hb)
            lo[i], hi[i] = lb, hb
            h, l = hb, lb
    return np.array(lo), np.array(hi), cap


def forward_pass(rows, lo, hi, P, x0):
    """The forward pass (Pham & Pham Sec. IV-B, eq. 14): the largest ``u_i`` keeping ``x_{i+1}`` in ``K_{i+1}``.

    ``x_{i+1} = min(hi_{i+1}, min_k (x_i + 2 Delta (alpha_k - beta_k x_i)))`` over the upper rows
    (acceleration, and velocity at inner points: ``x_{i+1} <= (xv_f - (1 - f) x_i) / f``).

    One change to the greedy choice, where it is not optimal: when the row that binds ``x_{i+2}`` in
    the next interval *decreases* with ``x_{i+1}`` (an inner velocity row, or an acceleration row with
    ``1 - 2 Delta beta < 0``), the largest ``x_{i+1}`` forces a smaller ``x_{i+2}`` (a zig-zag under a
    convex velocity limit curve, which costs up to 0.5 % on the paper's line at 200 points). Where the
    rows that increase with ``x_{i+1}`` would allow an ``x_{i+2}`` more than ``LOOKAHEAD_RTOL`` larger,
    ``x_{i+1}`` minimises the time of the two intervals,
    ``Delta_i / (sqrt(x_i) + sqrt(x_{i+1})) + Delta_{i+1} / (sqrt(x_{i+1}) + sqrt(x_{i+2}(x_{i+1})))`` with
    ``x_{i+2}`` the greedy choice from it: a convex function of ``x_{i+1}`` (``x_{i+2}`` is concave in
    it), minimised by regula falsi on its derivative over the admissible range. Every choice stays inside the
    controllable sets, so feasibility is kept.
    """
    grid = P.grid
    N, M = grid.size, grid.size - 1
    if not (lo[0] * (1 - SET_RTOL) <= x0 <= hi[0] * (1 + SET_RTOL)):
        raise _infeasible(
            f"sd0 = {math.sqrt(x0):.6g} is not controllable: from it the path speed cannot be brought to sdf within "
            f"the limits; the start speeds that can lie in [{math.sqrt(lo[0]):.6g}, {math.sqrt(hi[0]):.6g}]", 0, grid)
    parts, gid, pos = [], np.empty(M, dtype=int), np.empty(M, dtype=int)
    for g, R in enumerate(rows):
        gid[R.idx], pos[R.idx] = g, np.arange(R.idx.size)
    gid_l, pos_l = gid.tolist(), pos.tolist()
    lower = []  # per group, the lower rows x_{i+1} >= slope x_i - icpt_lo (the look-ahead's smallest x_{i+1})
    for R in rows:
        d = P.delta[R.idx][:, None]
        m, W = R.idx.size, R.beta.shape[1] + R.fv.shape[1]
        slope, icpt = np.empty((m, W)), np.empty((m, W))
        for sl in blocks(m, W):  # small temporaries
            with np.errstate(invalid="ignore", over="ignore"):
                slope[sl] = np.concatenate([1 - 2 * d[sl] * R.beta[sl], 1 - 1 / R.fv[sl]], axis=1)
                ic = np.concatenate([2 * d[sl] * R.alpha[sl], R.xvv[sl] / R.fv[sl]], axis=1)
            icpt[sl] = np.where(np.isnan(ic), np.inf, ic)
        parts.append((R.idx, _prune(slope, icpt, lo[R.idx], hi[R.idx], hi[R.idx + 1]), slope, icpt))
        lower.append(_LowerRows(R, slope, d))
    st, S_l, I_l = _packed(M, parts)
    lo_l, hi_l, delta_l = lo.tolist(), hi.tolist(), P.delta.tolist()

    def lines(i):  # interval i's upper rows x_{i+1} <= icpt + slope x_i, as (icpt, slope) pairs
        a, b = st[i], st[i + 1]
        return list(zip(I_l[a:b], S_l[a:b]))

    x = [0.0] * N
    xi = x[0] = min(max(x0, lo_l[0]), hi_l[0])
    y = _reach(lines(0), hi_l[1], lo_l[1], xi)[0]
    with np.errstate(invalid="ignore", over="ignore"):  # once for every _lookahead (a few us each time)
        y = _forward_loop(N, x, xi, y, (st, S_l, I_l, lines), (lo_l, hi_l, delta_l), (lower, gid_l, pos_l))
    x[N - 1] = y
    return np.array(x)


def _forward_loop(N, x, xi, y, packed, sets, owners):
    """:func:`forward_pass`'s greedy steps and look-aheads from ``x_0 = xi``, ``x_1 = y``: fills ``x[1 : N - 1]``
    and returns ``x_{N-1}``."""
    st, S_l, I_l, lines = packed
    lo_l, hi_l, delta_l = sets
    lower, gid_l, pos_l = owners
    for i in range(N - 2):
        # the greedy x_{i+2} from y, and the bound of the rows that do not decrease with y
        z = up = hi_l[i + 2]
        for r in range(st[i + 1], st[i + 2]):
            v = I_l[r] + S_l[r] * y
            if v < z:
                z = v
            if v < up and S_l[r] >= 0:
                up = v
        if z < lo_l[i + 2]:
            z = lo_l[i + 2]
        if up > z * (1 + LOOKAHEAD_RTOL):  # a smaller y may allow a larger z: minimise the two intervals' time
            y, z = _lookahead(i, xi, y, z, (lower[gid_l[i]], pos_l[i]), (delta_l[i], delta_l[i + 1]), lo_l,
                              (lines(i + 1), hi_l[i + 2], lo_l[i + 2]))
        x[i + 1] = xi = y
        y = z
    return y


def _lookahead(i, xi, y, z, owner, deltas, lo_l, nxt):
    """``(x_{i+1}, x_{i+2})`` minimising the time of intervals ``i`` and ``i + 1`` (see :func:`forward_pass`).

    ``y, z`` the greedy choices; ``deltas`` the two intervals' lengths (unequal beside a knot of the automatic
    grid: weighted alike, a long interval braking into a short one was slowed to a near stop); ``nxt`` ``(lines, hi_{i+2}, lo_{i+2})``: interval ``i + 1``'s upper rows
    ``x_{i+2} <= icpt + slope x_{i+1}`` as ``(icpt, slope)`` pairs, and its controllable set. The two intervals' time
    ``T(v) = Delta_i / (sqrt(x_i) + sqrt(v)) + Delta_{i+1} / (sqrt(v) + sqrt(z(v)))`` (twice it) is convex in ``v``
    (``z(v)``, the greedy ``x_{i+2}`` from ``v``, is concave): regula falsi on its derivative
    (increasing), taken with the line that binds ``z`` at ``v``, over the ``v`` that interval ``i``'s
    rows allow.
    """
    sqrt = math.sqrt
    sx = sqrt(xi)
    lines, hi2, lo2 = nxt
    delta, d1 = deltas
    w1 = d1 / delta

    def slope(v):  # dT/dv
        w, wa = hi2, 0.0  # the greedy x_{i+2} from v and the slope of the row that binds it (_reach, inlined)
        for c, m in lines:
            t = c + m * v
            if t < w:
                w, wa = t, m
        if w < lo2:
            w, wa = lo2, 0.0
        sv = sqrt(v)
        if sv == 0:
            return -math.inf
        if w <= 0:  # a stop at i + 2: a row falling with v left it (a smaller v moves it off zero), else one rising
            return math.inf if wa < 0 else -math.inf
        sw = sqrt(w)
        return -0.5 / (sv * (sx + sv) ** 2) - w1 * (0.5 / sv + 0.5 * wa / sw) / (sv + sw) ** 2

    fb = slope(y)
    if fb <= 0:  # the time still falls at the greedy choice: it is the best (no need for the lower bound)
        return y, z
    L, k = owner
    low = L.smallest(k, xi, lo_l[i + 1])  # the smallest x_{i+1} interval i's lower rows allow from x_i
    if not low < y:
        return y, z
    a, b = low, y
    fa = slope(a)
    if fa >= 0:
        return a, _reach(lines, hi2, lo2, a)[0]
    a, b, _ = illinois(slope, a, b, fa, fb, 1e-6, LOOKAHEAD_STEPS)  # bisection where T' = -inf
    best = 0.5 * (a + b)
    return best, _reach(lines, hi2, lo2, best)[0]


class _LowerRows:
    """A group's lower rows for :func:`_lookahead`: ``x_{i+1} >= (1 - 2 Delta beta) x_i - 2 Delta alpha_lo``, row by
    row, with ``1 - 2 Delta beta`` the upper rows' slopes :func:`forward_pass` computed (the same numbers) and
    ``2 Delta alpha_lo`` computed for the rows of an interval the first time one is asked for."""

    def __init__(self, R, slope, d):
        self.R, self.slope, self.d, self.icpt = R, slope, d, {}

    def smallest(self, k, xi, low):
        """The largest ``x_{i+1}`` bound of interval ``k``'s lower rows from ``x_i = xi`` above ``low`` (NaN never),
        else ``low``."""
        R = self.R
        icpt = self.icpt.get(k)
        if icpt is None:
            icpt = self.icpt[k] = 2 * self.d[k, 0] * R.alpha_lo[k]
        v = self.slope[k, :R.beta.shape[1]] * xi - icpt  # (under forward_pass's errstate)
        if not v.size:
            return low
        top = float(np.fmax.reduce(v))  # the largest that is not NaN (NaN: none is)
        return top if top > low else low


def _reach(lines, hi, lo, x):
    """The greedy next ``x`` from ``x`` under the upper rows ``lines`` ``[(icpt, slope), ...]``, within the
    controllable set ``[lo, hi]``, and the slope of the row that binds it (0 where a bound of the set binds)."""
    w, sl = hi, 0.0
    for c, m in lines:
        t = c + m * x
        if t < w:
            w, sl = t, m
    return (w, sl) if w >= lo else (lo, 0.0)
