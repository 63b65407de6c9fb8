"""armtraj.via.lspb_pieces: the pieces of Craig's plan per axis (blend, line, blend, ...) and their merge over axes."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj import via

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


@settings(max_examples=40, deadline=None)
@given(m=n_points, n=n_axes, seed=seeds)
def test_segments_split_at_every_breakpoint_of_every_axis(m, n, seed):
    times, points, rng = path_data(m, n, seed)
    amax = feasible_amax(times, points, rng, fake=False)
    traj = armtraj.lspb_via(times, points, amax)
    tb = traj.info["blend_durations"]
    ends = np.concatenate([(times[0] + tb[0])[tb[0] > 0], (times[-1] - tb[-1])[tb[-1] > 0]])
    inner = tb[1:-1] > 0  # an axis passing a via point at constant velocity has no blend there
    t_via = np.broadcast_to(times[1:-1, None], tb[1:-1].shape)
    switch = np.concatenate([ends, (t_via - tb[1:-1] / 2)[inner], (t_via + tb[1:-1] / 2)[inner]])
    bp = traj.breakpoints
    span = times[-1] - times[0]
    for s in switch:  # every axis's acceleration switch is a segment boundary (up to merging of coincident ones)
        assert np.min(np.abs(bp - s)) <= 1e-9 * span
    # and inside a segment every axis is one polynomial: the acceleration is constant
    for seg in traj.segments:
        tt = np.linspace(seg.t_start, seg.t_end, 5)[1:-1]
        a = traj.evaluate(tt)[2]
        np.testing.assert_allclose(a, np.broadcast_to(a[0], a.shape), atol=1e-12 * (1 + np.abs(amax).max()))


def test_an_axis_that_keeps_its_velocity_adds_no_breakpoint():
    # axis 1 moves at 0.1 /s on both sides of the via point at t = 2 s (chords 0 -> 0.1 -> 0.2): no blend
    # there, one line; axis 0 turns there. The merged breakpoints are the union of the axes' own.
    times = [0.0, 1.0, 2.0, 3.0, 4.0]
    points = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.1], [1.0, 0.2], [1.0, 0.2]])
    both = armtraj.lspb_via(times, points, 20.0)
    own = [armtraj.lspb_via(times, points[:, [i]], 20.0).breakpoints for i in range(2)]
    assert both.info["blend_durations"][2, 1] == 0
    assert not np.any(np.isclose(own[1], 2.0))
    np.testing.assert_allclose(both.breakpoints, np.unique(np.concatenate(own)), atol=1e-12)
