"""Benchmark: blended paths through joint waypoints, timed, against toppra on the same path and a spline.

Rows: seeded random waypoint problems (the tests' distribution: steps of random direction, some of
1e-6 rad and some of 3 rad, repeats, collinear continuations and U-turns) of 3, 6 and 7 joints and
10, 30 and 50 waypoints, each with circular (TOTG) and smooth (clothoid) blends. Per row:

- planning time of ``blend_through`` + ``time_optimal`` (the whole path, at rest at its cusps, its
  automatic grid), of toppra 0.6 (seidel) on the pieces between the cusps rest to rest (toppra cannot
  stop inside a path) with as many grid points as ours chose (shared by length, the path's knots added),
  and of ``spline_through`` (chord-length times)
  + ``time_optimal`` through the same waypoints;
- the three durations, and ours against toppra's at 8000 grid points per piece (toppra's
  discretisation error is then below ours; the relative difference is printed).

Timing: single-threaded BLAS and benchmarks/timing.py (contenders measured in turn, medians).

A second table (issue 21's jerk goal): jerk-limited timing, ``time_optimal(path, vmax, amax,
jmax=...)`` with ``jmax = 1e3 amax / T`` (``T`` the jerk-unlimited duration), on seeded random
straight lines, splines (``spline_through`` of 3-8 waypoints) and smooth blends (3-8 waypoints,
one in three with a full reversal: a cusp, where the motion stops), 2-7 joints: the ratio of the
durations and the largest velocity, acceleration and jerk ratios to their limits sampled densely
(20001 times and both sides of every breakpoint). Its plan times are one run each (seconds).

A third table (issue 21's share goal, over a distribution rather than six rows): ``SHARE_COUNT``
seeded problems drawn as the fuzz harness draws its blend problems, with ``max_deviation`` >= 0.05
rad (:func:`share_cases` says exactly how), each blended both ways and timed by ``time_optimal``,
against ``spline_through`` (chord-length times) + ``time_optimal`` through the same waypoints and
toppra rest to rest between the cusps at our own grid points (:func:`toppra_on_grid`, which also
samples toppra's motion for its peak ratio to the limits). Durations only, so it runs on ``--jobs``
processes (default 2); a planner that raises is counted against it. ``--draw walk``: the same on random
walks in joint space (:func:`random_walk`), a reviewer's problems (``section()`` runs both draws).

Usage: ``.venv/bin/python benchmarks/bench_blend.py [--jerk | --share [--count N] [--jobs J] [--draw D] [--json F]]``
prints markdown (``--jerk``: the jerk table alone; ``--share``: the share table alone, its rows to
``F``); ``section()`` returns ``(markdown, data)``.
"""

from __future__ import annotations

import json
import math
import os
import sys
import time
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_scurve import _draws  # noqa: E402  tests/fuzz/draws.py, the one home of the random problems
from timing import measure  # noqa: E402

waypoints = _draws().waypoints  # (rng, n, m): the tests' waypoint problems

SEED = 21
SIZES = ((3, 10), (6, 30), (7, 50))  # (joints, waypoints)
DEVIATION = 0.05  # rad
FINE = 8000  # toppra's grid points per piece for the duration reference
BUDGET = 1.0  # s per contender and row


def cases():
    """``[(name, points, vmax, amax, kind)]``: the benchmark's seeded problems."""
    rng = np.random.default_rng(SEED)
    out = []
    for n, m in SIZES:
        pts = waypoints(rng, n, m)
        vmax, amax = rng.uniform(0.5, 3.0, n), rng.uniform(1.0, 10.0, n)
        for kind in ("circular", "smooth"):
            out.append((f"{n} joints, {m} waypoints, {kind}", pts, vmax, amax, kind))
    return out


