"""armtraj.timing.peers: the toppra adapters against toppra called directly.

``toppra_path`` of a scipy spline evaluates as toppra's own ``SplineInterpolator`` through the same points at
orders 0-2; ``toppra_reference`` returns, on the same uniform grid, the path speeds toppra's TOPPRA (seidel,
joint velocity and acceleration constraints) computes when called directly, at any boundary speeds, its
duration the constant-s'' integral of them; ``tool_speed_constraint``'s speed bound puts the tool, whose speed
is computed by finite differences of the forward kinematics, exactly at its limit. And the refusals.
"""

import numpy as np
import pytest
from scipy.interpolate import CubicSpline

import armtraj
from armtraj.timing import peers as timing_peers
from armtraj.timing.dynamic import check_dynamic
from armtraj.timing.path_geometry import straight_path

ta = pytest.importorskip("toppra")


def _problem(seed, n=3, m=5):
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 1.0, m)
    y = rng.uniform(-1.0, 1.0, (m, n))
    return x, y, rng.uniform(1.0, 3.0, n), rng.uniform(2.0, 8.0, n)


@pytest.mark.parametrize("seed", range(3))
def test_toppra_path_evaluates_as_toppras_spline_interpolator(seed):
    x, y, _, _ = _problem(seed)
    tp = timing_peers.toppra_path(CubicSpline(x, y))
    theirs = ta.SplineInterpolator(x, y)
    assert tp.dof == theirs.dof == 3
    np.testing.assert_array_equal(tp.path_interval, theirs.path_interval)
    s = np.random.default_rng(100 + seed).uniform(0.0, 1.0, 17)
    for order in (0, 1, 2):
        np.testing.assert_allclose(tp(s, order), theirs(s, order), rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(tp.eval(s), tp(s, 0))
    np.testing.assert_array_equal(tp.evald(s), tp(s, 1))
    np.testing.assert_array_equal(tp.evaldd(s), tp(s, 2))


def _toppra_direct(x, y, vmax, amax, N, sd0, sdf):
    path = ta.SplineInterpolator(x, y)
    grid = np.linspace(0.0, 1.0, N)
    cons = [ta.constraint.JointVelocityConstraint(np.stack([-vmax, vmax], axis=1)),
            ta.constraint.JointAccelerationConstraint(np.stack([-amax, amax], axis=1))]
    algo = ta.algorithm.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel")
    _, sd, _ = algo.compute_parameterization(sd0, sdf)
    return grid, np.asarray(sd, dtype=float)


@pytest.mark.parametrize("seed, sd0, sdf", [(0, 0.0, 0.0), (1, 0.0, 0.0), (2, 0.1, 0.15)])
def test_toppra_reference_is_toppra_called_directly(seed, sd0, sdf):
    x, y, vmax, amax = _problem(seed)
    N = 80
    ref = timing_peers.toppra_reference(CubicSpline(x, y), vmax, amax, n_grid=N, sd0=sd0, sdf=sdf)
    grid, sd = _toppra_direct(x, y, vmax, amax, N, sd0, sdf)
    np.testing.assert_array_equal(ref.grid, grid)
    np.testing.assert_allclose(ref.x, sd**2, rtol=1e-9, atol=1e-12 * (sd**2).max())
    assert ref.x[0] == pytest.approx(sd0**2, abs=1e-12) and ref.x[-1] == pytest.approx(sdf**2, abs=1e-12)
    # constant s'' per interval: each interval takes 2 Delta / (s'_i + s'_{i+1})
    assert ref.tf == pytest.approx(float(np.sum(2 * np.diff(grid) / (sd[:-1] + sd[1:]))), rel=1e-9)
    np.testing.assert_allclose(ref.u, np.diff(sd**2) / (2 * np.diff(grid)), rtol=1e-9, atol=1e-9 * np.abs(ref.u).max())


def test_toppra_reference_is_unit_invariant():
    x, y, vmax, amax = _problem(3)
    ref = timing_peers.toppra_reference(CubicSpline(x, y), vmax, amax, n_grid=60)
    c = 1e3  # joints in mrad: the path speeds are unchanged
    mrad = timing_peers.toppra_reference(CubicSpline(x, c * y), c * vmax, c * amax, n_grid=60)
    assert mrad.tf == pytest.approx(ref.tf, rel=1e-9)
    k = 0.5  # a motion twice as slow (toppra's own solver tolerances are absolute in s'^2: a mild factor)
    slow = timing_peers.toppra_reference(CubicSpline(x, y), k * vmax, k**2 * amax, n_grid=60)
    assert slow.tf == pytest.approx(ref.tf / k, rel=1e-6)


def test_tool_speed_constraint_puts_the_tool_at_its_speed_limit():
    arm = armtraj.articulated()
    rng = np.random.default_rng(4)
    a, b = rng.uniform([0.2, 0.2, 0.1], [0.4, 0.45, 0.4], (2, 3))
    path = armtraj.timing.joint_path(arm, straight_path(a, b))
    v_tool = 0.2
    dyn = check_dynamic(arm, None, (v_tool, None), 3)
    cons = timing_peers.tool_speed_constraint(dyn)
    assert isinstance(cons, ta.constraint.LinearConstraint)
    grid = np.linspace(0.0, 1.0, 9)
    tp = timing_peers.toppra_path(path)
    xbound = cons.compute_constraint_params(tp, grid)[-1]
    assert xbound.shape == (9, 2) and np.all(xbound[:, 0] == 0)
    h = 1e-6
    fk = lambda s: np.asarray(arm.fk(path(s)), dtype=float).reshape(-1, 3)  # noqa: E731
    rate = np.linalg.norm((fk(np.clip(grid + h, 0, 1)) - fk(np.clip(grid - h, 0, 1)))
                          / (np.clip(grid + h, 0, 1) - np.clip(grid - h, 0, 1))[:, None], axis=1)
    np.testing.assert_allclose(np.sqrt(xbound[:, 1]) * rate, v_tool, rtol=1e-6)  # a straight line: |x'| = |b - a|
    np.testing.assert_allclose(rate, np.linalg.norm(b - a), rtol=1e-6)


def test_toppra_reference_refuses_bad_input():
    x, y, vmax, amax = _problem(5)
    sp = CubicSpline(x, y)
    with pytest.raises(ValueError, match="vmax"):
        timing_peers.toppra_reference(sp, vmax[:2], amax)
    with pytest.raises(ValueError, match="amax"):
        timing_peers.toppra_reference(sp, vmax, -amax)
    with pytest.raises(ValueError, match="sd0"):
        timing_peers.toppra_reference(sp, vmax, amax, sd0=-1.0)
