"""Jerk-limited timing along a path: :func:`time_optimal_jerk` (issue 21, item 2).

Along a path ``q(s)`` timed by ``s(t)`` the joint rates are (primes: ``d/ds``,
the time derivatives of ``s`` written ``s', s'', s'''`` in the docstrings below
where the context says which)::

    qd   = q' sd
    qdd  = q' sdd + q'' sd^2
    qddd = q' sddd + 3 q'' sd sdd + q''' sd^3

The steps, one module each: the path as exact polynomial pieces with four
derivatives (:mod:`armtraj.timing.jerk_path`); the time law and rigorous bounds of
its joint rates (:mod:`armtraj.timing.jerk_bound`); the averaging, the local
tightening and the stretch (here); a path with cusps split and its pieces joined
(:mod:`armtraj.timing.jerk_cusps`).

**The method.** The jerk-unlimited optimum ``s*(t)`` (:func:`armtraj.time_optimal`,
TOPP-RA: piecewise constant ``s*''``) is averaged over a moving window of ``tau``
seconds, ``s~(t) = (1 / tau) int_{t - tau}^t s*(r) dr`` (``s*`` held at rest before
0 and after its end). Then ``s~'''(t) = (s*''(t) - s*''(t - tau)) / tau`` is
piecewise constant, ``s~`` is a piecewise cubic in time (built by integrating that
jerk from rest, so continuous in ``s, s', s''`` by construction), ``s~'`` and
``s~''`` are averages of ``s*'`` and ``s*''`` (never larger), and the motion takes
``tau`` longer. On a straight line this is exactly the time-optimal double S
(a trapezoidal speed averaged over ``tau = a / j`` is the S-curve whose every
phase is limited) whenever the line reaches its speed limit, and ``tau`` longer
than the trapezoid in general: the excess over the jerk-unlimited optimum falls
as ``1 / jmax``. ``tau`` is chosen (a few secant steps on ``1 / tau``) so that the
joint jerk bound is at its limit.

**Where the average exceeds a limit.** The average is taken at a shifted place on
the path, so it exceeds the velocity and acceleration limits where the limit
curve bends sharply: a spline's ends, where ``q' = 0`` and the jerk-unlimited law
gains its whole speed in one grid interval (averaged, the acceleration there
reaches about 1.5 times its limit: ``q'' s'^2`` arrives with ``q' s''`` on top);
where the law switches from braking to accelerating at a critical point. Two
remedies are tried and the faster result kept (``info["tightened_locally"]``):
(a) one uniform stretch of time, ``s(t) = s~(t / lam)``: velocities scale by
``1 / lam``, accelerations by ``1 / lam^2``, jerks by ``1 / lam^3``, so ``lam`` is
read off the bounds exactly; (b) first a local tightening: the jerk-unlimited problem is solved again (the
same grid and solver, :func:`armtraj.timing.refine.solve_and_tighten`) with the
velocity and acceleration limits lowered, by the excess found times
``LOCAL_OVERSHOOT``, on the grid intervals the averaging window reaches from every
time piece above a limit (a jerk above its limit by ``r`` lowers the acceleration
limits by ``r^-JERK_POWER``), and raised again towards the full limits where every
piece the window reaches stays below them; averaged again, a few rounds
(``info["local_rounds"]``, the fastest kept), then the stretch (a) for what is
left. The jerk-unlimited optimum under the lowered limits brakes and accelerates
at its (lowered) limits, so the slowing down stays within about a window of the
excess. ``info["least_fraction"]`` is the smallest fraction of a limit imposed.

Measured (``benchmarks/bench_blend.py --jerk``, seeded problems of 2-7 joints) at
``jmax = 1e3 amax / T``: 1.001-1.002 times the jerk-unlimited duration ``T`` on
straight lines, 1.003-1.004 on splines through 3-8 waypoints (1.004-1.010 with a
slowing down ramped in time before), 1.001-1.010 on smooth blends; the worst blend
nearly reverses (about 175 degrees) within a clothoid of 0.04 rad, where the jerk-unlimited
law rides the centripetal acceleration limit and the jerk limit itself binds.

**Where no limit binds the path acceleration** (a clamped spline's ends, ``q' = 0``) the jerk-unlimited law gains
its speed within one grid interval, ``s''`` growing with the grid; the window replays that jump ``tau`` later as a
jerk far above its limit. Where the motion takes more than ``CAP_WINDOWS`` windows longer than the jerk-unlimited
one, the law is then also timed with ``|s''|`` capped at each of ``CAP_FACTORS`` times its largest over the middle
of the motion, in every solve (``info["sdd_cap"]``), and the fastest kept: a finer grid no longer makes the motion
slower (helper C: 2.72 s on 60 points, 3.94 on 1000, 5.25 on the automatic grid; now 2.72, 2.76, 2.76), and helper
D's spline through 9 waypoints at ``jmax = 1e3 amax / T`` takes 1.0038 ``T`` (was 1.0196).

**Where the jerk binds alone** (a jerk limit far below ``amax / T``: the motion's acceleration stays below
``LOW_FRACTION`` of its limit) the jerk-unlimited law is solved again with the acceleration limits lowered to the
peak reached, and the faster result kept (a line at ``jmax = 0.1 amax / T`` took 2.7 times the S-curve, now 1.26).

**Units.** The law is built in the problem's own units (:func:`armtraj.timing.scale.motion_units`: the path
parameter, each joint and time rescaled by powers of 2, exactly, so that the path's extent and the squared path
speed the limits allow are near 1) and read back in the caller's at every evaluation; a path of 1e-300 or 1e300
with limits on any scale the floats hold is timed (the law's products such as ``q'''' s'^4`` overflowed in
seconds), a problem whose duration no float holds is refused naming the limit. The window ``tau`` is a multiple
of the jerk-unlimited duration with ``TAU_BITS`` significant bits and the stretch ``lam`` is rounded up to as
many: rounding, which differs with the units, moved both through the secant steps (durations 2e-12 apart in
units 1.5 times larger).

**The guarantee is structural** (:mod:`armtraj.timing.jerk_bound`): after the
stretch every rigorous per-piece bound of every joint's velocity, acceleration and
jerk is at most its limit; ``info["peak_bounds"]`` holds the three largest ratios
(<= 1).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..interfaces import FIT_RTOL, TrajectoryLike, as_path
from .jerk_bound import TIME_PIECES, _Bounds, _knot_times, _Law, _piece_bounds, _rates, _tight_bounds
from .jerk_cusps import JerkJoined, cusp_pieces, rounded_fit
from .jerk_path import _as_scipy, _path_polys, _PathPolys, _piece_index
from .scale import MotionUnits
from .solve import time_optimal

__all__ = ["JerkLimited", "JerkJoined", "time_optimal_jerk"]


# --- the average -------------------------------------------------------------------------


def _averaged(times: np.ndarray, u: np.ndarray, s0: float, tau: float) -> _Law:
    """The jerk-unlimited law (``s'' = u`` on ``[times_i, times_i+1]``) averaged over a window of ``tau`` s."""
    from scipy.interpolate import PPoly

    shifted = times + tau
    x = np.unique(np.concatenate([times, shifted]))
    # the jerk is the sum over the jumps du_i of s*'' (at times_i) of du_i / tau on [times_i, times_i + tau); each
    # ramp is divided by its own width in floats, w_i = shifted_i - times_i (exact), so that it adds du_i to s~''
    # exactly and the law ends at rest (at tau = 1e-9 of the duration the widths round by 2e-7 of tau: a line of
    # 1e90 at unit limits ended moving at 3e-8 of its speed). Each piece of x is read through the counts of jumps
    # and of ramp ends before it (x holds those times exactly: a piece a few ulps long takes its own side).
    du = np.diff(np.concatenate([[0.0], u, [0.0]]))
    w = shifted - times
    extra = np.concatenate([[0.0], np.cumsum(du * ((tau - w) / (w * tau)))])  # sum of du_i (1 / w_i - 1 / tau)
    started = np.searchsorted(times, x[:-1], side="right")
    ended = np.searchsorted(shifted, x[:-1], side="right")
    level = np.concatenate([[0.0], u, [0.0]])  # s*'' after k jumps
    jerk = (level[started] - level[ended]) / tau + (extra[started] - extra[ended])
    law = PPoly(jerk[None, :], x).antiderivative(3)
    c = np.array(law.c, dtype=float)
    c[-1] += s0
    return _Law(x, c)


def _law_for(times, u, s0, tau, polys, lim) -> tuple[_Law, _Bounds]:
    """The averaged law, split at the path's knots and to ``TIME_PIECES`` pieces, and its tight bounds."""
    law = _averaged(times, u, s0, tau)
    T = law.x[-1] - law.x[0]
    h = np.diff(law.x)
    per = np.maximum(1, np.ceil(h / (T / TIME_PIECES))).astype(int)
    if per.max() > 1:
        extra = np.concatenate([a + (b - a) * np.arange(1, k) / k for a, b, k in zip(law.x[:-1], law.x[1:], per)
                                if k > 1])
        law = law.split(extra)
    law = law.split(_knot_times(law, polys.x[1:-1]))
    return _tight_bounds(law, polys, lim)


