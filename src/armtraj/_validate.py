"""Boundary checks shared by the public functions; each raises ``ValueError`` saying what was wrong."""

from __future__ import annotations

import numpy as np


def as_vectors(value, name: str, width: int | None = 3) -> np.ndarray:
    """``value`` as a float array whose last axis has ``width`` entries, all finite."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be numeric, got {value!r}") from exc
    if width is not None and (arr.ndim == 0 or arr.shape[-1] != width):
        raise ValueError(f"{name} must have shape (..., {width}), got shape {arr.shape}")
    finite(arr, name)
    return arr


def finite(arr: np.ndarray, name: str) -> np.ndarray:
    """Raise if ``arr`` holds NaN or inf, naming the first bad entry."""
    if not np.all(np.isfinite(arr)):
        bad = np.argwhere(~np.isfinite(arr))[0]
        where = f" at index {tuple(int(i) for i in bad)}" if arr.ndim else ""
        raise ValueError(f"{name} must be finite, got {arr[tuple(bad)] if arr.ndim else arr}{where}")
    return arr


def positive(value, name: str) -> float:
    """A finite scalar > 0."""
    v = float(finite(np.asarray(value, dtype=float), name)) if np.ndim(value) == 0 else None
    if v is None:
        raise ValueError(f"{name} must be a scalar, got shape {np.shape(value)}")
    if v <= 0:
        raise ValueError(f"{name} must be > 0, got {v}")
    return v


def scalar(value, name: str) -> float:
    """A finite scalar."""
    if np.ndim(value) != 0:
        raise ValueError(f"{name} must be a scalar, got shape {np.shape(value)}")
    return float(finite(np.asarray(value, dtype=float), name))


def per_axis(value, name: str, n_axes: int) -> np.ndarray:
    """A scalar or a length-``n_axes`` vector of finite values > 0, as a vector."""
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(n_axes, float(arr))
    if arr.shape != (n_axes,):
        raise ValueError(f"{name} must be a scalar or have shape ({n_axes},), got shape {arr.shape}")
    finite(arr, name)
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0 on every axis, got {arr.tolist()}")
    return arr
