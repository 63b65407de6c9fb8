"""Continuous paths timed by a scalar trajectory (paper Sec. VII): ``x(t) = C(theta(t))``.

The paper's Experiment III parametrises a circle by an angle and times the
angle with a cubic ``theta(t)``. :func:`path_trajectory` composes any curve
``C(theta)`` (with its first two derivatives) with a one-axis timing
trajectory; velocity and acceleration follow from the chain rule,

.. math:: \\dot x = C'(\\theta)\\,\\dot\\theta, \\qquad
          \\ddot x = C''(\\theta)\\,\\dot\\theta^2 + C'(\\theta)\\,\\ddot\\theta ,

with no differencing of samples. The result is a
:class:`armtraj.interfaces.TrajectoryLike` (sampling, plotting, a fitted
``to_ppoly``, :func:`armtraj.concatenate`) and so a path
(:class:`~armtraj.interfaces.GeometricPath`, with the timing's knots) that
:func:`armtraj.task_to_joint`, :func:`armtraj.joint_path` and
:func:`armtraj.time_optimal` take; the joint velocities and accelerations of the
path come from the analytic mapping too.
:func:`circle` gives the paper's circle and its derivatives, lambdified from
:func:`armtraj.symbolic.via.circle_curve`.
"""

from __future__ import annotations

from functools import lru_cache
from typing import Callable

import numpy as np
import numpy.typing as npt

from . import _validate
from ._codegen import cached_entries
from .generators import cubic
from .interfaces import TrajectoryLike
from .trajectory import Trajectory

__all__ = ["PathTrajectory", "path_trajectory", "circle", "circle_trajectory"]


