"""Well-known arms as DH tables (data, not code), plus the paper's two arms.

The parameters are those of the Robotics Toolbox for Python's DH models of the
same name (roboticstoolbox-python 1.5.0, ``roboticstoolbox/models/DH/*.py``;
standard DH, metres and radians, identity base and tool), so poses and
Jacobians can be compared entry by entry (tests/lib/test_models.py).
"""

from __future__ import annotations

from math import pi

from .kinematics import articulated, cartesian
from .robot import Prismatic, Revolute, Robot, from_dh

__all__ = ["puma560", "ur5", "kr5", "irb140", "cobra600", "planar2", "articulated", "cartesian", "ALL"]

_DEG = pi / 180
_INCH = 0.0254


def puma560() -> Robot:
    """Unimation Puma 560 (Toolbox ``Puma560``: Corke & Armstrong-Helouvry's kinematics, qlim in rad).

    >>> puma560().n
    6
    """
    return from_dh(
        [
            Revolute(d=26.45 * _INCH, a=0.0, alpha=pi / 2, qlim=(-160 * _DEG, 160 * _DEG)),
            Revolute(d=0.0, a=0.4318, alpha=0.0, qlim=(-45 * _DEG, 225 * _DEG)),
            Revolute(d=0.15005, a=0.0203, alpha=-pi / 2, qlim=(-225 * _DEG, 45 * _DEG)),
            Revolute(d=0.4318, a=0.0, alpha=pi / 2, qlim=(-110 * _DEG, 170 * _DEG)),
            Revolute(d=0.0, a=0.0, alpha=-pi / 2, qlim=(-100 * _DEG, 100 * _DEG)),
            Revolute(d=0.0, a=0.0, alpha=0.0, qlim=(-266 * _DEG, 266 * _DEG)),
        ],
        name="Puma 560",
    )


def ur5() -> Robot:
    """Universal Robots UR5 (Toolbox ``UR5``; no joint limits).

    >>> ur5().joint_types
    'RRRRRR'
    """
    a = [0.0, -0.42500, -0.39225, 0.0, 0.0, 0.0]
    d = [0.089459, 0.0, 0.0, 0.10915, 0.09465, 0.0823]
    alpha = [pi / 2, 0.0, 0.0, pi / 2, -pi / 2, 0.0]
    return from_dh([Revolute(d=d[j], a=a[j], alpha=alpha[j]) for j in range(6)], name="UR5")


def kr5() -> Robot:
    """KUKA KR5 (Toolbox ``KR5``).

    >>> kr5().n
    6
    """
    return from_dh(
        [
            Revolute(a=0.18, d=0.4, alpha=-pi / 2, qlim=(-155 * _DEG, 155 * _DEG)),
            Revolute(a=0.6, d=0.0, alpha=0.0, qlim=(-180 * _DEG, 65 * _DEG)),
            Revolute(a=0.12, d=0.0, alpha=pi / 2, qlim=(-15 * _DEG, 158 * _DEG)),
            Revolute(a=0.0, d=-0.62, alpha=-pi / 2, qlim=(-350 * _DEG, 350 * _DEG)),
            Revolute(a=0.0, d=0.0, alpha=pi / 2, qlim=(-130 * _DEG, 130 * _DEG)),
            Revolute(a=0.0, d=-0.115, alpha=pi, qlim=(-350 * _DEG, 350 * _DEG)),
        ],
        name="KR5",
    )


def irb140() -> Robot:
    """ABB IRB 140 (Toolbox ``IRB140``).

    >>> irb140().n
    6
    """
    d1, a1, a2, d4, d6 = 0.352, 0.070, 0.360, 0.380, 0.065
    return from_dh(
        [
            Revolute(d=d1, a=a1, alpha=-pi / 2, qlim=(-180 * _DEG, 180 * _DEG)),
            Revolute(d=0.0, a=a2, alpha=0.0, qlim=(-100 * _DEG, 100 * _DEG)),
            Revolute(d=0.0, a=0.0, alpha=-pi / 2, qlim=(-220 * _DEG, 60 * _DEG)),
            Revolute(d=d4, a=0.0, alpha=pi / 2, qlim=(-200 * _DEG, 200 * _DEG)),
            Revolute(d=0.0, a=0.0, alpha=-pi / 2, qlim=(-120 * _DEG, 120 * _DEG)),
            Revolute(d=d6, a=0.0, alpha=0.0, qlim=(-400 * _DEG, 400 * _DEG)),
        ],
        name="IRB 140",
    )


def cobra600() -> Robot:
    """Omron Adept Cobra 600 SCARA (Toolbox ``Cobra600``): R, R, P, R.

    >>> cobra600().joint_types
    'RRPR'
    """
    return from_dh(
        [
            Revolute(d=0.387, a=0.325, qlim=(-50 * _DEG, 50 * _DEG)),
            Revolute(a=0.275, alpha=pi, qlim=(-88 * _DEG, 88 * _DEG)),
            Prismatic(qlim=(0.0, 0.210)),
            Revolute(),
        ],
        name="Cobra 600",
    )


def planar2(a1: float = 1.0, a2: float = 1.0) -> Robot:
    """Planar two-link arm (Toolbox ``Planar2``, links ``a1``, ``a2`` in m).

    >>> planar2().fk([0.0, 0.0]).tolist()
    [2.0, 0.0, 0.0]
    """
    return from_dh([Revolute(a=a1), Revolute(a=a2)], name="planar 2-link")


#: Every model here, by name (the paper's arms with their default lengths).
ALL = {
    "puma560": puma560,
    "ur5": ur5,
    "kr5": kr5,
    "irb140": irb140,
    "cobra600": cobra600,
    "planar2": planar2,
    "articulated": articulated,
    "cartesian": cartesian,
}
