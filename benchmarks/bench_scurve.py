"""S-curve benchmark: armtraj.scurve against Ruckig (durations, limits, planning cost) and evaluation cost.

Run ``.venv/bin/python benchmarks/bench_scurve.py`` (prints markdown); ``section()``
returns ``(markdown, data)`` for benchmarks/bench.py. In one run:

- durations vs Ruckig on 1e4 seeded random problems of each kind (rest to rest
  on one and three axes, with boundary velocities on one and three axes, time
  synchronised; and drawn as Ruckig's test/test_target.cpp draws them, 5-6
  axes, t0 up to 500 s, one in ten with limits up to 1e6: time, phase and no
  synchronisation, a minimum duration, boundary accelerations, and starts
  outside the limits, which brake first):
  largest relative difference, problems not covered (a ``ValueError`` that
  says so), motions that fail :func:`armtraj.limits.check_motion` (end state,
  limits at 1e-12 relative between samples, continuity), limit violations
  beyond 1e-9 relative (exact, from the cubic pieces' coefficients), axes whose
  profile is not seven phases in the order jerk +j, 0, -j, 0, -j, 0, +j
  (against the pieces' own jerk), and how often each per-axis profile family
  was used;
- cost of one validated 3-axis plan, armtraj vs Ruckig (ratio);
- evaluation of position, velocity and acceleration at 1e6 sorted samples:
  ``Trajectory.evaluate`` vs tuned hand-written numpy of the same piecewise cubic.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import ruckig

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import measure  # noqa: E402


def _draws():
    """tests/fuzz/draws.py, the one home of the random S-curve problems (loaded by path)."""
    name = "armtraj_fuzz_draws"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, Path(__file__).resolve().parents[1] / "tests/fuzz/draws.py")
        sys.modules[name] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules[name]


draws = _draws()

from armtraj.limits import check_motion  # noqa: E402
from armtraj.scurve import ruckig_duration, scurve  # noqa: E402

N_PROBLEMS = 10_000
RTOL = 1e-9


class _Ruckig:
    """One Ruckig instance per axis count, reused (as a controller would)."""

    def __init__(self, n):
        self.otg, self.inp, self.out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)

    def duration(self, p0, pf, vmax, amax, jmax, v0, vf, a0=None, af=None):
        inp = self.inp
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        zero = [0.0] * len(p0)
        inp.current_acceleration = zero if a0 is None else a0.tolist()
        inp.target_acceleration = zero if af is None else af.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        assert self.otg.calculate(inp, self.out) == ruckig.Result.Working
        return self.out.duration


def _violations(traj, vmax, amax, jmax):
    """Number of (piece, axis, quantity) where |v|, |a| or |j| exceeds its limit by more than RTOL (exact extrema)."""
    count = 0
    breaks = traj.breakpoints
    for k, seg in enumerate(traj.segments):
        c = np.zeros((traj.n_axes, 4))
        c[:, 4 - seg.local.shape[1]:] = seg.local
        T = breaks[k + 1] - breaks[k]
        c3, c2, c1 = c[:, 0], c[:, 1], c[:, 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = np.clip(np.where(c3 != 0, -c2 / (3 * c3), 0.0), 0, T)
        v = np.max([np.abs(3 * c3 * t**2 + 2 * c2 * t + c1) for t in (0.0, T, vertex)], axis=0)
        a = np.maximum(np.abs(2 * c2), np.abs(6 * c3 * T + 2 * c2))
        count += int(np.sum(v > vmax * (1 + RTOL)) + np.sum(a > amax * (1 + RTOL)) + np.sum(np.abs(6 * c3) > jmax * (1 + RTOL)))
    return count


def _order_violations(traj):
    """Axes whose profile is not seven phases with jerk j, 0, -j, 0, -j, 0, j (checked against the pieces' own jerk)."""
    info, n = traj.info, traj.n_axes
    T = traj.tf - traj.t0
    per_axis = info["phase_durations"] if info["synchronization"] == "time" else [info["phase_durations"]] * n
    breaks = traj.breakpoints
    mids = 0.5 * (breaks[1:] + breaks[:-1]) - traj.t0
    jerk = np.array([6 * s.local[:, 0] if s.local.shape[1] == 4 else np.zeros(n) for s in traj.segments])
    bad = 0
    for i in range(n):
        d, j = np.asarray(per_axis[i], float), info["axis_jerk"][i]
        if d.shape != (7,) or np.any(d < 0) or abs(d.sum() - T) > 1e-12 * T:
            bad += 1
            continue
        phase = np.minimum(np.searchsorted(np.cumsum(d), mids, side="right"), 6)
        expected = j * np.array([1, 0, -1, 0, -1, 0, 1])[phase]
        bad += int(np.any(np.abs(jerk[:, i] - expected) > 1e-9 * (abs(j) + 1e-300)))
    return bad


def durations(n_problems=N_PROBLEMS):
    """Per kind: problems, covered, max relative duration difference vs Ruckig, motions failing check_motion, limit
    violations, axes not in the seven-phase jerk order, and how often each per-axis profile family was used."""
    kinds = {  # name: (axes, moving, Ruckig-like, sync, minimum duration)
        "rest to rest, 1 axis": (1, False, False, "time", False),
        "rest to rest, 3 axes (time synchronised; the straight line where as fast)": (3, False, False, "time", False),
        "boundary velocities, 1 axis": (1, True, False, "time", False),
        "boundary velocities, 3 axes (time synchronised)": (3, True, False, "time", False),
        "Ruckig-like, rest to rest, time": (0, False, True, "time", False),
        "Ruckig-like, boundary velocities, time": (0, True, True, "time", False),
        "Ruckig-like, boundary velocities, phase": (0, True, True, "phase", False),
        "Ruckig-like, boundary velocities, none": (0, True, True, "none", False),
        "Ruckig-like, boundary velocities, minimum duration": (0, True, True, "time", True),
        "Ruckig-like, boundary accelerations, time": (0, "acc", True, "time", False),
        "Ruckig-like, start outside the limits, time": (0, "out", True, "time", False),
    }
    out = {}
    for seed, (kind, (n, moving, like, sync, with_md)) in enumerate(kinds.items()):
        rng = np.random.default_rng(1000 + seed)
        ref = _Ruckig(n) if n else None
        worst, covered, bad_motion, violations, order, families, compared = 0.0, 0, 0, 0, 0, {}, 0
        for _ in range(n_problems):
            t0, md = 0.0, None
            a0 = af = 0.0
            if like:
                p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, int(rng.integers(5, 7)), rest=not moving)
                md = float(rng.uniform(0, 20)) if with_md else None
                if moving in ("acc", "out"):  # accelerations N(0, 0.8); "out": the start up to 4x that, unclipped
                    k = len(p0)
                    af = np.clip(rng.normal(0, 0.8, k), -amax, amax)
                    af = np.where(np.abs(vf - af * np.abs(af) / (2 * jmax)) <= vmax, af, 0.0)
                    a0 = rng.normal(0, 0.8, k)
                    if moving == "out":
                        a0 = a0 * (1 + 3 * (rng.random(k) < 0.5))
                        v0 = rng.normal(0, 0.8, k) * (1 + 3 * (rng.random(k) < 0.5))
                    else:
                        a0 = np.clip(a0, -amax, amax)
                        a0 = np.where(np.abs(v0 + a0 * np.abs(a0) / (2 * jmax)) <= vmax, a0, 0.0)
                try:
                    expected = ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf, a0, af, min_duration=md, sync=sync)
                except ValueError:  # Ruckig's own step 1 fails on a few problems with limits near 1e6
                    expected = None
            else:
                p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, n, moving)
                expected = ref.duration(p0, pf, vmax, amax, jmax, v0, vf)
            try:
                traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, min_duration=md, sync=sync)
            except ValueError as exc:
                assert "not covered" in str(exc), exc
                continue
            covered += 1
            T = traj.info["duration"]
            if expected is not None and expected > 1e-12 and T > 0:  # (Ruckig plans a loop for a start at the target)
                if sync != "none" or min(traj.info["axis_durations"]) > 0:
                    worst = max(worst, abs(T - expected) / expected)
                    compared += 1
            if T == 0.0:
                continue
            target = pf
            if sync == "none":
                target = pf + vf * (T - np.asarray(traj.info["axis_durations"]))
            if moving == "out":  # limits hold from the brake's end on: checked in scurve; states and jerk here
                check = check_motion(traj, start=(p0, v0, a0), target=(target, vf, af), jmax=jmax)
            else:
                check = check_motion(traj, start=(p0, v0, a0), target=(target, vf, af), vmax=vmax, amax=amax, jmax=jmax)
                violations += _violations(traj, vmax, amax, jmax)
            bad_motion += not check.ok
            if sync == "time" and not like:
                order += _order_violations(traj)
            for name in traj.info.get("axis_profiles", ["straight line"]):
                families[name] = families.get(name, 0) + 1
        out[kind] = {"problems": n_problems, "covered": covered, "compared": compared, "max_rel_diff": worst,
                     "failed_motion_check": bad_motion, "violations": violations, "order_violations": order,
                     "axis_profiles": dict(sorted(families.items()))}
    return out


