"""Solve, check, and where needed tighten and solve again: the limits held between the constraint points.

The rows carry their own margins between constraint points (:func:`armtraj.timing.problem.group_rows`);
:func:`solve_and_tighten` lowers each interval's speed limits by the excess of a speed riding the velocity
limit curve between constraint points (:func:`_velocity_excess`), with constraint points at a finer spacing
first where that excess is large (:func:`_prior_points`), runs the passes and finds the true peaks
(:mod:`armtraj.timing.peaks`); where one still exceeds its limit, that interval's imposed limit is lowered by
the excess and the problem solved again.
"""

from __future__ import annotations

import numpy as np

from .passes import MAX_STOPS, STOP_FLOOR, STOP_RTOL, backward_pass, binding_rows, forward_pass
from .path_geometry import path_derivatives, path_states
from .peaks import EXCHANGE_RTOL, find_peaks
from .problem import _positions, group_rows, update_rows, update_speed_rows
from .rows import velocity_cap


#: Rounds of tighten-and-solve at most.
MAX_ROUNDS = 8


#: Halvings of the constraint spacing at most before the first solve (:func:`_prior_points`).
MAX_PRIOR_STEPS = 4


#: Before the first forward pass, intervals whose predicted velocity excess between constraint points
#: exceeds this get constraint points at a finer spacing (:func:`_prior_points`) ... (below it, their speed
#: limits are lowered by ``VELOCITY_OVERSHOOT`` times it instead: 2e-4 gave a sharp velocity peak 204 extra
#: points at 100 grid points, 1.19x toppra's time; 2e-3 none, 0.86x, the duration 2e-4 longer)
PRIOR_RTOL = 2e-3


#: ... until it is predicted below ``PRIOR_RTOL / PRIOR_MARGIN`` (the prediction assumes the worst case,
#: a speed riding the velocity limit curve; the check after the solve does the rest).
PRIOR_MARGIN = 1.0


#: Before the first solve, each interval's velocity (and tool-speed) limits are lowered by this many times the
#: excess between constraint points of a speed riding the velocity limit curve (:func:`_velocity_excess`: a
#: property of the path and the grid), so that the check after the solve rarely finds one.
VELOCITY_OVERSHOOT = 1.5


#: ... where that excess, read from the path alone, is at most this (larger: a velocity limit curve rising without
#: bound, where the acceleration limits keep the speed below it; read again with the speed's bound).
RIDE_MAX = 0.05


#: The tightening overshoots the measured excess by this factor (the next peaks then lie below the limits
#: even where the binding constraint point moves).
OVERSHOOT = 2.0


#: ... by the largest excess within this many intervals either side ...
TIGHTEN_WINDOW = 2


#: ... and by this much at least (a cost in duration of at most about as much; fewer rounds on fine grids).
TIGHTEN_MIN = 1e-7


def _halvings(excess):
    """How often to halve the constraint spacing where an interpolation excess ``excess`` ``(M,)`` (a relative
    ratio, falling by 4 with each halving) exceeds ``PRIOR_RTOL``: until it is ``PRIOR_RTOL / PRIOR_MARGIN``."""
    return np.where(excess > PRIOR_RTOL,
                    np.ceil(np.log(np.maximum(PRIOR_MARGIN * excess / PRIOR_RTOL, 1.0)) / np.log(4.0)), 0)


def _velocity_excess(P, xmax):
    """Per interval, the velocity excess at its check samples if ``x`` rode the velocity limit curve at its
    constraint points (up to ``xmax`` ``(M,)``, the interval's largest feasible ``x``):
    ``sqrt(((x_{k-1} + x_{k+1}) / 2) / xv_k) - 1``, ``x_k = min(xv_k, xmax)`` (``x`` is linear between them).

    Known before solving; large where the velocity limit curve is sharply convex (a joint rate
    ``|q'(s)|`` peaking, near a singularity) and the acceleration limits do not keep ``x`` below it."""
    out = np.zeros(P.delta.size)
    for G, xv in zip(P.groups, _riding_caps(P)):
        xr = np.minimum(xv, xmax[G.idx, None])
        with np.errstate(invalid="ignore", divide="ignore"):
            r = np.sqrt(0.5 * (xr[:, :-2:2] + xr[:, 2::2]) / xv[:, 1::2]) - 1
        out[G.idx] = np.where(r < np.inf, r, 0.0).max(axis=1)  # NaN and inf read as 0 (r is never -inf: a sqrt)
    return out


