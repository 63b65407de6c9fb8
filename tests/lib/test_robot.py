"""Any DH table: pose, geometric Jacobian and its rate, numeric IK, validation and the code cache.

The reference is an independent chained-matrix implementation written here
(numpy only, one 4x4 per row, multiplied out); derivatives are checked against
central finite differences, with tolerances relative to the arm's size.
"""

import numpy as np
import pytest

from armtraj import _codegen
from armtraj.kinematics import articulated, cartesian
from armtraj.poses import rotation_from_rotvec, rotvec
from armtraj.robot import Prismatic, Revolute, Robot, from_dh


# --- an independent reference ---------------------------------------------------------


def dh_matrix(theta, d, a, alpha):
    """``Rz(theta) Tz(d) Tx(a) Rx(alpha)`` as the product of the four elementary transforms."""
    def rz(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[c, -s, 0, 0], [s, c, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]])

    def rx(t):
        c, s = np.cos(t), np.sin(t)
        return np.array([[1.0, 0, 0, 0], [0, c, -s, 0], [0, s, c, 0], [0, 0, 0, 1]])

    def tz(v):
        m = np.eye(4)
        m[2, 3] = v
        return m

    def tx(v):
        m = np.eye(4)
        m[0, 3] = v
        return m

    return rz(theta) @ tz(d) @ tx(a) @ rx(alpha)


def reference_pose(rows, base, tool, q):
    T = np.eye(4) if base is None else np.array(base)
    for r, qi in zip(rows, q):
        if r.joint == "R":
            T = T @ dh_matrix(qi + r.offset, r.d, r.a, r.alpha)
        else:
            T = T @ dh_matrix(r.theta, qi + r.offset, r.a, r.alpha)
    return T if tool is None else T @ tool


def random_transform(rng, size):
    T = np.eye(4)
    T[:3, :3] = rotation_from_rotvec(rng.normal(size=3))
    T[:3, 3] = rng.uniform(-size, size, 3)
    return T


def random_table(rng, n, size=1.0, with_frames=True):
    rows = []
    for _ in range(n):
        alpha = rng.choice([0.0, np.pi / 2, -np.pi / 2, rng.uniform(-np.pi, np.pi)])
        if rng.random() < 0.7:
            rows.append(Revolute(d=rng.uniform(-size, size), a=rng.uniform(-size, size), alpha=alpha,
                                 offset=rng.uniform(-1, 1)))
        else:
            rows.append(Prismatic(theta=rng.uniform(-np.pi, np.pi), a=rng.uniform(-size, size), alpha=alpha,
                                  offset=rng.uniform(-size, size)))
    base = random_transform(rng, size) if with_frames and rng.random() < 0.7 else None
    tool = random_transform(rng, size) if with_frames and rng.random() < 0.7 else None
    return rows, base, tool


def random_q(rng, robot, m):
    return rng.uniform(-np.pi, np.pi, (m, robot.n)) * np.where(np.array(list(robot.joint_types)) == "P", 0.3, 1.0)


# few derivations (each table is derived once, then cached): 2..7 joints
# (seed 4 with 6 joints is singular everywhere, J of rank 5: seed 5 instead, checked by
# test_random_tables_are_not_degenerate)
TABLES = [(0, 2), (1, 3), (2, 4), (3, 5), (5, 6), (5, 7)]


@pytest.fixture(scope="module", params=TABLES, ids=[f"seed{s}-n{n}" for s, n in TABLES])
def table(request):
    seed, n = request.param
    rng = np.random.default_rng(seed)
    rows, base, tool = random_table(rng, n)
    return rows, base, tool, from_dh(rows, name=f"random{seed}", base=base, tool=tool)


def test_pose_equals_chained_matrices(table):
    rows, base, tool, robot = table
    rng = np.random.default_rng(100)
    q = random_q(rng, robot, 20)
    ours = robot.pose(q)
    ref = np.array([reference_pose(rows, base, tool, qi) for qi in q])
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-12 * robot.scale)
    np.testing.assert_allclose(robot.fk(q), ref[:, :3, 3], rtol=0, atol=1e-12 * robot.scale)
    # one configuration (no leading axis) and a 2-D batch
    np.testing.assert_allclose(robot.pose(q[0]), ref[0], atol=1e-12 * robot.scale)
    assert robot.pose(q.reshape(4, 5, -1)).shape == (4, 5, 4, 4)


def fd_twist_jacobian(robot, q, h=1e-6):
    """Columns ``(dp/dq_i; vee(dR/dq_i R^T))`` by central differences."""
    J = np.zeros((6, robot.n))
    T = robot.pose(q)
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = h * (robot.scale if robot.joint_types[i] == "P" else 1.0)
        Tp, Tm = robot.pose(q + dq), robot.pose(q - dq)
        J[:3, i] = (Tp[:3, 3] - Tm[:3, 3]) / (2 * dq[i])
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * dq[i]) @ T[:3, :3].T
        J[3:, i] = [W[2, 1], W[0, 2], W[1, 0]]
    return J


def test_geometric_jacobian_equals_finite_differences(table):
    *_, robot = table
    rng = np.random.default_rng(101)
    for q in random_q(rng, robot, 5):
        J = robot.geometric_jacobian(q)
        ref = fd_twist_jacobian(robot, q)
        scale = np.abs(ref).max()
        np.testing.assert_allclose(J, ref, atol=1e-7 * scale)
        np.testing.assert_array_equal(robot.jacobian(q), J[:3])


