"""The via-point derivations (armtraj.symbolic.via), substituted back into the motions they describe.

tests/lib/test_via_derived.py checks the printed closed forms and the lambdified copies; here each solved
expression is put back into what defines it: the end blend and the two-point blend, evaluated at seeded
(D, T_d, A), give a velocity profile whose numerically integrated area (numpy) is D at T_d; the blend
parabola meets its three conditions and passes the via point by ``miss``; scipy's clamped CubicSpline
velocities satisfy the knot row; the circle's derivatives are exact (d2 = -(C - c)) and match finite differences.
"""

import numpy as np
import pytest
import sympy as sp
from scipy.interpolate import CubicSpline

from armtraj.symbolic import via as symbolic_via

D, Td, A = symbolic_via.D, symbolic_via.Td, symbolic_via.A


def _seeded(seed, k=8, factor=4):
    """(D, T_d, A) with A above ``factor D / T_d^2``, distances over six decades (the result is unit-free)."""
    rng = np.random.default_rng(seed)
    d = rng.uniform(0.01, 3.0, k) * 10.0 ** rng.uniform(-3, 3, k)
    t = rng.uniform(0.1, 10.0, k)
    a = factor * d / t**2 * rng.uniform(1.05, 20.0, k)
    return zip(d, t, a)


def _area(t, v):
    return float(np.sum((v[1:] + v[:-1]) / 2 * np.diff(t)))


def test_end_blend_from_rest_covers_the_distance_in_the_segment_time():
    sol = symbolic_via.craig_end_blend()
    t1f = sp.lambdify((D, Td, A), sol["t_blend"])
    vf = sp.lambdify((D, Td, A), sol["velocity"])
    for d, t, a in _seeded(0, factor=2):
        t1 = t1f(d, t, a)
        assert 0 <= t1 <= t
        assert vf(d, t, a) == pytest.approx(a * t1, rel=1e-12)
        time = np.union1d(np.linspace(0, t, 20001), [t1])
        v = np.where(time < t1, a * time, a * t1)  # accelerate with A, then the line at A t_1
        assert _area(time, v) == pytest.approx(d, rel=1e-9)


def test_end_blend_velocity_rate_is_the_derivative_in_D_and_min_acceleration_is_the_real_limit():
    sol = symbolic_via.craig_end_blend()
    vf = sp.lambdify((D, Td, A), sol["velocity"])
    rate = sp.lambdify((D, Td, A), sol["velocity_rate"])
    for d, t, a in _seeded(1):
        h = 1e-6 * d
        assert rate(d, t, a) == pytest.approx((vf(d + h, t, a) - vf(d - h, t, a)) / (2 * h), rel=1e-6)
    amin = sol["min_acceleration"]
    assert sp.simplify((Td**2 - 2 * D / A).subs(A, amin)) == 0
    # just below it the blend time is not real, just above it it is
    below = sol["t_blend"].subs({D: 1, Td: 1, A: amin.subs({D: 1, Td: 1}) * sp.Rational(99, 100)})
    above = sol["t_blend"].subs({D: 1, Td: 1, A: amin.subs({D: 1, Td: 1}) * sp.Rational(101, 100)})
    assert not sp.N(below).is_real and sp.N(above).is_real
    assert sp.limit(sol["t_blend"], D, 0) == 0


def test_point_to_point_blend_solves_its_equation_and_its_trapezoid_covers_D():
    sol = symbolic_via.craig_point_to_point()
    eq = sol["equation"]
    assert sp.simplify(eq.lhs.subs(symbolic_via.tb, sol["t_blend"]) - eq.rhs) == 0
    assert sp.simplify((A**2 * Td**2 - 4 * A * D).subs(A, sol["min_acceleration"])) == 0
    tbf = sp.lambdify((D, Td, A), sol["t_blend"])
    for d, t, a in _seeded(2):
        tb = tbf(d, t, a)
        assert 0 <= tb <= t / 2
        time = np.union1d(np.linspace(0, t, 20001), [tb, t - tb])
        v = a * np.minimum(np.minimum(time, t - time), tb)  # up with A, cruise at A t_b, down with A
        assert _area(time, v) == pytest.approx(d, rel=1e-9)
        assert v[-1] == pytest.approx(0, abs=1e-12 * a * tb)


