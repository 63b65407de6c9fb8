"""armtraj.frames: the frame origins of the stick models (paper Figs. 14, 15)."""

import numpy as np
import pytest

import armtraj
from armtraj.frames import joint_origins
from armtraj.paper import experiment1 as ex1

ROBOTS = ex1.robots()


@pytest.mark.parametrize("kind", ["articulated", "cartesian"])
def test_last_joint_origin_is_the_end_effector(kind):
    robot = ROBOTS[kind]
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 3))
    o = joint_origins(robot, q)
    assert o.shape == (50, 4, 3)
    assert np.allclose(o[:, -1], robot.fk(q), atol=1e-14)
    assert np.all(o[:, 0] == 0.0)
    assert joint_origins(robot, q[0]).shape == (4, 3)


def test_articulated_links_have_the_link_lengths():
    robot = armtraj.articulated(0.3, 0.25, 0.2)
    q = np.random.default_rng(0).uniform(-np.pi, np.pi, (50, 3))
    o = joint_origins(robot, q)
    links = np.linalg.norm(np.diff(o, axis=1), axis=-1)
    assert np.allclose(links, [0.3, 0.25, 0.2], atol=1e-14)


def test_joint_origins_rejects_bad_input():
    with pytest.raises(ValueError, match="Manipulator"):
        joint_origins("arm", [0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="shape"):
        joint_origins(ROBOTS["articulated"], [0.0, 0.0])


def test_a_tool_transform_adds_the_tool_point_as_the_last_origin():
    rng = np.random.default_rng(1)
    tool = np.eye(4)
    tool[:3, 3] = rng.uniform(-0.1, 0.1, 3)
    plain, tooled = armtraj.models.ur5(), armtraj.models.ur5(tool=tool)
    q = rng.uniform(-np.pi, np.pi, (20, 6))
    o, o_tool = joint_origins(plain, q), joint_origins(tooled, q)
    assert o_tool.shape[-2] == o.shape[-2] + 1
    np.testing.assert_allclose(o_tool[:, :-1], o, atol=1e-12)  # the joints do not move with the tool
    np.testing.assert_allclose(o_tool[:, -1], tooled.fk(q), atol=1e-12)
    np.testing.assert_allclose(o[:, -1], plain.fk(q), atol=1e-12)
