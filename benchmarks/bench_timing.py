"""Benchmark: armtraj.timing.time_optimal against toppra (TOPP-RA, seidel solver) on the same paths.

Rows: seeded random clamped-spline paths (end slopes = end chords, so q' never vanishes) of 3 and
6 joints, the paper's task-space line (Experiment I, passing 1 cm from the shoulder singularity)
and circle (Experiment III) through the articulated arm's IK, and a straight pose path of the UR5
through its numeric IK (its published vmax, amax 4 rad/s^2: UR publishes none), at 100 and 1000
grid points. Per row:
time per solve of each (from the path object to the path-speed profile, toppra's constraint and
algorithm objects included) and their ratio; durations and their relative difference; each
duration against armtraj.timing.duration_lower_bound (no time law that holds the limits is
shorter: a result below it exceeds the limits somewhere); the largest excess over the limits at the grid points and on 20001
samples in time (between grid points) for both. A second table says where armtraj's time goes.

Timing: single-threaded BLAS and benchmarks/timing.py (contenders measured in turn, medians).

A third table (:func:`run_dynamic`, issue 20): torque- and tool-speed-limited timing of seeded
random splines on the UR5 and the Panda loaded from their URDFs, against toppra's
``JointTorqueConstraint`` and a tool-speed bound in toppra's own form
(:func:`armtraj.timing.peers.tool_speed_constraint`) on the same grid. toppra calls its inverse
dynamics once per grid point and term from Python: it is timed with pinocchio's ``rnea`` on the same
URDF (the fastest inverse dynamics callable from Python here), its durations come from the same
problem with armtraj's dynamics (:func:`armtraj.timing.toppra_reference`).

Usage: ``.venv/bin/python benchmarks/bench_timing.py`` prints markdown; ``section()`` returns
``(markdown, data)`` for benchmarks/bench.py; ``... bench_timing.py --ratios`` prints only the
armtraj / toppra time ratios on six seeded 6-joint spline paths (issue 18's speed goal, :func:`ratios`);
``... bench_timing.py --dynamic`` only the torque and tool-speed table; ``... bench_timing.py --split`` on the
paths through IK, each solver's path evaluations and its time with and without them (:func:`split`); ``... bench_timing.py --grid`` the
automatic grid's duration against a converged one on 60 seeded blended paths (which stop at their cusps) and 50
splines (issue 18 item 4's 0.1 %, :func:`grid_claim`).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import numpy as np  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import measure  # noqa: E402

GRIDS = (100, 1000)
SEED = 2024


def _spline(rng, n, m=5):
    from bench_scurve import _draws

    return _draws().chord_spline(rng.uniform(-1.0, 1.0, (m, n)))  # end slopes the end chords: q' never vanishes


def cases():
    """``[(name, path, vmax, amax)]``: the benchmark's seeded problems."""
    import armtraj
    import armtraj.path
    from armtraj import paper
    from armtraj.path import path_trajectory
    from armtraj.timing import joint_path, straight_path

    rng = np.random.default_rng(SEED)
    out = []
    for n in (3, 6, 6, 6):
        path = _spline(rng, n)
        out.append((f"random spline, {n} joints", path, rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)))
    E1, E3 = paper.EXPERIMENT_1, paper.EXPERIMENT_3
    arm = armtraj.articulated()
    line = joint_path(arm, straight_path(E1.x_start, E1.x_end))
    out.append(("paper's line through IK, 3 joints", line, np.full(3, 0.5), np.full(3, 0.5)))
    circle = joint_path(arm, path_trajectory(*armtraj.path.circle(E3.radius, E3.center),
                                             straight_path([E3.theta0], [E3.thetaf])))
    out.append(("paper's circle through IK, 3 joints", circle, np.full(3, 0.5), np.full(3, 0.5)))
    ur5 = armtraj.models.ur5()  # a straight pose path through the numeric IK of a 6-joint arm (issue 19)
    q0 = np.array([0.0, -1.2, 1.0, -1.4, -1.6, 0.0])
    pose = armtraj.pose_path(ur5.pose(q0), ur5.pose(q0 + 0.3), straight_path([0.0], [1.0]))
    out.append(("UR5 pose line through IK, 6 joints", joint_path(ur5, pose), ur5.limits.vmax, np.full(6, 4.0)))
    return out


