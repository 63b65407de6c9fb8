"""Jerk-limited ("S-curve", double-S) minimum-time profiles, beside Ruckig.

Beyond the paper. The paper's LSPB (Sec. IV-1) and the minimum-time
:func:`armtraj.trapezoid` jump in acceleration at every blend; :func:`scurve`
also bounds the jerk. Its pieces are cubics with jerk ``+J``, ``0`` or ``-J``
(up to seven phases per axis), derived in :mod:`armtraj.symbolic.scurve` and
lambdified once (``cse=True``); at call time only plain float math runs.

- **Rest to rest** (``v0 = vf = 0``): one scalar double-S ``s(t)`` from 0 to 1
  moves every axis on the straight line ``p0 + (pf - p0) s``, with the
  tightest of the axis limits scaled by the axis distances (as
  :func:`armtraj.trapezoid` does), in closed form (Biagiotti & Melchiorri 2008,
  Sec. 3.4).
- **Boundary velocities**: each axis gets its time-optimal profile
  ``v0 -> x -> vf`` through a peak velocity ``x`` (Ruckig's UDDU profiles,
  Berscheid & Kroeger, RSS 2021, Sec. IV); the peaks are real roots of the
  polynomials of :func:`armtraj.symbolic.scurve.peak_polynomials` (degree 2
  or 4, found by recursive bracketing on the roots of their derivatives, no
  companion matrix; where the distance is monotone in the peak, by a
  bracketed Newton iteration directly), polished by Newton's method on the
  unsquared equation in the polynomial's own unknown (``u = sqrt(x - v0)``
  keeps the digits of a small velocity change). Then, as Ruckig's time
  synchronisation (RSS 2021, Sec. V), all axes end together at the earliest
  time every axis can make: an axis may have *blocked* intervals of durations
  it cannot reach exactly, and the other axes are slowed to that time by
  cruises at ``v0``, at a peak ``x`` and at ``vf`` around the fastest changes
  ``v0 -> x -> vf`` (at most two cruises, a linear split; this one family
  reaches every duration Ruckig's step-2 closed forms reach on 1e4 random
  problems, see benchmarks/bench_scurve.py). A held-back axis may therefore
  have up to eight phases (two cruises) instead of seven.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from . import _validate
from .symbolic import scurve as S
from .trajectory import Segment, Trajectory, shift_coeffs

__all__ = ["scurve", "ruckig_duration"]

#: Relative tolerance of the root polishing and of the profile checks.
_RTOL = 1e-12
_TRI, _TRAP = "triangular", "trapezoidal"
#: The rest-to-rest cases of :func:`armtraj.symbolic.scurve.rest_to_rest`.
_CASES = {"va": "velocity and acceleration limits reached", "v": "velocity limit reached",
          "a": "acceleration limit reached, no cruise", "none": "jerk phases only"}


# --- the lambdified SymPy layer (built once per process) ---


@lru_cache(maxsize=None)
def _numeric():
    """Plain-float functions lambdified from :mod:`armtraj.symbolic.scurve` (``cse=True``)."""
    vc = S.velocity_change()
    dv = sp.Symbol("Delta_v", positive=True)
    change = {c: sp.lambdify((dv, S.A, S.J), (vc[c]["t_j"], vc[c]["t_c"]), "math", cse=True) for c in (_TRI, _TRAP)}
    r2r = S.rest_to_rest()
    args = (S.D, S.V, S.A, S.J)
    rest = {c: sp.lambdify(args, (r2r[c]["t_j"], r2r[c]["t_c"], r2r[c]["t_v"]), "math", cse=True) for c in ("va", "v", "a", "none")}
    switch = sp.lambdify((S.V, S.A, S.J), (r2r["D_v"], r2r["D_v_tri"], r2r["D_a"]), "math", cse=True)
    peaks = {}
    for case, sol in S.peak_polynomials().items():
        coeffs = sp.lambdify((S.v0, S.vf, S.D, S.A, S.J, S.K), sol["coeffs"], "math", cse=True)
        in_var = sol["dist"].subs(S.x, sol["x"])  # the distance in the polynomial's own unknown
        dist = sp.lambdify((sol["var"], S.v0, S.vf, S.A, S.J), (in_var, sp.diff(in_var, sol["var"])), "math", cse=True)
        peaks[case] = (coeffs, dist)
    return change, rest, switch, peaks


# --- one velocity change v_a -> v_b at zero acceleration on both ends ---


def _change(delta, A, J, change):
    """``(t_j, t_c)`` of the fastest velocity change by ``|delta|`` (:func:`armtraj.symbolic.scurve.velocity_change`)."""
    d = abs(delta)
    if d == 0.0:
        return 0.0, 0.0
    if d * J >= A * A:
        tj, tc = change[_TRAP](d, A, J)
        return tj, max(tc, 0.0)
    return change[_TRI](d, A, J)


def _dist(v0, vf, e1, e2, A, J, change):
    """Distance and duration of ``v0 -> x -> vf`` without a cruise, ``e1 = x - v0``, ``e2 = x - vf``.

    Each change is symmetric in time, so it covers its mean velocity times its
    duration; the peak enters only through ``e1``, ``e2`` (kept apart from ``x``:
    a small change ``x - v0`` would lose digits in ``x``).
    """
    tj1, tc1 = _change(e1, A, J, change)
    tj2, tc2 = _change(e2, A, J, change)
    t1, t2 = 2 * tj1 + tc1, 2 * tj2 + tc2
    return (v0 + 0.5 * e1) * t1 + (vf + 0.5 * e2) * t2, t1 + t2


# --- real roots of the small polynomials (no companion matrix, no numpy) ---


def _horner(c, t):
    r = 0.0
    for ck in c:
        r = r * t + ck
    return r


def _bracketed(c, dc, a, b, fa):
    """The root of ``c`` in ``[a, b]`` where ``c`` changes sign once: Newton steps kept inside a shrinking bracket."""
    t = 0.5 * (a + b)
    for _ in range(200):
        f = _horner(c, t)
        if f == 0.0:
            return t
        if (f > 0) == (fa > 0):
            a, fa = t, f
        else:
            b = t
        slope = _horner(dc, t)
        tn = 0.5 * (a + b)
        if slope != 0.0:
            step = f / slope
            if abs(step) <= 4e-16 * abs(t):
                return t - step if a <= t - step <= b else t
            if a < t - step < b:
                tn = t - step
        if b - a <= 4e-16 * max(abs(a), abs(b)):
            return tn
        t = tn
    return t


def _roots_in(c, lo, hi):
    """Real roots in ``[lo, hi]`` of the polynomial ``c`` (highest power first), plus near-double roots.

    Recursive bracketing: the roots of the derivative split ``[lo, hi]`` into
    pieces where ``c`` is monotone, each with at most one root (found by
    safeguarded Newton). A critical point where ``|c|`` nearly vanishes is
    returned too (a double root that rounding lifted off zero); callers verify
    every candidate on the unsquared equation.
    """
    k = 0
    while k < len(c) - 1 and c[k] == 0.0:
        k += 1
    c = c[k:]
    deg = len(c) - 1
    if deg <= 0:
        return []
    if deg == 1:
        r = -c[1] / c[0]
        return [r] if lo <= r <= hi else []
    if deg == 2:
        a, b, cc = c
        disc = b * b - 4 * a * cc
        if disc < 0:
            if -disc > 1e-12 * b * b:
                return []
            disc = 0.0
        q = -0.5 * (b + math.copysign(math.sqrt(disc), b))
        out = [q / a] + ([cc / q] if q != 0.0 else [])
        return [r for r in out if lo <= r <= hi]
    dc = [c[i] * (deg - i) for i in range(deg)]
    crit = _roots_in(dc, lo, hi)
    pts = [lo, *sorted(crit), hi]
    vals = [_horner(c, t) for t in pts]
    scale = max(abs(ck) for ck in c) * max(1.0, abs(lo), abs(hi)) ** deg
    out = []
    for i in range(len(pts) - 1):
        a, b, fa, fb = pts[i], pts[i + 1], vals[i], vals[i + 1]
        if fa == 0.0:
            out.append(a)
        elif (fa > 0) != (fb > 0) and fb != 0.0:
            out.append(_bracketed(c, dc, a, b, fa))
    if vals[-1] == 0.0:
        out.append(hi)
    out += [t for t, f in zip(pts[1:-1], vals[1:-1]) if f != 0.0 and abs(f) <= 1e-12 * scale]
    return out


# --- step 1: the extremal (time-optimal) profiles of one axis ---


def _changes_of(var, c1, c2, v0, vf):
    """``(x - v0, x - vf)`` from the unknown of :func:`armtraj.symbolic.scurve.peak_polynomials` (``x``, ``u`` or ``w``)."""
    if c1 == _TRAP and c2 == _TRAP:
        return var - v0, var - vf
    if c1 == _TRI:
        e1 = var * var
        return e1, (v0 - vf) + e1
    e2 = var * var
    return (vf - v0) + e2, e2


def _up_peaks(v0, vf, D, V, A, J, num):
    """Peaks ``x`` in ``[max(v0, vf), V]`` with ``d(v0 -> x) + d(vf -> x) = D`` (RSS 2021 UDDU, no cruise).

    On each piece of ``[max(v0, vf), V]`` where both velocity changes keep
    their case (acceleration limit reached or not) the peaks are real roots of
    one polynomial of :func:`armtraj.symbolic.scurve.peak_polynomials` (degree
    2 or 4, in ``x`` or in ``u = sqrt(x - v0)``, ``w = sqrt(x - vf)``), found by
    :func:`_roots_in`, then polished by Newton's method on the unsquared
    equation ``d(x) = D`` and kept only if they satisfy it.
    """
    change, _, _, peaks = num
    m = max(v0, vf)
    if m > V:
        return []
    sw = A * A / J
    cuts = sorted({m, V, *(b for b in (v0 + sw, vf + sw) if m < b < V)})
    K = D * math.sqrt(J)
    scale = abs(D) + (abs(v0) + abs(vf) + V) * (V / A + A / J + math.sqrt(V / J))
    found = []
    f_cut = [_dist(v0, vf, c - v0, c - vf, A, J, change)[0] - D for c in cuts]
    for k in range(len(cuts) - 1):
        lo, hi, flo, fhi = cuts[k], cuts[k + 1], f_cut[k], f_cut[k + 1]
        # d(x) increases where v0 + x >= 0 and vf + x >= 0 (each change covers its mean velocity
        # times a duration growing with x): there, no sign change means no root
        monotone = v0 + lo >= 0 and vf + lo >= 0
        if monotone and flo != 0.0 and fhi != 0.0 and (flo > 0) == (fhi > 0):
            continue
        mid = 0.5 * (lo + hi)
        c1 = _TRI if (mid - v0) * J < A * A else _TRAP
        c2 = _TRI if (mid - vf) * J < A * A else _TRAP
        coeffs_f, dist_f = peaks[c1, c2]
        if c2 == _TRAP and c1 == _TRAP:
            vlo, vhi = lo, hi
        elif c1 == _TRI:
            vlo, vhi = math.sqrt(lo - v0), math.sqrt(hi - v0)
        else:
            vlo, vhi = math.sqrt(lo - vf), math.sqrt(hi - vf)
        if monotone:  # one root, bracketed: no polynomial needed
            starts = [vlo if flo == 0.0 else vhi if fhi == 0.0 else vlo + (vhi - vlo) * flo / (flo - fhi)]
        else:
            pad = 1e-9 * (vhi - vlo)
            starts = _roots_in(list(coeffs_f(v0, vf, D, A, J, K)), vlo - pad, vhi + pad)
        for var in starts:
            var = min(max(var, vlo), vhi)
            a_, b_ = vlo, vhi
            for _ in range(30):  # Newton on the unsquared equation d(var) = D, kept inside the piece
                try:
                    d, slope = dist_f(var, v0, vf, A, J)
                except (ZeroDivisionError, ValueError):  # an infinite slope at a zero velocity change
                    d, slope = _dist(v0, vf, *_changes_of(var, c1, c2, v0, vf), A, J, change)[0], math.inf
                if monotone:
                    if d > D:
                        b_ = var
                    else:
                        a_ = var
                if not math.isfinite(slope) or slope == 0:
                    if not monotone:
                        break
                    vn = 0.5 * (a_ + b_)
                else:
                    vn = var - (d - D) / slope
                if not a_ <= vn <= b_:
                    vn = 0.5 * (a_ + b_) if monotone else min(max(vn, vlo), vhi)
                if abs(vn - var) <= 4e-16 * max(abs(vn), abs(vhi)):
                    var = vn
                    break
                var = vn
            e1, e2 = _changes_of(var, c1, c2, v0, vf)
            xr = v0 + e1
            d, T = _dist(v0, vf, e1, e2, A, J, change)
            if abs(d - D) <= 1e-9 * scale and not any(abs(xr - y[0]) <= 1e-9 * V for y in found):
                found.append((xr, T, e1, e2))
    return found


def _extremal_profiles(v0, vf, D, V, A, J, num):
    """All time-optimal-type profiles of one axis: ``[(T, x, t_cruise, x - v0, x - vf)]`` sorted by ``T``.

    Peaks above both boundary velocities and their mirror images (velocity
    down first), with no cruise, plus the cruise at ``+V`` or ``-V`` when the
    move is long enough (RSS 2021, Sec. IV: the profiles Ruckig's step 1 keeps).
    """
    change = num[0]
    out = []
    for sgn in (1.0, -1.0):
        a, b, d = sgn * v0, sgn * vf, sgn * D
        for xr, T, e1, e2 in _up_peaks(a, b, d, V, A, J, num):
            out.append((T, sgn * xr, 0.0, sgn * e1, sgn * e2))
        dV, TV = _dist(a, b, V - a, V - b, A, J, change)
        tc = (d - dV) / V
        if tc > 0:
            out.append((TV + tc, sgn * V, tc, sgn * (V - a), sgn * (V - b)))
    out.sort()
    unique = []
    for p in out:  # the same profile found twice (at a case boundary): one entry
        if not unique or p[0] - unique[-1][0] > 1e-12 * max(p[0], 1e-300) or abs(p[1] - unique[-1][1]) > 1e-7 * V:
            unique.append(p)
    return unique


def _blocks(profiles):
    """``(t_min, [(left, right), ...])``: the durations in ``(left, right)`` the axis cannot make (RSS 2021, Sec. V)."""
    T = [p[0] for p in profiles]
    if len(T) % 2 == 1:
        return T[0], [(T[k], T[k + 1]) for k in range(1, len(T) - 1, 2)]
    if len(T) == 2:  # as Ruckig: the fastest profile alone, then everything from the slower one on
        return T[0], [(T[0], T[1])]
    raise ValueError(
        f"scurve: {len(T)} extremal profiles for one axis (durations {T}); this boundary case is not covered"
    )


# --- step 2: one axis given the synchronised duration ---


def _pulse(delta, A, J, change):
    """Phases ``[(duration, jerk)] * 3`` of the fastest velocity change by ``delta`` (zero acceleration at both ends)."""
    tj, tc = _change(delta, A, J, change)
    j = J if delta >= 0 else -J
    return [(tj, j), (tc, 0.0), (tj, -j)]


def _split(need, r, speeds, tol):
    """Cruise durations at ``speeds`` (three velocities) summing to ``r`` and covering ``need``, or ``None``.

    At most two are non-zero: a vertex of ``{t >= 0, sum t = r, speeds . t = need}``.
    """
    out = [0.0, 0.0, 0.0]
    if r <= 0.0:
        return out if abs(need) <= tol else None
    lo = min(range(3), key=lambda k: speeds[k])
    hi = max(range(3), key=lambda k: speeds[k])
    if not speeds[lo] * r - tol <= need <= speeds[hi] * r + tol:
        return None
    for k in (1, 0, 2):  # one cruise suffices (the middle one first: a 7-phase profile)
        if abs(speeds[k] * r - need) <= tol:
            out[k] = r
            return out
    mu = need / r
    below = max((k for k in range(3) if speeds[k] <= mu), key=lambda k: (speeds[k], k == 1))
    above = min((k for k in range(3) if speeds[k] >= mu), key=lambda k: (speeds[k], k != 1))
    th = (need - speeds[below] * r) / (speeds[above] - speeds[below])
    th = min(max(th, 0.0), r)
    out[above], out[below] = th, r - th
    return out


def _synchronised_axis(v0, vf, D, V, A, J, T, profiles, change):
    """Phases ``[(duration, jerk)]`` of one axis that end at ``(D, vf)`` after exactly ``T``.

    The family (RSS 2021 Sec. V needs *a* profile of duration ``T``; Ruckig's
    step 2 enumerates closed forms, here one family covers them): a cruise at
    ``v0``, the fastest change ``v0 -> x``, a cruise at ``x``, the fastest change
    ``x -> vf``, a cruise at ``vf``. For a peak ``x`` the changes take
    ``t12(x)`` and cover ``d(x)``; the cruises must fill ``r = T - t12(x) >= 0``
    and ``D - d(x)``, which is possible iff ``(D - d(x)) / r`` lies between the
    smallest and largest of ``v0, x, vf`` (two cruises then solve it exactly,
    a linear split). Candidate peaks: ``vf`` and ``v0`` (one change, placed by
    the cruises: the held-acceleration profiles of Ruckig's step 2 do the same
    job), the step-1 peaks, ``0``, ``+-V``, the case switches and a grid.
    """
    tol = 1e-13 * (abs(D) + (abs(v0) + abs(vf) + V) * T)
    sw = A * A / J
    cands = [(vf, vf - v0, 0.0), (v0, 0.0, v0 - vf), *(p[1:2] + p[3:] for p in profiles), 0.0, V, -V]
    tried = set()

    def attempt(x):
        if isinstance(x, tuple):
            x, e1, e2 = x
        else:
            e1, e2 = x - v0, x - vf
        if x in tried or not -V <= x <= V:
            return None
        tried.add(x)
        d, t12 = _dist(v0, vf, e1, e2, A, J, change)
        r = T - t12
        if r < -1e-13 * T:
            return None
        cr = _split(D - d, max(r, 0.0), (v0, x, vf), tol)
        if cr is None:
            return None
        return [(cr[0], 0.0), *_pulse(e1, A, J, change), (cr[1], 0.0), *_pulse(-e2, A, J, change), (cr[2], 0.0)]

    for x in cands:
        ph = attempt(x)
        if ph is not None:
            return ph, x[0] if isinstance(x, tuple) else x
    extra = sorted({*(b for b in (v0 + sw, v0 - sw, vf + sw, vf - sw) if -V < b < V), *(V * k / 32 for k in range(-31, 32))})
    for x in extra:
        ph = attempt(x)
        if ph is not None:
            return ph, x
    # a narrow feasible set between grid points: refine between the closest misses
    grid = sorted(tried)
    for lo, hi in zip(grid, grid[1:]):
        for k in range(1, 16):
            ph = attempt(lo + (hi - lo) * k / 16)
            if ph is not None:
                return ph, lo + (hi - lo) * k / 16
    raise ValueError(
        f"scurve: this boundary case is not covered: no profile of the synchronised duration {T!r} s found on an "
        f"axis with v0={v0!r}, vf={vf!r}, distance {D!r} (cruises around the fastest velocity changes through one peak)"
    )


# --- assembling the trajectory ---


def _build(breaks, local, info):
    """Trajectory from breakpoints ``(K + 1,)`` and local cubic coefficients ``(K, n_axes, 4)``."""
    fast = getattr(Trajectory, "_from_local", None)
    if fast is not None:
        return fast(breaks, local, "scurve", info)
    segs = tuple(
        Segment(float(breaks[k]), float(breaks[k + 1]), shift_coeffs(local[k], -float(breaks[k])), local[k])
        for k in range(local.shape[0])
    )
    return Trajectory(segs, "scurve", info)


def _integrate(phases, p, v, a):
    """Start states ``(p, v, a)`` of each phase and the end state (exact cubic Taylor steps)."""
    states = []
    for T, j in phases:
        states.append((p, v, a))
        p, v, a = p + T * (v + T * (a / 2 + T * j / 6)), v + T * (a + T * j / 2), a + T * j
    return states, (p, v, a)


def _floats(value, name, n, what):
    """``value`` (a number or ``n`` of them) as a list of ``n`` finite floats; ``what`` describes valid input."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        items = [float(value)] * n
    else:
        if value is None or isinstance(value, (str, bytes, bool, dict, set)):
            raise ValueError(f"{name} must be {what}, got {value!r}")
        try:
            arr = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name} must be {what}, got {value!r}") from exc
        if arr.ndim == 0:
            items = [float(arr)] * n
        elif arr.shape == (n,):
            items = arr.tolist()
        else:
            raise ValueError(f"{name} must be a scalar or have shape ({n},), got shape {arr.shape}")
    for i, v in enumerate(items):
        if not math.isfinite(v):
            raise ValueError(f"{name} must be finite, got {v} at index {i}")
    return items


