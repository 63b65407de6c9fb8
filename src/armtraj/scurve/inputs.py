"""The boundary checks of :func:`armtraj.scurve` and :func:`armtraj.scurve.ruckig_duration`: every bad input a
``ValueError`` that names the argument (plain Python for the usual small inputs)."""

from __future__ import annotations

import math

import numpy as np

from .. import _validate


SYNC = ("time", "phase", "none")


def as_floats(value, name, n, what="a number or a sequence of {n} numbers"):
    """``value`` (a number or ``n`` of them) as a list of ``n`` finite floats; ``what`` describes valid input
    (``{n}`` in it is filled in only when an error message is built)."""
    tp = type(value)
    if tp is float:
        items = [value] * n
    elif tp is np.ndarray and value.dtype == np.float64 and value.shape == (n,):
        items = value.tolist()
    elif tp in (list, tuple) and len(value) == n and all(type(x) is float for x in value):
        items = list(value)
    else:
        what = what.format(n=n)
        if value is None or isinstance(value, (str, bytes, bool, dict, set)):
            raise ValueError(f"{name} must be {what}, got {value!r}")
        arr = _validate.array(value, name)  # (booleans, text and complex numbers anywhere refused, naming it)
        if arr.ndim == 0:
            items = [float(arr)] * n
        elif arr.shape == (n,):
            items = arr.tolist()
        else:
            raise ValueError(f"{name} must be a scalar or have shape ({n},), got shape {arr.shape}")
    check_finite(items, name)
    return items


def check_finite(items, name):
    """Raise if ``items`` holds NaN or inf (one sum for the usual case; overflow alone is no error)."""
    if not math.isfinite(sum(items)):
        for i, v in enumerate(items):
            if not math.isfinite(v):
                raise ValueError(f"{name} must be finite, got {v} at index {i}")


def as_start_time(t0):
    if type(t0) is float and math.isfinite(t0):
        return t0
    if t0 is None or isinstance(t0, (str, bytes, bool)) or _validate.ndim(t0, "t0") != 0:
        raise ValueError(f"t0 must be a finite number (s), got {t0!r}")
    return _validate.scalar(t0, "t0")


def as_point(value, name):
    tp = type(value)
    if tp is np.ndarray and value.dtype == np.float64 and value.ndim == 1:
        items = value.tolist()
    elif tp in (list, tuple) and value and all(type(x) is float for x in value):
        items = list(value)
    else:
        if value is None or isinstance(value, (str, bytes, bool, dict, set)):
            raise ValueError(f"{name} must be a point (a number or a 1-D sequence of numbers), got {value!r}")
        arr = _validate.array(value, name)  # (booleans, text and complex numbers anywhere refused, naming it)
        if arr.ndim > 1:
            raise ValueError(f"{name} must be 1-D, got shape {arr.shape}")
        items = arr.reshape(-1).tolist()
    check_finite(items, name)
    return items


def as_points(p0, pf):
    a, b = as_point(p0, "p0"), as_point(pf, "pf")
    if len(a) != len(b) or not a:
        raise ValueError(f"p0 and pf must be 1-D of the same (non-zero) length, got lengths {len(a)} and {len(b)}")
    return a, b


def as_min_duration(value):
    if value is None:
        return None
    if (isinstance(value, (str, bytes, bool, np.bool_, complex, np.complexfloating))
            or _validate.ndim(value, "min_duration") != 0):
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}")
    try:
        md = float(value)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}") from exc
    if not (math.isfinite(md) and md >= 0.0):
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}")
    return md


