"""armtraj.timing.path_limits: the limits time_optimal reads, and the path's positions against [q_min, q_max].

``resolve_limits`` takes explicit limits first, else the ``Limits``' (inf as the largest float), and the
position range where one bounds a joint; ``position_report`` of seeded paths equals dense samples of the path
(exactly for a piecewise polynomial trajectory, to the sampling's resolution otherwise): lowest, highest,
where, and the s-intervals outside the range; ``position_message`` names the joint, where and by how much;
``in_time`` maps every s through the given map. And the refusals.
"""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import armtraj
from timing_paths import KnotlessPath
from armtraj.limits import Limits
from armtraj.limits.hold import ON_LIMIT
from armtraj.timing import path_limits
from armtraj.timing.path_geometry import check_path



def test_resolve_limits_explicit_first_then_the_limits_and_the_range():
    lim = Limits(q_min=[-1.0, -np.inf], q_max=[1.0, np.inf], vmax=[2.0, np.inf], amax=[3.0, 4.0])
    v, a, bounds = path_limits.resolve_limits(lim, None, None, 2)
    np.testing.assert_array_equal(v, [2.0, np.finfo(float).max])
    np.testing.assert_array_equal(a, [3.0, 4.0])
    np.testing.assert_array_equal(bounds[0], [-1.0, -np.inf])
    np.testing.assert_array_equal(bounds[1], [1.0, np.inf])
    v, a, _ = path_limits.resolve_limits(lim, 0.5, [5.0, 6.0], 2)  # explicit first, a scalar broadcast
    np.testing.assert_array_equal(v, [0.5, 0.5])
    np.testing.assert_array_equal(a, [5.0, 6.0])
    assert path_limits.resolve_limits(None, 1.0, 1.0, 3)[2] is None
    assert path_limits.resolve_limits(Limits(vmax=[1.0], amax=[1.0]), None, None, 1)[2] is None
    with pytest.raises(ValueError, match="limits must be an armtraj.Limits"):
        path_limits.resolve_limits({"vmax": 1.0}, None, None, 2)
    with pytest.raises(ValueError, match="limits has 2 joints but the path has 3 axes"):
        path_limits.resolve_limits(lim, None, None, 3)
    with pytest.raises(ValueError, match="amax is None and limits is None"):
        path_limits.resolve_limits(None, 1.0, None, 2)
    with pytest.raises(ValueError, match=r"vmax is None and limits.vmax is None"):
        path_limits.resolve_limits(Limits(amax=[1.0, 1.0]), None, None, 2)


def test_check_on_limit_accepts_raise_and_report_only():
    lim = Limits(vmax=[1.0, 1.0])
    assert [path_limits.check_on_limit(x, lim) for x in ON_LIMIT] == ["raise", "report"]
    for bad in ("warn", None, 1):
        with pytest.raises(ValueError, match=r"on_limit must be 'raise' \(refuse a path that leaves \[q_min, q_max\]\)"):
            path_limits.check_on_limit(bad, lim)
    assert path_limits.check_on_limit("raise", None) == "raise"  # the default needs no limits
    with pytest.raises(ValueError, match="on_limit='report' reports against limits=, which is None"):
        path_limits.check_on_limit("report", None)  # a report asked for, against nothing: not silently none


def _dense(path, s0, sf, n=200001):
    s = np.linspace(s0, sf, n)
    return s, np.asarray(path(s), dtype=float)


def _outside(s, q, lo, hi):
    """The s-intervals where q leaves [lo, hi] on the dense samples, as (start, end) pairs."""
    out = (q < lo) | (q > hi)
    edges = np.flatnonzero(np.diff(out.astype(int)))
    starts = list(s[edges[out[edges + 1]] + 1]) if edges.size else []
    ends = list(s[edges[~out[edges + 1]]]) if edges.size else []
    if out[0]:
        starts.insert(0, s[0])
    if out[-1]:
        ends.append(s[-1])
    return list(zip(starts, ends))