def _toppra_piece(piece, vmax, amax, sigma):
    """toppra (seidel, its default interpolation scheme) rest to rest on one piece (no cusp) at the grid
    ``sigma`` (fractions of the piece's length, increasing from 0 to 1): ``sd``, its path speed ``ds/dt`` there.

    The piece is given to toppra in units of its length (``s / L`` from 0 to 1, positions and limits
    divided by ``L``: the same durations; a 1e-6 rad piece as well conditioned as a long one).
    """
    import toppra as ta
    from toppra.interpolator import AbstractGeometricPath

    s0, L = piece.t0, piece.length

    class Unit(AbstractGeometricPath):
        def __call__(self, sigma, order=0):
            return piece.evaluate(s0 + L * np.atleast_1d(sigma))[order] * L ** (order - 1)

        dof = property(lambda self: piece.n_axes)
        path_interval = property(lambda self: np.array([0.0, 1.0]))

    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1) / L),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1) / L)]
    algo = ta.algorithm.TOPPRA(cons, Unit(), gridpoints=sigma, solver_wrapper="seidel")
    _, sd, _, _ = algo.compute_parameterization(0.0, 0.0, return_data=True)
    if sd is None:
        raise RuntimeError(f"toppra finds no parameterisation on a piece of {piece!r}")
    return L * np.asarray(sd, dtype=float)


def _law_duration(grid, sd):
    """Duration of a law with constant ``s''`` between grid points (infinite where it stalls: ``sd`` 0 twice)."""
    with np.errstate(divide="ignore"):
        return float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))


def toppra_pieces(path, vmax, amax, grids):
    """toppra rest to rest on every piece of ``path`` (:func:`_toppra_piece`): the total duration.

    Piece ``k`` on a uniform grid of ``grids[k]`` points with its knots added.
    """
    total = 0.0
    for piece, n_grid in zip(path.pieces(), grids):
        knots = (piece.breakpoints - piece.t0) / piece.length
        sigma = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_grid), knots]))
        sigma = sigma[(sigma >= 0) & (sigma <= 1)]
        total += _law_duration(piece.length * sigma, _toppra_piece(piece, vmax, amax, sigma))
    return total


def spline_plan(points, vmax, amax):
    """``spline_through`` at chord-length times through the waypoints, timed by ``time_optimal``."""
    import armtraj

    w = points[np.concatenate([[True], np.linalg.norm(np.diff(points, axis=0), axis=1) > 0])]
    times = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(w, axis=0), axis=1))])
    return armtraj.time_optimal(armtraj.spline_through(times, w), vmax, amax)


def row(name, pts, vmax, amax, kind):
    import armtraj
    from armtraj.blend import blend_through

    def ours():
        return armtraj.time_optimal(blend_through(pts, DEVIATION, kind=kind), vmax, amax)

    motion = ours()
    path = blend_through(pts, DEVIATION, kind=kind)
    lengths = np.array([p.length for p in path.pieces()])
    grids = [max(2, int(round(motion.info["n_grid"] * L / lengths.sum()))) for L in lengths]
    spline = spline_plan(pts, vmax, amax)
    t = measure([("ours", ours), ("toppra", lambda: toppra_pieces(path, vmax, amax, grids)),
                 ("spline", lambda: spline_plan(pts, vmax, amax))], budget=BUDGET)
    fine = toppra_pieces(path, vmax, amax, [FINE] * len(grids))
    return {
        "name": name, "cusps": int(path.cusps.size), "pieces": len(grids), "grid": sum(grids),
        "ours_ms": 1e3 * t["ours"].median, "toppra_ms": 1e3 * t["toppra"].median, "spline_ms": 1e3 * t["spline"].median,
        "ours_s": motion.tf, "toppra_same_grid_s": toppra_pieces(path, vmax, amax, grids), "toppra_fine_s": fine,
        "spline_s": spline.tf,
    }


def _duration(d):
    return f"{d:.4f}" if math.isfinite(d) else "stalls"


