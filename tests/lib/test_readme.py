"""The README a newcomer reads: its layout table names every module, its examples run, and the library needs what it says."""

import ast
import re

import numpy as np
import pytest
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text()


def test_the_layout_table_lists_every_module_once():
    layout = README.split("## Layout", 1)[1].split("\n## ", 1)[0]
    rows = re.findall(r"^\| `([^`]+)` \|", layout, flags=re.M)
    listed = set(rows)
    assert len(rows) == len(listed), "a path appears twice in the layout table"
    src = ROOT / "src" / "armtraj"
    for path in sorted(src.rglob("*.py")):
        rel = path.relative_to(ROOT).as_posix()
        if "/paper/plots/" in rel:
            assert "src/armtraj/paper/plots/" in listed
        else:
            assert rel in listed, f"{rel} is missing from the README's layout table"
    for row in listed:
        assert (ROOT / row).exists(), f"the layout table names {row}, which does not exist"


def test_the_library_example_runs(tmp_path, monkeypatch):
    import matplotlib

    matplotlib.use("Agg", force=True)
    block = README.split("## The library in ten lines", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    assert len(block.strip().splitlines()) <= 10
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(block, "README example", "exec"), scope)
    assert (tmp_path / "move.csv").read_text().splitlines()[0].startswith("t,q_shoulder,qd_shoulder,qdd_shoulder")
    assert scope["msg"]["joint_names"] == ["shoulder", "elbow", "wrist"]
    assert len(scope["fig"].axes) == 3


def _job_blocks():
    section = README.split("## A whole job, on a real arm and on the paper's", 1)[1].split("\n## ", 1)[0]
    return [b.split("```", 1)[0] for b in section.split("```python")[1:]]


@pytest.mark.parametrize("which", [0, 1], ids=["ur5", "paper_rrr"])
def test_a_whole_job_runs_in_fifteen_lines_and_its_motion_holds(which, tmp_path, monkeypatch):
    """Issue 19's goal: model, limits, plan, time-optimal timing, 500 Hz samples, CSV, ROS, PPoly, plot in <= 15 lines."""
    import matplotlib

    matplotlib.use("Agg", force=True)
    block = _job_blocks()[which]
    code = [line for line in block.strip().splitlines() if line.strip()]
    assert len(code) <= 15, f"the job takes {len(code)} lines"
    assert "np.asarray" not in block and "Samples(" not in block  # no conversion by hand
    monkeypatch.chdir(tmp_path)
    scope: dict = {}
    exec(compile(block, "README job", "exec"), scope)
    timed, s, lim, pp = scope["timed"], scope["s"], scope["lim"], scope["pp"]
    # the samples are the motion at 500 Hz, from t0 to tf, and the exports carry them
    assert s.t[0] == timed.t0 and s.t[-1] == timed.tf and np.allclose(np.diff(s.t)[:-1], 1 / 500, rtol=1e-9)
    q, qd, qdd = timed.evaluate(s.t)
    assert np.array_equal(s.q, q) and np.array_equal(s.qd, qd) and np.array_equal(s.qdd, qdd)
    csv = next(tmp_path.glob("*.csv")).read_text().splitlines()
    assert len(csv) == len(s) + 1 and csv[0].startswith("t,q_")
    assert len(scope["msg"]["points"]) == len(s)
    # the PPoly is the motion: exact pieces for the UR5's spline, a fit within its stated error on the IK path
    scale = float(np.abs(q).max())
    err = float(np.abs(pp(s.t) - q).max())
    assert (pp.exact and err <= 1e-9 * scale) if which == 0 else (not pp.exact and err <= 2 * pp.fit_error + 1e-12 * scale)
    # the motion holds its limits between samples (dense check), at its ends it rests
    tt = np.linspace(timed.t0, timed.tf, 20001)
    _, dv, da = timed.evaluate(tt)
    assert np.all(np.abs(dv) <= np.asarray(lim.vmax) * (1 + 1e-9)) and np.all(np.abs(da) <= np.asarray(lim.amax) * (1 + 1e-9))
    assert np.allclose(qd[[0, -1]], 0.0, atol=1e-9 * float(np.max(lim.vmax)))
    legend = scope["fig"].legends or [ax.get_legend() for ax in scope["fig"].axes if ax.get_legend()]
    assert legend and len(scope["fig"].axes) >= 3
    if which == 0:
        assert scope["check"].ok and scope["check"].exact
        assert scope["path"].info["limit_report"].ok


def test_the_real_arms_and_waypoints_example_runs_and_holds(monkeypatch):
    block = README.split("## Real arms, waypoints and jerk", 1)[1].split("```python", 1)[1].split("```", 1)[0]
    monkeypatch.chdir(ROOT)
    scope: dict = {}
    exec(compile(block, "README real arms", "exec"), scope)
    panda, timed, jerky, path = scope["panda"], scope["timed"], scope["jerky"], scope["path"]
    q = [0.0, -0.5, 0.0, -2.0, 0.0, 1.6, 0.8]
    assert panda.n == 7 and np.allclose(scope["tau"], panda.gravity(q), rtol=1e-12, atol=1e-9)  # at rest: gravity
    assert scope["mdh"].n == 7 and scope["mdh"].convention == "modified"
    # the blended path reverses once: the timed motion rests there, and its velocity is continuous through it
    assert path.cusps.size == 1
    rest = timed.times[1:-1][timed.x[1:-1] == 0.0]
    assert rest.size == 1 and np.abs(timed.evaluate(rest)[1]).max() == 0.0
    # the jerk-limited motion keeps its jerk limit between samples (finite differences of its acceleration)
    t = np.linspace(0.0, jerky.tf, 40001)
    _, qd, qdd = jerky.evaluate(t)
    jerk = np.abs(np.diff(qdd, axis=0)) / np.diff(t)[:, None]
    assert jerk.max() <= 50.0 * (1 + 1e-6) and np.abs(qd).max() <= 1.0 * (1 + 1e-9)



