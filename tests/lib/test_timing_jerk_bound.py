"""timing.jerk_bound: the time law s(t) and the rigorous per-piece bounds of the joint rates.

On seeded random monotone cubic laws along random splines, every piece's bound is at least the
largest joint velocity, acceleration and jerk sampled densely on it (the guarantee), the halved
pieces bring the bound within BOUND_RTOL of the sampled peak, and the law's own operations
(split, stretch) keep its values.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import CubicSpline, PchipInterpolator, PPoly

from armtraj.timing.jerk_bound import BOUND_RTOL, TIME_PIECES, _knot_times, _Law, _piece_bounds, _rates, _tight_bounds
from armtraj.timing.jerk_path import _path_polys


def _problem(seed):
    """A random spline path, a random increasing cubic law across it, and limits."""
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(2, 8)), int(rng.integers(3, 9))
    knots = np.cumsum(rng.uniform(0.3, 1.5, m))
    cs = CubicSpline(knots, rng.normal(size=(m, n)), bc_type="clamped")
    # s(t): a monotone piecewise cubic (PCHIP) through increasing values over the path's whole range
    K = int(rng.integers(3, 12))
    t = np.cumsum(np.r_[0.0, rng.uniform(0.2, 1.0, K)])
    s = np.r_[0.0, np.cumsum(rng.uniform(0.5, 1.5, K))]
    s = knots[0] + s * (knots[-1] - knots[0]) / s[-1]
    law_pp = PPoly(PchipInterpolator(t, s).c, t)
    law = _Law(np.asarray(law_pp.x, dtype=float), np.asarray(law_pp.c, dtype=float))
    polys = _path_polys(cs)
    law = law.split(_knot_times(law, polys.x[1:-1]))  # every piece on one path piece, as the timing makes them
    lim = np.stack([rng.uniform(0.5, 2, n), rng.uniform(1, 4, n), rng.uniform(5, 50, n)])
    return cs, polys, law, law_pp, lim


def _sampled_peaks(cs, law_pp, lim, a, b):
    t = a + (b - a) * np.linspace(1e-12, 1 - 1e-12, 801)  # inside: the jerk jumps at the breakpoints
    s = law_pp(t)
    d = [cs(s, k) for k in (1, 2, 3)]
    v, acc, j = _rates(d, np.stack([law_pp(t, 1), law_pp(t, 2), law_pp(t, 3)]))
    return np.array([np.abs(r / L).max() for r, L in zip((v, acc, j), lim)])


@pytest.mark.parametrize("seed", range(4))
def test_the_bounds_hold_every_sampled_rate(seed):
    cs, polys, law, law_pp, lim = _problem(seed)
    assert np.all(np.diff(law_pp(np.linspace(law.x[0], law.x[-1], 4001))) >= 0)  # s(t) stays on the path
    b = _piece_bounds(law, polys, lim)
    for i in range(law.x.size - 1):
        peaks = _sampled_peaks(cs, law_pp, lim, law.x[i], law.x[i + 1])
        assert np.all(peaks <= b.bound[:, i] * (1 + 1e-12)), (i, peaks, b.bound[:, i])
        assert np.all(b.value[:, i] <= peaks * (1 + 1e-9))  # the exact end values: the samples 1e-12 inside


@pytest.mark.parametrize("seed", range(4))
def test_halved_pieces_bring_the_bound_to_the_peak(seed):
    cs, polys, law, law_pp, lim = _problem(seed)
    start = law.split(np.linspace(law.x[0], law.x[-1], TIME_PIECES + 1))  # the timing's first pieces
    tight, b = _tight_bounds(start, polys, lim)
    peaks = np.max([_sampled_peaks(cs, law_pp, lim, a, c) for a, c in zip(law.x[:-1], law.x[1:])], axis=0)
    assert np.all(peaks <= b.peaks * (1 + 1e-12))
    # within BOUND_RTOL of the largest exact value at the pieces' ends (a value the motion takes)
    assert np.all(b.peaks <= b.value.max(axis=1) * (1 + BOUND_RTOL) * (1 + 1e-12))
    t = np.linspace(law.x[0], law.x[-1], 997)
    for k in range(4):  # the split law is the same law
        ours = tight.taylor(np.clip(np.searchsorted(tight.x, t, side="right") - 1, 0, tight.x.size - 2), t)[k]
        np.testing.assert_allclose(ours, law_pp(t, k), rtol=1e-9, atol=1e-9 * np.abs(law_pp(t, k)).max())


def test_a_stretched_law_scales_its_rates_by_powers_of_the_factor():
    cs, polys, law, law_pp, lim = _problem(7)
    lam = 1.7
    out = law.stretched(lam)
    t = np.linspace(law.x[0], law.x[-1], 101)
    pieces = np.clip(np.searchsorted(law.x, t, side="right") - 1, 0, law.x.size - 2)
    a, b = law.taylor(pieces, t), out.taylor(pieces, lam * t)
    np.testing.assert_allclose(b, a / lam ** np.arange(4)[:, None], rtol=1e-12, atol=1e-12 * np.abs(a).max())
    pb, qb = _piece_bounds(law, polys, lim).bound, _piece_bounds(out, polys, lim).bound
    assert np.all(qb <= pb * (1 + 1e-12))  # slower everywhere
    np.testing.assert_allclose(PPoly(out.c, out.x)(lam * t), PPoly(law.c, law.x)(t), rtol=1e-12)
