"""Jerk-limited S-curves (armtraj.scurve) against Ruckig, and their properties.

Every profile is checked between samples too: on each cubic piece the
velocity is a quadratic, the acceleration a line and the jerk a constant, so
their extrema follow from the segment coefficients in closed form.
"""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from armtraj.limits import check_motion
from armtraj.scurve import scurve

ruckig = pytest.importorskip("ruckig")


def _draws():
    """tests/fuzz/draws.py, the one home of the random problems (loaded by path: tests/ is no package)."""
    name = "armtraj_fuzz_draws"
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, Path(__file__).resolve().parents[1] / "fuzz" / "draws.py")
        sys.modules[name] = module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
    return sys.modules[name]


draws = _draws()

RTOL = 1e-9


# --- helpers ---


def ruckig_duration(p0, pf, vmax, amax, jmax, v0=None, vf=None, sync=None):
    n = len(p0)
    otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
    inp.current_position, inp.target_position = list(map(float, p0)), list(map(float, pf))
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = (list(map(float, np.broadcast_to(x, n))) for x in (vmax, amax, jmax))
    if v0 is not None:
        inp.current_velocity = list(map(float, v0))
    if vf is not None:
        inp.target_velocity = list(map(float, vf))
    if sync is not None:
        inp.synchronization = sync
    assert otg.calculate(inp, out) == ruckig.Result.Working
    return out.duration


def piece_extrema(traj):
    """Per axis: max |v|, |a|, |j| over every piece, exact (closed form from the local coefficients)."""
    breaks = traj.breakpoints
    peaks = np.zeros((3, traj.n_axes))
    for k, seg in enumerate(traj.segments):
        c = np.zeros((traj.n_axes, 4))
        c[:, 4 - seg.local.shape[1]:] = seg.local  # c3 tau^3 + c2 tau^2 + c1 tau + c0
        T = breaks[k + 1] - breaks[k]
        c3, c2, c1 = c[:, 0], c[:, 1], c[:, 2]
        taus = [np.zeros_like(c3), np.full_like(c3, T)]
        with np.errstate(divide="ignore", invalid="ignore"):
            vertex = np.where(c3 != 0, -c2 / (3 * c3), 0.0)
        taus.append(np.clip(vertex, 0, T))
        v = np.max([np.abs(3 * c3 * t**2 + 2 * c2 * t + c1) for t in taus], axis=0)
        a = np.max([np.abs(6 * c3 * t + 2 * c2) for t in taus[:2]], axis=0)
        peaks = np.maximum(peaks, [v, a, np.abs(6 * c3)])
    return peaks


def check_profile(traj, p0, pf, vmax, amax, jmax, v0=0.0, vf=0.0):
    """The motion itself, exactly (armtraj.limits.check_motion: closed-form peaks of every cubic piece): start and
    end state within Ruckig's tolerances (p, v 1e-8, a 1e-10 of their scale), continuity of p, v, a at every joint,
    |v|, |a|, |jerk| within 1e-12 of their limits; and the exact peaks here agree with the library's."""
    check = check_motion(traj, start=(p0, v0, 0.0), target=(pf, vf, 0.0), vmax=vmax, amax=amax, jmax=jmax,
                         state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)
    assert check.end_error[2] <= 1e-10 * check.scale[2], (check.end_error, check.scale)
    n = traj.n_axes
    np.testing.assert_allclose(piece_extrema(traj), check.peaks, rtol=1e-12,
                               atol=1e-15 * np.broadcast_to(np.asarray(vmax, float), n).max())




# --- rest to rest: the straight line, against Ruckig on the scaled one-axis problem ---


def test_rest_to_rest_single_axis_equals_ruckig():
    rng = np.random.default_rng(11)
    for _ in range(150):
        p0, pf, vmax, amax, jmax, _, _ = draws.uniform_problem(rng, 1)
        traj = scurve(p0, pf, vmax, amax, jmax)
        expected = ruckig_duration(p0, pf, vmax, amax, jmax)
        assert traj.tf == pytest.approx(expected, rel=RTOL)
        check_profile(traj, p0, pf, vmax, amax, jmax)


def test_rest_to_rest_multi_axis_equals_ruckig_time_sync():
    """Rest to rest on several axes: Ruckig's time-synchronised duration; where the plan is the straight line
    (one S-curve s in [0, 1] with limits min_i limit_i / |d_i|) it is also the scaled one-axis problem's."""
    rng = np.random.default_rng(12)
    kinds = set()
    for _ in range(100):
        p0, pf, vmax, amax, jmax, _, _ = draws.uniform_problem(rng, 3)
        traj = scurve(p0, pf, vmax, amax, jmax)
        assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax), rel=RTOL)
        check_profile(traj, p0, pf, vmax, amax, jmax)
        kinds.add(traj.info["synchronization"])
        if traj.info["synchronization"] == "straight line":
            d = np.abs(pf - p0)
            scaled = [float(np.min(lim / d)) for lim in (vmax, amax, jmax)]
            assert traj.tf == pytest.approx(ruckig_duration([0.0], [1.0], *scaled), rel=RTOL)
            t = np.linspace(traj.t0, traj.tf, 50)
            i = int(np.argmax(d))
            s = (traj(t)[:, i] - p0[i]) / (pf[i] - p0[i])
            scale = (np.abs(p0) + np.abs(pf)).max()
            np.testing.assert_allclose(traj(t), p0 + np.outer(s, pf - p0), rtol=0, atol=1e-12 * scale)
    assert kinds == {"straight line", "time"}


def test_rest_to_rest_one_binding_axis_equals_ruckig_time_sync():
    """When one axis binds every limit, the straight line is also Ruckig's (synchronised) optimum."""
    rng = np.random.default_rng(13)
    for _ in range(50):
        p0 = rng.uniform(-1, 1, 3)
        d = rng.uniform(0.1, 1, 3) * rng.choice([-1, 1], 3)
        d[0] = 2.0  # axis 0 is the longest and gets the smallest limits: it binds all three
        vmax, amax, jmax = (np.full(3, x) for x in rng.uniform(0.2, 2, 3))
        traj = scurve(p0, p0 + d, vmax, amax, jmax)
        assert traj.info["limiting_axes"] == {"velocity": 0, "acceleration": 0, "jerk": 0}
        assert traj.tf == pytest.approx(ruckig_duration(p0, p0 + d, vmax, amax, jmax), rel=RTOL)
        phase = ruckig_duration(p0, p0 + d, vmax, amax, jmax, sync=ruckig.Synchronization.Phase)
        assert traj.tf == pytest.approx(phase, rel=RTOL)


@pytest.mark.parametrize(
    "D, expected_case",
    [(100.0, "va"), (0.5, "a"), (1e-3, "none")],
)
def test_rest_to_rest_cases(D, expected_case):
    """Each case of the closed form is reached (V = A = 1, J = 2: V J >= A^2)."""
    traj = scurve([0.0], [D], 1.0, 1.0, 2.0)
    assert traj.info["profile"] == expected_case
    assert traj.tf == pytest.approx(ruckig_duration([0.0], [D], 1.0, 1.0, 2.0), rel=RTOL)


