"""armtraj.via, the package: what its three planners share (input checks) and the Sec. VI-C measures across them."""

import numpy as np
import pytest

import armtraj
from armtraj import metrics
from armtraj.paper.experiment2 import zigzag_waypoints


@pytest.mark.parametrize(
    "times, points, kwargs, message",
    [
        ([0, 1, 1, 2], np.zeros((4, 2)), {}, r"times must strictly increase, got times\[1\] = 1 s and times\[2\] = 1 s"),
        ([0, 2, 1], np.zeros((3, 2)), {}, "times must strictly increase"),
        ([0, 1, 2], np.zeros((4, 2)), {}, r"points must have shape \(3, n_axes\)"),
        ([0], np.zeros((1, 2)), {}, "at least 2 path points"),
        ([0, 1, np.nan], np.zeros((3, 2)), {}, "times must be finite"),
        ([0, 1, 2], [[0, 0], [1, np.inf], [2, 2]], {}, "points must be finite"),
        ([[0, 1, 2]], np.zeros((3, 2)), {}, "times must be 1-D"),
    ],
)
@pytest.mark.parametrize("which", ["polynomial", "lspb", "spline"])
def test_bad_inputs_raise_with_a_message(times, points, kwargs, message, which):
    fn = {
        "polynomial": armtraj.polynomial_through,
        "lspb": lambda t, p: armtraj.lspb_via(t, p, 1.0),
        "spline": armtraj.spline_through,
    }[which]
    with pytest.raises(ValueError, match=message):
        fn(times, points, **kwargs)


def test_bad_limits_and_options_raise_with_a_message():
    t, p = [0.0, 1.0, 2.0], np.zeros((3, 2))
    with pytest.raises(ValueError, match="amax must be > 0 on every axis, got"):
        armtraj.lspb_via(t, p + np.array([[0.0], [1.0], [0.0]]), 0.0)  # both axes move (0 is taken on a still one)
    with pytest.raises(ValueError, match="amax must be > 0"):
        armtraj.lspb_via(t, p, -1.0)
    with pytest.raises(ValueError, match=r"amax must be a scalar or have shape \(2,\)"):
        armtraj.lspb_via(t, p, [1.0, 1.0, 1.0])
    with pytest.raises(ValueError, match="fake_waypoints must be True or False"):
        armtraj.lspb_via(t, p, 1.0, fake_waypoints="yes")
    with pytest.raises(ValueError, match=r"v0 must be a scalar or have shape \(2,\)"):
        armtraj.polynomial_through(t, p, v0=[1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"vf must be a scalar or have shape \(2,\)"):
        armtraj.spline_through(t, p, vf=[1.0])


# --- the measures used in the book ---


def test_oscillation_of_a_monotone_cubic_is_nil():
    traj = armtraj.cubic([0.0, 1.0], [1.0, -1.0], tf=2.0)
    osc = metrics.oscillation(traj, [0.0, 2.0], [[0.0, 1.0], [1.0, -1.0]])
    assert osc["sign_changes"].tolist() == [0, 0] and osc["reversals"].tolist() == [0, 0]
    np.testing.assert_allclose(osc["overshoot"], 0.0, atol=1e-12)
    np.testing.assert_allclose(osc["peak_velocity"], [0.75, 1.5], rtol=1e-6)  # 3 d / (2 T)


def test_chord_deviation_is_zero_on_lspb_linear_parts_between_interior_via_points():
    times, points = zigzag_waypoints(4)
    traj = armtraj.lspb_via(times, points, 0.025)
    lin = metrics.waypoint_chord_deviation(traj, times, points, linear_only=True)
    np.testing.assert_allclose(lin[1:-1], 0.0, atol=1e-12)  # lines aimed at both via points
    poly = armtraj.polynomial_through(times, points)
    assert np.all(metrics.waypoint_chord_deviation(poly, times, points) > 1e-3)


def test_polynomial_oscillates_more_than_the_spline_as_waypoints_are_added():
    # the paper's Sec. VI-C claim, on the zigzag extension of Experiment II
    over_poly, over_spline = [], []
    for n in range(2, 9):
        times, points = zigzag_waypoints(n)
        over_poly.append(metrics.oscillation(armtraj.polynomial_through(times, points), times, points)["overshoot"].max())
        over_spline.append(metrics.oscillation(armtraj.spline_through(times, points), times, points)["overshoot"].max())
    assert np.all(np.diff(over_poly[1:]) > 0)  # grows with every waypoint added from 3 on
    assert over_poly[-1] > 10 * over_spline[-1]
