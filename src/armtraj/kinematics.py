"""Manipulators as data: a DH table plus link lengths, with numeric kinematics lambdified from SymPy.

Paper Sec. II. The two robots of the paper are built by :func:`articulated`
and :func:`cartesian`; every numeric function here comes from
``sympy.lambdify(..., cse=True)`` of the expressions in :mod:`armtraj.symbolic`.
"""

from __future__ import annotations

from functools import cached_property, lru_cache
from math import hypot, pi
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from . import _validate
from ._codegen import cached_entries
from ._linalg import SINGULAR_TOL, _unit_free, nearest_turn, solve_checked, volume_ratio
from .robot import Prismatic, Revolute, Robot

if TYPE_CHECKING:  # annotations only: SymPy is imported where a derivation needs it
    import sympy

__all__ = ["Manipulator", "articulated", "cartesian", "ELBOWS", "SINGULAR_TOL"]

ELBOWS = ("down", "up")


#: Version of the paper arms' derivations: part of their cache keys.
_PAPER_DERIVATION = "paper-arms-1"


@lru_cache(maxsize=None)
def _paper_symbols():
    """``(q, qd, x, l)``: the SymPy symbols of the paper's arms (SymPy is imported on first use)."""
    import sympy as sp

    return (
        sp.symbols("q1:4", real=True),
        sp.symbols("qd1:4", real=True),
        sp.symbols("x y z", real=True),
        sp.symbols("l1:4", positive=True),
    )


def __getattr__(name):
    # the module-level symbols of the earlier layout, now built lazily
    index = {"q_sym": 0, "qd_sym": 1, "x_sym": 2, "l_sym": 3}
    if name in index:
        return _paper_symbols()[index[name]]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


# --- The two robots of the paper: DH tables and the paper's geometric IK ---------


def _articulated_dh():
    # Paper Fig. 3: theta = q_i, d = (l1, 0, 0), a = (0, l2, l3), alpha = (-90, 0, 0) deg.
    import sympy as sp

    from .symbolic import DHRow

    (q1, q2, q3), _, _, (l1, l2, l3) = _paper_symbols()
    return (
        DHRow(q1, l1, 0, -sp.pi / 2, "R"),
        DHRow(q2, 0, l2, 0, "R"),
        DHRow(q3, 0, l3, 0, "R"),
    )


def _cartesian_dh():
    # Paper Fig. 2's table is missing from the text; this table reproduces its printed
    # FK (x = l2 + q2, y = -l3 - q3, z = l1 + q1) and J_v exactly (checked in the tests).
    import sympy as sp

    from .symbolic import DHRow

    (q1, q2, q3), _, _, (l1, l2, l3) = _paper_symbols()
    return (
        DHRow(sp.pi / 2, l1 + q1, 0, sp.pi / 2, "P"),
        DHRow(sp.pi / 2, l2 + q2, 0, -sp.pi / 2, "P"),
        DHRow(0, l3 + q3, 0, 0, "P"),
    )


def articulated_ik_sym(elbow: str = "down"):
    """The paper's geometric IK of the articulated arm (Sec. II-B), as SymPy.

    ``q3 = atan2(-+sqrt(1 - D^2), D)``: minus for ``"down"`` (the paper's choice).
    The square root's argument is guarded with ``Max(0, .)`` against round-off
    on the reach boundary; points beyond the reach are rejected before this runs.
    """
    import sympy as sp

    _, _, (x, y, z), (l1, l2, l3) = _paper_symbols()
    sign = {"down": -1, "up": 1}[elbow]
    q1 = sp.atan2(y, x)
    x31 = sp.sqrt(x**2 + y**2)  # = x cos(q1) + y sin(q1)
    y31 = l1 - z
    D = (x31**2 + y31**2 - l2**2 - l3**2) / (2 * l2 * l3)
    s3, c3 = sign * sp.sqrt(sp.Max(0, 1 - D**2)), D  # sin(q3), cos(q3) of the paper's q3
    q3 = sp.atan2(s3, c3)
    q2 = sp.atan2(y31, x31) - sp.atan2(l3 * s3, l2 + l3 * c3)
    return sp.Matrix([q1, q2, q3])