def test_rest_to_rest_velocity_only_case():
    traj = scurve([0.0], [100.0], 1.0, 10.0, 1.0)  # V J < A^2: the acceleration limit is never reached
    assert traj.info["profile"] == "v"
    assert traj.tf == pytest.approx(ruckig_duration([0.0], [100.0], 1.0, 10.0, 1.0), rel=RTOL)


@settings(deadline=None, derandomize=True, max_examples=60)
@given(
    st.lists(st.floats(-10, 10), min_size=1, max_size=4),
    st.lists(st.floats(-10, 10), min_size=4, max_size=4),
    st.floats(1e-2, 1e2), st.floats(1e-2, 1e2), st.floats(1e-2, 1e3),
)
def test_rest_to_rest_properties(p0, pf, vmax, amax, jmax):
    pf = pf[: len(p0)]
    if not any(a != b for a, b in zip(p0, pf)):  # the start state is the target state: a zero-length motion
        traj = scurve(p0, pf, vmax, amax, jmax)
        assert traj.tf == traj.t0 == 0.0 and traj.info["duration"] == 0.0 and traj.segments == ()
        p, v, a = traj.evaluate(0.0)
        assert p.tolist() == list(map(float, p0)) and not v.any() and not a.any()
        return
    if max(abs(b - a) for a, b in zip(p0, pf)) < 1e-100:  # e.g. a move of 1e-245: the limits over the
        # distance square beyond the float range; a plan that checks out, or the overflow refused by name
        try:
            traj = scurve(p0, pf, vmax, amax, jmax)
        except ValueError as exc:
            assert "overflows the float range" in str(exc)
            return
    else:
        traj = scurve(p0, pf, vmax, amax, jmax)
    check_profile(traj, p0, pf, vmax, amax, jmax)
    # the acceleration is continuous: no jumps anywhere, including the ends
    assert traj.method == "scurve" and traj.info["duration"] == pytest.approx(traj.tf - traj.t0, rel=1e-12)


# --- boundary velocities: time synchronisation, against Ruckig ---


def _compare_moving(seed, n, count, rtol=RTOL):
    """Durations equal to Ruckig's, every profile checked; returns how many problems needed a held-off axis."""
    rng = np.random.default_rng(seed)
    slowed = 0
    for _ in range(count):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, n, moving=True)
        expected = ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)  # every case covered: no ValueError
        assert traj.tf == pytest.approx(expected, rel=rtol)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        slowed += any(t < traj.tf * (1 - 1e-9) for t in traj.info["axis_min_durations"])
    return slowed


def test_boundary_velocities_single_axis_equals_ruckig():
    """One axis: Ruckig's step 1 (its fastest profile, or the end of a blocked interval), to 1e-11 relative.

    Measured on 1e4 problems (benchmarks/bench_scurve.py): about 2e-13; the tolerance
    is tighter than the 1e-9 goal so that losing digits on small velocity changes fails.
    """
    _compare_moving(21, 1, 200, rtol=1e-11)


def test_boundary_velocities_three_axes_equals_ruckig():
    """Three axes, time synchronised: the faster axes are slowed to the common duration (step 2)."""
    slowed = _compare_moving(22, 3, 200, rtol=1e-11)
    assert slowed > 100  # most problems hold some axis back: step 2 is exercised


def test_held_back_axis_with_a_single_velocity_change():
    """A short slow axis beside a long one: it cannot cruise at a peak velocity, it must wait around one change.

    (Ruckig's step 2 solves it with a held acceleration and a UDUD profile; here the change
    v0 -> vf is slowed to a lower acceleration plateau and a cruise fills the rest, in the
    seven-phase order.)
    """
    p0, pf = [0.0, 0.0], [0.5097771532595066, 3.0]
    v0, vf = [-0.7884575360200013, 0.0], [1.1068457764538142, 0.0]
    vmax, amax, jmax = [1.255, 1.0], [1.635, 1.0], [1.584, 1.0]
    traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
    assert traj.info["limiting_axis"] == 1
    assert traj.info["axis_profiles"][0].startswith("slowed change")
    assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf), rel=1e-11)
    check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)


def test_held_back_axis_whose_large_change_reaches_the_acceleration_limit():
    """Step 2 with the peak where the two fastest changes fill the duration, when even the smallest peak has a
    trapezoidal large change (no triangular-triangular piece): found once in the 1e4-problem sweep."""
    p0, pf = [0.5359003068204493, 0.012869055704923804, 0.18106709510141972], [-0.012101349484416213, 0.5398975237404169, -0.13568989715191648]
    vmax, amax = [0.27448795750946886, 0.8916512001890539, 1.0940194770145053], [1.9269497729035314, 0.2257217460057979, 1.250101123623163]
    jmax = [0.3211713280198525, 0.6403848566037563, 0.3301751709065174]
    v0, vf = [-0.16957130325447878, 0.5358474423037187, -0.5790722384378758], [0.23334485386728038, -0.5414481543594408, 1.0350263757557805]
    traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
    assert traj.tf == pytest.approx(ruckig_duration(p0, pf, vmax, amax, jmax, v0, vf), rel=1e-11)
    check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
    check_seven_phases(traj, jmax)


def check_seven_phases(traj, jmax):
    """Every axis: seven phases with jerk j, 0, -j, 0, -j, 0, j (|j| <= jmax), durations >= 0 summing to the
    duration, and the trajectory's own jerk on every piece equal to the jerk of the phase it lies in."""
    n = traj.n_axes
    jmax = np.broadcast_to(np.asarray(jmax, float), n)
    T = traj.tf - traj.t0
    info = traj.info
    per_axis = info["phase_durations"] if info["synchronization"] == "time" else [info["phase_durations"]] * n
    breaks = traj.breakpoints
    mids = 0.5 * (breaks[1:] + breaks[:-1]) - traj.t0
    jerk = np.array([6 * seg.local[:, 0] if seg.local.shape[1] == 4 else np.zeros(n) for seg in traj.segments])
    for i in range(n):
        durations, j = np.asarray(per_axis[i], float), info["axis_jerk"][i]
        assert durations.shape == (7,) and np.all(durations >= 0)
        assert durations.sum() == pytest.approx(T, rel=1e-12)
        assert abs(j) <= jmax[i] * (1 + 1e-12)
        order = j * np.array([1, 0, -1, 0, -1, 0, 1])
        ends = np.cumsum(durations)
        phase = np.minimum(np.searchsorted(ends, mids, side="right"), 6)
        np.testing.assert_allclose(jerk[:, i], order[phase], rtol=1e-9, atol=1e-9 * jmax[i])


def test_every_axis_has_seven_phases_in_the_contract_order():
    """Rest to rest and time synchronised, on seeded problems: at most seven phases per axis, jerk +j, 0, -j, 0, -j, 0, +j."""
    rng = np.random.default_rng(41)
    seen = set()
    for k in range(240):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, 3, moving=k % 4 != 0)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
        check_seven_phases(traj, jmax)
        seen.update(traj.info.get("axis_profiles", ["straight line"]))
    # every family of a held-back axis is exercised (step 2)
    assert {"time-optimal", "peak", "valley", "slowed change, cruise at v0", "slowed change, cruise at vf",
            "straight line"} <= seen, seen


