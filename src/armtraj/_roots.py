"""The one scalar root finder that two planners share: regula falsi with the Illinois modification.

:func:`armtraj.scurve` uses it to find where the covered distance of an axis' fastest
velocity change is smallest (the sign change of its slope), and
:func:`armtraj.time_optimal` to minimise the time of two grid intervals over the
path speed between them (the sign change of the time's derivative). Both hand it an
increasing function with a sign change inside a bracket; it keeps the bracket, takes
the secant point in it (halving the stale end's value when the same end moves twice:
the Illinois rule, which keeps the convergence superlinear), and bisects where the
secant leaves the bracket or the low end's value is ``-inf``.
"""

from __future__ import annotations

import math
from typing import Callable


def illinois(f: Callable[[float], float], lo: float, hi: float, flo: float, fhi: float, rtol: float,
             max_iter: int) -> tuple[float, float, float]:
    """The zero crossing of an increasing ``f`` in ``[lo, hi]``, with ``f(lo) = flo < 0 <= f(hi) = fhi``.

    Parameters
    ----------
    f : callable
        ``f(x) -> float``, increasing on the bracket (``-inf`` allowed near ``lo``).
    lo, hi : float
        The bracket, ``lo < hi``.
    flo, fhi : float
        ``f(lo) < 0`` (or ``-inf``) and ``f(hi) >= 0``.
    rtol : float
        Stop when the bracket is at most ``rtol * hi`` wide.
    max_iter : int
        Most evaluations of ``f``.

    Returns
    -------
    (float, float, float)
        The final bracket ``(lo, hi)`` and the last point evaluated; all three equal
        where ``f`` is exactly zero there.

    Examples
    --------
    >>> lo, hi, x = illinois(lambda x: x * x - 2.0, 0.0, 2.0, -2.0, 2.0, 1e-15, 100)
    >>> abs(x - 2.0 ** 0.5) < 1e-14
    True
    """
    side = 0
    x = lo
    for _ in range(max_iter):
        x = hi - fhi * (hi - lo) / (fhi - flo) if math.isfinite(flo) and fhi != flo else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        fx = f(x)
        if fx == 0.0:
            return x, x, x
        if fx < 0.0:
            lo, flo = x, fx
            if side == -1:
                fhi *= 0.5
            side = -1
        else:
            hi, fhi = x, fx
            if side == 1:
                flo *= 0.5
            side = 1
        if hi - lo <= rtol * hi:
            break
    return lo, hi, x
