"""armtraj.paper.plots.own_robot: the own-robot chapter's figures draw the rates, distances and sweeps given."""

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pytest

from armtraj.paper.plots.own_robot import (plot_approach_sweeps, plot_joint_rates, plot_line_distance,
                                           plot_singularity_sweep)


@pytest.fixture(autouse=True)
def _style_and_close():
    with mpl.rc_context():  # the functions apply the book's style: keep it out of the other tests
        yield
    plt.close("all")


def test_joint_rates_one_panel_per_plan_one_line_per_joint():
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 4.0, 21)
    rates = {"joint-space quintic": rng.normal(size=(21, 6)), "pose path": rng.normal(size=(21, 6))}
    fig = plot_joint_rates(t, rates, title="T")
    assert [ax.get_title() for ax in fig.axes] == list(rates)
    assert fig.axes[0].get_ylabel() == "joint rate (rad/s)" and fig._suptitle.get_text() == "T"
    for ax, qd in zip(fig.axes, rates.values()):
        assert ax.get_xlabel() == "time t (s)"
        for i, line in enumerate(ax.get_lines()):
            np.testing.assert_array_equal(line.get_ydata(), qd[:, i])
    assert len(fig.axes[-1].get_legend().get_texts()) == 6


def test_line_distance_in_mm_and_angle_in_degrees():
    t = np.linspace(0.0, 4.0, 21)
    dist, angle = 0.01 * np.sin(t), 0.1 * t
    fig = plot_line_distance(t, dist, angle)
    left, right = fig.axes
    np.testing.assert_allclose(left.get_lines()[0].get_ydata(), 1e3 * dist, rtol=1e-15)
    np.testing.assert_allclose(right.get_lines()[0].get_ydata(), np.degrees(angle), rtol=1e-15)
    assert (left.get_ylabel(), right.get_ylabel()) == ("distance (mm)", "angle (deg)")
    assert len(left.get_legend().get_texts()) == 2  # one legend for both axes


def test_the_sweeps_are_drawn_log_log_with_the_one_over_offset_guide():
    offset = np.array([0.1, 0.03, 0.01])
    fig = plot_singularity_sweep(offset, 2.0 / offset, offset**2)
    ax = fig.axes[0]
    assert ax.get_xscale() == ax.get_yscale() == "log"
    np.testing.assert_array_equal(ax.get_lines()[0].get_ydata(), 2.0 / offset)
    np.testing.assert_array_equal(ax.get_lines()[1].get_ydata(), offset**2)
    sweeps = {"elbow (q3 = 0)": {"offset": -offset, "peak_rate": 3.0 / offset + 1.0}}
    fig = plot_approach_sweeps(sweeps)
    data, guide = fig.axes[0].get_lines()
    np.testing.assert_array_equal(data.get_xdata(), offset)  # offsets drawn by size
    np.testing.assert_array_equal(data.get_ydata(), 3.0 / offset + 1.0)
    # the guide has slope -1 through the first point
    np.testing.assert_allclose(guide.get_ydata() * guide.get_xdata(), data.get_ydata()[0] * offset[0], rtol=1e-14)
    assert fig.axes[0].get_legend().get_title().get_text() == "dotted: slope -1"
