"""Torque and tool-speed limits in ``time_optimal`` (issue 20, item 4): against toppra, the dynamics, and the limits.

References from elsewhere: toppra 0.6.10's ``JointTorqueConstraint`` (with the robot's own inverse
dynamics, so that both solve the same problem) and a tool-speed constraint in toppra's own form (a
bound on the squared path speed at each grid point, :func:`armtraj.timing.peers.tool_speed_constraint`);
the robot's ``inverse_dynamics`` and ``geometric_jacobian`` for the rows' coefficients; and the limits
themselves on 20001 samples in time, between grid points too.
"""

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj.timing import time_optimal, tool_speeds, toppra_reference, torques
from armtraj._dynamics_codegen import _CHUNK
from armtraj.timing.dynamic import check_dynamic
from draws import ARMS, binding_effort, chord_spline  # tests/fuzz/draws.py, on pytest's pythonpath (pyproject.toml)

URDF = Path(__file__).parent.parent / "data" / "urdf"

#: Relative excess over a limit allowed anywhere on the motion, between grid points too (issue 18: 1e-9).
BETWEEN_RTOL = 1e-9
#: Issue 20: torque- and tool-speed-limited durations within 0.5 % of toppra's on the same paths and grids.
TOPPRA_RTOL = 5e-3
#: The joint acceleration limit of these tests (rad/s^2): high, so that the torques bind.
AMAX = 30.0
#: A nominal posture per arm, away from the singularities; the waypoints scatter around it (tests/fuzz/draws.py's ARMS).
HOME = {name: list(home) for name, (_, _, home) in ARMS.items()}


@pytest.fixture(scope="module")
def arms():
    return {name: armtraj.from_urdf(URDF / file, tip=tip) for name, (file, tip, _) in ARMS.items()}


def random_path(rng, home, m=4, spread=0.6):
    """A clamped cubic spline through ``m`` random waypoints near ``home``, end slopes the end chords."""
    return chord_spline(np.asarray(home) + rng.uniform(-spread, spread, (m, len(home))))


def dense(timed, n=20001):
    return np.linspace(0.0, timed.tf, n)


def assert_motion(timed, path, robot, effort=None, tool=None):
    """End states, continuity and every limit on 20001 samples in time (relative ``BETWEEN_RTOL``)."""
    t = dense(timed)
    q, qd, qdd = timed.evaluate(t)
    scale = np.abs(path.evaluate(np.array([path.t0, path.tf]))[0]).max()
    assert np.abs(q[0] - path(path.t0)).max() <= 1e-12 * scale and np.abs(q[-1] - path(path.tf)).max() <= 1e-12 * scale
    assert np.abs(qd[0]).max() == 0.0 and np.abs(qd[-1]).max() <= 1e-9 * np.abs(qd).max()  # rest to rest
    # the joint rates are continuous (s' is; s'' may jump at grid times): no step larger than the largest
    # change that the acceleration limit allows over one sample spacing
    assert np.abs(np.diff(qd, axis=0)).max() <= AMAX * (t[1] - t[0]) * (1 + 1e-6)
    assert np.all(np.abs(qd) <= timed.vmax * (1 + BETWEEN_RTOL))
    assert np.all(np.abs(qdd) <= timed.amax * (1 + BETWEEN_RTOL))
    if effort is not None:
        tau = robot.inverse_dynamics(q, qd, qdd)
        assert np.all(np.abs(tau) <= effort * (1 + BETWEEN_RTOL))
        np.testing.assert_allclose(torques(timed, t), tau, rtol=0, atol=1e-12 * np.abs(tau).max())
    if tool is not None:
        v = tool_speeds(timed, t)
        for k, lim in enumerate(tool):
            if lim is not None:
                assert v[:, k].max() <= lim * (1 + BETWEEN_RTOL)


# --- the rows' coefficients are the dynamics' -------------------------------------------------------------


