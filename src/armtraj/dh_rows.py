"""DH rows as data: :class:`Revolute` and :class:`Prismatic`, their checks, position limits and what SymPy derives.

``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` (standard DH, Spong et al. 2006 Sec. 3.2):
a revolute row has ``theta = q + offset``, a prismatic one ``d = q + offset``; the
other entries are fixed numbers (m, rad) or SymPy expressions. :class:`armtraj.Robot`
is built from a sequence of them; :class:`TableDerivation` derives a table's frames, tool
pose and geometric Jacobian (and its rate) with :mod:`armtraj.symbolic.chain` and
:mod:`armtraj.symbolic.kinematics`, and the same as straight-line code
(:meth:`TableDerivation.program_entries`, :func:`armtraj.symbolic.chain.chain_program`), the
program :mod:`armtraj._codegen` turns into the robot's numeric functions.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import ClassVar

import numpy as np

from . import _validate
from .limits import Limits

__all__ = ["Revolute", "Prismatic", "AxisJoint", "CONVENTIONS"]

#: The DH conventions of :func:`armtraj.from_dh`: standard (Spong, the Toolbox's ``DHRobot``) and modified (Craig).
CONVENTIONS = ("standard", "modified")

#: The fields of :class:`armtraj.Limits` a robot keeps beside its rows' ``qlim``.
_RATE_FIELDS = ("vmax", "amax", "jmax", "effort")
_LIMIT_FIELDS = ("q_min", "q_max") + _RATE_FIELDS

def _is_sym(v) -> bool:
    return hasattr(v, "free_symbols") and hasattr(v, "subs")


def _entry(value, name):
    """A DH entry: a finite float, or a SymPy expression (kept exact)."""
    if _is_sym(value):
        if not value.free_symbols:
            try:
                v = float(value)
            except (TypeError, ValueError) as exc:
                raise ValueError(f"{name} must be real, got {value}") from exc
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {value}")
        return value
    if type(value) is np.ndarray and value.ndim == 0 and value.dtype.kind in "fiu":
        value = value.item()  # a 0-d array is its number
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a number (m or rad) or a SymPy expression, got {value!r}")
    v = _validate.scalar(value, name)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite, got {v}")
    return v


def _qlim(value, name):
    if value is None:
        return None
    try:
        lim = _validate.array(value, name)
    except ValueError as exc:
        raise ValueError(f"{name} must be None or (lower, upper), got {value!r}") from exc
    if lim.shape != (2,) or not np.all(np.isfinite(lim)) or not lim[0] < lim[1]:
        raise ValueError(f"{name} must be None or (lower, upper) with finite lower < upper, got {value!r}")
    return (float(lim[0]), float(lim[1]))


@dataclass(frozen=True)
class Revolute:
    """A revolute DH row: ``theta = q + offset``; ``d``, ``a`` (m) and ``alpha`` (rad) fixed.

    Entries are numbers or SymPy expressions; ``qlim = (lower, upper)`` (rad) or ``None``.

    >>> Revolute(d=0.3, alpha=-np.pi / 2)
    Revolute(d=0.3, a=0.0, alpha=-1.5707963267948966, offset=0.0, qlim=None)
    """

    d: float = 0.0
    a: float = 0.0
    alpha: float = 0.0
    offset: float = 0.0
    qlim: tuple[float, float] | None = None
    joint: ClassVar[str] = "R"

    def __post_init__(self):
        for name in ("d", "a", "alpha", "offset"):
            object.__setattr__(self, name, _entry(getattr(self, name), f"Revolute.{name}"))
        object.__setattr__(self, "qlim", _qlim(self.qlim, "Revolute.qlim"))


@dataclass(frozen=True)
class Prismatic:
    """A prismatic DH row: ``d = q + offset``; ``theta``, ``alpha`` (rad) and ``a`` (m) fixed.

    Entries are numbers or SymPy expressions; ``qlim = (lower, upper)`` (m) or ``None``.

    >>> Prismatic(theta=np.pi / 2, qlim=(0.0, 0.2)).qlim
    (0.0, 0.2)
    """

    theta: float = 0.0
    a: float = 0.0
    alpha: float = 0.0
    offset: float = 0.0
    qlim: tuple[float, float] | None = None
    joint: ClassVar[str] = "P"

    def __post_init__(self):
        for name in ("theta", "a", "alpha", "offset"):
            object.__setattr__(self, name, _entry(getattr(self, name), f"Prismatic.{name}"))
        object.__setattr__(self, "qlim", _qlim(self.qlim, "Prismatic.qlim"))


@dataclass(frozen=True)
class AxisJoint:
    """A joint about (revolute) or along (prismatic) a unit axis, after a constant origin: a URDF joint as a row.

    ``A = origin @ motion(q)``, the motion a rotation by ``q`` about ``axis``
    (Rodrigues) or a translation by ``q`` along it, both in the joint frame; the
    moved joint frame is the link's frame (:class:`armtraj.symbolic.chain.ChainJoint`).

    Parameters
    ----------
    origin : array_like, shape (4, 4)
        The joint frame in the previous link's frame at ``q = 0`` (a rigid transform, m).
    axis : array_like, shape (3,)
        Unit vector in the joint frame (normalised here; a zero axis is refused).
    joint : {"R", "P"}
        Revolute (continuous joints too) or prismatic.
    qlim : (float, float) or None
        ``(lower, upper)`` in rad or m.

    Examples
    --------
    >>> j = AxisJoint(np.eye(4), (0.0, 0.0, 2.0), "P", qlim=(0.0, 0.1))
    >>> j.axis, j.joint, j.qlim
    ((0.0, 0.0, 1.0), 'P', (0.0, 0.1))
    """

    origin: tuple
    axis: tuple
    joint: str = "R"
    qlim: tuple[float, float] | None = None

    def __post_init__(self):
        from .poses import check_transform

        if self.joint not in ("R", "P"):
            raise ValueError(f"AxisJoint.joint must be 'R' (revolute) or 'P' (prismatic), got {self.joint!r}")
        T = check_transform(self.origin, "AxisJoint.origin")
        if T.shape != (4, 4):
            raise ValueError(f"AxisJoint.origin must be one 4x4 rigid transform, got shape {T.shape}")
        axis = _validate.array(self.axis, "AxisJoint.axis")
        # (math.hypot scales: an axis of 1e-300 or 1e300 is a direction, with no underflow or overflow)
        norm = math.hypot(*axis.tolist()) if axis.shape == (3,) and np.all(np.isfinite(axis)) else 0.0
        if not norm > 0:
            raise ValueError(f"AxisJoint.axis must be a finite non-zero 3-vector (the joint's direction), got {self.axis!r}")
        object.__setattr__(self, "origin", tuple(tuple(float(x) for x in row) for row in T))
        object.__setattr__(self, "axis", tuple(float(x) for x in axis / norm))
        object.__setattr__(self, "qlim", _qlim(self.qlim, "AxisJoint.qlim"))


def _key_of(v) -> str:
    if _is_sym(v):
        import sympy as sp

        return "S:" + sp.srepr(v)
    return "F:" + float(v).hex()


def _exact_angle(v):
    """A numeric angle as SymPy, exact when it is a multiple of pi/2 (so cos and sin are 0 or +-1)."""
    import sympy as sp

    if _is_sym(v):
        return v
    k = round(v / (math.pi / 2))
    if abs(v - k * math.pi / 2) <= 1e-12 * max(1.0, abs(v)):
        return sp.Rational(k, 2) * sp.pi
    return sp.Float(v)


def _exact_length(v):
    import sympy as sp

    if _is_sym(v):
        return v
    return sp.Integer(0) if v == 0 else sp.Float(v)


def _exact_matrix(M):
    import sympy as sp

    return sp.Matrix(4, 4, [sp.Integer(int(x)) if x in (-1.0, 0.0, 1.0) else sp.Float(float(x)) for x in M.ravel()])


def _as_limits(limits, n: int) -> Limits:
    """``limits`` (a :class:`armtraj.Limits` or a mapping of its fields) as a :class:`Limits` of ``n`` joints."""
    if isinstance(limits, Mapping):
        unknown = sorted(set(limits) - set(_LIMIT_FIELDS))
        if unknown:
            raise ValueError(f"limits names unknown field(s) {unknown}; the fields are {list(_LIMIT_FIELDS)}")
        limits = Limits(**dict(limits), n_axes=n)
    elif not isinstance(limits, Limits):
        raise ValueError(f"limits must be an armtraj.Limits, a dict of its fields {list(_LIMIT_FIELDS)}, or None; "
                         f"got {type(limits).__name__}")
    if limits.n_axes != n:
        raise ValueError(f"limits has {limits.n_axes} joints but the rows have {n}; give one entry per joint")
    return limits


def _rows_within(rows, q_min, q_max):
    """The rows with their ``qlim`` replaced by ``[q_min, q_max]`` (``None`` keeps a side; both infinite: no limit)."""
    out = []
    for i, r in enumerate(rows):
        lo, hi = (-math.inf, math.inf) if r.qlim is None else r.qlim
        lo = lo if q_min is None else float(q_min[i])
        hi = hi if q_max is None else float(q_max[i])
        if math.isinf(lo) and math.isinf(hi):
            qlim = None
        elif math.isinf(lo) or math.isinf(hi):
            raise ValueError(
                f"limits: joint {i + 1} would have q_min = {lo:g} and q_max = {hi:g}; a joint's position limits are "
                f"a finite range (q_min < q_max) or none (-inf, inf), not one-sided"
            )
        elif not lo < hi:
            raise ValueError(f"limits: joint {i + 1} needs q_min < q_max, got q_min = {lo:g}, q_max = {hi:g}")
        else:
            qlim = (lo, hi)
        out.append(r if qlim == r.qlim else dataclasses.replace(r, qlim=qlim))
    return tuple(out)


def _split_limits(rows, limits):
    """``(rows, rates)``: the rows with any position limits of ``limits`` as their ``qlim``, and the other limits.

    ``rates`` is a :class:`Limits` without positions (``vmax``, ``amax``, ``jmax``,
    ``effort``), or ``None`` when ``limits`` gives none of them.
    """
    if limits is None:
        return rows, None
    limits = _as_limits(limits, len(rows))
    if limits.q_min is not None or limits.q_max is not None:
        rows = _rows_within(rows, limits.q_min, limits.q_max)
    given = {k: getattr(limits, k) for k in _RATE_FIELDS if getattr(limits, k) is not None}
    return rows, (Limits(**given, n_axes=len(rows)) if given else None)


# --- tables of rows --------------------------------------------------------------------------------

_ENTRIES = ("theta", "d", "a", "alpha", "offset")


def check_rows(rows: Sequence[Revolute | Prismatic | AxisJoint]) -> tuple:
    """``rows`` as a tuple of at least one :class:`Revolute` / :class:`Prismatic` / :class:`AxisJoint`, or ``ValueError``
    naming the bad one (DH rows and axis joints are not mixed: a table is one or the other)."""
    if rows is None or isinstance(rows, (str, bytes)) or not hasattr(rows, "__iter__") or getattr(rows, "ndim", 1) == 0:
        raise ValueError(f"rows must be a sequence of armtraj.Revolute / armtraj.Prismatic, got {rows!r:.60}")
    rows = tuple(rows)
    if not rows:
        raise ValueError("rows must hold at least one joint (armtraj.Revolute or armtraj.Prismatic)")
    for i, r in enumerate(rows):
        if not isinstance(r, (Revolute, Prismatic, AxisJoint)):
            raise ValueError(f"rows[{i}] must be an armtraj.Revolute or armtraj.Prismatic, got {type(r).__name__}")
    kinds = {isinstance(r, AxisJoint) for r in rows}
    if len(kinds) > 1:
        raise ValueError("rows must be all DH rows (Revolute / Prismatic) or all AxisJoint rows, not a mix")
    return rows


def check_convention(convention: str, rows: tuple) -> str:
    """``convention`` if it is one of :data:`CONVENTIONS` (``"standard"`` for axis joints), else ``ValueError``."""
    convention = _validate.choice(convention, "convention", list(CONVENTIONS), " (standard: Spong's A_i = Rz Tz Tx Rx; "
                                  "modified: Craig's A_i = Rx Tx Rz Tz)")
    if convention != "standard" and isinstance(rows[0], AxisJoint):
        raise ValueError(f"convention={convention!r} is for DH rows; AxisJoint rows carry their own frames (leave "
                         "convention at 'standard')")
    return convention


def row_length(r: Revolute | Prismatic | AxisJoint, numeric) -> float:
    """The lengths one row adds to an arm's size (m): ``|a|`` and ``|d|`` or an origin's offset, a limited stroke.

    ``numeric`` turns a row entry (a number or a SymPy expression) into a float.
    """
    if isinstance(r, AxisJoint):
        total = math.hypot(*(row[3] for row in r.origin[:3]))
    else:
        total = abs(numeric(r.a)) + abs(numeric(r.d if r.joint == "R" else r.offset))
    if r.joint == "P" and r.qlim is not None:
        total += r.qlim[1] - r.qlim[0]
    return total


def row_symbols(rows: Sequence[Revolute | Prismatic]) -> dict:
    """The SymPy symbols the rows' entries contain, by name."""
    found = {}
    for r in rows:
        for f in _ENTRIES:
            v = getattr(r, f, 0.0)
            if _is_sym(v):
                found.update({s.name: s for s in v.free_symbols})
    return found