def _excess(timed):
    """Largest relative excess over the limits: (at the grid times, on 20001 samples)."""
    gv, ga = timed.limit_ratios(timed.times)
    dv, da = timed.limit_ratios(timed.sample(20001))
    return max(gv.max(), ga.max()) - 1.0, max(dv.max(), da.max()) - 1.0


def _toppra_solve(path, vmax, amax, grid):
    """toppra alone, as a user calls it: constraints, algorithm, parameterisation."""
    import toppra as ta

    from armtraj.timing import toppra_path

    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    algo = ta.algorithm.TOPPRA(cons, toppra_path(path), gridpoints=grid, solver_wrapper="seidel",
                               parametrizer="ParametrizeConstAccel")
    return algo.compute_parameterization(0.0, 0.0)


def run(budget: float = 1.0):
    import logging

    from armtraj import timing as T
    from armtraj.timing import inputs, passes, peaks, problem, result

    logging.getLogger("toppra").setLevel(logging.ERROR)
    rows, phases = [], []
    for name, path, vmax, amax in cases():
        for n_grid in GRIDS:
            grid = np.linspace(path.t0, path.tf, n_grid)
            ours = T.time_optimal(path, vmax, amax, n_grid=n_grid)
            ref = T.toppra_reference(path, vmax, amax, n_grid=n_grid)
            t = measure([("armtraj", lambda: T.time_optimal(path, vmax, amax, n_grid=n_grid)),
                         ("toppra", lambda: _toppra_solve(path, vmax, amax, grid))], budget=budget)
            og, od = _excess(ours)
            rg, rd = _excess(ref)
            bound = T.duration_lower_bound(ours, n_points=17)
            rows.append({
                "case": name, "n_grid": n_grid,
                "armtraj_s": t["armtraj"].median, "toppra_s": t["toppra"].median,
                "ratio": t["toppra"].median / t["armtraj"].median,
                "tf_armtraj": ours.tf, "tf_toppra": ref.tf, "tf_rel_diff": ours.tf / ref.tf - 1,
                "rounds": ours.info["rounds"], "tightened": ours.info["tightened"],
                "prior": ours.info["prior_points"],
                "bound": bound, "armtraj_over_bound": ours.tf / bound - 1, "toppra_over_bound": ref.tf / bound - 1,
                "excess_grid_armtraj": og, "excess_dense_armtraj": od,
                "excess_grid_toppra": rg, "excess_dense_toppra": rd,
            })
            # where armtraj's time goes (one solve's phases, each timed alone, on the problem as first built)
            vm, am = inputs.limit_vector(vmax, "vmax", path.n_axes), inputs.limit_vector(amax, "amax", path.n_axes)
            P = problem.build_problem(path, grid, vm, am)
            (G,) = P.groups
            G.rows = problem.group_rows(G, P)
            R = [G.rows]
            lo, hi, cap = passes.backward_pass(R, P, 0.0)
            x = passes.forward_pass(R, lo, hi, P, 0.0)
            u = np.diff(x) / (2 * P.delta)
            p = measure([
                ("path derivatives", lambda: problem.build_problem(path, grid, P.vmax, P.amax)),
                ("rows + caps", lambda: problem.group_rows(G, P)),
                ("backward pass", lambda: passes.backward_pass(R, P, 0.0)),
                ("forward pass", lambda: passes.forward_pass(R, lo, hi, P, 0.0)),
                ("check", lambda: peaks.find_peaks(P, x, u)),
                ("result", lambda: result.make_result(path, grid, x, u, lo, hi, cap, vm, am, "time_optimal", {})),
            ], budget=budget / 3)
            phases.append({"case": name, "n_grid": n_grid, "rounds": ours.info["rounds"],
                           **{k: v.median for k, v in p.items()}})
    return rows, phases


