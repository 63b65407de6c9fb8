"""A URDF robot description read: :func:`read_urdf` gives its serial chain, :func:`from_urdf` the robot.

:func:`read_urdf` takes a file path or the XML text and returns the chain from a
``base`` link to a ``tip`` link as frozen data (:class:`armtraj.urdf_chain.UrdfChain`,
with its pose and Jacobian): the moving joints (revolute, continuous, prismatic) with
their origins, axes and limits as written, the fixed joints between them, and each
moving link's inertial with everything it carries merged in (the links fixed to it, and
those behind moving joints off the chain, such as a gripper's fingers, held at zero),
expressed in the link's frame. No meshes are read. :func:`from_urdf` makes the same chain an
:class:`armtraj.Robot` (one chain of :mod:`armtraj.symbolic.chain` joints, as every
robot's), with its joint names, limits and inertials.

The steps, in order: the XML into elements and checked numbers (``_root``, ``_joint``,
``_inertial``, ...), the elements into a tree of links (:class:`_Tree`: one root, no
cycles), the path from ``base`` to ``tip`` through it, and the inertials merged along
fixed joints (:func:`_merged`).

The XML is read with the standard library's expat (:mod:`xml.parsers.expat`) into
:mod:`xml.etree.ElementTree` elements: URDF needs only elements and attributes (no schemas
or XPath), so a third-party parser (lxml, as ``yourdfpy`` and ``urdf-parser-py`` use)
would add a dependency and nothing else. As ROS's urdfdom (TinyXML) reads it, without
namespace processing: a default ``xmlns`` or a ``xacro:`` prefix changes no element's name,
and prefixed elements are ignored like every element URDF does not define here. Python's
expat refuses the entity-expansion attacks (billion laughs) since 3.7.1 with expat 2.4.1;
read descriptions you trust all the same.

What is read is read as urdfdom reads it (``urdf_parser/src/joint.cpp``, the parser
pinocchio uses), and what urdfdom refuses there is a ``ValueError`` here: a revolute or
prismatic joint needs ``<limit>``, a ``<limit>`` needs ``effort`` and ``velocity``, its absent
``lower`` / ``upper`` are 0; ``<dynamics>`` gives ``damping`` and/or ``friction`` (0 when
absent); ``<mimic>`` names its joint. What armtraj does not read cannot change the chain:
``<visual>``, ``<collision>`` (meshes, ``package://`` paths: never opened), ``<material>``,
``<calibration>``, ``<safety_controller>`` (its soft limits are not the limits),
``<transmission>``, ``<gazebo>``, ``<ros2_control>``, comments.

Conventions (the URDF specification, ``wiki.ros.org/urdf/XML``, and pinocchio's):

- a joint's ``<origin xyz rpy>`` is the joint frame in the parent link's frame,
  ``rpy`` fixed-axis roll, pitch, yaw (``Rz(y) Ry(p) Rx(r)``); the child link's frame
  is the joint frame after the motion;
- ``<axis xyz>`` (default ``1 0 0``) is in the joint frame; it is normalised here,
  and a zero axis is refused;
- a joint's limits are read as urdfdom reads them: an absent ``lower`` or ``upper`` is 0;
  a continuous joint has no position limits (a ``lower``/``upper`` written on one is not a
  limit, per the specification, and is not read: ``None``), and no limits at all without
  ``<limit>``; its velocity and effort limits are read;
- a link's ``<inertial>``: ``<origin>`` places the centre of mass and turns the
  axes in which ``<inertia>`` (about the centre of mass) is written; a link without
  one has no mass in :func:`read_urdf`'s chain, and :func:`from_urdf`'s robot refuses
  dynamics on a moving body without any (its mass is not known: an ``<inertial>`` of mass 0
  says a link is massless).
"""

from __future__ import annotations

import difflib
import math
import os
import re
import xml.etree.ElementTree as ET
from xml.parsers import expat
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np

from ._codegen import cached_entries
from .dh_rows import AxisJoint
from .dynamics import Inertials
from .robot import Robot
from .urdf_chain import _DERIVATION, Inertial, JointDynamics, JointLimits, Origin, UrdfChain, UrdfJoint, UrdfLink

__all__ = ["Origin", "JointLimits", "JointDynamics", "UrdfJoint", "Inertial", "UrdfLink", "UrdfChain", "read_urdf", "from_urdf"]