def cartesian_ik_sym(elbow: str = "down"):
    """The paper's IK of the cartesian arm: q1 = z - l1, q2 = x - l2, q3 = -l3 - y."""
    import sympy as sp

    _, _, (x, y, z), (l1, l2, l3) = _paper_symbols()
    return sp.Matrix([z - l1, x - l2, -l3 - y])


def _out_of_reach(x, lengths):
    """Articulated arm: mask of points outside the shell ``[|l2 - l3|, l2 + l3]`` around the
    shoulder ``(0, 0, l1)``, the squared distances, and the shell radii."""
    l1, l2, l3 = lengths
    lo, hi = abs(l2 - l3), l2 + l3
    dz = x[..., 2] - l1
    with np.errstate(over="ignore"):  # a point beyond 1e154 (in the arm's unit) squares to inf: out of reach
        dist2 = x[..., 0] ** 2 + x[..., 1] ** 2 + dz * dz  # squared: no sqrt on the fast path
    tol = 1e-9 * hi
    return (dist2 > (hi + tol) ** 2) | (dist2 < max(lo - tol, 0.0) ** 2), dist2, lo, hi


class _PaperForms:
    """Symbolic kinematics of one of the paper's DH structures and its numeric forms (disk-cached)."""

    def __init__(self, kind: str, name: str, build_dh, ik_sym, has_elbow: bool):
        self.kind, self.name, self._build_dh, self.ik_sym, self.has_elbow = kind, name, build_dh, ik_sym, has_elbow

    @cached_property
    def dh(self):
        return self._build_dh()

    @cached_property
    def transforms(self):
        from .symbolic import transforms

        return transforms(self.dh)

    @cached_property
    def fk_sym(self):
        from .symbolic import position

        return position(self.dh)

    @cached_property
    def jacobian_sym(self):
        from .symbolic import linear_jacobian

        return linear_jacobian(self.dh)

    @cached_property
    def jacobian_rate_sym(self):
        from .symbolic import jacobian_rate

        q, qd, _, _ = _paper_symbols()
        return jacobian_rate(self.jacobian_sym, q, qd)

    def _entries(self, what, build, shape):
        return cached_entries(f"{_PAPER_DERIVATION}|{self.kind}|{what}", build, shape)

    @cached_property
    def fk_num(self):
        return self._entries("fk", lambda: ((*_paper_symbols()[0], *_paper_symbols()[3]), self.fk_sym), (3,))

    @cached_property
    def jacobian_num(self):
        return self._entries("jacobian", lambda: ((*_paper_symbols()[0], *_paper_symbols()[3]), self.jacobian_sym), (3, 3))

    @cached_property
    def jacobian_rate_num(self):
        q, qd, _, l = _paper_symbols()
        return self._entries("jacobian_rate", lambda: ((*q, *qd, *l), self.jacobian_rate_sym), (3, 3))

    @cached_property
    def bias_num(self):
        # (dJ_v/dt) qd as one 3-vector: what the acceleration mapping needs, without the 3x3
        def build():
            import sympy as sp

            q, qd, _, l = _paper_symbols()
            return (*q, *qd, *l), self.jacobian_rate_sym * sp.Matrix(qd)

        return self._entries("bias", build, (3,))

    @cached_property
    def path_rates_num(self):
        """``(J, det J, q', q'')`` ``(16,)`` at ``q`` from a tool path's ``x'``, ``x''``, in one generated call:
        ``q' = J^-1 x'``, ``q'' = J^-1 (x'' - J' q')`` by the closed-form cofactors of ``J`` (the arithmetic of
        :class:`armtraj._linalg.CheckedInverse`: rows of ``adj J`` are ``b x c``, ``c x a``, ``a x b`` of its columns),
        ``J' q'`` from :attr:`jacobian_rate_sym` at the ``q'`` just computed (straight-line code:
        :func:`armtraj._dynamics_codegen.lambdify_program`)."""
        def build():
            import sympy as sp

            q, qd, _, l = _paper_symbols()
            dx, ddx = sp.symbols("dx1:4", real=True), sp.symbols("ddx1:4", real=True)
            det, inv_det = sp.symbols("det inv_det", real=True)
            J = self.jacobian_sym
            a, b, c = (J[:, j] for j in range(3))
            adj = [b.cross(c), c.cross(a), a.cross(b)]
            assignments = [(det, a.dot(adj[0])), (inv_det, 1 / det)]
            assignments += [(qd[i], sum(adj[i][k] * dx[k] for k in range(3)) * inv_det) for i in range(3)]
            rest = [ddx[i] - e for i, e in enumerate(self.jacobian_rate_sym * sp.Matrix(qd))]
            ddq = [sum(adj[i][k] * rest[k] for k in range(3)) * inv_det for i in range(3)]
            return (*q, *dx, *ddx, *l), [*J, det, *qd, *ddq], assignments

        from ._dynamics_codegen import lambdify_program

        return cached_entries(f"{_PAPER_DERIVATION}|{self.kind}|path_rates", build, (16,), lambdify=lambdify_program)

    @cached_property
    def origins_num(self):
        def build():
            q, _, _, l = _paper_symbols()
            return (*q, *l), [T[i, 3] for T in self.transforms for i in range(3)]

        return self._entries("origins", build, (4, 3))

    @lru_cache(maxsize=None)
    def ik_num(self, elbow):
        def build():
            _, _, x, l = _paper_symbols()
            return (*x, *l), self.ik_sym(elbow)

        return self._entries(f"ik-{elbow}", build, (3,))


