"""Numbers that quantify the paper's inferences: peaks of sampled profiles, path length, straightness.

These work on sampled curves in either space: task-space points in m, or
joint vectors (rad for revolute joints, m for prismatic ones).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate

__all__ = ["Peak", "abs_peaks", "path_length", "chord_deviation", "max_step"]


def _curve(points, name="points"):
    p = _validate.as_vectors(points, name, width=None)
    if p.ndim != 2 or p.shape[0] < 2:
        raise ValueError(f"{name} must have shape (N, d) with N >= 2 samples, got shape {p.shape}")
    return p


@dataclass(frozen=True)
class Peak:
    """Largest ``|value|`` of one axis: ``value`` (signed), at sample ``index`` and time ``t`` (s)."""

    value: float
    t: float
    index: int


def abs_peaks(t, values) -> list[Peak]:
    """Per axis, the sample of largest magnitude.

    Parameters
    ----------
    t : array_like, shape (N,)
        Sample times (s).
    values : array_like, shape (N, d)
        Sampled profile (e.g. ``Motion.vel``).

    Returns
    -------
    list of Peak
        One per axis; the resolution is that of the sampling.

    Examples
    --------
    >>> p = abs_peaks([0.0, 1.0, 2.0], [[0.0, 1.0], [-3.0, 2.0], [1.0, 0.5]])
    >>> [(k.value, k.t, k.index) for k in p]
    [(-3.0, 1.0, 1), (2.0, 1.0, 1)]
    """
    t = _validate.as_vectors(t, "t", width=None)
    v = _curve(values, "values")
    if t.shape != (v.shape[0],):
        raise ValueError(f"t must have shape ({v.shape[0]},) to match values {v.shape}, got {t.shape}")
    idx = np.argmax(np.abs(v), axis=0)
    return [Peak(float(v[i, k]), float(t[i]), int(i)) for k, i in enumerate(idx)]


def path_length(points) -> float:
    """Length of the polyline through ``points`` ``(N, d)``: sum of ``|p_{k+1} - p_k|``.

    A straight line sampled anywhere gives the distance between its ends.

    >>> path_length([[0.0, 0.0], [3.0, 4.0], [6.0, 8.0]])
    10.0
    """
    p = _curve(points)
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def chord_deviation(points) -> float:
    """Largest distance of ``points`` ``(N, d)`` from the straight segment between the first and last.

    Zero for a straight path; same unit as the points.

    >>> chord_deviation([[0.0, 0.0], [1.0, 1.0], [2.0, 0.0]])
    1.0
    """
    p = _curve(points)
    a, b = p[0], p[-1]
    ab = b - a
    denom = float(ab @ ab)
    s = np.zeros(len(p)) if denom == 0 else np.clip((p - a) @ ab / denom, 0.0, 1.0)
    return float(np.max(np.linalg.norm(p - (a + s[:, None] * ab), axis=1)))


def max_step(points) -> float:
    """Largest distance between consecutive samples of ``points`` ``(N, d)``.

    For poses sampled at equal time steps this is the largest distance moved
    in one step: the sparsest place of a stick model (paper Sec. V-C).

    >>> max_step([[0.0, 0.0], [1.0, 0.0], [1.0, 2.0]])
    2.0
    """
    p = _curve(points)
    return float(np.max(np.linalg.norm(np.diff(p, axis=0), axis=1)))
