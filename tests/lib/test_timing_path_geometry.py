"""armtraj.timing.path_geometry: the joint paths the timing reads, their derivatives against finite differences.

``straight_path`` is the line with its constant slope; ``check_path`` reads a scipy spline and an undeclared
path through the protocol with their derivatives; ``path_derivatives`` refuses a non-finite rate naming the
sample; ``joint_path`` maps seeded task lines through the articulated arm's IK on both elbow branches: the
forward kinematics of q(s) is the task point, and q', q'' are central differences of q and q' (at two
scales of s, so the derivatives carry the parameter's unit). And the refusals.
"""

import warnings

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import armtraj
from armtraj import _ik_batch
from armtraj.timing import path_geometry


def _fd(f, s, h):
    return (f(s + h) - f(s - h)) / (2 * h)


def test_straight_path_is_the_line_with_its_slope():
    rng = np.random.default_rng(0)
    p0, pf = rng.normal(size=4), rng.normal(size=4)
    L = 10.0 ** rng.uniform(-3, 3)
    line = path_geometry.straight_path(p0, pf, s_end=L)
    s = np.linspace(0.0, L, 7)
    q, dq, ddq = line.evaluate(s)
    np.testing.assert_allclose(q, p0 + np.outer(s / L, pf - p0), rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(dq, np.tile((pf - p0) / L, (7, 1)), rtol=1e-12)
    assert np.all(ddq == 0)
    assert (line.t0, line.tf) == (0.0, pytest.approx(L, rel=1e-15))
    with pytest.raises(ValueError, match="p0 and pf must be 1-D of the same length"):
        path_geometry.straight_path([0.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match="s_end"):
        path_geometry.straight_path([0.0], [1.0], s_end=0.0)


@pytest.mark.parametrize("p0, pf, says", [
    ([], [], r"p0 and pf must be 1-D of the same length >= 1 .*shapes \(0,\) and \(0,\)"),  # said coeffs
    (np.zeros((0,)), np.zeros((0,)), "p0 and pf must be 1-D of the same length >= 1"),
    ([-1e308], [1e308], r"pf - p0 overflows on axis 0"),
    ([0.0, True], [1.0, 2.0], "p0 must be numeric"),
])
def test_straight_path_refuses_no_axes_and_an_overflowing_slope_naming_p0_and_pf(p0, pf, says):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a ValueError, not an overflow warning and an inf slope
        with pytest.raises(ValueError, match=says):
            path_geometry.straight_path(p0, pf)


def test_check_path_reads_a_spline_and_an_undeclared_path_with_their_derivatives():
    rng = np.random.default_rng(1)
    x = np.sort(np.concatenate([[0.0, 2.0], rng.uniform(0.1, 1.9, 3)]))
    sp = CubicSpline(x, rng.normal(size=(5, 2)))
    path, s0, sf, n = path_geometry.check_path(sp)
    assert (s0, sf, n) == (0.0, 2.0, 2)
    s = np.linspace(0.05, 1.95, 23)
    q, dq, ddq = path_geometry.path_states(path, s, "sample")
    np.testing.assert_allclose(q, sp(s), rtol=1e-12, atol=1e-12)
    h = 1e-6
    np.testing.assert_allclose(dq, _fd(sp, s, h), rtol=1e-6, atol=1e-7 * np.abs(dq).max())
    np.testing.assert_allclose(ddq, _fd(lambda t: sp(t, 1), s, h), rtol=1e-5, atol=1e-6 * np.abs(ddq).max())

    class Undeclared:  # the protocol's members, not a GeometricPath subclass
        t0, tf, n_axes = 0.0, 2.0, 2

        def evaluate(self, s):
            return sp(s), sp(s, 1), sp(s, 2)

    wrapped, *rest = path_geometry.check_path(Undeclared())
    assert rest == [0.0, 2.0, 2]
    np.testing.assert_array_equal(path_geometry.path_derivatives(wrapped, s, "sample")[0], sp(s, 1))
    with pytest.raises(ValueError):
        path_geometry.check_path(object())


def test_path_derivatives_refuse_a_non_finite_rate_naming_the_sample():
    class Blows(path_geometry.GeometricPath):
        t0, tf, n_axes = 0.0, 1.0, 1

        def evaluate(self, s):
            s = np.asarray(s, dtype=float)
            dq = np.where(s > 0.5, np.inf, 1.0)[:, None]
            return s[:, None], dq, np.zeros_like(dq)

    s = np.linspace(0.0, 1.0, 5)
    with pytest.raises(path_geometry.PathError, match=r"q'\(s\) is not finite at s = 0.75 \(grid point 3\)") as err:
        path_geometry.path_derivatives(Blows(), s, "grid point")
    assert (err.value.index, err.value.s) == (3, 0.75)


@pytest.mark.parametrize("elbow", ["down", "up"])
@pytest.mark.parametrize("s_end", [1.0, 1e3])
def test_joint_path_on_the_arm_follows_the_task_with_finite_difference_derivatives(elbow, s_end):
    arm = armtraj.articulated()
    rng = np.random.default_rng(2 if elbow == "down" else 3)
    a, b = rng.uniform([0.2, 0.2, 0.1], [0.4, 0.45, 0.4], (2, 3))  # inside the reach, away from the base axis
    task = path_geometry.straight_path(a, b, s_end=s_end)
    path = path_geometry.joint_path(arm, task, elbow=elbow)
    assert (path.t0, path.tf, path.n_axes) == (0.0, pytest.approx(s_end), 3)
    s = np.linspace(0.05, 0.95, 13) * s_end
    q, dq, ddq = path.evaluate(s)
    x = np.asarray(arm.fk(q), dtype=float).reshape(-1, 3)
    np.testing.assert_allclose(x, task.evaluate(s)[0], rtol=1e-9, atol=1e-10)
    assert np.all(q[:, 2] <= 0) if elbow == "down" else np.all(q[:, 2] >= 0)
    h = 1e-5 * s_end
    np.testing.assert_allclose(_fd(path, s, h), dq, rtol=1e-6, atol=1e-7 * np.abs(dq).max())
    np.testing.assert_allclose(_fd(lambda t: path.evaluate(t)[1], s, h), ddq, rtol=1e-5, atol=1e-6 * np.abs(ddq).max())
    np.testing.assert_array_equal(path.breakpoints, [0.0, s_end])
    np.testing.assert_array_equal(path.sample(5), np.linspace(0.0, s_end, 5))


def test_joint_path_refuses_a_path_of_the_wrong_kind():
    arm = armtraj.articulated()
    with pytest.raises(ValueError, match="task_path has 2 axes and robot has 3 joints"):
        path_geometry.joint_path(arm, path_geometry.straight_path([0.0, 0.0], [1.0, 1.0]))
    with pytest.raises(ValueError, match="robot must be an armtraj robot"):
        path_geometry.joint_path("arm", path_geometry.straight_path([0.3, 0.3, 0.3], [0.3, 0.2, 0.3]))


@pytest.mark.parametrize("robot", [armtraj.models.ur5(), armtraj.models.puma560()], ids=["ur5", "puma560"])
def test_pose_measure_decides_the_threshold_as_the_svd_does(robot):
    """The pose path's singularity measure (a det bound, the SVD where the bound cannot decide) is a lower bound
    on the robot's own measure, equal to it wherever it is below twice the threshold: the same verdict at every
    configuration, from seeded random ones to ones 1e-12 from a singularity (joint 5 near zero
    lines up both arms' wrist axes)."""
    rng = np.random.default_rng(5)
    q = rng.uniform(-np.pi, np.pi, (400, 6))
    q[200:, 4] = 10.0 ** rng.uniform(-12, -1, 200) * rng.choice([-1, 1], 200)
    exact = robot.singularity_measure(q)
    got = path_geometry._pose_measure(robot, robot.geometric_jacobian(q), q)
    tol = path_geometry.SINGULAR_TOL
    assert ((exact < tol).sum() > 0) and ((exact >= tol).sum() > 0)  # both verdicts are exercised
    np.testing.assert_array_equal(got >= tol, exact >= tol)
    assert np.all(got <= exact * (1 + 1e-12))
    low = got < 2 * tol
    np.testing.assert_array_equal(got[low], exact[low])


def test_a_numeric_ik_path_is_continuous_or_refused_where_its_branch_ends():
    """Seeded random pose lines of the Puma 560 (its position limits kept) through its numeric IK: the joint path
    is either continuous on 4001 samples (no step beyond twice ``max |q'|`` times the spacing) or refused (the IK
    fails, or the branch followed ends: then naming ``s`` and, where it runs into a position limit, the joint);
    never a path that jumps to another branch (3 of these 17 did, by up to pi, before the IK's solutions were
    checked against the branch followed)."""
    puma = armtraj.models.puma560()
    refused, smooth = [], 0
    for seed in range(17):
        rng = np.random.default_rng(seed)
        q0 = 0.8 * rng.uniform(puma.qlim[:, 0], puma.qlim[:, 1])
        pose = armtraj.pose_path(puma.pose(q0), puma.pose(q0 + rng.uniform(-0.8, 0.8, 6)),
                                 path_geometry.straight_path([0.0], [1.0]))
        try:
            q, dq, _ = path_geometry.joint_path(puma, pose).evaluate(np.linspace(0.0, 1.0, 4001))
        except path_geometry.PathError as exc:  # no branch within the limits at all, or the one followed ends
            assert "the IK fails" in str(exc) or "cannot be followed on one IK branch" in str(exc)
            if "one IK branch" in str(exc):
                assert 0.0 < exc.s < 1.0
                refused.append(str(exc))
            continue
        step = np.abs(np.diff(q, axis=0)).max(axis=1)
        assert np.all(step <= 2 * np.abs(dq).max() / 4000)
        smooth += 1
    assert len(refused) >= 2 and smooth >= 10
    assert any("position limit" in m for m in refused)


def test_joint_path_sample_refuses_more_than_max_samples_naming_n():
    """``JointPath.sample`` bounds ``n`` as the trajectories' ``sample`` does (an unbounded linspace was a
    MemoryError): at the bound itself it is only the count that is checked, one beyond is a ValueError naming
    ``n`` and the bound."""
    from armtraj.interfaces import MAX_SAMPLES

    path = path_geometry.joint_path(armtraj.articulated(), path_geometry.straight_path([0.2, 0.01, 0.7],
                                                                                      [-0.2, 0.01, 0.5]))
    with pytest.raises(ValueError, match=rf"n = {MAX_SAMPLES + 1} samples is more than 5e\+07"):
        path.sample(MAX_SAMPLES + 1)
    with pytest.raises(ValueError, match=f"n = {10**30} samples is more than"):
        path.sample(10**30)
    s = path.sample(7)
    np.testing.assert_array_equal(s, np.linspace(path.t0, path.tf, 7))


@pytest.mark.parametrize("robot", [armtraj.models.ur5(), armtraj.models.puma560()], ids=["ur5", "puma560"])
def test_a_numeric_ik_path_gives_the_ik_solution_and_lapacks_joint_rates(robot, monkeypatch):
    """A seeded pose line through a numeric IK, evaluated at seeded random ``s`` (unsorted): ``q`` puts the tool on
    the task's pose within the IK's tolerance, and ``q'``, ``q''`` are LAPACK's ``J^-1 x'`` and ``J^-1 (x'' - J' q')``
    at that ``q``, whether ``q`` is the branch's prediction (accepted by the IK's convergence test: every sample
    here) or, with the prediction spoiled at every other sample, the batch IK's solution seeded with it: the same
    joint path to the IK's tolerance."""
    rng = np.random.default_rng(11)
    q0 = 0.5 * rng.uniform(robot.qlim[:, 0], robot.qlim[:, 1])
    pose = armtraj.pose_path(robot.pose(q0), robot.pose(q0 + rng.uniform(-0.3, 0.3, 6)),
                             path_geometry.straight_path([0.0], [1.0]))
    path = path_geometry.joint_path(robot, pose)
    s = rng.uniform(0.0, 1.0, 257)
    q, dq, ddq = path.evaluate(s)
    T, twist, dtwist = (np.asarray(v) for v in pose.evaluate(s))
    ok, _ = _ik_batch.solved_at(robot._ik_tables, path._seed.predict(s), T[:, :3, 3], T[:, :3, :3],
                                armtraj.robot.IK_TOL)
    assert ok.all()  # the prediction is the answer at every sample
    got = robot.pose(q)
    scale = robot.scale
    assert np.abs(got[:, :3, 3] - T[:, :3, 3]).max() <= armtraj.robot.IK_TOL * scale
    assert np.abs(got[:, :3, :3] - T[:, :3, :3]).max() <= 2 * armtraj.robot.IK_TOL
    J = robot.geometric_jacobian(q)
    want_dq = np.linalg.solve(J, twist.reshape(-1, 6)[..., None])[..., 0]
    want_ddq = np.linalg.solve(J, (dtwist.reshape(-1, 6) - robot.twist_bias(q, want_dq))[..., None])[..., 0]
    np.testing.assert_allclose(dq, want_dq, rtol=0, atol=1e-12 * np.abs(want_dq).max())
    np.testing.assert_allclose(ddq, want_ddq, rtol=0, atol=1e-11 * np.abs(want_ddq).max())
    exact = path_geometry._Branch.predict

    def predict(self, t):
        out = exact(self, t)
        out[::2] += 1e-4
        return out

    monkeypatch.setattr(path_geometry._Branch, "predict", predict)
    q2, dq2, ddq2 = path.evaluate(s)
    np.testing.assert_allclose(q2, q, rtol=0, atol=1e-8)
    np.testing.assert_allclose(dq2, dq, rtol=0, atol=1e-7 * np.abs(dq).max())
    np.testing.assert_allclose(ddq2, ddq, rtol=0, atol=1e-6 * np.abs(ddq).max())


@pytest.mark.parametrize("mm", [1.0, 1000.0])
def test_pose_rates_of_an_arm_with_a_prismatic_joint_are_lapacks_in_any_length_unit(mm):
    """A Stanford-like arm (R R P R R R) in m and in mm: ``_pose_rates`` (the unit-free Jacobian ``Dr J Dc``
    factored, ``J^-1 b = Dc Js^-1 Dr b``) gives LAPACK's rates in either unit, to a tolerance relative to the
    rates in units of the arm (the prismatic joint's over the unit)."""
    R, P = armtraj.Revolute, armtraj.Prismatic
    robot = armtraj.from_dh([R(d=0.412 * mm, alpha=-np.pi / 2), R(d=0.154 * mm, alpha=np.pi / 2),
                             P(theta=-np.pi / 2, qlim=(0.2 * mm, 0.9 * mm)), R(alpha=-np.pi / 2),
                             R(alpha=np.pi / 2), R(d=0.263 * mm)])
    rng = np.random.default_rng(4)
    q = rng.uniform(-1.0, 1.0, (30, 6))
    q[:, 2] = rng.uniform(0.3, 0.8, 30) * mm
    q[:, 4] = rng.uniform(0.4, 1.2, 30)
    dx, ddx = rng.normal(size=(30, 6)), rng.normal(size=(30, 6))
    dx[:, :3] *= mm
    ddx[:, :3] *= mm
    J = robot.geometric_jacobian(q)
    bias = lambda qd: robot.twist_bias(q, qd)  # noqa: E731
    dq, ddq = path_geometry._pose_rates(robot, q, J, dx, ddx, bias, np.linspace(0.0, 1.0, 30))
    want = np.linalg.solve(J, dx[..., None])[..., 0]
    want2 = np.linalg.solve(J, (ddx - robot.twist_bias(q, want))[..., None])[..., 0]
    unit = np.array([1.0, 1.0, mm, 1.0, 1.0, 1.0])
    np.testing.assert_allclose(dq / unit, want / unit, rtol=0, atol=1e-12 * np.abs(want / unit).max())
    np.testing.assert_allclose(ddq / unit, want2 / unit, rtol=0, atol=1e-11 * np.abs(want2 / unit).max())


def test_pose_rates_refuse_the_first_singular_sample_and_solve_the_others_as_lapack():
    """``_pose_rates`` at seeded random UR5 configurations: LAPACK's ``J^-1 x'`` and ``J^-1 (x'' - J' q')``; with
    joint 5 at 1e-12 (the wrist axes aligned) at samples 7 and 9, a PathError naming sample 7 and its measure,
    the same verdict as the robot's own singularity measure; the Jacobians passed are left as they were."""
    robot = armtraj.models.ur5()
    rng = np.random.default_rng(21)
    q = rng.uniform(-np.pi, np.pi, (40, 6))
    q[:, 4] = rng.uniform(0.3, 1.2, 40) * rng.choice([-1, 1], 40)  # away from the wrist singularity
    dx, ddx = rng.normal(size=(40, 6)), rng.normal(size=(40, 6))
    s = np.linspace(0.0, 1.0, 40)
    J = robot.geometric_jacobian(q)
    J0 = J.copy()
    bias = lambda qd: robot.twist_bias(q, qd)  # noqa: E731
    dq, ddq = path_geometry._pose_rates(robot, q, J, dx, ddx, bias, s)
    np.testing.assert_array_equal(J, J0)
    want = np.linalg.solve(J0, dx[..., None])[..., 0]
    np.testing.assert_allclose(dq, want, rtol=0, atol=1e-12 * np.abs(want).max())
    want2 = np.linalg.solve(J0, (ddx - robot.twist_bias(q, want))[..., None])[..., 0]
    np.testing.assert_allclose(ddq, want2, rtol=0, atol=1e-12 * np.abs(want2).max())
    q[[7, 9], 4] = 1e-12
    assert (robot.singularity_measure(q) < path_geometry.SINGULAR_TOL).nonzero()[0].tolist() == [7, 9]
    with pytest.raises(path_geometry.PathError, match=r"singular configuration at s = 0.179487 .*< 1e-08") as err:
        path_geometry._pose_rates(robot, q, robot.geometric_jacobian(q), dx, ddx, bias, s)
    assert err.value.index == 7


def test_a_numeric_ik_failure_among_the_samples_the_prediction_did_not_solve_names_its_own_index(monkeypatch):
    """Where the prediction is spoiled beyond s = 0.5 and the IK refuses the target at s = 0.75, the PathError
    names s = 0.75 and its index in the array evaluated (not in the samples left to the IK)."""
    robot = armtraj.models.ur5()
    q0 = np.array([0.0, -1.2, 1.0, -1.4, -1.6, 0.0])
    pose = armtraj.pose_path(robot.pose(q0), robot.pose(q0 + 0.3), path_geometry.straight_path([0.0], [1.0]))
    path = path_geometry.joint_path(robot, pose)
    s = np.array([0.1, 0.2, 0.3, 0.55, 0.6, 0.75, 0.9])
    bad = np.asarray(pose.evaluate(np.array([0.75]))[0])[0]
    exact, real_ik = path_geometry._Branch.predict, type(robot).ik_pose

    def predict(self, t):
        out = exact(self, t)
        out[t > 0.5] += 1e-4
        return out

    def ik_pose(self, T, q0=None, **kw):
        if np.any(np.all(np.isclose(np.asarray(T), bad, rtol=0, atol=1e-12), axis=(-2, -1))):
            raise ValueError("IK failed for 1 of 1 targets")
        return real_ik(self, T, q0=q0, **kw)

    monkeypatch.setattr(path_geometry._Branch, "predict", predict)
    monkeypatch.setattr(type(robot), "ik_pose", ik_pose)
    with pytest.raises(path_geometry.PathError, match=r"the IK fails at s = 0.75: IK failed") as err:
        path.evaluate(s)
    assert (err.value.index, err.value.s) == (5, 0.75)
    q = path(s[:5])  # the samples before it: predicted or solved
    np.testing.assert_allclose(robot.pose(q)[:, :3, 3], np.asarray(pose.evaluate(s[:5])[0])[:, :3, 3], atol=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_a_path_through_numeric_ik_is_on_its_poses_to_rounding(seed):
    """joint_path's positions through the UR5's numeric IK reach the task path's poses to a few ulps of the arm's
    size (every IK answer polished by a Newton step), not to the IK's tolerance (~1e-10): a fit through closely
    spaced samples (to_ppoly) would otherwise turn that into acceleration error ~ tol / h^2."""
    rng = np.random.default_rng(seed)
    robot = armtraj.models.ur5()
    qa = np.array([0.0, -1.2, 1.0, -1.4, -1.6, 0.0]) + rng.uniform(-0.2, 0.2, 6)
    qb = qa + rng.uniform(-0.5, 0.5, 6)
    task = armtraj.pose_path(robot.pose(qa), robot.pose(qb), armtraj.cubic([0.0], [1.0], 1.0))
    path = armtraj.joint_path(robot, task)
    s = np.sort(rng.uniform(0.0, 1.0, 2001))
    T, P = task.evaluate(s)[0], robot.pose(path(s))
    eps = np.finfo(float).eps
    assert np.abs(P[:, :3, 3] - T[:, :3, 3]).max() <= 64 * eps * robot.scale
    assert np.abs(P[:, :3, :3] - T[:, :3, :3]).max() <= 64 * eps


_UR5_AT = np.array([0.0, -1.2, 1.0, -1.4, -1.6, 0.0])  # helper E's F7: joint_path started 3.5 rad from here


def _segment(robot, qa, qb):
    return armtraj.pose_path(robot.pose(qa), robot.pose(qb), armtraj.cubic([0.0], [1.0], 1.0))


@pytest.mark.parametrize("seed", range(3))
def test_a_joint_path_from_q0_starts_there_and_the_next_segment_joins_it(seed):
    """F7: joint_path(q0=...) of seeded UR5 pose segments starts at q0 (to the IK's tolerance, on q0's 2 pi turns:
    joint 1 a turn down too), ends on the configuration the last pose came from, and the next segment started from
    its end joins it: the two timed segments concatenate, with no jump at the 500 Hz samples."""
    rng = np.random.default_rng(seed)
    ur5 = armtraj.models.ur5()
    qa = _UR5_AT + rng.uniform(-0.2, 0.2, 6)
    qb, qc = qa + rng.uniform(-0.5, 0.5, 6), qa + rng.uniform(-0.5, 0.5, 6)
    qa[0] = rng.uniform(0.1, 0.3)
    qb[0] = qa[0] + rng.uniform(0.1, 0.5)  # joint 1 moves up: a turn down it stays above -2 pi
    for start in (qa - [2 * np.pi, 0, 0, 0, 0, 0], qa):
        first = armtraj.joint_path(ur5, _segment(ur5, qa, qb), q0=start)
        np.testing.assert_allclose(first(0.0), start, rtol=0, atol=1e-8)
        np.testing.assert_allclose(first(1.0), qb + (start - qa), rtol=0, atol=1e-8)  # on the branch, and the turn
    second = armtraj.joint_path(ur5, _segment(ur5, qb, qc), q0=first(1.0))
    np.testing.assert_allclose(second(0.0), first(1.0), rtol=0, atol=1e-8)
    limits = ur5.limits.replace(amax=4.0)
    both = armtraj.concatenate([armtraj.time_optimal(p, limits=limits) for p in (first, second)])
    samples = both.at_rate(500)
    assert np.all(np.abs(np.diff(samples.q, axis=0)) <= 1.01 * limits.vmax / 500)  # no jump between the segments


@pytest.mark.parametrize("seed", range(2))
def test_a_redundant_arm_s_joint_path_from_q0_starts_there(seed):
    """F7 on the Panda (7 joints, the null-space map): the path from q0 starts at q0, not at a posture of its own."""
    rng = np.random.default_rng(seed)
    panda = armtraj.models.panda()
    qa = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]) + rng.uniform(-0.2, 0.2, 7)
    path = armtraj.joint_path(panda, _segment(panda, qa, qa + rng.uniform(-0.3, 0.3, 7)), q0=qa)
    np.testing.assert_allclose(path(0.0), qa, rtol=0, atol=1e-8)


@pytest.mark.parametrize("elbow", ["down", "up"])
def test_q0_picks_the_closed_form_branch_and_its_turns(elbow):
    """The paper's arm: q0 on a branch (joint 1 a turn up) gives that branch (``path.elbow``) from q0, and an
    ``elbow`` naming the other branch is refused, saying so."""
    arm = armtraj.articulated()
    line = path_geometry.straight_path([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5])
    q = arm.ik([0.2, 0.01, 0.7], elbow=elbow) + [2 * np.pi, 0.0, 0.0]
    path = armtraj.joint_path(arm, line, q0=q)
    assert path.elbow == elbow
    np.testing.assert_allclose(path(0.0), q, rtol=0, atol=1e-12)
    s = np.linspace(0.0, 1.0, 11)
    np.testing.assert_allclose(path(s), armtraj.joint_path(arm, line, elbow=elbow)(s) + [2 * np.pi, 0.0, 0.0],
                               rtol=0, atol=1e-12)
    other = {"down": "up", "up": "down"}[elbow]
    with pytest.raises(ValueError, match=f"elbow = '{other}' was given, but q0 = .* is not on that branch"):
        armtraj.joint_path(arm, line, q0=q, elbow=other)


def test_a_q0_off_the_path_s_start_is_refused_saying_how_far():
    ur5 = armtraj.models.ur5()
    qb = _UR5_AT + 0.3
    segment = _segment(ur5, _UR5_AT, qb)
    far = float(np.linalg.norm(ur5.pose(qb)[:3, 3] - ur5.pose(_UR5_AT)[:3, 3]))
    with pytest.raises(ValueError, match=rf"q0 = .* puts the tool {far:.3g} m and .* rad from the task path's first "
                                         rf"pose \(the IK's tolerance"):
        armtraj.joint_path(ur5, segment, q0=qb)
    with pytest.raises(ValueError, match="q0"):
        armtraj.joint_path(ur5, segment, q0=_UR5_AT[:5])
    with pytest.raises(ValueError, match=r"q0\[0\] = 7 is outside joint 1's position limits"):
        armtraj.joint_path(ur5, segment, q0=np.r_[7.0, _UR5_AT[1:]])


def test_a_path_that_does_not_fit_the_robot_says_what_is_supported():
    """A 7-joint arm given a position path is told that pose paths drive it (not "a 6-joint robot"), and they do."""
    panda = armtraj.models.panda()
    with pytest.raises(ValueError, match=r"robot has 7 joints; .* for a 6-joint robot or one with more joints"):
        armtraj.joint_path(panda, path_geometry.straight_path([0.3, 0.0, 0.5], [0.3, 0.1, 0.5]))
    q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8])
    path = armtraj.joint_path(panda, _segment(panda, q, q + 0.1))
    np.testing.assert_allclose(panda.pose(path(1.0)), panda.pose(q + 0.1), rtol=0, atol=1e-9)