def _limits(value, name, n):
    """A scalar or ``(n,)`` limit > 0, as a list of floats."""
    items = _floats(value, name, n, f"a number > 0 or a sequence of {n} of them")
    if any(v <= 0 for v in items):
        raise ValueError(f"{name} must be > 0 on every axis, got {items}")
    return items


def _boundary(value, name, n):
    return _floats(value, name, n, f"a number or a sequence of {n} numbers")


def _start_time(t0):
    if isinstance(t0, (int, float)) and not isinstance(t0, bool) and math.isfinite(t0):
        return float(t0)
    if t0 is None or isinstance(t0, (str, bytes, bool)) or np.ndim(t0) != 0:
        raise ValueError(f"t0 must be a finite number (s), got {t0!r}")
    return _validate.scalar(t0, "t0")


def _points(p0, pf):
    for value, name in ((p0, "p0"), (pf, "pf")):
        if value is None or isinstance(value, (str, bytes, bool, dict, set)):
            raise ValueError(f"{name} must be a point (a number or a 1-D sequence of numbers), got {value!r}")
    try:
        a = np.asarray(p0, dtype=float)
        b = np.asarray(pf, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"p0 and pf must be numeric points of the same length, got {p0!r} and {pf!r}") from exc
    if a.ndim == 0:
        a = a.reshape(1)
    if b.ndim == 0:
        b = b.reshape(1)
    if a.ndim != 1 or a.shape != b.shape or a.size == 0:
        raise ValueError(f"p0 and pf must be 1-D of the same (non-zero) length, got shapes {a.shape} and {b.shape}")
    a, b = a.tolist(), b.tolist()
    for name, pts in (("p0", a), ("pf", b)):
        for i, v in enumerate(pts):
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v} at index {i}")
    return a, b


