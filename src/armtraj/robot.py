"""A serial arm from a DH table of any length: pose, Jacobians, limits, tool and base.

A robot is data (STYLE): a list of :class:`Revolute` / :class:`Prismatic` rows,
``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` (standard DH as in the paper, Spong et
al. 2006 Sec. 3.2 and the Robotics Toolbox's ``DHRobot``; Craig's modified DH
too), optional base and tool transforms, and values for any SymPy symbols the
rows contain. SymPy derives ``T_0^i``, the tool pose, the 6 x n geometric
Jacobian and its time derivative (:mod:`armtraj.symbolic.kinematics`); the
numeric functions are lambdified with ``cse=True`` and kept in the disk cache of
:mod:`armtraj._codegen`, keyed by the table, so a robot derived once loads in
milliseconds in every later process (and SymPy is only imported on a cache miss).

Here: the robot as data (the table, its limits, :meth:`Robot.with_limits`,
:meth:`Robot.with_tool`, :meth:`Robot.with_base`), its symbolic forms, and its
kinematics (pose, Jacobians and their rates, the singularity measures, the
checked ``J^-1`` of :mod:`armtraj._linalg`). Elsewhere, each in one module: the
rows and their checks in :mod:`armtraj.dh_rows`; the numeric IK in
:mod:`armtraj.ik`, whose :class:`armtraj.ik.RobotIK` gives :class:`Robot` its
``ik``, ``ik_numeric``, ``ik_pose`` and ``ik_solve``; the rigid-body dynamics in
:mod:`armtraj.dynamics`, whose :class:`armtraj.dynamics.RobotDynamics` gives it
``inertials``, ``with_inertials``, ``inverse_dynamics``, ``mass_matrix``,
``gravity`` and ``coriolis``; robots from URDF files in :mod:`armtraj.urdf`
(``from_urdf``, still importable from here). :class:`armtraj.Manipulator` keeps
the paper's closed forms for its two arms behind the same ``ik(x, q0=None, **options)``.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from functools import cached_property

import numpy as np
import numpy.typing as npt

from . import _validate
from ._codegen import cached_entries
from ._linalg import SINGULAR_TOL, CheckedInverse, inverse_condition
from .dh_rows import _LIMIT_FIELDS, _RATE_FIELDS, AxisJoint, Prismatic, Revolute, _as_limits, _is_sym
from .dh_rows import TableDerivation, _split_limits, check_convention, check_params, check_rows, row_key, row_length
from .dynamics import RobotDynamics
from .ik import IK_TOL, IKError, IKResult, RobotIK  # noqa: F401 (IKResult: armtraj.robot.IKResult)
from .limits import Limits
from .poses import check_transform

__all__ = ["Revolute", "Prismatic", "AxisJoint", "Robot", "from_dh", "from_urdf", "IKError", "SINGULAR_TOL", "IK_TOL"]

#: Version of the derivation below: part of every cache key.
_DERIVATION = "robot-chain-1"

#: Cached values that do not depend on the joint limits (kept by :meth:`Robot.with_limits`).
_LIMIT_FREE_CACHE = frozenset({"_generated_functions", "_key", "_derivation"})


def _joint_names(names, n: int) -> tuple[str, ...]:
    if names is None:
        return tuple(f"q{i + 1}" for i in range(n))
    if isinstance(names, str) or not hasattr(names, "__iter__"):
        raise ValueError(f"joint_names must be a sequence of {n} strings (one per joint), got {names!r}")
    names = tuple(names)
    if len(names) != n or not all(isinstance(v, str) and v for v in names) or len(set(names)) != n:
        raise ValueError(f"joint_names must be {n} distinct non-empty strings (one per joint), got {names!r}")
    return names


class Robot(RobotIK, RobotDynamics):
    """A serial arm from a standard DH table of any length (module docstring).

    Build it with :func:`from_dh`. Joint vectors ``q`` are ``(..., n)`` in rad
    (revolute) or m (prismatic); every numeric method is vectorised over the
    leading axes.

    >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)], name="planar")
    >>> arm.n, arm.joint_types
    (2, 'RR')
    >>> np.round(arm.fk([0.0, np.pi / 2]), 12) + 0.0
    array([1., 1., 0.])

    A robot is immutable data: :meth:`with_limits`, :meth:`with_tool` and
    :meth:`with_base` return a new robot and leave this one as it is.
    """

    def __init__(
        self,
        rows: Sequence[Revolute | Prismatic],
        name: str = "robot",
        base: npt.ArrayLike | None = None,
        tool: npt.ArrayLike | None = None,
        params: Mapping | None = None,
        limits: Limits | Mapping | None = None,
        convention: str = "standard",
        joint_names: Sequence[str] | None = None,
    ):
        rows = check_rows(rows)
        if not isinstance(name, str):
            raise ValueError(f"name must be a string, got {name!r}")
        self._convention = check_convention(convention, rows)
        self._joint_names = _joint_names(joint_names, len(rows))
        self._inertials, self._gravity = None, None
        self._rows, self._rates = _split_limits(rows, limits)
        self._name = name
        self._base = None if base is None else self._transform(base, "base")
        self._tool = None if tool is None else self._transform(tool, "tool")
        self._params = check_params(self._rows, params)
        self.scale  # checked now: an arm without any length is an error at construction

    @staticmethod
    def _transform(T, name):
        arr = check_transform(T, name)
        if arr.shape != (4, 4):
            raise ValueError(f"{name} must be one 4x4 transform or None, got shape {arr.shape}")
        return arr

    # --- the table ---
    @property
    def rows(self) -> tuple:
        """The rows: DH rows (:class:`Revolute` / :class:`Prismatic`, read by :attr:`convention`) or :class:`AxisJoint` rows."""
        return self._rows

    @property
    def name(self) -> str:
        """The robot's name, for messages and plots (a URDF's ``<robot name>``)."""
        return self._name

    @property
    def convention(self) -> str:
        """How the rows read: ``"standard"`` (Spong's DH; also every robot of axis joints) or ``"modified"`` (Craig's)."""
        return self._convention

    @property
    def joint_names(self) -> tuple[str, ...]:
        """One name per joint, base to tip (a URDF's joint names; ``q1 .. qn`` unless given)."""
        return self._joint_names

    @property
    def n(self) -> int:
        """Number of joints."""
        return len(self._rows)

    @property
    def joint_types(self) -> str:
        """One letter per joint, ``"R"`` or ``"P"``."""
        return "".join(r.joint for r in self._rows)

    @property
    def base(self) -> np.ndarray:
        """Base transform (4x4): world -> frame 0 (a copy; :meth:`with_base` gives a robot with another)."""
        return np.eye(4) if self._base is None else self._base.copy()

    @property
    def tool(self) -> np.ndarray:
        """Tool transform (4x4): frame n -> tool (a copy; :meth:`with_tool` gives a robot with another)."""
        return np.eye(4) if self._tool is None else self._tool.copy()

    @property
    def params(self) -> dict:
        """Values of the SymPy symbols in the rows, by symbol name."""
        return dict(self._params)

    @property
    def qlim(self) -> np.ndarray:
        """Joint limits ``(n, 2)``: ``(lower, upper)`` per joint, ``-inf, inf`` where none is given."""
        return np.array([r.qlim if r.qlim is not None else (-np.inf, np.inf) for r in self._rows])

    @cached_property
    def limits(self) -> Limits:
        """The joint limits as one :class:`armtraj.Limits` (pass it on as ``limits=robot.limits``).

        ``q_min``, ``q_max`` ``(n,)`` come from the rows' ``qlim`` (``-inf`` /
        ``inf`` where a row has none); ``vmax``, ``amax``, ``jmax`` and
        ``effort`` from the ``limits=`` the robot was built with, ``None`` where
        it gave none (unknown, not unlimited).

        Returns
        -------
        Limits
            Read-only arrays, one entry per joint (rad or m, per s, per s^2,
            per s^3; N m or N).

        Examples
        --------
        >>> arm = from_dh([Revolute(a=1.0, qlim=(-2.0, 2.0)), Revolute(a=1.0)], limits={"vmax": [3.0, 4.0]})
        >>> lim = arm.limits
        >>> lim.q_min.tolist(), lim.q_max.tolist(), lim.vmax.tolist(), lim.amax is None
        ([-2.0, -inf], [2.0, inf], [3.0, 4.0], True)
        """
        q = self.qlim
        rates = {} if self._rates is None else {k: getattr(self._rates, k) for k in _RATE_FIELDS}
        return Limits(q_min=q[:, 0], q_max=q[:, 1], n_axes=self.n, **rates)

    def with_limits(self, limits: Limits | Mapping | None = None, **fields: npt.ArrayLike | None) -> "Robot":
        """The same robot with other joint limits (this one is left as it is).

        Limits do not change the kinematics: the new robot compares equal to
        this one, shares its derived functions (its cache key is the same) and
        keeps its type (a :class:`armtraj.Manipulator` stays one). Position
        limits replace the rows' ``qlim``, so :attr:`qlim`, :attr:`limits` and
        the IK (which keeps to ``qlim``) agree.

        Parameters
        ----------
        limits : Limits or dict, optional
            A whole new set, replacing every limit but the positions where its
            ``q_min`` / ``q_max`` are ``None`` (those keep the rows' ``qlim``);
            ``None`` starts from :attr:`limits`.
        **fields : float, array_like (n,) or None
            Then single fields changed: ``q_min``, ``q_max``, ``vmax``,
            ``amax``, ``jmax``, ``effort``. ``None`` makes a rate limit
            unknown and keeps the rows' ``qlim`` for ``q_min`` / ``q_max``; a
            joint's range is opened with ``q_min=-inf`` and ``q_max=inf`` on
            it (both sides: a one-sided range is refused).

        Returns
        -------
        Robot
            A new robot of the same type.

        Raises
        ------
        ValueError
            If a field is unknown, has not one entry per joint, or gives a
            joint ``q_min >= q_max`` or a one-sided range.

        Examples
        --------
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> fast = arm.with_limits(vmax=2.0, q_min=[-1.0, -np.inf], q_max=[1.0, np.inf])
        >>> fast.limits.vmax.tolist(), fast.qlim[0].tolist(), arm.limits.vmax is None, fast == arm
        ([2.0, 2.0], [-1.0, 1.0], True, True)
        """
        new = self.limits if limits is None else _as_limits(limits, self.n)
        unknown = sorted(set(fields) - set(_LIMIT_FIELDS))
        if unknown:
            raise ValueError(f"with_limits: unknown field(s) {unknown}; the fields are {list(_LIMIT_FIELDS)}")
        if fields:
            new = new.replace(**fields)
        rows, rates = _split_limits(self._rows, new)
        other = copy.copy(self)
        other.__dict__ = {k: v for k, v in self.__dict__.items() if k not in self._cached_names()
                          or k in _LIMIT_FREE_CACHE}
        other._rows, other._rates = rows, rates
        other.scale  # checked as at construction (prismatic strokes enter the scale)
        return other

    @classmethod
    def _cached_names(cls) -> frozenset:
        return frozenset(k for c in cls.__mro__ for k, v in vars(c).items() if isinstance(v, cached_property))

    def with_tool(self, tool: npt.ArrayLike | None) -> "Robot":
        """The same arm with another tool transform (this one is left as it is).

        Parameters
        ----------
        tool : array_like, shape (4, 4), or None
            Frame n -> tool (m); ``None`` is the identity (the flange).

        Returns
        -------
        Robot
            A new :class:`Robot` with the same rows, name, base, parameters and
            limits. A subclass whose closed forms are for the bare arm (the
            paper's :class:`armtraj.Manipulator`) gives a plain :class:`Robot`
            on its rows, whose kinematics include the tool.

        Examples
        --------
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> T = np.eye(4); T[0, 3] = 0.5
        >>> arm.with_tool(T).fk([0.0, 0.0]).tolist(), arm.fk([0.0, 0.0]).tolist()
        ([2.5, 0.0, 0.0], [2.0, 0.0, 0.0])
        """
        return self._rebuilt(self._base, None if tool is None else self._transform(tool, "tool"))

    def with_base(self, base: npt.ArrayLike | None) -> "Robot":
        """The same arm with another base transform (this one is left as it is).

        Parameters
        ----------
        base : array_like, shape (4, 4), or None
            World -> frame 0 (m); ``None`` is the identity.

        Returns
        -------
        Robot
            A new :class:`Robot`, as :meth:`with_tool` says.

        Examples
        --------
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> B = np.eye(4); B[2, 3] = 0.25
        >>> arm.with_base(B).fk([0.0, 0.0]).tolist()
        [2.0, 0.0, 0.25]
        """
        return self._rebuilt(None if base is None else self._transform(base, "base"), self._tool)

    def _rebuilt(self, base, tool) -> "Robot":
        other = Robot(self._rows, name=self._name, base=base, tool=tool, params=self._params, limits=self._rates,
                      convention=self._convention, joint_names=self._joint_names)
        other._inertials, other._gravity = self._inertials, self._gravity
        return other

    def _numeric_entry(self, v):
        if not _is_sym(v):
            return float(v)
        return float(v.subs({s: self._params[s.name] for s in v.free_symbols}))

    @cached_property
    def scale(self) -> float:
        """The arm's size (m): the sum of ``|a|`` and ``|d|`` over the rows, prismatic strokes and tool offset.

        IK tolerances and the scaled Jacobian of :meth:`singularity_measure` are
        relative to it, so results do not depend on the length unit. An arm
        whose only lengths are the travels of prismatic joints without
        ``qlim`` has no size of its own: its scale is 1 (m); give the joints
        ``qlim`` to set it. An arm of revolute joints with no length at all
        (every ``a``, ``d`` and the tool offset 0) is refused: its tool never
        moves.
        """
        total = sum(row_length(r, self._numeric_entry) for r in self._rows)
        if self._tool is not None:
            total += math.hypot(*self._tool[:3, 3].tolist())  # (no overflow of the squares of a far offset)
        if not total > 0 and "P" in self.joint_types:
            return 1.0  # only the strokes of unlimited prismatic joints: they move the tool, at no size of their own
        if not total > 0:
            raise ValueError(
                f"robot {self._name!r} has no length at all: its joints are all revolute and every a, d and the tool "
                f"offset are 0, so the tool never moves; give some row an a or d (m), or a tool offset"
            )
        return total

    @cached_property
    def _key(self) -> str:
        parts = [_DERIVATION, self._convention] + [row_key(r) for r in self._rows]
        for name, M in (("base", self._base), ("tool", self._tool)):
            parts.append(name + ("-" if M is None else ",".join(float(x).hex() for x in M.ravel())))
        parts.append("params" + ",".join(self._params))
        return "|".join(parts)

    def __repr__(self) -> str:
        return f"Robot(name={self._name!r}, n={self.n}, joints={self.joint_types!r})"

    def __eq__(self, other):
        return type(other) is type(self) and other._key == self._key and other._params == self._params

    def __hash__(self):
        return hash((type(self), self._key, tuple(self._params.values())))

    # --- the symbolic layer (imports SymPy; used only on a cache miss or by the book) ---
    @cached_property
    def _derivation(self) -> TableDerivation:
        return TableDerivation(self._rows, self._base, self._tool, tuple(self._params), self._convention)

    @property
    def symbols(self) -> tuple:
        """``(q, qd, params)``: SymPy symbols of the joints, joint rates and row parameters (values: :attr:`params`)."""
        return self._derivation.symbols

    @property
    def dh(self) -> tuple:
        """The table as :class:`armtraj.symbolic.DHRow` rows ``(theta, d, a, alpha, joint)`` in ``q_i`` (DH rows only)."""
        return self._derivation.dh

    @property
    def chain_sym(self) -> tuple:
        """The arm as :class:`armtraj.symbolic.chain.ChainJoint` rows in ``q_i``: the one chain its kinematics come from."""
        return self._derivation.joints

    @property
    def link_transforms_sym(self) -> list:
        """``[A_1, ..., A_n]``: each link frame in the previous one (SymPy; what :mod:`armtraj.dynamics` derives from)."""
        from .symbolic.chain import link_transforms

        return link_transforms(self.chain_sym)

    @property
    def transforms_sym(self) -> list:
        """``[T_0^0, ..., T_0^n]`` (SymPy, unsimplified; ``T_0^0`` is the base transform).

        (:class:`armtraj.Manipulator` gives the paper's simplified forms instead.)
        """
        return self._derivation.chain[0]

    @property
    def pose_sym(self) -> "sympy.Matrix":  # noqa: F821 (SymPy is imported on use only)
        """The tool pose ``T_0^n tool`` (4x4 SymPy matrix)."""
        return self._derivation.chain[1]

    @property
    def geometric_jacobian_sym(self) -> "sympy.Matrix":  # noqa: F821 (SymPy is imported on use only)
        """The 6 x n geometric Jacobian at the tool point, rows ``(v; omega)`` (SymPy)."""
        return self._derivation.geometric_jacobian

    @property
    def geometric_jacobian_rate_sym(self) -> "sympy.Matrix":  # noqa: F821 (SymPy is imported on use only)
        """``dJ/dt = sum_k dJ/dq_k qd_k`` (6 x n SymPy matrix in ``q_i, qd_i``)."""
        return self._derivation.geometric_jacobian_rate

    # --- numeric functions, through the disk cache ---
    @cached_property
    def _generated_functions(self) -> dict:
        """The numeric functions loaded so far, by what they compute (:meth:`_generated`)."""
        return {}

    def _generated(self, what: str):
        fns = self._generated_functions
        if what not in fns:
            # straight-line code, a few assignments per joint (TableDerivation.program): the expanded entries
            # grow about threefold per joint, and cse=True on them took minutes for 10 joints
            from ._dynamics_codegen import lambdify_program

            fns[what] = cached_entries(f"program|{what}|{self._key}", lambda: self._derivation.program_entries(what),
                                       self._derivation.shape(what), lambdify=lambdify_program)
        return fns[what]

    def _cols(self, v, name="q"):
        v = _validate.as_vectors(v, name, width=self.n)
        return [v[..., i] for i in range(self.n)]

    def _param_values(self) -> tuple:
        """The values of the rows' symbols, in the order of ``symbols[2]`` (the generated functions' last arguments)."""
        return tuple(self._params.values())

    # --- kinematics ---
    def pose(self, q: npt.ArrayLike) -> np.ndarray:
        """Tool poses ``(..., 4, 4)`` (base -> tool, translations in m) of joint vectors ``q`` ``(..., n)``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., 4, 4)
            Homogeneous transforms, base frame, m.

        Examples
        --------
        >>> arm = from_dh([Revolute(a=1.0), Revolute(a=1.0)])
        >>> np.round(arm.pose([np.pi / 2, 0.0])[:3, 3], 12) + 0.0
        array([0., 2., 0.])
        """
        top = self._generated("pose")(*self._cols(q), *self._param_values())
        out = np.empty(top.shape[:-2] + (4, 4))
        out[..., :3, :] = top
        out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        return out

    def fk(self, q: npt.ArrayLike) -> np.ndarray:
        """Tool positions ``(..., 3)`` (m) of joint vectors ``q`` ``(..., n)``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., 3)
            Tool point in the base frame, m.
        """
        return self._generated("pose")(*self._cols(q), *self._param_values())[..., :, 3]

    def geometric_jacobian(self, q: npt.ArrayLike) -> np.ndarray:
        """Geometric Jacobian ``(..., 6, n)``: ``(v; omega) = J(q) qd``, base frame, at the tool point.

        The convention of the Robotics Toolbox's ``jacob0``: rows ``v`` (m/s per
        joint rate) then ``omega`` (rad/s per joint rate).

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., 6, n)
            Rows ``(v; omega)`` per unit joint rate.
        """
        return self._generated("jac")(*self._cols(q), *self._param_values())

    def jacobian(self, q: npt.ArrayLike) -> np.ndarray:
        """Linear Jacobian ``J_v`` ``(..., 3, n)``: tool velocity ``v = J_v(q) qd``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., 3, n)
            m/s per unit joint rate.
        """
        return self.geometric_jacobian(q)[..., :3, :]

    def geometric_jacobian_rate(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``dJ/dt`` ``(..., 6, n)`` at joint positions ``q`` moving with joint rates ``qd``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).
        qd : array_like, shape (..., n)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 6, n)
            Time derivative of :meth:`geometric_jacobian`, per second.
        """
        return self._generated("jdot")(*self._cols(q), *self._cols(qd, "qd"), *self._param_values())

    def jacobian_rate(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``dJ_v/dt`` ``(..., 3, n)``: the linear rows of :meth:`geometric_jacobian_rate`.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).
        qd : array_like, shape (..., n)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 3, n)
            Per second.
        """
        return self.geometric_jacobian_rate(q, qd)[..., :3, :]

    def twist_bias(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``(dJ/dt) qd`` ``(..., 6)``: the part of the tool's twist rate due to ``qd`` alone.

        ``A = J qdd + (dJ/dt) qd``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).
        qd : array_like, shape (..., n)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 6)
            ``(a; alpha)`` in m/s^2 and rad/s^2.
        """
        return self._generated("bias")(*self._cols(q), *self._cols(qd, "qd"), *self._param_values())

    def velocity_bias(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``(dJ_v/dt) qd`` ``(..., 3)``: ``a = J_v qdd + (dJ_v/dt) qd``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).
        qd : array_like, shape (..., n)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 3)
            m/s^2.
        """
        return self.twist_bias(q, qd)[..., :3]

    def joint_origins(self, q: npt.ArrayLike) -> np.ndarray:
        """Frame origins ``o_0 .. o_n`` (and the tool point when a tool is set) ``(..., n + 1 [+ 1], 3)`` in m.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., n + 1, 3) or (..., n + 2, 3)
            Base frame, m (for drawing the arm).
        """
        return self._generated("origins")(*self._cols(q), *self._param_values())

    def _unit_scales(self):
        """Joint scales: the arm's size for prismatic joints, 1 for revolute ones (for scale-free steps)."""
        return np.array([self.scale if j == "P" else 1.0 for j in self.joint_types])

    def _unit_free_jacobian(self, J):
        Js = J * self._unit_scales()
        Js[..., :3, :] /= self.scale
        return Js

    def singularity_measure(self, q: npt.ArrayLike) -> np.ndarray:
        """Inverse condition number ``(...)`` in [0, 1] of the scaled geometric Jacobian: 0 is singular.

        The velocity rows are divided by :attr:`scale` and prismatic columns
        multiplied by it, so the measure is the same in any length unit.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (...)
            Dimensionless, in [0, 1] (for ``n > 6``: the 6th singular value over the first).
        """
        J = self._unit_free_jacobian(self.geometric_jacobian(q))
        if self.n <= 6:
            return inverse_condition(J)
        sv = np.linalg.svd(J, compute_uv=False)
        return sv[..., 5] / sv[..., 0]

    def manipulability(self, q: npt.ArrayLike) -> np.ndarray:
        """Yoshikawa's ``sqrt(det(J J^T))`` ``(...)`` of the 6 x n geometric Jacobian (0 at singularities).

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (...)
            In the units of ``J`` (m per rad for each velocity row of a revolute arm).
        """
        J = self.geometric_jacobian(q)
        return np.sqrt(np.abs(np.linalg.det(J @ np.swapaxes(J, -1, -2))))

    def joint_velocity(self, q: npt.ArrayLike, twist: npt.ArrayLike) -> np.ndarray:
        """``qd = J(q)^-1 V`` ``(..., 6)`` for a 6-joint arm; ``ValueError`` at singularities.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute) or m (prismatic).
        twist : array_like, shape (..., 6)
            Tool twists ``(v; omega)``, m/s and rad/s, base frame.

        Returns
        -------
        ndarray, shape (..., 6)
            Joint rates, rad/s or m/s.
        """
        if self.n != 6:
            raise ValueError(f"joint_velocity needs a 6-joint arm (square J), {self._name!r} has {self.n}")
        V = _validate.as_vectors(twist, "twist", width=6)
        J = self.geometric_jacobian(q)
        return self.solve_jacobian(J, V)

    def jacobian_inverse(self, J: npt.ArrayLike, where: str = "sample") -> CheckedInverse:
        """``J^-1`` of square geometric Jacobians ``(..., n, n)``, checked once, for several right-hand sides.

        Singular where the scaled inverse condition number (:meth:`singularity_measure`)
        is below ``SINGULAR_TOL``.

        Parameters
        ----------
        J : array_like, shape (..., n, n)
            Geometric Jacobians of a 6-joint arm (:meth:`geometric_jacobian`).
        where : str
            Word for the leading index in the error message.

        Returns
        -------
        armtraj._linalg.CheckedInverse
            ``.solve(b)`` gives ``J^-1 b`` for ``b`` ``(..., n)``.

        Raises
        ------
        ValueError
            Where ``J`` is singular, naming the first such index and its measure.
        """
        J = self._square_jacobians(J, where)
        return CheckedInverse(J, inverse_condition(self._unit_free_jacobian(J)), SINGULAR_TOL, label=f"the Jacobian of {self._name!r}",
                              measure_name="scaled inverse condition number", where=where)

    def solve_jacobian(self, J: npt.ArrayLike, rhs: npt.ArrayLike, where: str = "sample") -> np.ndarray:
        """``J^-1 rhs`` for square stacks ``(..., n, n)``, ``(..., n)``; ``ValueError`` where singular (:meth:`jacobian_inverse`).

        Parameters
        ----------
        J : array_like, shape (..., n, n)
            Geometric Jacobians of a 6-joint arm.
        rhs : array_like, shape (..., n)
            Twists or twist rates (m/s, rad/s or their rates).
        where : str
            Word for the leading index in the error message.

        Returns
        -------
        ndarray, shape (..., n)
            Joint rates (or accelerations).
        """
        J = self._square_jacobians(J, where)
        b = _validate.as_vectors(rhs, "rhs", width=J.shape[-1])
        try:
            b = np.broadcast_to(b, J.shape[:-1])
        except ValueError:
            raise ValueError(f"rhs must have shape {J.shape[:-1]} (one vector per Jacobian in J) or broadcast to it, "
                             f"got shape {b.shape}") from None
        return self.jacobian_inverse(J, where).solve(b)

    @staticmethod
    def _square_jacobians(J, where):
        """``J`` as a finite float stack ``(..., n, n)`` (``where`` a word for the messages), else ``ValueError``."""
        if not isinstance(where, str):
            raise ValueError(f"where must be a word for the error messages (a str), got {where!r}")
        J = _validate.as_vectors(J, "J", width=None)
        if J.ndim < 2 or J.shape[-1] != J.shape[-2] or J.shape[-1] == 0:
            raise ValueError(f"J must be square Jacobians of shape (..., n, n), got shape {J.shape}")
        return J


