"""Planning cost per call of every armtraj generator, against Ruckig, Modern Robotics and the Robotics Toolbox.

Run ``.venv/bin/python benchmarks/bench_planning.py`` (prints markdown); ``section()``
returns ``(markdown, data)`` for benchmarks/bench.py. In one run, on seeded problems
of 3 axes (the via-point generators through 6 path points, and through 6 waypoints
plus start and end):

- seconds per validated call of ``cubic``, ``quintic``, ``lspb``, ``trapezoid``,
  ``scurve``, ``polynomial_through``, ``lspb_via`` (with and without fake waypoints)
  and ``spline_through``;
- the same row's reference calls, measured in turn with it (``timing.measure``), so
  the ratios are of one run on this shared machine:

  * Ruckig per plan (``ruckig.Ruckig(3).calculate``, a jerk-limited 3-axis
    rest-to-rest move: the scale of "one plan" of a compiled planner);
  * the closest peer call: Modern Robotics' ``CubicTimeScaling`` /
    ``QuinticTimeScaling`` (one time scaling at one time: MR has no plan object),
    the Robotics Toolbox's ``trapezoidal_func`` per axis and ``mtraj`` /
    ``jtraj`` / ``mstraj`` (which sample the trajectory, so part of their cost is
    evaluation), scipy's clamped ``CubicSpline``, and hand-written numpy of the
    same formula without validation;
- the cold start: a fresh interpreter's ``import armtraj`` and first
  ``lspb_via``/``spline_through``/``polynomial_through`` with the code cache warm, and
  whether SymPy was imported for it.

Before timing, every peer that computes the same thing is checked against armtraj
(relative tolerances), so the rows compare equal work.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import ruckig

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import measure  # noqa: E402

import armtraj  # noqa: E402

#: Goal of issue 11: a checked plan of 3 axes through 6 waypoints (the via-point generators).
GOAL_S = 100e-6
BUDGET = 0.4  # s per contender and row


def problem(seed: int = 0) -> dict:
    """A seeded 3-axis problem: end points and limits, and path points for the via-point generators."""
    rng = np.random.default_rng(seed)
    p0, pf = rng.uniform(-1, 1, 3), rng.uniform(-1, 1, 3)
    tf = 4.0
    vmax = np.abs(pf - p0) / tf * rng.uniform(1.2, 1.8, 3)  # the paper's LSPB needs vmax > |dp| / tf
    amax, jmax = rng.uniform(0.5, 2.0, 3), rng.uniform(1.0, 5.0, 3)
    out = {"p0": p0, "pf": pf, "tf": tf, "vmax": vmax, "amax": amax, "jmax": jmax}
    for m in (6, 8):
        times = np.concatenate([[0.0], np.cumsum(rng.uniform(1.0, 3.0, m - 1))])
        points = rng.normal(size=(m, 3))
        out[m] = {
            "times": times,
            "points": points,
            "amax": 1.5 * armtraj.min_amax(times, points),
            "amax_fake": 1.5 * armtraj.min_amax(times, points, fake_waypoints=True),
        }
    return out


class _Ruckig:
    """One Ruckig instance, reused (as a controller would): a 3-axis jerk-limited rest-to-rest plan."""

    def __init__(self, d):
        self.otg, self.inp, self.out = ruckig.Ruckig(3), ruckig.InputParameter(3), ruckig.Trajectory(3)
        self.d = d

    def plan(self):
        d, inp = self.d, self.inp
        inp.current_position, inp.target_position = d["p0"].tolist(), d["pf"].tolist()
        inp.current_velocity = inp.target_velocity = [0.0, 0.0, 0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = d["vmax"].tolist(), d["amax"].tolist(), d["jmax"].tolist()
        assert self.otg.calculate(inp, self.out) == ruckig.Result.Working
        return self.out.duration


def _close(name, ours, theirs, rtol=1e-9):
    ours, theirs = np.asarray(ours, float), np.asarray(theirs, float)
    scale = np.abs(theirs).max() + np.finfo(float).tiny
    if not np.abs(ours - theirs).max() <= rtol * scale:
        raise AssertionError(f"{name}: armtraj and the peer disagree (max diff {np.abs(ours - theirs).max():.3g})")


def _hand_polynomial(times, points):
    """The single polynomial by hand: the constraint matrix in normalised time, one dense solve, no checks."""
    m = times.size
    T = times[-1] - times[0]
    s = (times - times[0]) / T
    k = np.arange(m + 2)
    A = np.zeros((m + 2, m + 2))
    A[0, 0] = 1.0
    A[1, 1] = 1.0
    A[2 : m + 1] = s[1:, None] ** k
    A[m + 1, 1:] = k[1:]
    b = np.zeros((m + 2, points.shape[1]))
    b[0], b[2 : m + 1] = points[0], points[1:]
    return np.linalg.solve(A, b)  # lowest power of s first; end velocities 0


def rows(d: dict, rtb) -> list[dict]:
    """``[{"generator", "contenders": {name: s per call}, "ours", "peer"}]``, each row measured in one go."""
    import modern_robotics as mr
    from scipy.interpolate import CubicSpline

    import hand  # benchmarks/hand.py

    p0, pf, tf, vmax, amax, jmax = (d[k] for k in ("p0", "pf", "tf", "vmax", "amax", "jmax"))
    ref = _Ruckig(d)
    out = []

    def row(generator, ours, peers=()):
        name, fn = ours
        fn()  # lambdify / load the code once, outside the timing
        contenders = [(name, fn), ("Ruckig per plan", ref.plan), *peers]
        t = measure(contenders, budget=BUDGET)
        out.append({
            "generator": generator,
            "ours": name,
            "peer": peers[0][0] if peers else None,
            "contenders": {k: v.median for k, v in t.items()},
        })

    # --- point to point ---
    cub = armtraj.cubic(p0, pf, tf)
    _close("cubic vs hand numpy", cub._coef[0], hand.cubic_coeffs(p0, pf, tf))  # (n_axes, 4), highest power first
    _close("cubic vs MR CubicTimeScaling", cub(1.3), p0 + (pf - p0) * mr.CubicTimeScaling(tf, 1.3))
    row("cubic", ("armtraj.cubic(p0, pf, tf)", lambda: armtraj.cubic(p0, pf, tf)),
        [("mr.CubicTimeScaling(Tf, t) (one axis, one time)", lambda: mr.CubicTimeScaling(tf, 1.3)),
         ("hand numpy: cubic coefficients, no checks", lambda: hand.cubic_coeffs(p0, pf, tf))])
    qui = armtraj.quintic(p0, pf, tf)
    _close("quintic vs MR QuinticTimeScaling", qui(1.3), p0 + (pf - p0) * mr.QuinticTimeScaling(tf, 1.3))
    quintic_peers = [("mr.QuinticTimeScaling(Tf, t) (one axis, one time)", lambda: mr.QuinticTimeScaling(tf, 1.3))]
    if rtb is not None:
        _close("quintic vs rtb.jtraj", qui(np.array([0.0, 1.3, tf])), rtb.jtraj(p0, pf, np.array([0.0, 1.3, tf])).q)
        quintic_peers.append(("rtb.jtraj(q0, qf, t) (t = [0, tf])", lambda: rtb.jtraj(p0, pf, np.array([0.0, tf]))))
    row("quintic", ("armtraj.quintic(p0, pf, tf)", lambda: armtraj.quintic(p0, pf, tf)), quintic_peers)
    lspb_peers = []
    if rtb is not None:
        V = np.abs(vmax) * np.sign(pf - p0)
        # one axis agrees exactly; on several axes armtraj takes the paper's common blend time (the
        # smallest over the axes), the Toolbox one per axis
        ours = armtraj.lspb(p0[:1], pf[:1], tf, vmax=vmax[:1])
        theirs = rtb.trapezoidal_func(p0[0], pf[0], tf, V[0])(np.array([0.7, 2.1]))[0]
        _close("lspb vs rtb.trapezoidal_func (one axis)", ours(np.array([0.7, 2.1]))[:, 0], theirs)
        lspb_peers = [
            ("rtb.trapezoidal_func(q0, qf, T, V) per axis", lambda: [rtb.trapezoidal_func(p0[i], pf[i], tf, V[i]) for i in range(3)]),
            ("rtb.mtraj(rtb.trapezoidal, q0, qf, t) (t = [0, tf])", lambda: rtb.mtraj(rtb.trapezoidal, p0, pf, np.array([0.0, tf]))),
        ]
    row("lspb (paper Sec. IV)", ("armtraj.lspb(p0, pf, tf, vmax)", lambda: armtraj.lspb(p0, pf, tf, vmax=vmax)), lspb_peers)
    row("trapezoid (minimum time)", ("armtraj.trapezoid(p0, pf, vmax, amax)", lambda: armtraj.trapezoid(p0, pf, vmax, amax)))
    # same problem and limits as the Ruckig reference; armtraj keeps a rest-to-rest move on the straight line
    # (phase synchronised), Ruckig's default synchronises time only, so their durations may differ
    row("scurve (jerk limited)", ("armtraj.scurve(p0, pf, vmax, amax, jmax)", lambda: armtraj.scurve(p0, pf, vmax, amax, jmax)))

    # --- through waypoints ---
    for m in (6, 8):
        v = d[m]
        times, points = v["times"], v["points"]
        where = f"{m} path points" + (" (6 waypoints + start and end)" if m == 8 else "")
        poly = armtraj.polynomial_through(times, points)
        c = _hand_polynomial(times, points)
        T = times[-1] - times[0]
        u = np.linspace(0, 1, 7)
        _close("polynomial_through vs hand numpy", poly(times[0] + u * T), np.polynomial.polynomial.polyval(u, c).T, rtol=1e-8)
        row(f"polynomial_through, {where}", ("armtraj.polynomial_through(times, points)",
                                             lambda: armtraj.polynomial_through(times, points)),
            [("hand numpy: constraint matrix + solve, no checks", lambda: _hand_polynomial(times, points))])
        spl = armtraj.spline_through(times, points)
        ref_spl = CubicSpline(times, points, bc_type="clamped")
        tt = np.linspace(times[0], times[-1], 101)
        _close("spline_through vs scipy CubicSpline", spl(tt), ref_spl(tt))
        row(f"spline_through, {where}", ("armtraj.spline_through(times, points)",
                                         lambda: armtraj.spline_through(times, points)),
            [("scipy CubicSpline(times, points, bc_type='clamped')",
              lambda: CubicSpline(times, points, bc_type="clamped"))])
        via_peers = []
        if rtb is not None:
            # the Toolbox's multi-segment trajectory with parabolic blends: it samples the whole path
            # (here 100 samples); its blend time is one number, not Craig's acceleration
            dt = (times[-1] - times[0]) / 100
            via_peers = [(f"rtb.mstraj(via, dt, tacc, tsegment) ({(times[-1] - times[0]) / dt:.0f} samples)",
                          lambda: rtb.mstraj(points[1:], dt, 0.2, tsegment=np.diff(times), q0=points[0]))]
        row(f"lspb_via, {where}", ("armtraj.lspb_via(times, points, amax)",
                                   lambda: armtraj.lspb_via(times, points, v["amax"])), via_peers)
        row(f"lspb_via with fake waypoints, {where}",
            ("armtraj.lspb_via(times, points, amax, fake_waypoints=True)",
             lambda: armtraj.lspb_via(times, points, v["amax_fake"], fake_waypoints=True)))
    return out


def cold_start(runs: int = 3) -> dict:
    """Median seconds of ``import armtraj`` + the first via-point plans in fresh interpreters (code cache warm)."""
    code = (
        "import sys, time; t = time.perf_counter(); import armtraj; "
        "x = [[0.0, 1.0, 2.0], [1.0, 0.5, 2.5], [0.5, 0.0, 1.0], [2.0, 1.0, 0.0]]; ts = [0.0, 1.0, 2.5, 4.0]; "
        "armtraj.lspb_via(ts, x, 20.0); armtraj.spline_through(ts, x); armtraj.polynomial_through(ts, x); "
        "print(time.perf_counter() - t, 'sympy' in sys.modules)"
    )
    subprocess.run([sys.executable, "-c", code], check=True, capture_output=True)  # warm the code cache
    vals, sympy_loaded = [], []
    for _ in range(runs):
        res = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
        seconds, loaded = res.stdout.split()
        vals.append(float(seconds))
        sympy_loaded.append(loaded == "True")
    return {"median_s": float(np.median(vals)), "samples_s": vals, "sympy_imported": any(sympy_loaded)}


def section() -> tuple[str, dict]:
    """Markdown and JSON-able data of the planning benchmark."""
    try:
        import roboticstoolbox as rtb
    except ImportError:  # optional peer
        rtb = None
    d = problem()
    table = rows(d, rtb)
    cold = cold_start()
    lines = [
        "## Planning cost per call (3 axes)",
        "",
        f"Seconds per validated call, median of interleaved repeats; ratios from the same run. Goal (issue 11): "
        f"polynomial_through, lspb_via and spline_through through 6 path points under {GOAL_S * 1e6:.0f} us "
        f"(fake waypoints may be slower). Ruckig is a jerk-limited 3-axis rest-to-rest plan, the scale of one plan "
        f"of a compiled planner; the peers compute the same thing (checked) or, where marked, less or more.",
        "",
        "| generator | armtraj (us) | Ruckig (us) | armtraj / Ruckig |",
        "|---|---:|---:|---:|",
    ]

    def short(g):  # table labels that fit the book's column
        return (g.replace(" path points (6 waypoints + start and end)", " points (6 waypoints)")
                .replace(" path points", " points").replace("lspb_via with fake waypoints", "lspb_via, fake waypoints"))

    peer_lines = []
    for r in table:
        c = r["contenders"]
        ours, ruck = c[r["ours"]], c["Ruckig per plan"]
        lines.append(f"| {short(r['generator'])} | {ours * 1e6:.1f} | {ruck * 1e6:.2f} | {ours / ruck:.0f}x |")
        for p in (k for k in c if k not in (r["ours"], "Ruckig per plan")):
            peer_lines.append(f"| {short(r['generator'])} | {p} | {c[p] * 1e6:.1f} | {ours / c[p]:.2f}x |")
    lines += ["", "The same generators against peers (and hand-written numpy) doing the same job:", "",
              "| generator | peer | peer (us) | armtraj / peer |", "|---|---|---:|---:|", *peer_lines]
    goal = [r for r in table if r["generator"].split(",")[0] in ("polynomial_through", "lspb_via", "spline_through")
            and "6 path points" in r["generator"] and "(6 waypoints" not in r["generator"]]
    met = all(r["contenders"][r["ours"]] < GOAL_S for r in goal)
    lines += [
        "",
        f"Goal met on this run: {'yes' if met else 'no'} "
        + ", ".join(f"{r['generator'].split(',')[0]} {r['contenders'][r['ours']] * 1e6:.0f} us" for r in goal) + ".",
        "",
        f"Cold start (fresh interpreter, code cache warm): `import armtraj` + first lspb_via, spline_through, "
        f"polynomial_through: {cold['median_s'] * 1e3:.0f} ms (median of {len(cold['samples_s'])}); "
        f"SymPy imported: {'yes' if cold['sympy_imported'] else 'no'}.",
    ]
    return "\n".join(lines) + "\n", {"rows": table, "cold_start": cold, "goal_s": GOAL_S, "goal_met": met}


if __name__ == "__main__":
    print(section()[0])