def check_reach(v0, a0, vf, af, amax, jmax):
    """Refuse boundary rates so far apart, for the limits, that changing one into the other covers a distance beyond
    the float range (no motion in the user's units holds it; the planner's arithmetic would overflow with numpy
    warnings). Per axis, with ``w = |v| + a^2 / (2 jmax)`` at either end: the speed change ``dv = |v0 - vf| +
    (a0^2 + af^2) / (2 jmax)`` takes about ``t = dv / amax + min(amax / jmax, 2 sqrt(dv / jmax)) + (|a0| + |af|) /
    jmax`` at speeds up to ``max(w0, wf)`` (plain floats: an overflow is inf, without a warning)."""
    for i, (u, b, v, a, A, J) in enumerate(zip(v0, a0, vf, af, amax, jmax)):
        if not (u or b or v or a) or (u == v and not (a or b)):
            continue
        ramps = {"v0": abs(u), "a0": b * (b / J) / 2, "vf": abs(v), "af": a * (a / J) / 2}
        dv = abs(u - v) + ramps["a0"] + ramps["af"]
        t = dv / A + min(A / J, 2 * math.sqrt(dv / J)) + (abs(a) + abs(b)) / J
        reach = max(ramps["v0"] + ramps["a0"], ramps["vf"] + ramps["af"]) * t
        if not reach < _validate.RATE_MAX:
            name = max(ramps, key=ramps.get)
            about = f"about {reach:.3g}" if math.isfinite(reach) else "more than 1.8e308"
            raise ValueError(
                f"scurve: on axis {i} the rates v0 = {u!r}, a0 = {b!r} and vf = {v!r}, af = {a!r} are too far apart "
                f"for amax[{i}] = {A!r}, jmax[{i}] = {J!r}: the motion between them covers {about}, beyond the "
                f"float range (over {_validate.RATE_MAX:.2g}: 1.8e308 less a margin of 1e6); give a smaller |{name}| "
                f"or larger limits")


def out_of_range_message(p0, pf, vmax, amax, jmax, v0, a0):
    """What to say where the plan's arithmetic left the float range: a brake from a start far outside the limits;
    a move far shorter than the lengths its limits cover in one phase (``vmax^2 / amax``, ``amax^3 / jmax^2``)
    underflowed; anything else overflowed."""
    beyond = [max(abs(a) / A, abs(v) / V) for v, a, V, A in zip(v0, a0, vmax, amax)]
    k = max(range(len(beyond)), key=beyond.__getitem__)
    if beyond[k] > 1.0:
        J, a = jmax[k], abs(a0[k])
        return (f"scurve: the planner's arithmetic leaves the float range on this start outside the limits: axis {k} "
                f"starts at v0 = {v0[k]:.6g}, a0 = {a0[k]:.6g} against vmax {vmax[k]:.6g}, amax {amax[k]:.6g}, and "
                f"its brake at jmax {J:.6g} takes about |a0| / jmax = {a / J:.3g} s, the velocity moving about "
                f"a0^2 / (2 jmax) = {a * (a / J) / 2:.3g} on the way; no motion is returned: start within the limits "
                f"or give a larger jmax")
    D = max(abs(b - a) for a, b in zip(p0, pf))
    ratio = max((abs(b - a) / min(V * (V / A), A * (A / J) * (A / J)) for a, b, V, A, J in zip(p0, pf, vmax, amax, jmax)
                 if b != a), default=0.0)
    if ratio < 1.0:
        J = min(jmax)
        return (f"scurve: the move is too short for its limits to be planned (a tiny move, not a large one): its "
                f"largest distance {D:.3g} is {ratio:.2g} of the length its limits cover in one phase (vmax^2 / amax "
                f"or amax^3 / jmax^2; a ratio no change of units alters), and the planner's arithmetic on the limits "
                f"over that distance overflows the float range. At these limits it would last about "
                f"4 (D / (2 jmax))^(1/3) = {4 * (D / (2 * J)) ** (1 / 3):.3g} s; no motion is returned: hold still "
                f"(pf = p0) where a move this short is rounding, or give lower limits")
    return (f"scurve: the profile's arithmetic overflows the float range for these inputs (largest distance {D:.3g} "
            f"against limits vmax {min(vmax):.3g}, amax {min(amax):.3g}, jmax {min(jmax):.3g}); rescale the problem "
            f"(other length or time units)")


def check_targets(vf, af, vmax, amax, jmax):
    """Refuse a target state outside the limits, or one the motion could reach only from beyond ``vmax`` (as Ruckig)."""
    if not any(vf) and not any(af):  # at rest: inside any limits
        return
    for i, (v, a, V, A, J) in enumerate(zip(vf, af, vmax, amax, jmax)):
        if not -A <= a <= A:
            raise ValueError(f"|af[{i}]| = {abs(a)!r} exceeds amax[{i}] = {A!r}; give a target acceleration within it")
        if not -V <= v <= V:
            raise ValueError(f"|vf[{i}]| = {abs(v)!r} exceeds vmax[{i}] = {V!r}; give a target velocity within it")
        if a and not -V <= v - a * abs(a) / (2 * J) <= V:  # the velocity where the acceleration was last zero
            raise ValueError(
                f"axis {i}: vf = {v!r} with acceleration {a!r} passes vmax[{i}] = {V!r} just before the end "
                f"whatever the jerk (|vf - af |af| / (2 jmax)| > vmax); give a smaller |af| or |vf|"
            )
