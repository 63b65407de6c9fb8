"""armtraj.paper.experiment2: the Sec. VI cases built once for the book; which plans pass their path points."""

import numpy as np
import pytest

from armtraj import paper
from armtraj.metrics import SIGN_RTOL, oscillation
from armtraj.paper import experiment2 as ex2
from armtraj.via import polynomial_through, spline_through

ROBOTS = ex2.robots()
CASES = [(k, s, m) for k in sorted(ROBOTS) for s in ex2.SPACES for m in ex2.METHODS]


@pytest.mark.parametrize("kind", sorted(ROBOTS))
def test_the_joint_path_points_are_the_ik_of_the_papers_points(kind):
    robot = ROBOTS[kind]
    times, x = ex2.path_points(robot, "task")
    _, q = ex2.path_points(robot, "joint")
    np.testing.assert_array_equal(times, paper.EXPERIMENT_2.times)
    np.testing.assert_array_equal(x, paper.EXPERIMENT_2.points)
    np.testing.assert_allclose(robot.fk(q), x, atol=1e-12)


@pytest.mark.parametrize("kind, space, method", CASES)
def test_every_plan_runs_from_the_first_point_to_the_last_at_rest(kind, space, method):
    robot = ROBOTS[kind]
    traj = ex2.plan(robot, space, method)
    times, pts = ex2.path_points(robot, space)
    p, v, _ = traj.evaluate(times[[0, -1]])
    scale = np.abs(pts).max()
    np.testing.assert_allclose(p, pts[[0, -1]], atol=1e-12 * scale)
    np.testing.assert_allclose(v, 0.0, atol=1e-12 * scale / times[-1])
    assert (traj.t0, traj.tf) == (times[0], times[-1])


@pytest.mark.parametrize("kind, space, method", CASES)
def test_the_misses_are_the_plans_distances_and_only_lspb_through_vias_misses(kind, space, method):
    robot = ROBOTS[kind]
    misses = ex2.waypoint_misses(robot, space, method)
    traj = ex2.plan(robot, space, method)
    times, pts = ex2.path_points(robot, space)
    assert [m.index for m in misses] == list(range(len(times)))
    # the misses evaluate the plan at every time at once, here at one: BLAS may sum the two call shapes in other
    # orders (OpenBLAS's Nehalem kernels do), so they agree to the rounding of the sum of each piece's terms
    # (2 width eps times the largest sum of |c_p| tau^p), not to the bit
    eps = np.finfo(float).eps
    terms = max(float((np.abs(seg.local) * (seg.t_end - seg.t_start) ** np.arange(seg.local.shape[1])[::-1]).sum(
        axis=1).max()) for seg in traj.segments)
    size_x = np.abs(paper.EXPERIMENT_2.points).max()
    for m in misses:
        at = traj(m.time)
        np.testing.assert_allclose(m.planned, at - pts[m.index], rtol=0,
                                   atol=2 * traj.segments[0].local.shape[1] * eps * terms)
        assert m.planned_norm == pytest.approx(np.linalg.norm(m.planned), rel=1e-12, abs=1e-300)
        x = at if space == "task" else robot.fk(at)
        assert m.end_effector == pytest.approx(np.linalg.norm(x - paper.EXPERIMENT_2.points[m.index]),
                                               rel=1e-9, abs=16 * eps * size_x)
        if space == "task":
            assert m.end_effector == pytest.approx(m.planned_norm, rel=1e-12, abs=16 * eps * size_x)
    inner = max(m.planned_norm for m in misses[1:-1]) / np.abs(pts).max()
    if method == "lspb":
        assert inner > 1e-3  # Craig's LSPB blends round the via points: it passes beside them
    else:
        assert inner < 1e-12  # the polynomial, the spline and LSPB with pseudo via points pass through them


def test_joint_space_plans_leave_the_task_chords_and_task_space_lines_do_not():
    arm = ROBOTS["articulated"]
    dev_joint = ex2.task_chord_deviation(arm, "joint", "spline")
    dev_task = ex2.task_chord_deviation(arm, "task", "lspb_fake", linear_only=True)
    assert dev_joint.shape == dev_task.shape == (3,)
    assert dev_joint.min() > 1e-3 and np.all(dev_task >= 0.0)
    # the cartesian arm's joints are its task axes: a joint-space plan is a task-space plan
    cart = ROBOTS["cartesian"]
    np.testing.assert_allclose(ex2.task_chord_deviation(cart, "joint", "spline"),
                               ex2.task_chord_deviation(cart, "task", "spline"), atol=1e-12)


