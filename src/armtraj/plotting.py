"""Plotting a trajectory: position, velocity and acceleration against time (needs matplotlib).

The library imports without matplotlib; this module asks for it when called
(``pip install armtraj[plot]``). Functions take data and return the figure;
they compute nothing beyond sampling the trajectory they are given.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from . import _validate

__all__ = ["plot_trajectory"]


def _pyplot():
    try:
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - exercised only without matplotlib
        raise ImportError("plotting needs matplotlib: pip install 'armtraj[plot]' (or pip install matplotlib)") from exc
    return plt


def plot_trajectory(traj, n: int = 1000, names: Sequence[str] | None = None, unit: str = "", fig=None):
    """Three stacked panels, position, velocity and acceleration against time (s), one line per axis.

    Parameters
    ----------
    traj : Trajectory
        Any armtraj trajectory (``evaluate``, ``t0``, ``tf``, ``n_axes``).
    n : int
        Samples over the duration (>= 2); the segment joints are added, so
        corners of an LSPB are drawn where they are.
    names : sequence of str, optional
        Legend labels, one per axis (default ``q1, q2, ...``).
    unit : str
        Unit of the positions (e.g. ``"rad"`` or ``"m"``), used in the axis
        labels (``rad``, ``rad/s``, ``rad/s^2``).
    fig : matplotlib.figure.Figure, optional
        Figure to draw in (cleared first); a new one by default.

    Returns
    -------
    matplotlib.figure.Figure
        With three axes sharing the time axis.
    """
    for attr in ("evaluate", "t0", "tf", "n_axes"):
        if not hasattr(traj, attr):
            raise ValueError(f"traj must be an armtraj trajectory, got {type(traj).__name__}")
    n = _validate.integer(n, "n", 2)
    if names is None:
        names = [f"q{i + 1}" for i in range(traj.n_axes)]
    names = [str(s) for s in names]
    if len(names) != traj.n_axes:
        raise ValueError(f"names must have {traj.n_axes} entries (one per axis), got {len(names)}")
    if not isinstance(unit, str):
        raise ValueError(f"unit must be a string such as 'rad' or 'm', got {unit!r}")
    t = np.linspace(traj.t0, traj.tf, n)
    breaks = getattr(traj, "breakpoints", None)
    if breaks is not None:
        t = np.union1d(t, np.clip(breaks, traj.t0, traj.tf))
    p, v, a = traj.evaluate(t)
    plt = _pyplot()
    if fig is None:
        fig = plt.figure(figsize=(7.5, 6.0))
    else:
        fig.clf()
    axes = fig.subplots(3, 1, sharex=True)
    u = unit or "units"
    labels = (f"position ({u})", f"velocity ({u}/s)", f"acceleration ({u}/s²)")
    for ax, values, label in zip(axes, (p, v, a), labels):
        for i, name in enumerate(names):
            ax.plot(t, values[:, i], label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.35)
    axes[0].legend(loc="best", fontsize="small", ncol=min(len(names), 6))
    axes[-1].set_xlabel("time (s)")
    axes[0].set_title(f"{getattr(traj, 'method', 'trajectory')}: {traj.n_axes} axes, {traj.tf - traj.t0:.4g} s")
    fig.align_ylabels(axes)
    fig.tight_layout()
    return fig
