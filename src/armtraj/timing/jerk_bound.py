"""The time law of the jerk-limited timing, a piecewise cubic ``s(t)``, and rigorous bounds of its joint rates.

**The guarantee is structural.** On every time piece (cubic ``s(t)``, length
``h``), each joint's velocity, acceleration and jerk ``f`` is bounded by Taylor's
theorem with the Lagrange remainder: ``|f| <= max(|f(a)|, |f(b)|) + F2 h^2 / 8``
for velocity and acceleration (``F2`` a bound of ``|f''|`` on the piece, ``a, b``
its ends) and ``|f| <= (|f(a)| + |f(b)|) / 2 + F1 h / 2`` for the jerk (``F1`` a
bound of the snap). The end values are evaluated exactly; ``F1``, ``F2`` come from
the triangle inequality on the chain rule (the snap is ``4 q'' s' s''' + 3 q''
s''^2 + 6 q''' s'^2 s'' + q'''' s'^4``), with the bounds of ``|q^(k)(s)|`` over the
piece's range of ``s`` taken from the Bernstein coefficients of the path's
polynomial pieces (the convex-hull property: a rigorous upper bound,
``_PathPolys.bounds`` in :mod:`armtraj.timing.jerk_path`) and those of ``|s^(k)(t)|``
exact. Pieces whose bound is above the largest end value by more than
``BOUND_RTOL`` are halved until it is not (``_tight_bounds``), so the bound is
close to the true peak.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .jerk_path import _PathPolys, _piece_index, _taylor

#: A piece is halved while its bound exceeds the largest midpoint value by more than this (relative).
BOUND_RTOL = 1e-4
#: Most halving rounds of the pieces.
MAX_SPLITS = 12
#: Initial pieces of the time law (each TOPP piece and its shifted copy are split to about this many overall).
TIME_PIECES = 2000


@dataclass(frozen=True)
class _Law:
    """``s(t)``: cubic pieces on breakpoints ``x`` ``(K + 1,)``, coefficients ``c`` ``(4, K)`` highest power first."""

    x: np.ndarray
    c: np.ndarray

    def taylor(self, piece: np.ndarray, t: np.ndarray) -> np.ndarray:
        """``(s, s', s'', s''')`` at ``t`` on ``piece``: ``(4, P)``."""
        a = _taylor(self.c[:, :, None], self.x, piece, t)[:, :, 0]
        return a * np.array([1.0, 1.0, 2.0, 6.0])[:, None]

    def split(self, points: np.ndarray) -> "_Law":
        """The same law with breakpoints added at ``points`` (those within the range and not already there)."""
        span = self.x[-1] - self.x[0]
        pts = np.unique(points[(points > self.x[0]) & (points < self.x[-1])])
        if pts.size == 0:
            return self
        i = np.searchsorted(self.x, pts)  # drop points within rounding of a breakpoint (no slivers)
        near = np.minimum(self.x[i] - pts, pts - self.x[i - 1]) <= 1e-14 * span
        x = np.union1d(self.x, pts[~near])
        piece = np.clip(np.searchsorted(self.x, x[:-1], side="right") - 1, 0, self.c.shape[1] - 1)
        asc = _taylor(self.c[:, :, None], self.x, piece, x[:-1])[:, :, 0]
        return _Law(x, asc[::-1].copy())

    def stretched(self, lam: float) -> "_Law":
        """``s(t / lam)``."""
        return _Law(self.x * lam, self.c / lam ** np.arange(3, -1, -1.0)[:, None])



def _knot_times(law: _Law, knots: np.ndarray) -> np.ndarray:
    """The times at which ``s(t)`` crosses each of ``knots`` (``s`` nondecreasing), by bisection in its piece."""
    if knots.size == 0:
        return knots
    s_at = law.taylor(np.arange(law.c.shape[1]), law.x[:-1])[0]
    s_at = np.append(s_at, law.taylor(np.array([law.c.shape[1] - 1]), law.x[-1:])[0])
    i = np.clip(np.searchsorted(s_at, knots, side="right") - 1, 0, law.c.shape[1] - 1)
    lo, hi = law.x[i].copy(), law.x[i + 1].copy()
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        below = law.taylor(i, mid)[0] < knots
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return 0.5 * (lo + hi)


@dataclass(frozen=True)
class _Bounds:
    """Per time piece: the upper bound and the largest exact end value of each joint rate's ratio to its limit."""

    bound: np.ndarray  # (3, K): velocity, acceleration, jerk
    value: np.ndarray  # (3, K)

    @property
    def peaks(self) -> np.ndarray:
        return self.bound.max(axis=1)