@pytest.mark.parametrize("seed, n", [(0, 2), (1, 3), (2, 4), (5, 6)])
def test_jacobian_rate_equals_finite_differences(seed, n):
    rng = np.random.default_rng(seed)
    rows, base, tool = random_table(rng, n)
    robot = from_dh(rows, base=base, tool=tool)
    q, qd = random_q(rng, robot, 2)
    h = 1e-6
    ref = (robot.geometric_jacobian(q + h * qd) - robot.geometric_jacobian(q - h * qd)) / (2 * h)
    Jd = robot.geometric_jacobian_rate(q, qd)
    np.testing.assert_allclose(Jd, ref, atol=1e-6 * np.abs(ref).max())
    np.testing.assert_allclose(robot.twist_bias(q, qd), Jd @ qd, atol=1e-12 * np.abs(Jd @ qd).max())


def test_twist_bias_is_the_jacobian_rate_times_the_rates_on_a_urdf_arm_in_any_batch_shape():
    import armtraj

    ur5 = armtraj.models.ur5()
    rng = np.random.default_rng(7)
    q, qd = rng.uniform(-3, 3, (2, 5, 6)), rng.uniform(-2, 2, (2, 5, 6))
    ref = np.einsum("...ij,...j->...i", ur5.geometric_jacobian_rate(q, qd), qd)
    bias = ur5.twist_bias(q, qd)
    assert bias.shape == (2, 5, 6)
    np.testing.assert_allclose(bias, ref, rtol=1e-13, atol=1e-13 * np.abs(ref).max())
    np.testing.assert_allclose(ur5.twist_bias(q[1, 2], qd[1, 2]), ref[1, 2], rtol=1e-13, atol=1e-13 * np.abs(ref).max())
    np.testing.assert_array_equal(ur5.velocity_bias(q, qd), bias[..., :3])


def test_paper_arms_are_tables_among_robots():
    rng = np.random.default_rng(3)
    for arm in (articulated(0.25, 0.4, 0.35), cartesian(0.2, 0.5, 0.3)):
        assert isinstance(arm, Robot) and arm.n == 3
        q = rng.uniform(-1, 1, (10, 3))
        # the generic pipeline (Revolute/Prismatic rows) agrees with the paper's simplified forms
        np.testing.assert_allclose(arm.pose(q)[:, :3, 3], arm.fk(q), atol=1e-14)
        np.testing.assert_allclose(arm.geometric_jacobian(q)[:, :3], arm.jacobian(q), atol=1e-14)
        qd = rng.uniform(-1, 1, (10, 3))
        np.testing.assert_allclose(Robot.velocity_bias(arm, q, qd), arm.velocity_bias(q, qd), atol=1e-13)


@pytest.mark.parametrize("seed", range(4))
def test_scaled_robot_scaled_fk_same_ik(seed):
    rng = np.random.default_rng(seed)
    rows, base, tool = random_table(rng, 6, with_frames=True)
    k = [1e-3, 1e3, 7.5, 0.02][seed]

    def scaled(r):
        if r.joint == "R":
            return Revolute(d=r.d * k, a=r.a * k, alpha=r.alpha, offset=r.offset)
        return Prismatic(theta=r.theta, a=r.a * k, alpha=r.alpha, offset=r.offset * k)

    def scale_T(T):
        if T is None:
            return None
        T = T.copy()
        T[:3, 3] *= k
        return T

    robot = from_dh(rows, base=base, tool=tool)
    big = from_dh([scaled(r) for r in rows], base=scale_T(base), tool=scale_T(tool))
    q = random_q(rng, robot, 8)
    qk = q * np.where(np.array(list(robot.joint_types)) == "P", k, 1.0)
    T = robot.pose(q)
    Tk = big.pose(qk)
    np.testing.assert_allclose(Tk[:, :3, 3], k * T[:, :3, 3], rtol=0, atol=1e-12 * big.scale)
    np.testing.assert_allclose(Tk[:, :3, :3], T[:, :3, :3], atol=1e-12)
    sol, ok = robot.ik_pose(T, return_mask=True)
    solk, okk = big.ik_pose(Tk, return_mask=True)
    np.testing.assert_array_equal(ok, okk)
    assert ok.mean() >= 0.75
    prism = np.array(list(robot.joint_types)) == "P"
    back = solk[okk] / np.where(prism, k, 1.0)
    np.testing.assert_allclose(back, sol[ok], atol=1e-6)


# --- numeric IK ------------------------------------------------------------------------


def test_ik_pose_round_trip_on_random_tables(table):
    *_, robot = table
    rng = np.random.default_rng(7)
    q = random_q(rng, robot, 40)
    T = robot.pose(q)
    if robot.n >= 6:
        sol, ok = robot.ik_pose(T, return_mask=True)
        assert ok.mean() >= 0.9
        got = robot.pose(sol[ok])
        np.testing.assert_allclose(got[:, :3, 3], T[ok, :3, 3], atol=1e-9 * robot.scale)
        assert np.all(np.linalg.norm(rotvec(got[:, :3, :3] @ np.swapaxes(T[ok, :3, :3], 1, 2)), axis=-1) <= 1e-9)
    else:
        sol, ok = robot.ik(T[:, :3, 3], return_mask=True)
        assert ok.mean() >= 0.9
        np.testing.assert_allclose(robot.fk(sol[ok]), T[ok, :3, 3], atol=1e-9 * robot.scale)
    assert np.all(np.isnan(sol[~ok]))


