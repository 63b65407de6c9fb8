"""Cross-validation against the libraries people use.

- Modern Robotics (``modern_robotics``, a test dependency in requirements.txt):
  ``CubicTimeScaling``, ``QuinticTimeScaling`` and ``JointTrajectory``.
- Robotics Toolbox for Python (``roboticstoolbox``, opt-in: it is heavy and lives
  in requirements-bench.txt): ``trapezoidal``, ``mtraj``, ``jtraj``. These tests
  skip, saying so, when it is not installed.

Every case is drawn from a seeded generator, ``np.random.default_rng(seed)``.
"""

import numpy as np
import pytest

import modern_robotics as mr

import armtraj

SEEDS = range(8)
RTB_MISSING = (
    "Robotics Toolbox for Python (roboticstoolbox) is not importable: this cross-validation is opt-in, "
    "run `pip install -r requirements-bench.txt` to enable it"
)


@pytest.fixture(scope="module")
def rtb():
    # exc_type=ImportError: also skip when it is installed but broken (fails to import)
    return pytest.importorskip("roboticstoolbox", reason=RTB_MISSING, exc_type=ImportError)


def rest_to_rest_case(seed, n_axes=3):
    rng = np.random.default_rng(seed)
    p0, pf = rng.uniform(-3, 3, size=(2, n_axes))
    tf = float(rng.uniform(0.5, 20))
    return rng, p0, pf, tf