def test_step2_families_properties():
    """What step 2 relies on, at seeded points of the lambdified SymPy functions: with a cruise >= 0 the
    distance h increases in the peak, and the no-cruise distance g is convex in x = m + s^2 where m <= 0."""
    from armtraj.scurve.functions import profile_functions
    from armtraj.scurve.peak_family import PeakFamily

    F = profile_functions()
    rng = np.random.default_rng(43)
    for _ in range(300):
        A, J, V = rng.uniform(0.1, 2), rng.uniform(0.1, 5), rng.uniform(0.1, 2)
        m = rng.uniform(-V, V)
        dv = rng.uniform(0, V + m)
        fam = PeakFamily(m, dv, A, np.sqrt(J), V, F)
        s = np.sort(rng.uniform(0, fam.sV, 3))
        T = fam.g(s[-1])[2] * rng.uniform(1, 3)  # the cruise at every s is >= 0
        assert all(fam.h(x, T)[1] >= -1e-12 * (1 + abs(T)) for x in s)
        if m <= 0:
            x = m + s**2
            slope_x = [fam.g(v)[1] / (2 * v) for v in s]  # dg/dx
            assert np.all(np.diff(slope_x) >= -1e-9 * (1 + np.abs(slope_x[:-1]))) or np.any(np.diff(x) < 1e-9)


def test_lambdified_equals_sympy_at_seeded_points():
    """The plain-float functions (from the disk cache) against SymPy ``subs`` of armtraj.symbolic.scurve."""
    import sympy as sp

    from armtraj.symbolic import scurve as S

    from armtraj.scurve.functions import profile_functions

    F = profile_functions()
    fam = S.peak_family()
    rng = np.random.default_rng(44)
    for _ in range(8):
        s, m, dv, A, rJ, T = rng.uniform(0.1, 1), rng.uniform(-1, 1), rng.uniform(0, 1), *rng.uniform(0.2, 2, 2), rng.uniform(3, 6)
        Q = float(np.sqrt(s * s + dv))
        point = {S.s: s, S.Q: Q, S.R: s / Q, S.m: m, S.dv: dv, S.A: A, S.rJ: rJ, S.T: T, S.D: 0.3}
        for k, case in enumerate(S.CASES):
            expected = [float(sp.N(fam[case][name].subs(point))) for name in ("g", "dg", "tau", "dtau")]
            np.testing.assert_allclose(F.g[k](s, Q, s / Q, m, dv, A, rJ), expected, rtol=1e-12, atol=1e-14)
            expected = [float(sp.N(fam[case][name].subs(point))) for name in ("h", "dh", "tau", "dtau")]
            np.testing.assert_allclose(F.h[k](s, Q, s / Q, m, dv, A, rJ, T), expected, rtol=1e-12, atol=1e-14)
        for name, fn in (("g_y", F.g_y), ("h_y", F.h_y)):
            args = (m, dv, A, rJ, 0.3) if name == "g_y" else (m, dv, A, rJ, T, 0.3)
            expected = [float(sp.N(c.subs(point))) for c in fam[S.CASES[2]][name]]
            np.testing.assert_allclose(fn(*args), expected, rtol=1e-12, atol=1e-14)
        tau = T
        tj = F.slowed(tau, dv + 0.1, rJ)[0]  # t_j = alpha / J with tau = alpha / J + d_v / alpha
        alpha = tj * rJ**2
        assert alpha / rJ**2 + (dv + 0.1) / alpha == pytest.approx(tau, rel=1e-12)


def test_generated_powers_as_products_keep_the_values():
    """armtraj.scurve runs the generated code with x**2, x**3, x**4 as products and x**(-1.0) as 1.0 / x
    (faster in CPython): the same values to rounding at seeded points, no such power left, others kept."""
    import dis

    import sympy as sp

    from armtraj._codegen import scalar_function
    x, y, z = sp.symbols("x y z", positive=True)
    exprs = [x**2 / y + x**3 - y**4 * z, sp.sqrt(x + y) / z**2 + (x + y) ** 3, x ** sp.Rational(3, 2) + z**5]
    raw = sp.lambdify((x, y, z), exprs, "numpy", cse=True)
    fast = scalar_function(raw)
    pows = [i.argrepr for i in dis.get_instructions(fast) if i.opname == "BINARY_OP" and "**" in i.argrepr]
    assert len(pows) == 2  # x**(3/2) and z**5 stay powers ((x + y)**3 is a cse temporary's cube)
    rng = np.random.default_rng(45)
    for _ in range(50):
        args = rng.uniform(0.01, 100, 3)
        np.testing.assert_allclose(fast(*args.tolist()), raw(*args), rtol=4e-16 * 8)


def test_import_does_not_import_sympy():
    """SymPy runs only to fill the disk cache of generated code, never at import."""
    import subprocess
    import sys

    code = "import sys; import armtraj.scurve; print('sympy' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_short_move_overshoots_and_comes_back():
    """Arriving fast at a near target: the axis has to pass it and return (velocity changes sign)."""
    traj = scurve([0.0], [0.01], 1.0, 1.0, 1.0, v0=0.8, vf=0.0)
    assert traj.tf == pytest.approx(ruckig_duration([0.0], [0.01], 1, 1, 1, [0.8], [0.0]), rel=RTOL)
    t = np.linspace(traj.t0, traj.tf, 2001)
    assert traj(t)[:, 0].max() > 0.01 * 10  # it goes well past the target
    check_profile(traj, [0.0], [0.01], 1.0, 1.0, 1.0, 0.8, 0.0)


def test_still_axis_stays_still_in_time_sync():
    traj = scurve([0.0, 0.5], [1.0, 0.5], 1.0, 1.0, 1.0, v0=[0.5, 0.0])
    p = traj(np.linspace(traj.t0, traj.tf, 101))
    assert np.all(p[:, 1] == 0.5)


# --- units: scaled in space and stretched in time ---


@pytest.mark.parametrize("k", [1e-3, 1.0, 1e3])
@pytest.mark.parametrize("c", [1e-2, 1.0, 1e2])
def test_scaled_and_stretched_problems(k, c):
    """p -> k p and t -> c t: limits v -> k v / c, a -> k a / c^2, j -> k j / c^3; durations scale by c."""
    rng = np.random.default_rng(31)
    for moving in (False, True):
        for _ in range(6):
            p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, 3, moving=moving)
            base = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
            scaled = scurve(k * p0, k * pf, k * vmax / c, k * amax / c**2, k * jmax / c**3, t0=0.0, v0=k * v0 / c, vf=k * vf / c)
            assert scaled.tf == pytest.approx(c * base.tf, rel=RTOL)
            t = np.linspace(0.0, base.tf, 41)
            pscale = (np.abs(p0) + np.abs(pf) + vmax * base.tf).max()
            np.testing.assert_allclose(scaled(c * t) / k, base(t), rtol=0, atol=RTOL * pscale)


