"""The double-S derivations (armtraj.symbolic.scurve), put back into the motions they describe.

tests/lib/test_scurve_functions.py checks the lambdified copies against ``subs``; here the derivations
themselves: ``integrate_phases`` equals scipy's ODE integration of piecewise-constant jerk; each velocity
change, evaluated at seeded limits, ends at zero acceleration with the velocity changed by d_v, within the
acceleration limit, over its stated distance; every rest-to-rest case ends at rest at D within the limits,
and its duration is Ruckig's (a reference implementation) where the case applies; ``change_in_root`` is
``velocity_change`` in r = sqrt(d_v), r_J = sqrt(J); the peak family's duration and distance are those of
the integrated profile, its derivatives finite differences; the slowed change fills its duration.
"""

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from armtraj.symbolic import scurve as symbolic_scurve

S = symbolic_scurve
_tj, _tc, _dv = sp.Symbol("t_j", nonnegative=True), sp.Symbol("t_c", nonnegative=True), sp.Symbol("Delta_v", positive=True)


def _ode(p, v, a, phases):
    """(p, v, a) after the phases, by scipy's RK integration of p' = v, v' = a, a' = j."""
    y = np.array([p, v, a], float)
    for j, dur in phases:
        if dur > 0:
            y = solve_ivp(lambda t, y: [y[1], y[2], j], (0, dur), y, rtol=1e-12, atol=1e-14).y[:, -1]
    return y


def _num(phases_expr, subs):
    return [(float(sp.sympify(j).subs(subs)), float(sp.sympify(d).subs(subs))) for j, d in phases_expr]


def _peak_acc(a0, phases):
    """Largest |a| along the phases (a is piecewise linear, so at the phase ends)."""
    a, out = a0, abs(a0)
    for j, dur in phases:
        a += j * dur
        out = max(out, abs(a))
    return out


def test_integrate_phases_is_the_ode_solution():
    rng = np.random.default_rng(0)
    for _ in range(5):
        p, v, a = rng.normal(size=3)
        phases = [(rng.normal() * 3, rng.uniform(0, 1)) for _ in range(4)]
        got = [float(e) for e in S.integrate_phases(p, v, a, phases)]
        np.testing.assert_allclose(got, _ode(p, v, a, phases), rtol=1e-9, atol=1e-11)
    # exact in symbols: the derivative of p is v, of v is a (one phase of symbolic length)
    t, j = sp.symbols("t j")
    p, v, a = S.integrate_phases(S.x, S.va, S.A, [(j, t)])
    assert sp.expand(sp.diff(p, t) - v) == 0 and sp.expand(sp.diff(v, t) - a) == 0 and sp.diff(a, t) == j


def _limits(rng):
    """Seeded (J, A, V) over several decades: the results must not depend on the units."""
    scale = 10.0 ** rng.uniform(-2, 2)
    return rng.uniform(1, 50) * scale, rng.uniform(0.5, 5) * scale, rng.uniform(0.2, 3) * scale


def test_velocity_change_reaches_its_velocity_at_rest_acceleration_within_the_limit():
    sol = S.velocity_change()
    rng = np.random.default_rng(1)
    for _ in range(8):
        Jv, Av, _ = _limits(rng)
        switch = float(sol["switch"].subs({S.A: Av, S.J: Jv}))
        assert switch == pytest.approx(Av**2 / Jv, rel=1e-12)
        for case, dvv in (("trapezoidal", switch * rng.uniform(1, 5)), ("triangular", switch * rng.uniform(0.01, 1))):
            va = rng.normal() * Av
            subs = {S.A: Av, S.J: Jv, _dv: dvv, S.va: va}
            tj, tc, T = (float(sol[case][k].subs(subs)) for k in ("t_j", "t_c", "T"))
            assert tj >= 0 and tc >= 0 and T == pytest.approx(2 * tj + tc, rel=1e-12)
            phases = [(Jv, tj), (0, tc), (-Jv, tj)]
            p, v, a = _ode(0, va, 0, phases)
            assert a == pytest.approx(0, abs=1e-9 * Av)
            assert v == pytest.approx(va + dvv, rel=1e-9, abs=1e-9 * dvv)
            assert _peak_acc(0, phases) <= Av * (1 + 1e-12)
            if case == "trapezoidal":
                assert _peak_acc(0, phases) == pytest.approx(Av, rel=1e-12)
            dist = float(sol["distance"].subs({_tj: tj, _tc: tc, S.va: va, S.J: Jv}))
            assert dist == pytest.approx(p, rel=1e-8, abs=1e-9 * abs(va * T))
            assert dist == pytest.approx((2 * va + dvv) / 2 * T, rel=1e-9, abs=1e-9 * abs(va * T))