@pytest.mark.parametrize("name, K", [("ur5", 50), ("panda", 50), ("ur5", _CHUNK + 7), ("panda", 2 * _CHUNK)])
def test_torque_rows_and_tool_rates_equal_the_robots_dynamics_and_jacobian(arms, name, K):
    # tau(s) = a u + b x + c with a = M q', b = M q'' + C(q, q') q', c = g(q) equals inverse_dynamics at
    # qd = q' sqrt(x), qdd = q' u + q'' x, for random (q, q', q'', u, x); |J_v q'| sqrt(x) is the tool speed
    # (in one chunk of the generated code's samples, and across chunks)
    robot = arms[name]
    rng = np.random.default_rng(3)
    n = robot.n
    q, dq, ddq = rng.uniform(-2, 2, (K, n)), rng.uniform(-1, 1, (K, n)), rng.uniform(-3, 3, (K, n))
    u, x = rng.uniform(-2, 2, K), rng.uniform(0, 4, K)
    dyn = check_dynamic(robot, robot.limits.effort, (0.5, 1.0), n)
    feat = dyn.features(q, dq, ddq)
    a, b, c = dyn.torque_coefficients(feat)
    tau = robot.inverse_dynamics(q, dq * np.sqrt(x)[:, None], dq * u[:, None] + ddq * x[:, None])
    np.testing.assert_allclose(a * u[:, None] + b * x[:, None] + c, tau, rtol=0, atol=1e-10 * np.abs(tau).max())
    J = robot.geometric_jacobian(q)
    v = np.linalg.norm(np.einsum("kij,kj->ki", J[:, :3], dq), axis=1)
    w = np.linalg.norm(np.einsum("kij,kj->ki", J[:, 3:], dq), axis=1)
    np.testing.assert_allclose(dyn.tool_rates(feat), np.stack([v, w], axis=1), rtol=1e-12)
    ratios = dyn.ratios(feat, x, u)
    np.testing.assert_allclose(ratios[:, :n], tau / robot.limits.effort, rtol=0, atol=1e-10 * np.abs(tau).max())
    np.testing.assert_allclose(ratios[:, n:], np.stack([v / 0.5, w / 1.0], axis=1) * np.sqrt(x)[:, None], rtol=1e-12)


def test_torque_rows_hold_exactly_the_torque_bounds_with_their_margins(monkeypatch):
    # torque_rows, a block of intervals at a time, imposes at each point, joint and copy of the margin of u
    #   (At +- cAt) u + (b + cB) x + c <= e - cC   and   (At +- cAt) u + (b - cB) x + c >= -(e - cC)
    # and nothing else: a point (u, x >= 0) meets the rows (-alpha_lo - beta x <= u <= alpha - beta x, the
    # bound on x alone) exactly where it meets those inequalities; read at seeded random points away from the
    # boundary (a relative 1e-9 of the limits), with joints whose At +- cAt is zero among them
    from armtraj.timing import rows as R
    from armtraj.timing.dynamic import torque_rows

    rng = np.random.default_rng(11)
    m, P_, n = 203, 5, 3
    At, b = rng.normal(size=(m, P_, n)), rng.normal(size=(m, P_, n))
    cAt, cB, cC = (rng.uniform(0, 0.05, (m, P_, n)) for _ in range(3))
    cAt[rng.random((m, P_, n)) < 0.1] = 0.0
    still = rng.random((m, P_, n)) < 0.1
    At[still] = 0.0  # the two copies of these have a = 0: rows on x alone
    cAt[still] = 0.0
    e = np.broadcast_to(rng.uniform(1.0, 2.0, n), (m, 1, n))
    c = rng.uniform(-0.95, 0.95, (m, P_, n)) * (e - cC)  # the gravity load, up to near the limit
    acc = (np.full((m, 4), np.inf), np.zeros((m, 4)), np.full(m, np.inf))  # acceleration rows that never bind
    monkeypatch.setattr(R, "BLOCK", 60)  # several blocks
    alpha, alpha_lo, beta, xcap = torque_rows(m, acc, ((At, b, c, cAt), cB, cC, e, None), None)
    assert alpha.shape == (m, 4 + 4 * P_ * n)
    K = 400
    u = rng.uniform(-3, 3, (m, K))
    x = rng.uniform(0, 3, (m, K)) * rng.choice([1e-3, 1.0], (m, K))
    u[:, :20] = 0.0  # at u = 0 too
    lim = (e - cC)[..., None]  # (m, P_, n, 1)
    want = np.ones((m, K), dtype=bool)
    slack = np.full((m, K), np.inf)
    for sign in (1.0, -1.0):
        y = (At + sign * cAt)[..., None] * u[:, None, None] + c[..., None]  # (m, P_, n, K)
        up = lim - (y + (b + cB)[..., None] * x[:, None, None])
        dn = (y + (b - cB)[..., None] * x[:, None, None]) + lim
        want &= ((up >= 0) & (dn >= 0)).all(axis=(1, 2))
        slack = np.minimum(slack, np.minimum(np.abs(up), np.abs(dn)).min(axis=(1, 2)))
    with np.errstate(invalid="ignore"):
        got = ((u[:, None] <= alpha[..., None] - beta[..., None] * x[:, None])
               & (u[:, None] >= -alpha_lo[..., None] - beta[..., None] * x[:, None])).all(axis=1) & (x <= xcap[:, None])
    clear = slack > 1e-9 * e.max()
    assert clear.mean() > 0.99
    assert want[clear].mean() > 0.05 and (~want[clear]).mean() > 0.05  # both kinds of point are read
    np.testing.assert_array_equal(got[clear], want[clear])


