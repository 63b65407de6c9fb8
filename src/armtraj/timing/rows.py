"""The constraint rows of one grid interval and their caps: ``|a u + b x| <= c`` in ``(u, x)``.

With ``x = s'^2`` and ``u = s''``, a joint's acceleration ``q' u + q'' x`` and
velocity ``|q'| sqrt(x)`` are linear constraints (Pham & Pham 2018, eq. 1);
:func:`abs_rows` writes them as bounds on ``u`` and :func:`pair_caps` projects
them onto ``x`` (the largest ``x`` some ``u`` satisfies). A joint torque row
``|a u + b x + c| <= e`` has an offset (the gravity load ``c``): :func:`offset_rows`
writes it with different bounds above and below, ``-alpha_lo - beta x <= u <= alpha - beta x``. Also the public
phase-plane helpers :func:`velocity_limit_curve` and :func:`limit_ratios`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..trajectory import TIME_TOL
from .inputs import limit_vector
from .path_geometry import check_path, path_derivatives


#: The limits are used internally as ``(1 - SAFETY) * limit``, so round-off never exceeds them.
SAFETY = 1e-10


#: The row functions below work on blocks of intervals of at most this many entries (``(intervals, rows)``
#: arrays: 96 kB, below the C allocator's 128 kB for memory mapped apart): a temporary array of a few hundred kB
#: or more costs a fresh allocation of memory pages each time (the allocator returns large freed blocks to the
#: system), which on this machine made ``a - b * x`` on 140,000 entries 20 times slower than on 8,000 entries
#: 18 times (1.6 ms against 80 us).
BLOCK = 12288


#: ... and rows of at most this many times ``BLOCK`` entries in all are one block (125 kB, still below the 128 kB):
#: the torque-limited Panda's rows at 100 grid points (99 intervals of 140 rows, 13,860 entries) are then one block,
#: not two (each block costs every numpy call of the row functions again: two made that solve 5 to 9 % slower),
#: while the blocks of larger problems stay as large as before (1000 grid points: those were not faster with
#: blocks of 125 kB).
WHOLE_SHARE = 1.3


def whole(size):
    """Whether rows of ``size`` entries in all are computed as one block (at most ``WHOLE_SHARE * BLOCK``)."""
    return size <= WHOLE_SHARE * BLOCK


def blocks(m, width):
    """Slices of ``m`` intervals, each block of at most ``BLOCK`` entries at ``width`` per interval (at least one), or
    one block of all where that is :func:`whole`."""
    if m and whole(m * width):
        return [slice(0, m)]
    step = max(1, BLOCK // max(int(width), 1))
    return [slice(s, s + step) for s in range(0, m, step)]


def _blocked(fn, m, width, args, outs):
    """``fn(*args)`` on blocks of intervals into new arrays of the shapes ``outs`` (each ``(m, ...)``): the arrays
    in ``args`` with ``m`` entries along axis 0 are cut into the blocks, the others (None, scalars, arrays that
    broadcast) pass whole; the results per interval must be independent of the others'."""
    res = [np.empty(shape) for shape in outs]
    for sl in blocks(m, width):
        part = fn(*(a[sl] if isinstance(a, np.ndarray) and a.ndim and a.shape[0] == m else a for a in args))
        for r, v in zip(res, part):
            r[sl] = v
    return res


