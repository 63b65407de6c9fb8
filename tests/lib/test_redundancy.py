"""Seven joints in task space (issue 20 item 5): pose paths through the Panda's redundancy.

Seeded random straight pose paths between two postures inside the limits; checked: the tool
follows the path (the Toolbox's Panda as the FK reference where importable), ``J q' = V`` and
``J q'' + J' q' = A``, the analytic rates against central differences of the positions, the
motion continuous, the null-space preference lowering ``h`` against the plain pseudo-inverse,
the position limits held (and a path that leaves them refused naming joint, sample and amount),
and ``time_optimal`` along ``joint_path`` keeping its limits on dense samples.
"""

import numpy as np
import pytest

import armtraj
from armtraj.mapping import Redundancy, RedundantPath, redundant_path
from armtraj.poses import rotation_from_rotvec

SEEDS = range(6)


@pytest.fixture(scope="module")
def panda():
    return armtraj.models.panda()


def problem(arm, seed, reach=0.25):
    """``(q_a, T0, Tf)``: a posture in the middle half of the limits and the pose of a nearby one."""
    rng = np.random.default_rng(seed)
    lo, hi = arm.qlim.T
    qa = lo + (hi - lo) * rng.uniform(0.3, 0.7, arm.n)
    qb = np.clip(qa + rng.uniform(-reach, reach, arm.n), lo + 0.25 * (hi - lo), hi - 0.25 * (hi - lo))
    return qa, arm.pose(qa), arm.pose(qb)


def pose_errors(arm, q, T):
    """Position error over the arm's size and orientation error (rad), per sample."""
    Tq = arm.pose(q)
    dp = np.linalg.norm(Tq[:, :3, 3] - T[:, :3, 3], axis=1) / arm.scale
    dR = np.linalg.norm(armtraj.poses.rotvec(T[:, :3, :3] @ np.swapaxes(Tq[:, :3, :3], 1, 2)), axis=1)
    return dp, dR


@pytest.mark.parametrize("seed", SEEDS)
def test_task_to_joint_follows_random_pose_paths(panda, seed):
    qa, T0, Tf = problem(panda, seed)
    path = armtraj.pose_path(T0, Tf, armtraj.quintic([0.0], [1.0], tf=2.0))
    t = np.linspace(0.0, 2.0, 201)
    m = armtraj.task_to_joint(panda, path, t, q0=qa)
    T, V, A = path.evaluate(t)
    dp, dR = pose_errors(panda, m.pos, T)
    assert dp.max() <= 1e-9 and dR.max() <= 1e-9
    J = panda.geometric_jacobian(m.pos)
    size = np.abs(V).max() + np.abs(A).max()
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, m.vel), V, rtol=0, atol=1e-12 * size)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, m.acc) + panda.twist_bias(m.pos, m.vel), A,
                               rtol=0, atol=1e-10 * size)
    assert np.allclose(m.vel[[0, -1]], 0.0, atol=1e-12) and np.allclose(m.acc[[0, -1]], 0.0, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS[:3])
def test_the_rates_are_the_derivatives_of_the_positions(panda, seed):
    """q' and q'' against central differences of q(s) and q'(s) on the same path object."""
    qa, T0, Tf = problem(panda, seed)
    path = armtraj.joint_path(panda, armtraj.pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf=1.0)))
    assert isinstance(path, RedundantPath)
    s, h = np.linspace(0.05, 0.95, 37), 1e-5
    q, dq, ddq = path.evaluate(s)
    qp, dqp, _ = path.evaluate(s + h)
    qm, dqm, _ = path.evaluate(s - h)
    np.testing.assert_allclose((qp - qm) / (2 * h), dq, rtol=0, atol=1e-6 * np.abs(dq).max())
    np.testing.assert_allclose((dqp - dqm) / (2 * h), ddq, rtol=0, atol=1e-6 * np.abs(ddq).max())


