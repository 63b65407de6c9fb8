"""Sampled motion: the one type for a motion at given times, in joint or task space, and its ways out of Python.

:class:`Samples` holds times ``t`` ``(K,)`` (s) and positions, velocities and
accelerations ``(K, n_axes)``. Every armtraj result that is a motion sampled in
time is one: :meth:`armtraj.interfaces.TrajectoryLike.at_rate` gives it, and so
do :func:`armtraj.task_to_joint` and :func:`armtraj.joint_to_task` (which name
the ``space``). It writes CSV (:meth:`Samples.to_csv`), the ROS
``trajectory_msgs/JointTrajectory`` layout (:meth:`Samples.to_ros`), and plots
itself (:meth:`Samples.plot`); :func:`armtraj.check_limits` checks it.

``pos``, ``vel`` and ``acc`` are read-only names for ``q``, ``qd`` and ``qdd``
(the names of the older ``armtraj.mapping.Motion``, which this type replaces).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from os import PathLike
from typing import Any, Iterable, Sequence

import numpy as np

from . import _validate

__all__ = ["Samples", "SPACES"]

#: The spaces a motion is sampled in: joint coordinates (rad or m) or task coordinates (m, and rad for a pose).
SPACES = ("joint", "task")


def _profile(value: Any, name: str, rows: int | None) -> np.ndarray:
    """``value`` as a finite float array ``(rows, n_axes)`` (a 1-D array is one axis), else a ``ValueError`` naming it."""
    arr = _validate.array(value, name)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or (rows is not None and arr.shape[0] != rows) or arr.shape[1] < 1:
        want = "(K, n_axes)" if rows is None else f"({rows}, n_axes), one row per time in t"
        want += " with n_axes >= 1"
        raise ValueError(f"{name} must have shape {want}, got shape {np.shape(value)}")
    return _validate.finite(arr, name)


@dataclass(frozen=True, eq=False)
class Samples:
    """A motion sampled at times ``t`` ``(K,)`` (s): ``q``, ``qd``, ``qdd`` ``(K, n_axes)``.

    Parameters
    ----------
    t : array_like, shape (K,)
        Sample times (s), finite.
    q, qd, qdd : array_like, shape (K, n_axes) (or (K,) for one axis)
        Positions, velocities and accelerations at ``t`` (units, units/s,
        units/s^2), finite.
    t0 : float
        Start time (s) of the motion sampled, from which the ROS layout counts
        ``time_from_start``.
    space : {"joint", "task"}
        What the coordinates are.

    ``pos``, ``vel``, ``acc`` are read-only names for ``q``, ``qd``, ``qdd``;
    ``n_axes`` is the number of coordinates.

    Raises
    ------
    ValueError
        Naming the argument: a profile not ``(K, n_axes)`` with ``K = len(t)``,
        profiles of different widths, a value that is not finite, an unknown
        ``space``.

    Examples
    --------
    >>> s = Samples([0.0, 0.5, 1.0], [0.0, 0.5, 1.0], [1.0, 1.0, 1.0], [0.0, 0.0, 0.0])
    >>> s
    Samples(space='joint', n_axes=1, samples=3, t=[0, 1] s)
    >>> s.vel is s.qd, len(s)
    (True, 3)
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    t0: float = 0.0
    space: str = "joint"

    def __post_init__(self):
        t0, space = self.t0, self.space
        space = _validate.choice(space, "space", SPACES)
        t = _validate.finite(_validate.array(self.t, "t"), "t")
        if t.ndim != 1:
            raise ValueError(f"t must be 1-D (one time per sample), got shape {t.shape}")
        q = _profile(self.q, "q", t.size)
        for name in ("qd", "qdd"):
            arr = _profile(getattr(self, name), name, t.size)
            if arr.shape != q.shape:
                raise ValueError(f"{name} must have the shape of q {q.shape}, got {arr.shape}")
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "q", q)
        object.__setattr__(self, "t0", _validate.scalar(t0, "t0"))
        object.__setattr__(self, "space", space)

    # --- the older Motion's names ---
    pos = property(lambda self: self.q, doc="Positions ``(K, n_axes)``: ``q``.")
    vel = property(lambda self: self.qd, doc="Velocities ``(K, n_axes)``: ``qd``.")
    acc = property(lambda self: self.qdd, doc="Accelerations ``(K, n_axes)``: ``qdd``.")

    def __len__(self) -> int:
        return self.t.size

    @property
    def n_axes(self) -> int:
        """Number of coordinates (joints, or task coordinates)."""
        return self.q.shape[1]

    def __repr__(self) -> str:
        span = f"[{self.t[0]:g}, {self.t[-1]:g}] s" if self.t.size else "[] s"
        return f"Samples(space={self.space!r}, n_axes={self.n_axes}, samples={self.t.size}, t={span})"

    def _names(self, names, what="names"):
        if names is None:
            return [str(i + 1) for i in range(self.n_axes)]
        if isinstance(names, str) or not isinstance(names, Iterable):
            raise ValueError(f"{what} must be a sequence of {self.n_axes} strings, got {names!r}")
        names = list(names)
        if len(names) != self.n_axes or not all(isinstance(s, str) and s for s in names):
            raise ValueError(f"{what} must be {self.n_axes} non-empty strings (one per axis), got {names!r}")
        if len(set(names)) != len(names):
            raise ValueError(f"{what} must be distinct, got {names!r}")
        return [str(s) for s in names]  # (numpy's str_ as plain str)

    def to_csv(self, path: str | PathLike, names: Sequence[str] | None = None) -> None:
        """Write the samples as CSV: a header row, then one row per sample.

        Parameters
        ----------
        path : str or path-like
            File to write (overwritten).
        names : sequence of str, optional
            One distinct name per axis; default ``1, 2, ...``.

        Returns
        -------
        None
            The header is ``t`` then, per axis, ``q_<name>, qd_<name>,
            qdd_<name>`` (``t, q_1, qd_1, qdd_1, q_2, ...`` by default); values
            carry 17 significant digits, so reading them back gives the same
            floats.
        """
        if not isinstance(path, (str, bytes, PathLike)):  # an int would be an open file descriptor to open() and close
            raise ValueError(f"path must be a file name (a str or a path-like object), got {type(path).__name__} {path!r:.40}")
        names = self._names(names)
        header = ["t"] + [f"{k}_{n}" for n in names for k in ("q", "qd", "qdd")]
        data = np.empty((len(self), 1 + 3 * self.n_axes))
        data[:, 0] = self.t
        data[:, 1::3], data[:, 2::3], data[:, 3::3] = self.q, self.qd, self.qdd
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(header)
            writer.writerows([[f"{v:.17g}" for v in row] for row in data])

    def to_ros(self, names: Sequence[str]) -> dict:
        """The samples as a dict in the ``trajectory_msgs/JointTrajectory`` layout.

        Parameters
        ----------
        names : sequence of str
            The joint names, one distinct name per axis (ROS needs them).

        Returns
        -------
        dict
            ``{"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""},
            "joint_names": names, "points": [{"positions", "velocities",
            "accelerations", "effort": [], "time_from_start": {"sec",
            "nanosec"}}, ...]}`` with plain Python floats and ints
            (``json.dumps`` takes it; a ROS 2 node fills the message from it).
            ``time_from_start`` counts from ``t0``, rounded to the nearest
            nanosecond; ``nanosec`` is in ``[0, 1e9)``. The times must
            increase by at least a nanosecond from sample to sample (a
            ``ValueError`` says where they do not).
        """
        if names is None:
            raise ValueError(f"names must be a sequence of {self.n_axes} joint names (ROS needs them), got None")
        names = self._names(names, "names")
        dt = self.t - self.t0
        if dt.size and not (float(np.abs(dt).max()) * 1e9 < 2.0**63):
            raise ValueError(
                f"the samples span {float(np.abs(dt).max()):.3g} s from t0, beyond the {2**63 / 1e9:.3g} s a ROS "
                f"time_from_start holds in int64 nanoseconds; export shorter pieces"
            )
        ns = np.rint(dt * 1e9).astype(np.int64)
        if ns.size > 1 and not (ns[1:] > ns[:-1]).all():  # ROS plays the points in order of time_from_start
            k = int(np.flatnonzero(~(ns[1:] > ns[:-1]))[0])
            why = "do not increase" if self.t[k + 1] <= self.t[k] else "are less than 1 ns apart"
            raise ValueError(
                f"the sample times {why} at t[{k}] = {float(self.t[k])!r} s and t[{k + 1}] = {float(self.t[k + 1])!r} s, so their "
                f"time_from_start (whole nanoseconds) would not increase; give increasing times at least 1 ns apart"
            )
        sec, nsec = np.divmod(ns, 1_000_000_000)
        points = [
            {
                "positions": self.q[k].tolist(),
                "velocities": self.qd[k].tolist(),
                "accelerations": self.qdd[k].tolist(),
                "effort": [],
                "time_from_start": {"sec": int(sec[k]), "nanosec": int(nsec[k])},
            }
            for k in range(len(self))
        ]
        return {"header": {"stamp": {"sec": 0, "nanosec": 0}, "frame_id": ""}, "joint_names": names, "points": points}

    def plot(self, names: Sequence[str] | None = None, unit: str = "", fig: Any = None) -> Any:
        """Position, velocity and acceleration against time, one line per axis (needs matplotlib).

        Parameters
        ----------
        names : sequence of str, optional
            Legend labels, one per axis (default ``q1, q2, ...``).
        unit : str
            Unit of the positions for the axis labels (``"rad"``, ``"m"``).
        fig : matplotlib.figure.Figure, optional
            Figure to draw in (cleared first).

        Returns
        -------
        matplotlib.figure.Figure
            :func:`armtraj.plotting.plot_trajectory` of these samples (the
            legend outside the panels).
        """
        from .plotting import plot_trajectory

        return plot_trajectory(self, names=names, unit=unit, fig=fig)
