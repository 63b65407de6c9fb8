"""Animated stick models: the frames show the samples asked for, the arm is where the kinematics put it,
the HTML is self-contained and reproducible, bad input is rejected."""

import gc
import re

import matplotlib.pyplot as plt
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj.frames import joint_origins
from armtraj.paper.plots.animate import MAX_FRAMES, animate_arm, animate_compare, animation_html, frame_samples

# the tests step through frames by hand instead of rendering every animation
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering anything")



@pytest.fixture(autouse=True)
def _collect_animations():
    """Close figures and collect the animations inside the test, where the warning is filtered."""
    yield
    plt.close("all")
    gc.collect()


ROBOTS = [armtraj.articulated(0.3, 0.3, 0.3), armtraj.cartesian(0.3, 0.3, 0.3)]


def _motion(robot, n=7, seed=0):
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.1, 1.0, n))
    q = rng.uniform(-1.0, 1.0, (n, 3)) * (1.0 if robot.kind == "articulated" else 0.2)
    return q, t


def _lines(fig):
    return {line.get_label(): line for ax in fig.axes for line in ax.get_lines()}


@settings(max_examples=80, deadline=None)
@given(
    times=st.lists(st.floats(0.0, 1e3, allow_nan=False), min_size=2, max_size=400, unique=True),
    max_frames=st.integers(2, 120),
)
def test_frame_samples_are_increasing_bounded_and_keep_both_ends(times, max_frames):
    t = np.sort(np.array(times))
    idx = frame_samples(t, max_frames)
    assert idx[0] == 0 and idx[-1] == len(t) - 1
    assert np.all(np.diff(idx) > 0)
    assert len(idx) <= min(len(t), max_frames)


def test_frame_samples_are_the_nearest_to_equal_time_steps():
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(0.0, 10.0, 500))
    idx = frame_samples(t, 20)
    targets = np.linspace(t[0], t[-1], 20)
    for k in idx:
        # every chosen sample is the nearest one to some equally spaced target time
        target = targets[np.argmin(np.abs(targets - t[k]))]
        assert np.abs(t[k] - target) <= np.min(np.abs(t - target)) + 1e-12


def test_uniform_samples_keep_every_sample_when_few():
    t = np.linspace(0.0, 3.0, 13)
    assert frame_samples(t).tolist() == list(range(13))


@pytest.mark.parametrize("robot", ROBOTS, ids=lambda r: r.kind)
def test_arm_is_drawn_at_the_frame_origins_of_each_frame(robot):
    q, t = _motion(robot)
    anim = animate_arm(robot, q, t, title=robot.name)
    update = anim._func  # the per-frame draw function of the FuncAnimation
    lines = _lines(anim._fig)
    for k in frame_samples(t):
        update(k)
        drawn = np.array(lines["arm"].get_data_3d()).T
        np.testing.assert_allclose(drawn, joint_origins(robot, q[k]), atol=1e-12)
        np.testing.assert_allclose(drawn[-1], robot.fk(q[k]), atol=1e-12)  # the tip is the end effector
        trail = np.array(lines["path so far"].get_data_3d()).T
        np.testing.assert_allclose(trail, robot.fk(q[: k + 1]), atol=1e-12)
    plt.close(anim._fig)


def test_compare_draws_each_plan_on_its_own_axes_with_shared_limits():
    robot = ROBOTS[0]
    q, t = _motion(robot)
    q2 = q[::-1].copy()
    anim = animate_compare(robot, q, q2, t, titles=("left", "right"))
    left, right = anim._fig.axes
    assert (left.get_title(), right.get_title()) == ("left", "right")
    for get in ("get_xlim", "get_ylim", "get_zlim"):
        assert getattr(left, get)() == getattr(right, get)()
    anim._func(3)
    for ax, plan in ((left, q), (right, q2)):
        arm = next(line for line in ax.get_lines() if line.get_label() == "arm")
        np.testing.assert_allclose(np.array(arm.get_data_3d()).T, joint_origins(robot, plan[3]), atol=1e-12)
    plt.close(anim._fig)


def test_real_time_playback_interval():
    robot = ROBOTS[0]
    t = np.linspace(0.0, 12.0, 301)
    q = np.zeros((301, 3))
    anim = animate_arm(robot, q, t)
    frames = frame_samples(t)
    assert len(frames) == MAX_FRAMES
    assert anim._interval == pytest.approx(1000.0 * 12.0 / (MAX_FRAMES - 1))
    assert animate_arm(robot, q, t, fps=20)._interval == pytest.approx(50.0)
    plt.close("all")


