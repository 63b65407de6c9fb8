"""The point-to-point generators: the minimum-time trapezoid (closed forms, properties, bad input), and properties
every generator shares (unit-free results, blends as given). Their coefficients against SymPy: test_trajectory."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import armtraj
from armtraj import generators, paper
from armtraj import symbolic as S
from armtraj.generators import lspb_blend_times
from armtraj.symbolic import minimum_time_solution

coord = st.floats(-5, 5, allow_nan=False, allow_infinity=False)
vec3 = st.lists(coord, min_size=3, max_size=3)
limit3 = st.lists(st.floats(0.05, 5.0), min_size=3, max_size=3)


def dense(traj, n=4001):
    """Sample times that include every breakpoint (both sides of each blend)."""
    return np.unique(np.concatenate([traj.sample(n), traj.breakpoints]))


def single_axis_minimum_time(d, vmax, amax):
    """Textbook minimum time of a rest-to-rest move of length d (Spong Ch. 5)."""
    d = abs(d)
    if d >= vmax**2 / amax:
        return d / vmax + vmax / amax
    return 2 * np.sqrt(d / amax)


# --- the symbolic solution ---


def test_minimum_time_solution_satisfies_the_lspb_relations():
    sol = minimum_time_solution()
    lspb = S.lspb_solution()
    vmax, amax = sp.Symbol("v_max", positive=True), sp.Symbol("a_max", positive=True)
    for case in ("trapezoidal", "triangular"):
        tb, tf = sol[case]["t_b"], sol[case]["t_f"]
        V = lspb["V"].subs({S.tb: tb, S.tf: tf})
        # blend acceleration V / t_b is a_max in both cases
        assert sp.simplify(V / tb - amax) == 0
    trap = sol["trapezoidal"]
    assert sp.simplify(lspb["V"].subs({S.tb: trap["t_b"], S.tf: trap["t_f"]}) - vmax) == 0
    tri = sol["triangular"]
    assert sp.simplify(2 * tri["t_b"] - (tri["t_f"] - S.t0)) == 0
    # at the switch distance the two durations agree
    at_switch = {S.pf: S.p0 + sol["switch"]}
    assert sp.simplify((trap["t_f"] - tri["t_f"]).subs(at_switch)) == 0


# --- trapezoid: properties ---


@settings(max_examples=80, deadline=None)
@given(p0=vec3, pf=vec3, vmax=limit3, amax=limit3, t0=st.floats(-50, 50))
def test_trapezoid_respects_limits_and_boundary_conditions(p0, pf, vmax, amax, t0):
    d = np.subtract(pf, p0)
    # the zero move and moves below float resolution are rejected (test_trapezoid_rejects_bad_input)
    assume(np.max(np.abs(d)) > 1e-9)
    traj = armtraj.trapezoid(p0, pf, vmax, amax, t0=t0)
    t = dense(traj)
    p, v, a = traj.evaluate(t)
    scale = 1 + np.max(np.abs(np.concatenate([p0, pf])))
    np.testing.assert_allclose(p[[0, -1]], [p0, pf], atol=1e-9 * scale)
    np.testing.assert_allclose(v[[0, -1]], 0.0, atol=1e-9 * scale)
    assert traj.t0 == t0
    assert np.all(np.abs(v) <= np.asarray(vmax) * (1 + 1e-9) + 1e-12)
    assert np.all(np.abs(a) <= np.asarray(amax) * (1 + 1e-9) + 1e-12)
    # straight line in the planning space: p - p0 is parallel to pf - p0
    s = (p - p0) @ d / (d @ d)
    np.testing.assert_allclose(p, np.asarray(p0) + s[:, None] * d, atol=1e-9 * scale)
    # continuity of position and velocity at the blend joints
    for tj in traj.breakpoints[1:-1]:
        lo, hi = traj.evaluate([tj - 1e-9, tj])[:2], traj.evaluate([tj, tj + 1e-9])[:2]
        np.testing.assert_allclose(lo[0][0], hi[0][1], atol=1e-7 * scale)
        np.testing.assert_allclose(lo[1][0], hi[1][1], atol=1e-6 * scale)


@settings(max_examples=80, deadline=None)
@given(p0=vec3, pf=vec3, vmax=limit3, amax=limit3)
def test_trapezoid_binding_axis_runs_at_its_limit(p0, pf, vmax, amax):
    d = np.subtract(pf, p0)
    assume(np.max(np.abs(d)) > 1e-9)
    traj = armtraj.trapezoid(p0, pf, vmax, amax)
    info = traj.info
    i_v, i_a = info["limiting_axes"]["velocity"], info["limiting_axes"]["acceleration"]
    # the acceleration limit always binds on its axis
    assert abs(info["acceleration"][i_a]) == pytest.approx(amax[i_a], rel=1e-9)
    if info["profile"] == "trapezoidal":
        assert abs(info["velocity"][i_v]) == pytest.approx(vmax[i_v], rel=1e-9)
        assert traj.tf - 2 * info["blend_time"] >= -1e-9
    else:
        assert info["blend_time"] == pytest.approx(traj.tf / 2, rel=1e-12)
        assert np.all(np.abs(info["velocity"]) < np.asarray(vmax) * (1 + 1e-9))
    # synchronised motion is never faster than the slowest axis on its own
    per_axis = [single_axis_minimum_time(di, vi, ai) for di, vi, ai in zip(d, vmax, amax) if di != 0]
    assert traj.tf >= max(per_axis) * (1 - 1e-12)


@settings(max_examples=80, deadline=None)
@given(
    p0=coord, pf=coord, vmax=st.floats(0.05, 5.0), amax=st.floats(0.05, 5.0), t0=st.floats(-10, 10)
)
def test_trapezoid_single_axis_equals_the_textbook_minimum_time(p0, pf, vmax, amax, t0):
    assume(abs(pf - p0) > 1e-9)
    traj = armtraj.trapezoid([p0], [pf], vmax, amax, t0=t0)
    expected = single_axis_minimum_time(pf - p0, vmax, amax)
    assert traj.tf - t0 == pytest.approx(expected, rel=1e-12)
    triangular = abs(pf - p0) < vmax**2 / amax
    if abs(abs(pf - p0) - vmax**2 / amax) > 1e-9 * abs(pf - p0):  # at the switch both are right
        assert traj.info["profile"] == ("triangular" if triangular else "trapezoidal")
    peak = np.max(np.abs(traj.evaluate(dense(traj))[1]))
    expected_peak = np.sqrt(abs(pf - p0) * amax) if triangular else vmax
    assert peak == pytest.approx(expected_peak, rel=1e-6)


def test_trapezoid_axes_equal_to_the_slowest_are_all_at_their_limits():
    # equal distance-to-limit ratios: every axis saturates both limits
    d = np.array([1.0, -2.0, 0.5])
    traj = armtraj.trapezoid(np.zeros(3), d, vmax=0.5 * np.abs(d), amax=np.abs(d))
    np.testing.assert_allclose(np.abs(traj.info["velocity"]), 0.5 * np.abs(d), rtol=1e-12)
    np.testing.assert_allclose(np.abs(traj.info["acceleration"]), np.abs(d), rtol=1e-12)
    assert traj.tf == pytest.approx(1 / 0.5 + 0.5 / 1.0, rel=1e-12)


def test_trapezoid_is_the_papers_lspb_for_experiment_1_task_space():
    # Sec. V-B: vmax 0.05 m/s and tf = 10 s give t_b = 2 s. The trapezoid with that vmax and
    # the blend acceleration vmax / t_b = 0.025 m/s^2 must be the same motion in 10 s.
    exp = paper.EXPERIMENT_1
    lspb = armtraj.lspb(exp.x_start, exp.x_end, exp.tf, vmax=exp.vmax_task)
    acc = exp.vmax_task / lspb.info["blend_time"]
    trap = armtraj.trapezoid(exp.x_start, exp.x_end, vmax=exp.vmax_task, amax=acc)
    assert trap.tf == pytest.approx(exp.tf, rel=1e-12)
    t = lspb.sample(201)
    for a, b in zip(trap.evaluate(t), lspb.evaluate(t)):
        np.testing.assert_allclose(a, b, atol=1e-12)


def test_trapezoid_still_axis_stays_still_and_limits_are_per_axis():
    traj = armtraj.trapezoid([0.0, 1.0, 0.0], [1.0, 1.0, 0.0], vmax=[1.0, 1e-6, 1e-6], amax=[2.0, 1e-6, 1e-6])
    p, v, a = traj.evaluate(dense(traj, 201))
    np.testing.assert_array_equal(p[:, 1:], [[1.0, 0.0]] * len(p))
    np.testing.assert_array_equal(v[:, 1:], 0.0)
    assert traj.tf == pytest.approx(single_axis_minimum_time(1.0, 1.0, 2.0), rel=1e-12)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(p0=[0.0, 0.0], pf=[0.0, 0.0], vmax=1, amax=1), "length zero"),
        (dict(p0=[0.0], pf=[1.0], vmax=-1, amax=1), "vmax must be > 0"),
        (dict(p0=[0.0], pf=[1.0], vmax=1, amax=0), "amax must be > 0"),
        (dict(p0=[0.0, 1.0], pf=[1.0], vmax=1, amax=1), "same length"),
        (dict(p0=[0.0], pf=[np.nan], vmax=1, amax=1), "pf must be finite"),
        (dict(p0=[0.0, 0.0], pf=[1.0, 1.0], vmax=[1, 1, 1], amax=1), r"vmax must be a scalar or have shape \(2,\)"),
        (dict(p0=[0.0], pf=[1.0], vmax=1, amax=1, t0=np.inf), "t0 must be finite"),
        (dict(p0=[0.0], pf=[1e-300], vmax=1, amax=1, t0=1.0), "too short to resolve"),
        (dict(p0=[0.0], pf=[1e-310], vmax=1, amax=1), "too short to resolve"),
    ],
)
def test_trapezoid_rejects_bad_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        armtraj.trapezoid(**kwargs)


# --- every generator: unit-free, and the blends it is given ---


def _plans(p0, pf, T, c, k):
    """Each generator's plan of one problem, and of the problem scaled by ``c`` in space and ``k`` in time."""
    d = np.abs(pf - p0)
    vmax = d / T * 1.5
    amax = d / T**2 * 8.0
    for name, plan in (
        ("cubic", lambda p0, pf, T, v, a: armtraj.cubic(p0, pf, T, v0=0.3 * v, vf=-0.2 * v)),
        ("quintic", lambda p0, pf, T, v, a: armtraj.quintic(p0, pf, T, v0=0.3 * v, a0=0.1 * a, af=-0.4 * a)),
        ("lspb", lambda p0, pf, T, v, a: armtraj.lspb(p0, pf, T, vmax=v)),
        ("lspb_with_blend", lambda p0, pf, T, v, a: armtraj.lspb_with_blend(p0, pf, T, 0.3 * T)),
        ("trapezoid", lambda p0, pf, T, v, a: armtraj.trapezoid(p0, pf, vmax=v, amax=a)),
    ):
        yield name, plan(p0, pf, T, vmax, amax), plan(c * p0, c * pf, k * T, c * vmax / k, c * amax / k**2)