def check_params(rows: Sequence[Revolute | Prismatic], params: Mapping | None) -> dict:
    """``{name: value}`` for every symbol of the rows, sorted by name, from ``params`` (symbols or names as keys)."""
    if params is None:
        params = {}
    if not hasattr(params, "items"):
        raise ValueError(f"params must be a mapping {{symbol: value}}, got {params!r}")
    by_name = row_symbols(rows)
    out = {}
    for k, v in params.items():
        key = k if isinstance(k, str) else getattr(k, "name", None)
        if key not in by_name:
            raise ValueError(f"params names {k!r}, which no row uses; the rows' symbols are {sorted(by_name)}")
        out[key] = _validate.scalar(v, f"params[{key!r}]")
    missing = sorted(set(by_name) - set(out))
    if missing:
        raise ValueError(f"params must give a value to every symbol in the rows; missing {missing}")
    return dict(sorted(out.items()))


def row_key(r: Revolute | Prismatic | AxisJoint) -> str:
    """The part of a robot's cache key that one row gives: its joint letter and its fixed entries, exactly."""
    if isinstance(r, AxisJoint):
        return "A" + r.joint + ",".join(float(x).hex() for x in (*(x for row in r.origin for x in row), *r.axis))
    fields = ("theta", "a", "alpha", "offset") if r.joint == "P" else ("d", "a", "alpha", "offset")
    return r.joint + ",".join(_key_of(getattr(r, f)) for f in fields)


