"""armtraj.via.spline: the clamped cubic spline through the path points (paper Sec. VI-C's remedy)."""

import numpy as np
import pytest
from hypothesis import given, settings
from scipy.interpolate import CubicSpline

import armtraj
from via_checks import assert_continuous, n_axes, n_points, path_data, seeds


@settings(max_examples=60, deadline=None)
@given(m=n_points, n=n_axes, seed=seeds)
def test_spline_passes_through_the_points_and_is_c2(m, n, seed):
    times, points, rng = path_data(m, n, seed)
    v0, vf = rng.normal(size=(2, n))
    traj = armtraj.spline_through(times, points, v0=v0, vf=vf)
    scale = 1 + np.abs(points).max() + np.abs(np.r_[v0, vf]).max()
    p, v, _ = traj.evaluate(times)
    np.testing.assert_allclose(p, points, atol=1e-9 * scale)
    np.testing.assert_allclose(v[[0, -1]], [v0, vf], atol=1e-9 * scale)
    assert_continuous(traj, orders=(0, 1, 2), atol=1e-7 * scale)
    # an independent back end: scipy's clamped cubic spline
    ref = CubicSpline(times, points, bc_type=((1, v0), (1, vf)))
    t = np.linspace(times[0], times[-1], 301)
    np.testing.assert_allclose(traj(t), ref(t), atol=1e-8 * scale)


def test_spline_of_two_points_is_the_cubic():
    spl = armtraj.spline_through([1.0, 3.0], [[0.0, 1.0], [2.0, -1.0]])
    cub = armtraj.cubic([0.0, 1.0], [2.0, -1.0], tf=3.0, t0=1.0)
    np.testing.assert_allclose(spl.segments[0].coeffs, cub.segments[0].coeffs)


@pytest.mark.parametrize("planner", ["spline_through", "polynomial_through"])
@pytest.mark.parametrize("which", ["v0", "vf"])
def test_end_velocities_beyond_the_float_range_over_the_duration_are_refused(planner, which):
    # a hostile-input sweep: v0 = 1.7e308 over 2 s overflowed inside the generated code with a numpy warning
    import warnings

    plan = getattr(armtraj, planner)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ValueError, match=f"{which} up to 1.7e\\+308 over 2 s moves beyond the float range"):
            plan([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]], **{which: 1.7e308})
        big = plan([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]], **{which: 1e300})  # within it: planned
        _, v, _ = big.evaluate([0.0, 2.0])
        assert v[0 if which == "v0" else 1, 0] == pytest.approx(1e300, rel=1e-9)
