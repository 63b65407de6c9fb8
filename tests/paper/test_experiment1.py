"""Experiment I (paper Sec. V) reproduced coefficient by coefficient, and the helpers of its chapter.

The printed values come from armtraj.paper (transcribed from the paper's
text); everything else is computed here or derived by hand in the comments.
"""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import armtraj
from armtraj.paper import experiment1 as ex1
from armtraj.metrics import abs_peaks, chord_deviation, max_step, path_length
from armtraj.paper import EXPERIMENT_1, PRINTED_EXPERIMENT_1
from armtraj.paper.report import (
    compare_printed,
    format_comparison,
    format_poly,
    format_trajectory,
    parse_poly,
    printed_trajectory,
    round_half_up,
)

ROBOTS = ex1.robots()
CASES = {(p.robot, p.space, p.method): p for p in PRINTED_EXPERIMENT_1}
# The one documented disagreement: Fig. 8, cartesian joint-space cubic, q1's t^3 term (segment 0).
TYPO = (("cartesian", "joint", "cubic"), 0, "q1", 3)


def _computed(case):
    robot_kind, space, method = case
    return ex1.plan(ROBOTS[robot_kind], space, method)


def _rows(case):
    return compare_printed(_computed(case), CASES[case], ex1.AXIS_NAMES[case[1]])


# --- the paper's numbers -------------------------------------------------------


def test_the_paper_prints_eight_equation_blocks_twelve_polynomial_sets():
    # 4 cubic sets + 4 LSPB cases x (first blend, last blend) = 12 printed sets
    assert len(CASES) == 8
    n_sets = sum(sum(seg is not None for seg in p.segments) for p in PRINTED_EXPERIMENT_1)
    assert n_sets == 12


@pytest.mark.parametrize("case", sorted(CASES), ids=lambda c: "-".join(c))
def test_every_printed_coefficient_is_reproduced_except_the_documented_typo(case):
    rows = _rows(case)
    assert rows, "nothing was compared"
    bad = {(case, r.segment, r.axis, r.power) for r in rows if not r.agrees}
    expected = {TYPO} if case == TYPO[0] else set()
    assert bad == expected, format_comparison(rows)
    # agreement in the rounding-aware sense: within half a unit of the 4th decimal
    for r in rows:
        if r.agrees:
            assert abs(r.computed - r.printed) <= 0.5e-4 * (1 + 1e-9)


def test_the_documented_disagreement_is_a_sign_typo_in_the_paper():
    rows = [r for r in _rows(TYPO[0]) if (r.segment, r.axis, r.power) == TYPO[1:]]
    assert len(rows) == 1
    r = rows[0]
    assert not r.agrees
    assert r.rounded == -r.printed  # same magnitude, opposite sign
    # q1 = z - l1 goes from 0.7 - 0.3 = 0.4 to 0.5 - 0.3 = 0.2 (paper Sec. II-A IK); a rest-to-rest
    # cubic has t^3 coefficient 2 (q_s - q_f) / t_f^3 (Spong Sec. 5.5.1), positive when q decreases
    q1s = EXPERIMENT_1.x_start[2] - 0.3
    q1f = EXPERIMENT_1.x_end[2] - 0.3
    assert r.computed == pytest.approx(2 * (q1s - q1f) / EXPERIMENT_1.tf**3, rel=1e-12)
    assert r.computed > 0
    # and the printed polynomial misses its end point: it gives 0.4 - 0.6 - 0.4 = -0.6 m, not 0.2 m
    printed = printed_trajectory(CASES[TYPO[0]], EXPERIMENT_1.t0, EXPERIMENT_1.tf)
    assert printed(EXPERIMENT_1.tf)[0] == pytest.approx(-0.6, abs=1e-12)


@pytest.mark.parametrize("case", sorted(c for c in CASES if CASES[c].blend_time is not None), ids="-".join)
def test_blend_time_equals_the_printed_one(case):
    traj = _computed(case)
    assert round_half_up(traj.info["blend_time"], 4) == CASES[case].blend_time


