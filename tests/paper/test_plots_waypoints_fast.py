"""armtraj.paper.plots.waypoints_fast: joint paths in joint-angle planes and joint rates drawn as given.

Synthetic seeded samples of the right shapes: each waypoint set's row draws every method's (q1, q2) and
(q1, q3) with the waypoints marked and numbered; the rates figure draws velocity, acceleration and jerk per
joint for every method, the limits at plus and minus, the jerk axes at +-jerk_range jmax; empty input refused.
"""

import numpy as np
import pytest

from armtraj.paper.plots import waypoints_fast


def _legend(fig):
    return [t.get_text() for t in fig.legends[0].get_texts()]


def test_joint_paths_one_row_per_waypoint_set():
    rng = np.random.default_rng(0)
    panels = [
        ("set A", rng.normal(size=(3, 3)), {"spline": rng.normal(size=(8, 3)), "lspb": rng.normal(size=(6, 3))}),
        ("set B", rng.normal(size=(5, 3)), {"spline": rng.normal(size=(8, 3)), "lspb": rng.normal(size=(6, 3))}),
    ]
    fig = waypoints_fast.plot_joint_paths(panels, unit="deg")
    assert len(fig.axes) == 4
    for r, (title, points, curves) in enumerate(panels):
        for c, j in enumerate((1, 2)):
            ax = fig.axes[2 * r + c]
            assert ax.get_title() == title
            assert (ax.get_xlabel(), ax.get_ylabel()) == ("$q_1$ (deg)", f"$q_{j + 1}$ (deg)")
            lines = {ln.get_label(): ln for ln in ax.get_lines()}
            for label, q in curves.items():
                np.testing.assert_array_equal(lines[label].get_xdata(), q[:, 0])
                np.testing.assert_array_equal(lines[label].get_ydata(), q[:, j])
            np.testing.assert_array_equal(lines["waypoints"].get_xdata(), points[:, 0])
            np.testing.assert_array_equal(lines["waypoints"].get_ydata(), points[:, j])
            assert [a.get_text() for a in ax.texts] == [str(n) for n in range(len(points))]
    assert _legend(fig) == ["spline", "lspb", "waypoints"]
    with pytest.raises(ValueError, match="panels must hold at least one"):
        waypoints_fast.plot_joint_paths([])


def test_joint_rates_rows_of_velocity_acceleration_jerk_per_joint():
    rng = np.random.default_rng(1)
    t = np.linspace(0.0, 1.0, 7)
    curves = {m: (t, *(rng.normal(size=(7, 3)) for _ in range(3))) for m in ("ours", "ruckig")}
    curves["ours"][3][2, 1] = np.nan  # a jerk left undefined at an acceleration jump
    vmax, amax, jmax = 1.5, 4.0, 30.0
    fig = waypoints_fast.plot_joint_rates(curves, vmax, amax, jmax, names=("a", "b", "c"), title="Rates", jerk_range=2.0)
    axes = np.array(fig.axes).reshape(3, 3)
    assert fig._suptitle.get_text() == "Rates"
    assert [ax.get_title() for ax in axes[0]] == ["a", "b", "c"]
    assert [ax.get_ylabel() for ax in axes[:, 0]] == ["joint velocity\n(rad/s)", "joint acceleration\n(rad/s$^2$)",
                                                     "joint jerk\n(rad/s$^3$)"]
    assert [ax.get_xlabel() for ax in axes[-1]] == ["t (s)"] * 3
    for r, limit in enumerate((vmax, amax, jmax)):
        for c in range(3):
            ax = axes[r, c]
            lines = ax.get_lines()
            for k, (label, (tt, *rates)) in enumerate(curves.items()):
                assert lines[k].get_label() == label
                np.testing.assert_array_equal(lines[k].get_xdata(), tt)
                np.testing.assert_array_equal(lines[k].get_ydata(), rates[r][:, c])  # NaN where given NaN
            assert sorted(ln.get_ydata()[0] for ln in lines[2:]) == [-limit, limit]
    for ax in axes[2]:
        assert ax.get_ylim() == pytest.approx((-2.0 * jmax, 2.0 * jmax))
    assert _legend(fig) == ["ours", "ruckig", "limit"]
    with pytest.raises(ValueError, match="curves must hold at least one"):
        waypoints_fast.plot_joint_rates({}, vmax, amax, jmax)
