"""The symbolic layer: SymPy only, nothing numeric.

- :mod:`armtraj.symbolic.kinematics`: DH transforms, positions, ``J_v`` and its rate (paper Sec. II);
- :mod:`armtraj.symbolic.interpolation`: the constraint tables of the polynomials and LSPB, solved
  (paper Secs. IV, VI-A);
- :mod:`armtraj.symbolic.via`: via-point blends (Craig Sec. 7.3), the spline knot condition and the
  paper's circle (Secs. VI-VII).

The kinematics and interpolation names are re-exported here (``armtraj.symbolic.cubic_solution``);
the via-point derivations stay in their submodule, whose symbols (``t_b``, ``A``, ...) carry other
assumptions.
"""

from . import via
from .interpolation import *  # noqa: F401,F403  (the documented re-export of the two submodules)
from .interpolation import __all__ as _interp_all
from .interpolation import a0, af, p0, pf, t, t0, tb, tf, V, v0, vf  # noqa: F401
from .kinematics import *  # noqa: F401,F403
from .kinematics import __all__ as _kin_all

__all__ = [*_kin_all, *_interp_all, "via"]
