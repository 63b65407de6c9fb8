"""Synchronisation with boundary accelerations or starts outside the limits: each axis' brake (Ruckig's
pre-trajectory), steps 1 and 2 of :mod:`.accel_step1` and :mod:`.accel_step2` in batches over the axes (an axis
that starts and ends at zero acceleration with no brake: those of :mod:`.step1` and :mod:`.step2`, closed form),
the common duration, and where each axis keeps its limits from."""

from __future__ import annotations

import math

from .functions import profile_functions
from .step1 import axis_step1, blocked_intervals, common_duration
from .step2 import peak_phases, profile_of_duration
from .assemble import DriftsPastVmax, NotCovered, assemble, jerk_order
from .accel_profiles import BRAKE_EPS, brake, envelope, extremes, integrate
from .accel_step1 import step1_axes
from .accel_step2 import step2_axes


def synchronised_with_accelerations(p0, pf, vmax, amax, jmax, t0, v0, vf, a0, af, min_duration, sync,
                                    brake_margin=BRAKE_EPS):
    """As :func:`armtraj.scurve.synchronise.synchronised`, with boundary accelerations or starts outside the limits:
    each axis' brake (``brake_margin``: Ruckig's 2.2e-14 s in the units of the times, :func:`.accel_profiles.brake`),
    steps 1 and 2 of :mod:`.accel_step1` and :mod:`.accel_step2` (time synchronisation for ``sync="phase"`` too):
    ``(breaks, local, info)``, or None for a motion of length zero."""
    brakes, prep = _brakes(p0, pf, vmax, amax, jmax, v0, vf, a0, af, brake_margin)
    axes, steps, t_lower, limiting = _step1_all(prep, brakes, vf, af, vmax, amax, jmax)
    T = common_duration(axes, t_lower, min_duration, sync)
    if T == 0.0:
        return None
    hits, held = _step2_all(steps, axes, brakes, T, sync, v0, a0, vf, af, vmax, amax, jmax)
    specs, phases_out, jerks_out, own, cases = _axis_specs(
        steps, hits, held, brakes, T, sync, p0, pf, v0, vf, a0, af, vmax, amax, jmax)
    breaks, local = assemble(specs, T, t0)
    info = {
        "duration": T,
        "synchronization": "none" if sync == "none" else "time",
        "limiting_axis": limiting,
        "axis_profiles": cases,
        "phase_durations": phases_out,
        "phase_jerks": jerks_out,
        "axis_durations": own,
        "axis_min_durations": [0.0 if a is None else a[0] for a in axes],
        "blocked_intervals": [[] if a is None else a[1] for a in axes],
        "brake_durations": [b[1] for b in brakes],
    }
    inside_from = _limits_hold_from(brakes, breaks, local, t0, T, vmax, amax)
    info["limits_hold_from"] = inside_from
    info["brake_duration"] = max(inside_from)
    return breaks, local, info


def _brakes(p0, pf, vmax, amax, jmax, v0, vf, a0, af, margin):
    """Per axis ``(phases, duration, peak |v|, peak |a|)`` of its brake (none needed: no phases), and the problem
    after it ``(D, vb, ab)`` (None for an axis at rest at its target)."""
    n = len(p0)
    brakes = []
    prep = []  # per axis (D, vb, ab), or None if still
    for i in range(n):
        V, A, J = vmax[i], amax[i], jmax[i]
        # a start outside the limits (or bound to pass vmax): Ruckig's brake first, then the plan from its end
        bp = brake(v0[i], a0[i], V, A, J, margin)
        if bp:
            pb, vb, ab, vpk, apk = integrate(0.0, v0[i], a0[i], bp)
            ab = min(max(ab, -A), A)  # (inside by the brake's margin; the rounding of the integration aside)
        else:
            pb, vb, ab, vpk, apk = 0.0, v0[i], a0[i], 0.0, 0.0
        tb = sum(t for _, t in bp)
        brakes.append((bp, tb, max(vpk, abs(v0[i])), max(apk, abs(a0[i]))))
        D = pf[i] - p0[i] - pb
        still = not bp and D == 0.0 and v0[i] == vf[i] == 0.0 and a0[i] == af[i] == 0.0
        prep.append(None if still else (D, vb, ab))
    return brakes, prep