# --- against toppra on seeded random paths ----------------------------------------------------------------


@pytest.mark.parametrize("name, seed, n_grid", [("ur5", 0, 200), ("ur5", 1, 1000), ("panda", 2, 200),
                                                ("panda", 3, 1000)])
def test_torque_limited_durations_match_toppra_and_the_torques_hold_between_grid_points(arms, name, seed, n_grid):
    robot = arms[name]
    path = random_path(np.random.default_rng(seed), HOME[name])
    effort = binding_effort(robot, path)
    timed = time_optimal(path, robot.limits.vmax, AMAX, n_grid=n_grid, robot=robot, effort=effort)
    ref = toppra_reference(path, robot.limits.vmax, AMAX, n_grid=n_grid, robot=robot, effort=effort)
    assert timed.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)
    # the torque limit binds somewhere (the case tests it), and the motion is slower than without it
    assert "torque" in set(timed.info["binding"].tolist())
    free = time_optimal(path, robot.limits.vmax, AMAX, n_grid=n_grid)
    assert timed.tf > free.tf
    assert_motion(timed, path, robot, effort=effort)


@pytest.mark.parametrize("name, seed, tool", [("ur5", 4, (0.4, None)), ("ur5", 5, (0.5, 1.0)),
                                              ("panda", 6, (0.25, None)), ("panda", 7, (None, 0.8))])
def test_tool_speed_limited_durations_match_toppra_and_hold_between_grid_points(arms, name, seed, tool):
    robot = arms[name]
    path = random_path(np.random.default_rng(seed), HOME[name])
    timed = time_optimal(path, robot.limits.vmax, AMAX, n_grid=400, robot=robot, tool_speed=tool)
    ref = toppra_reference(path, robot.limits.vmax, AMAX, n_grid=400, robot=robot, tool_speed=tool)
    assert timed.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)
    assert "tool" in set(timed.info["binding"].tolist())
    assert_motion(timed, path, robot, tool=tool)
    # the tool limit binds: somewhere on the motion the tool's speed comes within 1e-3 of it
    v = tool_speeds(timed, dense(timed))
    assert max(v[:, k].max() / lim for k, lim in enumerate(tool) if lim is not None) >= 1 - 1e-3


@pytest.mark.parametrize("name, seed", [("ur5", 8), ("panda", 9)])
def test_torque_and_tool_speed_together_on_the_automatic_grid(arms, name, seed):
    robot = arms[name]
    path = random_path(np.random.default_rng(seed), HOME[name])
    effort = binding_effort(robot, path, 0.4)
    tool = (0.6, None)
    timed = time_optimal(path, robot.limits.vmax, AMAX, robot=robot, effort=effort, tool_speed=tool)
    assert timed.info["grid"] == "auto"
    assert_motion(timed, path, robot, effort=effort, tool=tool)
    # toppra on a fine grid (its discretisation error falls as the grid does): within 0.5 %
    ref = toppra_reference(path, robot.limits.vmax, AMAX, n_grid=2000, robot=robot, effort=effort, tool_speed=tool)
    assert timed.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)


