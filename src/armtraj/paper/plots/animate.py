"""Animated stick models (paper Figs. 15, 25 as motion): JavaScript animations that play offline.

:func:`animate_arm` moves one arm through sampled joint positions;
:func:`animate_compare` moves two plans side by side (e.g. a joint-space and a
task-space plan of the same motion, paper Sec. V-C). Both return a
:class:`matplotlib.animation.FuncAnimation`; :func:`animation_html` turns it
into self-contained HTML (matplotlib's JavaScript player, its frames blitted
and embedded as PNG, the controls are plain buttons) that a notebook cell displays and the book embeds.
The links are drawn between the DH frame origins of
:func:`armtraj.frames.joint_origins`, as in :mod:`armtraj.paper.plots.stick`.

In a notebook, make and embed the animation in one cell, e.g.
``HTML(animation_html(animate_arm(arm, q, t)))`` with ``IPython.display.HTML``:
a figure left open at the end of a cell is also shown as a still image.

At most ``max_frames`` (60) frames are drawn, at the samples nearest to equal
time steps, so the page stays small; by default they play in real time.
"""

from __future__ import annotations

import base64
import hashlib
import io
import re
from pathlib import Path
from tempfile import TemporaryDirectory

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.animation import FuncAnimation, HTMLWriter
from matplotlib.backends.backend_agg import FigureCanvasAgg
from PIL import Image

from armtraj import _validate
from armtraj.frames import joint_origins
from .stick import LINK_COLOR, PATH_COLOR, _limits, _new_3d_axes, _poses, format_3d_axes

__all__ = ["animate_arm", "animate_compare", "animation_html", "frame_samples", "MAX_FRAMES"]

#: Upper bound on the number of frames of one animation (each frame is a PNG in the page).
MAX_FRAMES = 60
#: Resolution (dots per inch) of the figures the animations create (frames are PNGs).
ANIMATION_DPI = 80
#: Colours of the palette each frame is reduced to (lossless-looking for line art, ~4x smaller).
PALETTE_COLORS = 64


def _times(t, n):
    """``t`` as a strictly increasing ``(n,)`` float array (s); ``n=None``: any length."""
    t = _validate.as_vectors(t, "t", width=None)
    if t.ndim != 1 or (n is not None and t.shape != (n,)):
        want = f"({n},), one time (s) per joint vector of q" if n is not None else "(N,)"
        raise ValueError(f"t must have shape {want}, got shape {t.shape}")
    n = len(t)
    if n < 2:
        raise ValueError(f"an animation needs at least 2 samples, got {n}")
    if np.any(np.diff(t) <= 0):
        k = int(np.argmax(np.diff(t) <= 0))
        raise ValueError(f"t must be strictly increasing (s), but t[{k + 1}] = {t[k + 1]} <= t[{k}] = {t[k]}")
    return t


def frame_samples(t, max_frames: int = MAX_FRAMES) -> np.ndarray:
    """Indices of the samples shown as frames: the nearest ones to equal time steps.

    Parameters
    ----------
    t : array_like, shape (N,)
        Strictly increasing sample times (s).
    max_frames : int
        Most frames to show (>= 2).

    Returns
    -------
    ndarray of int, shape (F,)
        Increasing sample indices, ``F = min(N, max_frames)`` at most; the first
        (0) and the last (N - 1) sample are always included.

    Examples
    --------
    >>> frame_samples(np.linspace(0.0, 10.0, 101), max_frames=5).tolist()
    [0, 25, 50, 75, 100]
    """
    if isinstance(max_frames, bool) or not isinstance(max_frames, (int, np.integer)) or max_frames < 2:
        raise ValueError(f"max_frames must be an integer >= 2, got {max_frames!r}")
    t = _times(t, np.shape(t)[0] if np.ndim(t) == 1 else None)
    targets = np.linspace(t[0], t[-1], min(len(t), int(max_frames)))
    idx = np.clip(np.searchsorted(t, targets), 1, len(t) - 1)
    idx = np.where(targets - t[idx - 1] <= t[idx] - targets, idx - 1, idx)  # nearest sample
    return np.unique(idx)