def render(rows) -> str:
    """The section's markdown from its rows (also re-rendered from benchmarks/results.json)."""
    lines = [
        f"Blended paths (max_deviation = {DEVIATION} rad) timed by time_optimal (the whole path, at rest at its "
        f"cusps), against toppra on the pieces between the cusps and a chord-length spline through the same "
        f"waypoints (seed {SEED}). Plan times in ms (ours / toppra on our grid / spline + time_optimal); durations "
        f"in s; \"fine\": toppra at {FINE} points per piece; \"stalls\": toppra's path speed is 0 at two "
        f"neighbouring grid points of a piece, so its motion never arrives (infinite duration).",
        "",
        "| joints, points, blend | cusps | grid | plan ms | ours | toppra | fine | vs fine | spline |",
        "|---|---:|---:|---|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        name = r["name"].replace(" joints", "").replace(" waypoints", "")
        lines.append(
            f"| {name} | {r['cusps']} | {r['grid']} | {r['ours_ms']:.0f} / {r['toppra_ms']:.0f} / "
            f"{r['spline_ms']:.0f} | {r['ours_s']:.4f} | {_duration(r['toppra_same_grid_s'])} | "
            f"{_duration(r['toppra_fine_s'])} | {100 * (r['ours_s'] / r['toppra_fine_s'] - 1):+.2f} % | "
            f"{r['spline_s']:.4f} |"
        )
    return "\n".join(lines)


JERK_SEED = 2121
JERK_DRAWS = (("line", 4), ("spline", 10), ("smooth blend", 10))
JERK_FACTOR = 1e3  # jmax = JERK_FACTOR * amax / T


def jerk_cases():
    """``[(kind, path, vmax, amax)]``: the jerk table's seeded problems."""
    import armtraj
    from armtraj.blend import blend_through
    from scipy.interpolate import PPoly

    rng = np.random.default_rng(JERK_SEED)
    out = []
    for kind, count in JERK_DRAWS:
        for k in range(count):
            n, m = int(rng.integers(2, 8)), int(rng.integers(3, 9))
            if kind == "line":
                p0, pf = rng.normal(size=n), rng.normal(size=n)
                path = PPoly(np.stack([pf - p0, p0])[:, None, :], [0.0, 1.0])
            elif kind == "spline":
                path = armtraj.spline_through(np.cumsum(rng.uniform(0.5, 1.5, m)), rng.normal(size=(m, n)))
            else:
                pts = rng.normal(size=(max(m, 4), n))
                if k % 3 == 2:
                    pts[2] = pts[0]  # waypoint 1 is a full reversal
                path = blend_through(pts, 0.2, kind="smooth")
            out.append((kind, path, rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 4.0, n)))
    return out


def jerk_row(kind, path, vmax, amax):
    """One jerk-limited problem: the duration ratio, the sampled peak ratios, the plan time (one run)."""
    import armtraj

    free = armtraj.time_optimal(path, vmax, amax).duration
    jmax = JERK_FACTOR * amax / free
    t0 = time.perf_counter()
    traj = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
    plan = time.perf_counter() - t0
    bp = traj.breakpoints
    t = np.concatenate([np.linspace(0.0, traj.tf, 20001), bp, np.nextafter(bp[1:], -np.inf)])
    _, qd, qdd = traj.evaluate(t)
    peaks = [float(np.max(np.abs(v) / lim)) for v, lim in ((qd, vmax), (qdd, amax), (traj.jerk(t), jmax))]
    return {"kind": kind, "ratio": traj.duration / free, "v": peaks[0], "a": peaks[1], "j": peaks[2],
            "cusps": len(traj.info.get("cusps", ())), "plan_s": plan}


