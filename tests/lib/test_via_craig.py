"""armtraj.via.craig: Craig's per-axis plan (Sec. 7.3): line velocities, blends, and the failures it reports."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj import metrics, via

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


def craig_first_velocity(dist, td, a):
    """Craig eqs. 7.24-7.26, re-typed here independently of the package: linear velocity of the first segment."""
    t1 = td - np.sqrt(td**2 - 2 * np.abs(dist) / a)
    return dist / (td - t1 / 2)


@settings(max_examples=60, deadline=None)
@given(m=st.integers(3, 9), n=n_axes, seed=seeds)
def test_miss_without_fake_waypoints_is_craigs_closed_form(m, n, seed):
    times, points, rng = path_data(m, n, seed)
    amax = feasible_amax(times, points, rng, fake=False)
    traj = armtraj.lspb_via(times, points, amax)
    td = np.diff(times)
    vel = np.diff(points, axis=0) / td[:, None]  # interior segments: chord velocities (Craig eq. 7.20)
    vel[0] = craig_first_velocity(points[1] - points[0], td[0], amax)
    vel[-1] = craig_first_velocity(points[-1] - points[-2], td[-1], amax)  # mirror image of the first
    dv = np.diff(vel, axis=0)
    t_blend = np.abs(dv) / amax
    # the blend centred on a via point passes it at dv * t_blend / 8 (derived in symbolic_via.blend_miss)
    expected = dv * t_blend / 8
    miss = metrics.waypoint_miss(traj, times, points)
    scale = 1 + np.abs(points).max()
    np.testing.assert_allclose(miss[1:-1], expected, atol=1e-9 * scale)
    np.testing.assert_allclose(miss[[0, -1]], 0.0, atol=1e-9 * scale)
    np.testing.assert_allclose(miss, traj.info["predicted_miss"], atol=1e-9 * scale)
    np.testing.assert_allclose(traj.info["blend_durations"][1:-1], t_blend, rtol=1e-9, atol=1e-12)
