"""armtraj.reference: the independent numpy DH chain equals Modern Robotics' matrix exponentials of each row's four
motions, the SymPy-derived kinematics of the same robot and (where installed) the Robotics Toolbox's DHRobot built
from the same table; its Jacobian is the chain's derivative; it refuses what it cannot chain."""

import numpy as np
import pytest

import armtraj
from armtraj import models
from armtraj.reference import chained_frames, chained_jacobian, chained_pose

ARMS = {"puma560": models.puma560, "ur5": models.ur5, "cobra600": models.cobra600, "cartesian": models.cartesian,
        "articulated": models.articulated}


def _random_q(robot, rng, m):
    lo = np.where(np.array([j == "R" for j in robot.joint_types]), -np.pi, -0.2)
    return rng.uniform(lo, -lo, size=(m, robot.n))


def _tool(rng):
    from scipy.spatial.transform import Rotation

    T = np.eye(4)
    T[:3, :3] = Rotation.random(random_state=int(rng.integers(1 << 31))).as_matrix()
    T[:3, 3] = rng.uniform(-0.1, 0.1, 3)
    return T


def _toolbox_robot(robot):
    rtb = pytest.importorskip("roboticstoolbox")
    from spatialmath import SE3

    links = []
    for r in robot.rows:
        if type(r).__name__ == "Revolute":
            links.append(rtb.RevoluteDH(d=r.d, a=r.a, alpha=r.alpha, offset=r.offset))
        else:
            links.append(rtb.PrismaticDH(theta=r.theta, a=r.a, alpha=r.alpha, offset=r.offset))
    return rtb.DHRobot(links, base=SE3(robot.base, check=False), tool=SE3(robot.tool, check=False))


def _exponential_chain(robot, q):
    """Modern Robotics' matrix exponentials of the four elementary motions of every row, chained by hand."""
    import modern_robotics as mr

    def screw(w, v, x):
        return mr.MatrixExp6(mr.VecTose3(np.r_[w, v]) * x)

    z, xaxis, o = [0, 0, 1], [1, 0, 0], [0, 0, 0]
    T = robot.base.copy()
    for i, r in enumerate(robot.rows):
        theta, d = (q[i] + r.offset, r.d) if type(r).__name__ == "Revolute" else (r.theta, q[i] + r.offset)
        T = T @ screw(z, o, theta) @ screw(o, z, d) @ screw(o, xaxis, r.a) @ screw(xaxis, o, r.alpha)
    return T @ robot.tool


@pytest.mark.parametrize("name", sorted(ARMS))
def test_the_chain_equals_the_exponentials_and_the_symbolic_kinematics(name):
    rng = np.random.default_rng(sorted(ARMS).index(name))
    robot = ARMS[name](base=_tool(rng), tool=_tool(rng))
    q = _random_q(robot, rng, 12)
    T = chained_pose(robot, q)
    scale = robot.scale
    for k in range(len(q)):
        np.testing.assert_allclose(T[k], _exponential_chain(robot, q[k]), atol=1e-12 * scale)
    np.testing.assert_allclose(T, robot.pose(q), atol=1e-12 * scale)
    np.testing.assert_allclose(chained_jacobian(robot, q), robot.geometric_jacobian(q), atol=1e-12 * scale)


@pytest.mark.parametrize("name", ["puma560", "cobra600"])
def test_the_chain_equals_the_toolbox_dhrobot(name):
    # the Robotics Toolbox is not in requirements.txt: this runs where it is installed (the benchmark's peers)
    rng = np.random.default_rng(10 + sorted(ARMS).index(name))
    robot = ARMS[name](tool=_tool(rng))
    ref = _toolbox_robot(robot)
    q = _random_q(robot, rng, 6)
    T, J = chained_pose(robot, q), chained_jacobian(robot, q)
    for k in range(len(q)):
        np.testing.assert_allclose(T[k], ref.fkine(q[k]).A, atol=1e-12 * robot.scale)
        np.testing.assert_allclose(J[k], ref.jacob0(q[k]), atol=1e-12 * robot.scale)


def test_the_frames_start_at_the_base_and_end_at_the_tool():
    rng = np.random.default_rng(5)
    base, tool = _tool(rng), _tool(rng)
    robot = models.puma560(base=base, tool=tool)
    q = _random_q(robot, rng, 4)
    F = chained_frames(robot, q)
    assert F.shape == (4, robot.n + 2, 4, 4)
    np.testing.assert_array_equal(F[:, 0], np.broadcast_to(base, (4, 4, 4)))
    np.testing.assert_allclose(F[:, -1], F[:, -2] @ tool, atol=1e-15)
    # the origins of frames 0..n are the robot's joint origins (its tool point last)
    np.testing.assert_allclose(F[:, :, :3, 3], armtraj.frames.joint_origins(robot, q), atol=1e-12)
    assert chained_pose(robot, q[0]).shape == (4, 4)


def test_the_jacobian_is_the_derivative_of_the_chain():
    # linear rows: dp/dq by central differences; angular rows: the skew part of dR/dq R^T
    rng = np.random.default_rng(2)
    robot = models.ur5()
    q = _random_q(robot, rng, 1)[0]
    J = chained_jacobian(robot, q)
    h = 1e-6
    for i in range(robot.n):
        dq = np.zeros(robot.n)
        dq[i] = h
        Tp, Tm = chained_pose(robot, q + dq), chained_pose(robot, q - dq)
        np.testing.assert_allclose(J[:3, i], (Tp[:3, 3] - Tm[:3, 3]) / (2 * h), atol=1e-8)
        W = (Tp[:3, :3] - Tm[:3, :3]) / (2 * h) @ chained_pose(robot, q)[:3, :3].T
        np.testing.assert_allclose(J[3:, i], [W[2, 1], W[0, 2], W[1, 0]], atol=1e-8)


def test_refusals_say_what_is_wrong():
    with pytest.raises(ValueError, match="robot must be an armtraj Robot, got str"):
        chained_pose("ur5", np.zeros(6))
    with pytest.raises(ValueError, match="standard DH rows only.*modified DH"):
        chained_pose(models.panda(), np.zeros(7))
    with pytest.raises(ValueError, match="q"):
        chained_pose(models.ur5(), np.zeros(5))
