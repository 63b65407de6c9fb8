"""Figures of the "Your own robot" chapter: joint rates of both plans, the joint plan's tool off the line,
and joint rates near a singularity.

Every function takes already computed data and an optional axes (or figure),
draws, and returns the figure; nothing is computed here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .style import use_book_style

__all__ = ["plot_approach_sweeps", "plot_joint_rates", "plot_line_distance", "plot_singularity_sweep"]


def plot_joint_rates(t, rates: dict, title: str = "Joint rates of both plans", fig=None):
    """Joint rates ``(N, n)`` (rad/s) of several plans against ``t`` (s), one panel per plan.

    ``rates`` maps a plan's label to its rates.
    """
    use_book_style()
    if fig is None:
        fig, axes = plt.subplots(1, len(rates), figsize=(7.5, 3.4), sharey=True)
    else:
        axes = fig.subplots(1, len(rates), sharey=True)
    axes = np.atleast_1d(axes)
    for ax, (label, qd) in zip(axes, rates.items()):
        for i in range(qd.shape[1]):
            ax.plot(t, qd[:, i], label=f"$\\dot q_{i + 1}$")
        ax.set_title(label)
        ax.set_xlabel("time t (s)")
    axes[0].set_ylabel("joint rate (rad/s)")
    axes[-1].legend(loc="upper right", ncol=2)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_line_distance(t, distance, angle, title: str = "The joint-space plan's tool leaves the line", ax=None):
    """The joint plan's tool distance from the straight line (m, shown in mm) and angle from SLERP (rad, shown in deg)."""
    use_book_style()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 3.4))
    else:
        fig = ax.figure
    ax.plot(t, 1e3 * np.asarray(distance), color="C0", label="distance from the line")
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("distance (mm)", color="C0")
    right = ax.twinx()
    right.plot(t, np.degrees(angle), color="C3", linestyle="--", label="angle from SLERP orientation")
    right.set_ylabel("angle (deg)", color="C3")
    right.grid(False)
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="upper right")
    ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_singularity_sweep(offset, peak_rate, measure, title: str = "Joint rates near the wrist singularity",
                           ax=None):
    """Peak joint rate (rad/s) and the smallest singularity measure against the offset (rad), log-log."""
    use_book_style()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 3.6))
    else:
        fig = ax.figure
    ax.loglog(offset, peak_rate, "o-", color="C0", label="peak |joint rate| (rad/s)")
    ax.loglog(offset, measure, "s--", color="C2", label="smallest singularity measure (1)")
    ax.set_xlabel("closest approach to the singular configuration, offset of $q_5$ (rad)")
    ax.set_ylabel("peak rate (rad/s) / measure (1)")
    ax.legend(loc="center right")
    ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_approach_sweeps(sweeps: dict, title: str = "Joint rates on lines that run into a singularity", ax=None):
    """Peak joint rate (rad/s) against the offset from each singular configuration (rad), log-log.

    ``sweeps`` maps a label (e.g. ``"elbow (q3 = 0)"``) to a dict with ``offset`` and
    ``peak_rate`` arrays (:func:`armtraj.paper.own_robot.approach_sweep`). A dotted line
    of slope -1 through each first point shows the ``1 / offset`` law.
    """
    use_book_style()
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 3.6))
    else:
        fig = ax.figure
    for k, (label, sweep) in enumerate(sweeps.items()):
        eps = np.abs(np.asarray(sweep["offset"], dtype=float))
        peak = np.asarray(sweep["peak_rate"], dtype=float)
        ax.loglog(eps, peak, "o-", color=f"C{k}", label=label)
        ax.loglog(eps, peak[0] * eps[0] / eps, ":", color=f"C{k}", linewidth=1.0)
    ax.set_xlabel("offset of the joint from its singular value (rad)")
    ax.set_ylabel("peak |joint rate| (rad/s)")
    ax.legend(loc="upper right", title="dotted: slope -1")
    ax.set_title(title)
    fig.tight_layout()
    return fig
