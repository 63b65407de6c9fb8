"""Stick models of the arms (paper Figs. 14, 15, 25): links drawn at equal time steps.

The links are the segments between consecutive DH frame origins
(:func:`armtraj.frames.joint_origins`). When the poses passed in are sampled
at equal time steps, the density of the drawn links shows the speed: sparse
where the arm moves fast (the paper, Sec. V-C: "the intensity of lines in a
region is inversely proportional to the speed in the region").
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from armtraj import _validate
from armtraj.frames import joint_origins
from armtraj.kinematics import Manipulator

__all__ = ["plot_stick", "plot_stick_compare"]

LINK_COLOR = "C0"
PATH_COLOR = "C3"


def _poses(robot, q):
    if not isinstance(robot, Manipulator):
        raise ValueError(f"robot must be a Manipulator (armtraj.articulated() or armtraj.cartesian()), "
                         f"got {type(robot).__name__}")
    q = _validate.as_vectors(q, "q")
    if q.ndim == 1:
        q = q[None, :]
    if q.ndim != 2:
        raise ValueError(f"q must have shape (3,) or (N, 3), got shape {q.shape}")
    return q


def _check_every(every):
    if isinstance(every, bool) or not isinstance(every, (int, np.integer)) or every < 1:
        raise ValueError(f"every must be a positive integer (draw every k-th pose), got {every!r}")
    return int(every)


def _limits(points):
    """Cube around ``points`` ``(M, 3)`` so the three axes have the same scale (m)."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre, half = (lo + hi) / 2, max(float(np.max(hi - lo)) / 2, 0.05) * 1.05
    return [(c - half, c + half) for c in centre]


def format_3d_axes(ax, limits, elev, azim, title=None):
    """Equal-scale 3-D axes with ``limits`` ``[(lo, hi)] * 3`` (m), labelled in m, viewed from ``elev, azim``."""
    for (lo, hi), set_lim in zip(limits, (ax.set_xlim, ax.set_ylim, ax.set_zlim)):
        set_lim(lo, hi)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.view_init(elev=elev, azim=azim)
    if title:
        ax.set_title(title)


def _new_3d_axes(ax):
    if ax is None:
        fig = plt.figure(figsize=(5.0, 4.6))
        return fig, fig.add_subplot(projection="3d")
    if getattr(ax, "name", None) != "3d":
        raise ValueError("ax must be a 3-D axes, e.g. fig.add_subplot(projection='3d'); "
                         f"got {type(ax).__name__}")
    return ax.figure, ax


def plot_stick(robot, q, ax=None, *, every=1, title=None, path=True, label="arm at equal time steps",
               limits=None, elev=25.0, azim=-60.0, alpha=0.35, legend=True):
    """Draw the arm at each pose of ``q`` and the end-effector path (3-D).

    Parameters
    ----------
    robot : Manipulator
        The arm whose DH frames give the links.
    q : array_like, shape (N, 3) or (3,)
        Joint vectors (rad or m), one per pose. Sample them at equal time
        steps so the density of the drawn links shows the speed.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        A 3-D axes to draw into; a new figure is made if omitted.
    every : int
        Draw every ``every``-th pose (the path and the first and last poses
        are always drawn).
    title : str, optional
        Axes title.
    path : bool
        Draw the end-effector path through all poses.
    label : str
        Legend label of the intermediate poses.
    limits : sequence of three (lo, hi), optional
        Axis limits (m); by default a cube around everything drawn, so the
        axes have equal scale.
    elev, azim : float
        View angles (deg).
    alpha : float
        Opacity of the intermediate poses.
    legend : bool
        Draw the legend inside the axes.

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding ``ax``.
    """
    q = _poses(robot, q)
    every = _check_every(every)
    fig, ax = _new_3d_axes(ax)
    o = joint_origins(robot, q)  # (N, 4, 3): base, o1, o2, end effector
    n = len(q)
    middle = [k for k in range(0, n, every) if 0 < k < n - 1]
    for j, k in enumerate(middle):
        ax.plot(*o[k].T, color=LINK_COLOR, alpha=alpha, lw=1.0, label=label if j == 0 else None)
    ax.plot(*o[0].T, "-o", color="C2", lw=2.2, ms=4, label="start pose")
    if n > 1:
        ax.plot(*o[-1].T, "-o", color="C1", lw=2.2, ms=4, label="end pose")
    if path and n > 1:
        ax.plot(*o[:, -1].T, color=PATH_COLOR, lw=1.8, label="end-effector path")
    ax.scatter(*o[0, 0], color="k", marker="s", s=25, label="base")
    format_3d_axes(ax, limits or _limits(o.reshape(-1, 3)), elev, azim, title)
    if legend:
        ax.legend(loc="upper left", fontsize="small")
    return fig


def plot_stick_compare(robot, q_left, q_right, titles=("Joint space", "Task space"), *, every=1,
                       elev=25.0, azim=-60.0, alpha=0.35):
    """Two stick models side by side with the same axis limits: joint-space plan (left), task-space (right).

    Parameters
    ----------
    robot : Manipulator
        The arm.
    q_left, q_right : array_like, shape (N, 3)
        Joint vectors of the two plans (rad or m), each sampled at equal time
        steps (use the same steps for both, so the densities compare).
    titles : (str, str)
        Titles of the left and right axes.
    every, elev, azim, alpha
        As in :func:`plot_stick`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    q_left, q_right = _poses(robot, q_left), _poses(robot, q_right)
    if len(titles) != 2:
        raise ValueError(f"titles must be two strings (left, right), got {titles!r}")
    limits = _limits(np.concatenate([joint_origins(robot, q).reshape(-1, 3) for q in (q_left, q_right)]))
    fig = plt.figure(figsize=(7.5, 4.6))  # the book's column width
    for i, (q, title) in enumerate(zip((q_left, q_right), titles)):
        ax = fig.add_subplot(1, 2, i + 1, projection="3d")
        plot_stick(robot, q, ax, every=every, title=title, limits=limits, elev=elev, azim=azim, alpha=alpha,
                   legend=False)
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    fig.legend(*fig.axes[0].get_legend_handles_labels(), loc="lower center", ncol=3, fontsize="small", frameon=False)
    return fig
