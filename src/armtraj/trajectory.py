"""Piecewise-polynomial trajectories: cubic, quintic and LSPB (paper Sec. IV).

The same functions serve joint space and task space: ``p0``/``pf`` are joint
vectors or end-effector points. Coefficients are the lambdified SymPy
solutions of :mod:`armtraj.symbolic`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache
from math import comb

import numpy as np
import sympy as sp

from . import _validate
from . import symbolic as S

__all__ = ["Segment", "Trajectory", "cubic", "quintic", "lspb", "lspb_with_blend", "shift_coeffs", "piecewise"]

#: Relative slack (of the duration) allowed when evaluating at the end times.
TIME_TOL = 1e-9


def shift_coeffs(coeffs: np.ndarray, delta: float) -> np.ndarray:
    """Coefficients (highest power first, last axis) of ``s -> p(s + delta)``.

    A Taylor shift by one matrix product: with coefficients lowest power first,
    ``a'_k = sum_{j >= k} C(j, k) delta^(j - k) a_j``.

    >>> shift_coeffs(np.array([1.0, 0.0, 0.0]), 2.0)   # (s + 2)^2
    array([1., 4., 4.])
    """
    c = np.asarray(coeffs, dtype=float)
    if delta == 0:
        return c.copy()
    binom, power = _shift_tables(c.shape[-1])
    shift = np.where(power >= 0, binom * float(delta) ** np.maximum(power, 0), 0.0)
    return (c[..., ::-1] @ shift)[..., ::-1]  # a' = a @ M, lowest power first


@lru_cache(maxsize=None)
def _shift_tables(n):
    """``C(j, k)`` and ``j - k`` for ``j, k < n`` (negative where ``j < k``)."""
    j, k = np.meshgrid(np.arange(n), np.arange(n), indexing="ij")
    binom = np.array([[float(comb(a, b)) if a >= b else 0.0 for b in range(n)] for a in range(n)])
    return binom, j - k


def _derivative_coeffs(coeffs: np.ndarray) -> np.ndarray:
    """Coefficients of the derivative, same length (leading zero), highest power first."""
    n = coeffs.shape[-1]
    powers = np.arange(n - 1, 0, -1, dtype=float)
    d = coeffs[..., :-1] * powers
    return np.concatenate([np.zeros(coeffs.shape[:-1] + (1,)), d], axis=-1)


@dataclass(frozen=True, eq=False)
class Segment:
    """One polynomial piece for all axes on ``[t_start, t_end]``.

    ``coeffs`` is ``(n_axes, degree + 1)``, highest power first, in absolute
    time ``t`` (the form the paper prints); ``local`` is the same polynomial in
    ``tau = t - t_start``, which is what :class:`Trajectory` evaluates.
    """

    t_start: float
    t_end: float
    coeffs: np.ndarray
    local: np.ndarray = field(default=None, repr=False)

    def __post_init__(self):
        coeffs = np.atleast_2d(np.asarray(self.coeffs, dtype=float))
        if coeffs.ndim != 2:
            raise ValueError(f"coeffs must have shape (n_axes, degree + 1), got shape {coeffs.shape}")
        _validate.finite(coeffs, "coeffs")
        object.__setattr__(self, "coeffs", coeffs)
        if self.local is None:  # given in absolute time only: derive the local form
            object.__setattr__(self, "local", shift_coeffs(coeffs, float(self.t_start)))

    @classmethod
    def from_relative(cls, t_start, t_end, rel, origin):
        """Build from coefficients in ``r = t - origin`` (highest power first)."""
        rel = np.atleast_2d(np.asarray(rel, dtype=float))
        return cls(float(t_start), float(t_end), shift_coeffs(rel, -origin), shift_coeffs(rel, t_start - origin))

    @property
    def degree(self) -> int:
        return self.coeffs.shape[-1] - 1


def _trim(c):
    """Drop leading all-zero columns of ``(n_axes, deg + 1)`` coefficients (keep one)."""
    nz = np.flatnonzero(np.any(c != 0, axis=0))
    return np.ascontiguousarray(c[:, nz[0]:] if nz.size else c[:, -1:])


def _horner_into(out, coeffs, tau):
    """``out[i] = sum_j coeffs[i, j] tau^(deg - j)`` in place; ``out`` ``(n_axes, N)``."""
    if coeffs.shape[1] == 1:
        out[...] = coeffs[:, :1]
        return out
    np.multiply(tau, coeffs[:, :1], out=out)
    out += coeffs[:, 1:2]
    for j in range(2, coeffs.shape[1]):
        out *= tau
        out += coeffs[:, j : j + 1]
    return out


@dataclass(frozen=True, eq=False)
class Trajectory:
    """A piecewise-polynomial trajectory ``p(t)`` of ``n_axes`` axes.

    ``traj(t)`` gives positions ``(len(t), n_axes)`` (``(n_axes,)`` for scalar
    ``t``); :meth:`evaluate` gives ``(position, velocity, acceleration)``.
    Units are those of the points (m or rad) and seconds.
    ``method`` names the generator; ``info`` holds its parameters
    (e.g. ``blend_time`` for LSPB).

    >>> traj = cubic([0.0], [1.0], tf=2.0)
    >>> traj.segments[0].coeffs
    array([[-0.25,  0.75,  0.  ,  0.  ]])
    >>> p, v, a = traj.evaluate([0.0, 1.0, 2.0])
    >>> p[:, 0].tolist(), v[:, 0].tolist()
    ([0.0, 0.5, 1.0], [0.0, 0.75, 0.0])
    """

    segments: tuple[Segment, ...]
    method: str = "piecewise"
    info: dict = field(default_factory=dict)

    def __post_init__(self):
        if not self.segments:
            raise ValueError("a trajectory needs at least one segment")
        for prev, nxt in zip(self.segments, self.segments[1:]):
            if nxt.t_start != prev.t_end or not nxt.t_end > nxt.t_start:
                raise ValueError(
                    f"segments must be contiguous and of positive duration, got [{prev.t_start:g}, {prev.t_end!r}] "
                    f"followed by [{nxt.t_start!r}, {nxt.t_end:g}]"
                )
        # per derivative order (0..3), per segment: local coefficients with leading
        # all-zero columns dropped, so Horner runs over each polynomial's true degree
        orders = []
        current = [s.local for s in self.segments]
        for _ in range(4):  # position, velocity, acceleration, jerk
            orders.append(tuple(_trim(c) for c in current))
            current = [_derivative_coeffs(c) for c in current]
        object.__setattr__(self, "_local", tuple(orders))
        object.__setattr__(self, "_starts", np.array([s.t_start for s in self.segments]))

    @property
    def t0(self) -> float:
        return self.segments[0].t_start

    @property
    def tf(self) -> float:
        return self.segments[-1].t_end

    @property
    def n_axes(self) -> int:
        return self.segments[0].coeffs.shape[0]

    @property
    def breakpoints(self) -> np.ndarray:
        """``[t0, t_1, ..., tf]``: where the segments meet."""
        return np.append(self._starts, self.tf)

    def _times(self, t):
        """``(t, is_sorted)`` after checking shape, finiteness and the time span."""
        t = np.asarray(t, dtype=float)
        if t.ndim > 1:
            raise ValueError(f"t must be a scalar or 1-D, got shape {t.shape}")
        # sorted times (the usual case) need no full passes: a NaN anywhere breaks the
        # ordering test, and an inf can only sit at an end
        is_sorted = t.ndim == 1 and t.size > 1 and bool(np.all(t[1:] >= t[:-1]))
        if t.size:
            if is_sorted:
                _validate.finite(t[[0, -1]], "t")
                lo, hi = t[0], t[-1]
            else:
                _validate.finite(t, "t")
                lo, hi = t.min(), t.max()
            slack = TIME_TOL * max(self.tf - self.t0, 1.0)
            if lo < self.t0 - slack or hi > self.tf + slack:
                raise ValueError(
                    f"t must lie in [t0, tf] = [{self.t0:g}, {self.tf:g}] s, got values in [{lo:g}, {hi:g}] s"
                )
        return t, is_sorted

    def _eval(self, t, which):
        """Derivatives ``which`` at ``t``: ``(N, n_axes)`` views of axis-major buffers.

        Each segment's samples are a contiguous slice when ``t`` is sorted (the
        usual case); Horner's rule then runs in place over those N samples with
        the coefficient column broadcast, the layout a hand-tuned numpy loop
        would use.
        """
        t, is_sorted = self._times(t)
        scalar = t.ndim == 0
        t1 = np.atleast_1d(t)
        out = [np.empty((self.n_axes, t1.size)) for _ in which]
        starts = self._starts
        if len(starts) == 1:
            pieces = [(slice(None), 0)]
        elif t1.size < 2 or is_sorted:
            cuts = np.searchsorted(t1, starts[1:], side="left")
            bounds = np.concatenate([[0], cuts, [t1.size]])
            pieces = [(slice(bounds[k], bounds[k + 1]), k) for k in range(len(starts)) if bounds[k + 1] > bounds[k]]
        else:
            idx = np.clip(np.searchsorted(starts, t1, side="right") - 1, 0, len(starts) - 1)
            pieces = [(np.flatnonzero(idx == k), k) for k in np.unique(idx)]
        for sel, k in pieces:
            tau = t1[sel] - starts[k] if starts[k] != 0 else t1[sel]
            for order, o in zip(which, out):
                if isinstance(sel, slice):
                    _horner_into(o[:, sel], self._local[order][k], tau)
                else:
                    o[:, sel] = _horner_into(np.empty((self.n_axes, tau.size)), self._local[order][k], tau)
        return [o[:, 0] for o in out] if scalar else [o.T for o in out]

    def __call__(self, t) -> np.ndarray:
        """Positions at times ``t`` (s): ``(len(t), n_axes)``, or ``(n_axes,)`` for scalar ``t``."""
        return self._eval(t, (0,))[0]

    def evaluate(self, t):
        """``(position, velocity, acceleration)`` at ``t``, each ``(len(t), n_axes)``."""
        return tuple(self._eval(t, (0, 1, 2)))

    def jerk(self, t) -> np.ndarray:
        """Third derivative at ``t``, ``(len(t), n_axes)``, one-sided at the segment joints."""
        return self._eval(t, (3,))[0]

    def sample(self, n: int = 501) -> np.ndarray:
        """``n`` equally spaced times from ``t0`` to ``tf`` (s)."""
        if int(n) < 2:
            raise ValueError(f"n must be >= 2, got {n}")
        return np.linspace(self.t0, self.tf, int(n))


def piecewise(pieces, method="piecewise", info=None) -> Trajectory:
    """Trajectory from ``[(t_start, t_end, rel_coeffs, origin), ...]`` (see :meth:`Segment.from_relative`)."""
    return Trajectory(tuple(Segment.from_relative(*p) for p in pieces), method, dict(info or {}))


# --- boundary checks shared by the generators ---


def _endpoints(p0, pf):
    p0 = np.atleast_1d(_validate.as_vectors(p0, "p0", width=None))
    pf = np.atleast_1d(_validate.as_vectors(pf, "pf", width=None))
    if p0.ndim != 1 or p0.shape != pf.shape:
        raise ValueError(f"p0 and pf must be 1-D of the same length, got shapes {p0.shape} and {pf.shape}")
    return p0, pf


def _times(t0, tf):
    t0 = _validate.scalar(t0, "t0")
    tf = _validate.scalar(tf, "tf")
    if not tf > t0:
        raise ValueError(f"tf must be greater than t0, got t0={t0:g} s, tf={tf:g} s")
    return t0, tf


def _boundary(value, name, n):
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} must be a scalar or have shape ({n},), got shape {arr.shape}")
    return _validate.finite(arr, name)


@lru_cache(maxsize=None)
def _numeric(name):
    """Lambdified SymPy solutions, in trajectory-relative time (t_s = 0)."""
    if name == "cubic":
        return sp.lambdify((S.tf, S.p0, S.pf, S.v0, S.vf), [c.subs(S.t0, 0) for c in S.cubic_solution()], cse=True)
    if name == "quintic":
        args = (S.tf, S.p0, S.pf, S.v0, S.vf, S.a0, S.af)
        return sp.lambdify(args, [c.subs(S.t0, 0) for c in S.quintic_solution()], cse=True)
    sol = S.lspb_solution()
    if name == "lspb_tb":
        return sp.lambdify((S.tf, S.p0, S.pf, S.V), sol["t_b"].subs(S.t0, 0), cse=True)
    if name == "lspb_V":
        return sp.lambdify((S.tf, S.p0, S.pf, S.tb), sol["V"].subs(S.t0, 0), cse=True)
    args = (S.tf, S.p0, S.pf, S.tb, S.V)
    return sp.lambdify(args, [[c.subs(S.t0, 0) for c in sol[k]] for k in ("blend1", "linear", "blend2")], cse=True)


def _stack(coeffs, n):
    """List of per-power arrays/scalars -> (n_axes, degree + 1)."""
    out = np.empty((n, len(coeffs)))
    for j, c in enumerate(coeffs):
        out[:, j] = c
    return out


def cubic(p0, pf, tf, t0=0.0, v0=0.0, vf=0.0) -> Trajectory:
    """Cubic from ``p0`` at ``t0`` to ``pf`` at ``tf`` with end velocities ``v0``, ``vf`` (paper Sec. IV).

    Coefficients solve the paper's constraint table
    (:func:`armtraj.symbolic.cubic_solution`).
    """
    p0, pf = _endpoints(p0, pf)
    t0, tf = _times(t0, tf)
    n = p0.size
    v0, vf = _boundary(v0, "v0", n), _boundary(vf, "vf", n)
    rel = _stack(_numeric("cubic")(tf - t0, p0, pf, v0, vf), n)
    return piecewise([(t0, tf, rel, t0)], "cubic", {})


def quintic(p0, pf, tf, t0=0.0, v0=0.0, vf=0.0, a0=0.0, af=0.0) -> Trajectory:
    """Quintic with end positions, velocities and accelerations (Spong Sec. 5.5)."""
    p0, pf = _endpoints(p0, pf)
    t0, tf = _times(t0, tf)
    n = p0.size
    bc = [_boundary(v, name, n) for v, name in ((v0, "v0"), (vf, "vf"), (a0, "a0"), (af, "af"))]
    rel = _stack(_numeric("quintic")(tf - t0, p0, pf, *bc), n)
    return piecewise([(t0, tf, rel, t0)], "quintic", {})


def lspb_blend_times(p0, pf, duration, vmax) -> np.ndarray:
    """Per-axis blend time of the paper's LSPB rule (Sec. IV-1).

    ``t_b = (p_s - p_f + V t_f) / V`` with ``V = sign(p_f - p_s) vmax``; where
    that exceeds half the duration (vmax too large for the distance, or an axis
    that does not move) the blend is triangular, ``t_b = t_f / 2``. Raises
    ``ValueError`` where vmax cannot cover the distance in time.
    """
    dist = pf - p0
    need = np.abs(dist) / duration
    bad = vmax <= need * (1 + 1e-12)
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        raise ValueError(
            f"vmax is too small on axis {i}: {vmax[i]:g} cannot cover |pf - p0| = {abs(dist[i]):g} in "
            f"{duration:g} s; the smallest feasible vmax is just above |pf - p0| / (tf - t0) = {need[i]:.6g} "
            f"(at that value the blends vanish and the acceleration is infinite)"
        )
    V = np.where(dist >= 0, vmax, -vmax)
    tb = np.asarray(_numeric("lspb_tb")(duration, p0, pf, V), dtype=float)
    return np.where((dist == 0) | (tb > duration / 2), duration / 2, tb)


def lspb(p0, pf, tf, vmax, t0=0.0) -> Trajectory:
    """Linear segment with parabolic blends from rest to rest (paper Sec. IV-1).

    ``vmax`` (scalar or per axis) gives each axis a blend time
    (:func:`lspb_blend_times`); the minimum over the axes is used for all of
    them, so a point-to-point path is a straight line in the planning space.
    ``info["blend_time"]`` is that ``t_b`` and ``info["velocity"]`` the cruise
    velocity of each axis.

    >>> traj = lspb([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5], tf=10, vmax=0.05)
    >>> round(traj.info["blend_time"], 12)
    2.0
    >>> np.round(traj.segments[0].coeffs, 5)
    array([[-0.0125 ,  0.     ,  0.2    ],
           [ 0.     ,  0.     ,  0.01   ],
           [-0.00625,  0.     ,  0.7    ]])
    """
    p0, pf = _endpoints(p0, pf)
    t0, tf = _times(t0, tf)
    n = p0.size
    vmax = _validate.per_axis(vmax, "vmax", n)
    T = tf - t0
    tb_axes = lspb_blend_times(p0, pf, T, vmax)
    tb = float(tb_axes.min())
    return lspb_with_blend(p0, pf, tf, tb, t0, info={"blend_times_per_axis": tb_axes})


def lspb_with_blend(p0, pf, tf, blend_time, t0=0.0, method="lspb", info=None) -> Trajectory:
    """Rest-to-rest LSPB with one given blend time for all axes (paper Sec. IV-1 pieces).

    The cruise velocity of each axis follows from the blend time
    (:func:`armtraj.symbolic.lspb_solution` ``"V"``); ``blend_time`` must lie
    in ``(0, (tf - t0) / 2]``, the upper end being the triangular profile.
    ``info`` gains ``blend_time`` and ``velocity``.
    """
    p0, pf = _endpoints(p0, pf)
    t0, tf = _times(t0, tf)
    n, T = p0.size, tf - t0
    tb = _validate.scalar(blend_time, "blend_time")
    if not 0 < tb <= T / 2 * (1 + TIME_TOL):
        raise ValueError(f"blend_time must lie in (0, (tf - t0)/2] = (0, {T / 2:g}] s, got {tb:g} s")
    tb = min(tb, T / 2)
    V = np.asarray(_numeric("lspb_V")(T, p0, pf, tb), dtype=float) * np.ones(n) + 0.0  # no -0.0 on still axes
    b1, lin, b2 = (_stack(c, n) for c in _numeric("lspb")(T, p0, pf, tb, V))
    end_blend1, start_blend2 = t0 + tb, tf - tb
    pieces = [(t0, end_blend1, b1, t0)]
    if T - 2 * tb > TIME_TOL * T:
        pieces.append((end_blend1, start_blend2, lin, t0))
    else:  # triangular: the blends meet, with no linear segment between them
        start_blend2 = end_blend1
    pieces.append((start_blend2, tf, b2, t0))
    return piecewise(pieces, method, {**(info or {}), "blend_time": tb, "velocity": V})