@pytest.mark.parametrize("k, c", [(1e-30, 1e-100), (1e150, 1e-10), (1e200, 1.0), (1e300, 1e10), (1e300, 1e100)])
def test_extreme_scales_plan_or_raise_value_error(k, c):
    """Scaled towards the ends of the float range (where powers in the generated code overflow): a plan with the
    scaled duration, or a ValueError, never an OverflowError from inside the float arithmetic."""
    rng = np.random.default_rng(32)
    for _ in range(4):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, 3, moving=True)
        base = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
        try:
            with np.errstate(all="ignore"):
                traj = scurve(k * p0, k * pf, k * vmax / c, k * amax / c**2, k * jmax / c**3, v0=k * v0 / c, vf=k * vf / c)
        except ValueError as exc:
            assert "rescale" in str(exc) or "not covered" in str(exc) or "resolve" in str(exc), exc
            continue
        assert traj.tf == pytest.approx(c * base.tf, rel=RTOL)


@pytest.mark.parametrize("space, time", [(2.0**-20, 2.0**12), (2.0**30, 2.0**-8), (2.0**9, 2.0**-3)])
def test_power_of_two_units_plan_the_same_motion_bit_for_bit(space, time):
    """Every plan runs in power-of-two units where its limits are near 1 (scaling by 2**k is exact): the same
    problem in other power-of-two units is the same plan, every breakpoint and coefficient scaled exactly; with
    boundary accelerations and starts outside the limits too (the problems are first moved out of the range
    planned as given, limits in [1/16, 16], so that both are planned in their own units)."""
    rng = np.random.default_rng(34)
    for k in range(12):
        n = int(rng.integers(1, 5))
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, _ = draws.ruckig_like_accelerations(rng, n)
        if k % 3 == 0:
            v0 = v0 * 4.0  # (some start beyond vmax: a brake first)
        out = 2.0**-10  # out of the range planned as given
        problem = [x * out for x in (p0, pf, vmax, amax, jmax, v0, vf, a0, af)]
        base = scurve(*problem[:5], v0=problem[5], vf=problem[6], a0=problem[7], af=problem[8])
        powers = (0, 0, 1, 2, 3, 1, 1, 2, 2)
        scaled = [x * space / time**m for x, m in zip(problem, powers)]
        other = scurve(*scaled[:5], v0=scaled[5], vf=scaled[6], a0=scaled[7], af=scaled[8])
        assert np.array_equal(other.breakpoints, base.breakpoints * time)
        for a, b in zip(base.segments, other.segments):
            assert np.array_equal(b.local, a.local * space / time ** np.arange(a.local.shape[1] - 1, -1, -1))
        assert other.info["duration"] == base.info["duration"] * time


def test_start_time_shifts_the_trajectory():
    a = scurve([0.0, 1.0], [1.0, -1.0], 1.0, 2.0, 5.0)
    b = scurve([0.0, 1.0], [1.0, -1.0], 1.0, 2.0, 5.0, t0=3.0)
    assert b.t0 == 3.0 and b.tf - b.t0 == pytest.approx(a.tf, rel=1e-12)
    t = np.linspace(0, a.tf, 11)
    np.testing.assert_allclose(b(t + 3.0), a(t), rtol=0, atol=1e-12)


def test_start_time_shifts_the_synchronised_trajectory():
    """With boundary velocities too: t0 moves every breakpoint (both paths of the breakpoint union, t0 = 0 and not)."""
    rng = np.random.default_rng(33)
    for t0 in (3.0, -1e3, 1e-7):
        p0, pf, vmax, amax, jmax, v0, vf = draws.uniform_problem(rng, 3, moving=True)
        a = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf)
        b = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf)
        assert b.t0 == t0 and b.tf - b.t0 == pytest.approx(a.tf, rel=1e-12)
        assert b.info["phase_durations"] == a.info["phase_durations"]
        t = np.linspace(0, a.tf, 23)
        scale = (np.abs(p0) + np.abs(pf) + vmax * a.tf).max()
        np.testing.assert_allclose(b(t + t0), a(t), rtol=0, atol=1e-9 * scale)


# --- bad input ---


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"p0": None}, "p0 must be"),
        ({"pf": [1.0, 2.0]}, "same"),
        ({"pf": [1.0, np.nan, 0.0]}, "pf must be finite"),
        ({"p0": "abc"}, "p0 must be"),
        ({"vmax": None}, "vmax must be"),
        ({"vmax": -1.0}, "vmax must be > 0"),
        ({"amax": 0.0}, "amax must be > 0"),
        ({"jmax": [1.0, 2.0]}, r"jmax must be a scalar or have shape \(3,\)"),
        ({"jmax": np.inf}, "jmax must be finite"),
        ({"amax": [1.0, np.nan, 1.0]}, "amax must not be NaN"),
        ({"t0": None}, "t0 must be"),
        ({"t0": np.nan}, "t0 must be finite"),
        ({"vf": -5.0}, r"\|vf\[0\]\| = 5.0 exceeds vmax"),
        ({"v0": [0.0, 0.0]}, r"v0 must be a scalar or have shape \(3,\)"),
        ({"vf": "fast"}, "vf must be"),
        ({"sync": "fast"}, "sync must be one of"),
        ({"sync": None}, "sync must be one of"),
        ({"min_duration": -1.0}, "min_duration must be None or a finite number of seconds >= 0"),
        ({"min_duration": np.inf}, "min_duration must be None or a finite number"),
        ({"min_duration": "long"}, "min_duration must be None or a finite number"),
        ({"min_duration": [1.0, 2.0]}, "min_duration must be None or a finite number"),
        ({"a0": [0.0, np.nan, 0.0]}, "a0 must be finite"),
        ({"af": "x"}, "af must be"),
    ],
)
def test_bad_input_raises_value_error(kwargs, match):
    args = {"p0": [0.0, 0.0, 0.0], "pf": [1.0, -1.0, 0.5], "vmax": 1.0, "amax": 1.0, "jmax": 1.0}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        scurve(**args)




def check_accelerated(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af):
    check = check_motion(traj, start=(p0, v0, a0), target=(pf, vf, af), vmax=vmax, amax=amax, jmax=jmax,
                         state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)
    assert check.end_error[2] <= 1e-10 * check.scale[2], (check.end_error, check.scale)


@pytest.mark.parametrize("seed, sync, with_md", [(191, "time", False), (192, "time", True), (193, "phase", False)])
def test_boundary_accelerations_equal_ruckig(seed, sync, with_md):
    """a0, af != 0 on 1-6 axes (Ruckig-like, t0 up to 500 s, 1e6 limits): every motion checked, Ruckig's duration."""
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(40):
        n = int(rng.integers(1, 7))
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, t0 = draws.ruckig_like_accelerations(rng, n)
        md = float(rng.uniform(0, 20)) if with_md else None
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, min_duration=md, sync=sync)
        T = traj.info["duration"]
        assert md is None or T >= md * (1 - 1e-12)
        check_accelerated(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, a0, af, min_duration=md, sync=sync)
        if expected is not None:
            compared += 1
            assert T == pytest.approx(expected, rel=RTOL)
    assert compared >= 35


