"""The units a plan runs in: powers of two of the user's, where the problem's limits are near 1."""

from __future__ import annotations

import math

import numpy as np


#: Limits (in any units) within which a problem is planned in the user's units: 2**-4, 2**4.
_AS_GIVEN = (0.0625, 16.0)


class PlanUnits:
    """Power-of-two units of one problem: time ``2**time`` s, and per axis length ``2**length[i]``.

    Scaling by a power of two is exact in floating point (away from overflow
    and subnormals), and so is every quantity the planners derive from the
    scaled inputs wherever their arithmetic is homogeneous in the units; with
    ``length[i] - time`` even, the square roots of velocities and jerks they
    take are exact too. The time unit is the geometric mean over the axes of
    ``sqrt(vmax / jmax)`` (between the jerk phase ``amax / jmax`` and the
    acceleration phase ``vmax / amax``), each length unit makes the axis'
    ``amax`` about 1: a problem and the same problem in other units are planned
    as the same problem, to within factors of 4 (but for a brake's margin,
    Ruckig's 2.2e-14 s, in the user's seconds whatever the units, as Ruckig's:
    :func:`armtraj.scurve.accel_profiles.brake`). A problem whose limits all
    lie in :data:`_AS_GIVEN` (the range the unscaled fuzz kinds cover, limits
    U(0.08, 16)) is planned as given (``identity``).
    """

    __slots__ = ("time", "length", "identity")

    def __init__(self, vmax, amax, jmax):
        n = len(vmax)
        lo, hi = _AS_GIVEN
        self.identity = (lo <= min(vmax) and max(vmax) <= hi and lo <= min(amax) and max(amax) <= hi
                         and lo <= min(jmax) and max(jmax) <= hi)
        if self.identity:
            self.time, self.length = 0, [0] * n
            return
        log2 = math.log2
        self.time = b = round(sum(log2(V / J) for V, J in zip(vmax, jmax)) / (2 * n))
        self.length = [b + 2 * round((log2(A) + b) / 2) for A in amax]  # log2(A tau^2) - b, rounded to even
        self.identity = b == 0 and not any(self.length)

    @classmethod
    def none(cls, n):
        """The user's own units."""
        units = cls.__new__(cls)
        units.time, units.length, units.identity = 0, [0] * n, True
        return units

    def to_plan(self, values, order):
        """Per-axis ``values`` of time order ``order`` (0 length, 1 velocity, ...) in plan units."""
        ldexp, b = math.ldexp, order * self.time
        return [ldexp(x, b - e) for x, e in zip(values, self.length)]

    def from_plan(self, values, order):
        ldexp, b = math.ldexp, order * self.time
        return [ldexp(x, e - b) for x, e in zip(values, self.length)]

    def times(self, values):
        """Times or durations (s) from plan units: a list of floats."""
        ldexp, b = math.ldexp, self.time
        return [ldexp(x, b) for x in values]

    def coefficients(self, local):
        """Local cubic coefficients ``(K, n, 4)`` from plan units (``c3 t^3 + c2 t^2 + c1 t + c0``)."""
        e = np.array(self.length)[None, :, None] - self.time * np.arange(3, -1, -1)[None, None, :]
        return np.ldexp(local, e)

    def info(self, info):
        """``info`` of a plan, its durations and jerks in the user's units."""
        out = dict(info)
        ldexp, b = math.ldexp, self.time
        for key in ("duration", "brake_duration"):
            if key in out:
                out[key] = ldexp(out[key], b)
        for key in ("axis_durations", "axis_min_durations", "brake_durations", "limits_hold_from"):
            if key in out:
                out[key] = [ldexp(x, b) for x in out[key]]
        if "phase_durations" in out:
            ph = out["phase_durations"]
            out["phase_durations"] = ([[ldexp(x, b) for x in axis] for axis in ph] if ph and type(ph[0]) is list
                                      else [ldexp(x, b) for x in ph])
        if "blocked_intervals" in out:
            out["blocked_intervals"] = [[(ldexp(lo, b), ldexp(hi, b)) for lo, hi in axis]
                                        for axis in out["blocked_intervals"]]
        if "axis_jerk" in out:
            out["axis_jerk"] = self.from_plan(out["axis_jerk"], 3)
        if "phase_jerks" in out:
            b = 3 * self.time
            out["phase_jerks"] = [[math.ldexp(j, e - b) for j in js] for js, e in zip(out["phase_jerks"], self.length)]
        if "path_limits" in out:
            b = self.time
            lim = out["path_limits"]
            out["path_limits"] = {"velocity": math.ldexp(lim["velocity"], -b),
                                  "acceleration": math.ldexp(lim["acceleration"], -2 * b),
                                  "jerk": math.ldexp(lim["jerk"], -3 * b)}
        return out
