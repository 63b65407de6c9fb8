"""The result of a time-optimal timing: :class:`TimeOptimal`, a path traversed by ``s(t)``."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..interfaces import FIT_RTOL, TrajectoryLike
from ..trajectory import TIME_TOL

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly


#: Where inside each grid interval :meth:`TimeOptimal.active_limits` reads the ratios, besides both ends.
INNER_FRACTIONS = (0.25, 0.5, 0.75)
#: Limit ratios this close (relative) count as tied in :meth:`TimeOptimal.active_limits`.
TIE_RTOL = 1e-9


@dataclass(frozen=True, eq=False, repr=False)
class TimeOptimal(TrajectoryLike):
    """A path ``q(s)`` traversed by a time law ``s(t)``: piecewise constant ``s''`` between grid points.

    A motion in time (:class:`armtraj.interfaces.TrajectoryLike`): ``timed(t)``
    gives ``q`` ``(len(t), n_axes)`` (``(n_axes,)`` for scalar ``t``),
    :meth:`evaluate` ``(q, qd, qdd)``, :meth:`s` ``(s, s', s'')``; ``t0 = 0``,
    ``tf`` the duration (s); ``at_rate(hz)``, ``plot()``, and :meth:`to_ppoly`,
    exact where the path is piecewise polynomial.

    Attributes
    ----------
    path : the joint path ``q(s)``.
    grid : ndarray (N,)
        Grid points ``s_i``.
    x : ndarray (N,)
        ``s'(s_i)^2`` ((units of s / s)^2).
    u : ndarray (N - 1,)
        ``s''`` on each interval.
    times : ndarray (N,)
        ``t(s_i)`` (s).
    controllable : ndarray (N, 2)
        The controllable sets as path-speed ranges ``[sqrt(lo_i), sqrt(hi_i)]``.
    feasible : ndarray (N,)
        The largest path speed feasible at each grid point with its interval's constraints.
    vmax, amax : ndarray (n,)
        The limits.
    info : dict
        ``peak_ratio`` (the largest ratio of a joint velocity or acceleration to its
        limit anywhere on the motion, as found by the check), ``rounds``
        (tighten-and-solve rounds after the first solve), ``tightened`` (intervals
        whose limits were lowered at the constraint points), ``prior_points``
        (constraint points added before the first solve near sharp velocity peaks),
        ``rests_refined`` (solves again with the intervals around a rest-to-rest interval divided,
        :func:`armtraj.timing.solve._rest_to_rest`), ``knots_found`` (knots found on a path that names none), ``n_grid``,
        ``grid`` (``"uniform"`` or ``"auto"``); for ``"auto"``: ``grid_error`` (the
        estimated distance of ``tf`` from the grid-converged duration, relative),
        ``grid_rtol``, ``grid_solves``, ``knots_on_grid``, ``dips_refined`` (near stops refined away,
        :func:`armtraj.timing.solve._dips`); with ``limits=``
        position limits, ``position_report`` (:func:`armtraj.timing.path_limits.position_report`);
        with torque or tool-speed limits, ``binding`` and ``peak_ratios`` (which limit kind binds in
        each grid interval, :func:`armtraj.timing.time_optimal`).
    dynamic : DynamicLimits or None
        The torque and tool-speed limits and their robot (:class:`armtraj.timing.dynamic.DynamicLimits`),
        if any: :func:`armtraj.timing.torques` and :func:`armtraj.timing.tool_speeds` read the robot from it.
    """

    path: object
    grid: np.ndarray
    x: np.ndarray
    u: np.ndarray
    times: np.ndarray
    controllable: np.ndarray
    feasible: np.ndarray
    vmax: np.ndarray
    amax: np.ndarray
    method: str = "time_optimal"
    info: dict = field(default_factory=dict)
    dynamic: Any = None

    @property
    def t0(self) -> float:
        return 0.0

    @property
    def tf(self) -> float:
        return float(self.times[-1])

    @property
    def n_axes(self) -> int:
        return int(self.path.n_axes)

    @property
    def breakpoints(self) -> np.ndarray:
        """``t(s_i)``: where ``s''`` may jump."""
        return self.times

    def __repr__(self) -> str:
        peak = self.info.get("peak_ratio")
        return (f"TimeOptimal(n_axes={self.n_axes}, duration={self.tf:.6g} s, grid={self.grid.size} points"
                + ("" if peak is None else f", peak_ratio={peak:.12g}") + ")")

    def _times(self, t):
        # the slack relative to the motion's own span (t0 = 0): the same problem stretched to microseconds or
        # to days refuses the same relative overshoot (an absolute floor would accept 1e-3 of a 1 us motion)
        return _validate.times_within(t, self.tf, TIME_TOL * self.tf)

    def s(self, t: npt.ArrayLike) -> tuple:
        """``(s, s', s'')`` at times ``t`` (s): each ``(len(t),)``, or floats for scalar ``t``.

        On ``[t_i, t_{i+1}]``: ``s = s_i + s'_i tau + u_i tau^2 / 2``, ``tau = t - t_i``
        (at a grid time, the interval to the right; at ``tf``, the last one; just before a grid time ``s`` stays
        below ``s_{i+1}``, on the path's piece left of a knot there: :meth:`evaluate`).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        (s, sd, sdd) : ndarray, shape (N,), or floats
            Path parameter, path speed (per s) and path acceleration (per s^2).
        """
        t = self._times(t)
        scalar = t.ndim == 0
        t1 = np.atleast_1d(t)
        i = np.clip(np.searchsorted(self.times, t1, side="right") - 1, 0, self.u.size - 1)
        tau = np.clip(t1 - self.times[i], 0.0, self.times[i + 1] - self.times[i])
        sd_i = np.sqrt(self.x[i])
        u = self.u[i]
        # inside interval i the path is read on its own side of s_{i+1}: a time just before a grid time whose s
        # rounds onto a knot there must not read the next piece's q'' with this interval's s'' (only tf reads s_N)
        inside = np.where(i + 2 < self.grid.size, np.nextafter(self.grid[i + 1], -np.inf), self.grid[i + 1])
        s = np.clip(self.grid[i] + sd_i * tau + 0.5 * u * tau**2, self.grid[i], np.maximum(inside, self.grid[i]))
        sd = np.maximum(sd_i + u * tau, 0.0)  # s'' = u is constant on the interval
        # at tf the end state itself: the last interval's tau is read from absolute times, rounded at their scale
        # (a motion of 3e8 s resolves 6e-8 s there), which would leave s' = u * (that rounding) instead of sdf
        end = t1 >= self.times[-1]
        if end.any():
            s, sd = np.where(end, self.grid[-1], s), np.where(end, np.sqrt(self.x[-1]), sd)
        if scalar:
            return float(s[0]), float(sd[0]), float(u[0])
        return s, sd, u.copy()

    def time_at(self, s: npt.ArrayLike) -> np.ndarray:
        """The times ``t(s)`` (s) at which the motion passes path parameters ``s`` (within ``[grid[0], grid[-1]]``).

        On ``[s_i, s_{i+1}]``: ``t = t_i + 2 (s - s_i) / (s'_i + s'(s))`` with ``s'(s)^2 = x_i + 2 u_i (s - s_i)``.

        Parameters
        ----------
        s : float or array_like
            Path parameters (clipped into the grid's range).

        Returns
        -------
        ndarray
            Times (s), the shape of ``s``.
        """
        s = np.clip(np.asarray(s, dtype=float), self.grid[0], self.grid[-1])
        i = np.clip(np.searchsorted(self.grid, s, side="right") - 1, 0, self.u.size - 1)
        ds = s - self.grid[i]
        sd_i, sd = np.sqrt(self.x[i]), np.sqrt(np.maximum(self.x[i] + 2 * self.u[i] * ds, 0.0))
        with np.errstate(invalid="ignore", divide="ignore"):
            tau = np.where(ds > 0, 2 * ds / (sd_i + sd), 0.0)
        return self.times[i] + tau

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Joint positions ``q(s(t))``: ``(len(t), n_axes)``, or ``(n_axes,)`` for scalar ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        ndarray
            Joint positions.
        """
        s, _, _ = self.s(t)
        return np.asarray(self.path.evaluate(s)[0], dtype=float)

    def evaluate(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(q, qd, qdd)`` at ``t``: ``qd = q'(s) s'``, ``qdd = q'(s) s'' + q''(s) s'^2`` (Pham & Pham eq. 1).

        One-sided at the grid times, where ``s''`` jumps and (at a knot of the path on the grid) ``q''`` may too:
        at ``t_i`` the interval to the right, its ``s''`` with the path read on the piece right of ``s_i`` (``q'``
        and ``q''`` one float above it); just before ``t_i`` the interval to the left, the path read below
        ``s_i`` (:meth:`s`). So every time reads one interval with the path's piece under it.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        (q, qd, qdd) : ndarray, shape (N, n_axes), or (n_axes,) for scalar ``t``
        """
        s, sd, sdd = self.s(t)
        q, dq, ddq = _right_of_grid(self.path, s, self.grid)
        sd, sdd = np.asarray(sd)[..., None], np.asarray(sdd)[..., None]
        return q, dq * sd, dq * sdd + ddq * sd**2

    def to_ppoly(self, rtol: float = FIT_RTOL) -> "PPoly":
        """The motion as a :class:`scipy.interpolate.PPoly`: exact where the path is piecewise polynomial.

        On each grid interval ``s(t)`` is quadratic in ``t``, so ``q(s(t))`` of a
        path piece of degree ``d`` is a polynomial of degree ``2 d`` in ``t``
        (6 for a cubic spline path). For a path whose own ``to_ppoly()`` is
        exact (an :class:`armtraj.Trajectory`: every generator, spline and
        line), the pieces are composed exactly, broken at the grid times and
        where ``s(t)`` crosses a knot of the path; otherwise the interface's fit
        (:meth:`armtraj.interfaces.TrajectoryLike.to_ppoly`, to ``rtol``).

        Parameters
        ----------
        rtol : float
            Relative error allowed of a fit, > 0 (not used by the exact pieces).

        Returns
        -------
        scipy.interpolate.PPoly
            ``pp(t)`` equals ``timed(t)`` to rounding; ``pp.exact`` says whether
            the pieces are composed (``True``, ``fit_error = 0``) or fitted.

        Examples
        --------
        >>> from armtraj.timing import straight_path, time_optimal
        >>> timed = time_optimal(straight_path([0.0], [1.0]), vmax=0.5, amax=1.0, n_grid=9)
        >>> pp = timed.to_ppoly()
        >>> pp.exact, pp.c.shape[0] - 1, bool(abs(pp(1.25)[0] - timed(1.25)[0]) < 1e-12)
        (True, 2, True)
        """
        rtol = _validate.positive(rtol, "rtol")
        path_pp = _exact_ppoly(self.path)
        if path_pp is None:
            return super().to_ppoly(rtol)
        return _composed(path_pp, self.grid, self.times, self.x, self.u)

    def limit_ratios(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(|qd| / vmax, |qdd| / amax)`` at times ``t``, each ``(len(t), n_axes)``: <= 1 within the limits.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[0, tf]``.

        Returns
        -------
        (ndarray, ndarray)
            Velocity and acceleration ratios.
        """
        _, qd, qdd = self.evaluate(t)
        return np.abs(qd) / self.vmax, np.abs(qdd) / self.amax

    def active_limits(self, rtol: float = 1e-3) -> tuple[tuple[float, float, str], ...]:
        """Which limit binds where: ``((t_start, t_end, label), ...)`` over the grid intervals, merged.

        ``label`` is ``"velocity q<j>"`` or ``"acceleration q<j>"`` (joints
        counted from 1), and with torque or tool-speed limits (``time_optimal(...,
        robot=, effort=, tool_speed=)``) also ``"torque q<j>"``, ``"tool speed"`` or
        ``"tool angular speed"``, for the quantity with the largest ratio to its limit at
        the points where the interval's limits are imposed (its ends and
        ``INNER_FRACTIONS``), if that ratio is at least ``1 - rtol``; ``"none"``
        otherwise (a transition between limits, or an interval whose binding
        point lies between those fractions). Ratios within ``TIE_RTOL`` of the
        largest count as tied (two limits binding at the interval's two ends):
        the first of them is named, velocity before acceleration, lower joints
        first, so that rounding does not choose.

        Parameters
        ----------
        rtol : float
            How close (relative) to its limit a ratio counts as binding, > 0.

        Returns
        -------
        tuple of (float, float, str)
            ``(t_start, t_end, label)`` spans covering ``[0, tf]``.
        """
        rtol = _validate.positive(rtol, "rtol")
        g, u, x = self.grid, self.u, self.x
        d = np.diff(g)
        dyn = self.dynamic
        both = np.zeros((d.size, 2 * self.n_axes + (0 if dyn is None else len(dyn.labels()))))
        for f in (0.0, *INNER_FRACTIONS, 1.0):
            q, dq, ddq = self.path.evaluate(g[:-1] + f * d if f < 1 else g[1:])
            xf = np.maximum(x[:-1] + 2 * f * d * u, 0.0) if f < 1 else x[1:]
            parts = [np.abs(dq) * np.sqrt(xf)[:, None] / self.vmax, np.abs(dq * u[:, None] + ddq * xf[:, None]) / self.amax]
            if dyn is not None:
                parts.append(np.abs(dyn.ratios(dyn.features(np.asarray(q, dtype=float), dq, ddq), xf, u)))
            both = np.maximum(both, np.concatenate(parts, axis=1))
        best = both.max(axis=1)
        k = np.argmax(both >= best[:, None] * (1 - TIE_RTOL), axis=1)  # ties within rounding: the first
        n = self.n_axes
        names = ([f"velocity q{j + 1}" for j in range(n)] + [f"acceleration q{j + 1}" for j in range(n)]
                 + ([] if dyn is None else dyn.labels()))
        labels = [names[kk] if b >= 1 - rtol else "none" for kk, b in zip(k.tolist(), best.tolist())]
        spans = []
        for i, lab in enumerate(labels):
            if spans and spans[-1][2] == lab:
                spans[-1][1] = float(self.times[i + 1])
            else:
                spans.append([float(self.times[i]), float(self.times[i + 1]), lab])
        return tuple(tuple(sp_) for sp_ in spans)


def _right_of_grid(path, s, grid):
    """``(q, q', q'')`` of ``path`` at ``s``, the derivatives at an inner grid point read one float above it (the
    piece right of a knot there, whichever side the path itself takes at its knot), unless that float is the next
    grid point (an interval one ulp long, graded towards a cusp: the float above is the next piece's knot, and the
    path at ``s`` itself is the piece under the interval)."""
    q, dq, ddq = (np.array(v, dtype=float) for v in path.evaluate(s))
    s1 = np.atleast_1d(s)
    at = np.isin(s1, grid[1:-1])
    if at.any():
        k = np.flatnonzero(at)
        at[k[np.nextafter(s1[k], np.inf) >= grid[np.searchsorted(grid, s1[k]) + 1]]] = False
    if at.any():
        _, dqr, ddqr = path.evaluate(np.nextafter(s1[at], np.inf))
        if np.ndim(s) == 0:
            return q, np.asarray(dqr, dtype=float).reshape(dq.shape), np.asarray(ddqr, dtype=float).reshape(ddq.shape)
        dq[at], ddq[at] = dqr, ddqr
    return q, dq, ddq


def _exact_ppoly(path: Any) -> "PPoly | None":
    """The path's own exact piecewise polynomial ``q(s)``, or None where it has none."""
    if not isinstance(path, TrajectoryLike):
        return None
    pp = path.to_ppoly()
    return pp if getattr(pp, "exact", False) else None


def _knot_times(knots, grid, times, x, u):
    """``(t, s, interval)`` where ``s(t)`` crosses each knot strictly inside a grid interval (not at its ends)."""
    i = np.searchsorted(grid, knots, side="right") - 1
    inside = (i >= 0) & (i < u.size)
    knots, i = knots[inside], i[inside]
    ds = knots - grid[i]
    near_end = (ds <= 1e-12 * (grid[i + 1] - grid[i])) | (grid[i + 1] - knots <= 1e-12 * (grid[i + 1] - grid[i]))
    knots, i, ds = knots[~near_end], i[~near_end], ds[~near_end]
    sd_i = np.sqrt(x[i])
    # s_i + sd_i tau + u tau^2 / 2 = knot, in the form without cancellation: tau = 2 ds / (sd_i + sd(knot))
    tau = 2 * ds / (sd_i + np.sqrt(np.maximum(x[i] + 2 * u[i] * ds, 0.0)))
    return times[i] + tau, knots, i


def _compose(coef: np.ndarray, p: np.ndarray) -> np.ndarray:
    """``sum_k coef[k] p^(d - k)`` (``coef`` highest power first, ``(d + 1, P, n)``; ``p`` ``(3, P)`` ascending):
    ascending coefficients ``(2 d + 1, P, n)`` of the composed polynomial, by Horner's rule."""
    d = coef.shape[0] - 1
    out = np.zeros((2 * d + 1,) + coef.shape[1:])
    out[0] = coef[0]
    deg = 0
    for k in range(1, d + 1):  # out <- out * p + coef[k]
        new = np.zeros_like(out)
        for j in range(3):
            new[j : j + deg + 1] += out[: deg + 1] * p[j][:, None]
        deg += 2
        new[0] += coef[k]
        out = new
    return out


def _composed(path_pp: "PPoly", grid, times, x, u) -> "PPoly":
    """The exact pieces of ``q(s(t))``: the path's pieces composed with the quadratic ``s(t)`` of each grid interval."""
    from scipy.interpolate import PPoly

    kt, ks, ki = _knot_times(np.asarray(path_pp.x[1:-1], dtype=float), grid, times, x, u)
    t_start = np.concatenate([times[:-1], kt])
    s_start = np.concatenate([grid[:-1], ks])
    interval = np.concatenate([np.arange(u.size), ki])
    order = np.argsort(t_start, kind="stable")
    t_start, s_start, interval = t_start[order], s_start[order], interval[order]
    breaks = np.append(t_start, times[-1])
    keep = np.diff(breaks) > 0
    t_start, s_start, interval = t_start[keep], s_start[keep], interval[keep]
    breaks = np.append(t_start, times[-1])
    # the path piece of each time piece: the one holding the middle of its s range
    s_end = np.append(s_start[1:], grid[-1])
    piece = np.clip(np.searchsorted(path_pp.x, 0.5 * (s_start + s_end), side="right") - 1, 0, path_pp.c.shape[1] - 1)
    sd_start = np.sqrt(np.maximum(x[interval] + 2 * u[interval] * (s_start - grid[interval]), 0.0))
    p = np.stack([s_start - path_pp.x[piece], sd_start, 0.5 * u[interval]])  # s(t) - knot, ascending in t - t_start
    coef = np.asarray(path_pp.c, dtype=float)
    coef = coef.reshape(coef.shape[:2] + (-1,))[:, piece]  # (d + 1, P, n)
    pp = PPoly(_compose(coef, p)[::-1].copy(), breaks, extrapolate=False)
    pp.exact, pp.fit_error = True, 0.0
    return pp


def _durations(grid, x):
    """``t(s_i)``: ``dt_i = 2 Delta_i / (s'_i + s'_{i+1})`` for constant ``s''`` on each interval."""
    sd = np.sqrt(x)
    den = sd[:-1] + sd[1:]
    stuck = ~(den > 0)
    if np.any(stuck):
        i = int(np.flatnonzero(stuck)[0])
        raise ValueError(
            f"the path speed must be zero on the whole interval between grid index {i} and {i + 1} "
            f"(s in [{grid[i]:.6g}, {grid[i + 1]:.6g}]): the limits allow no motion there (a singular point?)"
        )
    return np.concatenate([[0.0], np.cumsum(2 * np.diff(grid) / den)])


def make_result(path, grid, x, u, lo, hi, cap, vmax, amax, method, info, dynamic=None):
    times = _durations(grid, x)
    cap_all = np.append(cap, hi[-1])
    return TimeOptimal(path, grid, x, u, times, np.sqrt(np.stack([lo, hi], axis=1)), np.sqrt(np.maximum(cap_all, 0)),
                       vmax, amax, method, info, dynamic)