def _rates(d: list, sd: np.ndarray) -> np.ndarray:
    """``(v, a, j)`` ``(3, P, n)`` from the path derivatives ``d = [q', q'', q''']`` and ``sd = (s', s'', s''')``."""
    s1, s2, s3 = (v[:, None] for v in sd)
    return np.stack([d[0] * s1, d[0] * s2 + d[1] * s1**2, d[0] * s3 + 3 * d[1] * s1 * s2 + d[2] * s1**3])


def _piece_bounds(law: _Law, polys: _PathPolys, lim: np.ndarray) -> _Bounds:
    """The rigorous bounds of every joint's velocity, acceleration and jerk on every piece (module docstring)."""
    K = law.c.shape[1]
    piece = np.arange(K)
    ta, tb = law.x[:-1], law.x[1:]
    h = tb - ta
    ea, eb = law.taylor(piece, ta), law.taylor(piece, tb)
    sm = law.taylor(piece, 0.5 * (ta + tb))[0]
    p = _piece_index(polys.x, sm)
    ends = []
    for e in (ea, eb):
        d = [polys.at(e[0], k, p) for k in (1, 2, 3)]
        ends.append(np.abs(_rates(d, e[1:])))
    # |s'| on the piece: a quadratic, its vertex where s'' changes sign inside
    s1 = np.maximum(np.abs(ea[1]), np.abs(eb[1]))
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(ea[3] != 0, -ea[2] / ea[3], -1.0)
    vertex = (tv > 0) & (tv < h)
    s1 = np.where(vertex, np.maximum(s1, np.abs(ea[1] + ea[2] * tv + 0.5 * ea[3] * tv**2)), s1)
    s2 = np.maximum(np.abs(ea[2]), np.abs(eb[2]))
    s3 = np.abs(ea[3])
    q1, q2, q3, q4 = polys.bounds(ea[0], eb[0], (1, 2, 3, 4))
    S1, S2, S3 = s1[:, None], s2[:, None], s3[:, None]
    jerk = q1 * S3 + 3 * q2 * S1 * S2 + q3 * S1**3
    snap = q2 * (4 * S1 * S3 + 3 * S2**2) + 6 * q3 * S1**2 * S2 + q4 * S1**4
    hh = h[:, None]
    top = np.maximum(ends[0], ends[1])
    bound = np.stack([top[0] + hh**2 / 8 * jerk, top[1] + hh**2 / 8 * snap,
                      0.5 * (ends[0][2] + ends[1][2] + snap * hh)])
    scale = lim[:, None, :]
    return _Bounds((bound / scale).max(axis=2), (top / scale).max(axis=2))


def _tight_bounds(law: _Law, polys: _PathPolys, lim: np.ndarray) -> tuple[_Law, _Bounds]:
    """Halve the pieces whose bound is above the largest exact value by more than ``BOUND_RTOL``, until none is."""
    b = _piece_bounds(law, polys, lim)
    for _ in range(MAX_SPLITS):
        floor = b.value.max(axis=1, keepdims=True)
        loose = np.any(b.bound > floor * (1 + BOUND_RTOL) + 1e-300, axis=0)
        if not loose.any():
            break
        law = law.split(0.5 * (law.x[:-1] + law.x[1:])[loose])
        b = _piece_bounds(law, polys, lim)
    return law, b
