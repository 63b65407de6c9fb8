"""armtraj.timing.peaks: the peaks found between constraint points are the true ones, on seeded random splines.

Property: in every interval where a ratio comes within 1e-3 of its limit, the peak
:func:`armtraj.timing.peaks.find_peaks` reports for it (``P.cache["peaks"]``, per kind and interval) is at least
what 64 samples per interval in time see on the motion (less 1e-5: a parabola's error where none is climbed); the largest, ``info["peak_ratio"]``, at least every sample's ratio, and within the limits.
"""

from __future__ import annotations

import numpy as np
import pytest

import armtraj
from armtraj.timing.peaks import find_peaks
from armtraj.timing.solve import _timed_on_grid

PER_INTERVAL = 64


@pytest.mark.parametrize("seed", range(5))
def test_found_peaks_are_the_sampled_ones_and_within_the_limits(seed):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(2, 7)), int(rng.integers(3, 7))
    scale = float(10.0 ** rng.uniform(-2, 2))
    path = armtraj.spline_through(np.linspace(0.0, 1.0, m), rng.uniform(-2, 2, (m, n)) * scale)
    vmax, amax = rng.uniform(0.5, 3.0, n) * scale, rng.uniform(1.0, 10.0, n) * scale
    grid = np.linspace(0.0, 1.0, int(rng.integers(20, 120)))
    timed, P = _timed_on_grid(path, grid, vmax, amax, 0.0, 0.0, knots=np.linspace(0.0, 1.0, m)[1:-1])
    pk = P.cache["peaks"]  # (kinds, M): velocity, acceleration
    # inside each interval (at a grid point s'' jumps: which interval's a sample there reads is not the point)
    f = (np.arange(PER_INTERVAL) + 0.5) / PER_INTERVAL
    t = timed.times[:-1, None] + f[None, :] * np.diff(timed.times)[:, None]  # (M, PER)
    rv, ra = timed.limit_ratios(t.ravel())
    M = grid.size - 1
    sampled = np.stack([rv.max(axis=1).reshape(M, PER_INTERVAL).max(axis=1),
                        ra.max(axis=1).reshape(M, PER_INTERVAL).max(axis=1)])
    close = sampled >= 1 - 1e-3  # a ratio near its limit: its peak found to within a parabola's error, or climbed
    assert close.any() and np.all(sampled[close] <= pk[close] + 1e-5)
    assert max(rv.max(), ra.max()) <= timed.info["peak_ratio"] * (1 + 1e-9) <= 1 + 1e-9
    # and find_peaks itself on the solved speeds gives the same answer
    peak, again = find_peaks(P, timed.x, timed.u)
    assert peak == pytest.approx(timed.info["peak_ratio"], rel=1e-12)
    np.testing.assert_allclose(again, pk, rtol=1e-12)
