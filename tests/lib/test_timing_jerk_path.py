"""timing.jerk_path: the path of the jerk-limited timing as polynomial pieces with four derivatives.

Exact pieces agree with scipy's own derivatives; the Bernstein bounds are upper bounds of the
sampled derivatives on random intervals; a path that is not polynomial is followed through a fit
within its stated error; a jump of q'' is refused, naming the knot.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import armtraj
from armtraj.blend import blend_through
from armtraj.timing.jerk_path import FIT_RTOL, _path_polys


def _spline(rng, n):
    m = int(rng.integers(3, 9))
    return CubicSpline(np.cumsum(rng.uniform(0.2, 2.0, m)), rng.normal(size=(m, n)), bc_type="clamped")


@pytest.mark.parametrize("seed", range(3))
def test_exact_pieces_and_their_derivatives_are_scipys(seed):
    rng = np.random.default_rng(seed)
    cs = _spline(rng, int(rng.integers(2, 8)))
    polys = _path_polys(cs)
    assert polys.source == "exact" and polys.fit_error == 0.0
    s = rng.uniform(cs.x[0], cs.x[-1], 200)
    for k in range(5):
        want = cs(s, k) if k <= 3 else np.zeros((s.size, polys.n))
        size = max(float(np.abs(cs(cs.x, k)).max()) if k <= 3 else 1.0, 1.0)
        np.testing.assert_allclose(polys.at(s, k), want, rtol=0, atol=1e-12 * size)


@pytest.mark.parametrize("seed", range(3))
def test_bernstein_bounds_hold_the_sampled_derivatives(seed):
    """On random intervals (across knots too) each bound is at least the largest sampled |q^(k)| and not far
    above it on a short interval."""
    rng = np.random.default_rng(10 + seed)
    cs = _spline(rng, 3)
    polys = _path_polys(cs)
    a = rng.uniform(cs.x[0], cs.x[-1], 40)
    b = np.clip(a + rng.uniform(-1.0, 1.0, 40), cs.x[0], cs.x[-1])
    bounds = polys.bounds(a, b, (1, 2, 3))
    for k, bound in zip((1, 2, 3), bounds):
        for i in range(a.size):
            s = np.linspace(min(a[i], b[i]), max(a[i], b[i]), 401)
            peak = np.abs(cs(s, k)).max(axis=0)
            assert np.all(peak <= bound[i] * (1 + 1e-12) + 1e-300), (k, i)
    short = polys.bounds(a, a + 1e-4, (1,))[0]
    peak = np.maximum(np.abs(cs(a, 1)), np.abs(cs(a + 1e-4, 1)))
    assert np.all(short <= peak + 1e-3 * np.abs(cs(cs.x, 1)).max())


def test_a_smooth_blend_is_followed_through_its_fit():
    rng = np.random.default_rng(5)
    pts = rng.normal(size=(5, 4))
    path = blend_through(pts, 0.3, kind="smooth")
    polys = _path_polys(path)
    assert polys.source == "quintic fit"
    size = max(np.abs(pts).max(), np.ptp(pts, axis=0).max())
    assert 0 < polys.fit_error <= FIT_RTOL * size
    s = np.linspace(path.t0, path.tf, 3001)
    q, dq, ddq = path.evaluate(s)
    np.testing.assert_allclose(polys.at(s, 0), q, rtol=0, atol=2 * FIT_RTOL * size)
    np.testing.assert_allclose(polys.at(s, 1), dq, rtol=0, atol=1e-6 * np.abs(dq).max())
    assert polys.x[0] == path.t0 and polys.x[-1] == path.tf


def test_a_jump_of_q_second_derivative_is_refused_naming_the_knot():
    circ = blend_through([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]], 0.1)
    with pytest.raises(ValueError, match=r"q'' jumps at the knot s = .*kind=\"smooth\""):
        _path_polys(circ)
    # a cubic spline's q''' jumps at its knots, q'' does not: taken as it is
    assert _path_polys(armtraj.spline_through([0.0, 1.0, 2.0], [[0.0], [1.0], [0.0]])).source == "exact"