#: Joint types a serial chain holds (continuous: a revolute joint without position limits).
MOVING = ("revolute", "continuous", "prismatic")

#: Every joint type of the URDF specification.
_TYPES = MOVING + ("fixed", "floating", "planar")


# --- reading the XML --------------------------------------------------------------------------------


def _root(source) -> ET.Element:
    """The ``<robot>`` element of a file path, XML text or bytes, else ``ValueError`` naming ``source``."""
    if isinstance(source, bytes):
        data = source  # expat decodes: the XML declaration's encoding, else UTF-8 (a BOM is honoured)
    elif isinstance(source, os.PathLike) or (isinstance(source, str) and not source.lstrip("\ufeff \t\r\n").startswith("<")):
        path = Path(source)
        try:
            data = path.read_bytes()
        except (OSError, ValueError) as exc:
            raise ValueError(f"source must be a URDF file path or the URDF's XML text (starting with '<'); "
                             f"no file {str(path)!r:.200} can be read ({type(exc).__name__})") from None
    elif isinstance(source, str):
        data = source.lstrip("\ufeff")
    else:
        raise ValueError(f"source must be a URDF file path or the URDF's XML text, got {type(source).__name__}")
    root = _parse(data)
    if root.tag != "robot":
        raise ValueError(f"source must be a URDF: its top element must be <robot>, got <{root.tag}>")
    return root


def _parse(data: str | bytes) -> ET.Element:
    """The XML's elements as urdfdom's TinyXML sees them: names as written, no namespace processing."""
    builder = ET.TreeBuilder()
    parser = expat.ParserCreate()  # no namespace_separator: xmlns attributes are attributes, prefixes part of the name
    parser.buffer_text = True
    parser.StartElementHandler, parser.EndElementHandler, parser.CharacterDataHandler = builder.start, builder.end, builder.data
    try:
        parser.Parse(data, True)
    except expat.ExpatError as exc:
        raise ValueError(f"source is not well-formed XML ({exc}); a URDF is an XML document with a <robot> element") from None
    return builder.close()


def _numbers(text: str | None, what: str, count: int, default: tuple | None = None) -> tuple:
    """``count`` finite floats from a space-separated attribute, else ``ValueError`` naming ``what``."""
    if text is None:
        if default is None:
            raise ValueError(f"{what} is missing; give it ({count} numbers)")
        return default
    try:
        if "_" in text:  # Python's float reads 1_000, urdfdom does not
            raise ValueError
        values = tuple(float(v) for v in text.split())
    except ValueError:
        raise ValueError(f"{what} must be numeric ({count} number(s) separated by spaces), got {text!r}") from None
    if len(values) != count or not all(math.isfinite(v) for v in values):
        expected = "one finite number" if count == 1 else f"{count} finite numbers separated by spaces"
        raise ValueError(f"{what} must be {expected}, got {text!r}")
    return values


def _number(el: ET.Element | None, attr: str, what: str) -> float | None:
    if el is None or el.get(attr) is None:
        return None
    return _numbers(el.get(attr), f"{what} {attr}", 1)[0]


def _origin(el: ET.Element | None, what: str) -> Origin:
    if el is None:
        return Origin()
    zero = (0.0, 0.0, 0.0)
    return Origin(_numbers(el.get("xyz"), f"{what} <origin xyz>", 3, zero), _numbers(el.get("rpy"), f"{what} <origin rpy>", 3, zero))


def _name(el: ET.Element, what: str) -> str:
    name = el.get("name")
    if not name:
        raise ValueError(f"every {what} must have a name attribute; found <{el.tag}> without one")
    return name


def _link_of(el: ET.Element, tag: str, what: str) -> str:
    sub = el.find(tag)
    if sub is None or not sub.get("link"):
        raise ValueError(f"{what} must have <{tag} link='...'>")
    return sub.get("link")


def _axis(el: ET.Element, what: str) -> tuple[float, float, float]:
    sub = el.find("axis")
    a = _numbers(None if sub is None else sub.get("xyz"), f"{what} <axis xyz>", 3, (1.0, 0.0, 0.0))
    norm = math.sqrt(sum(v * v for v in a))
    if norm == 0.0:
        raise ValueError(f"{what} <axis xyz> must be a non-zero vector (the joint's direction), got {a}")
    return tuple(v / norm for v in a)