def render_jerk(rows) -> str:
    """The jerk table's markdown from its rows."""
    lines = [
        f"Jerk-limited timing at jmax = {JERK_FACTOR:g} amax / T (T the jerk-unlimited duration; seed {JERK_SEED}): "
        f"duration over T, and the largest sampled |qd|/vmax, |qdd|/amax, |jerk|/jmax (20001 times and both sides of "
        f"every breakpoint); issue 21's goal is a ratio within 1.01 with no limit exceeded. Plan time: one run.",
        "",
        "| path | problems | with cusps | duration / T (min, median, max) | max v | max a | max jerk | plan s (median) |",
        "|---|---:|---:|---|---:|---:|---:|---:|",
    ]
    for kind, _ in JERK_DRAWS:
        rs = [r for r in rows if r["kind"] == kind]
        ratio = np.array([r["ratio"] for r in rs])
        lines.append(
            f"| {kind} | {len(rs)} | {sum(r['cusps'] > 0 for r in rs)} | {ratio.min():.4f}, {np.median(ratio):.4f}, "
            f"{ratio.max():.4f} | {max(r['v'] for r in rs):.6f} | {max(r['a'] for r in rs):.6f} | "
            f"{max(r['j'] for r in rs):.6f} | {np.median([r['plan_s'] for r in rs]):.1f} |"
        )
    return "\n".join(lines)


def jerk_section():
    rows = [jerk_row(*c) for c in jerk_cases()]
    return render_jerk(rows), rows


# --- issue 21's share goal, over a distribution --------------------------------------------------------------

SHARE_SEED = 2122
SHARE_COUNT = 200
SHARE_DEVIATIONS = (0.05, 0.2)  # the fuzz draw's max_deviation values >= 0.05 (times the problem's scale)
#: Our grid points closer than this (relative to their piece's length) to the next are one point for toppra: our
#: grid has points a few ulps beside the knots, where toppra's path speed rounds to 0 twice (a stall).
MERGE_RTOL = 1e-9
PEAK_SAMPLES = 8  # samples per grid interval of toppra's law where its peak ratio is sampled


#: The random walks' step size per joint (rad, before the scale): log-uniform between these.
WALK_SIGMA = (0.1, 1.0)
#: How :func:`share_cases` draws the waypoints.
DRAWS = ("fuzz", "walk")


def random_walk(rng, m_max: int | None = None) -> np.ndarray:
    """A random walk in joint space ``(m, n)``: 2-7 joints, 3-50 points (``m_max`` caps them), from U(-2, 2) by
    steps N(0, sigma^2) per joint, sigma log-uniform in ``WALK_SIGMA`` per problem (a reviewer's problems:
    every step a new random direction, no repeats, collinear points or U-turns)."""
    n, m = int(rng.integers(2, 8)), int(rng.integers(3, 51 if m_max is None else m_max + 1))
    sigma = float(np.exp(rng.uniform(*np.log(WALK_SIGMA))))
    return np.concatenate([rng.uniform(-2, 2, (1, n)), rng.normal(scale=sigma, size=(m - 1, n))]).cumsum(axis=0)


def share_cases(count: int = SHARE_COUNT, seed: int = SHARE_SEED, m_max: int | None = None, draw: str = "fuzz"):
    """``[dict(points, vmax, amax, max_deviation, scale)]``: the share's seeded problems.

    ``draw="fuzz"``: drawn as ``tests/fuzz/harness.py``'s ``_blend_draw`` draws the fuzz's: the tests'
    waypoints (2-7 joints, 3-50 points, steps of 1e-6, 0.02-0.6 and 3 rad, repeats, collinear continuations
    and U-turns; ``m_max`` caps the points). ``draw="walk"``: :func:`random_walk`'s. Then scaled by
    ``10^U(-3, 3)`` (a change of units), ``vmax`` U(0.5, 3) and ``amax`` U(1, 10) per joint times the scale;
    ``max_deviation`` 0.05 or 0.2 (equally likely) times the scale: the fuzz's deviations of at least 0.05 rad.
    """
    if draw not in DRAWS:
        raise ValueError(f"draw must be one of {DRAWS}, got {draw!r}")
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(count):
        if draw == "walk":
            pts = random_walk(rng, m_max)
        else:
            pts = waypoints(rng, m=None if m_max is None else int(rng.integers(3, m_max + 1)))
        n = pts.shape[1]
        scale = float(10.0 ** rng.uniform(-3, 3))
        out.append(dict(points=pts * scale, vmax=rng.uniform(0.5, 3.0, n) * scale,
                        amax=rng.uniform(1.0, 10.0, n) * scale,
                        max_deviation=float(rng.choice(SHARE_DEVIATIONS)) * scale, scale=scale))
    return out