# --- tau ---------------------------------------------------------------------------------

#: The jerk bound ``tau`` is chosen for (ratio to ``jmax``), a little below 1 so that the stretch is small.
TAU_TARGET = 0.999


def _next_tau(history: list) -> float | None:
    """The next window from ``(tau, jerk ratio)`` pairs: a secant step on ``1 / tau`` (ratio ~ a / tau + b)."""
    tau, r = history[-1]
    if len(history) == 1:
        return tau * r / TAU_TARGET
    (t0, r0), (t1, r1) = history[-2], history[-1]
    w0, w1 = 1 / t0, 1 / t1
    if w1 == w0:
        return None
    slope = (r1 - r0) / (w1 - w0)
    if not slope > 0:
        return tau * r / TAU_TARGET
    w = w1 + (TAU_TARGET - r1) / slope
    if not w > 0:  # the path's own jerk (q''' s'^3, 3 q'' s' s'') alone is above the limit: the stretch takes it
        return None
    return float(np.clip(1 / w, tau / 8, tau * 8))


def _choose_tau(grid: np.ndarray, x: np.ndarray, polys: _PathPolys, lim: np.ndarray) -> tuple:
    """The window ``tau`` whose law has its jerk bound near ``TAU_TARGET``: the law, its bounds, tau, the steps."""
    s0 = float(grid[0])
    times, u = _law_inputs(grid, x)
    tf = float(times[-1])
    tau = _snapped(_within(float(np.max(2 * lim[1] / lim[2])), tf), tf)
    history, best = [], None
    for step in range(8):
        law, b = _law_for(times, u, s0, tau, polys, lim)
        r = float(b.peaks[2])
        history.append((tau, r))
        cost = (law.x[-1] - law.x[0]) * max(1.0, *(b.peaks ** (1 / np.arange(1, 4))))
        if best is None or cost < best[0]:
            best = (cost, law, b, tau)
        if abs(r - TAU_TARGET) <= 1e-3:
            break
        nxt = _next_tau(history)
        if nxt is None or nxt > TAU_MAX * tf:
            break
        nxt = _snapped(_within(nxt, tf), tf)
        if nxt == tau:  # at the least window (a jerk limit far above what the path needs): no step left
            break
        tau = nxt
    return best[1], best[2], best[3], step + 1


