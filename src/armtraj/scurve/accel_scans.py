"""The scans of the boundary-acceleration steps: grids denser at their ends and near anchors, the brackets of
sign changes on them, and roots refined to the last bit (regula falsi, Illinois rule)."""

from __future__ import annotations

import math

import numpy as np


_PI = math.pi


#: ``1 - cos(pi k / (n - 1))`` per grid size ``n`` (from math.cos, as the scans have always placed their points)
_OMC = {}


#: the geometric distances from a grid's ends, and from its anchors
ENDS = np.array([10.0 ** -k for k in range(3, 16)])


_NEAR = np.array([10.0 ** -k for k in range(1, 16)])


def cosine_spacing(n):
    u = _OMC.get(n)
    if u is None:
        u = _OMC[n] = np.array([1 - math.cos(_PI * k / (n - 1)) for k in range(n)])
    return u


def scan_grid(lo, hi, n, anchors=()):
    """``n`` points on ``[lo, hi]`` denser at the ends (Chebyshev, and at geometric distances from them), and points
    at geometric distances from the anchors: a sorted array without repeats."""
    w = hi - lo
    parts = [lo + (w * 0.5) * cosine_spacing(n), lo + w * ENDS, hi - w * ENDS]
    xs = np.array([x for x in anchors if lo <= x <= hi])
    if len(xs):
        d = w * _NEAR
        parts += (xs, (xs[:, None] - d).ravel(), (xs[:, None] + d).ravel())
    xs = np.sort(np.clip(np.concatenate(parts), lo, hi))
    return xs[np.concatenate(([True], xs[1:] != xs[:-1]))]


def scan_grids(lo, hi, n, anchors):
    """:func:`scan_grid` of several intervals ``[lo[r], hi[r]]`` with their ``anchors[r]``, in one set of array
    operations (rows padded with NaN, sorted last): ``(xs, lens)``, the grids concatenated and their lengths. Every
    point is the same expression of the same floats as in :func:`scan_grid` (the sign of a zero aside)."""
    lo, hi = np.asarray(lo, dtype=float)[:, None], np.asarray(hi, dtype=float)[:, None]
    w = hi - lo
    parts = [lo + (w * 0.5) * cosine_spacing(n), lo + w * ENDS, hi - w * ENDS]
    kept = [[x for x in xs if a <= x <= b] for xs, a, b in zip(anchors, lo[:, 0].tolist(), hi[:, 0].tolist())]
    m = max(map(len, kept), default=0)
    if m:
        xs = np.array([k + [math.nan] * (m - len(k)) for k in kept])[:, :, None]
        d = (w * _NEAR)[:, None, :]
        parts += (xs[:, :, 0], (xs - d).reshape(lo.size, -1), (xs + d).reshape(lo.size, -1))
    xs = np.minimum(np.maximum(np.concatenate(parts, axis=1), lo), hi)  # (NaN stays NaN, and sorts last)
    xs.sort(axis=1)
    keep = ~np.isnan(xs)
    keep[:, 1:] &= xs[:, 1:] != xs[:, :-1]
    return xs[keep], keep.sum(axis=1)


def bracketed_roots(fs, none, last=None):
    """``[(k, zero), ...]`` in order: where a scan brackets a root. ``fs[k]`` is zero (``zero``: the root is the point
    itself), or ``fs[k]`` and ``fs[k + 1]`` differ in sign (neither zero); pairs with an undefined value (``none``)
    are left out, and so are pairs across scans where several are concatenated (``last`` marks each scan's last
    point; by default the array is one scan). A scan's last point is a root where it is zero."""
    if last is None:
        last = np.zeros(len(fs), dtype=bool)
        last[-1] = True
    fa, fb = fs[:-1], fs[1:]
    zero = fa == 0.0
    hit = ~(none[:-1] | none[1:] | last[:-1]) & (zero | (((fa < 0.0) != (fb < 0.0)) & (fb != 0.0)))
    ends = np.flatnonzero(last & (fs == 0.0) & ~none).tolist()
    out = [(k, bool(zero[k])) for k in np.flatnonzero(hit).tolist()]
    if ends:  # (a scan's last point after its other roots, before the next scan's)
        out = sorted(out + [(k, True) for k in ends])
    return out


