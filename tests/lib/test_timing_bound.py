"""armtraj.timing.bound: duration_lower_bound is below the duration of every time law that holds the limits.

Checked against independent feasible laws: the closed-form minimum-time trapezoid (or triangle) on seeded
multi-axis lines (exact when the switch points are cell boundaries, else at most 1 % below); a quintic
rest-to-rest law s(t) on seeded cubic splines, stretched until its joint rates, computed on dense samples,
hold the limits; and close (within 5 %) below toppra's optimum on a fine grid. The bound is unit-invariant
(joint units scaled, time scaled) and reads the problem, not the profile, of the result it is given.
"""

import dataclasses

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

from armtraj.timing import bound as timing_bound
from armtraj.timing import straight_path, toppra_reference

pytest.importorskip("toppra")


def _line_optimum(dq, vmax, amax):
    """Minimum time over the unit line q0 + dq s, rest to rest: v, a the path-speed and path-acceleration caps."""
    v = np.min(vmax / np.abs(dq))
    a = np.min(amax / np.abs(dq))
    return (1 / v + v / a) if v**2 / a < 1 else 2 / np.sqrt(a)


@pytest.mark.parametrize("seed", range(4))
def test_exact_on_a_line_with_its_switch_points_on_the_cells(seed):
    rng = np.random.default_rng(seed)
    n = 3
    dq = rng.uniform(0.5, 2.0, n) * rng.choice([-1, 1], n)
    vmax, amax = rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 3.0, n)
    # make the trapezoid's switch at s = 1/4 (or the triangle at 1/2): both on the 17-point cells of a 5-point grid
    v, a = np.min(vmax / np.abs(dq)), np.min(amax / np.abs(dq))
    if seed % 2:
        amax = amax * (2 * v**2 / a) / 1.0  # v^2 / (2 a') = 1/4: the cruise from s = 1/4 to 3/4
    else:
        vmax = vmax * 2.0 * np.sqrt(0.5 * a) / v  # the triangle: peak speed sqrt(a) below the cap
    line = straight_path(np.zeros(n), dq)
    timed = toppra_reference(line, vmax, amax, n_grid=5)
    got = timing_bound.duration_lower_bound(timed)
    assert got == pytest.approx(_line_optimum(dq, vmax, amax), rel=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_below_and_near_the_line_optimum_with_switch_points_anywhere(seed):
    rng = np.random.default_rng(10 + seed)
    n = 2
    dq = rng.uniform(0.2, 3.0, n) * rng.choice([-1, 1], n)
    vmax, amax = rng.uniform(0.2, 2.0, n), rng.uniform(0.2, 3.0, n)
    timed = toppra_reference(straight_path(np.zeros(n), dq), vmax, amax, n_grid=int(rng.integers(7, 30)))
    got, best = timing_bound.duration_lower_bound(timed), _line_optimum(dq, vmax, amax)
    assert 0.99 * best <= got <= best * (1 + 1e-12)


def _spline(rng, n=3, m=5):
    return CubicSpline(np.linspace(0.0, 1.0, m), rng.uniform(-1.0, 1.0, (m, n)))


def _quintic_duration(path, vmax, amax, samples=4001):
    """The shortest T at which s(t) = sigma(t / T) (sigma the quintic rest-to-rest law) holds the limits on dense samples.

    Joint velocity q' sigma' / T, acceleration (q'' sigma'^2 + q' sigma'') / T^2: the smallest T is read off."""
    tau = np.linspace(0.0, 1.0, samples)
    sig = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    d1 = 30 * tau**2 - 60 * tau**3 + 30 * tau**4
    d2 = 60 * tau - 180 * tau**2 + 120 * tau**3
    dq, ddq = path(sig, 1), path(sig, 2)
    vel = np.abs(dq * d1[:, None]) / vmax
    acc = np.abs(ddq * d1[:, None] ** 2 + dq * d2[:, None]) / amax
    return max(vel.max(), np.sqrt(acc.max()))


@pytest.mark.parametrize("seed", range(3))
def test_below_a_feasible_quintic_law_and_near_toppras_optimum(seed):
    rng = np.random.default_rng(20 + seed)
    path = _spline(rng)
    vmax, amax = rng.uniform(1.0, 3.0, 3), rng.uniform(2.0, 8.0, 3)
    timed = toppra_reference(path, vmax, amax, n_grid=60)
    got = timing_bound.duration_lower_bound(timed)
    assert got <= _quintic_duration(path, vmax, amax)
    fine = toppra_reference(path, vmax, amax, n_grid=1000)
    assert 0.95 * fine.tf <= got <= fine.tf * (1 + 1e-3)  # toppra's grid-point limits may shave 1e-4 off the optimum


def test_unit_invariant_in_joint_units_and_in_time():
    rng = np.random.default_rng(30)
    x = np.linspace(0.0, 1.0, 5)
    y = rng.uniform(-1.0, 1.0, (5, 3))
    vmax, amax = rng.uniform(1.0, 3.0, 3), rng.uniform(2.0, 8.0, 3)
    ref = timing_bound.duration_lower_bound(toppra_reference(CubicSpline(x, y), vmax, amax, n_grid=40))
    c = 180 / np.pi  # the joints in degrees
    deg = timing_bound.duration_lower_bound(toppra_reference(CubicSpline(x, c * y), c * vmax, c * amax, n_grid=40))
    assert deg == pytest.approx(ref, rel=1e-9)
    k = 1e-3  # time in ms: the rates per ms
    ms = timing_bound.duration_lower_bound(toppra_reference(CubicSpline(x, y), k * vmax, k**2 * amax, n_grid=40))
    assert ms == pytest.approx(ref / k, rel=1e-9)


def test_more_cells_do_not_loosen_much_and_bad_input_is_refused():
    rng = np.random.default_rng(31)
    path = _spline(rng)
    vmax, amax = np.full(3, 2.0), np.full(3, 5.0)
    timed = toppra_reference(path, vmax, amax, n_grid=40)
    coarse = timing_bound.duration_lower_bound(timed, n_points=2)
    fine = timing_bound.duration_lower_bound(timed, n_points=33)
    assert coarse <= fine * (1 + 1e-12) <= timed.tf * (1 + 1e-3)
    with pytest.raises(ValueError, match="timed must be a TimeOptimal"):
        timing_bound.duration_lower_bound(path)
    with pytest.raises(ValueError, match="n_points must be an integer >= 2"):
        timing_bound.duration_lower_bound(timed, n_points=np.int64(1))


def test_the_bound_reads_the_problem_not_the_profile():
    rng = np.random.default_rng(32)
    path = _spline(rng)
    vmax, amax = np.full(3, 2.0), np.full(3, 5.0)
    timed = toppra_reference(path, vmax, amax, n_grid=40)
    x = timed.x.copy()
    x[1:-1] *= 0.5  # a slower profile with the same ends on the same grid
    slower = dataclasses.replace(timed, x=x)
    assert timing_bound.duration_lower_bound(slower) == timing_bound.duration_lower_bound(timed)
    tighter = dataclasses.replace(timed, amax=0.5 * amax)  # but it does read the limits
    assert timing_bound.duration_lower_bound(tighter) > timing_bound.duration_lower_bound(timed)
