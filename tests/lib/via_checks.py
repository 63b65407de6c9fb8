"""The via-point tests' shared problems and checks (tests/lib/test_via*.py import them by name: tests/lib is on
pytest's pythonpath, pyproject.toml)."""

from __future__ import annotations

import numpy as np
from hypothesis import strategies as st

from armtraj import via

#: hypothesis strategies of the random problems: waypoints, axes, seeds
n_points = st.integers(2, 9)
n_axes = st.integers(1, 6)
seeds = st.integers(0, 2**32 - 1)


def path_data(m, n, seed):
    """Times (irregular spacing, arbitrary start) and points, reproducible from ``seed``."""
    rng = np.random.default_rng(seed)
    times = rng.uniform(-20, 20) + np.concatenate([[0.0], np.cumsum(rng.uniform(0.3, 8.0, m - 1))])
    points = rng.normal(scale=rng.uniform(0.01, 3.0), size=(m, n))
    return times, points, rng


def feasible_amax(times, points, rng, fake):
    """An amax per axis above the smallest feasible one, by a random factor (the limits are not the paper's)."""
    need = via.min_amax(times, points, fake_waypoints=fake)
    return np.maximum(need, 1e-6) * rng.uniform(1.0001, 6.0, size=need.shape)


def local_at(seg, t, order):
    """``order``-th derivative of a segment at ``t`` from its local (t - t_start) coefficients."""
    return np.array([np.polyval(np.polyder(c, order) if order else c, t - seg.t_start) for c in seg.local])


def assert_continuous(traj, orders, atol):
    """Every segment joint of ``traj`` continuous in each derivative order of ``orders``, within ``atol``."""
    for left, right in zip(traj.segments[:-1], traj.segments[1:]):
        assert left.t_end == right.t_start
        for k in orders:
            np.testing.assert_allclose(local_at(left, left.t_end, k), local_at(right, right.t_start, k), atol=atol)