def from_dh(
    rows: Sequence[Revolute | Prismatic],
    name: str = "robot",
    base: npt.ArrayLike | None = None,
    tool: npt.ArrayLike | None = None,
    params: Mapping | None = None,
    limits: Limits | Mapping | None = None,
    convention: str = "standard",
) -> Robot:
    """A :class:`Robot` from DH rows: standard ``A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha)`` or modified (Craig).

    Parameters
    ----------
    rows : sequence of Revolute or Prismatic
        One row per joint, base to tool. Entries are numbers (m, rad) or SymPy
        expressions; angles within 1e-12 of a multiple of pi/2 are taken as
        that exact multiple in the derivation (so cos and sin are 0 or +-1).
    name : str
        For messages and plots.
    base : array_like, shape (4, 4), optional
        World -> frame 0 (identity when ``None``).
    tool : array_like, shape (4, 4), optional
        Frame n -> tool (identity when ``None``); the Jacobian is taken at the tool point.
    params : mapping, optional
        ``{symbol or name: value}`` for every SymPy symbol the rows contain.
    limits : Limits or dict, optional
        The joint limits beyond the rows' ``qlim`` (:attr:`Robot.limits`):
        ``vmax``, ``amax``, ``jmax``, ``effort`` per joint, ``None`` (or left
        out) where unknown. Position limits given here (``q_min``, ``q_max``)
        *replace* the rows' ``qlim`` (a joint both ``-inf`` and ``inf``: no
        limit; a one-sided range is refused), so there is one set of position
        limits, the rows'. Limits do not enter equality or the cache key.
    convention : {"standard", "modified"}
        ``"standard"``: Spong et al. 2006 Sec. 3.2, the Toolbox's ``DHRobot``, frame ``i`` at
        the distal end of link ``i``. ``"modified"``: Craig, *Introduction to Robotics*,
        3rd ed., Sec. 3.5, ``A_i = Rx(alpha_{i-1}) Tx(a_{i-1}) Rz(theta_i) Tz(d_i)``: row ``i``
        gives the ``a`` and ``alpha`` *before* joint ``i`` (the Toolbox's ``mdh``, Franka's
        tables), frame ``i`` on joint ``i``'s axis.

    Returns
    -------
    Robot

    Examples
    --------
    >>> robot = from_dh([Revolute(d=0.3, alpha=-np.pi / 2), Revolute(a=0.3), Prismatic()], name="my arm")
    >>> robot.n, robot.joint_types
    (3, 'RRP')
    >>> robot.geometric_jacobian(np.zeros((5, 3))).shape
    (5, 6, 3)

    With limits (the rows' ``qlim`` give the positions):

    >>> arm = from_dh([Revolute(a=1.0, qlim=(-1.0, 1.0))], limits={"vmax": 2.0, "effort": 10.0})
    >>> arm.limits
    Limits(n_axes=1, q_min, q_max, vmax, effort)

    Modified DH: ``a`` and ``alpha`` act before the joint, so this arm's tool stays on
    joint 2's axis:

    >>> mdh = from_dh([Revolute(), Revolute(a=1.0)], convention="modified")
    >>> np.round(mdh.fk([np.pi / 2, 0.3]), 12) + 0.0
    array([0., 1., 0.])
    """
    return Robot(rows, name=name, base=base, tool=tool, params=params, limits=limits, convention=convention)


def __getattr__(name: str):
    """``armtraj.robot.from_urdf``, the old home of :func:`armtraj.urdf.from_urdf` (which imports this module)."""
    if name == "from_urdf":
        from .urdf import from_urdf

        return from_urdf
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
