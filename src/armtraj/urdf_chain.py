"""The serial chain a URDF describes, as frozen data: joints, origins, limits, inertials, and its kinematics.

:func:`armtraj.urdf.read_urdf` builds a :class:`UrdfChain` from a file; the classes
here are what it holds: each moving joint (:class:`UrdfJoint`: its :class:`Origin`,
unit axis and :class:`JointLimits` as written), the runs of fixed joints between
them, and per moving joint the :class:`Inertial` of everything it moves rigidly,
merged in its link's frame. The chain's pose and 6 x n geometric Jacobian come from
the SymPy chain of :mod:`armtraj.symbolic.chain` (the file's numbers as exact
SymPy numbers) as straight-line code (:func:`armtraj.symbolic.chain.chain_program`), lambdified through :mod:`armtraj._codegen` (disk cached, keyed by
the chain's numbers) and vectorised over ``(..., n)`` configurations; nothing here
reads XML. :func:`armtraj.from_urdf` makes the same chain an :class:`armtraj.Robot`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
import numpy.typing as npt

from . import _validate
from ._codegen import cached_entries

__all__ = ["Origin", "JointLimits", "JointDynamics", "UrdfJoint", "Inertial", "UrdfLink", "UrdfChain"]

#: Significant digits of the SymPy Floats built from the file's numbers: 17 reproduce every double.
_DPS = 17

#: Version of the derivations below: part of every cache key.
_DERIVATION = "urdf-chain-1"


@dataclass(frozen=True)
class Origin:
    """A URDF ``<origin>``: translation ``xyz`` (m), then fixed-axis roll-pitch-yaw ``rpy`` (rad).

    >>> np.round(Origin(xyz=(1.0, 0.0, 0.0), rpy=(0.0, 0.0, np.pi / 2)).matrix(), 12) + 0.0
    array([[ 0., -1.,  0.,  1.],
           [ 1.,  0.,  0.,  0.],
           [ 0.,  0.,  1.,  0.],
           [ 0.,  0.,  0.,  1.]])
    """

    xyz: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rpy: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def matrix(self) -> np.ndarray:
        """The 4 x 4 transform, numeric (:func:`armtraj.symbolic.chain.origin_transform` lambdified).

        Returns
        -------
        ndarray, shape (4, 4)
        """
        return _origin_function()(*self.xyz, *self.rpy)

    def sym(self):
        """The 4 x 4 transform as a SymPy matrix of Floats.

        Returns
        -------
        sympy.Matrix
            :func:`armtraj.symbolic.chain.origin_transform` of the numbers: integers
            exact, others Floats of 17 significant digits (every double exactly).

        Examples
        --------
        >>> Origin(xyz=(0.1, 0.0, 0.0)).sym()[0, 3]
        0.10000000000000001
        """
        from .symbolic.chain import origin_transform

        return origin_transform([_exact(v) for v in self.xyz], [_exact(v) for v in self.rpy])


def _exact(v: float):
    """A file's number in SymPy: an Integer when it is one (``cos(0)`` stays exact), else a Float of 17 digits."""
    import sympy as sp

    return sp.Integer(int(v)) if float(v).is_integer() else sp.Float(v, _DPS)


@lru_cache(maxsize=None)
def _origin_function():
    def build():
        import sympy as sp

        from .symbolic.chain import origin_transform

        x, y, z, r, p, w = args = sp.symbols("x y z roll pitch yaw", real=True)
        return args, list(origin_transform((x, y, z), (r, p, w)))

    return cached_entries(f"{_DERIVATION}|origin", build, (4, 4))


@dataclass(frozen=True)
class JointLimits:
    """A joint's ``<limit>`` as urdfdom reads it: position (rad or m), velocity (per s) and effort (N m or N).

    An absent ``lower`` or ``upper`` of a revolute or prismatic joint is 0 (URDF's default);
    ``None`` where there is no number: a continuous joint's position limits, and every
    field of a continuous joint without ``<limit>``.
    """

    lower: float | None = None
    upper: float | None = None
    velocity: float | None = None
    effort: float | None = None


@dataclass(frozen=True)
class JointDynamics:
    """A joint's ``<dynamics>``: viscous ``damping`` (N m s/rad or N s/m) and Coulomb ``friction`` (N m or N).

    0 where the file gives none, as urdfdom (and pinocchio's ``model.damping``,
    ``model.friction``) reads them. Not part of the rigid-body dynamics
    (:mod:`armtraj.dynamics`, pinocchio's ``rnea``): a model of the drive's losses.
    """

    damping: float = 0.0
    friction: float = 0.0