@pytest.mark.parametrize("polynomial", [True, False])
@pytest.mark.parametrize("seed", range(3))
def test_position_report_equals_dense_samples(polynomial, seed):
    rng = np.random.default_rng(seed)
    m, n = 5, 2
    times = np.linspace(0.0, 2.0, m)
    pts = rng.uniform(-1.0, 1.0, (m, n))
    if polynomial:
        path = armtraj.spline_through(times, pts)
        f = lambda s: path.evaluate(s)[0]  # noqa: E731
    else:
        sp = CubicSpline(times, pts)
        path, f = check_path(KnotlessPath(sp))[0], sp
    s, q = _dense(f, 0.0, 2.0)
    lo, hi = np.array([-0.6, -np.inf]), np.array([0.6, 0.8])
    report = path_limits.position_report(path, 0.0, 2.0, (lo, hi))
    assert report.exact == polynomial
    res = 1e-9 if polynomial else 1e-5  # the sampled check: 4097 samples over the range
    for c in report.positions:
        j = c.axis
        assert c.lowest == pytest.approx(q[:, j].min(), abs=res)
        assert c.highest == pytest.approx(q[:, j].max(), abs=res)
        if polynomial:  # the closed-form extrema: no dense sample beyond them
            assert c.lowest <= q[:, j].min() + 1e-12 and c.highest >= q[:, j].max() - 1e-12
        assert f(c.t_lowest)[j] == pytest.approx(c.lowest, abs=1e-12)
        assert f(c.t_highest)[j] == pytest.approx(c.highest, abs=1e-12)
        want = _outside(s, q[:, j], lo[j], hi[j])
        assert len(c.intervals) == len(want)
        for (a, b), (wa, wb) in zip(c.intervals, want):
            assert a == pytest.approx(wa, abs=1e-3) and b == pytest.approx(wb, abs=1e-3)
    assert report.ok == (not any(_outside(s, q[:, j], lo[j], hi[j]) for j in range(n)))


def test_position_message_names_the_joint_where_and_by_how_much():
    path = armtraj.spline_through(np.array([0.0, 1.0, 2.0]), np.array([[0.0], [1.0], [0.0]]))
    report = path_limits.position_report(path, 0.0, 2.0, (np.array([-1.0]), np.array([0.75])))
    (c,) = report.violations
    q = path.evaluate(np.linspace(0.0, 2.0, 20001))[0][:, 0]
    assert c.excess == pytest.approx(q.max() - 0.75, rel=1e-6)
    msg = path_limits.position_message(report)
    assert msg.startswith("time_optimal: the path leaves the position limits")
    assert f"reaches {c.highest:.6g} at s = {c.t_highest:.6g}, above q_max = 0.75 by {c.excess:.4g}" in msg
    assert "on_limit='report'" in msg


def test_in_time_maps_every_s():
    path = armtraj.spline_through(np.array([0.0, 1.0, 2.0]), np.array([[0.0], [1.0], [0.0]]))
    report = path_limits.position_report(path, 0.0, 2.0, (np.array([-1.0]), np.array([0.75])))
    timed = path_limits.in_time(report, lambda s: 3.0 * np.asarray(s) + 1.0)
    (a,), (b,) = report.positions, timed.positions
    assert (b.t_lowest, b.t_highest) == (3.0 * a.t_lowest + 1.0, 3.0 * a.t_highest + 1.0)
    assert b.intervals == tuple((3.0 * x + 1.0, 3.0 * y + 1.0) for x, y in a.intervals)
    assert (b.lowest, b.highest, b.q_min, b.q_max) == (a.lowest, a.highest, a.q_min, a.q_max)
    assert timed.exact == report.exact


def test_in_time_maps_all_axes_in_one_call_each_s_to_its_own_axis_and_interval():
    # axis 0 inside its range, axis 1 above it once, axis 2 above it twice: spans of different counts per axis
    s = np.linspace(0.0, 4.0, 5)
    pts = np.array([[0.0, 0.0, 0.0], [0.2, 1.0, 1.0], [0.1, 0.5, 0.0], [0.3, 0.2, 1.0], [0.0, 0.0, 0.0]])
    path = armtraj.spline_through(s, pts)
    report = path_limits.position_report(path, 0.0, 4.0, (np.full(3, -2.0), np.full(3, 0.75)))
    assert [len(c.intervals) for c in report.positions] == [0, 1, 2]
    calls = []

    def time_at(s):
        calls.append(np.array(s))
        return np.exp(np.asarray(s))  # one to one, no two s give one time

    timed = path_limits.in_time(report, time_at)
    assert len(calls) == 1 and calls[0].shape == (3 * 2 + 2 * 3,)
    for a, b in zip(report.positions, timed.positions):
        assert (b.t_lowest, b.t_highest) == (np.exp(a.t_lowest), np.exp(a.t_highest))
        assert b.intervals == tuple((np.exp(x), np.exp(y)) for x, y in a.intervals)
        assert all(type(v) is float for v in (b.t_lowest, b.t_highest, *np.ravel(b.intervals).tolist()))