def test_ik_respects_joint_limits_and_seeds():
    lim = (-0.5, 0.5)
    robot = from_dh([Revolute(a=1.0, qlim=lim), Revolute(a=1.0, qlim=(-2.0, 0.0))], name="limited")
    rng = np.random.default_rng(0)
    q = np.column_stack([rng.uniform(*lim, 30), rng.uniform(-2.0, 0.0, 30)])
    sol = robot.ik(robot.fk(q))
    assert np.all((sol[:, 0] >= lim[0]) & (sol[:, 0] <= lim[1]) & (sol[:, 1] >= -2.0) & (sol[:, 1] <= 0.0))
    # the elbow-up mirror of each target is outside the limits: the solver must find this branch
    np.testing.assert_allclose(sol, q, atol=1e-8)
    # a first guess is used: from it, the nearest solution
    np.testing.assert_allclose(robot.ik(robot.fk(q[0]), q0=q[0] + 0.01), q[0], atol=1e-9)


def test_unreachable_targets_are_named():
    robot = from_dh([Revolute(a=1.0), Revolute(a=1.0)], name="planar")
    x = np.array([[1.0, 1.0, 0.0], [3.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.0, 0.0, 1.0]])
    with pytest.raises(ValueError, match=r"IK failed for 2 of 4 targets of 'planar'.*\(1,\).*\(3,\)") as info:
        robot.ik(x)
    np.testing.assert_array_equal(info.value.ik_error.failed, [1, 3])
    np.testing.assert_allclose(info.value.ik_error.position_residual, [1.0, 1.0], rtol=1e-3)
    q, ok = robot.ik(x, return_mask=True)
    np.testing.assert_array_equal(ok, [True, False, True, False])
    assert np.all(np.isnan(q[~ok])) and np.all(np.isfinite(q[ok]))


def test_ik_pose_rejects_orientation_it_cannot_reach():
    robot = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
    T = robot.pose([0.3, 0.4])
    T[:3, :3] = rotation_from_rotvec([0.2, 0.0, 0.0]) @ T[:3, :3]  # tilted out of the plane
    with pytest.raises(ValueError, match="orientation"):
        robot.ik_pose(T)


# --- bad input ----------------------------------------------------------------------------


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: from_dh([Revolute(a=1.0), "R"]), r"rows\[1\] must be an armtraj.Revolute"),
        (lambda: from_dh([]), "at least one joint"),
        (lambda: from_dh(None), "rows must be a sequence"),
        (lambda: Revolute(a=float("nan")), "Revolute.a must be finite"),
        (lambda: Prismatic(theta="x"), "Prismatic.theta must be a number"),
        (lambda: Revolute(d=None), "Revolute.d must be a number"),
        (lambda: Revolute(qlim=(1.0, -1.0)), "qlim must be None or"),
        (lambda: Revolute(qlim=(0.0, float("inf"))), "qlim"),
        (lambda: from_dh([Revolute(a=1.0)], base=np.ones((4, 4))), "base is not a rigid transform"),
        (lambda: from_dh([Revolute(a=1.0)], tool=np.eye(3)), r"tool must have shape \(\.\.\., 4, 4\)"),
        (lambda: from_dh([Revolute()]), "no length"),
    ],
)
def test_bad_tables(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_symbolic_rows_need_values():
    sp = pytest.importorskip("sympy")
    l1, l2 = sp.symbols("l1 l2", positive=True)
    rows = [Revolute(a=l1), Revolute(a=l2)]
    with pytest.raises(ValueError, match=r"missing \['l2'\]"):
        from_dh(rows, params={"l1": 1.0})
    with pytest.raises(ValueError, match="which no row uses"):
        from_dh(rows, params={"l1": 1.0, "l2": 1.0, "l9": 2.0})
    with pytest.raises(ValueError, match="finite"):
        from_dh(rows, params={l1: np.nan, l2: 1.0})
    robot = from_dh(rows, params={l1: 1.0, "l2": 0.5})
    np.testing.assert_allclose(robot.fk([0.0, np.pi / 2]), [1.0, 0.5, 0.0], atol=1e-15)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda r: r.pose([0.0, 0.0, 0.0]), r"q must have shape \(\.\.\., 2\)"),
        (lambda r: r.pose([0.0, np.nan]), "q must be finite"),
        (lambda r: r.pose(None), "q must be numeric"),
        (lambda r: r.geometric_jacobian("ab"), "q must be numeric"),
        (lambda r: r.geometric_jacobian_rate([0.0, 0.0], [1.0]), r"qd must have shape"),
        (lambda r: r.ik([1.0, 0.0]), r"x must have shape \(\.\.\., 3\)"),
        (lambda r: r.ik([1.0, np.inf, 0.0]), "x must be finite"),
        (lambda r: r.ik_pose(np.zeros((4, 4))), "T is not a rigid transform"),
        (lambda r: r.ik_pose(None), "T must be a 4x4"),
        (lambda r: r.ik([1.0, 1.0, 0.0], tol=0.0), "tol must be > 0"),
        (lambda r: r.ik([1.0, 1.0, 0.0], max_iter=0), "max_iter must be an integer >= 1"),
        (lambda r: r.ik([1.0, 1.0, 0.0], restarts=-1), "restarts must be an integer >= 0"),
        (lambda r: r.ik([[1.0, 1.0, 0.0]] * 2, q0=np.zeros((3, 2))), "q0 must have shape"),
        (lambda r: r.joint_velocity([0.0, 0.0], np.zeros(6)), "needs a 6-joint arm"),
    ],
)
def test_bad_calls(call, match):
    robot = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
    with pytest.raises(ValueError, match=match):
        call(robot)


def test_singular_jacobian_is_an_error():
    from armtraj.models import puma560

    robot = puma560()
    q = np.array([0.0, 0.5, -0.3, 0.2, 0.0, 0.4])  # q5 = 0: wrist axes 4 and 6 align
    assert robot.singularity_measure(q) < 1e-12
    with pytest.raises(ValueError, match="singular"):
        robot.joint_velocity(q, np.ones(6))


