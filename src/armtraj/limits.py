"""Velocity and acceleration limits: where a motion exceeds them, and the peaks of a trajectory.

Beyond the paper: :func:`check_limits` reports where a sampled motion exceeds
per-axis limits (and how much slower it would have to run);
:func:`profile_peaks` gives the peak velocity, acceleration and jerk of a
trajectory and its acceleration jumps. The minimum-time trapezoid that meets
given limits is :func:`armtraj.trapezoid` (:mod:`armtraj.generators`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from . import _validate
from .trajectory import Trajectory

__all__ = [
    "check_limits",
    "LimitReport",
    "AxisLimit",
    "profile_peaks",
    "ProfilePeaks",
]


# --- limit checks ---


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
        ``"velocity"`` or ``"acceleration"``.
    axis : int
        Index of the axis, ``0 <= axis < n_axes``.
    name : str
        Name of the axis (e.g. ``"q1"``).
    peak : float
        ``max |value|`` over the samples (units/s or units/s^2).
    t_peak : float
        Time of the peak (s).
    limit : float
        The limit, > 0 (units/s or units/s^2).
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
class LimitReport:
    """Result of :func:`check_limits`: one :class:`AxisLimit` per checked axis and quantity."""

    checks: tuple[AxisLimit, ...]

    @property
    def ok(self) -> bool:
        """True when no limit is exceeded anywhere."""
        return not any(c.exceeded for c in self.checks)

    @property
    def violations(self) -> tuple[AxisLimit, ...]:
        """The checks whose limit is exceeded."""
        return tuple(c for c in self.checks if c.exceeded)

    def worst(self, quantity: str) -> AxisLimit:
        """The check of ``quantity`` (``"velocity"`` or ``"acceleration"``) with the largest ratio.

        Parameters
        ----------
        quantity : str
            ``"velocity"`` or ``"acceleration"``; it must have been checked.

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
        ``qd = J^-1 xd`` and ``qdd = J^-1 (xdd - Jd qd)`` scale the same way), so
        ``k = max(ratio_v, sqrt(ratio_a))`` over the checks; below 1 the motion
        could be faster. Multiply the duration by ``k``.

        Returns
        -------
        float
            The factor ``k`` (dimensionless, > 0) by which to stretch the
            duration.

        Examples
        --------
        Velocity 1.5 times its limit and acceleration 4 times its limit need
        ``k = max(1.5, sqrt(4)) = 2``:

        >>> t = np.linspace(0.0, 1.0, 3)
        >>> report = check_limits(t, [[0.0], [1.5], [0.0]], [[4.0], [0.0], [-4.0]], vmax=1.0, amax=1.0)
        >>> report.time_scale()
        2.0
        """
        return float(max(c.ratio if c.quantity == "velocity" else np.sqrt(c.ratio) for c in self.checks))

    def __str__(self) -> str:
        verdict = "all within limits" if self.ok else f"{len(self.violations)} limit(s) exceeded"
        return "\n".join([f"limit check: {verdict}"] + [f"  {c}" for c in self.checks])


def _intervals(t, mag, limit, rtol):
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


def _limit_vector(value, name, n):
    if value is None:
        return None
    return _validate.per_axis(value, name, n)


def check_limits(
    t: npt.ArrayLike,
    vel: npt.ArrayLike | None,
    acc: npt.ArrayLike | None,
    vmax: npt.ArrayLike | None,
    amax: npt.ArrayLike | None,
    names: Sequence[str] | None = None,
    rtol: float = 1e-9,
) -> LimitReport:
    """Where, and by how much, a sampled motion exceeds per-axis velocity/acceleration limits.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times (s), strictly increasing, N >= 2.
    vel, acc : array_like, shape (N, n_axes) or (N,), or None
        Velocities (units/s) and accelerations (units/s^2) at ``t`` (e.g.
        ``Motion.vel``, ``Motion.acc``); either may be ``None`` when its
        limit is ``None``.
    vmax, amax : float or array_like, shape (n_axes,), or None
        Limits (> 0) per axis (units/s, units/s^2); ``None`` skips that
        quantity (not both).
    names : sequence of str, optional
        Axis names for the report, default ``q1, q2, ...``.
    rtol : float
        A value counts as exceeding when ``|value| > limit (1 + rtol)``, so a
        profile that runs exactly at its limit (:func:`trapezoid`) passes;
        finite, >= 0.

    Returns
    -------
    LimitReport
        Per axis and quantity: the peak ``|value|``, its time, the limit, the
        ratio and the time intervals of violation (samples resolve them: the
        ends are interpolated linearly between neighbouring samples).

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
    """
    t = np.asarray(_validate.as_vectors(t, "t", width=None), dtype=float)
    if t.ndim != 1 or t.size < 2:
        raise ValueError(f"t must be 1-D with at least 2 samples, got shape {t.shape}")
    if not np.all(np.diff(t) > 0):
        i = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise ValueError(f"t must be strictly increasing, but t[{i + 1}] = {t[i + 1]:g} <= t[{i}] = {t[i]:g}")
    if vmax is None and amax is None:
        raise ValueError("give at least one of vmax and amax; both are None, so nothing would be checked")
    series = []
    for values, limit, vname, lname, quantity in ((vel, vmax, "vel", "vmax", "velocity"), (acc, amax, "acc", "amax", "acceleration")):
        if limit is None:
            continue
        if values is None:
            raise ValueError(f"{lname} is given but {vname} is None; pass {vname} of shape (N, n_axes) or {lname}=None")
        arr = _validate.as_vectors(values, vname, width=None)
        if arr.ndim == 1:
            arr = arr[:, None]
        if arr.ndim != 2 or arr.shape[0] != t.size:
            raise ValueError(f"{vname} must have shape ({t.size}, n_axes) to match t, got shape {np.shape(values)}")
        series.append((quantity, arr, lname, limit))
    n = series[0][1].shape[1]
    if any(arr.shape[1] != n for _, arr, _, _ in series):
        raise ValueError(f"vel and acc must have the same number of axes, got {[a.shape for _, a, _, _ in series]}")
    if names is None:
        names = tuple(f"q{i + 1}" for i in range(n))
    names = tuple(str(s) for s in names)
    if len(names) != n:
        raise ValueError(f"names must have {n} entries (one per axis), got {len(names)}")
    rtol = float(rtol)
    if not (np.isfinite(rtol) and rtol >= 0):
        raise ValueError(f"rtol must be finite and >= 0, got {rtol}")
    checks = []
    for quantity, arr, lname, limit in series:
        lim = _limit_vector(limit, lname, n)
        mag = np.abs(arr)
        for i in range(n):
            k = int(np.argmax(mag[:, i]))
            checks.append(
                AxisLimit(
                    quantity, i, names[i], float(mag[k, i]), float(t[k]), float(lim[i]),
                    _intervals(t, mag[:, i], lim[i], rtol),
                )
            )
    return LimitReport(tuple(checks))


# --- peaks of a trajectory, with its acceleration jumps ---


@dataclass(frozen=True, eq=False)
class ProfilePeaks:
    """Peak magnitudes of one trajectory, per axis (units of ``p`` per s, s^2, s^3).

    ``jerk`` is the largest ``|d^3 p / dt^3|`` inside the segments; where the
    acceleration jumps the jerk is an impulse (unbounded), and
    ``acceleration_jump`` is the largest such jump, at the segment joints and
    at the two ends (the arm is at rest before ``t0`` and after ``tf``).

    Attributes
    ----------
    method : str
        The trajectory's ``method``.
    duration : float
        ``tf - t0`` (s).
    velocity, acceleration, jerk : numpy.ndarray, shape (n_axes,)
        Peak ``|v|`` (units/s), ``|a|`` (units/s^2), ``|j|`` inside the
        segments (units/s^3).
    acceleration_jump : numpy.ndarray, shape (n_axes,)
        Largest acceleration jump, including from and to rest (units/s^2).
    """

    method: str
    duration: float
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    acceleration_jump: np.ndarray

    @property
    def jerk_bounded(self) -> np.ndarray:
        """Per axis: True when the acceleration is continuous everywhere (finite jerk)."""
        return self.acceleration_jump == 0

    def __str__(self) -> str:
        def fmt(a):
            return "(" + ", ".join(f"{x:.4f}" for x in a) + ")"

        return (
            f"{self.method}: t_f - t0 = {self.duration:.4f} s, peak |v| {fmt(self.velocity)}, "
            f"|a| {fmt(self.acceleration)}, |j| inside segments {fmt(self.jerk)}, "
            f"largest acceleration jump {fmt(self.acceleration_jump)}"
        )


def _derivative_values(local, order, tau):
    """``(len(tau), n_axes)`` values of the ``order``-th derivative of local coefficients ``(n_axes, deg+1)``."""
    return np.array([np.polyval(np.polyder(c, order), tau) for c in local]).T


def profile_peaks(traj: Trajectory, n: int = 2001, jump_tol: float = 1e-12) -> ProfilePeaks:
    """Peak ``|v|``, ``|a|``, ``|jerk|`` of ``traj`` and its acceleration jumps.

    Each segment is sampled on its own closed interval (about ``n`` samples in
    all, at least 3 per segment), so both sides of every joint count; the
    jumps are exact, from the segment polynomials at their ends. Jumps below
    ``jump_tol`` times the peak acceleration count as zero (round-off).

    Parameters
    ----------
    traj : Trajectory
        A piecewise polynomial trajectory (positions in m or rad).
    n : int
        Number of samples over the whole duration (>= 2).
    jump_tol : float
        Relative tolerance (finite, >= 0) below which an acceleration jump is
        round-off.

    Returns
    -------
    ProfilePeaks
        Per axis ``(n_axes,)``: peak ``|v|`` (units/s), ``|a|`` (units/s^2),
        ``|jerk|`` inside the segments (units/s^3) and the largest
        acceleration jump (units/s^2); and the duration (s).

    Raises
    ------
    ValueError
        If ``traj`` is not a :class:`Trajectory`, ``n`` is not an integer
        >= 2, or ``jump_tol`` is negative or not finite.

    Examples
    --------
    A rest-to-rest cubic starts and ends with ``|a| = 6 d / T^2`` (Spong
    eq. 5.4 with zero end velocities): a jump from rest, so its jerk is
    unbounded there; the quintic has none.

    >>> import armtraj
    >>> cub = profile_peaks(armtraj.cubic([0.0], [1.0], tf=1.0))
    >>> cub.acceleration_jump.tolist(), cub.jerk_bounded.tolist()
    ([6.0], [False])
    >>> profile_peaks(armtraj.quintic([0.0], [1.0], tf=1.0)).jerk_bounded.tolist()
    [True]
    """
    if not isinstance(traj, Trajectory):
        raise ValueError(f"traj must be an armtraj Trajectory, got {type(traj).__name__}")
    if isinstance(n, bool) or not float(n).is_integer() or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    jump_tol = float(jump_tol)
    if not (np.isfinite(jump_tol) and jump_tol >= 0):
        raise ValueError(f"jump_tol must be finite and >= 0, got {jump_tol}")
    total = traj.tf - traj.t0
    peaks = np.zeros((3, traj.n_axes))
    ends = [np.zeros(traj.n_axes)]  # at rest before t0
    for seg in traj.segments:
        dur = seg.t_end - seg.t_start
        tau = np.linspace(0.0, dur, max(3, int(round(n * dur / total))))
        for k in range(3):
            peaks[k] = np.maximum(peaks[k], np.max(np.abs(_derivative_values(seg.local, k + 1, tau)), axis=0))
        a_ends = _derivative_values(seg.local, 2, np.array([0.0, dur]))
        ends += [a_ends[0], a_ends[1]]
    ends.append(np.zeros(traj.n_axes))  # at rest after tf
    ends = np.array(ends)
    jumps = np.abs(ends[1::2] - ends[0::2])  # (rest, start of 1st), (end of k, start of k+1), (end of last, rest)
    largest = np.max(jumps, axis=0)
    largest = np.where(largest > jump_tol * np.maximum(peaks[1], np.finfo(float).tiny), largest, 0.0)
    return ProfilePeaks(traj.method, total, peaks[0], peaks[1], peaks[2], largest)
