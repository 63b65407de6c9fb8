"""Figures of the "Minimum time along a path" section: the phase plane and the joint-limit ratios.

Every function takes already computed data (from :func:`armtraj.timing.time_optimal`,
:func:`armtraj.timing.velocity_limit_curve`, :func:`armtraj.timing.limit_ratios`) and an
optional axes or figure, draws, and returns the figure; nothing is computed here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

__all__ = ["plot_phase_plane", "plot_limit_ratios"]


def _check_1d(name, *arrays):
    shapes = {np.shape(a) for a in arrays}
    if len(shapes) != 1 or np.ndim(arrays[0]) != 1:
        raise ValueError(f"{name} must be 1-D arrays of one length, got shapes {sorted(shapes)}")


def plot_phase_plane(s, sd_velocity, sd_acceleration, grid, controllable, profiles, s_unit="1",
                     title=None, ax=None):
    """Path speed ``s'`` against ``s``: the limit curves, the controllable sets and the chosen profiles.

    Parameters
    ----------
    s, sd_velocity, sd_acceleration : array_like, shape (M,)
        Dense path parameters and the largest path speed the joint velocity and the joint
        acceleration limits allow there (units of ``s`` per s; ``inf`` where unbounded).
    grid : array_like, shape (N,)
        The grid points.
    controllable : array_like, shape (N, 2)
        The controllable sets ``[lo, hi]`` of path speed at the grid points.
    profiles : dict
        ``{label: (grid, sd)}``: path speed profiles at their grid points.
    s_unit : str
        Unit of ``s`` for the axis labels.
    title : str, optional
    ax : matplotlib.axes.Axes, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    _check_1d("s, sd_velocity, sd_acceleration", s, sd_velocity, sd_acceleration)
    K = np.asarray(controllable, dtype=float)
    if K.shape != (np.size(grid), 2):
        raise ValueError(f"controllable must have shape ({np.size(grid)}, 2), got {K.shape}")
    if ax is None:
        fig, ax = plt.subplots()
    else:
        fig = ax.figure
    ax.fill_between(grid, K[:, 0], K[:, 1], color="C2", alpha=0.18, lw=0, label="controllable sets $K_i$")
    ax.plot(s, sd_velocity, color="C3", lw=1.4, label="velocity limit curve")
    ax.plot(s, sd_acceleration, color="C1", lw=1.4, ls="--", label="acceleration limit curve")
    for i, (label, (g, sd)) in enumerate(profiles.items()):
        ax.plot(g, sd, color=f"C{i}" if i != 2 else "C4", lw=1.8 if i == 0 else 1.2,
                ls="-" if i == 0 else ":", label=label)
    finite = np.concatenate([np.asarray(v, float)[np.isfinite(v)] for v in (K[:, 1],) + tuple(
        p[1] for p in profiles.values())])
    if finite.size:
        ax.set_ylim(0, 1.25 * finite.max())
    ax.set_xlim(float(np.min(grid)), float(np.max(grid)))
    unit = f"{s_unit}/s" if s_unit != "1" else "1/s"
    ax.set_xlabel(f"path parameter s ({s_unit})")
    ax.set_ylabel(f"path speed s' ({unit})")
    ax.legend(loc="upper right", fontsize="small")
    if title:
        ax.set_title(title)
    return fig


def plot_limit_ratios(curves, joint_names=("q1", "q2", "q3"), title=None, ylim=None, fig=None):
    """Joint velocity and acceleration as fractions of their limits, against time, for several timings.

    Parameters
    ----------
    curves : dict
        ``{label: (t, vel_ratio, acc_ratio)}``: times ``(M,)`` (s) and ``|qd| / vmax``,
        ``|qdd| / amax`` ``(M, n)`` (dimensionless; 1 is the limit).
    joint_names : sequence of str
        One name per joint.
    title : str, optional
    ylim : (float, float), optional
        Vertical range of both panels (e.g. to keep a far excess from flattening the rest).
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if not curves:
        raise ValueError("curves must hold at least one {label: (t, vel_ratio, acc_ratio)} entry")
    if fig is None:
        fig = plt.figure(figsize=(7.5, 5.6))
    axes = fig.subplots(2, 1, sharex=False)
    styles = ("-", "--", ":")
    for c, (label, (t, rv, ra)) in enumerate(curves.items()):
        for j, name in enumerate(joint_names):
            for ax, r in zip(axes, (rv, ra)):
                ax.plot(t, np.asarray(r)[:, j], color=f"C{j}", ls=styles[c % 3], lw=1.5,
                        label=f"{name}, {label}")
    for ax, what in zip(axes, ("|joint velocity| / vmax", "|joint acceleration| / amax")):
        ax.axhline(1.0, color="k", lw=0.9, ls="-.", label="limit")
        ax.set_ylabel(what)
        ax.set_xlabel("t (s)")
        if ylim is not None:
            ax.set_ylim(*ylim)
        ax.legend(loc="upper right", fontsize="x-small", ncol=2)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