def _interval_ms(t, idx, fps):
    """Milliseconds between frames: real time by default, else ``1000 / fps``."""
    if fps is None:
        return 1000.0 * (t[idx[-1]] - t[idx[0]]) / (len(idx) - 1)
    fps = _validate.positive(fps, "fps")
    return 1000.0 / fps


class _ArmArtist:
    """The artists of one moving arm on a 3-D axes and their per-frame update."""

    def __init__(self, ax, origins, t, title, limits, elev, azim, trace):
        self.origins, self.t, self.trace = origins, t, trace
        ee = origins[:, -1]
        ax.plot(*ee.T, color=PATH_COLOR, lw=1.0, ls="--", alpha=0.5, label="end-effector path")
        ax.scatter(*origins[0, 0], color="k", marker="s", s=25, label="base")
        (self.arm,) = ax.plot(*origins[0].T, "-o", color=LINK_COLOR, lw=2.5, ms=5, label="arm")
        (self.path,) = ax.plot(*ee[:1].T, color=PATH_COLOR, lw=2.0, label="path so far")
        self.clock = ax.text2D(0.98, 0.95, "", transform=ax.transAxes, ha="right")
        format_3d_axes(ax, limits, elev, azim, title)
        ax.legend(loc="upper left", fontsize="small")

    def update(self, k):
        """Draw sample ``k``: the links, the path up to it and the time."""
        self.arm.set_data_3d(*self.origins[k].T)
        if self.trace:
            self.path.set_data_3d(*self.origins[: k + 1, -1].T)
        self.clock.set_text(f"t = {self.t[k]:.2f} s")
        return self.arm, self.path, self.clock


def animate_arm(robot, q, t, title="", ax=None, fps=None, *, max_frames=MAX_FRAMES, trace=True,
                elev=25.0, azim=-60.0):
    """Animate the stick model of ``robot`` through the joint positions ``q`` (3-D).

    Parameters
    ----------
    robot : Manipulator
        The arm (:func:`armtraj.articulated` or :func:`armtraj.cartesian`).
    q : array_like, shape (N, 3)
        Joint positions, rad for revolute joints and m for prismatic ones.
    t : array_like, shape (N,)
        Their times (s), strictly increasing.
    title : str
        Axes title.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes to draw into; a new figure is made if omitted.
    fps : float, optional
        Frames per second of the playback. By default the animation plays in
        real time (the frame interval is the time between the frames' samples).
    max_frames : int
        Most frames drawn (see :func:`frame_samples`); keeps the HTML small.
    trace : bool
        Draw the end-effector path up to the current frame (the whole path is
        always drawn dashed).
    elev, azim : float
        View angles (deg).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        Pass it to :func:`animation_html` to embed it in a page.

    Examples
    --------
    >>> import armtraj
    >>> arm = armtraj.articulated()
    >>> t = np.linspace(0.0, 2.0, 5)
    >>> q = np.column_stack([t, -0.5 * t, 0.2 * t])
    >>> anim = animate_arm(arm, q, t, title="demo")
    >>> html = animation_html(anim)
    >>> html.count("data:image/png;base64")
    5
    """
    q = _poses(robot, q)
    t = _times(t, len(q))
    idx = frame_samples(t, max_frames)
    interval = _interval_ms(t, idx, fps)
    if ax is None:
        fig = plt.figure(figsize=(6.0, 5.5), dpi=ANIMATION_DPI)
        ax = fig.add_subplot(projection="3d")
    else:
        fig, ax = _new_3d_axes(ax)  # checks that ax is a 3-D axes
    origins = joint_origins(robot, q)
    artist = _ArmArtist(ax, origins, t, title, _limits(origins.reshape(-1, 3)), elev, azim, trace)
    return FuncAnimation(fig, artist.update, frames=idx, interval=interval, blit=False, repeat=True)