# --- the code cache -------------------------------------------------------------------------


def test_cache_reuses_and_regenerates_corrupt_entries(tmp_path, monkeypatch):
    sp = pytest.importorskip("sympy")
    monkeypatch.setenv("ARMTRAJ_CACHE_DIR", str(tmp_path))
    x = sp.Symbol("x")
    calls = []

    def build():
        calls.append(1)
        return (x,), [sp.sin(x), x**2]

    key = f"test-cache-{np.random.default_rng().integers(1 << 60)}"
    f = _codegen.cached_entries(key, build, (2,))
    files = list(tmp_path.glob("*.py"))
    assert len(files) == 1 and len(calls) == 1
    np.testing.assert_allclose(f(np.array([0.5])), [[np.sin(0.5), 0.25]])
    _codegen._MEMO.clear()  # as in a new process: from disk, no derivation
    g = _codegen.cached_entries(key, build, (2,))
    assert len(calls) == 1
    np.testing.assert_array_equal(g(np.array([0.5])), f(np.array([0.5])))
    # a truncated entry is regenerated, not executed
    files[0].write_text(files[0].read_text()[:-20])
    _codegen._MEMO.clear()
    h = _codegen.cached_entries(key, build, (2,))
    assert len(calls) == 2
    np.testing.assert_array_equal(h(np.array([0.5])), f(np.array([0.5])))
    # cached lambdify keeps sympy.lambdify's nesting
    a, b = sp.symbols("a b")
    k = _codegen.cached_lambdify((a, b), [[a + b], [a * b, 2]])
    assert k(2.0, 3.0) == [[5.0], [6.0, 2]]


def test_cache_can_be_turned_off(monkeypatch):
    monkeypatch.setenv("ARMTRAJ_CACHE", "0")
    assert _codegen.cache_dir() is None
    sp = pytest.importorskip("sympy")
    x = sp.Symbol("x")
    f = _codegen.lambdify_entries((x,), [x + 1, 3], (2,), cache=True)
    np.testing.assert_array_equal(f(np.array([1.0, 2.0])), [[2.0, 3.0], [3.0, 3.0]])


def test_random_tables_are_not_degenerate(table):
    *_, robot = table
    q = random_q(np.random.default_rng(7), robot, 40)
    assert np.median(robot.singularity_measure(q)) > 1e-3


def test_reference_module_agrees(table):
    """armtraj.reference (chained numpy products, used by the book and the benchmark) = the reference here."""
    from armtraj.reference import chained_jacobian, chained_pose

    rows, base, tool, robot = table
    q = random_q(np.random.default_rng(9), robot, 6)
    ref = np.array([reference_pose(rows, base, tool, qi) for qi in q])
    np.testing.assert_allclose(chained_pose(robot, q), ref, atol=1e-12 * robot.scale)
    np.testing.assert_allclose(chained_jacobian(robot, q), robot.geometric_jacobian(q), atol=1e-12 * robot.scale)


def test_singularity_helpers_of_the_chapter():
    """The chapter's singularity numbers: a found singular value is singular, rates grow as 1/offset."""
    from armtraj.models import ur5
    from armtraj.paper.own_robot import approach_sweep, singular_joint_value, worst_line_rate

    robot = ur5()
    q = np.array([0.8, -1.2, 1.4, -1.0, 1.2, 0.3])
    v, measure = singular_joint_value(robot, q, joint=1, guess=0.8)
    assert measure < 1e-10
    qs = q.copy()
    qs[1] = v
    eps = np.array([1e-2, 1e-3, 1e-4])
    Q = np.tile(qs, (3, 1))
    Q[:, 1] += eps
    r = worst_line_rate(robot, Q) * eps
    np.testing.assert_allclose(r, r[-1], rtol=2e-2)  # the 1/offset law
    # along real lines: halving the offset doubles the peak rate (same arrival speed)
    qe = q.copy()
    qe[2] = 0.0
    sweep = approach_sweep(robot, qe, 2, [0.04, 0.02], length=0.05, tf=1.0, n=201)
    np.testing.assert_allclose(sweep["speed"], 0.075, rtol=1e-9)
    assert 1.8 < sweep["peak_rate"][1] / sweep["peak_rate"][0] < 2.2


def test_prismatic_joints_give_an_arm_length_and_a_still_arm_is_refused():
    # issue 18: from_dh([Prismatic(), Revolute(), Prismatic(theta=2.0), Revolute()]) was refused ("no length at all")
    arm = from_dh([Prismatic(), Revolute(), Prismatic(theta=2.0), Revolute()])
    assert arm.scale == 1.0  # no length of its own: unit scale (qlim would set it)
    q = np.array([0.3, 0.4, 0.5, 0.1])
    x = arm.fk(q)
    np.testing.assert_allclose(x, [0.0, 0.0, 0.8], atol=1e-15)  # both strokes along z
    q2 = arm.ik_numeric(x)
    np.testing.assert_allclose(arm.fk(q2), x, atol=1e-8)
    assert from_dh([Prismatic(qlim=(0.0, 0.2)), Revolute()]).scale == pytest.approx(0.2)
    with pytest.raises(ValueError, match="joints are all revolute and every a, d and the tool offset are 0.*give"):
        from_dh([Revolute(), Revolute(alpha=1.0)])