def render(rows, phases) -> str:
    lines = [
        "## Time-optimal path parameterisation: armtraj.timing against toppra",
        "",
        "Same path object, uniform grid (armtraj's with the path's knots on it), joint velocity and acceleration "
        "limits, rest to rest. "
        "Time per solve (median); ratio = toppra / armtraj (> 1: armtraj faster). Excess: largest "
        "relative excess over a limit at the grid times and on 20001 samples in time.",
        "",
        "| case | grid | armtraj (ms) | toppra (ms) | ratio |",
        "|---|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| {r['case']} | {r['n_grid']} | {r['armtraj_s'] * 1e3:.2f} | {r['toppra_s'] * 1e3:.2f} | "
                     f"{r['ratio']:.2f} |")
    lines += ["", "Durations (s), and each against the lower bound on every time law that holds the limits "
              "(`duration_lower_bound`, from the grid of 100 or 1000 points cut in 16 cells each):", "",
              "| case | grid | armtraj | toppra | rel. diff | over bound, armtraj / toppra |",
              "|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['n_grid']} | {r['tf_armtraj']:.4f} | {r['tf_toppra']:.4f} | "
                     f"{r['tf_rel_diff']:+.3%} | {r['armtraj_over_bound']:+.3%} / {r['toppra_over_bound']:+.3%} |")
    lines += ["", "Limit excess (relative; negative: within the limits) at the grid times and on the dense samples, "
              "and the rounds of tighten-and-solve after the first solve (intervals whose imposed limits were lowered: "
              "the speed limits before the first solve by a riding speed's excess between constraint points, or by a "
              "tightening / speed constraint points added before the first solve):", "",
              "| case | grid | grid, armtraj / toppra | dense, armtraj / toppra | rounds |",
              "|---|---:|---:|---:|---:|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['n_grid']} | {r['excess_grid_armtraj']:+.1e} / {r['excess_grid_toppra']:+.1e} | "
                     f"{r['excess_dense_armtraj']:+.1e} / {r['excess_dense_toppra']:+.1e} | "
                     f"{r['rounds']} ({r['tightened']} / {r['prior']}) |")
    keys = ("path derivatives", "rows + caps", "backward pass", "forward pass", "check", "result")
    short = ("path", "rows", "backward", "forward", "check", "result")
    lines += ["", "Where armtraj's time goes (ms, the first round: path derivatives, constraint rows (each acceleration "
              "row twice, with its margin between constraint points) and caps, the "
              "backward and forward passes, the check between grid points by parabolas through the samples and "
              "with the true peaks climbed, the result object; a solve with rounds > 0 tightens the limits of "
              "the intervals whose peaks exceed them and runs the passes and the check again):", "",
              "| case | grid | " + " | ".join(short) + " |", "|---|---:|" + "---:|" * len(keys)]
    for p in phases:
        lines.append(f"| {p['case']} | {p['n_grid']} | " + " | ".join(f"{p[k] * 1e3:.2f}" for k in keys) + " |")
    return "\n".join(lines) + "\n"


URDF = Path(__file__).resolve().parents[1] / "tests" / "data" / "urdf"
#: The torque- and tool-speed-limited cases' arms, as the rows name them (their URDF, tip and the nominal posture the
#: waypoints scatter around: tests/fuzz/draws.py's ARMS, the tests' and the fuzz's).
DYNAMIC_ARMS = {"ur5": "UR5", "panda": "Panda"}
#: Joint acceleration limit of those cases (rad/s^2): high, so that the torques bind; the tool-speed limit (m/s).
DYNAMIC_AMAX, TOOL_SPEED = 30.0, 0.5