def pair_caps(alpha, beta, au=None, bu=None, alpha_lo=None, upper=None):
    """Largest ``x`` with ``max_j L_j(x) <= min_k U_k(x)``, ``U = alpha - beta x``, ``L = -alpha_lo - beta x``.

    The projection onto ``x`` of the rows' polytope in ``(u, x)`` (Fourier-Motzkin
    elimination of ``u``: every pair needs ``(beta_k - beta_j) x <= alpha_j + alpha_k``),
    found without forming the pairs: ``g(x) = min_k U_k(x) - max_j L_j(x)`` is concave and
    piecewise linear with ``g(0) >= 0``, so Newton's method started at an upper bound of its
    root (the root of the two extreme-``beta`` rows) descends to the root in a few exact
    steps. Each step goes to the root ``(alpha_k + alpha_j) / (beta_k - beta_j)`` of the pair
    binding at the current ``x``, computed from the pair itself rather than as ``x - g / g'``:
    every pair's root bounds the projection from above, so the steps never pass below it, and a
    row with a huge ``alpha`` (a joint whose ``q'`` is rounding noise) cannot make them cancel
    to a negative or a wrong ``x``; the result is ``>= 0`` (or inf), never NaN. ``alpha, beta``
    ``(M, R)``; rows with ``alpha = inf`` do not bind. ``au, bu`` ``(M, V)``: more upper rows
    ``u <= au - bu x`` without a lower counterpart. ``alpha_lo`` ``(M, R)``: the rows' lower
    bounds where they differ from ``alpha`` (offset rows, :func:`offset_rows`; >= 0). ``upper`` ``(M,)``: a bound
    known beforehand (the caller's ``min`` with it follows): the steps start at or below it, and stop there where
    the projection lies above it (``min(upper, pair_caps(...))`` is the same either way).
    """
    M = alpha.shape[0]
    width = alpha.shape[1] + (0 if au is None else au.shape[1])
    if whole(alpha.size) or M < 2:
        return _pair_caps(alpha, beta, au, bu, alpha_lo, upper)
    return _blocked(_pair_caps_tuple, M, width, (alpha, beta, au, bu, alpha_lo, upper), [(M,)])[0]


def _pair_caps_tuple(*args):
    return (_pair_caps(*args),)


