"""armtraj.scurve (the package's scurve and ruckig_duration) end to end: problems drawn as Ruckig's tests draw them,
scaled and shifted, the issue's reproducers, and properties on any problem, against Ruckig.

Every profile is checked between samples too: on each cubic piece the velocity is a quadratic, the acceleration a
line and the jerk a constant, so their extrema follow from the segment coefficients in closed form
(tests/lib/scurve_checks.py). The steps have their own modules, each tested in tests/lib/test_scurve_<module>.py.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from armtraj.scurve import ruckig_duration as library_ruckig_duration
from armtraj.scurve import scurve

ruckig = pytest.importorskip("ruckig")

import scurve_checks as checks  # tests/lib is on pytest's pythonpath (pyproject.toml)

draws = checks.draws
RTOL = checks.RTOL
ruckig_duration = checks.ruckig_duration
check_profile = checks.check_profile
ruckig_or_none = checks.ruckig_or_none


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


@pytest.mark.parametrize("bad", [np.array([1.0, 2.0]), np.array(["time", "phase"]), ["time"], 1, True, None, "Time"])
def test_sync_that_is_no_mode_is_refused_naming_sync_and_the_modes(bad):
    """An array (numpy's ambiguous truth value before), a list, a number or a misspelling: a ValueError naming
    sync and listing the three modes, from scurve and from ruckig_duration (both names of the argument)."""
    listing = r"must be one of \('time', 'phase', 'none'\)"
    with pytest.raises(ValueError, match=r"^sync " + listing):
        scurve([0.0, 1.0], [1.0, -1.0], 1.0, 1.0, 1.0, sync=bad)
    with pytest.raises(ValueError, match=r"^sync " + listing):
        library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, sync=bad)
    if bad is not None:  # synchronization=None: not given, sync is read
        with pytest.raises(ValueError, match=r"^synchronization " + listing):
            library_ruckig_duration([0.0], [1.0], 1.0, 1.0, 1.0, synchronization=bad)


def test_sync_as_a_numpy_string_is_the_mode():
    p0, pf = [0.0, 1.0], [1.0, -1.0]
    for mode in ("time", "phase", "none"):
        ours = scurve(p0, pf, 1.0, 1.0, 1.0, sync=np.str_(mode))
        plain = scurve(p0, pf, 1.0, 1.0, 1.0, sync=mode)
        assert ours.duration == plain.duration and ours.info["synchronization"] == plain.info["synchronization"]
        t = np.linspace(ours.t0, ours.tf, 51)
        np.testing.assert_array_equal(ours(t), plain(t))