def test_blend_parabola_meets_its_conditions_and_misses_by_miss():
    sol = symbolic_via.blend_miss()
    blend, tau, tb = sol["blend"], symbolic_via.tau, symbolic_via.tb
    p, v_in, dv = sp.symbols("p v_in dv", real=True)
    assert blend.free_symbols <= {p, v_in, dv, tb, tau}
    rng = np.random.default_rng(3)
    f = sp.lambdify((p, v_in, dv, tb, tau), blend)
    fd = sp.lambdify((p, v_in, dv, tb, tau), blend.diff(tau))
    fdd = sp.lambdify((p, v_in, dv, tb, tau), blend.diff(tau, 2))
    miss = sp.lambdify((dv, tb), sol["miss"])
    for pv, vi, dvv, tbv in rng.normal(size=(8, 4)) * [1, 2, 2, 1] + [0, 0, 0, 3]:
        tbv = abs(tbv)
        s = -tbv / 2
        assert f(pv, vi, dvv, tbv, s) == pytest.approx(pv + vi * s, rel=1e-12, abs=1e-12)
        assert fd(pv, vi, dvv, tbv, s) == pytest.approx(vi, rel=1e-12, abs=1e-12)
        assert fd(pv, vi, dvv, tbv, -s) == pytest.approx(vi + dvv, rel=1e-12, abs=1e-12)
        assert f(pv, vi, dvv, tbv, -s) == pytest.approx(pv + (vi + dvv) * -s, rel=1e-12, abs=1e-12)
        assert fdd(pv, vi, dvv, tbv, 0.0) == pytest.approx(dvv / tbv, rel=1e-12)  # constant acceleration dv / t_b
        assert f(pv, vi, dvv, tbv, 0.0) - pv == pytest.approx(miss(dvv, tbv), rel=1e-9, abs=1e-12)
    a_v = 2.5
    mo = sp.lambdify((dv, A), sol["miss_of_acceleration"])
    for dvv in (-1.3, 0.4, 2.0):
        assert mo(dvv, a_v) == pytest.approx(miss(dvv, abs(dvv) / a_v), rel=1e-12)


def test_scipy_clamped_spline_satisfies_the_knot_row():
    sol = symbolic_via.spline_knot_condition()
    syms = sol["symbols"]
    row = sp.lambdify(syms, sum(c * v for c, v in zip(sol["coefficients"], syms[5:])) - sol["rhs"])
    rng = np.random.default_rng(4)
    for _ in range(5):
        t = np.cumsum(rng.uniform(0.2, 3.0, 6)) * 10.0 ** rng.uniform(-2, 2)
        y = rng.normal(size=6)
        cs = CubicSpline(t, y, bc_type=((1, rng.normal()), (1, rng.normal())))
        v = cs(t, 1)
        h = np.diff(t)
        for k in range(1, 5):
            residual = row(h[k - 1], h[k], y[k - 1], y[k], y[k + 1], v[k - 1], v[k], v[k + 1])
            scale = (h[k - 1] + h[k]) * np.abs(v[k - 1 : k + 2]).max()
            assert abs(residual) <= 1e-10 * scale
        # and a wrong velocity breaks it
        assert abs(row(h[0], h[1], y[0], y[1], y[2], v[0], v[1] + 1, v[2])) > 1e-3


def test_the_spline_equation_is_acceleration_continuity_of_two_cubics():
    sol = symbolic_via.spline_knot_condition()
    h0, h1, pp, pk, pn, vp, vk, vn = sol["symbols"]
    lhs_minus_rhs = sol["equation"].lhs - sol["equation"].rhs
    row = sum(c * v for c, v in zip(sol["coefficients"], (vp, vk, vn))) - sol["rhs"]
    assert sp.simplify(lhs_minus_rhs * h0 * h1 / 2 - row) == 0


def test_circle_derivatives_are_exact_and_match_finite_differences():
    sol = symbolic_via.circle_curve()
    theta, r, cx, cy, cz = sol["symbols"]
    C, d1, d2 = sol["curve"], sol["d1"], sol["d2"]
    centre = sp.Matrix([cx, cy, cz])
    assert sp.simplify((C - centre).dot(C - centre) - r**2) == 0
    assert sp.simplify(d1.dot(C - centre)) == 0
    assert sp.simplify(d2 + (C - centre)) == sp.zeros(3, 1)
    args = (theta, r, cx, cy, cz)
    fC, f1, f2 = (sp.lambdify(args, m) for m in (C, d1, d2))
    rng = np.random.default_rng(5)
    for th, rv, *c in rng.uniform([-np.pi, 0.01, -1, -1, -1], [np.pi, 2, 1, 1, 1], size=(6, 5)):
        h = 1e-5
        num1 = (np.asarray(fC(th + h, rv, *c)) - np.asarray(fC(th - h, rv, *c))) / (2 * h)
        num2 = (np.asarray(f1(th + h, rv, *c)) - np.asarray(f1(th - h, rv, *c))) / (2 * h)
        np.testing.assert_allclose(np.asarray(f1(th, rv, *c), float), num1, rtol=1e-8, atol=1e-9 * rv)
        np.testing.assert_allclose(np.asarray(f2(th, rv, *c), float), num2, rtol=1e-8, atol=1e-9 * rv)
