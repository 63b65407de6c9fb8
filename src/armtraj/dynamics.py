"""Rigid-body dynamics of a :class:`armtraj.Robot`: inverse dynamics, mass matrix, gravity and velocity terms.

The equations of motion of a serial arm,

.. math::

    \\tau = M(q)\\,\\ddot q + C(q, \\dot q)\\,\\dot q + g(q),

are derived once per kinematic chain with SymPy on the robot's own link transforms
(:mod:`armtraj.symbolic.dynamics`): by the recursive Newton-Euler algorithm
(Lynch & Park 2017, Sec. 8.3.2) and, for the mass matrix, the composite-rigid-body
algorithm (Featherstone 2008, Sec. 6.2); every numeric function here is that
derivation lambdified, kept in the disk cache of :mod:`armtraj._codegen` (keyed by
the robot's table, the derivation's version and the package's source) and
vectorised over samples. The derivation names the recursion's intermediate
vectors as it goes (the expressions would otherwise grow exponentially as trees
along the chain), and ``sympy.cse`` shares what is common within and across those
steps (:func:`armtraj._dynamics_codegen.lambdify_program`):

- :func:`inverse_dynamics` is the full Newton-Euler recursion;
- :func:`mass_matrix` is the composite-rigid-body recursion: the inertia beyond each
  joint, accumulated tip to base, and the force its unit acceleration needs, carried
  down the chain (the same matrix as the Newton-Euler recursion with ``qd = 0``, no
  gravity and ``qdd = e_j`` for column ``j``, at half the arithmetic; its lower
  triangle, mirrored: exactly symmetric);
- :func:`gravity` is the recursion at rest, :func:`coriolis` without gravity or
  acceleration.

The link inertials (:class:`Inertials`: mass, centre of mass and inertia about it in
each link's frame, as the Robotics Toolbox's DH links carry ``m``, ``r``, ``I``; the
motor inertia ``Jm`` and gear ratio ``G`` optional) are arguments of the generated
code, not part of it: one derivation serves every set of inertials of an arm.
The torques are those the joints must apply (``tau`` holds the arm still against
gravity: ``g(q)`` is the gravity *load*, as in pinocchio and the Toolbox); gravity
``g`` is an acceleration in the world frame (before the robot's base transform),
``(0, 0, -9.81)`` m/s^2 unless given. Friction is not modelled.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

from . import _validate
from ._dynamics_codegen import link_parameters, robot_function
from .dh_rows import AxisJoint

if TYPE_CHECKING:  # annotations only: armtraj.robot imports this module (Robot inherits RobotDynamics)
    from .robot import Robot

__all__ = ["Inertials", "inverse_dynamics", "mass_matrix", "gravity", "coriolis", "path_torque_coefficients",
           "RobotDynamics", "puma560_inertials", "to_pinocchio", "GRAVITY"]

#: Gravity's acceleration in the world frame (m/s^2): the base z-axis up.
GRAVITY = (0.0, 0.0, -9.81)

#: Relative tolerance of the symmetry, semi-definiteness and triangle checks of an inertia.
_INERTIA_RTOL = 1e-9


def _per_link(value, name, n, shape, default):
    if value is None:
        return np.full((n,) + shape, default, dtype=float)
    arr = _validate.array(value, name)
    if arr.shape != (n,) + shape:
        raise ValueError(f"{name} must have shape {(n,) + shape} (one entry per link), got shape {arr.shape}")
    return _validate.finite(arr.copy(), name)


def _check_inertia(I, physical):  # noqa: E741
    """``I`` (n, 3, 3) symmetrised, or ``ValueError`` naming the link and what is wrong.

    The tolerances are relative to the largest entry of all the links: a link whose every entry is
    rounding noise beside the arm's (iCub's URDF writes some as 1e-20 with a negative principal
    moment as large) is a massless link's, not a defect; one scale for all keeps the checks unit-free.
    """
    scale = np.full(len(I), max(float(np.abs(I).max(initial=0.0)), np.finfo(float).tiny))
    asym = np.abs(I - np.swapaxes(I, 1, 2)).max(axis=(1, 2))
    for i in np.flatnonzero(asym > _INERTIA_RTOL * scale):
        raise ValueError(
            f"inertia[{i}] must be symmetric (I = I^T), got I - I^T up to {asym[i]:.3g} kg m^2 "
            f"for entries up to {scale[i]:.3g}"
        )
    I = 0.5 * (I + np.swapaxes(I, 1, 2))  # noqa: E741
    lam = np.linalg.eigvalsh(I)  # ascending principal moments
    for i in np.flatnonzero(lam[:, 0] < -_INERTIA_RTOL * scale):
        raise ValueError(
            f"inertia[{i}] must be positive semi-definite, got a principal moment of {lam[i, 0]:.6g} kg m^2 "
            f"(principal moments {np.round(lam[i], 12).tolist()})"
        )
    if physical:
        gap = lam[:, 0] + lam[:, 1] - lam[:, 2]
        for i in np.flatnonzero(gap < -_INERTIA_RTOL * scale):
            raise ValueError(
                f"inertia[{i}]'s principal moments {np.round(lam[i], 12).tolist()} break the triangle inequality "
                f"(the two smaller must sum to at least the largest, as for any rigid body); pass physical=False "
                f"for lumped parameters that are no body's (as the Puma 560's published link 1)"
            )
    I.setflags(write=False)
    return I


@dataclass(frozen=True, eq=False)
class Inertials:
    """The links' masses, centres of mass and inertias, each in its link's own frame.

    As the Robotics Toolbox's DH links carry ``m``, ``r`` and ``I``: link ``i`` is
    the body that joint ``i`` moves, its frame is the frame of row ``i`` of the
    robot's table (for standard DH, frame ``i``, at the distal end of the link).

    Parameters
    ----------
    mass : array_like, shape (n,)
        kg, each >= 0.
    com : array_like, shape (n, 3)
        Centre of mass in the link's frame, m.
    inertia : array_like, shape (n, 3, 3)
        Inertia about the centre of mass, axes of the link's frame, kg m^2: symmetric
        (stored symmetrised) and positive semi-definite.
    Jm : array_like, shape (n,), optional
        Motor (rotor) inertia, kg m^2, each >= 0 (zeros when omitted).
    G : array_like, shape (n,), optional
        Gear ratio (ones when omitted); the joint sees ``G^2 Jm`` more inertia.
    physical : bool
        Also check the triangle inequality of the principal moments (true of every
        rigid body). ``False`` admits lumped parameters that are no single body's.
    missing : tuple of str, optional
        The links whose inertials the source does not give (zeros stand in: :func:`armtraj.from_urdf`
        names the links without ``<inertial>``). Every dynamics function refuses such inertials,
        a ``ValueError`` naming them; a link given mass 0 is massless, not missing.

    Raises
    ------
    ValueError
        Naming the argument (and link) whose shape or value is not valid.

    Examples
    --------
    >>> links = Inertials(mass=[1.0, 2.0], com=[[0.5, 0, 0], [0.5, 0, 0]], inertia=np.zeros((2, 3, 3)))
    >>> links.n, links.armature.tolist()
    (2, [0.0, 0.0])
    >>> Inertials(mass=[-1.0], com=[[0, 0, 0]], inertia=np.zeros((1, 3, 3)))
    Traceback (most recent call last):
    ...
    ValueError: mass must be >= 0 (kg), got -1.0 for link 0
    """

    mass: np.ndarray
    com: np.ndarray
    inertia: np.ndarray
    Jm: np.ndarray | None = None
    G: np.ndarray | None = None
    physical: bool = field(default=True, repr=False)
    missing: tuple[str, ...] = ()

    def __post_init__(self):
        mass = _validate.array(self.mass, "mass")
        if mass.ndim != 1 or mass.size == 0:
            raise ValueError(f"mass must have shape (n,) with n >= 1 links, got shape {mass.shape}")
        mass = _validate.finite(mass.copy(), "mass")
        n = mass.size
        for i in np.flatnonzero(mass < 0):
            raise ValueError(f"mass must be >= 0 (kg), got {mass[i]} for link {i}")
        com = _per_link(self.com, "com", n, (3,), 0.0)
        inertia = _check_inertia(_per_link(self.inertia, "inertia", n, (3, 3), 0.0), bool(self.physical))
        Jm = _per_link(self.Jm, "Jm", n, (), 0.0)
        for i in np.flatnonzero(Jm < 0):
            raise ValueError(f"Jm must be >= 0 (kg m^2), got {Jm[i]} for link {i}")
        G = _per_link(self.G, "G", n, (), 1.0)
        for name, arr in (("mass", mass), ("com", com), ("Jm", Jm), ("G", G)):
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)
        object.__setattr__(self, "inertia", inertia)
        object.__setattr__(self, "physical", bool(self.physical))
        missing = self.missing
        if isinstance(missing, str) or not all(isinstance(name, str) for name in missing):
            raise ValueError(f"missing must be a tuple of link names (str), got {missing!r}")
        object.__setattr__(self, "missing", tuple(missing))

    @property
    def n(self) -> int:
        """Number of links."""
        return int(self.mass.size)

    @property
    def armature(self) -> np.ndarray:
        """``G^2 Jm`` (n,): the motor inertia each joint sees, kg m^2 (kg for a prismatic joint)."""
        return self.G**2 * self.Jm

    @cached_property
    def _parameters(self) -> list[float]:
        """The standard parameters of every link, in the generated code's order (Python floats)."""
        I = self.inertia  # noqa: E741
        raw = (self.mass, *self.com.T, I[:, 0, 0], I[:, 0, 1], I[:, 0, 2], I[:, 1, 1], I[:, 1, 2], I[:, 2, 2], self.Jm, self.G)
        return link_parameters()(*raw).ravel().tolist()  # (n, 11), link by link