def _without_accelerations(pr, brake_phases, vf, af):
    """True for an axis that starts and ends at zero acceleration with no brake (and is not at its target state):
    its steps are those of zero boundary accelerations (:mod:`.step1`, :mod:`.step2`: closed forms, a hundred times
    cheaper than the scans), whatever the other axes' accelerations."""
    D, vb, ab = pr
    return not brake_phases and ab == 0.0 and af == 0.0 and not (D == 0.0 and vb == vf)


def _zero_step1(i, D, vb, vf, V, A, J):
    """:func:`armtraj.scurve.step1.axis_step1` of an axis without boundary accelerations: its profiles as step 1's
    candidates ``[(T, [(jerk, dt), ...]), ...]`` (seven phases, :func:`jerk_order`) and what its step 2 needs."""
    F = profile_functions()
    rJ = math.sqrt(J)
    try:
        profiles, fams, t_min, _, T0 = axis_step1(vb, vf, D, V, A, rJ, F)
    except NotCovered as exc:
        raise NotCovered(i, exc.reason) from None
    if not t_min >= 0.0:  # NaN from an overflow
        raise OverflowError("the minimum durations overflow")
    cands = [(Te, list(zip(jerk_order(sign * J), peak_phases(fams[sign], vb, vf, sign, s, cruise))))
             for Te, sign, s, cruise in profiles]
    return cands, (fams, T0, rJ, F)


def _step1_all(prep, brakes, vf, af, vmax, amax, jmax):
    """Step 1 of every moving axis (the scans in one batch; an axis without boundary accelerations in closed form,
    :func:`_zero_step1`): per axis ``(t_min, blocked)`` and ``(D, candidates, zero)`` (durations with the brake; None
    for a still axis; ``zero``: what step 2 without accelerations needs, else None), the largest minimum and its
    axis."""
    axes, steps = [], []
    t_lower, limiting = 0.0, -1
    plain = [pr is not None and _without_accelerations(pr, brakes[i][0], vf[i], af[i]) for i, pr in enumerate(prep)]
    found = iter(step1_axes([(D, vb, ab, vf[i], af[i], vmax[i], amax[i], jmax[i])
                             for i, pr in enumerate(prep) if pr is not None and not plain[i] for D, vb, ab in [pr]]))
    for i, pr in enumerate(prep):
        if pr is None:
            axes.append(None)
            steps.append(None)
            continue
        D, vb, ab = pr
        tb = brakes[i][1]
        zero = None
        if plain[i]:
            cands, zero = _zero_step1(i, D, vb, vf[i], vmax[i], amax[i], jmax[i])
        elif D == 0.0 and vb == vf[i] and ab == af[i]:
            cands = [(0.0, [])] + next(found)
        else:
            cands = next(found)
        if not cands:
            raise NotCovered(i, "has no time-optimal profile")
        cands = [(c[0] + tb, c[1]) for c in cands]  # durations include the brake
        Ts, blocked = blocked_intervals([c[0] for c in cands], i)
        axes.append((Ts[0], blocked))
        steps.append((D, cands, zero))
        if Ts[0] > t_lower or limiting < 0:
            t_lower, limiting = Ts[0], i
    return axes, steps, t_lower, limiting


def _step2_all(steps, axes, brakes, T, sync, v0, a0, vf, af, vmax, amax, jmax):
    """Per moving axis its step-1 profile of duration ``T`` (``hits``), else step 2's problem: in closed form for an
    axis without boundary accelerations (:func:`armtraj.scurve.step2.profile_of_duration`), the others solved in one
    batch (``held``: an iterator over the held-back axes' profiles in axis order, None where none is found)."""
    tol = 1e-15 * T
    hits, held, order = [], [], []  # order: per held-back axis its profile, or its index in the batch (an int)
    for i, st in enumerate(steps):
        if st is None:
            hits.append(None)
            continue
        D, cands, zero = st
        target = axes[i][0] if sync == "none" else T
        hits.append(next((c for c in cands if -tol <= c[0] - target <= tol), None))
        if hits[-1] is not None:
            continue
        if zero is not None:  # (no brake)
            fams, T0, rJ, F = zero
            got = profile_of_duration(v0[i], vf[i], D, vmax[i], amax[i], rJ, T, fams, T0, F)
            if got is not None:
                phases, sign, _ = got
                order.append(list(zip(jerk_order(sign * jmax[i]), phases)))
                continue
        bp, tb, _, _ = brakes[i]
        pb, vb, ab = integrate(0.0, v0[i], a0[i], bp)[:3] if bp else (0.0, v0[i], a0[i])
        ab = min(max(ab, -amax[i]), amax[i])
        ext = [(c[0] - tb, c[1]) for c in cands if c[1]]
        order.append(len(held))
        held.append((D, vb, ab, vf[i], af[i], vmax[i], amax[i], jmax[i], T - tb, ext))
    solved = step2_axes(held) if held else []
    return hits, iter([solved[k] if isinstance(k, int) else k for k in order])