@pytest.mark.parametrize("k", [1e-250, 1e-6, 1e6, 1e250])
def test_an_arm_in_any_length_unit_solves_its_ik(k):
    # the final check's |fk(q) - x| squared the error: for an arm of 1e200 m it overflowed and every target "failed"
    arm = from_dh([Revolute(a=k), Revolute(a=0.7 * k), Revolute(d=0.2 * k, alpha=1.0)])
    q = np.array([0.3, 0.4, 0.2])
    x = arm.fk(q)
    np.testing.assert_allclose(arm.fk(arm.ik_numeric(x)), x, rtol=0, atol=1e-9 * k)
    assert arm.singularity_measure(q) == pytest.approx(
        from_dh([Revolute(a=1.0), Revolute(a=0.7), Revolute(d=0.2, alpha=1.0)]).singularity_measure(q), rel=1e-12)


# --- limits carried by the robot, and new robots with other limits, tool or base -----------------

from armtraj import Limits, check_limits  # noqa: E402
from armtraj.kinematics import Manipulator  # noqa: E402


def limited_arm(**kwargs):
    return from_dh([Revolute(d=0.3, alpha=-np.pi / 2, qlim=(-2.0, 2.0)), Revolute(a=0.4), Prismatic(qlim=(0.0, 0.2))],
                   name="limited", **kwargs)


def test_limits_come_from_the_rows_qlim_and_the_limits_argument():
    arm = limited_arm(limits={"vmax": [1.0, 2.0, 0.5], "effort": 10.0})
    lim = arm.limits
    assert isinstance(lim, Limits) and lim.n_axes == 3
    np.testing.assert_array_equal(lim.q_min, [-2.0, -np.inf, 0.0])
    np.testing.assert_array_equal(lim.q_max, [2.0, np.inf, 0.2])
    np.testing.assert_array_equal(lim.vmax, [1.0, 2.0, 0.5])
    np.testing.assert_array_equal(lim.effort, [10.0, 10.0, 10.0])
    assert lim.amax is None and lim.jmax is None
    # a Limits object is taken as well as a dict
    same = limited_arm(limits=Limits(vmax=[1.0, 2.0, 0.5], effort=10.0))
    np.testing.assert_array_equal(same.limits.vmax, lim.vmax)
    # without limits=: positions only
    bare = limited_arm().limits
    assert bare.vmax is None and bare.effort is None and np.array_equal(bare.q_max, lim.q_max)


def test_position_limits_given_in_limits_replace_the_rows_qlim():
    # the rule: q_min / q_max in limits= replace the rows' qlim (one set of position limits, the rows')
    arm = limited_arm(limits={"q_min": [-1.0, -3.0, -np.inf], "q_max": [1.0, 3.0, np.inf]})
    assert arm.rows[0].qlim == (-1.0, 1.0) and arm.rows[1].qlim == (-3.0, 3.0) and arm.rows[2].qlim is None
    np.testing.assert_array_equal(arm.qlim, [[-1.0, 1.0], [-3.0, 3.0], [-np.inf, np.inf]])
    np.testing.assert_array_equal(arm.limits.q_max, [1.0, 3.0, np.inf])
    # only one side given: the other keeps the rows'
    half = limited_arm(limits={"q_max": [1.5, np.inf, 0.1]})
    np.testing.assert_array_equal(half.qlim[[0, 2]], [[-2.0, 1.5], [0.0, 0.1]])
    # and the IK keeps to the new qlim
    x = arm.fk(np.array([[0.5, 2.5, 0.1], [-0.8, -2.0, 0.05]]))
    sol, ok = arm.ik_numeric(x, return_mask=True)
    assert ok.all()
    assert np.all(sol >= arm.qlim[:, 0]) and np.all(sol <= arm.qlim[:, 1])


@pytest.mark.parametrize(
    "limits, message",
    [
        ({"q_min": [-1.0, -1.0, 0.0], "q_max": [1.0, np.inf, 0.2]}, "joint 2 would have q_min = -1 and q_max = inf"),
        ({"q_min": [1.0, -1.0, 0.0], "q_max": [1.0, 1.0, 0.2]}, "joint 1 needs q_min < q_max"),
        ({"vmax": [1.0, 2.0]}, "vmax has 2 entries but n_axes is 3; give one per joint"),  # the arm has 3 joints
        ({"speed": 1.0}, r"limits names unknown field\(s\) \['speed'\]"),
        (Limits(vmax=[1.0, 2.0]), "limits has 2 joints but the rows have 3"),
        ([1.0, 2.0, 3.0], "limits must be an armtraj.Limits, a dict of its fields"),
        ({"vmax": -1.0}, "vmax must be > 0"),
    ],
)
def test_bad_limits_raise_with_a_message(limits, message):
    with pytest.raises(ValueError, match=message):
        limited_arm(limits=limits)


def test_limits_leave_equality_hash_and_cache_key_unchanged():
    plain = limited_arm()
    fast = limited_arm(limits={"vmax": 3.0, "amax": 9.0})
    narrow = limited_arm(limits={"q_min": [-1.0, -1.0, 0.0], "q_max": [1.0, 1.0, 0.1]})
    for other in (fast, narrow):
        assert other == plain and hash(other) == hash(plain) and other._key == plain._key
    q = np.random.default_rng(4).uniform(-1.0, 1.0, (7, 3)) * [1.0, 1.0, 0.1]
    np.testing.assert_array_equal(fast.pose(q), plain.pose(q))