def _pinocchio_dynamics(file, robot):
    """pinocchio's ``rnea`` on the same URDF, with the joints off the chain (the Panda's fingers) locked at neutral
    (their bodies carried, as armtraj's chain carries them held at zero), as ``inv_dyn(q, qd, qdd)`` for toppra."""
    import pinocchio as pin

    model = pin.buildModelFromUrdf(str(URDF / file))
    off = [j for j in range(1, model.njoints) if model.names[j] not in robot.joint_names]
    if off:
        model = pin.buildReducedModel(model, off, pin.neutral(model))
    data = model.createData()
    return lambda q, qd, qdd: pin.rnea(model, data, q, qd, qdd)


def dynamic_cases():
    """``[(name, robot, path, effort, tool_speed, inv_dyn)]``: seeded random splines near each arm's nominal posture,
    the effort half the maker's (at least 1.3 times the path's largest gravity load) or the tool at ``TOOL_SPEED``."""
    import armtraj
    from bench_scurve import _draws

    draws, out = _draws(), []
    for key, arm in DYNAMIC_ARMS.items():
        file, tip, home = draws.ARMS[key]
        robot = armtraj.from_urdf(URDF / file, tip=tip)
        inv_dyn = _pinocchio_dynamics(file, robot)
        rng = np.random.default_rng(SEED)
        path = draws.chord_spline(np.asarray(home) + rng.uniform(-0.6, 0.6, (4, robot.n)))
        effort = draws.binding_effort(robot, path, 0.5)
        out.append((f"{arm}, torque", robot, path, effort, None, inv_dyn))
        out.append((f"{arm}, tool speed", robot, path, None, (TOOL_SPEED, None), inv_dyn))
    return out


def _toppra_dynamic(path, robot, vmax, effort, tool, grid, inv_dyn):
    """toppra alone, as a user calls it, with pinocchio's inverse dynamics."""
    import toppra as ta

    from armtraj.timing import toppra_path
    from armtraj.timing.dynamic import check_dynamic
    from armtraj.timing.peers import tool_speed_constraint

    n = robot.n
    amax = np.full(n, DYNAMIC_AMAX)
    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    if effort is not None:
        cons.append(ta.constraint.JointTorqueConstraint(inv_dyn, np.stack([-effort, effort], axis=1), np.zeros(n),
                                                        discretization_scheme=ta.constraint.DiscretizationType.Interpolation))
    if tool is not None:
        cons.append(tool_speed_constraint(check_dynamic(robot, None, tool, n)))
    algo = ta.algorithm.TOPPRA(cons, toppra_path(path), gridpoints=grid, solver_wrapper="seidel",
                               parametrizer="ParametrizeConstAccel")
    return algo.compute_parameterization(0.0, 0.0)


def _dynamic_excess(timed, robot, effort, tool):
    """Largest relative excess over the torque or tool-speed limit on 20001 samples in time."""
    from armtraj.timing import tool_speeds, torques

    t = np.linspace(0.0, timed.tf, 20001)
    if effort is not None:
        return float((np.abs(torques(timed, t, robot)) / effort).max() - 1.0)
    return float(tool_speeds(timed, t, robot)[:, 0].max() / tool[0] - 1.0)