def plan_cost():
    """Seconds per validated 3-axis plan, armtraj vs Ruckig: rest to rest, with boundary velocities, with boundary
    accelerations, and from a start outside the velocity limit (which brakes first)."""
    p0, pf = np.array([0.1, 0.2, 0.3]), np.array([1.0, -1.0, 2.0])
    vmax, amax, jmax = np.array([1.0, 1.5, 2.0]), np.array([2.0, 2.0, 1.0]), np.array([3.0, 5.0, 4.0])
    zero = np.zeros(3)
    v0, vf = np.array([0.3, -0.5, 0.2]), np.array([0.0, 0.4, -0.1])
    a0, af = np.array([0.5, 0.0, -1.0]), np.array([-0.4, 0.3, 0.0])
    fast = np.array([1.4, -0.5, 0.2])  # beyond vmax on axis 0
    ref = _Ruckig(3)
    scurve(p0, pf, vmax, amax, jmax)  # lambdify once, outside the timing
    rows = {}
    for label, a, b, c, d in (("rest to rest", zero, zero, zero, zero), ("boundary velocities", v0, vf, zero, zero),
                              ("boundary accelerations", v0, vf, a0, af), ("start outside the limits", fast, vf, a0, af)):
        t = measure([
            ("armtraj.scurve", lambda a=a, b=b, c=c, d=d: scurve(p0, pf, vmax, amax, jmax, v0=a, vf=b, a0=c, af=d)),
            ("ruckig", lambda a=a, b=b, c=c, d=d: ref.duration(p0, pf, vmax, amax, jmax, a, b, c, d)),
        ])
        rows[label] = {name: t[name].median for name in t}
    return rows


