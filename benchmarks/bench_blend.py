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

Usage: ``.venv/bin/python benchmarks/bench_blend.py [--jerk]`` prints markdown (``--jerk``: the
jerk table alone); ``section()`` returns ``(markdown, data)``.
"""

from __future__ import annotations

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


def toppra_pieces(path, vmax, amax, grids):
    """toppra (seidel, its default interpolation scheme) rest to rest on every piece of ``path``: the total duration.

    Each piece is given to toppra in units of its length (``s / L`` from 0 to 1, positions and limits
    divided by ``L``: the same durations; a 1e-6 rad piece as well conditioned as a long one), on a
    uniform grid of ``grids[k]`` points with the piece's knots added.
    """
    import toppra as ta
    from toppra.interpolator import AbstractGeometricPath

    total = 0.0
    for piece, n_grid in zip(path.pieces(), grids):
        s0, L = piece.t0, piece.length

        class Unit(AbstractGeometricPath):
            def __call__(self, sigma, order=0, _p=piece, _s0=s0, _L=L):
                return _p.evaluate(_s0 + _L * np.atleast_1d(sigma))[order] * _L ** (order - 1)

            dof = property(lambda self, _p=piece: _p.n_axes)
            path_interval = property(lambda self: np.array([0.0, 1.0]))

        grid = np.unique(np.concatenate([np.linspace(0.0, 1.0, n_grid), (piece.breakpoints - s0) / L]))
        grid = grid[(grid >= 0) & (grid <= 1)]
        cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1) / L),
                ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1) / L)]
        algo = ta.algorithm.TOPPRA(cons, Unit(), gridpoints=grid, solver_wrapper="seidel")
        _, sd, _, _ = algo.compute_parameterization(0.0, 0.0, return_data=True)
        if sd is None:
            raise RuntimeError(f"toppra finds no parameterisation on a piece of {path!r}")
        sd = np.asarray(sd, dtype=float)
        total += float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:])))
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


def section():
    rows = [row(*c) for c in cases()]
    jerk_md, jerk_rows = jerk_section()
    return render(rows) + "\n\n" + jerk_md, {"blend": rows, "jerk": jerk_rows}


if __name__ == "__main__":
    print(jerk_section()[0] if "--jerk" in sys.argv[1:] else section()[0])