def test_boundary_accelerations_single_axis_is_ruckigs_motion():
    """One axis: the time-optimal profile, sample for sample Ruckig's."""
    rng = np.random.default_rng(194)
    for _ in range(40):
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, _ = draws.ruckig_like_accelerations(rng, 1)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, a0=a0, af=af)
        otg, inp, out = ruckig.Ruckig(1), ruckig.InputParameter(1), ruckig.Trajectory(1)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.current_acceleration, inp.target_acceleration = a0.tolist(), af.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        assert otg.calculate(inp, out) == ruckig.Result.Working
        assert traj.info["duration"] == pytest.approx(out.duration, rel=RTOL)
        t = np.linspace(0, out.duration, 30)
        theirs = np.array([out.at_time(x)[0] for x in t])
        scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
        np.testing.assert_allclose(traj(t), theirs, rtol=0, atol=1e-9 * scale)


def test_boundary_accelerations_scale_in_space_and_stretch_in_time():
    rng = np.random.default_rng(195)
    for k, c in ((1e-3, 1e2), (1e3, 1e-2), (7.0, 0.3)):
        p0, pf, vmax, amax, jmax, v0, vf, a0, af, _ = draws.ruckig_like_accelerations(rng, 3)
        base = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, a0=a0, af=af)
        scaled = scurve(k * p0, k * pf, k * vmax / c, k * amax / c**2, k * jmax / c**3, v0=k * v0 / c, vf=k * vf / c,
                        a0=k * a0 / c**2, af=k * af / c**2)
        assert scaled.duration == pytest.approx(c * base.duration, rel=1e-10)
        t = np.linspace(0.0, base.tf, 41)
        pscale = (np.abs(p0) + np.abs(pf) + vmax * base.tf).max()
        np.testing.assert_allclose(scaled(c * t) / k, base(t), rtol=0, atol=1e-9 * pscale)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"af": [0.0, -2.0, 0.0]}, r"\|af\[1\]\| = 2.0 exceeds amax\[1\]"),
        ({"vf": [0.0, 1.5, 0.0]}, r"\|vf\[1\]\| = 1.5 exceeds vmax\[1\]"),
        ({"vf": -0.9, "af": 0.9}, r"vf = -0.9 with acceleration 0.9 passes vmax"),
    ],
)
def test_targets_outside_the_limits_are_refused_by_name(kwargs, match):
    """A target state outside the limits (or one the motion could reach only from beyond vmax): a ValueError that
    says what and how to fix it (Ruckig refuses these too)."""
    with pytest.raises(ValueError, match=match):
        scurve([0.0, 0.0, 0.0], [1.0, -1.0, 0.5], 1.0, 1.0, 1.0, **kwargs)


def check_braked(traj, p0, pf, vmax, amax, jmax, v0, vf, a0, af):
    """A motion from a start outside the limits: start and end states and continuity (check_motion without limits),
    the jerk limit everywhere, and velocity and acceleration limits from the first breakpoint after each axis'
    brake where the motion is inside them (exact piece extrema)."""
    check = check_motion(traj, start=(p0, v0, a0), target=(pf, vf, af), jmax=jmax, state_rtol=1.0)
    assert check.ok, str(check)  # the jerk limit
    n = traj.n_axes
    vmax, amax = (np.broadcast_to(np.asarray(x, float), n) for x in (vmax, amax))
    # states and joints relative to the scales with the limits in them (check_motion's, had it been given them)
    scale = np.maximum(check.scale[:3], [0.0, vmax.max(), amax.max()])
    for err in (check.start_error, check.end_error, check.jumps):
        assert np.all(err <= [1e-8, 1e-8, 1e-10] * scale), (err, scale)
    b = traj.breakpoints
    C = np.array([seg.local for seg in traj.segments])
    w = np.diff(b)[:, None]
    c3, c2, c1 = C[..., 0], C[..., 1], C[..., 2]
    ve, ae = c1 + w * (2 * c2 + 3 * w * c3), 2 * c2 + 6 * w * c3
    with np.errstate(divide="ignore", invalid="ignore"):
        tv = np.where(c3 != 0, -c2 / (3 * c3), 0.0)
    vx = np.where((tv > 0) & (tv < w), c1 + tv * (2 * c2 + 3 * tv * c3), 0.0)
    vpk = np.maximum.reduce([np.abs(c1), np.abs(ve), np.abs(vx)])
    apk = np.maximum(np.abs(2 * c2), np.abs(ae))
    starts = b[:-1, None] - traj.t0
    brake = np.asarray(traj.info["brake_durations"])[None, :]
    inside = (np.abs(c1) <= vmax * (1 + 1e-12)) & (np.abs(2 * c2) <= amax * (1 + 1e-12)) & (starts >= brake - 1e-12)
    assert inside.any(axis=0).all()
    first = inside.argmax(axis=0)
    after = np.arange(len(C))[:, None] >= first[None, :]
    assert np.all(vpk[after] <= np.broadcast_to(vmax, vpk.shape)[after] * (1 + 1e-12))
    assert np.all(apk[after] <= np.broadcast_to(amax, apk.shape)[after] * (1 + 1e-12))


@pytest.mark.parametrize("seed, sync", [(196, "time"), (197, "none")])
def test_starts_outside_the_limits_brake_first_as_ruckig(seed, sync):
    """|v0| > vmax, |a0| > amax, or a start bound to pass vmax: Ruckig's brake, then the plan; Ruckig's duration."""
    rng = np.random.default_rng(seed)
    braked = 0
    for _ in range(40):
        n = int(rng.integers(1, 6))
        p0, pf, vmax, amax, jmax, _, vf, _, af, t0 = draws.ruckig_like_accelerations(rng, n)
        v0 = rng.normal(0, 0.8, n) * (1 + 3 * (rng.random(n) < 0.5))
        a0 = rng.normal(0, 0.8, n) * (1 + 3 * (rng.random(n) < 0.5))
        if sync == "none":
            af = np.zeros(n)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, a0=a0, af=af, sync=sync)
        braked += any(traj.info["brake_durations"])
        target = pf
        if sync == "none":
            target = pf + vf * (traj.info["duration"] - np.array(traj.info["axis_durations"]))
        check_braked(traj, p0, target, vmax, amax, jmax, v0, vf, a0, af)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, a0, af, sync=sync)
        if expected is not None and (sync != "none" or min(traj.info["axis_durations"]) > 0):
            assert traj.info["duration"] == pytest.approx(expected, rel=RTOL)
    assert braked >= 10


def test_sync_none_with_final_acceleration_goes_on_accelerating_or_says_why():
    """sync='none' with af != 0: after its own minimum an axis goes on at constant af (Ruckig's trajectory); where
    that would pass vmax before the slowest axis ends, a ValueError says so instead."""
    p0, pf, v0, vf = [0.0, 0.0], [0.1, 3.0], [0.0, 0.0], [0.2, 0.0]
    traj = scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=vf, af=[0.05, 0.0], sync="none")
    own = traj.info["axis_durations"]
    h = traj.info["duration"] - own[0]
    p, v, a = traj.evaluate(traj.tf)
    assert h > 0 and v[0] == pytest.approx(0.2 + 0.05 * h, rel=1e-9) and a[0] == pytest.approx(0.05, rel=1e-9)
    assert p[0] == pytest.approx(0.1 + 0.2 * h + 0.025 * h * h, rel=1e-9)
    with pytest.raises(ValueError, match="sync='none': axis 0 reaches its target"):
        scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=[0.9, 0.0], af=[0.3, 0.0], sync="none")