@pytest.mark.parametrize("case", sorted(CASES), ids=lambda c: "-".join(c))
def test_printed_polynomials_meet_the_end_points_within_their_rounding(case):
    # A coefficient rounded to 4 dp is off by <= 0.5e-4, so a printed polynomial of degree n is off by
    # <= 0.5e-4 * sum_k |t|^k. Only the typo breaks this bound.
    p = CASES[case]
    printed = printed_trajectory(p, EXPERIMENT_1.t0, EXPERIMENT_1.tf)
    traj = _computed(case)
    t_end = np.array([EXPERIMENT_1.t0, EXPERIMENT_1.tf])
    degree = max(len(s[0]) for s in p.segments if s is not None) - 1
    bound = 0.5e-4 * sum(EXPERIMENT_1.tf**k for k in range(degree + 1)) + 1e-12
    err = np.abs(printed(t_end) - traj(t_end))
    if case == TYPO[0]:
        assert err[1, 0] > 10 * bound
        err[1, 0] = 0.0
    assert np.all(err <= bound)


def test_cartesian_joint_and_task_plans_coincide():
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(EXPERIMENT_1.t0, EXPERIMENT_1.tf, 200))
    robot = ROBOTS["cartesian"]
    for method in ex1.METHODS:
        task = ex1.plan(robot, "task", method)
        joint = ex1.plan(robot, "joint", method)
        mapped = armtraj.joint_to_task(robot, joint, t)
        x, xd, xdd = task.evaluate(t)
        assert np.max(np.abs(mapped.pos - x)) < 1e-12
        assert np.max(np.abs(mapped.vel - xd)) < 1e-12
        assert np.max(np.abs(mapped.acc - xdd)) < 1e-12


def test_articulated_task_plan_q1_rate_at_the_closest_approach_to_the_z_axis():
    # q1 = atan2(y, x) (paper IK), so q1' = (x y' - y x') / (x^2 + y^2). The straight task path
    # crosses x = 0 at t = 5 (by symmetry of the rest-to-rest cubic) with y = 0.01 m.
    robot = ROBOTS["articulated"]
    plan = ex1.plan(robot, "task", "cubic")
    (x, y, _), (xd, yd, _), _ = (v[0] for v in plan.evaluate([5.0]))
    assert abs(x) < 1e-12
    m = armtraj.task_to_joint(robot, plan, [5.0])
    assert m.vel[0, 0] == pytest.approx((x * yd - y * xd) / (x**2 + y**2), rel=1e-9)


# --- report: format_poly and friends ---------------------------------------------


@pytest.mark.parametrize(
    "coeffs, digits, text",
    [
        ([1.0, -2.0, 0.0, 3.0], 4, "+1.0000t^3 - 2.0000t^2 + 3.0000"),
        ([0.0, 0.0, 0.0], 4, "+0.0000"),
        ([-0.5], 2, "-0.50"),
        ([0.00625, 0.0, -0.00625], 4, "+0.0063t^2 - 0.0063"),  # ties away from zero
        ([0.00004, 1.0, 0.0], 4, "+1.0000t"),  # rounds to zero: left out, as the paper does
        ([2.5, 0.0], 0, "+3t"),
    ],
)
def test_format_poly_known_cases(coeffs, digits, text):
    assert format_poly(coeffs, digits=digits) == text


def test_format_poly_variable_name():
    assert format_poly([1.0, 0.0, 0.0], var="tau") == "+1.0000tau^2"


@settings(max_examples=200, deadline=None)
@given(st.lists(st.integers(-99999, 99999), min_size=1, max_size=7))
def test_parse_poly_inverts_format_poly(ints):
    c = np.array(ints, dtype=float) / 1e4  # exactly representable at 4 dp
    back = parse_poly(format_poly(c))
    want = np.trim_zeros(c, "f")
    if want.size == 0:
        want = np.zeros(1)
    assert back.shape == want.shape
    assert np.allclose(back, want, rtol=0, atol=1e-12)


