"""The path of the jerk-limited timing as exact polynomial pieces with their first four derivatives.

``_path_polys`` gives what the bounds of :mod:`armtraj.timing.jerk_bound` read:
the path ``q(s)`` and ``q', q'', q''', q''''`` as piecewise polynomials.

**Exact where the path is a piecewise polynomial**: a scipy ``PPoly`` /
``BPoly`` / ``CubicSpline``, or any :class:`armtraj.interfaces.TrajectoryLike`
whose ``to_ppoly()`` is exact (:func:`armtraj.spline_through`, every generator);
the derivatives come from its coefficients. Any other path (a
curvature-continuous :func:`armtraj.blend.blend_through` path, a task path through
IK) is first replaced by its quintic Hermite interpolant (``q, q', q''`` matched at
nodes on its breakpoints and equally spaced between them, doubled until ``q`` is
within ``FIT_RTOL`` of the path's size and ``q''`` within ``FIT_DD_RTOL`` of its
size at the middle of every piece); the motion follows that interpolant (its
distance from the path is ``info["path_fit_error"]``) and every bound is exact for
it. No finite differences are taken.

**Where ``q''`` jumps** (a circular blend meeting a straight segment; any knot
whose two sides disagree in ``q''``), a finite jerk needs ``s' = 0`` there: such a
path is refused with a ``ValueError`` naming the knot and the joint, pointing at
``blend_through(..., kind="smooth")`` or at timing the pieces separately (rest to
rest). A jump of ``q'`` (a cusp) is split off before, by
:mod:`armtraj.timing.jerk_cusps`. A jump of ``q'''`` (a cubic spline's knot) is
fine: the jerk then jumps by a finite amount, within its limit.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..interfaces import GeometricPath, TrajectoryLike, as_path, quintic_hermite_power
from .scale import unit_exponent

#: Relative position error of the quintic fit of a path that is not piecewise polynomial.
FIT_RTOL = 1e-10
#: Relative error of the fit's ``q''`` at the middle of every piece (of the largest ``|q''|``).
FIT_DD_RTOL = 1e-6
#: A jump of ``q''`` at a knot above this (relative to the path's ``q''`` size) is refused.
JUMP_RTOL = 1e-6
#: Most fit pieces.
FIT_MAX = 1 << 15


# --- polynomial helpers ------------------------------------------------------------------


def _as3(c: np.ndarray) -> np.ndarray:
    """PPoly coefficients ``(k + 1, m, ...)`` as ``(k + 1, m, n)``."""
    c = np.asarray(c, dtype=float)
    return c.reshape(c.shape[0], c.shape[1], -1)


def _taylor(c: np.ndarray, x: np.ndarray, piece: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Ascending Taylor coefficients ``(k + 1, P, n)`` at ``s`` of the polynomial of piece ``piece``.

    ``c`` is ``(k + 1, m, n)``, highest power first, in ``s - x[piece]``.
    """
    k = c.shape[0] - 1
    a = c[::-1][:, piece]  # ascending, (k + 1, P, n)
    dx = (s - x[piece])[:, None]
    out = np.zeros_like(a)
    for r in range(k + 1):
        acc = np.zeros_like(a[0])
        for d in range(k, r - 1, -1):  # Horner in dx for sum_d a_d C(d, r) dx^(d - r)
            acc = acc * dx + a[d] * math.comb(d, r)
        out[r] = acc
    return out


def _bernstein_max(asc: np.ndarray, h: np.ndarray) -> np.ndarray:
    """An upper bound of ``|p|`` on ``[0, h]`` from ascending Taylor coefficients (the largest Bernstein coefficient)."""
    k = asc.shape[0] - 1
    beta = asc * (h[None, :] ** np.arange(k + 1)[:, None])[:, :, None]
    conv = np.array([[math.comb(i, r) / math.comb(k, r) if r <= i else 0.0 for r in range(k + 1)]
                     for i in range(k + 1)])
    return np.abs(np.tensordot(conv, beta, axes=1)).max(axis=0)


def _piece_index(x: np.ndarray, s: np.ndarray) -> np.ndarray:
    return np.clip(np.searchsorted(x, s, side="right") - 1, 0, x.size - 2)