# --- the boundary ---------------------------------------------------------------------------------


def _check(robot, inertials):
    from .robot import Robot  # not at the top: armtraj.robot imports this module
    from .robot import RobotDynamics as Loaded  # the class armtraj.robot imported (of this module's first copy)

    # Robot or its base here, and the Inertials of either copy: the same classes, but a module that pytest's doctest
    # collection executes a second time has copies of its classes, and either check alone would refuse the other
    # copy's robots (and the inertials of the models, built by the first copy)
    if not isinstance(robot, (Robot, RobotDynamics)):
        raise ValueError(f"robot must be an armtraj.Robot (armtraj.from_dh), got {type(robot).__name__}")
    if not isinstance(inertials, (Inertials, Loaded.gravity.__globals__["Inertials"])):
        raise ValueError(f"inertials must be an armtraj.dynamics.Inertials, got {type(inertials).__name__}")
    if inertials.n != robot.n:
        raise ValueError(f"inertials must describe the robot's {robot.n} links, got {inertials.n}")
    if inertials.missing:  # every dynamics function passes here: the one place zeros standing in are refused
        raise ValueError(f"robot {robot.name!r} has no inertials for the links {list(inertials.missing)} (its URDF "
                         "gives them, nor any link fixed to them, no <inertial>): no dynamics, though the kinematics need "
                         "none. Add an <inertial> to each (<mass value='0'/> and a zero <inertia> where a link is massless, "
                         "as a tool frame), or take them as massless: robot.with_inertials(dataclasses.replace("
                         "robot.inertials, missing=()))")
    return tuple(robot.params.values()), inertials._parameters