def refine_root(f, a, b, fa, fb, ftol=0.0):
    """A root of ``f`` between ``a`` and ``b`` (``fa``, ``fb`` of opposite signs, neither zero): regula falsi with the
    Illinois rule (the stale end's value halved when the same end moves twice; a bisection where the secant leaves
    the bracket), down to adjacent floats or an exact zero (or, given ``ftol > 0``, a point where ``|f| <= ftol``);
    where ``f`` is undefined (None), the bracket's middle."""
    side = 0
    for _ in range(200):
        m = b - fb * (b - a) / (fb - fa)
        if not a < m < b:
            m = 0.5 * (a + b)
            if not a < m < b:
                break
        fm = f(m)
        if fm is None:
            break
        if fm == 0.0 or -ftol <= fm <= ftol:
            return m
        if (fm < 0.0) == (fa < 0.0):
            a, fa = m, fm
            if side == 1:
                fb *= 0.5
            side = 1
        else:
            b, fb = m, fm
            if side == -1:
                fa *= 0.5
            side = -1
    return 0.5 * (a + b)


def roots_of(f, lo, hi, n=64, anchors=()):
    """Every sign change of ``f`` (None where undefined) on the grid, refined to the last bit."""
    if not hi > lo:
        return []
    xs = scan_grid(lo, hi, n, anchors).tolist()
    fs = [f(x) for x in xs]
    edges = defined_edges(f, xs, fs)
    if edges:  # a root between a family's feasible edge and the first grid point inside is bracketed from the edge
        pairs = sorted(zip(xs + [x for x, _ in edges], fs + [y for _, y in edges]))
        xs, fs = [x for x, _ in pairs], [y for _, y in pairs]
    none = np.array([y is None for y in fs])
    arr = np.array([0.0 if y is None else y for y in fs])
    out = []
    for k, zero in bracketed_roots(arr, none):
        out.append(xs[k] if zero else refine_root(f, xs[k], xs[k + 1], fs[k], fs[k + 1]))
    return out


def defined_edges(f, xs, fs):
    """``[(x, f(x)), ...]``: where ``f`` stops being defined between grid neighbours (one defined, one None), the
    last defined point, found by bisection to the last bit. A family's feasible range ends where one of its holds
    reaches zero length; a root between that end and the nearest grid point inside would otherwise go unseen."""
    out = []
    for k in range(len(xs) - 1):
        if (fs[k] is None) == (fs[k + 1] is None):
            continue
        inside, outside = (xs[k], xs[k + 1]) if fs[k] is not None else (xs[k + 1], xs[k])
        val = fs[k] if fs[k] is not None else fs[k + 1]
        while True:
            mid = 0.5 * (inside + outside)
            if mid == inside or mid == outside:
                break
            y = f(mid)
            if y is None:
                outside = mid
            else:
                inside, val = mid, y
        if inside not in (xs[k], xs[k + 1]):
            out.append((inside, val))
    return out


def real_quadratic_roots(c2, c1, c0):
    """Real roots of ``c2 x^2 + c1 x + c0`` (stable formula; a slightly negative discriminant taken as 0)."""
    if c2 == 0.0:
        return [] if c1 == 0.0 else [-c0 / c1]
    disc = c1 * c1 - 4 * c2 * c0
    if disc < 0.0:
        if disc < -1e-12 * (c1 * c1 + abs(4 * c2 * c0)):
            return []
        disc = 0.0
    q = -0.5 * (c1 + math.copysign(math.sqrt(disc), c1))
    return [0.0] if q == 0.0 else [q / c2, c0 / q]
