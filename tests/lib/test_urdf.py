"""URDF chains (armtraj.urdf, armtraj.symbolic.chain) against pinocchio, finite differences and hostile files.

- pinocchio (``pin``, in requirements.txt) reads the same XML (``buildModelFromXML``): on seeded
  random configurations the tip's pose equals pinocchio's frame placement and the geometric
  Jacobian its ``computeFrameJacobian(..., LOCAL_WORLD_ALIGNED)`` to 1e-12 relative; the limits
  equal ``lowerPositionLimit`` / ``upperPositionLimit`` / ``velocityLimit`` / ``effortLimit`` and
  the merged inertials ``model.inertias`` (both in the joint's child-link frame, fixed links
  merged). For the Panda and the UR5 of ``tests/data/urdf`` (see its README) and for seeded random
  chains (arbitrary axes, prismatic and continuous joints, fixed joints between them, rotated
  inertials, a fixed link and a moving branch off the chain);
- the Jacobian equals central differences of the pose; the batched pose equals the per-sample one;
  a chain from a link in the middle equals the full chain's frames composed;
- every refusal is a ``ValueError`` saying what is wrong, on small hand-written URDFs.

Relative errors are per sample: the largest entry error over the largest entry of the reference.
"""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import armtraj
from armtraj.symbolic.chain import ChainJoint, chain, origin_transform
from armtraj.symbolic.dynamics import joint_screw
from armtraj.urdf import Inertial, JointDynamics, JointLimits, Origin, UrdfChain, read_urdf

pin = pytest.importorskip("pinocchio", reason="pinocchio (pip pin) is in requirements.txt", exc_type=ImportError)

DATA = Path(__file__).resolve().parents[1] / "data" / "urdf"
RTOL = 1e-12
N_CONFIGS = 100

#: (file, tip): the arms of tests/data/urdf and the link their chains end at.
ARMS = {"panda": ("panda.urdf", "panda_hand_tcp"), "ur5": ("ur5_robot.urdf", "tool0")}


def rel_err(a, b):
    """Per sample (leading axes): max |a - b| over max |b| of the sample's entries."""
    a, b = np.asarray(a), np.asarray(b)
    axes = (-2, -1) if b.ndim >= 2 else (-1,)
    return np.abs(a - b).max(axis=axes) / np.abs(b).max(axis=axes)


# --- the pinocchio side ------------------------------------------------------------------------------


class Pinocchio:
    """pinocchio's model of the same XML, with our chain's joints located in its configuration vector."""

    def __init__(self, xml: str, chain_: UrdfChain):
        self.model = pin.buildModelFromXML(xml)
        self.data = self.model.createData()
        self.chain = chain_
        self.ids = [self.model.getJointId(name) for name in chain_.names]
        self.frame = self.model.getFrameId(chain_.tip, pin.BODY)

    def q(self, q):
        """Our joint vector as pinocchio's (continuous joints as cos, sin; joints off the chain at neutral)."""
        out = pin.neutral(self.model)
        for qi, jid, joint in zip(q, self.ids, self.chain.joints):
            k = self.model.joints[jid].idx_q
            if joint.type == "continuous":
                out[k : k + 2] = np.cos(qi), np.sin(qi)
            else:
                out[k] = qi
        return out

    def pose_and_jacobian(self, q):
        qq = self.q(q)
        pin.framesForwardKinematics(self.model, self.data, qq)
        T = self.data.oMf[self.frame].homogeneous.copy()
        J = pin.computeFrameJacobian(self.model, self.data, qq, self.frame, pin.LOCAL_WORLD_ALIGNED)
        cols = [self.model.joints[jid].idx_v for jid in self.ids]
        return T, J[:, cols]

    def inertia(self, i):
        """pinocchio's body of joint ``i`` with the bodies of the joints off the chain below it (up to the chain's
        next joint) added where they sit at pinocchio's neutral configuration (joint placements alone)."""
        model, on_chain = self.model, set(self.ids)
        Y = pin.Inertia(self.model.inertias[self.ids[i]])
        for jid in range(1, model.njoints):
            if jid in on_chain:
                continue
            M, k = pin.SE3.Identity(), jid
            while k not in on_chain and k > 0:  # up to the nearest joint of the chain above it
                M, k = model.jointPlacements[k] * M, model.parents[k]
            if k == self.ids[i]:
                Y += M.act(model.inertias[jid])
        return Y.mass, np.array(Y.lever), np.array(Y.inertia)


# --- seeded random chains ------------------------------------------------------------------------------


def _f(v):
    return " ".join(repr(float(x)) for x in v)


def _random_origin(rng):
    return f'<origin xyz="{_f(rng.uniform(-0.4, 0.4, 3))}" rpy="{_f(rng.uniform(-np.pi, np.pi, 3))}"/>'


def _random_inertial(rng):
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    a, b = rng.uniform(0.01, 0.3, 2)
    I = Q @ np.diag([a, b, rng.uniform(abs(a - b), a + b)]) @ Q.T  # noqa: E741
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    vals = (I[0, 0], I[0, 1], I[0, 2], I[1, 1], I[1, 2], I[2, 2])
    attrs = " ".join(f'{k}="{float(v)!r}"' for k, v in zip(names, vals))
    return f'<inertial>{_random_origin(rng)}<mass value="{rng.uniform(0.1, 5.0)!r}"/><inertia {attrs}/></inertial>'


