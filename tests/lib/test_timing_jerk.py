"""time_optimal_jerk: jerk-limited timing along a path (issue 21, item 2).

Every motion is checked for its end states (at rest on the path's ends), its
velocity, acceleration and jerk against the limits on dense samples and at both
sides of every breakpoint (and its rigorous per-piece bounds), and its continuity
in q, qd, qdd at every breakpoint of its time law.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.interpolate import PPoly

import armtraj
from armtraj.blend import blend_through
from armtraj.timing.jerk import time_optimal_jerk

RTOL = 1e-9


def _line(p0, pf) -> PPoly:
    """The straight joint line p0 -> pf, s in [0, 1]."""
    return PPoly(np.stack([pf - p0, p0])[:, None, :], [0.0, 1.0])


def _spline(rng, n: int, m: int):
    return armtraj.spline_through(np.cumsum(rng.uniform(0.5, 1.5, m)) - 0.5, rng.normal(size=(m, n)))


def _check_motion(traj, path, vmax, amax, jmax):
    """End states, limits between samples and at every breakpoint's two sides, continuity; the peak ratios."""
    p = armtraj.as_path(path)
    q0, qf = p.evaluate(p.t0)[0], p.evaluate(p.tf)[0]
    size = np.abs(np.stack([q0, qf])).max()  # relative: the path's own scale
    for t, q_end in ((0.0, q0), (traj.tf, qf)):
        q, qd, qdd = traj.evaluate(t)
        np.testing.assert_allclose(q, q_end, rtol=0, atol=RTOL * size)
        assert np.all(np.abs(qd) <= RTOL * vmax) and np.all(np.abs(qdd) <= RTOL * amax)
    bp = traj.breakpoints
    left = np.nextafter(bp[1:], -np.inf)
    t = np.concatenate([np.linspace(0.0, traj.tf, 20001), bp, left])
    q, qd, qdd = traj.evaluate(t)
    jerk = traj.jerk(t)
    ratios = [np.abs(v / lim).max() for v, lim in ((qd, vmax), (qdd, amax), (jerk, jmax))]
    assert max(ratios) <= 1 + RTOL, ratios
    assert np.all(traj.peak_bounds() <= 1 + RTOL) and np.all(traj.info["peak_bounds"] <= 1 + RTOL)
    # the bounds are upper bounds of the sampled peaks
    assert np.all(np.array(ratios) <= traj.peak_bounds() * (1 + RTOL))
    # continuity of q, qd, qdd at every interior breakpoint of the time law
    inner = bp[1:-1]
    a = traj.evaluate(np.nextafter(inner, -np.inf))
    b = traj.evaluate(inner)
    for va, vb, scale in zip(a, b, (size, vmax, amax)):
        assert np.all(np.abs(va - vb) <= 1e-7 * scale), np.abs(va - vb).max()
    return ratios


def test_straight_line_against_the_scurve():
    """Along a line whose limits are proportional to its steps the S-curve is time-optimal: never beaten,
    matched within 1 % at a large jmax."""
    rng = np.random.default_rng(11)
    for _ in range(2):
        n = int(rng.integers(2, 8))
        p0, pf = rng.normal(size=n), rng.normal(size=n)
        d = np.abs(pf - p0)
        vmax, amax = rng.uniform(0.5, 2) * d, rng.uniform(1, 4) * d
        line = _line(p0, pf)
        t_free = armtraj.time_optimal(line, vmax, amax).duration
        for factor in (10.0, 1e3):
            jmax = factor * amax / t_free
            traj = time_optimal_jerk(line, vmax, amax, jmax)
            ref = armtraj.scurve(p0, pf, vmax, amax, jmax, sync="phase")
            assert ref.info["synchronization"] == "straight line"
            assert traj.duration >= ref.duration * (1 - 1e-6)  # the S-curve is optimal (TOPP-RA's grid: 1e-6)
            if factor == 1e3:
                assert traj.duration <= 1.01 * ref.duration
                assert traj.duration <= 1.01 * t_free
            _check_motion(traj, line, vmax, amax, jmax)


