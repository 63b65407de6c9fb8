"""The paper's data, transcribed from its text: parameters, printed equations and figure captions.

Everything here is typed in *from the paper* ("Analyzing different trajectory
generation methods for serial manipulators"), never from armtraj's output, so
the book can set the two side by side. Where the PDF extraction lost a minus
sign (two terms separated only by a space, see ``shared/paper/README.md``)
the sign is restored and the entry lists it in ``restored``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = [
    "LINK_LENGTHS",
    "Experiment1",
    "Experiment2",
    "Experiment3",
    "EXPERIMENT_1",
    "EXPERIMENT_2",
    "EXPERIMENT_3",
    "PrintedEquations",
    "PRINTED_EXPERIMENT_1",
    "FIGURES",
    "caption",
    "circle_point",
    "printed_kinematics",
]

#: Sec. V: l1 = l2 = l3 = 0.3 m for both manipulators.
LINK_LENGTHS = (0.3, 0.3, 0.3)


@dataclass(frozen=True)
class Experiment1:
    """Sec. V, point-to-point: end-effector start/end points (m) and times (s), LSPB limits."""

    t0: float = 0.0
    tf: float = 10.0
    x_start: tuple = (0.2, 0.01, 0.7)
    x_end: tuple = (-0.2, 0.01, 0.5)
    #: Sec. V-B: max end-effector velocity (m/s), both robots
    vmax_task: float = 0.05
    #: Sec. V-B: max joint velocity, articulated (rad/s) and cartesian (m/s)
    vmax_joint: tuple = (("articulated", 0.5), ("cartesian", 0.05))

    def joint_vmax(self, kind: str) -> float:
        return dict(self.vmax_joint)[kind]


EXPERIMENT_1 = Experiment1()


@dataclass(frozen=True)
class Experiment2:
    """Sec. VI, two waypoints; LSPB acceleration limits of Sec. VI-B."""

    times: tuple = (0.0, 10.0, 20.0, 30.0)
    points: tuple = ((0.2, 0.01, 0.7), (0.4, 0.20, 0.5), (-0.2, 0.20, 0.5), (-0.2, 0.01, 0.5))
    amax_task: float = 0.025  # m/s^2
    amax_joint: float = 0.05  # rad/s^2 (used for both robots' joints in the paper)


EXPERIMENT_2 = Experiment2()


@dataclass(frozen=True)
class Experiment3:
    """Sec. VII, the circle x^2 + (z - 0.2)^2 = 0.1^2, y = 0.5, once round in 10 s from rest to rest."""

    radius: float = 0.1
    center: tuple = (0.0, 0.5, 0.2)
    t0: float = 0.0
    tf: float = 10.0
    theta0: float = 0.0
    thetaf: float = 2 * np.pi


EXPERIMENT_3 = Experiment3()


def circle_point(theta, exp: Experiment3 = EXPERIMENT_3):
    """Sec. VII parametric form: ``x = r cos(theta)``, ``y = 0.5``, ``z = 0.2 + r sin(theta)``."""
    theta = np.asarray(theta, dtype=float)
    cx, cy, cz = exp.center
    return np.stack(
        [cx + exp.radius * np.cos(theta), np.full_like(theta, cy), cz + exp.radius * np.sin(theta)], axis=-1
    )


@dataclass(frozen=True)
class PrintedEquations:
    """One equation set as printed in Sec. V.

    ``segments`` holds, per time segment, one coefficient tuple per axis
    (highest power first, absolute time), or ``None`` where the paper writes
    the segment symbolically (the LSPB linear segment
    ``q(t_b) + q'(t_b)(t - t_b)``). ``restored`` lists the minus signs
    restored from the extraction.
    """

    robot: str
    space: str
    method: str
    figure: int
    segments: tuple
    blend_time: float | None = None
    restored: tuple = ()


_LIN = None  # the linear LSPB segment is printed symbolically

PRINTED_EXPERIMENT_1 = (
    # Sec. V-A, cubic. Coefficients (t^3, t^2, t, 1).
    PrintedEquations(
        "articulated", "joint", "cubic", 6,
        (((-0.0061, 0.0913, 0.0, 0.0500), (-0.0013, 0.0202, 0.0, -0.3772), (0.0014, -0.0210, 0.0, -1.4589)),),
        restored=("q2: '0.0202t^2 0.3772'", "q3: '+0.0014t^3 0.0210t^2 1.4589'"),
    ),
    PrintedEquations(
        "articulated", "task", "cubic", 7,
        (((0.0008, -0.0120, 0.0, 0.2000), (0.0, 0.0, 0.0, 0.0100), (0.0004, -0.0060, 0.0, 0.7000)),),
        restored=("x: '+0.0008t^3 0.0120t^2'", "z: '+0.0004t^3 0.0060t^2'"),
    ),
    PrintedEquations(
        "cartesian", "joint", "cubic", 8,
        (((-0.0004, -0.0060, 0.0, 0.4000), (0.0008, -0.0120, 0.0, -0.1000), (0.0, 0.0, 0.0, -0.3100)),),
        restored=("q1: '-0.0004t^3 0.0060t^2'", "q2: '+0.0008t^3 0.0120t^2 0.1000'"),
    ),
    PrintedEquations(
        "cartesian", "task", "cubic", 9,
        (((0.0008, -0.0120, 0.0, 0.2000), (0.0, 0.0, 0.0, 0.0100), (0.0004, -0.0060, 0.0, 0.7000)),),
        restored=("z: '0.0004t^3 0.0060t^2'",),
    ),
    # Sec. V-B, LSPB. Coefficients (t^2, t, 1) of the first and last blends.
    PrintedEquations(
        "articulated", "joint", "lspb", 10,
        (
            ((0.0638, 0.0, 0.05), (0.0141, 0.0, -0.3772), (-0.0147, 0.0, -1.4589)),
            _LIN,
            ((-0.0638, 1.2766, -3.2914), (-0.0141, 0.2820, -1.1154), (0.0147, -0.2939, -0.6896)),
        ),
        blend_time=3.9166,
        restored=(
            "q2: '0.0141t^2 0.3772'", "q3: '-0.0147t^2 1.4589'", "q1: '1.2766t 3.2914'",
            "q2: '0.2820t 1.1154'", "q3: '0.0147t^2 0.2939t 0.6896'",
        ),
    ),
    PrintedEquations(
        "articulated", "task", "lspb", 11,
        (
            ((-0.0125, 0.0, 0.2000), (0.0, 0.0, 0.0100), (-0.0063, 0.0, 0.7000)),
            _LIN,
            ((0.0125, -0.2500, 1.0500), (0.0, 0.0, 0.0100), (0.0063, -0.1250, 1.1250)),
        ),
        blend_time=2.0,
        restored=("x: '0.0125t^2 0.2500t'", "z: '0.0063t^2 0.1250t'"),
    ),
    PrintedEquations(
        "cartesian", "joint", "lspb", 12,
        (
            ((-0.0063, 0.0, 0.4000), (-0.0125, 0.0, -0.1000), (0.0, 0.0, -0.31)),
            _LIN,
            ((0.0063, -0.1250, 0.8250), (0.0125, -0.2500, 0.7500), (0.0, 0.0, -0.31)),
        ),
        blend_time=2.0,
    ),
    PrintedEquations(
        "cartesian", "task", "lspb", 13,
        (
            ((-0.0125, 0.0, 0.2000), (0.0, 0.0, 0.0100), (-0.0063, 0.0, 0.7000)),
            _LIN,
            ((0.0125, -0.2500, 1.0500), (0.0, 0.0, 0.0100), (0.0063, -0.1250, 1.1250)),
        ),
        blend_time=2.0,
        restored=("x: '0.0125t^2 0.2500t'", "z: '0.0063t^2 0.1250t'"),
    ),
)

#: Captions of the figures this book regenerates, as printed in the paper.
FIGURES = {
    6: "Articulated Manipulator: Point-to-Point motion in Joint Space with cubic interpolation",
    7: "Articulated Manipulator : Point-to-Point motion in Task Space with cubic interpolation",
    8: "Cartesian Manipulator: Point-to-Point motion in Joint Space with cubic interpolation",
    9: "Cartesian Manipulator: Point-to-Point motion in Task Space with cubic interpolation",
    10: "Articulated Manipulator: Point-to-Point motion in Joint Space with LSPB interpolation",
    11: "Articulated Manipulator: Point-to-Point motion in Task Space with LSPB interpolation",
    12: "Cartesian Manipulator : Point-to-Point motion in Joint Space with LSPB interpolation",
    13: "Cartesian Manipulator : Point-to-Point motion in Task Space with LSPB interpolation",
    14: "Cartesian Manipulator: Trajectory Generation Joint Space and Task Space are identical "
    "(Note: For visual representation different start and end points have been used)",
    15: "Articulated Manipulator : Joint Space(Left) vs Task Space(Right) Point-to-Point polynomial "
    "trajectory generation",
    16: "Articulated Manipulator: Point-to-Point with waypoints motion in Joint Space with Polynomial interpolation",
    17: "Articulated Manipulator: Point-to-Point with waypoints motion in Task Space with Polynomial interpolation",
    18: "Cartesian Manipulator : Point-to-Point with waypoints motion in Joint/Task Space with Polynomial "
    "interpolation",
    19: "Articulated Manipulator: Point-to-Point with waypoints motion in Joint Space with LSPB interpolation",
    20: "Articulated Manipulator: Point-to-Point with waypoints motion in Task Space with LSPB interpolation",
    21: "Cartesian Manipulator : Point-to-Point with waypoints motion in Joint/Task Space with LSPB interpolation",
    22: "Articulated Manipulator : Joint Space(Left) vs Task Space(Right) Point-to-Point with waypoints "
    "polynomial trajectory generation",
    23: "Articulated Manipulator : Joint Space(Left) vs Task Space(Right) Point-to-Point with waypoints LSPB "
    "trajectory generation",
    24: "Articulated Manipulator: Circular Path",
    25: "Articulated Manipulator: Circular Path",
}


def caption(number: int) -> str:
    """``"Fig. N: <the paper's caption>"``."""
    return f"Fig. {number}: {FIGURES[number]}"


def printed_kinematics(kind: str):
    """The paper's printed FK (3x1) and J_v (3x3) of Sec. II, transcribed as SymPy.

    Written in the same symbols as :attr:`armtraj.Manipulator.symbols`
    (``q1..q3`` real, ``l1..l3`` positive).

    >>> fk, jv = printed_kinematics("cartesian")
    >>> fk.T
    Matrix([[l2 + q2, -l3 - q3, l1 + q1]])
    """
    import sympy as sp

    q1, q2, q3 = sp.symbols("q1:4", real=True)
    l1, l2, l3 = sp.symbols("l1:4", positive=True)
    c, s = sp.cos, sp.sin
    if kind == "cartesian":
        return sp.Matrix([l2 + q2, -l3 - q3, l1 + q1]), sp.Matrix([[0, 1, 0], [0, 0, -1], [1, 0, 0]])
    if kind != "articulated":
        raise ValueError(f"kind must be 'articulated' or 'cartesian', got {kind!r}")
    r = l3 * c(q2 + q3) + l2 * c(q2)
    fk = sp.Matrix([c(q1) * r, s(q1) * r, l1 - l3 * s(q2 + q3) - l2 * s(q2)])
    jv = sp.Matrix(
        [
            [-s(q1) * r, -c(q1) * (l3 * s(q2 + q3) + l2 * s(q2)), -l3 * s(q2 + q3) * c(q1)],
            [c(q1) * r, -s(q1) * (l3 * s(q2 + q3) + l2 * s(q2)), -l3 * s(q2 + q3) * s(q1)],
            [0, -l3 * c(q2 + q3) - l2 * c(q2), -l3 * c(q2 + q3)],
        ]
    )
    return fk, jv