def random_urdf(rng, n: int) -> str:
    """An n-joint chain ``l0 -> ... -> tip``: revolute, continuous or prismatic about random unit axes,
    0-2 fixed joints before each, random inertials, a fixed link and a moving branch off the chain."""
    links, joints, k = ["l0"], [], 0

    def joint(kind, parent, child, extra=""):
        joints.append(f'<joint name="j_{child}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                      f"{_random_origin(rng)}{extra}</joint>")
        links.append(child)

    here = "l0"
    for i in range(n):
        for _ in range(rng.integers(0, 3)):
            k += 1
            joint("fixed", here, f"f{k}")
            here = f"f{k}"
        kind = rng.choice(["revolute", "continuous", "prismatic"])
        axis = rng.normal(size=3)
        limit = ('<limit effort="%r" velocity="%r"/>' if kind == "continuous" else '<limit lower="%r" upper="%r" effort="%r" velocity="%r"/>')
        values = tuple(float(v) for v in rng.uniform(0.5, 50.0, 2))
        if kind != "continuous":
            lo = float(rng.uniform(-2.0, 0.0))
            values = (lo, lo + float(rng.uniform(0.1, 3.0))) + values
        joint(kind, here, f"m{i}", f'<axis xyz="{_f(axis / np.linalg.norm(axis))}"/>' + limit % values)
        here = f"m{i}"
    joint("fixed", here, "tip")
    joint("fixed", "m0", "side")  # off the chain, fixed to link m0: merged into its body
    joint("revolute", f"m{n - 1}", "branch", '<axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/>')
    body = "".join(f'<link name="{name}">{_random_inertial(rng) if rng.random() < 0.8 else ""}</link>' for name in links)
    return f'<robot name="random">{body}{"".join(joints)}</robot>'


def _cases():
    out = {name: ((DATA / f).read_text(), tip) for name, (f, tip) in ARMS.items()}
    rng = np.random.default_rng(20)
    for n in (3, 5):
        out[f"random{n}"] = (random_urdf(rng, n), "tip")
    return out


CASES = _cases()


@pytest.fixture(scope="module", params=sorted(CASES))
def case(request):
    xml, tip = CASES[request.param]
    chain_ = read_urdf(xml, tip=tip)
    return request.param, xml, chain_, Pinocchio(xml, chain_)


def configurations(chain_, seed, count=N_CONFIGS):
    """Seeded uniform samples within the position limits (within [-pi, pi] where a joint has none)."""
    lim = chain_.limit_arrays()
    lo = np.maximum(lim["q_min"], -np.pi) if lim["q_min"] is not None else np.full(chain_.n, -np.pi)
    hi = np.minimum(lim["q_max"], np.pi) if lim["q_max"] is not None else np.full(chain_.n, np.pi)
    return np.random.default_rng(seed).uniform(lo, hi, (count, chain_.n))


# --- against pinocchio -----------------------------------------------------------------------------------


def test_pose_and_jacobian_equal_pinocchio(case):
    name, _, chain_, ref = case
    q = configurations(chain_, seed=1)
    T, J = chain_.pose(q), chain_.geometric_jacobian(q)
    T_ref, J_ref = zip(*(ref.pose_and_jacobian(qk) for qk in q))
    assert T.shape == (N_CONFIGS, 4, 4) and J.shape == (N_CONFIGS, 6, chain_.n)
    assert rel_err(T, np.array(T_ref)).max() < RTOL, name
    assert rel_err(J, np.array(J_ref)).max() < RTOL, name


def test_limits_equal_pinocchio(case):
    name, _, chain_, ref = case
    m = ref.model
    for joint, jid in zip(chain_.joints, ref.ids):
        k, v = m.joints[jid].idx_q, m.joints[jid].idx_v
        lim = joint.limits
        assert (lim.velocity, lim.effort) == (m.velocityLimit[v], m.effortLimit[v]), joint.name
        if joint.type == "continuous":
            assert lim.lower is None and lim.upper is None
        else:
            assert (lim.lower, lim.upper) == (m.lowerPositionLimit[k], m.upperPositionLimit[k]), joint.name
    arrays = chain_.limit_arrays()
    assert np.array_equal(arrays["vmax"], [j.limits.velocity for j in chain_.joints])


def test_inertials_equal_pinocchio(case):
    """Each joint's body (its child link, the links fixed to it and those behind joints off the chain at zero) in the
    child link's frame, as pinocchio merges them."""
    name, _, chain_, ref = case
    mass, com, inertia = chain_.inertial_arrays()
    length, moment = np.abs(com).max(), np.abs(inertia).max()  # the arm's scales: a centre may be at the origin
    for i in range(chain_.n):
        m, c, I = ref.inertia(i)  # noqa: E741
        assert mass[i] == pytest.approx(m, rel=RTOL), (name, i)
        assert np.abs(com[i] - c).max() <= RTOL * length, (name, i)
        assert np.abs(inertia[i] - I).max() <= RTOL * moment, (name, i)
        assert np.array_equal(inertia[i], inertia[i].T)


def test_real_arms_read_as_published():
    panda = read_urdf(DATA / "panda.urdf", tip="panda_hand_tcp")
    assert panda.names == tuple(f"panda_joint{i}" for i in range(1, 8)) and panda.base == "panda_link0"
    assert panda.excluded == ("panda_finger_joint1", "panda_finger_joint2")  # the fingers (one a mimic) stay off the chain
    # ... held at zero, carried by the last joint with the hand fixed to it
    assert set(panda.body_links[-1]) == {"panda_link7", "panda_link8", "panda_hand", "panda_hand_tcp",
                                         "panda_leftfinger", "panda_rightfinger"}
    assert panda.body_links[-1][0] == "panda_link7"
    assert panda.joints[3].limits == JointLimits(-3.0718, -0.0698, 2.175, 87.0)
    assert np.allclose(panda.tool[:3, 3], [0.0, 0.0, 0.107 + 0.1034], rtol=RTOL, atol=0)
    ur5 = read_urdf(str(DATA / "ur5_robot.urdf"), tip="tool0")
    assert ur5.base == "world" and ur5.joint_types == "RRRRRR" and ur5.excluded == ()
    assert [f.name for f in ur5.fixed[0]] == ["world_joint"] and [f.name for f in ur5.fixed[-1]] == ["wrist_3_link-tool0_fixed_joint"]
    assert ur5.links[1].inertial == Inertial(8.393, Origin((0.0, 0.0, 0.28)), ((0.22689067591, 0.0, 0.0), (0.0, 0.22689067591, 0.0), (0.0, 0.0, 0.0151074)))


# --- properties ------------------------------------------------------------------------------------------


def _fd_jacobian(chain_, q, h=1e-6):
    """Central differences of the pose: columns (dp/dq_i; vee(dR/dq_i R^T))."""
    cols = []
    for i in range(chain_.n):
        dq = np.zeros(chain_.n)
        dq[i] = h
        Tp, Tm, T = chain_.pose(q + dq), chain_.pose(q - dq), chain_.pose(q)
        dT = (Tp - Tm) / (2 * h)
        W = dT[:3, :3] @ T[:3, :3].T
        cols.append(np.concatenate([dT[:3, 3], [W[2, 1], W[0, 2], W[1, 0]]]))
    return np.array(cols).T


def test_jacobian_equals_finite_differences_of_the_pose(case):
    name, _, chain_, _ = case
    for q in configurations(chain_, seed=2, count=10):
        J = chain_.geometric_jacobian(q)
        assert rel_err(_fd_jacobian(chain_, q), J) < 1e-8, name


def test_batched_equals_per_sample(case):
    _, _, chain_, _ = case
    q = configurations(chain_, seed=3, count=12).reshape(3, 4, chain_.n)
    T, J = chain_.pose(q), chain_.geometric_jacobian(q)
    assert T.shape == (3, 4, 4, 4) and J.shape == (3, 4, 6, chain_.n)
    for idx in np.ndindex(3, 4):
        assert np.array_equal(T[idx], chain_.pose(q[idx])) and np.array_equal(J[idx], chain_.geometric_jacobian(q[idx]))


def test_a_chain_from_a_middle_link_is_the_full_chain_composed():
    """UR5 from shoulder_link: T_shoulder^tool = (T_world^shoulder)^-1 T_world^tool, for the joints below it."""
    xml = (DATA / "ur5_robot.urdf").read_text()
    full = read_urdf(xml, tip="tool0")
    upper = read_urdf(xml, base="world", tip="shoulder_link")
    lower = read_urdf(xml, base="shoulder_link", tip="tool0")
    assert lower.names == full.names[1:] and lower.excluded == ("shoulder_pan_joint",)
    q = configurations(full, seed=4, count=20)
    composed = np.linalg.inv(upper.pose(q[:, :1])) @ full.pose(q)
    assert rel_err(lower.pose(q[:, 1:]), composed).max() < RTOL


def test_path_text_bytes_and_pathlike_read_the_same():
    text = (DATA / "ur5_robot.urdf").read_text()
    sources = (text, text.encode(), DATA / "ur5_robot.urdf", str(DATA / "ur5_robot.urdf"))
    a, *others = (read_urdf(s, tip="tool0") for s in sources)
    assert all(o == a for o in others) and len(others) == 3


def test_lambdified_pose_equals_sympy_subs():
    """STYLE 6: the numeric pose is the SymPy chain's, at seeded points."""
    xml, tip = CASES["random3"]
    chain_ = read_urdf(xml, tip=tip)
    q = sp.symbols("q1:4", real=True)
    frames, T = chain(chain_.joints_sym(q), tool=chain_.tool_sym())
    for qk in configurations(chain_, seed=5, count=3):
        exact = np.array(T.subs(dict(zip(q, qk))).evalf(20), dtype=float)
        assert rel_err(chain_.pose(qk), exact) < RTOL
    assert len(frames) == 4


def test_dh_rows_as_chain_joints_give_the_dh_chain():
    """symbolic.chain.dh_joint: the same frames and Jacobian as symbolic.kinematics, on a seeded random table."""
    from armtraj._codegen import lambdify_entries
    from armtraj.symbolic import kinematics
    from armtraj.symbolic.chain import dh_joint, geometric_jacobian

    rng = np.random.default_rng(8)
    q = sp.symbols("q1:5", real=True)
    L = sp.Symbol("L", positive=True)
    v = [sp.Float(x) for x in rng.uniform(-1, 1, 12)]
    rows = (
        kinematics.DHRow(q[0] + v[0], L, v[1], v[2], "R"),
        kinematics.DHRow(v[3], q[1] + v[4], v[5], v[6], "P"),
        kinematics.DHRow(q[2], v[7], L, sp.pi / 2, "R"),
        kinematics.DHRow(q[3] - v[8], v[9], v[10], v[11], "R"),
    )
    frames, T = kinematics.chain(rows)
    J = kinematics.geometric_jacobian(rows, frames, T)
    joints = tuple(dh_joint(r) for r in rows)
    frames2, T2 = chain(joints)
    J2 = geometric_jacobian(joints, frames2, T2)
    args = (*q, L)
    entries = [e for F in frames for e in F] + list(J)
    mine = [e for F in frames2 for e in F] + list(J2)
    x = np.column_stack([rng.uniform(-3, 3, (20, 4)), rng.uniform(0.1, 2, 20)])
    theirs, ours = (lambdify_entries(args, es, (len(es),))(*x.T) for es in (entries, mine))
    assert rel_err(ours, theirs).max() < RTOL
    with pytest.raises(ValueError, match=r"theta must be q \+ offset"):
        dh_joint(kinematics.DHRow(2 * q[0], 0, 1, 0, "R"))


def test_joint_screws_are_the_axes():
    """The chain's link transforms feed armtraj.symbolic.dynamics: A^-1 dA/dq is (axis, 0) or (0, axis)."""
    q = sp.Symbol("q", real=True)
    rng = np.random.default_rng(6)
    origin = origin_transform(rng.uniform(-1, 1, 3).tolist(), rng.uniform(-3, 3, 3).tolist())
    axis = rng.normal(size=3)
    axis = axis / np.linalg.norm(axis)
    for kind in ("R", "P"):
        s, u = joint_screw(ChainJoint(origin, tuple(axis), kind, q).transform, q)
        s, u = np.array(s, dtype=float).ravel(), np.array(u, dtype=float).ravel()
        want_s, want_u = (axis, np.zeros(3)) if kind == "R" else (np.zeros(3), axis)
        assert np.abs(s - want_s).max() < 1e-14 and np.abs(u - want_u).max() < 1e-14


def test_axis_is_normalised_and_continuous_has_no_position_limits():
    scaled = read_urdf(_urdf(_joint("j", "continuous", "a", "b", '<axis xyz="0 0 2"/><limit lower="-1" upper="1" velocity="3" effort="4"/>')))
    unit = read_urdf(_urdf(_joint("j", "continuous", "a", "b", '<axis xyz="0 0 1"/>')))
    assert scaled.joints[0].axis == (0.0, 0.0, 1.0)
    assert scaled.joints[0].limits == JointLimits(None, None, 3.0, 4.0)
    q = np.random.default_rng(7).uniform(-3, 3, (5, 1))
    assert np.array_equal(scaled.pose(q), unit.pose(q))
    assert unit.limit_arrays() == {"q_min": None, "q_max": None, "vmax": None, "effort": None}


def test_default_tip_is_the_single_leaf():
    c = read_urdf(_urdf(_joint("j1", "revolute", "a", "b"), _joint("f", "fixed", "b", "c")))
    assert (c.base, c.tip, c.names, c.body_links) == ("a", "c", ("j1",), (("b", "c"),))
    assert c.links[0].inertial is None and c.inertials[0].mass == 0.0  # no inertial: no mass, at the frame origin


# --- refusals ----------------------------------------------------------------------------------------------


LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'


def _joint(name, kind, parent, child, extra='<axis xyz="0 0 1"/>' + LIMIT):
    return f'<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>{extra}</joint>'


def _urdf(*joints, links=None):
    import re

    if links is None:
        links = sorted({m for j in joints for m in re.findall(r'link="([^"]+)"', j)})
    return '<robot name="t">' + "".join(f'<link name="{n}"/>' for n in links) + "".join(joints) + "</robot>"


R_AB, R_BC = _joint("j1", "revolute", "a", "b"), _joint("j2", "revolute", "b", "c")

REFUSALS = {
    "mimic": (_urdf(R_AB, _joint("j2", "revolute", "b", "c", LIMIT + '<mimic joint="j1"/>')), {},
              r"'j2' mimics joint 'j1'.*mimic joint; end the chain above it \(tip='b'\)"),
    "floating": (_urdf(R_AB, _joint("j2", "floating", "b", "c")), {}, r"'j2' is floating.*cannot hold a floating.*base='c'.*tip='b'"),
    "planar": (_urdf(_joint("j0", "planar", "a", "b"), R_BC), {}, r"'j0' is planar.*start the chain below it \(base='b'\)"),
    "branch without tip": (_urdf(R_AB, R_BC, _joint("j3", "revolute", "b", "d")), {}, r"tip must be given.*several leaves \['c', 'd'\]"),
    "missing link": (_urdf(R_AB, R_BC, links=["a", "b"]), {}, r"joint 'j2' names link 'c', which the URDF does not define"),
    "two parents": (_urdf(R_AB, R_BC, _joint("j3", "revolute", "a", "c")), {}, r"'c' is the child of two joints .*cycle"),
    "cycle, no root": (_urdf(R_AB, _joint("j2", "revolute", "b", "a")), {}, r"form a cycle"),
    "cycle off the root": (_urdf(R_AB, _joint("j2", "revolute", "c", "d"), _joint("j3", "revolute", "d", "c")), {},
                           r"\['c', 'd'\] are not below the root 'a'.*cycle"),
    "several roots": (_urdf(R_AB, _joint("j2", "revolute", "c", "d")), {}, r"several root links \['a', 'c'\]"),
    "tip above base": (_urdf(R_AB, R_BC), {"base": "b", "tip": "a"}, r"tip 'a' is not below base 'b'"),
    "base not a link": (_urdf(R_AB), {"base": "z"}, r"base must be a link of the URDF 't'; got 'z', its links are \['a', 'b'\]"),
    "tip misspelt": (_urdf(R_AB, _joint("j2", "revolute", "b", "l_ankle"), _joint("j3", "revolute", "b", "l_wrist")), {"tip": "l_ankle_link"},
                     r"tip must be a link of the URDF 't'; got 'l_ankle_link' \(closest: \['l_ankle'\]\), its links are"),
    "no moving joint": (_urdf(_joint("f", "fixed", "a", "b")), {}, r"no moving joint"),
    "unknown type": (_urdf(_joint("j1", "hinge", "a", "b")), {}, r"type 'hinge'; URDF joint types are"),
    "zero axis": (_urdf(_joint("j1", "revolute", "a", "b", '<axis xyz="0 0 0"/>')), {}, r"<axis xyz> must be a non-zero"),
    "two numbers": (_urdf(_joint("j1", "revolute", "a", "b", '<origin xyz="0 1"/>')), {}, r"<origin xyz> must be 3 finite numbers"),
    "nan": (_urdf(_joint("j1", "revolute", "a", "b", '<origin rpy="0 nan 0"/>')), {}, r"<origin rpy> must be 3 finite numbers"),
    "words": (_urdf(_joint("j1", "revolute", "a", "b", '<origin xyz="0 one 0"/>')), {}, r"<origin xyz> must be numeric"),
    "lower above upper": (_urdf(_joint("j1", "revolute", "a", "b", '<limit lower="1" upper="0" effort="1" velocity="1"/>')), {},
                          r"lower <= upper, got lower=1.0"),
    "lower above the absent upper": (_urdf(_joint("j1", "revolute", "a", "b", '<limit lower="0.5" effort="1" velocity="1"/>')), {},
                                     r"lower <= upper, got lower=0.5 and no upper \(URDF reads an absent upper as 0\)"),
    "negative velocity": (_urdf(_joint("j1", "prismatic", "a", "b", '<limit effort="1" velocity="-1"/>')), {}, r"<limit velocity> must be >= 0"),
    "revolute without limit": (_urdf(_joint("j1", "revolute", "a", "b", "")), {}, r"'j1' is revolute but has no <limit>.*continuous"),
    "prismatic without limit": (_urdf(_joint("j1", "prismatic", "a", "b", "")), {}, r"'j1' is prismatic but has no <limit>"),
    "limit without effort": (_urdf(_joint("j1", "revolute", "a", "b", '<limit velocity="1"/>')), {}, r"<limit> must give effort.*write 0"),
    "limit without velocity": (_urdf(_joint("j1", "continuous", "a", "b", '<limit effort="1"/>')), {}, r"<limit> must give velocity"),
    "empty dynamics": (_urdf(_joint("j1", "revolute", "a", "b", LIMIT + "<dynamics/>")), {}, r"<dynamics> must give damping and/or"),
    "mimic naming nothing": (_urdf(_joint("j1", "revolute", "a", "b", LIMIT + "<mimic/>")), {}, r"<mimic> must name the joint"),
    "underscores": (_urdf(_joint("j1", "revolute", "a", "b", '<origin xyz="1_0 0 0"/>' + LIMIT)), {}, r"<origin xyz> must be numeric"),
    "negative mass": ('<robot name="t"><link name="a"/><link name="b"><inertial><mass value="-1"/>'
                      '<inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>' + R_AB + "</robot>", {},
                      r"link 'b' <inertial><mass value> must be >= 0"),
    "inertia incomplete": ('<robot name="t"><link name="a"/><link name="b"><inertial><mass value="1"/>'
                           '<inertia ixx="1" ixy="0" iyy="1" iyz="0" izz="1"/></inertial></link>' + R_AB + "</robot>", {},
                           r"ixz is missing"),
    "no parent element": ('<robot name="t"><link name="a"/><joint name="j" type="fixed"><child link="a"/></joint></robot>', {},
                          r"joint 'j' must have <parent link="),
    "duplicate link": ('<robot name="t"><link name="a"/><link name="a"/></robot>', {}, r"two links named 'a'"),
    "not xml": ("<robot", {}, r"source is not well-formed XML"),
    "not a robot": ("<sdf/>", {}, r"top element must be <robot>, got <sdf>"),
    "no such file": ("no/such/file.urdf", {}, r"source must be a URDF file path or the URDF's XML text.*no file"),
    "not text": (42, {}, r"source must be a URDF file path or the URDF's XML text, got int"),
    "none": (None, {}, r"source must be a URDF file path or the URDF's XML text, got NoneType"),
    "bytes not utf-8": (b"<robot name='\xff'/>", {}, r"source is not well-formed XML \(not well-formed \(invalid token\)"),
    "a directory": (str(DATA), {}, r"no file .*urdf' can be read \(IsADirectoryError\)"),
}


@pytest.mark.parametrize("what", sorted(REFUSALS))
def test_refusals_say_what_is_wrong(what):
    source, kwargs, message = REFUSALS[what]
    with pytest.raises(ValueError, match=message):
        read_urdf(source, **kwargs)


def test_configurations_are_checked():
    c = read_urdf(_urdf(R_AB, R_BC))
    with pytest.raises(ValueError, match=r"q must have shape \(\.\.\., 2\)"):
        c.pose([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match=r"q must be finite"):
        c.geometric_jacobian([0.0, np.nan])
    with pytest.raises(ValueError, match=r"q must hold 2 symbols"):
        c.joints_sym(sp.symbols("x:1"))


# --- the same arms as armtraj.Robot (armtraj.robot.from_urdf) ---------------------------------------------


@pytest.fixture(scope="module", params=sorted(ARMS))
def arm(request):
    """``(robot from the URDF, pinocchio's model of the whole file, ids, tip)``: the joints off our chain (the
    Panda's fingers) still at pinocchio's neutral configuration, as our chain holds them (at zero)."""
    from armtraj.robot import from_urdf

    file, tip = ARMS[request.param]
    robot = from_urdf(DATA / file, tip=tip)
    model = pin.buildModelFromUrdf(str(DATA / file))
    ids = [model.getJointId(name) for name in robot.joint_names]
    return robot, model, ids, tip


def _pin_state(model, ids, *arrays):
    """Our joint arrays as pinocchio's q, v, a (joints off the chain at neutral, still)."""
    out = [pin.neutral(model)] + [np.zeros(model.nv) for _ in arrays[1:]]
    for i, jid in enumerate(ids):
        out[0][model.joints[jid].idx_q] = arrays[0][i]
        for k in range(1, len(arrays)):
            out[k][model.joints[jid].idx_v] = arrays[k][i]
    return out


def test_robot_from_urdf_pose_and_jacobian_equal_pinocchio(arm):
    robot, model, ids, tip = arm
    data, frame, cols = model.createData(), model.getFrameId(tip), [model.joints[j].idx_v for j in ids]
    rng = np.random.default_rng(7)
    q = rng.uniform(np.maximum(robot.limits.q_min, -np.pi), np.minimum(robot.limits.q_max, np.pi), (N_CONFIGS, robot.n))
    T, J = robot.pose(q), robot.geometric_jacobian(q)
    for k in range(N_CONFIGS):
        (qq,) = _pin_state(model, ids, q[k])
        pin.framesForwardKinematics(model, data, qq)
        Jp = pin.computeFrameJacobian(model, data, qq, frame, pin.LOCAL_WORLD_ALIGNED)[:, cols]
        assert rel_err(T[k], data.oMf[frame].homogeneous) <= RTOL, k
        assert rel_err(J[k], Jp) <= RTOL, k


def test_robot_from_urdf_dynamics_equal_pinocchio(arm):
    """rnea, crba and computeGeneralizedGravity on seeded states, 1e-10 relative (issue 20 item 3)."""
    robot, model, ids, _ = arm
    data, cols = model.createData(), [model.joints[j].idx_v for j in ids]
    rng = np.random.default_rng(8)
    q = rng.uniform(np.maximum(robot.limits.q_min, -np.pi), np.minimum(robot.limits.q_max, np.pi), (50, robot.n))
    qd, qdd = rng.uniform(-2.0, 2.0, (2, 50, robot.n))
    tau, M, g, h = robot.inverse_dynamics(q, qd, qdd), robot.mass_matrix(q), robot.gravity(q), robot.coriolis(q, qd)
    for k in range(50):
        qq, vv, aa = _pin_state(model, ids, q[k], qd[k], qdd[k])
        Mp = pin.crba(model, data, qq)
        Mp = (np.triu(Mp) + np.triu(Mp, 1).T)[np.ix_(cols, cols)]
        gp = pin.computeGeneralizedGravity(model, data, qq)[cols]
        assert rel_err(tau[k], pin.rnea(model, data, qq, vv, aa)[cols]) <= 1e-10, k
        assert rel_err(M[k], Mp) <= 1e-10, k
        assert rel_err(g[k], gp) <= 1e-10, k
        assert rel_err(h[k], pin.rnea(model, data, qq, vv, np.zeros(model.nv))[cols] - gp) <= 1e-10, k


def test_robot_from_urdf_keeps_names_limits_and_inertials(arm):
    robot, model, ids, _ = arm
    idx = [model.joints[j].idx_q for j in ids]
    assert robot.joint_names == tuple(model.names[j] for j in ids)
    assert np.array_equal(robot.limits.q_min, model.lowerPositionLimit[idx])
    assert np.array_equal(robot.limits.q_max, model.upperPositionLimit[idx])
    assert np.array_equal(robot.limits.vmax, model.velocityLimit[idx])
    assert np.array_equal(robot.limits.effort, model.effortLimit[idx])
    assert robot.limits.amax is None and robot.limits.jmax is None  # URDF has no field for them
    assert robot.inertials.n == robot.n and robot.inertials.mass[0] == pytest.approx(model.inertias[ids[0]].mass, rel=RTOL)


def test_urdf_velocity_or_effort_of_zero_is_unknown_on_that_joint_only():
    # helper E: one joint without a limit made the whole robot's vmax and effort None, and check_limits then passed
    # a joint at 3.4 times its URDF velocity limit; the known values are kept (as pinocchio keeps them)
    from armtraj.robot import from_urdf

    text = (DATA / "ur5_robot.urdf").read_text()
    xml = text.replace('effort="28.0"', 'effort="0"', 1)
    assert xml != text
    robot, full = from_urdf(xml, tip="tool0"), from_urdf(text, tip="tool0")
    unknown = np.flatnonzero(~np.isfinite(robot.limits.effort))
    assert unknown.size == 1 and full.limits.effort[unknown[0]] == 28.0  # the joint whose effort was zeroed
    keep = np.isfinite(robot.limits.effort)
    assert np.array_equal(robot.limits.effort[keep], full.limits.effort[keep])
    assert np.array_equal(robot.limits.vmax, full.limits.vmax)
    everywhere = text.replace('effort="150.0"', 'effort="0"').replace('effort="28.0"', 'effort="0"')
    assert from_urdf(everywhere, tip="tool0").limits.effort is None  # unknown on every joint: no field at all
    fast = armtraj.cubic(np.zeros(6), np.full(6, 0.5), 0.1)  # 7.5 rad/s on every joint
    assert not armtraj.check_limits(fast, limits=robot.limits).ok


def test_ur5_from_urdf_ik_round_trips_on_reachable_poses():
    from armtraj.robot import from_urdf

    robot = from_urdf(DATA / "ur5_robot.urdf", tip="tool0")
    q = np.random.default_rng(9).uniform(-np.pi, np.pi, (20, 6))
    T = robot.pose(q)
    res = robot.ik_solve(T)
    assert res.success.all()
    got = robot.pose(res.q)
    assert np.abs(got[:, :3, 3] - T[:, :3, 3]).max() <= 1e-9 * robot.scale
    assert np.abs(got[:, :3, :3] - T[:, :3, :3]).max() <= 1e-9
    assert np.all((res.q >= robot.limits.q_min) & (res.q <= robot.limits.q_max))


def test_robot_from_urdf_is_the_chain_on_random_chains(case):
    """Continuous and prismatic joints about random axes, fixed joints between them: the Robot is the chain."""
    from armtraj.robot import from_urdf

    name, xml, chain_, _ = case
    robot = from_urdf(xml, tip=chain_.tip)
    q = configurations(chain_, 0, count=40)
    np.testing.assert_allclose(robot.pose(q), chain_.pose(q), rtol=0, atol=1e-14 * robot.scale)
    np.testing.assert_allclose(robot.geometric_jacobian(q), chain_.geometric_jacobian(q), rtol=0, atol=1e-14 * robot.scale)
    lim = chain_.limit_arrays()
    if lim["q_min"] is not None:
        assert np.array_equal(robot.limits.q_min, lim["q_min"]) and np.array_equal(robot.limits.q_max, lim["q_max"])
    assert robot.joint_types == chain_.joint_types and robot.joint_names == chain_.names


def test_from_urdf_reads_lower_equal_upper_as_no_position_limit():
    """URDF's absent lower and upper are 0 and 0 (read_urdf keeps them, as pinocchio does); exporters write 0 0 for
    "unknown": the robot's joint is unlimited, not stuck (example-robot-data's double pendulum, centauro's wheels)."""
    from armtraj.robot import from_urdf

    def arm(limit):
        return ('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/>'
                f'<child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/>{limit}</joint></robot>')

    for limit in ('<limit effort="3" velocity="2"/>', '<limit lower="0.5" upper="0.5" effort="3" velocity="2"/>'):
        model = pin.buildModelFromXML(arm(limit))
        assert read_urdf(arm(limit)).limit_arrays()["q_min"].tolist() == model.lowerPositionLimit.tolist()
        robot = from_urdf(arm(limit))
        assert robot.limits.q_min.tolist() == [-np.inf] and robot.limits.q_max.tolist() == [np.inf], limit
        assert robot.limits.vmax.tolist() == [2.0] and robot.limits.effort.tolist() == [3.0]
    lower_only = from_urdf(arm('<limit lower="-1" effort="3" velocity="2"/>'))  # upper absent: 0, as urdfdom reads it
    assert (lower_only.limits.q_min.tolist(), lower_only.limits.q_max.tolist()) == ([-1.0], [0.0])


# --- read as ROS's urdfdom reads it (pinocchio's parser) -----------------------------------------------------

#: One joint's type and the elements after its axis. Each is read by read_urdf as pinocchio (urdfdom) reads it,
#: or refused by both. read_urdf refuses more than urdfdom: lower > upper, negative rates, a zero axis, negative
#: masses (REFUSALS above); urdfdom takes those.
JOINT_VARIANTS = {
    "full": ("revolute", '<limit lower="-1" upper="2" effort="3" velocity="4"/>'),
    "lower only": ("revolute", '<limit lower="-1.25" effort="3" velocity="4"/>'),
    "upper only": ("prismatic", '<limit upper="0.3" effort="3" velocity="4"/>'),
    "neither lower nor upper": ("revolute", '<limit effort="3" velocity="4"/>'),
    "zeros": ("prismatic", '<limit lower="0" upper="0" effort="0" velocity="0"/>'),
    "continuous with a limit": ("continuous", '<limit lower="-1" upper="1" effort="3" velocity="4"/>'),
    "continuous without": ("continuous", ""),
    "damping": ("revolute", LIMIT + '<dynamics damping="0.7"/>'),
    "friction": ("prismatic", LIMIT + '<dynamics friction="0.2"/>'),
    "damping and friction": ("continuous", '<dynamics damping="0.7" friction="0.25"/>'),
    "calibration": ("revolute", LIMIT + '<calibration rising="0.1" falling="-0.1"/>'),
    "safety controller": ("revolute", LIMIT + '<safety_controller soft_lower_limit="-0.5" soft_upper_limit="0.5" '
                                              'k_position="10" k_velocity="5"/>'),
    "two limits": ("revolute", '<limit lower="-2" upper="2" effort="3" velocity="4"/><limit lower="-1" upper="1" effort="1" velocity="1"/>'),
    "exponents and signs": ("revolute", '<limit lower="-1.5e0" upper="+.5" effort="3E1" velocity="4."/>'),
    # refused by both
    "revolute without a limit": ("revolute", ""),
    "prismatic without a limit": ("prismatic", ""),
    "no effort": ("revolute", '<limit lower="-1" upper="1" velocity="4"/>'),
    "no velocity": ("continuous", '<limit effort="3"/>'),
    "empty dynamics": ("revolute", LIMIT + "<dynamics/>"),
}


def _one_joint(kind, extra, axis="0.6 0 0.8"):
    return ('<robot name="v"><link name="a"/><link name="b"><inertial><mass value="1.5"/>'
            '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>'
            f'<joint name="j" type="{kind}"><parent link="a"/><child link="b"/><origin xyz="0.1 0.2 0.3" rpy="0.1 0.2 0.3"/>'
            f'<axis xyz="{axis}"/>{extra}</joint></robot>')


def _pinocchio_or_none(xml):
    try:
        return pin.buildModelFromXML(xml)
    except ValueError:  # urdfdom refused the file ("does not contain a valid URDF model")
        return None


@pytest.mark.parametrize("variant", sorted(JOINT_VARIANTS))
def test_limits_and_dynamics_read_as_urdfdom_reads_them(variant):
    xml = _one_joint(*JOINT_VARIANTS[variant])
    model = _pinocchio_or_none(xml)
    if model is None:
        with pytest.raises(ValueError, match=r"joint 'j' .*(urdfdom refuses|must give)"):
            read_urdf(xml)
        return
    (joint,) = read_urdf(xml).joints
    jm = model.joints[model.getJointId("j")]
    lim = joint.limits
    rates = (np.inf if lim.velocity is None else lim.velocity, np.inf if lim.effort is None else lim.effort)
    assert rates == (model.velocityLimit[jm.idx_v], model.effortLimit[jm.idx_v]), variant
    if joint.type == "continuous":
        assert lim.lower is None and lim.upper is None  # pinocchio's cos, sin bounds are no joint limit
    else:
        assert (lim.lower, lim.upper) == (model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]), variant
    assert (joint.dynamics.damping, joint.dynamics.friction) == (model.damping[jm.idx_v], model.friction[jm.idx_v])


def _decorated(plain: str) -> str:
    """``plain`` with what a real file carries besides the chain: an XML declaration, comments, namespaces (a default
    one, a declared xacro prefix and an undeclared one), visuals and collisions with package:// meshes, materials,
    calibration, a safety controller, transmissions, gazebo and ros2_control tags."""
    head = ('<?xml version="1.0" encoding="utf-8"?>\n<!-- generated by xacro: do not edit -->\n'
            '<robot xmlns="http://www.ros.org" xmlns:xacro="http://wiki.ros.org/xacro" name=')
    mesh = ('<visual><origin xyz="0 0 0.1"/><geometry><mesh filename="package://nowhere_description/meshes/x.dae" '
            'scale="0.001 0.001 0.001"/></geometry><material name="grey"><color rgba="0.5 0.5 0.5 1"/></material></visual>'
            '<collision><geometry><mesh filename="package://nowhere_description/meshes/x.stl"/></geometry></collision>')
    extras = ('<material name="grey"><color rgba="0.5 0.5 0.5 1"/></material><xacro:property name="d" value="0.1"/>'
              '<xacro:macro name="m" params="p"><link name="${p}"/></xacro:macro><sdf:extra/>'
              '<transmission name="t1"><type>transmission_interface/SimpleTransmission</type><joint name="j1">'
              '<hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface></joint>'
              '<actuator name="m1"><mechanicalReduction>100</mechanicalReduction></actuator></transmission>'
              '<gazebo reference="b"><material>Gazebo/Grey</material><selfCollide>true</selfCollide></gazebo>'
              '<gazebo><plugin name="control" filename="libgazebo_ros_control.so"><joint name="j9" type="fixed"/></plugin></gazebo>'
              '<ros2_control name="arm" type="system"><joint name="j1"><command_interface name="position"/></joint></ros2_control>'
              '<!-- a comment between the tags -->')
    out = plain.replace("</joint>", '<calibration rising="0.0"/><safety_controller soft_lower_limit="-0.9" '
                        'soft_upper_limit="0.9" k_position="100" k_velocity="10"/><dynamics damping="0.5"/></joint>')
    out = out.replace('<link name="b"/>', f'<link name="b"><!-- the upper arm -->{mesh}</link>')
    return out.replace('<robot name=', head, 1).replace("</robot>", extras + "</robot>")


def test_what_armtraj_does_not_read_changes_nothing():
    """The decorated file reads as the plain one (damping aside: read, in every joint); pinocchio reads both alike."""
    plain = _urdf(R_AB, R_BC, _joint("f", "fixed", "c", "d", ""))
    fancy = _decorated(plain)
    assert fancy.count("package://") == 2 and fancy.count("<dynamics") == 3
    a, b = read_urdf(plain), read_urdf(fancy)
    assert b.name == "t" and b.names == ("j1", "j2") and b.tip == "d"
    assert [j.dynamics.damping for j in b.joints] == [0.5, 0.5] and [j.dynamics.damping for j in a.joints] == [0.0, 0.0]
    assert [replace(j, dynamics=JointDynamics()) for j in b.joints] == list(a.joints)
    assert (a.fixed, a.links, a.inertials, a.excluded) == (b.fixed, b.links, b.inertials, b.excluded)
    ref = Pinocchio(fancy, b)
    for q in np.random.default_rng(30).uniform(-1, 1, (10, 2)):
        T, J = ref.pose_and_jacobian(q)
        assert rel_err(b.pose(q), T) < RTOL and rel_err(b.geometric_jacobian(q), J) < RTOL


@pytest.mark.parametrize("encoding", ["utf-8", "utf-8-sig", "latin-1", "utf-16"])
def test_files_are_decoded_as_their_declaration_says(tmp_path, encoding):
    """A file's bytes are expat's to decode (the declaration, a BOM); a string may start with a BOM."""
    xml = _urdf(R_AB).replace('name="t"', 'name="bras articulé"', 1)
    declared = f'<?xml version="1.0" encoding="{encoding.replace("-sig", "")}"?>\n' + xml
    path = tmp_path / "arm.urdf"
    path.write_bytes(declared.encode(encoding))
    assert read_urdf(path).name == read_urdf(path.read_bytes()).name == "bras articulé"
    assert read_urdf("\ufeff" + xml).name == "bras articulé"


def _two_bodies(inertia_c):
    """Two revolute joints; link c's <inertia> as given (ixx ixy ixz iyy iyz izz)."""
    names = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
    attrs = " ".join(f'{k}="{v!r}"' for k, v in zip(names, inertia_c))
    return ('<robot name="r"><link name="a"/><link name="b"><inertial><origin xyz="0.2 0 0"/><mass value="2"/>'
            '<inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.25"/></inertial></link>'
            f'<link name="c"><inertial><origin xyz="0.1 0.05 0"/><mass value="0.5"/><inertia {attrs}/></inertial></link>'
            + _joint("j1", "revolute", "a", "b", '<axis xyz="0 1 0"/>' + LIMIT)
            + _joint("j2", "revolute", "b", "c", '<origin xyz="0.5 0 0"/><axis xyz="0 1 0"/>' + LIMIT) + "</robot>")


def test_a_link_whose_inertia_is_rounding_noise_is_read():
    """iCub's URDF writes some inertias as 1e-20 entries with a principal moment of -1e-20: rounding noise beside the
    arm's, read (not refused as indefinite), and the dynamics are pinocchio's."""
    from armtraj.robot import from_urdf

    xml = _two_bodies((1.35525e-20, 1.35525e-20, 0.0, 0.0, 0.0, 0.0))
    robot, model = from_urdf(xml), pin.buildModelFromXML(xml)
    data, rng = model.createData(), np.random.default_rng(31)
    for q, qd, qdd in rng.uniform(-1, 1, (10, 3, 2)):
        assert rel_err(robot.inverse_dynamics(q, qd, qdd), pin.rnea(model, data, q, qd, qdd)) <= 1e-10
        assert rel_err(robot.gravity(q), pin.computeGeneralizedGravity(model, data, q)) <= 1e-10


def test_an_inertia_no_body_has_is_refused_naming_its_links():
    from armtraj.robot import from_urdf

    with pytest.raises(ValueError, match=r"no rigid body for joint 'j2': the links it moves \['c'\] merged have an inertia "
                                         r"that must be positive semi-definite.*-0.02.*correct their <inertial><inertia>"):
        from_urdf(_two_bodies((0.05, 0.0, 0.0, 0.01, 0.0, -0.02)))
    assert read_urdf(_two_bodies((0.05, 0.0, 0.0, 0.01, 0.0, -0.02))).names == ("j1", "j2")  # the chain itself reads


def _real_files():
    """Real URDFs that are not in the project, where this machine has them: example-robot-data 6.0.0's (unpacked at
    $ARMTRAJ_ERD_ROBOTS, default /tmp/erdx/.../robots) and the Robotics Toolbox's rtbdata (requirements-bench.txt)."""
    import importlib.util
    import os

    roots = [Path(os.environ.get("ARMTRAJ_ERD_ROBOTS", "/tmp/erdx/cmeel.prefix/share/example-robot-data/robots"))]
    spec = importlib.util.find_spec("rtbdata")
    if spec is not None and spec.submodule_search_locations:
        roots += [Path(p) / "xacro" for p in spec.submodule_search_locations]
    return sorted(str(f) for root in roots if root.is_dir() for f in root.rglob("*.urdf"))


def test_every_joint_of_real_files_reads_as_pinocchio_reads_it():
    """Each moving joint of every real file pinocchio loads: limits (position, velocity, effort) and damping,
    friction equal pinocchio's model (urdfdom's reading); a file it refuses is refused here too."""
    from armtraj.urdf import MOVING, _root, _tree

    files = _real_files()
    if not files:
        pytest.skip("no real URDFs here: unpack example-robot-data (ARMTRAJ_ERD_ROBOTS) or install requirements-bench.txt")
    joints = 0
    for f in files:
        try:
            model = pin.buildModelFromUrdf(f)
        except ValueError:  # urdfdom refused the file
            model = None
        if model is None:
            with pytest.raises(ValueError):
                _tree(_root(f))
            continue
        for j in _tree(_root(f)).joints.values():
            if j.type not in MOVING:
                continue
            jm = model.joints[model.getJointId(j.name)]
            lim, v = j.limits, jm.idx_v
            rates = (np.inf if lim.velocity is None else lim.velocity, np.inf if lim.effort is None else lim.effort)
            assert rates == (model.velocityLimit[v], model.effortLimit[v]), (f, j.name)  # inf: no <limit> (continuous)
            if j.type != "continuous":
                assert (lim.lower, lim.upper) == (model.lowerPositionLimit[jm.idx_q], model.upperPositionLimit[jm.idx_q]), (f, j.name)
            assert (j.dynamics.damping, j.dynamics.friction) == (model.damping[v], model.friction[v]), (f, j.name)
            joints += 1
    assert joints > 0


# --- links without <inertial>: the kinematics read, the dynamics refused (issue 20) -------------------------------


ZERO_INERTIA = '<inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>'
C_INERTIA = (0.05, 0.0, 0.0, 0.05, 0.0, 0.05)


def _link_c(inner: str, after: str = "") -> str:
    """:func:`_two_bodies` with link c's element ``<link name="c">inner</link>``, and ``after`` before ``</robot>``."""
    xml = _two_bodies(C_INERTIA)
    start, end = xml.index('<link name="c">'), xml.index("</link>", xml.index('<link name="c">')) + len("</link>")
    return xml[:start] + f'<link name="c">{inner}</link>' + xml[end:].replace("</robot>", after + "</robot>")


def test_a_moving_link_without_inertial_loads_but_every_dynamics_call_names_it():
    """A URDF link without <inertial> is not known to be massless: a robot that reads it gives no torques at all
    rather than the zeros pinocchio's buildModelFromXML reads (helper K: they were silently zero)."""
    from armtraj.dynamics import Inertials, inverse_dynamics
    from armtraj.robot import from_urdf
    from armtraj.timing import straight_path

    robot, full = from_urdf(_link_c("")), from_urdf(_two_bodies(C_INERTIA))
    q = np.random.default_rng(3).uniform(-1, 1, (5, 2))
    assert np.array_equal(robot.pose(q), full.pose(q))  # kinematics need no inertials
    assert robot.inertials.missing == ("c",) and full.inertials.missing == ()
    said = (r"robot 'r' has no inertials for the links \['c'\].*<inertial>.*<mass value='0'/>.*with_inertials.*"
            r"missing=\(\)")
    calls = {"inverse_dynamics": lambda: robot.inverse_dynamics(q, q, q), "mass_matrix": lambda: robot.mass_matrix(q),
             "gravity": lambda: robot.gravity(q), "coriolis": lambda: robot.coriolis(q, q),
             "path_torque_coefficients": lambda: robot.path_torque_coefficients(q, q, q),
             "the module's function": lambda: inverse_dynamics(robot, robot.inertials, q, q, q),
             "time_optimal(effort=)": lambda: armtraj.time_optimal(straight_path([0.0, 0.0], [1.0, 0.5]), 1.0, 2.0,
                                                                   robot=robot, effort=[50.0, 20.0])}
    for what, call in calls.items():
        with pytest.raises(ValueError, match=said):
            call()
    timed = armtraj.time_optimal(straight_path([0.0, 0.0], [1.0, 0.5]), 1.0, 2.0, robot=robot, tool_speed=(0.3, None))
    assert timed.tf > 0  # a kinematic limit needs no inertials
    given = robot.with_inertials(Inertials(full.inertials.mass, full.inertials.com, full.inertials.inertia))
    assert np.array_equal(given.inverse_dynamics(q, q, q), full.inverse_dynamics(q, q, q))  # inertials given: dynamics
    # taken as massless by the caller's choice: pinocchio's reading of the same file
    massless = robot.with_inertials(replace(robot.inertials, missing=()))
    model = pin.buildModelFromXML(_link_c(""))
    data = model.createData()
    for k in range(q.shape[0]):
        assert rel_err(massless.inverse_dynamics(q[k], q[k], q[k]), pin.rnea(model, data, q[k], q[k], q[k])) <= 1e-10


@pytest.mark.parametrize("variant", ["mass 0 written", "mass on a link fixed to it"])
def test_a_link_given_mass_zero_or_carrying_one_has_pinocchios_dynamics(variant):
    """Mass 0 written is the file's word that the link is massless (a tool frame's), and a link without <inertial>
    whose mass is on a link fixed to it is that link's body: neither is missing, and the dynamics are pinocchio's."""
    from armtraj.robot import from_urdf

    fixed = ('<link name="d"><inertial><origin xyz="0 0.1 0"/><mass value="0.7"/><inertia ixx="0.01" ixy="0" ixz="0" '
             'iyy="0.02" iyz="0" izz="0.03"/></inertial></link>'
             + _joint("f", "fixed", "c", "d", '<origin xyz="0.1 0 0.2" rpy="0.3 0 0"/>'))
    xml = _link_c(f'<inertial><mass value="0"/>{ZERO_INERTIA}</inertial>') if variant == "mass 0 written" else _link_c("", fixed)
    robot, model = from_urdf(xml), pin.buildModelFromXML(xml)
    assert robot.inertials.missing == ()
    data, rng = model.createData(), np.random.default_rng(32)
    for q, qd, qdd in rng.uniform(-1, 1, (10, 3, 2)):
        assert rel_err(robot.inverse_dynamics(q, qd, qdd), pin.rnea(model, data, q, qd, qdd)) <= 1e-10