@pytest.mark.parametrize("seed", range(6))
def test_a_problem_scaled_in_space_and_stretched_in_time_gives_the_scaled_motion(seed):
    rng = np.random.default_rng(seed)
    p0, pf = rng.normal(size=(2, 3))
    T = rng.uniform(0.5, 5.0)
    c, k = 10.0 ** rng.uniform(-6, 6), 10.0 ** rng.uniform(-4, 4)
    for name, plan, scaled in _plans(p0, pf, T, c, k):
        assert scaled.duration == pytest.approx(k * plan.duration, rel=1e-12), name
        t = plan.t0 + plan.duration * rng.uniform(0.0, 1.0, 50)
        p, v, a = plan.evaluate(t)
        ps, vs, as_ = scaled.evaluate(scaled.t0 + k * (t - plan.t0))
        for got, want, name_k in ((ps, c * p, "p"), (vs, c * v / k, "v"), (as_, c * a / k**2, "a")):
            size = np.abs(want).max()
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-10 * size, err_msg=f"{name} {name_k}")


@settings(max_examples=60, deadline=None, derandomize=True)
@given(p0=vec3, pf=vec3, T=st.floats(0.1, 100.0), frac=st.floats(0.01, 0.5))
def test_lspb_with_blend_is_rest_to_rest_with_the_given_blend(p0, pf, T, frac):
    traj = armtraj.lspb_with_blend(p0, pf, T, frac * T)
    scale = 1 + np.abs(np.concatenate([p0, pf])).max()
    p, v, _ = traj.evaluate([0.0, T])
    np.testing.assert_allclose(p, [p0, pf], rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(v, 0.0, rtol=0, atol=1e-12 * scale / T)
    tb = traj.info["blend_time"]
    assert tb == pytest.approx(frac * T, rel=1e-12)
    # the cruise velocity covers the move: V (T - tb) = pf - p0 (paper Sec. IV-1)
    np.testing.assert_allclose(traj.info["velocity"] * (T - tb), np.subtract(pf, p0), rtol=0, atol=1e-12 * scale)
    # inside each blend the acceleration is constant, V / tb
    a = traj.evaluate(np.linspace(0.0, tb, 5)[1:-1])[2]
    np.testing.assert_allclose(a, np.broadcast_to(traj.info["velocity"] / tb, a.shape), rtol=1e-9,
                               atol=1e-12 * scale / tb**2)


@pytest.mark.parametrize("seed", range(5))
def test_lspb_blend_times_are_the_papers_rule_per_axis(seed):
    rng = np.random.default_rng(seed)
    p0, pf = rng.normal(size=(2, 4))
    T = rng.uniform(1.0, 10.0)
    vmax = np.abs(pf - p0) / T * rng.uniform(1.05, 3.0, 4)
    vmax[0] = 1e6  # too fast for the distance: triangular, t_b = T / 2
    tb = lspb_blend_times(p0, pf, T, vmax)
    V = np.sign(pf - p0) * vmax
    rule = np.minimum((p0 - pf + V * T) / V, T / 2)  # Sec. IV-1: t_b = (p_s - p_f + V t_f) / V
    np.testing.assert_allclose(tb, rule, rtol=1e-12)
    assert tb[0] == T / 2


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda: armtraj.cubic([0.0], [1.0], tf=1.0, t0=1.0), "tf must be greater than t0"),
        (lambda: armtraj.quintic([0.0, 1.0], [1.0], tf=1.0), "p0 and pf must be 1-D of the same length"),
        (lambda: armtraj.lspb([0.0], [1.0], tf=np.inf, vmax=2.0), "tf must be finite"),
        (lambda: armtraj.lspb_with_blend([0.0], [1.0], 1.0, 0.0), r"blend_time must lie in \(0, \(tf - t0\)/2\]"),
        (lambda: lspb_blend_times([0.0], [1.0], -1.0, 2.0), "duration must be > 0"),
        (lambda: armtraj.cubic([0.0], [1.0], tf=1e308, t0=-1e308), "tf - t0 overflows"),
    ],
)
def test_generators_name_the_bad_argument(call, match):
    with pytest.raises(ValueError, match=match):
        call()