@pytest.mark.parametrize("seed", [3, 4])
def test_random_splines_hold_every_limit(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(2, 8)), int(rng.integers(3, 6))
    path = _spline(rng, n, m)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 4.0, n)
    t_free = armtraj.time_optimal(path, vmax, amax).duration
    jmax = rng.uniform(50, 200) * amax / t_free
    traj = time_optimal_jerk(path, vmax, amax, jmax)
    assert traj.info["path_source"] == "exact"
    assert traj.duration >= t_free * (1 - 1e-3)  # never faster than the jerk-unlimited optimum (its grid error)
    _check_motion(traj, path, vmax, amax, jmax)
    # some limit is reached (the exact rates at the pieces' ends): the motion is not needlessly slow
    assert traj.info["peak_values"].max() >= 1 - 1e-3


def test_duration_approaches_the_jerk_unlimited_one():
    """The ratio to the jerk-unlimited duration falls as jmax grows, on a line, a spline and a smooth blend."""
    rng = np.random.default_rng(7)
    n = 3
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 4.0, n)
    paths = {"line": _line(rng.normal(size=n), rng.normal(size=n)), "spline": _spline(rng, n, 4),
             "blend": blend_through(rng.normal(size=(5, n)), 0.2, kind="smooth")}
    for name, path in paths.items():
        t_free = armtraj.time_optimal(path, vmax, amax).duration
        ratios = [time_optimal_jerk(path, vmax, amax, f * amax / t_free).duration / t_free for f in (10, 100, 1e3)]
        assert all(b <= a for a, b in zip(ratios, ratios[1:])), (name, ratios)
        assert 1 - 1e-3 <= ratios[-1] <= 1.01, (name, ratios)


def _problem(kind: str, rng):
    """A seeded random problem of issue 21's goal: a line, a spline through 3-8 waypoints or a smooth blend
    (2-7 joints), limits drawn per joint."""
    n = int(rng.integers(2, 8))
    if kind == "line":
        path = _line(rng.normal(size=n), rng.normal(size=n))
    elif kind == "spline":
        path = _spline(rng, n, int(rng.integers(3, 9)))
    else:
        path = blend_through(rng.normal(size=(int(rng.integers(3, 9)), n)), 0.2, kind="smooth")
    return path, rng.uniform(0.5, 2.0, n), rng.uniform(1.0, 4.0, n)


@pytest.mark.parametrize("kind, seed", [("line", 31), ("spline", 32), ("spline", 33), ("spline", 34),
                                        ("blend", 35), ("blend", 36)])
def test_within_one_percent_of_the_jerk_unlimited_duration_at_a_large_jmax(kind, seed):
    """Issue 21's goal: at jmax = 1e3 amax / duration the jerk-limited duration is within 1 % of the
    jerk-unlimited one, and no limit is exceeded anywhere on the motion."""
    path, vmax, amax = _problem(kind, np.random.default_rng(seed))
    t_free = armtraj.time_optimal(path, vmax, amax).duration
    jmax = 1e3 * amax / t_free
    traj = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
    assert t_free * (1 - 1e-3) <= traj.duration <= 1.01 * t_free
    assert traj.info["jerk_unlimited_duration"] == pytest.approx(t_free, rel=1e-3)
    _check_motion(traj, path, vmax, amax, jmax)


def test_units_scale():
    """Space scaled by 3 and time stretched by 2: the same motion, 2 x longer."""
    rng = np.random.default_rng(9)
    times, pts = np.array([0.0, 1.0, 2.5]), rng.normal(size=(3, 2))
    vmax, amax, jmax = np.array([1.0, 1.5]), np.array([2.0, 3.0]), np.array([40.0, 60.0])
    base = time_optimal_jerk(armtraj.spline_through(times, pts), vmax, amax, jmax)
    c, k = 3.0, 2.0
    scaled = time_optimal_jerk(armtraj.spline_through(times, c * pts), c * vmax / k, c * amax / k**2,
                               c * jmax / k**3)
    assert scaled.duration == pytest.approx(k * base.duration, rel=1e-6)
    t = np.linspace(0, base.tf, 51)
    np.testing.assert_allclose(scaled(k * t * (scaled.tf / (k * base.tf))), c * base(t), atol=1e-5 * c)