@dataclass(frozen=True)
class _PathPolys:
    """The path's pieces and their first four derivatives (each ``(k + 1, m, n)``, on knots ``x``)."""

    x: np.ndarray
    c: tuple  # q, q', q'', q''', q''''
    fit_error: float
    source: str
    end: np.ndarray | None = None  # the path's own q at x[-1] (n,): where the motion ends, to the bit
    #: the units of the pieces (:class:`armtraj.timing.scale.MotionUnits`): ``s = 2**s_exp sigma``, joint ``i`` in
    #: units of ``2**q_exp[i]`` (a fit of a path far from the scale of 1 is made in units near it)
    s_exp: int = 0
    q_exp: Any = 0

    @property
    def n(self) -> int:
        return self.c[0].shape[2]

    def at(self, s: np.ndarray, order: int, piece: np.ndarray | None = None) -> np.ndarray:
        """``d^order q / ds^order`` at ``s`` ``(P,)``: ``(P, n)``, on ``piece`` (default: the one to the right at a knot)."""
        piece = _piece_index(self.x, s) if piece is None else piece
        c = self.c[order][:, piece]
        dx = (s - self.x[piece])[:, None]
        acc = c[0].copy()
        for row in c[1:]:  # Horner, highest power first
            acc = acc * dx + row
        if order == 0 and self.end is not None:  # the last piece at its right end rounds: the path's own end there
            acc[s == self.x[-1]] = self.end
        return acc

    def scaled(self, s_exp: int, q_exp: np.ndarray) -> "_PathPolys":
        """The same pieces in the units ``s = 2**s_exp sigma``, joint ``i`` in ``2**q_exp[i]``
        (:class:`armtraj.timing.scale.MotionUnits`), exactly: with ``ds``, ``dq`` the changes of the exponents,
        the power ``p`` of the ``r``-th derivative's pieces gains ``2**(ds (p + r) - dq_i)``."""
        ds, dq = s_exp - self.s_exp, np.asarray(q_exp, dtype=int) - self.q_exp
        if ds == 0 and not np.any(dq):
            return self
        dq = np.broadcast_to(dq, (self.n,))
        cs = []
        with np.errstate(under="ignore"):
            for r, c in enumerate(self.c):
                powers = np.arange(c.shape[0] - 1, -1, -1) + r
                cs.append(np.ldexp(c, (ds * powers)[:, None, None] - dq[None, None, :]))
            end = None if self.end is None else np.ldexp(self.end, -dq)
        return _PathPolys(np.ldexp(self.x, -ds), tuple(cs), self.fit_error, self.source, end, s_exp, dq + self.q_exp)

    def log2_rates(self) -> tuple[float, np.ndarray, np.ndarray]:
        """``log2`` of the parameter span and of upper bounds of ``|q'|``, ``|q''|`` per joint ``(n,)`` over the
        path (``-inf`` for 0), in the caller's units."""
        q1, q2 = self.bounds(self.x[:-1], self.x[1:], (1, 2))
        with np.errstate(divide="ignore"):
            l1, l2 = np.log2(q1.max(axis=0)), np.log2(q2.max(axis=0))
        ls = math.log2(self.x[-1] - self.x[0]) + self.s_exp
        return ls, l1 + self.q_exp - self.s_exp, l2 + self.q_exp - 2 * self.s_exp

    def bounds(self, sa: np.ndarray, sb: np.ndarray, orders: tuple) -> list:
        """Upper bounds of ``|q^(k)|`` over ``[sa, sb]`` per interval and axis, ``(K, n)`` for each order."""
        lo_s, hi_s = np.minimum(sa, sb), np.maximum(sa, sb)
        i0 = _piece_index(self.x, lo_s)
        i1 = np.maximum(np.clip(np.searchsorted(self.x, hi_s, side="left") - 1, 0, self.x.size - 2), i0)
        counts = i1 - i0 + 1
        owner = np.repeat(np.arange(lo_s.size), counts)
        start = np.cumsum(counts) - counts
        piece = i0[owner] + np.arange(owner.size) - start[owner]
        a = np.clip(lo_s[owner], self.x[piece], self.x[piece + 1])
        b = np.clip(hi_s[owner], a, self.x[piece + 1])
        first = min(orders)
        asc = _taylor(self.c[first], self.x, piece, a)
        out = []
        for k in range(first, max(orders) + 1):
            if k > first:  # the next derivative's Taylor coefficients at a: r b_r, shifted down
                asc = asc[1:] * np.arange(1, asc.shape[0], dtype=float)[:, None, None] if asc.shape[0] > 1 \
                    else np.zeros_like(asc)
            if k in orders:
                out.append(np.maximum.reduceat(_bernstein_max(asc, b - a), start, axis=0))
        return out