def test_html_is_offline_reproducible_and_embeds_every_frame():
    robot = ROBOTS[1]
    q, t = _motion(robot, n=4)
    first = animation_html(animate_arm(robot, q, t))
    again = animation_html(animate_arm(robot, q, t))
    assert first == again  # no random element ids: stored notebook outputs stay stable
    assert first.count("data:image/png;base64,") == len(frame_samples(t))
    assert not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}", first.replace("data:image/png", ""))
    assert "fa fa-" not in first and "<link" not in first
    assert plt.get_fignums() == []  # the figure is closed, a notebook shows only the player


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(q=np.zeros((5, 2))), r"shape \(\.\.\., 3\)"),
        (dict(t=np.arange(4.0)), r"t must have shape \(5,\)"),
        (dict(t=np.array([0.0, 1.0, 1.0, 2.0, 3.0])), "strictly increasing"),
        (dict(t=np.array([0.0, 1.0, np.nan, 2.0, 3.0])), "finite"),
        (dict(q=np.zeros((1, 3)), t=np.zeros(1)), "at least 2 samples"),
        (dict(fps=0.0), "fps must be > 0"),
        (dict(max_frames=1), "max_frames must be an integer >= 2"),
        (dict(ax="not an axes"), "3-D axes"),
        (dict(robot="arm"), "robot must be a Manipulator"),
    ],
)
def test_bad_input_is_rejected_with_a_message(kwargs, match):
    args = dict(robot=ROBOTS[0], q=np.zeros((5, 3)), t=np.arange(5.0))
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        animate_arm(**args)
    plt.close("all")


def test_compare_rejects_mismatched_plans_and_titles():
    robot = ROBOTS[0]
    t = np.arange(5.0)
    with pytest.raises(ValueError, match="same shape"):
        animate_compare(robot, np.zeros((5, 3)), np.zeros((4, 3)), t)
    with pytest.raises(ValueError, match="two strings"):
        animate_compare(robot, np.zeros((5, 3)), np.zeros((5, 3)), t, titles="one")
    with pytest.raises(ValueError, match="FuncAnimation"):
        animation_html("not an animation")
    plt.close("all")


def test_frames_are_drawn_at_the_figure_resolution_whatever_the_savefig_dpi():
    import base64
    import struct

    import matplotlib as mpl

    robot = ROBOTS[0]
    q, t = _motion(robot, n=2)
    with mpl.rc_context({"savefig.dpi": 300}):
        anim = animate_arm(robot, q, t)
        width_px = anim._fig.get_figwidth() * anim._fig.dpi
        html = animation_html(anim)
    data = re.search(r'frames\[0\] = "data:image/png;base64,(.*?)"', html, re.S).group(1)
    png = base64.b64decode(data.replace("\\\n", ""))
    width, height = struct.unpack(">II", png[16:24])  # the PNG header (IHDR) holds the size in px
    assert width == round(width_px)


def test_blitted_frames_match_a_full_redraw_of_the_same_frame():
    """The frames are blitted (background once, moving artists on top); each must look like the whole
    figure drawn at that frame (under 0.2% of the pixels differ, where the arm crosses a still artist),
    and much more like it than like any other frame (which differ where the arm moved)."""
    import io

    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from PIL import Image

    from armtraj.paper.plots.animate import _blitted_frames

    robot = ROBOTS[0]
    q, t = _motion(robot, n=6, seed=3)
    anim = animate_compare(robot, q, 0.5 * q, t)
    frames = list(anim.new_frame_seq())
    blitted = [np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int) for png in _blitted_frames(anim)]
    assert len(blitted) == len(frames)
    fig = anim._fig
    canvas = FigureCanvasAgg(fig)
    full = []
    for k in frames:
        for artist in anim._func(k):
            artist.set_animated(False)
        canvas.draw()
        full.append(np.asarray(canvas.buffer_rgba())[..., :3].astype(int))
    plt.close(fig)
    for i, fast in enumerate(blitted):
        assert fast.shape == full[i].shape
        differ = [(np.abs(fast - f).sum(axis=-1) > 60).mean() for f in full]  # palette rounding is far below 60
        assert differ[i] < 0.002, (i, differ)
        assert differ[i] < 0.25 * min(d for j, d in enumerate(differ) if j != i), (i, differ)