def test_bad_input_is_refused_with_the_remedy():
    path = _line(np.zeros(2), np.ones(2))
    with pytest.raises(ValueError, match="jmax"):
        time_optimal_jerk(path, 1.0, 1.0, -1.0)
    with pytest.raises(ValueError, match="jmax must be given"):
        time_optimal_jerk(path, 1.0, 1.0, None)
    with pytest.raises(ValueError, match="sd0.*at rest"):
        time_optimal_jerk(path, 1.0, 1.0, 1.0, sd0=0.1)
    with pytest.raises(ValueError, match="vmax"):
        time_optimal_jerk(path, -1.0, 1.0, 1.0)
    # a circular blend: q'' jumps where the arc meets the line; refused naming the knot
    circ = blend_through([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.1)
    with pytest.raises(ValueError, match=r"q'' jumps at the knot s = .*kind=\"smooth\""):
        time_optimal_jerk(circ, 1.0, 1.0, 10.0)
    traj = time_optimal_jerk(path, 1.0, 1.0, 10.0)
    with pytest.raises(ValueError, match="t must lie in"):
        traj.evaluate(traj.tf * 1.01)


def test_time_optimal_takes_jmax_and_gives_the_jerk_limited_motion():
    """Issue 21's contract: armtraj.time_optimal(path, vmax, amax, jmax=...) is the jerk-limited timing."""
    import armtraj
    from armtraj.timing.jerk import time_optimal_jerk

    path = armtraj.spline_through([0.0, 1.0, 2.0], [[0.0, 0.5], [1.0, -0.5], [0.3, 0.2]])
    via = armtraj.time_optimal(path, 1.0, 2.0, jmax=20.0)
    direct = time_optimal_jerk(path, 1.0, 2.0, 20.0)
    assert via.tf == direct.tf and via.tf > armtraj.time_optimal(path, 1.0, 2.0).tf
    t = np.linspace(0.0, via.tf, 4001)
    assert np.array_equal(via.evaluate(t)[2], direct.evaluate(t)[2])
    with pytest.raises(ValueError, match="leave sd0 and sdf at 0"):
        armtraj.time_optimal(path, 1.0, 2.0, sd0=0.1, jmax=20.0)


@pytest.mark.parametrize("length", [1e-300, 1e-170, 1e90, 1e120])
def test_jerk_limited_timing_far_from_the_scale_of_one_is_timed_in_its_own_units(length):
    """A line of 1e90 at unit limits timed in an earlier version, then was refused (its law built in seconds
    overflowed: a line of 1e-300 had a path jerk of 1e450); it is timed in the problem's own units: within every
    limit, at rest on the end point, never faster than the jerk-unlimited line (the longer joint's trapezoid)."""
    path = armtraj.straight_path([0.0, 0.0], [length, -0.5 * length])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        timed = armtraj.time_optimal(path, 1.0, 1.0, jmax=10.0, n_grid=50)
        _check_motion(timed, path, np.ones(2), np.ones(2), np.full(2, 10.0))
    free = 2 * np.sqrt(length) if length <= 1.0 else length + 1.0
    assert timed.tf >= free * (1 - 1e-9) and timed.info["time_unit"] != 1.0


@pytest.mark.parametrize("seed", range(2))
def test_jerk_limited_timing_of_a_scaled_line_is_the_scaled_motion(seed):
    """Within the supported scale a line of length c at limits c vmax, c amax, c jmax is the unit line's motion."""
    c = 10.0 ** np.random.default_rng(seed).uniform(-50, 50)
    ref = armtraj.time_optimal(armtraj.straight_path([0.0], [1.0]), 1.0, 2.0, jmax=10.0, n_grid=50)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        timed = armtraj.time_optimal(armtraj.straight_path([0.0], [c]), c, 2.0 * c, jmax=10.0 * c, n_grid=50)
    assert timed.tf == pytest.approx(ref.tf, rel=1e-9)
    t = np.linspace(0.0, ref.tf, 501)
    np.testing.assert_allclose(timed(t) / c, ref(t), rtol=1e-9, atol=1e-12)


# --- the edges a new user meets -----------------------------------------------------------------------------


@pytest.mark.parametrize("factor", [1e3, 1e9])
def test_a_jerk_limit_far_above_amax_over_the_duration_approaches_the_jerk_unlimited_optimum(factor):
    """Issue 21's goal at 1e3 amax / T (within 1 %) and beyond (1e9: the window stays at TAU_MIN of the
    duration, 1e-6), the line ending at rest and never faster than the S-curve (time-optimal on a line)."""
    p0, pf = np.array([0.0, 0.3]), np.array([1.0, -0.5])
    line, vmax, amax = _line(p0, pf), np.array([1.0, 0.8]), np.array([2.0, 3.0])
    t_free = armtraj.time_optimal(line, vmax, amax).duration
    jmax = factor * amax / t_free
    traj = time_optimal_jerk(line, vmax, amax, jmax)
    _check_motion(traj, line, vmax, amax, jmax)
    ref = armtraj.scurve(p0, pf, vmax, amax, jmax, sync="phase")
    assert ref.duration * (1 - 1e-6) <= traj.duration <= 1.01 * t_free


@pytest.mark.parametrize("factor", [1e-1, 1e-6])
def test_a_tiny_jerk_limit_holds_every_limit_and_is_never_faster_than_the_scurve(factor):
    """jmax far below amax / T: the jerk binds alone; the motion holds it everywhere, ends at rest, and takes no
    less than the S-curve along the line (time-optimal), nor more than 1.3 times it (1.26: the average of a
    jerk-unlimited law is not the S-curve; at 0.1 it took 2.7 times before the acceleration limits were lowered
    to the peak reached, timing.jerk._lowered)."""
    p0, pf = np.array([0.0, 0.0]), np.array([1.0, -0.5])
    line, vmax, amax = _line(p0, pf), np.array([1.0, 1.0]), np.array([2.0, 2.0])
    jmax = factor * amax / armtraj.time_optimal(line, vmax, amax).duration
    traj = time_optimal_jerk(line, vmax, amax, jmax)
    _check_motion(traj, line, vmax, amax, jmax)
    ref = armtraj.scurve(p0, pf, vmax, amax, jmax, sync="phase").duration
    assert ref * (1 - 1e-6) <= traj.duration <= 1.3 * ref
    assert traj.info["peak_bounds"][2] == pytest.approx(1.0, abs=1e-3)  # the jerk is what binds


def test_a_jerk_limit_per_joint_holds_on_each_joint_and_binds_on_one():
    rng = np.random.default_rng(21)
    path = _spline(rng, 3, 4)
    vmax, amax = np.array([1.0, 1.5, 2.0]), np.array([2.0, 3.0, 4.0])
    jmax = np.array([5.0, 50.0, 500.0])
    traj = time_optimal_jerk(path, vmax, amax, jmax)
    _check_motion(traj, path, vmax, amax, jmax)
    t = np.linspace(0.0, traj.tf, 20001)
    per_joint = np.abs(traj.jerk(t)).max(axis=0) / jmax
    assert per_joint.max() >= 1 - 1e-2 and np.all(per_joint <= 1 + RTOL)
    # a scalar jmax is the same limit on every joint
    same = time_optimal_jerk(path, vmax, amax, 5.0)
    assert same.tf == time_optimal_jerk(path, vmax, amax, np.full(3, 5.0)).tf


@pytest.mark.parametrize("jmax, match", [
    (np.nan, r"jmax must not be NaN"), ([1.0, np.nan], r"jmax must not be NaN"),
    (np.inf, r"jmax must be finite, got inf: a jerk limit of inf is no jerk limit.*without jmax"),
    (-1.0, r"jmax must be > 0"), (0.0, r"jmax must be > 0"), ([1.0, -2.0], r"jmax must be > 0"),
    (True, r"jmax must be numeric \(numbers, not booleans\)"), ("10", r"jmax must be numeric, got str"),
    ([1.0, 2.0, 3.0], r"jmax must be a scalar or have shape \(2,\), got shape \(3,\)"),
    ([[1.0, 2.0]], r"jmax must be a scalar or have shape \(2,\), got shape \(1, 2\)"),
])
def test_a_bad_jerk_limit_is_a_value_error_naming_jmax(jmax, match):
    with pytest.raises(ValueError, match=match):
        armtraj.time_optimal(_line(np.zeros(2), np.ones(2)), 1.0, 1.0, jmax=jmax)


def test_a_path_that_does_not_move_is_refused_saying_so():
    """A zero-length line (a single waypoint repeated) has no path speed to choose: a ValueError, as without
    jmax; a single waypoint is refused by the path's own constructor."""
    with pytest.raises(ValueError, match="the path does not move"):
        armtraj.time_optimal(armtraj.straight_path([1.0, 2.0], [1.0, 2.0]), 1.0, 1.0, jmax=10.0)
    with pytest.raises(ValueError, match="at least 2 path points"):
        armtraj.spline_through([0.0], [[1.0, 2.0]])


def test_limits_with_an_unknown_jerk_limit_on_a_joint_hold_the_others():
    """A robot's limits with jmax = inf on a joint (no limit known there): that joint's jerk is free, the
    others' held; the position limits are checked on the path and reported at this motion's times."""
    path = _line(np.array([0.0, 0.0]), np.array([1.0, 0.5]))
    lim = armtraj.Limits(q_min=[-1.0, -1.0], q_max=[0.9, 1.0], vmax=[1.0, 1.0], amax=[2.0, 2.0],
                         jmax=[np.inf, 5.0])
    with pytest.raises(ValueError, match="leaves the position limits"):
        time_optimal_jerk(path, None, None, None, limits=lim)
    traj = time_optimal_jerk(path, None, None, None, limits=lim, on_limit="report")
    _check_motion(traj, path, np.ones(2), np.full(2, 2.0), np.array([np.finfo(float).max, 5.0]))
    report = traj.info["limit_report"]
    (c,) = report.violations
    assert c.axis == 0 and c.highest == pytest.approx(1.0)
    q_at = traj.evaluate(c.t_highest)[0]  # the report's time is this motion's: it is at the peak there
    assert q_at[0] == pytest.approx(1.0, rel=1e-9)


def _clamped_spline_problem(seed: int):
    """A spline_through (its ends clamped: ``q' = 0``, where no limit binds ``s''``), limits and a jerk limit a few
    times ``amax`` (per s), drawn from ``seed``."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 4))
    path = _spline(rng, n, int(rng.integers(3, 6)))
    vmax, amax = rng.uniform(0.5, 2, n), rng.uniform(1, 4, n)
    return path, vmax, amax, 10 ** rng.uniform(0, 3) * amax


@pytest.mark.parametrize("seed", [2, 6, 7])
def test_a_finer_grid_is_never_slower_by_more_than_the_grids_own_accuracy(seed):
    # helper C: on a clamped spline the jerk-unlimited law gains its speed within the first grid interval (its s''
    # grows with the grid), the window replayed that jump where q' is large as a jerk 20 times its limit, and the
    # motion took 2.72 s on 60 points, 3.94 s on 1000 (the jerk-unlimited one 1.97 -> 1.84 s)
    path, vmax, amax, jmax = _clamped_spline_problem(seed)
    coarse, fine = (time_optimal_jerk(path, vmax, amax, jmax, n_grid=n) for n in (60, 1000))
    for traj in (coarse, fine):
        _check_motion(traj, path, vmax, amax, jmax)
    accuracy = coarse.info["jerk_unlimited_duration"] / fine.info["jerk_unlimited_duration"]  # the grid's own
    assert accuracy >= 1.0
    assert fine.tf <= coarse.tf * accuracy, (fine.tf, coarse.tf, accuracy)


@pytest.mark.parametrize("seed", range(3))
def test_the_largest_value_over_ranges_is_the_loop_over_them(seed):
    # the local tightening's "seen" limits: per grid interval, the largest ratio of the time pieces whose window
    # reaches it, as a sparse table (the loop over the ranges took half the time of a blend at jmax = 1e-300)
    from armtraj.timing.jerk import _range_max

    rng = np.random.default_rng(seed)
    for _ in range(100):
        size, count = int(rng.integers(1, 300)), int(rng.integers(0, 60))
        i0 = rng.integers(0, size, count)
        i1 = np.minimum(size, i0 + rng.integers(1, size + 1, count))
        values = rng.uniform(0.0, 3.0, count)
        expected = np.zeros(size)
        for a, b, v in zip(i0, i1, values):
            expected[a:b] = np.maximum(expected[a:b], v)
        np.testing.assert_array_equal(_range_max(i0, i1, values, size), expected)


def test_a_clamped_spline_through_nine_waypoints_is_within_one_percent_at_a_large_jmax():
    # helper D (issue 21's goal): the jerk-unlimited law's spike of s'' at the clamped ends cost 1.96 % (the jerk
    # limit not binding: 0.913); capped at 128 times the middle's largest |s''|, within the goal
    points = [[-0.215, 0.131, -0.009], [-0.311, -0.202, -0.138], [-0.698, -1.413, -0.735], [-0.461, -0.635, 0.171],
              [-0.412, -0.188, 0.625], [-0.758, -1.037, 0.641], [-1.639, -1.197, 0.945], [-2.349, -1.181, 1.565],
              [-2.169, -0.92, 2.018]]
    vmax, amax = np.array([3.48, 3.612, 0.764]), np.array([0.589, 3.281, 4.307])
    path = armtraj.spline_through(np.linspace(0.0, 1.0, 9), points)
    free = armtraj.time_optimal(path, vmax, amax).tf
    jmax = 1e3 * amax / free
    traj = time_optimal_jerk(path, vmax, amax, jmax)
    _check_motion(traj, path, vmax, amax, jmax)
    assert traj.tf <= 1.01 * free, traj.tf / free


@pytest.mark.parametrize("last", [True, False])
def test_a_micro_step_blended_next_to_a_segment_is_timed_within_every_limit(last):
    """A 1e-6 rad step turning gently (0.01 rad) after a 1 rad segment: its smooth blend puts knots within 1e-6
    of the span of each other and of the path's end; the two sides of each knot are read between its neighbours
    (reading them 1e-6 of the span away stepped past the end: a ValueError)."""
    step = 1e-6 * np.array([np.cos(0.01), np.sin(0.01)])
    pts = [[0.0, 0.0], [1.0, 0.0], [1.0, 0.0] + step] + ([] if last else [[2.0, 0.5]])
    path = blend_through(pts, 0.1, kind="smooth")
    knots = path.breakpoints
    assert np.diff(knots).min() < 1e-6 * (path.tf - path.t0)  # the case: knots closer than the old reach
    vmax, amax, jmax = np.array([1.0, 1.0]), np.array([1.0, 1.0]), np.array([10.0, 10.0])
    traj = armtraj.time_optimal(path, vmax, amax, jmax=jmax)
    _check_motion(traj, path, vmax, amax, jmax)
    assert traj.duration > armtraj.time_optimal(path, vmax, amax).duration
