"""Input checks of the timing functions: limits, path speeds, grid sizes."""

from __future__ import annotations

import math

import numpy as np

from .. import _validate


def limit_vector(value, name, n):
    if value is None:
        raise ValueError(f"{name} must be a positive scalar or a vector of {n} positive values, got None")
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a positive scalar or a vector of {n} positive values, got {value!r}") from exc
    return _validate.per_axis(arr, name, n)


def path_speed(value, name):
    if value is None or isinstance(value, (str, bytes)) or np.ndim(value) != 0:  # (a number, not its text)
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {value!r}") from exc
    if not math.isfinite(v) or v < 0:
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {v}")
    return v


def grid_size(n_grid):
    if isinstance(n_grid, (bool, np.bool_)) or not isinstance(n_grid, (int, np.integer)):
        raise ValueError(f"n_grid must be an integer >= 2 (the number of grid points), or None for a grid chosen "
                         f"automatically, got {n_grid!r}")
    if n_grid < 2:
        raise ValueError(f"n_grid must be an integer >= 2 (the number of grid points), got {n_grid}")
    return int(n_grid)