def animate_compare(robot, q_left, q_right, t, titles=("Joint space", "Task space"), fps=None, *,
                    max_frames=MAX_FRAMES, trace=True, elev=25.0, azim=-60.0):
    """Animate two plans of the same arm side by side, on the same axis limits and clock.

    Parameters
    ----------
    robot : Manipulator
        The arm.
    q_left, q_right : array_like, shape (N, 3)
        Joint positions (rad or m) of the two plans, both sampled at the times ``t``.
    t : array_like, shape (N,)
        Sample times (s), strictly increasing.
    titles : (str, str)
        Titles of the left and right axes.
    fps, max_frames, trace, elev, azim
        As in :func:`animate_arm`.

    Returns
    -------
    matplotlib.animation.FuncAnimation

    Examples
    --------
    >>> import armtraj
    >>> arm = armtraj.articulated()
    >>> t = np.linspace(0.0, 1.0, 3)
    >>> q = np.column_stack([t, -t, 0.5 * t])
    >>> html = animation_html(animate_compare(arm, q, 0.5 * q, t))
    >>> html.count("data:image/png;base64")
    3
    """
    q_left, q_right = _poses(robot, q_left), _poses(robot, q_right)
    if q_left.shape != q_right.shape:
        raise ValueError(f"q_left and q_right must have the same shape (N, 3), sampled at the same t; "
                         f"got {q_left.shape} and {q_right.shape}")
    if isinstance(titles, str) or len(titles) != 2:
        raise ValueError(f"titles must be two strings (left, right), got {titles!r}")
    t = _times(t, len(q_left))
    idx = frame_samples(t, max_frames)
    interval = _interval_ms(t, idx, fps)
    origins = [joint_origins(robot, q) for q in (q_left, q_right)]
    limits = _limits(np.concatenate([o.reshape(-1, 3) for o in origins]))
    fig = plt.figure(figsize=(10.0, 4.8), dpi=ANIMATION_DPI)
    artists = [
        _ArmArtist(fig.add_subplot(1, 2, i + 1, projection="3d"), o, t, title, limits, elev, azim, trace)
        for i, (o, title) in enumerate(zip(origins, titles))
    ]
    fig.tight_layout()

    def update(k):
        return sum((a.update(k) for a in artists), ())

    return FuncAnimation(fig, update, frames=idx, interval=interval, blit=False, repeat=True)


# The icons of matplotlib's HTML template need Font Awesome 4 from a CDN; the book makes no
# network request, so the stylesheet link is removed and the icons become plain characters.
_ICONS = {  # characters every system font has (the media-control block U+23ED.. often is missing)
    "fa-minus": "\u2212",  # slower
    "fa-fast-backward": "|\u25c0\u25c0",  # first frame
    "fa-step-backward": "|\u25c0",  # previous frame
    "fa-play fa-flip-horizontal": "\u25c0",  # play backwards
    "fa-pause": "||",
    "fa-play": "\u25b6",
    "fa-step-forward": "\u25b6|",  # next frame
    "fa-fast-forward": "\u25b6\u25b6|",  # last frame
    "fa-plus": "+",  # faster
}
_REMOTE_LINK = re.compile(r"<link[^>]*href=\"(?:https?:)?//[^\"]*\"[^>]*>\s*", re.S)
_ICON = re.compile(r"<i class=\"fa ([a-z\- ]+)\"></i>")


_FRAME = re.compile(r'(frames\[\d+\] = "data:image/png;base64,)(.*?)(")', re.S)


def _palette_png(rgba) -> bytes:
    """One frame (an ``(h, w, 4)`` RGBA buffer) as a palette PNG of :data:`PALETTE_COLORS` colours."""
    image = Image.fromarray(np.asarray(rgba)[..., :3])
    out = io.BytesIO()
    image.quantize(PALETTE_COLORS, method=Image.Quantize.FASTOCTREE, dither=Image.Dither.NONE).save(
        out, "PNG", optimize=True)
    return out.getvalue()


