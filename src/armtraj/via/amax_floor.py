"""The smallest blend acceleration of Craig's via-point LSPB (Craig Sec. 7.3), in closed form, every axis at once.

Write ``u = 1 / amax``. Every quantity of Craig's plan of one axis (:func:`~armtraj.via.craig.plan_blends`) is then
linear in three functions of ``u``: ``u`` itself, and the durations of the two end blends (Craig eq. 7.25)

.. math:: t_a(u) = T_0 - \\sqrt{T_0^2 - 2 D_0 u}, \\qquad t_b(u) = T_L - \\sqrt{T_L^2 - 2 D_L u},

real for ``u <= T^2 / (2 D)`` (``D = |dp|`` of the first and last segments, ``T`` their durations). The linear
velocity of an end segment times ``u`` is ``sgn(dp) t``, that of an interior one ``(dp / T_d) u`` (eq. 7.20), and
the blend at an interior via point lasts ``|dv| u`` (eq. 7.22), half of it in each of its segments. The blends fit
in segment ``k`` (eqs. 7.23, 7.27, 7.31) where the two halves in it last at most ``T_k``; with ``|x| = max(x, -x)``
that is two or four inequalities ``L(u) = c_0 + c_1 u + c_2 t_a(u) + c_3 t_b(u) <= 0`` with ``c_0 = -T_k < 0``: every
one holds at ``u = 0`` (no blends). The axis is planned for every ``u`` up to the first root of any of them (or
the end blends' reality bound), and :func:`smallest_amax` is one over that root: the smallest ``amax`` from which
every larger one works. (Below it feasibility need not be monotone: an interior blend whose velocity change passes
through zero as the end segment's line speeds up may fit again at a smaller amax, an island this value lies above.)

Each first root is exact where a branch holds one end blend or none (most of them; all with five or more via
points): with none ``L`` is linear, with one it is a quadratic in that blend's duration ``t`` (``u = t (2T - t) /
(2D)``), whose smallest root in ``(0, T]`` is the first in ``u``. Where it holds both (three or four via points),
``L = 0`` squared twice is a polynomial of degree four in ``u`` (two where ``c_1 = 0``), solved in closed form or
as the eigenvalues of its companion matrix; every real candidate is polished by Newton's method on ``L`` itself
and kept only where ``L`` vanishes there (within :data:`ROOT_RTOL`), so the squarings' spurious roots drop out.
"""

from __future__ import annotations

import numpy as np

#: A candidate root is kept where ``|L(u)|`` is within this of the segment's duration (after Newton's polish).
ROOT_RTOL = 1e-9


def smallest_amax(td: np.ndarray, P: np.ndarray) -> np.ndarray:
    """The smallest blend acceleration from which Craig's plan of every axis fits, for every larger one too.

    For two points it is Craig's ``4 |dp| / T^2`` (eq. 7.19). Feasibility is the exact condition, without the fit
    tolerance :data:`~armtraj.via.craig.FIT_TOL` that :func:`~armtraj.via.craig.plan_blends` allows (which the
    value therefore meets with that margin). :func:`armtraj.min_amax` is the checked public form.

    Parameters
    ----------
    td : numpy.ndarray, shape (m - 1,)
        Segment durations (s), > 0.
    P : numpy.ndarray, shape (m, n)
        Positions at the segment ends, ``m >= 2`` (a unit where their squares stay floats).

    Returns
    -------
    numpy.ndarray, shape (n,)
        Per axis the threshold (units/s^2); 0 for an axis that does not move.

    Examples
    --------
    >>> import numpy as np
    >>> smallest_amax(np.array([2.0]), np.array([[0.0], [1.0]])).tolist()   # 4 * 1 / 2**2
    [1.0]
    """
    m, n = P.shape
    d = P[1:] - P[:-1]
    if m == 2:
        return 4.0 * np.abs(d[0]) / td[0] ** 2
    with np.errstate(divide="ignore", invalid="ignore"):  # inf and NaN stand for "no root" below, never returned
        T = td[[0, -1]]
        D = np.abs(d[[0, -1]])  # (2, n)
        umax = (T * T)[:, None] / (2.0 * D)  # the end blends are real up to these (inf where an end is still)
        c0, c = _branches(td, d, D)
        u = np.minimum(umax.min(axis=0), _first_roots(c0, c, T, D, umax, m).min(axis=0))
        return 1.0 / u


