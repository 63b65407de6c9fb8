"""Figures of the Beyond chapter: they draw exactly the data given, label axes with units, reject bad input."""

import numpy as np
import pytest

import armtraj
from armtraj.paper.plots.beyond import (
    plot_limit_check,
    plot_method_comparison,
    plot_velocity_profiles,
    plot_waypoint_interpolants,
)


def test_method_comparison_draws_each_curve_on_four_labelled_axes():
    t = np.linspace(0.0, 1.0, 11)
    curves = {"a": (t, t, 2 * t, 3 * t, 4 * t), "b": (t, -t, -2 * t, -3 * t, -4 * t)}
    fig = plot_method_comparison(curves, "x", "m")
    axes = fig.axes
    assert len(axes) == 4
    assert [ax.get_ylabel() for ax in axes] == [
        "x position\n(m)", "x velocity\n(m/s)", "x acceleration\n(m/s$^2$)", "x jerk\n(m/s$^3$)"]
    assert axes[-1].get_xlabel() == "t (s)"
    for k, ax in enumerate(axes):
        lines = ax.get_lines()
        assert [ln.get_label() for ln in lines] == ["a", "b"]
        np.testing.assert_array_equal(lines[0].get_ydata(), (k + 1) * t)
        np.testing.assert_array_equal(lines[1].get_ydata(), -(k + 1) * t)


@pytest.mark.parametrize(
    "curves, match",
    [({}, "at least one"), ({"a": (np.zeros(3), np.zeros(3))}, "five 1-D arrays"),
     ({"a": (np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(4))}, "five 1-D arrays")],
)
def test_method_comparison_rejects_bad_curves(curves, match):
    with pytest.raises(ValueError, match=match):
        plot_method_comparison(curves, "x", "m")


def test_velocity_profiles_show_the_limit_and_every_move():
    traj = armtraj.trapezoid([0.0], [0.1], vmax=0.05, amax=0.025)
    t = traj.sample(101)
    v = traj.evaluate(t)[1][:, 0]
    fig = plot_velocity_profiles([("move", t, v)], vmax=0.05, unit="m")
    ax = fig.axes[0]
    lines = ax.get_lines()
    np.testing.assert_array_equal(lines[0].get_ydata(), v)
    assert lines[1].get_ydata()[0] == 0.05  # the dashed limit
    assert ax.get_ylabel() == "velocity (m/s)" and ax.get_xlabel() == "t (s)"
    assert ax.get_ylim()[1] > 0.05


def test_waypoint_interpolants_positions_and_velocities_per_axis():
    times, points = np.array([0.0, 1.0, 2.0]), np.array([[0.0, 1.0], [1.0, 0.0], [0.0, 1.0]])
    traj = armtraj.spline_through(times, points)
    t = traj.sample(51)
    p, v, _ = traj.evaluate(t)
    fig = plot_waypoint_interpolants(times, points, {"spline": (t, p, v)}, names=("a", "b"), unit="rad")
    axes = np.array(fig.axes).reshape(2, 2)
    assert axes[1, 0].get_ylabel() == "b (rad)" and axes[1, 1].get_ylabel() == "b velocity (rad/s)"
    np.testing.assert_array_equal(axes[0, 0].get_lines()[0].get_ydata(), p[:, 0])
    np.testing.assert_array_equal(axes[0, 1].get_lines()[0].get_ydata(), v[:, 0])
    np.testing.assert_array_equal(axes[1, 0].get_lines()[1].get_ydata(), points[:, 1])  # the path points
    with pytest.raises(ValueError, match=r"points must have shape \(3, n_axes\)"):
        plot_waypoint_interpolants(times, points[:2], {"spline": (t, p, v)})


def test_limit_check_shades_exactly_the_reported_intervals():
    t = np.linspace(0.0, 2 * np.pi, 2001)
    vel = np.column_stack([np.sin(t), 0.2 * np.cos(t)])
    report = armtraj.check_limits(t, vel, None, vmax=0.5, amax=None)
    intervals = [c.intervals for c in report.checks]
    fig = plot_limit_check(t, vel, 0.5, intervals, names=["q1", "q2"], unit="rad/s")
    ax = fig.axes[0]
    spans = [p for p in ax.patches]
    assert len(spans) == sum(len(i) for i in intervals) == 2
    xs = sorted((s.get_x(), s.get_x() + s.get_width()) for s in spans)  # axvspan: Rectangles
    np.testing.assert_allclose(xs, sorted(intervals[0]), atol=1e-12)
    assert ax.get_ylabel() == "velocity (rad/s)"