# --- the issue's reproducers, and problems drawn as Ruckig's test/test_target.cpp draws them ---

from armtraj.scurve import ruckig_duration as library_ruckig_duration  # noqa: E402

ISSUE_18 = [
    # ended in the wrong state (p misses by 2e-3, v by 1.8e-2): a breakpoint merged near t0 = 307 s lost a phase
    dict(p0=[0.16812888362093592, -0.04022826114845776, 0.2214969295554001, -3.8609334881414314, 0.17789207006234323],
         pf=[-0.03925621245448477, -0.06507225789534037, 0.2214969295554001, -4.7315873391132826, 0.06704710475611644],
         vmax=6.081063057527847, amax=0.1095826789972604, jmax=0.3331701863448556, t0=306.91156162193636,
         v0=[-6.081063057527847, -2.302922276926105, 0.0, 1.257417568977834, -1.672705477627798],
         vf=[1.8953066466058839, -2.302922276926105, 0.0, 1.257417568977834, -4.970379245724412]),
    # left the velocity limit by 1.2 %
    dict(p0=[-0.19988938170561377, 0.08653251510846517, -3.1446365013836055, 0.14311322310463515, 0.38136399634896506],
         pf=[0.19209798757202734, 0.010312717253159895, -3.1420528965318373, 0.3143198405276239, 0.9252062144503412],
         vmax=7.623330004681601, amax=0.43272313251609523, jmax=0.4289907925316832, t0=92.08472351097294,
         v0=[0.0, 0.0, -3.863447186556674, -0.3914627058918357, 1.8873683504534242],
         vf=[0.0, 1.2913948993059308, 0.0, 7.623330004681601, 4.813951731802956]),
    # position jumped by 2.1e-3 at t = 13.85
    dict(p0=[-3.3477525106360417, -2.208143847384827, -0.6834249116541248, 0.03614563436734555, 0.10610808452006253, -0.13176995441343609],
         pf=[-3.485743789640217, -2.208143847384827, -0.11306134574139637, 0.03618476155591895, 0.11625360938766431, -0.284478910697681],
         vmax=0.16578321299291685, amax=0.1792566199475353, jmax=0.2232662875123227, t0=9.65742651383778,
         v0=[0.0, 0.16578321299291685, 0.08165258288630843, 0.0, 0.0, 0.0],
         vf=[-0.16181699677268416, -0.1108598637782192, 0.0, 0.0, -0.03347656654406872, -0.10287088053528343]),
]


@pytest.mark.parametrize("k", range(len(ISSUE_18)))
def test_issue_18_reproducers_end_in_their_target_within_the_limits(k):
    args = ISSUE_18[k]
    traj = scurve(**args)
    assert traj.t0 == args["t0"]
    check_profile(traj, args["p0"], args["pf"], args["vmax"], args["amax"], args["jmax"], args["v0"], args["vf"])
    ref = {key: args[key] for key in ("p0", "pf", "vmax", "amax", "jmax", "v0", "vf")}
    assert traj.duration == pytest.approx(library_ruckig_duration(**ref), rel=RTOL)


def test_start_state_at_the_target_is_a_zero_length_motion():
    """p0 == pf and v0 == vf (the issue's IndexError): length zero, at the start state (Ruckig plans a 4 s loop)."""
    for t0 in (0.0, 2.5):
        traj = scurve([0.0, 1.0], [0.0, 1.0], 1.0, 1.0, 1.0, t0=t0, v0=[0.5, -0.25], vf=[0.5, -0.25])
        assert traj.t0 == traj.tf == t0 and traj.info["duration"] == 0.0 and traj.segments == ()
        p, v, a = traj.evaluate(t0)
        assert p.tolist() == [0.0, 1.0] and v.tolist() == [0.5, -0.25] and a.tolist() == [0.0, 0.0]
    # one axis at its target beside a moving one: it must leave and come back, as Ruckig's (a blocked interval)
    p0, pf, v0, vf = [0.0, 0.0], [0.0, 1.0], [0.5, 0.0], [0.5, 0.0]
    traj = scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=vf)
    assert traj.duration == pytest.approx(library_ruckig_duration(p0, pf, 1.0, 1.0, 1.0, v0, vf), rel=RTOL)
    check_profile(traj, p0, pf, 1.0, 1.0, 1.0, v0, vf)




def ruckig_or_none(*args, **kwargs):
    try:
        return library_ruckig_duration(*args, **kwargs)
    except ValueError:  # Ruckig's own step 1 fails on a few of the 1e6-limit problems
        return None


@pytest.mark.parametrize("seed, rest", [(181, False), (182, False), (183, True)])
def test_ruckig_like_problems_time_synchronised(seed, rest):
    """5-6 axes, boundary velocities (or rest to rest), time synchronised: every motion checked, durations Ruckig's.

    (The sweep this sample comes from, 1e4 problems: no failure; largest duration difference 4e-13 relative.)"""
    rng = np.random.default_rng(seed)
    compared = 0
    for _ in range(100):
        n = int(rng.integers(5, 7))
        p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, n, rest)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf)
        assert traj.t0 == t0
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf)
        if expected is not None:
            compared += 1
            assert traj.duration == pytest.approx(expected, rel=RTOL)
    assert compared >= 90


def test_min_duration_is_ruckigs_minimum_duration():
    """The motion takes at least min_duration: the earliest duration from it on that no axis has blocked."""
    rng = np.random.default_rng(184)
    longer = 0
    for _ in range(80):
        n = int(rng.integers(1, 7))
        p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, n, rest=rng.random() < 0.3)
        md = float(rng.uniform(0, 20))
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, min_duration=md)
        assert traj.duration >= md * (1 - 1e-12)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, min_duration=md)
        if expected is not None:
            assert traj.duration == pytest.approx(expected, rel=RTOL)
        longer += traj.duration > scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf).duration * (1 + 1e-9)
    assert longer > 40  # min_duration mostly matters
    # a still start at the target with a minimum duration: it stays there that long
    traj = scurve([1.0], [1.0], 1.0, 1.0, 1.0, min_duration=2.0)
    assert traj.duration == 2.0 and np.all(traj(np.linspace(0, 2, 9)) == 1.0)