def _joint_arrays(robot, **arrays):
    """The joint arrays as columns ``(n, *lead)`` (contiguous), broadcast together, and ``lead``."""
    checked = {name: _validate.as_vectors(v, name, width=robot.n) for name, v in arrays.items()}
    try:
        lead = np.broadcast_shapes(*(a.shape[:-1] for a in checked.values()))
    except ValueError:
        shapes = ", ".join(f"{name} {a.shape}" for name, a in checked.items())
        raise ValueError(f"the joint arrays must broadcast together to (..., {robot.n}), got {shapes}") from None
    cols = [np.ascontiguousarray(np.moveaxis(np.broadcast_to(a, lead + (robot.n,)), -1, 0)) for a in checked.values()]
    return [c for block in cols for c in block], lead


def _function(robot, what, cols, consts):
    """``f(lead)``: the generated ``what`` on the joint columns ``cols`` and the constants ``consts`` (gravity, the
    robot's parameters and its links' inertials), with the constants that are exactly zero folded into the code
    (:func:`armtraj._dynamics_codegen.robot_function`'s ``zero``: a URDF's centres of mass on an axis, its
    diagonal inertias and zero armatures drop up to half the arithmetic)."""
    zero = tuple(len(cols) + i for i, v in enumerate(consts) if v == 0)
    fn = robot_function(robot, what, zero)
    return lambda lead: fn(lead, *cols, *consts)


#: What each joint array drives, for the message when the result overflows (:func:`_finite`).
_DRIVES = {
    "q": ("(rad or m)", "the link transforms"),
    "qd": ("rad/s (m/s)", "the Coriolis and centrifugal terms (quadratic in qd)"),
    "qdd": ("rad/s^2 (m/s^2)", "the inertial terms M(q) qdd"),
    "dq": ("(rad or m per unit s)", "the coefficients a = M q' and b (quadratic in q')"),
    "ddq": ("(rad or m per unit s^2)", "the coefficient b = M q'' + C(q, q') q'"),
}


def _evaluate(robot, what, arrays, consts):
    """The generated ``what`` on the joint ``arrays`` (name: value) and the constants ``consts``, checked finite: one
    reduction of the output on the usual path; a result beyond the float range is a ``ValueError`` (:func:`_finite`)."""
    cols, lead = _joint_arrays(robot, **arrays)
    out = _function(robot, what, cols, consts)(lead)
    if not np.isfinite(out).all():
        _overflow(robot, what, arrays, consts)
    return out


