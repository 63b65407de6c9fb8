"""Through waypoints, fast: the paper's Experiment II asked again under joint limits (issue 21).

Five ways through the same joint waypoints of the paper's RRR arm, under the same joint limits
(:data:`VMAX`, :data:`AMAX`, and :data:`JMAX` for the jerk-limited one):

1. ``"lspb"``: Craig's LSPB through via points (the paper's method, :func:`armtraj.lspb_via`) at
   the paper's times, then stretched uniformly in time until the tightest limit binds;
2. ``"lspb_fake"``: the same with pseudo via points (``fake_waypoints=True``);
3. ``"spline"``: the clamped spline through the points at chord-length times
   (:func:`armtraj.spline_through`), timed by :func:`armtraj.time_optimal`;
4. ``"blend"``: Kunz and Stilman's blended path (:func:`armtraj.blend_through`, circular arcs
   within :data:`MAX_DEVIATION`), timed by :func:`armtraj.time_optimal`;
5. ``"smooth_jerk"``: the curvature-continuous blend (``kind="smooth"``) with jerk-limited timing
   (``time_optimal(..., jmax=JMAX)``), each piece between cusps from rest to rest.

:func:`problems` gives the two waypoint sets (Experiment II through the arm's IK, and a harder
seeded set of eight points with a full reversal, :func:`hard_waypoints`); :func:`compare` builds
every method on one set and measures it (:class:`MethodResult`); the chapter
``book/through_waypoints.ipynb`` prints and draws these, ``tests/paper/test_waypoints_fast.py``
checks them.
"""

from __future__ import annotations

import textwrap
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

import armtraj
from armtraj import via

from .data import EXPERIMENT_1, EXPERIMENT_2
from .experiment2 import path_points, robots

__all__ = [
    "VMAX",
    "AMAX",
    "JMAX",
    "MAX_DEVIATION",
    "HARD_SEED",
    "WAYPOINT_METHODS",
    "METHOD_LABELS",
    "EXACT_METHODS",
    "hard_waypoints",
    "problems",
    "MethodResult",
    "plan_method",
    "compare",
    "dense_times",
    "jerk_at",
    "ordering",
    "format_table",
    "summary",
    "path_curves",
    "rate_curves",
]

#: Joint velocity limit (rad/s), every joint: the paper's joint limit of the articulated arm (Sec. V-B).
VMAX = float(EXPERIMENT_1.joint_vmax("articulated"))
#: Joint acceleration limit (rad/s^2), every joint: the paper's Experiment II joint acceleration (Sec. VI-B).
AMAX = float(EXPERIMENT_2.amax_joint)
#: Joint jerk limit (rad/s^3), every joint, of the jerk-limited method: our choice (the paper gives none).
JMAX = 0.2
#: Largest distance (rad, Euclidean over the joints) of the blended paths from each interior waypoint.
MAX_DEVIATION = 0.1
#: The seed of :func:`hard_waypoints`.
HARD_SEED = 21
#: Spacing (s) of the hard set's times for LSPB: the paper's 10 s between path points.
SPACING = 10.0

WAYPOINT_METHODS = ("lspb", "lspb_fake", "spline", "blend", "smooth_jerk")
METHOD_LABELS = {
    "lspb": "LSPB via points (Craig)",
    "lspb_fake": "LSPB, pseudo via points",
    "spline": "spline + time-optimal",
    "blend": "circular blend + time-optimal",
    "smooth_jerk": "smooth blend + jerk-limited",
}
#: The methods that pass through every waypoint by construction.
EXACT_METHODS = ("lspb_fake", "spline")

_N_DENSE = 20001  # samples in time for every peak (plus the motion's breakpoints)
_FD_STEP = 1e-5  # s: central differences of the acceleration, where no exact jerk is known
_JUMP_STEP = 1e-9  # s: either side of a breakpoint, for the acceleration jump


def hard_waypoints(seed: int = HARD_SEED, m: int = 8, start=None) -> np.ndarray:
    """``(m, 3)`` joint waypoints (rad): steps of random direction and 0.3-0.9 rad, one a full reversal.

    The idea of ``tests/fuzz/draws.py`` (random steps, U-turns), fixed here: the steps are drawn
    from ``numpy.random.default_rng(seed)``, and step 4 (waypoint 4 to 5, numbered from 0)
    reverses step 3, so waypoint 5 is waypoint 3 again and every path through them must stop at
    waypoint 4. ``start`` defaults to Experiment II's first joint point.
    """
    if m < 6:
        raise ValueError(f"m must be at least 6 (the reversal is the fifth step), got {m!r}")
    if start is None:
        start = path_points(robots()["articulated"], "joint")[1][0]
    rng = np.random.default_rng(seed)
    steps = []
    for _ in range(m - 1):
        d = rng.normal(size=3)
        steps.append(d / np.linalg.norm(d) * rng.uniform(0.3, 0.9))
    steps[4] = -steps[3]
    return np.vstack([np.asarray(start, dtype=float), np.asarray(start, dtype=float) + np.cumsum(steps, axis=0)])