@pytest.mark.parametrize("sd0, sdf", [(0.3, 0.0), (0.0, 0.3), (0.3, 0.35)])
def test_moving_start_and_end_speeds_match_toppra_and_hold_the_limits(arms, sd0, sdf):
    robot = arms["ur5"]
    path = random_path(np.random.default_rng(20), HOME["ur5"])
    effort, tool = binding_effort(robot, path), (1.0, None)
    kw = dict(n_grid=300, sd0=sd0, sdf=sdf, robot=robot, effort=effort, tool_speed=tool)
    timed = time_optimal(path, robot.limits.vmax, AMAX, **kw)
    assert timed.tf == pytest.approx(toppra_reference(path, robot.limits.vmax, AMAX, **kw).tf, rel=TOPPRA_RTOL)
    assert timed.s(0.0)[1] == pytest.approx(sd0, rel=1e-12) and timed.s(timed.tf)[1] == pytest.approx(sdf, abs=1e-12)
    t = dense(timed)
    assert np.abs(torques(timed, t) / effort).max() <= 1 + BETWEEN_RTOL
    assert tool_speeds(timed, t)[:, 0].max() <= tool[0] * (1 + BETWEEN_RTOL)


def test_an_end_speed_beyond_the_tool_speed_limit_is_refused(arms):
    robot = arms["ur5"]
    path = random_path(np.random.default_rng(20), HOME["ur5"])
    _, dq, _ = path.evaluate(np.array([path.tf]))
    v_end = np.linalg.norm(robot.geometric_jacobian(path(path.tf))[:3] @ dq[0])  # tool speed per unit s' at the end
    time_optimal(path, robot.limits.vmax, AMAX, n_grid=50, sdf=0.2)  # the joint limits allow that end speed ...
    with pytest.raises(ValueError, match="sdf = .* exceeds the largest path speed"):  # ... the tool's does not
        time_optimal(path, robot.limits.vmax, AMAX, n_grid=50, sdf=0.2, robot=robot, tool_speed=(0.1 * v_end, None))


# --- a path ending at rest with the gravity load near the effort (issue 20, helper E's F6) ------------------


def clamped_path(robot, seed):
    """A clamped cubic spline (``q' = 0`` at both ends) through 4 seeded random waypoints in the middle 60 % of the
    robot's joint ranges, the waypoints' parameters spaced by chord length on ``[0, 1]``."""
    rng = np.random.default_rng(seed)
    lim = robot.limits
    lo, hi = np.maximum(lim.q_min, -np.pi), np.minimum(lim.q_max, np.pi)
    pts = rng.uniform(lo + 0.2 * (hi - lo), hi - 0.2 * (hi - lo), (4, robot.n))
    s = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    return armtraj.spline_through(s / s[-1], pts)


@pytest.mark.parametrize("name, seed, factor, n_grid", [("panda", 2, 1.3, 200), ("panda", 2, 2.0, 200),
                                                        ("panda", 0, 1.3, 400), ("panda", 4, 1.3, 200),
                                                        ("ur5", 0, 1.3, 200)])
def test_a_path_ending_at_rest_under_a_heavy_gravity_load_is_timed_as_toppra_times_it(arms, name, seed, factor,
                                                                                       n_grid):
    # at the end of a clamped spline q' -> 0, so the torque row's coefficient of s'' (M q') vanishes while the
    # gravity load takes most of a joint's effort (effort = max(half the maker's, factor * the path's largest
    # gravity load)): the margins between grid points must not eat the little room gravity leaves. The
    # bump margin of the s'^2 coefficient was a constant folded at a bound of s'^2 far above the s'^2 near the
    # end: the solve refused these feasible problems ("the path speed must be zero on the whole interval ...")
    # or crawled through the last interval (+68 % on the Panda, seed 2, factor 2; +2 % on the UR5, seed 0)
    pytest.importorskip("toppra")
    robot = arms[name]
    path = clamped_path(robot, seed)
    g = np.abs(robot.gravity(path.evaluate(np.linspace(0.0, 1.0, 2001))[0])).max(axis=0)
    effort = np.maximum(0.5 * robot.limits.effort, factor * g)
    q, dq, _ = path.evaluate(np.array([path.t0, path.tf]))
    rate = np.abs(path.evaluate(np.linspace(0.0, 1.0, 201))[1]).max()
    assert np.abs(dq).max() <= 1e-12 * rate  # the case: the path starts and ends at rest (to rounding) ...
    load = np.abs(robot.gravity(q)) / effort
    assert load.max() >= 0.45  # ... where gravity takes a large share of a joint's effort
    timed = time_optimal(path, robot.limits.vmax, AMAX, n_grid=n_grid, robot=robot, effort=effort)
    ref = toppra_reference(path, robot.limits.vmax, AMAX, n_grid=n_grid, robot=robot, effort=effort)
    assert timed.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)
    assert "torque" in set(timed.info["binding"].tolist())
    assert_motion(timed, path, robot, effort=effort)
    # on the same grid, the path speed is toppra's (up to toppra's excess between its grid points) at the end
    # too: it was 1.5 % of toppra's at the last interior grid point, and 0 on the whole last interval
    # (toppra's x is linear in s between its grid points: constant s'')
    end = timed.grid[-4:-1]
    np.testing.assert_allclose(np.sqrt(timed.x[-4:-1]), np.sqrt(np.interp(end, ref.grid, ref.x)), rtol=2e-2)