def _overflow(robot, what, arrays, consts):
    """Raise the ``ValueError`` of a result that overflowed at finite inputs, naming each input that overflows it
    alone (each rate tried with the others zero; ``q`` with every rate zero, then the constants with ``q = 0``:
    only on this path, never on the usual one)."""
    label = {"tau": "inverse_dynamics", "M": "mass_matrix", "g": "gravity", "h": "coriolis",
             "path": "path_torque_coefficients"}[what]
    checked = {name: _validate.as_vectors(v, name, width=robot.n) for name, v in arrays.items()}

    def overflows(**kept):
        trial = {name: kept.get(name, np.zeros_like(a)) for name, a in checked.items()}
        cols, lead = _joint_arrays(robot, **trial)
        return not np.isfinite(_function(robot, what, cols, consts)(lead)).all()

    def say(name):
        unit, drives = _DRIVES[name]
        return f"{name} up to {float(np.abs(checked[name]).max()):.3g} {unit} overflows {drives}"

    if overflows():
        big = float(np.abs(np.asarray(consts, dtype=float)).max())
        culprits = [f"the robot's parameters, inertials and gravity (up to {big:.3g}) overflow it at q = 0"]
    elif overflows(q=checked["q"]):
        culprits = [say("q")]
    else:
        culprits = [say(name) for name in checked if name != "q" and overflows(q=checked["q"], **{name: checked[name]})]
    if not culprits:  # only together (a product of two inputs)
        culprits = [", ".join(f"{n} up to {float(np.abs(a).max()):.3g}" for n, a in checked.items()) + " together"]
    raise ValueError(f"{label} gives torques beyond the float range (inf or NaN) at finite inputs: "
                     f"{'; '.join(culprits)}; give inputs whose torques fit in a float (|tau| < 1.8e308), e.g. "
                     f"smaller rates, or the problem in larger units")


def _gravity(g):
    arr = _validate.array(g, "g")
    if arr.shape != (3,):
        raise ValueError(f"g must be gravity's acceleration in the world frame, shape (3,) in m/s^2, got shape {arr.shape}")
    return _validate.finite(arr, "g").tolist()


def inverse_dynamics(robot: Robot, inertials: Inertials, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike,
                     g: npt.ArrayLike = GRAVITY) -> np.ndarray:
    """Joint torques ``tau = M(q) qdd + C(q, qd) qd + g(q)`` (recursive Newton-Euler).

    Parameters
    ----------
    robot : Robot
        The arm (its kinematics).
    inertials : Inertials
        Its links' masses, centres of mass and inertias (and motor inertias).
    q, qd, qdd : array_like, shape (..., n)
        Joint positions, rates and accelerations (rad, rad/s, rad/s^2; m, m/s, m/s^2 for
        prismatic joints); the leading axes broadcast together.
    g : array_like, shape (3,)
        Gravity's acceleration in the world frame, m/s^2 (``(0, 0, -9.81)``: the base's z up).

    Returns
    -------
    ndarray, shape (..., n)
        N m (revolute), N (prismatic).

    Examples
    --------
    >>> from armtraj.models import puma560
    >>> robot, links = puma560(), puma560_inertials()
    >>> q = np.zeros((4, 6))
    >>> inverse_dynamics(robot, links, q, q, q).shape
    (4, 6)
    >>> np.round(inverse_dynamics(robot, links, [0, 0, 0, 0, 0, 0], np.zeros(6), np.zeros(6)), 4) + 0.0
    array([ 0.    , 37.4837,  0.2489,  0.    ,  0.    ,  0.    ])
    """
    p, P = _check(robot, inertials)
    return _evaluate(robot, "tau", {"q": q, "qd": qd, "qdd": qdd}, [*_gravity(g), *p, *P])


def mass_matrix(robot: Robot, inertials: Inertials, q: npt.ArrayLike) -> np.ndarray:
    """The joint-space mass (inertia) matrix ``M(q)``: symmetric, positive definite.

    Parameters
    ----------
    robot : Robot
        The arm.
    inertials : Inertials
        Its links' inertials; the motor inertias ``G^2 Jm`` add to the diagonal.
    q : array_like, shape (..., n)
        Joint positions.

    Returns
    -------
    ndarray, shape (..., n, n)
        ``M[..., i, j]``: kg m^2 between revolute joints, kg between prismatic ones.

    Examples
    --------
    >>> from armtraj.models import puma560
    >>> M = mass_matrix(puma560(), puma560_inertials(), np.zeros((3, 6)))
    >>> M.shape, bool(np.all(M == np.swapaxes(M, -1, -2)))
    ((3, 6, 6), True)
    >>> round(float(M[0, 1, 1]), 4)
    4.4566
    """
    p, P = _check(robot, inertials)
    return _evaluate(robot, "M", {"q": q}, [*p, *P])


def gravity(robot: Robot, inertials: Inertials, q: npt.ArrayLike, g: npt.ArrayLike = GRAVITY) -> np.ndarray:
    """The gravity load ``g(q)``: the torques that hold the arm still at ``q``.

    Parameters
    ----------
    robot : Robot
        The arm.
    inertials : Inertials
        Its links' inertials.
    q : array_like, shape (..., n)
        Joint positions.
    g : array_like, shape (3,)
        Gravity's acceleration in the world frame, m/s^2.

    Returns
    -------
    ndarray, shape (..., n)
        N m (revolute), N (prismatic).

    Examples
    --------
    >>> from armtraj.models import puma560
    >>> np.round(gravity(puma560(), puma560_inertials(), [0, np.pi / 2, -np.pi / 2, 0, 0, 0]), 4) + 0.0
    array([ 0.    , -0.7752,  0.2489,  0.    ,  0.    ,  0.    ])
    """
    p, P = _check(robot, inertials)
    return _evaluate(robot, "g", {"q": q}, [*_gravity(g), *p, *P])