def problems() -> dict:
    """``{name: (times (m,), points (m, 3))}``: Experiment II's joint points (IK, elbow down) and the hard set.

    The times are the paper's (0, 10, 20, 30 s) and, for the hard set, :data:`SPACING` apart; only
    the LSPB methods use them.
    """
    times, q = path_points(robots()["articulated"], "joint")
    hard = hard_waypoints()
    return {"Experiment II": (np.asarray(times, dtype=float), q),
            "hard set": (SPACING * np.arange(hard.shape[0], dtype=float), hard)}


@dataclass(frozen=True)
class MethodResult:
    """One method through one waypoint set, measured.

    ``distances`` (rad, Euclidean over the joints): per waypoint, how close the motion comes
    (the blends' geometric deviation; Craig's LSPB its closest approach; the others at the time
    they pass it). ``peak_velocity_ratio``, ``peak_acceleration_ratio``: largest ``|qd|/VMAX``,
    ``|qdd|/AMAX`` on :func:`dense_times`. ``peak_jerk`` (rad/s^3): the largest joint jerk
    *between* the breakpoints (``jerk_source`` says how it is known); ``acceleration_jump``
    (rad/s^2): the largest jump of a joint acceleration at a breakpoint, where the jerk is an
    impulse. ``time_scale``: LSPB's stretch of the paper's times; ``blend_acceleration`` the
    blend acceleration (rad/s^2) it was planned with before the stretch.
    """

    method: str
    label: str
    motion: object
    duration: float
    distances: np.ndarray
    peak_velocity_ratio: float
    peak_acceleration_ratio: float
    peak_jerk: float
    acceleration_jump: float
    jerk_source: str
    extra: dict = field(default_factory=dict)

    @property
    def largest_distance(self) -> float:
        return float(np.max(self.distances))


def dense_times(motion, n: int = _N_DENSE) -> np.ndarray:
    """``n`` times evenly over the motion and its breakpoints (s), sorted, unique."""
    return np.unique(np.concatenate([np.linspace(motion.t0, motion.tf, n), np.asarray(motion.breakpoints)]))


def _exact_pp(motion):
    if hasattr(motion, "jerk"):
        return None
    pp = motion.to_ppoly()
    return pp if getattr(pp, "exact", False) else None


def jerk_at(motion, t) -> tuple[np.ndarray, str]:
    """Joint jerk ``(N, n)`` (rad/s^3) at ``t`` between breakpoints, and how it is known.

    ``"pieces"``: the third derivative of the motion's own polynomial pieces (a
    :class:`armtraj.Trajectory`, a time-optimal motion along a polynomial path); ``"analytic"``: the
    jerk-limited motion's ``q' s''' + 3 q'' s' s'' + q''' s'^3``; ``"finite differences"``: central
    differences of the acceleration ``h`` = 1e-5 s apart, NaN where a breakpoint lies within ``h``
    (the acceleration may jump there).
    """
    t = np.asarray(t, dtype=float)
    if hasattr(motion, "jerk"):
        return np.asarray(motion.jerk(t)), ("pieces" if isinstance(motion, armtraj.Trajectory) else "analytic")
    pp = _exact_pp(motion)
    if pp is not None:
        return pp(t, 3), "pieces"
    h = _FD_STEP
    lo, hi = np.clip(t - h, motion.t0, motion.tf), np.clip(t + h, motion.t0, motion.tf)
    jerk = (motion.evaluate(hi)[2] - motion.evaluate(lo)[2]) / (hi - lo)[:, None]
    bp = np.asarray(motion.breakpoints)
    near = np.searchsorted(bp, lo, side="right") < np.searchsorted(bp, hi, side="left")
    jerk[near] = np.nan
    return jerk, "finite differences"


def _acceleration_jump(motion) -> float:
    bp = np.asarray(motion.breakpoints)
    inner = bp[(bp > motion.t0 + 2 * _JUMP_STEP) & (bp < motion.tf - 2 * _JUMP_STEP)]
    ends = np.abs(np.concatenate([motion.evaluate([motion.t0])[2], motion.evaluate([motion.tf])[2]]))  # from rest
    if inner.size == 0:
        return float(ends.max())
    after, before = motion.evaluate(inner + _JUMP_STEP)[2], motion.evaluate(inner - _JUMP_STEP)[2]
    return float(max(np.max(np.abs(after - before)), ends.max()))