def _exact_number(v: float):
    import sympy as sp

    return sp.Integer(int(v)) if v in (-1.0, 0.0, 1.0) else sp.Float(v)


def chain_joints(rows: Sequence[Revolute | Prismatic | AxisJoint], q: Sequence, convention: str = "standard") -> tuple:
    """The rows as :class:`armtraj.symbolic.chain.ChainJoint` in the joint symbols ``q``: one chain for every kind of row.

    Standard DH rows through :func:`armtraj.symbolic.chain.dh_joint`, modified (Craig) ones
    through :func:`armtraj.symbolic.chain.modified_dh_joint`, axis joints as they are
    (entries 0 and +-1 exact, others Floats of the doubles).
    """
    import sympy as sp

    from .symbolic.chain import ChainJoint, dh_joint, modified_dh_joint

    if isinstance(rows[0], AxisJoint):
        return tuple(ChainJoint(sp.Matrix(4, 4, [_exact_number(x) for row in r.origin for x in row]),
                                tuple(_exact_number(a) for a in r.axis), r.joint, qi) for r, qi in zip(rows, q))
    as_joint = dh_joint if convention == "standard" else modified_dh_joint
    return tuple(as_joint(row, qi) for row, qi in zip(symbolic_rows(rows, q), q))


def symbolic_rows(rows: Sequence[Revolute | Prismatic], q: Sequence) -> tuple:
    """The rows as :class:`armtraj.symbolic.DHRow` in the joint symbols ``q``, angles near multiples of pi/2 exact."""
    from .symbolic.kinematics import DHRow

    out = []
    for qi, r in zip(q, rows):
        if r.joint == "R":
            out.append(DHRow(qi + _exact_angle(r.offset), _exact_length(r.d), _exact_length(r.a), _exact_angle(r.alpha),
                             "R"))
        else:
            out.append(DHRow(_exact_angle(r.theta), qi + _exact_length(r.offset), _exact_length(r.a),
                             _exact_angle(r.alpha), "P"))
    return tuple(out)