def toppra_on_grid(path, vmax, amax, grid):
    """toppra rest to rest on every piece of ``path`` at the points of ``grid`` (arc lengths) in its span.

    Points within ``MERGE_RTOL`` of the piece's length of the next are merged (the later kept).

    Returns ``(duration, peak_v, peak_a)``: the total duration (infinite if a piece stalls) and the largest
    ratios of a joint velocity and of a joint acceleration to its limit on toppra's motion (``PEAK_SAMPLES``
    per grid interval and its ends; a sampled peak is at most the true one).
    """
    total, peak_v, peak_a = 0.0, 0.0, 0.0
    for piece in path.pieces():
        g = grid[(grid >= piece.t0) & (grid <= piece.tf)]
        sigma = np.unique(np.clip(np.concatenate([[0.0], (g - piece.t0) / piece.length, [1.0]]), 0.0, 1.0))
        sigma = sigma[np.concatenate([np.diff(sigma) > MERGE_RTOL, [True]])]  # 1 kept, and the later of a close pair
        sigma[0] = 0.0
        s = piece.t0 + piece.length * sigma
        sd = _toppra_piece(piece, vmax, amax, sigma)
        total += _law_duration(s, sd)
        x = sd * sd
        ds = np.diff(s)
        u = np.diff(x) / (2 * ds)  # s'' on each interval
        f = np.concatenate([[0.0], (np.arange(PEAK_SAMPLES) + 0.5) / PEAK_SAMPLES])
        at = s[:-1, None] + ds[:, None] * f  # right of each grid point, and inside its interval ...
        at = np.concatenate([at, np.nextafter(s[1:], -np.inf)[:, None]], axis=1)  # ... and left of the next
        xs = np.maximum(x[:-1, None] + 2 * u[:, None] * (at - s[:-1, None]), 0.0)
        _, dq, ddq = piece.evaluate(np.clip(at, piece.t0, piece.tf).ravel())
        dq, ddq = dq.reshape(at.shape + (-1,)), ddq.reshape(at.shape + (-1,))
        qd = dq * np.sqrt(xs)[..., None]
        qdd = dq * u[:, None, None] + ddq * xs[..., None]
        peak_v = max(peak_v, float(np.max(np.abs(qd) / vmax)))
        peak_a = max(peak_a, float(np.max(np.abs(qdd) / amax)))
    return total, peak_v, peak_a


def held_duration(duration, peak_v, peak_a):
    """toppra's duration stretched uniformly in time until its sampled peaks are within the limits.

    Stretching a motion's time by ``k >= 1`` divides its velocities by ``k`` and its accelerations by
    ``k^2``, so ``k = max(1, peak_v, sqrt(peak_a))``. The peaks are sampled (at most the true ones), so this
    is at most the duration of toppra's law made to hold the limits everywhere: a bound that favours toppra.
    """
    return duration * max(1.0, peak_v, math.sqrt(peak_a))