def _rest_to_rest(p0, pf, vmax, amax, jmax, t0, num):
    """Straight-line rest-to-rest double-S: breakpoints, local coefficients, info."""
    _, rest, switch, _ = num
    n = len(p0)
    d = [b - a for a, b in zip(p0, pf)]
    Vs = As = Js = math.inf
    iv = ia = ij = -1
    for i, di in enumerate(d):  # the path limits: min over moving axes of limit / |d_i| (as trapezoid)
        if di != 0.0:
            m = abs(di)
            if vmax[i] / m < Vs:
                Vs, iv = vmax[i] / m, i
            if amax[i] / m < As:
                As, ia = amax[i] / m, i
            if jmax[i] / m < Js:
                Js, ij = jmax[i] / m, i
    if iv < 0:
        raise ValueError("p0 equals pf on every axis and v0 = vf = 0: a move of length zero has no minimum time; give pf != p0")
    D_v, D_v_tri, D_a = switch(Vs, As, Js)
    if Vs * Js >= As * As:  # A is reached on the way to V (Biagiotti & Melchiorri Sec. 3.4.1)
        case = "va" if 1.0 >= D_v else ("a" if 1.0 >= D_a else "none")
    else:
        case = "v" if 1.0 >= D_v_tri else "none"
    tj, tc, tv = rest[case](1.0, Vs, As, Js)
    tc, tv = max(tc, 0.0), max(tv, 0.0)
    phases = [(tj, Js), (tc, 0.0), (tj, -Js), (tv, 0.0), (tj, -Js), (tc, 0.0), (tj, Js)]
    flat = []
    breaks = [t0]
    s = sd = sdd = 0.0
    for T, j in phases:  # p_i = p0_i + d_i s(t), Taylor in local time; s advanced exactly
        if T > 0:
            j6, a2 = j / 6, sdd / 2
            for di, pi in zip(d, p0):
                flat += (di * j6, di * a2, di * sd, pi + di * s)
            breaks.append(breaks[-1] + T)
            s, sd, sdd = s + T * (sd + T * (a2 + T * j6)), sd + T * (sdd + T * j / 2), sdd + T * j
    local = np.array(flat).reshape(len(breaks) - 1, n, 4)
    duration = 4 * tj + 2 * tc + tv
    breaks[-1] = t0 + duration
    info = {
        "duration": duration,
        "synchronization": "straight line",
        "profile": case,
        "profile_description": _CASES[case],
        "phase_durations": [tj, tc, tj, tv, tj, tc, tj],
        "limiting_axes": {"velocity": iv, "acceleration": ia, "jerk": ij},
        "path_limits": {"velocity": Vs, "acceleration": As, "jerk": Js},
    }
    return np.array(breaks), local, info


