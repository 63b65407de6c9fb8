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


def test_fastest_change_is_the_jerk_limited_velocity_change():
    # a change of the velocity by r^2 with jerk +-J and |a| <= A: it changes the velocity by exactly r^2, reaches the
    # acceleration limit only when it holds there (t_c > 0), and is the fastest (triangular t_j = r / sqrt(J) below it)
    import pytest

    from armtraj.scurve.functions import profile_functions
    from armtraj.scurve.peak_family import fastest_change

    F = profile_functions()
    rng = np.random.default_rng(341)
    for _ in range(200):
        A, J = 10.0 ** rng.uniform(-1, 1, 2)
        r = float(10.0 ** rng.uniform(-2, 1))
        tj, tc = fastest_change(r, A, np.sqrt(J), F)
        peak = J * tj
        assert tj >= 0.0 and tc >= 0.0 and peak <= A * (1 + 1e-12)
        assert peak * (tj + tc) == pytest.approx(r * r, rel=1e-12)  # the area under the acceleration
        if tc > 0.0:
            assert peak == pytest.approx(A, rel=1e-12)
        else:
            assert tj == pytest.approx(r / np.sqrt(J), rel=1e-12) and peak <= A * (1 + 1e-12)
    assert fastest_change(0.0, 1.0, 1.0, F) == (0.0, 0.0)