def _derivatives(c: np.ndarray) -> tuple:
    """``c`` ``(k + 1, m, n)`` and its first four derivatives (zero once the degree is exhausted)."""
    out = [c]
    for _ in range(4):
        cur = out[-1]
        k = cur.shape[0] - 1
        out.append(cur[:-1] * np.arange(k, 0, -1.0)[:, None, None] if k else np.zeros_like(cur))
    return tuple(out)


# --- the path as exact polynomial pieces -------------------------------------------------


def _exact_pieces(path: Any):
    """``(x, c)`` of the path's own exact piecewise polynomial, or None."""
    from scipy.interpolate import BPoly, PPoly

    obj = path
    if isinstance(obj, TrajectoryLike):
        pp = obj.to_ppoly()
        if not getattr(pp, "exact", False):
            return None
        obj = pp
    if isinstance(obj, BPoly):
        obj = PPoly.from_bernstein_basis(obj)
    if isinstance(obj, PPoly):
        return np.asarray(obj.x, dtype=float), _as3(obj.c)
    return None


def _check_jumps(x: np.ndarray, left: np.ndarray, right: np.ndarray, scale: float, name: str) -> None:
    """Refuse a jump of ``q''`` at an interior knot (``left``, ``right``: ``(K, n)`` its two sides)."""
    jump = np.abs(right - left)
    if jump.size == 0:
        return
    k, j = np.unravel_index(int(np.argmax(jump)), jump.shape)
    if jump[k, j] > JUMP_RTOL * scale:
        raise ValueError(
            f"{name}: q'' jumps at the knot s = {x[k]:.9g} (joint {j}: from {left[k, j]:.6g} to {right[k, j]:.6g}); "
            f"a finite jerk would need the motion to stop there. Time the pieces on either side separately "
            f"(rest to rest) and concatenate them, or use a curvature-continuous path "
            f"(armtraj.blend.blend_through(points, d, kind=\"smooth\"), armtraj.spline_through)"
        )