def _synchronised(p0, pf, vmax, amax, jmax, t0, v0, vf, num):
    """Per-axis time-optimal profiles, time-synchronised as Ruckig (RSS 2021, Sec. V)."""
    change = num[0]
    n = len(p0)
    for name, vel in (("v0", v0), ("vf", vf)):
        for i in range(n):
            if abs(vel[i]) > vmax[i]:
                raise ValueError(
                    f"|{name}[{i}]| = {abs(vel[i])!r} exceeds vmax[{i}] = {vmax[i]!r}; scurve plans only from and to "
                    f"velocities within the limit (a braking pre-phase is not implemented)"
                )
    axes = []
    for i in range(n):
        D = pf[i] - p0[i]
        if D == 0.0 and v0[i] == 0.0 and vf[i] == 0.0:
            axes.append(None)  # at rest throughout
            continue
        profiles = _extremal_profiles(v0[i], vf[i], D, vmax[i], amax[i], jmax[i], num)
        if not profiles:
            raise ValueError(f"scurve: no time-optimal profile found on axis {i}; this boundary case is not covered")
        tmin, blocked = _blocks(profiles)
        axes.append((D, profiles, tmin, blocked))
    moving = [a for a in axes if a is not None]
    if not moving:
        raise ValueError("p0 equals pf on every axis and v0 = vf = 0: a move of length zero has no minimum time; give pf != p0")
    t_lower = max(a[2] for a in moving)
    options = sorted({a[2] for a in moving} | {r for a in moving for _, r in a[3]})
    T = None
    for t in options:  # Ruckig's synchronisation: the earliest time no axis has blocked
        if t >= t_lower and not any(lo < t < hi for a in moving for lo, hi in a[3]):
            T = t
            break
    limiting = max(range(n), key=lambda i: -1.0 if axes[i] is None else axes[i][2])
    phases_per_axis, cases = [], []
    for i, ax in enumerate(axes):
        if ax is None:
            phases_per_axis.append([(T, 0.0)])
            cases.append(None)
            continue
        D, profiles, tmin, blocked = ax
        phases, x = _synchronised_axis(v0[i], vf[i], D, vmax[i], amax[i], jmax[i], T, profiles, change)
        phases_per_axis.append([ph for ph in phases if ph[0] > 0.0] or [(T, 0.0)])
        cases.append(x)
    # one common set of breakpoints: the union of every axis' phase boundaries
    starts_per_axis = []
    cuts = {0.0}
    for phases in phases_per_axis:
        acc, starts = 0.0, []
        for Tk, _ in phases:
            starts.append(acc)
            acc += Tk
            cuts.add(acc)
        starts_per_axis.append(starts)
    kept, last = [], t0
    for c in sorted(cuts):  # pieces shorter than the resolution of the absolute time are dropped
        if c < T and (not kept or t0 + c > last) and t0 + c < t0 + T:
            kept.append(c)
            last = t0 + c
    cuts = kept
    K = len(cuts)
    # the state of every axis at every common breakpoint: an exact cubic Taylor step from the start of
    # the phase it falls in (vectorised over axes and breakpoints)
    m = max(len(ph) for ph in phases_per_axis)
    rows = []
    for i, (phases, starts) in enumerate(zip(phases_per_axis, starts_per_axis)):
        states, _ = _integrate(phases, p0[i], v0[i], 0.0)
        for (p, v, a), st, (_, j) in zip(states, starts, phases):
            rows += (st, p, v, a, j)
        rows += (math.inf, 0.0, 0.0, 0.0, 0.0) * (m - len(phases))
    S = np.array(rows).reshape(n, m, 5)
    cut_arr = np.array(cuts)
    idx = (S[:, None, :, 0] <= cut_arr[None, :, None]).sum(axis=2) - 1
    G = np.take_along_axis(S, idx[:, :, None], axis=1)
    tau = cut_arr - G[:, :, 0]
    p, v, a, j = G[:, :, 1], G[:, :, 2], G[:, :, 3], G[:, :, 4]
    local = np.empty((K, n, 4))
    local[:, :, 0] = (j / 6).T
    local[:, :, 1] = ((a + j * tau) / 2).T
    local[:, :, 2] = (v + tau * (a + tau * j / 2)).T
    local[:, :, 3] = (p + tau * (v + tau * (a / 2 + tau * j / 6))).T
    breaks = [t0 + c for c in cuts] + [t0 + T]
    info = {
        "duration": T,
        "synchronization": "time",
        "limiting_axis": limiting,
        "peak_velocity": [0.0 if x is None else float(x) for x in cases],
        "phase_durations": [[ph[0] for ph in phases] for phases in phases_per_axis],
        "axis_min_durations": [0.0 if a is None else a[2] for a in axes],
        "blocked_intervals": [[] if a is None else a[3] for a in axes],
    }
    return breaks, local, info


