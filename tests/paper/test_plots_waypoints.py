"""armtraj.paper.plots.waypoints: the waypoint figures (paper Figs. 16-23) draw the paths, axes and measures given."""

import numpy as np
import pytest

from armtraj import paper
from armtraj.paper import experiment2 as ex2
from armtraj.paper.plots.waypoints import plot_axis_through, plot_growth, plot_task_paths


@pytest.fixture(scope="module")
def plans():
    arm = ex2.robots()["articulated"]
    t = np.linspace(0.0, 30.0, 61)
    return t, {m: ex2.plan(arm, "task", m)(t) for m in ("polynomial", "lspb")}


def test_the_task_paths_are_drawn_in_the_top_and_side_views_with_the_path_points(plans):
    _, paths = plans
    way = np.asarray(paper.EXPERIMENT_2.points)
    fig = plot_task_paths(paths, way, paper.caption(17), marks={"lspb": way[1:3]}, zooms=[(1, 0.05)])
    top, side, zoom = fig.axes
    assert fig._suptitle.get_text() == paper.caption(17)
    assert (top.get_xlabel(), top.get_ylabel(), side.get_ylabel()) == ("x (m)", "y (m)", "z (m)")
    for ax, j in ((top, 1), (side, 2)):
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for label, p in paths.items():
            np.testing.assert_array_equal(lines[label].get_xdata(), p[:, 0])
            np.testing.assert_array_equal(lines[label].get_ydata(), p[:, j])
        np.testing.assert_array_equal(lines["path points"].get_ydata(), way[:, j])
        assert [a.get_text() for a in ax.texts] == [str(k) for k in range(len(way))]
    np.testing.assert_allclose(zoom.get_xlim(), (way[1, 0] - 0.05, way[1, 0] + 0.05))
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["polynomial", "lspb", "path points", "position at the path point's time"]
    with pytest.raises(ValueError, match=r"waypoints must have shape \(N, 3\)"):
        plot_task_paths(paths, way[:, :2])
    with pytest.raises(ValueError, match="zooms must be"):
        plot_task_paths(paths, way, zooms=[(9, 0.1)])


def test_one_axis_against_time_with_its_path_points(plans):
    t, paths = plans
    times, way = np.asarray(paper.EXPERIMENT_2.times), np.asarray(paper.EXPERIMENT_2.points)
    fig = plot_axis_through(t, {k: p[:, 0] for k, p in paths.items()}, times, way[:, 0], "x (m)", title="T")
    ax = fig.axes[0]
    lines = ax.get_lines()
    for line, p in zip(lines, paths.values()):
        np.testing.assert_array_equal(line.get_ydata(), p[:, 0])
    np.testing.assert_array_equal(lines[-1].get_xdata(), times)
    np.testing.assert_array_equal(lines[-1].get_ydata(), way[:, 0])
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("t (s)", "x (m)")
    with pytest.raises(ValueError, match="must have shape"):
        plot_axis_through(t, {"bad": t[:-1]}, times, way[:, 0], "x (m)")


def test_the_growth_panels_draw_each_method_against_the_waypoint_count():
    n = np.arange(2, 7)
    series = {"polynomial": {"peak_velocity": 2.0 ** n, "overshoot": 0.01 * n},
              "spline": {"peak_velocity": 1.0 + 0 * n, "overshoot": 0.001 * n}}
    quantities = [("peak_velocity", "peak |v| (m/s)"), ("overshoot", "overshoot (m)")]
    fig = plot_growth(n, series, quantities, title="growth")
    assert [ax.get_ylabel() for ax in fig.axes] == ["peak |v| (m/s)", "overshoot (m)"]
    for ax, (key, _) in zip(fig.axes, quantities):
        assert ax.get_yscale() == "log" and ax.get_xlabel() == "waypoints"
        for line, (method, values) in zip(ax.get_lines(), series.items()):
            assert line.get_label() == method
            np.testing.assert_array_equal(line.get_xdata(), n)
            np.testing.assert_array_equal(line.get_ydata(), values[key])
    with pytest.raises(ValueError, match="need at least one quantity"):
        plot_growth(n, {}, quantities)