def _pair_caps(alpha, beta, au, bu, alpha_lo, upper):
    """:func:`pair_caps` on one block of intervals."""
    M = alpha.shape[0]
    if M == 0:
        return np.zeros(0)
    r = np.arange(M)
    if au is None or au.shape[1] == 0:
        au, bu = alpha, beta
    else:
        au, bu = np.concatenate([alpha, au], axis=1), np.concatenate([beta, bu], axis=1)
    if alpha_lo is not None:
        alpha = alpha_lo  # below, alpha is the lower rows' bound
    fin_l, fin_u = np.isfinite(alpha), np.isfinite(au)
    ku = np.argmax(np.where(fin_u, bu, -np.inf), axis=1)
    jl = np.argmin(np.where(fin_l, beta, np.inf), axis=1)
    spread = bu[r, ku] - beta[r, jl]
    bounded = spread > 0
    fl, fu = fin_l[r, jl], fin_u[r, ku]
    if not (fl.all() and fu.all()):  # the extreme beta at a row that does not bind: no row binds (or beta overflows)
        bounded &= fin_l.any(axis=1) & fin_u.any(axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        x = np.where(bounded, (au[r, ku] + alpha[r, jl]) / np.where(bounded, spread, 1.0), np.inf)
    if upper is not None:
        x = np.minimum(x, upper)
    # Newton steps, each row on its own (the same arithmetic whichever rows move with it, so the rows still
    # moving are taken apart once they are the fewer): a row stops moving, for good, once the root of its
    # binding pair is not below its x; unbounded rows (x = inf) never move
    go = bounded.nonzero()[0]
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        for _ in range(2 * au.shape[1] + 2):
            if not go.size:
                break
            full = 2 * go.size > M
            al, be, aU, bU, xg = (alpha, beta, au, bu, x) if full else (alpha[go], beta[go], au[go], bu[go], x[go])
            rr = r if full else r[:go.size]
            k = (aU - bU * xg[:, None]).argmin(axis=1)
            j = (al + be * xg[:, None]).argmin(axis=1)  # -L_j(x) smallest
            spread = bU[rr, k] - be[rr, j]
            root = (aU[rr, k] + al[rr, j]) / spread
            ok = (spread > 0) & (root < xg)
            if full:
                ok, root = ok[go], root[go]
            go, root = go[ok], root[ok]
            x[go] = root
    return x


#: A joint is *still* at a point where its rate against its limit is rounding noise beside the others':
#: ``|a_j| / c_j <= STILL_RTOL max_k |a_k| / c_k`` (``a`` the coefficient of ``u`` or a derivative of the path,
#: ``c`` the joint's limit). Relative to the largest joint at the same point and in units of the limits, so
#: unit-invariant: a joint's unit, the path's scale in space and its stretch in ``s`` all cancel. A joint
#: held still by an IK (a tool kept vertical) has ``|q'| ~ 1e-17`` of noise; treating it as still drops a
#: term at most ``STILL_RTOL`` of the largest joint's from its row (far below ``SAFETY``; the check after
#: each solve reads the true rates anyway).
STILL_RTOL = 1e-12


def still(a, c):
    """Which entries of ``a`` ``(..., n)`` (joints on the last axis, limits ``c`` broadcasting) are still
    (``STILL_RTOL``): all of them where every ``a`` is zero."""
    r = np.abs(a) / c
    return r <= STILL_RTOL * r.max(axis=-1, keepdims=True)


def abs_rows(a, b, c, n=None):
    """``|a u + b x| <= c`` as ``(alpha, beta, xcap)``: ``u <= alpha - beta x`` and ``u >= -alpha - beta x``.

    Rows with ``a = 0`` bound ``x`` alone (``x <= c / |b|``); they get
    ``alpha = inf``, ``beta = 0``; so do the rows of joints that are still at their
    point (:func:`still`: ``a`` is rounding noise, and ``alpha = c / |a|``, ``beta = b / a``
    would be noise of ``1e17``). ``n``: joints per point on the last axis (points side by
    side); default, the whole last axis is one point.
    """
    if a.ndim == 2 and not whole(a.size):
        m = a.shape[0]
        return tuple(_blocked(lambda a, b, c: _abs_rows(a, b, c, n), m, a.shape[1], (a, b, c),
                              [a.shape, a.shape, (m,)]))
    return _abs_rows(a, b, c, n)


def _abs_rows(a, b, c, n):
    """:func:`abs_rows` on one block."""
    n = a.shape[-1] if n is None else n
    shape = a.shape[:-1] + (a.shape[-1] // n, n)
    a = np.where(still(a.reshape(shape), c.reshape(shape)).reshape(a.shape), 0.0, a)
    absa = np.abs(a)
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = c / absa  # inf where a = 0 (c > 0)
        beta = b / a
    zero = absa == 0
    xcap = np.full(a.shape[:-1], np.inf)
    if zero.any():
        beta[zero] = 0.0
        only_x = zero & (b != 0)
        if only_x.any():
            with np.errstate(divide="ignore"):
                xcap = np.where(only_x, c / np.abs(b), np.inf).min(axis=-1)
    return alpha, beta, xcap


def offset_rows(a, b, c, e):
    """``|a u + b x + c| <= e`` (``|c| <= e``) as ``(alpha, alpha_lo, beta, xcap)``: ``-alpha_lo - beta x <= u <=
    alpha - beta x``, both bounds >= 0.

    The offset ``c`` (a gravity load) makes the row one-sided about zero: for ``a > 0``,
    ``alpha = (e - c) / a`` and ``alpha_lo = (e + c) / a``; for ``a < 0`` the two swap. Rows
    with ``a = 0`` bound ``x`` alone (``x <= (e - sign(b) c) / |b|``) and get ``alpha =
    alpha_lo = inf``, ``beta = 0``. A row whose offset exceeds its limit is held at its
    nearest feasible point (a bound of 0).
    """
    if a.ndim == 2 and not whole(a.size):
        m = a.shape[0]
        return tuple(_blocked(_offset_rows, m, a.shape[1], (a, b, c, e), [a.shape, a.shape, a.shape, (m,)]))
    return _offset_rows(a, b, c, e)


def _offset_rows(a, b, c, e):
    """:func:`offset_rows` on one block."""
    absa = np.abs(a)
    sa = np.where(a < 0, -1.0, 1.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        up = np.maximum(e - sa * c, 0.0) / absa  # inf where a = 0 (e > 0)
        dn = np.maximum(e + sa * c, 0.0) / absa
        beta = b / a
    zero = absa == 0
    xcap = np.full(a.shape[:-1], np.inf)
    if zero.any():
        beta[zero] = 0.0
        up[zero], dn[zero] = np.inf, np.inf
        only_x = zero & (b != 0)
        if only_x.any():
            with np.errstate(divide="ignore", invalid="ignore"):
                xcap = np.where(only_x, np.maximum(e - np.sign(b) * c, 0.0) / np.abs(b), np.inf).min(axis=-1)
    return up, dn, beta, xcap


#: Margins of a row's value at a constraint point below this share of its limit are not folded into the limit
#: (rounding noise: a cubic spline's fourth derivative is zero up to it).
FOLD_FLOOR = 1e-12


#: A fold takes at most this share of a limit (a grid coarser than the path's curvature allows: the check
#: after the solve tightens the rest).
FOLD_MAX = 0.5


def bump_margins(vals, straddle=None):
    """How far a quantity sampled at ``vals`` ``(m, S + 1, k)`` (``S`` even: every other sample a constraint point)
    may rise between constraint points above the larger of its values at them: ``(m, S / 2 + 1, k)`` per
    constraint point, covering the sub-intervals on both sides of it.

    Between two constraint points ``2 h`` apart (``h`` the sample spacing) a function ``g`` lies at most
    ``max |g''| (2 h)^2 / 8 = max |g''| h^2 / 2`` above the chord through its values there, so at most that
    above the larger of them; ``h^2 |g''|`` is read as the second difference centred on each sample of the
    sub-interval (exact for a quadratic ``g``: a joint's acceleration along a cubic spline). Second differences
    across a knot of the path (``straddle``: ``(rows, cols)`` of the triples centred on sample ``cols + 1``) are
    left out: the check reads those pieces.

    >>> s = np.linspace(0.0, 1.0, 9)
    >>> bump_margins((s * (1 - s))[None, :, None])[0, :, 0].tolist()  # g'' = -2, h = 1/8: 2 h^2 / 2
    [0.015625, 0.015625, 0.015625, 0.015625, 0.015625]
    """
    m, S1, k = vals.shape
    out = np.empty((m, S1 // 2 + 1, k))
    rows = None if straddle is None or not straddle[0].size else straddle[0]
    for sl in blocks(m, S1 * k):  # small temporaries (BLOCK)
        d2 = np.zeros(vals[sl].shape)
        d2[:, 1:-1] = np.abs(vals[sl, :-2] - 2 * vals[sl, 1:-1] + vals[sl, 2:])
        if rows is not None:
            mine = (rows >= sl.start) & (rows < sl.start + d2.shape[0])
            d2[rows[mine] - sl.start, straddle[1][mine] + 1] = 0.0
        sub = 0.5 * np.maximum(np.maximum(d2[:, :-1:2], d2[:, 1::2]), d2[:, 2::2])  # (block, S / 2, k)
        o = out[sl]
        o[:, :-1] = sub
        o[:, -1] = 0.0
        np.maximum(o[:, 1:], sub, out=o[:, 1:])
    return out


def velocity_cap(dq, vmax):
    """``min_j (vmax_j / |q'_j|)^2`` ``(M,)``: the velocity bound on ``x = s'^2`` (inf where the path is still, and
    held at ``ROOT_MAX**2`` where it is beyond the float range: a huge ``vmax``, which binds nothing)."""
    with np.errstate(divide="ignore", over="ignore"):
        r = vmax / np.abs(dq)  # inf where q' = 0 (vmax > 0), or so small that the bound is beyond the floats
    r = r.min(axis=-1)
    return np.where(r < ROOT_MAX, r, np.where(np.isinf(r), np.inf, ROOT_MAX)) ** 2


#: The largest ``r`` whose square is a float: a velocity cap beyond is held at ``ROOT_MAX**2`` (1.8e308), which
#: binds nothing on a problem on the scale of 1 (:mod:`armtraj.timing.scale` brings every problem there).
ROOT_MAX = float(np.sqrt(np.finfo(float).max))


def velocity_limit_curve(path: Any, vmax: npt.ArrayLike, amax: npt.ArrayLike,
                         s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The largest path speed ``s'`` allowed at each ``s`` by the velocity and by the acceleration limits.

    The phase-plane boundary of time-optimal control (the "maximum velocity
    curve" of Bobrow et al. 1985; Pham & Pham 2018 Sec. III): at ``s`` the
    joint velocity ``q'(s) s'`` stays within ``vmax`` for
    ``s' <= min_j vmax_j / |q'_j(s)|``, and some path acceleration ``s''``
    keeps ``q'(s) s'' + q''(s) s'^2`` within ``amax`` for ``s'`` up to the
    second curve. A time-optimal profile lies under both.

    Parameters
    ----------
    path : Trajectory, PathTrajectory or JointPath
        The joint-space path ``q(s)`` (its time axis read as ``s``).
    vmax, amax : float or array_like, shape (n,)
        Joint velocity (per s) and acceleration (per s^2) limits, > 0.
    s : array_like, shape (M,)
        Path parameters in ``[t0, tf]`` of the path.

    Returns
    -------
    (sd_velocity, sd_acceleration) : ndarray, shape (M,)
        Path-speed bounds (units of ``s`` per second); ``inf`` where a limit does not bound ``s'``.

    >>> from armtraj.timing import straight_path
    >>> line = straight_path([0.0, 0.0], [1.0, 2.0])
    >>> sd_v, sd_a = velocity_limit_curve(line, vmax=1.0, amax=1.0, s=[0.0, 0.5])
    >>> sd_v.tolist(), sd_a.tolist()
    ([0.5, 0.5], [inf, inf])
    """
    path, s0, sf, n = check_path(path)
    vmax, amax = limit_vector(vmax, "vmax", n), limit_vector(amax, "amax", n)
    s = np.atleast_1d(_validate.as_vectors(s, "s", width=None))
    if s.ndim != 1:
        raise ValueError(f"s must be 1-D, got shape {s.shape}")
    slack = TIME_TOL * (sf - s0) + 4 * np.spacing(max(abs(s0), abs(sf)))  # relative to the path's range, and rounding
    if s.size and (s.min() < s0 - slack or s.max() > sf + slack):
        raise ValueError(f"s must lie in the path's range [{s0:g}, {sf:g}], got values in [{s.min():g}, {s.max():g}]")
    dq, ddq = path_derivatives(path, np.clip(s, s0, sf), "sample")
    alpha, beta, xcap = abs_rows(dq, ddq, np.broadcast_to(amax, dq.shape))
    x_acc = np.minimum(xcap, pair_caps(alpha, beta))
    with np.errstate(divide="ignore", over="ignore"):  # s' itself, not sqrt(velocity_cap): its square may overflow
        sd_v = (vmax / np.abs(dq)).min(axis=-1)  # inf where q' = 0 (vmax > 0), or the bound is beyond the floats
    return sd_v, np.sqrt(x_acc)


def limit_ratios(vel: npt.ArrayLike, acc: npt.ArrayLike, vmax: npt.ArrayLike,
                 amax: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``(|vel| / vmax, |acc| / amax)``: sampled joint rates as fractions of their limits (1 = at the limit).

    For any timing of a path, e.g. the paper's (:func:`armtraj.task_to_joint` samples).

    Parameters
    ----------
    vel, acc : array_like, shape (M, n)
        Joint velocities (per s) and accelerations (per s^2).
    vmax, amax : float or array_like, shape (n,)
        The limits, > 0.

    Returns
    -------
    (ndarray, ndarray), each (M, n)

    >>> rv, ra = limit_ratios([[0.25, -1.0]], [[2.0, 0.0]], vmax=0.5, amax=[4.0, 1.0])
    >>> rv.tolist(), ra.tolist()
    ([[0.5, 2.0]], [[0.5, 0.0]])
    """
    vel = _validate.as_vectors(vel, "vel", width=None)
    acc = _validate.as_vectors(acc, "acc", width=None)
    if vel.ndim != 2 or acc.shape != vel.shape:
        raise ValueError(f"vel and acc must both have shape (M, n), got {vel.shape} and {acc.shape}")
    n = vel.shape[1]
    return np.abs(vel) / limit_vector(vmax, "vmax", n), np.abs(acc) / limit_vector(amax, "amax", n)


@dataclass
class IntervalRows:
    """One group's interval LPs, padded to the same number of rows per interval (padding never binds).

    Acceleration (and torque) rows ``-alpha_lo - beta x <= u <= alpha - beta x`` ``(m, Ra)``
    (``alpha_lo`` is ``alpha`` itself where no row has an offset); velocity (and tool-speed) rows at
    inner fractions ``fv``: ``x + 2 fv Delta u <= xvv`` ``(m, Rv)``; ``cap`` ``(m,)`` the largest
    ``x_i`` for which some ``u`` satisfies all of interval ``i``'s rows.
    """

    idx: np.ndarray
    alpha: np.ndarray
    beta: np.ndarray
    fv: np.ndarray
    xvv: np.ndarray
    cap: np.ndarray
    alpha_lo: np.ndarray | None = None
    xcap: np.ndarray | None = None  # (m,) the rows' bound on x alone (rows with a = 0), within cap
    tau: np.ndarray | None = None  # (2, m) the fractions of amax and vmax the rows impose (Problem.tau_a, tau_v)
    dqv: np.ndarray | None = None  # (m, Rv, n) q' at the speed rows' points
    fw: np.ndarray | None = None  # (m, Rv, F) the features there (tool-speed limits), or None

    def __post_init__(self):
        if self.alpha_lo is None:
            self.alpha_lo = self.alpha


ROW_FIELDS = ("idx", "alpha", "beta", "fv", "xvv", "cap", "alpha_lo", "xcap", "dqv", "fw")


@functools.lru_cache(maxsize=32)
def fractions(count):
    """``np.linspace(0, 1, count)``, computed once per count (read-only)."""
    f = np.linspace(0.0, 1.0, count)
    f.flags.writeable = False
    return f


def extra_columns(m, d, ek, ef, edq, eddq, width=0, efeat=None):
    """Constraint rows at extra points ``(interval ek, fraction ef)`` with ``(q', q'')`` there, padded to the
    same count per interval: ``(A, B, fv, dqv)``, acceleration ``|A u + B x_i| <= amax`` ``(m, E n)`` and
    velocity at ``fv`` ``(m, E)`` with ``q' = dqv`` ``(m, E, n)``. Padding never binds (``q' = q'' = 0``);
    points within 1e-6 of an interval's end get no velocity row (the end's row holds it: ``q'`` is
    continuous). At least ``width`` points per interval (padding). With ``efeat`` ``(E, F)`` (the points'
    torque and tool coefficients, :class:`armtraj.timing.dynamic.DynamicLimits`), also ``(F2, fw, f2)``: the
    features per point ``(m, E, F)`` (padding zeros: no row binds), ``fw`` ``(m, E, F)``, the same zeroed
    where the point has no velocity row (for the tool-speed caps), and the points' fractions ``(m, E)``."""
    n = edq.shape[1]
    order = np.argsort(ek, kind="stable")
    ek, ef, edq, eddq = ek[order], ef[order], edq[order], eddq[order]
    count = np.bincount(ek, minlength=m)
    emax = max(int(count.max()) if m else 0, int(width))
    rank = np.arange(ek.size) - np.concatenate([[0], np.cumsum(count)[:-1]])[ek]
    A2, B2 = np.zeros((m, emax, n)), np.zeros((m, emax, n))
    A2[ek, rank] = edq + 2 * (ef * d[ek])[:, None] * eddq
    B2[ek, rank] = eddq
    fv2, dqv2 = np.full((m, emax), 0.5), np.zeros((m, emax, n))
    vel = (ef > 1e-6) & (ef < 1 - 1e-6)
    fv2[ek[vel], rank[vel]], dqv2[ek[vel], rank[vel]] = ef[vel], edq[vel]
    if efeat is None:
        return A2.reshape(m, -1), B2.reshape(m, -1), fv2, dqv2
    efeat = efeat[order]
    F2 = np.zeros((m, emax, efeat.shape[1]))
    F2[ek, rank] = efeat
    fw = np.zeros_like(F2)
    fw[ek[vel], rank[vel]] = efeat[vel]
    f2 = np.zeros((m, emax))
    f2[ek, rank] = ef
    return A2.reshape(m, -1), B2.reshape(m, -1), fv2, dqv2, F2, fw, f2


def speed_columns(m, ek, ef, edq, width=0, efeat=None):
    """Speed rows at points ``(interval ek, fraction ef)`` strictly inside the intervals, with ``q' = edq`` ``(E, n)``
    there (and features ``efeat`` ``(E, F)``), padded to the same count per interval (at least ``width``): ``(fv,
    dqv, fw)`` ``(m, W)``, ``(m, W, n)``, ``(m, W, F)`` or None. Padding never binds (``q' = 0``)."""
    n = edq.shape[1]
    order = np.argsort(ek, kind="stable")
    ek, ef, edq = ek[order], ef[order], edq[order]
    count = np.bincount(ek, minlength=m)
    W = max(int(count.max()) if m and ek.size else 0, int(width))
    rank = np.arange(ek.size) - np.concatenate([[0], np.cumsum(count)[:-1]])[ek]
    fv, dqv = np.full((m, W), 0.5), np.zeros((m, W, n))
    fv[ek, rank], dqv[ek, rank] = ef, edq
    fw = None
    if efeat is not None:
        fw = np.zeros((m, W, efeat.shape[1]))
        fw[ek, rank] = efeat[order]
    return fv, dqv, fw
