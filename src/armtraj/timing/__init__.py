"""Time-optimal path parameterisation by reachability analysis (TOPP-RA).

Beyond the paper, which times its paths by a cubic or LSPB of a chosen
duration (Secs. V, VII): given the *geometry* ``q(s)`` of a path and joint
velocity and acceleration limits, find the fastest traversal ``s(t)``.
The algorithm is the reachability analysis of Pham and Pham, "A New
Approach to Time-Optimal Path Parameterization Based on Reachability
Analysis", IEEE T-RO 34(3), 2018 (TOPP-RA), on a grid
``s_0 < s_1 < ... < s_N`` of the path parameter:

- variables per grid interval: ``x_i = s'(s_i)^2`` and a constant path
  acceleration ``u_i = s''`` on ``[s_i, s_{i+1}]``, so that
  ``x_{i+1} = x_i + 2 Delta_i u_i`` (Pham & Pham eq. 3) and ``s(t)`` is
  piecewise quadratic in time;
- joint velocity ``q' s'`` and acceleration ``q' s'' + q'' s'^2`` (their
  eq. 1) are linear in ``(u, x)``: ``|q'_j| sqrt(x) <= vmax_j`` and
  ``|q'_j u + q''_j x| <= amax_j``;
- backward pass: the controllable sets ``K_i = [lo_i, hi_i]``, the speeds
  from which the end speed ``sdf`` can still be reached (their Sec. IV-A,
  eq. 12); forward pass: the greedy largest ``u_i`` that keeps
  ``x_{i+1}`` in ``K_{i+1}`` (their Sec. IV-B, eq. 14). With constraints
  at the grid points only, the greedy result is time-optimal for the
  discretised problem (their Theorem 3); with ours inside the intervals, see
  below.

The per-interval problems are linear programs in two variables; here they are
solved in closed form (Fourier-Motzkin elimination of ``u``, vectorised over
the grid with numpy), not by a generic LP solver.

**Any path.** A path is an :class:`armtraj.interfaces.GeometricPath` (``evaluate(s)
-> (q, q', q'')``, ``t0``, ``tf``, ``n_axes``, ``breakpoints``: an
:class:`armtraj.Trajectory`, read with its time axis as ``s``; a :class:`JointPath`),
a scipy piecewise polynomial (``CubicSpline``, ``CubicHermiteSpline``, ``PPoly``) or a
toppra path, the last two read through :func:`armtraj.interfaces.as_path`. Its *knots*, where ``q''`` may
jump or kink (a Hermite spline's, an :func:`armtraj.lspb_via` path's blend ends),
are read from ``breakpoints`` (or a scipy spline's ``x``); a path that names none
is searched for them (second differences of ``q''`` on the samples, then bisection:
:func:`armtraj.timing.knots.detect_knots`). Every knot gets a constraint point on each side, so the
limits hold with either side's ``q''``.

**Limits at every time, not only at the grid points.** Each interval's
constraints are imposed at points with the interval's own ``(u, x(s))``,
``x(s) = x_i + 2 (s - s_i) u``: its start (collocation), its end (``x_{i+1}``,
toppra's "interpolation" scheme), its middle and both sides of the
path's knots inside it (ours). Between constraint points a limit ratio may rise
above its values there; so each acceleration (and torque) row carries a *bump
margin*, half the largest second difference of its coefficients on the
interval's quarters (exact for a cubic spline, whose joint accelerations are
quadratic in ``s``), imposed as two rows per point (``|A u + B x| + c |u|`` is the
larger of ``|(A + c) u + B x|`` and ``|(A - c) u + B x|``:
:func:`armtraj.timing.problem.group_rows`), and each interval's speed limits are
lowered before the first solve by 1.5 times the excess of a speed riding the
velocity limit curve between constraint points (a property of the path and the
grid; where it is large, near a singularity, the interval first gets speed
constraint points at a finer spacing). After the solve every interval is read at its
quarters (at its eighths on a path that names no knots: they are searched for between
the samples), each signed limit ratio's peak between samples is estimated by the
parabola through neighbouring samples, and where a parabola may peak above the
limit (its error estimated from third differences) the true peak is found by
parabolic steps on the path itself (:func:`armtraj.timing.peaks.find_peaks`). In the
rare interval whose true peak still exceeds a limit (a margin read from samples
of a path that is not a cubic), the limit imposed at its constraint points is
lowered by twice the excess and the problem solved again. The margins cost about
the excess in duration (1e-4 at 100 grid points, 1e-6 at 1000), one solve on the
benchmark's paths. The result holds every limit to ``SAFETY / 2`` (5e-11
relative) at every sample, every climbed peak and every parabola's peak (less
twice its error estimate), between grid points too: the tests find no excess
above 1e-9 on 32 samples per interval and both sides of every knot;
``info["peak_ratio"]`` is the largest ratio found.

**The grid.** With ``n_grid`` given, the grid is uniform (as toppra's, for a
comparison on nearly the same grid) with the path's knots on it: the point
within 0.3 spacings of a knot moved onto it, the other knots added
(:func:`armtraj.timing.grid.snapped`), so that no constant ``s''`` must hold the limits on both
sides of a jump of ``q''``. By default (``n_grid=None``) it is chosen: the
path's knots on it, refined until the duration is estimated within ``grid_rtol``
(0.1 %) of the grid-converged one (``armtraj.timing.solve._auto_grid``: the estimate from the
last two solutions, and before each estimate a local refinement of every *dip*, a near stop
that one constant ``s''`` per interval leaves braking into a tightly curved blend), as Drake's
``Toppra::CalcGridPoints`` chooses its grid from the path. The tests compare it with a converged
duration on seeded blended paths (with cusps) and splines (``tests/lib/test_timing_auto.py``;
``benchmarks/bench_timing.py --grid`` on more).

**The forward pass, where greedy is not optimal.** A velocity limit inside an
interval couples ``x_i`` and ``x_{i+1}`` with a negative slope
(``(1 - f) x_i + f x_{i+1} <= xv(s_f)``), so the largest ``x_i`` can force a small
``x_{i+1}``: under a convex velocity limit curve the greedy pass zig-zags
(0.46 % too slow on the paper's line at 200 points). There the pass looks one
interval ahead (:func:`armtraj.timing.passes.forward_pass`); where it would leave zero speed at two
neighbouring grid points (a stop: infinite time), the inner one's controllable
set is cut and the passes repeated. :func:`duration_lower_bound` gives a lower
bound on the duration of every time law that holds the limits.

**A robot's limits.** ``time_optimal(path, limits=robot.limits)`` takes the rate limits
from an :class:`armtraj.Limits` where ``vmax`` / ``amax`` are not given, and holds the
path to its position range (refused, or reported with ``on_limit="report"``). The
result, :class:`TimeOptimal`, is an :class:`armtraj.interfaces.TrajectoryLike`
(``at_rate``, ``plot``, an exact ``to_ppoly`` along a piecewise polynomial path).

**Torque and tool-speed limits.** ``time_optimal(path, vmax, amax, robot=robot,
effort=tau_max, tool_speed=(v_max, w_max))`` adds joint torque limits (rows
``|a u + b x + c| <= effort`` with the dynamics' coefficients and the gravity load as
an offset: one-sided rows, ``-alpha_lo - beta x <= u <= alpha - beta x``) and the
tool's speed limits (caps on ``x`` beside the joint velocity caps), at the same
constraint points and with the same check between them
(:mod:`armtraj.timing.dynamic`); ``info["binding"]`` says which kind binds in each
grid interval.

**The modules, one step each** (toppra's and ruckig's layout):

=================  ==========================================================================
``path_geometry``  the path protocol read (:func:`~armtraj.timing.path_geometry.check_path`), :func:`straight_path`,
                   :func:`joint_path` / :class:`JointPath` (task space through the IK)
``inputs``         checks of limits, path speeds, grid sizes
``path_limits``    ``limits=`` read; the path's positions against ``[q_min, q_max]``
``knots``          the path's knots, named or found
``grid``           the grid: uniform with the knots on it, or chosen and halved
``rows``           one interval's constraint rows and their caps; the phase-plane helpers
``problem``        the discretised problem: derivatives at every sample, the rows
``passes``         the backward and forward passes
``peaks``          the true peaks between constraint points
``refine``         solve, check, tighten, solve again; constraint points near sharp peaks
``solve``          :func:`time_optimal`
``result``         :class:`TimeOptimal`, its exact PPoly
``dynamic``        torque and tool-speed limits: their rows' coefficients, :func:`torques`, :func:`tool_speeds`
``bound``          :func:`duration_lower_bound`
``peers``          :func:`toppra_path`, :func:`toppra_reference` (toppra on the same problem)
=================  ==========================================================================
"""

from .bound import duration_lower_bound
from .dynamic import tool_speeds, torques
from .path_geometry import JointPath, PathError, joint_path, straight_path
from .peers import toppra_path, toppra_reference
from .result import TimeOptimal
from .rows import limit_ratios, velocity_limit_curve
from .solve import time_optimal

__all__ = [
    "JointPath",
    "PathError",
    "TimeOptimal",
    "duration_lower_bound",
    "joint_path",
    "limit_ratios",
    "straight_path",
    "time_optimal",
    "toppra_path",
    "toppra_reference",
    "tool_speeds",
    "torques",
    "velocity_limit_curve",
]
