"""armtraj.via.craig: Craig's per-axis plan (Sec. 7.3): line velocities, blends, and the failures it reports."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj import metrics
from armtraj.via import craig
from via_checks import feasible_amax, n_axes, path_data, seeds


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


# --- the per-axis plan itself (plan_blends, line_velocities), against Craig's formulas re-typed here ---


def craig_end_blend(dist, td, a):
    """Craig eq. 7.25: the duration of the blend that starts (or ends) the path at rest."""
    return td - np.sqrt(td**2 - 2 * np.abs(dist) / a)


@settings(max_examples=40, deadline=None)
@given(m=st.integers(3, 9), n=n_axes, seed=seeds)
def test_plan_blends_is_craigs_plan_on_every_axis(m, n, seed):
    times, points, rng = path_data(m, n, seed)
    A = feasible_amax(times, points, rng, fake=False)
    td = np.diff(times)
    vel, tb, acc, half, failure = craig.plan_blends(times, td, points, A)
    assert failure is None
    scale = np.abs(points).max()
    expected = np.diff(points, axis=0) / td[:, None]  # interior lines: the chords (Craig eq. 7.20)
    expected[0] = craig_first_velocity(points[1] - points[0], td[0], A)
    expected[-1] = craig_first_velocity(points[-1] - points[-2], td[-1], A)
    np.testing.assert_allclose(vel, expected, rtol=1e-9, atol=1e-12 * scale / td.min())
    dv = np.diff(vel, axis=0)
    np.testing.assert_allclose(tb[1:-1], np.abs(dv) / A, rtol=1e-12)  # Craig eq. 7.22
    np.testing.assert_allclose(tb[[0, -1]], [craig_end_blend(points[1] - points[0], td[0], A),
                                              craig_end_blend(points[-1] - points[-2], td[-1], A)],
                               rtol=1e-8, atol=1e-12 * td.max())
    np.testing.assert_array_equal(np.abs(acc[1:-1]), np.where(dv != 0, A, 0.0))  # |a| = amax where it turns
    assert np.all(np.sign(acc[1:-1]) == np.sign(dv))
    assert np.all(acc[0] * vel[0] >= 0) and np.all(acc[-1] * vel[-1] <= 0)  # speed up from rest, brake to rest
    np.testing.assert_array_equal(half[1:-1], tb[1:-1] / 2)  # interior blends centred on their via points
    np.testing.assert_array_equal(half[[0, -1]], tb[[0, -1]])  # the end blends inside their segments
    assert np.all(half[:-1] + half[1:] <= td[:, None] * (1 + 1e-9))  # every blend fits its segments


@settings(max_examples=30, deadline=None)
@given(n=n_axes, seed=seeds)
def test_two_points_are_craigs_eq_7_19(n, seed):
    times, points, rng = path_data(2, n, seed)
    T, D = times[1] - times[0], points[1] - points[0]
    A = 4 * np.abs(D) / T**2 * rng.uniform(1.01, 5.0, n) + 1e-9
    vel, tb, acc, half, failure = craig.plan_blends(times, np.diff(times), points, A)
    assert failure is None
    expected = T / 2 - np.sqrt(A**2 * T**2 - 4 * A * np.abs(D)) / (2 * A)
    np.testing.assert_allclose(tb, [expected, expected], rtol=1e-9, atol=1e-12 * T)
    np.testing.assert_allclose(vel[0], np.sign(D) * A * expected, rtol=1e-9, atol=1e-12 * np.abs(D).max() / T)
    np.testing.assert_array_equal(acc, [np.sign(D) * A, -np.sign(D) * A])


def test_a_failure_names_its_axis_and_segment_and_its_reason_the_bound():
    # axis 1 rises by 1 in the last segment (1 s): its end blend needs |a| >= 2 |dp| / T_d^2 = 2 (Craig eq. 7.25)
    times = np.array([0.0, 1.0, 3.0, 4.0])
    P = np.array([[0.0, 0.0], [0.1, 0.0], [0.2, 0.0], [0.3, 1.0]])
    vel, tb, _, _, failure = craig.plan_blends(times, np.diff(times), P, np.array([5.0, 1.5]))
    fail, why = failure
    assert fail.tolist() == [-1, 2] and why[1] == craig.END_BLEND
    assert craig.failure_reason(why[1], 2, times, P[:, 1], tb[:, 1]) == "the end blend needs |a| >= 2 |dp| / T_d^2 = 2"
    _, _, _, _, failure = craig.plan_blends(times, np.diff(times), P, np.array([5.0, 2.0 * (1 + 1e-6)]))
    assert failure is None or failure[1][1] != craig.END_BLEND
    # blends that overlap: the velocity jumps by 2 at the two via points around a 0.5 s segment, blends of 2 / a
    times = np.array([0.0, 10.0, 20.0, 20.5, 30.0])
    P = np.array([[0.0], [0.0], [0.0], [1.0], [1.0]])
    _, tb, _, _, failure = craig.plan_blends(times, np.diff(times), P, np.array([3.0]))
    fail, why = failure
    assert fail.tolist() == [2] and why[0] == craig.BLENDS_OVERLAP
    reason = craig.failure_reason(why[0], 2, times, P[:, 0], tb[:, 0])
    assert reason == f"its blends last {2 / 3:.6g} s, longer than the segment (0.5 s)"


def test_record_failure_keeps_the_first_failure_of_each_axis():
    failure = craig.record_failure(None, np.array([True, False, False]), 3, craig.END_BLEND)
    failure = craig.record_failure(failure, np.array([True, True, False]), np.array([5, 6, 7]), craig.STALLED)
    fail, why = failure
    assert fail.tolist() == [3, 6, -1]  # axis 0 keeps its first segment, axis 2 never failed
    assert why.tolist() == [craig.END_BLEND, craig.STALLED, 0]
