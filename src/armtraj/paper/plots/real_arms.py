"""Figures of the chapter "Real arms": durations, torques beside their limits, tool speed, limit ratios.

Every function takes already computed samples (:mod:`armtraj.paper.real_arms` computes them) and an
optional figure, draws, and returns the figure; nothing is computed here.
"""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import numpy.typing as npt
from matplotlib.figure import Figure

__all__ = ["plot_durations", "plot_torques", "plot_tool_speed", "plot_limit_ratios"]

_STYLES = ("-", "--", ":", "-", "-.", "--", "-")


def _legend_below(fig, ax, ncol=3, bottom=0.12):
    handles, labels = ax.get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize="small", frameon=False)
    fig.tight_layout(rect=(0, bottom, 1, 1))


def plot_durations(durations: dict, fig: Figure | None = None) -> Figure:
    """Durations side by side: one group of horizontal bars per problem, one bar per motion.

    Parameters
    ----------
    durations : dict
        ``{problem: {label: duration (s)}}``.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not durations:
        raise ValueError("durations must hold at least one {problem: {label: duration}} entry")
    fig = plt.figure(figsize=(7.5, 1.0 + 0.45 * sum(len(d) for d in durations.values()))) if fig is None else fig
    ax = fig.subplots()
    labels = list(dict.fromkeys(label for d in durations.values() for label in d))
    y, ticks, names = 0.0, [], []
    for p, (problem, d) in enumerate(durations.items()):
        for k, label in enumerate(labels):
            if label in d:
                ax.barh(y, d[label], color=f"C{k}", label=label if p == 0 else None)
                ax.annotate(f"{d[label]:.3g} s", (d[label], y), xytext=(3, 0), textcoords="offset points",
                            va="center", fontsize=8)
                ticks.append(y)
                names.append(problem if k == 0 else "")
                y += 1.0
        y += 0.6
    ax.set_yticks(ticks, names)
    ax.invert_yaxis()
    ax.set_xlabel("duration (s)")
    ax.set_xlim(0.0, 1.15 * max(max(d.values()) for d in durations.values()))
    ax.grid(True, axis="x")
    ax.grid(False, axis="y")
    handles, labs = ax.get_legend_handles_labels()
    fig.legend(handles, labs, loc="center left", bbox_to_anchor=(0.72, 0.5), fontsize="small", frameon=False)
    fig.tight_layout(rect=(0, 0, 0.72, 1))
    return fig


def plot_torques(curves: dict, effort: npt.ArrayLike, names: Sequence[str] | None = None, title: str | None = None,
                 fig: Figure | None = None) -> Figure:
    """Joint torques against time, one panel per joint, with the effort limits dashed at plus and minus.

    Parameters
    ----------
    curves : dict
        ``{label: (t (N,) s, tau (N, n) N m)}``.
    effort : array_like, shape (n,)
        The torque limits (N m).
    names : sequence of str, optional
        Joint names (default ``q1 .. qn``).
    title : str, optional
    fig : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not curves:
        raise ValueError("curves must hold at least one {label: (t, tau)} entry")
    effort = np.asarray(effort, dtype=float)
    n = effort.size
    names = [f"$q_{i + 1}$" for i in range(n)] if names is None else list(names)
    rows = (n + 1) // 2
    fig = plt.figure(figsize=(7.5, 1.7 * rows + 1.2)) if fig is None else fig
    axes = fig.subplots(rows, 2, sharex=True, squeeze=False).ravel()
    for k, (label, (t, tau)) in enumerate(curves.items()):
        tau = np.asarray(tau, dtype=float)
        for j in range(n):
            axes[j].plot(t, tau[:, j], color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.2, label=label)
    for j in range(n):
        ax = axes[j]
        for sign in (1, -1):
            ax.axhline(sign * effort[j], color="k", ls="--", lw=1.0, label="effort limit" if sign > 0 else None)
        ax.set_ylim(-1.15 * effort[j], 1.15 * effort[j])
        ax.set_ylabel(f"{names[j]} torque\n(N m)")
    for ax in axes[n:]:
        ax.set_visible(False)
    for ax in axes[max(n - 2, 0):n]:
        ax.set_xlabel("t (s)")
        ax.xaxis.set_tick_params(labelbottom=True)
    if title:
        fig.suptitle(title)
    _legend_below(fig, axes[0], bottom=0.1)
    return fig


def plot_tool_speed(panels: Sequence[tuple[str, dict]], limit: float, fig: Figure | None = None) -> Figure:
    """The tool's speed against time, one panel per problem, with the speed limit dashed.

    Parameters
    ----------
    panels : sequence of (title, curves)
        ``curves``: ``{label: (t (N,) s, speed (N,) m/s)}``.
    limit : float
        The tool-speed limit (m/s).
    fig : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not panels:
        raise ValueError("panels must hold at least one (title, curves) entry")
    fig = plt.figure(figsize=(7.5, 3.8)) if fig is None else fig
    axes = fig.subplots(1, len(panels), squeeze=False)[0]
    for ax, (title, curves) in zip(axes, panels):
        for k, (label, (t, v)) in enumerate(curves.items()):
            ax.plot(t, v, color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.3, label=label)
        ax.axhline(limit, color="k", ls="--", lw=1.0, label=f"{limit:g} m/s limit")
        ax.set_xlabel("t (s)")
        ax.set_ylabel("tool speed (m/s)")
        ax.set_title(title)
        ax.set_ylim(bottom=0.0)
    _legend_below(fig, axes[0], bottom=0.2)
    return fig


def plot_limit_ratios(curves: dict, kinds: Sequence[str], title: str | None = None,
                      fig: Figure | None = None) -> Figure:
    """Which limit binds where: each limit's ratio (largest over the joints) against the fraction of the duration.

    One panel per motion, one line per limit kind, the limit (ratio 1) dotted.

    Parameters
    ----------
    curves : dict
        ``{label: (t (N,) s, ratios (len(kinds), N))}``.
    kinds : sequence of str
        The limit kinds (``"velocity"``, ``"acceleration"``, ...), in the rows' order.
    title : str, optional
    fig : matplotlib.figure.Figure, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not curves:
        raise ValueError("curves must hold at least one {label: (t, ratios)} entry")
    fig = plt.figure(figsize=(7.5, 1.6 * len(curves) + 1.2)) if fig is None else fig
    axes = fig.subplots(len(curves), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (label, (t, ratios)) in zip(axes, curves.items()):
        t, ratios = np.asarray(t, dtype=float), np.asarray(ratios, dtype=float)
        if ratios.shape != (len(kinds), t.size):
            raise ValueError(f"ratios of {label!r} must have shape ({len(kinds)}, {t.size}), got {ratios.shape}")
        for k, (kind, r) in enumerate(zip(kinds, ratios)):
            ax.plot(t / t[-1], r, color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.2, label=kind)
        ax.axhline(1.0, color="k", ls=":", lw=1.0, label="limit")
        ax.set_ylabel("ratio to\nlimit")
        ax.set_title(label, fontsize=9, loc="left")
    axes[-1].set_xlabel("fraction of the duration, t / T")
    if title:
        fig.suptitle(title)
    _legend_below(fig, axes[0], ncol=5, bottom=0.08)
    return fig