# --- Modern Robotics ---


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_time_scaling_equals_modern_robotics(seed, kind):
    rng, _, _, tf = rest_to_rest_case(seed)
    t = np.sort(rng.uniform(0, tf, 50))
    mr_scaling = {"cubic": mr.CubicTimeScaling, "quintic": mr.QuinticTimeScaling}[kind]
    ours = getattr(armtraj, kind)([0.0], [1.0], tf)  # s(t) from 0 to 1, rest to rest
    np.testing.assert_allclose(ours(t)[:, 0], mr_scaling(tf, t), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("kind, method", [("cubic", 3), ("quintic", 5)])
def test_joint_trajectory_equals_modern_robotics(seed, kind, method):
    rng, p0, pf, tf = rest_to_rest_case(seed, n_axes=int(np.random.default_rng(seed).integers(1, 7)))
    n = int(rng.integers(2, 200))
    theirs = mr.JointTrajectory(p0, pf, tf, n, method)  # rows at t = k tf / (n - 1)
    ours = getattr(armtraj, kind)(p0, pf, tf)(np.linspace(0.0, tf, n))
    np.testing.assert_allclose(ours, theirs, rtol=1e-12, atol=1e-12)


# --- Robotics Toolbox for Python (opt-in) ---


def velocity_between(rng, d, tf):
    """A cruise speed strictly inside RTB's feasible range (|d| / tf, 2 |d| / tf)."""
    return float(abs(d) / tf * rng.uniform(1.01, 1.99))


@pytest.mark.parametrize("seed", SEEDS)
def test_lspb_single_axis_equals_toolbox_trapezoidal(rtb, seed):
    rng, p0, pf, tf = rest_to_rest_case(seed, n_axes=1)
    V = velocity_between(rng, pf[0] - p0[0], tf)
    t = np.linspace(0.0, tf, 301)
    theirs = rtb.trapezoidal(p0[0], pf[0], t, V=V)
    ours = armtraj.lspb(p0, pf, tf, vmax=V)
    # the blend time rule is the paper's (Sec. IV-1): t_b = (p_s - p_f + V t_f) / V
    assert ours.info["blend_time"] == pytest.approx(theirs.tblend, rel=1e-12)
    p, v, a = ours.evaluate(t)
    np.testing.assert_allclose(p[:, 0], theirs.q, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(v[:, 0], theirs.qd, rtol=1e-12, atol=1e-12)
    # the acceleration jumps at t_b: compare away from the two blend joints
    away = (np.abs(t - theirs.tblend) > 1e-9) & (np.abs(t - (tf - theirs.tblend)) > 1e-9)
    np.testing.assert_allclose(a[away, 0], theirs.qdd[away], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_lspb_multi_axis_equals_toolbox_trapezoidal_per_axis(rtb, seed):
    # armtraj uses the minimum blend time over the axes and derives each axis' cruise velocity
    # from it; the Toolbox, given those velocities, must produce the same motion on every axis.
    rng, p0, pf, tf = rest_to_rest_case(seed)
    vmax = np.array([velocity_between(rng, d, tf) for d in pf - p0])
    ours = armtraj.lspb(p0, pf, tf, vmax=vmax)
    t = np.linspace(0.0, tf, 301)
    p, v, _ = ours.evaluate(t)
    for i in range(3):
        theirs = rtb.trapezoidal(p0[i], pf[i], t, V=abs(ours.info["velocity"][i]))
        assert theirs.tblend == pytest.approx(ours.info["blend_time"], rel=1e-9)
        np.testing.assert_allclose(p[:, i], theirs.q, rtol=1e-10, atol=1e-12)
        np.testing.assert_allclose(v[:, i], theirs.qd, rtol=1e-10, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_lspb_equals_toolbox_mtraj_with_its_default_velocity(rtb, seed):
    # mtraj(trapezoidal) uses V = 1.5 |d| / tf on each axis, which gives every axis t_b = tf / 3
    rng, p0, pf, tf = rest_to_rest_case(seed)
    t = np.linspace(0.0, tf, 301)
    theirs = rtb.mtraj(rtb.trapezoidal, p0, pf, t)
    ours = armtraj.lspb(p0, pf, tf, vmax=1.5 * np.abs(pf - p0) / tf)
    p, v, _ = ours.evaluate(t)
    np.testing.assert_allclose(p, theirs.q, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(v, theirs.qd, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_trapezoid_equals_toolbox_trapezoidal_for_its_velocities(rtb, seed):
    rng, p0, pf, _ = rest_to_rest_case(seed)
    vmax, amax = rng.uniform(0.2, 2.0, size=(2, 3))
    ours = armtraj.trapezoid(p0, pf, vmax=vmax, amax=amax)
    t = np.linspace(0.0, ours.tf, 301)
    p, v, _ = ours.evaluate(t)
    for i in range(3):
        V = abs(ours.info["velocity"][i])
        if ours.info["profile"] == "triangular":
            V = 2 * abs(pf[i] - p0[i]) / ours.tf  # the Toolbox's own triangular limit, same value
        theirs = rtb.trapezoidal(p0[i], pf[i], t, V=V)
        assert theirs.tblend == pytest.approx(ours.info["blend_time"], rel=1e-9)
        np.testing.assert_allclose(p[:, i], theirs.q, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(v[:, i], theirs.qd, rtol=1e-9, atol=1e-12)


def test_trapezoid_triangular_case_equals_toolbox(rtb):
    # a short move: vmax is not reached, so V = 2 |d| / tf, the Toolbox's largest admissible V
    p0, pf = np.array([0.0, 0.1]), np.array([0.05, -0.02])
    ours = armtraj.trapezoid(p0, pf, vmax=1.0, amax=1.0)
    assert ours.info["profile"] == "triangular"
    t = np.linspace(0.0, ours.tf, 201)
    p, v, _ = ours.evaluate(t)
    for i in range(2):
        theirs = rtb.trapezoidal(p0[i], pf[i], t, V=2 * abs(pf[i] - p0[i]) / ours.tf)
        assert theirs.tblend == pytest.approx(ours.tf / 2, rel=1e-12)
        np.testing.assert_allclose(p[:, i], theirs.q, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(v[:, i], theirs.qd, rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("seed", SEEDS)
def test_quintic_equals_toolbox_jtraj(rtb, seed):
    # jtraj: quintic with end velocities and zero end accelerations, time from 0 to max(t)
    rng, p0, pf, tf = rest_to_rest_case(seed)
    v0, vf = rng.uniform(-1, 1, size=(2, 3))
    t = np.linspace(0.0, tf, 257)
    theirs = rtb.jtraj(p0, pf, t, qd0=v0, qd1=vf)
    p, v, a = armtraj.quintic(p0, pf, tf, v0=v0, vf=vf).evaluate(t)
    np.testing.assert_allclose(p, theirs.q, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(v, theirs.qd, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(a, theirs.qdd, rtol=1e-9, atol=1e-10)