def _riding_caps(P):
    """The velocity (and tool-speed) bounds on ``x`` at every sample of each group ``(m, S)``: a property of the
    path and the grid, computed once per problem (:func:`_velocity_excess` reads them twice)."""
    key = "riding caps"
    if key not in P.cache:
        caps = []
        for G in P.groups:
            xv = velocity_cap(G.dq, P.vmax)  # (m, S)
            if P.dyn is not None and P.dyn.tool.size:  # the tool-speed caps ride the same way
                xv = np.minimum(xv, P.dyn.tool_cap(G.feat))
            caps.append(xv)
        P.cache[key] = caps
    return P.cache[key]


def solve_and_tighten(P, x0, xf):
    """Backward and forward passes, then the true peaks between the constraint points; where one exceeds
    its limit, that interval's limits are tightened by the excess and the problem is solved again.

    Before the first solve, every interval's speed limits (velocity, tool speed) are lowered by
    ``VELOCITY_OVERSHOOT`` times the excess of a speed riding the velocity limit curve between constraint
    points (:func:`_velocity_excess`; read from the path alone, and again with ``x <= cap`` where the
    path alone says nothing, a limit curve rising without bound); where that excess exceeds ``PRIOR_RTOL``
    the interval first gets speed constraint points at a finer spacing (:func:`_prior_points`: the
    excess falls by 4 with each halving). The acceleration and torque rows carry their own margins
    (:func:`armtraj.timing.problem.group_rows`), so the check usually passes at once. After each solve,
    :func:`find_peaks` climbs every ratio that may peak near its limit between the constraint points to its
    true peak. In an interval whose velocity (acceleration) ratio peaks at ``tau (1 + delta)``, ``tau``
    the fraction of the limit imposed at its constraint points, the next solve imposes
    ``tau' = tau / (1 + OVERSHOOT delta)`` (by ``TIGHTEN_MIN`` at least): the excess between constraint
    points is a property of the path and the spacing, so the next peak lies below the limit. The cost in
    duration of the margins is of the order of the excess (1e-4 at 100 grid points, 1e-6 at 1000, on the
    benchmark's splines).
    """
    (G,) = P.groups
    # the speed limits lowered where a speed riding them would exceed them between constraint points (the
    # acceleration and torque rows carry their own margins: group_rows); first from the path alone, then, where
    # that said nothing (a limit curve rising without bound) or constraint points are added, with x <= cap
    ride = np.maximum(_velocity_excess(P, np.full(P.delta.size, np.inf)), 0.0)
    unsure = ride > RIDE_MAX
    ride[unsure] = 0.0
    tau_v, tau_w = P.tau_v, P.tau_w
    P.tau_v, P.tau_w = tau_v / (1 + VELOCITY_OVERSHOOT * ride), tau_w / (1 + VELOCITY_OVERSHOOT * ride)
    G.rows = group_rows(G, P)
    cap = np.append(G.rows.cap, G.rows.cap[-1])
    ride_cap = np.maximum(_velocity_excess(P, np.maximum(cap[:-1], cap[1:])), 0.0)  # x <= cap
    steps = _halvings(ride_cap).astype(int)
    fix = (steps > 0) | (unsure & (ride_cap > 0))
    prior = 0
    if fix.any():  # finer constraint points where steps > 0: the excess falls by 4 with each halving
        ride[fix] = ride_cap[fix] / 4.0 ** np.minimum(steps[fix], MAX_PRIOR_STEPS)
        P.tau_v, P.tau_w = tau_v / (1 + VELOCITY_OVERSHOOT * ride), tau_w / (1 + VELOCITY_OVERSHOOT * ride)
        prior = _prior_points(P, G, steps) if steps.any() else 0
        sel = fix.nonzero()[0]  # and the next interval: its start's velocity cap is the tighter of the two
        update_speed_rows(G, P, np.unique(np.concatenate([sel, sel + 1])).clip(0, P.delta.size - 1),
                          G.rows.fv.shape[1])
    floors = {}
    for rounds in range(MAX_ROUNDS + 1):
        rows = binding_rows(G.rows)  # the rows that can bind, in groups: the passes read no others
        lo, hi, cap = backward_pass(rows, P, xf, floors)
        x = forward_pass(rows, lo, hi, P, x0)
        tried = set(floors)
        for _ in range(MAX_STOPS):  # (almost) zero speed inside the path where far more is controllable: a stop
            inner = np.arange(1, x.size - 1)
            stop = inner[(x[1:-1] <= STOP_RTOL * hi[1:-1]) & (hi[1:-1] > 0)]
            if stop.size and tried:  # (no stop, or none tried yet: the usual case, without np.isin)
                stop = stop[~np.isin(stop, list(tried))]
            if not stop.size:
                break
            j = int(stop[0])
            tried.add(j)
            trial = {**floors, j: STOP_FLOOR}  # keep x_j in the upper part of its controllable set
            try:
                lo2, hi2, cap2 = backward_pass(rows, P, xf, trial)
                x2 = forward_pass(rows, lo2, hi2, P, x0)
            except ValueError:
                continue  # the cut leaves no way through: that stop stays (the passes' answer there)
            floors, lo, hi, cap, x = trial, lo2, hi2, cap2, x2
        u = np.diff(x) / (2 * P.delta)
        peak, pk = find_peaks(P, x, u)
        bads = pk > 1 - EXCHANGE_RTOL
        if not bads.any():
            P.cache["peaks"] = pk
            return x, u, lo, hi, cap, rounds, peak, prior
        if rounds == MAX_ROUNDS:
            break
        changed = []
        for bad, p, (_, tau, ride) in zip(bads, pk, P.kinds()):
            if not bad.any():
                continue
            rel = p / tau - 1
            excess = np.maximum(rel, 0.0)  # the shape excess, much alike in neighbouring intervals
            delta = excess.copy()
            for k in range(1, TIGHTEN_WINDOW + 1):
                delta[k:] = np.maximum(delta[k:], excess[:-k])
                delta[:-k] = np.maximum(delta[:-k], excess[k:])
            step = np.maximum(OVERSHOOT * delta, TIGHTEN_MIN)
            if ride:  # a speed riding the velocity limit: its neighbours within the step of it go down with it
                bad = bad | ((delta > 0) & (rel > -step))
            tau[bad] = tau[bad] / (1 + step[bad])
            changed.append(bad.nonzero()[0])
        changed = np.unique(np.concatenate(changed))
        update_rows(G, P, np.unique(np.concatenate([changed, changed + 1, changed - 1]).clip(0, P.delta.size - 1)),
                    new_points=False)
    worst = int(np.argmax(pk.max(axis=0)))
    raise ValueError(
        f"the limits cannot be held between grid points {worst} and {worst + 1} (s in [{P.grid[worst]:.6g}, "
        f"{P.grid[worst + 1]:.6g}]): after {rounds} rounds of tightening the limits where they were exceeded "
        f"between constraint points, a ratio to a limit still peaks at {peak:.12g} there; the path's joint rates "
        f"change too fast there (near a singularity?): try another n_grid"
    )