def _closest(motion, point, t_guess, window) -> float:
    """Smallest distance (rad) of the motion from ``point`` within ``window`` s of ``t_guess``."""
    lo, hi = max(motion.t0, t_guess - window), min(motion.tf, t_guess + window)
    t = np.linspace(lo, hi, 2001)
    d = np.linalg.norm(motion.evaluate(t)[0] - point, axis=1)
    k = int(np.argmin(d))
    a, b = t[max(k - 1, 0)], t[min(k + 1, t.size - 1)]
    if b > a:
        res = minimize_scalar(lambda s: float(np.linalg.norm(motion.evaluate([s])[0][0] - point)),
                              bounds=(a, b), method="bounded", options={"xatol": 1e-12 * max(1.0, motion.tf)})
        return float(min(d[k], res.fun))
    return float(d[k])


def _lspb(times, points, fake):
    """LSPB at the paper's times with the blend acceleration ``c * AMAX`` that, stretched, is fastest.

    Stretching ``t -> k t`` scales velocities by ``1/k`` and accelerations by ``1/k^2``, so the
    stretched plan is ``lspb_via(k * times, points, c AMAX / k^2)``, exactly; ``k`` is
    :meth:`armtraj.limits.LimitReport.time_scale` of the exact check, and ``c`` minimises it between
    1.001 times the smallest feasible blend acceleration (:func:`armtraj.via.min_amax`; the blends
    then nearly fill their segments) and the limit.
    """
    c_min = float(np.max(via.min_amax(times, points)) / AMAX) * 1.001

    def k_of(c):
        try:
            traj = armtraj.lspb_via(times, points, c * AMAX, fake_waypoints=fake)
        except ValueError:  # blends too slow for the times (pseudo via points need more than real ones)
            return np.inf
        return armtraj.check_limits(traj, vmax=VMAX, amax=AMAX).time_scale()

    if c_min >= 1.0:
        raise ValueError(f"the paper's times need a blend acceleration above AMAX = {AMAX} rad/s^2")
    res = minimize_scalar(lambda c: min(k_of(c), 1e6), bounds=(c_min, 1.0), method="bounded",
                          options={"xatol": 1e-6})
    c = float(res.x) if res.fun < k_of(1.0) else 1.0
    k = k_of(c)
    traj = armtraj.lspb_via(k * times, points, c * AMAX / k**2, fake_waypoints=fake)
    return traj, {"time_scale": k, "blend_acceleration": c * AMAX, "times": k * times}


def plan_method(method: str, times, points):
    """``(motion, extra)`` of one of :data:`WAYPOINT_METHODS` through ``points`` (``times`` for LSPB only)."""
    times, points = np.asarray(times, dtype=float), np.asarray(points, dtype=float)
    if method in ("lspb", "lspb_fake"):
        return _lspb(times, points, method == "lspb_fake")
    if method == "spline":
        chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])
        timed = armtraj.time_optimal(armtraj.spline_through(chord, points), VMAX, AMAX)
        return timed, {"times": timed.time_at(chord), "path_times": chord}
    if method == "blend":
        path = armtraj.blend_through(points, MAX_DEVIATION)
        return armtraj.time_optimal(path, VMAX, AMAX), {"path": path}
    if method == "smooth_jerk":
        path = armtraj.blend_through(points, MAX_DEVIATION, kind="smooth")
        timed = armtraj.time_optimal(path, VMAX, AMAX, jmax=JMAX)  # split at the cusps, rest to rest (JerkJoined)
        return timed, {"path": path, "jerk_unlimited_duration": timed.info["jerk_unlimited_duration"],
                       "peak_bounds": timed.info["peak_bounds"]}
    raise ValueError(f"method must be one of {WAYPOINT_METHODS}, got {method!r}")


def _distances(method, motion, extra, times, points) -> np.ndarray:
    if method in ("blend", "smooth_jerk"):
        ends = [np.linalg.norm(motion.evaluate([motion.t0])[0][0] - points[0]),
                np.linalg.norm(motion.evaluate([motion.tf])[0][0] - points[-1])]
        return np.concatenate([[ends[0]], extra["path"].deviation, [ends[1]]])
    at = np.asarray(extra["times"], dtype=float)
    d = np.linalg.norm(motion.evaluate(at)[0] - points, axis=1)
    if method == "lspb":  # Craig's blends cut the corners: its closest approach, not only at the via time
        gaps = np.diff(at)
        for i in range(1, len(at) - 1):
            d[i] = min(d[i], _closest(motion, points[i], at[i], 0.5 * min(gaps[i - 1], gaps[i])))
    return d


