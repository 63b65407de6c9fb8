"""Velocity and acceleration limits: the minimum-time trapezoid and limit checks.

Beyond the paper. The paper's LSPB (Sec. IV-1) fixes the duration ``t_f`` and
a maximum velocity and derives the blend time; a practitioner usually has the
opposite data, the joint (or axis) velocity and acceleration limits, and
wants the shortest motion that respects both. :func:`trapezoid` builds it from
the same SymPy LSPB solution (:func:`armtraj.symbolic.lspb_solution`), and
:func:`check_limits` reports where a sampled motion exceeds given limits.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from . import _validate
from . import symbolic as S
from .trajectory import Trajectory, lspb_with_blend

__all__ = [
    "trapezoid",
    "minimum_time_solution",
    "check_limits",
    "LimitReport",
    "AxisLimit",
    "profile_peaks",
    "ProfilePeaks",
]


# --- symbolic: the minimum duration of an LSPB under velocity and acceleration limits ---

amax_sym = sp.Symbol("a_max", positive=True)
vmax_sym = sp.Symbol("v_max", positive=True)


@lru_cache(maxsize=None)
def minimum_time_solution() -> dict[str, sp.Expr]:
    """Blend time and duration of the fastest rest-to-rest LSPB, solved with SymPy.

    The LSPB of :func:`armtraj.symbolic.lspb_solution` has cruise velocity
    ``V(t_b) = (p_f - p_s) / (t_f - t_s - t_b)`` and blend acceleration
    ``V / t_b``. For a move of length ``p_f - p_s > 0``:

    - trapezoidal: the cruise velocity is ``v_max`` and the blend acceleration
      ``a_max``; solving both for ``(t_b, t_f)`` gives the duration;
    - triangular (``v_max`` is not reached, ``p_f - p_s < v_max^2 / a_max``):
      ``t_b = (t_f - t_s) / 2`` and the blend acceleration is ``a_max``.

    Returns a dict with ``"trapezoidal"`` and ``"triangular"``, each
    ``{"t_b": ..., "t_f": ...}`` in ``p_s, p_f, t_s, v_max, a_max``, and
    ``"switch"``: the distance ``v_max^2 / a_max`` below which the profile is
    triangular (where the two solutions agree).

    The closed forms of Spong, Hutchinson & Vidyasagar, Ch. 5, minimum-time LSPB (distance ``d = p_f - p_s``):

    >>> from armtraj.symbolic import t0 as t_s, p0 as p_s, pf as p_f
    >>> sol = minimum_time_solution()
    >>> d = p_f - p_s
    >>> sp.simplify(sol["trapezoidal"]["t_f"] - (t_s + d / vmax_sym + vmax_sym / amax_sym))
    0
    >>> sp.simplify(sol["triangular"]["t_f"] - (t_s + 2 * sp.sqrt(d / amax_sym)))
    0
    """
    lspb = S.lspb_solution()
    V_of_tb = lspb["V"]  # cruise velocity from t_b (paper's two blend tables + the linear segment)
    tf, tb = S.tf, S.tb
    dist = sp.Symbol("d", positive=True)  # p_f - p_s > 0, so that the square roots are real
    on_dist = {S.pf: S.p0 + dist}
    # trapezoidal: V(t_b) = v_max and V / t_b = a_max
    trap = sp.solve([V_of_tb.subs(on_dist) - vmax_sym, vmax_sym / tb - amax_sym], [tb, tf], dict=True)[0]
    # triangular: t_b = (t_f - t_s) / 2 and V(t_b) / t_b = a_max
    tri_tb = (tf - S.t0) / 2
    tri = sp.solve(sp.Eq((V_of_tb / tb).subs(tb, tri_tb).subs(on_dist), amax_sym), tf, dict=True)
    tri = [s for s in tri if sp.simplify(s[tf] - S.t0).is_positive][0]
    back = {dist: S.pf - S.p0}
    tri_tf = sp.simplify(tri[tf].subs(back))
    return {
        "trapezoidal": {"t_b": sp.simplify(trap[tb]), "t_f": sp.expand(trap[tf].subs(back))},
        "triangular": {"t_b": sp.simplify(tri_tb.subs(tf, tri_tf)), "t_f": tri_tf},
        "switch": vmax_sym**2 / amax_sym,
    }


@lru_cache(maxsize=None)
def _numeric():
    """Lambdified: min-time ``(t_b, t_f)`` on the unit path (trapezoidal, triangular)."""
    sol = minimum_time_solution()
    unit = {S.p0: 0, S.pf: 1, S.t0: 0}
    args = (vmax_sym, amax_sym)
    trap = sp.lambdify(args, [sol["trapezoidal"][k].subs(unit) for k in ("t_b", "t_f")], cse=True)
    tri = sp.lambdify(args, [sol["triangular"][k].subs(unit) for k in ("t_b", "t_f")], cse=True)
    return trap, tri


def trapezoid(p0, pf, vmax, amax, t0=0.0) -> Trajectory:
    """The minimum-time rest-to-rest trapezoidal (or triangular) velocity profile.

    Each axis may move at most ``vmax`` and accelerate at most ``amax``
    (scalars or one per axis, units of ``p`` per s and per s^2).

    **Synchronisation.** All axes share one blend time ``t_b`` and one duration
    ``t_f``, as in the paper's LSPB rule (one ``t_b`` for all axes, Sec. IV-1),
    so the motion is a straight line in the planning space:
    ``p(t) = p0 + (pf - p0) s(t)`` with one scalar profile ``s`` from 0 to 1.
    ``s`` gets the tightest of the axis limits scaled by the axis distance,
    ``v_s = min_i vmax_i / |pf_i - p0_i|`` and ``a_s = min_i amax_i / |pf_i - p0_i|``
    (over the axes that move), and is the minimum-time profile under those:
    trapezoidal, ``t_b = v_s / a_s`` and ``t_f - t0 = 1 / v_s + v_s / a_s``, when
    ``v_s^2 <= a_s``; otherwise triangular, ``t_b = (t_f - t0) / 2 = 1 / sqrt(a_s)``
    (:func:`minimum_time_solution`). So the slowest axis (the one whose limit
    binds) runs at its limit and every other axis stays below its own; when the
    velocity and the acceleration bind on different axes, ``t_f`` can exceed
    the largest single-axis minimum time. This is the shortest synchronised
    straight-line motion, not the shortest motion of independent axes.

    Parameters
    ----------
    p0, pf : array_like, shape (n_axes,)
        Start and end points (rad or m); at least one axis must move.
    vmax, amax : float or array_like, shape (n_axes,)
        Velocity (per s) and acceleration (per s^2) limits, > 0.
    t0 : float
        Start time (s).

    Returns
    -------
    Trajectory
        ``method="trapezoid"``. ``info`` holds ``blend_time`` (s),
        ``duration`` (s), ``profile`` (``"trapezoidal"`` or ``"triangular"``),
        ``velocity`` and ``acceleration`` (signed cruise velocity and blend
        acceleration per axis), and ``limiting_axes``
        (``{"velocity": i, "acceleration": j}``, the axes whose limits bind).

    Examples
    --------
    >>> traj = trapezoid([0.0, 0.0], [1.0, -0.5], vmax=0.5, amax=1.0)
    >>> traj.info["profile"], traj.info["blend_time"], traj.tf
    ('trapezoidal', 0.5, 2.5)
    >>> traj.info["velocity"].tolist(), traj.info["acceleration"].tolist()
    ([0.5, -0.25], [1.0, -0.5])
    >>> short = trapezoid([0.0], [0.1], vmax=0.5, amax=1.0)   # 0.1 < vmax^2/amax = 0.25
    >>> short.info["profile"], round(short.tf, 6)
    ('triangular', 0.632456)
    """
    p0 = np.atleast_1d(_validate.as_vectors(p0, "p0", width=None))
    pf = np.atleast_1d(_validate.as_vectors(pf, "pf", width=None))
    if p0.ndim != 1 or p0.shape != pf.shape:
        raise ValueError(f"p0 and pf must be 1-D of the same length, got shapes {p0.shape} and {pf.shape}")
    n = p0.size
    vmax = _validate.per_axis(vmax, "vmax", n)
    amax = _validate.per_axis(amax, "amax", n)
    t0 = _validate.scalar(t0, "t0")
    dist = np.abs(pf - p0)
    moving = dist > 0
    if not np.any(moving):
        raise ValueError("p0 equals pf on every axis: a move of length zero has no minimum time; give pf != p0")
    # limits of the path parameter s in [0, 1]: axis i needs |d_i| s' <= vmax_i, |d_i| s'' <= amax_i
    with np.errstate(over="ignore"):
        v_ratio = np.where(moving, vmax / np.where(moving, dist, 1.0), np.inf)
        a_ratio = np.where(moving, amax / np.where(moving, dist, 1.0), np.inf)
    i_v, i_a = int(np.argmin(v_ratio)), int(np.argmin(a_ratio))
    v_s, a_s = float(v_ratio[i_v]), float(a_ratio[i_a])
    if not (np.isfinite(v_s) and np.isfinite(a_s)):
        raise ValueError(
            f"the move is too short to resolve in time: max |pf - p0| = {dist.max():.3g} is below "
            f"floating-point resolution next to the limits; give a longer move"
        )
    trap, tri = _numeric()
    if v_s <= np.sqrt(a_s):  # v_s^2 / a_s <= 1: the unit path is long enough to reach v_s
        profile, (tb, T) = "trapezoidal", trap(v_s, a_s)
    else:
        profile, (tb, T) = "triangular", tri(v_s, a_s)
    tb, T = float(tb), float(T)
    if not (t0 + T > t0 and tb > 0):
        raise ValueError(
            f"the move is too short to resolve in time: its minimum duration {T:.3g} s vanishes next to "
            f"t0 = {t0:g} s in floating point; give a longer move (max |pf - p0| = {dist.max():.3g}) or t0 nearer 0"
        )
    info = {"duration": T, "profile": profile, "limiting_axes": {"velocity": i_v, "acceleration": i_a}}
    traj = lspb_with_blend(p0, pf, t0 + T, tb, t0, method="trapezoid", info=info)
    traj.info["acceleration"] = traj.info["velocity"] / tb  # the cruise velocity is reached in t_b
    return traj


# --- limit checks ---


@dataclass(frozen=True)
class AxisLimit:
    """One quantity of one axis against its limit.

    ``peak`` is ``max |value|`` over the samples, at time ``t_peak`` (s);
    ``ratio = peak / limit``; ``intervals`` are the time intervals (s) where
    ``|value|`` exceeds the limit, their ends interpolated linearly between
    the neighbouring samples (an interval touching the first or last sample
    ends there).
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
        return self.peak / self.limit

    @property
    def exceeded(self) -> bool:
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
        """The check of ``quantity`` (``"velocity"`` or ``"acceleration"``) with the largest ratio."""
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