def test_sync_none_each_axis_its_own_minimum_then_on_at_vf():
    """Each axis ends its profile at its own minimum time, then goes on at vf with zero acceleration, as Ruckig's
    trajectory does; the motion lasts as long as the slowest axis (Ruckig's duration)."""
    rng = np.random.default_rng(185)
    for _ in range(60):
        n = int(rng.integers(2, 7))
        p0, pf, vmax, amax, jmax, v0, vf, t0 = draws.ruckig_like(rng, n, rest=rng.random() < 0.3)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, sync="none")
        if traj.duration == 0.0:
            continue
        own = np.array(traj.info["axis_durations"])
        np.testing.assert_allclose(own, traj.info["axis_min_durations"], rtol=1e-12)
        assert traj.duration == pytest.approx(own.max(), rel=1e-12)
        for i in range(n):  # alone, each axis takes its own minimum time
            if own[i] > 0:
                alone = scurve(p0[i:i + 1], pf[i:i + 1], vmax[i], amax[i], jmax[i], v0=v0[i], vf=vf[i])
                assert own[i] == pytest.approx(alone.duration, rel=1e-12)
        check_profile(traj, p0, pf + vf * (traj.duration - own), vmax, amax, jmax, v0, vf)
        p_own = np.array([traj.evaluate(t0 + own[i])[0][i] for i in range(n)])
        scale = np.abs(p0) + np.abs(pf) + vmax * traj.duration
        assert np.all(np.abs(p_own - pf) <= 1e-8 * scale)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, sync="none")
        if expected is not None and own.min() > 0:  # (Ruckig plans a loop for an axis already at its target)
            assert traj.duration == pytest.approx(expected, rel=RTOL)


def test_sync_phase_is_a_straight_line_where_ruckig_has_one():
    """Collinear boundary states: the limiting axis' profile scaled on every axis where it keeps the limits (a
    straight line through p0 and pf), else time synchronisation; the duration is Ruckig's either way."""
    rng = np.random.default_rng(186)
    seen = set()
    for _ in range(80):
        n = int(rng.integers(2, 7))
        p0, pf, vmax, amax, jmax, _, _, t0 = draws.ruckig_like(rng, n)
        d = pf - p0
        reach = float(np.min(vmax / np.maximum(np.abs(d), 1e-300)))
        v0 = d * reach * rng.uniform(-0.9, 0.9) * (rng.random() < 0.7)
        vf = d * reach * rng.uniform(-0.9, 0.9) * (rng.random() < 0.7)
        traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, sync="phase")
        kind = traj.info["synchronization"]
        seen.add(kind)
        check_profile(traj, p0, pf, vmax, amax, jmax, v0, vf)
        expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, sync="phase")
        if expected is not None:
            assert traj.duration == pytest.approx(expected, rel=RTOL)
        if kind in ("phase", "straight line"):
            t = np.linspace(traj.t0, traj.tf, 31)
            i = int(np.argmax(np.abs(d)))
            s = (traj(t)[:, i] - p0[i]) / d[i]
            scale = (np.abs(p0) + np.abs(pf) + vmax * traj.duration).max()
            np.testing.assert_allclose(traj(t), p0 + np.outer(s, d), rtol=0, atol=1e-9 * scale)
    assert {"phase", "time"} <= seen, seen
    # not collinear: time synchronisation, as Ruckig
    traj = scurve([0.0, 0.0], [1.0, 1.0], 1.0, 1.0, 1.0, v0=[0.5, 0.0], sync="phase")
    assert traj.info["synchronization"] == "time"


@pytest.mark.parametrize("sync", ["time", "phase", "none"])
def test_modes_scale_in_space_and_stretch_in_time(sync):
    """p -> k p, t -> c t (limits scaled to match, min_duration stretched): the same motion, scaled."""
    rng = np.random.default_rng(187)
    for k, c in ((1e-3, 1e2), (1e3, 1e-2), (7.0, 0.3)):
        n = 4
        p0, pf, vmax, amax, jmax, v0, vf, _ = draws.ruckig_like(rng, n)
        md = float(rng.uniform(0, 10)) if sync == "time" else None
        base = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, min_duration=md, sync=sync)
        scaled = scurve(k * p0, k * pf, k * vmax / c, k * amax / c**2, k * jmax / c**3, v0=k * v0 / c, vf=k * vf / c,
                        min_duration=None if md is None else c * md, sync=sync)
        assert scaled.duration == pytest.approx(c * base.duration, rel=1e-12)
        t = np.linspace(0.0, base.tf, 41)
        pscale = (np.abs(p0) + np.abs(pf) + vmax * base.tf).max()
        np.testing.assert_allclose(scaled(c * t) / k, base(t), rtol=0, atol=1e-9 * pscale)


@settings(deadline=None, derandomize=True, max_examples=80)
@given(
    st.integers(1, 4),
    st.lists(st.floats(-10, 10), min_size=8, max_size=8),
    st.lists(st.floats(0.05, 1.0), min_size=8, max_size=8),
    st.lists(st.floats(0.1, 20), min_size=3, max_size=3),
    st.sampled_from(["time", "phase", "none"]),
    st.one_of(st.none(), st.floats(0, 30)),
    st.floats(-1e3, 1e3),
)
def test_any_problem_is_a_checked_motion_of_ruckigs_duration(n, pos, fractions, limits, sync, md, t0):
    """Property: whatever the boundary velocities (fractions of vmax, signs from the positions), the synchronisation
    and the minimum duration, the motion is checked and takes Ruckig's time (or is the zero-length motion)."""
    p0, pf = np.array(pos[:n]), np.array(pos[4:4 + n])
    vmax, amax, jmax = (np.full(n, x) for x in limits)
    v0 = vmax * np.array(fractions[:n]) * np.sign(pf - p0 + 0.5)
    vf = -vmax * np.array(fractions[4:4 + n]) * np.sign(p0 + 0.1)
    if sync == "none":
        md = None
    traj = scurve(p0, pf, vmax, amax, jmax, t0=t0, v0=v0, vf=vf, min_duration=md, sync=sync)
    T = traj.info["duration"]
    assert md is None or T >= md * (1 - 1e-12)
    if T == 0.0:
        assert np.allclose(p0, pf, rtol=1e-10, atol=0) and np.allclose(v0, vf, rtol=1e-10, atol=0)
        return
    target = pf + (vf * (T - np.array(traj.info["axis_durations"])) if sync == "none" else 0.0)
    check_profile(traj, p0, target, vmax, amax, jmax, v0, vf)
    expected = ruckig_or_none(p0, pf, vmax, amax, jmax, v0, vf, min_duration=md, sync=sync)
    if expected is not None and (sync != "none" or min(traj.info["axis_durations"]) > 0):
        assert T == pytest.approx(expected, rel=RTOL)


def test_ruckig_duration_adapter_takes_the_whole_interface():
    """The reference with scurve's arguments: the same durations where scurve plans; a0, af and a start beyond
    vmax go to Ruckig as they are (it brakes); a target beyond vmax is Ruckig's refusal, quoted."""
    p0, pf, v0, vf = [0.0, 0.5], [1.0, -1.0], [0.3, 0.0], [0.0, -0.2]
    for sync in ("time", "phase", "none"):
        ours = scurve(p0, pf, 1.0, 1.0, 1.0, v0=v0, vf=vf, sync=sync)
        assert library_ruckig_duration(p0, pf, 1.0, 1.0, 1.0, v0, vf, sync=sync) == pytest.approx(ours.duration, rel=RTOL)
        assert library_ruckig_duration(p0, pf, 1.0, 1.0, 1.0, v0, vf, synchronization=sync) == pytest.approx(
            ours.duration, rel=RTOL)
    assert library_ruckig_duration(p0, pf, 1.0, 1.0, 1.0, v0, vf, min_duration=9.0) == pytest.approx(9.0, rel=RTOL)
    with_acc = library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, a0=0.5, af=-0.2)
    assert with_acc > 0 and with_acc != pytest.approx(library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0))
    assert library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, v0=2.0) > 0  # Ruckig brakes into the limit first
    with pytest.raises(ValueError, match="exceeds its maximum velocity"):
        library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, vf=2.0)
    with pytest.raises(ValueError, match="sync must be one of"):
        library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, sync="fast")


