"""armtraj.via.lspb_pieces: the pieces of Craig's plan per axis (blend, line, blend, ...) and their merge over axes."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj.via import craig, lspb_pieces
from via_checks import feasible_amax, n_axes, n_points, path_data, seeds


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


# --- the pieces of each axis (pieces, taylor_shift_quadratic) and their merge (merge_axes), directly ---


def planned_pieces(m, n, seed):
    """Times, Craig's plan and its pieces ``(Q, C)`` for a seeded random path."""
    times, points, rng = path_data(m, n, seed)
    A = feasible_amax(times, points, rng, fake=False)
    vel, tb, acc, half, failure = craig.plan_blends(times, np.diff(times), points, A)
    assert failure is None
    return times, points, lspb_pieces.pieces(times, points, vel, tb, acc, half)


def piece_value(C, Q, j, i, t, order=0):
    """Piece ``j`` of axis ``i`` (``c2, c1, c0`` in ``t - Q[j, i]``) or its derivative at ``t``."""
    c = np.polyder(C[:, j, i], order) if order else C[:, j, i]
    return np.polyval(c, t - Q[j, i])


@settings(max_examples=30, deadline=None)
@given(seed=seeds)
def test_taylor_shift_quadratic_is_the_same_polynomial_moved(seed):
    rng = np.random.default_rng(seed)
    c = rng.normal(size=(3, 4, 2)) * 10.0 ** rng.uniform(-3, 3)
    d = rng.uniform(-5, 5, size=(4, 2))
    moved = lspb_pieces.taylor_shift_quadratic(c, d)  # (4, 2, 3)
    for s in rng.uniform(-5, 5, 3):
        want = np.polyval(c, s + d)  # p(s + d), elementwise over (4, 2)
        got = np.polyval(np.moveaxis(moved, -1, 0), s)
        np.testing.assert_allclose(got, want, rtol=1e-12, atol=1e-12 * np.abs(c).max() * 100)


@settings(max_examples=30, deadline=None)
@given(m=n_points, n=n_axes, seed=seeds)
def test_each_axis_pieces_join_in_position_and_velocity_from_rest_to_rest(m, n, seed):
    times, points, (Q, C) = planned_pieces(m, n, seed)
    assert Q.shape == (2 * m, n) and C.shape == (3, 2 * m - 1, n)
    np.testing.assert_array_equal(Q[[0, -1]], np.broadcast_to(times[[0, -1], None], (2, n)))
    scale = np.abs(points).max()
    span = times[-1] - times[0]
    for i in range(n):
        assert np.all(np.diff(Q[:, i]) >= -1e-12 * span)
        for j in range(2 * m - 2):  # piece j ends where piece j + 1 starts, with its velocity
            t = Q[j + 1, i]
            for order, tol in ((0, 1e-9 * scale), (1, 1e-9 * scale / span * m)):
                np.testing.assert_allclose(piece_value(C, Q, j, i, t, order), piece_value(C, Q, j + 1, i, t, order),
                                           atol=tol)
        np.testing.assert_allclose([piece_value(C, Q, 0, i, times[0]), piece_value(C, Q, 2 * m - 2, i, times[-1])],
                                   points[[0, -1], i], atol=1e-9 * scale)
        np.testing.assert_allclose([piece_value(C, Q, 0, i, times[0], 1), piece_value(C, Q, 2 * m - 2, i, times[-1], 1)],
                                   0.0, atol=1e-9 * scale / span)


@settings(max_examples=30, deadline=None)
@given(m=n_points, n=n_axes, seed=seeds)
def test_merge_axes_keeps_every_axis_own_polynomial(m, n, seed):
    times, points, (Q, C) = planned_pieces(m, n, seed)
    breaks, coef = lspb_pieces.merge_axes(times, Q.copy(), C)
    assert breaks[0] == times[0] and breaks[-1] == times[-1] and np.all(np.diff(breaks) > 0)
    assert coef.shape == (breaks.size - 1, n, 3)
    t = np.random.default_rng(seed).uniform(times[0], times[-1], 50)
    k = np.clip(np.searchsorted(breaks, t, side="right") - 1, 0, breaks.size - 2)
    merged = np.array([[np.polyval(coef[kk, i], tt - breaks[kk]) for i in range(n)] for kk, tt in zip(k, t)])
    own = np.empty_like(merged)
    for i in range(n):
        j = np.clip(np.searchsorted(Q[:, i], t, side="right") - 1, 0, 2 * m - 2)
        own[:, i] = [piece_value(C, Q, jj, i, tt) for jj, tt in zip(j, t)]
    np.testing.assert_allclose(merged, own, atol=1e-9 * np.abs(points).max())


def _joint_jumps(breaks, coef):
    """``|p|`` and ``|v|`` jumps ``(2, K - 1, n)`` of merged local pieces (``coef`` ``(K, n, 3)``) at their inner joints."""
    h = np.diff(breaks)[:-1, None]
    c2, c1, c0 = coef[:-1, :, 0], coef[:-1, :, 1], coef[:-1, :, 2]
    left = np.stack([(c2 * h + c1) * h + c0, 2 * c2 * h + c1])
    right = np.stack([coef[1:, :, 2], coef[1:, :, 1]])
    return np.abs(left - right)