def _branches(td, d, D):
    """Every inequality ``c0 + c . (u, t_a, t_b) <= 0`` of every segment and axis: ``c0 (B, 1)``, ``c (B, 3, n)``.

    An end segment that does not move has no end blend (its ``t`` is 0 for every ``u``: ``sgn(dp) = 0``); an end
    blend's duration has one sign, so the end segments have two inequalities each, the others four.
    """
    m, n = td.size + 1, d.shape[1]
    V = np.zeros((m - 1, 3, n))  # the line velocity of every segment times u, in the basis (u, t_a, t_b)
    V[1:-1, 0] = d[1:-1] / td[1:-1, None]
    V[0, 1] += np.sign(d[0])
    V[-1, 2] += np.sign(d[-1])
    half = (V[1:] - V[:-1]) / 2  # the velocity change at every interior via point times u, halved: +-half lies in
    left, right = np.zeros((2, m - 1, 3, n))  # each of its segments; on the left of segment k the first end blend
    left[0, 1], left[1:] = D[0] > 0, half  # whole (k = 0) or the blend at point k, on its right the blend at point
    right[-1, 2], right[:-1] = D[1] > 0, half  # k + 1 or the last end blend whole; |x| = max(x, -x)
    plus, minus = left + right, left - right
    c = np.concatenate([plus, minus[:-1], -minus[1:], -plus[1:-1]])
    c0 = -np.concatenate([td, td[:-1], td[1:], td[1:-1]])[:, None]
    return c0, c


def _first_roots(c0, c, T, D, umax, m):
    """The smallest root ``u > 0`` of every branch ``L = c0 + c1 u + c2 t_a(u) + c3 t_b(u)``, ``(B, n)`` (inf where
    none); ``T (2,)``, ``D (2, n)``, ``umax (2, n)`` of the two end segments."""
    c1, c2, c3 = c[:, 0], c[:, 1], c[:, 2]
    lin = -c0 / c1  # L = c0 + c1 u (c0 < 0): a root where c1 > 0
    lin = np.where(lin > 0, lin, np.inf)
    # one end blend (the other's coefficient 0): with its t, u = t (2T - t) / (2D) and L = a t^2 + b t + c0 with
    # a = -c1 / (2D), b = c1 T / D + c; its smallest root t in (0, T] is the first one in u (u grows with t)
    on_b = c3 != 0
    Ts, Ds, cc = np.where(on_b, T[1], T[0]), np.where(on_b, D[1], D[0]), c2 + c3
    a, b = -c1 / (2.0 * Ds), c1 * Ts / Ds + cc
    q = -0.5 * (b + np.copysign(np.sqrt(b * b - 4.0 * a * c0), b))  # NaN where no real root
    r1, r2 = c0 / q, q / a
    r = np.minimum(np.where((r1 > 0) & (r1 <= Ts), r1, np.inf), np.where((r2 > 0) & (r2 <= Ts), r2, np.inf))
    out = np.where(cc == 0, lin, np.where(r <= Ts, r * (2.0 * Ts - r) / (2.0 * Ds), np.inf))
    if m <= 4:  # a segment with both end blends in it (three or four via points)
        both = (c2 != 0) & on_b
        if both.any():
            Db, ub = np.broadcast_to(D[:, None], (2,) + both.shape), np.broadcast_to(umax[:, None], (2,) + both.shape)
            out[both] = _both_ends(np.broadcast_to(c0, both.shape)[both], c1[both], c2[both], c3[both], T,
                                   Db[:, both], ub[:, both])
    return out


