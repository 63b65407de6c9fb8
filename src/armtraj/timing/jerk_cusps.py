"""Jerk-limited timing along a path with cusps: split where ``q'`` jumps, each piece from rest to rest, joined.

At a cusp (a full reversal of the waypoints, a corner that cannot be blended) the
path's tangent ``q'`` jumps, so the joint velocity ``q' s'`` is continuous only at
rest: every motion stops there (the jerk-unlimited timing does so by its velocity
cap, :data:`armtraj.timing.problem.CUSP_RTOL`). The jerk-limited timing starts and
ends at rest anyway, so :func:`cusp_pieces` splits the path at its cusps,
:func:`armtraj.timing.jerk.time_optimal_jerk` times each piece, and
:class:`JerkJoined` runs them one after the other.

The cusps are the path's own where it names them (:attr:`armtraj.blend.BlendedPath.cusps`,
split by :meth:`~armtraj.blend.BlendedPath.pieces` with exact sides), else its knots
(a piecewise polynomial's, a path's ``breakpoints``, or those the timing's knot
detection finds on the samples, :func:`armtraj.timing.knots.detect_knots`) whose two
sides disagree in ``q'`` by more than ``CUSP_RTOL`` of the path's largest ``|q'|``
(:func:`armtraj.timing.problem.cusps`, the same test).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..interfaces import FIT_RTOL, GeometricPath, TrajectoryLike, as_path
from .jerk_path import _derivatives, _exact_pieces, _taylor
from .problem import cusps

__all__ = ["JerkJoined"]

#: The stated error of a jerk-limited motion's fitted ``to_ppoly`` is at least this many ulps of its size.
FIT_ULPS = 64


def rounded_fit(motion: TrajectoryLike, rtol: float) -> Any:
    """:meth:`armtraj.interfaces.TrajectoryLike.to_ppoly` of ``motion``, its stated ``fit_error`` at least
    ``FIT_ULPS`` ulps of the motion's size: the law's pieces are so short that the fit's own error falls below
    the rounding of evaluating its pieces, which the check points do not see."""
    pp = TrajectoryLike.to_ppoly(motion, rtol)
    q = pp(pp.x)
    size = max(float(np.abs(q).max()), float(np.ptp(q, axis=0).max()))
    pp.fit_error = max(pp.fit_error, FIT_ULPS * np.finfo(float).eps * size)
    return pp

#: A knot's two sides are read this far from it (relative to the path's parameter span) on a path that is
#: not piecewise polynomial.
SIDE_RTOL = 1e-9
#: Samples of the probe grid on which knots are looked for where the path names none.
PROBE = 257


class _Between(GeometricPath):
    """``path`` on ``[a, b]``, read a few ulps inside the ends (a cusp's own side), its knots inside kept."""

    def __init__(self, path: GeometricPath, a: float, b: float):
        self._path, self._a, self._b = path, float(a), float(b)
        self._eps = 8 * np.spacing(max(abs(self._a), abs(self._b), self._b - self._a))  # a few ulps: this side

    t0 = property(lambda self: self._a)
    tf = property(lambda self: self._b)
    n_axes = property(lambda self: self._path.n_axes)

    @property
    def breakpoints(self) -> np.ndarray:
        knots = self._path.breakpoints
        inner = np.zeros(0) if knots is None else np.asarray(knots, dtype=float)
        inner = inner[(inner > self._a + self._eps) & (inner < self._b - self._eps)]
        return np.concatenate([[self._a], inner, [self._b]])

    def evaluate(self, s: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s = np.asarray(s, dtype=float)
        return self._path.evaluate(np.clip(s, self._a + self._eps, self._b - self._eps))


def _exact_split(x: np.ndarray, c: np.ndarray) -> list:
    """The exact pieces ``(x, c)`` split at the knots where ``q'`` jumps, as scipy ``PPoly`` paths."""
    from scipy.interpolate import PPoly

    if x.size <= 2:
        return [PPoly(c, x)]
    d1 = _derivatives(c)[1]
    inner = np.arange(1, x.size - 1)
    left = _taylor(d1, x, inner - 1, x[inner])[0]
    right = d1[-1, inner]
    piece = np.repeat(np.arange(x.size - 1), 5)  # the scale: q' at five points of every piece
    at = x[piece] + np.tile(np.linspace(0.0, 1.0, 5), x.size - 1) * np.diff(x)[piece]
    cut = inner[cusps(left, right, _taylor(d1, x, piece, at)[0])]
    bounds = np.concatenate([[0], cut, [x.size - 1]])
    return [PPoly(c[:, a:b], x[a : b + 1]) for a, b in zip(bounds[:-1], bounds[1:])]


def _found_knots(path: GeometricPath) -> np.ndarray:
    """The knots the timing's detection finds on a path that names none (inside ``(t0, tf)``)."""
    from .problem import build_problem

    probe = np.linspace(path.t0, path.tf, PROBE)
    probe[-1] = path.tf
    ones = np.ones(path.n_axes)
    P = build_problem(path, probe, ones, ones)
    return np.zeros(0) if P.knots is None else np.asarray(P.knots, dtype=float)


def cusp_pieces(path: Any, name: str = "path") -> list:
    """The path split at its cusps (module docstring): a list of paths, one if it has none.

    Parameters
    ----------
    path : GeometricPath, scipy PPoly/BPoly/CubicSpline, TrajectoryLike or toppra path
        The joint path ``q(s)``.
    name : str
        The argument's name in error messages.

    Returns
    -------
    list
        The pieces in order, each without a cusp: the path itself where it has
        none; a :class:`armtraj.blend.BlendedPath`'s :meth:`pieces`; exact
        ``PPoly`` pieces of a piecewise polynomial; else the path read between
        its cusps.

    Examples
    --------
    >>> import armtraj
    >>> from armtraj.timing.jerk_cusps import cusp_pieces
    >>> path = armtraj.blend_through([[0.0, 0.0], [1.0, 0.0], [0.0, 0.0]], 0.1, kind="smooth")
    >>> [round(p.length, 6) for p in cusp_pieces(path)]
    [1.0, 1.0]
    """
    if hasattr(path, "cusps") and callable(getattr(path, "pieces", None)):
        return list(path.pieces()) if np.size(path.cusps) else [path]
    exact = _exact_pieces(path)
    if exact is not None:
        parts = _exact_split(*exact)
        return [path] if len(parts) == 1 else parts
    p = as_path(path, name)
    span = p.tf - p.t0
    knots = p.breakpoints
    inner = _found_knots(p) if knots is None else np.asarray(knots, dtype=float)
    inner = np.unique(inner[(inner > p.t0 + 2 * SIDE_RTOL * span) & (inner < p.tf - 2 * SIDE_RTOL * span)])
    if inner.size == 0:
        return [path]
    d = SIDE_RTOL * span
    left, right = (np.asarray(p.evaluate(inner + sign * d)[1], dtype=float).reshape(inner.size, -1)
                   for sign in (-1.0, 1.0))
    probe = np.asarray(p.evaluate(np.linspace(p.t0, p.tf, PROBE))[1], dtype=float).reshape(PROBE, -1)
    cut = inner[cusps(left, right, np.concatenate([probe, left, right]))]
    if cut.size == 0:
        return [path]
    ends = np.concatenate([[p.t0], cut, [p.tf]])
    return [_Between(p, a, b) for a, b in zip(ends[:-1], ends[1:])]


class JerkJoined(TrajectoryLike):
    """Jerk-limited motions along the pieces of a path split at its cusps, run one after the other.

    Each part (a :class:`armtraj.timing.jerk.JerkLimited`) starts and ends at
    rest, so the joined motion is continuous in position, velocity and
    acceleration, and its jerk is each part's (within ``jmax``). A motion in time
    (:class:`armtraj.interfaces.TrajectoryLike`): ``evaluate``, :meth:`jerk`,
    :meth:`s`, ``breakpoints``, ``at_rate``, ``to_ppoly`` (a fit), ``plot``, and
    :func:`armtraj.concatenate` takes it.

    Attributes
    ----------
    path : object
        The path as given.
    parts : tuple of JerkLimited
        The motions along the pieces, in order.
    offsets : ndarray (k + 1,)
        The times (s) at which each part starts, and the end.
    vmax, amax, jmax : ndarray (n,)
        The limits.
    info : dict
        ``jerk_unlimited_duration`` (the sum over the pieces, s), ``peak_bounds``
        (the largest bound of velocity, acceleration and jerk over their limits
        over every part, each <= 1), ``cusps`` (the times, s, at which the motion
        stops at a cusp), ``parts`` (how many).
    """

    method = "time_optimal_jerk"

    def __init__(self, path: Any, parts: list):
        self.path = path
        self.parts = tuple(parts)
        self.offsets = np.concatenate([[0.0], np.cumsum([p.tf for p in self.parts])])
        first = self.parts[0]
        self.vmax, self.amax, self.jmax = first.vmax, first.amax, first.jmax
        self.info = {"jerk_unlimited_duration": float(sum(p.info["jerk_unlimited_duration"] for p in self.parts)),
                     "peak_bounds": np.max([p.info["peak_bounds"] for p in self.parts], axis=0),
                     "cusps": self.offsets[1:-1].copy(), "parts": len(self.parts)}

    @property
    def t0(self) -> float:
        return 0.0

    @property
    def tf(self) -> float:
        return float(self.offsets[-1])

    @property
    def n_axes(self) -> int:
        return self.parts[0].n_axes

    @property
    def breakpoints(self) -> np.ndarray:
        """The parts' law breakpoints, shifted to the joined time (s)."""
        return np.unique(np.concatenate([p.breakpoints + o for p, o in zip(self.parts, self.offsets)]))

    def _each(self, t: npt.ArrayLike, fn) -> tuple:
        t = _validate.times_within(t, self.tf, 1e-12 * max(self.tf, 1e-300))
        t1 = np.atleast_1d(t)
        k = np.clip(np.searchsorted(self.offsets, t1, side="right") - 1, 0, len(self.parts) - 1)
        out = None
        for i, part in enumerate(self.parts):
            sel = np.flatnonzero(k == i)
            if not sel.size:
                continue
            vals = fn(part, np.clip(t1[sel] - self.offsets[i], 0.0, part.tf))
            if out is None:
                out = [np.empty((t1.size,) + v.shape[1:]) for v in vals]
            for o, v in zip(out, vals):
                o[sel] = v
        return tuple(out) if t.ndim else tuple(o[0] for o in out)

    def evaluate(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        (q, qd, qdd) : ndarray, shape (N, n_axes), or (n_axes,) for a scalar ``t``
        """
        return self._each(t, lambda p, u: p.evaluate(u))

    def jerk(self, t: npt.ArrayLike) -> np.ndarray:
        """Joint jerk at ``t`` (each part's ``q' s''' + 3 q'' s' s'' + q''' s'^3``).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        ndarray, shape (N, n_axes), or (n_axes,) for a scalar ``t``
        """
        return self._each(t, lambda p, u: (p.jerk(u),))[0]

    def s(self, t: npt.ArrayLike) -> np.ndarray:
        """``(s, s', s'', s''')`` at ``t``: the path parameter of the part running at ``t`` and its rates.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        ndarray, shape (4, N), or (4,) for a scalar ``t``
        """
        out = self._each(t, lambda p, u: (p.s(u).T,))[0]
        return out.T

    def to_ppoly(self, rtol: float = FIT_RTOL) -> Any:
        """A quintic fit of the motion (:meth:`armtraj.interfaces.TrajectoryLike.to_ppoly`), its stated error at
        least ``FIT_ULPS`` ulps of the motion's size.

        Parameters
        ----------
        rtol : float
            Relative error allowed, > 0.

        Returns
        -------
        scipy.interpolate.PPoly
            ``fit_error`` the stated error, ``exact`` False.
        """
        return rounded_fit(self, rtol)

    def peak_bounds(self) -> np.ndarray:
        """The rigorous bounds of velocity, acceleration and jerk over their limits, recomputed on every part.

        Returns
        -------
        ndarray, shape (3,)
            The largest ratio of each kind over the whole motion; each <= 1.
        """
        return np.max([p.peak_bounds() for p in self.parts], axis=0)
