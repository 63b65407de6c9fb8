"""Every stored notebook of the book is executed top to bottom and stripped of images and scripts.

nbval compares the stored text outputs with a fresh run, so a notebook stored without
outputs (or executed out of order) passes nbval without checking anything. The build
regenerates every figure and animation (``make book`` executes every notebook), so the stored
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
TEXT_WIDTH = 100  # characters of the code font; the book's text column holds about 90
WIDE_OK = "wide-ok"  # cell tag: a wide SymPy matrix that has to stay whole
# Notebooks owned by others whose printed lines are still wider than TEXT_WIDTH
# (strict: once narrowed the test passes, and the entry here must go).
NOT_YET_NARROWED: dict[str, str] = {}  # notebook -> why it still prints wide lines (none left)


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


def printed_lines(cell):
    """The text lines a reader sees printed under ``cell``: streams and ``text/plain`` reprs."""
    for out in cell.get("outputs", []):
        texts = [out.get("text", "")] if out.output_type == "stream" else []
        plain = out.get("data", {}).get("text/plain")
        if plain is not None:
            texts.append(plain if isinstance(plain, str) else "".join(plain))
        for text in texts:
            yield from text.splitlines()


def too_wide(path, nb, width=TEXT_WIDTH):
    """(cell index, length, start of the line) of every printed line wider than ``width``."""
    wide = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or WIDE_OK in cell.metadata.get("tags", []):
            continue
        if path.name == "beyond.ipynb" and "results.md" in cell.source:
            continue  # the benchmark results table, regenerated by the benchmark script
        wide += [(i, len(line), line[:40]) for line in printed_lines(cell) if len(line) > width]
    return wide


def test_printed_lines_fit_the_text_column(notebook, request):
    """Printed text must fit the column at the source, not rely on the theme's wrapping."""
    path, nb = notebook
    if path.name in NOT_YET_NARROWED:
        request.applymarker(pytest.mark.xfail(strict=True, reason=NOT_YET_NARROWED[path.name]))
    wide = too_wide(path, nb)
    assert wide == [], (
        f"{path.name}: printed lines wider than {TEXT_WIDTH} characters (cell, length, start): {wide}; "
        f"narrow them where they are printed (tag a cell {WIDE_OK!r} only for a SymPy matrix that must stay whole)"
    )


def test_the_width_check_sees_streams_and_reprs():
    """``too_wide`` flags a long printed line and a long repr, and honours the exceptions."""
    long = "x" * (TEXT_WIDTH + 1)
    nb = nbformat.v4.new_notebook(cells=[
        nbformat.v4.new_code_cell("print(long)", outputs=[nbformat.v4.new_output("stream", text=f"ok\n{long}\n")]),
        nbformat.v4.new_code_cell("long", outputs=[
            nbformat.v4.new_output("execute_result", data={"text/plain": long}, execution_count=2)]),
        nbformat.v4.new_code_cell("m", metadata={"tags": [WIDE_OK]}, outputs=[
            nbformat.v4.new_output("execute_result", data={"text/plain": long}, execution_count=3)]),
        nbformat.v4.new_code_cell("x", outputs=[nbformat.v4.new_output("stream", text="x" * TEXT_WIDTH)]),
        nbformat.v4.new_code_cell('Markdown(Path("results.md").read_text())', outputs=[
            nbformat.v4.new_output("display_data", data={"text/plain": long})]),
    ])
    assert too_wide(Path("beyond.ipynb"), nb) == [(0, TEXT_WIDTH + 1, long[:40]), (1, TEXT_WIDTH + 1, long[:40])]
    assert [i for i, _, _ in too_wide(Path("other.ipynb"), nb)] == [0, 1, 4]
