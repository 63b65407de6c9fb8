"""armtraj.paper.experiment3: the Sec. VII circle, timed by a cubic, and its margins from reach and singularity."""

import numpy as np
import pytest

import armtraj
from armtraj import paper
from armtraj.paper import experiment3 as ex3


@pytest.fixture(scope="module")
def case():
    arm, traj = ex3.robot(), ex3.plan()
    t = traj.sample(201)
    return arm, traj, t, armtraj.task_to_joint(arm, traj, t)


def test_the_plan_goes_once_round_the_papers_circle_from_rest_to_rest(case):
    _, traj, t, _ = case
    exp = paper.EXPERIMENT_3
    x, v, a = traj.evaluate(t)
    theta = armtraj.cubic([exp.theta0], [exp.thetaf], exp.tf, t0=exp.t0)(t)[:, 0]
    np.testing.assert_allclose(x, paper.circle_point(theta), atol=1e-15)
    # x^2 + (z - 0.2)^2 = 0.1^2 and y = 0.5 (the paper's implicit form)
    np.testing.assert_allclose(x[:, 0] ** 2 + (x[:, 2] - 0.2) ** 2, 0.1**2, rtol=1e-12)
    np.testing.assert_array_equal(x[:, 1], 0.5)
    np.testing.assert_allclose(x[-1], x[0], atol=1e-15)  # closed
    np.testing.assert_allclose(v[[0, -1]], 0.0, atol=1e-15)
    # the speed is r |theta'|: the cubic's 3 (2 pi) / (2 T) at mid-time
    speed = np.linalg.norm(v, axis=1)
    assert speed.max() == pytest.approx(0.1 * 1.5 * 2 * np.pi / exp.tf, rel=1e-9)
    assert (traj.t0, traj.tf) == (exp.t0, exp.tf)


def test_the_margins_are_the_joint_motions_own(case):
    arm, _, _, joint = case
    m = ex3.margins(arm, joint)
    np.testing.assert_array_equal(m.q3_range, (joint.pos[:, 2].min(), joint.pos[:, 2].max()))
    assert m.singularity_measure == arm.singularity_measure(joint.pos).min()
    # the elbow never stretches or folds on this circle: q3 stays off 0 and pi, the measure off 0
    assert 0.0 < abs(m.q3_range[0]) and abs(m.q3_range[1]) < np.pi and m.singularity_measure > 0.05
    assert ex3.robot().lengths == paper.LINK_LENGTHS


def test_margins_need_a_joint_space_motion(case):
    arm, traj, t, _ = case
    with pytest.raises(ValueError, match="joint must be a joint-space armtraj.Motion"):
        ex3.margins(arm, traj.at_rate(10))