def snapped(M: "sympy.Matrix") -> "sympy.Matrix":  # noqa: F821 (SymPy is imported on use only)
    """``M`` (a SymPy 4 x 4 transform or a 3-vector direction) with the numbers of its rotation within ``SNAP_TOL``
    (1e-14) of an integer made that integer; a transform's translation (m) is kept as it is.

    The rule of the dynamics' code (:func:`armtraj._dynamics_codegen._snapped`), for the same reason: a URDF's
    ``rpy`` of ``pi / 2`` leaves ``cos(pi / 2) = 6.1e-17`` in its origins and axes, and each such number costs
    arithmetic in every generated function (and in deriving it) for a change below rounding of the results. Only
    the dimensionless entries: a length of 1e-250 m is an arm's size in its unit, not a rounding error.

    Examples
    --------
    >>> import sympy as sp
    >>> T = snapped(sp.Matrix(4, 4, [6.1e-17, -1.0, 0, 1e-20, 1.0, 6.1e-17, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]))
    >>> T[:3, :3].tolist(), T[0, 3]
    ([[0, -1, 0], [1, 0, 0], [0, 0, 1]], 1.00000000000000e-20)
    """
    import sympy as sp

    from ._dynamics_codegen import _snapped

    M = sp.Matrix(M)
    if M.shape != (4, 4):
        return _snapped(M)
    out = M.copy()
    out[:3, :3] = _snapped(M[:3, :3])
    return out


