"""armtraj.paper.plots.time_optimal: the phase plane and the limit ratios draw the timing's own data."""

import numpy as np
import pytest

from armtraj.paper.plots.time_optimal import plot_limit_ratios, plot_phase_plane


def test_the_phase_plane_draws_the_limit_curves_sets_and_profiles():
    rng = np.random.default_rng(0)
    s = np.linspace(0.0, 1.0, 50)
    sd_v, sd_a = 2.0 + rng.uniform(size=50), 1.5 + rng.uniform(size=50)
    sd_a[10] = np.inf  # unbounded there: no limit
    grid = np.linspace(0.0, 1.0, 11)
    K = np.column_stack([np.zeros(11), 1.0 + rng.uniform(size=11)])
    profiles = {"forward": (grid, 0.9 * K[:, 1]), "backward": (grid, 0.8 * K[:, 1])}
    fig = plot_phase_plane(s, sd_v, sd_a, grid, K, profiles, s_unit="rad", title="T")
    ax = fig.axes[0]
    lines = {ln.get_label(): ln for ln in ax.get_lines()}
    np.testing.assert_array_equal(lines["velocity limit curve"].get_ydata(), sd_v)
    np.testing.assert_array_equal(lines["acceleration limit curve"].get_ydata(), sd_a)
    for label, (g, sd) in profiles.items():
        np.testing.assert_array_equal(lines[label].get_xdata(), g)
        np.testing.assert_array_equal(lines[label].get_ydata(), sd)
    assert (ax.get_xlabel(), ax.get_ylabel()) == ("path parameter s (rad)", "path speed s' (rad/s)")
    assert ax.get_ylim() == (0.0, pytest.approx(1.25 * K[:, 1].max()))  # the finite data sets the range
    assert "controllable sets $K_i$" in [t.get_text() for t in ax.get_legend().get_texts()]
    with pytest.raises(ValueError, match=r"controllable must have shape \(11, 2\)"):
        plot_phase_plane(s, sd_v, sd_a, grid, K[:-1], profiles)
    with pytest.raises(ValueError, match="1-D arrays of one length"):
        plot_phase_plane(s, sd_v[:-1], sd_a, grid, K, profiles)


def test_the_limit_ratios_draw_every_joint_of_every_timing_against_the_limit():
    rng = np.random.default_rng(1)
    curves = {}
    for label, m in (("ours", 40), ("toppra", 30)):
        t = np.linspace(0.0, 2.0, m)
        curves[label] = (t, rng.uniform(size=(m, 2)), rng.uniform(size=(m, 2)))
    fig = plot_limit_ratios(curves, joint_names=("q1", "q2"), title="T", ylim=(0.0, 1.1))
    vel, acc = fig.axes
    for panel, k in ((vel, 1), (acc, 2)):
        lines = {ln.get_label(): ln for ln in panel.get_lines()}
        for label, data in curves.items():
            for j, name in enumerate(("q1", "q2")):
                np.testing.assert_array_equal(lines[f"{name}, {label}"].get_xdata(), data[0])
                np.testing.assert_array_equal(lines[f"{name}, {label}"].get_ydata(), data[k][:, j])
        assert lines["limit"].get_ydata()[0] == 1.0 and panel.get_ylim() == (0.0, 1.1)
        assert panel.get_xlabel() == "t (s)"
    assert vel.get_ylabel() == "|joint velocity| / vmax" and acc.get_ylabel() == "|joint acceleration| / amax"
    with pytest.raises(ValueError, match="at least one"):
        plot_limit_ratios({})