@settings(max_examples=300, deadline=None)
@given(st.floats(-1e3, 1e3, allow_nan=False), st.integers(0, 6))
def test_round_half_up_is_within_half_a_unit(x, digits):
    assert abs(round_half_up(x, digits) - x) <= 0.5 * 10.0**-digits * (1 + 1e-9) + 1e-9 * abs(x)


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: format_poly([]), "at least one"),
        (lambda: format_poly([np.nan, 1.0]), "finite"),
        (lambda: format_poly([1.0], digits=-1), "digits"),
        (lambda: format_poly([1.0], var="t^"), "identifier"),
        (lambda: parse_poly("1.0 t^2 + 2.0x"), "unknown variable"),
        (lambda: parse_poly("1.0 2.0"), "cannot read"),
        (lambda: parse_poly(""), "non-empty"),
        (lambda: round_half_up(np.inf), "finite"),
    ],
)
def test_report_rejects_bad_input(call, match):
    with pytest.raises(ValueError, match=match):
        call()


def test_compare_printed_rejects_a_different_case():
    lspb_case = CASES[("articulated", "joint", "lspb")]
    cubic_traj = _computed(("articulated", "joint", "cubic"))
    with pytest.raises(ValueError, match="not the same case"):
        compare_printed(cubic_traj, lspb_case, ("q1", "q2", "q3"))
    with pytest.raises(ValueError, match="names must be 3 strings"):
        compare_printed(cubic_traj, CASES[("articulated", "joint", "cubic")], ("q1",))


def test_format_trajectory_lines_parse_back_to_the_segments():
    traj = _computed(("articulated", "joint", "lspb"))
    lines = format_trajectory(traj, ("q1", "q2", "q3")).splitlines()
    assert lines[0].startswith("t_b = 3.9166")
    eqs = [ln.split(" = ", 1)[1] for ln in lines if ln.startswith("  ")]
    coeffs = [c for seg in traj.segments for c in seg.coeffs]
    assert len(eqs) == len(coeffs) == 9
    for text, c in zip(eqs, coeffs):
        back = parse_poly(text)
        assert np.allclose(np.pad(back, (len(c) - len(back), 0)), c, atol=0.5e-4 + 1e-12)


# --- metrics ---------------------------------------------------------------------


def test_straight_line_metrics():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=3), rng.normal(size=3)
    s = np.sort(rng.uniform(0, 1, 40))
    pts = a + np.concatenate([[0.0], s, [1.0]])[:, None] * (b - a)
    assert path_length(pts) == pytest.approx(np.linalg.norm(b - a), rel=1e-12)
    assert chord_deviation(pts) < 1e-12


def test_metrics_on_a_half_circle():
    th = np.linspace(0, np.pi, 20001)
    pts = np.stack([np.cos(th), np.sin(th)], axis=1)
    assert path_length(pts) == pytest.approx(np.pi, rel=1e-8)
    assert chord_deviation(pts) == pytest.approx(1.0, rel=1e-12)
    assert max_step(pts) == pytest.approx(2 * np.sin(np.pi / 20000 / 2), rel=1e-6)  # chord of one step
    peaks = abs_peaks(th, pts)
    assert peaks[1].t == pytest.approx(np.pi / 2) and peaks[1].value == pytest.approx(1.0)


def test_metrics_reject_bad_input():
    with pytest.raises(ValueError, match="N >= 2"):
        path_length([[0.0, 1.0]])
    with pytest.raises(ValueError, match="to match"):
        abs_peaks([0.0, 1.0, 2.0], [[0.0], [1.0]])


# --- plan builder ----------------------------------------------------------------


def test_plan_rejects_bad_input():
    with pytest.raises(ValueError, match="space"):
        ex1.plan(ROBOTS["articulated"], "cartesian", "cubic")
    with pytest.raises(ValueError, match="method"):
        ex1.plan(ROBOTS["articulated"], "task", "quintic")
    with pytest.raises(ValueError, match="no printed equations"):
        ex1.printed_for("scara", "task", "cubic")