def _limits(el: ET.Element, kind: str, what: str) -> JointLimits:
    """A joint's ``<limit>`` as urdfdom reads it (absent ``lower`` / ``upper``: 0), else ``ValueError``."""
    sub = el.find("limit")
    if sub is None:
        if kind != "continuous":
            raise ValueError(f"{what} is {kind} but has no <limit>: URDF requires <limit lower upper effort velocity> on "
                             "revolute and prismatic joints (urdfdom refuses the file); add one, or make a revolute joint "
                             "without position limits continuous")
        return JointLimits()
    velocity, effort = _number(sub, "velocity", f"{what} <limit>"), _number(sub, "effort", f"{what} <limit>")
    for attr, v in (("effort", effort), ("velocity", velocity)):
        if v is None:
            raise ValueError(f"{what} <limit> must give {attr}: URDF requires effort (N m or N) and velocity (rad/s or m/s) "
                             "in every <limit> (urdfdom refuses the file); write 0 where it is not known")
        if v < 0:
            raise ValueError(f"{what} <limit {attr}> must be >= 0 (a bound on |{attr}|), got {v}")
    if kind == "continuous":
        return JointLimits(None, None, velocity, effort)
    lower, upper = (_number(sub, end, f"{what} <limit>") for end in ("lower", "upper"))
    if lower is not None and upper is not None and lower > upper:
        raise ValueError(f"{what} <limit> must have lower <= upper, got lower={lower}, upper={upper}")
    for end, v, other in (("lower", lower, upper), ("upper", upper, lower)):
        if v is None and other is not None and (other > 0 if end == "upper" else other < 0):
            raise ValueError(f"{what} <limit> must have lower <= upper, got {'upper' if end == 'lower' else 'lower'}={other} "
                             f"and no {end} (URDF reads an absent {end} as 0); write both")
    return JointLimits(0.0 if lower is None else lower, 0.0 if upper is None else upper, velocity, effort)


def _dynamics(el: ET.Element, what: str) -> JointDynamics:
    """A joint's ``<dynamics damping friction>`` as urdfdom reads it (an absent one 0), else ``ValueError``."""
    sub = el.find("dynamics")
    if sub is None:
        return JointDynamics()
    damping, friction = (_number(sub, attr, f"{what} <dynamics>") for attr in ("damping", "friction"))
    if damping is None and friction is None:
        raise ValueError(f"{what} <dynamics> must give damping and/or friction (urdfdom refuses an empty one); "
                         "write them, or remove the element")
    return JointDynamics(damping or 0.0, friction or 0.0)


def _mimic(el: ET.Element, what: str) -> str | None:
    sub = el.find("mimic")
    if sub is None:
        return None
    if not sub.get("joint"):
        raise ValueError(f"{what} <mimic> must name the joint it copies (<mimic joint='...'>)")
    return sub.get("joint")


def _joint(el: ET.Element) -> UrdfJoint:
    name = _name(el, "<joint>")
    what = f"joint {name!r}"
    kind = el.get("type")
    if kind not in _TYPES:
        raise ValueError(f"{what} has type {kind!r}; URDF joint types are {list(_TYPES)}")
    moving = kind in MOVING
    return UrdfJoint(
        name=name,
        type=kind,
        parent=_link_of(el, "parent", what),
        child=_link_of(el, "child", what),
        origin=_origin(el.find("origin"), what),
        axis=_axis(el, what) if moving else None,
        limits=_limits(el, kind, what) if moving else JointLimits(),
        mimic=_mimic(el, what),
        dynamics=_dynamics(el, what) if moving else JointDynamics(),
    )


def _inertial(el: ET.Element | None, what: str) -> Inertial | None:
    if el is None:
        return None
    mass = _number(el.find("mass"), "value", f"{what} <inertial><mass>")
    if mass is None:
        raise ValueError(f"{what} <inertial> must have <mass value='...'> (kg)")
    if mass < 0:
        raise ValueError(f"{what} <inertial><mass value> must be >= 0 (kg), got {mass}")
    sub = el.find("inertia")
    if sub is None:
        raise ValueError(f"{what} <inertial> must have <inertia ixx ixy ixz iyy iyz izz> (kg m^2)")
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    vals = {}
    for k in names:
        v = _number(sub, k, f"{what} <inertia>")
        if v is None:
            raise ValueError(f"{what} <inertia> must give all of {list(names)} (kg m^2); {k} is missing")
        vals[k] = v
    xx, xy, xz, yy, yz, zz = (vals[k] for k in names)
    return Inertial(mass, _origin(el.find("origin"), f"{what} <inertial>"), ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz)))


