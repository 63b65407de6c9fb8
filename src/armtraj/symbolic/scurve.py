"""SymPy derivation of the jerk-limited ("S-curve", double-S) profile. SymPy only, nothing numeric.

Beyond the paper. The profile is piecewise cubic: the jerk is ``+J``, ``0`` or
``-J`` on up to seven phases (Biagiotti & Melchiorri, *Trajectory Planning for
Automatic Machines and Robots*, Springer 2008, Sec. 3.4; Kroeger, *On-Line
Trajectory Generation in Robotic Systems*, 2010; Berscheid & Kroeger, "Jerk-limited
Real-time Trajectory Generation with Arbitrary Target States", RSS 2021, which is
Ruckig). With zero acceleration at both ends every profile is built from

- a *velocity change* from ``v_a`` to ``v_b`` at zero acceleration on both ends:
  jerk ``+J`` for ``t_j``, ``0`` for ``t_c`` (acceleration held), ``-J`` for ``t_j``
  (:func:`velocity_change`);
- a *cruise* at constant velocity.

A move from ``(p_0, v_0)`` to ``(p_f, v_f)`` is ``v_0 -> x -> v_f`` through a peak
velocity ``x`` with an optional cruise at ``x`` (the UDDU profiles of Ruckig, Sec. IV
of the RSS paper). :func:`rest_to_rest` solves the rest-to-rest cases in closed form;
:func:`peak_polynomials` gives, for each case of the two velocity changes
(acceleration limit reached or not), the polynomial whose real roots are the peak
velocities of the time-optimal profiles that do not cruise (the numeric layer finds
those roots).
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

__all__ = [
    "J", "A", "V", "D", "va", "vb", "v0", "vf", "x", "u", "w", "K",
    "integrate_phases",
    "velocity_change",
    "rest_to_rest",
    "peak_polynomials",
]

J, A, V, D = sp.symbols("J A V D", positive=True)  # jerk, acceleration, velocity limits; distance
va, vb, v0, vf, x = sp.symbols("v_a v_b v_0 v_f x", real=True)  # x: the peak velocity
u, w = sp.symbols("u w", nonnegative=True)  # square roots of the velocity changes
K = sp.Symbol("K", real=True)  # D sqrt(J), the distance in the triangular-triangular case
_tj, _tc, _tv = sp.symbols("t_j t_c t_v", nonnegative=True)
_dv = sp.Symbol("Delta_v", positive=True)


def integrate_phases(p, v, a, phases):
    """State ``(p, v, a)`` after constant-jerk phases ``[(jerk, duration), ...]``, exactly.

    On a phase of jerk ``j`` and duration ``T``: ``a += j T``,
    ``v += a T + j T^2 / 2``, ``p += v T + a T^2 / 2 + j T^3 / 6`` (Taylor, exact for a cubic).

    >>> integrate_phases(0, 0, 0, [(J, _tj)])
    (J*t_j**3/6, J*t_j**2/2, J*t_j)
    """
    for j, T in phases:
        p, v, a = p + v * T + a * T**2 / 2 + j * T**3 / 6, v + a * T + j * T**2 / 2, a + j * T
    return p, v, a


@lru_cache(maxsize=None)
def velocity_change() -> dict:
    """The fastest change of velocity by ``Delta_v > 0`` with zero acceleration at both ends.

    Jerk ``+J`` for ``t_j``, ``0`` for ``t_c``, ``-J`` for ``t_j``: the acceleration
    returns to zero and the velocity changes by ``J t_j (t_j + t_c)``.

    - ``"trapezoidal"`` (acceleration limit reached, ``Delta_v >= A^2 / J``):
      ``t_j = A / J``, ``t_c = Delta_v / A - A / J``;
    - ``"triangular"`` (``Delta_v < A^2 / J``): ``t_c = 0``, ``t_j = sqrt(Delta_v / J)``.

    Returns ``{case: {"t_j", "t_c", "T"}}`` (``T = 2 t_j + t_c``), ``"switch"``
    (``A^2 / J``) and ``"distance"``: the distance covered from ``v_a`` to
    ``v_b = v_a + Delta_v``, which is ``(v_a + v_b) / 2 T`` in both cases (the
    acceleration is symmetric in time).

    >>> sol = velocity_change()
    >>> sol["trapezoidal"]["T"], sol["triangular"]["T"]
    (A/J + Delta_v/A, 2*sqrt(Delta_v)/sqrt(J))
    >>> for case in ("trapezoidal", "triangular"):
    ...     c = sol[case]
    ...     d = sol["distance"].subs({_tj: c["t_j"], _tc: c["t_c"]})
    ...     print(case, sp.simplify(d - (2 * va + _dv) / 2 * c["T"]))
    trapezoidal 0
    triangular 0
    """
    p, v, a = integrate_phases(0, va, 0, [(J, _tj), (0, _tc), (-J, _tj)])
    assert sp.simplify(a) == 0
    gain = sp.factor(v - va)  # J t_j (t_j + t_c)
    trap_tc = sp.solve(sp.Eq(gain.subs(_tj, A / J), _dv), _tc)[0]
    tri_tj = [s for s in sp.solve(sp.Eq(gain.subs(_tc, 0), _dv), _tj) if s.is_positive][0]
    cases = {
        "trapezoidal": {"t_j": A / J, "t_c": sp.expand(trap_tc)},
        "triangular": {"t_j": tri_tj, "t_c": sp.Integer(0)},
    }
    for c in cases.values():
        c["T"] = sp.expand(2 * c["t_j"] + c["t_c"])
    return {**cases, "switch": A**2 / J, "distance": sp.factor(p)}


def _distance(vstart, vend, case):
    """Distance of the velocity change ``vstart -> vend`` (``vend > vstart``) in ``case``, from :func:`velocity_change`."""
    sol = velocity_change()
    dist = sol["distance"].subs({_tj: sol[case]["t_j"], _tc: sol[case]["t_c"]})
    return dist.subs(_dv, vend - vstart).subs(va, vstart)


@lru_cache(maxsize=None)
def rest_to_rest() -> dict:
    """Minimum-time rest-to-rest double-S over a distance ``D > 0``, every case solved.

    Seven phases ``t_j, t_c, t_j, t_v, t_j, t_c, t_j`` (jerk ``+J, 0, -J, 0, -J, 0, +J``),
    symmetric. The four cases (Biagiotti & Melchiorri Sec. 3.4.1; the limits reached):

    - ``"va"``: velocity and acceleration limits reached (cruise at ``V``);
    - ``"v"``: velocity reached, acceleration not (``V J < A^2``);
    - ``"a"``: acceleration reached, no cruise;
    - ``"none"``: neither (jerk phases only).

    Returns ``{case: {"t_j", "t_c", "t_v", "T"}}`` and the switching
    distances: ``"D_v"`` (shortest move that reaches ``V`` when ``V J >= A^2``),
    ``"D_v_tri"`` (the same when ``V J < A^2``) and ``"D_a"`` (shortest move that
    reaches ``A``).

    The textbook closed forms (Biagiotti & Melchiorri, Eqs. 3.30-3.32 with ``q_1 - q_0 = D``):

    >>> sol = rest_to_rest()
    >>> textbook = {"va": D / V + V / A + A / J, "v": D / V + 2 * sp.sqrt(V / J),
    ...             "a": A / J + sp.sqrt(A**2 / J**2 + 4 * D / A), "none": 4 * sp.cbrt(D / (2 * J))}
    >>> [sp.simplify(sol[c]["T"] - textbook[c]) for c in textbook]
    [0, 0, 0, 0]
    """
    vc = velocity_change()
    out = {}
    # the acceleration part: V reached (t_v free) or not (t_v = 0, peak velocity below V)
    for name, acc_case in (("va", "trapezoidal"), ("v", "triangular")):
        tj = vc[acc_case]["t_j"].subs(_dv, V)
        tc = vc[acc_case]["t_c"].subs(_dv, V)
        p, _, _ = integrate_phases(0, 0, 0, [(J, tj), (0, tc), (-J, tj), (0, _tv), (-J, tj), (0, tc), (J, tj)])
        tv = sp.solve(sp.Eq(p, D), _tv)[0]
        out[name] = {"t_j": tj, "t_c": tc, "t_v": sp.simplify(tv)}
    # no cruise: the peak velocity is below V
    p, _, _ = integrate_phases(0, 0, 0, [(J, A / J), (0, _tc), (-J, A / J), (-J, A / J), (0, _tc), (J, A / J)])
    tc = [s for s in sp.solve(sp.Eq(p, D), _tc) if s.subs({A: 1, J: 1, D: 10}) > 0][0]
    out["a"] = {"t_j": A / J, "t_c": sp.simplify(tc), "t_v": sp.Integer(0)}
    p, _, _ = integrate_phases(0, 0, 0, [(J, _tj), (-J, _tj), (-J, _tj), (J, _tj)])
    tj = [s for s in sp.solve(sp.Eq(p, D), _tj) if s.is_positive][0]
    out["none"] = {"t_j": tj, "t_c": sp.Integer(0), "t_v": sp.Integer(0)}
    for c in out.values():
        c["T"] = sp.simplify(4 * c["t_j"] + 2 * c["t_c"] + c["t_v"])
    return {
        **out,
        "D_v": sp.simplify(out["va"]["T"].subs(D, 0) * V),  # t_v = 0 in "va": D = V (V/A + A/J)
        "D_v_tri": sp.simplify(out["v"]["T"].subs(D, 0) * V),  # D = 2 V sqrt(V/J)
        "D_a": sp.simplify(2 * A**3 / J**2),  # t_c = 0 in "a"
    }


@lru_cache(maxsize=None)
def peak_polynomials() -> dict:
    """Peak velocities ``x >= max(v_0, v_f)`` of non-cruising profiles over a distance ``D``.

    The move ``v_0 -> x -> v_f`` (velocity up to ``x``, then down to ``v_f``; the
    UDDU profile with no cruise) covers
    ``d(v_0 -> x) + d(v_f -> x)`` (the second change reversed in time covers the
    same distance). Each change is triangular or trapezoidal, so four cases,
    keyed ``(case_1, case_2)``. Each gives a polynomial in one unknown whose real
    roots include every peak ``x`` that covers exactly ``D``:

    - ``("trapezoidal", "trapezoidal")``: a quadratic in ``x``;
    - ``("triangular", "trapezoidal")``: a quartic in ``u = sqrt(x - v_0)``;
    - ``("trapezoidal", "triangular")``: a quartic in ``w = sqrt(x - v_f)``;
    - ``("triangular", "triangular")``: ``(v_0 + x) u + (x + v_f) w = D sqrt(J)``,
      squared once, a quartic in ``u`` (the sixth powers cancel; ``K = D sqrt(J)``);
      squaring can add roots, so the numeric layer keeps only roots of the
      unsquared equation.

    Returns ``{case: {"var": symbol, "coeffs": [highest power first],
    "x": x in terms of var, "dist": the distance as a function of x}}``.

    >>> sol = peak_polynomials()
    >>> sp.Poly(sum(c * x**k for k, c in enumerate(reversed(sol["trapezoidal", "trapezoidal"]["coeffs"]))), x).degree()
    2
    >>> [len(sol[c]["coeffs"]) - 1 for c in sol]
    [2, 4, 4, 4]
    """
    out = {}
    for c1 in ("trapezoidal", "triangular"):
        for c2 in ("trapezoidal", "triangular"):
            dist = _distance(v0, x, c1) + _distance(vf, x, c2)
            if (c1, c2) == ("trapezoidal", "trapezoidal"):
                var, x_of, eq = x, x, dist - D
            elif c1 == "triangular" and c2 == "trapezoidal":
                var, x_of = u, v0 + u**2
                eq = dist.subs(x, x_of) - D
            elif c1 == "trapezoidal":
                var, x_of = w, vf + w**2
                eq = dist.subs(x, x_of) - D
            else:  # both triangular: isolate the second root and square
                var, x_of = u, v0 + u**2
                first = _distance(v0, x, c1).subs(x, x_of) * sp.sqrt(J)  # (v0 + x) u
                second_sq = (x_of + vf) ** 2 * (x_of - vf)  # ((x + vf) w)^2
                eq = sp.expand((K - first) ** 2 - second_sq)
            eq = sp.expand(sp.simplify(eq))
            poly = sp.Poly(eq, var)
            out[c1, c2] = {"var": var, "coeffs": poly.all_coeffs(), "x": x_of, "dist": dist}
    return out