def test_fk_of_the_result_matches_the_toolbox_panda(panda):
    rtb = pytest.importorskip("roboticstoolbox", reason="the Toolbox's Panda is the independent FK reference",
                              exc_type=ImportError)
    theirs = rtb.models.DH.Panda()
    ours = armtraj.models.panda(tool=theirs.tool.A)
    qa, _, _ = problem(ours, 7)
    T0 = ours.pose(qa)
    Tf = T0.copy()
    Tf[:3, 3] += [0.08, -0.05, 0.06]
    Tf[:3, :3] = rotation_from_rotvec([0.1, 0.2, -0.15]) @ T0[:3, :3]
    path = armtraj.pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf=1.5))
    t = np.linspace(0.0, 1.5, 31)
    m = armtraj.task_to_joint(ours, path, t, q0=qa)
    theirs_T = np.stack([theirs.fkine(q).A for q in m.pos])
    np.testing.assert_allclose(theirs_T, path(t), rtol=0, atol=1e-9 * ours.scale)


def test_the_urdf_panda_gives_the_same_joint_motion(panda):
    """Franka's URDF read by from_urdf is the same arm (pose and limits): the same weighted J^+ motion.

    With the plain J^+ (gain 0): the null-space speed weighs translation by the arm's size, which the
    two robots estimate differently (1.32 m from the URDF's origins, 1.39 m from the DH table).
    """
    from pathlib import Path

    from armtraj.robot import from_urdf

    urdf = from_urdf(Path(__file__).parent.parent / "data" / "urdf" / "panda.urdf", tip="panda_link8")
    qa, T0, Tf = problem(panda, 2)
    path = armtraj.pose_path(T0, Tf, armtraj.quintic([0.0], [1.0], tf=1.0))
    t = np.linspace(0.0, 1.0, 41)
    plain = Redundancy(gain=0.0)
    ours, theirs = (armtraj.task_to_joint(arm, path, t, q0=qa, redundancy=plain) for arm in (panda, urdf))
    for a, b in ((ours.pos, theirs.pos), (ours.vel, theirs.vel), (ours.acc, theirs.acc)):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-9 * max(1.0, np.abs(a).max()))


def test_a_seven_joint_dh_arm_of_our_own(panda):
    """An iiwa-like S-R-S arm from standard DH rows (not the Panda): pose followed, limits kept, timed within limits."""
    half = np.pi / 2
    rows = [armtraj.Revolute(d=d, alpha=al, qlim=(-lim, lim)) for d, al, lim in
            ((0.34, -half, 2.9), (0.0, half, 2.0), (0.4, half, 2.9), (0.0, -half, 2.0), (0.4, -half, 2.9),
             (0.0, half, 2.0), (0.126, 0.0, 3.0))]
    arm = armtraj.from_dh(rows, name="srs7")
    vmax, amax = np.full(7, 1.5), np.full(7, 5.0)
    qa, T0, Tf = problem(arm, 11)
    path = armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0]))
    jp = armtraj.joint_path(arm, path)
    s = np.linspace(0.0, 1.0, 201)
    q = jp(s)
    dp, dR = pose_errors(arm, q, path(s))
    assert dp.max() <= 1e-9 and dR.max() <= 1e-9
    assert np.all(q >= arm.qlim[:, 0]) and np.all(q <= arm.qlim[:, 1])
    timed = armtraj.time_optimal(jp, vmax, amax)
    _, qd, qdd = timed.evaluate(np.linspace(timed.t0, timed.tf, 2001))
    assert np.all(np.abs(qd) <= 1.5 * (1 + 1e-6)) and np.all(np.abs(qdd) <= 5.0 * (1 + 1e-6))


@pytest.mark.parametrize("seed", SEEDS)
def test_the_motion_is_continuous(panda, seed):
    """No jump between samples beyond what the joint speed allows (a branch jump would be ~1 rad)."""
    qa, T0, Tf = problem(panda, seed, reach=0.4)
    path = armtraj.pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf=3.0))
    t = np.linspace(0.0, 3.0, 301)
    m = armtraj.task_to_joint(panda, path, t, q0=qa)
    step = np.abs(np.diff(m.pos, axis=0))
    speed = np.maximum(np.abs(m.vel[:-1]), np.abs(m.vel[1:]))
    assert np.all(step <= 1.05 * speed * np.diff(t)[:, None] + 0.5 * np.abs(m.acc).max() * np.diff(t)[:, None] ** 2)