def share_row(case) -> dict:
    """One share problem: the spline's duration, and per blend kind ours, toppra's on our grid and its peak.

    A planner that raises is recorded (``"failed"``: its message) and its duration is infinite: it counts
    against it (ours not shorter than the spline; a failing toppra not shorter than ours).
    """
    import armtraj
    from armtraj.blend import KINDS, blend_through

    pts, vmax, amax, dev = case["points"], case["vmax"], case["amax"], case["max_deviation"]
    out = {"joints": pts.shape[1], "points": pts.shape[0], "deviation": dev / case["scale"], "failed": {}}
    try:
        out["spline_s"] = spline_plan(pts, vmax, amax).tf
    except ValueError as exc:
        out["spline_s"], out["failed"]["spline"] = math.inf, str(exc)[:200]
    for kind in KINDS:
        t0 = time.process_time()
        path = blend_through(pts, dev, kind=kind)
        row = {"cusps": int(path.cusps.size)}
        try:
            motion = armtraj.time_optimal(path, vmax, amax)
        except ValueError as exc:
            out["failed"][kind] = str(exc)[:200]
            out[kind] = {**row, "ours_s": math.inf, "toppra_s": math.nan, "toppra_peak": math.nan,
                         "toppra_held_s": math.nan, "n_grid": 0,
                         "grid_error": math.nan, "cpu_s": time.process_time() - t0}
            continue
        row.update(ours_s=motion.tf, n_grid=int(motion.grid.size), cpu_s=time.process_time() - t0,
                   grid_error=float(motion.info.get("grid_error", np.nan)))
        try:
            row["toppra_s"], peak_v, peak_a = toppra_on_grid(path, vmax, amax, motion.grid)
            row["toppra_peak"] = max(peak_v, peak_a)
            row["toppra_held_s"] = held_duration(row["toppra_s"], peak_v, peak_a)
        except RuntimeError as exc:
            out["failed"][f"toppra/{kind}"] = str(exc)[:200]
            row["toppra_s"], row["toppra_peak"], row["toppra_held_s"] = math.inf, math.nan, math.inf
        out[kind] = row
    return out


def share_rows(cases, jobs: int = 1):
    """:func:`share_row` of every case, in order, on ``jobs`` processes (the durations do not depend on them)."""
    if jobs <= 1:
        return [share_row(c) for c in cases]
    from concurrent.futures import ProcessPoolExecutor

    rows = []
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for k, r in enumerate(pool.map(share_row, cases, chunksize=1)):
            rows.append(r)
            if (k + 1) % 20 == 0:
                print(f"share: {k + 1}/{len(cases)} problems", file=sys.stderr, flush=True)
    return rows


def share_summary(rows, kind) -> dict:
    """The share goal's numbers for one kind: counts, ratios to the spline, and against toppra."""
    ours = np.array([r[kind]["ours_s"] for r in rows])
    ratio = ours / np.array([r["spline_s"] for r in rows])
    toppra = np.array([r[kind]["toppra_s"] for r in rows])
    peak = np.array([r[kind]["toppra_peak"] for r in rows])
    held = np.array([r[kind]["toppra_held_s"] for r in rows])
    longer = ours > toppra
    return {"no_longer_than_held": int(np.sum(ours <= held)),
            "held_worst": float(np.nanmax(ours / held)), "problems": len(rows), "shorter": int(np.sum(ratio < 1)), "median": float(np.median(ratio)),
            "worst": float(np.nanmax(ratio)), "no_longer": int(np.sum(ours <= toppra)),
            "stalls": int(np.sum(np.isinf(toppra))), "failed": sum(kind in r["failed"] for r in rows),
            "toppra_failed": sum(f"toppra/{kind}" in r["failed"] for r in rows),
            "longer_worst": float(np.max(ours[longer] / toppra[longer], initial=1.0)),
            "longer_min_peak": float(np.min(peak[longer], initial=np.inf)),
            "cpu_s": float(sum(r[kind]["cpu_s"] for r in rows))}