def test_a_path_ending_at_rest_under_a_heavy_gravity_load_on_the_automatic_grid(arms):
    # the same Panda case (seed 2, 1.3 times the gravity load) on the automatic grid: it was refused on every
    # grid; now within 0.5 % of toppra on a fine grid (its discretisation error falls as the grid does)
    pytest.importorskip("toppra")
    robot = arms["panda"]
    path = clamped_path(robot, 2)
    effort = binding_effort(robot, path)
    timed = time_optimal(path, robot.limits.vmax, AMAX, robot=robot, effort=effort)
    assert timed.info["grid"] == "auto"
    assert_motion(timed, path, robot, effort=effort)
    ref = toppra_reference(path, robot.limits.vmax, AMAX, n_grid=2000, robot=robot, effort=effort)
    assert timed.tf == pytest.approx(ref.tf, rel=TOPPRA_RTOL)


# --- which limit binds where -------------------------------------------------------------------------------


def test_binding_names_the_limit_that_is_reached_in_each_interval(arms):
    robot = arms["ur5"]
    path = random_path(np.random.default_rng(10), HOME["ur5"])
    effort = binding_effort(robot, path)
    timed = time_optimal(path, robot.limits.vmax, AMAX, n_grid=150, robot=robot, effort=effort,
                         tool_speed=(1.5, None))
    binding = timed.info["binding"]
    assert binding.shape == (timed.grid.size - 1,)
    assert set(binding.tolist()) <= {"velocity", "acceleration", "torque", "tool", "none"}
    # read each interval on 33 points of its own, both ends included, with the interval's own s'' (it jumps at
    # the grid points): qd = q' s', qdd = q' s'' + q'' s'^2; compare the kind named with the ratios found there
    f = np.linspace(0.0, 1.0, 33)
    i = np.repeat(np.arange(timed.grid.size - 1), f.size)
    s = timed.grid[i] + np.tile(f, timed.grid.size - 1) * np.diff(timed.grid)[i]
    q, dq, ddq = path.evaluate(s)
    x = np.maximum(timed.x[i] + 2 * timed.u[i] * (s - timed.grid[i]), 0.0)
    qd, qdd = dq * np.sqrt(x)[:, None], dq * timed.u[i][:, None] + ddq * x[:, None]
    J = robot.geometric_jacobian(q)
    shape = (timed.grid.size - 1, f.size)
    ratio = {"velocity": (np.abs(qd) / timed.vmax).max(axis=1), "acceleration": (np.abs(qdd) / AMAX).max(axis=1),
             "torque": (np.abs(robot.inverse_dynamics(q, qd, qdd)) / effort).max(axis=1),
             "tool": np.linalg.norm(np.einsum("kij,kj->ki", J[:, :3], qd), axis=1) / 1.5}
    ratio = {k: v.reshape(shape).max(axis=1) for k, v in ratio.items()}
    for kind in ("velocity", "acceleration", "torque", "tool"):
        at = binding == kind
        if at.any():  # where a kind is named, it is at its limit there (to the 0.1 % of BINDING_RTOL)
            assert ratio[kind][at].min() >= 1 - 2e-3
            np.testing.assert_allclose(timed.info["peak_ratios"][kind][at], ratio[kind][at], rtol=2e-3)
    assert {"velocity", "acceleration", "torque", "tool"} <= set(binding.tolist())  # each kind binds somewhere
    # active_limits names the joint too, in spans that cover the motion
    spans = timed.active_limits()
    assert spans[0][0] == 0.0 and spans[-1][1] == pytest.approx(timed.tf, rel=1e-12)
    assert all(a[1] == b[0] for a, b in zip(spans[:-1], spans[1:]))
    labels = {label for _, _, label in spans}
    assert "tool speed" in labels and any(lab.startswith("torque q") for lab in labels)


# --- properties ---------------------------------------------------------------------------------------------


