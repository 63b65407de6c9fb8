"""armtraj.via.polynomial: the paper's single polynomial through every path point (Sec. VI-A)."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings

import armtraj
from armtraj import paper
from armtraj import symbolic as S
from armtraj import via
from via_checks import n_axes, n_points, path_data, seeds


@settings(max_examples=60, deadline=None)
@given(m=n_points, n=n_axes, seed=seeds)
def test_polynomial_passes_through_every_point_or_refuses(m, n, seed):
    # the contract: a polynomial that passes every point to POLY_RTOL of their size, or a ValueError
    # that says why (conditioning) and what to use instead; never a polynomial that misses
    times, points, rng = path_data(m, n, seed)
    v0, vf = rng.normal(size=(2, n))
    try:
        traj = armtraj.polynomial_through(times, points, v0=v0, vf=vf)
    except ValueError as err:
        assert "ill-conditioned" in str(err) and "spline_through" in str(err)
        return
    assert len(traj.segments) == 1 and traj.segments[0].degree == m + 1  # n + 3 for n = m - 2 waypoints
    p, v, _ = traj.evaluate(times)
    T = times[-1] - times[0]
    size = max(np.abs(points).max(), np.abs(np.r_[v0, vf]).max() * T)
    assert np.abs(p - points).max() <= via.POLY_RTOL * size
    assert np.abs(v[[0, -1]] - [v0, vf]).max() * T <= via.POLY_RTOL * size

def test_polynomial_refuses_many_clustered_waypoints_and_names_the_remedy():
    times = np.r_[0.0, 1.0 + 1e-3 * np.arange(10), 20.0]
    points = np.sin(times)[:, None]
    with pytest.raises(ValueError, match="ill-conditioned.*spline_through"):
        armtraj.polynomial_through(times, points)


def test_polynomial_through_few_points_is_unit_free():
    # scaled in space and stretched in time, the same problem gives the scaled polynomial
    rng = np.random.default_rng(3)
    times = np.sort(rng.uniform(0, 10, 5))
    points = rng.normal(size=(5, 2))
    base = armtraj.polynomial_through(times, points, v0=0.3, vf=-0.1)
    s_grid = np.linspace(times[0], times[-1], 41)
    for k_space, k_time in ((1e-6, 1e4), (1e5, 1e-3), (1.0, 1e6)):
        t2 = times * k_time
        traj = armtraj.polynomial_through(t2, points * k_space, v0=0.3 * k_space / k_time, vf=-0.1 * k_space / k_time)
        np.testing.assert_allclose(traj(s_grid * k_time), base(s_grid) * k_space, rtol=1e-9, atol=1e-9 * k_space)


def test_polynomial_coefficients_solve_the_sympy_constraints_by_subs():
    rng = np.random.default_rng(0)
    for m in (3, 4, 6):
        times = np.sort(rng.uniform(0, 10, m))
        points = rng.normal(size=(m, 2))
        traj = armtraj.polynomial_through(times, points, v0=0.1, vf=-0.2)
        A, b, sw, pw, T, vs, ve = S.polynomial_through_constraints(m - 2)
        dur = times[-1] - times[0]
        for axis in range(2):
            subs = {T: dur, vs: 0.1, ve: -0.2, **dict(zip(sw, (times[1:-1] - times[0]) / dur))}
            subs.update(dict(zip(pw, points[:, axis])))
            c = A.subs(subs).LUsolve(b.subs(subs))  # lowest power of s first
            s = sp.Symbol("s")
            f = sum(ci * s**k for k, ci in enumerate(c)).subs(s, (S.t - times[0]) / dur)
            expected = [float(x) for x in sp.Poly(sp.expand(f), S.t).all_coeffs()]
            np.testing.assert_allclose(traj.segments[0].coeffs[axis], expected, rtol=1e-7, atol=1e-9)


def test_polynomial_of_experiment_2_is_a_quintic():
    e = paper.EXPERIMENT_2
    traj = armtraj.polynomial_through(e.times, e.points)
    assert traj.segments[0].degree == 5  # paper Sec. VI-A: "a 5th degree polynomial"
    np.testing.assert_allclose(traj(e.times), e.points, atol=1e-12)


def test_polynomial_through_measures_its_miss_on_the_returned_motion():
    # the fuzz's case: the solve's residual was within POLY_RTOL but the motion, once in powers of t - t0, missed
    # its end state by more; the promise is about the motion the user gets: within POLY_RTOL of the points' size,
    # or refused naming spline_through
    from armtraj.via import POLY_RTOL

    times = [0.0, 0.1432948297594574, 0.6088765692994766, 0.858396516775362, 7.235431675051278, 19.99642851110262,
             20.394643474404727, 25.82120170936306]
    rng = np.random.default_rng(3)
    for _ in range(40):
        pts = rng.normal(0.0, 4.0, size=(len(times), 2))
        try:
            traj = armtraj.polynomial_through(times, pts)
        except ValueError as exc:
            assert "use spline_through" in str(exc)
            continue
        size = np.abs(pts).max()
        assert np.abs(traj(times) - pts).max() <= POLY_RTOL * size
        v = traj.evaluate([times[0], times[-1]])[1]
        assert np.abs(v).max() * (times[-1] - times[0]) <= POLY_RTOL * size
        assert traj.info["miss"] <= POLY_RTOL * size