def _unique(items, what: str) -> dict:
    out = {}
    for item in items:
        if item.name in out:
            raise ValueError(f"the URDF has two {what}s named {item.name!r}; names must be unique")
        out[item.name] = item
    return out


# --- the tree and the chain -------------------------------------------------------------------------


@dataclass(frozen=True)
class _Tree:
    links: dict
    joints: dict
    parent_joint: dict  # child link -> the joint above it
    child_joints: dict  # link -> joints below it
    root: str


def _tree(root: ET.Element) -> _Tree:
    links = _unique((UrdfLink(_name(el, "<link>"), _inertial(el.find("inertial"), f"link {el.get('name')!r}"))
                     for el in root.findall("link")), "link")
    joints = _unique((_joint(el) for el in root.findall("joint")), "joint")
    if not links:
        raise ValueError("the URDF has no <link>; a chain needs at least a base and a tip link")
    parent_joint, child_joints = {}, {name: [] for name in links}
    for j in joints.values():
        for end in (j.parent, j.child):
            if end not in links:
                raise ValueError(f"joint {j.name!r} names link {end!r}, which the URDF does not define (no <link name={end!r}>)")
        if j.child in parent_joint:
            raise ValueError(f"link {j.child!r} is the child of two joints ({parent_joint[j.child].name!r} and {j.name!r}): "
                             "a URDF is a tree, and a closed loop (cycle) is not a serial chain")
        parent_joint[j.child] = j
        child_joints[j.parent].append(j)
    roots = [name for name in links if name not in parent_joint]
    if not roots:
        raise ValueError("the URDF's joints form a cycle (every link has a parent, so none is the root); a URDF is a tree")
    if len(roots) > 1:
        raise ValueError(f"the URDF has several root links {roots} (links without a parent joint); a URDF is one tree: join them")
    reached = _below(roots[0], child_joints)
    unreached = [name for name in links if name not in reached]
    if unreached:
        raise ValueError(f"the links {unreached} are not below the root {roots[0]!r}: their joints form a cycle; a URDF is a tree")
    return _Tree(links, joints, parent_joint, child_joints, roots[0])


def _below(link: str, child_joints: dict, only_fixed: bool = False) -> list[str]:
    """``link`` and every link below it (through fixed joints only, if ``only_fixed``), parents before children."""
    out, todo = [], [link]
    while todo:
        here = todo.pop()
        out.append(here)
        todo.extend(j.child for j in reversed(child_joints[here]) if not only_fixed or j.type == "fixed")
    return out


def _pick_tip(tree: _Tree, base: str) -> str:
    leaves = [name for name in _below(base, tree.child_joints) if not tree.child_joints[name]]
    if len(leaves) > 1:
        raise ValueError(f"tip must be given: the tree below {base!r} branches and has several leaves {leaves}; "
                         "pass tip= the link where the chain ends")
    return leaves[0]


def _path(tree: _Tree, base: str, tip: str) -> list[UrdfJoint]:
    """The joints from ``base`` down to ``tip``, else ``ValueError``."""
    path, here = [], tip
    while here != base:
        if here not in tree.parent_joint:
            raise ValueError(f"tip {tip!r} is not below base {base!r} in the URDF's tree; pick a tip among the links below the base")
        j = tree.parent_joint[here]
        path.append(j)
        here = j.parent
    return path[::-1]


def _check_joint(j: UrdfJoint) -> None:
    if j.type in ("floating", "planar"):
        raise ValueError(f"joint {j.name!r} is {j.type}: a serial chain of one-axis joints cannot hold a {j.type} joint; "
                         f"start the chain below it (base={j.child!r}) or end it above it (tip={j.parent!r})")
    if j.mimic is not None:
        raise ValueError(f"joint {j.name!r} mimics joint {j.mimic!r}: a chain of independent joints cannot hold a mimic "
                         f"joint; end the chain above it (tip={j.parent!r})")


