"""armtraj: kinematics and trajectory generation for serial manipulators.

SymPy derives the DH kinematics and the interpolation coefficients; the
numeric functions are lambdified from those expressions. The reproduction of
the paper ("Analyzing different trajectory generation methods for serial
manipulators") lives apart, in :mod:`armtraj.paper`.
"""

from .frames import joint_origins
from .kinematics import Manipulator, articulated, cartesian
from .limits import check_limits, trapezoid
from .mapping import Motion, joint_to_task, task_to_joint
from .metrics import abs_peaks, chord_deviation, max_step, path_length
from .trajectory import Segment, Trajectory, cubic, lspb, quintic
from .via import lspb_via, polynomial_through, spline_through

__all__ = [
    "Manipulator",
    "articulated",
    "cartesian",
    "Segment",
    "Trajectory",
    "cubic",
    "quintic",
    "lspb",
    "Motion",
    "task_to_joint",
    "joint_to_task",
    "joint_origins",
    "abs_peaks",
    "path_length",
    "chord_deviation",
    "max_step",
    "trapezoid",
    "check_limits",
    "polynomial_through",
    "lspb_via",
    "spline_through",
]
__version__ = "0.1.0"
