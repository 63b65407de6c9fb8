"""time_optimal(limits=...): a robot's rate limits, and its position range held along the path (armtraj.timing.path_limits).

References: the explicit-limit solve (the same problem, typed in), and the path's positions on dense samples.
"""

import numpy as np
import pytest

import armtraj
from armtraj.timing import joint_path, straight_path, time_optimal


def random_spline(rng, n, m=5):
    pts = rng.uniform(-1.0, 1.0, (m, n))
    h = 1.0 / (m - 1)
    return armtraj.spline_through(np.linspace(0.0, 1.0, m), pts, v0=(pts[1] - pts[0]) / h, vf=(pts[-1] - pts[-2]) / h)


def dense_range(path, n=200001):
    s = np.linspace(path.t0, path.tf, n)
    q = path(s)
    return s, q, q.min(axis=0), q.max(axis=0)


@pytest.mark.parametrize("seed", range(3))
def test_limits_give_the_same_motion_as_the_same_limits_typed_in(seed):
    rng = np.random.default_rng(seed)
    n = 6
    path = random_spline(rng, n)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)
    lim = armtraj.Limits(vmax=vmax, amax=amax)
    typed, given = time_optimal(path, vmax, amax, n_grid=100), time_optimal(path, limits=lim, n_grid=100)
    assert given.tf == typed.tf and np.array_equal(given.x, typed.x)
    # an explicit limit overrides the one in limits
    assert time_optimal(path, vmax / 2, limits=lim, n_grid=100).tf > typed.tf
    assert time_optimal(path, vmax, amax, limits=armtraj.Limits(vmax=1e-3 * vmax, amax=amax), n_grid=100).tf == typed.tf


def test_rate_limits_known_nowhere_are_refused_saying_which_and_how_to_give_them():
    ur5 = armtraj.models.ur5()  # UR publishes no acceleration limit
    path = straight_path(np.zeros(6), np.full(6, 0.5))
    with pytest.raises(ValueError, match=r"needs joint acceleration limits: amax is None and limits.amax is None .*"
                                         r"robot.limits.replace\(amax=...\)"):
        time_optimal(path, limits=ur5.limits)
    with pytest.raises(ValueError, match="needs joint velocity limits: vmax is None and limits is None"):
        time_optimal(path, amax=1.0)
    timed = time_optimal(path, limits=ur5.limits.replace(amax=4.0), n_grid=50)
    rv, ra = timed.limit_ratios(timed.sample(2001))
    assert rv.max() <= 1 + 1e-9 and ra.max() <= 1 + 1e-9
    with pytest.raises(ValueError, match="limits has 6 joints but the path has 3 axes"):
        time_optimal(straight_path([0.0] * 3, [1.0] * 3), limits=ur5.limits)
    with pytest.raises(ValueError, match="limits must be an armtraj.Limits"):
        time_optimal(path, 1.0, 1.0, limits={"vmax": 1.0})
    with pytest.raises(ValueError, match="on_limit must be 'raise'"):
        time_optimal(path, 1.0, 1.0, on_limit="warn")
    with pytest.raises(ValueError, match="on_limit='report' reports against limits=, which is None"):
        time_optimal(path, 1.0, 1.0, on_limit="report")  # no limits, no robot: nothing to report against


@pytest.mark.parametrize("seed", range(4))
def test_a_spline_that_overshoots_its_range_is_refused_with_where_and_how_much(seed):
    # the range just inside the spline's own extremes on one joint: the exact check finds the overshoot
    rng = np.random.default_rng(10 + seed)
    n = 3
    path = random_spline(rng, n)
    s, q, lo, hi = dense_range(path)
    j = int(rng.integers(n))
    excess = 1e-3 * (hi[j] - lo[j])
    q_max = np.full(n, np.inf)
    q_max[j] = hi[j] - excess
    lim = armtraj.Limits(q_min=np.full(n, -np.inf), q_max=q_max, vmax=1.0, amax=2.0)
    s_peak = s[np.argmax(q[:, j])]
    with pytest.raises(ValueError, match=rf"q{j + 1} \(axis {j}\) reaches .* above q_max .* by ") as err:
        time_optimal(path, limits=lim, n_grid=100)
    msg = str(err.value)
    assert "on_limit='report'" in msg and "move its points inside [q_min, q_max]" in msg
    said_s = float(msg.split(" at s = ")[1].split(",")[0])
    said_excess = float(msg.split(" by ")[1].split(" ")[0])
    assert abs(said_s - s_peak) <= 1e-4 and said_excess == pytest.approx(excess, rel=1e-3)
    # reported instead: the same motion as without position limits, the report in time
    timed = time_optimal(path, limits=lim, n_grid=100, on_limit="report")
    assert timed.tf == time_optimal(path, 1.0, 2.0, n_grid=100).tf
    report = timed.info["limit_report"]
    assert not report.ok and report.exact
    (bad,) = report.violations
    assert bad.axis == j and bad.excess == pytest.approx(excess, rel=1e-6)
    assert timed(bad.t_highest)[j] == pytest.approx(hi[j], rel=1e-9, abs=1e-12)
    assert all(0 <= a < b <= timed.tf for a, b in bad.intervals)


def test_a_path_inside_its_range_carries_a_clean_report():
    rng = np.random.default_rng(3)
    path = random_spline(rng, 6)
    _, _, lo, hi = dense_range(path)
    lim = armtraj.Limits(q_min=lo - 1e-6, q_max=hi + 1e-6, vmax=1.0, amax=2.0)
    timed = time_optimal(path, limits=lim, n_grid=100)
    assert timed.info["limit_report"].ok
    assert timed.tf == time_optimal(path, 1.0, 2.0, n_grid=100).tf


def test_a_path_through_ik_is_checked_on_samples():
    # the paper's articulated arm along a line: a joint range cut below the path's own is refused, sampled (not exact)
    arm = armtraj.articulated()
    path = joint_path(arm, straight_path([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5]))
    _, _, lo, hi = dense_range(path, 4097)
    q_max = hi.copy()
    q_max[0] = hi[0] - 0.01
    lim = armtraj.Limits(q_min=lo - 1.0, q_max=q_max, vmax=0.5, amax=0.5)
    with pytest.raises(ValueError, match=r"q1 \(axis 0\) reaches .* above q_max"):
        time_optimal(path, limits=lim, n_grid=100)
    timed = time_optimal(path, limits=lim, n_grid=100, on_limit="report")
    assert not timed.info["limit_report"].exact and not timed.info["limit_report"].ok


def test_a_joint_without_a_rate_limit_in_limits_is_not_bounded_by_it():
    # Limits' inf means no limit: the other joints bound the motion, as if that joint's limit were huge
    path = straight_path([0.0, 0.0], [1.0, 3.0])
    free = time_optimal(path, limits=armtraj.Limits(vmax=[1.0, np.inf], amax=[2.0, np.inf]), n_grid=50)
    assert free.tf == time_optimal(path, [1.0, 1e300], [2.0, 1e300], n_grid=50).tf
    assert free.tf < time_optimal(path, 1.0, 2.0, n_grid=50).tf