def _carried(link: str, child_joints: dict, on_chain: set) -> list[str]:
    """``link`` and every link below it but through the chain's own moving joints (``on_chain``), parents first:
    the links fixed to it and those behind moving joints off the chain (held at zero)."""
    out, todo = [], [link]
    while todo:
        here = todo.pop()
        out.append(here)
        todo.extend(j.child for j in reversed(child_joints[here]) if j.name not in on_chain)
    return out


def _merged(tree: _Tree, link: str, on_chain: set) -> tuple[Inertial, tuple[str, ...]]:
    """The inertial of ``link`` and every link it carries (:func:`_carried`: fixed to it, or behind a moving joint
    off the chain held at zero, as pinocchio's neutral configuration holds it), in ``link``'s frame, and those
    links' names."""
    frames = {link: np.eye(4)}
    names = _carried(link, tree.child_joints, on_chain)
    total = np.zeros(13)
    for name in names:
        if name != link:
            j = tree.parent_joint[name]
            frames[name] = frames[j.parent] @ j.origin.matrix()  # a moving joint at zero: its origin alone
        inertial = tree.links[name].inertial
        if inertial is None:
            continue
        m, c, I_c = inertial.in_link_axes()  # noqa: E741
        T = frames[name]
        total += _standard()(m, *(T[:3, :3] @ c + T[:3, 3]), *(T[:3, :3] @ I_c @ T[:3, :3].T).ravel())
    m, h, I_o = total[0], total[1:4], total[4:].reshape(3, 3)
    c = h / m if m > 0 else np.zeros(3)
    I_c = I_o - _standard()(m, *c, *np.zeros(9))[4:].reshape(3, 3)  # noqa: E741  (parallel axes, back to the centre)
    I_c = 0.5 * (I_c + I_c.T)  # noqa: E741
    return Inertial(float(m), Origin(tuple(float(v) for v in c)), tuple(tuple(float(v) for v in row) for row in I_c)), tuple(names)


@lru_cache(maxsize=None)
def _standard():
    """``f(m, cx, cy, cz, I_c (9 entries)) -> (m, h (3), I_o (9))``: :func:`armtraj.symbolic.dynamics.standard_parameters`.

    Standard parameters about one frame's origin add up over rigidly joined bodies.
    """

    def build():
        import sympy as sp

        from .symbolic.dynamics import standard_parameters

        m, cx, cy, cz = sp.symbols("m cx cy cz", real=True)
        I_c = sp.Matrix(3, 3, sp.symbols("I0:9", real=True))
        mm, h, I_o, _ = standard_parameters(m, sp.Matrix([cx, cy, cz]), I_c)
        return (m, cx, cy, cz, *I_c), [mm, *h, *I_o]

    return cached_entries(f"{_DERIVATION}|standard", build, (13,))


def _fixed_runs(path: list[UrdfJoint]) -> tuple[tuple[UrdfJoint, ...], ...]:
    """The n + 1 runs of fixed joints of a path with n moving joints: before each moving joint, then to the tip."""
    fixed, run = [], []
    for j in path:
        if j.type == "fixed":
            run.append(j)
        else:
            fixed.append(tuple(run))
            run = []
    fixed.append(tuple(run))
    return tuple(fixed)


def read_urdf(source: str | bytes | os.PathLike, base: str | None = None, tip: str | None = None) -> UrdfChain:
    """The serial chain of a URDF from the link ``base`` to the link ``tip``.

    Parameters
    ----------
    source : str, bytes or os.PathLike
        A file path, or the XML text itself (a string starting with ``<``, or bytes: UTF-8
        unless the XML declaration names another encoding).
    base : str, optional
        The link the chain starts at; default the tree's root link.
    tip : str, optional
        The link the chain ends at; default the single leaf below ``base``.

    Returns
    -------
    UrdfChain
        The moving joints base to tip, the fixed joints between them, limits and inertials.

    Raises
    ------
    ValueError
        If ``source`` is not a readable URDF (not XML, no ``<robot>``, a joint naming a
        missing link, duplicate names, a cycle, several roots, malformed numbers);
        if ``base`` or ``tip`` is not a link, or ``tip`` is not below ``base``; if
        ``tip`` is not given and the tree below ``base`` has several leaves (they are
        listed); if the chain holds a floating, planar or mimic joint, or no moving joint.

    Examples
    --------
    >>> chain = read_urdf(TWO_LINK_URDF)
    >>> chain.names, chain.joint_types, chain.base, chain.tip
    (('shoulder', 'slide'), 'RP', 'base', 'hand')
    >>> chain.joints[0].limits
    JointLimits(lower=-1.5, upper=1.5, velocity=2.0, effort=0.0)
    >>> read_urdf(TWO_LINK_URDF, tip="nowhere")
    Traceback (most recent call last):
    ...
    ValueError: tip must be a link of the URDF 'two'; got 'nowhere', its links are ['base', 'upper', 'hand']
    """
    return _read(source, base, tip)[0]


