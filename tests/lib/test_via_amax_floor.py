"""armtraj.via.amax_floor: the smallest blend acceleration of Craig's via-point LSPB in closed form, held to the
planner's own feasibility test (craig.plan_blends) and to the bisection on it (lspb._smallest_amax)."""

import numpy as np
import pytest

import armtraj
from armtraj.via import BISECT_RTOL, craig, lspb
from armtraj.via.amax_floor import smallest_amax


def _fits(times, points, amax):
    """Does Craig's plan fit (the planner's own test) at each row of ``amax`` ``(k, n)`` (or ``(k, 1)``): ``(k, n)``."""
    td = np.diff(times)
    n = points.shape[1]
    amax = np.broadcast_to(amax, (amax.shape[0], n))
    k = amax.shape[0]
    failure = craig.plan_blends(times, td, np.tile(points, k), amax.ravel())[-1]
    return np.ones((k, n), dtype=bool) if failure is None else (failure[0] < 0).reshape(k, n)


def _problems(seed, count):
    """Seeded problems like the fuzz's: 1-6 axes through 3-12 points N(0, 4) (repeats, still axes and still end
    segments mixed in), times U(0.08, 16) apart, scaled 10^U(-3, 3) in space and in time."""
    rng = np.random.default_rng(seed)
    for _ in range(count):
        m, n = int(rng.integers(3, 13)), int(rng.integers(1, 7))
        points = rng.normal(0.0, 4.0, (m, n)) * 10.0 ** rng.uniform(-3, 3)
        times = np.cumsum(np.r_[rng.uniform(-50, 50), rng.uniform(0.08, 16, m - 1)]) * 10.0 ** rng.uniform(-3, 3)
        if rng.random() < 0.3:
            points[1] = points[0]  # a still first segment: no first end blend
        if rng.random() < 0.3:
            points[-2] = points[-1]
        if rng.random() < 0.3:
            points[:, 0] = points[0, 0]  # an axis that does not move
        if rng.random() < 0.3:
            k = int(rng.integers(1, m - 1))
            points[k + 1] = points[k]
        yield times, points


@pytest.mark.parametrize("seed", range(4))
def test_every_larger_amax_fits_and_a_hair_less_does_not(seed):
    for times, points in _problems(seed, 60):
        need = armtraj.min_amax(times, points)
        moving = need > 0
        assert np.array_equal(moving, np.ptp(points, axis=0) > 0)  # 0 exactly for an axis that does not move
        td = np.diff(times)
        floor = smallest_amax(td, points)
        np.testing.assert_allclose(need, floor, rtol=BISECT_RTOL)  # raised by at most that to meet the test
        assert np.all(need >= floor)
        if not moving.any():
            continue
        factors = np.array([1.0, 1.0 + 1e-9, 1.01, 1.3, 2.0, 10.0, 1e4])[:, None]
        assert _fits(times, points[:, moving], need[moving] * factors).all(), (times, points)
        # just below it, some segment's blends do not fit (the value is the threshold, not a safe bound)
        below = craig.plan_blends(times, td, points[:, moving], need[moving] * (1 - 1e-6))[-1]
        assert below is not None and np.all(below[0] >= 0)


@pytest.mark.parametrize("seed", range(3))
def test_it_is_the_bisection_on_the_planners_own_test_where_that_is_monotone(seed):
    for times, points in _problems(100 + seed, 60):
        td = np.diff(times)
        unit = np.abs(points).max()
        P = points / unit
        floor = smallest_amax(td, P)
        moving = floor > 0
        if not moving.any():
            continue
        start = 4 * np.max(np.abs(np.diff(P, axis=0)) / td[:, None] ** 2, axis=0)
        bisected = lspb._smallest_amax(times, td, P[:, moving], start[moving], False)
        # the bisection's value is on the feasible side of a boundary within BISECT_RTOL; the closed form is the
        # last boundary, so it is never below the bisection's and equals it where feasibility is monotone
        assert np.all(floor[moving] >= bisected * (1 - 2 * BISECT_RTOL))
        grid = np.geomspace(0.5, 1.0, 200)[:-1]
        for i, axis in enumerate(np.flatnonzero(moving)):
            if not _fits(times, P[:, [axis]], floor[axis] * grid[:, None]).any():  # monotone on this axis
                np.testing.assert_allclose(floor[axis], bisected[i], rtol=2 * BISECT_RTOL)


