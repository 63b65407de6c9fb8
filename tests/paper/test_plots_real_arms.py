"""armtraj.paper.plots.real_arms: the "Real arms" figures draw the durations, torques, tool speeds and ratios given.

Small synthetic inputs of the right shapes (seeded), so each figure is checked for what a reader relies on:
the bars and lines equal the data passed, labelled axes with units, the limits drawn where they are, one
legend entry per motion, and empty or mis-shaped input refused.
"""

import numpy as np
import pytest

from armtraj.paper.plots import real_arms


def _legend(fig):
    return [t.get_text() for t in fig.legends[0].get_texts()]


def test_durations_one_bar_per_motion_with_its_value():
    durations = {"pick": {"ours": 1.25, "toppra": 1.5}, "place": {"ours": 0.75, "toppra": 0.8, "ruckig": 2.0}}
    fig = real_arms.plot_durations(durations)
    (ax,) = fig.axes
    widths = [p.get_width() for p in ax.patches]
    assert widths == [1.25, 1.5, 0.75, 0.8, 2.0]
    assert [t.get_text() for t in ax.texts] == [f"{w:.3g} s" for w in widths]
    assert ax.get_xlabel() == "duration (s)"
    assert [t.get_text() for t in ax.get_yticklabels() if t.get_text()] == ["pick", "place"]
    assert _legend(fig) == ["ours", "toppra"]  # labelled in the first problem's group
    assert ax.get_xlim()[1] == pytest.approx(1.15 * 2.0)
    with pytest.raises(ValueError, match="durations must hold at least one"):
        real_arms.plot_durations({})


def test_torques_one_panel_per_joint_with_the_effort_limits():
    rng = np.random.default_rng(0)
    t = np.linspace(0.0, 2.0, 9)
    curves = {"ours": (t, rng.normal(size=(9, 3))), "toppra": (t, rng.normal(size=(9, 3)))}
    effort = np.array([3.0, 2.0, 1.5])
    fig = real_arms.plot_torques(curves, effort, names=["a", "b", "c"], title="Torques")
    axes = fig.axes
    assert fig._suptitle.get_text() == "Torques"
    assert [ax.get_visible() for ax in axes] == [True, True, True, False]
    for j, ax in enumerate(axes[:3]):
        assert ax.get_ylabel() == f"{'abc'[j]} torque\n(N m)"
        lines = ax.get_lines()
        for k, (label, (tt, tau)) in enumerate(curves.items()):
            assert lines[k].get_label() == label
            np.testing.assert_array_equal(lines[k].get_xdata(), tt)
            np.testing.assert_array_equal(lines[k].get_ydata(), tau[:, j])
        assert sorted(ln.get_ydata()[0] for ln in lines[2:]) == [-effort[j], effort[j]]
        assert ax.get_ylim() == pytest.approx((-1.15 * effort[j], 1.15 * effort[j]))
    assert [ax.get_xlabel() for ax in axes[1:3]] == ["t (s)", "t (s)"]
    assert _legend(fig) == ["ours", "toppra", "effort limit"]
    default = real_arms.plot_torques(curves, effort)
    assert default.axes[0].get_ylabel() == "$q_1$ torque\n(N m)"
    with pytest.raises(ValueError, match="curves must hold at least one"):
        real_arms.plot_torques({}, effort)


def test_tool_speed_one_panel_per_problem_with_the_limit():
    t = np.linspace(0.0, 1.0, 5)
    panels = [("line", {"ours": (t, t * 0.2), "toppra": (t, t * 0.1)}), ("arc", {"ours": (t, 0.25 - t * 0.1)})]
    fig = real_arms.plot_tool_speed(panels, 0.25)
    assert len(fig.axes) == 2
    for ax, (title, curves) in zip(fig.axes, panels):
        assert ax.get_title() == title
        assert (ax.get_xlabel(), ax.get_ylabel()) == ("t (s)", "tool speed (m/s)")
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for label, (tt, v) in curves.items():
            np.testing.assert_array_equal(lines[label].get_xdata(), tt)
            np.testing.assert_array_equal(lines[label].get_ydata(), v)
        np.testing.assert_array_equal(lines["0.25 m/s limit"].get_ydata(), [0.25, 0.25])
        assert ax.get_ylim()[0] == 0.0
    assert _legend(fig) == ["ours", "toppra", "0.25 m/s limit"]
    with pytest.raises(ValueError, match="panels must hold at least one"):
        real_arms.plot_tool_speed([], 0.25)


def test_limit_ratios_against_the_fraction_of_the_duration():
    rng = np.random.default_rng(1)
    kinds = ["velocity", "acceleration", "torque"]
    curves = {"ours": (np.linspace(0, 3.0, 7), rng.uniform(0, 1, (3, 7))),
              "toppra": (np.linspace(0, 4.0, 5), rng.uniform(0, 1, (3, 5)))}
    fig = real_arms.plot_limit_ratios(curves, kinds, title="Ratios")
    assert fig._suptitle.get_text() == "Ratios"
    assert len(fig.axes) == 2
    for ax, (label, (t, ratios)) in zip(fig.axes, curves.items()):
        assert ax.get_title(loc="left") == label
        assert ax.get_ylabel() == "ratio to\nlimit"
        lines = {ln.get_label(): ln for ln in ax.get_lines()}
        for kind, r in zip(kinds, ratios):
            np.testing.assert_allclose(lines[kind].get_xdata(), t / t[-1], rtol=1e-15)
            np.testing.assert_array_equal(lines[kind].get_ydata(), r)
        np.testing.assert_array_equal(lines["limit"].get_ydata(), [1.0, 1.0])
    assert fig.axes[-1].get_xlabel() == "fraction of the duration, t / T"
    assert _legend(fig) == kinds + ["limit"]
    with pytest.raises(ValueError, match=r"ratios of 'bad' must have shape \(3, 4\), got \(2, 4\)"):
        real_arms.plot_limit_ratios({"bad": (np.linspace(0, 1, 4), np.zeros((2, 4)))}, kinds)
    with pytest.raises(ValueError, match="curves must hold at least one"):
        real_arms.plot_limit_ratios({}, kinds)