def test_stretching_the_path_parameter_gives_the_same_motion_in_time(arms):
    # q2(s) = q(s / k): the same geometry, so the same motion in time, whatever the unit of s
    robot = arms["ur5"]
    rng = np.random.default_rng(11)
    pts = np.asarray(HOME["ur5"]) + rng.uniform(-0.6, 0.6, (4, 6))
    effort = None
    out = []
    for k in (1.0, 7.0):
        s = np.linspace(0.0, k, 4)
        h = s[1] - s[0]
        path = armtraj.spline_through(s, pts, v0=(pts[1] - pts[0]) / h, vf=(pts[-1] - pts[-2]) / h)
        effort = binding_effort(robot, path) if effort is None else effort
        out.append(time_optimal(path, robot.limits.vmax, AMAX, n_grid=300, robot=robot, effort=effort,
                                tool_speed=(0.5, None)))
    a, b = out
    assert b.tf == pytest.approx(a.tf, rel=1e-9)
    t = dense(a, 2001)
    # equal to the tightening's resolution (TIGHTEN_MIN, 1e-7 of a limit), relative to the motion's range
    span = np.ptp(pts, axis=0).max()
    np.testing.assert_allclose(b(t), a(t), rtol=0, atol=1e-7 * span)
    np.testing.assert_allclose(torques(b, t), torques(a, t), rtol=0, atol=1e-6 * np.abs(effort).max())


def test_scaling_every_mass_and_the_torque_limits_alike_gives_the_same_motion(arms):
    # the torques are linear in the inertial parameters (masses, inertias, rotor inertias): scaled by k with
    # the effort, the timing is the same (a change of the unit of mass, or of force)
    from armtraj.dynamics import Inertials

    robot, k = arms["ur5"], 3.7
    I = robot.inertials
    heavy = robot.with_inertials(Inertials(I.mass * k, I.com, I.inertia * k, None if I.Jm is None else I.Jm * k, I.G))
    path = random_path(np.random.default_rng(14), HOME["ur5"])
    effort = binding_effort(robot, path)
    a = time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=robot, effort=effort)
    b = time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=heavy, effort=effort * k)
    assert "torque" in set(a.info["binding"].tolist())
    assert b.tf == pytest.approx(a.tf, rel=1e-12)
    np.testing.assert_allclose(b.x, a.x, rtol=1e-9, atol=1e-12 * a.x.max())
    t = dense(a, 2001)
    np.testing.assert_allclose(torques(b, t), k * torques(a, t), rtol=0, atol=1e-9 * k * np.abs(effort).max())


def test_limits_that_never_bind_change_nothing_and_tighter_ones_cost_time(arms):
    robot = arms["panda"]
    path = random_path(np.random.default_rng(12), HOME["panda"])
    free = time_optimal(path, robot.limits.vmax, AMAX, n_grid=200)
    loose = time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=robot, effort=1e4 * robot.limits.effort,
                         tool_speed=(1e3, 1e4))
    assert loose.tf == pytest.approx(free.tf, rel=1e-12)
    np.testing.assert_allclose(loose.x, free.x, rtol=1e-12)
    unlimited = time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=robot, effort=np.inf)  # inf: no limit
    np.testing.assert_allclose(unlimited.x, free.x, rtol=1e-12)
    effort = binding_effort(robot, path)
    tf = [time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=robot, effort=effort * f).tf
          for f in (1.0, 1.5, 3.0)]
    assert tf[0] > tf[1] > tf[2] >= free.tf * (1 - 1e-12)
    v = [time_optimal(path, robot.limits.vmax, AMAX, n_grid=200, robot=robot, tool_speed=(lim, None)).tf
         for lim in (0.2, 0.4)]
    assert v[0] > v[1]


@settings(max_examples=8, deadline=None)
@given(seed=st.integers(0, 2**31 - 1), fraction=st.floats(0.3, 1.0), v_tool=st.floats(0.2, 2.0),
       name=st.sampled_from(["ur5", "panda"]))