def test_below_the_threshold_an_island_may_fit_which_the_bisection_used_to_report():
    # the blend at via point 1: as amax falls towards the first end blend's reality bound, the first line speeds up
    # to the second's speed, the velocity change there passes through zero and the blends fit again for a while
    times = np.array([0.0, 0.786, 1.421, 3.207, 5.755])
    points = np.array([[0.371], [1.204], [2.389], [-0.472], [2.561]])
    need = float(armtraj.min_amax(times, points)[0])
    grid = need * np.geomspace(0.5, 4.0, 3001)
    fits = _fits(times, points, grid[:, None])[:, 0]
    assert fits[grid >= need].all() and not fits[(grid < need) & (grid > need * (1 - 1e-3))].any()
    island = grid[fits & (grid < need)]
    assert island.size and island.max() < need * 0.999
    td = np.diff(times)
    start = 4 * np.max(np.abs(np.diff(points, axis=0)) / td[:, None] ** 2, axis=0)
    old = float(lspb._smallest_amax(times, td, points, start, False)[0])
    assert old < need * 0.99  # the bisection landed in the island: amaxes above it failed
    with pytest.raises(ValueError, match="smallest amax that works on axis 0"):  # above the old value, above the island
        armtraj.lspb_via(times, points, (island.max() + need) / 2)
    armtraj.lspb_via(times, points, need)


def test_two_points_is_craigs_closed_form_and_units_scale_it():
    D, T = np.array([0.3, -2.0, 0.0]), 5.0
    np.testing.assert_array_equal(smallest_amax(np.array([T]), np.stack([np.zeros(3), D])), 4 * np.abs(D) / T**2)
    for times, points in _problems(7, 30):
        base = armtraj.min_amax(times, points)
        for k, c in ((1e-3, 10.0), (1e3, 0.01), (7.0, 3.0)):
            np.testing.assert_allclose(armtraj.min_amax(c * times, k * points), base * k / c**2, rtol=4 * BISECT_RTOL)


def test_the_refusal_names_the_closed_form_value():
    times, points = np.array([0.0, 1.0, 2.5, 4.0]), np.array([[0.0, 0.0], [1.0, 0.2], [-0.5, 0.4], [0.0, 0.0]])
    need = armtraj.min_amax(times, points)
    with pytest.raises(ValueError, match=r"too small on axis 1 .* works on axis 1 is \S+ \(the closed form") as err:
        armtraj.lspb_via(times, points, [need[0] * 2, need[1] * 0.9])
    told = float(str(err.value).split("works on axis 1 is ")[1].split()[0])
    assert need[1] <= told <= need[1] * (1 + 1e-3)  # rounded up to 4 digits: a value that works
    armtraj.lspb_via(times, points, [need[0] * 2, told])
    with pytest.raises(ValueError, match=r"with fake waypoints: .* \(found by bisection on the feasibility condition"):
        armtraj.lspb_via(times, points, [need[0] * 2, need[1] * 0.5], fake_waypoints=True)


@pytest.mark.parametrize("short", [1 - 1e-11, 1 - 1e-3])
def test_a_closed_form_value_the_planner_refuses_is_raised_or_bisected(monkeypatch, short):
    # the safety net of min_amax: a value the planner's own test refuses (here made so by hand: a hair short, or
    # far short) is raised by at most BISECT_RTOL, else bisected; either way the result fits and is the threshold
    rng = np.random.default_rng(11)
    times, points = np.cumsum(rng.uniform(0.08, 16, 7)), rng.normal(0.0, 4.0, (7, 3))
    exact = armtraj.min_amax(times, points)
    monkeypatch.setattr(lspb, "smallest_amax", lambda td, P: smallest_amax(td, P) * short)
    got = armtraj.min_amax(times, points)
    moving = exact > 0
    assert _fits(times, points[:, moving], got[moving][None]).all()
    np.testing.assert_allclose(got, exact, rtol=4 * BISECT_RTOL)
