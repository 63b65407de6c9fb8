"""The numeric IK (armtraj.ik): fk(ik(x)) = x on seeded random reachable targets of every model, the position
limits kept (and named, with the amount, where only solutions outside them exist), the result object, and the
solver's runs (its parts: test_ik_arm.py, test_ik_batch.py)."""

import numpy as np
import pytest

from armtraj import models
from armtraj.ik import IKResult
from armtraj.poses import rotvec
from armtraj.robot import Prismatic, Revolute, from_dh


def reachable(robot, m, seed):
    """Seeded random configurations inside the limits (one turn for unlimited revolute joints)."""
    rng = np.random.default_rng(seed)
    lim = robot.qlim.copy()
    free = ~np.isfinite(lim)
    lim[free] = np.where(lim[free] < 0, -np.pi, np.pi)
    return rng.uniform(lim[:, 0], lim[:, 1], (m, robot.n))


@pytest.mark.parametrize("name", sorted(models.ALL))
def test_fk_of_the_ik_result_is_the_target_and_inside_the_limits(name):
    robot = models.ALL[name]()
    q = reachable(robot, 50, seed=21)
    T = robot.pose(q)
    target = T if robot.n >= 6 else T[:, :3, 3]
    res = robot.ik_solve(target)
    assert isinstance(res, IKResult) and res.q.shape == (50, robot.n) and res.success.shape == (50,)
    assert res.success.mean() >= 0.95, f"{name}: {res.success.mean():.0%} of reachable targets"
    got = robot.pose(res.q[res.success])
    err_p = np.linalg.norm(got[:, :3, 3] - T[res.success, :3, 3], axis=-1)
    assert err_p.max() <= 1e-9 * robot.scale
    np.testing.assert_allclose(res.position_error[res.success], err_p, rtol=1e-6, atol=1e-15 * robot.scale)
    if robot.n >= 6:
        err_a = np.linalg.norm(rotvec(got[:, :3, :3] @ np.swapaxes(T[res.success, :3, :3], 1, 2)), axis=-1)
        assert err_a.max() <= 1e-9
    lo, hi = robot.qlim.T
    assert np.all((res.q >= lo) & (res.q <= hi))  # every row, failed ones included
    assert np.all(res.iterations >= 1) and np.all((res.searches >= 1) & (res.searches <= 101))
    assert np.all(res.reason[res.success] == "") and np.all(res.reason[~res.success] != "")


@pytest.mark.parametrize("seed", range(3))
def test_position_limits_are_kept_on_random_limited_arms(seed):
    """Limits narrower than a turn: every solution inside, and the same as the configuration it came from
    where the arm has one solution inside them (a planar 2R arm: the elbow's mirror is excluded)."""
    rng = np.random.default_rng(seed)
    l1, l2 = rng.uniform(0.3, 1.0, 2)
    lo1 = rng.uniform(-2.0, 0.0)
    arm = from_dh([Revolute(a=l1, qlim=(lo1, lo1 + 1.5)), Revolute(a=l2, qlim=(0.1, 2.5))])
    q = reachable(arm, 40, seed)
    res = arm.ik_solve(arm.fk(q))
    assert res.all_solved
    np.testing.assert_allclose(res.q, q, atol=1e-7)


def test_a_target_reachable_only_outside_the_limits_names_the_joint_and_the_amount():
    arm = from_dh([Revolute(a=1.0, qlim=(-1.0, 1.0)), Revolute(a=1.0, qlim=(0.0, 1.0))], name="limited")
    # the second is fk(1.4, 0.5): q1 0.4 rad above its limit; its mirror (1.9, -0.5) is further out
    x = arm.fk([[0.5, 0.8], [1.4, 0.5]])
    res = arm.ik_solve(x)
    assert res.success.tolist() == [True, False]
    assert "joint 1 near 1.39 rad, about 0.39 rad above q_max = 1 rad" in res.reason[1]
    with pytest.raises(ValueError, match=r"IK failed for 1 of 2 targets of 'limited'.*\(1,\).*joint 1 near 1.39 rad, "
                                         r"about 0.39 rad above q_max"):
        arm.ik(x)
    q, ok = arm.ik(x, return_mask=True)
    assert ok.tolist() == [True, False] and np.all(np.isnan(q[1]))


def test_a_prismatic_stroke_too_short_names_the_joint_in_m():
    arm = from_dh([Prismatic(alpha=-np.pi / 2, qlim=(0.0, 0.5)), Prismatic(qlim=(0.0, 0.4))])  # perpendicular strokes
    res = arm.ik_solve(arm.fk([[0.3, 0.2], [0.7, 0.2]]))  # the second needs joint 1 at 0.7 m
    assert res.success.tolist() == [True, False]
    assert "joint 1 near 0.697 m, about 0.2 m above q_max = 0.5 m" in res.reason[1]


