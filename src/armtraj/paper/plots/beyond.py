"""Figures of the "Beyond the paper" chapter: method comparison, minimum-time trapezoids,
waypoint interpolants and joint-limit checks.

Every function takes already computed data (sampled profiles, a limit
report's intervals) and an optional figure or axes, draws, and returns the
figure; nothing is computed here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_method_comparison", "plot_velocity_profiles", "plot_waypoint_interpolants", "plot_limit_check"]

_ROWS = (("position", ""), ("velocity", "/s"), ("acceleration", "/s$^2$"), ("jerk", "/s$^3$"))


def _new_axes(ax, figsize):
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
        return fig, ax
    return ax.figure, ax


def plot_method_comparison(curves, axis_name, unit, title=None, fig=None):
    """Position, velocity, acceleration and jerk of one axis under several methods.

    Parameters
    ----------
    curves : dict
        ``{label: (t, pos, vel, acc, jerk)}``, each array ``(N,)``: the samples
        of one axis (``t`` in s, the rest in ``unit`` per s^k).
    axis_name, unit : str
        The axis drawn (e.g. ``"x"``) and its unit (``"m"`` or ``"rad"``).
    title : str, optional
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not curves:
        raise ValueError("curves must hold at least one {label: (t, pos, vel, acc, jerk)} entry")
    for label, c in curves.items():
        if len(c) != 5 or len({np.shape(a) for a in c}) != 1 or np.ndim(c[0]) != 1:
            raise ValueError(f"curves[{label!r}] must be five 1-D arrays of one length (t, pos, vel, acc, jerk)")
    if fig is None:
        fig = plt.figure(figsize=(7.5, 8.0))
    axes = fig.subplots(4, 1, sharex=True)
    for i, (label, data) in enumerate(curves.items()):
        t = data[0]
        for ax, values in zip(axes, data[1:]):
            ax.plot(t, values, color=f"C{i}", lw=1.6, label=label)
    for ax, (quantity, suffix) in zip(axes, _ROWS):
        ax.set_ylabel(f"{axis_name} {quantity}\n({unit}{suffix})")
        ax.grid(True)
    axes[0].legend(loc="best", fontsize="small")
    axes[-1].set_xlabel("t (s)")
    if title:
        fig.suptitle(title)
    fig.align_ylabels(axes)
    fig.tight_layout()
    return fig


def plot_velocity_profiles(curves, vmax, unit, title=None, ax=None):
    """Velocity of minimum-time moves of different lengths against the velocity limit.

    Parameters
    ----------
    curves : sequence of (label, t, v)
        ``t`` ``(N,)`` s and ``v`` ``(N,)`` in ``unit``/s.
    vmax : float
        The velocity limit, drawn as a dashed line.
    unit : str
        Position unit (``"m"`` or ``"rad"``).
    title : str, optional
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = _new_axes(ax, (7.5, 3.8))
    for i, (label, t, v) in enumerate(curves):
        ax.plot(t, v, color=f"C{i}", lw=1.8, label=label)
    ax.axhline(vmax, color="k", ls="--", lw=1.0, label=f"$v_{{max}}$ = {vmax:g} {unit}/s")
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"velocity ({unit}/s)")
    ax.set_ylim(0, 1.45 * vmax)  # room above the limit for the legend
    ax.grid(True)
    ax.legend(loc="upper center", ncol=3, fontsize="small")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig


def plot_waypoint_interpolants(times, points, curves, names=("x", "y", "z"), unit="m", title=None, fig=None):
    """Interpolants through path points: position (left) and velocity (right) of each axis against time.

    Parameters
    ----------
    times : array_like, shape (m,)
        Times (s) of the path points.
    points : array_like, shape (m, n_axes)
        The path points (start, waypoints, end), marked on the position panels.
    curves : dict
        ``{label: (t, pos, vel)}`` with ``t`` ``(N,)`` s and ``pos``, ``vel``
        ``(N, n_axes)`` in ``unit`` and ``unit``/s.
    names : sequence of str
        Axis names.
    unit : str
        Position unit.
    title : str, optional
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    times = np.asarray(times, dtype=float)
    points = np.asarray(points, dtype=float)
    if points.ndim != 2 or points.shape[0] != times.size:
        raise ValueError(f"points must have shape ({times.size}, n_axes), got {points.shape}")
    n_axes = points.shape[1]
    if fig is None:
        fig = plt.figure(figsize=(7.5, 2.2 * n_axes + 0.6))
    axes = fig.subplots(n_axes, 2, sharex=True, squeeze=False)
    for k, (label, (t, pos, vel)) in enumerate(curves.items()):
        for i in range(n_axes):
            axes[i, 0].plot(t, pos[:, i], color=f"C{k}", lw=1.5, label=label)
            axes[i, 1].plot(t, vel[:, i], color=f"C{k}", lw=1.5, label=label)
    for i in range(n_axes):
        axes[i, 0].plot(times, points[:, i], "ko", ms=4, label="path points")
        axes[i, 0].set_ylabel(f"{names[i]} ({unit})")
        axes[i, 1].set_ylabel(f"{names[i]} velocity ({unit}/s)")
        for ax in axes[i]:
            ax.grid(True)
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=min(len(labels), 3), fontsize="small")
    if title:
        fig.suptitle(title)
    fig.align_ylabels(axes[:, 0])
    fig.align_ylabels(axes[:, 1])
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    return fig


def plot_limit_check(t, values, limit, intervals, names, unit, quantity="velocity", title=None, ax=None):
    """Joint profiles against a symmetric limit, with the intervals of violation shaded.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times (s).
    values : array_like, shape (N, n_joints)
        The checked profiles (e.g. ``Motion.vel``).
    limit : float
        The limit magnitude, drawn at ``+-limit``.
    intervals : sequence of sequence of (float, float)
        Per joint, the intervals (s) where the limit is exceeded
        (``AxisLimit.intervals`` of :func:`armtraj.check_limits`).
    names : sequence of str
        Joint names.
    unit : str
        Unit of ``values`` (e.g. ``"rad/s"``).
    quantity : str
        Axis label.
    title : str, optional
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    values = np.asarray(values, dtype=float)
    fig, ax = _new_axes(ax, (7.5, 3.8))
    for i, name in enumerate(names):
        ax.plot(t, values[:, i], color=f"C{i}", lw=1.6, label=name)
        for k, (a, b) in enumerate(intervals[i]):
            ax.axvspan(a, b, color=f"C{i}", alpha=0.15, lw=0, label=f"{name} over the limit" if k == 0 else None)
    ax.axhline(limit, color="k", ls="--", lw=1.0, label=f"limit $\\pm${limit:g} {unit}")
    ax.axhline(-limit, color="k", ls="--", lw=1.0)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(f"{quantity} ({unit})")
    ax.grid(True)
    ax.legend(loc="best", fontsize="small")
    if title:
        ax.set_title(title)
    fig.tight_layout()
    return fig