@settings(max_examples=40, deadline=None)
@given(m=st.integers(3, 9), n=st.integers(2, 5), seed=seeds, gap=st.floats(-14.0, -7.0))
def test_breakpoints_of_two_axes_a_hair_apart_keep_every_axis_continuous(m, n, seed, gap):
    # axis 1 is axis 0 with its amax raised by a factor 1 + d: the same velocities, blends shorter by tb d / (1 + d),
    # so their ends fall 10**gap of the duration (1e-14 .. 1e-7) apart; merged as one breakpoint, one axis would
    # switch early and its velocity jump by amax times the gap (make fuzz seed 1 found 1e-7 of the scale at 7e-9 s)
    times, points, rng = path_data(m, n, seed)
    points[:, 1] = points[:, 0]
    A = feasible_amax(times, points, rng, fake=False)
    span = times[-1] - times[0]
    vel0, tb0 = craig.plan_blends(times, np.diff(times), points[:, :1], A[:1])[:2]
    widest = float(tb0.max())
    A[1] = A[0] * (1 + 2 * 10.0**gap * span / widest)
    vel, tb, acc, half, failure = craig.plan_blends(times, np.diff(times), points, A)
    assert failure is None
    breaks, coef = lspb_pieces.merge_axes(times, *lspb_pieces.pieces(times, points, vel, tb, acc, half))
    jumps = _joint_jumps(breaks, coef).max(axis=1)  # (2, n)
    scale_p = np.abs(points).max(axis=0)
    scale_v = np.abs(vel).max(axis=0)
    assert np.all(jumps[0] <= 1e-12 * scale_p + 1e-12 * scale_v * span)
    assert np.all(jumps[1] <= 1e-10 * scale_v)


def test_near_coincident_blend_starts_leave_the_velocity_continuous():
    # a seeded fuzz problem (tests/lib/data/lspb_via_merge_jump.json, found by make fuzz FUZZ_SEED=1): 11 via points,
    # 6 axes; the blends of axes 3 and 4 start 6.9e-9 s apart (FIT_TOL of the duration was the merge tolerance then,
    # 7.4e-9 s): every axis's velocity must be continuous at every piece joint, to 1e-8 of its scale (the fuzz's check)
    import json
    from pathlib import Path

    p = json.loads((Path(__file__).parent / "data" / "lspb_via_merge_jump.json").read_text())["problem"]
    traj = armtraj.lspb_via(p["times"], p["points"], p["amax"])
    b = traj.breakpoints[1:-1]
    _, left, _ = traj.evaluate(np.nextafter(b, -np.inf))
    _, right, _ = traj.evaluate(np.nextafter(b, np.inf))
    scale = np.abs(traj.evaluate(np.linspace(traj.t0, traj.tf, 2001))[1]).max(axis=0)
    assert np.all(np.abs(right - left) <= 1e-8 * scale + 2 * np.asarray(p["amax"]) * np.spacing(b)[:, None])


@pytest.mark.parametrize("amax", [1e15, 1e16, 1e17])
def test_blends_too_short_for_the_float_spacing_are_refused_not_dropped(amax):
    # a hostile-input sweep: amax = 1e16 on a 2 s motion makes blends of 1e-16 s, a float step of the times; merged
    # away, they left the lines, and the motion ended at (2, 4) instead of (0, 1) without a word
    with pytest.raises(ValueError, match="too short to hold its velocity change"):
        armtraj.lspb_via([0, 1, 2], [[0, 0], [1, 2], [0, 1]], amax)


@settings(max_examples=30, deadline=None)
@given(seed=seeds, e=st.floats(4.0, 14.0))
def test_large_amax_ends_at_the_last_point_or_is_refused(seed, e):
    # blends from 1e-4 down to 1e-14 of the duration: every via point's line kept (not joined to the line before it
    # by a tolerance grown with the blends' accelerations), the end state the last point at rest
    times, points, rng = path_data(int(rng_m(seed)), 2, seed)
    amax = via_amax(times, points) * 10.0**e
    try:
        traj = armtraj.lspb_via(times, points, amax)
    except ValueError as err:
        assert "too short to hold its velocity change" in str(err)
        return
    p, v, _ = traj.evaluate([traj.t0, traj.tf])
    size = np.abs(points).max()
    np.testing.assert_allclose(p, points[[0, -1]], rtol=0, atol=1e-9 * size)
    # (a blend's velocity read a float step of the times off: amax times that step)
    step = np.spacing(np.abs(times).max())
    np.testing.assert_allclose(v, 0.0, rtol=0, atol=1e-9 * size / (times[-1] - times[0]) + 4 * amax.max() * step)
    # and it passes each via point within Craig's predicted miss
    mid = traj(times[1:-1])
    np.testing.assert_allclose(mid - points[1:-1], traj.info["predicted_miss"][1:-1], rtol=0, atol=1e-9 * size)


def rng_m(seed):
    return np.random.default_rng(seed).integers(3, 9)


def via_amax(times, points):
    from armtraj.via import min_amax

    return np.maximum(min_amax(times, points), 1e-300)