class PathTrajectory(TrajectoryLike):
    """``x(t) = curve(theta(t))`` for a one-axis ``timing`` trajectory ``theta(t)``.

    A :class:`armtraj.interfaces.TrajectoryLike` (and so a path,
    :class:`~armtraj.interfaces.GeometricPath`, whose knots are the timing's
    breakpoints): ``traj(t)`` gives positions ``(len(t), n_axes)`` (``(n_axes,)``
    for scalar ``t``), :meth:`evaluate` ``(position, velocity, acceleration)``;
    ``at_rate``, ``plot`` and ``to_ppoly`` (a quintic fit that states its
    error: a curve is not in general a polynomial in time) come from the
    interface. ``curve``, ``dcurve``, ``ddcurve`` map parameters ``(N,)`` to
    points ``(N, n_axes)`` (``C``, ``dC/dtheta``, ``d2C/dtheta2``). Built by
    :func:`path_trajectory`, which checks them; the attributes are read-only.

    Its read-only attributes: ``curve``, ``dcurve``, ``ddcurve`` (callables
    ``theta (N,) -> (N, n_axes)``: the curve (m) and its first and second
    derivatives with respect to the parameter, m/rad and m/rad^2); ``timing``
    (the one-axis :class:`Trajectory` ``theta(t)``, rad for an angle, t in s);
    ``n_axes`` (coordinates of a curve point); ``method`` (a label).
    """

    __slots__ = ("_curve", "_dcurve", "_ddcurve", "_timing", "_n_axes", "_method")
    space = "task"

    def __init__(self, curve: Callable, dcurve: Callable, ddcurve: Callable, timing: Trajectory, n_axes: int,
                 method: str = "path"):
        if not isinstance(method, str):
            raise ValueError(f"method must be a string (a label for the motion), got {type(method).__name__} {method!r:.40}")
        for name, value in (("_curve", curve), ("_dcurve", dcurve), ("_ddcurve", ddcurve), ("_timing", timing),
                            ("_n_axes", _validate.integer(n_axes, "n_axes", 1)), ("_method", method)):
            object.__setattr__(self, name, value)

    def __setattr__(self, name, value):
        raise AttributeError(f"PathTrajectory is read-only; build a new one with path_trajectory (got {name} = ...)")

    def __reduce__(self):  # copy and pickle through the constructor (the attributes are read-only)
        return type(self), (self._curve, self._dcurve, self._ddcurve, self._timing, self._n_axes, self._method)

    curve = property(lambda self: self._curve, doc="``C(theta)``: ``(N,) -> (N, n_axes)``.")
    dcurve = property(lambda self: self._dcurve, doc="``dC/dtheta``: ``(N,) -> (N, n_axes)``.")
    ddcurve = property(lambda self: self._ddcurve, doc="``d2C/dtheta2``: ``(N,) -> (N, n_axes)``.")
    timing = property(lambda self: self._timing, doc="The one-axis timing ``theta(t)``.")
    n_axes = property(lambda self: self._n_axes, doc="Number of coordinates of a curve point.")
    method = property(lambda self: self._method, doc="A label.")

    @property
    def t0(self) -> float:
        """Start time (s), the timing trajectory's."""
        return self.timing.t0

    @property
    def tf(self) -> float:
        """End time (s), the timing trajectory's."""
        return self.timing.tf

    @property
    def breakpoints(self) -> np.ndarray:
        """The timing trajectory's segment joints (s): where the acceleration may jump."""
        return self.timing.breakpoints

    def parameter(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(theta, theta', theta'')`` at ``t``, each ``(len(t),)`` (or scalars for scalar ``t``).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[t0, tf]``.

        Returns
        -------
        theta, theta_dot, theta_ddot : numpy.ndarray, shape (N,)
            The parameter (rad for an angle) and its first and second time
            derivatives (rad/s, rad/s^2); 0-d arrays for scalar ``t``.

        Raises
        ------
        ValueError
            If ``t`` is not numeric, finite, scalar or 1-D, or lies outside
            ``[t0, tf]``.

        Examples
        --------
        >>> traj = circle_trajectory(0.1, (0.0, 0.5, 0.2), 0.0, 10.0)
        >>> th, thd, thdd = traj.parameter([0.0, 5.0])
        >>> np.round(th / np.pi, 12).tolist(), bool(np.isclose(thd[1], 3 * 2 * np.pi / 20))
        ([0.0, 1.0], True)
        """
        th, thd, thdd = self.timing.evaluate(t)
        return th[..., 0], thd[..., 0], thdd[..., 0]

    def _curves(self, th, which):
        th1 = np.atleast_1d(th)
        out = []
        for f in which:
            name = {id(self.curve): "curve", id(self.dcurve): "dcurve", id(self.ddcurve): "ddcurve"}.get(id(f), "curve")
            o = _validate.array(f(th1), name)
            if o.shape != (th1.size, self.n_axes):
                raise ValueError(f"{name} must map theta (N,) to (N, {self.n_axes}); for N = {th1.size} it gave shape {o.shape}")
            if not np.isfinite(o).all():
                k = int(np.argwhere(~np.isfinite(o))[0][0])
                raise ValueError(f"{name} is not finite at theta = {float(th1[k]):g} (time sample {k}): {o[k].tolist()}")
            out.append(o)
        return [o if np.ndim(th) else o[0] for o in out]

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Positions ``(len(t), n_axes)``, or ``(n_axes,)`` for scalar ``t``."""
        th, _, _ = self.parameter(t)
        return self._curves(th, (self.curve,))[0]

    def evaluate(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(position, velocity, acceleration)`` at ``t`` by the chain rule, each ``(len(t), n_axes)``.

        ``x = C(theta)``, ``xd = C'(theta) thetad``,
        ``xdd = C''(theta) thetad^2 + C'(theta) thetadd`` (paper Sec. VII).

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[t0, tf]``.

        Returns
        -------
        position, velocity, acceleration : numpy.ndarray, shape (N, n_axes)
            In m, m/s, m/s^2 (units of the curve); ``(n_axes,)`` each for
            scalar ``t``.

        Raises
        ------
        ValueError
            If ``t`` is not numeric, finite, scalar or 1-D, or lies outside
            ``[t0, tf]``.

        Examples
        --------
        >>> traj = circle_trajectory(0.1, (0.0, 0.5, 0.2), 0.0, 10.0)
        >>> p, v, a = traj.evaluate([0.0, 10.0])
        >>> p.shape, np.round(np.linalg.norm(v, axis=1), 12).tolist()
        ((2, 3), [0.0, 0.0])
        """
        th, thd, thdd = self.parameter(t)
        c, dc, ddc = self._curves(th, (self.curve, self.dcurve, self.ddcurve))
        thd, thdd = np.asarray(thd)[..., None], np.asarray(thdd)[..., None]
        return c, dc * thd, ddc * thd**2 + dc * thdd


def path_trajectory(
    curve: Callable[[np.ndarray], npt.ArrayLike],
    dcurve: Callable[[np.ndarray], npt.ArrayLike],
    ddcurve: Callable[[np.ndarray], npt.ArrayLike],
    timing: Trajectory,
    method: str = "path",
) -> PathTrajectory:
    """Compose a curve ``C(theta)`` with a timing ``theta(t)`` (paper Sec. VII).

    Parameters
    ----------
    curve, dcurve, ddcurve : callable
        ``theta (N,) -> (N, n_axes)``: the curve (m) and its first and second
        derivatives with respect to the parameter (m/rad, m/rad^2 for an angle).
    timing : Trajectory
        A one-axis trajectory ``theta(t)`` (e.g. :func:`armtraj.cubic` on one axis).
    method : str
        A label, kept on the result.

    Returns
    -------
    PathTrajectory
        ``x(t) = curve(timing(t))`` on ``[timing.t0, timing.tf]`` (s), with
        ``n_axes`` the width of the curve's points.

    Raises
    ------
    ValueError
        If a curve is not callable, ``timing`` is not a one-axis Trajectory,
        or the three curves do not give finite arrays of one shape ``(N, n)``.

    Examples
    --------
    >>> line = path_trajectory(lambda s: np.stack([s, 2 * s], -1), lambda s: np.stack([1 + 0 * s, 2 + 0 * s], -1),
    ...                        lambda s: np.zeros((len(s), 2)), cubic([0.0], [1.0], tf=1.0))
    >>> p, v, a = line.evaluate([0.5])
    >>> p.tolist(), v.tolist()
    ([[0.5, 1.0]], [[1.5, 3.0]])
    """
    for name, f in (("curve", curve), ("dcurve", dcurve), ("ddcurve", ddcurve)):
        if not callable(f):
            raise ValueError(f"{name} must be a callable theta (N,) -> (N, n_axes), got {type(f).__name__}")
    if not isinstance(timing, Trajectory) or timing.n_axes != 1:
        got = f"{timing.n_axes} axes" if isinstance(timing, Trajectory) else type(timing).__name__
        raise ValueError(f"timing must be a one-axis armtraj.Trajectory theta(t), got {got}")
    probe = timing(np.array([timing.t0, timing.tf]))[:, 0]
    shapes = []
    for name, f in (("curve", curve), ("dcurve", dcurve), ("ddcurve", ddcurve)):
        out = _validate.array(f(probe), name)  # (text, booleans, None: refused naming the curve)
        if out.ndim != 2 or out.shape[0] != 2:
            raise ValueError(f"{name} must map theta (N,) to (N, n_axes); for N = 2 it gave shape {out.shape}")
        _validate.finite(out, name)
        shapes.append(out.shape)
    if len(set(shapes)) != 1:
        raise ValueError(f"curve, dcurve and ddcurve must give the same shape, got {shapes}")
    return PathTrajectory(curve, dcurve, ddcurve, timing, shapes[0][1], method)


@lru_cache(maxsize=None)
def _circle_numeric():
    """``C``, ``dC/dtheta``, ``d2C/dtheta2`` of :func:`armtraj.symbolic.via.circle_curve`, lambdified (disk-cached)."""

    def build(k):
        def derive():
            from .symbolic import via as SV  # SymPy only on a cache miss

            sol = SV.circle_curve()
            return sol["symbols"], list(sol[k])

        return derive

    return tuple(cached_entries(f"path.circle.{k}", build(k), (3,)) for k in ("curve", "d1", "d2"))


def circle(
    radius: float, center: npt.ArrayLike = (0.0, 0.5, 0.2)
) -> tuple[Callable[[npt.ArrayLike], np.ndarray], Callable[[npt.ArrayLike], np.ndarray],
           Callable[[npt.ArrayLike], np.ndarray]]:
    """The paper's circle in the x-z plane (Sec. VII) and its parameter derivatives.

    ``C(theta) = (c_x + r cos theta, c_y, c_z + r sin theta)``; the paper has
    ``r = 0.1`` m and centre ``(0, 0.5, 0.2)`` m. Lambdified from
    :func:`armtraj.symbolic.via.circle_curve`.

    Parameters
    ----------
    radius : float
        Radius ``r`` (m), > 0.
    center : array_like, shape (3,)
        Centre ``(c_x, c_y, c_z)`` (m).

    Returns
    -------
    (curve, dcurve, ddcurve)
        Each ``theta (N,) -> (N, 3)`` (m, m/rad, m/rad^2), ``theta`` in rad.

    Raises
    ------
    ValueError
        If ``radius`` is not a finite number > 0 or ``center`` is not one
        finite point of shape ``(3,)``.

    Examples
    --------
    >>> c, dc, ddc = circle(0.1)
    >>> np.round(c(np.array([0.0, np.pi / 2])), 12).tolist()
    [[0.1, 0.5, 0.2], [0.0, 0.5, 0.3]]
    """
    r = _validate.positive(radius, "radius")
    ctr = _validate.as_vectors(center, "center")
    if ctr.shape != (3,):
        raise ValueError(f"center must be one point of shape (3,) (m), got shape {ctr.shape}")
    funcs = _circle_numeric()

    def bind(f):
        return lambda theta: f(np.asarray(theta, dtype=float), r, *ctr)

    return tuple(bind(f) for f in funcs)


def circle_trajectory(radius: float, center: npt.ArrayLike, t0: float, tf: float, theta0: float = 0.0,
                      thetaf: float = 2 * np.pi) -> PathTrajectory:
    """The circle timed by a rest-to-rest cubic ``theta(t)`` from ``theta0`` to ``thetaf`` (paper Sec. VII).

    The paper's constraints: ``theta(t0) = theta0``, ``theta(tf) = thetaf``,
    zero angular velocity at both ends, hence a cubic (:func:`armtraj.cubic`
    on one axis).

    Parameters
    ----------
    radius : float
        Radius (m), > 0.
    center : array_like, shape (3,)
        Centre of the circle (m).
    t0, tf : float
        Start and end times (s), ``tf > t0``.
    theta0, thetaf : float
        Start and end angles (rad).

    Returns
    -------
    PathTrajectory
        Positions on the circle ``(N, 3)`` (m), ``method="circle"``; its
        ``timing`` is the cubic ``theta(t)``.

    Raises
    ------
    ValueError
        If ``radius`` is not > 0, ``center`` is not ``(3,)``, ``tf <= t0``, or
        a value is not finite.

    Examples
    --------
    At mid-time the cubic's angular rate peaks at ``3 (thetaf - theta0) / (2 (tf - t0))``,
    so the speed is ``r`` times that, ``0.1 * 3 * 2 pi / 20 = 0.03 pi`` m/s:

    >>> traj = circle_trajectory(0.1, (0.0, 0.5, 0.2), 0.0, 10.0)
    >>> p, v, a = traj.evaluate([0.0, 5.0, 10.0])
    >>> np.round(np.linalg.norm(v, axis=1), 6).tolist(), round(0.03 * np.pi, 6)
    ([0.0, 0.094248, 0.0], 0.094248)
    """
    theta0, thetaf = _validate.scalar(theta0, "theta0"), _validate.scalar(thetaf, "thetaf")  # (not "p0", "pf")
    radius = _validate.positive(radius, "radius")
    t0, tf = _validate.time_span(t0, tf)
    rate = 1.5 * abs(thetaf - theta0) / (tf - t0)  # the cubic's peak rate; its peak rate of change 4 rate / T
    if not radius * max(rate * rate, 4 * rate / (tf - t0)) < 1e307:
        raise ValueError(
            f"circle_trajectory: turning thetaf - theta0 = {thetaf - theta0:.3g} rad in {tf - t0:.3g} s on a "
            f"radius of {radius:.3g} m gives accelerations beyond the float range; give fewer turns or a longer time"
        )
    return path_trajectory(*circle(radius, center), cubic([theta0], [thetaf], tf=tf, t0=t0), method="circle")