def run_dynamic(budget: float = 1.0):
    """Rows of the torque- and tool-speed-limited comparison with toppra (:func:`dynamic_cases`, ``GRIDS``)."""
    import logging

    from armtraj import timing as T

    logging.getLogger("toppra").setLevel(logging.ERROR)
    rows = []
    for name, robot, path, effort, tool, inv_dyn in dynamic_cases():
        vmax = robot.limits.vmax
        for n_grid in GRIDS:
            grid = np.linspace(path.t0, path.tf, n_grid)
            kw = dict(robot=robot, effort=effort, tool_speed=tool)
            ours = T.time_optimal(path, vmax, DYNAMIC_AMAX, n_grid=n_grid, **kw)
            ref = T.toppra_reference(path, vmax, DYNAMIC_AMAX, n_grid=n_grid, **kw)
            t = measure([("armtraj", lambda: T.time_optimal(path, vmax, DYNAMIC_AMAX, n_grid=n_grid, **kw)),
                         ("toppra", lambda: _toppra_dynamic(path, robot, vmax, effort, tool, grid, inv_dyn))],
                        budget=budget)
            kinds = ours.info["binding"].tolist()
            rows.append({
                "case": name, "n_grid": n_grid,
                "armtraj_s": t["armtraj"].median, "toppra_s": t["toppra"].median,
                "ratio": t["toppra"].median / t["armtraj"].median,
                "tf_armtraj": ours.tf, "tf_toppra": ref.tf, "tf_rel_diff": ours.tf / ref.tf - 1,
                "excess_armtraj": _dynamic_excess(ours, robot, effort, tool),
                "excess_toppra": _dynamic_excess(ref, robot, effort, tool),
                "binding_share": kinds.count("torque" if effort is not None else "tool") / len(kinds),
                "rounds": ours.info["rounds"],
            })
    return rows


def render_dynamic(rows) -> str:
    lines = [
        "## Torque- and tool-speed-limited timing: armtraj.timing against toppra",
        "",
        "Seeded random splines on the UR5 and the Panda from their URDFs; joint velocity limits the makers', "
        f"acceleration {DYNAMIC_AMAX:g} rad/s^2, and either the torques (half the makers' effort, at least 1.3 "
        f"times the path's gravity load) or the tool's speed ({TOOL_SPEED:g} m/s); rest to rest, the same uniform "
        "grid. toppra: `JointTorqueConstraint` timed with pinocchio's `rnea` as its inverse dynamics, a tool-speed "
        "bound in its own form (`armtraj.timing.peers.tool_speed_constraint`). Time per solve (median); ratio = "
        "toppra / armtraj (> 1: armtraj faster); excess: the largest relative excess over the torque or tool-speed "
        "limit on 20001 samples in time; binding: the share of grid intervals where that limit binds.",
        "",
        "| case | grid | armtraj (ms) | toppra (ms) | ratio | armtraj (s) | toppra (s) | rel. diff | "
        "excess, armtraj / toppra | binding | rounds |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(f"| {r['case']} | {r['n_grid']} | {r['armtraj_s'] * 1e3:.1f} | {r['toppra_s'] * 1e3:.1f} | "
                     f"{r['ratio']:.2f} | {r['tf_armtraj']:.4f} | {r['tf_toppra']:.4f} | {r['tf_rel_diff']:+.3%} | "
                     f"{r['excess_armtraj']:+.1e} / {r['excess_toppra']:+.1e} | {r['binding_share']:.0%} | "
                     f"{r['rounds']} |")
    return "\n".join(lines) + "\n"


def section() -> tuple[str, dict]:
    """``(markdown, data)`` for benchmarks/bench.py."""
    rows, phases = run()
    split_md, split_rows = split()
    dynamic = run_dynamic()
    return (render(rows, phases) + "\n" + split_md + "\n" + render_dynamic(dynamic),
            {"rows": rows, "phases": phases, "split": split_rows, "dynamic": dynamic})