@settings(max_examples=40, deadline=None, derandomize=True)
@given(seed=st.integers(0, 2**31 - 1))
def test_a_rest_to_rest_move_is_the_general_plan_with_zero_rates_to_the_bit(seed):
    # the default rates (the floats 0.0) fill their rows at once; zero arrays go row by row: the same motion
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 7))
    p0, pf = rng.normal(size=(2, n)) * 10 ** rng.uniform(-3, 3)
    still = rng.uniform(size=n) < 0.3
    pf[still] = p0[still]  # axes that do not move (zero coefficients: +0.0 on both paths)
    t0, T = float(rng.uniform(-10, 10)), float(10 ** rng.uniform(-2, 2))
    zeros = np.zeros(n)
    pairs = [(armtraj.cubic(p0, pf, t0 + T, t0=t0), armtraj.cubic(p0, pf, t0 + T, t0=t0, v0=zeros, vf=zeros)),
             (armtraj.quintic(p0, pf, t0 + T, t0=t0),
              armtraj.quintic(p0, pf, t0 + T, t0=t0, v0=zeros, vf=zeros, a0=zeros, af=zeros))]
    t = np.sort(rng.uniform(t0, t0 + T, 20))
    for fast, general in pairs:
        assert fast._coef.tobytes() == general._coef.tobytes()  # to the bit, the signs of zeros too
        np.testing.assert_array_equal(fast.segments[0].local, general.segments[0].local)
        for a, b in zip(fast.evaluate(t), general.evaluate(t)):
            np.testing.assert_array_equal(a, b)
        p, v, a = fast.evaluate([t0, t0 + T])
        np.testing.assert_allclose(p, [p0, pf], rtol=1e-12, atol=1e-12 * np.abs(np.r_[p0, pf]).max())
        assert np.all(np.abs(v) <= 1e-12 * np.abs(pf - p0).max() / T)


def test_the_move_column_is_the_full_maps_column_to_the_bit():
    # _rest_to_rest reads column 1 of each map from a function of its own, printed with the full map's common
    # subexpressions: the same float operations, so the same floats, at durations across the float range
    rng = np.random.default_rng(5)
    durations = np.concatenate([10.0 ** rng.uniform(-30, 30, 2000), rng.uniform(0.01, 100.0, 2000)]).tolist()
    for kind, m in (("cubic", 4), ("quintic", 6)):
        full, move = generators._derived(kind), generators._derived(kind + ".move")
        for T in durations:
            assert np.array(move(T), float).tobytes() == np.array(full(T)[1::m], float).tobytes(), (kind, T)