def render_share(rows, draw: str = "fuzz") -> str:
    """The share goal's markdown from its rows (``draw``: how :func:`share_cases` drew them)."""
    from armtraj.blend import KINDS

    spline_failed = sum("spline" in r["failed"] for r in rows)
    drawn = ("drawn as the fuzz harness's blend problems, 2-7 joints, 3-50 waypoints with repeats, collinear "
             "points, U-turns and steps of 1e-6 and 3 rad" if draw == "fuzz" else
             f"random walks, 2-7 joints, 3-50 waypoints, steps N(0, sigma^2) per joint, sigma log-uniform in "
             f"{WALK_SIGMA[0]:g}-{WALK_SIGMA[1]:g} rad")
    lines = [
        f"Issue 21's share goal on {len(rows)} random waypoint problems (seed {SHARE_SEED}; {drawn}, "
        f"scaled by 10^U(-3, 3), vmax U(0.5, 3), amax U(1, 10) per joint, max_deviation "
        f"0.05 or 0.2 rad, all times the scale): blend_through + time_optimal against spline_through "
        f"(chord-length times) + time_optimal through the same waypoints (the goal: shorter on at least 90 %), "
        f"and against toppra rest to rest between the cusps at our own grid points (points within "
        f"{MERGE_RTOL:g} of a piece's length merged; the goal: no longer; \"stalls\": toppra never arrives or "
        f"finds no parameterisation; where ours is longer, toppra's motion exceeds the limits between its grid "
        f"points by at least the peak shown, sampled), and against toppra's law made to hold the limits (stretched "
        f"uniformly in time until its sampled peaks are within them: a lower bound on that duration, so the "
        f"count favours toppra). \"fails\": time_optimal raised on our path (counted as "
        f"not shorter). The spline's time_optimal raised on {spline_failed} of the problems (counted as ours "
        f"shorter). CPU: blend_through + time_optimal, all problems.",
        "",
        "| blend | shorter than spline | ours / spline (median, worst) | fails | no longer than toppra (stalls) "
        "| longer: worst ours / toppra, toppra's least peak (count) | no longer than toppra held to the limits "
        "(worst ours / held) | CPU s |",
        "|---|---:|---|---:|---:|---|---|---:|",
    ]
    for kind in KINDS:
        m = share_summary(rows, kind)
        longer = m["problems"] - m["no_longer"]
        lines.append(
            f"| {kind} | {m['shorter']}/{m['problems']} ({100 * m['shorter'] / m['problems']:.1f} %) | "
            f"{m['median']:.4f}, {m['worst']:.4f} | {m['failed']} | {m['no_longer']}/{m['problems']} ({m['stalls']}) | "
            + (f"{m['longer_worst']:.6f}, {m['longer_min_peak']:.6f} ({longer}) | " if longer else "none | ")
            + f"{m['no_longer_than_held']}/{m['problems']} ({m['held_worst']:.6f}) | {m['cpu_s']:.0f} |"
        )
    return "\n".join(lines)


def share_section(count: int = SHARE_COUNT, jobs: int = 1, draw: str = "fuzz"):
    rows = share_rows(share_cases(count, draw=draw), jobs)
    return render_share(rows, draw), rows


def section():
    rows = [row(*c) for c in cases()]
    jerk_md, jerk_rows = jerk_section()
    jobs = min(2, os.cpu_count() or 1)
    share_md, share = share_section(jobs=jobs)
    walk_md, walk = share_section(jobs=jobs, draw="walk")  # a reviewer's draw: where circular blends lose more often
    return (render(rows) + "\n\n" + jerk_md + "\n\n" + share_md + "\n\n" + walk_md,
            {"blend": rows, "jerk": jerk_rows, "share": share, "share_walk": walk})


def main(argv=None):
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jerk", action="store_true", help="the jerk table alone")
    ap.add_argument("--share", action="store_true", help="issue 21's share goal alone (random problems)")
    ap.add_argument("--count", type=int, default=SHARE_COUNT, help=f"problems for --share (default {SHARE_COUNT})")
    ap.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="processes for --share")
    ap.add_argument("--draw", choices=DRAWS, default="fuzz",
                    help="with --share: the fuzz's waypoint problems (default) or random walks")
    ap.add_argument("--json", help="with --share: also write its rows to this file")
    args = ap.parse_args(argv)
    if args.share:
        md, rows = share_section(args.count, args.jobs, args.draw)
        if args.json:
            Path(args.json).write_text(json.dumps(rows, indent=1) + "\n")
        print(md)
    else:
        print(jerk_section()[0] if args.jerk else section()[0])


if __name__ == "__main__":
    main()
