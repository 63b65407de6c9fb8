"""Figures of the "Minimum time" chapter: velocity, acceleration and jerk of several timings side by side.

The functions take already sampled profiles and draw; nothing is computed here.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

__all__ = ["plot_timing_profiles"]

_ROWS = (("velocity", "/s"), ("acceleration", "/s$^2$"), ("jerk", "/s$^3$"))


def plot_timing_profiles(curves, axis_names, unit="rad", title=None, fig=None):
    """Velocity, acceleration and jerk (rows) of each timing (columns), every axis in each panel.

    Parameters
    ----------
    curves : dict
        ``{label: (t, vel, acc, jerk)}``: ``t`` ``(N,)`` in s, the others
        ``(N, n_axes)`` in ``unit`` per s, s^2, s^3. Where the acceleration
        jumps the jerk is an impulse; the samples show the jerk inside the pieces.
    axis_names : sequence of str
        Names of the axes (legend), e.g. ``("q1", "q2", "q3")``.
    unit : str
        Unit of the positions (``"rad"`` or ``"m"``).
    title : str, optional
        Figure title.
    fig : matplotlib.figure.Figure, optional
        An empty figure to draw into; a new one otherwise.

    Returns
    -------
    matplotlib.figure.Figure
    """
    labels = list(curves)
    if fig is None:
        fig = plt.figure(figsize=(3.0 * len(labels), 6.6))
    axes = fig.subplots(len(_ROWS), len(labels), sharex="col", sharey="row", squeeze=False)
    for col, label in enumerate(labels):
        t, *rows = curves[label]
        for row, ((quantity, suffix), values) in enumerate(zip(_ROWS, rows)):
            ax = axes[row, col]
            for i, name in enumerate(axis_names):
                ax.plot(t, values[:, i], label=name)
            if row == 0:
                ax.set_title(label)
            if col == 0:
                ax.set_ylabel(f"{quantity} ({unit}{suffix})")
            if row == len(_ROWS) - 1:
                ax.set_xlabel("time (s)")
    axes[0, 0].legend(loc="best")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig
