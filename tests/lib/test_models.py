"""The well-known arms: the Robotics Toolbox's DH models entry by entry, and numeric IK round trips on every model.

The Toolbox comparison is opt-in (it lives in requirements-bench.txt): those
tests skip, saying so, when ``roboticstoolbox`` is not importable.
"""

import numpy as np
import pytest

from armtraj import models
from armtraj.kinematics import Manipulator
from armtraj.poses import rotvec

RTB_MISSING = (
    "Robotics Toolbox for Python (roboticstoolbox) is not importable: this cross-validation is opt-in, "
    "run `pip install -r requirements-bench.txt` to enable it"
)
RTB_NAMES = {"puma560": "Puma560", "ur5": "UR5", "kr5": "KR5", "irb140": "IRB140", "cobra600": "Cobra600",
             "planar2": "Planar2"}


@pytest.fixture(scope="module")
def rtb():
    return pytest.importorskip("roboticstoolbox", reason=RTB_MISSING, exc_type=ImportError)


def configurations(robot, m, seed):
    rng = np.random.default_rng(seed)
    lim = robot.qlim.copy()
    free = ~np.isfinite(lim)
    lim[free] = np.where(lim[free] < 0, -np.pi, np.pi)
    return rng.uniform(lim[:, 0], lim[:, 1], (m, robot.n))


@pytest.mark.parametrize("name", sorted(RTB_NAMES))
def test_model_matches_toolbox(rtb, name):
    ours = models.ALL[name]()
    theirs = getattr(rtb.models.DH, RTB_NAMES[name])()
    assert theirs.n == ours.n
    lim = np.array([[np.nan, np.nan] if l.qlim is None else l.qlim for l in theirs.links], dtype=float)
    np.testing.assert_allclose(np.where(np.isnan(lim), np.inf * np.sign([-1, 1]), lim), ours.qlim)
    for q in configurations(ours, 25, seed=11):
        T = theirs.fkine(q).A
        np.testing.assert_allclose(ours.pose(q), T, rtol=0, atol=1e-13 * ours.scale)
        np.testing.assert_allclose(ours.geometric_jacobian(q), theirs.jacob0(q), rtol=0, atol=1e-13 * ours.scale)


@pytest.mark.parametrize("name", sorted(models.ALL))
def test_numeric_ik_round_trip_on_every_model(name):
    robot = models.ALL[name]()
    q = configurations(robot, 60, seed=5)
    T = robot.pose(q)
    if robot.n >= 6:
        sol, ok = robot.ik_pose(T, return_mask=True)
        got = robot.pose(sol[ok])
        err_p = np.linalg.norm(got[:, :3, 3] - T[ok, :3, 3], axis=-1)
        err_a = np.linalg.norm(rotvec(got[:, :3, :3] @ np.swapaxes(T[ok, :3, :3], 1, 2)), axis=-1)
        assert err_p.max() <= 1e-9 * robot.scale and err_a.max() <= 1e-9
    else:
        x = T[:, :3, 3]
        sol, ok = robot.ik_numeric(x, return_mask=True)
        np.testing.assert_allclose(robot.fk(sol[ok]), x[ok], rtol=0, atol=1e-9 * robot.scale)
    assert ok.mean() >= 0.95, f"{name}: solved {ok.mean():.0%} of reachable targets"
    lo, hi = robot.qlim.T
    assert np.all((sol[ok] >= lo) & (sol[ok] <= hi)), "solutions must respect qlim"


def test_paper_arms_are_models():
    for name in ("articulated", "cartesian"):
        arm = models.ALL[name]()
        assert isinstance(arm, Manipulator) and arm.kind == name and arm.lengths == (0.3, 0.3, 0.3)


@pytest.mark.parametrize("name", ["puma560", "ur5"])
def test_scaled_model_gives_scaled_pose_and_same_ik(name):
    robot = models.ALL[name]()
    q = configurations(robot, 20, seed=2)
    T = robot.pose(q)
    for k in (1e-3, 1e3):
        from armtraj.robot import Revolute, from_dh

        big = from_dh([Revolute(d=r.d * k, a=r.a * k, alpha=r.alpha, offset=r.offset, qlim=r.qlim) for r in robot.rows])
        Tk = big.pose(q)
        np.testing.assert_allclose(Tk[:, :3, 3], k * T[:, :3, 3], rtol=0, atol=1e-12 * big.scale)
        np.testing.assert_allclose(Tk[:, :3, :3], T[:, :3, :3], atol=1e-13)
        sol, ok = robot.ik_pose(T, return_mask=True)
        solk, okk = big.ik_pose(Tk, return_mask=True)
        np.testing.assert_array_equal(ok, okk)
        np.testing.assert_allclose(solk[okk], sol[ok], atol=1e-7)
