"""armtraj.paper.plots.tool_waypoints: the tool's paths and motion drawn as given.

Synthetic seeded samples of the right shapes: the top and side views draw each case's (x, y) and (x, z),
the waypoints marked and numbered, a blend sphere of the given radius around each interior waypoint; the
motion figure draws each case's tool speed with its cap and one case's joint rates with the largest limits.
"""

import numpy as np
import pytest

from armtraj.paper.plots import tool_waypoints


@pytest.fixture
def paths():
    rng = np.random.default_rng(0)
    points = rng.uniform(-0.5, 0.5, (4, 3))
    curves = {"blended": rng.uniform(-0.5, 0.5, (11, 3)), "stop at each": rng.uniform(-0.5, 0.5, (7, 3))}
    return points, curves


@pytest.mark.parametrize("scale", [1.0, 1e-3])
def test_tool_paths_in_the_top_and_side_views(paths, scale):
    points, curves = (paths[0] * scale, {k: v * scale for k, v in paths[1].items()})
    radius = 0.02 * scale
    fig = tool_waypoints.plot_tool_paths(points, curves, radius=radius)
    top, side = fig.axes
    for ax, j, name, title in ((top, 1, "y", "top view"), (side, 2, "z", "side view")):
        assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == ("x (m)", f"{name} (m)", title)
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for label, x in curves.items():
            np.testing.assert_array_equal(lines[label].get_xdata(), x[:, 0])
            np.testing.assert_array_equal(lines[label].get_ydata(), x[:, j])
        np.testing.assert_array_equal(lines["waypoints"].get_xdata(), points[:, 0])
        np.testing.assert_array_equal(lines["waypoints"].get_ydata(), points[:, j])
        assert [a.get_text() for a in ax.texts] == ["0", "1", "2", "3"]
        spheres = [ln for ln in ax.get_lines() if ln.get_linestyle() == ":"]
        assert len(spheres) == 2  # the interior waypoints only
        for ln, p in zip(spheres, points[1:3]):
            d = np.hypot(ln.get_xdata() - p[0], ln.get_ydata() - p[j])
            np.testing.assert_allclose(d, radius, rtol=1e-12)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert legend == ["blended", "stop at each", "waypoints", "blend sphere"]


def test_tool_paths_without_spheres_and_refusing_no_curves(paths):
    points, curves = paths
    fig = tool_waypoints.plot_tool_paths(points, curves)
    assert all(ln.get_linestyle() != ":" for ax in fig.axes for ln in ax.get_lines())
    assert "blend sphere" not in [t.get_text() for t in fig.legends[0].get_texts()]
    with pytest.raises(ValueError, match="curves must hold at least one"):
        tool_waypoints.plot_tool_paths(points, {})


def test_tool_motion_draws_speeds_caps_and_one_cases_joint_rates():
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 2.0, 9)
    speeds = {"blended": (t, rng.uniform(0, 0.3, 9)), "stop at each": (t[:5], rng.uniform(0, 0.3, 5))}
    qd, qdd = rng.normal(size=(9, 3)), rng.normal(size=(9, 3))
    vmax, amax = np.array([1.0, 2.0, 1.5]), np.array([4.0, 3.0, 5.0])
    fig = tool_waypoints.plot_tool_motion(speeds, ("blended", t, qd, qdd), vmax, amax, 0.25)
    ax_v, ax_qd, ax_qdd = fig.axes
    assert ax_v.get_ylabel() == "tool speed (m/s)"
    lines = {ln.get_label(): ln for ln in ax_v.get_lines()}
    for label, (tt, v) in speeds.items():
        np.testing.assert_array_equal(lines[label].get_xdata(), tt)
        np.testing.assert_array_equal(lines[label].get_ydata(), v)
    np.testing.assert_array_equal(lines["tool cap 0.25 m/s"].get_ydata(), [0.25, 0.25])
    assert [t_.get_text() for t_ in ax_v.get_legend().get_texts()] == ["blended", "stop at each", "tool cap 0.25 m/s"]
    for ax, y, bound, unit, what in ((ax_qd, qd, 2.0, "joint velocity (rad/s)", "velocities"),
                                      (ax_qdd, qdd, 5.0, "joint acceleration (rad/s$^2$)", "accelerations")):
        assert ax.get_ylabel() == unit
        assert ax.get_title() == f"blended: joint {what}"
        drawn = ax.get_lines()
        for j in range(3):
            assert drawn[j].get_label() == f"$q_{j + 1}$"
            np.testing.assert_array_equal(drawn[j].get_xdata(), t)
            np.testing.assert_array_equal(drawn[j].get_ydata(), y[:, j])
        assert sorted(ln.get_ydata()[0] for ln in drawn[3:]) == [-bound, bound]  # the largest limit, at +-
    assert [t_.get_text() for t_ in ax_qd.get_legend().get_texts()] == ["$q_1$", "$q_2$", "$q_3$"]
    assert [ax.get_xlabel() for ax in (ax_v, ax_qd, ax_qdd)] == ["t (s)"] * 3  # every panel's own time axis
