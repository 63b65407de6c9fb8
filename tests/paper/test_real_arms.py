"""The chapter "Real arms" (book/real_arms.ipynb): the Panda from its URDF, what its tables, figures and prose state.

Checked on samples other than the chapter's (seeded random times): every motion starts and ends at
rest at the two tool poses, the tool-line motions keep the tool on the line, every motion keeps the
limits it was planned under (joint velocity and acceleration; torque and tool speed too for the
timings under every limit), the joint positions stay in their range; the torques equal pinocchio's
``rnea`` on the same URDF and :func:`armtraj.timing.torques`, the tool speed the central difference
of the tool positions; the time-optimal durations toppra's on the same paths; the cubics sit
exactly at their limits; the durations scale with the limits as a time stretch does; the orderings
the conclusions state hold; the jerk-limited motions keep Franka's jerk limits; and seeded random
tool lines timed under every limit keep them. Figures draw exactly the data given, with labelled axes.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.paper import real_arms as ra
from armtraj.paper.plots import real_arms as pr
from armtraj.timing import tool_speeds, torques

RTOL = 1e-9  # limits between samples: the solver's guarantee, with round-off room
N_CHECK = 801  # seeded random times per motion (plus both ends), not the chapter's samples


@pytest.fixture(scope="module")
def robot():
    return ra.panda()


@pytest.fixture(scope="module")
def results(robot):
    return {p.name: ra.compare(p, robot) for p in ra.PROBLEMS}


def check_times(motion, seed=0, n=N_CHECK):
    rng = np.random.default_rng(seed)
    return np.sort(np.concatenate([[motion.t0, motion.tf], rng.uniform(motion.t0, motion.tf, n)]))


def every_motion(results):
    for name, res in results.items():
        for method, m in ra.motions(res).items():
            yield name, method, m


@pytest.fixture(scope="module")
def checked(results, robot):
    """``{(problem, method): Measured}`` at seeded random times (not the chapter's samples)."""
    out = {}
    for k, (name, method, m) in enumerate(every_motion(results)):
        out[name, method] = ra.measure(method, m.motion, robot, t=check_times(m.motion, seed=k), imposed=m.imposed)
    return out


def test_the_arm_is_the_urdf_panda_with_frankas_limits(robot):
    franka = armtraj.models.panda().limits
    urdf = armtraj.from_urdf(ra.URDF, tip=ra.TIP).limits
    assert robot.n == 7 and robot.inertials is not None
    for field in ("q_min", "q_max", "vmax", "effort"):  # from the URDF, as Franka publishes them
        np.testing.assert_array_equal(getattr(robot.limits, field), getattr(urdf, field))
        np.testing.assert_allclose(getattr(robot.limits, field), getattr(franka, field), rtol=1e-12)
    assert urdf.amax is None and urdf.jmax is None  # URDF has no field for them: Franka's are added
    np.testing.assert_array_equal(robot.limits.amax, franka.amax)
    np.testing.assert_array_equal(robot.limits.jmax, franka.jmax)


def test_every_motion_goes_from_rest_to_rest_between_the_two_tool_poses(results, checked, robot):
    problems = {p.name: p for p in ra.PROBLEMS}
    for (name, method), m in checked.items():
        p = problems[name]
        T = robot.pose(m.q[[0, -1]])
        for Tk, point in zip(T, (p.start, p.goal)):
            np.testing.assert_allclose(Tk, ra.tool_pose(point), rtol=0, atol=1e-9, err_msg=f"{name}, {method}")
        q_ends = results[name]["path"].evaluate(np.array([0.0, 1.0]))[0]
        np.testing.assert_allclose(m.q[[0, -1]], q_ends, rtol=0, atol=1e-9 * np.abs(q_ends).max())
        assert np.max(np.abs(m.qd[[0, -1]])) <= 1e-9 * np.max(robot.limits.vmax), (name, method)


def test_the_tool_line_motions_keep_the_tool_on_the_line(checked):
    for (name, method), m in checked.items():
        off = np.max(m.distance_from_line())
        if method.startswith("task"):
            assert off <= 1e-9 * ra.PROBLEMS[0].length * 10, (name, method, off)
        else:  # joint space: the tool leaves the line (the paper's point)
            assert off > 0.01, (name, method, off)


def test_every_motion_keeps_the_limits_it_was_planned_under(checked, robot):
    lo, hi = robot.limits.q_min, robot.limits.q_max
    for (name, method), m in checked.items():
        peaks = m.peaks()
        for kind in m.imposed:
            assert peaks[kind] <= 1.0 + RTOL, (name, method, kind, peaks[kind])
        assert np.all(m.q >= lo) and np.all(m.q <= hi), (name, method)
        if method in ra.ALL_LIMITS:
            assert m.imposed == ra.LIMIT_KINDS


def test_every_motion_is_continuous_in_position_and_velocity_at_its_breakpoints(results, robot):
    """Either side of a breakpoint (where the acceleration may jump) ``q`` and ``qd`` differ only by what
    the limits allow."""
    eps = 1e-9
    vmax, amax = robot.limits.vmax, robot.limits.amax
    for name, method, m in every_motion(results):
        motion = m.motion
        bp = np.asarray(motion.breakpoints, dtype=float)
        bp = bp[(bp > motion.t0 + eps) & (bp < motion.tf - eps)]
        bp = bp[np.linspace(0, bp.size - 1, min(bp.size, 150)).astype(int)] if bp.size else bp
        if bp.size == 0:
            continue
        (q_lo, qd_lo, _), (q_hi, qd_hi, _) = motion.evaluate(bp - eps), motion.evaluate(bp + eps)
        assert np.all(np.abs(q_hi - q_lo) <= 2 * eps * vmax * (1 + 1e-6)), (name, method)
        assert np.all(np.abs(qd_hi - qd_lo) <= 2 * eps * amax * (1 + 1e-3) + 1e-12 * vmax), (name, method)


def test_the_jerk_limited_motions_keep_frankas_jerk_limits_and_a_continuous_acceleration(results, robot):
    jmax, amax = robot.limits.jmax, robot.limits.amax
    for name, res in results.items():
        for method, unlimited in zip(ra.JERK_LIMITED, ("joint_optimal", "task_optimal")):
            motion = res[method].motion
            t = check_times(motion, seed=7, n=400)
            assert np.all(np.abs(motion.jerk(t)) <= jmax * (1 + RTOL)), (name, method)
            eps = 1e-9
            inner = t[(t > motion.t0 + eps) & (t < motion.tf - eps)]
            jump = np.abs(motion.evaluate(inner + eps)[2] - motion.evaluate(inner - eps)[2])
            assert np.all(jump <= 2 * eps * jmax * (1 + 1e-3) + 1e-9 * amax), (name, method)
            assert np.max(np.abs(motion.evaluate(np.array([motion.t0, motion.tf]))[2])) <= 1e-9 * amax.max()
            assert res[method].duration >= res[unlimited].duration * (1 - 1e-3), (name, method)


def test_the_limited_timings_keep_every_limit_at_the_solvers_own_grid_times_too(results, robot):
    for name, res in results.items():
        for method in ra.ALL_LIMITS:
            timed = res[method].motion
            t = np.asarray(timed.times)
            tau, v = torques(timed, t), tool_speeds(timed, t)
            assert np.all(np.abs(tau) <= robot.limits.effort * (1 + RTOL)), (name, method)
            assert np.all(v[:, 0] <= ra.TOOL_SPEED * (1 + RTOL)), (name, method)
            assert v[:, 0].max() >= ra.TOOL_SPEED * (1 - 1e-6), (name, method)  # the tool-speed limit binds


def test_the_torques_equal_pinocchios_rnea_on_the_same_urdf(checked, robot):
    pin = pytest.importorskip("pinocchio", reason="pinocchio (pip pin) is in requirements.txt", exc_type=ImportError)
    model = pin.buildModelFromUrdf(str(ra.URDF))
    ids = [model.getJointId(name) for name in robot.joint_names]  # the fingers off our chain: at neutral, still
    data = model.createData()
    qi, vi = [model.joints[j].idx_q for j in ids], [model.joints[j].idx_v for j in ids]
    for (name, method), m in checked.items():
        for k in np.linspace(0, m.t.size - 1, 15).astype(int):
            q, v, a = pin.neutral(model), np.zeros(model.nv), np.zeros(model.nv)
            q[qi], v[vi], a[vi] = m.q[k], m.qd[k], m.qdd[k]
            ref = pin.rnea(model, data, q, v, a)[vi]
            assert np.max(np.abs(m.tau[k] - ref)) <= 1e-10 * np.max(np.abs(ref)), (name, method, k)


def test_the_torques_and_tool_speeds_equal_the_timing_modules_readings(checked):
    for (name, method), m in checked.items():
        if method in ra.ALL_LIMITS:
            t = m.t + m.motion.t0
            tau = torques(m.motion, t)
            np.testing.assert_allclose(m.tau, tau, rtol=0, atol=1e-10 * np.abs(tau).max())
            np.testing.assert_allclose(m.tool_speed, tool_speeds(m.motion, t)[:, 0], rtol=0, atol=1e-12)


def test_the_joint_rate_per_tool_speed_is_the_paths_own(results):
    """Along the tool line ``qd / |v| = q'(s) / |x'(s)|``: the timing cancels, so every timing gives the same."""
    for name, res in results.items():
        rates = [res[m].joint_rate_per_tool_speed() for m in ("task_optimal", "task_cubic", "task_limited")]
        s = np.linspace(0.0, 1.0, 2001)[1:-1]
        dq = res["path"].evaluate(s)[1]
        of_path = np.max(np.abs(dq)) / ra.PROBLEMS[[p.name for p in ra.PROBLEMS].index(name)].length
        np.testing.assert_allclose(rates, of_path, rtol=2e-2)


def test_the_tool_speed_is_the_rate_of_the_tool_position(results, robot):
    h = 1e-6
    for name, res in results.items():
        for method in ("joint_cubic", "task_cubic", "task_limited"):
            motion = res[method].motion
            t = np.linspace(motion.t0 + 0.05 * motion.duration, motion.tf - 0.05 * motion.duration, 25)
            m = ra.measure(method, motion, robot, t=t)
            p_plus, p_minus = (robot.pose(motion.evaluate(t + d)[0])[:, :3, 3] for d in (h, -h))
            fd = np.linalg.norm(p_plus - p_minus, axis=1) / (2 * h)
            np.testing.assert_allclose(m.tool_speed, fd, rtol=1e-5, atol=1e-8)


def test_the_time_optimal_durations_equal_toppras_on_the_same_paths(results, robot):
    """toppra 0.6.10 (its torque constraint; the tool speed in its own form, timing.peers) at 1000 grid points."""
    pytest.importorskip("toppra", reason="toppra is in requirements.txt", exc_type=ImportError)
    for name, res in results.items():
        diff = ra.toppra_differences(res, robot)
        assert set(diff) == {"joint_optimal", "task_optimal", *ra.ALL_LIMITS}
        assert all(abs(d) <= 5e-3 for d in diff.values()), (name, diff)


def test_the_cubics_sit_exactly_at_their_limits(results, checked):
    for name, res in results.items():
        report = armtraj.check_limits(res["joint_cubic"].motion, limits=ra.panda().limits)
        assert report.exact and report.ok and report.time_scale() == pytest.approx(1.0, rel=1e-12), name
        m = checked[name, "task_cubic"]  # the peaks found on the chapter's samples and refined
        top = max(m.peaks()["velocity"], m.peaks()["acceleration"])
        assert 1.0 - 1e-4 <= top <= 1.0 + RTOL, (name, top)


def test_the_joint_lspb_is_the_time_optimal_motion_along_the_joint_line(results):
    for name, res in results.items():
        lspb, opt = res["joint_lspb"], res["joint_optimal"]
        grid = opt.motion.info["grid_error"]
        assert lspb.duration == pytest.approx(opt.duration, rel=max(3 * grid, 1e-6)), name
        assert lspb.duration <= opt.duration * (1 + 1e-9), name  # the exact optimum is never beaten


def test_the_durations_stretch_with_the_limits(results, robot):
    """Velocity limits / k and acceleration limits / k^2 (no torque or tool limit): the same motions, k times longer."""
    k = 2.0
    slow = robot.with_limits(vmax=robot.limits.vmax / k, amax=robot.limits.amax / k**2)
    res = results[ra.PROBLEMS[1].name]
    for method in ("joint_cubic", "joint_lspb", "joint_optimal", "task_optimal"):
        d = ra.plan(method, res["path"], slow).duration
        rel = 3e-3 if method.endswith("optimal") else 1e-12  # the automatic grid's stated accuracy
        assert d == pytest.approx(k * res[method].duration, rel=rel), method


def test_what_the_conclusions_state(results):
    by_name = {p.name: results[p.name] for p in ra.PROBLEMS}
    for name, res in by_name.items():
        m = ra.motions(res)
        d = {k: v.duration for k, v in m.items()}
        assert d["joint_optimal"] < d["task_optimal"], name  # at the joint limits alone: joint space faster
        assert d["joint_cubic"] < d["task_cubic"], name
        assert d["task_limited"] < d["joint_limited"], name  # at 0.25 m/s: the straight tool line faster
        assert m["task_limited"].tool_path_length < m["joint_limited"].tool_path_length, name
        for method in ("joint_cubic", "joint_lspb", "joint_optimal", "task_cubic", "task_optimal", *ra.JERK_LIMITED):
            assert np.max(m[method].tool_speed) > ra.TOOL_SPEED, (name, method)  # all too fast beside people
        assert d["joint_jerk"] < d["task_jerk"], name
        assert all(r.peaks()["torque"] < 1.0 for r in m.values()), name  # the torques never bind
        held = max(np.max(np.abs(r.tau_gravity) / r.limits.effort) for r in m.values())
        assert held > 0.5 * max(r.peaks()["torque"] for r in m.values()), name  # dominated by gravity
        for method in ra.ALL_LIMITS:
            shares = ra.solver_binding(m[method].motion)
            assert shares["tool"] > 0.8 and shares["torque"] == 0.0, (name, method, shares)
    front, reach = (by_name[p.name] for p in ra.PROBLEMS)
    assert np.min(reach["task_optimal"].smallest_sv) < 0.5 * np.min(front["task_optimal"].smallest_sv)
    rate = reach["task_limited"].joint_rate_per_tool_speed()  # rad/s per m/s: a joint outruns 0.25 m/s
    assert rate > front["task_limited"].joint_rate_per_tool_speed()
    assert rate * ra.TOOL_SPEED > np.min(ra.panda().limits.vmax)
    timed = reach["task_limited"].motion
    assert ra.solver_binding(timed)["velocity"] > 0  # near the reach, joint speed takes over
    s_velocity = np.asarray(timed.grid)[:-1][np.asarray(timed.info["binding"]) == "velocity"]
    assert s_velocity.min() > 0.5, s_velocity  # near the end of the line
    assert ra.solver_binding(front["task_limited"].motion)["velocity"] == 0


def test_the_sampled_binding_shares_agree_with_the_solvers(results):
    for name, res in results.items():
        for method in ra.ALL_LIMITS:
            ours, solver = res[method].time_shares(), ra.solver_binding(res[method].motion)
            assert ours["tool speed"] == pytest.approx(solver["tool"], abs=0.03), (name, method)


@pytest.mark.parametrize("seed", range(3))
def test_seeded_random_tool_lines_timed_under_every_limit_keep_them(robot, seed):
    rng = np.random.default_rng(seed)
    start = np.array([0.45, -0.25, 0.3]) + rng.uniform(-0.05, 0.05, 3)
    goal = start + np.array([rng.uniform(-0.1, 0.1), rng.uniform(0.25, 0.45), rng.uniform(-0.05, 0.15)])
    problem = ra.Problem(f"seed {seed}", tuple(start), tuple(goal))
    path = ra.task_path(robot, problem)
    timed = ra.plan("task_limited", path, robot)
    m = ra.measure("task_limited", timed, robot, t=check_times(timed, seed=100 + seed, n=400), imposed=ra.LIMIT_KINDS)
    assert max(m.peaks().values()) <= 1.0 + RTOL, m.peaks()
    assert m.peaks()["tool speed"] >= 1.0 - 1e-3  # binding, not merely kept
    np.testing.assert_allclose(robot.pose(m.q[-1]), ra.tool_pose(goal), rtol=0, atol=1e-9)
    assert np.max(m.distance_from_line()) <= 1e-8
    assert timed.duration >= problem.length / ra.TOOL_SPEED  # no faster than the tool limit allows


def test_plan_refuses_an_unknown_method(results):
    with pytest.raises(ValueError, match="method must be one of"):
        ra.plan("quintic", results[ra.PROBLEMS[0].name]["path"], ra.panda())


def test_the_tables_print_no_rounding_level_number(results):
    for res in results.values():
        for text in (ra.format_table(res), ra.format_binding(res), ra.format_solver_binding(res)):
            assert "e-1" not in text and "e-0" not in text.replace("< 1e-3", "")
            assert max(len(line) for line in text.splitlines()) <= 90
    assert "< 1e-3" in ra.format_table(results[ra.PROBLEMS[0].name])  # the tool lines: on the line to a bound


# --- figures -------------------------------------------------------------------------------------------


def test_durations_figure_draws_one_bar_per_motion_with_its_value():
    fig = pr.plot_durations({"a": {"x": 1.0, "y": 2.0}, "b": {"x": 3.0}})
    ax = fig.axes[0]
    widths = [p.get_width() for p in ax.patches]
    assert widths == [1.0, 2.0, 3.0]
    assert ax.get_xlabel() == "duration (s)"
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "", "b"]
    with pytest.raises(ValueError, match="at least one"):
        pr.plot_durations({})