def _imports(nodes, out, skip_type_checking=True):
    """The top-level package of every absolute import in ``nodes`` (statements), into ``out``: through ``if`` and
    ``try`` blocks, not into functions, classes or an ``if TYPE_CHECKING:`` block."""
    for node in nodes:
        if isinstance(node, ast.Import):
            out += [a.name.split(".")[0] for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            out.append(node.module.split(".")[0])
        elif isinstance(node, ast.If) and not (isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"):
            _imports(node.body + node.orelse, out)
        elif isinstance(node, ast.Try):
            _imports(node.body + [s for h in node.handlers for s in h.body] + node.orelse + node.finalbody, out)
    return out


def test_the_library_needs_numpy_scipy_and_sympy_only():
    """The README: the library itself needs numpy, scipy and sympy only; matplotlib for plotting; its comparisons with
    its peers (``ruckig_duration``, ``toppra_reference``, ``to_pinocchio``) import Ruckig, toppra or pinocchio when
    called. The package's requirements say so, no library module imports anything else when it is imported, and every
    import of another package inside a function is plotting's or a peer comparison's."""
    import sys
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    name = lambda req: re.match(r"[A-Za-z0-9_.-]+", req).group(0).lower()  # noqa: E731
    assert {name(r) for r in project["dependencies"]} == {"numpy", "scipy", "sympy"}
    assert {name(r) for r in project["optional-dependencies"]["plot"]} == {"matplotlib"}
    core = {"numpy", "scipy", "sympy", "armtraj"} | set(sys.stdlib_module_names)
    # where a function may import another package: plotting, the peers' comparisons, and the test of whether a
    # path is a toppra path (False without toppra)
    allowed = {("plotting.py", "matplotlib"), ("timing/peers.py", "toppra"), ("interfaces.py:_is_toppra_path", "toppra"),
               ("scurve/__init__.py:ruckig_duration", "ruckig"), ("scurve/__init__.py:_ruckig_solver", "ruckig"),
               ("dynamics.py:to_pinocchio", "pinocchio")}
    src = ROOT / "src" / "armtraj"
    modules = [p for p in sorted(src.rglob("*.py")) if not p.relative_to(src).as_posix().startswith("paper/")]
    assert len(modules) > 50
    for path in modules:
        rel = path.relative_to(src).as_posix()
        text = path.read_text()
        named = set(re.findall(r"^\s*(?:import|from)\s+([A-Za-z_][A-Za-z0-9_]*)", text, flags=re.M))
        if named <= core:
            continue  # every import statement names the standard library, numpy, scipy, sympy or armtraj
        tree = ast.parse(text)
        assert set(_imports(tree.body, [])) <= core, rel
        for fn in (n for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef))):
            inner = [n for n in ast.walk(fn) if isinstance(n, (ast.Import, ast.ImportFrom))]
            for pkg in set(_imports(inner, [])) - core:
                assert (rel, pkg) in allowed or (f"{rel}:{fn.name}", pkg) in allowed, f"{rel}: {fn.name} imports {pkg}"


def test_every_dotted_armtraj_name_in_the_readme_is_there():
    """Each ``armtraj.a.b`` the README's text and examples name resolves as written (attribute by attribute, a
    submodule imported where it is one), so a reader who types it finds it."""
    import importlib

    import armtraj

    text = README.split("<!-- benchmark results: written by benchmarks/bench.py -->", 1)[0]
    names = sorted(set(re.findall(r"\barmtraj(?:\.[A-Za-z_][A-Za-z0-9_]*)+", text)))
    assert len(names) > 20
    for name in names:
        obj, parts = armtraj, name.split(".")
        for i, part in enumerate(parts[1:], start=1):
            if not hasattr(obj, part) and isinstance(obj, type(armtraj)):
                importlib.import_module(".".join(parts[: i + 1]))  # a submodule not imported yet
            assert hasattr(obj, part), f"the README names {name}, but {'.'.join(parts[:i])} has no {part!r}"
            obj = getattr(obj, part)


@pytest.mark.parametrize("seed", range(3))
def test_check_motion_takes_continuity_2_for_motions_whose_acceleration_jumps(seed):
    """The README: check_motion checks q, qd and qdd continuity by default, and continuity=2 for LSPB, splines and
    time_optimal's motions, whose acceleration jumps: with it they pass (end states and limits too), without it the
    jump is reported."""
    import armtraj

    rng = np.random.default_rng(seed)
    times = np.cumsum(np.r_[0.0, rng.uniform(0.5, 2.0, 3)])
    points = rng.normal(size=(4, 3))
    vmax, amax = rng.uniform(0.5, 2.0, 3), rng.uniform(0.5, 2.0, 3)
    timed = armtraj.time_optimal(armtraj.spline_through(times, points), vmax, amax)
    p0, pf = rng.normal(size=3), rng.normal(size=3)
    lspb = armtraj.lspb(p0, pf, 2.0, vmax=np.abs(pf - p0) / 2.0 * 1.5)
    for move, start, target, lim in ((timed, (points[0], 0.0), (points[-1], 0.0), dict(vmax=vmax, amax=amax)),
                                     (lspb, (p0, 0.0), (pf, 0.0), {})):
        assert armtraj.check_motion(move, start, target, continuity=2, **lim).ok
        strict = armtraj.check_motion(move, start, target, **lim)
        assert not strict.ok and "acceleration jumps" in str(strict)