def ratios(seeds=(1, 2, 3, 4, 5, 6), grids=GRIDS, reps: int = 11) -> str:
    """armtraj / toppra time on seeded random 6-joint spline paths, as issue 18's speed goal states it.

    Per path and grid: both solved in turn, repeat after repeat (the order alternating), each repeat
    timing a few calls in wall and in CPU time (``time.process_time``: the machine is shared); the
    ratio of the medians. Prints one line per path and the median over the paths.
    """
    import logging
    import statistics
    import time

    from armtraj import timing as T

    logging.getLogger("toppra").setLevel(logging.ERROR)
    lines, summary = [], {g: [] for g in grids}
    for seed in seeds:
        rng = np.random.default_rng(seed)
        path = _spline(rng, 6)
        vmax, amax = rng.uniform(0.5, 2.0, 6), rng.uniform(0.5, 3.0, 6)
        for g in grids:
            grid = np.linspace(path.t0, path.tf, g)
            calls = max(1, 500 // g)
            fns = {"armtraj": lambda: T.time_optimal(path, vmax, amax, n_grid=g),
                   "toppra": lambda: _toppra_solve(path, vmax, amax, grid)}
            wall, cpu = {k: [] for k in fns}, {k: [] for k in fns}
            for r in range(reps):
                for name in (("armtraj", "toppra") if r % 2 else ("toppra", "armtraj")):
                    w, c = time.perf_counter(), time.process_time()
                    for _ in range(calls):
                        fns[name]()
                    wall[name].append((time.perf_counter() - w) / calls)
                    cpu[name].append((time.process_time() - c) / calls)
            rw = statistics.median(wall["armtraj"]) / statistics.median(wall["toppra"])
            rc = statistics.median(cpu["armtraj"]) / statistics.median(cpu["toppra"])
            summary[g].append((rw, rc))
            lines.append(f"seed {seed}, n_grid {g}: armtraj / toppra {rw:.3f} (CPU {rc:.3f}), "
                         f"toppra {statistics.median(wall['toppra']) * 1e3:.2f} ms")
    for g in grids:
        lines.append(f"n_grid {g}: median over the paths {statistics.median(r[0] for r in summary[g]):.3f} "
                     f"(CPU {statistics.median(r[1] for r in summary[g]):.3f}), "
                     f"largest {max(r[0] for r in summary[g]):.3f}")
    return "\n".join(lines)


class _Counted:
    """A path that counts its evaluations (calls, points) and, with ``memo``, serves each repeated ``s`` array from
    its first evaluation: timed that way, a solve costs what it costs beyond evaluating the path (:func:`split`)."""

    def __init__(self, path, memo: bool):
        from armtraj.interfaces import GeometricPath

        class Wrapped(GeometricPath):
            t0, tf, n_axes = path.t0, path.tf, path.n_axes
            breakpoints = path.breakpoints

            def evaluate(inner, s):
                s = np.asarray(s, dtype=float)
                self.calls, self.points = self.calls + 1, self.points + s.size
                if not memo:
                    return path.evaluate(s)
                key = s.tobytes()
                if key not in self.cache:
                    self.cache[key] = path.evaluate(s)
                return self.cache[key]

        self.path, self.calls, self.points, self.cache = Wrapped(), 0, 0, {}


def split(reps: int = 9) -> tuple[str, list]:
    """Where the time goes on the paths through IK: each solver's path evaluations (calls and points per solve) and
    its CPU time per solve with the path evaluated as usual and with repeated evaluations served from memory.

    Both get the same path object (toppra through :func:`armtraj.timing.toppra_path`) and evaluate it inside the
    timed region, each where its algorithm needs it: armtraj once at every interval's 2**LEVEL + 1 samples (and where
    it climbs peaks or adds constraint points), toppra at the grid points once per constraint and order (the adapter
    evaluates the whole path for each order). Per row: ``time_optimal`` and toppra in turn, ``reps`` repeats
    alternating their order, CPU time (``time.process_time``: the machine is shared), medians; the durations with
    the memoised path are checked equal to the plain ones. Returns ``(markdown, rows)``.
    """
    import logging
    import statistics
    import time

    from armtraj import timing as T
    from armtraj.timing.problem import LEVEL

    logging.getLogger("toppra").setLevel(logging.ERROR)
    lines = ["## Paths through IK: the path's evaluations and the solve apart", "",
             "Both solvers get the same path and evaluate it inside the timed region where their algorithms need it: "
             f"armtraj once at every grid interval's {2**LEVEL + 1} samples ({2**LEVEL} N - {2**LEVEL - 1} points; more "
             "where it climbs a peak or adds "
             "constraint points), toppra at the N grid points in 3 calls (its velocity and acceleration constraints; "
             "the adapter evaluates the whole path for each order). CPU time per solve (medians of alternating "
             "repeats), ratio = toppra / armtraj; memoised: every repeated evaluation served from memory, so the "
             "solve alone (the same durations); per point: the cost of the path's evaluations, (plain - memoised) / "
             "points, in us per point evaluated (the same path object for both: a cheaper path helps both).", "",
             "| case | grid | points / calls, armtraj | points / calls, toppra | armtraj ms | toppra ms | ratio | "
             "memoised: armtraj ms | toppra ms | ratio | per point (us), armtraj / toppra |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    rows = []
    for name, path, vmax, amax in cases():
        if "IK" not in name:
            continue
        for g in GRIDS:
            grid = np.linspace(path.t0, path.tf, g)
            count = {k: _Counted(path, False) for k in ("armtraj", "toppra")}
            tf = T.time_optimal(count["armtraj"].path, vmax, amax, n_grid=g).tf
            _toppra_solve(count["toppra"].path, vmax, amax, grid)
            memo = {k: _Counted(path, True) for k in ("armtraj", "toppra")}
            fns = {"armtraj": lambda p=path: T.time_optimal(p, vmax, amax, n_grid=g),
                   "toppra": lambda p=path: _toppra_solve(p, vmax, amax, grid),
                   "armtraj memo": lambda p=memo["armtraj"].path: T.time_optimal(p, vmax, amax, n_grid=g),
                   "toppra memo": lambda p=memo["toppra"].path: _toppra_solve(p, vmax, amax, grid)}
            if fns["armtraj memo"]().tf != tf:
                raise AssertionError(f"{name}, {g}: the memoised path changed the duration")
            fns["toppra memo"]()
            cpu = {k: [] for k in fns}
            calls = max(1, 300 // g)
            for r in range(reps):
                for k in (list(fns) if r % 2 else list(fns)[::-1]):
                    c = time.process_time()
                    for _ in range(calls):
                        fns[k]()
                    cpu[k].append((time.process_time() - c) / calls)
            m = {k: statistics.median(v) * 1e3 for k, v in cpu.items()}
            a, t = count["armtraj"], count["toppra"]
            rows.append({"case": name, "n_grid": g, "points_armtraj": a.points, "calls_armtraj": a.calls,
                         "points_toppra": t.points, "calls_toppra": t.calls,
                         **{k.replace(" ", "_") + "_cpu_s": v / 1e3 for k, v in m.items()}})
            per = {k: (m[k] - m[k + " memo"]) * 1e3 / c.points for k, c in (("armtraj", a), ("toppra", t))}
            rows[-1].update({f"per_point_{k}_s": v / 1e6 for k, v in per.items()})
            lines.append(f"| {name} | {g} | {a.points} / {a.calls} | {t.points} / {t.calls} | {m['armtraj']:.2f} | "
                         f"{m['toppra']:.2f} | {m['toppra'] / m['armtraj']:.2f} | {m['armtraj memo']:.2f} | "
                         f"{m['toppra memo']:.2f} | {m['toppra memo'] / m['armtraj memo']:.2f} | "
                         f"{per['armtraj']:.2f} / {per['toppra']:.2f} |")
    return "\n".join(lines) + "\n", rows


GRID_BLENDS = 30  # per blend kind
GRID_SPLINES = 50


def _grid_problems(blends: int, splines: int):
    """``[(label, path, vmax, amax)]``: seeded blended paths (both kinds; 3-11 of the fuzz's waypoints, drawn as
    tests/fuzz/draws.py draws them, at a scale of ``10^U(-3, 3)``, max_deviation 1e-3, 0.05 or 0.2 times it) and
    natural splines (2-7 joints through 3-8 waypoints U(-2, 2) times the scale); vmax U(0.5, 3), amax U(1, 10)
    per joint times the scale: tests/fuzz/draws.py's grid_blend_problem and grid_spline_problem, as in
    tests/lib/test_timing_auto.py."""
    import armtraj
    from bench_scurve import _draws

    draws, out = _draws(), []
    for kind in ("circular", "smooth"):
        for seed in range(blends):
            pts, dev, vmax, amax = draws.grid_blend_problem(seed)
            out.append((f"{kind} {seed}", armtraj.blend_through(pts, dev, kind=kind), vmax, amax))
    for seed in range(splines):
        times, points, vmax, amax = draws.grid_spline_problem(seed)
        out.append((f"spline {seed}", armtraj.spline_through(times, points), vmax, amax))
    return out


def _converged(path, vmax, amax, rtol, most: int = 8):
    """The duration at zero spacing: the automatic grid's start (its cusps graded) halved until a halving changes
    the duration by less than ``rtol / 4``, extrapolated to first order from the last two; and that last change."""
    from armtraj.timing.grid import GRID_START, halved, knot_grid
    from armtraj.timing.knots import path_knots
    from armtraj.timing.path_geometry import check_path
    from armtraj.timing.solve import _graded, _timed_without_dips

    p, s0, sf, n = check_path(path)
    knots = path_knots(p, s0, sf)
    knots = np.zeros(0) if knots is None else knots
    vmax, amax = np.broadcast_to(vmax, (n,)) * 1.0, np.broadcast_to(amax, (n,)) * 1.0
    timed, grid, _ = _timed_without_dips(p, knot_grid(s0, sf, knots, GRID_START), vmax, amax, 0.0, 0.0, knots, None)
    graded = _graded(timed)
    grid = grid if graded is None else graded
    prev = None
    for _ in range(most):
        timed, grid, _ = _timed_without_dips(p, grid, vmax, amax, 0.0, 0.0, knots, None)
        if prev is not None and abs(prev - timed.tf) <= rtol / 4 * timed.tf:
            break
        prev, grid = timed.tf, halved(grid)
    return 2 * timed.tf - prev, abs(prev / timed.tf - 1)


def grid_claim(blends: int = GRID_BLENDS, splines: int = GRID_SPLINES) -> str:
    """The automatic grid's duration against a converged one (:func:`_converged`) on seeded blended paths and
    splines (:func:`_grid_problems`): per kind the worst relative distance, the largest ``info["grid_error"]``,
    the median grid size and solve time; the problems where the distance exceeds ``grid_rtol``."""
    import statistics
    import time

    import armtraj

    rows = {}
    for label, path, vmax, amax in _grid_problems(blends, splines):
        t = time.process_time()
        timed = armtraj.time_optimal(path, vmax, amax)
        cpu = time.process_time() - t
        best, last = _converged(path, vmax, amax, timed.info["grid_rtol"])
        rows.setdefault(label.split()[0], []).append((label, timed.tf / best - 1, timed.info["grid_error"],
                                                      timed.info["n_grid"], cpu, last))
    lines = ["| paths | count | worst tf / converged - 1 | largest grid_error | median n_grid | median CPU s |",
             "|---|---|---|---|---|---|"]
    over = []
    for kind, rs in rows.items():
        worst = max(rs, key=lambda r: abs(r[1]))
        lines.append(f"| {kind} | {len(rs)} | {worst[1]:+.2e} ({worst[0]}) | {max(r[2] for r in rs):.2e} | "
                     f"{statistics.median(r[3] for r in rs):.0f} | {statistics.median(r[4] for r in rs):.3f} |")
        over += [r for r in rs if abs(r[1]) > 1e-3]
    lines.append(f"\nabove grid_rtol (1e-3): {len(over)}" + "".join(f"\n- {r[0]}: {r[1]:+.2e}" for r in over))
    return "\n".join(lines)


if __name__ == "__main__":
    if "--grid" in sys.argv[1:]:
        print(grid_claim())
    elif "--ratios" in sys.argv[1:]:
        print(ratios())
    elif "--split" in sys.argv[1:]:
        print(split()[0])
    elif "--dynamic" in sys.argv[1:]:
        print(render_dynamic(run_dynamic()))
    else:
        print(section()[0])