def test_unreachable_targets_spend_the_whole_budget_and_say_so():
    res = models.planar2().ik_solve([[1.0, 1.0, 0.0], [3.0, 0.0, 0.0]], restarts=7)
    assert res.success.tolist() == [True, False]
    assert res.searches[1] == 8 and res.iterations[1] >= 8
    assert res.reason[1].startswith("no solution within the tolerance found")
    assert res.position_error[1] == pytest.approx(1.0, rel=1e-3)
    assert repr(res) == "IKResult(2 targets, 1 solved)"


def test_ik_solve_takes_poses_and_positions_and_refuses_other_shapes():
    robot = models.puma560()
    T = robot.pose(reachable(robot, 3, 2))
    assert robot.ik_solve(T).all_solved and robot.ik_solve(T[0]).q.shape == (6,)
    with pytest.raises(ValueError, match=r"target must have shape \(\.\.\., 3\)"):
        robot.ik_solve(np.zeros((2, 4)))
    with pytest.raises(ValueError, match="target is not a rigid transform"):
        robot.ik_solve(np.ones((4, 4)))


def test_robot_ik_refuses_an_option_it_does_not_take():
    with pytest.raises(ValueError, match=r"takes the options \['tol', .*got \['elbow'\].*closed-form branch"):
        models.planar2().ik([1.0, 1.0, 0.0], elbow="up")


def test_results_do_not_depend_on_the_seed_library_being_cached():
    """Deterministic: the same call twice (and on a fresh robot) gives the same floats."""
    a = models.ur5()
    q = reachable(a, 20, 4)
    T = a.pose(q)
    first = a.ik_solve(T)
    again = a.ik_solve(T)
    fresh = models.ur5().ik_solve(T)
    for r in (again, fresh):
        assert np.array_equal(r.q, first.q) and np.array_equal(r.iterations, first.iterations)


# --- whole runs of the solver ----------------------------------------------------------------------


def test_exact_first_guesses_come_back_unchanged():
    robot = models.puma560()
    q = np.random.default_rng(6).uniform(robot.qlim[:, 0], robot.qlim[:, 1], (50, 6))
    res = robot.ik_solve(robot.pose(q), q0=q)
    np.testing.assert_allclose(res.q, q, atol=1e-9)
    assert np.all(res.searches == 1)


def test_puma_ik_batch_is_complete_and_verified():
    """A seeded sample of the benchmark's sweep (benchmarks/bench_robot.py runs 1e3 targets)."""
    robot = models.puma560()
    q = np.random.default_rng(11).uniform(robot.qlim[:, 0], robot.qlim[:, 1], (200, 6))
    T = robot.pose(q)
    sol, ok = robot.ik_pose(T, return_mask=True)
    assert ok.mean() >= 0.99
    got = robot.pose(sol[ok])
    assert np.all(np.linalg.norm(got[:, :3, 3] - T[ok, :3, 3], axis=1) <= 1e-9 * robot.scale)
    assert np.all(np.linalg.norm(rotvec(got[:, :3, :3] @ np.swapaxes(T[ok, :3, :3], 1, 2)), axis=1) <= 1e-9)
    lo, hi = robot.qlim.T
    assert np.all((sol[ok] >= lo) & (sol[ok] <= hi))


# --- against the Robotics Toolbox -----------------------------------------------------------------


def test_every_target_the_toolboxs_ik_lm_solves_within_the_limits_we_solve_too():
    """Seeded random reachable poses of the Puma 560: the Toolbox's C++ ``ik_LM`` (with its joint limits) and ours,
    at one tolerance, each solution checked by our FK; ours solves at least every target it solves."""
    rtb = pytest.importorskip("roboticstoolbox", reason="Robotics Toolbox for Python not importable (opt-in: "
                              "pip install -r requirements-bench.txt)", exc_type=ImportError)
    ours, theirs = models.puma560(), rtb.models.DH.Puma560()
    q = reachable(ours, 60, seed=31)
    T = ours.pose(q)
    tol = 1e-9
    res = ours.ik_solve(T, tol=tol)
    tb = [theirs.ik_LM(Ti, tol=0.5 * (tol * ours.scale) ** 2, joint_limits=True) for Ti in T]
    tb_q = np.array([s.q for s in tb])
    got = ours.pose(tb_q)
    tb_ok = np.array([bool(s.success) for s in tb]) & (
        np.linalg.norm(got[:, :3, 3] - T[:, :3, 3], axis=1) <= tol * ours.scale)
    lo, hi = ours.qlim.T
    tb_ok &= np.all((tb_q >= lo - 1e-12) & (tb_q <= hi + 1e-12), axis=1)
    assert tb_ok.mean() > 0.8  # the reference does solve these
    assert np.all(res.success[tb_ok])
    assert res.success.mean() >= tb_ok.mean()