def test_with_limits_returns_a_new_robot_and_leaves_the_old_one():
    arm = limited_arm(limits={"vmax": 1.0})
    fast = arm.with_limits(vmax=[4.0, 5.0, 0.3], amax=20.0)
    np.testing.assert_array_equal(fast.limits.vmax, [4.0, 5.0, 0.3])
    np.testing.assert_array_equal(fast.limits.amax, [20.0, 20.0, 20.0])
    np.testing.assert_array_equal(arm.limits.vmax, [1.0, 1.0, 1.0])
    assert arm.limits.amax is None and fast is not arm and fast == arm
    # positions through with_limits replace qlim; a None leaves them as they were
    narrow = fast.with_limits(q_min=[-0.5, -np.inf, 0.0], q_max=[0.5, np.inf, 0.1])
    np.testing.assert_array_equal(narrow.qlim[0], [-0.5, 0.5])
    np.testing.assert_array_equal(fast.qlim[0], [-2.0, 2.0])
    assert narrow.with_limits(vmax=None).limits.vmax is None
    np.testing.assert_array_equal(narrow.with_limits(vmax=None).qlim, narrow.qlim)
    # a whole new set: rates replaced, positions kept where it gives none
    reset = fast.with_limits(Limits(effort=7.0, n_axes=3))
    assert reset.limits.vmax is None and reset.limits.amax is None
    np.testing.assert_array_equal(reset.limits.effort, [7.0, 7.0, 7.0])
    np.testing.assert_array_equal(reset.qlim, fast.qlim)
    with pytest.raises(ValueError, match=r"with_limits: unknown field\(s\) \['vmx'\]"):
        arm.with_limits(vmx=1.0)


def test_with_limits_keeps_a_manipulator_and_its_closed_forms():
    arm = articulated()
    slow = arm.with_limits(vmax=0.5)
    assert isinstance(slow, Manipulator) and slow == arm
    np.testing.assert_array_equal(slow.limits.vmax, [0.5, 0.5, 0.5])
    assert arm.limits.vmax is None
    x = [0.2, 0.01, 0.7]
    np.testing.assert_array_equal(slow.ik(x), arm.ik(x))


def test_with_tool_and_with_base_return_new_robots_and_leave_the_old_one():
    rng = np.random.default_rng(21)
    arm = limited_arm(limits={"vmax": 2.0})
    T, B = np.eye(4), np.eye(4)
    T[:3, :3] = rotation_from_rotvec(rng.normal(size=3))
    T[:3, 3] = [0.05, -0.02, 0.1]
    B[:3, :3] = rotation_from_rotvec(rng.normal(size=3))
    B[:3, 3] = [1.0, 2.0, 0.5]
    q = rng.uniform(-1.0, 1.0, (9, 3)) * [1.0, 1.0, 0.2]
    P = arm.pose(q)
    tooled = arm.with_tool(T)
    based = tooled.with_base(B)
    np.testing.assert_allclose(tooled.pose(q), P @ T, rtol=0, atol=1e-13 * arm.scale)
    np.testing.assert_allclose(tooled.fk(q), (P @ T)[:, :3, 3], rtol=0, atol=1e-13 * arm.scale)
    np.testing.assert_allclose(based.pose(q), B @ P @ T, rtol=0, atol=1e-13 * arm.scale)
    # the old robots are unchanged
    np.testing.assert_array_equal(arm.tool, np.eye(4))
    np.testing.assert_array_equal(arm.pose(q), P)
    np.testing.assert_array_equal(tooled.base, np.eye(4))
    assert tooled != arm and based != tooled
    # name, rows and limits go along; None is the identity again
    assert based.name == arm.name and based.rows == arm.rows
    np.testing.assert_array_equal(based.limits.vmax, arm.limits.vmax)
    assert based.with_tool(None).with_base(None) == arm
    with pytest.raises(ValueError, match="tool"):
        arm.with_tool(np.eye(3))


def test_a_manipulator_with_a_tool_is_a_robot_whose_pose_includes_it():
    arm = articulated()
    T = np.eye(4)
    T[:3, 3] = [0.0, 0.0, 0.1]
    tooled = arm.with_tool(T)
    assert type(tooled) is Robot
    q = np.random.default_rng(6).uniform(-1.0, 1.0, (5, 3))
    np.testing.assert_allclose(tooled.pose(q), arm.pose(q) @ T, rtol=0, atol=1e-13 * arm.scale)


def test_robot_limits_go_into_check_limits():
    import armtraj

    arm = limited_arm(limits={"vmax": [1.0, 1.0, 0.1]})
    traj = armtraj.cubic([0.0, 0.0, 0.0], [2.5, 1.0, 0.1], tf=2.0)
    report = check_limits(traj, limits=arm.limits)
    over = {(c.quantity, c.name) for c in report.violations}
    # joint 1 travels to 2.5 beyond q_max = 2; its cubic's peak speed 3 d / (2 T) = 1.875 > 1
    assert over == {("position", "q1"), ("velocity", "q1")}
    np.testing.assert_allclose(report.positions[0].excess, 0.5, rtol=1e-12)


# --- modified (Craig) DH rows, axis joints, names and inertials --------------------------------------------


def mdh_matrix(theta, d, a, alpha):
    """Craig's ``Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)`` from the standard reference's pieces."""
    return dh_matrix(0.0, 0.0, a, alpha) @ dh_matrix(theta, d, 0.0, 0.0)  # Tx(a) Rx(alpha) = Rx(alpha) Tx(a)


def reference_mdh_pose(rows, base, tool, q):
    T = np.eye(4) if base is None else np.array(base)
    for r, qi in zip(rows, q):
        T = T @ (mdh_matrix(qi + r.offset, r.d, r.a, r.alpha) if r.joint == "R" else mdh_matrix(r.theta, qi + r.offset, r.a, r.alpha))
    return T if tool is None else T @ tool


