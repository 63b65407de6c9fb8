"""A robot's joint limits as one value (:class:`Limits`), and the separate limit arguments resolved against it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from .. import _validate

__all__ = ["LIMIT_FIELDS", "Limits"]


#: The fields of a :class:`Limits`, in order: positions, then rates, then effort.
LIMIT_FIELDS = ("q_min", "q_max", "vmax", "amax", "jmax", "effort")


@dataclass(frozen=True, eq=False)
class Limits:
    """Joint limits of an arm, one entry per joint; ``None`` where a quantity is not known.

    Every planner and check that takes limits accepts ``limits=`` one of these
    (:func:`check_limits`, :func:`check_motion`); the separate arguments, where
    given, take precedence over it. A maker that publishes no acceleration
    limit (Universal Robots) gives ``amax=None``, never an invented value.

    Attributes
    ----------
    q_min, q_max : numpy.ndarray, shape (n,), or None
        Position limits (rad or m), ``q_min <= q_max``; ``-inf`` / ``inf``
        where a joint has none (a continuous joint).
    vmax, amax, jmax : numpy.ndarray, shape (n,), or None
        Speed (per s), acceleration (per s^2) and jerk (per s^3) limits of
        ``|q'|``, ``|q''|``, ``|q'''|``, > 0 (``inf``: none).
    effort : numpy.ndarray, shape (n,), or None
        Torque (N m) or force (N) limits of ``|tau|``, > 0.

    Examples
    --------
    >>> lim = Limits(q_min=[-3.0, -2.0], q_max=[3.0, 2.0], vmax=3.15)
    >>> lim.n_axes, lim.vmax.tolist(), lim.amax is None
    (2, [3.15, 3.15], True)
    >>> lim
    Limits(n_axes=2, q_min, q_max, vmax)
    """

    q_min: np.ndarray | None = None
    q_max: np.ndarray | None = None
    vmax: np.ndarray | None = None
    amax: np.ndarray | None = None
    jmax: np.ndarray | None = None
    effort: np.ndarray | None = None
    n_axes: int | None = None

    def __post_init__(self):
        given = {k: getattr(self, k) for k in LIMIT_FIELDS if getattr(self, k) is not None}
        n = None if self.n_axes is None else _validate.integer(self.n_axes, "n_axes", 1)
        for name, value in given.items():
            size = np.size(_validate.array(value, name))
            if size == 0:
                raise ValueError(f"Limits: {name} has no entries; give one per joint (or a scalar for all)")
            if np.ndim(value) > 0:
                if n is not None and size != n:
                    others = "n_axes is" if n == self.n_axes else "the others have"
                    raise ValueError(f"Limits: {name} has {size} entries but {others} {n}; give one per joint")
                n = size
        if n is None:
            raise ValueError("Limits: give n_axes, or at least one limit as an array with one entry per joint")
        object.__setattr__(self, "n_axes", int(n))
        for name, value in given.items():
            if name in ("q_min", "q_max"):
                arr = _validate.bounds(value, name, n, lower=name == "q_min")
            else:
                arr = np.array(_validate.per_axis(value, name, n, allow_inf=True), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if self.q_min is not None and self.q_max is not None and np.any(self.q_min > self.q_max):
            i = int(np.flatnonzero(self.q_min > self.q_max)[0])
            raise ValueError(f"Limits: q_min[{i}] = {self.q_min[i]:g} is above q_max[{i}] = {self.q_max[i]:g}")

    def __repr__(self) -> str:
        names = ", ".join(k for k in LIMIT_FIELDS if getattr(self, k) is not None)
        return f"Limits(n_axes={self.n_axes}{', ' + names if names else ''})"

    def replace(self, **changes: npt.ArrayLike | None) -> Limits:
        """A copy with some fields changed.

        Parameters
        ----------
        **changes : array_like or None
            New values of ``q_min``, ``q_max``, ``vmax``, ``amax``, ``jmax`` or
            ``effort`` (``None`` removes that limit).

        Returns
        -------
        Limits
            The same number of joints, the other fields unchanged.

        Examples
        --------
        >>> Limits(vmax=[1.0, 2.0]).replace(amax=5.0).amax.tolist()
        [5.0, 5.0]
        """
        unknown = set(changes) - set(LIMIT_FIELDS)
        if unknown:
            raise ValueError(f"Limits.replace: unknown field(s) {sorted(unknown)}; the fields are {list(LIMIT_FIELDS)}")
        values = {k: getattr(self, k) for k in LIMIT_FIELDS} | changes
        return Limits(**values, n_axes=self.n_axes)


def from_limits(limits: Limits | None, **given) -> dict:
    """The separate limit arguments ``given``, each taken from ``limits`` (a :class:`Limits`) where it is None."""
    if limits is None:
        return given
    if not isinstance(limits, Limits):
        raise ValueError(f"limits must be an armtraj.Limits (e.g. robot.limits), got {type(limits).__name__}")
    return {k: (getattr(limits, k) if v is None else v) for k, v in given.items()}


def position_bounds(q_min, q_max, n: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``(q_min, q_max)`` as ``(n,)`` arrays, ``-inf`` / ``inf`` where not given; or None when neither is."""
    if q_min is None and q_max is None:
        return None
    lo = np.full(n, -np.inf) if q_min is None else _validate.bounds(q_min, "q_min", n, lower=True)
    hi = np.full(n, np.inf) if q_max is None else _validate.bounds(q_max, "q_max", n, lower=False)
    if np.any(lo > hi):
        i = int(np.flatnonzero(lo > hi)[0])
        raise ValueError(f"q_min must be <= q_max on every axis, got q_min[{i}] = {lo[i]:g} above q_max[{i}] = {hi[i]:g}")
    return lo, hi
