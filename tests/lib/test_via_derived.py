"""armtraj.via.derived: the via planners' lambdified derivations (armtraj.symbolic.via), against SymPy."""

import sympy as sp

from armtraj.symbolic import via as SV


def test_blend_miss_derivation():
    sol = SV.blend_miss()
    dv, tb, A = sp.Symbol("dv", real=True), SV.tb, SV.A
    assert sp.simplify(sol["miss"] - dv * tb / 8) == 0
    assert sol["end_gap"] == 0  # the blend joins the outgoing line with its velocity... and position
    assert sp.simplify(sol["miss_of_acceleration"] - dv * sp.Abs(dv) / (8 * A)) == 0


def test_craig_end_blend_is_craigs_eq_7_25():
    sol = SV.craig_end_blend()
    assert sp.simplify(sol["t_blend"] - (SV.Td - sp.sqrt(SV.Td**2 - 2 * SV.D / SV.A))) == 0
    # the constraint it solves holds
    assert sp.simplify(sol["equation"].lhs.subs(sp.Symbol("t_1", nonnegative=True), sol["t_blend"]) - SV.D) == 0


def test_spline_knot_condition_is_the_textbook_tridiagonal_row():
    sol = SV.spline_knot_condition()
    h0, h1, pp, pk, pn = sol["symbols"][:5]
    assert sol["coefficients"] == (h1, 2 * (h0 + h1), h0)
    assert sp.simplify(sol["rhs"] - 3 * (h1 / h0 * (pk - pp) + h0 / h1 * (pn - pk))) == 0