def coriolis(robot: Robot, inertials: Inertials, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
    """The velocity terms ``C(q, qd) qd``: Coriolis and centrifugal torques.

    Parameters
    ----------
    robot : Robot
        The arm.
    inertials : Inertials
        Its links' inertials.
    q, qd : array_like, shape (..., n)
        Joint positions and rates; the leading axes broadcast together.

    Returns
    -------
    ndarray, shape (..., n)
        N m (revolute), N (prismatic); quadratic in ``qd``.

    Examples
    --------
    >>> from armtraj.models import puma560
    >>> robot, links = puma560(), puma560_inertials()
    >>> h = coriolis(robot, links, np.zeros(6), np.ones(6))
    >>> bool(np.allclose(coriolis(robot, links, np.zeros(6), 2 * np.ones(6)), 4 * h))
    True
    """
    p, P = _check(robot, inertials)
    return _evaluate(robot, "h", {"q": q, "qd": qd}, [*p, *P])


def path_torque_coefficients(robot: Robot, inertials: Inertials, q: npt.ArrayLike, dq: npt.ArrayLike,
                             ddq: npt.ArrayLike, g: npt.ArrayLike = GRAVITY) -> np.ndarray:
    """The torque along a path ``q(s)`` as ``tau = a s'' + b s'^2 + c``: ``(a, b, c)`` at path samples, one call.

    With ``qd = q' s'`` and ``qdd = q' s'' + q'' s'^2`` the equations of motion are affine in
    ``(s'', s'^2)`` (Pham & Pham 2018, eq. 1; toppra's ``JointTorqueConstraint``):
    ``a = M(q) q'``, ``b = M(q) q'' + C(q, q') q'``, ``c = g(q)``. One generated function runs
    the three Newton-Euler passes (``qd = 0, qdd = q'``; ``qd = q', qdd = q''``; at rest under
    gravity) on link transforms computed once: less arithmetic than :func:`inverse_dynamics` on
    the three states stacked, or :func:`mass_matrix`, :func:`coriolis` and :func:`gravity` apart.

    Parameters
    ----------
    robot : Robot
        The arm.
    inertials : Inertials
        Its links' inertials.
    q, dq, ddq : array_like, shape (..., n)
        The path's joint positions and its first and second derivatives in ``s`` at the samples;
        the leading axes broadcast together.
    g : array_like, shape (3,)
        Gravity's acceleration in the world frame, m/s^2.

    Returns
    -------
    ndarray, shape (..., 3, n)
        ``[a, b, c]`` per sample: N m (revolute), N (prismatic), per unit of ``s''``, of
        ``s'^2`` and alone.

    Examples
    --------
    >>> from armtraj.models import puma560
    >>> robot, links = puma560(), puma560_inertials()
    >>> rng = np.random.default_rng(0)
    >>> q, dq, ddq = rng.uniform(-1, 1, (3, 5, 6))
    >>> a, b, c = np.moveaxis(path_torque_coefficients(robot, links, q, dq, ddq), -2, 0)
    >>> u, x = 0.7, 2.0  # s'' and s'^2
    >>> tau = inverse_dynamics(robot, links, q, dq * np.sqrt(x), dq * u + ddq * x)
    >>> bool(np.allclose(a * u + b * x + c, tau, rtol=1e-12, atol=1e-9))
    True
    """
    p, P = _check(robot, inertials)
    return _evaluate(robot, "path", {"q": q, "dq": dq, "ddq": ddq}, [*_gravity(g), *p, *P])


def _path_rows(robot: Robot, q: np.ndarray, dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:
    """:func:`path_torque_coefficients` of the robot (its inertials and gravity) at ``(K, n)`` float arrays that the
    timing computed from a path (one shape; ``q'`` and ``q''`` checked finite there: only ``q`` is checked here), as
    ``(K, 3 n)``: ``a``, ``b`` and ``c`` side by side.

    The same generated code as the public function, without its conversions of the arguments (55 us of a 1.1 ms
    call at the Panda's 793 samples of a 100-point grid)."""
    _validate.finite(q, "q")
    p, P = _check(robot, robot._checked_inertials())
    cols = [*np.ascontiguousarray(q.T), *np.ascontiguousarray(dq.T), *np.ascontiguousarray(ddq.T)]
    K, consts = q.shape[0], [*_gravity(robot.gravity_vector), *p, *P]
    out = _function(robot, "path", cols, consts)((K,))
    if not np.isfinite(out).all():
        _overflow(robot, "path", {"q": q, "dq": dq, "ddq": ddq}, consts)
    return out.reshape(K, -1)


# --- the dynamics methods of every robot ----------------------------------------------------------


class RobotDynamics:
    """The dynamics methods of :class:`armtraj.Robot`: its link inertials, gravity, and the functions above on them.

    A mixin: :class:`armtraj.Robot` inherits it, and is the class to use. A robot
    carries its links' :class:`Inertials` (a URDF's, or given with :meth:`with_inertials`)
    and gravity's acceleration; :meth:`inverse_dynamics`, :meth:`mass_matrix`,
    :meth:`gravity` and :meth:`coriolis` are the module's functions on them (a
    ``ValueError`` for a robot without inertials).

    >>> from armtraj.models import puma560
    >>> robot = puma560()
    >>> robot.inertials.n, robot.gravity_vector.tolist()
    (6, [0.0, 0.0, -9.81])
    >>> bool(np.allclose(robot.inverse_dynamics(np.zeros(6), np.zeros(6), np.zeros(6)), robot.gravity(np.zeros(6))))
    True
    """

    #: The links' inertials and gravity (set by :meth:`with_inertials`; ``Robot`` starts without either).
    _inertials: Inertials | None = None
    _gravity: tuple[float, float, float] | None = None

    @property
    def inertials(self) -> Inertials | None:
        """The links' :class:`Inertials` (``None`` when the robot has none: :meth:`with_inertials`)."""
        return self._inertials

    @property
    def gravity_vector(self) -> np.ndarray:
        """Gravity's acceleration in the world frame, m/s^2: ``(0, 0, -9.81)`` (down the base z-axis) unless set."""
        return np.array(GRAVITY if self._gravity is None else self._gravity)

    def with_inertials(self, inertials: Inertials | None, g: npt.ArrayLike | None = None) -> Robot:
        """The same robot with link inertials (and gravity), for :meth:`inverse_dynamics` and the others.

        Parameters
        ----------
        inertials : armtraj.dynamics.Inertials or None
            One link per joint, each in its link's frame (``None``: none, the dynamics refused).
        g : array_like, shape (3,), optional
            Gravity's acceleration in the world frame, m/s^2; ``None`` keeps this robot's
            (:attr:`gravity_vector`).

        Returns
        -------
        Robot
            A new robot of the same type (equal to this one: inertials are not kinematics).

        Examples
        --------
        >>> from armtraj.models import puma560
        >>> robot, q = puma560(), [0.0, 0.5, -0.5, 0.0, 0.3, 0.0]
        >>> moon = robot.with_inertials(robot.inertials, g=[0.0, 0.0, -1.62])
        >>> bool(np.allclose(moon.gravity(q), robot.gravity(q) * 1.62 / 9.81)), moon == robot
        (True, True)
        >>> robot.with_inertials(None).inertials is None
        True
        """
        if inertials is not None and not isinstance(inertials, Inertials):
            raise ValueError(f"inertials must be an armtraj.dynamics.Inertials or None, got {type(inertials).__name__}")
        if inertials is not None and inertials.n != self.n:
            raise ValueError(f"inertials must describe the robot's {self.n} links, got {inertials.n}")
        other = copy.copy(self)
        other.__dict__ = dict(self.__dict__)
        other._inertials = inertials
        other._gravity = self._gravity if g is None else tuple(_gravity(g))
        return other

    def _checked_inertials(self) -> Inertials:
        if self._inertials is None:
            raise ValueError(f"robot {self.name!r} has no link inertials, so no dynamics: build it from a URDF "
                             "(armtraj.from_urdf) or give it some with robot.with_inertials(armtraj.dynamics.Inertials(...))")
        return self._inertials

    def inverse_dynamics(self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike) -> np.ndarray:
        """Joint torques ``tau = M(q) qdd + C(q, qd) qd + g(q)`` ``(..., n)``: :func:`armtraj.dynamics.inverse_dynamics`.

        Parameters
        ----------
        q, qd, qdd : array_like, shape (..., n)
            Joint positions, rates and accelerations (rad or m, per s, per s^2); they broadcast together.

        Returns
        -------
        ndarray, shape (..., n)
            N m (revolute), N (prismatic), under :attr:`gravity_vector`.

        Raises
        ------
        ValueError
            If the robot has no :attr:`inertials`, or an array is not ``(..., n)``.
        """
        return inverse_dynamics(self, self._checked_inertials(), q, qd, qdd, self.gravity_vector)

    def mass_matrix(self, q: npt.ArrayLike) -> np.ndarray:
        """The joint-space mass matrix ``M(q)`` ``(..., n, n)``: :func:`armtraj.dynamics.mass_matrix`.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (..., n, n)
            Symmetric, kg m^2 between revolute joints.
        """
        return mass_matrix(self, self._checked_inertials(), q)

    def gravity(self, q: npt.ArrayLike) -> np.ndarray:
        """The gravity load ``g(q)`` ``(..., n)``, the torques that hold the arm still: :func:`armtraj.dynamics.gravity`.

        Parameters
        ----------
        q : array_like, shape (..., n)
            Joint positions, rad or m.

        Returns
        -------
        ndarray, shape (..., n)
            N m or N, under :attr:`gravity_vector`.
        """
        return gravity(self, self._checked_inertials(), q, self.gravity_vector)

    def path_torque_coefficients(self, q: npt.ArrayLike, dq: npt.ArrayLike, ddq: npt.ArrayLike) -> np.ndarray:
        """The torque along a path as ``a s'' + b s'^2 + c`` ``(..., 3, n)``: :func:`armtraj.dynamics.path_torque_coefficients`.

        Parameters
        ----------
        q, dq, ddq : array_like, shape (..., n)
            The path's joint positions and derivatives in ``s``; they broadcast together.

        Returns
        -------
        ndarray, shape (..., 3, n)
            ``[M q', M q'' + C(q, q') q', g(q)]`` per sample, under :attr:`gravity_vector`.
        """
        return path_torque_coefficients(self, self._checked_inertials(), q, dq, ddq, self.gravity_vector)

    def coriolis(self, q: npt.ArrayLike, qd: npt.ArrayLike) -> np.ndarray:
        """The velocity terms ``C(q, qd) qd`` ``(..., n)``: :func:`armtraj.dynamics.coriolis`.

        Parameters
        ----------
        q, qd : array_like, shape (..., n)
            Joint positions and rates; they broadcast together.

        Returns
        -------
        ndarray, shape (..., n)
            N m or N, quadratic in ``qd``.
        """
        return coriolis(self, self._checked_inertials(), q, qd)


# --- the Puma 560's published parameters --------------------------------------------------------


def _rtb_inertia(Ixx, Iyy, Izz, Ixy, Iyz, Ixz):
    """The Toolbox's ``I = [Ixx, Iyy, Izz, Ixy, Iyz, Ixz]`` as a 3x3 matrix."""
    return [[Ixx, Ixy, Ixz], [Ixy, Iyy, Iyz], [Ixz, Iyz, Izz]]


def puma560_inertials() -> Inertials:
    """The Puma 560's link inertials as the Robotics Toolbox has them, for :func:`armtraj.models.puma560`.

    Transcribed from the Robotics Toolbox for Python, ``roboticstoolbox/models/DH/Puma560.py``
    (petercorke/robotics-toolbox-python; the values of Corke & Armstrong-Helouvry, "A search for
    consensus among model parameters reported for the PUMA 560 robot", ICRA 1994, pp. 1608-1613):
    masses ``m``, centres of mass ``r`` and inertias about them ``I`` in the standard-DH link
    frames of the same table as :func:`armtraj.models.puma560`, motor inertias ``Jm`` and gear
    ratios ``G``. The friction coefficients (``B``, ``Tc``) are not modelled. Link 1 is given
    massless with ``Iyy = 0.35`` kg m^2 (its inertia about joint 1's axis, which is its frame's
    y-axis), a lumped value that is no rigid body's: hence ``physical=False``.

    Returns
    -------
    Inertials
        Six links.

    Examples
    --------
    >>> links = puma560_inertials()
    >>> links.mass.tolist()
    [0.0, 17.4, 4.8, 0.82, 0.34, 0.09]
    >>> round(float(links.armature[1]), 4)  # G^2 Jm of joint 2, kg m^2
    2.3248
    """
    # roboticstoolbox/models/DH/Puma560.py, RevoluteDH(..., I=[Lxx, Lyy, Lzz, Lxy, Lyz, Lxz], r=[x, y, z], m, Jm, G)
    mass = [0.0, 17.4, 4.8, 0.82, 0.34, 0.09]
    com = [[0.0, 0.0, 0.0], [-0.3638, 0.006, 0.2275], [-0.0203, -0.0141, 0.070],
           [0.0, 0.019, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.032]]
    inertia = [
        _rtb_inertia(0.0, 0.35, 0.0, 0.0, 0.0, 0.0),
        _rtb_inertia(0.13, 0.524, 0.539, 0.0, 0.0, 0.0),
        _rtb_inertia(0.066, 0.086, 0.0125, 0.0, 0.0, 0.0),
        _rtb_inertia(1.8e-3, 1.3e-3, 1.8e-3, 0.0, 0.0, 0.0),
        _rtb_inertia(0.3e-3, 0.4e-3, 0.3e-3, 0.0, 0.0, 0.0),
        _rtb_inertia(0.15e-3, 0.15e-3, 0.04e-3, 0.0, 0.0, 0.0),
    ]
    Jm = [200e-6, 200e-6, 200e-6, 33e-6, 33e-6, 33e-6]
    G = [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]
    return Inertials(mass=mass, com=com, inertia=inertia, Jm=Jm, G=G, physical=False)


# --- the same arm for pinocchio -------------------------------------------------------------------


def _rotation_z(t: float) -> list:
    """``Rz(t)`` as nested lists (for ``pinocchio.SE3``)."""
    c, s = math.cos(t), math.sin(t)
    return [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]


def _rotation_x(t: float) -> list:
    """``Rx(t)`` as nested lists (for ``pinocchio.SE3``)."""
    c, s = math.cos(t), math.sin(t)
    return [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]]


def to_pinocchio(robot: Robot, inertials: Inertials, g: npt.ArrayLike = GRAVITY) -> "pinocchio.Model":  # noqa: F821
    """The same arm as a ``pinocchio.Model`` (pip ``pin``), for cross-checks and comparisons.

    Standard DH row ``i`` is a joint about (revolute) or along (prismatic) the z-axis of
    frame ``i - 1`` turned by the row's constant ``Rz``; the rest of the row,
    ``Tz(d) Tx(a) Rx(alpha)``, places link ``i``'s frame on that joint, and the link's
    inertia is appended there; the motor inertias are pinocchio's ``armature``. The
    model's joint frames are checked against the robot's own frames (at a seeded random
    configuration) before it is returned.

    Parameters
    ----------
    robot : Robot
        A standard-DH arm (:func:`armtraj.from_dh`), with numeric rows.
    inertials : Inertials
        Its links' inertials.
    g : array_like, shape (3,)
        Gravity's acceleration in the world frame, m/s^2 (the model's ``gravity``).

    Returns
    -------
    pinocchio.Model

    Raises
    ------
    ValueError
        If a row holds SymPy parameters, or the model's frames are not the robot's.

    Examples
    --------
    >>> import pinocchio as pin
    >>> from armtraj.models import puma560
    >>> robot, links = puma560(), puma560_inertials()
    >>> model = to_pinocchio(robot, links)
    >>> q = np.full(6, 0.3)
    >>> tau = pin.rnea(model, model.createData(), q, np.zeros(6), np.zeros(6))
    >>> bool(np.allclose(tau, gravity(robot, links, q), rtol=1e-12, atol=1e-12))
    True
    """
    import pinocchio as pin

    _check(robot, inertials)
    gravity_vec = np.array(_gravity(g))
    if robot._param_values():
        raise ValueError(f"robot {robot.name!r} has SymPy parameters {sorted(robot.params)}; to_pinocchio needs numeric rows")
    if robot.convention != "standard" or isinstance(robot.rows[0], AxisJoint):
        raise ValueError(f"robot {robot.name!r} is not a standard DH table; to_pinocchio builds standard DH tables only "
                         "(for a URDF robot, give its file to pinocchio.buildModelFromUrdf)")

    def se3(R=np.eye(3), p=(0.0, 0.0, 0.0)):
        return pin.SE3(np.array(R, dtype=float), np.array(p, dtype=float))

    model = pin.Model()
    parent, before = 0, se3(robot.base[:3, :3], robot.base[:3, 3])  # placement of the next joint in its parent
    for i, row in enumerate(robot.rows):
        if row.joint == "R":  # Rz(q + offset) Tz(d) Tx(a) Rx(alpha)
            placement, joint = before * se3(_rotation_z(row.offset)), pin.JointModelRZ()
            body = se3(p=(0.0, 0.0, row.d)) * se3(p=(row.a, 0.0, 0.0)) * se3(_rotation_x(row.alpha))
        else:  # Rz(theta) Tz(q + offset) Tx(a) Rx(alpha)
            placement, joint = before * se3(_rotation_z(row.theta)) * se3(p=(0.0, 0.0, row.offset)), pin.JointModelPZ()
            body = se3(p=(row.a, 0.0, 0.0)) * se3(_rotation_x(row.alpha))
        parent = model.addJoint(parent, joint, placement, f"joint{i + 1}")
        inertia = pin.Inertia(float(inertials.mass[i]), inertials.com[i].copy(), inertials.inertia[i].copy())
        model.appendBodyToJoint(parent, inertia, body)
        model.addFrame(pin.Frame(f"link{i + 1}", parent, body, pin.FrameType.OP_FRAME))
        before = body
    model.armature = inertials.armature.copy()
    model.gravity = pin.Motion(gravity_vec, np.zeros(3))

    # the same frames as the robot's: the origins of frames 1..n and frame n's orientation
    q = np.random.default_rng(0).uniform(-1.0, 1.0, robot.n)
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    ours = robot.joint_origins(q)[1 : robot.n + 1]
    theirs = np.array([data.oMf[model.getFrameId(f"link{i + 1}")].translation for i in range(robot.n)])
    flange = robot.pose(q) @ np.linalg.inv(robot.tool)
    last = data.oMf[model.getFrameId(f"link{robot.n}")].rotation
    if not (np.allclose(ours, theirs, atol=1e-12 * robot.scale) and np.allclose(flange[:3, :3], last, atol=1e-12)):
        raise ValueError(f"robot {robot.name!r}: the pinocchio model's frames are not the robot's (not a standard DH table?)")
    return model