@pytest.mark.parametrize("make", [armtraj.articulated, armtraj.cartesian], ids=["articulated", "cartesian"])
def test_the_paper_arms_closed_form_path_rates_are_lapacks(make):
    """``Manipulator._path_rates`` (``J``, ``det J``, ``q' = J^-1 x'``, ``q'' = J^-1 (x'' - J' q')`` from one generated
    call) at seeded random configurations, a few (its float code) and many (its array code): the arm's own Jacobian
    and determinant, and LAPACK's rates at that ``J`` with the arm's own rate term, to rounding of the rates' scale."""
    arm = make(0.3, 0.25, 0.35)
    rng = np.random.default_rng(8)
    for n in (3, 500):
        q = rng.uniform(-1.5, 1.5, (n, 3))
        q[:, 2] = rng.uniform(0.3, 2.5, n) * rng.choice([-1, 1], n)  # the elbow bent: away from its singularity
        dx, ddx = rng.normal(size=(n, 3)), rng.normal(size=(n, 3))
        J, det, dq, ddq = arm._path_rates(q, dx, ddx)
        want_J = arm.jacobian(q)
        np.testing.assert_allclose(J, want_J, rtol=0, atol=1e-15 * np.abs(want_J).max())
        np.testing.assert_allclose(det, np.linalg.det(want_J), rtol=1e-12, atol=1e-15 * np.abs(det).max())
        want = np.linalg.solve(want_J, dx[..., None])[..., 0]
        want2 = np.linalg.solve(want_J, (ddx - arm.velocity_bias(q, want))[..., None])[..., 0]
        scale = np.abs(want).max(axis=1)  # each sample's own scale (a few lie near the shoulder axis)
        assert np.all(np.abs(dq - want).max(axis=1) <= 1e-12 * scale)
        assert np.all(np.abs(ddq - want2).max(axis=1) <= 1e-11 * np.abs(want2).max(axis=1))
    assert armtraj.from_dh([armtraj.Revolute(a=1.0)] * 3)._path_rates(q, dx, ddx) is None  # no closed form


