"""Benchmark: rigid-body dynamics (issue 20, deliverable 3). Prints markdown; ``section()`` returns it with the numbers.

Rows, all ratios from one run (benchmarks/timing.py measures contenders in turn):

1. per-sample cost of batched :func:`armtraj.dynamics.inverse_dynamics` (and ``mass_matrix``) over
   1e3 and 1e4 random states, against pinocchio's ``rnea`` (``crba``) called from Python in a loop
   (one call per state, the way a Python user calls it), for the Puma 560 with its published
   inertials, a random 7-joint DH arm, and the UR5 and the Panda read from their URDFs
   (``armtraj.from_urdf``, tests/data/urdf; pinocchio reads the same file, the Panda's finger
   joints locked); the goal is at most 1.0x pinocchio's per-sample cost;
2. cold start: a new process importing armtraj.dynamics and evaluating the four functions once
   for the Puma 560 and for the Panda read from its URDF (seven joints: the largest derivation),
   with the generated code in the disk cache (goal: under 1 s) and with an empty cache (the
   first derivation ever).

The mass matrix is generated from the composite-rigid-body recursion, the other three from
Newton-Euler (armtraj._dynamics_codegen); the generated code frees each intermediate after its
last use, so a chunk's working set stays in the CPU's cache.

Run: ``.venv/bin/python benchmarks/bench_dynamics.py`` (needs pinocchio, ``pip install pin``).
Not a timed test: the machine's load moves both contenders; read the ratios.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from timing import cold_start, measure  # noqa: E402

from armtraj import Revolute, from_dh  # noqa: E402
from armtraj.dynamics import Inertials, inverse_dynamics, mass_matrix, puma560_inertials, to_pinocchio  # noqa: E402
from armtraj.models import puma560  # noqa: E402

SIZES = (1_000, 10_000)
N_LOOP = 1_000  # pinocchio's loop: states per timed call


def random_arm7(seed=7):
    rng = np.random.default_rng(seed)
    rows = [Revolute(d=rng.uniform(-0.4, 0.4), a=rng.uniform(-0.4, 0.4), alpha=rng.uniform(-np.pi, np.pi)) for _ in range(7)]
    inertia = []
    for _ in range(7):
        Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        inertia.append(Q @ np.diag([0.02, 0.03, 0.04]) @ Q.T)
    inertia = np.array(inertia)
    links = Inertials(mass=rng.uniform(0.5, 5, 7), com=rng.uniform(-0.1, 0.1, (7, 3)),
                      inertia=0.5 * (inertia + np.swapaxes(inertia, 1, 2)))
    return from_dh(rows, name="random 7-joint"), links


URDF = Path(__file__).resolve().parents[1] / "tests" / "data" / "urdf"


def urdf_arm(file, tip):
    """``(robot, inertials, pinocchio model)`` of a URDF: joints off the chain locked at neutral for pinocchio."""
    import pinocchio as pin

    from armtraj.robot import from_urdf

    robot = from_urdf(URDF / file, tip=tip)
    model = pin.buildModelFromUrdf(str(URDF / file))
    locked = [j for j in range(1, model.njoints) if model.names[j] not in robot.joint_names]
    if locked:
        model = pin.buildReducedModel(model, locked, pin.neutral(model))
    return robot, robot.inertials, model


def arms():
    """``{name: (robot, inertials, pinocchio model)}``."""
    out = {}
    for name, (robot, links) in {"Puma 560": (puma560(), puma560_inertials()), "random 7-joint": random_arm7()}.items():
        out[name] = (robot, links, to_pinocchio(robot, links))
    out["UR5 (URDF)"] = urdf_arm("ur5_robot.urdf", "tool0")
    out["Panda (URDF)"] = urdf_arm("panda.urdf", "panda_hand_tcp")
    return out


def rows_per_sample():
    import pinocchio as pin

    out = {}
    for name, (robot, links, model) in arms().items():
        data = model.createData()
        rng = np.random.default_rng(0)
        n = robot.n
        q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, max(SIZES), n))
        inverse_dynamics(robot, links, q[:2], qd[:2], qdd[:2])  # derive / load the code first
        mass_matrix(robot, links, q[:2])
        Q, QD, QDD = q[:N_LOOP].copy(), qd[:N_LOOP].copy(), qdd[:N_LOOP].copy()

        def pin_rnea():
            for k in range(N_LOOP):
                pin.rnea(model, data, Q[k], QD[k], QDD[k])

        def pin_crba():
            for k in range(N_LOOP):
                pin.crba(model, data, Q[k])

        contenders = [("pin_rnea", pin_rnea), ("pin_crba", pin_crba)]
        for m in SIZES:
            a, b, c = q[:m].copy(), qd[:m].copy(), qdd[:m].copy()
            contenders.append((f"tau_{m}", lambda a=a, b=b, c=c: inverse_dynamics(robot, links, a, b, c)))
            contenders.append((f"M_{m}", lambda a=a: mass_matrix(robot, links, a)))
        res = measure(contenders)
        row = {"pin_rnea_us": 1e6 * res["pin_rnea"].median / N_LOOP, "pin_crba_us": 1e6 * res["pin_crba"].median / N_LOOP}
        for m in SIZES:
            row[f"tau_{m}_us"] = 1e6 * res[f"tau_{m}"].median / m
            row[f"M_{m}_us"] = 1e6 * res[f"M_{m}"].median / m
        out[name] = row
    return out


COLD_ROBOTS = {  # Python code that makes ``r``, ``L`` and ``q`` in a new process
    "Puma 560": "from armtraj.models import puma560; from armtraj.dynamics import puma560_inertials; "
                "r, L, q = puma560(), puma560_inertials(), np.zeros(6)",
    "Panda (URDF)": f"from armtraj.robot import from_urdf; r = from_urdf({str(URDF / 'panda.urdf')!r}, "
                    "tip='panda_hand_tcp'); L, q = r.inertials, np.zeros(7)",
}


def rows_cold_start():
    """``{arm: cold_start(...)}``: empty cache (derive, lambdify, write), then three processes that load the code."""
    four = ("from armtraj.dynamics import inverse_dynamics, mass_matrix, gravity, coriolis; "
            "inverse_dynamics(r, L, q, q, q); mass_matrix(r, L, q); gravity(r, L, q); coriolis(r, L, q, q)")
    return {name: cold_start(f"import numpy as np; {make}; {four}") for name, make in COLD_ROBOTS.items()}


def section() -> tuple[str, dict]:
    per, cold = rows_per_sample(), rows_cold_start()
    lines = ["## Rigid-body dynamics (issue 20): batched armtraj against pinocchio called in a loop", "",
             "| arm | what | pinocchio loop (us/state) | " + " | ".join(f"armtraj, {m:g} states (us/state)" for m in SIZES)
             + " | armtraj / pinocchio at " + f"{max(SIZES):g} |",
             "|---|---|---|" + "---|" * len(SIZES) + "---|"]
    for name, r in per.items():
        for what, ours, theirs in (("inverse dynamics (`rnea`)", "tau", "pin_rnea_us"), ("mass matrix (`crba`)", "M", "pin_crba_us")):
            cells = " | ".join(f"{r[f'{ours}_{m}_us']:.2f}" for m in SIZES)
            lines.append(f"| {name} | {what} | {r[theirs]:.2f} | {cells} | {r[f'{ours}_{max(SIZES)}_us'] / r[theirs]:.2f} |")
    lines += ["", "| cold start: import, the four functions once | " + " | ".join(f"{name} (s)" for name in cold) + " |",
              "|---|" + "---|" * len(cold),
              "| first derivation ever (empty cache) | " + " | ".join(f"{c['first_derivation_s']:.2f}" for c in cold.values()) + " |",
              "| later processes (code from the disk cache), median of 3 | "
              + " | ".join(f"{c['warm_first_use_s']:.2f}" for c in cold.values()) + " |"]
    return "\n".join(lines), {"per_sample": per, "cold_start": cold}


if __name__ == "__main__":
    text, _ = section()
    print(text)
