"""SymPy interpolation: the constraint tables of the paper's polynomials and LSPB (Sec. IV, VI-A), solved.

Nothing here is numeric; :mod:`armtraj.generators` and :mod:`armtraj.via`
lambdify what these return.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

__all__ = [
    "cubic_constraints",
    "cubic_solution",
    "quintic_constraints",
    "quintic_solution",
    "lspb_solution",
    "polynomial_through_constraints",
]

t = sp.Symbol("t", real=True)


t0, tf, p0, pf, v0, vf, a0, af = sp.symbols("t_s t_f p_s p_f v_s v_f a_s a_f", real=True)


def _poly(coeffs):
    """Polynomial in absolute time ``t`` with ``coeffs`` lowest power first."""
    return sum(c * t**k for k, c in enumerate(coeffs))


def cubic_constraints():
    """The paper's cubic constraint table: f(t_s)=p_s, f(t_f)=p_f, f'(t_s)=v_s, f'(t_f)=v_f.

    Returns ``(f, coeffs, equations)``: the generic cubic, its unknown
    coefficients ``c_0..c_3`` and the four equations.
    """
    c = sp.symbols("c0:4")
    f = _poly(c)
    eqs = [
        sp.Eq(f.subs(t, t0), p0),
        sp.Eq(f.subs(t, tf), pf),
        sp.Eq(f.diff(t).subs(t, t0), v0),
        sp.Eq(f.diff(t).subs(t, tf), vf),
    ]
    return f, c, eqs


@lru_cache(maxsize=None)
def cubic_solution() -> tuple[sp.Expr, ...]:
    """Cubic coefficients ``(c_3, c_2, c_1, c_0)`` (highest power first) in absolute time.

    >>> c3, c2, c1, c0 = cubic_solution()
    >>> sp.simplify(c2.subs({t0: 0, v0: 0, vf: 0}) - 3 * (pf - p0) / tf**2)
    0
    """
    f, c, eqs = cubic_constraints()
    sol = sp.solve(eqs, c, dict=True)[0]
    return tuple(sp.factor(sol[ci]) for ci in reversed(c))


def quintic_constraints():
    """Cubic constraints plus accelerations: f''(t_s)=a_s, f''(t_f)=a_f."""
    c = sp.symbols("c0:6")
    f = _poly(c)
    eqs = [
        sp.Eq(f.subs(t, t0), p0),
        sp.Eq(f.subs(t, tf), pf),
        sp.Eq(f.diff(t).subs(t, t0), v0),
        sp.Eq(f.diff(t).subs(t, tf), vf),
        sp.Eq(f.diff(t, 2).subs(t, t0), a0),
        sp.Eq(f.diff(t, 2).subs(t, tf), af),
    ]
    return f, c, eqs


@lru_cache(maxsize=None)
def quintic_solution() -> tuple[sp.Expr, ...]:
    """Quintic coefficients ``(c_5, ..., c_0)`` (highest power first) in absolute time."""
    f, c, eqs = quintic_constraints()
    sol = sp.solve(eqs, c, dict=True)[0]
    return tuple(sp.factor(sol[ci]) for ci in reversed(c))


tb, V = sp.symbols("t_b V", real=True)


@lru_cache(maxsize=None)
def lspb_solution() -> dict[str, object]:
    """LSPB from rest to rest (paper Sec. IV-1), solved symbolically.

    The unknowns are the blend acceleration and the two parabolas; the
    constraints are the paper's two tables (position and velocity at t_s and at
    t_b for the first parabola; at t_f and t_f - t_b for the second) plus the
    requirement that the cruise velocity ``V`` carries the arm from the end of
    the first blend to the start of the second.

    Returns a dict with ``"t_b"`` (blend time from ``V``, Spong eq. 5.33 form),
    ``"V"`` (cruise velocity from ``t_b``), ``"blend1"``, ``"blend2"`` and
    ``"linear"``: coefficient tuples highest power first in absolute time,
    written with ``V`` and ``t_b``.

    >>> sol = lspb_solution()
    >>> sp.simplify(sol["t_b"] - (p0 - pf + V * (tf - t0)) / V)
    0
    """
    # first parabola f1 = b2 t^2 + b1 t + b0: f1(t_s)=p_s, f1'(t_s)=0, f1'(t_s+t_b)=V
    b = sp.symbols("b0:3")
    f1 = _poly(b)
    s1 = sp.solve(
        [f1.subs(t, t0) - p0, f1.diff(t).subs(t, t0), f1.diff(t).subs(t, t0 + tb) - V], b, dict=True
    )[0]
    f1 = f1.subs(s1)
    # second parabola: f2(t_f)=p_f, f2'(t_f)=0, f2'(t_f - t_b)=V
    e = sp.symbols("e0:3")
    f2 = _poly(e)
    s2 = sp.solve(
        [f2.subs(t, tf) - pf, f2.diff(t).subs(t, tf), f2.diff(t).subs(t, tf - tb) - V], e, dict=True
    )[0]
    f2 = f2.subs(s2)
    # linear segment continues f1 from t_s+t_b with velocity V and must meet f2 at t_f - t_b
    lin = f1.subs(t, t0 + tb) + V * (t - t0 - tb)
    meet = sp.Eq(sp.factor(sp.simplify(lin.subs(t, tf - tb))), sp.factor(sp.simplify(f2.subs(t, tf - tb))))
    tb_of_v = sp.solve(meet, tb)[0]
    v_of_tb = sp.solve(meet, V)[0]

    def coeffs(expr, degree):
        p = sp.Poly(sp.expand(expr), t)
        full = [p.coeff_monomial(t**k) for k in range(degree, -1, -1)]
        return tuple(sp.factor(ci) for ci in full)

    return {
        "t_b": sp.simplify(tb_of_v),
        "V": sp.simplify(v_of_tb),
        "blend1": coeffs(f1, 2),
        "linear": coeffs(lin, 2),
        "blend2": coeffs(f2, 2),
        "equations": (meet,),
    }


def polynomial_through_constraints(n_waypoints: int):
    """Constraint system of the paper's single polynomial through waypoints (Sec. VI-A).

    Degree ``n + 3`` for ``n`` waypoints: start and end position and velocity
    plus one position per waypoint. Time is normalised, ``s = (t - t_s)/(t_f - t_s)``,
    so the system stays well conditioned; velocities scale by ``t_f - t_s``.

    Returns ``(A, b, s_sym, p_sym, T, vs, ve)``: ``A c = b`` with ``c`` the
    coefficients lowest power first in ``s``, ``s_sym`` the waypoint times
    (normalised), ``p_sym`` all positions (start, waypoints, end) and ``T`` the
    duration.
    """
    if n_waypoints < 0:
        raise ValueError(f"n_waypoints must be >= 0, got {n_waypoints}")
    deg = n_waypoints + 3
    s = sp.Symbol("s", real=True)
    c = sp.symbols(f"c0:{deg + 1}")
    f = sum(ci * s**k for k, ci in enumerate(c))
    sw = sp.symbols(f"s1:{n_waypoints + 1}", real=True)
    pw = sp.symbols(f"p0:{n_waypoints + 2}", real=True)
    T, vs, ve = sp.symbols("T v_s v_f", real=True)
    eqs = [f.subs(s, 0) - pw[0], f.diff(s).subs(s, 0) - vs * T]
    eqs += [f.subs(s, si) - pi for si, pi in zip(sw, pw[1:-1])]
    eqs += [f.subs(s, 1) - pw[-1], f.diff(s).subs(s, 1) - ve * T]
    A, bvec = sp.linear_eq_to_matrix(eqs, c)
    return A, bvec, sw, pw, T, vs, ve