#: The window stays within these multiples of the jerk-unlimited duration ``tf``: the ramps of the averaged law,
#: ``tau`` long at times up to ``tf``, round by up to ``2**-52 / TAU_MIN`` of ``tau`` (2e-10 here; at 1e-9 a line of
#: 1e90 at unit limits, whose window is that small, ended moving at 3e-8 of its speed), and a jerk limit that large
#: costs no more than a window of ``TAU_MIN tf``.
TAU_MIN, TAU_MAX = 1e-6, 10.0


def _within(tau: float, tf: float) -> float:
    return min(max(tau, TAU_MIN * tf), TAU_MAX * tf)


#: A window is a multiple of the jerk-unlimited duration ``tf`` with this many significant bits: the secant steps
#: amplify rounding (a problem in units 1.5 times larger took a window 1e-11 apart, its duration 2e-12); the same
#: problem in other units takes the same window, up to the rounding of ``tf`` itself.
TAU_BITS = 20


def _snapped(tau: float, tf: float) -> float:
    """``tau`` as ``tf`` times a ratio rounded to ``TAU_BITS`` significant bits."""
    m, e = math.frexp(tau / tf)
    return math.ldexp(round(math.ldexp(m, TAU_BITS)), e - TAU_BITS) * tf


def _rounded_up(lam: float) -> float:
    """``lam`` rounded up to ``TAU_BITS`` significant bits (a stretch at most ``2**-TAU_BITS`` longer): the
    bounds it is read from carry the law's rounding (1e-11 of the jerk bound), the duration then does not."""
    m, e = math.frexp(lam)
    return math.ldexp(math.ceil(math.ldexp(m, TAU_BITS)), e - TAU_BITS)


