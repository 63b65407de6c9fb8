"""Piecewise-polynomial trajectories: the one result type of every generator, and joining them.

A :class:`Trajectory` is a sequence of contiguous :class:`Segment` pieces, one
polynomial per axis on each, and an :class:`armtraj.interfaces.TrajectoryLike`:
sampling at a control rate (``at_rate``, giving :class:`armtraj.Samples`, which
write CSV and the ROS ``trajectory_msgs/JointTrajectory`` layout), plotting and
the short repr come from that interface; this module adds what a polynomial
knows exactly: positions, velocities, accelerations and jerk at any times, the
conversion to and from :class:`scipy.interpolate.PPoly` (exact), and
:func:`concatenate`, which joins any mix of motions.

Internally the pieces are one array of local coefficients
``(n_segments, n_axes, degree + 1)`` (highest power first, in
``tau = t - t_start``) and the breakpoints; :attr:`Trajectory.segments`
builds the :class:`Segment` objects (with the absolute-time coefficients the
paper prints) only when asked, and a one-piece motion's breakpoint array too,
so planning stays cheap. Evaluation is cheap from the first call: a few samples
are two matrix products with one table of the powers of ``tau`` (no tables to
build), many samples run Horner's rule in place piece by piece over derivative
tables built once; the arithmetic of both lives in :mod:`armtraj._polynomial`.
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Sequence

import numpy as np
import numpy.typing as npt

from . import _validate
from ._polynomial import derivative_tables, horner_pieces, pad, power_sum, shift_coeffs
from ._polynomial import stretched  # noqa: F401 (still armtraj.trajectory.stretched)
from ._validate import FLOAT64
from .interfaces import MAX_SAMPLES  # noqa: F401 (still armtraj.trajectory.MAX_SAMPLES)
from .interfaces import FIT_RTOL, TrajectoryLike
from .samples import Samples

if TYPE_CHECKING:  # pragma: no cover
    from scipy.interpolate import PPoly

__all__ = ["Segment", "Trajectory", "Samples", "concatenate", "as_pieces", "shift_coeffs", "piecewise"]

#: Relative slack (of the duration) allowed when evaluating at the end times.
TIME_TOL = 1e-9
#: Most a piece may change length (relative) when :func:`concatenate` moves it to a later start time.
_REGRID_RTOL = 1e-6
_EPS = np.finfo(float).eps


def _coefficient_array(value, name) -> np.ndarray:
    c = _validate.array(value, name)
    if c.ndim == 1:
        c = c[None, :]
    if c.ndim != 2 or c.shape[0] < 1 or c.shape[1] < 1:
        raise ValueError(f"{name} must have shape (n_axes, degree + 1) with both >= 1, got shape {np.shape(value)}")
    return _validate.finite(c, name)


@dataclass(frozen=True, eq=False)
class Segment:
    """One polynomial piece for all axes on ``[t_start, t_end]``.

    ``coeffs`` is ``(n_axes, degree + 1)``, highest power first, in absolute
    time ``t`` (the form the paper prints); ``local`` is the same polynomial in
    ``tau = t - t_start``, which is what :class:`Trajectory` evaluates. Give
    ``coeffs`` alone and ``local`` is derived; give both and they must have the
    same shape (they are not cross-checked: :meth:`from_relative` computes both
    from one polynomial).
    """

    t_start: float
    t_end: float
    coeffs: np.ndarray
    local: np.ndarray = field(default=None, repr=False)

    def __post_init__(self):
        t_start = _validate.scalar(self.t_start, "t_start")
        t_end = _validate.scalar(self.t_end, "t_end")
        if not t_end > t_start:
            raise ValueError(f"a segment needs t_end > t_start, got t_start = {t_start!r} s, t_end = {t_end!r} s")
        coeffs = _coefficient_array(self.coeffs, "coeffs")
        object.__setattr__(self, "t_start", t_start)
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "coeffs", coeffs)
        if self.local is None:  # given in absolute time only: derive the local form
            local = shift_coeffs(coeffs, t_start)
            if not np.isfinite(local).all():
                raise ValueError(
                    f"coeffs of degree {coeffs.shape[1] - 1} overflow when moved to t_start = {t_start:g} s; "
                    f"give the local form too (Segment.from_relative)"
                )
        else:
            local = _coefficient_array(self.local, "local")
            if local.shape != coeffs.shape:
                raise ValueError(f"local must have the shape of coeffs {coeffs.shape}, got {local.shape}")
        object.__setattr__(self, "local", local)

    @classmethod
    def from_relative(cls, t_start: float, t_end: float, rel: npt.ArrayLike, origin: float) -> "Segment":
        """Build a segment from coefficients in ``r = t - origin`` (highest power first).

        Parameters
        ----------
        t_start, t_end : float
            The segment's time span (s), ``t_end > t_start``.
        rel : array_like, shape (n_axes, degree + 1)
            Coefficients in ``r = t - origin``, highest power first.
        origin : float
            The time (s) the coefficients are measured from.

        Returns
        -------
        Segment
            With ``coeffs`` in absolute time and ``local`` in ``t - t_start``.

        Examples
        --------
        >>> seg = Segment.from_relative(1.0, 2.0, [[1.0, 0.0]], origin=1.0)   # t - 1
        >>> seg.coeffs.tolist(), seg.local.tolist()
        ([[1.0, -1.0]], [[1.0, 0.0]])
        """
        rel = _coefficient_array(rel, "rel")
        origin = _validate.scalar(origin, "origin")
        t_start = _validate.scalar(t_start, "t_start")
        return cls(t_start, t_end, shift_coeffs(rel, -origin), shift_coeffs(rel, t_start - origin))

    @property
    def degree(self) -> int:
        return self.coeffs.shape[-1] - 1

    @property
    def duration(self) -> float:
        """``t_end - t_start`` (s)."""
        return self.t_end - self.t_start


def _power_span(width: int) -> float:
    """The longest span (s) over which every power ``tau^k`` of a piece of ``width`` coefficients stays below 1e300;
    beyond it the power sums would overflow (``inf * 0``: a NaN) where Horner's rule does not."""
    return _POWER_SPANS[width] if width < len(_POWER_SPANS) else 10.0 ** (300 / (width - 1))