def test_the_growth_study_rows_are_oscillation_of_each_method():
    rows = ex2.growth_study(ns=[2, 4], rule="zigzag")
    assert [(r.n_waypoints, r.method) for r in rows] == [(2, "polynomial"), (2, "spline"),
                                                         (4, "polynomial"), (4, "spline")]
    times, pts = ex2.zigzag_waypoints(4)
    for row, build in zip(rows[2:], (polynomial_through, spline_through)):
        o = oscillation(build(times, pts), times, pts)
        assert row.overshoot == o["overshoot"].max()
        assert row.peak_velocity == o["peak_velocity"].max()
        assert row.excess_sign_changes == (o["sign_changes"] - o["reversals"]).sum()
    random_rows = ex2.growth_study(ns=[3], rule="random", draws=3, seed=1)
    assert len(random_rows) == 2 and all(r.peak_acceleration > 0 for r in random_rows)
    with pytest.raises(ValueError, match="rule must be 'zigzag' or 'random'"):
        ex2.growth_study(rule="spiral")



def test_the_random_growth_study_counts_no_rounding_at_the_rest_ends():
    # both rest ends' |v| must sit far (100x) below the skip, so that no CPU's rounding of the solve crosses it (draw 9
    # at n = 8 ends at 1e-10 of its peak here and 1.3e-9 with OPENBLAS_CORETYPE=Nehalem: the skip was 1e-9, and the
    # stored median 'excess' printed 5.5 here and 6.0 there)
    rng = np.random.default_rng(8)  # growth_study's draws at n = 8 (seed 0 + n)
    for times, pts in (ex2.random_waypoints(8, rng) for _ in range(20)):
        traj = polynomial_through(times, pts)
        v = traj.evaluate(np.linspace(times[0], times[-1], 4001))[1]
        ends = np.abs(v[[0, -1]]) / np.abs(v).max(axis=0)
        assert np.all(ends <= SIGN_RTOL / 100), ends


def test_random_waypoints_are_seeded_inside_the_papers_box_between_its_ends():
    t1, p1 = ex2.random_waypoints(5, np.random.default_rng(7))
    t2, p2 = ex2.random_waypoints(5, np.random.default_rng(7))
    np.testing.assert_array_equal(p1, p2)
    np.testing.assert_array_equal(t1, 10.0 * np.arange(7))
    box = np.asarray(paper.EXPERIMENT_2.points)
    np.testing.assert_array_equal(p1[[0, -1]], box[[0, -1]])
    assert np.all(p1 >= box.min(axis=0)) and np.all(p1 <= box.max(axis=0))


def test_zigzag_waypoints_extend_experiment_two():
    times, pts = ex2.zigzag_waypoints(2)
    np.testing.assert_array_equal(times, paper.EXPERIMENT_2.times)
    np.testing.assert_array_equal(pts, paper.EXPERIMENT_2.points)
    times, pts = ex2.zigzag_waypoints(5, spacing=2.0)
    np.testing.assert_array_equal(times, 2.0 * np.arange(7))
    np.testing.assert_array_equal(pts[1:-1:2], np.tile(pts[1], (3, 1)))
    np.testing.assert_array_equal(pts[2:-1:2], np.tile(pts[2], (2, 1)))
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="n_waypoints must be an integer >= 0"):
            ex2.zigzag_waypoints(bad)


@pytest.mark.parametrize("args, match", [(("scara", "joint", "lspb"), "robot must be a Manipulator"),
                                         (("arm", "cartesian", "lspb"), "space must be one of"),
                                         (("arm", "joint", "cubic"), "method must be one of")])
def test_plan_refuses_what_the_experiment_does_not_have(args, match):
    robot = ROBOTS["articulated"] if args[0] == "arm" else args[0]
    with pytest.raises(ValueError, match=match):
        ex2.plan(robot, *args[1:])
