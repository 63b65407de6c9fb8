"""The book's results-at-a-glance table says what the computation says, equation set by equation set."""

import re
from pathlib import Path

import pytest

from armtraj.paper import experiment1 as ex1
from armtraj.paper import PRINTED_EXPERIMENT_1
from armtraj.paper.report import compare_printed

INTRO = Path(__file__).resolve().parents[2] / "book" / "intro.md"


def intro_statuses():
    rows = {}
    for line in INTRO.read_text().splitlines():
        m = re.match(r"\| Fig\. (\d+) equations \|[^|]*\| (reproduced|differs)", line)
        if m:
            rows[int(m.group(1))] = m.group(2)
    return rows


@pytest.mark.parametrize("printed", PRINTED_EXPERIMENT_1, ids=lambda p: f"fig{p.figure}")
def test_intro_table_status_matches_the_comparison(printed):
    robot = ex1.robots()[printed.robot]
    traj = ex1.plan(robot, printed.space, printed.method)
    rows = compare_printed(traj, printed, ex1.AXIS_NAMES[printed.space])
    computed = "reproduced" if all(r.agrees for r in rows) else "differs"
    assert intro_statuses()[printed.figure] == computed


def test_intro_table_covers_every_printed_equation_set():
    assert sorted(intro_statuses()) == sorted(p.figure for p in PRINTED_EXPERIMENT_1)