def compare(times, points) -> dict:
    """``{method: MethodResult}`` of every one of :data:`WAYPOINT_METHODS` through one waypoint set."""
    points = np.asarray(points, dtype=float)
    out = {}
    for method in WAYPOINT_METHODS:
        motion, extra = plan_method(method, times, points)
        t = dense_times(motion)
        _, qd, qdd = motion.evaluate(t)
        jerk, source = jerk_at(motion, t)
        out[method] = MethodResult(
            method, METHOD_LABELS[method], motion, float(motion.tf - motion.t0),
            _distances(method, motion, extra, times, points),
            float(np.max(np.abs(qd)) / VMAX), float(np.max(np.abs(qdd)) / AMAX),
            float(np.nanmax(np.abs(jerk))), _acceleration_jump(motion), source, extra)
    return out


def ordering(results: dict) -> list[str]:
    """The methods from the shortest duration to the longest."""
    return sorted(results, key=lambda m: results[m].duration)


def _small(value: float, bound: str, fmt: str) -> str:
    return f"< {bound}" if value < float(bound) else format(value, fmt)


_SOURCE_SHORT = {"pieces": "pieces", "analytic": "analytic", "finite differences": "fin. diff."}


def format_table(results: dict) -> str:
    """The side-by-side table of one waypoint set: duration, largest waypoint distance, peaks, jerk.

    Durations to 4 significant digits; a distance below 1e-9 rad or a jump below 1e-6 rad/s^2 is
    printed as that bound (an exact pass: its digits would be one machine's rounding). Lines fit
    the book's text column (90 characters).
    """
    lines = [f"{'method':<30} {'duration':>8} {'distance':>9} {'|qdd|/':>7} {'|jerk|':>10} {'accel.':>9}  jerk",
             f"{'':<30} {'(s)':>8} {'(rad)':>9} {'amax':>7} {'(rad/s^3)':>10} {'jump':>9}  from"]
    for r in results.values():
        lines.append(
            f"{r.label:<30} {r.duration:>8.4g} {_small(r.largest_distance, '1e-9', '.4f'):>9} "
            f"{r.peak_acceleration_ratio:>7.4f} {r.peak_jerk:>#10.3g} {_small(r.acceleration_jump, '1e-6', '.3g'):>9}"
            f"  {_SOURCE_SHORT[r.jerk_source]}")
    return "\n".join(lines)


def summary(by_problem: dict, width: int = 100) -> str:
    """The chapter's conclusions (a Markdown list, lines of ``width``), every number read from
    ``{problem: {method: MethodResult}}``."""
    L = METHOD_LABELS
    out = []
    for name, res in by_problem.items():
        order = ordering(res)
        within = [m for m in order if res[m].largest_distance <= MAX_DEVIATION * (1 + 1e-9)]
        b, s, j, c, f = (res[m] for m in ("blend", "spline", "smooth_jerk", "lspb", "lspb_fake"))
        out.append(
            f"- **{name}**: fastest is *{L[order[0]]}* ({res[order[0]].duration:.4g} s), slowest "
            f"*{L[order[-1]]}* ({res[order[-1]].duration:.4g} s). Of the motions that pass every waypoint "
            f"within {MAX_DEVIATION:g} rad, *{L[within[0]]}* is fastest; the circular blend takes "
            f"{b.duration / s.duration:.1%} of the spline's time, deviating up to {b.largest_distance:.3g} rad. "
            f"Craig's LSPB comes no closer than {c.largest_distance:.3g} rad to some waypoint; pseudo via points "
            f"make it pass every one, in {f.duration / c.duration - 1:.1%} more time. The jerk limit of "
            f"{JMAX:g} rad/s^3 costs {j.duration / b.duration - 1:+.1%} against the circular blend "
            f"({j.duration / j.extra['jerk_unlimited_duration'] - 1:+.1%} against its own path timed without a "
            f"jerk limit), and its peak jerk is {j.peak_jerk / JMAX:.1%} of the limit where the others' "
            f"accelerations jump by up to {max(r.acceleration_jump for r in res.values()):.3g} rad/s^2.")
    return "\n".join(textwrap.fill(line, width, subsequent_indent="  ", break_on_hyphens=False) for line in out)


def path_curves(results: dict, n: int = 2001) -> dict:
    """``{label: q (N, 3)}``: each method's joint path, sampled evenly in time (the figures' data)."""
    return {r.label: r.motion.evaluate(np.linspace(r.motion.t0, r.motion.tf, n))[0] for r in results.values()}


def rate_curves(results: dict, n: int = 2001) -> dict:
    """``{label: (t, qd, qdd, jerk)}``: each method's joint rates on :func:`dense_times` of ``n`` (jerk by :func:`jerk_at`)."""
    out = {}
    for r in results.values():
        t = dense_times(r.motion, n)
        _, qd, qdd = r.motion.evaluate(t)
        out[r.label] = (t - r.motion.t0, qd, qdd, jerk_at(r.motion, t)[0])
    return out