def test_time_optimal_reports_each_s_at_the_time_the_motion_passes_it_alone():
    # the report's times from one batched time_at equal time_at of each s on its own
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 5), np.array([[0.0, 0.0], [0.9, -0.2], [0.1, -0.9],
                                                                       [0.8, 0.3], [0.0, 0.0]]))
    lim = Limits(q_min=[-0.5, -0.5], q_max=[0.5, 0.5], vmax=[1.0, 2.0], amax=[3.0, 4.0])
    timed = armtraj.time_optimal(path, limits=lim, on_limit="report", n_grid=101)
    report = timed.info["limit_report"]
    assert not report.ok
    inner = path_limits.position_report(*check_path(path)[:3], (lim.q_min, lim.q_max))
    one = lambda s: float(timed.time_at(np.array([s]))[0])
    for a, b in zip(inner.positions, report.positions):
        assert (b.t_lowest, b.t_highest) == (one(a.t_lowest), one(a.t_highest))
        assert b.intervals == tuple((one(x), one(y)) for x, y in a.intervals)


# --- a zero limit on a joint the path holds still (MoveIt's testIrrelevantZeroMaxAccelerations) ---------------


def _with_still_joints(rng, kind):
    """Random waypoints of 3-5 joints with one or two held at a constant, blended (``kind``) or splined."""
    n, m = int(rng.integers(3, 6)), int(rng.integers(3, 8))
    pts = rng.uniform(-1.0, 1.0, (m, n)).cumsum(axis=0)
    still = np.zeros(n, dtype=bool)
    still[rng.choice(n, int(rng.integers(1, 3)), replace=False)] = True
    pts[:, still] = rng.uniform(-2.0, 2.0, int(still.sum()))
    if kind == "spline":
        return armtraj.spline_through(np.arange(m, dtype=float), pts), pts, still
    return armtraj.blend_through(pts, 0.1, kind=kind), pts, still


@pytest.mark.parametrize("kind", ["circular", "smooth", "spline"])
@pytest.mark.parametrize("seed", range(3))
def test_a_zero_limit_on_a_still_joint_is_no_limit_on_it(kind, seed):
    rng = np.random.default_rng(90 + seed)
    path, pts, still = _with_still_joints(rng, kind)
    n = still.size
    np.testing.assert_array_equal(path_limits.still_axes(path, path.t0, path.tf), still)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 5.0, n)
    ref = armtraj.time_optimal(path, vmax, amax, n_grid=150)
    zv, za = np.where(still, 0.0, vmax), np.where(still, 0.0, amax)
    for v, a in ((vmax, za), (zv, amax), (zv, za)):
        timed = armtraj.time_optimal(path, v, a, n_grid=150)
        assert timed.tf == ref.tf  # the still joint's rows are zero whatever its limit: the same motion
        np.testing.assert_array_equal(timed.x, ref.x)
        np.testing.assert_array_equal(timed.amax, np.where(a == 0, np.finfo(float).max, a))
    # the motion: the still joints stay where they are, the others within their limits, at rest at the end
    t = np.linspace(0.0, timed.tf, 4001)
    q, qd, qdd = timed.evaluate(t)
    assert np.all(q[:, still] == pts[0, still]) and np.all(qd[:, still] == 0) and np.all(qdd[:, still] == 0)
    assert np.all(np.abs(qd[:, ~still]) <= vmax[~still] * (1 + 1e-9))
    assert np.all(np.abs(qdd[:, ~still]) <= amax[~still] * (1 + 1e-9))
    np.testing.assert_allclose(q[-1], pts[-1], rtol=0, atol=1e-9 * np.abs(pts).max())
    np.testing.assert_allclose(qd[-1], 0.0, atol=1e-9 * vmax.max())


def test_a_zero_limit_on_a_moving_joint_is_refused_naming_it():
    path, _, still = _with_still_joints(np.random.default_rng(7), "circular")
    moving = int(np.flatnonzero(~still)[0])
    for name in ("vmax", "amax"):
        lim = {"vmax": np.ones(still.size), "amax": np.ones(still.size)}
        lim[name][moving] = 0.0
        with pytest.raises(ValueError, match=rf"{name} must be > 0 on every axis that moves .* the path moves axis "
                                             rf"{moving} "):
            armtraj.time_optimal(path, lim["vmax"], lim["amax"], n_grid=50)
    with pytest.raises(ValueError, match="amax must be > 0 on every axis that moves"):
        armtraj.time_optimal(path, 1.0, 0.0, n_grid=50)  # a scalar 0: every joint, and some move
    with pytest.raises(ValueError, match="amax must be > 0"):
        armtraj.time_optimal(path, 1.0, -np.ones(still.size), n_grid=50)  # negative: never