@lru_cache(maxsize=None)
def _paper_forms(kind: str) -> _PaperForms:
    if kind == "articulated":
        return _PaperForms(kind, "articulated (RRR)", _articulated_dh, articulated_ik_sym, True)
    return _PaperForms(kind, "cartesian (PPP)", _cartesian_dh, cartesian_ik_sym, False)


def _paper_rows(kind, lengths):
    """The paper's tables with their lengths, as :class:`Revolute`/:class:`Prismatic` rows."""
    l1, l2, l3 = lengths
    if kind == "articulated":  # paper Fig. 3
        return [Revolute(d=l1, alpha=-pi / 2), Revolute(a=l2), Revolute(a=l3)]
    # theta = (90, 90, 0) deg, d = q_i + l_i, alpha = (90, -90, 0) deg (see _cartesian_dh)
    return [Prismatic(theta=pi / 2, offset=l1, alpha=pi / 2), Prismatic(theta=pi / 2, offset=l2, alpha=-pi / 2),
            Prismatic(offset=l3)]


class Manipulator(Robot):
    """One of the paper's 3-DoF arms: a DH table (symbolic) and its link lengths (m).

    A :class:`armtraj.robot.Robot` (so ``pose``, ``geometric_jacobian``,
    ``ik_pose`` work as for any arm) whose position kinematics and IK are the
    paper's closed forms, behind the same contract: ``ik(x, q0=None,
    **options)`` (``elbow`` one of the options), ``symbols = (q, qd, params)``
    with the lengths ``l_i`` as the params. Joint vectors ``q`` are ``(..., 3)`` in rad
    (revolute) or m (prismatic); task-space points are ``(..., 3)`` in m,
    ordered ``(x, y, z)``. Every numeric method is vectorised over the leading axes.

    >>> arm = articulated(0.3, 0.3, 0.3)
    >>> q = arm.ik([0.2, 0.01, 0.7])
    >>> np.round(q, 4)
    array([ 0.05  , -0.3772, -1.4589])
    >>> np.allclose(arm.fk(q), [0.2, 0.01, 0.7])
    True
    """

    def __init__(self, kind: str, lengths: Sequence[float]):
        if kind not in ("articulated", "cartesian"):
            raise ValueError(f"kind must be 'articulated' or 'cartesian', got {kind!r}")
        if lengths is None or isinstance(lengths, (str, bytes, dict, set)) or not hasattr(lengths, "__len__"):
            raise ValueError(f"lengths must be three link lengths (l1, l2, l3) in m, got {lengths!r}")
        if len(lengths) != 3:
            raise ValueError(f"lengths must be three link lengths (l1, l2, l3) in m, got {len(lengths)}")
        # each one number (a list for l1 is an error naming l1, not numpy's "inhomogeneous shape")
        lengths = tuple(_validate.positive(v, f"l{i + 1}") for i, v in enumerate(lengths))
        self._kind = kind
        self._lengths = lengths
        self._forms = _paper_forms(kind)
        super().__init__(_paper_rows(kind, lengths), name=self._forms.name)

    def __repr__(self) -> str:
        return f"Manipulator(kind={self._kind!r}, lengths={self._lengths!r})"

    def __eq__(self, other):
        return type(other) is type(self) and (other._kind, other._lengths) == (self._kind, self._lengths)

    def __hash__(self):
        return hash((self._kind, self._lengths))

    @cached_property
    def _key(self) -> str:
        # its symbolic forms are the paper's, in l_i (symbols[2]), not its rows': derived code keyed apart
        return f"{Robot._key.func(self)}|paper-{self._kind}"

    @property
    def kind(self) -> str:
        """``"articulated"`` or ``"cartesian"``."""
        return self._kind

    @property
    def lengths(self) -> tuple[float, float, float]:
        """``(l1, l2, l3)`` in m."""
        return self._lengths

    # --- symbolic forms (for the book) ---
    @property
    def dh(self):
        """The DH table, rows ``(theta, d, a, alpha, joint)`` with symbols ``q_i, l_i``."""
        return self._forms.dh

    @property
    def link_transforms_sym(self) -> list:
        """``[A_1, A_2, A_3]``: the DH rows' transforms in ``q_i, l_i`` (what :mod:`armtraj.dynamics` derives from)."""
        from .symbolic.kinematics import dh_transform

        return [dh_transform(row) for row in self.dh]

    def dh_table(self) -> sympy.Matrix:
        """The DH table as a SymPy matrix, one row per link: ``(theta, d, a, alpha)``, angles in rad.

        Returns
        -------
        sympy.Matrix, shape (3, 4)
            Entries in the symbols ``q_i`` (rad or m) and ``l_i`` (m).
        """
        import sympy as sp

        return sp.Matrix([[r.theta, r.d, r.a, r.alpha] for r in self.dh])

    @property
    def symbols(self) -> tuple:
        """``(q, qd, params)``, as :attr:`armtraj.Robot.symbols`: the joints, joint rates and the lengths ``l_i``.

        The symbolic forms (:attr:`dh`, :attr:`fk_sym`, ...) are written in them;
        :attr:`params` gives the lengths' values by name. The task-space symbols
        of :meth:`ik_sym` are :attr:`task_symbols`.
        """
        q, qd, _, lengths = _paper_symbols()
        return q, qd, lengths

    @property
    def task_symbols(self) -> tuple:
        """``(x, y, z)``: the SymPy symbols of the tool point that :meth:`ik_sym` is written in."""
        return _paper_symbols()[2]

    @property
    def params(self) -> dict:
        """The lengths by the names of their symbols: ``{"l1": l1, "l2": l2, "l3": l3}`` (m)."""
        return {s.name: v for s, v in zip(_paper_symbols()[3], self._lengths)}

    @property
    def transforms_sym(self) -> list:
        """``[T_0^0, ..., T_0^3]`` in ``q_i, l_i``."""
        return self._forms.transforms

    @property
    def fk_sym(self):
        """End-effector position (3x1) in ``q_i, l_i``."""
        return self._forms.fk_sym

    @property
    def jacobian_sym(self):
        """Linear geometric Jacobian ``J_v`` (3x3) in ``q_i, l_i``."""
        return self._forms.jacobian_sym

    @property
    def jacobian_rate_sym(self):
        """``dJ_v/dt`` (3x3) in ``q_i, qd_i, l_i``."""
        return self._forms.jacobian_rate_sym

    def ik_sym(self, elbow: str = "down") -> sympy.Matrix:
        """The closed-form IK (3x1) in ``x, y, z, l_i``.

        Parameters
        ----------
        elbow : {"down", "up"}
            Branch of the articulated arm (the cartesian arm has one).

        Returns
        -------
        sympy.Matrix, shape (3, 1)
            ``(q1, q2, q3)`` in the symbols ``x, y, z`` (m) and ``l_i`` (m).
        """
        return self._forms.ik_sym(self._elbow(elbow))

    # --- numeric ---
    def _joint_columns(self, q, name="q"):
        q = _validate.as_vectors(q, name)
        return (q[..., 0], q[..., 1], q[..., 2])

    def fk(self, q: npt.ArrayLike) -> np.ndarray:
        """End-effector position ``(..., 3)`` (m) of joint vectors ``q`` ``(..., 3)`` (the paper's closed form).

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad (revolute) or m (prismatic).

        Returns
        -------
        ndarray, shape (..., 3)
            Tool point ``(x, y, z)``, m.
        """
        return self._forms.fk_num(*self._joint_columns(q), *self.lengths)

    def jacobian(self, q: npt.ArrayLike) -> np.ndarray:
        """Linear Jacobian ``J_v`` ``(..., 3, 3)``: ``xdot = J_v(q) @ qdot``.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (..., 3, 3)
            m/s per rad/s (revolute columns) or per m/s (prismatic columns).
        """
        return self._forms.jacobian_num(*self._joint_columns(q), *self.lengths)

    def jacobian_rate(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``dJ_v/dt`` ``(..., 3, 3)`` at joint positions ``q`` moving with velocity ``qd``.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.
        qd : array_like, shape (..., 3)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 3, 3)
            Time derivative of :meth:`jacobian`, per second.
        """
        return self._forms.jacobian_rate_num(*self._joint_columns(q), *self._joint_columns(qd, "qd"), *self.lengths)

    def velocity_bias(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """``(dJ_v/dt) qd`` ``(..., 3)``: the part of the end-effector acceleration due to ``qd`` alone.

        ``xdd = J_v qdd + (dJ_v/dt) qd``, lambdified as one vector expression.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.
        qd : array_like, shape (..., 3)
            Joint velocities, rad/s or m/s.

        Returns
        -------
        ndarray, shape (..., 3)
            m/s^2.
        """
        return self._forms.bias_num(*self._joint_columns(q), *self._joint_columns(qd, "qd"), *self.lengths)

    def _path_rates(self, q, dx, ddx):
        """``(J, det J, q', q'')`` of a tool path at joint vectors ``q`` ``(N, 3)`` from its ``x'``, ``x''`` ``(N, 3)``, in
        one generated call (:attr:`_PaperForms.path_rates_num`; :meth:`armtraj.RobotIK._path_rates`); None where ``J``'s
        entries are so small or large that :class:`armtraj._linalg.CheckedInverse` would rescale them (its cofactors
        would under- or overflow): the caller inverts ``J`` there. A singular ``J`` gives rates that are not finite:
        the caller refuses it from ``J`` and ``det J`` first."""
        with np.errstate(all="ignore"):
            out = self._forms.path_rates_num(*q.T, *dx.T, *ddx.T, *self.lengths).T  # (16, N): each entry contiguous
        J = np.moveaxis(out[:9].reshape(3, 3, -1), -1, 0)  # (a view: no copy)
        out = out.T
        if _unit_free(J)[1] != 1.0:
            return None
        return J, out[:, 9], out[:, 10:13], out[:, 13:]

    def joint_origins(self, q: npt.ArrayLike) -> np.ndarray:
        """Frame origins ``o_0 .. o_3`` ``(..., 4, 3)`` (m), from the paper's simplified transforms.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (..., 4, 3)
            Origins of frames 0 to 3, m.
        """
        return self._forms.origins_num(*self._joint_columns(q), *self.lengths)

    def _elbow(self, elbow):
        return _validate.choice(elbow, "elbow", ELBOWS)

    def reachable(self, x: npt.ArrayLike) -> np.ndarray:
        """Boolean ``(...)``: which points of ``x`` ``(..., 3)`` the arm can reach.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Tool points, m.

        Returns
        -------
        ndarray of bool, shape (...)
            ``True`` inside the articulated arm's reachable shell (always for the cartesian arm).
        """
        x = _validate.as_vectors(x, "x")
        if self.kind != "articulated":
            return np.ones(x.shape[:-1], dtype=bool)
        return ~_out_of_reach(x, self.lengths)[0]

    def check_reach(self, x: npt.ArrayLike) -> None:
        """Raise ``ValueError`` if any point of ``x`` ``(..., 3)`` is out of reach.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Tool points, m. The message names the first point out of reach,
            its distance from the shoulder and the reachable shell.
        """
        self._check_reach(_validate.as_vectors(x, "x"))

    def _check_reach(self, x) -> None:
        if self.kind != "articulated":
            return  # the paper's cartesian arm has unlimited prismatic strokes
        xs, lengths, unit = self._in_float_range(x)
        bad, dist2, lo, hi = _out_of_reach(xs, lengths)
        if np.any(bad):
            i = tuple(int(k) for k in np.argwhere(bad)[0]) if bad.ndim else ()
            p = x[i] if i else x
            px, py, pz = (float(c) for c in xs[i])
            dist, lo, hi = hypot(px, py, pz - lengths[0]) * unit, lo * unit, hi * unit  # (no overflow)
            side, miss = ("beyond", dist - hi) if dist > hi else ("inside", lo - dist)
            raise ValueError(
                f"point {[round(float(c), 6) for c in p]}{f' at index {i}' if i else ''} is out of reach: "
                f"it is {dist:.6g} m from the shoulder (0, 0, l1), {miss:.3g} m {side} the "
                f"reachable shell [{lo:.6g}, {hi:.6g}] m"
            )

    def _in_float_range(self, x):
        """``(x / u, lengths / u, u)``: the problem in units where squares of lengths are floats (``u = 1`` usually).

        The closed forms square the lengths: arms of 1e-200 m (or 1e200 m)
        would underflow (overflow); angles do not depend on the unit.
        """
        u = max(self._lengths)
        if 1e-50 < u < 1e50:  # fourth powers (D^2) stay floats
            return x, self._lengths, 1.0
        return x / u, tuple(v / u for v in self._lengths), u

    #: :meth:`ik` solves every target on its own, in closed form, on the branch ``elbow`` names: along a
    #: continuous path it is continuous (up to whole turns), so callers need no continuation.
    closed_form_ik = True

    def ik(self, x: npt.ArrayLike, q0: npt.ArrayLike | None = None, *, elbow: str = "down",
           **options: Any) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
        """Joint vectors ``(..., 3)`` that put the end effector at ``x`` ``(..., 3)`` (m): the paper's closed forms.

        The contract of :meth:`armtraj.Robot.ik` (``x, q0=None, **options``).
        Articulated arm: the paper's geometric solution, ``elbow="down"`` (the
        paper's choice, q3 <= 0) or ``"up"``. A point out of reach, or one whose
        solution leaves the position limits (:attr:`qlim`, none unless given by
        :meth:`with_limits`), is a ``ValueError`` saying how far, or which joint
        by how much.

        Parameters
        ----------
        x : array_like, shape (..., 3)
            Tool points, m.
        q0 : array_like, shape (3,) or (..., 3), optional
            Reference joint vectors: each revolute angle is moved by the whole
            turns that bring it nearest ``q0`` (the closed form gives
            ``(-pi, pi]``), then into the limits if it is outside them.
        elbow : {"down", "up"}
            Branch of the articulated arm (the cartesian arm has one).
        **options
            ``return_mask`` (bool): return ``(q, ok)``, NaN rows where ``ok`` is
            False, instead of raising. ``tol``, ``max_iter``, ``restarts``,
            ``seed``: the numeric IK's options, checked as there; the closed form
            meets any tolerance (to rounding) without iterating.

        Returns
        -------
        q : ndarray, shape (..., 3)
            Joint positions, rad (revolute) or m (prismatic).
        ok : ndarray of bool, shape (...), only with ``return_mask=True``
        """
        elbow = self._elbow(elbow)
        return_mask = self._closed_form_options(options)
        x = _validate.as_vectors(x, "x")
        out = self._out_of_reach_mask(x) if return_mask else None
        if not return_mask:
            self._check_reach(x)
        xs, lengths, unit = self._in_float_range(x)
        if out is not None and out.any():  # (masked below) a point in reach stands in: no overflow from far points
            xs = np.where(out[..., None], (lengths[1], 0.0, lengths[0] + lengths[2]), xs)
        q = self._forms.ik_num(elbow)(xs[..., 0], xs[..., 1], xs[..., 2], *lengths)
        if unit != 1.0 and self._kind == "cartesian":  # prismatic joints: lengths, back in the caller's unit
            q = q * unit
        if q0 is not None and self._kind == "articulated":
            q = nearest_turn(q, _validate.as_vectors(q0, "q0", width=3))
        q, inside = self._within_limits(q, x, elbow, raise_=not return_mask)
        if not return_mask:
            return q
        ok = ~out & inside
        q = np.where(ok[..., None], q, np.nan)
        return q, ok

    @cached_property
    def _has_position_limits(self) -> bool:
        """Whether any joint has position limits (rebuilt by :meth:`with_limits`, as every limit-dependent cache)."""
        return bool(np.isfinite(self.qlim).any())

    def _closed_form_options(self, options) -> bool:
        """``return_mask`` from ``options``; the numeric IK's options checked as there; anything else refused."""
        if not options:
            return False
        from .ik import _checked_options

        unknown = sorted(set(options) - {"return_mask", "tol", "max_iter", "restarts", "seed"})
        if unknown:
            raise ValueError(f"Manipulator.ik takes the options ['elbow', 'return_mask', 'tol', 'max_iter', 'restarts', "
                             f"'seed'], got {unknown}")
        _checked_options(options.get("tol", 1e-9), options.get("max_iter", 30), options.get("restarts", 100),
                         options.get("seed", 0))
        return _validate.flag(options.get("return_mask", False), "return_mask")

    def _out_of_reach_mask(self, x) -> np.ndarray:
        if self.kind != "articulated":
            return np.zeros(x.shape[:-1], dtype=bool)
        xs, lengths, _ = self._in_float_range(x)
        return _out_of_reach(xs, lengths)[0]

    def _within_limits(self, q, x, elbow, raise_):
        """``(q, inside)``: revolute angles by whole turns into the position limits, and which rows lie inside them.

        With ``raise_``, a row outside is a ``ValueError`` naming the point, the joint and the amount.
        """
        if not self._has_position_limits:
            return q, np.ones(q.shape[:-1], dtype=bool)
        tables = self._ik_tables
        flat = q.reshape(-1, 3)
        moved, inside = tables.into_limits(flat)
        if raise_ and not inside.all():
            i = int(np.flatnonzero(~inside)[0])
            joint, angle, excess = (v[0] for v in tables.limit_excess(flat[i:i + 1]))
            unit = "rad" if self.joint_types[joint] == "R" else "m"
            side, bound = ("above q_max", self.qlim[joint, 1]) if excess > 0 else ("below q_min", self.qlim[joint, 0])
            where = np.unravel_index(i, q.shape[:-1]) if q.ndim > 1 else ()
            raise ValueError(
                f"point {np.round(x.reshape(-1, 3)[i], 6).tolist()}{f' at index {tuple(int(k) for k in where)}' if where else ''}"
                f" is reached only outside the position limits: the {elbow!r} branch puts joint {joint + 1} at "
                f"{angle:.6g} {unit}, {abs(excess):.3g} {unit} {side} = {bound:.6g} {unit}"
            )
        q = np.where(inside[:, None], moved, flat).reshape(q.shape)
        return q, inside.reshape(q.shape[:-1])

    def _on_singular_surface(self, x) -> np.ndarray:
        """Mask ``(...)`` of tool points on the elbow's singular surfaces to within rounding (articulated arm).

        At ``|x - shoulder| = l2 + l3`` (stretched) or ``|l2 - l3|`` (folded)
        ``cos q3 = D = +-1``; a point there in exact arithmetic has ``1 - |D|``
        of the order of rounding, and the IK's ``sin q3 = sqrt(1 - D^2)`` is
        then about ``sqrt(eps) ~ 1e-8``, not 0: the volume ratio alone cannot
        tell it from a regular configuration. Within 16 roundings of ``D``
        (relative to the terms it is computed from) the point is singular.
        """
        if self._kind != "articulated":
            return np.zeros(np.shape(x)[:-1], dtype=bool)
        x, (l1, l2, l3), _ = self._in_float_range(x)
        dz = x[..., 2] - l1
        dist2 = x[..., 0] ** 2 + x[..., 1] ** 2 + dz * dz
        D = (dist2 - l2 * l2 - l3 * l3) / (2 * l2 * l3)
        slack = 16 * np.finfo(float).eps * (dist2 + l2 * l2 + l3 * l3) / (2 * l2 * l3)
        return 1 - np.abs(D) <= slack

    def manipulability(self, q: npt.ArrayLike) -> np.ndarray:
        """``|det J_v(q)|`` ``(...)``: zero on the singular surfaces.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (...)
            m^3 (articulated arm, per rad^3) or dimensionless (cartesian arm).
        """
        return np.abs(np.linalg.det(self.jacobian(q)))

    def singularity_measure(self, q: npt.ArrayLike) -> np.ndarray:
        """Volume ratio ``|det J_v| / (||J_v||_F / sqrt(3))^3`` ``(...)`` in [0, 1]: 0 is singular.

        Scale free (the same for any link-length unit), 1 only when ``J_v`` is a
        multiple of a rotation, and it goes to zero at *every* singularity,
        including the shoulder singularity on the z axis, where one column of
        ``J_v`` shrinks with the distance from the axis (a column-normalised
        ratio such as Hadamard's would cancel that and miss it).

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (...)
            Dimensionless, in [0, 1].
        """
        return volume_ratio(self.jacobian(q))

    def joint_velocity(self, q: npt.ArrayLike, xdot: npt.ArrayLike) -> np.ndarray:
        """Inverse velocity kinematics ``qdot = J_v(q)^-1 xdot`` ``(..., 3)``.

        Raises ``ValueError`` where ``J_v`` is singular (volume ratio
        :meth:`singularity_measure` below ``SINGULAR_TOL``) instead of
        returning huge or NaN velocities.

        Parameters
        ----------
        q : array_like, shape (..., 3)
            Joint positions, rad or m.
        xdot : array_like, shape (..., 3)
            Tool-point velocities, m/s.

        Returns
        -------
        ndarray, shape (..., 3)
            Joint velocities, rad/s or m/s.
        """
        jac = self.jacobian(q)
        xdot = _validate.as_vectors(xdot, "xdot")
        return solve_checked(jac, np.broadcast_to(xdot, np.broadcast_shapes(jac.shape[:-1], xdot.shape)), label="J_v")


def articulated(l1: float = 0.3, l2: float = 0.3, l3: float = 0.3) -> Manipulator:
    """The paper's 3-DoF articulated (RRR) arm, DH table of Fig. 3, lengths in m.

    Parameters
    ----------
    l1, l2, l3 : float
        Base height, upper-arm and forearm lengths, m (positive).

    Returns
    -------
    Manipulator
        With the paper's closed-form IK (``elbow="down"`` or ``"up"``).

    Examples
    --------
    >>> arm = articulated()
    >>> arm.kind, arm.n, arm.joint_types
    ('articulated', 3, 'RRR')
    """
    return Manipulator("articulated", (l1, l2, l3))


def cartesian(l1: float = 0.3, l2: float = 0.3, l3: float = 0.3) -> Manipulator:
    """The paper's 3-DoF cartesian (PPP) arm, lengths in m.

    Parameters
    ----------
    l1, l2, l3 : float
        Offsets of the three prismatic joints, m (positive).

    Returns
    -------
    Manipulator
        With the paper's closed-form IK.

    Examples
    --------
    >>> arm = cartesian()
    >>> arm.kind, arm.joint_types
    ('cartesian', 'PPP')
    """
    return Manipulator("cartesian", (l1, l2, l3))
