"""armtraj: kinematics and trajectory generation for serial manipulators.

SymPy derives the DH kinematics and the interpolation coefficients; the
numeric functions are lambdified from those expressions. Everything here is
the reusable library; the reproduction of the paper ("Analyzing different
trajectory generation methods for serial manipulators") lives apart, in
:mod:`armtraj.paper`.

Where the names live: every motion in time is an
:class:`armtraj.TrajectoryLike` and every path an :class:`armtraj.GeometricPath`
(:mod:`armtraj.interfaces`); robots from DH tables in
:mod:`armtraj.robot` (``from_dh``, ``Robot``: pose, Jacobians, ``robot.limits``)
with their numeric IK in :mod:`armtraj.ik` and their dynamics in
:mod:`armtraj.dynamics`; robots from URDF files in :mod:`armtraj.urdf`
(``from_urdf``, ``read_urdf``); named arms with their makers' limits in
:mod:`armtraj.models`; the paper's two arms with their closed forms in
:mod:`armtraj.kinematics`; piecewise polynomials in :mod:`armtraj.trajectory` and samples in
:mod:`armtraj.samples`; point-to-point generators in :mod:`armtraj.generators`
and the jerk-limited S-curve in :mod:`armtraj.scurve`; paths through waypoints
in :mod:`armtraj.via` (exact) and :mod:`armtraj.blend` (blended within a
deviation); curves timed by a scalar in :mod:`armtraj.path` and tool poses in
:mod:`armtraj.poses`; mapping between spaces in :mod:`armtraj.mapping`;
time-optimal timing along a path in :mod:`armtraj.timing`; limits and motion
checks in :mod:`armtraj.limits`; measurements in :mod:`armtraj.metrics`; the
SymPy layer in :mod:`armtraj.symbolic`.
"""

from . import models
from ._version import __version__
from .frames import joint_origins
from .interfaces import GeometricPath, TrajectoryLike, as_path
from .generators import cubic, lspb, lspb_with_blend, quintic, trapezoid
from .kinematics import Manipulator, articulated, cartesian
from .limits import (
    AxisLimit,
    LimitReport,
    Limits,
    MotionCheck,
    PositionLimit,
    ProfilePeaks,
    check_limits,
    check_motion,
    profile_peaks,
)
from .mapping import Motion, joint_to_task, task_to_joint  # Motion: the older name of Samples, not exported
from .metrics import (
    abs_peaks,
    acceleration_jumps,
    chord_deviation,
    max_step,
    oscillation,
    path_length,
    waypoint_chord_deviation,
    waypoint_miss,
)
from .path import PathTrajectory, circle, circle_trajectory, path_trajectory
from .poses import PosePath, nearest_rotation, pose_path, rotation_from_rotvec
from .ik import IKResult
from .robot import AxisJoint, Prismatic, Revolute, Robot, from_dh
from .urdf import TWO_LINK_URDF, UrdfChain, from_urdf, read_urdf
from .scurve import ruckig_duration, scurve
from .timing import (
    JointPath,
    TimeOptimal,
    duration_lower_bound,
    joint_path,
    limit_ratios,
    straight_path,
    time_optimal,
    toppra_reference,
    velocity_limit_curve,
)
from .timing.dynamic import tool_speeds, torques
from .timing.jerk_cusps import cusp_pieces
from .trajectory import Samples, Segment, Trajectory, concatenate
from .blend import BlendedPath, blend_through
from .tool_blend import ToolBlendPath, tool_blend
from .via import lspb_via, min_amax, polynomial_through, spline_through

__all__ = [
    "__version__",
    # robots
    "Robot",
    "Revolute",
    "Prismatic",
    "from_dh",
    "from_urdf",
    "AxisJoint",
    "models",
    "Manipulator",
    "articulated",
    "cartesian",
    "joint_origins",
    "IKResult",
    "read_urdf",
    "UrdfChain",
    "TWO_LINK_URDF",
    "ChainJoint",
    # the two interfaces: every path and every motion in time
    "GeometricPath",
    "TrajectoryLike",
    "as_path",
    # the result type and its ways out
    "Segment",
    "Trajectory",
    "Samples",
    "concatenate",
    # point to point
    "cubic",
    "quintic",
    "lspb",
    "lspb_with_blend",
    "trapezoid",
    "scurve",
    "ruckig_duration",
    "minimum_time_solution",
    # through waypoints
    "polynomial_through",
    "lspb_via",
    "spline_through",
    "min_amax",
    "blend_through",
    "BlendedPath",
    "tool_blend",
    "ToolBlendPath",
    # curves timed by a scalar, and mapping between spaces
    "PathTrajectory",
    "path_trajectory",
    "circle_trajectory",
    "circle",
    "PosePath",
    "pose_path",
    "nearest_rotation",
    "rotation_from_rotvec",
    "task_to_joint",
    "joint_to_task",
    # retiming along a path
    "time_optimal",
    "TimeOptimal",
    "joint_path",
    "JointPath",
    "straight_path",
    "duration_lower_bound",
    "cusp_pieces",
    "limit_ratios",
    "velocity_limit_curve",
    "toppra_reference",
    "torques",
    "tool_speeds",
    # limits and measurements
    "Limits",
    "check_limits",
    "check_motion",
    "MotionCheck",
    "LimitReport",
    "AxisLimit",
    "PositionLimit",
    "profile_peaks",
    "ProfilePeaks",
    "abs_peaks",
    "path_length",
    "chord_deviation",
    "max_step",
    "waypoint_miss",
    "waypoint_chord_deviation",
    "acceleration_jumps",
    "oscillation",
]

#: Names whose modules import SymPy, loaded on first use so that ``import armtraj`` does not import it.
_LAZY = {"ChainJoint": "armtraj.symbolic.chain", "minimum_time_solution": "armtraj.symbolic.interpolation"}


def __getattr__(name: str):
    """``armtraj.ChainJoint`` and ``armtraj.minimum_time_solution``, imported from the SymPy layer when first asked."""
    if name in _LAZY:
        import importlib

        value = getattr(importlib.import_module(_LAZY[name]), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'armtraj' has no attribute {name!r}")
