"""The URDF chain as data (armtraj.urdf_chain), built by hand without any XML, against independent numpy and scipy.

Seeded random chains of revolute and prismatic joints about random unit axes, with random fixed
joints between them: the pose against the product of the joints' transforms written with scipy's
rotations, the geometric Jacobian against central differences of that pose, the origins' rpy
against scipy's extrinsic Euler angles, an inertial turned into its link's axes, and the limits
as arrays with unknown entries filled as :class:`armtraj.Limits` reads them.
"""

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from armtraj.urdf_chain import Inertial, JointLimits, Origin, UrdfChain, UrdfJoint, UrdfLink


def _origin(rng) -> Origin:
    return Origin(tuple(rng.uniform(-0.5, 0.5, 3)), tuple(rng.uniform(-math.pi, math.pi, 3)))


def _transform(o: Origin) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", o.rpy).as_matrix()  # lower case: fixed axes, Rz(y) Ry(p) Rx(r)
    T[:3, 3] = o.xyz
    return T


def random_chain(seed: int, n: int = 4):
    """A chain of ``n`` moving joints (the second prismatic) and 0-2 fixed joints before each and after the last."""
    rng = np.random.default_rng(seed)
    joints, fixed, links = [], [], []
    k = 0
    for i in range(n + 1):
        run = tuple(UrdfJoint(f"fixed{k + r}", "fixed", "p", "c", _origin(rng), None, JointLimits())
                    for r in range(rng.integers(0, 3)))
        k += len(run)
        fixed.append(run)
        if i == n:
            break
        axis = rng.normal(size=3)
        axis = tuple(axis / np.linalg.norm(axis))
        kind = "prismatic" if i == 1 else "revolute"
        joints.append(UrdfJoint(f"j{i + 1}", kind, f"l{i}", f"l{i + 1}", _origin(rng), axis,
                                JointLimits(lower=-1.0 - i, upper=1.0 + i, velocity=None if i == 2 else 1.5 + i)))
        links.append(UrdfLink(f"l{i + 1}", None))
    none = Inertial(0.0, Origin(), ((0.0, 0.0, 0.0),) * 3)
    chain = UrdfChain("random", "l0", "tip", tuple(joints), tuple(fixed), tuple(links), (none,) * n,
                      tuple((f"l{i + 1}",) for i in range(n)))
    return chain, rng


def pose_by_hand(chain: UrdfChain, q: np.ndarray) -> np.ndarray:
    """Fixed runs, then each joint's origin and motion (scipy's rotation about the axis, or a slide along it)."""
    T = np.eye(4)
    for run, j, qi in zip(chain.fixed, chain.joints, q):
        for f in run:
            T = T @ _transform(f.origin)
        M = np.eye(4)
        if j.type == "prismatic":
            M[:3, 3] = np.array(j.axis) * qi
        else:
            M[:3, :3] = Rotation.from_rotvec(np.array(j.axis) * qi).as_matrix()
        T = T @ _transform(j.origin) @ M
    for f in chain.fixed[-1]:
        T = T @ _transform(f.origin)
    return T


@pytest.mark.parametrize("seed", range(4))
def test_the_pose_is_the_product_of_the_joints_transforms(seed):
    chain, rng = random_chain(seed)
    q = rng.uniform(-2.0, 2.0, (20, chain.n))
    want = np.array([pose_by_hand(chain, qi) for qi in q])
    np.testing.assert_allclose(chain.pose(q), want, rtol=0, atol=1e-12)
    assert chain.pose(q[0]).shape == (4, 4) and chain.pose(q.reshape(4, 5, chain.n)).shape == (4, 5, 4, 4)


@pytest.mark.parametrize("seed", range(3))
def test_the_geometric_jacobian_is_the_pose_differentiated(seed):
    """Linear rows: d p / d q_i; angular rows: vee(dR/dq_i R^T), both by central differences of the hand pose."""
    chain, rng = random_chain(seed)
    h = 1e-6
    for q in rng.uniform(-2.0, 2.0, (5, chain.n)):
        J = chain.geometric_jacobian(q)
        T = pose_by_hand(chain, q)
        for i in range(chain.n):
            dq = np.zeros(chain.n)
            dq[i] = h
            Tp, Tm = pose_by_hand(chain, q + dq), pose_by_hand(chain, q - dq)
            dT = (Tp - Tm) / (2 * h)
            W = dT[:3, :3] @ T[:3, :3].T
            np.testing.assert_allclose(J[:3, i], dT[:3, 3], rtol=1e-6, atol=1e-8)
            np.testing.assert_allclose(J[3:, i], [W[2, 1], W[0, 2], W[1, 0]], rtol=1e-6, atol=1e-8)


def test_origins_turn_by_fixed_axis_roll_pitch_yaw():
    rng = np.random.default_rng(5)
    for _ in range(20):
        o = _origin(rng)
        np.testing.assert_allclose(o.matrix(), _transform(o), rtol=0, atol=1e-14)
    assert np.array_equal(Origin().matrix(), np.eye(4))


def test_an_inertial_turns_into_its_links_axes():
    rng = np.random.default_rng(6)
    A = rng.normal(size=(3, 3))
    I = A @ A.T  # noqa: E741
    o = _origin(rng)
    body = Inertial(2.5, o, tuple(tuple(r) for r in I))
    m, c, I_link = body.in_link_axes()
    R = Rotation.from_euler("xyz", o.rpy).as_matrix()
    assert m == 2.5
    np.testing.assert_allclose(c, o.xyz, rtol=1e-15)
    np.testing.assert_allclose(I_link, R @ I @ R.T, rtol=1e-12)
    np.testing.assert_allclose(np.linalg.eigvalsh(I_link), np.linalg.eigvalsh(I), rtol=1e-12)  # a turn, no more


def test_limit_arrays_fill_what_a_joint_does_not_give():
    chain, _ = random_chain(0)
    lim = chain.limit_arrays()
    np.testing.assert_array_equal(lim["q_min"], [-1.0, -2.0, -3.0, -4.0])
    np.testing.assert_array_equal(lim["q_max"], [1.0, 2.0, 3.0, 4.0])
    np.testing.assert_array_equal(lim["vmax"], [1.5, 2.5, np.inf, 4.5])  # joint 3 gives none: unlimited here
    assert lim["effort"] is None  # no joint gives one
    assert chain.joint_types == "RPRR" and chain.names == ("j1", "j2", "j3", "j4")


def test_the_fixed_runs_fold_into_the_origins_and_the_tool():
    chain, rng = random_chain(2)
    q = rng.uniform(-1.0, 1.0, chain.n)
    T = np.eye(4)
    for origin, j, qi in zip(chain.origins, chain.joints, q):
        M = np.eye(4)
        if j.type == "prismatic":
            M[:3, 3] = np.array(j.axis) * qi
        else:
            M[:3, :3] = Rotation.from_rotvec(np.array(j.axis) * qi).as_matrix()
        T = T @ origin @ M
    np.testing.assert_allclose(T @ chain.tool, chain.pose(q), rtol=0, atol=1e-12)
