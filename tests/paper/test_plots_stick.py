"""armtraj.paper.plots.stick: the stick models (paper Figs. 14, 15) draw the arm where its frames are."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

import armtraj
from armtraj.frames import joint_origins
from armtraj.paper import EXPERIMENT_1
from armtraj.paper import experiment1 as ex1
from armtraj.paper.plots.stick import plot_stick, plot_stick_compare

ROBOTS = ex1.robots()


def test_plot_stick_draws_one_arm_per_pose():
    robot = ROBOTS["articulated"]
    q = armtraj.cubic(robot.ik(EXPERIMENT_1.x_start), robot.ik(EXPERIMENT_1.x_end), 10)(np.linspace(0, 10, 11))
    fig = plot_stick(robot, q)
    ax = fig.axes[0]
    assert (ax.get_xlabel(), ax.get_ylabel(), ax.get_zlabel()) == ("x (m)", "y (m)", "z (m)")
    # 9 intermediate poses + start + end + the end-effector path
    assert len(ax.get_lines()) == 9 + 2 + 1
    fig2 = plot_stick_compare(robot, q, q[::-1])
    assert len(fig2.axes) == 2 and fig2.axes[0].get_xlim() == fig2.axes[1].get_xlim()
    with pytest.raises(ValueError, match="3-D axes"):
        plot_stick(robot, q, ax=plt.figure().add_subplot())
    with pytest.raises(ValueError, match="every"):
        plot_stick(robot, q, every=0)
    plt.close("all")


@pytest.mark.parametrize("kind", ["articulated", "cartesian"])
def test_every_drawn_arm_is_at_its_frame_origins_and_the_path_is_the_end_effectors(kind):
    robot = ROBOTS[kind]
    rng = np.random.default_rng(4)
    q = rng.uniform(-1.0, 1.0, (9, 3)) * (1.0 if kind == "articulated" else 0.1)
    fig = plot_stick(robot, q, every=2, title="T")
    ax = fig.axes[0]
    o = joint_origins(robot, q)
    lines = {}
    for line in ax.get_lines():
        lines.setdefault(line.get_label(), []).append(np.array(line.get_data_3d()).T)
    np.testing.assert_allclose(lines["start pose"][0], o[0], atol=1e-15)
    np.testing.assert_allclose(lines["end pose"][0], o[-1], atol=1e-15)
    np.testing.assert_allclose(lines["end-effector path"][0], o[:, -1], atol=1e-15)
    middle = [o[k] for k in range(2, 8, 2)]  # every 2nd pose strictly inside
    assert len(ax.get_lines()) == len(middle) + 3
    arms = [np.array(ln.get_data_3d()).T for ln in ax.get_lines()[: len(middle)]]
    for a, b in zip(arms, middle):
        np.testing.assert_allclose(a, b, atol=1e-15)
    assert [ln.get_label() for ln in ax.get_lines()][0] == "arm at equal time steps" and ax.get_title() == "T"
    # the three axes have one scale: a cube
    spans = [np.diff(lim)[0] for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    np.testing.assert_allclose(spans, spans[0], rtol=1e-12)
