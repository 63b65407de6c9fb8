"""Figures of the chapter "Through waypoints with the tool": the tool's paths, and the tool speed and joint motion.

Every function takes already computed samples (:mod:`armtraj.paper.tool_waypoints` computes them)
and an optional figure, draws, and returns the figure; nothing is computed here but the outline
of the blend spheres it is given.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_tool_paths", "plot_tool_motion"]

_VIEWS = (((0, 1), "top view"), ((0, 2), "side view"))
_AXES = ("x", "y", "z")
_STYLES = ("-", "--", "-", "-.", ":")


def plot_tool_paths(points, curves, radius=0.0, fig=None):
    """The tool point's paths from above (x, y) and from the side (x, z), the waypoints marked and numbered.

    Parameters
    ----------
    points : array_like, shape (m, 3)
        The waypoints' positions (m).
    curves : dict
        ``{label: x (N, 3)}`` the sampled tool positions (m) of each case.
    radius : float
        Outline a blend sphere of this radius (m) around each interior waypoint (0: none).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    points = np.asarray(points, dtype=float)
    if not curves:
        raise ValueError("curves must hold at least one {label: positions} entry")
    if fig is None:
        fig = plt.figure(figsize=(7.5, 4.2))
    axes = fig.subplots(1, 2)
    angle = np.linspace(0.0, 2 * np.pi, 181)
    for ax, ((i, j), title) in zip(axes, _VIEWS):
        for k, (label, x) in enumerate(curves.items()):
            x = np.asarray(x, dtype=float)
            ax.plot(x[:, i], x[:, j], color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.4, label=label)
        ax.plot(points[:, i], points[:, j], "ko", ms=5, label="waypoints", zorder=5)
        for n, p in enumerate(points):
            ax.annotate(str(n), (p[i], p[j]), textcoords="offset points", xytext=(4, 4), fontsize=8)
            if radius > 0 and 0 < n < len(points) - 1:
                ax.plot(p[i] + radius * np.cos(angle), p[j] + radius * np.sin(angle), color="0.6", lw=0.8,
                        ls=":", label="blend sphere" if n == 1 else None)
        ax.set_xlabel(f"{_AXES[i]} (m)")
        ax.set_ylabel(f"{_AXES[j]} (m)")
        ax.set_title(title)
        ax.set_aspect("equal", adjustable="datalim")
        ax.grid(True)
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize="small", frameon=False)
    fig.tight_layout(rect=(0, 0.16, 1, 1))
    return fig


def plot_tool_motion(speeds, joints, vmax, amax, tool_cap, fig=None):
    """The tool's speed against time for every case, and one case's joint velocities and accelerations.

    Parameters
    ----------
    speeds : dict
        ``{label: (t, v)}``: times (s) and the tool point's speed (m/s) of each case.
    joints : tuple
        ``(label, t, qd, qdd)``: the case whose joint rates are drawn (s, rad/s, rad/s^2).
    vmax, amax : array_like or float
        Joint velocity and acceleration limits, drawn dotted (the largest of them).
    tool_cap : float
        The tool-speed limit (m/s), drawn dotted.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if fig is None:
        fig = plt.figure(figsize=(7.5, 7.2))
    ax_v, ax_qd, ax_qdd = fig.subplots(3, 1)
    for k, (label, (t, v)) in enumerate(speeds.items()):
        ax_v.plot(t, v, color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.3, label=label)
    ax_v.axhline(tool_cap, color="k", ls=":", lw=1.0, label=f"tool cap {tool_cap:g} m/s")
    ax_v.set_ylabel("tool speed (m/s)")
    ax_v.legend(fontsize="x-small", ncol=2, loc="upper right")
    label, t, qd, qdd = joints
    for ax, y, limit, unit in ((ax_qd, qd, vmax, "joint velocity (rad/s)"),
                               (ax_qdd, qdd, amax, "joint acceleration (rad/s$^2$)")):
        y = np.asarray(y, dtype=float)
        for j in range(y.shape[1]):
            ax.plot(t, y[:, j], color=f"C{j}", lw=1.2, label=f"$q_{j + 1}$")
        bound = float(np.max(limit))
        for b in (bound, -bound):
            ax.axhline(b, color="k", ls=":", lw=1.0)
        ax.set_ylabel(unit)
        ax.set_title(f"{label}: joint {'velocities' if ax is ax_qd else 'accelerations'}", fontsize="small")
    ax_qd.legend(fontsize="x-small", ncol=6, loc="lower center")
    for ax in (ax_v, ax_qd, ax_qdd):
        ax.grid(True)
    for ax in (ax_v, ax_qd, ax_qdd):
        ax.set_xlabel("t (s)")
    fig.tight_layout()
    return fig
