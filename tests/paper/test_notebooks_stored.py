"""Every stored notebook of the book is executed top to bottom and stripped of images and scripts.

nbval compares the stored text outputs with a fresh run, so a notebook stored without
outputs (or executed out of order) passes nbval without checking anything. The build
regenerates every figure and animation (``execute_notebooks: force``), so the stored
files keep only the text nbval compares: no ``image/*``, no ``<script>`` (refresh one
with ``jupyter execute --inplace book/X.ipynb`` then ``book/_tools/strip_outputs.py``).

The notebooks are found by globbing ``book/*.ipynb``, so a new chapter is checked
without editing this file.
"""

from __future__ import annotations

import re
from pathlib import Path

import nbformat
import pytest

BOOK = Path(__file__).resolve().parents[2] / "book"
NOTEBOOKS = sorted(BOOK.glob("*.ipynb"))
STRIP = "book/_tools/strip_outputs.py"
COLLAPSING_TAGS = {"hide-input", "hide-cell"}
SCRIPT = re.compile(r"<script\b", re.IGNORECASE)


def code_cells(nb) -> list:
    return [c for c in nb.cells if c.cell_type == "code" and c.source.strip()]


def representations(nb):
    """(cell index, mime type, text) of every rich output of ``nb``."""
    for i, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []) if cell.cell_type == "code" else []:
            for mime, value in out.get("data", {}).items():
                yield i, mime, value if isinstance(value, str) else "".join(value)


@pytest.fixture(params=NOTEBOOKS, ids=[p.name for p in NOTEBOOKS], scope="module")
def notebook(request):
    return request.param, nbformat.read(request.param, as_version=4)


def test_the_book_has_notebooks():
    assert len(NOTEBOOKS) >= 8, f"expected the paper's chapters in {BOOK}, found {NOTEBOOKS}"


def test_executed_top_to_bottom(notebook):
    path, nb = notebook
    counts = [c.execution_count for c in code_cells(nb)]
    assert counts, f"{path.name} has no code cell"
    assert counts == list(range(1, len(counts) + 1)), (
        f"{path.name}: execution counts {counts}; store it executed top to bottom in a fresh kernel: "
        f"`.venv/bin/jupyter execute --inplace book/{path.name}` then `{STRIP} book/{path.name}`"
    )


def test_has_outputs(notebook):
    path, nb = notebook
    with_output = [c for c in code_cells(nb) if c.outputs]
    assert with_output, f"{path.name} is stored without outputs: nbval would compare nothing"


def test_no_error_outputs(notebook):
    path, nb = notebook
    errors = [(i, o.get("ename")) for i, c in enumerate(nb.cells) if c.cell_type == "code"
              for o in c.outputs if o.output_type == "error"]
    assert errors == [], f"{path.name} is stored with exceptions in cells {errors}"


def test_no_images_or_scripts_stored(notebook):
    path, nb = notebook
    heavy = [
        (i, mime)
        for i, mime, text in representations(nb)
        if mime.startswith("image/")
        or mime in ("application/javascript", "text/javascript")
        or (mime == "text/html" and SCRIPT.search(text))
    ]
    assert heavy == [], f"{path.name} stores {heavy} (cell, mime); strip it with `{STRIP} book/{path.name}`"


def test_no_execution_timestamps(notebook):
    path, nb = notebook
    stamped = [i for i, c in enumerate(nb.cells) if "execution" in c.metadata]
    assert stamped == [], f"{path.name}: cells {stamped} carry run timestamps; run `{STRIP} book/{path.name}`"


def test_figures_leave_their_text_repr(notebook):
    """A stripped figure still shows as ``<Figure size ...>`` (nbval compares it)."""
    path, nb = notebook
    for i, mime, text in representations(nb):
        if mime == "text/plain" and text.startswith("<Figure size"):
            assert re.fullmatch(r"<Figure size \d+x\d+ with \d+ Axes>", text), (path.name, i, text)


def test_setup_cell_is_collapsed(notebook):
    path, nb = notebook
    first = code_cells(nb)[0]
    tags = set(first.metadata.get("tags", []))
    assert tags & COLLAPSING_TAGS, (
        f"{path.name}: the set-up cell (first code cell) has tags {sorted(tags)}; tag it hide-input "
        f"(`{STRIP} --collapse-setup book/{path.name}`)"
    )
