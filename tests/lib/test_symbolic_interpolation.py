"""armtraj.symbolic.interpolation: the paper's constraint tables solved exactly, checked by substitution and
against the textbook closed forms (Spong et al. 2006, Ch. 5), and the numeric maps equal to the generators."""

import numpy as np
import pytest
import sympy as sp

import armtraj
from armtraj.symbolic import interpolation as I

t = I.t


def is_zero(expr) -> bool:
    """Exactly zero: rational expressions cancel; the square roots of the minimum-time forms need simplify."""
    return sp.cancel(sp.together(expr)) == 0 or sp.simplify(expr) == 0


def _poly_from(coeffs_high_first):
    return sum(c * t ** (len(coeffs_high_first) - 1 - k) for k, c in enumerate(coeffs_high_first))


@pytest.mark.parametrize("kind", ["cubic", "quintic"])
def test_the_solved_polynomial_meets_every_row_of_its_table(kind):
    constraints, solution = {"cubic": (I.cubic_constraints, I.cubic_solution),
                             "quintic": (I.quintic_constraints, I.quintic_solution)}[kind]
    f_generic, c, eqs = constraints()
    assert len(eqs) == len(c) == {"cubic": 4, "quintic": 6}[kind]
    coeffs = solution()
    f = _poly_from(coeffs)
    subs = {ci: coeffs[len(c) - 1 - k] for k, ci in enumerate(c)}
    for eq in eqs:
        assert is_zero(eq.lhs.subs(subs) - eq.rhs)
    assert is_zero(f_generic.subs(subs) - f)


def test_the_rest_to_rest_cubic_is_spongs_closed_form():
    # Spong eq. 5.4 with t_s = 0, v_s = v_f = 0: q(t) = p_s + 3 d t^2 / T^2 - 2 d t^3 / T^3, d = p_f - p_s
    c3, c2, c1, c0 = (c.subs({I.t0: 0, I.v0: 0, I.vf: 0}) for c in I.cubic_solution())
    d, T = I.pf - I.p0, I.tf
    assert is_zero(c3 + 2 * d / T**3) and is_zero(c2 - 3 * d / T**2) and c1 == 0 and is_zero(c0 - I.p0)


def test_the_lspb_pieces_meet_with_matching_velocities():
    sol = I.lspb_solution()
    b1, lin, b2 = (_poly_from(sol[k]) for k in ("blend1", "linear", "blend2"))
    ta, tb_end = I.t0 + I.tb, I.tf - I.tb
    on = {I.tb: sol["t_b"]}  # t_b from V: the linear piece reaches the second blend
    for f, g, at in ((b1, lin, ta), (lin, b2, tb_end)):
        assert is_zero((f - g).subs(t, at).subs(on))
        assert is_zero((f.diff(t) - g.diff(t)).subs(t, at).subs(on))
    assert is_zero(b1.subs(t, I.t0) - I.p0) and is_zero(b2.subs(t, I.tf) - I.pf)
    assert b1.diff(t).subs(t, I.t0) == 0 and is_zero(b2.diff(t).subs(t, I.tf))
    assert is_zero(lin.diff(t) - I.V)
    # t_b and V are one relation solved both ways
    assert is_zero(sol["V"].subs(I.tb, sol["t_b"]) - I.V)


def test_the_minimum_time_lspb_switches_where_both_profiles_agree():
    sol = I.minimum_time_solution()
    vm, am = I.vmax_sym, I.amax_sym
    at_switch = {I.pf: I.p0 + sol["switch"]}
    assert is_zero((sol["trapezoidal"]["t_f"] - sol["triangular"]["t_f"]).subs(at_switch))
    assert is_zero((sol["trapezoidal"]["t_b"] - sol["triangular"]["t_b"]).subs(at_switch))
    assert is_zero(sol["trapezoidal"]["t_b"] - vm / am)


@pytest.mark.parametrize("seed", range(3))
def test_the_numeric_maps_give_the_generators_coefficients(seed):
    rng = np.random.default_rng(seed)
    T = float(rng.uniform(0.5, 5.0))
    for kind, n in (("cubic", 4), ("quintic", 6)):
        M, b = I.boundary_map(kind)
        values = rng.normal(size=n)
        coeffs = np.array(M.subs(I.T, T).evalf(), dtype=float) @ values
        if kind == "cubic":
            traj = armtraj.cubic([values[0]], [values[1]], T, v0=[values[2]], vf=[values[3]])
        else:
            traj = armtraj.quintic([values[0]], [values[1]], T, v0=[values[2]], vf=[values[3]],
                                   a0=[values[4]], af=[values[5]])
        tau = np.linspace(0.0, T, 7)
        np.testing.assert_allclose(np.polyval(coeffs, tau), traj(tau)[:, 0], rtol=1e-12, atol=1e-12)
    # LSPB: the three local pieces at a seeded (T, t_b) trace the rest-to-rest LSPB of that blend time
    p0, pf = rng.normal(size=2)
    tb = T * float(rng.uniform(0.1, 0.45))
    M9 = np.array(I.lspb_local_map().subs({I.T: T, I.tb: tb}).evalf(), dtype=float) @ [p0, pf]
    traj = armtraj.lspb_with_blend([p0], [pf], T, tb)
    for k, start in enumerate((0.0, tb, T - tb)):
        tau = np.linspace(0.0, tb if k != 1 else T - 2 * tb, 5)
        np.testing.assert_allclose(np.polyval(M9[3 * k:3 * k + 3], tau), traj(start + tau)[:, 0],
                                   rtol=1e-12, atol=1e-12 * max(abs(p0), abs(pf)))


@pytest.mark.parametrize("n_waypoints", [0, 1, 2])
def test_the_waypoint_polynomial_system_interpolates_its_waypoints(n_waypoints):
    A, b, sw, pw, T, vs, ve = I.polynomial_through_constraints(n_waypoints)
    deg = n_waypoints + 3
    assert A.shape == (deg + 1, deg + 1)
    rng = np.random.default_rng(n_waypoints)
    values = {s: v for s, v in zip(sw, np.sort(rng.uniform(0.1, 0.9, n_waypoints)))}
    values |= {p: v for p, v in zip(pw, rng.normal(size=len(pw)))} | {T: 2.0, vs: 0.3, ve: -0.4}
    c = np.linalg.solve(np.array(A.subs(values), dtype=float), np.array(b.subs(values), dtype=float)[:, 0])
    poly = np.polynomial.Polynomial(c)
    s_all = [0.0] + [values[s] for s in sw] + [1.0]
    np.testing.assert_allclose(poly(s_all), [values[p] for p in pw], atol=1e-12)
    np.testing.assert_allclose(poly.deriv()([0.0, 1.0]), [0.3 * 2.0, -0.4 * 2.0], atol=1e-12)
    with pytest.raises(ValueError, match="n_waypoints must be >= 0"):
        I.polynomial_through_constraints(-1)


def test_boundary_map_refuses_an_unknown_kind():
    with pytest.raises(ValueError, match="kind must be 'cubic' or 'quintic'"):
        I.boundary_map("septic")
