"""Rest to rest on the straight line ``p0 + (pf - p0) s(t)``: one double-S ``s`` from 0 to 1 under the tightest
of the axis limits scaled by the axis distances, in closed form (Biagiotti & Melchiorri 2008, Sec. 3.4)."""

from __future__ import annotations

import math

import numpy as np

from .functions import REST_CASES
from .assemble import EPS, JERK_ORDER, NotCovered, check_axis


def _unit_move_phases(Vs, As, Js, F):
    """``(case, t_j, t_c, t_v)`` of the minimum-time rest-to-rest double-S over distance 1 under ``Vs, As, Js``."""
    D_v, D_v_tri, D_a = F.switch(Vs, As, Js)
    if Vs * Js >= As * As:  # A is reached on the way to V (Biagiotti & Melchiorri Sec. 3.4.1)
        case = "va" if 1.0 >= D_v else ("a" if 1.0 >= D_a else "none")
    else:
        case = "v" if 1.0 >= D_v_tri else "none"
    tj, tc, tv = F.rest[case](1.0, Vs, As, Js)
    return case, tj, (tc if tc > 0.0 else 0.0), (tv if tv > 0.0 else 0.0)


def straight_line(p0, pf, vmax, amax, jmax, t0, F, optimal_only=False):
    """Straight-line rest-to-rest double-S: breakpoints, local coefficients, info.

    ``optimal_only``: None unless the straight line takes as long as the slowest axis alone (then it is also
    a time-optimal time-synchronised and phase-synchronised motion, as Ruckig's)."""
    d = [b - a for a, b in zip(p0, pf)]
    Vs = As = Js = math.inf
    iv = ia = ij = -1
    for i, di in enumerate(d):  # the path limits: min over moving axes of limit / |d_i| (as trapezoid)
        if di != 0.0:
            m = abs(di)
            if vmax[i] / m < Vs:
                Vs, iv = vmax[i] / m, i
            if amax[i] / m < As:
                As, ia = amax[i] / m, i
            if jmax[i] / m < Js:
                Js, ij = jmax[i] / m, i
    if iv < 0:  # scurve() returns the zero-length motion itself: here every limit over its distance overflowed
        if any(di != 0.0 for di in d):
            raise ValueError(
                "scurve: the limits over the distances leave the float range in the plan's units: a vmax (or amax) "
                "hundreds of orders of magnitude beyond what the motion reaches cannot bind; give one nearer it"
            )
        raise ValueError("p0 equals pf on every axis and v0 = vf = 0: a move of length zero")
    case, tj, tc, tv = _unit_move_phases(Vs, As, Js, F)
    duration = 4 * tj + 2 * tc + tv
    if optimal_only and not (iv == ia == ij):
        # the straight line is as fast as Ruckig's time synchronisation only if some axis needs as long alone
        # (each axis' own limits over its own distance: the same closed form)
        longest = 0.0
        for i, di in enumerate(d):
            if di != 0.0:
                m = abs(di)
                _, a, b, c = _unit_move_phases(vmax[i] / m, amax[i] / m, jmax[i] / m, F)
                longest = max(longest, 4 * a + 2 * b + c)
        if longest < duration * (1 - 1e-13):
            return None
    durations = [tj, tc, tj, tv, tj, tc, tj]
    breaks = [t0]
    srows = []  # (j / 6, sdd / 2, sd, s) of each piece, flat
    s = sd = sdd = 0.0
    for k, T in enumerate(durations):  # s(t) advanced exactly, Taylor in local time
        if T > 0:
            j = JERK_ORDER[k] * Js
            srows += (j / 6, 0.5 * sdd, sd, s)
            breaks.append(breaks[-1] + T)
            last = (T, j, s, sd, sdd)
            s, sd, sdd = s + T * (sd + T * (0.5 * sdd + T * j / 6)), sd + T * (sdd + 0.5 * T * j), sdd + T * j
    breaks[-1] = t0 + duration
    widths = [b - a for a, b in zip(breaks, breaks[1:])]
    T, j, s, sd, sdd = last
    w = widths[-1]
    if w < T:  # as in assemble: the last piece is the plan's last w seconds, so that it ends at rest at s = 1
        tau = T - w
        h = 0.5 * j * tau
        srows[-4:] = (j / 6, 0.5 * sdd + h, sd + tau * (sdd + h), s + tau * (sd + tau * (0.5 * sdd + j * tau / 6)))
    elif w > T:  # longer: a jerk smaller by the rounding ends it at sdd = 0
        srows[-4] = -2 * srows[-3] / (6 * w)
    for k in (0, 2, 4, 6) if len(widths) == 7 else range(len(widths)):  # the jerk phases (all seven present)
        # the absolute widths round by ~ulp(t0 + T): as in assemble, a jerk phase ends at the limit, not past it
        c3 = srows[4 * k]
        if c3 != 0.0:
            w = widths[k]
            ae = 2 * srows[4 * k + 1] + 6 * c3 * w
            if ae > As or ae < -As:
                c = ((As if ae > 0.0 else -As) - 2 * srows[4 * k + 1]) / (6 * w)
                if abs(c) <= abs(c3):
                    srows[4 * k] = c
    bad = check_axis(srows, 0, widths, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, Vs, As, Js, 1.0 + Vs * duration,
                        4.0 * EPS * (abs(t0) + duration))
    if bad is not None:
        raise NotCovered(None, f"the straight-line profile fails its check ({bad})")
    # p_i = p0_i + d_i s(t): every coefficient scales by d_i, the constant one is offset by p0_i
    local = np.fromiter(srows, float, len(srows)).reshape(-1, 1, 4) * np.array(d)[:, None]
    local[:, :, 3] += p0
    info = {
        "duration": duration,
        "synchronization": "straight line",
        "profile": case,
        "profile_description": REST_CASES[case],
        "phase_durations": durations,
        "axis_jerk": [di * Js for di in d],
        "limiting_axes": {"velocity": iv, "acceleration": ia, "jerk": ij},
        "path_limits": {"velocity": Vs, "acceleration": As, "jerk": Js},
    }
    return breaks, local, info
