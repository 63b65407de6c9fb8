"""The conclusions table: every row is complete, and the evidence behind it is consistent with the generators."""

import numpy as np

import armtraj
from armtraj.paper import conclusions as C
from armtraj.paper import experiment2 as ex2
from armtraj import metrics
from armtraj.paper import EXPERIMENT_1


def test_every_conclusion_has_a_place_a_measurement_and_a_verdict():
    rows = C.evidence()
    assert len(rows) == 12
    for r in rows:
        assert r.claim and r.where and r.measured
        assert r.verdict in (C.HOLDS, C.PARTLY, C.FAILS, C.UNTESTED)


def test_singularity_evidence_joint_lspb_respects_its_limit_and_task_plans_need_more():
    sing = C.singularity_evidence()
    vmax = EXPERIMENT_1.joint_vmax("articulated")
    assert sing["lspb"]["joint"] <= vmax * (1 + 1e-9)  # planned in joint space: the limit holds by construction
    for method in ("cubic", "lspb"):
        assert sing[method]["task"] > sing[method]["joint"]


def test_waypoint_evidence_is_the_largest_end_effector_miss():
    arm = ex2.robots()["articulated"]
    traj = ex2.plan(arm, "task", "lspb")
    times, pts = ex2.path_points(arm, "task")
    own = np.linalg.norm(metrics.waypoint_miss(traj, times, pts), axis=1).max()
    assert C.waypoint_evidence()["lspb"] >= own > 1e-3


def test_linear_share_of_a_rest_to_rest_lspb():
    # paper LSPB, t_b = 2 s of 10 s at each end: 6 s of 10 at constant velocity
    traj = armtraj.lspb([0.2, 0.01, 0.7], [-0.2, 0.01, 0.5], tf=10, vmax=0.05)
    assert np.isclose(C._linear_share(traj), 0.6)
