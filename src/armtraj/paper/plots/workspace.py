"""Workspace figures of the task-space vs joint-space chapter (paper Sec. III)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_manipulability", "plot_peak_speed"]


def plot_manipulability(grid, curves=None, paths=None, ax=None, title=None):
    """Map of ``grid.value`` over the x-z section with the singular curves and planned paths.

    Parameters
    ----------
    grid : armtraj.paper.analysis.WorkspaceGrid
        Values ``(nz, nr)`` over ``r`` (m) and ``z`` (m), masked out of reach.
    curves : dict, optional
        ``{label: (r, z)}`` singular curves (:func:`armtraj.paper.analysis.singular_curves`).
    paths : dict, optional
        ``{label: (N, 3) points}`` end-effector paths, drawn as their x-z projection.
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7.5, 5.5))
    label = "|det J_v| (m³)" if grid.measure == "det" else "volume ratio |det J_v| / (‖J_v‖_F / √3)³"
    mesh = ax.pcolormesh(grid.r, grid.z, grid.value, shading="auto", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label=label)
    styles = iter(["--", ":", "-."])
    colors = iter(["k", "m", "r"])
    for name, (r, z) in (curves or {}).items():
        ax.plot(r, z, next(styles, "--"), color=next(colors, "k"), lw=1.6, label=f"singular: {name}")
    path_colors = iter(["tab:red", "tab:orange", "w"])
    for name, p in (paths or {}).items():
        p = np.asarray(p)
        ax.plot(p[:, 0], p[:, 2], lw=2.4, color=next(path_colors, "tab:red"), label=name)
    ax.set_xlabel("x (m), section y = 0")
    ax.set_ylabel("z (m)")
    ax.set_aspect("equal")
    ax.legend(loc="lower left", fontsize="small", framealpha=0.85)
    if title:
        ax.set_title(title)
    return ax.figure


def plot_peak_speed(offsets, peaks, ax=None, title=None):
    """Peak joint speed against the closest approach to the singular z axis.

    Parameters
    ----------
    offsets : array_like, shape (M,)
        Smallest distance of the path from the z axis (m).
    peaks : dict
        ``{label: (M,) peak joint speeds (rad/s)}``, one curve per plan.
    """
    if ax is None:
        _, ax = plt.subplots(figsize=(7.0, 4.2))
    for name, p in peaks.items():
        ax.loglog(offsets, p, "o-", ms=3, label=name)
    ax.set_xlabel("closest distance of the end-effector path from the z axis (m)")
    ax.set_ylabel("peak |q̇₁| (rad/s)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    if title:
        ax.set_title(title)
    return ax.figure