@dataclass(frozen=True)
class UrdfJoint:
    """One ``<joint>`` as written: name, type, the links it joins, origin, unit axis, limits, mimic, dynamics.

    ``axis`` is ``None`` for a fixed joint (it has none); ``mimic`` names the joint
    this one copies, else ``None``.
    """

    name: str
    type: str
    parent: str
    child: str
    origin: Origin
    axis: tuple[float, float, float] | None
    limits: JointLimits
    mimic: str | None = None
    dynamics: JointDynamics = JointDynamics()


@dataclass(frozen=True)
class Inertial:
    """A body's mass (kg), centre of mass and inertia about it (kg m^2), as a URDF ``<inertial>`` writes them.

    ``origin.xyz`` is the centre of mass and ``origin.rpy`` turns the axes in which
    ``inertia`` (3 x 3, symmetric, rows of a tuple) is written, both in the link's
    frame.
    """

    mass: float
    origin: Origin
    inertia: tuple[tuple[float, float, float], ...]

    def in_link_axes(self) -> tuple[float, np.ndarray, np.ndarray]:
        """The mass, the centre of mass, and the inertia about it turned into the link frame's axes.

        Returns
        -------
        tuple
            ``(mass, com (3,), R I R^T (3, 3))`` with ``R`` the rotation of ``origin.rpy``.

        Examples
        --------
        >>> body = Inertial(1.0, Origin(rpy=(0.0, 0.0, np.pi / 2)), ((1.0, 0, 0), (0, 2.0, 0), (0, 0, 3.0)))
        >>> np.round(np.diag(body.in_link_axes()[2]), 12).tolist()
        [2.0, 1.0, 3.0]
        """
        T = self.origin.matrix()
        R = T[:3, :3]
        return self.mass, T[:3, 3].copy(), R @ np.array(self.inertia) @ R.T


@dataclass(frozen=True)
class UrdfLink:
    """One ``<link>``: its name and its inertial (``None`` when the file gives none: no mass)."""

    name: str
    inertial: Inertial | None


