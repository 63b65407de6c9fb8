"""armtraj.paper.data: the paper's data as transcribed: internally consistent, matching its own figure captions,
and the printed kinematics a true Jacobian of the printed FK."""

import dataclasses

import numpy as np
import pytest
import sympy as sp

from armtraj.paper import data


def test_the_printed_jacobians_are_the_derivatives_of_the_printed_fk():
    # a transcription slip in either matrix would show: J_v = d fk / dq, exactly (paper Sec. II)
    q = sp.symbols("q1:4", real=True)
    for kind in ("articulated", "cartesian"):
        fk, jv = data.printed_kinematics(kind)
        assert fk.shape == (3, 1) and jv.shape == (3, 3)
        assert sp.simplify(fk.jacobian(q) - jv) == sp.zeros(3, 3)
    with pytest.raises(ValueError, match="kind must be 'articulated' or 'cartesian'"):
        data.printed_kinematics("scara")


def test_the_printed_articulated_fk_at_the_paper_lengths_reaches_out_level_and_up_stretched():
    # the printed FK at the Sec. V lengths puts the arm at l1 + l2 + l3 stretched up, l2 + l3 out when level
    fk, _ = data.printed_kinematics("articulated")
    l = sp.symbols("l1:4", positive=True)
    q = sp.symbols("q1:4", real=True)
    f = sp.lambdify(q, fk.subs(dict(zip(l, data.LINK_LENGTHS))))
    np.testing.assert_allclose(np.ravel(f(0.0, 0.0, 0.0)), [0.6, 0.0, 0.3], atol=1e-15)
    np.testing.assert_allclose(np.ravel(f(0.0, -np.pi / 2, 0.0)), [0.0, 0.0, 0.9], atol=1e-15)


def test_every_printed_equation_set_is_shaped_as_its_method_prints_it():
    seen = set()
    for eq in data.PRINTED_EXPERIMENT_1:
        key = (eq.robot, eq.space, eq.method)
        assert key not in seen
        seen.add(key)
        width = {"cubic": 4, "lspb": 3}[eq.method]
        for seg in eq.segments:
            if seg is None:  # the LSPB linear segment, printed symbolically
                assert eq.method == "lspb"
                continue
            assert len(seg) == 3 and all(len(c) == width for c in seg)
        assert len(eq.segments) == {"cubic": 1, "lspb": 3}[eq.method]
        assert (eq.blend_time is None) == (eq.method == "cubic")
        if eq.method == "lspb":
            assert 0.0 < eq.blend_time < data.EXPERIMENT_1.tf / 2
    assert len(seen) == 8  # two robots, two spaces, two methods


def test_every_figure_caption_names_the_robot_space_and_method_of_its_equations():
    for eq in data.PRINTED_EXPERIMENT_1:
        text = data.FIGURES[eq.figure].lower()
        assert eq.robot in text and f"{eq.space} space" in text
        assert {"cubic": "cubic", "lspb": "lspb"}[eq.method] in text
    assert sorted(data.FIGURES) == list(range(6, 26))
    assert data.caption(24) == "Fig. 24: Articulated Manipulator: Circular Path"


@pytest.mark.parametrize("seed", range(3))
def test_circle_point_is_on_the_papers_circle_at_its_angle(seed):
    theta = np.random.default_rng(seed).uniform(-10.0, 10.0, (4, 5))
    x = data.circle_point(theta)
    assert x.shape == (4, 5, 3)
    exp = data.EXPERIMENT_3
    np.testing.assert_allclose(x[..., 0] ** 2 + (x[..., 2] - 0.2) ** 2, exp.radius**2, rtol=1e-12)
    np.testing.assert_array_equal(x[..., 1], 0.5)
    np.testing.assert_allclose(np.arctan2(x[..., 2] - 0.2, x[..., 0]), np.angle(np.exp(1j * theta)), atol=1e-12)


def test_the_experiments_are_frozen_values():
    with pytest.raises(dataclasses.FrozenInstanceError):
        data.EXPERIMENT_1.tf = 5.0
    assert data.EXPERIMENT_1.joint_vmax("articulated") == 0.5 and data.EXPERIMENT_1.joint_vmax("cartesian") == 0.05
    assert len(data.EXPERIMENT_2.times) == len(data.EXPERIMENT_2.points) == 4
    np.testing.assert_array_equal(data.EXPERIMENT_2.points[0], data.EXPERIMENT_1.x_start)