def _fit_pieces(path: GeometricPath, name: str):
    """The quintic Hermite interpolant of ``path`` (``q, q', q''`` at nodes), refined until it is close."""
    from scipy.interpolate import PPoly

    s0, sf = float(path.t0), float(path.tf)
    knots = path.breakpoints
    knots = np.array([s0, sf]) if knots is None else np.unique(np.asarray(knots, dtype=float))
    span = sf - s0
    inner = knots[1:-1]
    if inner.size:  # a jump of q'' stays as the two sides close in (at reach, then reach / 100); a slope does not
        # each side read within a quarter of the gap to the next knot: a 1e-6 rad step blended next to the end of a
        # piece puts a knot 9e-7 of the span from it, and 1e-6 of the span stepped past the end (a ValueError) or
        # across the next knot (the sides of another knot)
        gap = np.minimum(np.diff(knots)[:-1], np.diff(knots)[1:])
        reach = np.minimum(1e-6 * span, 0.25 * gap)
        sides = [[np.asarray(path.evaluate(inner + sign * d * reach)[2], dtype=float).reshape(inner.size, -1)
                  for sign in (-1.0, 1.0)] for d in (1.0, 1e-2)]
        far, near = (np.abs(b - a) for a, b in sides)
        stays = near > 0.5 * far
        probe = np.asarray(path.evaluate(np.linspace(s0, sf, 257))[2], dtype=float)
        _check_jumps(inner, np.where(stays, sides[1][0], 0.0), np.where(stays, sides[1][1], 0.0),
                     max(float(np.abs(probe).max()), 1e-300), name)
    per = max(1, -(-64 // (knots.size - 1)))
    e_s = e_q = None
    while True:
        s = np.unique(np.concatenate([np.linspace(a, b, per + 1) for a, b in zip(knots[:-1], knots[1:])]))
        q, dq, ddq = (np.asarray(v, dtype=float).reshape(s.size, -1) for v in path.evaluate(s))
        if e_s is None:  # the fit's units (powers of 2, exact): a quintic's h^5 leaves the floats from about 1e+-61
            e_s = unit_exponent(math.log2(span))
            e_q = unit_exponent(math.log2(max(float(np.abs(q).max()), float(np.ptp(q, axis=0).max()), 1e-300)))
        with np.errstate(under="ignore"):
            sn, mid = np.ldexp(s, -e_s), np.ldexp(0.5 * (s[:-1] + s[1:]), -e_s)
            q, dq, ddq = np.ldexp(q, -e_q), np.ldexp(dq, e_s - e_q), np.ldexp(ddq, 2 * e_s - e_q)
            pp = PPoly(quintic_hermite_power(sn, q, dq, ddq), sn)  # from each piece's rise: q'' of short pieces kept
            qm, _, ddqm = (np.asarray(v, dtype=float).reshape(mid.size, -1)
                           for v in path.evaluate(np.ldexp(mid, e_s)))
            qm, ddqm = np.ldexp(qm, -e_q), np.ldexp(ddqm, 2 * e_s - e_q)
        err = float(np.abs(pp(mid) - qm).max())
        err_dd = float(np.abs(pp(mid, 2) - ddqm).max())
        size = max(float(np.abs(q).max()), float(np.ptp(q, axis=0).max()), 1e-300)
        dd_size = max(float(np.abs(ddq).max()), size / math.ldexp(span, -e_s) ** 2)
        if err <= FIT_RTOL * size and err_dd <= FIT_DD_RTOL * dd_size:
            return np.asarray(pp.x, dtype=float), _as3(pp.c), math.ldexp(err, e_q), e_s, e_q
        if 2 * (s.size - 1) > FIT_MAX:
            raise ValueError(
                f"{name} could not be followed by {FIT_MAX} quintic pieces within {FIT_RTOL:g} of its size "
                f"(q error {err:.3g}, q'' error {err_dd:.3g}): its q'' may jump at a knot it does not name in "
                f"breakpoints; name its knots or time the pieces separately"
            )
        per *= 2


def _path_polys(path: Any, name: str = "path") -> _PathPolys:
    """The path as exact polynomial pieces (its own, or a checked quintic fit), derivatives included."""
    exact = _exact_pieces(path)
    e_s = e_q = 0
    if exact is not None:
        x, c = exact
        fit_error, source = 0.0, "exact"
    else:
        x, c, fit_error, e_s, e_q = _fit_pieces(as_path(path, name), name)
        source = "quintic fit"
    cs = _derivatives(c)
    if x.size > 2:  # the two sides of q'' at the interior knots
        inner = np.arange(1, x.size - 1)
        left = _taylor(cs[2], x, inner - 1, x[inner])[0]
        right = cs[2][-1, inner]
        ends = _taylor(cs[2], x, np.arange(x.size - 1), x[:-1])[0]
        scale = max(float(np.abs(ends).max()), float(np.abs(cs[1][-1]).max()) / (x[-1] - x[0]), 1e-300)
        _check_jumps(x[inner], left, right, scale, name)
    end = np.asarray(as_path(path, name).evaluate(np.ldexp(x[-1:], e_s))[0], dtype=float).reshape(-1)
    with np.errstate(under="ignore"):
        end = np.ldexp(end, -e_q)
    return _PathPolys(x, cs, fit_error, source, end, e_s, np.full(end.size, e_q))



def _as_scipy(polys: _PathPolys) -> Any:
    """The path pieces as a scipy ``PPoly`` (what :func:`armtraj.time_optimal` times)."""
    from scipy.interpolate import PPoly

    return PPoly(polys.c[0], polys.x)