def test_a_closed_form_joint_path_refuses_the_first_singular_sample_and_works_in_any_length_unit():
    """The paper's arm along a line through its shoulder axis (sample 2 of 5 on it): a PathError naming that sample
    and its volume ratio; the same line off the axis on the arm and on the arm and line scaled by 1e-120 (J's
    entries then below the range where the closed form's cofactors stay floats: the checked inverse instead) give
    the same q, q' and q'' to rounding."""
    arm = armtraj.articulated()
    through = path_geometry.joint_path(arm, path_geometry.straight_path([0.2, 0.0, 0.5], [-0.2, 0.0, 0.5]))
    with pytest.raises(path_geometry.PathError, match=r"singular configuration at s = 0.5 .*volume ratio of J_v = "
                                                      r"0.00e\+00 < 1e-08") as err:
        through.evaluate(np.linspace(0.0, 1.0, 5))
    assert err.value.index == 2
    a, b = np.array([0.2, 0.05, 0.5]), np.array([-0.1, 0.25, 0.4])
    s = np.linspace(0.0, 1.0, 41)
    unit = path_geometry.joint_path(arm, path_geometry.straight_path(a, b)).evaluate(s)
    c = 1e-120
    tiny = path_geometry.joint_path(armtraj.articulated(0.3 * c, 0.3 * c, 0.3 * c),
                                    path_geometry.straight_path(a * c, b * c))
    assert tiny.robot._path_rates(unit[0], np.ones((41, 3)), np.ones((41, 3))) is None
    for got, want in zip(tiny.evaluate(s), unit):  # joint angles and their rates do not depend on the unit
        np.testing.assert_allclose(got, want, rtol=0, atol=1e-13 * np.abs(want).max())