def test_random_torque_and_tool_limits_hold_everywhere_and_a_tighter_one_is_never_faster(arms, seed, fraction, v_tool,
                                                                                          name):
    robot = arms[name]
    path = random_path(np.random.default_rng(seed), HOME[name], spread=0.4)
    effort = binding_effort(robot, path, fraction)
    kw = dict(n_grid=120, robot=robot, effort=effort, tool_speed=(v_tool, None))
    timed = time_optimal(path, robot.limits.vmax, AMAX, **kw)
    assert_motion(timed, path, robot, effort=effort, tool=(v_tool, None))
    tighter = time_optimal(path, robot.limits.vmax, AMAX, **{**kw, "tool_speed": (0.8 * v_tool, None)})
    # never faster beyond the margins' scale: each limit is imposed with margins of its own between constraint
    # points (1e-4 of the duration at 100 grid points), so where a tighter tool speed takes an interval over from the
    # velocity limit the solve can come out shorter by a little of that (hypothesis found 7.8e-8 with a limit just
    # above the tool's peak; a sweep of 1200 such pairs, 300 paths at 4 limits: 1.6e-5 at 9 samples per interval,
    # 7.6e-6 at 5). A tighter limit's motion holds the looser one, so the optimum itself never gets shorter.
    assert tighter.tf >= timed.tf * (1 - 1e-4)


# --- bad inputs ---------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def ur5_path():
    return random_path(np.random.default_rng(13), HOME["ur5"])


@pytest.mark.parametrize("kwargs, match", [
    (dict(effort=100.0), "effort needs the robot"),
    (dict(tool_speed=(0.5, None)), "tool_speed needs the robot"),
    (dict(robot="ur5", effort=100.0), "robot must be an armtraj.Robot"),
    (dict(robot=True, effort=[1.0] * 5), "effort"),
    (dict(robot=True, effort=[100.0] * 5), "effort"),
    (dict(robot=True, effort=[100.0, -1.0, 100.0, 28.0, 28.0, 28.0]), "effort must be > 0"),
    (dict(robot=True, effort=[100.0, np.nan, 100.0, 28.0, 28.0, 28.0]), "effort must not be NaN"),
    (dict(robot=True, tool_speed=0.5), "tool_speed must be a pair"),
    (dict(robot=True, tool_speed=(0.5, 1.0, 2.0)), "tool_speed must be a pair"),
    (dict(robot=True, tool_speed=(-0.5, None)), "tool_speed"),
    (dict(robot=True, tool_speed=(0.5, 0.0)), "tool_speed"),
    (dict(robot=True, effort=[150.0] * 6, jmax=50.0), "not supported with jmax"),
])
def test_bad_inputs_raise_value_errors_that_name_the_argument(arms, ur5_path, kwargs, match):
    kwargs = {**kwargs}
    if kwargs.get("robot") is True:
        kwargs["robot"] = arms["ur5"]
    with pytest.raises(ValueError, match=match):
        time_optimal(ur5_path, arms["ur5"].limits.vmax, AMAX, n_grid=50, **kwargs)


def test_a_robot_of_another_size_or_without_inertials_is_refused(arms, ur5_path):
    with pytest.raises(ValueError, match="robot has 7 joints but the path has 6"):
        time_optimal(ur5_path, 3.0, AMAX, n_grid=50, robot=arms["panda"], effort=50.0)
    with pytest.raises(ValueError, match="no link inertials"):
        time_optimal(ur5_path, 3.0, AMAX, n_grid=50, robot=armtraj.models.ur5(), effort=100.0)
    # the DH UR5 has no inertials but a Jacobian: the tool-speed limit needs no dynamics
    timed = time_optimal(ur5_path, 3.0, AMAX, n_grid=50, robot=armtraj.models.ur5(), tool_speed=(0.3, None))
    assert tool_speeds(timed, dense(timed, 2001))[:, 0].max() <= 0.3 * (1 + BETWEEN_RTOL)


def test_a_torque_limit_below_the_gravity_load_is_refused_with_where(arms, ur5_path):
    robot = arms["ur5"]
    q = ur5_path.evaluate(np.linspace(0, 1, 201))[0]
    g = np.abs(robot.gravity(q)).max(axis=0)
    with pytest.raises(ValueError, match=r"effort: the gravity load of joint \d reaches .* at s = "):
        time_optimal(ur5_path, robot.limits.vmax, AMAX, n_grid=50, robot=robot, effort=np.maximum(0.5 * g, 1.0))


def test_torques_need_a_robot(ur5_path):
    timed = time_optimal(ur5_path, 3.0, AMAX, n_grid=20)
    with pytest.raises(ValueError, match="torques needs the robot"):
        torques(timed)
    with pytest.raises(ValueError, match="tool_speeds needs the robot"):
        tool_speeds(timed)
