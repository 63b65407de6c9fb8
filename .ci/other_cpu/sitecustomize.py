"""Emulate a CPU whose transcendental functions round differently: put this folder on PYTHONPATH.

ARMTRAJ_ULP_NOISE=all moves every float64 result of numpy's sin, cos, tan, exp, log, power, ... and
math's by one ulp on about a quarter of its elements, chosen by a hash of the result's bits (so the
same input always gives the same output, as on a real machine); results with few bits (4.0, 0.5),
which every libm returns exactly, are left alone. ARMTRAJ_ULP_NOISE=svml does this for numpy only and
only on contiguous inputs, as numpy's AVX-512 (SVML) loops differ from libm on an Intel CPU. Used by
``make test-other-cpu OTHER_CPU="ARMTRAJ_ULP_NOISE=all PYTHONPATH=$PWD/.ci/other_cpu"`` (an absolute path:
nbval starts its kernels in book/).
"""
import os

if os.environ.get("ARMTRAJ_ULP_NOISE"):
    import math
    import numpy as np

    _MUL = np.uint64(0x9E3779B97F4A7C15)

    def _nudge(y):
        if not isinstance(y, (np.ndarray, np.floating)) or np.asarray(y).dtype != np.float64:
            return y
        a = np.asarray(y)
        bits = a.view(np.uint64) if a.ndim else np.array(a).reshape(1).view(np.uint64)
        h = (bits * _MUL) >> np.uint64(60)
        pick = (h & np.uint64(3)) == 0
        up = (h & np.uint64(4)) != 0
        flat = np.array(a, copy=True).reshape(-1)
        pick = pick.reshape(-1) & np.isfinite(flat) & (flat != 0)
        # a correctly rounded result with few bits (4.0, 0.5, 1.0) is what every libm and SVML return exactly
        pick &= (flat.view(np.uint64) & np.uint64((1 << 24) - 1)) != 0
        up = up.reshape(-1)
        flat[pick & up] = np.nextafter(flat[pick & up], np.inf)
        flat[pick & ~up] = np.nextafter(flat[pick & ~up], -np.inf)
        out = flat.reshape(a.shape)
        if isinstance(y, np.ndarray):
            if y.flags.writeable:
                y[...] = out
                return y
            return out
        return np.float64(out[()])

    class _Wrapped:
        def __init__(self, uf):
            self._uf = uf
            self.__name__ = uf.__name__
            self.__doc__ = uf.__doc__

        def __call__(self, *args, **kw):
            y = self._uf(*args, **kw)
            if os.environ.get("ARMTRAJ_ULP_NOISE") == "svml" and not all(
                    not isinstance(a, np.ndarray) or a.flags.c_contiguous for a in args):
                return y  # AVX-512: SVML on contiguous arrays only, libm (unperturbed) on strided ones
            return _nudge(y)

        def __getattr__(self, name):
            return getattr(self._uf, name)

    for name in ["sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "sinh", "cosh", "tanh",
                 "exp", "exp2", "expm1", "log", "log2", "log10", "log1p", "power", "hypot", "cbrt"]:
        setattr(np, name, _Wrapped(getattr(np, name)))

    def _wrap_math(f):
        def g(*args):
            y = f(*args)
            return float(_nudge(np.float64(y))) if isinstance(y, float) else y
        g.__name__ = f.__name__
        return g

    for name in [] if os.environ.get("ARMTRAJ_ULP_NOISE") == "svml" else ["sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "expm1",
                 "log", "log2", "log10", "log1p", "pow", "hypot", "cbrt"]:
        if hasattr(math, name):
            setattr(math, name, _wrap_math(getattr(math, name)))
