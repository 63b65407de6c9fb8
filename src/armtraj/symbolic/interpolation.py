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
    "boundary_map",
    "lspb_local_map",
    "minimum_time_solution",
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


# --- the generators' numeric form: coefficients as linear maps of the boundary values ------

T = sp.Symbol("T", positive=True)  # duration t_f - t_s


def _linear_map(exprs, inputs):
    """``exprs = M @ inputs`` exactly: the Jacobian ``M``, after checking nothing is left over."""
    M = sp.Matrix(exprs).jacobian(sp.Matrix(inputs))
    rest = sp.Matrix(exprs) - M * sp.Matrix(inputs)
    if any(sp.simplify(e) != 0 for e in rest):
        raise AssertionError("the coefficients are not linear in the boundary values")
    return M


@lru_cache(maxsize=None)
def boundary_map(kind: str) -> tuple[sp.Matrix, tuple[sp.Symbol, ...]]:
    """Cubic or quintic coefficients as a linear map of the boundary values: ``c = M(T) b``.

    ``c`` are the coefficients highest power first in ``tau = t - t_s``
    (:func:`cubic_solution`, :func:`quintic_solution` with ``t_s = 0``,
    ``t_f = T``); ``b = (p_s, p_f, v_s, v_f)`` for ``"cubic"`` and
    ``(p_s, p_f, v_s, v_f, a_s, a_f)`` for ``"quintic"``. Returns ``(M, b)``.
    The map is exact (checked: ``c - M b = 0``); numerically it is one
    matrix product for all axes at once.

    >>> M, b = boundary_map("cubic")
    >>> M[1, :]   # the tau^2 coefficient: 3 (p_f - p_s) / T^2 - (2 v_s + v_f) / T
    Matrix([[-3/T**2, 3/T**2, -2/T, -1/T]])
    """
    if kind == "cubic":
        coeffs, b = cubic_solution(), (p0, pf, v0, vf)
    elif kind == "quintic":
        coeffs, b = quintic_solution(), (p0, pf, v0, vf, a0, af)
    else:
        raise ValueError(f"kind must be 'cubic' or 'quintic', got {kind!r}")
    local = [sp.expand(c.subs({t0: 0, tf: T})) for c in coeffs]
    return _linear_map(local, b), b


@lru_cache(maxsize=None)
def lspb_local_map() -> sp.Matrix:
    """The three LSPB pieces (:func:`lspb_solution`) in their own local times, as a map of ``(p_s, p_f)``.

    With duration ``T`` and blend time ``t_b`` the cruise velocity is
    ``V(t_b)`` (:func:`lspb_solution` ``"V"``); each piece is written in
    ``tau = t - t_start`` of the piece (the first blend from ``t_s``, the linear
    part from ``t_s + t_b``, the second blend from ``t_f - t_b``) and its three
    coefficients (highest power first) are linear in ``(p_s, p_f)``. Returns the
    ``9 x 2`` map ``M(T, t_b)``, rows piece by piece.

    >>> M = lspb_local_map()
    >>> M[0, :]   # first blend: (V / (2 t_b)) tau^2 with V = (p_f - p_s) / (T - t_b)
    Matrix([[-1/(2*t_b*(T - t_b)), 1/(2*t_b*(T - t_b))]])
    """
    sol = lspb_solution()
    tau = sp.Symbol("tau", real=True)
    on = {t0: 0, tf: T}
    V_tb = sol["V"].subs(on)
    starts = {"blend1": 0, "linear": tb, "blend2": T - tb}
    rows = []
    for piece in ("blend1", "linear", "blend2"):
        poly = sum(c.subs(on) * t ** (2 - i) for i, c in enumerate(sol[piece]))
        local = sp.Poly(sp.expand(poly.subs(V, V_tb).subs(t, starts[piece] + tau)), tau)
        rows += [sp.factor(local.coeff_monomial(tau**k)) for k in (2, 1, 0)]
    return _linear_map(rows, (p0, pf))


amax_sym = sp.Symbol("a_max", positive=True)
vmax_sym = sp.Symbol("v_max", positive=True)


@lru_cache(maxsize=None)
def minimum_time_solution() -> dict[str, sp.Expr]:
    """Blend time and duration of the fastest rest-to-rest LSPB, solved with SymPy.

    The LSPB of :func:`lspb_solution` has cruise velocity
    ``V(t_b) = (p_f - p_s) / (t_f - t_s - t_b)`` and blend acceleration
    ``V / t_b``. For a move of length ``p_f - p_s > 0``:

    - trapezoidal: the cruise velocity is ``v_max`` and the blend acceleration
      ``a_max``; solving both for ``(t_b, t_f)`` gives the duration;
    - triangular (``v_max`` is not reached, ``p_f - p_s < v_max^2 / a_max``):
      ``t_b = (t_f - t_s) / 2`` and the blend acceleration is ``a_max``.

    Returns
    -------
    dict
        ``"trapezoidal"`` and ``"triangular"``, each ``{"t_b": ..., "t_f": ...}``
        in ``p_s, p_f, t_s, v_max, a_max``, and ``"switch"``: the distance
        ``v_max^2 / a_max`` below which the profile is triangular (where the two
        solutions agree).

    Examples
    --------
    The closed forms of Spong, Hutchinson & Vidyasagar, Ch. 5, minimum-time LSPB (distance ``d = p_f - p_s``):

    >>> sol = minimum_time_solution()
    >>> d = pf - p0
    >>> sp.simplify(sol["trapezoidal"]["t_f"] - (t0 + d / vmax_sym + vmax_sym / amax_sym))
    0
    >>> sp.simplify(sol["triangular"]["t_f"] - (t0 + 2 * sp.sqrt(d / amax_sym)))
    0
    """
    V_of_tb = lspb_solution()["V"]  # cruise velocity from t_b (paper's two blend tables + the linear segment)
    dist = sp.Symbol("d", positive=True)  # p_f - p_s > 0, so that the square roots are real
    on_dist = {pf: p0 + dist}
    # trapezoidal: V(t_b) = v_max and V / t_b = a_max
    trap = sp.solve([V_of_tb.subs(on_dist) - vmax_sym, vmax_sym / tb - amax_sym], [tb, tf], dict=True)[0]
    # triangular: t_b = (t_f - t_s) / 2 and V(t_b) / t_b = a_max
    tri_tb = (tf - t0) / 2
    tri = sp.solve(sp.Eq((V_of_tb / tb).subs(tb, tri_tb).subs(on_dist), amax_sym), tf, dict=True)
    tri = [s for s in tri if sp.simplify(s[tf] - t0).is_positive][0]
    back = {dist: pf - p0}
    tri_tf = sp.simplify(tri[tf].subs(back))
    return {
        "trapezoidal": {"t_b": sp.simplify(trap[tb]), "t_f": sp.expand(trap[tf].subs(back))},
        "triangular": {"t_b": sp.simplify(tri_tb.subs(tf, tri_tf)), "t_f": tri_tf},
        "switch": vmax_sym**2 / amax_sym,
    }
