"""One axis' fastest velocity change and its peak family (armtraj.scurve.peak_family)."""

from __future__ import annotations

import numpy as np


def test_step2_families_properties():
    """What step 2 relies on, at seeded points of the lambdified SymPy functions: with a cruise >= 0 the
    distance h increases in the peak, and the no-cruise distance g is convex in x = m + s^2 where m <= 0."""
    from armtraj.scurve.functions import profile_functions
    from armtraj.scurve.peak_family import PeakFamily

    F = profile_functions()
    rng = np.random.default_rng(43)
    for _ in range(300):
        A, J, V = rng.uniform(0.1, 2), rng.uniform(0.1, 5), rng.uniform(0.1, 2)
        m = rng.uniform(-V, V)
        dv = rng.uniform(0, V + m)
        fam = PeakFamily(m, dv, A, np.sqrt(J), V, F)
        s = np.sort(rng.uniform(0, fam.sV, 3))
        T = fam.g(s[-1])[2] * rng.uniform(1, 3)  # the cruise at every s is >= 0
        assert all(fam.h(x, T)[1] >= -1e-12 * (1 + abs(T)) for x in s)
        if m <= 0:
            x = m + s**2
            slope_x = [fam.g(v)[1] / (2 * v) for v in s]  # dg/dx
            assert np.all(np.diff(slope_x) >= -1e-9 * (1 + np.abs(slope_x[:-1]))) or np.any(np.diff(x) < 1e-9)
