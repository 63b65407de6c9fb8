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
    if t0 is None or isinstance(t0, (str, bytes, bool)) or np.ndim(t0) != 0:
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
    if isinstance(value, (str, bytes, bool, np.bool_, complex, np.complexfloating)) or np.ndim(value) != 0:
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}")
    try:
        md = float(value)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}") from exc
    if not (math.isfinite(md) and md >= 0.0):
        raise ValueError(f"min_duration must be None or a finite number of seconds >= 0, got {value!r}")
    return md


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