def test_sync_phase_is_ruckigs_own_motion():
    """Where Ruckig keeps the straight line (phase synchronisation) so do we, and our motion is its motion, sample
    for sample. Where it falls back to time synchronisation we may still keep the line, at the same duration: where
    rounding alone breaks its collinearity test (2.2e-16 absolute; ours is 1e-12 relative), or where the limiting
    axis' profile it scales is another of the same duration (it may scale a UDUD profile)."""
    rng = np.random.default_rng(188)
    eps = np.finfo(float).eps
    agree = 0
    for _ in range(60):
        n = 3
        p0, d = rng.normal(0, 2, n), rng.normal(0, 2, n)
        pf = p0 + d
        vmax, amax, jmax = (rng.uniform(0.5, 4, n) for _ in range(3))
        reach = np.min(vmax / np.abs(d))
        v0, vf = d * reach * rng.uniform(-0.9, 0.9), d * reach * rng.uniform(-0.9, 0.9)
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, sync="phase")
        otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        inp.synchronization = ruckig.Synchronization.Phase
        assert otg.calculate(inp, out) == ruckig.Result.Working
        assert traj.info["duration"] == pytest.approx(out.duration, rel=RTOL)
        t = np.linspace(0, out.duration, 40)
        theirs = np.array([out.at_time(x)[0] for x in t])
        s = (theirs - p0) / d
        their_line = np.allclose(s, s[:, :1], rtol=0, atol=1e-9)
        our_line = traj.info["synchronization"] in ("phase", "straight line")
        ruckig_collinear = all(np.all(np.abs(x - x[0] / d[0] * d) <= eps) for x in (v0, vf))
        if their_line:
            assert our_line and ruckig_collinear
            agree += 1
            scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
            np.testing.assert_allclose(traj(t), theirs, rtol=0, atol=1e-12 * scale)
    assert agree >= 20


def test_sync_none_is_ruckigs_own_motion():
    """Without synchronisation each axis' motion is Ruckig's, sample for sample, including the constant-velocity
    motion at vf after an axis' own minimum time."""
    rng = np.random.default_rng(189)
    for _ in range(40):
        n = 3
        p0, pf = rng.normal(0, 2, n), rng.normal(0, 2, n)
        vmax, amax, jmax = (rng.uniform(0.5, 4, n) for _ in range(3))
        v0, vf = rng.uniform(-1, 1, n) * vmax, rng.uniform(-1, 1, n) * vmax
        traj = scurve(p0, pf, vmax, amax, jmax, v0=v0, vf=vf, sync="none")
        otg, inp, out = ruckig.Ruckig(n), ruckig.InputParameter(n), ruckig.Trajectory(n)
        inp.current_position, inp.target_position = p0.tolist(), pf.tolist()
        inp.current_velocity, inp.target_velocity = v0.tolist(), vf.tolist()
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = vmax.tolist(), amax.tolist(), jmax.tolist()
        inp.synchronization = ruckig.Synchronization.No
        assert otg.calculate(inp, out) == ruckig.Result.Working
        t = np.linspace(0, out.duration, 50)
        theirs = np.array([out.at_time(x)[:2] for x in t])  # (50, 2, n): p and v
        p, v, _ = traj.evaluate(t)
        scale = (np.abs(p0) + np.abs(pf) + vmax * out.duration).max()
        np.testing.assert_allclose(p, theirs[:, 0], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(v, theirs[:, 1], rtol=0, atol=1e-12 * vmax.max())


def test_scans_batched_give_the_scalar_profiles_floats():
    """The scans of armtraj.scurve.accel_step1 and accel_step2 integrate their grids in numpy batches; those must be the scalar profiles'
    floats exactly (the same brackets, so the same roots), at seeded random knots and cruise velocities."""
    from armtraj.scurve.accel_profiles import fastest_state_change, integrate, positions_after
    from armtraj.scurve.accel_step1 import three_ramps, three_ramps_np
    from armtraj.scurve.accel_step2 import cruise_scans

    rng = np.random.default_rng(211)
    for _ in range(100):
        A, J, V = 10.0 ** rng.uniform(-2, 2, 3)
        v0, vf = rng.uniform(-V, V, 2)
        a0, af = rng.uniform(-A, A, 2)
        D, T = rng.normal(0, V * 3), rng.uniform(0, 10)
        C = J * (vf - v0) + 0.5 * (a0 * a0 - af * af)
        fam, sgn, x = rng.integers(0, 3, 40).astype(float), rng.choice([-1.0, 1.0], 40), rng.uniform(-A, A, 40)
        p, none = positions_after(v0, a0, three_ramps_np(fam, x, sgn, C, v0, a0, vf, af, A, J))
        want = [integrate(0.0, v0, a0, three_ramps(int(f), float(xk), float(s), C, v0, a0, vf, af, A, J))[0]
                for f, xk, s in zip(fam, x, sgn)]
        assert not none.any() and p.tolist() == want
        xs, fs, _ = cruise_scans([(D, v0, a0, vf, af, V, A, J, T, [])])[0]
        for vc, f in zip(xs, fs):
            c1, c2 = fastest_state_change(v0, a0, vc, 0.0, A, J), fastest_state_change(vc, 0.0, vf, af, A, J)
            t4 = None if c1 is None or c2 is None else T - sum(t for _, t in c1) - sum(t for _, t in c2)
            if t4 is None or t4 < 0.0:
                assert f == 0.0
            else:
                assert f == integrate(0.0, v0, a0, c1 + [(0.0, t4)] + c2)[0] - D


@pytest.mark.parametrize("T", [*np.linspace(2.3, 2.7, 41), 2.4959903121676073])
def test_a_synchronised_duration_next_to_a_familys_feasible_edge(T):
    # make fuzz (scurve/scaled, axis 1 of a 4-axis problem): ending at af = -amax, some durations in [2.3, 2.7] s
    # (Ruckig's 2.49599 s among them) had step 2's root between the edge of a family's feasible range and the first
    # grid point inside it; every duration there now gets its profile, which ends in its target state
    P = dict(p0=[-5.006983715197776], pf=[-6.120918333001686], vmax=7.601856763790147, amax=1.627463874228414,
             jmax=3.611592162531275, v0=[-1.6866353493194852], vf=[0.06781878079973616], a0=[0.0],
             af=[-1.627463874228414])
    traj = scurve(**P, min_duration=T)
    assert traj.tf == pytest.approx(T, rel=1e-12)
    check = check_motion(traj, start=(P["p0"], P["v0"], P["a0"]), target=(P["pf"], P["vf"], P["af"]),
                         vmax=P["vmax"], amax=P["amax"], jmax=P["jmax"], state_rtol=1e-8, limit_rtol=1e-12)
    assert check.ok, str(check)
