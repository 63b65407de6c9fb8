"""Numeric code from SymPy expressions: the one place that calls ``sympy.lambdify``.

Every numeric function of armtraj comes from here (STYLE: symbolic once,
numeric from it). Entries are lambdified one by one and assembled into an
array here, so constant entries broadcast over samples (a lambdified
``Matrix`` with constant entries does not, under numpy 2).
"""

from __future__ import annotations

import numpy as np
import sympy as sp

__all__ = ["lambdify_entries"]


def lambdify_entries(args, exprs, shape):
    """Numeric ``f(*args) -> array (..., *shape)`` from a flat list of SymPy entries.

    Each entry is lambdified (``cse=True``) and the array is assembled here, so
    constant entries broadcast over the samples (a lambdified ``Matrix`` with
    constant entries does not, under numpy 2).
    """
    f = sp.lambdify(args, list(exprs), "numpy", cse=True)

    shape = tuple(shape)

    k = len(shape)

    def numeric(*values):
        entries = f(*values)
        shapes = {np.shape(v) for v in values} - {()}
        lead = shapes.pop() if len(shapes) == 1 else np.broadcast_shapes(*shapes)
        # entry-major buffer: every entry is one contiguous run over the samples;
        # the result is a (..., *shape) view of it
        out = np.empty((len(entries),) + lead)
        for i, e in enumerate(entries):
            out[i] = e
        n = len(lead)
        return out.reshape(shape + lead).transpose(tuple(range(k, k + n)) + tuple(range(k)))

    return numeric