def _law_inputs(grid: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Grid times and constant ``s''`` per interval of the law with ``s'^2 = x`` at the grid points."""
    sd = np.sqrt(x)
    dt = 2 * np.diff(grid) / (sd[:-1] + sd[1:])
    return np.concatenate([[0.0], np.cumsum(dt)]), np.diff(x) / (2 * np.diff(grid))

# --- the local tightening ----------------------------------------------------------------

#: Rounds of local tightening at most; they stop once every bound is within ``LOCAL_RTOL`` of its limit
#: (the stretch takes the rest, costing at most about as much).
LOCAL_ROUNDS, LOCAL_RTOL = 6, 1e-4
#: A limit is lowered by this multiple of the excess found (the excess moves a little with each solve).
LOCAL_OVERSHOOT = 1.5
#: A jerk above its limit by the ratio ``r`` lowers the acceleration limits by ``r^-JERK_POWER``: where the law
#: rides an acceleration limit, ``x = s'^2`` scales with that limit, and the jerk terms ``q''' s'^3`` and
#: ``3 q'' s' s''`` as ``x^1.5``.
JERK_POWER = 2 / 3
#: No limit is lowered below this fraction (a guard: the solve must keep a positive speed where it had one).
LOCAL_FLOOR = 0.05
#: A lowered limit is raised again where every piece its window reaches is below its limits by more than this.
RELAX_RTOL = 2e-3
#: The rounds stop once one shortens the duration the stretch would give by less than this (relative).
LOCAL_GAIN = 2e-5


def _resolved(path: Any, grid: np.ndarray, lim: np.ndarray, fv: np.ndarray, fa: np.ndarray) -> np.ndarray:
    """``x = s'^2`` on ``grid`` of the jerk-unlimited optimum, rest to rest, with the velocity and
    acceleration limits of every grid interval lowered to the fractions ``fv``, ``fa`` ``(M,)``."""
    from .knots import path_knots
    from .problem import build_problem
    from .refine import solve_and_tighten

    from .scale import time_unit

    # limits far above what binds (the largest float, where the jerk limit sets the motion's units) solved in
    # the jerk-unlimited problem's own time unit, as time_optimal does
    T, vs, as_ = time_unit(path, grid[0], grid[-1], lim[0], lim[1], 0.0, 0.0)[:3]
    P = build_problem(path, grid, vs, as_, path_knots(path, grid[0], grid[-1]))
    P.tau_v = P.tau_v * fv
    P.tau_a = P.tau_a * fa
    x = np.asarray(solve_and_tighten(P, 0.0, 0.0)[0], dtype=float)
    return x if T == 1.0 else np.ldexp(x, -2 * (math.frexp(T)[1] - 1))


def _reach(law: _Law, pieces: np.ndarray, tau: float, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The grid intervals ``[i0, i1)`` whose jerk-unlimited law the window reaches from each time piece."""
    ta = np.clip(law.x[pieces] - tau, law.x[0], law.x[-1])
    tb = np.clip(law.x[pieces + 1] + tau, law.x[0], law.x[-1])
    sa = law.taylor(_piece_index(law.x, ta), ta)[0]
    sb = law.taylor(_piece_index(law.x, tb), tb)[0]
    i0 = np.clip(np.searchsorted(grid, sa, side="right") - 1, 0, grid.size - 2)
    i1 = np.clip(np.searchsorted(grid, sb, side="left"), i0 + 1, grid.size - 1)
    return i0, i1


def _seen(law: _Law, b: _Bounds, tau: float, grid: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per grid interval, the largest velocity ratio and acceleration need (``max(r_a, r_j^JERK_POWER)``) of the
    time pieces whose window reaches it (0 where none above half its limit does)."""
    rv, ra = b.bound[0], np.maximum(b.bound[1], b.bound[2] ** JERK_POWER)
    near = np.flatnonzero(np.maximum(rv, ra) > 0.5)
    i0, i1 = _reach(law, near, tau, grid)
    return _range_max(i0, i1, rv[near], grid.size - 1), _range_max(i0, i1, ra[near], grid.size - 1)


def _range_max(i0: np.ndarray, i1: np.ndarray, values: np.ndarray, size: int) -> np.ndarray:
    """Per index of ``range(size)``, the largest of ``values`` whose range ``[i0, i1)`` (nonempty) holds it, 0
    where none does: each range covered by two blocks of ``2**k`` (``k = floor(log2(i1 - i0))``, a sparse table
    filled from above), pushed down level by level; as a loop over the ranges, a blend timed at jmax = 1e-300 spent
    9 s of 18 here."""
    levels = max(1, int(size).bit_length())
    table = np.zeros((levels, size))
    if values.size:
        k = np.floor(np.log2(np.maximum(i1 - i0, 1))).astype(int)
        np.maximum.at(table, (k, i0), values)
        np.maximum.at(table, (k, i1 - (1 << k)), values)
    for k in range(levels - 1, 0, -1):
        half = 1 << (k - 1)
        top = table[k, : size - (1 << k) + 1] if size >= (1 << k) else table[k, :0]
        np.maximum(table[k - 1, : top.size], top, out=table[k - 1, : top.size])
        np.maximum(table[k - 1, half: half + top.size], top, out=table[k - 1, half: half + top.size])
    return table[0]


def _cost(law: _Law, b: _Bounds) -> float:
    """The duration the stretch would give (module docstring, remedy a)."""
    p = b.peaks
    return float((law.x[-1] - law.x[0]) * max(1.0, p[0], math.sqrt(p[1]), float(np.cbrt(p[2]))))


def _tightened(path: Any, grid: np.ndarray, x0: np.ndarray, tau: float, polys: _PathPolys,
               lim: np.ndarray, cap: float | None = None, first: tuple | None = None) -> tuple:
    """The averaged law after the local tightening (module docstring, remedy b): law, bounds, rounds, least
    fraction imposed. ``first``: the law and bounds of ``x0`` at ``tau`` (:func:`_law_for`), if already built.

    Each round lowers the limits where a window reaches a piece above its limits (by the excess times
    ``LOCAL_OVERSHOOT``) and raises them again, towards 1, where every piece the window reaches stays
    below its limits (by the slack found); the round whose law the stretch would make fastest is kept.
    """
    s0 = float(grid[0])
    fv, fa = np.ones(grid.size - 1), np.ones(grid.size - 1)
    x, best = x0, None
    for rounds in range(LOCAL_ROUNDS + 1):
        if rounds == 0 and first is not None:
            law, b = first
        else:
            law, b = _law_for(*_law_inputs(grid, x), s0, tau, polys, lim)
        cost = _cost(law, b)
        if best is None or cost < best[0]:
            gain = np.inf if best is None else best[0] / cost - 1
            best = (cost, law, b, rounds, float(min(fv.min(), fa.min())))
            if gain < LOCAL_GAIN:
                break  # the rounds have converged
        elif rounds >= 2 and best[3] < rounds - 1:
            break  # two rounds without a gain
        sv, sa = _seen(law, b, tau, grid)
        over_v, over_a = sv > 1 + LOCAL_RTOL, sa > 1 + LOCAL_RTOL
        slack_v, slack_a = (fv < 1) & (sv < 1 - RELAX_RTOL), (fa < 1) & (sa < 1 - RELAX_RTOL)
        if not (over_v.any() or over_a.any() or slack_v.any() or slack_a.any()) or rounds == LOCAL_ROUNDS:
            break
        nv, na = fv.copy(), fa.copy()
        nv[over_v] /= 1 + LOCAL_OVERSHOOT * (sv[over_v] - 1)
        na[over_a] /= 1 + LOCAL_OVERSHOOT * (sa[over_a] - 1)
        nv[slack_v] = np.minimum(1.0, nv[slack_v] / np.maximum(sv[slack_v], 0.5))
        na[slack_a] = np.minimum(1.0, na[slack_a] / np.maximum(sa[slack_a], 0.5))
        nv, na = np.maximum(nv, LOCAL_FLOOR), np.maximum(na, LOCAL_FLOOR)
        try:
            x_new = _resolved(path, grid, lim, nv, na)
        except ValueError:  # the lowered problem has no solution on this grid: keep what there is
            break
        if cap is not None:
            x_new = _capped(grid, x_new, cap)
        if not (np.all(np.isfinite(x_new)) and np.all((x_new[1:-1] > 0) | (x[1:-1] <= 0))):
            break  # a stop the jerk-unlimited law did not make: keep what there is
        fv, fa, x = nv, na, x_new
    return best[1], best[2], best[3], best[4]


def _first_stretch(b: _Bounds) -> float:
    """The stretch ``lam`` the bounds ``b`` ask for (the first :func:`_stretch` tries; it only grows from there)."""
    p = b.peaks
    if not np.all(np.isfinite(p)):
        raise RuntimeError(f"time_optimal_jerk: a bound is not finite ({p}); please report")
    return _rounded_up(max(float(p[0]), math.sqrt(p[1]), float(np.cbrt(p[2]))) * (1 + 8 * np.finfo(float).eps))


def _stretch(law: _Law, b: _Bounds, polys: _PathPolys, lim: np.ndarray) -> tuple[_Law, _Bounds, float]:
    """``s(t / lam)`` with the ``lam`` that brings the largest bound to its limit (a compression where every
    bound is below it; bounds recomputed)."""
    lam = _first_stretch(b)
    for k in range(8):
        if k:
            lam = _rounded_up(lam * (1 + 8 * np.finfo(float).eps))
        out = law.stretched(lam)
        nb = _piece_bounds(out, polys, lim)
        if np.all(nb.peaks <= 1.0):
            return out, nb, lam
        lam *= max(float(nb.peaks[0]), math.sqrt(nb.peaks[1]), float(np.cbrt(nb.peaks[2])))
    raise RuntimeError("time_optimal_jerk: the stretched law does not hold its bounds (rounding); please report")


class JerkLimited(TrajectoryLike):
    """A path ``q(s)`` traversed by a piecewise cubic ``s(t)``: joint velocity, acceleration and jerk bounded.

    A motion in time (:class:`armtraj.interfaces.TrajectoryLike`): ``traj(t)``,
    :meth:`evaluate` ``(q, qd, qdd)``, :meth:`jerk` ``qddd``, :meth:`s`
    ``(s, s', s'', s''')``; ``t0 = 0``, ``tf`` the duration (s); ``at_rate``,
    ``plot``, ``to_ppoly`` (a fit).

    Attributes
    ----------
    path : object
        The path as given.
    knots : ndarray (m + 1,)
        The knots of the polynomial pieces the motion follows (the path's own,
        or its quintic fit's: ``info["path_source"]``).
    law_breakpoints : ndarray (K + 1,)
        The times (s) between which ``s(t)`` is one cubic (and inside one path piece).
    vmax, amax, jmax : ndarray (n,)
        The limits.
    info : dict
        ``jerk_unlimited_duration`` (the TOPP-RA optimum, s), ``tau`` (the
        averaging window, s), ``stretch`` (``lam``), ``peak_bounds`` (the largest
        bound of velocity, acceleration and jerk over their limits, each <= 1),
        ``peak_values`` (the largest exact values at the pieces' ends, the same
        ratios), ``path_source`` (``"exact"`` or ``"quintic fit"``),
        ``path_fit_error``, ``tau_steps``, ``pieces``, ``time_unit`` (s: the problem's own,
        :class:`armtraj.timing.scale.MotionUnits`), ``time_optimal_info`` (in those units) and, with
        position limits (``limits=``), ``limit_report`` at this motion's times.
    """

    method = "time_optimal_jerk"

    def __init__(self, path: Any, polys: _PathPolys, law: _Law, lim: np.ndarray, info: dict, units: MotionUnits,
                 limits: np.ndarray):
        self.path = path
        # the path, the law and the limits in the problem's own units (exact powers of 2 from the caller's)
        self._polys, self._law, self._lim, self._units = polys, law, lim, units
        self.knots = units.path(polys.x, 0)
        self.law_breakpoints = units.time(law.x)
        self.vmax, self.amax, self.jmax = (limits[k].copy() for k in range(3))
        self.info = info

    @property
    def t0(self) -> float:
        return 0.0

    @property
    def tf(self) -> float:
        return float(self.law_breakpoints[-1])

    @property
    def n_axes(self) -> int:
        return self._polys.n

    @property
    def breakpoints(self) -> np.ndarray:
        """The law's breakpoints (s): where ``s'''`` (and the joint jerk) may jump."""
        return self.law_breakpoints.copy()

    def _times(self, t: npt.ArrayLike) -> np.ndarray:
        """``t`` checked within ``[0, tf]`` (s), in the problem's own time unit."""
        return self._units.tau(_validate.times_within(t, self.tf, 1e-12 * max(self.tf, 1e-300)))

    def s(self, t: npt.ArrayLike) -> np.ndarray:
        """``(s, s', s'', s''')`` at ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        ndarray, shape (4, N), or (4,) for a scalar ``t``
            Path parameter and its first three time derivatives.

        Raises
        ------
        ValueError
            Where one of them leaves the float range in seconds (a path of 1e-300 timed in 1e-100 s has
            ``s'''`` about 1e300 times larger than its joint jerk); the joint rates stay within their limits.
        """
        t = self._times(t)
        t1 = np.atleast_1d(t)
        e = self._law.taylor(_piece_index(self._law.x, t1), t1)
        out = np.stack([self._units.path(e[k], k) for k in range(4)])
        if not np.all(np.isfinite(out)):
            k = int(np.flatnonzero(~np.all(np.isfinite(out), axis=1))[0])
            raise ValueError(f"the path rate s^({k}) of this motion leaves the float range in the caller's units (s "
                             f"per s^{k}); evaluate() and jerk() give the joint rates, which are within the limits")
        return out if t.ndim else out[:, 0]

    def _all(self, t: npt.ArrayLike) -> tuple:
        t = self._times(t)
        t1 = np.atleast_1d(t)
        e = self._law.taylor(_piece_index(self._law.x, t1), t1)
        # at tf the law's polynomial rounds (s = 2 - 7e-15 for 2): the motion ends at the path's end, to the bit
        s = np.where(t1 == self._law.x[-1], self._polys.x[-1], e[0])
        d = [self._polys.at(s, k) for k in (0, 1, 2, 3)]
        rates = (d[0], *_rates(d[1:], e[1:]))
        out = tuple(self._units.joint(r, k) for k, r in enumerate(rates))  # in the caller's units, exactly
        return out if t.ndim else tuple(o[0] for o in out)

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
        return self._all(t)[:3]

    def jerk(self, t: npt.ArrayLike) -> np.ndarray:
        """Joint jerk ``q' s''' + 3 q'' s' s'' + q''' s'^3`` at ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        ndarray, shape (N, n_axes), or (n_axes,) for a scalar ``t``
        """
        return self._all(t)[3]

    def to_ppoly(self, rtol: float = FIT_RTOL) -> Any:
        """A quintic fit of the motion (:meth:`armtraj.interfaces.TrajectoryLike.to_ppoly`), its stated error at
        least ``FIT_ULPS`` ulps of the motion's size (:func:`armtraj.timing.jerk_cusps.rounded_fit`).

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
        """The rigorous bounds of velocity, acceleration and jerk over their limits, recomputed (module docstring).

        Returns
        -------
        ndarray, shape (3,)
            The largest ratio of each kind over the whole motion; each <= 1.
        """
        return _piece_bounds(self._law, self._polys, self._lim).peaks


# --- a spike of the path acceleration -------------------------------------------------------

#: Where the jerk-unlimited law's path acceleration ``|s''|`` exceeds one of ``CAP_FACTORS`` times its largest over the
#: middle of the motion (the times from ``CAP_MIDDLE`` to ``1 - CAP_MIDDLE`` of its duration), the law is also
#: timed with ``|s''|`` capped there, the faster kept. At a clamped spline's ends ``q' = 0``: no limit binds
#: ``s''``, the law gains its speed within the first grid interval (``s'' = 192`` on 1000 points, 12 on 60, its
#: middle about 2), the window replays that jump ``tau`` later, where ``q'`` is large, as a jerk 20 times its limit,
#: and lowering the velocity and acceleration limits there (which do not bind) did not remove it: a finer grid made
#: the motion slower (2.72 s on 60 points, 5.25 s on the automatic grid; capped 2.7 and 2.9).
#: Each of ``CAP_FACTORS`` is tried, the fastest kept: helper C's splines want 2 (the grid test), helper D's
#: (9 waypoints, jmax = 1e3 amax / T) 128 (1.0038 T; 2: 1.044 T; no cap: 1.0196 T).
CAP_FACTORS, CAP_MIDDLE = (128.0, 16.0, 2.0), 0.1
#: ... where the motion without the cap took longer than the jerk-unlimited one by more than this many windows (the
#: average alone costs about one; the splines of bench_blend --jerk 1.7): elsewhere the caps would cost for nothing.
CAP_WINDOWS = 2.0


def _spike_cap(grid: np.ndarray, x: np.ndarray, factor: float) -> float | None:
    """The cap of ``|s''|``, ``factor`` times its largest over the middle, where the law ``x`` on ``grid`` has a
    spike above it, else None."""
    times, u = _law_inputs(grid, x)
    tf = float(times[-1])
    middle = (times[:-1] >= CAP_MIDDLE * tf) & (times[1:] <= (1 - CAP_MIDDLE) * tf)
    if not middle.any():
        return None
    cap = factor * float(np.max(np.abs(u[middle])))
    return cap if cap > 0 and float(np.max(np.abs(u))) > cap else None


def _capped(grid: np.ndarray, x: np.ndarray, cap: float) -> np.ndarray:
    """The largest ``x' <= x`` (``s'^2`` on ``grid``) whose ``|s''| = |dx / ds| / 2`` is at most ``cap``: a
    forward and a backward pass, ``x_i+1 <= x_i + 2 cap ds`` and ``x_i <= x_i+1 + 2 cap ds`` (cumulative minima of
    ``x`` less a ramp). Every speed it lowers stays positive where ``x`` was."""
    ramp = 2 * cap * (grid - grid[0])
    y = np.minimum(x, np.minimum.accumulate(x - ramp) + ramp)
    ramp = 2 * cap * (grid[-1] - grid)
    y = np.minimum(y, np.minimum.accumulate((y - ramp)[::-1])[::-1] + ramp)
    return np.maximum(y, 0.0)


def _timed_once(path: Any, grid: np.ndarray, x: np.ndarray, polys: _PathPolys, lim: np.ndarray,
                cap: float | None) -> tuple:
    """The law from the speeds ``x`` on ``grid`` (``|s''|`` capped at ``cap`` in every solve, if given): averaged,
    then stretched, or tightened locally and stretched: the faster."""
    law, b, tau, steps = _choose_tau(grid, x, polys, lim)
    averaged = (law, b)  # the law _choose_tau kept, at its tau: the tightening's round 0
    tl, tb, rounds, least = _tightened(path, grid, x, tau, polys, lim, cap, averaged)
    # the stretch that looks faster is built first; a stretch only lengthens from its first lam, so the other is
    # built only where it could still be as fast: the same pick as building both (local on a tie), one fewer
    guesses = [(float(tl.x[-1] * _first_stretch(tb)), 0, (tl, tb)), (float(law.x[-1] * _first_stretch(b)), 1, averaged)]
    built = [None, None]  # local, uniform
    for guess, which, (cl, cb) in sorted(guesses, key=lambda g: g[:2]):
        other = built[1 - which]
        if other is not None and other[0].x[-1] < guess:
            break
        built[which] = _stretch(cl, cb, polys, lim)
    local, uniform = built
    pick = local if uniform is None or (local is not None and local[0].x[-1] <= uniform[0].x[-1]) else uniform
    law, b, lam = pick
    tightened = pick is local
    meta = {"tau": tau * lam, "stretch": lam, "tau_steps": steps, "local_rounds": rounds,
            "tightened_locally": tightened, "least_fraction": least if tightened else 1.0,
            "sdd_cap": cap}
    return law, b, meta


def _timed(path: Any, grid: np.ndarray, x: np.ndarray, polys: _PathPolys, lim: np.ndarray) -> tuple:
    """:func:`_timed_once` of ``x``, and of ``x`` with its spike of ``|s''|`` capped (:func:`_spike_cap`) where it
    has one: the faster (``info["sdd_cap"]`` the cap kept, in the problem's units, or None)."""
    best = _timed_once(path, grid, x, polys, lim, None)
    tf = float(_law_inputs(grid, x)[0][-1])
    if not best[0].x[-1] > tf + CAP_WINDOWS * best[2]["tau"]:
        return best
    for factor in CAP_FACTORS:
        cap = _spike_cap(grid, x, factor)
        if cap is not None:
            capped = _timed_once(path, grid, _capped(grid, x, cap), polys, lim, cap)
            if capped[0].x[-1] < best[0].x[-1]:
                best = capped
    return best


#: Where the jerk binds alone (the motion's acceleration peaks below this fraction of its limit), the
#: jerk-unlimited law it starts from is solved again with the acceleration limits at the peak reached, up to
#: ``LOW_ROUNDS`` times, the fastest kept: averaged, a law far faster than the jerk allows needs a window longer
#: than itself (a line at jmax = 0.1 amax / T took 2.7 times the S-curve).
LOW_FRACTION, LOW_ROUNDS = 0.5, 4


def _lowered(path: Any, grid: np.ndarray, polys: _PathPolys, lim: np.ndarray, n_grid, rest: dict,
             first: tuple) -> tuple:
    """The law, bounds and meta of the fastest of ``first`` and the laws from the jerk-unlimited optimum under
    acceleration limits lowered to the peaks reached (``LOW_FRACTION``); every limit held as before."""
    best = first
    amax = lim[1].copy()
    for _ in range(LOW_ROUNDS):
        law, b, _ = best
        reached = float(b.peaks[1])  # after the stretch
        if not (b.peaks[2] >= 1 - 1e-3 and reached < LOW_FRACTION):
            break
        amax = amax * max(reached, LOCAL_FLOOR)
        try:
            top = time_optimal(path, lim[0], amax, n_grid=n_grid, **rest)
        except ValueError:
            break
        cand = _timed(path, top.grid, np.asarray(top.x, dtype=float), polys, lim)
        if cand[0].x[-1] >= best[0].x[-1]:
            break
        best = cand
    return best


def _jerk_limits(jmax: Any, name: str, n: int) -> np.ndarray:
    """The jerk limits ``(n,)``, > 0 and finite (``ValueError`` naming ``name`` and the remedy)."""
    if np.ndim(jmax) <= 1 and not isinstance(jmax, (str, bool, np.bool_)):
        try:
            arr = np.asarray(jmax, dtype=float)
        except (TypeError, ValueError):
            arr = None
        if arr is not None and np.any(np.isposinf(arr)) and not np.any(np.isnan(arr)):
            raise ValueError(f"{name} must be finite, got {arr.tolist()}: a jerk limit of inf is no jerk limit; for "
                             f"a joint without one give a large finite value, or time the path without jmax")
    return _validate.per_axis(jmax, name, n)


def _one_piece(path: Any, vmax, amax, jmax, jmax_name, n_grid, options) -> JerkLimited:
    """:func:`time_optimal_jerk` on a path without a cusp: solved in the problem's own units (exact powers of 2,
    :func:`armtraj.timing.scale.motion_units`), read back in the caller's."""
    from .jerk_bound import _knot_times
    from .path_geometry import check_path
    from .path_limits import check_on_limit, in_time, position_message, position_report, resolve_limits
    from .scale import motion_units

    polys = _path_polys(path)
    caller_path, s0, sf, n = check_path(path)
    vmax, amax, bounds = resolve_limits(options.get("limits"), vmax, amax, n)
    on_limit = check_on_limit(options.get("on_limit", "raise"), options.get("limits"))
    jmax = _jerk_limits(jmax, jmax_name, n)
    report = None if bounds is None else position_report(caller_path, s0, sf, bounds)
    if report is not None and not report.ok and on_limit == "raise":
        raise ValueError(position_message(report))
    ls, l1, l2 = polys.log2_rates()
    units = motion_units(ls, l1, l2, vmax, amax, jmax)
    scaled = polys.scaled(units.s_exp, units.q_exp)
    lim = units.limits(vmax, amax, jmax, np.isfinite(l1))
    timed_path = check_path(as_path(_as_scipy(scaled), "path"))[0]
    rest = {k: v for k, v in options.items() if k not in ("limits", "on_limit")}
    top = time_optimal(timed_path, lim[0], lim[1], n_grid=n_grid, **rest)
    law, b, meta = _timed(timed_path, top.grid, np.asarray(top.x, dtype=float), scaled, lim)
    law, b, meta = _lowered(timed_path, top.grid, scaled, lim, n_grid, rest, (law, b, meta))
    tf = float(units.time(law.x[-1]))
    if not (math.isfinite(tf) and tf >= np.finfo(float).tiny):
        raise ValueError(f"this motion lasts about 2**{math.log2(law.x[-1]) + units.t_exp:.0f} s, beyond the float "
                         f"range: give the limits (vmax, amax, {jmax_name}) in units on the path's scale")
    meta["tau"] = float(units.time(meta["tau"]))
    info = {"jerk_unlimited_duration": float(units.time(top.tf)), **meta, "peak_bounds": b.peaks,
            "peak_values": b.value.max(axis=1), "path_source": polys.source, "path_fit_error": polys.fit_error,
            "pieces": int(law.c.shape[1]), "time_unit": float(units.time(1.0)),
            "time_optimal_info": dict(top.info)}
    if report is not None:  # the path's positions against q_min, q_max, at the times this motion passes them
        info["limit_report"] = in_time(report, lambda s: units.time(_knot_times(law, units.sigma(s))))
    return JerkLimited(path, scaled, law, lim, info, units, np.stack([vmax, amax, jmax]))


def time_optimal_jerk(path: Any, vmax: npt.ArrayLike | None, amax: npt.ArrayLike | None,
                      jmax: npt.ArrayLike | None, *, n_grid: int | None = None,
                      **options: Any) -> "JerkLimited | JerkJoined":
    """A rest-to-rest traversal of a path whose joint velocity, acceleration and jerk stay within their limits.

    The jerk-unlimited optimum (:func:`armtraj.time_optimal`) averaged over a
    window of ``tau`` seconds chosen for the jerk limit, tightened locally where
    the average exceeds a limit, then stretched in time by the least factor that
    brings rigorous per-piece bounds of every joint rate to its limit (module
    :mod:`armtraj.timing.jerk`). The limits hold everywhere, between samples too,
    by construction: ``traj.info["peak_bounds"]`` are upper bounds, not samples.
    As ``jmax`` grows the duration approaches the jerk-unlimited one (the excess
    is about ``tau``, i.e. ``~ amax / jmax``, plus what the local tightening and
    the stretch cost). On a straight line that reaches its speed limit it is the
    time-optimal S-curve. A path with cusps (where ``q'`` jumps: a reversal, an
    unblended corner) is split there and each piece timed from rest to rest
    (:mod:`armtraj.timing.jerk_cusps`).

    Parameters
    ----------
    path : GeometricPath, scipy PPoly/BPoly/CubicSpline or toppra path
        The joint path ``q(s)``. Exact derivatives where it is piecewise
        polynomial (a scipy spline, or a ``TrajectoryLike`` with an exact
        ``to_ppoly``: :func:`armtraj.spline_through`); any other path is followed
        through its quintic Hermite fit (``info["path_fit_error"]``). Its ``q''``
        must not jump at a knot that is not a cusp (a circular blend meeting a
        line): such a path is refused, naming the knot.
    vmax, amax : float or array_like, shape (n,), or None
        Joint velocity and acceleration limits, > 0 (None: from ``limits=``).
    jmax : float or array_like, shape (n,), or None
        Joint jerk limits (units per s^3), > 0 and finite (None: from
        ``limits=``, which must then name them).
    n_grid : int or None
        The grid of the jerk-unlimited solve of each piece (:func:`armtraj.time_optimal`).
    **options
        Passed to :func:`armtraj.time_optimal` (``grid_rtol``, ``limits``,
        ``on_limit``); ``sd0`` and ``sdf`` are not: the motion starts and ends at rest.

    Returns
    -------
    JerkLimited or JerkJoined
        A :class:`JerkLimited` along a path without cusps, else a
        :class:`~armtraj.timing.jerk_cusps.JerkJoined` of one per piece (stopping
        at every cusp); both with ``tf`` the duration (s), ``evaluate``, ``jerk``,
        ``s``, ``peak_bounds()`` and ``info`` (``jerk_unlimited_duration``,
        ``peak_bounds``).

    Raises
    ------
    ValueError
        Bad limits (naming the argument), a jump of ``q''`` at a knot of the path
        (naming the knot), and whatever :func:`armtraj.time_optimal` refuses.

    Examples
    --------
    It is what :func:`armtraj.time_optimal` runs when given ``jmax``:

    >>> import numpy as np, armtraj
    >>> path = armtraj.spline_through([0.0, 1.0, 2.0], [[0.0, 0.0], [1.0, 0.5], [0.5, 1.5]])
    >>> traj = armtraj.time_optimal(path, vmax=1.0, amax=2.0, jmax=10.0)
    >>> bool(np.all(traj.info["peak_bounds"] <= 1.0))
    True

    Through a reversal the motion stops at the cusp:

    >>> back = armtraj.blend_through([[0.0, 0.0], [1.0, 0.5], [0.0, 0.0]], 0.1, kind="smooth")
    >>> joined = armtraj.time_optimal(back, vmax=1.0, amax=2.0, jmax=10.0)
    >>> joined.info["parts"], bool(np.all(np.abs(joined.evaluate(joined.info["cusps"])[1]) < 1e-12))
    (2, True)
    """
    for key in ("sd0", "sdf"):
        if key in options:
            raise ValueError(f"{key} is not an option of time_optimal_jerk: its motion starts and ends at rest "
                             f"(s' = s'' = 0); drop {key}=")
    limits = options.get("limits")
    name = "jmax"
    if jmax is None:
        jmax = None if limits is None else getattr(limits, "jmax", None)
        if jmax is None:
            raise ValueError("jmax must be given (a jerk limit per joint, units per s^3, > 0), or limits= must "
                             "carry one (armtraj.Limits(..., jmax=...))")
        given = np.asarray(jmax, dtype=float)  # inf (no limit) as the largest float, as resolve_limits does
        jmax, name = np.where(np.isinf(given), np.finfo(float).max, given), "limits.jmax"
    pieces = cusp_pieces(path)
    parts = [_one_piece(p, vmax, amax, jmax, name, n_grid, options) for p in pieces]
    if len(parts) == 1:
        parts[0].path = path
        return parts[0]
    return JerkJoined(path, parts)