def _rest_case(rng, case):
    """Seeded (J, A, V, D) inside the region of a rest-to-rest case."""
    sol = S.rest_to_rest()
    while True:
        Jv, Av, Vv = _limits(rng)
        sub = {S.J: Jv, S.A: Av, S.V: Vv}
        reaches_a = Vv * Jv >= Av**2
        Dv = float((sol["D_v"] if reaches_a else sol["D_v_tri"]).subs(sub))
        Da = float(sol["D_a"].subs(sub))
        if case == "va" and reaches_a:
            return Jv, Av, Vv, Dv * rng.uniform(1.01, 5)
        if case == "v" and not reaches_a:
            return Jv, Av, Vv, Dv * rng.uniform(1.01, 5)
        if case == "a" and reaches_a and Da < Dv:
            return Jv, Av, Vv, rng.uniform(Da, Dv)
        if case == "none" and Da < Dv:
            return Jv, Av, Vv, Da * rng.uniform(0.05, 0.99)


@pytest.mark.parametrize("case", ["va", "v", "a", "none"])
def test_rest_to_rest_ends_at_rest_within_the_limits_in_ruckigs_time(case):
    ruckig = pytest.importorskip("ruckig")
    sol = S.rest_to_rest()[case]
    rng = np.random.default_rng({"va": 2, "v": 3, "a": 4, "none": 5}[case])
    for _ in range(3):
        Jv, Av, Vv, Dv = _rest_case(rng, case)
        sub = {S.J: Jv, S.A: Av, S.V: Vv, S.D: Dv}
        tj, tc, tv, T = (float(sol[k].subs(sub)) for k in ("t_j", "t_c", "t_v", "T"))
        assert min(tj, tc, tv) >= 0 and T == pytest.approx(4 * tj + 2 * tc + tv, rel=1e-12)
        phases = [(Jv, tj), (0, tc), (-Jv, tj), (0, tv), (-Jv, tj), (0, tc), (Jv, tj)]
        p, v, a = _ode(0, 0, 0, phases)
        assert p == pytest.approx(Dv, rel=1e-8)
        assert abs(v) <= 1e-8 * Vv and abs(a) <= 1e-8 * Av
        assert _peak_acc(0, phases) <= Av * (1 + 1e-12)
        assert _ode(0, 0, 0, phases[:3])[1] <= Vv * (1 + 1e-9)  # the cruise (peak) velocity
        inp = ruckig.InputParameter(1)
        inp.current_position, inp.target_position = [0.0], [Dv]
        inp.current_velocity = inp.current_acceleration = inp.target_velocity = inp.target_acceleration = [0.0]
        inp.max_velocity, inp.max_acceleration, inp.max_jerk = [Vv], [Av], [Jv]
        traj = ruckig.Trajectory(1)
        assert ruckig.Ruckig(1).calculate(inp, traj) == ruckig.Result.Working
        assert T == pytest.approx(traj.duration, rel=1e-8)


def test_change_in_root_is_velocity_change_in_square_roots():
    vc, ch = S.velocity_change(), S.change_in_root()
    rng = np.random.default_rng(6)
    for rv, rjv, Av, va in rng.uniform([0.01, 0.5, 0.2, -2], [3, 5, 4, 2], size=(6, 4)):
        for case in ("triangular", "trapezoidal"):
            new = {S.r: rv, S.rJ: rjv, S.A: Av, S.va: va}
            old = {_dv: rv**2, S.J: rjv**2, S.A: Av, S.va: va}
            for k in ("t_j", "t_c", "T"):
                assert float(ch[case][k].subs(new)) == pytest.approx(float(vc[case][k].subs(old)), rel=1e-12, abs=1e-15)
            tj, tc = float(vc[case]["t_j"].subs(old)), float(vc[case]["t_c"].subs(old))
            want = float(vc["distance"].subs({_tj: tj, _tc: tc, S.va: va, S.J: rjv**2}))
            assert float(ch[case]["distance"].subs(new)) == pytest.approx(want, rel=1e-10, abs=1e-12)


def _family_point(rng, small, large):
    """Seeded (A, r_J, m, d_v, s) with the two changes in the named cases (switch A^2 / J)."""
    while True:
        Av, rjv = rng.uniform(0.5, 3), rng.uniform(0.5, 3)
        sw = Av**2 / rjv**2
        s2, dvv = rng.uniform(0.01, 3) * sw, rng.uniform(0.01, 3) * sw
        if (s2 >= sw) == (small == "trapezoidal") and (s2 + dvv >= sw) == (large == "trapezoidal"):
            return Av, rjv, rng.normal(), dvv, np.sqrt(s2)