def _axis_specs(steps, hits, held, brakes, T, sync, p0, pf, v0, vf, a0, af, vmax, amax, jmax):
    """Every axis' phases for :func:`armtraj.scurve.assemble.assemble` (after its brake; with ``sync="none"`` on at
    ``vf``, ``af`` after its own profile), and per axis its phases, jerks, duration and profile case."""
    specs, phases_out, jerks_out, own, cases = [], [], [], [], []
    for i, st in enumerate(steps):
        if st is None:
            dts, js, Ta, case, D = [T], [0.0], T, "still", 0.0
        else:
            D, cands = st[:2]
            hit = hits[i]
            bp, tb, _, _ = brakes[i]
            if hit is not None:
                ph, Ta, case = bp + hit[1], hit[0], "time-optimal"
            else:
                ph = next(held)
                if ph is not None:
                    ph = bp + ph
                if ph is None:
                    raise NotCovered(i, "has no profile of the synchronised duration")
                Ta, case = T, "synchronised"
            dts, js = [t for _, t in ph], [j for j, _ in ph]
            if not dts:  # already at the target state
                dts, js = [0.0], [0.0]
            D = pf[i] - p0[i]  # (the profile's own distance started after the brake)
        own.append(0.0 if st is None and sync == "none" else Ta)
        phases_out.append(dts)
        jerks_out.append(js)
        cases.append(case)
        vend, dend = vf[i], D
        if sync == "none" and Ta < T:  # done early: then on at its final velocity and acceleration (as Ruckig)
            h = T - Ta
            if not -vmax[i] <= vf[i] + af[i] * h <= vmax[i]:
                raise DriftsPastVmax(i, Ta, T)
            dts, js = dts + [h], js + [0.0]
            dend, vend, Ta = D + h * (vf[i] + 0.5 * af[i] * h), vf[i] + af[i] * h, T
        _, tb, vb_peak, ab_peak = brakes[i]
        env = None
        if tb > 0.0:  # during the brake: within the start's envelope and the brake's own extremes
            lo, hi, alo, ahi = envelope(v0[i], a0[i], vmax[i], amax[i])
            e = extremes(v0[i], a0[i], brakes[i][0])
            env = (min(lo, e[0]), max(hi, e[1]), min(alo, e[2]), max(ahi, e[3]))
        specs.append((dts, js, p0[i], v0[i], vend, dend, vmax[i], amax[i], jmax[i], Ta, a0[i], af[i],
                      tb, env))
    return specs, phases_out, jerks_out, own, cases


def _limits_hold_from(brakes, breaks, local, t0, T, vmax, amax):
    """Per axis, seconds after ``t0``: the first breakpoint after its brake where the motion is inside its limits
    (Ruckig's profile may finish what the brake started); 0 without a brake."""
    inside_from = []
    for i, (_, tb, _, _) in enumerate(brakes):
        t_in = 0.0
        if tb > 0.0:
            t_in = T
            for k in range(len(breaks) - 1):
                c = local[k, i]
                # inside means inside: a piece that starts a rounding above the limit (a cruise at vmax reached
                # from beyond it) still belongs to the way back from the brake
                if breaks[k] - t0 >= tb * (1 - 1e-12) and abs(c[2]) <= vmax[i] and abs(2 * c[1]) <= amax[i]:
                    t_in = breaks[k] - t0
                    break
        inside_from.append(t_in)
    return inside_from