def _read(source, base, tip) -> tuple[UrdfChain, _Tree]:
    """:func:`read_urdf`'s chain and the tree it was read from."""
    root = _root(source)
    tree = _tree(root)
    robot = root.get("name", "")
    for arg, value in (("base", base), ("tip", tip)):
        if value is not None and value not in tree.links:
            close = difflib.get_close_matches(value, tree.links, n=3, cutoff=0.6)
            hint = f" (closest: {close})" if close else ""
            raise ValueError(f"{arg} must be a link of the URDF {robot!r}; got {value!r}{hint}, its links are {list(tree.links)}")
    base = tree.root if base is None else base
    tip = _pick_tip(tree, base) if tip is None else tip
    path = _path(tree, base, tip)
    for j in path:
        _check_joint(j)
    moving = [j for j in path if j.type != "fixed"]
    if not moving:
        raise ValueError(f"the chain from {base!r} to {tip!r} has no moving joint (only fixed ones); pick a tip further from the base")
    fixed = _fixed_runs(path)
    on_chain = {j.name for j in moving}
    bodies = [_merged(tree, j.child, on_chain) for j in moving]
    excluded = tuple(name for name, j in tree.joints.items() if j.type != "fixed" and name not in on_chain)
    chain = UrdfChain(
        name=robot,
        base=base,
        tip=tip,
        joints=tuple(moving),
        fixed=fixed,
        links=tuple(tree.links[j.child] for j in moving),
        inertials=tuple(b for b, _ in bodies),
        body_links=tuple(names for _, names in bodies),
        excluded=excluded,
    )
    return chain, tree


# --- the robot ------------------------------------------------------------------------------------


def from_urdf(source: str | bytes | os.PathLike, base: str | None = None, tip: str | None = None) -> Robot:
    """A :class:`Robot` from a URDF: the serial chain from ``base`` to ``tip`` (:func:`read_urdf`).

    Each moving joint becomes an :class:`AxisJoint` (its origin with the fixed joints before it
    folded in, its axis); the fixed joints after the last one are the tool, so the pose is the
    ``tip`` link's frame in the ``base`` link's. The robot keeps the file's names, joint names,
    limits and inertials:

    - :attr:`Robot.limits`: ``q_min``, ``q_max`` from ``<limit lower upper>``, except that
      ``lower == upper`` means "not given" and the joint is unlimited (``-inf``, ``inf``), as
      every continuous joint is: URDF reads an absent ``lower`` and ``upper`` as 0 and 0, and
      exporters write ``lower="0" upper="0"`` for "unknown"; a joint that cannot move is a
      fixed joint. ``vmax`` and ``effort`` from ``<limit velocity effort>``; a joint that
      gives none (a continuous joint without ``<limit>``, or URDF's 0, which means "not
      given", not "cannot move") is unlimited there (``inf``) while the others keep theirs,
      and the field is ``None`` only when no joint gives one. ``amax`` and ``jmax`` are ``None``: URDF has no field for them. The
      file's numbers as written stay in :func:`read_urdf`'s :class:`JointLimits`;
    - :attr:`Robot.inertials`: each joint's child link with everything it carries merged
      (the links fixed to it, and those behind joints off the chain, such as a gripper's
      fingers, held at zero), in the link's frame, as written (``physical=False``: not
      checked for the triangle inequality). A moving joint's child link without ``<inertial>``
      (and nothing with one fixed to it) is not given, not massless: the robot loads (the
      kinematics need no inertials), its :attr:`armtraj.dynamics.Inertials.missing` names the link,
      and its dynamics (:meth:`Robot.inverse_dynamics`, ``time_optimal(..., effort=)``, ...)
      are a ``ValueError`` naming it; write ``<mass value="0"/>`` for a massless link.

    Parameters
    ----------
    source : str, bytes or os.PathLike
        A file path, or the XML text (a string starting with ``<``, or bytes: UTF-8 unless
        the XML declaration names another encoding).
    base, tip : str, optional
        The links the chain starts and ends at (default: the root link and the single leaf).

    Returns
    -------
    Robot
        With :attr:`Robot.joint_names`, :attr:`Robot.limits` and :attr:`Robot.inertials`.

    Raises
    ------
    ValueError
        As :func:`read_urdf`: not a URDF, no such link, a branch without
        ``tip``, a floating, planar or mimic joint on the chain, a revolute or prismatic
        joint without ``<limit>``.

    Examples
    --------
    >>> arm = from_urdf(TWO_LINK_URDF)
    >>> arm.name, arm.joint_names, arm.joint_types, arm.limits.vmax.tolist(), arm.limits.effort
    ('two', ('shoulder', 'slide'), 'RP', [2.0, 0.5], None)
    >>> np.round(arm.fk([np.pi / 2, 0.25]), 12) + 0.0
    array([0.  , 1.75, 0.  ])
    """
    chain, tree = _read(source, base, tip)
    rows = [AxisJoint(T, j.axis, "P" if j.type == "prismatic" else "R", qlim=_urdf_qlim(j))
            for T, j in zip(chain.origins, chain.joints)]
    rates = {}
    for field, attr in (("vmax", "velocity"), ("effort", "effort")):
        values = [getattr(j.limits, attr) for j in chain.joints]
        known = [v is not None and v > 0 for v in values]
        if any(known):  # a joint that gives none is unlimited (inf); the others keep theirs, as pinocchio does
            rates[field] = [v if ok else np.inf for v, ok in zip(values, known)]
    tool = chain.tool
    robot = Robot(rows, name=chain.name or "robot", tool=None if np.array_equal(tool, np.eye(4)) else tool,
                  limits=rates or None, joint_names=chain.names)
    return robot.with_inertials(_inertials(chain, tree))


