"""armtraj.paper.plots.workspace: the workspace map draws the grid given, the singular curves and the paths."""

import numpy as np
import pytest

import armtraj
from armtraj.paper import LINK_LENGTHS
from armtraj.paper.analysis import manipulability_grid, singular_curves
from armtraj.paper.plots.workspace import plot_manipulability, plot_peak_speed


@pytest.mark.parametrize("measure, label", [("det", "|det J_v| (m³)"), ("ratio", "volume ratio")])
def test_the_map_is_the_grid_with_its_curves_and_paths_labelled(measure, label):
    arm = armtraj.articulated(*LINK_LENGTHS)
    grid = manipulability_grid(arm, np.linspace(-0.6, 0.6, 9), np.linspace(0.0, 0.9, 7), measure=measure)
    curves = singular_curves(arm, n=19)
    path = np.random.default_rng(0).uniform(-0.3, 0.3, (11, 3))
    fig = plot_manipulability(grid, curves=curves, paths={"plan": path}, title="T")
    ax = fig.axes[0]
    mesh = ax.collections[0]
    np.testing.assert_array_equal(mesh.get_array().ravel(), grid.value.ravel())
    np.testing.assert_array_equal(np.ma.getmaskarray(mesh.get_array()).ravel(), grid.value.mask.ravel())
    assert fig.axes[1].get_ylabel().startswith(label)  # the colour bar says what is mapped
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_title()) == ("x (m), section y = 0", "z (m)", "T")
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    for name, (r, z) in curves.items():
        np.testing.assert_array_equal(lines[f"singular: {name}"].get_xdata(), r)
        np.testing.assert_array_equal(lines[f"singular: {name}"].get_ydata(), z)
    np.testing.assert_array_equal(lines["plan"].get_xdata(), path[:, 0])  # the x-z projection
    np.testing.assert_array_equal(lines["plan"].get_ydata(), path[:, 2])
    assert len(ax.get_legend().get_texts()) == len(curves) + 1


def test_peak_speed_is_drawn_log_log_one_curve_per_plan():
    offsets = np.geomspace(1e-3, 1e-1, 5)
    peaks = {"task": 0.01 / offsets, "joint": np.full(5, 0.2)}
    fig = plot_peak_speed(offsets, peaks, title="T")
    ax = fig.axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    assert ax.get_xlabel().endswith("(m)") and ax.get_ylabel().endswith("(rad/s)")
    for line, (name, p) in zip(ax.get_lines(), peaks.items()):
        assert line.get_label() == name
        np.testing.assert_array_equal(line.get_xdata(), offsets)
        np.testing.assert_array_equal(line.get_ydata(), p)