@pytest.mark.parametrize("small, large", S.CASES)
def test_peak_family_is_the_integrated_peak_profile(small, large):
    fam = S.peak_family()[small, large]
    vc = S.velocity_change()
    rng = np.random.default_rng(10 + S.CASES.index((small, large)))
    for _ in range(3):
        Av, rjv, mv, dvv, sv = _family_point(rng, small, large)
        Qv = np.sqrt(sv**2 + dvv)
        Tv = rng.uniform(1.0, 2.0)
        sub = {S.A: Av, S.rJ: rjv, S.m: mv, S.dv: dvv, S.s: sv, S.Q: Qv, S.R: sv / Qv, S.T: Tv}
        Jv = rjv**2
        # up from m - d_v to x = m + s^2 (the large change), then down to m (the small one, mirrored in time)
        up = {k: float(vc[large][k].subs({_dv: Qv**2, S.A: Av, S.J: Jv})) for k in ("t_j", "t_c")}
        dn = {k: float(vc[small][k].subs({_dv: sv**2, S.A: Av, S.J: Jv})) for k in ("t_j", "t_c")}
        phases = [(Jv, up["t_j"]), (0, up["t_c"]), (-Jv, up["t_j"]), (-Jv, dn["t_j"]), (0, dn["t_c"]), (Jv, dn["t_j"])]
        p, v, a = _ode(0, mv - dvv, 0, phases)
        assert v == pytest.approx(mv, abs=1e-9 * (abs(mv) + dvv)) and abs(a) <= 1e-9 * Av
        tau = sum(d for _, d in phases)
        assert float(fam["tau"].subs(sub)) == pytest.approx(tau, rel=1e-10)
        assert float(fam["g"].subs(sub)) == pytest.approx(p, rel=1e-8, abs=1e-9 * tau * (abs(mv) + dvv))
        cruise = Tv - tau
        assert float(fam["h"].subs(sub)) == pytest.approx(p + (mv + sv**2) * cruise, rel=1e-8, abs=1e-9 * Tv * (abs(mv) + dvv))
        # the derivatives in s (with Q = sqrt(s^2 + d_v))
        h = 1e-6 * sv
        for name in ("tau", "g", "h"):
            f = lambda x: float(fam[name].subs({**sub, S.s: x, S.Q: np.sqrt(x**2 + dvv)}))
            num = (f(sv + h) - f(sv - h)) / (2 * h)
            assert float(fam["d" + name].subs(sub)) == pytest.approx(num, rel=1e-5, abs=1e-7 * abs(f(sv)) / sv)


def test_peak_family_s_of_T_uses_up_the_duration():
    fam = S.peak_family()
    rng = np.random.default_rng(8)
    for small, large in S.CASES[1:]:
        for _ in range(3):
            Av, rjv, _, dvv, sv = _family_point(rng, small, large)
            tau = float(fam[small, large]["tau"].subs({S.A: Av, S.rJ: rjv, S.dv: dvv, S.s: sv, S.Q: np.sqrt(sv**2 + dvv)}))
            root = float(fam[small, large]["s_of_T"].subs({S.A: Av, S.rJ: rjv, S.dv: dvv, S.T: tau}))
            assert root == pytest.approx(sv, rel=1e-8)


def test_slowed_change_fills_its_duration_below_the_fastest_plateau():
    sol = S.slowed_change()
    rng = np.random.default_rng(9)
    for _ in range(6):
        rjv, dvv = rng.uniform(0.5, 3), rng.uniform(0.1, 3)
        Jv = rjv**2
        fastest = 2 * np.sqrt(dvv / Jv)  # the triangular change's duration
        tauv = fastest * rng.uniform(1.01, 4)
        sub = {S.rJ: rjv, S.dv: dvv, S.tau: tauv}
        al, tj, tc = (float(sol[k].subs(sub)) for k in ("alpha", "t_j", "t_c"))
        assert 0 < al <= np.sqrt(Jv * dvv) * (1 + 1e-12) and tc >= 0
        assert tj == pytest.approx(al / Jv, rel=1e-12)
        va = rng.normal()
        phases = [(Jv, tj), (0, tc), (-Jv, tj)]
        p, v, a = _ode(0, va, 0, phases)
        assert 2 * tj + tc == pytest.approx(tauv, rel=1e-12)
        assert v == pytest.approx(va + dvv, rel=1e-9) and abs(a) <= 1e-9 * al
        assert _peak_acc(0, phases) == pytest.approx(al, rel=1e-12)
        # a cruise at the higher (resp. lower) velocity m for the rest of T covers D
        mv, Tv = va + dvv, tauv * rng.uniform(1.1, 3)
        for name, cruise_v in (("tau_high", mv), ("tau_low", va)):
            Dv = p + cruise_v * (Tv - tauv)
            got = float(sol[name].subs({S.m: mv, S.dv: dvv, S.T: Tv, S.D: Dv}))
            assert got == pytest.approx(tauv, rel=1e-9)
