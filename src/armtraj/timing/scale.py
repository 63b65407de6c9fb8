"""The problem's own time scale: a path or limits far from 1 (a line of length 1e-300, ``vmax = 1e300``) solved in
units where the squared path speed ``x = s'^2`` is near 1, and the result read back in the caller's units.

Time-optimal timing is invariant under a change of the time unit: with ``t = T tau`` the limits become ``T vmax``
and ``T^2 amax``, the squared path speed ``T^2 x`` and the path acceleration ``T^2 u``, and the duration
``tf / T``. The solver's caps (``(vmax / |q'|)^2``, ``amax / |q''|``) overflow or underflow long before the
motion itself does (the velocity cap of the 1e-300 line with ``vmax = 1`` is 1e600, its motion's ``x`` 1e300),
so :func:`time_unit` picks ``T`` (a power of 2: the change is exact) from the path's derivatives and limits and
:func:`in_caller_units` converts the result back. A motion whose own ``x`` is outside the float range is refused
saying so.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .path_geometry import PathError, path_derivatives

#: Samples of ``q'`` and ``q''`` along the path that estimate its scale: an order of magnitude is all it decides
#: (rescale beyond ``2**RESCALE_EXP``), and every solve pays for it (65 samples were a fifth of a UR5 IK path's solve
#: at 100 points: 4.7 of 23 ms).
SCALE_SAMPLES = 9

#: A problem whose characteristic ``x`` is within ``2**+-RESCALE_EXP`` of 1 is solved as it is (bit for bit as
#: before); beyond, in the time unit that brings it to 1.
RESCALE_EXP = 64

#: The characteristic ``x`` must be within ``2**+-X_EXP`` of 1 (about 1e+-307): a motion beyond has a squared
#: path speed that no float holds (the result is checked too: :func:`in_caller_units`).
X_EXP = 1020


def _log2_max(arr):
    """``log2`` of each column's largest magnitude ``(n,)`` (``-inf`` for a column of zeros)."""
    with np.errstate(divide="ignore"):
        return np.log2(np.abs(arr).max(axis=0))


def characteristic_log2_x(path, s0, sf, vmax, amax):
    """``log2`` of the squared path speed the limits allow on the path's scale (None for a path that does not
    move, or whose rates are unbounded at a sample: the solve refuses it, saying where): the least of ``(vmax / |q'|)^2``, ``amax (sf - s0) / |q'|`` and ``amax / |q''|`` per joint."""
    s = np.linspace(s0, sf, SCALE_SAMPLES)
    try:
        dq, ddq = path_derivatives(path, s, "scale sample")
    except PathError:  # unbounded rates (a singular point): the solve says where, with its grid index
        return None
    d1, d2 = _log2_max(dq.reshape(s.size, -1)), _log2_max(ddq.reshape(s.size, -1))
    lv, la = np.log2(vmax), np.log2(amax)
    cand = np.concatenate([2 * (lv - d1), la + math.log2(sf - s0) - d1, la - d2])
    cand = cand[np.isfinite(cand)]
    return float(cand.min()) if cand.size else None


def time_unit(path, s0, sf, vmax, amax, x0, xf):
    """``(T, vmax T, amax T^2, x0 T^2, xf T^2)``: the time unit ``T`` (s, a power of 2; 1.0 for a problem on the
    scale of 1) and the problem in it, or ``ValueError`` for a motion whose squared path speed no float holds."""
    lx = characteristic_log2_x(path, s0, sf, vmax, amax)
    if lx is None or abs(lx) <= RESCALE_EXP:
        return 1.0, vmax, amax, x0, xf
    if abs(lx) > X_EXP:
        side = "above" if lx > 0 else "below"
        raise ValueError(f"the path speed s' of this motion is about 2**{lx / 2:.0f} = {2 ** (lx / 2):.3g} (units of s "
                         f"per second), so s'^2 is {side} the float range: the path's derivatives q'(s) are about "
                         f"{2 ** (-lx / 2):.3g} times the limits' scale. Reparametrize the path so that s spans a "
                         f"range on the scale of its motion (e.g. s in [0, 1] or the arc length), or give limits "
                         f"in units on the path's scale")
    k = -round(lx / 2)  # T = 2**k: x T^2 = 2**(lx + 2k) ~ 1
    big = np.finfo(float).max  # a limit that large binds nothing in the scaled problem
    T = math.ldexp(1.0, k)
    with np.errstate(over="ignore"):
        vs, as_ = np.minimum(np.ldexp(vmax, k), big), np.minimum(np.ldexp(amax, 2 * k), big)
    return T, vs, as_, math.ldexp(x0, 2 * k), math.ldexp(xf, 2 * k)


def in_caller_units(timed, T, vmax, amax):
    """The result ``timed`` solved in the time unit ``T`` (:func:`time_unit`) read in seconds, with the caller's
    limits ``vmax``, ``amax``; ``ValueError`` if its path speed then leaves the float range."""
    if T == 1.0:
        return timed
    e = math.frexp(T)[1] - 1  # T = 2**e exactly
    with np.errstate(over="ignore", under="ignore"):
        x = np.ldexp(timed.x, -2 * e)
        u = np.ldexp(timed.u, -2 * e)
        controllable = np.ldexp(timed.controllable, -e)
        feasible = np.ldexp(timed.feasible, -e)
        times = np.ldexp(timed.times, e)
    lost = ~np.isfinite(x) | ((timed.x > 0) & (x < np.finfo(float).tiny))
    lost[:-1] |= ~np.isfinite(u)
    if lost.any() or not math.isfinite(times[-1]):
        i = int(np.flatnonzero(lost)[0]) if lost.any() else x.size - 1
        raise ValueError(f"the path speed s' of this motion leaves the float range at grid index {i} (s = "
                         f"{timed.grid[i]:.6g}): s'^2 = 2**{math.log2(max(timed.x[i], 1e-300)) - 2 * e:.0f}. Reparametrize the "
                         f"path so that s spans a range on the scale of its motion (e.g. s in [0, 1] or the arc "
                         f"length), or give limits in units on the path's scale")
    return dataclasses.replace(timed, x=x, u=u, times=times, controllable=controllable, feasible=feasible,
                               vmax=vmax, amax=amax)