def snapped_joints(joints: Sequence) -> tuple:
    """Each :class:`armtraj.symbolic.chain.ChainJoint` with its origin, axis and ``post`` :func:`snapped`.

    >>> import sympy as sp
    >>> from armtraj.symbolic.chain import ChainJoint
    >>> snapped_joints([ChainJoint(sp.eye(4), (6.1e-17, 0.0, 1.0), "R", sp.Symbol("q"))])[0].axis
    (0, 0, 1)
    """
    import sympy as sp

    from .symbolic.chain import ChainJoint

    return tuple(ChainJoint(snapped(j.origin), tuple(snapped(sp.Matrix(j.axis))), j.joint, j.q,
                            None if j.post is None else snapped(j.post)) for j in joints)


class TableDerivation:
    """The SymPy forms of a table: joint symbols, symbolic rows, frames and tool pose, the Jacobian and its rate.

    Parameters
    ----------
    rows : sequence of Revolute, Prismatic or AxisJoint
        The table.
    base, tool : ndarray, shape (4, 4), or None
        Base and tool transforms (identity when ``None``), entries made exact where they are 0 or +-1.
    params : sequence of str
        Names of the rows' symbols, in the order of the generated functions' last arguments.
    convention : {"standard", "modified"}
        How DH rows read (:data:`CONVENTIONS`).
    """

    def __init__(self, rows: Sequence[Revolute | Prismatic | AxisJoint], base: np.ndarray | None,
                 tool: np.ndarray | None, params: Sequence[str], convention: str = "standard"):
        self.rows, self.base, self.tool, self.params = tuple(rows), base, tool, tuple(params)
        self.convention = convention
        self.n = len(self.rows)

    @cached_property
    def symbols(self) -> tuple:
        """``(q, qd, params)``: the joints ``q1..qn``, the rates ``qd1..qdn`` and the rows' symbols."""
        import sympy as sp

        q = sp.symbols(f"q1:{self.n + 1}", real=True)
        qd = sp.symbols(f"qd1:{self.n + 1}", real=True)
        found = row_symbols(self.rows)
        return q, qd, tuple(found[k] for k in self.params)

    @cached_property
    def dh(self) -> tuple:
        """The rows as :class:`armtraj.symbolic.DHRow` in ``q_i`` (DH rows only)."""
        if isinstance(self.rows[0], AxisJoint):
            raise ValueError("this robot's rows are axis joints (from a URDF), not DH rows: it has no DH table; "
                             "its chain is Robot.chain_sym")
        return symbolic_rows(self.rows, self.symbols[0])

    @cached_property
    def joints(self) -> tuple:
        """The rows as :class:`armtraj.symbolic.chain.ChainJoint` in ``q_i`` (:func:`chain_joints`)."""
        return chain_joints(self.rows, self.symbols[0], self.convention)

    @cached_property
    def chain(self) -> tuple:
        """``([T_0^0, ..., T_0^n], T_0^n tool)`` (:func:`armtraj.symbolic.chain.chain`)."""
        from .symbolic.chain import chain

        base = None if self.base is None else _exact_matrix(self.base)
        tool = None if self.tool is None else _exact_matrix(self.tool)
        return chain(self.joints, base, tool)

    @cached_property
    def geometric_jacobian(self):
        """The 6 x n geometric Jacobian at the tool point, rows ``(v; omega)`` (:func:`armtraj.symbolic.chain.geometric_jacobian`)."""
        from .symbolic.chain import geometric_jacobian

        frames, tool_pose = self.chain
        return geometric_jacobian(self.joints, frames, tool_pose)

    @cached_property
    def geometric_jacobian_rate(self):
        """``dJ/dt = sum_k dJ/dq_k qd_k`` (6 x n, in ``q_i, qd_i``)."""
        from .symbolic.kinematics import jacobian_rate

        q, qd, _ = self.symbols
        return jacobian_rate(self.geometric_jacobian, q, qd)

    @cached_property
    def program(self):
        """The same frames, tool pose, Jacobian and rate as straight-line code (:func:`armtraj.symbolic.chain.chain_program`)."""
        from .symbolic.chain import chain_program

        base = None if self.base is None else snapped(_exact_matrix(self.base))
        tool = None if self.tool is None else snapped(_exact_matrix(self.tool))
        return chain_program(snapped_joints(self.joints), base, tool, self.symbols[1])

    def entries(self, what: str) -> tuple:
        """``(arguments, expressions)`` of one generated function: ``"pose"``, ``"jac"``, ``"posejac"``, ``"jdot"``,
        ``"bias"`` or ``"origins"`` (the layouts of :meth:`shape`), the expressions expanded in the symbols."""
        frames, tool_pose = self.chain
        return self._layout(what, frames, tool_pose, lambda: self.geometric_jacobian,
                            lambda: self.geometric_jacobian_rate)

    def program_entries(self, what: str) -> tuple:
        """``(arguments, expressions, assignments)``: :meth:`entries` as expressions in the names of :attr:`program`
        and the assignments that compute them (what the numeric functions are generated from)."""
        prog = self.program
        args, exprs = self._layout(what, prog.frames, prog.tool_pose, lambda: prog.jacobian, lambda: prog.jacobian_rate)
        return args, exprs, prog.needed(exprs)

    def _layout(self, what, frames, tool_pose, jacobian, rate) -> tuple:
        q, qd, p = self.symbols
        if what == "pose":
            return (*q, *p), list(tool_pose[:3, :])
        if what == "jac":
            return (*q, *p), list(jacobian())
        if what == "posejac":
            return (*q, *p), list(tool_pose[:3, :]) + list(jacobian())
        if what == "jdot":
            return (*q, *qd, *p), list(rate())
        if what == "bias":  # (dJ/dt) qd: six sums of the rate's columns times qd_i (the 6 x n rate never stored)
            import sympy as sp

            return (*q, *qd, *p), list(rate() * sp.Matrix(qd))
        if what == "origins":
            pts = [T[i, 3] for T in frames for i in range(3)]
            if self.tool is not None:
                pts += [tool_pose[i, 3] for i in range(3)]
            return (*q, *p), pts
        raise ValueError(f"what must be one of 'pose', 'jac', 'posejac', 'jdot', 'bias', 'origins', got {what!r}")

    def shape(self, what: str) -> tuple:
        """The shape of one evaluation of the generated function ``what``."""
        n = self.n
        return {"pose": (3, 4), "jac": (6, n), "posejac": (12 + 6 * n,), "jdot": (6, n), "bias": (6,),
                "origins": (n + 1 + (self.tool is not None), 3)}[what]