def _prior_points(P, G, steps):
    """Speed-only constraint points at ``2**steps[i]`` times the density in the intervals with ``steps > 0``, the
    path evaluated there (``P.prior``; the acceleration and torque rows need none: their margins hold between
    the regular points); returns how many. Those on the group's own samples (every other one of a first halving,
    at the same ``s`` to the bit) are read from them; the path is evaluated at the others alone. The caller
    recomputes the speed rows (:func:`armtraj.timing.problem.update_speed_rows`)."""
    L = G.level - 1  # the constraint points are at multiples of 1 / 2**L
    ii, ff = [], []
    for k in np.unique(steps[steps > 0]).tolist():
        k = min(int(k), MAX_PRIOR_STEPS)
        idx = (steps == k).nonzero()[0] if k < MAX_PRIOR_STEPS else (steps >= k).nonzero()[0]
        fr = np.arange(1, 2 ** (L + k)) / 2 ** (L + k)
        fr = fr[np.arange(1, 2 ** (L + k)) % 2**k != 0]
        ii.append(np.repeat(idx, fr.size))
        ff.append(np.tile(fr, idx.size))
    i, f = np.concatenate(ii), np.concatenate(ff)
    at = f * 2**G.level  # the sample index where a point is one of the group's samples (exact: powers of 2)
    own = at == np.floor(at)
    pos, at = _positions(P, G.idx)[i[own]], at[own].astype(int)
    dq = np.empty((i.size, P.vmax.size))
    dq[own] = G.dq[pos, at]
    feat = None if P.dyn is None else np.empty((i.size, G.feat.shape[2]))
    if P.dyn is not None:
        feat[own] = G.feat[pos, at]
    new = ~own
    if new.any():
        s = P.grid[i[new]] + f[new] * P.delta[i[new]]  # sorted: the paths' fast case
        if P.dyn is None:
            dq[new] = path_derivatives(P.path, s, "sample")[0]
        else:
            q, dq[new], ddq = path_states(P.path, s, "sample")
            feat[new] = P.dyn.features(q, dq[new], ddq, torque=False)
    P.prior = (i, f, dq, feat)
    P.prior_width = int(np.bincount(i).max())
    return int(i.size)