def test_torques_figure_puts_each_joint_beside_its_limit():
    t = np.linspace(0.0, 1.0, 11)
    tau = np.outer(t, [1.0, 2.0, 3.0])
    fig = pr.plot_torques({"m": (t, tau)}, [10.0, 20.0, 30.0])
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert len(axes) == 3
    for j, ax in enumerate(axes):
        lines = ax.get_lines()
        np.testing.assert_array_equal(lines[0].get_ydata(), tau[:, j])
        assert sorted(ln.get_ydata()[0] for ln in lines[1:]) == [-10.0 * (j + 1), 10.0 * (j + 1)]
        assert ax.get_ylabel() == f"$q_{j + 1}$ torque\n(N m)"
    assert axes[-1].get_xlabel() == "t (s)"
    with pytest.raises(ValueError, match="at least one"):
        pr.plot_torques({}, [1.0])


def test_tool_speed_figure_shows_the_speed_and_the_limit():
    t = np.linspace(0.0, 1.0, 11)
    fig = pr.plot_tool_speed([("p", {"m": (t, 0.3 * t)})], 0.25)
    ax = fig.axes[0]
    lines = ax.get_lines()
    np.testing.assert_array_equal(lines[0].get_ydata(), 0.3 * t)
    assert lines[1].get_ydata()[0] == 0.25 and lines[1].get_label() == "0.25 m/s limit"
    assert ax.get_ylabel() == "tool speed (m/s)" and ax.get_xlabel() == "t (s)" and ax.get_title() == "p"


def test_limit_ratio_figure_draws_every_kind_against_the_fraction_of_the_duration():
    t = np.linspace(0.0, 2.0, 5)
    ratios = np.vstack([t / 2, 1 - t / 2])
    fig = pr.plot_limit_ratios({"m": (t, ratios)}, ("velocity", "acceleration"))
    ax = fig.axes[0]
    lines = ax.get_lines()
    assert [ln.get_label() for ln in lines] == ["velocity", "acceleration", "limit"]
    np.testing.assert_array_equal(lines[0].get_xdata(), t / 2)
    np.testing.assert_array_equal(lines[1].get_ydata(), ratios[1])
    assert ax.get_xlabel() == "fraction of the duration, t / T" and ax.get_ylabel() == "ratio to\nlimit"
    with pytest.raises(ValueError, match=r"must have shape \(2, 5\)"):
        pr.plot_limit_ratios({"m": (t, ratios[:1])}, ("velocity", "acceleration"))
