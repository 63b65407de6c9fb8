"""One-axis interpolation figures of the interpolation chapter (paper Sec. IV)."""

from __future__ import annotations

import matplotlib.pyplot as plt

__all__ = ["plot_family"]


def plot_family(t, series, unit="m", title=None, breakpoints=None):
    """Position, velocity and acceleration of several one-axis trajectories, one row each.

    Parameters
    ----------
    t : array_like, shape (N,)
        Times (s).
    series : dict
        ``{label: (pos, vel, acc)}``, each ``(N,)``.
    unit : str
        Position unit (``"m"`` or ``"rad"``).
    breakpoints : dict, optional
        ``{label: [t, ...]}`` blend boundaries to mark on the velocity row.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, axes = plt.subplots(3, 1, figsize=(7.5, 7.0), sharex=True)
    for k, (label, curves) in enumerate(series.items()):
        color = f"C{k}"
        for ax, y in zip(axes, curves):
            ax.plot(t, y, color=color, label=label)
        for tb in (breakpoints or {}).get(label, ()):
            axes[1].axvline(tb, color=color, ls=":", lw=1)
    for ax, name, suffix in zip(axes, ("position", "velocity", "acceleration"), ("", "/s", "/s²")):
        ax.set_ylabel(f"{name} ({unit}{suffix})")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("time t (s)")
    axes[0].legend(fontsize="small", ncol=2)
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    return fig
