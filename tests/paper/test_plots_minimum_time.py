"""armtraj.paper.plots.minimum_time: velocity, acceleration and jerk of each timing, one column per timing."""

import numpy as np

from armtraj.paper.plots.minimum_time import plot_timing_profiles


def test_each_panel_draws_every_axis_of_its_timing_with_units():
    rng = np.random.default_rng(0)
    curves = {}
    for label, n in (("trapezoid", 21), ("S-curve", 31)):
        t = np.linspace(0.0, 2.0, n)
        curves[label] = (t, *(rng.normal(size=(n, 2)) for _ in range(3)))
    fig = plot_timing_profiles(curves, ("q1", "q2"), unit="m", title="timings")
    axes = np.array(fig.axes).reshape(3, 2)
    assert [ax.get_ylabel() for ax in axes[:, 0]] == ["velocity (m/s)", "acceleration (m/s$^2$)", "jerk (m/s$^3$)"]
    assert [ax.get_title() for ax in axes[0]] == ["trapezoid", "S-curve"]
    assert all(ax.get_xlabel() == "time (s)" for ax in axes[-1])
    assert fig._suptitle.get_text() == "timings"
    assert [t.get_text() for t in axes[0, 0].get_legend().get_texts()] == ["q1", "q2"]
    for col, label in enumerate(curves):
        t, *rows = curves[label]
        for row, values in enumerate(rows):
            lines = axes[row, col].get_lines()
            assert len(lines) == 2
            for i, line in enumerate(lines):
                np.testing.assert_array_equal(line.get_xdata(), t)
                np.testing.assert_array_equal(line.get_ydata(), values[:, i])