def _both_ends(c0, c1, c2, c3, T, D, umax):
    """The first root ``u > 0`` of ``L = c0 + c1 u + c2 t_a(u) + c3 t_b(u)`` (both end blends in it: three or four
    via points): ``L = 0`` squared twice is a quartic in ``u`` (a quadratic where ``c1 = 0``); its real roots,
    polished by Newton's method on ``L`` itself, are kept where ``L`` vanishes (the squarings' spurious ones do not)."""
    (D0, DL), (ua, ub) = D, umax
    T0, TL = T
    K = c0 + c2 * T0 + c3 * TL  # L = 0  <=>  c2 s_a + c3 s_b = K + c1 u, s = sqrt(T^2 - 2 D u)
    q2, q1 = c1 * c1, 2.0 * (K * c1 + c2 * c2 * D0 + c3 * c3 * DL)  # Q = (K + c1 u)^2 - c2^2 s_a^2 - c3^2 s_b^2
    q0 = K * K - c2 * c2 * T0 * T0 - c3 * c3 * TL * TL
    w = 4.0 * (c2 * c3) ** 2  # Q = 2 c2 c3 s_a s_b, so Q^2 = w s_a^2 s_b^2
    poly = np.stack([q0 * q0 - w * (T0 * TL) ** 2,  # coefficients of u^0 .. u^4
                     2.0 * q1 * q0 + 2.0 * w * (T0 * T0 * DL + TL * TL * D0),
                     q1 * q1 + 2.0 * q2 * q0 - 4.0 * w * D0 * DL, 2.0 * q2 * q1, q2 * q2])
    bound = np.minimum(ua, ub)  # in the unit of the reality bound, where the coefficients are comparable
    poly *= bound ** np.arange(5)[:, None]
    roots = _real_roots(poly, c1 != 0) * bound  # (4, N), NaN where none
    k, j = np.nonzero(roots > 0)
    u = _polish(roots[k, j], c0[j], c1[j], c2[j], c3[j], T, D0[j], DL[j], bound[j])
    good = (u > 0) & (np.abs(_L(u, c0[j], c1[j], c2[j], c3[j], T, D0[j], DL[j])) <= ROOT_RTOL * -c0[j])
    kept = np.full(roots.shape, np.inf)
    kept[k, j] = np.where(good, u, np.inf)
    return kept.min(axis=0)


def _t(u, T, D):
    """An end blend's duration ``T - sqrt(T^2 - 2 D u)`` (Craig eq. 7.25), without the cancellation; 0 where D = 0."""
    return (2.0 * D * u) / (T + np.sqrt(np.maximum(T * T - 2.0 * D * u, 0.0)))


def _L(u, c0, c1, c2, c3, T, D0, DL):
    return c0 + c1 * u + c2 * _t(u, T[0], D0) + c3 * _t(u, T[1], DL)


def _polish(u, c0, c1, c2, c3, T, D0, DL, lim, steps=2):
    """Newton's steps on ``L`` from every candidate (``dt/du = D / s``), kept inside the reality bound ``lim``."""
    T0, TL = T
    for _ in range(steps):
        sa = np.sqrt(np.maximum(T0 * T0 - 2.0 * D0 * u, 0.0))
        sb = np.sqrt(np.maximum(TL * TL - 2.0 * DL * u, 0.0))
        step = _L(u, c0, c1, c2, c3, T, D0, DL) / (c1 + c2 * D0 / sa + c3 * DL / sb)
        u = np.clip(u - np.where(np.isfinite(step), step, 0.0), 0.0, lim)
    return u


def _real_roots(p, quartic):
    """The real roots ``(4, N)`` (NaN-padded) of the polynomials ``p (5, N)`` (coefficients of ``x^0 .. x^4``):
    of degree 4 where ``quartic`` (the eigenvalues of the companion matrix), else of degree at most 2 (closed form)."""
    out = np.full((4, p.shape[1]), np.nan)
    quad = ~quartic
    if quad.any():
        a, b, c = p[2, quad], p[1, quad], p[0, quad]
        q = -0.5 * (b + np.copysign(np.sqrt(b * b - 4.0 * a * c), b))  # NaN where the roots are complex
        out[0, quad], out[1, quad] = c / q, q / a
    if quartic.any():
        a = p[:4, quartic] / p[4, quartic]
        comp = np.zeros((a.shape[1], 4, 4))
        comp[:, 0, :] = -a[::-1].T
        comp[:, [1, 2, 3], [0, 1, 2]] = 1.0
        z = np.linalg.eigvals(comp)  # (k, 4)
        out[:, quartic] = np.where(np.abs(z.imag) <= 1e-7 * np.maximum(np.abs(z), 1.0), z.real, np.nan).T
    return out
