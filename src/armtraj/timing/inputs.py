"""Input checks of the timing functions: limits, path speeds, grid sizes."""

from __future__ import annotations

import math

import numpy as np

from .. import _validate
from .grid import GRID_MAX


def limit_vector(value, name, n, still=None):
    """``value`` as ``n`` limits > 0 (a scalar broadcast), by :func:`armtraj._validate.per_axis`, which refuses a
    bool, text, complex or None anywhere in it (``np.asarray(value, dtype=float)`` first would read ``True`` and
    ``"1"`` as 1.0 without a word).

    ``still``: a callable giving ``(n,)`` bools, the axes the path holds still, asked only when ``value`` holds a 0:
    there 0 is accepted and read as no limit (the largest float; a joint that does not move needs none, as in
    MoveIt's ``testIrrelevantZeroMaxAccelerations``); on an axis that moves it is refused, naming the axis."""
    if value is None:
        raise ValueError(f"{name} must be a positive scalar or a vector of {n} positive values, got None")
    zero_ok = None
    if still is not None and not isinstance(value, (str, bytes)):
        try:
            zero = np.asarray(value, dtype=float) == 0
        except (TypeError, ValueError):
            zero = np.zeros(1, dtype=bool)  # (per_axis says what is wrong)
        if zero.any():
            zero_ok = np.asarray(still(), dtype=bool)
            moving = np.flatnonzero(np.broadcast_to(zero, (n,)) & ~zero_ok) if zero.size in (1, n) else []
            if len(moving):
                raise ValueError(f"{name} must be > 0 on every axis that moves (0 is taken only on one the path holds "
                                 f"still, as no limit): the path moves axis {', '.join(str(int(a)) for a in moving)} "
                                 f"(axes counted from 0), got {np.asarray(value, dtype=float).tolist()}")
    out = _validate.per_axis(value, name, n, zero_ok=zero_ok)
    return out if zero_ok is None else np.where(out == 0, np.finfo(float).max, out)


def path_speed(value, name):
    if value is None or isinstance(value, (str, bytes)) or _validate.ndim(value, name) != 0:  # (a number, not text)
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {value!r}")
    try:
        v = float(value)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {value!r}") from exc
    if not math.isfinite(v) or v < 0:
        raise ValueError(f"{name} must be a finite scalar path speed >= 0, got {v}")
    if not v * v < math.inf:  # the solver works with s'^2
        raise ValueError(f"{name} = {v:g} is too large: the solver works with {name}^2, which must be a float, so "
                         f"{name} must be at most {SPEED_MAX:.6g}; give a smaller {name} (or the path with s in a "
                         f"unit of larger steps)")
    return v


#: The largest path speed whose square is a float (``sqrt`` of the largest float, correctly rounded: its square
#: rounds to a float below the largest; the next float's does not).
SPEED_MAX = math.sqrt(float(np.finfo(float).max))


#: The most grid points a given ``n_grid`` may ask for. A grid takes about 2.5 kB per point while it is solved
#: (2.5 GB and 12 s for 1e6 points of a two-joint line here), and no user needs more: the automatic grid
#: (``n_grid=None``) is within ``grid_rtol`` (0.1 % by default) of the grid-converged duration with at most
#: ``GRID_MAX`` points. Beyond this, ``n_grid = 10**9`` would allocate and loop for many minutes.
MAX_GRID = 10**6


def grid_size(n_grid):
    """``n_grid`` as an ``int`` in ``[2, MAX_GRID]``, or ``ValueError`` saying what is wrong."""
    if isinstance(n_grid, (bool, np.bool_)) or not isinstance(n_grid, (int, np.integer)):
        raise ValueError(f"n_grid must be an integer >= 2 (the number of grid points), or None for a grid chosen "
                         f"automatically, got {n_grid!r}")
    if n_grid < 2:
        raise ValueError(f"n_grid must be an integer >= 2 (the number of grid points), got {n_grid}")
    if n_grid > MAX_GRID:
        raise ValueError(f"n_grid = {int(n_grid)} is more than MAX_GRID = {MAX_GRID} grid points (about 2.5 kB "
                         f"of memory each while solved); the automatic grid (n_grid=None) is already within grid_rtol "
                         f"(0.1 % by default) of the grid-converged duration with at most GRID_MAX = {GRID_MAX} "
                         f"points: leave n_grid None, or give at most {MAX_GRID}")
    return int(n_grid)
