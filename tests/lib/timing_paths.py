"""Paths the timing tests share (tests/lib/test_timing*.py import them by name: tests/lib is on pytest's pythonpath)."""

from __future__ import annotations

import numpy as np

from armtraj.interfaces import GeometricPath


class KnotlessPath(GeometricPath):
    """A scipy spline read as a path that names no knots (``breakpoints`` None): time_optimal must find or
    survive the jumps of its second derivative without being told where they are."""

    def __init__(self, sp):
        self._sp = sp
        self._range = float(sp.x[0]), float(sp.x[-1])

    t0 = property(lambda self: self._range[0])
    tf = property(lambda self: self._range[1])
    n_axes = property(lambda self: int(self._sp.c.shape[-1]))

    def __call__(self, s):
        return self._sp(np.asarray(s, dtype=float))

    def evaluate(self, s):
        s = np.asarray(s, dtype=float)
        return self._sp(s), self._sp(s, 1), self._sp(s, 2)
