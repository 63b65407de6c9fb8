"""Where, and by how much, a motion exceeds per-axis limits: :func:`check_limits` and its report.

A trajectory is checked exactly (its closed-form peaks, :mod:`armtraj.limits.peaks`),
samples at their samples. The report says, per axis and quantity, the peak, when, the
ratio to the limit and the time intervals above it, and how much slower the motion
would have to run (:meth:`LimitReport.time_scale`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _validate
from ..interfaces import TrajectoryLike
from ..samples import Samples
from ..trajectory import Trajectory, as_pieces
from .peaks import first_peak, peak_times, position_range
from .types import Limits, from_limits, position_bounds

__all__ = ["AxisLimit", "PositionLimit", "LimitReport", "check_limits"]


@dataclass(frozen=True)
class AxisLimit:
    """One quantity of one axis against its limit.

    ``peak`` is ``max |value|`` over the samples, at time ``t_peak`` (s);
    ``ratio = peak / limit``; ``intervals`` are the time intervals (s) where
    ``|value|`` exceeds the limit, their ends interpolated linearly between
    the neighbouring samples (an interval touching the first or last sample
    ends there).

    Attributes
    ----------
    quantity : str
        ``"velocity"``, ``"acceleration"`` or ``"jerk"``.
    axis : int
        Index of the axis, ``0 <= axis < n_axes``.
    name : str
        Name of the axis (e.g. ``"q1"``).
    peak : float
        ``max |value|`` over the samples (units/s, units/s^2 or units/s^3).
    t_peak : float
        Time of the peak (s).
    limit : float
        The limit, > 0 (units/s, units/s^2 or units/s^3).
    intervals : tuple of (float, float)
        ``(start, end)`` times (s) of every interval above the limit.
    """

    quantity: str
    axis: int
    name: str
    peak: float
    t_peak: float
    limit: float
    intervals: tuple[tuple[float, float], ...]

    @property
    def ratio(self) -> float:
        """``peak / limit`` (dimensionless): above 1 where the limit is exceeded."""
        return self.peak / self.limit

    @property
    def exceeded(self) -> bool:
        """True when ``|value|`` exceeds the limit on some interval."""
        return bool(self.intervals)

    @property
    def time_over(self) -> float:
        """Total time (s) spent above the limit."""
        return float(sum(b - a for a, b in self.intervals))

    def __str__(self) -> str:
        head = (
            f"{self.name} {self.quantity:<12} peak {self.peak:10.4f} at t = {self.t_peak:7.3f} s, "
            f"limit {self.limit:8.4f}, ratio {self.ratio:7.3f}"
        )
        if not self.exceeded:
            return head + "  ok"
        spans = ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in self.intervals)
        return head + f"  EXCEEDED for {self.time_over:.3f} s on {spans} s"


@dataclass(frozen=True)
class PositionLimit:
    """One axis' positions against its range ``[q_min, q_max]``.

    Attributes
    ----------
    axis : int
        Index of the axis.
    name : str
        Name of the axis.
    lowest, highest : float
        Smallest and largest position reached (rad or m).
    t_lowest, t_highest : float
        When (s).
    q_min, q_max : float
        The range (``-inf`` / ``inf`` where open).
    intervals : tuple of (float, float)
        ``(start, end)`` times (s) outside the range.
    """

    axis: int
    name: str
    lowest: float
    t_lowest: float
    highest: float
    t_highest: float
    q_min: float
    q_max: float
    intervals: tuple[tuple[float, float], ...]

    quantity = "position"

    def _retimed(self, t_lowest: float, t_highest: float, intervals: tuple) -> "PositionLimit":
        """The same check with its times replaced (``dataclasses.replace``, without its field lookups: a report is
        put into the motion's time on every time_optimal call with position limits)."""
        return PositionLimit(self.axis, self.name, self.lowest, t_lowest, self.highest, t_highest, self.q_min,
                             self.q_max, intervals)

    @property
    def excess(self) -> float:
        """How far (rad or m) the positions leave the range; 0 within it."""
        return float(max(self.q_min - self.lowest, self.highest - self.q_max, 0.0))

    @property
    def exceeded(self) -> bool:
        """True when the positions leave the range on some interval."""
        return bool(self.intervals)

    @property
    def furthest(self) -> tuple[float, float, float, str]:
        """``(value, t, bound, side)`` of the excursion furthest from the range: the highest position above
        ``q_max`` (side ``"above q_max"``) or the lowest below ``q_min`` (``"below q_min"``), with its time."""
        if self.highest - self.q_max >= self.q_min - self.lowest:
            return self.highest, self.t_highest, self.q_max, "above q_max"
        return self.lowest, self.t_lowest, self.q_min, "below q_min"

    def __str__(self) -> str:
        head = (
            f"{self.name} position     range [{self.lowest:.4f}, {self.highest:.4f}] (at t = {self.t_lowest:.3f}, "
            f"{self.t_highest:.3f} s), limits [{self.q_min:.4f}, {self.q_max:.4f}]"
        )
        if not self.exceeded:
            return head + "  ok"
        _, at, _, side = self.furthest
        spans = ", ".join(f"[{a:.3f}, {b:.3f}]" for a, b in self.intervals)
        return head + f"  EXCEEDED by {self.excess:.4g} ({side} at t = {at:.3f} s) on {spans} s"


@dataclass(frozen=True)
class LimitReport:
    """Result of :func:`check_limits`: one :class:`AxisLimit` per checked axis and quantity.

    ``exact`` is True when the peaks are those of the trajectory itself
    (closed form, between samples too), False when they are the largest of
    given samples, which may miss a peak between two of them. ``positions``
    holds one :class:`PositionLimit` per axis when position limits were given.
    ``unchecked`` names each limit of a ``limits=`` that was not checked, and
    why (a jerk limit on samples, which carry no jerk; torque limits, which
    need the robot's dynamics): ``ok`` speaks for the checked limits only, and
    the printed report says which were left.
    """

    checks: tuple[AxisLimit, ...]
    exact: bool = False
    positions: tuple[PositionLimit, ...] = ()
    unchecked: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        """True when no checked limit is exceeded anywhere (positions included; see ``unchecked``)."""
        return not any(c.exceeded for c in self.checks + self.positions)

    @property
    def violations(self) -> tuple[AxisLimit | PositionLimit, ...]:
        """The checks whose limit is exceeded (positions last)."""
        return tuple(c for c in self.checks + self.positions if c.exceeded)

    def worst(self, quantity: str) -> AxisLimit:
        """The check of ``quantity`` (``"velocity"``, ``"acceleration"`` or ``"jerk"``) with the largest ratio.

        Parameters
        ----------
        quantity : str
            ``"velocity"``, ``"acceleration"`` or ``"jerk"``; it must have been checked.

        Returns
        -------
        AxisLimit
            The axis whose ``peak / limit`` of that quantity is largest.

        Raises
        ------
        ValueError
            If no limit of ``quantity`` was checked.

        Examples
        --------
        >>> t = np.linspace(0.0, 1.0, 3)
        >>> report = check_limits(t, [[1.0, 3.0], [2.0, 1.0], [0.0, 0.0]], None, vmax=[4.0, 2.0], amax=None)
        >>> report.worst("velocity").name
        'q2'
        """
        found = [c for c in self.checks if c.quantity == quantity]
        if not found:
            raise ValueError(f"no {quantity!r} limits were checked; checked: {sorted({c.quantity for c in self.checks})}")
        return max(found, key=lambda c: c.ratio)

    def time_scale(self) -> float:
        """The smallest uniform slow-down ``k`` that brings every checked limit within bounds.

        Stretching a motion in time, ``t -> t0 + k (t - t0)``, along the same
        path scales velocities by ``1/k`` and accelerations by ``1/k^2`` (also
        for joint motions mapped from a re-timed task-space plan:
        ``qd = J^-1 xd`` and ``qdd = J^-1 (xdd - Jd qd)`` scale the same way) and
        jerks by ``1/k^3``, so ``k = max(ratio_v, ratio_a^(1/2), ratio_j^(1/3))``
        over the checks; below 1 the motion could be faster. Multiply the
        duration by ``k``.

        From a trajectory (``exact``), the peaks are the closed-form extrema,
        so the stretched motion holds every limit (the binding one exactly, up
        to rounding). From samples, ``k`` only brings the *samples* within the
        limits: a peak between two samples can still exceed them after the
        stretch; pass the trajectory to :func:`check_limits` for a ``k`` that
        holds everywhere. Stretching in time does not move the positions: a
        position limit that is exceeded stays exceeded (``ok`` says so).

        Returns
        -------
        float
            The factor ``k`` (dimensionless, >= 0) by which to stretch the
            duration; ``0.0`` when every checked peak is 0 (a motion that does
            not move holds its rate limits at any speed).

        Examples
        --------
        Velocity 1.5 times its limit and acceleration 4 times its limit need
        ``k = max(1.5, sqrt(4)) = 2``:

        >>> t = np.linspace(0.0, 1.0, 3)
        >>> report = check_limits(t, [[0.0], [1.5], [0.0]], [[4.0], [0.0], [-4.0]], vmax=1.0, amax=1.0)
        >>> report.time_scale()
        2.0
        """
        if not self.checks:
            raise ValueError("no velocity, acceleration or jerk limits were checked; a time scale cannot move "
                             "positions")
        power = {"velocity": 1.0, "acceleration": 2.0, "jerk": 3.0}
        return float(max(c.ratio ** (1.0 / power[c.quantity]) for c in self.checks))

    def __str__(self) -> str:
        verdict = "all within limits" if self.ok else f"{len(self.violations)} limit(s) exceeded"
        if self.unchecked and self.ok:
            verdict = "all checked limits within"
        lines = [f"limit check: {verdict}"] + [f"  {c}" for c in self.checks + self.positions]
        return "\n".join(lines + [f"  not checked: {why}" for why in self.unchecked])


def _intervals(t: np.ndarray, mag: np.ndarray, limit: float, rtol: float) -> tuple[tuple[float, float], ...]:
    """Time intervals where ``mag > limit``, ends interpolated between samples."""
    over = mag > limit * (1 + rtol)
    if not np.any(over):
        return ()
    change = np.diff(over.astype(np.int8))
    starts = np.flatnonzero(change == 1) + 1  # first sample over
    ends = np.flatnonzero(change == -1)  # last sample over
    if over[0]:
        starts = np.insert(starts, 0, 0)
    if over[-1]:
        ends = np.append(ends, over.size - 1)

    def cross(i, j):  # the limit is crossed between samples i (under) and j (over)
        frac = (limit - mag[i]) / (mag[j] - mag[i])
        return float(t[i] + frac * (t[j] - t[i]))

    out = []
    for s, e in zip(starts, ends):
        a = float(t[0]) if s == 0 else cross(s - 1, s)
        b = float(t[-1]) if e == over.size - 1 else cross(e + 1, e)
        out.append((a, b))
    return tuple(out)


def check_limits(
    t: npt.ArrayLike | TrajectoryLike | Samples,
    vel: npt.ArrayLike | None = None,
    acc: npt.ArrayLike | None = None,
    vmax: npt.ArrayLike | None = None,
    amax: npt.ArrayLike | None = None,
    names: Sequence[str] | None = None,
    rtol: float = 1e-9,
    *,
    q_min: npt.ArrayLike | None = None,
    q_max: npt.ArrayLike | None = None,
    limits: Limits | None = None,
    pos: npt.ArrayLike | None = None,
    jmax: npt.ArrayLike | None = None,
) -> LimitReport:
    """Where, and by how much, a motion exceeds per-axis position, velocity, acceleration and jerk limits.

    Parameters
    ----------
    t : array_like (N,), or Trajectory or Samples
        Sample times (s), strictly increasing, N >= 2. Or the motion itself,
        with ``vel`` and ``acc`` left out: a :class:`Trajectory` is checked
        exactly (its closed-form peaks, between samples too: the report is
        ``exact``), and so is any motion whose ``to_ppoly()`` is exact (a
        :class:`armtraj.TimeOptimal` along a polynomial path);
        :class:`armtraj.Samples` (``t, q, qd, qdd``; ``armtraj.Motion`` is the
        same type) is checked at its samples.
    vel, acc : array_like, shape (N, n_axes) or (N,), or None
        Velocities (units/s) and accelerations (units/s^2) at ``t`` (e.g.
        ``Samples.qd``, ``Samples.qdd``); either may be ``None`` when its
        limit is ``None``; both ``None`` when ``t`` is a motion.
    vmax, amax : float or array_like, shape (n_axes,), or None
        Limits (> 0; ``inf`` is no limit on that axis) per axis (units/s,
        units/s^2); ``None`` skips that quantity.
    names : sequence of str, optional
        Axis names for the report, default ``q1, q2, ...``.
    rtol : float
        A value counts as exceeding when ``|value| > limit (1 + rtol)``, so a
        profile that runs exactly at its limit (:func:`trapezoid`) passes;
        finite, >= 0. A position counts as outside when it leaves
        ``[q_min, q_max]`` by more than ``rtol`` times the larger of the
        range's magnitude and 1e-300.
    q_min, q_max : float or array_like (n_axes,), optional
        Position limits (rad or m); either may be open (``None`` or inf).
        They need positions: a trajectory, samples, or ``pos``.
    limits : Limits, optional
        A robot's limits (``robot.limits``): each of ``vmax``, ``amax``,
        ``jmax``, ``q_min``, ``q_max`` not given separately is taken from it.
        What it holds that cannot be checked here is named in the report's
        ``unchecked``: its ``jmax`` when ``t`` is samples (they carry no jerk),
        its ``effort`` always (torques need the robot's dynamics:
        ``robot.inverse_dynamics(q, qd, qdd)``).
    pos : array_like, shape (N, n_axes), optional
        Positions at ``t`` when ``t`` is a time array and positions are checked.
    jmax : float or array_like, shape (n_axes,), optional
        Jerk limits (units/s^3), checked exactly on a trajectory (its
        piecewise-constant or polynomial third derivative, one-sided at its
        joints); samples carry no jerk, so an explicit ``jmax`` with them is a
        ``ValueError``.

    Returns
    -------
    LimitReport
        Per axis and quantity: the peak ``|value|``, its time, the limit, the
        ratio and the time intervals of violation (samples resolve them: the
        ends are interpolated linearly between neighbouring samples; for a
        trajectory, between 64 samples per segment and its peaks).

    Raises
    ------
    ValueError
        If ``t`` is not strictly increasing with ``N >= 2`` samples, both
        limits are ``None``, a limit is given without its samples, the
        samples do not have ``N`` rows or disagree in ``n_axes``, a limit is
        not > 0 per axis, ``names`` does not have ``n_axes`` entries,
        ``rtol`` is negative or not finite, or a value is not finite.

    Examples
    --------
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> vel = np.array([[0.0], [0.5], [1.0], [0.5], [0.0]])
    >>> report = check_limits(t, vel, None, vmax=0.75, amax=None)
    >>> report.ok, report.checks[0].ratio, report.checks[0].intervals
    (False, 1.3333333333333333, ((0.75, 1.25),))

    A trajectory is checked between samples too, and its ``time_scale()`` is
    exact (a quintic's peak velocity is ``15 d / (8 T)``):

    >>> import armtraj
    >>> report = check_limits(armtraj.quintic([0.0], [1.0], tf=1.0), vmax=1.0)
    >>> report.exact, report.time_scale()
    (True, 1.875)
    """
    chosen = from_limits(limits, vmax=vmax, amax=amax, jmax=jmax, q_min=q_min, q_max=q_max)
    vmax, amax, q_min, q_max = chosen["vmax"], chosen["amax"], chosen["q_min"], chosen["q_max"]
    if vmax is None and amax is None and chosen["jmax"] is None and q_min is None and q_max is None:
        raise ValueError("give at least one of vmax, amax, jmax, q_min and q_max (or limits=); all are None, so "
                         "nothing would be checked")
    rtol = _validate.nonnegative(rtol, "rtol")
    sampled = _sampled_motion(t)
    exact = isinstance(t, Trajectory) or (sampled is None and isinstance(t, TrajectoryLike))
    if jmax is not None and not exact:
        raise ValueError(f"jmax needs the motion itself (a Trajectory, or a motion whose to_ppoly() is exact): "
                         f"{'samples' if sampled is not None else 'sample arrays'} carry no jerk; pass the trajectory "
                         f"(check_limits(traj, jmax=...)) or leave jmax out")
    unchecked = _unchecked(limits, jerk=chosen["jmax"] is not None and not exact)
    jmax = chosen["jmax"] if exact else None
    if jmax is None and vmax is None and amax is None and q_min is None and q_max is None:
        raise ValueError("the only limit given, limits.jmax, cannot be checked on samples (they carry no jerk); "
                         "pass the trajectory itself")
    report = _check(t, vel, acc, vmax, amax, jmax, names, rtol, q_min, q_max, pos, sampled)
    return LimitReport(report.checks, report.exact, report.positions, unchecked)


def _unchecked(limits, jerk: bool) -> tuple[str, ...]:
    """What a ``limits=`` holds that :func:`check_limits` leaves, each with why."""
    out = []
    if jerk:
        out.append("jmax (samples carry no jerk: check the trajectory itself)")
    if limits is not None and limits.effort is not None:
        out.append("effort (joint torques need the robot's dynamics: robot.inverse_dynamics(q, qd, qdd), or "
                   "time_optimal(..., robot=robot, effort=...), which holds them)")
    return tuple(out)


def _check(t, vel, acc, vmax, amax, jmax, names, rtol, q_min, q_max, pos, sampled) -> LimitReport:
    """:func:`check_limits` once its limits are chosen."""
    if sampled is not None or isinstance(t, Trajectory):
        if vel is not None or acc is not None or pos is not None:
            raise ValueError(
                f"t is a {type(t).__name__}, which carries its own positions, velocities and accelerations; leave "
                f"vel, acc and pos out (check_limits(motion, vmax=..., amax=...))"
            )
        if sampled is None:
            return _check_trajectory(t, vmax, amax, names, rtol, position_bounds(q_min, q_max, t.n_axes), jmax)
        t, pos, vel, acc = sampled
    elif isinstance(t, TrajectoryLike):
        pieces, fit_error = as_pieces(t)  # exact pieces where the motion has them (a time-optimal one along a spline)
        if fit_error != 0.0:
            raise ValueError(
                f"t is a {type(t).__name__} whose pieces are not polynomials in time (its to_ppoly() is a fit, within "
                f"{fit_error:.2g}), so it cannot be checked exactly; check its samples: "
                f"check_limits(traj.at_rate(hz), vmax=..., amax=...)"
            )
        if vel is not None or acc is not None or pos is not None:
            raise ValueError(f"t is a {type(t).__name__}, which carries its own positions, velocities and "
                             f"accelerations; leave vel, acc and pos out (check_limits(motion, vmax=..., amax=...))")
        return _check_trajectory(pieces, vmax, amax, names, rtol, position_bounds(q_min, q_max, pieces.n_axes), jmax)
    elif not isinstance(t, (np.ndarray, list, tuple)) and np.ndim(t) == 0 and not isinstance(t, (int, float, np.number)):
        raise ValueError(f"t must be sample times (N,) with vel and acc, or a Trajectory or Samples, got {type(t).__name__}")
    t = _validate.increasing(t, "t", 2, "samples")
    if pos is None and (q_min is not None or q_max is not None):
        raise ValueError("q_min / q_max need the positions: pass pos= (N, n_axes), or the motion itself "
                         "(a Trajectory or Samples) as t")
    series = _rate_series(t, vel, acc, vmax, amax)
    parr = None if pos is None else _validate.rows(pos, "pos", t.size)
    shapes = [arr.shape for _, arr, _, _ in series] + ([] if parr is None else [parr.shape])
    n = shapes[0][1]
    if any(s[1] != n for s in shapes):
        raise ValueError(f"pos, vel and acc must have the same number of axes, got {shapes}")
    names = _validate.axis_names(names, n)
    checks = []
    for quantity, arr, lname, limit in series:
        lim = _validate.per_axis(limit, lname, n, allow_inf=True)
        checks += _sampled_checks(quantity, t, np.abs(arr), lim, names, rtol)
    positions = ()
    bounds = position_bounds(q_min, q_max, n)
    if bounds is not None:
        k_lo, k_hi = np.argmin(parr, axis=0), np.argmax(parr, axis=0)
        axes = np.arange(n)
        positions = _position_checks(t, parr, parr[k_lo, axes], t[k_lo], parr[k_hi, axes], t[k_hi], bounds, names, rtol)
    return LimitReport(tuple(checks), False, positions)


def _sampled_motion(x) -> tuple | None:
    """``(t, q, qd, qdd)`` of :class:`armtraj.Samples` (``armtraj.Motion`` is the same type), else None."""
    if isinstance(x, Samples):
        return x.t, x.q, x.qd, x.qdd
    return None


def _rate_series(t, vel, acc, vmax, amax) -> list:
    """``(quantity, samples (N, n), limit name, limit)`` for each of velocity and acceleration that has a limit."""
    series = []
    for values, limit, vname, lname, quantity in ((vel, vmax, "vel", "vmax", "velocity"),
                                                  (acc, amax, "acc", "amax", "acceleration")):
        if limit is None:
            continue
        if values is None:
            raise ValueError(f"{lname} is given but {vname} is None; pass {vname} of shape (N, n_axes) or {lname}=None")
        series.append((quantity, _validate.rows(values, vname, t.size), lname, limit))
    return series


def _sampled_checks(quantity, t, mag, lim, names, rtol) -> list[AxisLimit]:
    """One :class:`AxisLimit` per axis of the magnitudes ``mag`` ``(N, n)`` at ``t``: the peak is the largest
    sample, its time that of the first sample tied with it (:func:`armtraj.limits.peaks.first_peak`)."""
    first = first_peak(mag)
    return [AxisLimit(quantity, i, names[i], float(mag[:, i].max()), float(t[first[i]]), float(lim[i]),
                      _intervals(t, mag[:, i], lim[i], rtol)) for i in range(mag.shape[1])]


def _position_checks(t, q, lowest, t_lowest, highest, t_highest, bounds, names, rtol) -> tuple[PositionLimit, ...]:
    """One :class:`PositionLimit` per axis; intervals from the samples ``q`` ``(N, n)`` at ``t`` (a callable ``q``:
    ``q(t)`` gives them, and a callable ``t``: ``t()`` gives the times, called only when an axis leaves its range: a
    motion within its range needs neither)."""
    lo, hi = bounds
    # the tolerance per axis: rtol of the largest finite magnitude among its range and its extremes (tiny floor)
    vals = np.array([lo, hi, lowest, highest], dtype=float)
    mags = np.abs(vals)
    slack = (rtol * np.maximum(np.where(np.isfinite(mags), mags, 0.0).max(axis=0), 1e-300)).tolist()
    lo_l, hi_l, low_l, high_l = vals.tolist()
    beyond = [high_l[i] > hi_l[i] + slack[i] or low_l[i] < lo_l[i] - slack[i] for i in range(len(lo_l))]
    if callable(q):
        if not any(beyond):  # the samples lie within [lowest, highest], the exact extremes
            q = None
        else:
            t = t() if callable(t) else t
            q = q(t)
    out = []
    for i in range(len(lo_l)):
        intervals = ()
        if q is not None:
            over = np.maximum(q[:, i] - hi[i], lo[i] - q[:, i])  # > 0 outside the range
            if over.max() > slack[i] or beyond[i]:
                intervals = _intervals(t, over + slack[i], slack[i], 0.0)
        if not intervals and beyond[i]:  # between two samples
            at = t_highest[i] if high_l[i] > hi_l[i] + slack[i] else t_lowest[i]
            intervals = ((float(at), float(at)),)
        out.append(PositionLimit(i, names[i], low_l[i], float(t_lowest[i]), high_l[i], float(t_highest[i]), lo_l[i],
                                 hi_l[i], intervals))
    return tuple(out)


def _check_trajectory(traj: Trajectory, vmax, amax, names, rtol: float, bounds, jmax=None) -> LimitReport:
    """:func:`check_limits` of a trajectory: exact peaks; intervals from 64 samples per segment and the peaks."""
    n = traj.n_axes
    names = _validate.axis_names(names, n)
    b = traj._breaks

    def times(*peaks):  # the samples where an axis' intervals outside its limit are located: built only for one
        grid = (b[:-1, None] + np.diff(b)[:, None] * np.linspace(0.0, 1.0, 64)[None, :]).ravel()
        return np.unique(np.concatenate([grid, b, *peaks]))

    checks = []
    for order, limit, lname, quantity in ((1, vmax, "vmax", "velocity"), (2, amax, "amax", "acceleration"),
                                          (3, jmax, "jmax", "jerk")):
        if limit is None:
            continue
        lim = _validate.per_axis(limit, lname, n, allow_inf=True)
        peak, t_peak = peak_times(traj, order)
        over = peak > lim * (1 + rtol)  # the exact peaks: an axis within its limit needs no samples
        if over.any():
            ts = times(t_peak)
            mag = np.abs(traj.jerk(ts) if order == 3 else traj.evaluate(ts)[order])
        for i in range(n):
            checks.append(AxisLimit(quantity, i, names[i], float(peak[i]), float(t_peak[i]), float(lim[i]),
                                    _intervals(ts, mag[:, i], lim[i], rtol) if over[i] else ()))
    positions = ()
    if bounds is not None:
        lowest, t_lowest, highest, t_highest = position_range(traj)
        positions = _position_checks(lambda: times(t_lowest, t_highest), traj, lowest, t_lowest, highest, t_highest,
                                     bounds, names, rtol)
    return LimitReport(tuple(checks), True, positions)