def scurve(p0, pf, vmax, amax, jmax, t0=0.0, v0=0.0, vf=0.0) -> Trajectory:
    """The minimum-time jerk-limited (S-curve) profile from ``p0`` to ``pf``.

    Piecewise cubic, up to seven phases per axis with jerk
    ``+J, 0, -J, 0, -J, 0, +J``; zero acceleration at both ends. Beyond the
    paper: the jerk-bounded sibling of :func:`armtraj.trapezoid`.

    **Rest to rest** (``v0 = vf = 0``): the axes move on the straight line
    ``p0 + (pf - p0) s(t)`` with one double-S ``s`` from 0 to 1 whose limits are
    ``min_i vmax_i / |d_i|``, ``min_i amax_i / |d_i|``, ``min_i jmax_i / |d_i|``
    (``d = pf - p0``, over the axes that move): the fastest straight-line motion
    in which every axis keeps its limits (closed forms of
    :func:`armtraj.symbolic.scurve.rest_to_rest`).

    **Boundary velocities** (any non-zero): each axis has its own time-optimal
    profile and all end together at the earliest time every axis can make,
    as Ruckig's time synchronisation (Berscheid & Kroeger, RSS 2021). The
    motion is then not a straight line.

    Parameters
    ----------
    p0, pf : array_like, shape (n_axes,)
        Start and end points (rad or m).
    vmax, amax, jmax : float or array_like, shape (n_axes,)
        Velocity (per s), acceleration (per s^2) and jerk (per s^3) limits, > 0.
    t0 : float
        Start time (s).
    v0, vf : float or array_like, shape (n_axes,)
        Start and end velocities (per s), ``|v| <= vmax`` on each axis.

    Returns
    -------
    Trajectory
        ``method="scurve"``. ``info["duration"]`` (s) and
        ``info["synchronization"]`` (``"straight line"`` or ``"time"``); for a
        straight line also ``profile`` (``"va"``: velocity and acceleration
        limits reached, ``"v"``, ``"a"``, ``"none"``), ``phase_durations`` (the
        seven phase durations, s), ``limiting_axes`` and ``path_limits``; with
        boundary velocities ``limiting_axis``, ``peak_velocity``, per-axis
        ``phase_durations``, ``axis_min_durations`` and ``blocked_intervals``.

    Raises
    ------
    ValueError
        On malformed or non-finite input, limits <= 0, ``|v0|`` or ``|vf|``
        above ``vmax``, a rest-to-rest move of length zero, or a boundary case
        this implementation does not cover (never a profile that breaks a limit).

    Examples
    --------
    >>> traj = scurve([0.0], [1.0], vmax=1.0, amax=1.0, jmax=1.0)
    >>> traj.info["profile"], round(traj.tf, 6)        # 4 (D / 2J)^(1/3)
    ('none', 3.174802)
    >>> long = scurve([0.0, 0.0], [10.0, -5.0], vmax=1.0, amax=1.0, jmax=2.0)
    >>> long.info["profile"], long.tf                   # D/V + V/A + A/J
    ('va', 11.5)
    >>> moving = scurve([0.0], [1.0], vmax=1.0, amax=1.0, jmax=1.0, v0=0.5)
    >>> moving.info["synchronization"], round(moving.tf, 6)
    ('time', 2.424581)
    """
    p0, pf = _points(p0, pf)
    n = len(p0)
    vmax, amax, jmax = (_limits(v, name, n) for v, name in ((vmax, "vmax"), (amax, "amax"), (jmax, "jmax")))
    t0 = _start_time(t0)
    v0 = _boundary(v0, "v0", n)
    vf = _boundary(vf, "vf", n)
    num = _numeric()
    if any(v0) or any(vf):
        breaks, local, info = _synchronised(p0, pf, vmax, amax, jmax, t0, v0, vf, num)
    else:
        breaks, local, info = _rest_to_rest(p0, pf, vmax, amax, jmax, t0, num)
    if not breaks[-1] > breaks[0]:
        raise ValueError(
            f"the move is too short to resolve in time: its minimum duration {info['duration']:.3g} s vanishes next "
            f"to t0 = {t0:g} s in floating point; give a longer move or t0 nearer 0"
        )
    return _build(breaks, local, info)