@pytest.mark.parametrize("seed, n", [(30, 3), (31, 7)])
def test_modified_dh_pose_and_jacobian(seed, n):
    """Against the chained product of Craig's transforms and central differences; prismatic rows too."""
    rng = np.random.default_rng(seed)
    rows, base, tool = random_table(rng, n)
    robot = from_dh(rows, base=base, tool=tool, convention="modified")
    q = random_q(rng, robot, 20)
    P = robot.pose(q)
    ref = np.array([reference_mdh_pose(rows, base, tool, qk) for qk in q])
    np.testing.assert_allclose(P, ref, rtol=0, atol=1e-13 * robot.scale)
    J, h = robot.geometric_jacobian(q[0]), 1e-6
    for i in range(n):
        dq = np.zeros(n)
        dq[i] = h
        dT = (robot.pose(q[0] + dq) - robot.pose(q[0] - dq)) / (2 * h)
        W = dT[:3, :3] @ P[0, :3, :3].T
        np.testing.assert_allclose(J[:, i], [*dT[:3, 3], W[2, 1], W[0, 2], W[1, 0]], rtol=0, atol=1e-8 * robot.scale)
    assert robot.convention == "modified" and robot != from_dh(rows, base=base, tool=tool)


def test_modified_dh_equals_the_toolboxs_mdh_robots():
    rtb = pytest.importorskip("roboticstoolbox", reason="the Toolbox (requirements-bench.txt) is opt-in", exc_type=ImportError)
    rng = np.random.default_rng(32)
    rows, _, _ = random_table(rng, 6, with_frames=False)
    links = [rtb.RevoluteMDH(d=r.d, a=r.a, alpha=r.alpha, offset=r.offset) if r.joint == "R"
             else rtb.PrismaticMDH(theta=r.theta, a=r.a, alpha=r.alpha, offset=r.offset) for r in rows]
    theirs, ours = rtb.DHRobot(links), from_dh(rows, convention="modified")
    for q in random_q(rng, ours, 20):
        np.testing.assert_allclose(ours.pose(q), theirs.fkine(q).A, rtol=0, atol=1e-13 * ours.scale)
        np.testing.assert_allclose(ours.geometric_jacobian(q), theirs.jacob0(q), rtol=0, atol=1e-13 * ours.scale)


def test_axis_joints_are_the_same_chain_as_dh_rows():
    """A standard DH table written as axis joints (origin Rz(o) Tz(d) Tx(a) Rx(alpha) of the row before) is the same arm."""
    from armtraj.robot import AxisJoint

    rng = np.random.default_rng(33)
    rows = [Revolute(d=rng.uniform(-1, 1), a=rng.uniform(-1, 1), alpha=rng.uniform(-3, 3)) for _ in range(4)]
    before = [np.eye(4)] + [dh_matrix(0.0, r.d, r.a, r.alpha) for r in rows[:-1]]
    axes = from_dh([AxisJoint(B, (0.0, 0.0, 1.0), "R") for B in before], tool=dh_matrix(0.0, rows[-1].d, rows[-1].a, rows[-1].alpha))
    dh = from_dh(rows)
    q = random_q(rng, dh, 20)
    np.testing.assert_allclose(axes.pose(q), dh.pose(q), rtol=0, atol=1e-14 * dh.scale)
    np.testing.assert_allclose(axes.geometric_jacobian(q), dh.geometric_jacobian(q), rtol=0, atol=1e-14 * dh.scale)
    with pytest.raises(ValueError, match="no DH table"):
        axes.dh


@pytest.mark.parametrize(
    "make, match",
    [
        (lambda: from_dh([Revolute(a=1.0)], convention="craig"), r"convention must be one of \['standard', 'modified'\]"),
        (lambda: Robot([Revolute(a=1.0)], joint_names=["a", "b"]), "joint_names must be 1 distinct"),
        (lambda: Robot([Revolute(a=1.0), Revolute(a=1.0)], joint_names=["a", "a"]), "joint_names must be 2 distinct"),
        (lambda: __import__("armtraj.robot", fromlist=["AxisJoint"]).AxisJoint(np.eye(4), (0.0, 0.0, 0.0)), "non-zero"),
        (lambda: __import__("armtraj.robot", fromlist=["AxisJoint"]).AxisJoint(np.eye(4), (0.0, 0.0, 1.0), "X"), "'R'"),
        (lambda: from_dh([Revolute(a=1.0), __import__("armtraj.robot", fromlist=["AxisJoint"]).AxisJoint(np.eye(4), (1.0, 0.0, 0.0))]),
         "not a mix"),
        (lambda: from_dh([Revolute(a=1.0)]).with_inertials("heavy"), "inertials must be an armtraj.dynamics.Inertials"),
    ],
)
def test_bad_conventions_names_axes_and_inertials(make, match):
    with pytest.raises(ValueError, match=match):
        make()


def test_inertials_and_names_survive_the_robots_copies():
    from armtraj.dynamics import Inertials

    links = Inertials([1.0, 2.0], [[-0.5, 0.0, 0.0]] * 2, np.zeros((2, 3, 3)))
    arm = Robot([Revolute(a=1.0), Revolute(a=1.0)], joint_names=["hip", "knee"]).with_inertials(links, g=[0.0, -9.81, 0.0])
    for other in (arm.with_limits(vmax=1.0), arm.with_tool(np.eye(4)), arm.with_base(np.eye(4))):
        assert other.inertials is links and other.joint_names == ("hip", "knee")
        np.testing.assert_array_equal(other.gravity_vector, [0.0, -9.81, 0.0])
    assert arm == Robot([Revolute(a=1.0), Revolute(a=1.0)])  # inertials and names are not kinematics
    # arm straight along x, gravity along -y: joint 1 holds both links, joint 2 the second
    np.testing.assert_allclose(arm.gravity([0.0, 0.0]), [9.81 * (1.0 * 0.5 + 2.0 * 1.5), 9.81 * 2.0 * 0.5], rtol=1e-14)