@pytest.mark.parametrize("seed", SEEDS)
def test_the_null_space_term_lowers_h(panda, seed):
    """Same start, same path: h descends faster at every sample, and averages lower, than with the plain J^+."""
    qa, T0, Tf = problem(panda, seed)
    rng = np.random.default_rng(100 + seed)
    lo, hi = panda.qlim.T
    start = np.clip(qa + rng.uniform(-0.6, 0.6, 7) * (hi - lo) / 4, lo + 0.1, hi - 0.1)  # off the rest posture
    path = armtraj.pose_path(panda.pose(start), Tf, armtraj.cubic([0.0], [1.0], tf=1.0))
    s = np.linspace(0.0, 1.0, 51)
    with_null = redundant_path(panda, path, q0=start)
    plain = redundant_path(panda, path, q0=start, redundancy=Redundancy(gain=0.0))
    pref = Redundancy().checked(panda)
    h_null, h_plain = pref.h(with_null(s)), pref.h(plain(s))
    assert h_null[0] == pytest.approx(h_plain[0], rel=1e-12)
    assert h_null[1:].mean() < h_plain[1:].mean() and h_null[-1] < h_plain[-1] * (1 + 1e-3)
    # at the same posture, dh/ds = grad h . q' is lower with the null-space term (N M is positive semidefinite)
    q, _, _ = with_null.evaluate(s)
    V = path.evaluate(s)[1]
    grad = pref.descent(q)[0] / pref.rho ** 2
    rate_null = np.sum(grad * with_null.rate_map.rates(q, V), axis=1)
    rate_plain = np.sum(grad * plain.rate_map.rates(q, V), axis=1)
    assert np.all(rate_null <= rate_plain + 1e-12 * np.abs(rate_plain).max())
    assert np.mean(rate_plain - rate_null) > 1e-3 * np.abs(rate_plain).max()


def test_a_rest_posture_pulls_the_arm_toward_it(panda):
    qa, T0, Tf = problem(panda, 3)
    path = armtraj.pose_path(T0, Tf, armtraj.cubic([0.0], [1.0], tf=1.0))
    far = qa + np.array([0.6, 0.0, -0.6, 0.0, 0.6, 0.0, 0.6])
    pulled = redundant_path(panda, path, q0=qa, redundancy=Redundancy(rest=far, limit_weight=0.0, gain=10.0))
    plain = redundant_path(panda, path, q0=qa, redundancy=Redundancy(gain=0.0))
    assert np.linalg.norm(pulled(1.0) - far) < np.linalg.norm(plain(1.0) - far)


@pytest.mark.parametrize("seed", SEEDS)
def test_position_limits_hold(panda, seed):
    qa, T0, Tf = problem(panda, seed, reach=0.5)
    path = armtraj.joint_path(panda, armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0])))
    q = path(np.linspace(0.0, 1.0, 1001))
    lo, hi = panda.qlim.T
    assert np.all(q >= lo) and np.all(q <= hi)


def test_a_path_that_leaves_the_limits_is_refused_naming_joint_sample_and_amount(panda):
    """The plain J^+ path, then a limit put halfway along the joint that moves most (its range, so J^+, unchanged)."""
    qa, T0, Tf = problem(panda, 1)
    path = armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0]))
    plain = Redundancy(gain=0.0)
    t = np.linspace(0.0, 1.0, 65)
    q = armtraj.task_to_joint(panda, path, t, q0=qa, redundancy=plain).pos
    lo, hi = panda.qlim.T
    j = int(np.argmax(np.abs(q[-1] - q[0])))
    mid, rho = 0.5 * (q[0, j] + q[-1, j]), hi[j] - lo[j]
    lo_j, hi_j = (mid, mid + rho) if q[-1, j] < q[0, j] else (mid - rho, mid)
    tight = panda.with_limits(q_min=np.where(np.arange(7) == j, lo_j, lo), q_max=np.where(np.arange(7) == j, hi_j, hi))
    side = "q_min" if q[-1, j] < q[0, j] else "q_max"
    with pytest.raises(ValueError, match=rf"joint {j} .* leaves its position limits at s = .* \(sample \d+\): "
                                         rf"q = .*, .* beyond {side} = "):
        armtraj.task_to_joint(tight, path, t, q0=qa, redundancy=plain)