def _inertials(chain: UrdfChain, tree: _Tree) -> Inertials:
    """The chain's merged bodies as :class:`Inertials`, else ``ValueError`` naming the URDF links of the body at fault.

    A body none of whose links has an ``<inertial>`` is not massless but not given: its joint's child link is in
    :attr:`Inertials.missing`, and the dynamics refuse the robot's inertials (an ``<inertial>`` of mass 0 is
    the file's word that the link is massless, as for a tool frame, and is read as such)."""
    mass, com, inertia = chain.inertial_arrays()
    missing = tuple(names[0] for names in chain.body_links if all(tree.links[name].inertial is None for name in names))
    try:
        return Inertials(mass, com, inertia, physical=False, missing=missing)
    except ValueError as exc:
        at = re.match(r"inertia\[(\d+)\]", str(exc))
        if at is None:
            raise
        i = int(at.group(1))
        raise ValueError(f"the URDF's inertials give no rigid body for joint {chain.names[i]!r}: the links it moves "
                         f"{list(chain.body_links[i])} merged have an inertia that {str(exc)[at.end():].strip()}; "
                         "correct their <inertial><inertia> in the file") from None


def _urdf_qlim(j: UrdfJoint) -> tuple[float, float] | None:
    """A URDF joint's ``(lower, upper)``; ``None`` (unlimited) for a continuous joint and where ``lower == upper``."""
    lo, hi = j.limits.lower, j.limits.upper
    if lo is None or hi is None or lo == hi:
        return None
    return (lo, hi)


#: A two-joint URDF to try the readers on (the examples use it; exported as ``armtraj.TWO_LINK_URDF``): a revolute
#: shoulder about z, then a slide along x (effort 0: not known; the slide's lower and upper absent: 0 and 0 as URDF
#: reads them, no position limit for from_urdf).
TWO_LINK_URDF = """<robot name="two">
  <link name="base"/>
  <link name="upper"><inertial><mass value="1.0"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <link name="hand"><inertial><origin xyz="0.25 0 0"/><mass value="0.5"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-1.5" upper="1.5" velocity="2.0" effort="0"/></joint>
  <joint name="slide" type="prismatic"><parent link="upper"/><child link="hand"/>
    <origin xyz="1.5 0 0"/><axis xyz="1 0 0"/><limit velocity="0.5" effort="0"/></joint>
</robot>"""