_POWER_SPANS = (math.inf, math.inf) + tuple(10.0 ** (300 / (w - 1)) for w in range(2, 32))

#: Samples :meth:`Trajectory.evaluate` takes by power sums (:func:`armtraj._polynomial.power_sum`): up to
#: ``_FEW``, or up to ``_PER_PIECE`` per piece; more go by Horner's rule piece by piece, where the per-call cost (a
#: dozen array operations per piece) no longer matters and the per-sample cost does.
_FEW, _PER_PIECE = 48, 24


class Trajectory(TrajectoryLike):
    """A piecewise-polynomial trajectory ``p(t)`` of ``n_axes`` axes (a :class:`armtraj.interfaces.TrajectoryLike`).

    ``traj(t)`` gives positions ``(len(t), n_axes)`` (``(n_axes,)`` for scalar
    ``t``); :meth:`evaluate` gives ``(position, velocity, acceleration)``.
    Units are those of the points (m or rad) and seconds.
    ``method`` names the generator; ``info`` holds its parameters
    (e.g. ``blend_time`` for LSPB).

    Parameters
    ----------
    segments : sequence of Segment
        Contiguous pieces (each starts where the previous one ends, exactly),
        all with the same number of axes; degrees may differ.
    method : str
        Name of the generator.
    info : dict, optional
        The generator's parameters and results.

    >>> from armtraj import cubic
    >>> traj = cubic([0.0], [1.0], tf=2.0)
    >>> traj.segments[0].coeffs
    array([[-0.25,  0.75,  0.  ,  0.  ]])
    >>> p, v, a = traj.evaluate([0.0, 1.0, 2.0])
    >>> p[:, 0].tolist(), v[:, 0].tolist()
    ([0.0, 0.5, 1.0], [0.0, 0.75, 0.0])
    """

    __slots__ = ("method", "info", "_knots", "_ends", "_coef", "_widths", "_segments", "_tables")

    def __init__(self, segments: Sequence[Segment], method: str = "piecewise", info: dict | None = None):
        if isinstance(segments, Segment):
            segments = (segments,)
        if not isinstance(segments, (tuple, list)):
            raise ValueError(f"segments must be a tuple or list of Segment, got {type(segments).__name__}")
        if not segments:
            raise ValueError("a trajectory needs at least one segment")
        for k, s in enumerate(segments):
            if not isinstance(s, Segment):
                raise ValueError(f"segments[{k}] must be a Segment, got {type(s).__name__}")
        n = segments[0].local.shape[0]
        for k, s in enumerate(segments):
            if s.local.shape[0] != n:
                raise ValueError(f"every segment must have {n} axes (as segments[0]), segments[{k}] has {s.local.shape[0]}")
        for k, (prev, nxt) in enumerate(zip(segments, segments[1:])):
            if nxt.t_start != prev.t_end:
                raise ValueError(
                    f"segments must be contiguous: segments[{k}] ends at {prev.t_end!r} s but segments[{k + 1}] "
                    f"starts at {nxt.t_start!r} s"
                )
        breaks = np.array([s.t_start for s in segments] + [segments[-1].t_end])
        widths = tuple(s.local.shape[1] for s in segments)
        self._init(breaks, pad([s.local for s in segments]), method, info, tuple(segments), widths)

    def _init(self, breaks, coef, method, info, segments=None, widths=None):
        if not isinstance(method, str):
            raise ValueError(f"method must be a string, got {type(method).__name__}")
        if info is not None and not isinstance(info, dict):
            raise ValueError(f"info must be a dict or None, got {type(info).__name__}")
        self.method = method
        self.info = {} if info is None else info
        self._knots = breaks
        self._ends = (float(breaks[0]), float(breaks[-1]))  # t0, tf as Python floats (span checks, t0, tf)
        self._coef = coef
        self._widths = widths  # each segment's own degree + 1 (None: the array's width for all)
        self._segments = segments
        self._tables = None

    @classmethod
    def _from_local(
        cls, breaks, coef, method: str, info: dict | None = None, finite: bool = False, widths=None
    ) -> "Trajectory":
        """The generators' fast path: breakpoints ``(K + 1,)`` (array or list) and local coefficients ``(K, n_axes, d + 1)``.

        Checks what a generator can get wrong on extreme inputs: finite
        coefficients (an overflow is an error, never a NaN trajectory) and
        breakpoints that strictly increase (a piece too short to resolve next
        to its start time would otherwise vanish). Inputs are taken, not copied;
        ``finite=True`` says the caller has checked the coefficients already;
        ``widths`` (one per segment) keeps each segment's own degree + 1.
        """
        if type(method) is not str:  # (a generator's own name, or the user's label)
            raise ValueError(f"method must be a string (a label for the motion), got {type(method).__name__} {method!r:.40}")
        if not finite and not np.isfinite(coef).all():
            raise ValueError(
                f"{method}: the polynomial coefficients overflow for these inputs (a value beyond the float "
                f"range); rescale the problem (other length or time units)"
            )
        if type(breaks) is list:  # a few Python floats: compare without numpy
            ends = (float(breaks[0]), float(breaks[-1]))
            if len(breaks) == 2:  # one piece: the breakpoints' array is made when asked for (_breaks)
                ok, breaks = ends[0] < ends[1], None
            else:
                ok = all(map(operator.lt, breaks, breaks[1:]))
                breaks = np.array(breaks)
        else:
            ok = bool((breaks[1:] > breaks[:-1]).all())
            ends = (float(breaks[0]), float(breaks[-1]))
        if not ok:
            breaks = np.array(ends) if breaks is None else breaks
            k = int(np.flatnonzero(~(breaks[1:] > breaks[:-1]))[0])
            raise ValueError(
                f"{method}: piece {k} would be shorter than the floating-point resolution of its start time "
                f"({breaks[k]!r} s); the durations of this problem differ by more than float precision allows"
            )
        self = cls.__new__(cls)
        self.method, self.info = method, {} if info is None else info
        self._knots, self._ends, self._coef, self._widths = breaks, ends, coef, widths
        self._segments = self._tables = None
        return self

    # --- the pieces ---
    @property
    def segments(self) -> tuple[Segment, ...]:
        """The pieces, each with coefficients in absolute time and in local time.

        Each segment keeps the degree its generator gave it (an LSPB's linear
        piece is written as a quadratic with a zero leading coefficient, as the
        paper prints it).
        """
        if self._segments is None:
            segs = []
            width = self._coef.shape[2]
            for k in range(self._coef.shape[0]):
                w = width if self._widths is None else self._widths[k]
                local = np.ascontiguousarray(self._coef[k][:, width - w :])
                a, b = float(self._breaks[k]), float(self._breaks[k + 1])
                absolute = shift_coeffs(local, -a)
                if not np.isfinite(absolute).all():
                    raise ValueError(
                        f"segment {k}: its coefficients in absolute time overflow at t_start = {a:g} s (degree "
                        f"{local.shape[1] - 1}); evaluate the trajectory instead, which uses the local form"
                    )
                segs.append(Segment(a, b, absolute, local))
            self._segments = tuple(segs)
        return self._segments

    @property
    def _breaks(self) -> np.ndarray:
        """``[t0, t_1, ..., tf]`` (the array itself, not a copy: :attr:`breakpoints` is the public one)."""
        if self._knots is None:
            self._knots = np.array(self._ends)
        return self._knots

    @property
    def t0(self) -> float:
        """Start time (s)."""
        return self._ends[0]

    @property
    def tf(self) -> float:
        """End time (s)."""
        return self._ends[1]

    @property
    def n_axes(self) -> int:
        """Number of axes."""
        return self._coef.shape[1]

    @property
    def degree(self) -> int:
        """Highest polynomial degree over the pieces."""
        return self._coef.shape[2] - 1

    @property
    def breakpoints(self) -> np.ndarray:
        """``[t0, t_1, ..., tf]``: where the segments meet."""
        return self._breaks.copy()

    def __repr__(self) -> str:
        return (
            f"Trajectory(method={self.method!r}, n_axes={self.n_axes}, t0={self.t0:g}, tf={self.tf:g}, "
            f"segments={self._coef.shape[0]}, degree={self.degree})"
        )

    # --- evaluation ---
    def _derivative_tables(self) -> tuple[np.ndarray, ...]:
        """Per order (position and its first three derivatives): the pieces' local coefficients ``(K, n_axes, w_r)``
        (:func:`armtraj._polynomial.derivative_tables`), built once, on the first evaluation at many samples."""
        if self._tables is None:
            self._tables = derivative_tables(self._coef)
        return self._tables

    def _times(self, t):
        """``(t, is_sorted)`` for a float array ``t`` (1-D), after checking finiteness and the time span."""
        # sorted times (the usual case) need no full passes: a NaN anywhere breaks the
        # ordering test, and an inf can only sit at an end
        is_sorted = t.size > 1 and bool((t[1:] >= t[:-1]).all())
        if t.size:
            if is_sorted:
                lo, hi = float(t[0]), float(t[-1])
            else:
                _validate.finite(t, "t")
                lo, hi = float(t.min()), float(t.max())
            self._check_span(lo, hi, t)
        return t, is_sorted

    def _check_span(self, lo, hi, t):
        """``ValueError`` unless ``lo`` and ``hi`` (the extremes of ``t``; NaN if ``t`` has one) are finite and in
        ``[t0, tf]`` up to the relative slack ``TIME_TOL`` of the duration and the rounding of the times."""
        t0, tf = self._ends
        if t0 <= lo and hi <= tf:  # the usual case: within the span itself (a NaN is not)
            return
        if not (math.isfinite(lo) and math.isfinite(hi)):
            _validate.finite(t, "t")
        slack = TIME_TOL * (tf - t0) + 4 * _EPS * max(abs(t0), abs(tf))
        if lo < t0 - slack or hi > tf + slack:
            raise ValueError(f"t must lie in [t0, tf] = [{t0:g}, {tf:g}] s, got values in [{lo:g}, {hi:g}] s")

    def _eval(self, t, which):
        """Derivatives ``which`` (``(0, 1, 2)`` or one order of 0 to 3) at ``t``: a tuple of ``(N, n_axes)`` arrays.

        Few samples (a first look at a new trajectory, a scalar time; up to
        ``_FEW``, or ``_PER_PIECE`` per piece): every order at once as one
        matrix product with the powers of ``tau``
        (:func:`armtraj._polynomial.power_sum`), no derivative tables. More:
        Horner's rule in place piece by piece over derivative tables built
        once (:func:`armtraj._polynomial.horner_pieces`).
        """
        if type(t) is not np.ndarray or t.dtype is not FLOAT64:
            t = _validate.array(t, "t")
        ndim, size = t.ndim, t.size
        if ndim > 1:
            raise ValueError(f"t must be a scalar or 1-D, got shape {t.shape}")
        K, _, width = self._coef.shape
        if (size <= _FEW or size <= _PER_PIECE * K) and self._ends[1] - self._ends[0] < _power_span(width):
            t1 = t if ndim else t.reshape(1)
            if size:  # a few Python floats: their extremes without numpy calls (a NaN or inf makes the sum one)
                values = t1.tolist()
                if not math.isfinite(sum(values)):
                    _validate.finite(t1, "t")
                lo, hi = min(values), max(values)
                t0, tf = self._ends
                if not (t0 <= lo and hi <= tf):  # (the usual case needs no slack)
                    self._check_span(lo, hi, t1)
            # every order from one product shape for every call: traj(t) is evaluate(t)[0] to the bit
            out = power_sum(self._coef, self._ends if self._knots is None else self._knots, t1)
            if ndim == 0:
                out = out[0]
                return (out[0], out[1], out[2]) if len(which) == 3 else (out[which[0]],)
            return (out[:, 0], out[:, 1], out[:, 2]) if len(which) == 3 else (out[:, which[0]],)
        t, is_sorted = self._times(t if ndim else t.reshape(1))  # (a scalar here: a span too long for power sums)
        out = horner_pieces(self._derivative_tables()[which[0] : which[-1] + 1], self._breaks[:-1], t, is_sorted)
        return tuple([o.T for o in out]) if ndim else tuple([o.T[0] for o in out])

    def __call__(self, t: npt.ArrayLike) -> np.ndarray:
        """Positions at times ``t`` (s): ``(len(t), n_axes)``, or ``(n_axes,)`` for scalar ``t``."""
        return self._eval(t, (0,))[0]

    def evaluate(self, t: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at times ``t``.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[t0, tf]`` (a relative slack of ``TIME_TOL`` of the
            duration is allowed at the ends); any order; a time outside is a
            ``ValueError``, never a clipped or extrapolated value.

        Returns
        -------
        tuple of ndarray
            ``(p, v, a)``, each ``(N, n_axes)`` (``(n_axes,)`` for scalar ``t``):
            units, units/s, units/s^2. At a segment joint the later segment's
            value is taken. Few times (up to 48, or 24 per segment) are
            evaluated as power sums (unless a power of the span would leave the
            float range), more by Horner's rule: the two agree to
            rounding (a few ulps of the values' size), and ``traj(t)`` is
            ``evaluate(t)[0]`` exactly.
        """
        return self._eval(t, (0, 1, 2))

    def jerk(self, t: npt.ArrayLike) -> np.ndarray:
        """Third derivative at times ``t``, one-sided at the segment joints.

        Parameters
        ----------
        t : float or array_like, shape (N,)
            Times (s) in ``[t0, tf]``.

        Returns
        -------
        ndarray, shape (N, n_axes)
            Jerk (units/s^3).
        """
        return self._eval(t, (3,))[0]

    # --- the ecosystem ---
    def to_ppoly(self, rtol: float = FIT_RTOL) -> "PPoly":
        """The same piecewise polynomial as a :class:`scipy.interpolate.PPoly`: exact, not a fit.

        Parameters
        ----------
        rtol : float
            Accepted for the :class:`~armtraj.interfaces.TrajectoryLike`
            interface (> 0) and not needed: the pieces are the trajectory's own.

        Returns
        -------
        scipy.interpolate.PPoly
            ``c`` of shape ``(degree + 1, n_segments, n_axes)`` (highest power
            first, local to each breakpoint), ``x`` the breakpoints (s),
            ``extrapolate=False`` (NaN outside ``[t0, tf]``, as scipy does).
            ``pp(t)`` equals ``traj(t)`` at every ``t`` in ``[t0, tf]`` (both
            evaluate the same local coefficients); ``pp.derivative()`` gives the
            velocity. ``pp.exact`` is ``True`` and ``pp.fit_error`` ``0.0``.

        >>> from armtraj import cubic
        >>> traj = cubic([0.0, 1.0], [1.0, -1.0], tf=2.0)
        >>> pp = traj.to_ppoly()
        >>> pp.c.shape, bool(np.allclose(pp(0.5), traj(0.5))), pp.exact
        ((4, 1, 2), True, True)
        """
        from scipy.interpolate import PPoly

        _validate.positive(rtol, "rtol")
        pp = PPoly(np.moveaxis(self._coef, 2, 0).copy(), self._breaks.copy(), extrapolate=False)
        pp.exact, pp.fit_error = True, 0.0
        return pp

    @classmethod
    def from_ppoly(cls, pp: "PPoly", method: str = "ppoly") -> "Trajectory":
        """A trajectory from a :class:`scipy.interpolate.PPoly` (a ``CubicSpline`` is one).

        Parameters
        ----------
        pp : scipy.interpolate.PPoly
            ``pp.c`` of shape ``(degree + 1, n_intervals)`` (one axis) or
            ``(degree + 1, n_intervals, n_axes)``, finite; ``pp.x`` strictly
            increasing breakpoints (s); interpolation along axis 0. A ``BPoly``
            must be converted first (``PPoly.from_bernstein_basis``).
        method : str
            Name recorded in the result.

        Returns
        -------
        Trajectory
            The same values at every ``t`` in ``[pp.x[0], pp.x[-1]]``.

        >>> from scipy.interpolate import CubicSpline
        >>> cs = CubicSpline([0.0, 1.0, 3.0], [[0.0, 1.0], [1.0, 0.0], [0.0, 2.0]], bc_type="clamped")
        >>> traj = Trajectory.from_ppoly(cs)
        >>> traj.n_axes, len(traj.segments), bool(np.allclose(traj(2.0), cs(2.0)))
        (2, 2, True)
        """
        c = getattr(pp, "c", None)
        x = getattr(pp, "x", None)
        if c is None or x is None or not hasattr(pp, "axis"):
            raise ValueError(f"pp must be a scipy.interpolate.PPoly (with .c and .x), got {type(pp).__name__}")
        if type(pp).__name__ == "BPoly":
            raise ValueError("pp is a BPoly (Bernstein basis); convert it first: PPoly.from_bernstein_basis(pp)")
        if getattr(pp, "axis", 0) != 0:
            raise ValueError(f"pp must interpolate along axis 0, got axis={pp.axis}")
        c = _validate.finite(_validate.array(c, "pp.c"), "pp.c")
        x = _validate.finite(_validate.array(x, "pp.x"), "pp.x")
        if c.ndim == 2:
            c = c[:, :, None]
        if c.ndim != 3 or c.shape[1] != x.size - 1 or c.shape[1] < 1:
            raise ValueError(
                f"pp.c must be (degree + 1, n_intervals) or (degree + 1, n_intervals, n_axes) with n_intervals = "
                f"len(pp.x) - 1 >= 1, got c of shape {np.shape(pp.c)} and x of length {x.size}"
            )
        if not (x[1:] > x[:-1]).all():
            raise ValueError("pp.x must strictly increase (a PPoly with decreasing or repeated breakpoints is not a trajectory in time)")
        return cls._from_local(x.copy(), np.ascontiguousarray(np.moveaxis(c, 0, 2)), method, {})


def piecewise(pieces: Sequence[tuple], method: str = "piecewise", info: dict | None = None) -> Trajectory:
    """A trajectory from pieces given in relative time.

    Parameters
    ----------
    pieces : sequence of tuple
        ``(t_start, t_end, rel_coeffs, origin)`` per segment, as
        :meth:`Segment.from_relative` takes them, contiguous.
    method : str
        Name recorded in the result.
    info : dict, optional
        The generator's parameters.

    Returns
    -------
    Trajectory
    """
    if isinstance(pieces, (str, bytes)) or not isinstance(pieces, (list, tuple)) or not pieces:
        raise ValueError(
            f"pieces must be a non-empty list of (t_start, t_end, rel_coeffs, origin) tuples, got {pieces!r:.80}"
        )
    for k, p in enumerate(pieces):
        if not isinstance(p, (list, tuple)) or len(p) != 4:
            raise ValueError(f"pieces[{k}] must be a tuple (t_start, t_end, rel_coeffs, origin), got {p!r:.80}")
    return Trajectory(tuple(Segment.from_relative(*p) for p in pieces), method, dict(info or {}))


# --- joining --------------------------------------------------------------------------------


def concatenate(trajectories: Sequence[TrajectoryLike], rtol: float = 1e-9) -> Trajectory:
    """Join motions end to start: each one is shifted in time to begin where the previous one ends.

    Any mix of :class:`~armtraj.interfaces.TrajectoryLike` motions joins: a
    :class:`Trajectory` goes in with its own pieces; any other motion (a
    :class:`armtraj.PathTrajectory`, a pose path's coordinates, a time-optimal
    motion, ...) goes in through its :meth:`~armtraj.interfaces.TrajectoryLike.to_ppoly`,
    exact where the motion knows its polynomial pieces, else a quintic fit
    whose error it states (``info["fit_errors"]``).

    Parameters
    ----------
    trajectories : sequence of TrajectoryLike
        At least one, all with the same number of axes.
    rtol : float
        Relative tolerance of the joints. At each joint, the position gap
        ``|b(b.t0) - a(a.tf)|`` must not exceed ``rtol`` times the size of the
        motion (the largest ``|position|`` at any breakpoint of the two), and the
        velocity jump must not exceed ``rtol`` times the larger of the peak
        breakpoint velocity and size / duration. Acceleration may jump (LSPB
        pieces do).

    Returns
    -------
    Trajectory
        ``method="concatenated"``; ``info["parts"]`` holds the methods,
        ``info["joints"]`` the times (s) where the parts meet and
        ``info["fit_errors"]`` per part ``0.0`` where its pieces went in
        exactly, else the fit's largest position error (units) of a part that
        went in through a fitted ``to_ppoly()``.

    Raises
    ------
    ValueError
        Where a gap or a velocity jump exceeds the tolerance (naming the joint
        and the sizes), an element is not a TrajectoryLike, or a part's pieces
        would change length by more than ``1e-6`` of themselves on the float
        grid of the later times it is moved to.

    >>> from armtraj import cubic
    >>> a = cubic([0.0], [1.0], tf=1.0)
    >>> b = cubic([1.0], [0.0], tf=2.0)
    >>> ab = concatenate([a, b])
    >>> ab.tf, ab.info["joints"], ab.info["fit_errors"]
    (3.0, [1.0], [0.0, 0.0])
    """
    if isinstance(trajectories, TrajectoryLike) or not isinstance(trajectories, (list, tuple)):
        raise ValueError(
            f"trajectories must be a list or tuple of trajectories (TrajectoryLike), got {type(trajectories).__name__}"
        )
    if not trajectories:
        raise ValueError("trajectories must hold at least one trajectory, got an empty sequence")
    for k, tr in enumerate(trajectories):
        if not isinstance(tr, TrajectoryLike):
            raise ValueError(
                f"trajectories[{k}] must be a trajectory (an armtraj.interfaces.TrajectoryLike: Trajectory, "
                f"PathTrajectory, PosePath, TimeOptimal, ...), got {type(tr).__name__}"
            )
    methods = [tr.method for tr in trajectories]
    trajectories, fit_errors = zip(*(as_pieces(tr) for tr in trajectories))
    rtol = _validate.scalar(rtol, "rtol")
    if rtol < 0:
        raise ValueError(f"rtol must be >= 0, got {rtol}")
    n = trajectories[0].n_axes
    for k, tr in enumerate(trajectories):
        if tr.n_axes != n:
            raise ValueError(f"every trajectory must have {n} axes (as trajectories[0]), trajectories[{k}] has {tr.n_axes}")
    width = max(tr.degree for tr in trajectories) + 1
    breaks = [trajectories[0]._breaks]
    coefs = [trajectories[0]._coef]
    joints = []
    end = trajectories[0].tf
    for k, (a, b) in enumerate(zip(trajectories, trajectories[1:])):
        pa, va, _ = a.evaluate(a.tf)
        pb, vb, _ = b.evaluate(b.t0)
        size = max(float(np.abs(a(a._breaks)).max()), float(np.abs(b(b._breaks)).max()))
        vpeak = max(float(np.abs(a.evaluate(a._breaks)[1]).max()), float(np.abs(b.evaluate(b._breaks)[1]).max()))
        vscale = max(vpeak, size / (a.duration + b.duration))
        gap, jump = float(np.abs(pb - pa).max()), float(np.abs(vb - va).max())
        if gap > rtol * size:
            raise ValueError(
                f"trajectories[{k + 1}] starts {gap:.3g} away from where trajectories[{k}] ends (at most "
                f"rtol * {size:.3g} = {rtol * size:.3g} allowed): join motions that meet"
            )
        if jump > rtol * vscale:
            raise ValueError(
                f"the velocity jumps by {jump:.3g} where trajectories[{k}] meets trajectories[{k + 1}] (at most "
                f"rtol * {vscale:.3g} = {rtol * vscale:.3g} allowed): end and start with the same velocity"
            )
        joints.append(end)
        shifted = b._breaks[1:] - b.t0 + end
        old = np.diff(b._breaks)
        rel = np.abs(np.diff(np.concatenate([(end,), shifted])) - old) / old
        if not rel.max() <= _REGRID_RTOL:  # its pieces do not survive the float grid of the later times
            j = int(np.argmax(rel))
            raise ValueError(
                f"trajectories[{k + 1}] cannot start at {end:g} s: its piece of {old[j]:.3g} s would change length "
                f"by {rel[j]:.1e} of itself on the float grid of times there (spacing {math.ulp(float(shifted[j])):.3g} s), "
                f"and the motion with it; join fewer or shorter motions before it, or plan it with longer pieces"
            )
        breaks.append(shifted)
        coefs.append(b._coef)
        end = float(breaks[-1][-1])
    coef = np.concatenate([np.pad(c, ((0, 0), (0, 0), (width - c.shape[2], 0))) for c in coefs])
    info = {"parts": methods, "joints": joints, "fit_errors": list(fit_errors)}
    widths = tuple(w for tr in trajectories for w in (tr._widths or (tr._coef.shape[2],) * tr._coef.shape[0]))
    return Trajectory._from_local(np.concatenate(breaks), coef, "concatenated", info, widths=widths)


def as_pieces(traj: TrajectoryLike) -> tuple[Trajectory, float]:
    """A motion as polynomial pieces in time, and how far they are from it.

    Parameters
    ----------
    traj : TrajectoryLike
        Any armtraj motion in time.

    Returns
    -------
    tuple
        ``(Trajectory, fit error)``: ``traj`` itself (0.0) if it is a
        :class:`Trajectory`, else its ``to_ppoly()`` as a Trajectory, with 0.0
        where those pieces are exact (``pp.exact``: a time-optimal motion
        along a polynomial path) and the fit's stated error otherwise.
    """
    if isinstance(traj, Trajectory):
        return traj, 0.0
    pp = traj.to_ppoly()
    if getattr(pp, "exact", False):
        return Trajectory.from_ppoly(pp, method=traj.method), 0.0
    if getattr(pp, "fit_error", None) is None:
        raise ValueError(
            f"{type(traj).__name__}.to_ppoly() says neither that it is exact (pp.exact) nor how far it is from the "
            f"motion (pp.fit_error); a TrajectoryLike's to_ppoly must state one of them"
        )
    return Trajectory.from_ppoly(pp, method=traj.method), float(pp.fit_error)