@pytest.mark.parametrize("seed", SEEDS[:3])
def test_time_optimal_along_the_redundant_path_keeps_its_limits(panda, seed):
    qa, T0, Tf = problem(panda, seed)
    path = armtraj.joint_path(panda, armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0])))
    lim = panda.limits
    timed = armtraj.time_optimal(path, lim.vmax, lim.amax)
    t = np.linspace(timed.t0, timed.tf, 4001)
    q, qd, qdd = timed.evaluate(t)
    assert np.all(np.abs(qd) <= lim.vmax * (1 + 1e-6)) and np.all(np.abs(qdd) <= lim.amax * (1 + 1e-6))
    assert np.max(np.abs(qd) / lim.vmax) > 0.5 or np.max(np.abs(qdd) / lim.amax) > 0.99  # a limit binds
    np.testing.assert_allclose(q[[0, -1]], path([0.0, 1.0]), rtol=0, atol=1e-9)


def test_the_joint_path_does_not_depend_on_the_timing(panda):
    """The null-space motion is per unit of path travelled: two timings give the same postures along the path."""
    qa, T0, Tf = problem(panda, 4)
    a = armtraj.joint_path(panda, armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0])))
    timing = armtraj.cubic([0.0], [1.0], tf=1.0)
    b = armtraj.task_to_joint(panda, armtraj.pose_path(T0, Tf, timing), np.linspace(0.0, 1.0, 41))
    np.testing.assert_allclose(b.pos, a(timing(np.linspace(0.0, 1.0, 41))[:, 0]), rtol=0, atol=1e-6)


def test_bad_input_is_refused_naming_the_argument(panda):
    qa, T0, Tf = problem(panda, 0)
    path = armtraj.pose_path(T0, Tf, armtraj.straight_path([0.0], [1.0]))
    with pytest.raises(ValueError, match=r"redundancy.gain must be a finite number >= 0"):
        armtraj.joint_path(panda, path, redundancy=Redundancy(gain=-1.0))
    with pytest.raises(ValueError, match=r"redundancy.rest"):
        armtraj.joint_path(panda, path, redundancy=Redundancy(rest=[0.0, 1.0]))
    with pytest.raises(ValueError, match=r"redundancy must be an armtraj.mapping.Redundancy"):
        armtraj.joint_path(panda, path, redundancy={"gain": 1.0})
    with pytest.raises(ValueError, match=r"elbow = 'up' .* pass elbow=None"):
        armtraj.joint_path(panda, path, elbow="up")
    with pytest.raises(ValueError, match=r"redundancy resolves an arm with more than 6 joints"):
        armtraj.task_to_joint(armtraj.models.ur5(), path, [0.0, 1.0], redundancy=Redundancy())
    with pytest.raises(ValueError, match=r"redundancy resolves an arm with more than 6 joints"):
        armtraj.joint_path(armtraj.models.ur5(), path, redundancy=Redundancy())
    with pytest.raises(ValueError, match=r"pose_path must be an armtraj.PosePath"):
        redundant_path(panda, "line")
    with pytest.raises(ValueError, match=r"q0 must be .*\(7,\)"):
        armtraj.task_to_joint(panda, path, [0.0, 1.0], q0=[0.0, 1.0])



def test_a_line_out_of_reach_is_refused_with_where_it_fails():
    """A tool line of the URDF Panda that runs toward its stretched elbow past what the arm can follow: the
    error says where along the path and why (never a "must be finite" from inside the integration)."""
    from armtraj.paper import real_arms

    arm = real_arms.panda()
    path = armtraj.pose_path(real_arms.tool_pose((0.35, 0.0, 0.4)), real_arms.tool_pose((0.76, 0.0, 0.4)),
                             armtraj.straight_path([0.0], [1.0]))
    with pytest.raises(ValueError, match=r"grow without bound between s = ") as info:
        armtraj.joint_path(arm, path)
    message = str(info.value)
    assert "must be finite" not in message and "panda_joint" in message
    s = float(message.split("between s = ")[1].split()[0])
    assert 0.5 < s < 1.0