def check_limits(t, vel, acc, vmax, amax, names=None, rtol=1e-9) -> LimitReport:
    """Where, and by how much, a sampled motion exceeds per-axis velocity/acceleration limits.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times (s), strictly increasing, N >= 2.
    vel, acc : array_like, shape (N, n_axes)
        Velocities and accelerations at ``t`` (e.g. ``Motion.vel``,
        ``Motion.acc``); ``acc`` may be ``None`` when ``amax`` is ``None``.
    vmax, amax : float or array_like, shape (n_axes,), or None
        Limits (> 0) per axis; ``None`` skips that quantity (not both).
    names : sequence of str, optional
        Axis names for the report, default ``q1, q2, ...``.
    rtol : float
        A value counts as exceeding when ``|value| > limit (1 + rtol)``, so a
        profile that runs exactly at its limit (:func:`trapezoid`) passes.

    Returns
    -------
    LimitReport
        Per axis and quantity: the peak ``|value|``, its time, the limit, the
        ratio and the time intervals of violation (samples resolve them: the
        ends are interpolated linearly between neighbouring samples).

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
    n : int
        Number of samples over the whole duration (>= 2).
    jump_tol : float
        Relative tolerance (>= 0) below which an acceleration jump is round-off.

    Returns
    -------
    ProfilePeaks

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