def _blitted_frames(anim: FuncAnimation) -> list[bytes]:
    """Every frame of ``anim`` as PNG bytes: the still parts drawn once, the moving artists on top.

    The update function returns the artists a frame changes (the links, the
    path so far, the clock); they are drawn onto a copy of the background for
    each frame, so a frame costs a few line draws instead of a whole 3-D
    figure (``to_jshtml`` draws the figure twice per frame, about 10x slower).
    """
    fig = anim._fig
    canvas = FigureCanvasAgg(fig)  # the raster canvas, whatever the session's backend
    frames = list(anim.new_frame_seq())
    moving = anim._func(frames[0])
    for artist in moving:
        artist.set_animated(True)  # a full draw leaves them out: the background
    canvas.draw()
    background = canvas.copy_from_bbox(fig.bbox)
    pngs = []
    for k in frames:
        canvas.restore_region(background)
        for artist in anim._func(k):
            fig.draw_artist(artist)
        pngs.append(_palette_png(canvas.buffer_rgba()))
    return pngs


def _offline(html: str) -> str:
    html = _REMOTE_LINK.sub("", html)

    def icon(match):
        name = match.group(1).strip()
        if name not in _ICONS:
            raise ValueError(f"unknown icon {name!r} in matplotlib's animation template; add it to _ICONS")
        return f'<span aria-hidden="true">{_ICONS[name]}</span>'

    html = _ICON.sub(icon, html)
    if "://" in html.replace("data:image/", ""):
        raise ValueError("the animation HTML still refers to a network address; it would not play offline")
    return html


def animation_html(anim: FuncAnimation, default_mode: str = "loop") -> str:
    """Self-contained HTML of an animation: matplotlib's JavaScript player (``to_jshtml``), offline.

    The frames are drawn by blitting (:func:`_blitted_frames`), at the
    figure's own resolution, and embedded as palette PNGs. The Font Awesome
    stylesheet that matplotlib's template loads from a CDN is removed and its
    button icons replaced by characters; the element ids,
    random in matplotlib's output, are replaced by a hash of the content, so
    the same animation gives the same HTML on every run. The animation's
    figure is closed, so a notebook shows only the animation.

    Parameters
    ----------
    anim : matplotlib.animation.FuncAnimation
        From :func:`animate_arm` or :func:`animate_compare`.
    default_mode : {"loop", "once", "reflect"}
        What the player does at the last frame.

    Returns
    -------
    str
        HTML (a ``<div>`` with the player and a ``<script>``); display it in a
        notebook with ``IPython.display.HTML(animation_html(anim))``.
    """
    if not isinstance(anim, FuncAnimation):
        raise ValueError(f"anim must be a matplotlib FuncAnimation (from animate_arm or animate_compare), "
                         f"got {type(anim).__name__}")
    if default_mode not in ("loop", "once", "reflect"):
        raise ValueError(f"default_mode must be 'loop', 'once' or 'reflect', got {default_mode!r}")
    fig = anim._fig
    try:
        pngs = _blitted_frames(anim)
        # matplotlib's own JavaScript player (HTMLWriter, as to_jshtml uses it), fed the frames
        writer = HTMLWriter(fps=1000 / anim._interval, embed_frames=True, default_mode=default_mode)
        with TemporaryDirectory() as tmp:
            path = Path(tmp, "animation.html")
            writer.setup(fig, path, dpi=fig.dpi)
            writer._saved_frames = [base64.encodebytes(png).decode("ascii") for png in pngs]
            writer.finish()
            html = path.read_text()
    finally:
        plt.close(fig)
    found = len(_FRAME.findall(html))
    if found != len(pngs):
        raise ValueError(f"the animation has {len(pngs)} frames but its HTML embeds {found}")
    ids = set(re.findall(r"_anim_img([0-9a-f]{32})", html))
    if len(ids) != 1:
        raise ValueError(f"expected one animation id in matplotlib's HTML, found {len(ids)}")
    (uid,) = ids
    stable = hashlib.sha1(html.replace(uid, "").encode()).hexdigest()[:32]
    return _offline(html.replace(uid, stable))
