"""armtraj.via.pseudo: pseudo via points (fake waypoints), Newton's method on every axis at once."""

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from armtraj import via
from armtraj.via.craig import END_BLEND
from armtraj.via.pseudo import pseudo_via_points
from via_checks import path_data


def ample_amax(times, theta, rng):
    """Per axis, a few times the largest ``4 |dp| / T_d^2`` of any segment: every blend real and short."""
    need = (4 * np.abs(np.diff(theta, axis=0)) / np.diff(times)[:, None] ** 2).max(axis=0)
    return np.maximum(need, 1e-9) * rng.uniform(4.0, 10.0, theta.shape[1])


def craig_velocities(times, phi, A):
    """Craig's line velocities through ``phi``, re-typed here: chords inside (eq. 7.20), eqs. 7.24-7.26 at the ends."""
    td = np.diff(times)
    vel = np.diff(phi, axis=0) / td[:, None]
    for row, dist in ((0, phi[1] - phi[0]), (-1, phi[-1] - phi[-2])):
        T = td[row]
        t1 = T - np.sqrt(T**2 - 2 * np.abs(dist) / A)
        vel[row] = dist / (T - t1 / 2)
    return vel


@settings(max_examples=25, deadline=None)
@given(m=st.integers(3, 8), n=st.integers(1, 4), seed=st.integers(0, 2**32 - 1))
@example(m=3, n=1, seed=5)  # the velocity hardly changes at the one via point: its pseudo point is almost the point
def test_the_blends_around_the_pseudo_points_pass_the_real_ones(m, n, seed):
    times, theta, rng = path_data(m, n, seed)
    A = ample_amax(times, theta, rng)
    phi, failure = pseudo_via_points(times, np.diff(times), theta, A)
    assert failure is None
    np.testing.assert_array_equal(phi[[0, -1]], theta[[0, -1]])  # the ends stay at the real points
    # a blend centred on a via point passes dv |dv| / (8 A) beyond the point its lines aim at (blend_miss)
    dv = np.diff(craig_velocities(times, phi, A), axis=0)
    scale = np.abs(theta).max()
    miss = dv * np.abs(dv) / (8 * A)
    np.testing.assert_allclose(phi[1:-1] + miss, theta[1:-1], rtol=0, atol=1e-9 * scale)
    # the lines aim elsewhere by what the blends would miss (where that is not negligible: a via point where the
    # velocity hardly changes, as m = 3, n = 1, seed = 5 has, needs no pseudo point)
    big = np.abs(miss) > 1e-6 * scale
    assert np.all(np.abs(phi - theta)[1:-1][big] > 0.5 * np.abs(miss[big]))


@settings(max_examples=15, deadline=None)
@given(m=st.integers(3, 7), seed=st.integers(0, 2**32 - 1), k_space=st.floats(1e-4, 1e4), k_time=st.floats(1e-3, 1e3))
def test_pseudo_points_scale_with_the_units(m, seed, k_space, k_time):
    # positions k_space times larger and times k_time times longer (amax by k_space / k_time^2): the same path
    times, theta, rng = path_data(m, 2, seed)
    A = ample_amax(times, theta, rng)
    phi, _ = pseudo_via_points(times, np.diff(times), theta, A)
    scaled, failure = pseudo_via_points(times * k_time, np.diff(times * k_time), theta * k_space, A * k_space / k_time**2)
    assert failure is None
    np.testing.assert_allclose(scaled / k_space, phi, rtol=0, atol=1e-8 * np.abs(theta).max())


def test_two_points_are_their_own_pseudo_points():
    theta = np.array([[0.0, 1.0], [2.0, -1.0]])
    phi, failure = pseudo_via_points(np.array([0.0, 3.0]), np.array([3.0]), theta, np.array([1.0, 1.0]))
    assert failure is None and phi is not theta
    np.testing.assert_array_equal(phi, theta)


def test_an_axis_whose_end_blend_cannot_be_real_fails_alone_at_its_segment():
    # axis 0 moves 1 in the first segment of 1 s: its end blend needs |a| >= 2 |dp| / T_d^2 = 2 (Craig eq. 7.25);
    # with 1.5 it is not real, whatever the pseudo points; axis 1 (a gentle motion, ample amax) is planned
    times = np.array([0.0, 1.0, 3.0, 4.0])
    theta = np.array([[0.0, 0.0], [1.0, 0.1], [1.0, 0.2], [1.0, 0.3]])
    phi, failure = pseudo_via_points(times, np.diff(times), theta, np.array([1.5, 5.0]))
    fail, why = failure
    assert fail.tolist() == [0, -1] and why[0] == END_BLEND
    # at an amax that lspb_via's bisection finds feasible for it, the same axis is planned
    need = via.min_amax(times, theta, fake_waypoints=True)
    assert need[0] > 2.0
    _, failure = pseudo_via_points(times, np.diff(times), theta, np.array([need[0], 5.0]))
    assert failure is None
