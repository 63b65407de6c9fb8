"""Figures of the waypoint and continuous-path chapters (paper Secs. VI-VII) that the shared plots do not cover.

- :func:`plot_task_paths`: end-effector paths of several plans through the
  same waypoints, top view (x-y) and side view (x-z), waypoints marked;
- :func:`plot_axis_through`: one axis of several trajectories against time,
  with the path points, to show overshoot between waypoints;
- :func:`plot_growth`: measures of several methods against the number of
  waypoints.

Each takes data, draws it and returns the figure; nothing is computed here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_task_paths", "plot_axis_through", "plot_growth"]

_VIEWS = (("x", "y", 0, 1, "top view"), ("x", "z", 0, 2, "side view"))
_STYLES = ("-", "--", "-.", ":")


def _check_points(points, name):
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise ValueError(f"{name} must have shape (N, 3) (x, y, z in m), got shape {p.shape}")
    return p


def plot_task_paths(paths, waypoints, title=None, *, marks=None, zooms=(), figsize=None):
    """End-effector paths through waypoints: top view (x-y) and side view (x-z), in m, plus zoomed top views.

    Parameters
    ----------
    paths : dict
        ``{label: positions (N, 3)}`` (m), e.g. sampled task-space plans.
    waypoints : array_like, shape (m, 3)
        The path points (start, waypoints, end), marked and numbered.
    title : str, optional
        Figure title.
    marks : dict, optional
        ``{label: points (k, 3)}``: extra points to mark per path (e.g. where
        each plan is at the waypoint times), drawn with the path's colour.
    zooms : sequence of (int, float)
        ``(waypoint index, half width in m)``: a second row of top views, each
        centred on that waypoint.
    figsize : (float, float), optional
        Figure size (in).

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not paths:
        raise ValueError("paths must hold at least one {label: (N, 3) positions}")
    way = _check_points(waypoints, "waypoints")
    data = {label: _check_points(p, f"paths[{label!r}]") for label, p in paths.items()}
    extra = {label: _check_points(p, f"marks[{label!r}]") for label, p in (marks or {}).items()}
    zooms = list(zooms)
    for k, half in zooms:
        if not (0 <= int(k) < len(way)) or not half > 0:
            raise ValueError(f"zooms must be (waypoint index in 0..{len(way) - 1}, half width > 0), got {(k, half)}")
    rows = 2 if zooms else 1
    fig = plt.figure(figsize=figsize or (7.5, 3.6 * rows + 0.6))
    grid = fig.add_gridspec(rows, max(2, len(zooms)))
    panels = [(fig.add_subplot(grid[0, : grid.ncols // 2]), _VIEWS[0], None),
              (fig.add_subplot(grid[0, grid.ncols // 2:]), _VIEWS[1], None)]
    panels += [(fig.add_subplot(grid[1, c]), _VIEWS[0], z) for c, z in enumerate(zooms)]
    for ax, (hname, vname, i, j, view), zoom in panels:
        for k, (label, p) in enumerate(data.items()):
            ax.plot(p[:, i], p[:, j], color=f"C{k}", ls=_STYLES[k % len(_STYLES)], lw=1.6, label=label)
            if label in extra:
                ax.plot(extra[label][:, i], extra[label][:, j], "x", color=f"C{k}", ms=7, mew=1.6)
        ax.plot(way[:, i], way[:, j], "o", mfc="none", mec="k", ms=8, mew=1.3, label="path points")
        for n, w in enumerate(way):
            ax.annotate(f"{n}", (w[i], w[j]), textcoords="offset points", xytext=(6, 4), fontsize="small")
        if zoom is None:
            ax.set_title(view)
            ax.set_aspect("equal", adjustable="datalim")
        else:
            k, half = int(zoom[0]), float(zoom[1])
            ax.set_xlim(way[k, i] - half, way[k, i] + half)
            ax.set_ylim(way[k, j] - half, way[k, j] + half)
            ax.set_aspect("equal")
            ax.set_title(f"{view} near point {k}")
        ax.set_xlabel(f"{hname} (m)")
        ax.set_ylabel(f"{vname} (m)")
        ax.grid(True, alpha=0.35)
    handles, labels = panels[0][0].get_legend_handles_labels()
    if extra:
        handles.append(plt.Line2D([], [], ls="none", marker="x", color="0.3", ms=7, mew=1.6))
        labels.append("position at the path point's time")
    lines = (len(labels) + 2) // 3
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 3), fontsize="small", frameon=False)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.035 * lines / rows + 0.02, 1, 1))
    return fig


def plot_axis_through(t, series, times, points, ylabel, title=None, ax=None):
    """One axis of several trajectories against time, with the path points it should pass.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times (s).
    series : dict
        ``{label: values (N,)}`` (e.g. ``traj(t)[:, 0]``).
    times, points : array_like, shape (m,)
        Path point times (s) and that axis's values at them.
    ylabel : str
        Axis label with unit, e.g. ``"x (m)"``.
    title : str, optional
        Axes title.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made if omitted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    t = np.asarray(t, dtype=float)
    times, points = np.asarray(times, dtype=float), np.asarray(points, dtype=float)
    if times.shape != points.shape or times.ndim != 1:
        raise ValueError(f"times and points must be 1-D of one length, got {times.shape} and {points.shape}")
    if ax is None:
        fig, ax = plt.subplots(figsize=(7.5, 3.4))
    else:
        fig = ax.figure
    for k, (label, y) in enumerate(series.items()):
        y = np.asarray(y, dtype=float)
        if y.shape != t.shape:
            raise ValueError(f"series[{label!r}] must have shape {t.shape} like t, got {y.shape}")
        ax.plot(t, y, color=f"C{k}", ls=_STYLES[k % len(_STYLES)], label=label)
    ax.plot(times, points, "o", mfc="none", mec="k", ms=7, mew=1.3, label="path points")
    ax.axhspan(points.min(), points.max(), color="0.5", alpha=0.12, label="range of the path points")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.35)
    ax.legend(fontsize="small", loc="best")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_growth(n, series, quantities, title=None, *, log=True, figsize=None):
    """Measures of several methods against the number of waypoints, one panel per measure.

    Parameters
    ----------
    n : array_like, shape (K,)
        Numbers of waypoints.
    series : dict
        ``{method label: {quantity: values (K,)}}``.
    quantities : sequence of (str, str)
        ``(quantity key, axis label with unit)`` per panel, e.g.
        ``("peak_velocity", "peak |v| (m/s)")``.
    title : str, optional
        Figure title.
    log : bool
        Logarithmic y axes (growth by factors shows as slopes).
    figsize : (float, float), optional
        Figure size (in).

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = np.asarray(n)
    quantities = list(quantities)
    if not quantities or not series:
        raise ValueError("need at least one quantity and one series")
    fig, axes = plt.subplots(1, len(quantities), figsize=figsize or (7.5, 3.0), squeeze=False)
    for ax, (key, label) in zip(axes[0], quantities):
        for k, (method, values) in enumerate(series.items()):
            y = np.asarray(values[key], dtype=float)
            if y.shape != n.shape:
                raise ValueError(f"series[{method!r}][{key!r}] must have shape {n.shape}, got {y.shape}")
            ax.plot(n, y, "o", color=f"C{k}", ls=_STYLES[k % len(_STYLES)], ms=4, label=method)
        if log:
            ax.set_yscale("log")
        ax.set_xlabel("waypoints")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
    handles, labels = axes[0, 0].get_legend_handles_labels()
    ncol = min(len(labels), 4)
    fig.legend(handles, labels, loc="lower center", ncol=ncol, fontsize="small", frameon=False)
    if title:
        fig.suptitle(title)
    fig.tight_layout(rect=(0, 0.06 * ((len(labels) + ncol - 1) // ncol) + 0.03, 1, 1))
    return fig