def _hand_evaluate(breaks, coef, t):
    """Tuned hand-written numpy: sorted t, one slice per piece, in-place Horner for p, v, a (axis-major buffers)."""
    n = coef.shape[1]
    p, v, a = np.empty((n, t.size)), np.empty((n, t.size)), np.empty((n, t.size))
    cuts = np.searchsorted(t, breaks[1:-1], side="left")
    bounds = np.concatenate([[0], cuts, [t.size]])
    for k in range(coef.shape[0]):
        lo, hi = bounds[k], bounds[k + 1]
        if hi <= lo:
            continue
        tau = t[lo:hi] - breaks[k]
        c = coef[k]
        c3, c2, c1, c0 = c[:, 0:1], c[:, 1:2], c[:, 2:3], c[:, 3:4]
        pk, vk, ak = p[:, lo:hi], v[:, lo:hi], a[:, lo:hi]
        np.multiply(tau, c3, out=pk)
        pk += c2
        pk *= tau
        pk += c1
        pk *= tau
        pk += c0
        np.multiply(tau, 3 * c3, out=vk)
        vk += 2 * c2
        vk *= tau
        vk += c1
        np.multiply(tau, 6 * c3, out=ak)
        ak += 2 * c2
    return p.T, v.T, a.T


def evaluation_cost(n_samples=1_000_000):
    traj = scurve([0.1, 0.2, 0.3], [1.0, -1.0, 2.0], [1.0, 1.5, 2.0], [2.0, 2.0, 1.0], [3.0, 5.0, 4.0])
    t = np.linspace(traj.t0, traj.tf, n_samples)
    breaks = traj.breakpoints
    coef = np.stack([np.pad(s.local, ((0, 0), (4 - s.local.shape[1], 0))) for s in traj.segments])
    mine, hand = traj.evaluate(t), _hand_evaluate(breaks, coef, t)
    for x, y in zip(mine, hand):
        assert np.allclose(x, y, rtol=1e-12, atol=1e-12 * np.abs(y).max())
    res = measure([("Trajectory.evaluate", lambda: traj.evaluate(t)), ("hand numpy", lambda: _hand_evaluate(breaks, coef, t))])
    return {name: res[name].median for name in res}


def section(n_problems=N_PROBLEMS) -> tuple[str, dict]:
    """Markdown and JSON-able data of the S-curve benchmark."""
    dur = durations(n_problems)
    cost = plan_cost()
    ev = evaluation_cost()
    lines = [
        "## S-curve (armtraj.scurve) vs Ruckig",
        "",
        f"Durations on {n_problems} seeded random problems per kind (goal: equal within 1e-9 relative, no violations):",
        "",
        "| kind | covered | max relative difference (compared) | failed check_motion | limit violations "
        "| axes not in the 7-phase order |",
        "|---|---|---|---|---|---|",
    ]
    for kind, r in dur.items():
        lines.append(f"| {kind} | {r['covered']} / {r['problems']} | {r['max_rel_diff']:.1e} ({r['compared']}) "
                     f"| {r['failed_motion_check']} | {r['violations']} | {r['order_violations']} |")
    lines += ["", "Per-axis profiles used (boundary velocities: step 1 `time-optimal`, step 2 the other families):", ""]
    for kind, r in dur.items():
        lines.append(f"- {kind}: " + ", ".join(f"{k} {v}" for k, v in r["axis_profiles"].items()))
    lines += ["", "Planning one validated 3-axis move (goal: <= 20x Ruckig, < 20 us):", "",
              "| problem | armtraj.scurve (us) | Ruckig (us) | ratio |", "|---|---|---|---|"]
    for label, r in cost.items():
        a, b = r["armtraj.scurve"], r["ruckig"]
        lines.append(f"| {label} | {a * 1e6:.1f} | {b * 1e6:.2f} | {a / b:.1f}x |")
    a, b = ev["Trajectory.evaluate"], ev["hand numpy"]
    lines += ["", "Evaluating p, v, a at 1e6 sorted samples (goal: <= 1.5x hand numpy):", "",
              "| Trajectory.evaluate (ms) | hand numpy (ms) | ratio |", "|---|---|---|",
              f"| {a * 1e3:.1f} | {b * 1e3:.1f} | {a / b:.2f}x |"]
    return "\n".join(lines) + "\n", {"durations": dur, "plan_cost_s": cost, "evaluation_s": ev}


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else N_PROBLEMS
    print(section(n)[0])