def ruckig_duration(p0, pf, vmax, amax, jmax, v0=0.0, vf=0.0, synchronization: str = "time") -> float:
    """Ruckig's minimum duration (s) for the same problem, for comparisons (needs the ``ruckig`` package).

    Parameters
    ----------
    p0, pf, vmax, amax, jmax, v0, vf : float or array_like, shape (n_axes,)
        As :func:`scurve` (zero boundary accelerations).
    synchronization : {"time", "phase", "none"}
        Ruckig's ``Synchronization.Time`` (its default: all axes end together),
        ``Phase`` (collinear profiles where it can) or ``No`` (the slowest axis'
        own minimum).

    Returns
    -------
    float
        ``Trajectory.duration`` of ``ruckig.Ruckig(n).calculate``.

    >>> round(ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0), 6)
    3.174802
    """
    try:
        import ruckig
    except ImportError as exc:  # pragma: no cover - ruckig is in requirements.txt
        raise ValueError("ruckig_duration needs the ruckig package (pip install ruckig)") from exc
    modes = {"time": ruckig.Synchronization.Time, "phase": ruckig.Synchronization.Phase, "none": ruckig.Synchronization.No}
    if synchronization not in modes:
        raise ValueError(f"synchronization must be one of {sorted(modes)}, got {synchronization!r}")
    p0, pf = _points(p0, pf)
    n = len(p0)
    otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
    inp.current_position, inp.target_position = p0, pf
    inp.max_velocity = _limits(vmax, "vmax", n)
    inp.max_acceleration = _limits(amax, "amax", n)
    inp.max_jerk = _limits(jmax, "jmax", n)
    inp.current_velocity, inp.target_velocity = _boundary(v0, "v0", n), _boundary(vf, "vf", n)
    inp.synchronization = modes[synchronization]
    result = otg.calculate(inp, out)
    if result != ruckig.Result.Working:
        raise ValueError(f"Ruckig found no trajectory for this problem (result {result})")
    return float(out.duration)
