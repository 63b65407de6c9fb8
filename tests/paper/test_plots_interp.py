"""armtraj.paper.plots.interp: the one-axis family figure draws each trajectory's own samples, labelled with units."""

import numpy as np

import armtraj
from armtraj.paper.plots.interp import plot_family


def test_each_row_draws_each_trajectorys_samples_and_marks_its_blends():
    lspb = armtraj.lspb([0.0], [1.0], 4.0, vmax=[0.4])
    cub = armtraj.cubic([0.0], [1.0], 4.0)
    t = np.linspace(0.0, 4.0, 33)
    series = {name: tuple(x[:, 0] for x in traj.evaluate(t)) for name, traj in (("cubic", cub), ("LSPB", lspb))}
    fig = plot_family(t, series, unit="rad", title="Fig. X", breakpoints={"LSPB": lspb.breakpoints[1:-1]})
    axes = fig.axes
    assert [ax.get_ylabel() for ax in axes] == ["position (rad)", "velocity (rad/s)", "acceleration (rad/s²)"]
    assert axes[-1].get_xlabel() == "time t (s)" and axes[0].get_title() == "Fig. X"
    assert [t_.get_text() for t_ in axes[0].get_legend().get_texts()] == ["cubic", "LSPB"]
    for row, ax in enumerate(axes):
        lines = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-"]
        for line, name in zip(lines, series):
            np.testing.assert_array_equal(line.get_xdata(), t)
            np.testing.assert_array_equal(line.get_ydata(), series[name][row])
    marks = [ln.get_xdata()[0] for ln in axes[1].get_lines() if ln.get_linestyle() == ":"]
    np.testing.assert_allclose(marks, lspb.breakpoints[1:-1])
    assert len(marks) == 2  # the two blend ends of a rest-to-rest LSPB