def test_the_numpy_reference_refuses_what_it_cannot_chain():
    """reference.py chains standard DH rows; a modified-DH or URDF robot is refused, not given wrong frames."""
    import armtraj
    from armtraj.reference import chained_frames

    with pytest.raises(ValueError, match="standard DH rows only"):
        chained_frames(armtraj.models.panda(), [0.0] * 7)
    frames = chained_frames(armtraj.models.puma560(), [0.1] * 6)
    assert np.allclose(frames[-1], armtraj.models.puma560().pose([0.1] * 6), rtol=0, atol=1e-12)


# --- the methods Robot inherits (armtraj.ik.RobotIK, armtraj.dynamics.RobotDynamics) -----------------------------


def _public_methods():
    """Every public method and property of Robot, wherever in its bases it is defined (test_api_docs walks Robot's own)."""
    import inspect
    from functools import cached_property

    seen = {}
    for cls in Robot.__mro__[:-1]:
        for name, obj in vars(cls).items():
            if not name.startswith("_") and name not in seen and (inspect.isfunction(obj) or
                                                                  isinstance(obj, (property, cached_property))):
                seen[name] = (cls, obj)
    return seen


def test_the_inherited_methods_are_robots_own_typed_and_documented():
    import inspect

    from armtraj.dynamics import RobotDynamics
    from armtraj.ik import RobotIK

    methods = _public_methods()
    for name in ("ik", "ik_numeric", "ik_pose", "ik_solve"):
        assert methods[name][0] is RobotIK
    for name in ("inertials", "gravity_vector", "with_inertials", "inverse_dynamics", "mass_matrix", "gravity", "coriolis"):
        assert methods[name][0] is RobotDynamics
    for name in ("pose", "fk", "geometric_jacobian", "jacobian_inverse", "with_limits", "limits"):
        assert methods[name][0] is Robot
    for name, (cls, obj) in methods.items():
        fn = obj.fget if isinstance(obj, property) else getattr(obj, "func", obj)
        doc = inspect.getdoc(fn) or ""
        assert len(doc.splitlines()[0]) > 10 if doc else False, f"{cls.__name__}.{name} has no summary line"
        sig = inspect.signature(fn)
        assert sig.return_annotation is not inspect.Signature.empty, f"{cls.__name__}.{name}: no return annotation"
        params = [p for p in sig.parameters.values() if p.name != "self"]
        missing = [p.name for p in params if p.annotation is inspect.Parameter.empty]
        assert not missing, f"{cls.__name__}.{name}: parameters without a type hint: {missing}"
        if params and inspect.isfunction(obj):
            section = doc.split("Parameters\n----------", 1)
            assert len(section) == 2, f"{cls.__name__}.{name}: no numpydoc Parameters section"
            for p in params:
                if p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
                    assert p.name in section[1], f"{cls.__name__}.{name}: parameter {p.name} undocumented"


def test_the_paper_arms_keep_the_inherited_contract():
    """A Manipulator overrides ik with its closed forms and keeps the signature and the dynamics of every Robot."""
    import inspect

    arm = articulated()
    assert list(inspect.signature(type(arm).ik).parameters)[:3] == ["self", "x", "q0"]
    q = np.array([0.3, -0.4, 0.5])
    x = arm.fk(q)
    np.testing.assert_allclose(arm.fk(arm.ik(x, q0=q)), x, rtol=1e-12, atol=1e-12 * arm.scale)
    np.testing.assert_allclose(arm.fk(arm.ik_numeric(x, q0=q)), x, rtol=0, atol=1e-9 * arm.scale)
    with pytest.raises(ValueError, match="no link inertials"):
        arm.gravity(q)


def test_from_urdf_is_still_importable_from_its_old_home():
    import armtraj
    import armtraj.robot
    from armtraj.robot import from_urdf
    from armtraj.urdf import TWO_LINK_URDF

    assert from_urdf is armtraj.from_urdf is armtraj.urdf.from_urdf
    arm = armtraj.robot.from_urdf(TWO_LINK_URDF)
    np.testing.assert_allclose(arm.fk([0.0, 0.25]), [1.75, 0.0, 0.0], rtol=1e-15)
    with pytest.raises(AttributeError, match="no attribute 'from_nowhere'"):
        armtraj.robot.from_nowhere  # noqa: B018


@pytest.mark.parametrize("convention", ["standard", "modified"])
def test_a_symbolic_offset_is_the_same_arm_as_its_value(convention):
    """A row parameter in the joint's own entry (theta = q + o): the chain is derived with q named, not guessed."""
    sp = pytest.importorskip("sympy")
    o, d = sp.symbols("o d")
    rows = [Revolute(a=0.7, offset=o, alpha=np.pi / 2), Prismatic(offset=d, a=0.2), Revolute(a=0.4)]
    sym = from_dh(rows, params={"o": 0.3, "d": 0.15}, convention=convention)
    num = from_dh([Revolute(a=0.7, offset=0.3, alpha=np.pi / 2), Prismatic(offset=0.15, a=0.2), Revolute(a=0.4)],
                  convention=convention)
    q = np.random.default_rng(12).uniform(-1.0, 1.0, (10, 3))
    np.testing.assert_allclose(sym.pose(q), num.pose(q), rtol=0, atol=1e-14)
    np.testing.assert_allclose(sym.geometric_jacobian(q), num.geometric_jacobian(q), rtol=0, atol=1e-14)
