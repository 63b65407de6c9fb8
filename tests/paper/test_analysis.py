"""armtraj.paper.analysis: the workspace section, the singular curves and the operation counts of the paper's arms."""

import numpy as np
import pytest

import armtraj
from armtraj.paper import LINK_LENGTHS
from armtraj.paper.analysis import manipulability_grid, operation_counts, singular_curves

ARM = armtraj.articulated(*LINK_LENGTHS)


def _det_jv(q, l2=0.3, l3=0.3):
    # paper Sec. III: det J_v = l2 l3 sin q3 (l2 cos q2 + l3 cos(q2 + q3)) (up to sign)
    return np.abs(l2 * l3 * np.sin(q[..., 2]) * (l2 * np.cos(q[..., 1]) + l3 * np.cos(q[..., 1] + q[..., 2])))


def test_the_grid_is_det_jv_at_the_ik_of_every_reachable_point_and_masked_elsewhere():
    r, z = np.linspace(-0.7, 0.7, 15), np.linspace(-0.4, 1.0, 11)
    grid = manipulability_grid(ARM, r, z)
    assert grid.value.shape == (11, 15) and grid.measure == "det"
    R, Z = np.meshgrid(r, z)
    x = np.stack([R, np.zeros_like(R), Z], axis=-1)
    reach = ARM.reachable(x)
    np.testing.assert_array_equal(grid.value.mask, ~reach)
    assert reach.any() and (~reach).any()
    q = ARM.ik(x[reach], elbow="down")
    np.testing.assert_allclose(ARM.fk(q), x[reach], atol=1e-12)
    np.testing.assert_allclose(grid.value[reach], np.abs(np.linalg.det(ARM.jacobian(q))), rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(grid.value[reach], _det_jv(q), rtol=1e-9, atol=1e-15)
    ratio = manipulability_grid(ARM, r, z, measure="ratio")
    np.testing.assert_array_equal(ratio.value.mask, ~reach)
    np.testing.assert_allclose(ratio.value[reach], ARM.singularity_measure(q), rtol=1e-12)


def test_the_grid_refuses_an_unknown_measure_and_2d_axes():
    with pytest.raises(ValueError, match="measure must be 'det' or 'ratio'"):
        manipulability_grid(ARM, [0.1], [0.2], measure="cond")
    with pytest.raises(ValueError, match="r and z must be 1-D"):
        manipulability_grid(ARM, [[0.1]], [0.2])


def test_just_inside_each_singular_curve_the_jacobian_is_nearly_singular():
    curves = singular_curves(ARM, n=37)
    assert len(curves) == 2  # l2 = l3: the folded elbow is the shoulder point itself
    l1 = LINK_LENGTHS[0]
    stretched = next(v for k, v in curves.items() if k.startswith("elbow stretched"))
    r, z = stretched
    away = np.abs(r) > 0.05  # where the stretched circle crosses the z axis both factors vanish
    r, z = r[away], z[away]

    def det_inside(eps):  # |det J_v| at the curve's points pulled eps (relative) towards the shoulder
        x = np.stack([r * (1 - eps), np.zeros_like(r), l1 + (z - l1) * (1 - eps)], axis=-1)
        return _det_jv(ARM.ik(x, elbow="down"))

    # a fold: q3 ~ sqrt(eps) there, so det J_v -> 0 as the square root of the distance
    np.testing.assert_allclose(det_inside(1e-10) / det_inside(1e-6), 1e-2, rtol=1e-3)
    # the z axis: the wrist point above the base, l2 cos q2 + l3 cos(q2 + q3) = 0
    zs = np.linspace(*curves["z axis (x = y = 0)"][1], 7)[1:-1]
    q_axis = ARM.ik(np.stack([np.full(5, 1e-12), np.zeros(5), zs], axis=-1), elbow="down")
    assert _det_jv(q_axis).max() < 1e-9 * 0.3**3
    # off the curves the same arm is far from singular
    q_mid = ARM.ik([0.3, 0.0, 0.5], elbow="down")
    assert _det_jv(q_mid) > 1e-3
    other = armtraj.articulated(0.3, 0.3, 0.2)
    assert any(k.startswith("elbow folded") for k in singular_curves(other))
    assert singular_curves(armtraj.cartesian(*LINK_LENGTHS)) == {}


@pytest.mark.parametrize("degree", [3, 5])
def test_the_operation_counts_add_up_and_the_task_plan_costs_more(degree):
    for arm in (ARM, armtraj.cartesian(*LINK_LENGTHS)):
        count = operation_counts(arm, degree)
        parts = dict(count.parts)
        # Horner: 2 d operations for a degree-d polynomial, for p, p' and p'' on three axes
        assert count.joint_plan == parts["polynomials"] == 3 * 2 * (3 * degree - 3)
        assert count.task_plan == sum(parts.values())
        assert count.ratio == count.task_plan / count.joint_plan > 1.0
    # the cartesian arm's constant J_v is two matrix-vector products; the articulated one needs two solves
    assert dict(operation_counts(armtraj.cartesian(*LINK_LENGTHS)).parts)["solves"] == 30
    assert dict(operation_counts(ARM).parts)["solves"] == 2 * 28 + 15
