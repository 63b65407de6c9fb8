"""armtraj.paper.own_robot: the "Your own robot" chapter's computations, checked on a UR5 at small sizes."""

import numpy as np
import pytest

from armtraj.models import ur5
from armtraj.paper.own_robot import agreement_table, experiment_one, singularity_sweep, worst_line_rate
from armtraj.poses import rotvec

Q0 = np.array([0.3, -1.2, 1.5, -0.8, -1.4, 0.2])
QF = np.array([1.9, -0.6, 0.9, -1.6, -1.0, 1.2])


@pytest.fixture(scope="module")
def robot():
    return ur5()


@pytest.fixture(scope="module")
def exp1(robot):
    return experiment_one(robot, Q0, QF, tf=4.0, n=61)


def test_both_plans_run_between_the_same_poses_from_rest_to_rest(robot, exp1):
    for m in (exp1.joint, exp1.task):
        np.testing.assert_allclose(robot.pose(m.pos[[0, -1]]), robot.pose(np.stack([Q0, QF])), atol=1e-9)
        np.testing.assert_allclose(m.vel[[0, -1]], 0.0, atol=1e-9)
    np.testing.assert_allclose(exp1.joint.pos[[0, -1]], [Q0, QF], atol=1e-12)


def test_the_pose_path_keeps_the_tool_on_the_line_and_the_joint_plan_leaves_it(robot, exp1):
    a, b = exp1.tool_task[0], exp1.tool_task[-1]
    u = (b - a) / np.linalg.norm(b - a)
    off_line = exp1.tool_task - a - ((exp1.tool_task - a) @ u)[:, None] * u
    assert np.abs(off_line).max() < 1e-9
    np.testing.assert_allclose(exp1.tool_joint, robot.fk(exp1.joint.pos), atol=1e-15)
    # the joint plan's distance from the segment, recomputed: the largest is what the summary reports in mm
    s = np.clip((exp1.tool_joint - a) @ u / np.linalg.norm(b - a), 0.0, 1.0)
    dist = np.linalg.norm(exp1.tool_joint - (a + s[:, None] * (b - a)), axis=1)
    np.testing.assert_allclose(exp1.line_distance, dist, atol=1e-12)
    assert exp1.line_distance.max() > 1e-2  # a joint-space quintic between these poses bows centimetres off
    rows = dict((name, (j, t)) for name, j, t in exp1.summary())
    joint_mm, task_mm = rows["tool's largest distance from the line (mm)"]
    assert joint_mm > 10.0 and task_mm < 1e-6
    # the orientation angle is the joint plan's rotation from the SLERP orientation at the same times
    T_task = robot.pose(exp1.task.pos)
    T_joint = robot.pose(exp1.joint.pos)
    angle = np.linalg.norm(rotvec(T_joint[:, :3, :3] @ np.swapaxes(T_task[:, :3, :3], 1, 2)), axis=1)
    np.testing.assert_allclose(exp1.angle_from_slerp, angle, atol=1e-8)


def test_the_summary_peaks_are_the_motions_own(exp1):
    rows = exp1.summary()
    for i in range(6):
        name, j, t = rows[i]
        assert name == f"peak |qd{i + 1}| (rad/s)"
        assert j == np.abs(exp1.joint.vel[:, i]).max() and t == np.abs(exp1.task.vel[:, i]).max()


def test_the_agreement_with_the_independent_chain_is_at_round_off(robot):
    rows = agreement_table(robot, m=50, seed=3)
    assert [r[0] for r in rows] == ["pose (4x4)", "geometric Jacobian (6xn)"]
    for _, absolute, relative in rows:
        assert 0.0 <= absolute < 1e-12 and relative < 1e-12  # pose and Jacobian entries are of order 0.1-1 m


def test_the_worst_line_rate_is_the_largest_over_tool_directions(robot):
    rng = np.random.default_rng(0)
    q = rng.uniform(-np.pi, np.pi, (5, 6))
    worst = worst_line_rate(robot, q)
    J = robot.geometric_jacobian(q)
    v = rng.normal(size=(2000, 3))
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    twist = np.concatenate([v, np.zeros_like(v)], axis=1)
    for k in range(5):
        rates = np.linalg.norm(np.linalg.solve(J[k], twist.T), axis=0)
        assert rates.max() <= worst[k] * (1 + 1e-12)
        assert rates.max() >= 0.9 * worst[k]  # 2000 directions come close to the worst one


def test_the_sweep_rates_grow_as_the_lines_pass_nearer_the_wrist_singularity(robot):
    q_mid = [0.8, -1.2, 1.4, -1.0, 0.0, 0.3]
    sweep = singularity_sweep(robot, q_mid, joint=4, offsets=[0.2, 0.1, 0.05], direction=[0.0, 1.0, 0.0],
                              length=0.1, tf=1.0, n=61)
    assert sweep["rates"].shape == (3, 61, 6)
    np.testing.assert_array_equal(sweep["peak_rate"], np.abs(sweep["rates"]).max(axis=(1, 2)))
    assert np.all(np.diff(sweep["measure"]) < 0) and np.all(np.diff(sweep["peak_rate"]) > 0)
