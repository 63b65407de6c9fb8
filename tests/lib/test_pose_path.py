"""The 6-DoF task-to-joint mapping along pose paths (IK along the path, qd = J^-1 V, qdd = J^-1 (A - Jd qd));
the pose paths themselves are tested in test_poses.py."""

import numpy as np
import pytest

import armtraj
from armtraj.mapping import task_to_joint
from armtraj.models import puma560, ur5
from armtraj.poses import pose_path

SEEDS = range(6)


def straight_path(robot, q0, qf, tf=3.0):
    return pose_path(robot.pose(q0), robot.pose(qf), armtraj.quintic([0.0], [1.0], tf))


@pytest.mark.parametrize("seed", range(3))
def test_task_to_joint_6dof_follows_the_pose_path(seed):
    robot = ur5()
    rng = np.random.default_rng(seed)
    q0 = np.array([0.3, -1.2, 1.5, -0.8, -1.4, 0.2]) + rng.uniform(-0.2, 0.2, 6)
    qf = q0 + rng.uniform(-0.5, 0.5, 6)
    path = straight_path(robot, q0, qf)
    t = np.linspace(0, 3.0, 301)
    m = task_to_joint(robot, path, t, q0=q0)
    T, V, A = path.evaluate(t)
    np.testing.assert_allclose(robot.pose(m.pos), T, atol=1e-8 * robot.scale)
    np.testing.assert_allclose(m.pos[0], q0, atol=1e-8)
    J = robot.geometric_jacobian(m.pos)
    np.testing.assert_allclose(np.einsum("nij,nj->ni", J, m.vel), V, atol=1e-10 * np.abs(V).max())
    dt = t[1] - t[0]
    # the analytic rates against central differences of the positions (second order in dt)
    fd_v = (m.pos[2:] - m.pos[:-2]) / (2 * dt)
    np.testing.assert_allclose(m.vel[1:-1], fd_v, atol=1e-3 * np.abs(m.vel).max())
    fd_a = (m.vel[2:] - m.vel[:-2]) / (2 * dt)
    np.testing.assert_allclose(m.acc[1:-1], fd_a, atol=1e-3 * np.abs(m.acc).max())


def test_task_to_joint_6dof_stops_at_a_singularity():
    robot = puma560()
    q0 = np.array([0.2, 0.6, -0.4, 0.3, 0.0, 0.5])  # q5 = 0: the wrist singularity
    path = straight_path(robot, q0, q0 + 0.3)
    with pytest.raises(ValueError, match="singular"):
        task_to_joint(robot, path, np.linspace(0, 3.0, 11), q0=q0)


def test_task_to_joint_6dof_bad_input():
    robot = ur5()
    path = straight_path(robot, np.zeros(6) + 0.4, np.zeros(6) + 0.6)
    with pytest.raises(ValueError, match="6-joint arm"):
        task_to_joint(armtraj.articulated(), path, [0.0, 1.0])
    with pytest.raises(ValueError, match="increasing"):
        task_to_joint(robot, path, [1.0, 0.5])
    with pytest.raises(ValueError, match="t must lie in"):
        task_to_joint(robot, path, [0.0, 5.0])
    far = pose_path(robot.pose(np.zeros(6) + 0.4), np.eye(4) + np.diag([0, 0, 0, 0]) @ np.eye(4) * 0
                    + np.block([[np.zeros((3, 3)), np.array([[5.0], [0.0], [0.0]])], [np.zeros((1, 4))]]),
                    armtraj.cubic([0.0], [1.0], 1.0))
    with pytest.raises(ValueError, match="lost the path|no IK solution"):
        task_to_joint(robot, far, np.linspace(0, 1, 21), q0=np.zeros(6) + 0.4)


@pytest.mark.parametrize("seed", range(12))
def test_batched_continuation_equals_sample_by_sample(seed, monkeypatch):
    """The batched fill-in (coarse samples, then bisection) keeps the branch the sequential one keeps."""
    from armtraj import mapping

    robot = puma560() if seed % 2 else ur5()
    rng = np.random.default_rng(seed)
    q0 = rng.uniform(-1.0, 1.0, 6) + np.array([0.0, 0.5, -0.5, 0.0, 1.0, 0.0])
    qf = q0 + rng.uniform(-1.0, 1.0, 6)
    path = straight_path(robot, q0, qf)
    t = np.linspace(0, 3.0, 201)  # > 2 * mapping._COARSE: filled in by batched bisection
    try:
        batched = task_to_joint(robot, path, t, q0=q0)
    except ValueError as exc:  # the path may leave the reach: then both must say where
        monkeypatch.setattr(mapping, "_COARSE", 10**6)
        with pytest.raises(ValueError, match=str(exc).split(" (")[0]):
            task_to_joint(robot, path, t, q0=q0)
        return
    monkeypatch.setattr(mapping, "_COARSE", 10**6)  # every sample from the previous one
    one_by_one = task_to_joint(robot, path, t, q0=q0)
    T = path.evaluate(t)[0]
    np.testing.assert_allclose(robot.pose(batched.pos), T, atol=1e-8 * robot.scale)
    if robot.singularity_measure(one_by_one.pos).min() > 1e-2:
        # away from singularities the branch is unique: the same joint motion (within the IK
        # tolerance, amplified by the Jacobian's condition)
        np.testing.assert_allclose(batched.pos, one_by_one.pos, atol=1e-6)
        np.testing.assert_allclose(batched.vel, one_by_one.vel, atol=1e-5 * np.abs(one_by_one.vel).max())
    else:  # across a (near) singularity both are continuations; neither jumps more than the other
        assert np.abs(np.diff(batched.pos, axis=0)).max() <= np.abs(np.diff(one_by_one.pos, axis=0)).max() + 1e-6


def test_batched_continuation_solves_a_smooth_path_in_batches(monkeypatch):
    """A smooth path is filled in by levels of batched solves, not sample by sample."""
    from armtraj import mapping

    robot = ur5()
    q0 = np.array([0.3, -1.2, 1.5, -0.8, -1.4, 0.2])
    path = straight_path(robot, q0, q0 + 0.4)
    t = np.linspace(0, 3.0, 200)
    calls = []
    real = mapping._ik_along.__globals__["_wrap_step"]

    def spy(robot_, d):
        calls.append(d.shape)
        return real(robot_, d)

    monkeypatch.setattr(mapping, "_wrap_step", spy)
    m = task_to_joint(robot, path, t, q0=q0)
    batched_calls = len(calls)
    np.testing.assert_allclose(robot.pose(m.pos), path.evaluate(t)[0], atol=1e-8 * robot.scale)
    assert batched_calls < 60  # 16 coarse steps and ~log2(200/16) levels, not 200 samples


