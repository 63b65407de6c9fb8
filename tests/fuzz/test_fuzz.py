"""A seeded sample of the fuzzing harness (``make fuzz`` runs the full sweep), and the stored failures replayed."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from armtraj.limits import check_motion

HERE = Path(__file__).parent


def _harness():
    spec = importlib.util.spec_from_file_location("armtraj_fuzz_harness", HERE / "harness.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look themselves up there
    spec.loader.exec_module(module)
    return module


harness = _harness()

#: Problems per kind in make test: a sample of make fuzz's sweep (time-optimal problems cost ~50 ms with toppra).
SAMPLE = {"scurve": 150, "time_optimal": 12, "blend_through": 40}
DEFAULT_SAMPLE = 300


def _sample_size(name):
    return next((n for prefix, n in SAMPLE.items() if name.startswith(prefix)), DEFAULT_SAMPLE)


@pytest.mark.parametrize("name", sorted(harness.KINDS))
def test_seeded_sample_has_no_failures(name):
    # another seed than make fuzz's default, so the sample is not a subset of the sweep
    tally = harness.fuzz(name, _sample_size(name), seed=20261223)
    assert tally.count == _sample_size(name)
    detail = "\n".join(f"{f['failures'][0]}\n  input: {json.dumps(f['problem'])}" for f in tally.failed[:3])
    assert not tally.failed, f"{len(tally.failed)} of {tally.count} {name} problems fail:\n{detail}"


def _stored():
    out = []
    for path in sorted(HERE.glob("*.json")):
        with open(path) as fh:
            out += [pytest.param(entry, id=f"{path.stem}-{k}-{entry['kind']}") for k, entry in enumerate(json.load(fh))]
    return out


# regressions.json: failures make fuzz found and that are fixed, each with a note; failures.json: what the last
# make fuzz found (absent or empty when it found nothing)
@pytest.mark.parametrize("entry", _stored() or [pytest.param(None, marks=pytest.mark.skip(reason="no stored failures"))])
def test_stored_failures_now_pass(entry):
    failures, _ = harness.run_one(harness.KINDS[entry["kind"]], entry["problem"])
    assert not failures, failures


def test_the_checks_catch_a_wrong_motion():
    # the harness cannot pass vacuously: a plan that misses its target, one that leaves its limits and one that
    # raises are each reported
    kind = harness.KINDS["trapezoid"]
    problem = kind.draw(np.random.default_rng(1))
    assert harness.run_one(kind, problem)[0] == []
    wrong = dict(problem, pf=[x + 1.0 for x in problem["pf"]])
    import armtraj

    traj = armtraj.trapezoid(problem["p0"], problem["pf"], problem["vmax"], problem["amax"])
    check = check_motion(traj, target=(wrong["pf"], 0.0), vmax=np.asarray(problem["vmax"]) * 0.5,
                                 continuity=2)
    assert any("end position misses" in f for f in check.failures)
    assert any("velocity limit exceeded" in f for f in check.failures)
    raising = harness.Kind("raises", kind.draw, lambda p: 1 / 0)
    failures, _ = harness.run_one(raising, problem)
    assert failures and failures[0].startswith("raised ZeroDivisionError")


def test_draws_follow_ruckigs_distributions():
    # positions N(0, 4), limits U(0.08, 16) raised to the target's magnitude, velocities N(0, 0.8) or 0
    draw = harness.KINDS["scurve/velocity"].draw
    rng = np.random.default_rng(0)
    problems = [draw(rng) for _ in range(400)]
    p = np.concatenate([pr["p0"] for pr in problems])
    assert 3.5 < p.std() < 4.5
    vmax = np.concatenate([pr["vmax"] for pr in problems])
    assert vmax.min() >= 0.08 and vmax.max() <= 16.0
    for pr in problems:
        assert np.all(np.abs(pr["vf"]) <= pr["vmax"])
    v0 = np.concatenate([pr["v0"] for pr in problems])
    assert 0.05 < np.mean(v0 == 0.0) < 0.2  # Ruckig's fill_or_zero(v0, 0.9)
    # every problem survives a JSON round trip unchanged (so a failure can be stored and replayed exactly)
    assert json.loads(json.dumps(problems)) == problems


def test_the_blend_checks_catch_a_path_that_misses():
    # the blended-path kind cannot pass vacuously: a path blended wider than the deviation it is checked against,
    # or checked against the wrong end point, is reported
    from armtraj.blend import blend_through

    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.5]])
    path = blend_through(pts, 0.1)
    assert harness._blend_geometry_failures(path, pts, 0.1) == []
    assert any("beyond max_deviation" in f for f in harness._blend_geometry_failures(path, pts, 0.05))
    moved = pts.copy()
    moved[-1] += 0.5
    assert any("end misses" in f for f in harness._blend_geometry_failures(path, moved, 0.1))
    assert harness.KINDS["blend_through/circular"].default and harness.KINDS["blend_through/smooth"].default


@pytest.mark.parametrize("kind", ["circular", "smooth"])
def test_a_timed_blend_sample_has_no_failures(kind):
    # the seeded sample above times every blended problem on its uniform grid and few at the automatic grid
    # (BLEND_TIMED): here three of them are timed at both whatever the share, so make test always checks the automatic
    # grid's motion too; each motion ends at the last waypoint of its own path, at rest, in the duration it reports
    name = f"blend_through/{kind}"
    rng = np.random.default_rng([20261224, len(kind)])
    problems = [dict(harness.KINDS[name].draw(rng), timed=True) for _ in range(3)]
    for problem in problems:
        failures, result = harness.run_one(harness.KINDS[name], problem)
        assert not failures, f"{failures}\n  input: {json.dumps(problem)}"
        assert result["duration_uniform"] > 0.0 and result["duration_automatic"] > 0.0
        # both grids time the same path under the same limits: the automatic grid is within 0.1 % of the converged
        # duration, and a coarser uniform grid cannot be much faster than that optimum
        assert result["duration_uniform"] >= result["duration_automatic"] * (1 - 2e-2)


def test_every_blend_problem_is_timed_on_a_uniform_grid_of_its_own_size():
    # issue 21's goal is 0 limit violations on every random waypoint problem: every draw carries its uniform grid,
    # from BLEND_UNIFORM_GRID, and the run times each on it (duration_uniform), whether or not it is in the share
    lo, hi = harness.BLEND_UNIFORM_GRID
    for kind in ("circular", "smooth"):
        draw = harness.KINDS[f"blend_through/{kind}"].draw
        rng = np.random.default_rng([20261225, len(kind)])
        grids = [draw(rng)["n_grid"] for _ in range(100)]
        assert all(isinstance(g, int) and lo <= g < hi for g in grids)
        assert len(set(grids)) > 40  # drawn per problem, not one fixed grid
    problem = dict(harness.KINDS["blend_through/smooth"].draw(np.random.default_rng(3)), timed=False)
    failures, result = harness.run_one(harness.KINDS["blend_through/smooth"], problem)
    assert not failures, failures
    assert set(result) == {"duration_uniform"}


def test_the_timed_blend_checks_catch_a_motion_beyond_its_limits():
    # the uniform-grid check cannot pass vacuously: the same motion checked against limits just below its own
    # sampled peaks, or against another last waypoint, is reported, each in its own failure class
    import armtraj
    from armtraj.blend import blend_through

    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [2.0, 1.5]])
    vmax, amax = np.array([1.0, 2.0]), np.array([3.0, 4.0])
    timed = armtraj.time_optimal(blend_through(pts, 0.1), vmax, amax, n_grid=80)
    where = "the blend timed on the uniform grid"
    assert harness._timed_blend_failures(timed, pts, vmax, amax, where) == []
    ratios = harness._dense_ratios(timed, vmax, amax, 4001)[4]
    tight = harness._timed_blend_failures(timed, pts, vmax * ratios[0] * (1 - 1e-6), amax * ratios[1] * (1 - 1e-6),
                                          where)
    assert any(f.startswith(f"velocity limit exceeded on {where}: ratio") for f in tight), tight
    assert any(f.startswith(f"acceleration limit exceeded on {where}: ratio") for f in tight), tight
    moved = pts + np.array([0.0, 0.0, 0.0, 1e-3])[:, None]
    assert any("does not end at the last waypoint" in f for f in harness._timed_blend_failures(timed, moved, vmax,
                                                                                                 amax, where))


def _motion_cases():
    # seeded motions of the cubic-or-lower generators, each with the limits its own peaks give (just below: fails; just
    # above: holds) and with a target moved: right and wrong motions both
    import armtraj

    rng = np.random.default_rng(11)
    for _ in range(12):
        p = harness.KINDS["scurve/acceleration"].draw(rng)
        traj = armtraj.scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], v0=p["v0"], vf=p["vf"], a0=p["a0"],
                              af=p["af"])
        yield traj, (p["p0"], p["v0"], p["a0"]), (p["pf"], p["vf"], p["af"]), 3
        p = harness.KINDS["lspb_via"].draw(rng)
        traj = armtraj.lspb_via(p["times"], p["points"], p["amax"])
        yield traj, (p["points"][0], 0.0), (p["points"][-1], 0.0), 2
        p = harness.KINDS["spline_through"].draw(rng)
        yield armtraj.spline_through(p["times"], p["points"]), (p["points"][0], 0.0), (p["points"][-1], 0.0), 3


def test_the_vectorised_motion_check_gives_check_motions_verdicts():
    # the harness checks its cubic-or-lower motions with its own vectorised pass (motion_failures): the same failures,
    # word for word, as armtraj.check_motion, on motions that hold and on motions that break each check
    compared = failing = 0
    for traj, start, target, continuity in _motion_cases():
        peaks = check_motion(traj).peaks  # (3, n): |v|, |a|, |jerk|
        moved = tuple(np.asarray(x, dtype=float) + 1e-6 * (1.0 + np.abs(x)) for x in target)
        cases = [dict(target=target), dict(target=moved), dict(start=moved)]
        for k, name in enumerate(("vmax", "amax", "jmax")):
            if np.all(peaks[k] > 0):  # (an LSPB has no jerk; a limit is > 0)
                cases += [{name: peaks[k] * (1 - 1e-10)}, {name: peaks[k] * (1 + 1e-13)}]
        for case in cases:
            for cont in sorted({continuity, 3}):
                kwargs = dict(start=start, target=target, continuity=cont) | case
                want = list(check_motion(traj, **kwargs).failures)
                got, scale = harness.motion_failures(traj, **kwargs)
                assert got == want, (got, want)
                np.testing.assert_array_equal(scale, check_motion(traj, **kwargs).scale)
                compared += 1
                failing += bool(want)
    assert compared >= 12 * 3 * (1 + 2 + 1)  # scurve at 3, lspb_via at 2 and 3, spline at 3
    assert 0.3 * compared < failing < compared  # both verdicts were exercised


def test_the_vectorised_check_reports_a_motion_that_is_not_finite():
    # a NaN compares False against every tolerance: motion_failures reports it instead of passing it
    import armtraj

    pp = armtraj.trapezoid([0.0, 1.0], [1.0, -1.0], vmax=1.0, amax=2.0).to_ppoly()
    assert harness.motion_failures(None, vmax=1.0, amax=2.0, continuity=2, pieces=(pp.c, pp.x))[0] == []
    c = pp.c.copy()
    c[0, -1, 1] = np.nan
    failures, _ = harness.motion_failures(None, vmax=1.0, amax=2.0, continuity=2, pieces=(c, pp.x))
    assert failures == ["the motion is not finite: 1 of its coefficients"]


def test_the_motions_own_pieces_are_to_ppolys_exactly():
    # own_pieces reads a Trajectory's coefficients without scipy's PPoly: the very arrays to_ppoly copies, on every
    # generator kind's motions (mixed degrees, one piece, many); any other motion goes through its to_ppoly
    rng = np.random.default_rng(20261224)
    kinds = ["cubic", "quintic", "lspb", "trapezoid", "polynomial_through", "spline_through", "lspb_via",
             "scurve/acceleration", "scurve/outside"]
    for name in kinds:
        kind = harness.KINDS[name]
        for _ in range(5):
            p = kind.draw(rng)
            traj = _plan(name, p)
            c, x = harness.own_pieces(traj)
            pp = traj.to_ppoly()
            np.testing.assert_array_equal(c, pp.c)
            np.testing.assert_array_equal(x, pp.x)

    class Other:  # a motion of another type: its own to_ppoly
        def to_ppoly(self):
            return type("PP", (), {"c": np.ones((2, 1, 1)), "x": np.array([0.0, 1.0])})()

    c, x = harness.own_pieces(Other())
    np.testing.assert_array_equal(c, np.ones((2, 1, 1)))
    np.testing.assert_array_equal(x, [0.0, 1.0])


@pytest.mark.parametrize("kind", ["circular", "smooth"])
def test_the_interval_samples_of_a_timed_blend_are_the_motions_own(kind):
    # interval_ratios reads the motion in s (TimeOptimal.evaluate's expressions at samples across every grid
    # interval): at each axis's sampled peak the motion's own evaluate, at the time it passes there, gives the same
    # ratio; every time sample of it lies under the interval samples' peak but for what lies between samples; and
    # limits a hair below the motion's peak are reported
    import armtraj
    from armtraj.blend import blend_through

    rng = np.random.default_rng([20261224, len(kind)])
    for _ in range(4):
        p = harness.KINDS[f"blend_through/{kind}"].draw(rng)
        pts, vmax, amax = np.asarray(p["points"]), np.asarray(p["vmax"]), np.asarray(p["amax"])
        timed = armtraj.time_optimal(blend_through(pts, float(p["max_deviation"]), kind=kind), vmax, amax,
                                     n_grid=p["n_grid"])
        peaks = harness.interval_ratios(timed, vmax, amax, harness.TOPP_SAMPLES)
        for k, (ratio, at) in enumerate(peaks):
            got = np.abs(timed.evaluate(timed.time_at(at))[k + 1]) / (vmax, amax)[k]
            np.testing.assert_allclose(np.diagonal(got), ratio, rtol=1e-9)
        sampled = harness._dense_ratios(timed, vmax, amax, harness.TOPP_SAMPLES * timed.grid.size + 1)[4]
        for (ratio, _), seen in zip(peaks, sampled):
            assert np.all(seen <= ratio * (1 + 1e-6))
        worst = max(float(peaks[0][0].max()), float(peaks[1][0].max()))
        assert worst > 1 - 1e-6  # time-optimal: some limit is reached
        tighter = harness._timed_blend_failures(timed, pts, vmax * (1 - 1e-7), amax * (1 - 1e-7), "the blend")
        assert any("limit exceeded on the blend" in f for f in tighter)


def _plan(name, p):
    import armtraj

    if name.startswith("scurve"):
        return armtraj.scurve(p["p0"], p["pf"], p["vmax"], p["amax"], p["jmax"], v0=p["v0"], vf=p["vf"], a0=p["a0"],
                              af=p["af"])
    if name in ("polynomial_through", "spline_through"):
        return getattr(armtraj, name)(p["times"], p["points"])
    if name == "lspb_via":
        return armtraj.lspb_via(p["times"], p["points"], p["amax"])
    v0, vf = p.get("v0", 0.0), p.get("vf", 0.0)
    if name == "cubic":
        return armtraj.cubic(p["p0"], p["pf"], p["tf"], t0=p["t0"], v0=v0, vf=vf)
    if name == "quintic":
        return armtraj.quintic(p["p0"], p["pf"], p["tf"], t0=p["t0"], v0=v0, vf=vf, a0=p["a0"], af=p["af"])
    if name == "lspb":
        return armtraj.lspb(p["p0"], p["pf"], p["tf"], p["vmax"], t0=p["t0"])
    return armtraj.trapezoid(p["p0"], p["pf"], p["vmax"], p["amax"], t0=p["t0"])


@pytest.mark.parametrize("kind", ["spline", "scipy", "hermite", "lspb_via"])
def test_the_exact_time_optimal_check_bounds_every_sample_and_is_reached(kind):
    # exact_ratios (the closed-form peaks of |qd| and |qdd| in s between grid points and path knots) replaces sampling
    # the time-optimal kinds: no sample of the motion may exceed it, and the motion reaches it (the s-domain motion
    # q'(s) sqrt(x(s)), q''(s) x(s) + q'(s) u, read from the path's own evaluate, sampled finely on both intervals
    # beside the peak). On toppra's motions: another solver's, with limits broken between its grid points.
    from armtraj.timing import toppra_reference

    rng = np.random.default_rng([20261224, len(kind)])
    for _ in range(3):
        problem = harness.KINDS[f"time_optimal/{kind}"].draw(rng)
        path = harness.topp_path(problem)
        vmax, amax = np.asarray(problem["vmax"]), np.asarray(problem["amax"])
        ref = toppra_reference(path, vmax, amax, n_grid=120)
        pieces = harness.path_pieces(path)
        exact = harness.exact_ratios(ref, pieces, vmax, amax)
        sampled = harness._dense_ratios(ref, vmax, amax, 200 * ref.grid.size + 1)[4]
        for (peak, _), seen in zip(exact, sampled):
            assert np.all(seen <= peak * (1 + 1e-12)), (seen, peak)
        cuts = np.union1d(ref.grid, pieces[1])
        for k, (peak, at) in enumerate(exact):
            for axis in range(len(at)):
                j = int(np.clip(np.searchsorted(cuts, at[axis], side="right") - 1, 0, cuts.size - 2))
                reached = 0.0
                for lo, hi in {(cuts[m], cuts[m + 1]) for m in (j - 1, j) if m >= 0}:
                    s = np.linspace(lo, np.nextafter(hi, -np.inf), 4001)
                    g = int(np.clip(np.searchsorted(ref.grid, lo, side="right") - 1, 0, ref.u.size - 1))
                    x = np.maximum(ref.x[g] + 2.0 * ref.u[g] * (s - ref.grid[g]), 0.0)
                    _, dq, ddq = path.evaluate(s)
                    motion = dq[:, axis] * np.sqrt(x) if k == 0 else ddq[:, axis] * x + dq[:, axis] * ref.u[g]
                    reached = max(reached, float(np.abs(motion).max()) / (vmax, amax)[k][axis])
                assert reached == pytest.approx(peak[axis], rel=1e-7, abs=1e-12), (k, axis)


def test_the_estimate_weighs_the_costly_share_by_its_default_share():
    # the blend kinds' automatic grid is heavy-tailed and sampled on few problems: the estimate of the default run
    # scales the rest of every problem by the default count and the share's mean by the share of it, and says how far
    # that mean may be off (its standard error); a kind without a share scales its mean alone
    rng = np.random.default_rng(5)
    kind = harness.KINDS["blend_through/smooth"]
    share = rng.lognormal(0.0, 1.5, 12)  # the sampled share's CPU seconds, heavy-tailed
    tally = harness.Tally(kind.name, count=300, seconds=40.0 + share.sum(), share_count=share.size,
                          share_seconds=share.sum(), share_squares=float((share ** 2).sum()))
    at_n, se = harness.estimate(tally)
    weight = kind.n * harness.BLEND_TIMED["smooth"]
    assert at_n == pytest.approx(40.0 / 300 * kind.n + share.mean() * weight, rel=1e-12)
    assert se == pytest.approx(share.std(ddof=1) / np.sqrt(share.size) * weight, rel=1e-12)
    one = harness.Tally(kind.name, count=300, seconds=41.0, share_count=1, share_seconds=1.0, share_squares=1.0)
    assert harness.estimate(one)[1] == np.inf  # one sample says nothing about the spread
    plain = harness.Tally("cubic", count=250, seconds=2.0)
    assert harness.estimate(plain) == (pytest.approx(2.0 / 250 * harness.KINDS["cubic"].n, rel=1e-12), 0.0)


def test_a_problem_ruckig_cannot_solve_either_is_a_refusal_not_a_failure():
    # harness --kinds scurve/outside --seed 18 (session 15): a brake from a0 = 2 amax at a small jerk, to 5e8 vmax;
    # Ruckig's step 1 fails on it too (session 10's example of such a problem is planned since session 15)
    entry = harness.draws.regressions("scurve/outside", "Ruckig finds no trajectory")[0]
    assert harness._ruckig(entry["problem"]) is None
    failures, measures = harness.run_one(harness.KINDS["scurve/outside"], entry["problem"])
    assert failures == [] and "Ruckig finds no trajectory either" in measures["refused"]
    # the same problem with its start inside the limits: both solve it, and ours passes every check
    solvable = dict(entry["problem"], a0=[0.0, 0.0, 0.0])
    assert harness._ruckig(solvable) is not None
    assert harness.run_one(harness.KINDS["scurve/outside"], solvable)[0] == []


def test_the_torque_checks_catch_a_motion_that_ignores_its_torque_limit(monkeypatch):
    # the torque kind cannot pass vacuously: the same problem timed without its torque and tool-speed limits (its
    # velocity and acceleration limits held) is reported over its torque limit
    kind = harness.KINDS["time_optimal/torque"]
    problem = next(p for p in (kind.draw(np.random.default_rng(k)) for k in range(50)) if p["n_grid"] is not None)
    assert harness.run_one(kind, problem)[0] == []
    plan = harness.dynamic.armtraj.time_optimal

    def without_dynamics(path, vmax, amax, n_grid=None, **kw):
        return plan(path, vmax, amax, n_grid=n_grid)

    monkeypatch.setattr(harness.dynamic.armtraj, "time_optimal", without_dynamics)
    failures = harness.run_one(kind, problem)[0]
    assert any("torque limit exceeded between grid points" in f for f in failures), failures