@dataclass(frozen=True)
class UrdfChain:
    """The serial chain of a URDF from ``base`` to ``tip`` (build it with :func:`armtraj.urdf.read_urdf`).

    Attributes
    ----------
    name : str
        The ``<robot name>``.
    base, tip : str
        The links the chain starts and ends at.
    joints : tuple of UrdfJoint
        The n moving joints, base to tip.
    fixed : tuple of tuple of UrdfJoint
        n + 1 runs of fixed joints: ``fixed[i]`` lies between moving joint ``i - 1``
        (the base for ``i = 0``) and moving joint ``i``; ``fixed[n]`` leads to the tip.
        They are folded into :attr:`origins` and :attr:`tool`.
    links : tuple of UrdfLink
        The child link of every moving joint, as written.
    inertials : tuple of Inertial
        Per moving joint, the inertial of everything it carries up to the chain's next
        moving joint (its child link, every link fixed to it, on the chain or off it,
        and the links behind moving joints off the chain, held at zero) merged, in the
        child link's frame (``origin.rpy = 0``: the inertia in that frame's axes); a
        massless body has its centre of mass at the frame's origin.
    body_links : tuple of tuple of str
        The links merged into each of :attr:`inertials`.
    excluded : tuple of str
        The file's moving joints that are not on the chain (a gripper's fingers, a
        branch, joints above ``base`` or beyond ``tip``). Those the chain carries are
        held at zero, their links' masses merged into the body that carries them (as
        pinocchio's dynamics at its neutral configuration, with those joints still);
        those above ``base`` are in no inertial. A mimic joint is held at zero too,
        even where it mimics a joint of the chain.
    """

    name: str
    base: str
    tip: str
    joints: tuple[UrdfJoint, ...]
    fixed: tuple[tuple[UrdfJoint, ...], ...]
    links: tuple[UrdfLink, ...]
    inertials: tuple[Inertial, ...]
    body_links: tuple[tuple[str, ...], ...]
    excluded: tuple[str, ...] = ()

    @property
    def n(self) -> int:
        """Number of moving joints."""
        return len(self.joints)

    @property
    def names(self) -> tuple[str, ...]:
        """The moving joints' names, base to tip."""
        return tuple(j.name for j in self.joints)

    @property
    def joint_types(self) -> str:
        """One letter per joint: ``"R"`` (revolute or continuous) or ``"P"`` (prismatic)."""
        return "".join("P" if j.type == "prismatic" else "R" for j in self.joints)

    @property
    def origins(self) -> np.ndarray:
        """``(n, 4, 4)``: joint ``i``'s frame at ``q_i = 0`` in link ``i - 1``'s frame (the base's for ``i = 0``), fixed joints folded in."""
        return np.array([_product(run + (j,)) for run, j in zip(self.fixed, self.joints)])

    @property
    def tool(self) -> np.ndarray:
        """``(4, 4)``: the tip link's frame in the last moving link's frame (the fixed joints after it)."""
        return _product(self.fixed[-1])

    def limit_arrays(self) -> dict[str, np.ndarray | None]:
        """The limits per joint as arrays, in the fields of :class:`armtraj.Limits`.

        Returns
        -------
        dict
            ``q_min``, ``q_max``: the numbers read (:class:`JointLimits`), ``-inf`` /
            ``inf`` where a joint has none (continuous); ``vmax``, ``effort``: ``inf``
            where a joint has none (a continuous joint without ``<limit>``), as
            pinocchio's ``model.lowerPositionLimit``, ``velocityLimit``, ... hold them;
            a field is ``None`` when no joint has it. (:func:`armtraj.from_urdf`
            reads ``lower == upper`` and a 0 rate as "not given".)

        Examples
        --------
        >>> from armtraj.urdf import TWO_LINK_URDF, read_urdf
        >>> chain = read_urdf(TWO_LINK_URDF)
        >>> chain.limit_arrays()["q_max"].tolist(), chain.limit_arrays()["effort"].tolist()
        ([1.5, 0.0], [0.0, 0.0])
        """
        lim = [j.limits for j in self.joints]

        def field(attr, missing):
            values = [getattr(x, attr) for x in lim]
            if all(v is None for v in values):
                return None
            return np.array([missing if v is None else v for v in values], dtype=float)

        return {"q_min": field("lower", -math.inf), "q_max": field("upper", math.inf), "vmax": field("velocity", math.inf),
                "effort": field("effort", math.inf)}

    def inertial_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The merged :attr:`inertials` as arrays: what :class:`armtraj.dynamics.Inertials` takes.

        Returns
        -------
        tuple
            ``(mass (n,), com (n, 3), inertia (n, 3, 3))``, kg, m and kg m^2 (about the
            centre of mass, axes of the link frame).

        Examples
        --------
        >>> from armtraj.urdf import TWO_LINK_URDF, read_urdf
        >>> mass, com, inertia = read_urdf(TWO_LINK_URDF).inertial_arrays()
        >>> mass.tolist(), com[1].tolist()
        ([1.0, 0.5], [0.25, 0.0, 0.0])
        """
        mass = np.array([b.mass for b in self.inertials])
        com = np.array([b.origin.xyz for b in self.inertials])
        inertia = np.array([b.inertia for b in self.inertials])
        return mass, com, inertia

    # --- the symbolic chain (SymPy; used on a cache miss) ---
    def joints_sym(self, q: Sequence | None = None) -> tuple:
        """The chain as :class:`armtraj.symbolic.chain.ChainJoint` rows (SymPy).

        Each row's origin is its run of fixed joints and its own origin multiplied
        out (the numbers as in :meth:`Origin.sym`).

        Parameters
        ----------
        q : sequence of sympy.Symbol, optional
            The joint variables, n of them; default ``q1..qn`` (real).

        Returns
        -------
        tuple of ChainJoint

        Raises
        ------
        ValueError
            If ``q`` does not hold n symbols.

        Examples
        --------
        >>> from armtraj.urdf import TWO_LINK_URDF, read_urdf
        >>> read_urdf(TWO_LINK_URDF).joints_sym()[1].transform[:3, 3].T
        Matrix([[q2 + 1.5, 0, 0]])
        """
        import sympy as sp

        from .symbolic.chain import ChainJoint

        if q is None:
            q = sp.symbols(f"q1:{self.n + 1}", real=True)
        if len(q) != self.n:
            raise ValueError(f"q must hold {self.n} symbols (one per joint), got {len(q)}")
        return tuple(
            ChainJoint(_product_sym(run + (j,)), tuple(_exact(a) for a in j.axis), "P" if j.type == "prismatic" else "R", qi)
            for run, j, qi in zip(self.fixed, self.joints, q)
        )

    def tool_sym(self) -> "sympy.Matrix":  # noqa: F821
        """:attr:`tool` as a SymPy matrix (identity when the tip is the last moving link).

        Returns
        -------
        sympy.Matrix
            4 x 4.
        """
        return _product_sym(self.fixed[-1])

    # --- numeric kinematics, through the disk cache ---
    @cached_property
    def _key(self) -> str:
        runs = [tuple((f.origin.xyz, f.origin.rpy) for f in run) for run in self.fixed]
        moving = [(j.type == "prismatic", j.axis, j.origin.xyz, j.origin.rpy) for j in self.joints]
        return f"{_DERIVATION}|{moving!r}|{runs!r}"

    @cached_property
    def _derived(self):
        """``(q, program)``: the chain's kinematics as straight-line code (:func:`armtraj.symbolic.chain.chain_program`)."""
        import sympy as sp

        from .symbolic.chain import chain_program

        from .dh_rows import snapped, snapped_joints

        q = sp.symbols(f"q1:{self.n + 1}", real=True)
        return q, chain_program(snapped_joints(self.joints_sym(q)), tool=snapped(self.tool_sym()))

    def _generated(self, what: str, shape: tuple):
        from ._dynamics_codegen import lambdify_program

        def build():
            q, prog = self._derived
            exprs = list(prog.tool_pose[:3, :]) if what == "pose" else list(prog.jacobian)
            return q, exprs, prog.needed(exprs)

        return cached_entries(f"program|{what}|{self._key}", build, shape, lambdify=lambdify_program)

    @cached_property
    def _pose_fn(self):
        return self._generated("pose", (3, 4))

    @cached_property
    def _jacobian_fn(self):
        return self._generated("jacobian", (6, self.n))

    def _columns(self, q):
        q = _validate.as_vectors(q, "q", width=self.n)
        return [q[..., i] for i in range(self.n)]

    def pose(self, q: npt.ArrayLike) -> np.ndarray:
        """The tip link's poses ``(..., 4, 4)`` in the base link's frame, for joint vectors ``q`` ``(..., n)``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad (revolute, continuous) or m (prismatic), base to tip.

        Returns
        -------
        ndarray, shape (..., 4, 4)
            Homogeneous transforms, m.

        Raises
        ------
        ValueError
            If ``q`` is not finite or its last axis is not n long.

        Examples
        --------
        >>> from armtraj.urdf import TWO_LINK_URDF, read_urdf
        >>> chain = read_urdf(TWO_LINK_URDF)
        >>> np.round(chain.pose([np.pi / 2, 0.0])[:3, 3], 12) + 0.0
        array([0. , 1.5, 0. ])
        """
        top = self._pose_fn(*self._columns(q))
        out = np.empty(top.shape[:-2] + (4, 4))
        out[..., :3, :] = top
        out[..., 3, :] = (0.0, 0.0, 0.0, 1.0)
        return out

    def geometric_jacobian(self, q: npt.ArrayLike) -> np.ndarray:
        """Geometric Jacobian ``(..., 6, n)`` at the tip: rows ``(v; omega)`` in the base link's frame.

        ``v`` is the velocity of the tip frame's origin (m/s per unit joint rate),
        ``omega`` the tip's angular velocity (rad/s per unit joint rate): pinocchio's
        ``LOCAL_WORLD_ALIGNED`` frame Jacobian, the Robotics Toolbox's ``jacob0``.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad or m, base to tip.

        Returns
        -------
        ndarray, shape (..., 6, n)

        Raises
        ------
        ValueError
            If ``q`` is not finite or its last axis is not n long.

        Examples
        --------
        >>> from armtraj.urdf import TWO_LINK_URDF, read_urdf
        >>> chain = read_urdf(TWO_LINK_URDF)
        >>> np.round(chain.geometric_jacobian([0.0, 0.0]), 12) + 0.0
        array([[0. , 1. ],
               [1.5, 0. ],
               [0. , 0. ],
               [0. , 0. ],
               [0. , 0. ],
               [1. , 0. ]])
        """
        return self._jacobian_fn(*self._columns(q))


def _product(joints: Sequence[UrdfJoint]) -> np.ndarray:
    T = np.eye(4)
    for j in joints:
        T = T @ j.origin.matrix()
    return T


def _product_sym(joints: Sequence[UrdfJoint]):
    import sympy as sp

    T = sp.eye(4)
    for j in joints:
        T = T * j.origin.sym()
    return T
