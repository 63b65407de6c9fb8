"""armtraj.paper.plots.profiles: the profile figures (paper Figs. 6-13) draw the motions given, one column per space,
rows position / velocity / acceleration labelled with their units, the paper's caption as title."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from armtraj import paper
from armtraj.paper import experiment1 as ex1
from armtraj.paper.plots.profiles import plot_profiles, profile_units

ROBOTS = ex1.robots()


def test_plot_profiles_labels_units_by_joint_type():
    robot = ROBOTS["cartesian"]
    t = np.linspace(0, 10, 51)
    task, joint = ex1.both_spaces(robot, ex1.plan(robot, "task", "lspb"), "task", t)
    fig = plot_profiles([task, joint], joint_types=robot.joint_types, planned="task", breakpoints=[0, 2, 8, 10])
    axes = np.array(fig.axes).reshape(3, 2)
    assert [ax.get_ylabel() for ax in axes[:, 1]] == ["position (m)", "velocity (m/s)", "acceleration (m/s$^2$)"]
    assert axes[0, 0].get_title() == "Task space (planned)" and axes[0, 1].get_title() == "Joint space (mapped)"
    assert [t.get_text() for t in axes[0, 1].get_legend().get_texts()] == ["q1", "q2", "q3", "segment joint"]
    fig_r = plot_profiles([joint], joint_types="RRR")
    assert fig_r.axes[1].get_ylabel() == "velocity (rad/s)"
    with pytest.raises(ValueError, match="joint_types"):
        plot_profiles([joint])
    plt.close("all")


def test_the_lines_are_the_motions_samples_and_the_title_is_the_papers_caption():
    robot = ROBOTS["articulated"]
    t = np.linspace(0.0, 10.0, 41)
    task, joint = ex1.both_spaces(robot, ex1.plan(robot, "joint", "cubic"), "joint", t)
    fig = plot_profiles([task, joint], paper.caption(6), joint_types=robot.joint_types, planned="joint")
    assert fig._suptitle.get_text() == "Fig. 6: " + paper.FIGURES[6]
    axes = np.array(fig.axes).reshape(3, 2)
    for col, m in enumerate((task, joint)):
        for row, data in enumerate((m.pos, m.vel, m.acc)):
            lines = axes[row, col].get_lines()
            assert len(lines) == 3  # no breakpoints given: no segment-joint lines
            for i, line in enumerate(lines):
                np.testing.assert_array_equal(line.get_xdata(), m.t)
                np.testing.assert_array_equal(line.get_ydata(), data[:, i])
        assert axes[-1, col].get_xlabel() == "t (s)"
    assert axes[0, 1].get_title() == "Joint space (planned)"


def test_mixed_joint_units_are_named_per_line():
    assert profile_units("joint", "RRP") == [("q1", "rad"), ("q2", "rad"), ("q3", "m")]
    robot = ROBOTS["cartesian"]
    t = np.linspace(0.0, 10.0, 11)
    _, joint = ex1.both_spaces(robot, ex1.plan(robot, "joint", "cubic"), "joint", t)
    fig = plot_profiles([joint], joint_types="RRP")
    ax = fig.axes[1]
    assert ax.get_ylabel() == "velocity (mixed units)"
    assert [ln.get_label() for ln in ax.get_lines()] == ["q1 (rad/s)", "q2 (rad/s)", "q3 (m/s)"]
    with pytest.raises(ValueError, match="space must be 'task' or 'joint'"):
        profile_units("cartesian")
    with pytest.raises(ValueError, match=r"motions\[0\] must be an armtraj.Motion"):
        plot_profiles([np.zeros((3, 3))])
    with pytest.raises(ValueError, match="planned must be"):
        plot_profiles([joint], joint_types="PPP", planned="both")
